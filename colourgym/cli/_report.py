"""``colourgym report``: a Markdown report with figures of a results folder."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.utils._errors import ColourGymError
from colourgym.utils._files import check_out

#: The most bootstrap resamples of a report.
MAX_BOOT = 100_000


def add(parser: argparse.ArgumentParser) -> None:
    """The results folder, where the report goes, the data figures and the resamples."""
    parser.add_argument("results", type=Path, help="folder with curves.csv")
    parser.add_argument(
        "--out", type=Path, help="write report.md and its figures here (default: RESULTS)"
    )
    parser.add_argument(
        "--no-data-figures", action="store_true",
        help="leave out Table I, Fig. 3 and the decision regions (they redo one run's objects)",
    )  # fmt: skip
    parser.add_argument(
        "--boot",
        type=types.integer(1, MAX_BOOT),
        default=2000,
        help=f"bootstrap resamples (default 2000, at most {MAX_BOOT})",
    )


def run(args: argparse.Namespace) -> int:
    """Write the report of the results folder and print its pooled table."""
    from colourgym.bench._report import load_results, report_data_from_manifest, write_report

    if args.results.exists() and not args.results.is_dir():
        raise ColourGymError(f"{str(args.results)!r} is a file; give the results folder")
    from colourgym.bench._pooled import format_pooled
    from colourgym.utils._progress import LOGGER

    rows, meta = load_results(args.results)
    check_out(args.out or args.results)
    data = None
    if not args.no_data_figures:
        LOGGER.info("report: observing the objects of one run for the data figures")
        data = report_data_from_manifest(meta)
    paths = write_report(rows, args.out or args.results, manifest=meta, data=data, n_boot=args.boot)
    print(format_pooled(json.loads(paths["pooled"].read_text())))
    for path in paths.values():
        print(f"wrote {path}")
    return 0


COMMAND = Command(
    "report",
    help="a Markdown report with figures of a results folder (bench --out DIR)",
    add=add,
    run=run,
)
