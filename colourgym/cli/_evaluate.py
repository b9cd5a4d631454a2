"""``colourgym evaluate``: a model file scored on simulated people or on labelled data."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.utils._errors import ColourGymError


def add(parser: argparse.ArgumentParser) -> None:
    """The model file, what it is scored on (simulated cells or data), and the outputs."""
    parser.add_argument("--model", type=Path, required=True, help="model file")
    parser.add_argument("--scenario", type=types.names, help="comma-separated scenarios")
    parser.add_argument("--regime", "--regimes", dest="regimes", type=types.names,
                        help="comma-separated lighting regimes")  # fmt: skip
    parser.add_argument("--data", type=Path, help="real labelled samples instead (for a +sun "
                        "model, with their sun_elevation, sun_azimuth columns)")  # fmt: skip
    parser.add_argument("--oracle", default="person", help="who names the test objects")
    parser.add_argument("--oracle-options", type=types.options, default={}, help="key=value,...")
    parser.add_argument("--n", type=types.integer(1, 1_000_000), default=500,
                        help="test objects (500)")  # fmt: skip
    parser.add_argument("--seed", type=types.seed(types.MAX_SEED_32), default=0,
                        help="seed (default 0)")  # fmt: skip
    parser.add_argument("--obs-mode", default="features", help="'features' or 'image'")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--out", type=Path,
                        help="also write evaluation.json and confusion.png here")  # fmt: skip
    parser.add_argument("--no-verify", action="store_true", help="load a model that refits "
                        "differently here (another scikit-learn)")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Score the model, print the result (text or JSON), and write it with ``--out``."""
    from colourgym.deploy._data import read_samples
    from colourgym.deploy._evaluate import evaluate, format_evaluation, plot_confusion
    from colourgym.deploy._namer import ColourNamer
    from colourgym.utils._progress import Progress

    if (args.data is None) == (args.scenario is None):
        raise ColourGymError("give --scenario S [--regime R] or --data FILE, one of them")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise ColourGymError(f"--out {args.out} is a file; give a folder")
    namer = ColourNamer.load(args.model, verify=not args.no_verify)
    with Progress(1 + (args.data is not None), "evaluate", "stage") as bar:
        data = None
        if args.data is not None:
            data = read_samples(args.data)
            bar.update(1, f"read {args.data.name}")
        result = evaluate(
            namer, scenarios=args.scenario, regimes=args.regimes, data=data,
            oracle=args.oracle, oracle_options=args.oracle_options, n=args.n, seed=args.seed,
            obs_mode=args.obs_mode,
        )  # fmt: skip
        bar.update(1, "scored")
    print(json.dumps(result, indent=2) if args.json else format_evaluation(result))
    if args.out is not None:
        try:
            args.out.mkdir(parents=True, exist_ok=True)
            (args.out / "evaluation.json").write_text(json.dumps(result, indent=2) + "\n")
        except OSError as exc:
            raise ColourGymError(f"cannot write in {args.out}: {exc.strerror or exc}") from None
        plot_confusion(result, args.out / "confusion.png")
        print(f"wrote {args.out / 'evaluation.json'} and {args.out / 'confusion.png'}",
              file=sys.stderr)  # fmt: skip
    return 0


COMMAND = Command(
    "evaluate", help="score a model file on simulated people or on data", add=add, run=run
)
