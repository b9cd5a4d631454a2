"""Results written as runs finish, so that an interrupted suite resumes with nothing lost.

Each finished unit's rows (one seed in one cell: every oracle x learner x strategy of it) are
appended to ``runs.partial.csv`` in the output folder and flushed to disk, whatever backend
ran it; ``suite.json`` beside it records the suite and the base seed. Resuming reads the
finished units back (a unit whose rows were cut off is dropped and run again), runs the rest,
and returns the table in the suite's order: what an uninterrupted run returns.
"""

from __future__ import annotations

import csv
import json
import os
import time
from collections.abc import Callable
from pathlib import Path

from colourgym.bench._runner import (
    COLUMNS,
    FLOAT_COLUMNS,
    INT_COLUMNS,
    Unit,
    iter_runs,
    order_rows,
    unit_keys,
    units,
)
from colourgym.bench._suites import Suite
from colourgym.utils._errors import ColourGymError

PARTIAL = "runs.partial.csv"
SUITE_FILE = "suite.json"


def _identity(suite: Suite, base_seed: int) -> dict:
    from colourgym.bench._results import versions

    return {"suite": suite.to_dict(), "base_seed": base_seed, "versions": versions()}


def _parse(raw: dict) -> dict:
    return {
        k: int(v) if k in INT_COLUMNS else float(v) if k in FLOAT_COLUMNS else v
        for k, v in raw.items()
    }


def _read_partial(path: Path, suite: Suite, base_seed: int) -> dict[Unit, list[dict]]:
    grouped: dict[Unit, list[dict]] = {}
    with path.open(newline="") as f:
        for raw in csv.DictReader(f):
            if None in raw.values() or set(raw) != set(COLUMNS):
                continue  # a row cut off by the interruption
            try:
                row = _parse(raw)
            except ValueError:
                continue
            unit = Unit(row["scenario"], row["regime"], row["test_regime"], row["seed"])
            grouped.setdefault(unit, []).append(row)
    # A unit counts only when all its runs' rows are there, in order.
    steps = list(range(1, suite.budget + 1))
    done = {}
    for unit in units(suite, base_seed):
        rows = grouped.get(unit)
        if not rows:
            continue
        want = [tuple(k) for k in unit_keys(suite, unit) for _ in steps]
        have = [
            (
                r["scenario"],
                r["regime"],
                r["test_regime"],
                r["oracle"],
                r["learner"],
                r["strategy"],
                r["seed"],
            )  # fmt: skip
            for r in rows
        ]
        if have == want and [r["n_answers"] for r in rows] == steps * (len(rows) // len(steps)):
            done[unit] = rows
    return done


def _journal_row(row: dict) -> dict:
    # repr() writes a float exactly, so rows read back equal the rows written.
    return {k: repr(v) if isinstance(v, float) else v for k, v in row.items()}


def run_suite_resumable(
    suite: Suite,
    base_seed: int,
    out: Path,
    *,
    resume: bool = False,
    on_unit: Callable[[Unit], None] | None = None,
    on_start: Callable[[int], None] | None = None,
    backend: str = "local",
    workers: int | None = 1,
    address: str | None = None,
) -> tuple[list[dict], float, int]:
    """Run ``suite`` writing each finished unit to ``out``; continue a previous one if asked.

    ``on_start`` is called with the number of units read back, before any unit runs;
    ``on_unit`` with each unit run, as it finishes.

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
    done: dict[Unit, list[dict]] = {}
    if partial.exists():
        if not resume:
            raise ColourGymError(
                f"{out} holds an unfinished run ({PARTIAL}); pass --resume to continue it, "
                "or choose another --out"
            )
        old = json.loads(ident_path.read_text()) if ident_path.exists() else {}
        ident = json.loads(json.dumps(ident))
        if {k: old.get(k) for k in ("suite", "base_seed")} != {
            k: ident[k] for k in ("suite", "base_seed")
        }:
            raise ColourGymError(
                f"the unfinished run in {out} is of another suite or base seed; rerun it with "
                "the same options, or choose another --out"
            )
        if old.get("versions") != ident["versions"]:
            changed = sorted(
                k for k in set(old.get("versions") or {}) | set(ident["versions"])
                if (old.get("versions") or {}).get(k) != ident["versions"].get(k)
            )  # fmt: skip
            raise ColourGymError(
                f"the unfinished run in {out} was made with other versions of "
                f"{', '.join(changed)}; its rows would not match new ones: choose another --out"
            )
        done = _read_partial(partial, suite, base_seed)
        # Rewrite the journal with the complete units only, so a cut-off row cannot linger.
        tmp = partial.with_suffix(".tmp")
        with tmp.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
            writer.writeheader()
            for rows in done.values():
                writer.writerows(_journal_row(r) for r in rows)
            f.flush()
            os.fsync(f.fileno())
        tmp.replace(partial)
    else:
        ident_path.write_text(json.dumps(ident, indent=2) + "\n")
        with partial.open("w", newline="") as f:
            csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n").writeheader()
    resumed = len(done) * suite.runs_per_unit
    if on_start is not None:
        on_start(len(done))
    with partial.open("a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        for unit, rows in iter_runs(
            suite, base_seed, skip=set(done), backend=backend, workers=workers, address=address
        ):
            writer.writerows(_journal_row(r) for r in rows)
            f.flush()
            os.fsync(f.fileno())
            done[unit] = rows
            if on_unit is not None:
                on_unit(unit)
    return order_rows(suite, base_seed, done), time.perf_counter() - start, resumed


def finish(out: Path) -> None:
    """Remove the journal once the final results are written."""
    for name in (PARTIAL, SUITE_FILE):
        (out / name).unlink(missing_ok=True)
