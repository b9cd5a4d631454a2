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
    parser.add_argument("--cells", type=types.integer(), default=None,
                        help="lookup-table cells per channel: 256 (every 8-bit colour, the "
                        "default), 128, 64, 32 or 16; for a model that sees the sun, cells "
                        "of each sun's table: 32 (the default), 16, 64 or 128")  # fmt: skip
    parser.add_argument("--sun-elevation", type=types.number_pair("MIN,MAX degrees, e.g. -6,90"),
                        metavar="MIN,MAX",
                        help="a +sun model's table: the sun's elevations it spans (default "
                        "-6,90; a negative minimum as --sun-elevation=-6,90)")  # fmt: skip
    steps = types.number_pair("ELEVATION,AZIMUTH degrees, e.g. 3,15")
    parser.add_argument("--sun-step", type=steps,
                        metavar="ELEVATION,AZIMUTH",
                        help="a +sun model's table: the steps of its grid of suns (default "
                        "3,15)")  # fmt: skip
    parser.add_argument("--out", type=Path, required=True, help="file to write")
    parser.add_argument("--no-verify", action="store_true", help="see evaluate")


def run(args: argparse.Namespace) -> int:
    """Export the model and say what was written."""
    from colourgym.deploy._export import EXPORT_FORMATS, export_lut, export_onnx
    from colourgym.deploy._namer import ColourNamer

    if args.format not in EXPORT_FORMATS:
        raise ColourGymError(f"unknown format {args.format!r}; valid: {', '.join(EXPORT_FORMATS)}")
    if args.format != "lut" and (args.sun_elevation or args.sun_step):
        raise ColourGymError("--sun-elevation and --sun-step are for --format lut")
    namer = ColourNamer.load(args.model, verify=not args.no_verify,
                             lut_cells=256 if args.cells is None else args.cells)  # fmt: skip
    if args.format == "lut":
        from colourgym.utils._progress import Progress

        bars: list[Progress] = []

        def progress(done: int, total: int) -> None:
            if not bars:  # a sun table's suns, one step each
                bars.append(Progress(total, "export sun table", "sun"))
            bars[0].update(1)

        try:
            r = export_lut(namer, args.out, cells=args.cells, elevation=args.sun_elevation,
                           step=args.sun_step, progress=progress)  # fmt: skip
        finally:
            for bar in bars:
                bar.close()
        if r.get("kind") == "sun":
            print(
                f"wrote {r['path']}: a sun lookup table, {r['grid']} ({r['bytes']:,} bytes); "
                f"it names {r['agreement']:.2%} of {r['checked']:,} random colours under random "
                "suns as the model does"
            )
        else:
            print(f"wrote {r['path']}: a {r['cells']}^3 lookup table ({r['bytes']:,} bytes)")
    else:
        r = export_onnx(namer, args.out)
        print(
            f"wrote {r['path']} ({r['bytes']:,} bytes); onnxruntime names "
            f"{r['agreement']:.2%} of {r['checked']:,} test colours as the model does"
        )
    return 0


COMMAND = Command("export", help="export a model file as a lookup table or ONNX", add=add, run=run)
