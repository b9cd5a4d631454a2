"""``colourgym illuminant-report``: how well each illuminant estimator recovers the light."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.cli._output import print_and_keep
from colourgym.cli._render import MAX_PIXELS
from colourgym.utils._errors import ColourGymError
from colourgym.utils._files import check_out


def add(parser: argparse.ArgumentParser) -> None:
    """Frames to fit and to test on, the scenarios, regimes and frame size, and the outputs."""
    parser.add_argument("--train", type=types.integer(1, 10_000),
                        help="frames per scenario and regime fitting the learned estimator "
                        "(default 90; twice as many at golden hour and sunset)")  # fmt: skip
    parser.add_argument("--test", type=types.integer(1, 10_000),
                        help="held-out frames per scenario and regime (default 12)")  # fmt: skip
    parser.add_argument("--scenarios", type=types.names,
                        help="default: totems,buoys,dock,deliver")  # fmt: skip
    parser.add_argument("--regimes", type=types.names, help="default: the nine outdoor regimes")
    parser.add_argument("--width", type=types.integer(1, MAX_PIXELS), default=640, help="pixels")
    parser.add_argument("--height", type=types.integer(1, MAX_PIXELS), default=480, help="pixels")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--out", type=Path, help="also write illuminant-report.json and .txt here")
    parser.add_argument("--save-estimators", type=Path, metavar="DIR",
                        help="write the fitted learned estimators (of frames, and of the patch "
                        "sampler's thumbnails; .npz files of arrays) into this folder; at the "
                        "defaults they are the ones colourgym ships")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Check the scenarios and regimes, build the report, print it and write it."""
    from colourgym.bench._illuminants import (
        ILLUMINANT_REGIMES,
        ILLUMINANT_SCENARIOS,
        N_TEST,
        N_TRAIN,
        format_illuminant_report,
        illuminant_report,
    )
    from colourgym.scene._scenarios import SCENARIOS, scenario_regimes
    from colourgym.utils._progress import Progress

    scenarios = args.scenarios or ILLUMINANT_SCENARIOS
    regimes = args.regimes or ILLUMINANT_REGIMES
    for name in scenarios:
        SCENARIOS.check_name(name)
        outdoor = [r for r in regimes if r not in scenario_regimes(name)]
        if outdoor:
            raise ColourGymError(
                f"unknown regime {outdoor[0]!r} for {name}; valid regimes: "
                + ", ".join(scenario_regimes(name))
            )
    if args.out is not None:
        check_out(args.out)
    if args.save_estimators is not None and not args.save_estimators.is_dir():
        raise ColourGymError(f"--save-estimators {args.save_estimators}: no such folder")
    with Progress(len(scenarios) * len(regimes), "illuminant report", "cell") as bar:
        report = illuminant_report(
            n_train=args.train or N_TRAIN, n_test=args.test or N_TEST, scenarios=scenarios,
            regimes=regimes,
            width=args.width, height=args.height, on_stage=lambda cell: bar.update(1, cell),
            save_estimators=args.save_estimators,
        )  # fmt: skip
    text = format_illuminant_report(report)
    print_and_keep(report, text, args.out, "illuminant-report", as_json=args.json,
                   file_indent=None)  # fmt: skip
    return 0


COMMAND = Command(
    "illuminant-report",
    help="how well each illuminant estimator recovers the light, on simulated frames whose "
    "light is known",
    add=add,
    run=run,
)
