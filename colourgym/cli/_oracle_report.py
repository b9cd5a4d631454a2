"""``colourgym oracle-report``: how the simulated people agree, repeat and resist lighting."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.cli._output import print_and_keep


def add(parser: argparse.ArgumentParser) -> None:
    """The population's and the surfaces' sizes, the seed, the vocabulary and the outputs."""
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument(
        "--out", type=Path, help="also write oracle-report.json, .txt and .png here"
    )
    parser.add_argument("--people", type=types.integer(1), default=20, help="population size")
    parser.add_argument("--surfaces", type=types.integer(1), default=300, help="surfaces named")
    parser.add_argument("--seed", type=types.integer(0), default=0, help="seed (default 0)")
    parser.add_argument("--vocabulary", default="basic11", help="vocabulary name")
    parser.add_argument(
        "--scenes", type=types.integer(0), default=300,
        help="scenes per scenario of the categorical-constancy table (0: none; default 300)",
    )  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Build the report, print it (text or JSON), and write it with ``--out``."""
    from colourgym.bench._oracle_report import (
        format_oracle_report,
        oracle_report,
        plot_oracle_report,
    )
    from colourgym.names._vocabulary import VOCABULARIES
    from colourgym.utils._progress import Progress

    VOCABULARIES.check_name(args.vocabulary)
    with Progress(1, "oracle report", "stage") as bar:
        report = oracle_report(
            n_people=args.people, n_surfaces=args.surfaces, seed=args.seed,
            vocabulary=args.vocabulary, n_scenes=args.scenes,
        )  # fmt: skip
        bar.update(1, f"{args.people} people x {args.surfaces} surfaces")
    text = format_oracle_report(report)
    print_and_keep(report, text, args.out, "oracle-report", as_json=args.json)
    if args.out is not None:
        plot_oracle_report(report, args.out / "oracle-report.png")
    return 0


COMMAND = Command(
    "oracle-report",
    help="how the simulated people agree, repeat themselves, resist lighting, and what "
    "colour blindness changes",
    add=add,
    run=run,
)
