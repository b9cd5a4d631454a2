"""``colourgym oracle-fit``: a simulated person fitted to a real person's recorded answers."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command


def add(parser: argparse.ArgumentParser) -> None:
    """The answers, the persona file, the vocabulary, the held-out share, seed and prior."""
    parser.add_argument("--answers", type=Path, required=True,
                        help="the recorded answers: a CSV of R,G,B,label, an image folder with "
                        "labels.csv, COCO, or a ROS bag; '?' marks a 'not sure'")  # fmt: skip
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("persona.json"),
        help="where the fitted persona is written (default persona.json)",
    )
    parser.add_argument("--vocabulary", default="paper9", help="the names answered in")
    parser.add_argument(
        "--held-out",
        type=types.number(above=0.0, below=1.0),
        default=0.25,
        help="share of the answers held out to score on (default 0.25)",
    )
    parser.add_argument(
        "--seed", type=types.seed(), default=0, help="seed of the split and noise draws"
    )
    parser.add_argument(
        "--shift-prior",
        type=types.number(above=0.0),
        help="prior sd of each term's own centre shift, CIELAB (default: the population's, 2)",
    )
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args: argparse.Namespace) -> int:
    """Fit, save the persona, and print the report (text or JSON)."""
    from colourgym.deploy._oracle_fit import format_oracle_fit, oracle_fit
    from colourgym.names._vocabulary import VOCABULARIES

    VOCABULARIES.check_name(args.vocabulary)
    report = oracle_fit(args.answers, out=args.out, vocabulary=args.vocabulary,
                        held_out=args.held_out, seed=args.seed,
                        shift_prior=args.shift_prior)  # fmt: skip
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(format_oracle_fit(report))
    sys.stdout.flush()
    return 0


COMMAND = Command(
    "oracle-fit",
    help="fit a simulated person to a real person's answers; score every oracle on them",
    add=add,
    run=run,
)
