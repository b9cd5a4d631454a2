"""``colourgym bench``: run a benchmark suite, with a progress bar, and print its tables."""

from __future__ import annotations

import argparse
import json
import logging
import signal
import sys
from pathlib import Path
from types import FrameType

from colourgym.cli import _types as types
from colourgym.cli._command import Command


def add(parser: argparse.ArgumentParser) -> None:
    """The bench's options: the suite, its overrides, the outputs and where runs execute."""
    parser.add_argument(
        "--suite", default="quick", help="suite name (see `colourgym list`) or a TOML file"
    )
    parser.add_argument("--seed", type=types.seed(), default=0, help="base seed (default 0)")
    parser.add_argument(
        "--out", type=Path,
        help="write curves.csv, curves.parquet, summary.csv/.json, curves.png here",
    )  # fmt: skip
    parser.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    parser.add_argument(
        "--resume", action="store_true", help="continue an interrupted run in --out DIR"
    )
    parser.add_argument("--scenarios", type=types.names, help="comma-separated scenarios to run")
    parser.add_argument("--regimes", type=types.names, help="comma-separated lighting regimes")
    parser.add_argument("--oracles", type=types.names, help="comma-separated oracles (who answers)")
    parser.add_argument("--learners", type=types.names, help="comma-separated learners to run")
    parser.add_argument("--strategies", type=types.names, help="comma-separated strategies to run")
    parser.add_argument("--seeds", type=types.integer(1), help="number of seeds per combination")
    parser.add_argument("--budget", type=types.integer(1), help="answers per run")
    parser.add_argument(
        "--obs-mode", help="'image' (pyrender, the default) or 'features' (patch sampler, no GL)"
    )
    parser.add_argument(
        "--backend", choices=("local", "dask", "ray"), default="local",
        help="where runs execute: local processes (joblib, the default), a dask cluster or "
        "a Ray cluster (pip install 'colourgym[cluster]'); the results are the same",
    )  # fmt: skip
    parser.add_argument(
        "--workers", type=types.integer(0), default=0,
        help="processes to run on (default 0: one per core; 1: in this process); for dask "
        "and Ray without --address, the size of the local cluster started",
    )  # fmt: skip
    parser.add_argument(
        "--address", help="a running cluster: tcp://HOST:8786 (dask), HOST:6379 or auto (Ray)"
    )


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread: the bench stops as on Ctrl-C, workers shut down."""


def _on_sigterm(signum: int, frame: FrameType | None) -> None:
    raise _Terminated


def run(args: argparse.Namespace) -> int:
    """Run the suite; SIGTERM stops it as Ctrl-C does."""
    old = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return _bench(args)
    finally:
        signal.signal(signal.SIGTERM, old)


def _bench(args: argparse.Namespace) -> int:
    from colourgym.bench._run import format_run, run_record, suite_from
    from colourgym.bench._run import run as run_bench
    from colourgym.bench._runner import Unit
    from colourgym.utils._progress import Progress

    suite = suite_from(
        args.suite, scenarios=args.scenarios, regimes=args.regimes, oracles=args.oracles,
        learners=args.learners, strategies=args.strategies, n_seeds=args.seeds,
        obs_mode=args.obs_mode or None, budget=args.budget,
    )  # fmt: skip
    bars: list[Progress] = []
    log = logging.getLogger("colourgym.bench")

    def on_start(resumed_units: int) -> None:
        # On stderr: a bar on a terminal, lines elsewhere; none with --quiet. Runs read back
        # count from the start, so that the time left is the rate of the runs still to do.
        bars.append(Progress(suite.n_runs, f"{suite.name} suite", "run",
                             initial=resumed_units * suite.runs_per_unit))  # fmt: skip

    def on_unit(unit: Unit) -> None:
        what = f"{unit.scenario} {unit.regime} seed {unit.seed}"
        log.debug("finished %s (%d runs)", what, suite.runs_per_unit)
        bars[0].update(suite.runs_per_unit, what)

    def on_note(line: str) -> None:
        print(f"colourgym: note: {line}", file=sys.stderr)

    try:
        result = run_bench(suite, args.seed, out=args.out, resume=args.resume,
                           backend=args.backend, workers=args.workers, address=args.address,
                           on_start=on_start, on_unit=on_unit, on_note=on_note)  # fmt: skip
    finally:
        for bar in bars:
            bar.close()
    if args.json:
        print(json.dumps(run_record(result), indent=2))
    else:
        print(format_run(result, out=args.out))
    return 0


COMMAND = Command("bench", help="run a benchmark suite (default: quick)", add=add, run=run)
