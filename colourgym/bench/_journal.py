"""Results written as runs finish, so that an interrupted suite resumes with nothing lost.

Each finished run's rows are appended to ``runs.partial.csv`` in the output folder and
flushed to disk; ``suite.json`` beside it records the suite and the base seed. Resuming reads
the finished runs back (a run whose rows were cut off is dropped and run again), runs the
rest, and writes the table in the suite's order, byte for byte what an uninterrupted run
writes.
"""

from __future__ import annotations

import csv
import json
import os
import time
from collections.abc import Callable
from pathlib import Path

from colourgym.bench._runner import COLUMNS, RunKey, iter_runs, run_keys
from colourgym.bench._suites import Suite
from colourgym.utils._errors import ColourGymError

PARTIAL = "runs.partial.csv"
SUITE_FILE = "suite.json"

_TYPES = {"seed": int, "n_answers": int, "accuracy": float, "balanced_accuracy": float}


def _identity(suite: Suite, base_seed: int) -> dict:
    return {"suite": suite.to_dict(), "base_seed": base_seed}


def _read_partial(path: Path, suite: Suite) -> dict[RunKey, list[dict]]:
    done: dict[RunKey, list[dict]] = {}
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        for raw in reader:
            if None in raw.values() or set(raw) != set(COLUMNS):
                continue  # a row cut off by the interruption
            try:
                row = {k: _TYPES.get(k, str)(v) for k, v in raw.items()}
            except ValueError:
                continue
            key = RunKey(row["learner"], row["strategy"], row["seed"])
            done.setdefault(key, []).append(row)
    # A run counts only when all its rows are there, in order.
    return {
        k: rows for k, rows in done.items()
        if [r["n_answers"] for r in rows] == list(range(1, suite.budget + 1))
    }  # fmt: skip


def run_suite_resumable(
    suite: Suite,
    base_seed: int,
    out: Path,
    *,
    resume: bool = False,
    on_run: Callable[[RunKey], None] | None = None,
) -> tuple[list[dict], float, int]:
    """Run ``suite`` writing each finished run to ``out``; continue a previous one if asked.

    Returns
    -------
    rows : list of dict
        Every run's rows, in the suite's order.
    wall_time : float
        Seconds this call took.
    resumed : int
        How many runs were read back instead of run.

    Raises
    ------
    ColourGymError
        If ``out`` holds an unfinished run and ``resume`` is not set, or a run of another
        suite or seed.
    """
    start = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    partial, ident_path = out / PARTIAL, out / SUITE_FILE
    ident = _identity(suite, base_seed)
    done: dict[RunKey, list[dict]] = {}
    if partial.exists():
        if not resume:
            raise ColourGymError(
                f"{out} holds an unfinished run ({PARTIAL}); pass --resume to continue it, "
                "or choose another --out"
            )
        old = json.loads(ident_path.read_text()) if ident_path.exists() else None
        if old != json.loads(json.dumps(ident)):
            raise ColourGymError(
                f"the unfinished run in {out} is of another suite or base seed; rerun it with "
                "the same options, or choose another --out"
            )
        done = _read_partial(partial, suite)
        # Rewrite the journal with the complete runs only, so a cut-off row cannot linger.
        with partial.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
            writer.writeheader()
            for rows in done.values():
                writer.writerows(rows)
    else:
        ident_path.write_text(json.dumps(ident, indent=2) + "\n")
        with partial.open("w", newline="") as f:
            csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n").writeheader()
    resumed = len(done)
    if on_run is not None:
        for key in done:
            on_run(key)
    with partial.open("a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        for key, rows in iter_runs(suite, base_seed, skip=set(done)):
            writer.writerows({k: repr(v) if isinstance(v, float) else v for k, v in r.items()}
                             for r in rows)  # fmt: skip
            f.flush()
            os.fsync(f.fileno())
            done[key] = rows
            if on_run is not None:
                on_run(key)
    rows = [r for key in run_keys(suite, base_seed) for r in done[key]]
    return rows, time.perf_counter() - start, resumed


def finish(out: Path) -> None:
    """Remove the journal once the final results are written."""
    for name in (PARTIAL, SUITE_FILE):
        (out / name).unlink(missing_ok=True)
