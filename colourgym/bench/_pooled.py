"""The pooled summary of a results table: each learner x strategy over every group at once.

A suite of many scenes, lights and oracles has a summary record per group (``colourgym
report`` tabulates them all). The pooled summary has one per learner x strategy: for each
seed, the mean curve over the groups (scenario x regime x test regime x oracle); then, over
the seeds, the mean and its 95 % percentile bootstrap interval at each checkpoint
(:func:`colourgym.bench._metrics.bootstrap_ci`), the mean ceiling, the answers to 95 % of the
ceiling (median over every run that got there, and the share that did) and the deficiency
against random on the paired seeds (:func:`colourgym.bench._metrics.deficiency_ci`).

``colourgym bench`` prints it and writes ``pooled.csv``, ``pooled.json`` and
``pooled-curves.png``; ``colourgym report`` prints it and puts it in ``report.md``.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from colourgym.bench._metrics import (
    PAIR_COLUMNS,
    RunTable,
    _put,
    answers_to_fraction_of_ceiling,
    bootstrap_ci,
    default_checkpoints,
    deficiency_ci,
    runs_of,
)

#: The strategy deficiencies are measured against.
BASELINE = "random"


def pooled_curves(
    rows: Iterable[dict], metric: str = "accuracy"
) -> dict[tuple[str, str], tuple[list, np.ndarray]]:
    """``{(learner, strategy): (seeds, by_seed)}``: each seed's mean curve over the groups.

    ``by_seed`` is ``(n_seeds, budget)`` on the answer counts 1..budget, row ``i`` seed
    ``seeds[i]``'s mean over the groups that ran it.
    """
    per: dict[tuple, dict] = {}
    for run in runs_of(rows):
        k = (run.key.get("learner"), run.key.get("strategy"))
        per.setdefault(k, {}).setdefault(run.key.get("seed"), []).append(run)
    out: dict = {}
    for k, by in per.items():
        budget = max(r.budget for rs in by.values() for r in rs)
        grid = np.arange(1, budget + 1)
        seeds = sorted(by, key=lambda s: (isinstance(s, str), s))
        curves = np.vstack([
            np.mean([r.on_grid(metric, grid) for r in by[s]], axis=0) for s in seeds
        ])  # fmt: skip
        out[k] = (seeds, curves)
    return out


def pooled_summary(
    rows: Iterable[dict],
    checkpoints: Sequence[int] | None = None,
    *,
    ceiling_fraction: float = 0.95,
    n_boot: int = 2000,
    seed: int = 0,
) -> list[dict]:
    """One record per learner x strategy, pooled over the groups (see the module's text).

    Parameters
    ----------
    rows
        A results table, one row per run x answer.
    checkpoints
        Answer counts to report accuracy at (default: 5, 10, 20, ... and the budget).
    ceiling_fraction
        The share of the ceiling whose answers-to-reach is reported.
    n_boot, seed
        Bootstrap resamples and their seed.

    Returns
    -------
    list of dict
        ``learner``, ``strategy``, ``groups``, ``seeds``, ``runs``, ``budget``,
        ``accuracy_at_<c>`` (with ``_lo`` and ``_hi``), ``ceiling`` (with its interval),
        ``answers_to_ceiling`` (``None`` if no run got there), ``reached_ceiling`` (the share
        of runs that did), ``ceiling_fraction``, ``deficiency`` (with its interval; ``None``
        for the baseline and where it did not run).
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # small bootstrap products: one BLAS thread is faster
        return _pooled_summary(rows, checkpoints, ceiling_fraction, n_boot, seed)


def _pooled_summary(rows, checkpoints, ceiling_fraction, n_boot, seed) -> list[dict]:
    if not isinstance(rows, RunTable):  # read once: the runs, then the curves from them
        rows = RunTable(rows)
    runs = runs_of(rows)
    curves = pooled_curves(rows)
    info: dict[tuple, dict] = {}
    for run in runs:
        k = (run.key.get("learner"), run.key.get("strategy"))
        seen = info.setdefault(k, {"groups": set(), "ceil": {}, "hit": []})
        seen["groups"].add(tuple(run.key.get(c) for c in PAIR_COLUMNS))
        seen["ceil"].setdefault(run.key.get("seed"), []).append(run.values["ceiling"])
        seen["hit"].append(answers_to_fraction_of_ceiling(
            run.n_answers, run.curves["accuracy"], run.values["ceiling"], ceiling_fraction
        ))  # fmt: skip
    out = []
    for (learner, strategy), (seeds, by_seed) in curves.items():
        rec_in = info[(learner, strategy)]
        budget = by_seed.shape[1]
        cps = [c for c in (checkpoints or default_checkpoints(budget)) if c <= budget]
        rec: dict = {
            "learner": learner, "strategy": strategy, "groups": len(rec_in["groups"]),
            "seeds": len(seeds), "runs": len(rec_in["hit"]), "budget": budget,
        }  # fmt: skip
        for c in cps:
            _put(rec, f"accuracy_at_{c}", bootstrap_ci(by_seed[:, c - 1], n_boot=n_boot,
                                                       seed=seed))  # fmt: skip
        ceil = np.array([np.mean(rec_in["ceil"][s]) for s in seeds])
        if np.isnan(ceil).all():
            _put(rec, "ceiling", (np.nan, np.nan, np.nan))
        else:
            _put(rec, "ceiling", bootstrap_ci(ceil[~np.isnan(ceil)], n_boot=n_boot, seed=seed))
        hits = np.array(rec_in["hit"], dtype=float)
        got = hits[~np.isnan(hits)]
        rec["answers_to_ceiling"] = float(np.median(got)) if len(got) else None
        rec["reached_ceiling"] = len(got) / len(hits) if len(hits) and not np.isnan(
            ceil
        ).all() else None  # fmt: skip
        rec["ceiling_fraction"] = ceiling_fraction
        base = curves.get((learner, BASELINE))
        if strategy == BASELINE or base is None:
            _put(rec, "deficiency", (np.nan, np.nan, np.nan))
        else:
            common = [s for s in seeds if s in set(base[0])]
            a = by_seed[[seeds.index(s) for s in common]]
            b = base[1][[base[0].index(s) for s in common]]
            width = min(a.shape[1], b.shape[1])
            _put(rec, "deficiency", deficiency_ci(a[:, :width], b[:, :width], n_boot=n_boot,
                                                  seed=seed))  # fmt: skip
        out.append(rec)
    return out


def _checkpoints(records: list[dict]) -> list[int]:
    return sorted(
        {int(k[len("accuracy_at_") :]) for rec in records for k in rec
         if k.startswith("accuracy_at_") and k[len("accuracy_at_") :].isdigit()}
    )  # fmt: skip


def _ci(rec: dict, name: str, spec: str = ".3f") -> str:
    v = rec.get(name)
    if v is None:
        return "n/a"
    lo, hi = rec.get(f"{name}_lo"), rec.get(f"{name}_hi")
    if lo is None or hi is None or lo == hi:
        return format(v, spec)
    return f"{v:{spec}} [{lo:{spec}}, {hi:{spec}}]"


def _cells(records: list[dict]) -> tuple[list[str], list[list[str]]]:
    cps = _checkpoints(records)
    frac = records[0]["ceiling_fraction"] if records else 0.95
    head = ["learner", "strategy", *[f"acc@{c}" for c in cps], "ceiling",
            f"answers to {100 * frac:g} % of ceiling", "runs reaching",
            f"deficiency vs {BASELINE}"]  # fmt: skip
    body = []
    for rec in records:
        to = rec["answers_to_ceiling"]
        share = rec["reached_ceiling"]
        if rec["strategy"] == BASELINE:
            deficiency = "1 (itself)"
        else:
            deficiency = _ci(rec, "deficiency", ".2f")
        body.append([
            str(rec["learner"]), str(rec["strategy"]),
            *[_ci(rec, f"accuracy_at_{c}") for c in cps], _ci(rec, "ceiling"),
            "-" if to is None else f"{to:g}", "n/a" if share is None else f"{share:.0%}",
            deficiency,
        ])  # fmt: skip
    return head, body


def _scope(records: list[dict]) -> str:
    if not records:
        return "no runs"
    groups = max(r["groups"] for r in records)
    seeds = max(r["seeds"] for r in records)
    return (
        f"pooled over {groups} group{'s' if groups != 1 else ''} (scene x light x oracle): "
        f"each seed's mean curve over them, then the mean over {seeds} seed"
        f"{'s' if seeds != 1 else ''} with a 95 % bootstrap interval"
    )


def format_pooled(records: list[dict]) -> str:
    """The pooled summary as a plain-text table, with a line saying what it pools."""
    head, body = _cells(records)
    lines = [head, *body]
    widths = [max(len(r[i]) for r in lines) for i in range(len(head))]
    text = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in lines]
    text.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join([f"Learners x strategies {_scope(records)}:", *text])


def pooled_markdown(records: list[dict]) -> str:
    """The pooled summary as a Markdown table, with a line saying what it pools."""
    head, body = _cells(records)
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in body]
    return "\n".join([f"Learners x strategies {_scope(records)}:", "", *lines])


def write_pooled(
    out: str | Path,
    rows: list[dict],
    records: list[dict] | None = None,
    *,
    stem: str = "pooled",
    checkpoints: Sequence[int] | None = None,
) -> dict[str, Path]:
    """Write ``<stem>.json``, ``<stem>.csv`` and ``<stem>-curves.png``; return their paths."""
    from colourgym.bench._figures import plot_pooled_curves
    from colourgym.bench._results import summary_to_csv

    out = Path(out)
    records = pooled_summary(rows, checkpoints) if records is None else records
    paths = {
        "pooled": out / f"{stem}.json",
        "pooled_csv": out / f"{stem}.csv",
        "pooled_png": out / f"{stem}-curves.png",
    }
    paths["pooled"].write_text(json.dumps(records, indent=2) + "\n")
    paths["pooled_csv"].write_text(summary_to_csv(records))
    plot_pooled_curves(pooled_curves(rows), paths["pooled_png"])
    return paths
