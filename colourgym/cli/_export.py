"""``colourgym export``: a model file as a lookup table or an ONNX graph."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.utils._errors import ColourGymError


def add(parser: argparse.ArgumentParser) -> None:
    """The model file, the format, the lookup table's cells and the file written."""
    parser.add_argument("--model", type=Path, required=True, help="model file")
    parser.add_argument("--format", required=True, help="'lut' (every learner) or 'onnx'")
    parser.add_argument("--cells", type=types.integer(), default=256,
                        help="lookup-table cells per channel: 256 (every 8-bit colour, the "
                        "default), 128, 64, 32 or 16")  # fmt: skip
    parser.add_argument("--out", type=Path, required=True, help="file to write")
    parser.add_argument("--no-verify", action="store_true", help="see evaluate")


def run(args: argparse.Namespace) -> int:
    """Export the model and say what was written."""
    from colourgym.deploy._export import EXPORT_FORMATS, export_lut, export_onnx
    from colourgym.deploy._namer import ColourNamer

    if args.format not in EXPORT_FORMATS:
        raise ColourGymError(f"unknown format {args.format!r}; valid: {', '.join(EXPORT_FORMATS)}")
    namer = ColourNamer.load(args.model, verify=not args.no_verify, lut_cells=args.cells)
    if args.format == "lut":
        r = export_lut(namer, args.out, cells=args.cells)
        print(f"wrote {r['path']}: a {r['cells']}^3 lookup table ({r['bytes']:,} bytes)")
    else:
        r = export_onnx(namer, args.out)
        print(
            f"wrote {r['path']} ({r['bytes']:,} bytes); onnxruntime names "
            f"{r['agreement']:.2%} of {r['checked']:,} test colours as the model does"
        )
    return 0


COMMAND = Command("export", help="export a model file as a lookup table or ONNX", add=add, run=run)
