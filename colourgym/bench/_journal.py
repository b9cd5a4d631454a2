"""Results written as runs finish, so that an interrupted suite resumes with nothing lost.

Each finished unit's rows (one seed in one cell: every oracle x learner x strategy of it) are
appended to ``journal.jsonl`` in the output folder as one line, ``<sha256> <json>``, and
flushed and synced to disk before the unit counts as done, whatever backend ran it;
``suite.json`` beside it records the suite, the base seed and the versions. Resuming reads the
finished units back: a line that was cut off, edited or damaged (its hash does not match), or
whose values are out of their ranges, is reported in one line and its unit run again. The rest
run, and the table comes back in the suite's order: what an uninterrupted run returns.

One process writes to a folder at a time: :func:`folder_lock` holds an advisory lock
(``fcntl.flock``) on ``.colourgym.lock`` there, and a second process is refused with the PID
of the first.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from colourgym.bench._runner import (
    COLUMNS,
    FLOAT_COLUMNS,
    INT_COLUMNS,
    LIGHT_COLUMNS,
    LIGHT_FLOAT_COLUMNS,
    Unit,
    iter_runs,
    order_rows,
    unit_keys,
    units,
)
from colourgym.bench._suites import Suite
from colourgym.utils._errors import ColourGymError, ColourGymRuntimeError
from colourgym.utils._files import write_atomic

PARTIAL = "journal.jsonl"
SUITE_FILE = "suite.json"
LOCK_FILE = ".colourgym.lock"

#: Columns whose values are fractions (NaN only where :data:`NAN_COLUMNS` allows).
FRACTION_COLUMNS = frozenset(
    {
        "accuracy",
        "accuracy_answers",
        "balanced_accuracy",
        "ceiling",
        "accuracy_before",
        "person_agreement",
    }  # fmt: skip
)
#: Columns that are NaN when the data have no value for them (no answers for the test set).
NAN_COLUMNS = frozenset({"accuracy_answers"})
#: Number columns that may be empty: ``accuracy_before`` of a learner with no pre-training.
NONE_COLUMNS = frozenset({"accuracy_before"})


def _identity(suite: Suite, base_seed: int) -> dict:
    from colourgym.bench._results import versions

    return {"suite": suite.to_dict(), "base_seed": base_seed, "versions": versions()}


def encode_unit(unit: Unit, rows: list[dict]) -> str:
    """One journal line for ``unit``: the hash of its JSON, a space, the JSON, a newline."""
    body = json.dumps(
        {"unit": list(unit), "rows": [[r[c] for c in COLUMNS] for r in rows]},
        separators=(",", ":"),
    )
    return f"{hashlib.sha256(body.encode()).hexdigest()} {body}\n"


def _check_row(row: dict, unit: Unit, budget: int) -> str | None:
    for c in INT_COLUMNS:
        if type(row[c]) is not int:
            return f"{c} {row[c]!r} is not an integer"
    for c in FLOAT_COLUMNS:
        v = row[c]
        if v is None and c in NONE_COLUMNS:
            continue
        if type(v) is not float and type(v) is not int:
            return f"{c} {v!r} is not a number"
        if math.isnan(v):
            if c not in NAN_COLUMNS:
                return f"{c} is NaN"
        elif math.isinf(v) or v < 0 or (c in FRACTION_COLUMNS and v > 1):
            valid = "0..1" if c in FRACTION_COLUMNS else ">= 0"
            return f"{c} {v!r} is outside {valid}"
    for c in LIGHT_COLUMNS:
        v = row[c]
        if v is None:
            continue
        if c not in LIGHT_FLOAT_COLUMNS:
            if type(v) is not str:
                return f"{c} {v!r} is not a string"
        elif type(v) is not float and type(v) is not int:
            return f"{c} {v!r} is not a number"
        elif not math.isfinite(v):
            return f"{c} {v!r} is not finite"
    if row["seed"] != unit.seed:
        return f"seed {row['seed']} is not the unit's {unit.seed}"
    if not 1 <= row["n_answers"] <= budget:
        return f"n_answers {row['n_answers']} is outside 1..{budget}"
    if not 1 <= row["classes_discovered"] <= row["n_answers"]:
        return f"classes_discovered {row['classes_discovered']} is outside 1..n_answers"
    return None


def decode_unit(line: str, suite: Suite, base_seed: int) -> tuple[Unit, list[dict]]:
    """The unit and rows of one journal line; :class:`ValueError` saying why if it is bad."""
    digest, sep, body = line.rstrip("\n").partition(" ")
    if not line.endswith("\n") or not sep:
        raise ValueError("the line was cut off")
    if hashlib.sha256(body.encode()).hexdigest() != digest:
        raise ValueError("its checksum does not match (cut off, edited or damaged)")
    data = json.loads(body)
    unit = Unit(*data["unit"])
    if unit not in set(units(suite, base_seed)):
        raise ValueError(f"{tuple(unit)} is not a unit of this suite")
    rows = [dict(zip(COLUMNS, values, strict=True)) for values in data["rows"]]
    for row in rows:
        why = _check_row(row, unit, suite.budget)
        if why:
            raise ValueError(why)
        if row["suite"] != suite.name:
            raise ValueError(f"suite {row['suite']!r} is not {suite.name!r}")
    want = [tuple(k) for k in unit_keys(suite, unit) for _ in range(suite.budget)]
    have = [
        (r["scenario"], r["regime"], r["test_regime"], r["oracle"], r["learner"],
         r["strategy"], r["seed"])
        for r in rows
    ]  # fmt: skip
    steps = list(range(1, suite.budget + 1))
    if have != want or [r["n_answers"] for r in rows] != steps * (len(rows) // suite.budget):
        raise ValueError("its rows are not the unit's runs")
    return unit, rows


def read_journal(
    path: Path, suite: Suite, base_seed: int
) -> tuple[dict[Unit, list[dict]], list[str]]:
    """Units of the journal at ``path`` that are whole and valid, and why the others are not."""
    done: dict[Unit, list[dict]] = {}
    bad: list[str] = []
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ColourGymError(f"cannot read the journal {str(path)!r}: {exc.strerror}") from None
    for i, raw in enumerate(data.splitlines(keepends=True), start=1):
        try:
            unit, rows = decode_unit(raw.decode("utf-8"), suite, base_seed)
        except (ValueError, TypeError, KeyError, IndexError, UnicodeDecodeError) as exc:
            why = "its checksum does not match" if isinstance(exc, UnicodeDecodeError) else exc
            bad.append(f"line {i}: {why}")
            continue
        if unit in done:
            bad.append(f"line {i}: unit {tuple(unit)} again")
            continue
        done[unit] = rows
    return done, bad


def _read_identity(path: Path, out: Path) -> dict:
    try:
        old = json.loads(path.read_text())
    except FileNotFoundError:
        return {}
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        why = getattr(exc, "strerror", None) or type(exc).__name__
        raise ColourGymError(
            f"{path} is damaged ({why}), so the run in {out} cannot be resumed: choose "
            "another --out"
        ) from None
    if not isinstance(old, dict):
        raise ColourGymError(
            f"{path} is not a suite record (a JSON object), so the run in {out} cannot be "
            "resumed: choose another --out"
        )
    return old


@contextlib.contextmanager
def folder_lock(out: Path) -> Iterator[None]:
    """Hold the advisory lock on the results folder ``out``; refuse if another process has it.

    Raises
    ------
    ColourGymError
        If another process holds it, naming that process's PID.
    """
    import fcntl

    out.mkdir(parents=True, exist_ok=True)
    path = out / LOCK_FILE
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
            raise ColourGymRuntimeError(
                f"{out} is in use by another colourgym process (PID {holder}); wait for it to "
                "finish or choose another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)  # releases the lock


def run_suite_resumable(
    suite: Suite,
    base_seed: int,
    out: Path,
    *,
    resume: bool = False,
    on_unit: Callable[[Unit], None] | None = None,
    on_start: Callable[[int], None] | None = None,
    on_note: Callable[[str], None] | None = None,
    backend: str = "local",
    workers: int | None = 1,
    address: str | None = None,
) -> tuple[list[dict], float, int]:
    """Run ``suite`` writing each finished unit to ``out``; continue a previous one if asked.

    ``on_start`` is called with the number of units read back, before any unit runs;
    ``on_unit`` with each unit run, as it finishes; ``on_note`` with one line about a resumed
    journal (units damaged and run again, or a run that was already finished).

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
        suite, seed or versions, or its record is damaged.
    """
    start = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    partial, ident_path = out / PARTIAL, out / SUITE_FILE
    ident = json.loads(json.dumps(_identity(suite, base_seed)))
    done: dict[Unit, list[dict]] = {}
    note = on_note or (lambda line: None)
    old = _read_identity(ident_path, out) if partial.exists() or resume else {}
    if partial.is_dir() or ident_path.is_dir():
        raise ColourGymError(
            f"{out} holds a folder named {PARTIAL} or {SUITE_FILE}: choose another --out"
        )
    fresh = not partial.exists() or (old.get("finished") and not resume)
    if not fresh:
        if not resume:
            raise ColourGymError(
                f"{out} holds an unfinished run ({PARTIAL}); pass --resume to continue it, "
                "or choose another --out"
            )
        if {k: old.get(k) for k in ("suite", "base_seed")} != {
            k: ident[k] for k in ("suite", "base_seed")
        }:
            raise ColourGymError(
                f"the unfinished run in {out} is of another suite or base seed; rerun it with "
                "the same options, or choose another --out"
            )
        if old.get("versions") != ident["versions"]:
            versions = old.get("versions")
            olds = versions if isinstance(versions, dict) else {}
            changed = sorted(
                k for k in set(olds) | set(ident["versions"])
                if olds.get(k) != ident["versions"].get(k)
            )  # fmt: skip
            raise ColourGymError(
                f"the unfinished run in {out} was made with other versions of "
                f"{', '.join(changed)}; its rows would not match new ones: choose another --out"
            )
        done, bad = read_journal(partial, suite, base_seed)
        if bad:
            more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
            note(
                f"{partial}: {len(bad)} damaged journal entr{'y' if len(bad) == 1 else 'ies'}"
                f", run again: {bad[0]}{more}"
            )
        n_units = len(suite.cells()) * suite.n_seeds
        if len(done) == n_units:
            note(
                f"the run in {out} is already finished ({n_units} units in its journal); "
                "writing its outputs from the journal, nothing is run again"
            )
        # Keep the whole units only, so that a damaged line cannot linger.
        if bad:
            write_atomic(partial, "".join(encode_unit(u, r) for u, r in done.items()))
        if old.get("finished"):
            write_atomic(ident_path, json.dumps(ident, indent=2) + "\n")
    else:
        write_atomic(ident_path, json.dumps(ident, indent=2) + "\n")
        write_atomic(partial, "")
    resumed = len(done) * suite.runs_per_unit
    if on_start is not None:
        on_start(len(done))
    with partial.open("a") as f:
        for unit, rows in iter_runs(
            suite, base_seed, skip=set(done), backend=backend, workers=workers, address=address
        ):
            f.write(encode_unit(unit, rows))
            f.flush()
            os.fsync(f.fileno())
            done[unit] = rows
            if on_unit is not None:
                on_unit(unit)
    return order_rows(suite, base_seed, done), time.perf_counter() - start, resumed


def finish(out: Path) -> None:
    """Mark the journal finished once the final results are written.

    The journal stays: ``--resume`` on the folder then rewrites the outputs from it.
    """
    path = out / SUITE_FILE
    ident = _read_identity(path, out)
    write_atomic(path, json.dumps({**ident, "finished": True}, indent=2) + "\n")
