"""The bench as a library call: run a suite, journaled and resumable, and write its outputs.

``colourgym bench`` is this function with a parser in front and a table printed after it.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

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
