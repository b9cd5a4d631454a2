"""The bench as a library call: run a suite, journaled and resumable, and write its outputs.

``colourgym bench`` is :func:`suite_from`, :func:`run` and :func:`format_run` with a parser
in front.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from colourgym.bench._runner import Unit
from colourgym.bench._suites import Suite
from colourgym.utils._errors import ColourGymError

#: The largest base seed (numpy's SeedSequence takes any non-negative int; a seed is 63 bits).
MAX_SEED = 2**63 - 1

log = logging.getLogger("colourgym.bench")


@dataclass(frozen=True)
class BenchResult:
    """What :func:`run` ran and wrote.

    Attributes
    ----------
    suite, base_seed
        What ran.
    rows
        Every run's rows (one per answer), in the suite's order whatever the workers.
    summary
        :func:`~colourgym.bench.summarise`'s records: one per group, learner and strategy.
    pooled
        :func:`~colourgym.bench.pooled_summary`'s records: learners x strategies pooled.
    wall_time
        Seconds the runs took (those read back from a journal take none).
    resumed
        Runs read back from ``out``'s journal instead of run.
    workers, backend
        Where they ran (``workers`` after capping at the number of units).
    files
        The outputs written, by kind (empty without ``out``).
    manifest
        The run's manifest (versions, seeds, suite, execution).
    """

    suite: Suite
    base_seed: int
    rows: list
    summary: list[dict]
    pooled: list[dict]
    wall_time: float
    resumed: int
    workers: int
    backend: str
    files: dict[str, Path] = field(default_factory=dict)
    manifest: dict = field(default_factory=dict)


def check_run(suite: Suite, base_seed: int, *, out=None, resume: bool = False,
              backend: str = "local", workers: int | None = 1,
              address: str | None = None) -> tuple[int, str | None]:  # fmt: skip
    """Check :func:`run`'s arguments before any work.

    Returns
    -------
    workers : int
        The workers it will use: those asked for, capped at the suite's units.
    note : str or None
        A line saying they were capped, if they were.
    """
    from colourgym.bench._execute import check_backend, resolve_workers

    check_backend(backend, address)
    if not isinstance(suite, Suite):
        raise ColourGymError(
            f"expected a Suite (make_suite, load_suite), got {type(suite).__name__}"
        )
    if isinstance(base_seed, bool) or not isinstance(base_seed, int) or base_seed < 0:
        raise ColourGymError(f"the base seed must be an int >= 0, got {base_seed!r}")
    if base_seed + suite.n_seeds - 1 > MAX_SEED:
        raise ColourGymError(
            f"--seed {base_seed} + {suite.n_seeds} seeds passes {MAX_SEED}, the largest seed; "
            f"give --seed (base_seed) at most {MAX_SEED - suite.n_seeds + 1}"
        )
    if resume and out is None:
        raise ColourGymError("--resume continues the run in --out DIR; give --out (out=)")
    if address is not None and workers:
        raise ColourGymError(
            "--workers sizes a local cluster; a cluster at --address has its own workers: "
            "drop one of them"
        )
    n_units = len(suite.cells()) * suite.n_seeds
    n, note = resolve_workers(workers), None
    if n > n_units:
        if workers:
            note = (f"--workers {workers} capped at {n_units}, the number of units "
                    "(seeds x cells) the suite has")  # fmt: skip
        n = n_units
    return n, note


def run(
    suite: Suite,
    base_seed: int = 0,
    *,
    out: str | Path | None = None,
    resume: bool = False,
    backend: str = "local",
    workers: int | None = 1,
    address: str | None = None,
    on_start: Callable[[int], None] | None = None,
    on_unit: Callable[[Unit], None] | None = None,
    on_note: Callable[[str], None] | None = None,
) -> BenchResult:
    """Run ``suite``; with ``out``, journal each finished unit there and write the outputs.

    Parameters
    ----------
    suite
        The suite (:func:`~colourgym.bench.make_suite`, :func:`~colourgym.bench.load_suite`).
    base_seed
        The first seed; seed ``i`` of the suite is ``base_seed + i``.
    out
        A results folder: each finished unit is appended to its journal as it ends, and at the
        end the tidy table, the summaries, the figures and the manifest are written there
        (one writer at a time: a second bench on the folder is refused). ``None`` writes
        nothing.
    resume
        Continue the unfinished run in ``out`` (the same suite and base seed), running only
        the units its journal lacks; the outputs are those of an uninterrupted run.
    backend, workers, address
        Where the units run: ``"local"`` processes on this machine (``workers``; ``0`` for
        one per core), ``"dask"`` or ``"ray"`` (a local cluster of ``workers``, or the
        cluster at ``address``).
    on_start, on_unit, on_note
        Called with the number of units read back before any runs, with each unit as it
        finishes, and with one line of note (workers capped at the suite's units, a resumed
        journal's damaged units); without ``on_note`` notes go to the ``colourgym.bench``
        logger.

    Returns
    -------
    BenchResult
        The rows, summaries, files and timing.
    """
    from colourgym.bench._metrics import RunTable
    from colourgym.bench._pooled import pooled_summary, write_pooled
    from colourgym.bench._results import manifest, summarise, write_results
    from colourgym.bench._runner import run_suite

    n, capped = check_run(suite, base_seed, out=out, resume=resume, backend=backend,
                          workers=workers, address=address)  # fmt: skip
    if out is not None:
        from colourgym.utils._files import check_out

        out = check_out(out)  # made now, and writable, or one line before any work
    if capped is not None:
        (on_note or log.warning)(capped)
    resumed, files = 0, {}
    with contextlib.ExitStack() as stack:
        if out is not None:
            from colourgym.bench._journal import folder_lock, run_suite_resumable

            # One writer per folder, from the journal's first line to the last output.
            stack.enter_context(folder_lock(out))
            rows, wall, resumed = run_suite_resumable(
                suite, base_seed, out, resume=resume, on_unit=on_unit, on_start=on_start,
                on_note=on_note, backend=backend, workers=n, address=address,
            )  # fmt: skip
        else:
            if on_start is not None:
                on_start(0)
            rows, wall = run_suite(suite, base_seed, on_unit=on_unit, backend=backend,
                                   workers=n, address=address)  # fmt: skip
        rows = RunTable(rows)  # split into runs once for the summaries and figures
        summary = summarise(rows, suite)
        pooled = pooled_summary(rows, suite.checkpoints)
        execution = {"backend": backend, "workers": n, "address": address}
        extra = {"execution": execution, **({"resumed_runs": resumed} if resumed else {})}
        meta = manifest(suite, base_seed, wall, extra)
        if out is not None:
            from colourgym.bench._journal import finish

            files = write_results(out, rows, suite, summary, meta)
            files.update(write_pooled(out, rows, pooled))
            finish(out)
    return BenchResult(suite, base_seed, rows, summary, pooled, wall, resumed, n, backend,
                       files, meta)  # fmt: skip


def suite_from(suite: str | Path, /, *, budget: int | None = None, **overrides: Any) -> Suite:
    """A suite by name or from a TOML file, with fields replaced: the bench's options.

    Parameters
    ----------
    suite
        A registered suite's name (:func:`~colourgym.bench.make_suite`) or a suite file
        (:func:`~colourgym.bench.load_suite`): a name ending in ``.toml``, or a file.
    budget
        Answers per run; the suite's checkpoints past it are dropped (the budget is the only
        one if none is left).
    **overrides
        Suite fields (``scenarios``, ``regimes``, ``oracles``, ``learners``, ``strategies``,
        ``n_seeds``, ``obs_mode``...); those given as ``None`` keep the suite's value.
    """
    from colourgym.bench._suites import load_suite, make_suite, replace_fields

    fields = {k: v for k, v in overrides.items() if v is not None}
    name = str(suite)
    if name.endswith(".toml") or Path(name).is_file():
        out = load_suite(name, **fields)
    else:
        out = make_suite(name, **fields)
    if budget is not None:
        kept = tuple(c for c in out.checkpoints if c <= budget) or (budget,)
        out = replace_fields(out, budget=budget, checkpoints=kept)
    return out


def run_record(result: BenchResult) -> dict[str, Any]:
    """What ``colourgym bench --json`` prints: the run's timing, summaries and files written."""
    return {
        "suite": result.suite.name, "base_seed": result.base_seed,
        "wall_time_s": round(result.wall_time, 3), "runs": result.suite.n_runs,
        "summary": result.summary, "pooled": result.pooled,
        "files": {k: str(v) for k, v in result.files.items()},
    }  # fmt: skip


#: The most lines of the table by group :func:`format_run` shows when it is also in a file.
MAX_TABLE_LINES = 48


def _count(n: int, stem: str) -> str:
    if stem.endswith("g"):
        return f"{n} {stem}{'y' if n == 1 else 'ies'}"
    return f"{n} {stem}{'' if n == 1 else 's'}"


def format_run(result: BenchResult, out: str | Path | None = None) -> str:
    """What ``colourgym bench`` prints after a run, as text.

    A headline (the suite's grid, seeds, budget and runs), the table by group (or, when it
    has more than :data:`MAX_TABLE_LINES` lines and was written to ``out``, where to find
    it), the learners x strategies table pooled over the groups if there are several, the
    wall time and where the runs went, and a ``wrote PATH`` line for each file written.

    Parameters
    ----------
    result
        :func:`run`'s result.
    out
        The results folder it was given, if any, as the lines name it.
    """
    from colourgym.bench._metrics import PAIR_COLUMNS
    from colourgym.bench._pooled import format_pooled
    from colourgym.bench._results import format_table

    suite, summary = result.suite, result.summary
    cells = suite.cells()
    regimes = sorted({c.regime for c in cells})
    tests = sorted({c.test_regime for c in cells})
    light = ", ".join(regimes) + (f" (scored under {', '.join(tests)})" if tests != regimes
                                  else "")  # fmt: skip
    lines = [
        f"{suite.name} suite on {suite.scenario} in {light}, answered by {suite.oracle}: "
        f"{_count(len(suite.learners), 'learner')} x "
        f"{_count(len(suite.strategies), 'strateg')} x {_count(suite.n_seeds, 'seed')} "
        f"(base seed {result.base_seed}), {_count(suite.budget, 'answer')} each, "
        f"{suite.n_test} held-out objects: {_count(suite.n_runs, 'run')}"
    ]
    groups = len({tuple(rec[f] for f in PAIR_COLUMNS) for rec in summary})
    if len(summary) <= MAX_TABLE_LINES or out is None:
        lines.append(format_table(summary, suite))
    else:
        folder = Path(out)
        lines.append(f"the table by group has {len(summary)} lines: see "
                     f"{folder / 'summary.csv'} or `colourgym report {folder}`")  # fmt: skip
    if groups > 1:
        lines += ["", format_pooled(result.pooled)]
    lines.append(f"wall time {result.wall_time:.1f} s ({result.backend}, "
                 f"{_count(result.workers, 'worker')})")  # fmt: skip
    lines += [f"wrote {path}" for path in result.files.values()]
    return "\n".join(lines)
