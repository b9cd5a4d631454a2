"""The day suites' tables and figure (docs/experiments/day.md): pipelines, noon to blue hour.

    colourgym bench --suite day --workers 2 --out results-day
    colourgym bench --suite day-metering --workers 2 --out results-day-metering
    python benchmarks/day_table.py results-day results-day-metering [--figure docs/day.png]

From each suite's ``curves.csv`` (one row per run and answer), by scenario and regime, for
one strategy (``--strategy``, default margin): the day page's compact table (:func:`compact_table`),
then

1. mean held-out accuracy of each pipeline before any answer (pre-trained ones) and after 5,
   10 and 20 answers, with the 95 % percentile-bootstrap interval over the seeds;
2. the gap of each regime to noon after 20 answers, with the interval of the paired
   difference over seeds (seed ``i`` of a regime paired with seed ``i`` at noon: the same
   pre-training draw and answer order, other scenes), and the answers each pipeline needs to
   reach 95 % of its own ceiling (median over seeds; ">20" where half never do);
3. the pre-trained pipelines' accuracy before any answer as a share of their ceiling;

and, where the fixed camera's results hold them, the prior on the light the learned estimator
finds (:data:`LEARNED`, :func:`learned_table`).

The figure: accuracy after 20 answers against the regime, one panel per scenario and camera.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from colourgym.bench._metrics import (
    accuracy_at,
    answers_to_fraction_of_ceiling,
    bootstrap_ci,
    censored_median,
    runs_of,
)
from colourgym.bench._report import load_results
from colourgym.utils._figure import subplots

#: Answer counts reported (0: before any answer, for pre-trained learners).
CHECKPOINTS = (0, 5, 10, 20)


#: The pipeline that gives the pre-trained learner the frame's light as well, reported beside
#: the plain prior where the results hold it.
LIGHT = "prior@grey-world+lab+light"


def _load(folders: str | Path, strategy: str) -> dict:
    """Runs of one camera's results, from one folder or several (comma-separated).

    Several folders: suites of the same seeds run with other learners (``--learners``):
    their runs are paired with the others' by seed, as one suite's are.
    """
    runs = []
    for folder in str(folders).split(","):
        rows, _ = load_results(Path(folder))
        runs += [r for r in runs_of(rows) if r.key["strategy"] == strategy]
    out: dict = {}
    for r in runs:
        key = (r.key["scenario"], r.key["regime"], r.key["learner"])
        out.setdefault(key, {})[int(r.key["seed"])] = r
    return out


def _at(run, c: int) -> float:
    if c == 0:
        return run.values["accuracy_before"]
    return accuracy_at(run.n_answers, run.curves["accuracy"], c)


def _ci(values, spec=".3f") -> str:
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return "-"
    mean, lo, hi = bootstrap_ci(values, n_boot=2000, seed=0)
    return f"{mean:{spec}} [{lo:{spec}}, {hi:{spec}}]"


def _order(keys, i):
    return list(dict.fromkeys(k[i] for k in keys))


def accuracy_table(table: dict, camera: str) -> list[str]:
    keys = list(table)
    learners = _order(keys, 2)
    lines = [f"Accuracy by pipeline, {camera} (mean [95 % interval] over seeds):", ""]
    head = ["scenario", "regime", "pipeline", *[f"{c} answers" for c in CHECKPOINTS]]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in _order(keys, 0):
        for g in _order(keys, 1):
            for learner in learners:
                runs = table[(s, g, learner)].values()
                cells = [_ci([_at(r, c) for r in runs]) for c in CHECKPOINTS]
                lines.append(f"| {s} | {g} | {learner} | " + " | ".join(cells) + " |")
    return lines


def gap_table(tables: dict[str, dict], budget: int = 20) -> list[str]:
    cams = list(tables)
    first = tables[cams[0]]
    keys = list(first)
    learners = _order(keys, 2)
    lines = [
        f"Points lost to noon after {budget} answers (paired over seeds, [95 % interval]); "
        "answers to 95 % of the ceiling:",
        "",
    ]
    head = ["scenario", "regime", "pipeline", *[f"gap, {c}" for c in cams],
            *[f"to 95 % of ceiling, {c}" for c in cams]]  # fmt: skip
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in _order(keys, 0):
        for g in _order(keys, 1):
            for learner in learners:
                gaps, reach = [], []
                for cam in cams:
                    t = tables[cam]
                    if (s, g, learner) not in t:  # a pipeline this camera's suite does not run
                        gaps.append("-"), reach.append("-")
                        continue
                    here, noon = t[(s, g, learner)], t[(s, "noon", learner)]
                    seeds = sorted(set(here) & set(noon))
                    d = [100 * (_at(here[i], budget) - _at(noon[i], budget)) for i in seeds]
                    gaps.append("-" if g == "noon" else _ci(d, "+.1f"))
                    hits = np.array([
                        answers_to_fraction_of_ceiling(
                            r.n_answers, r.curves["accuracy"], r.values["ceiling"], 0.95
                        )
                        for r in here.values()
                    ])  # fmt: skip
                    med = censored_median(hits)
                    reach.append(f"{med:g}" if math.isfinite(med) else f">{budget}")
                lines.append(f"| {s} | {g} | {learner} | " + " | ".join(gaps + reach) + " |")
    return lines


def pretrained_table(tables: dict[str, dict]) -> list[str]:
    cams = list(tables)
    keys = list(tables[cams[0]])
    pre = [
        learner for learner in _order(keys, 2)
        if any(not math.isnan(r.values["accuracy_before"])
               for k, rs in tables[cams[0]].items() if k[2] == learner for r in rs.values())
    ]  # fmt: skip
    lines = ["Pre-trained, before any answer: accuracy as a share of the ceiling:", ""]
    head = ["scenario", "regime", *[f"{p}, {c}" for c in cams for p in pre]]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in _order(keys, 0):
        for g in _order(keys, 1):
            cells = []
            for cam in cams:
                for p in pre:
                    if (s, g, p) not in tables[cam]:
                        cells.append("-")
                        continue
                    runs = tables[cam][(s, g, p)].values()
                    cells.append(_ci([r.values["accuracy_before"] / r.values["ceiling"]
                                      for r in runs], ".2f"))  # fmt: skip
            lines.append(f"| {s} | {g} | " + " | ".join(cells) + " |")
    return lines


def compact_table(tables: dict[str, dict], budget: int = 20) -> list[str]:
    """The day page's table: the seed paper's k-NN, the best from scratch, the pre-trained one.

    For each camera: the paper's k-NN and k-NN on CIELAB after ``budget`` answers; the prior
    learner (pre-trained across the day) before any answer and after ``budget``, its points
    lost to noon (paired over seeds) and its start as a share of its ceiling; where the
    results hold it, the prior on the corrected colour and the light's (:data:`LIGHT`) after
    ``budget`` answers and its points lost to noon.
    """
    cams = list(tables)
    keys = list(tables[cams[0]])
    light = {c: any(k[2] == LIGHT for k in tables[c]) for c in cams}
    head = ["scenario", "regime"]
    for c in cams:
        head += [f"paper-knn +{budget}, {c}", f"knn@lab +{budget}", "prior +0", f"prior +{budget}",
                 "prior, to noon", "prior +0 / ceiling"]  # fmt: skip
        if light[c]:
            head += [f"prior+light +{budget}", "prior+light, to noon"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in _order(keys, 0):
        for g in _order(keys, 1):
            cells = []
            for c in cams:
                t = tables[c]
                mean = {
                    learner: float(np.mean([_at(r, budget) for r in t[(s, g, learner)].values()]))
                    for learner in ("paper-knn", "knn@lab", "prior")
                }
                prior = t[(s, g, "prior")]
                start = float(np.mean([r.values["accuracy_before"] for r in prior.values()]))
                share = float(np.mean([r.values["accuracy_before"] / r.values["ceiling"]
                                       for r in prior.values()]))  # fmt: skip
                noon = t[(s, "noon", "prior")]
                seeds = sorted(set(prior) & set(noon))
                gap = [100 * (_at(prior[i], budget) - _at(noon[i], budget)) for i in seeds]
                cells += [f"{mean['paper-knn']:.3f}", f"{mean['knn@lab']:.3f}", f"{start:.3f}",
                          f"{mean['prior']:.3f}", "-" if g == "noon" else _ci(gap, "+.1f"),
                          f"{share:.2f}"]  # fmt: skip
                if light[c]:
                    lit, lit_noon = t[(s, g, LIGHT)], t[(s, "noon", LIGHT)]
                    both = sorted(set(lit) & set(lit_noon))
                    lit_gap = [100 * (_at(lit[i], budget) - _at(lit_noon[i], budget)) for i in both]
                    lit_mean = float(np.mean([_at(r, budget) for r in lit.values()]))
                    cells += [f"{lit_mean:.3f}", "-" if g == "noon" else _ci(lit_gap, "+.1f")]
            lines.append(f"| {s} | {g} | " + " | ".join(cells) + " |")
    return lines


#: The pre-trained learner on the light the learned estimator finds, reported in a table of
#: its own where the results hold it.
LEARNED = ("prior@learned+lab", "prior@learned+lab+light")


def noon_gaps(table: dict, s: str, g: str, learner: str, budget: int = 20) -> list[float]:
    """Points ``learner`` loses to noon after ``budget`` answers in ``(s, g)``, seed by seed."""
    runs, noon = table[(s, g, learner)], table[(s, "noon", learner)]
    seeds = sorted(set(runs) & set(noon))
    return [100 * (_at(runs[i], budget) - _at(noon[i], budget)) for i in seeds]


def pretrained_cells(table: dict, s: str, g: str, learner: str, budget: int = 20) -> list[str]:
    """A pre-trained pipeline's cells: before any answer, after ``budget``, to noon, share."""
    vals = list(table[(s, g, learner)].values())
    start = [r.values["accuracy_before"] for r in vals]
    share = [r.values["accuracy_before"] / r.values["ceiling"] for r in vals]
    gap = "-" if g == "noon" else _ci(noon_gaps(table, s, g, learner, budget), "+.1f")
    return [f"{np.mean(start):.3f}", f"{np.mean([_at(r, budget) for r in vals]):.3f}", gap,
            f"{np.mean(share):.2f}"]  # fmt: skip


def pretrained_head(learners, budget: int = 20, first=("scenario", "regime")) -> list[str]:
    """The header of :func:`pretrained_cells` for each of ``learners``, after ``first``."""
    head = list(first)
    for learner in learners:
        head += [f"{learner} +0", f"+{budget}", "to noon", "+0 / ceiling"]
    return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]


def learned_table(table: dict, budget: int = 20) -> list[str]:
    """The pre-trained learner on the learned light: before any answer, after ``budget``,
    its points lost to noon and its start as a share of its ceiling, beside the plain prior's
    points lost.
    """
    keys = list(table)
    lines = pretrained_head(LEARNED, budget, ("scenario", "regime", "prior to noon"))
    for s in _order(keys, 0):
        for g in _order(keys, 1):
            gap = "-" if g == "noon" else _ci(noon_gaps(table, s, g, "prior", budget), "+.1f")
            cells = [gap]
            for learner in LEARNED:
                cells += pretrained_cells(table, s, g, learner, budget)
            lines.append(f"| {s} | {g} | " + " | ".join(cells) + " |")
    return lines


def figure(tables: dict[str, dict], path: Path, budget: int = 20, ylim=(0, 1)) -> None:

    cams = list(tables)
    keys = list(tables[cams[0]])
    scenarios, regimes = (_order(keys, i) for i in range(2))
    learners = _order([k for t in tables.values() for k in t], 2)  # every camera's
    fig, axes = subplots(len(cams), len(scenarios), figsize=(4.2 * len(scenarios),
                         3.2 * len(cams)), sharey=True, squeeze=False)  # fmt: skip
    x = np.arange(len(regimes))
    for i, cam in enumerate(cams):
        for j, s in enumerate(scenarios):
            ax = axes[i, j]
            for colour, learner in enumerate(learners):  # one colour a learner in every panel
                if (s, regimes[0], learner) not in tables[cam]:
                    continue
                means, los, his = [], [], []
                for g in regimes:
                    vals = [_at(r, budget) for r in tables[cam][(s, g, learner)].values()]
                    m, lo, hi = bootstrap_ci(vals, n_boot=1000, seed=0)
                    means.append(m), los.append(lo), his.append(hi)
                style = "--" if learner.startswith("prior") else "-"
                line = ax.plot(x, means, style, marker="o", ms=3, label=learner,
                               color=f"C{colour % 10}")[0]  # fmt: skip
                ax.fill_between(x, los, his, color=line.get_color(), alpha=0.12)
            ax.set_title(f"{s}, {cam}", fontsize=9)
            ax.set_xticks(x, regimes, rotation=60, fontsize=7)
            ax.set_ylim(*ylim)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel(f"accuracy after {budget} answers")
    for row in axes:  # each camera's own learners
        row[-1].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fixed", help="results of the day suite (fixed camera); several folders "
                    "of the same seeds comma-separated")  # fmt: skip
    ap.add_argument("metering", nargs="?", help="results of day-metering (the same way)")
    ap.add_argument("--strategy", default="margin")
    ap.add_argument("--figure", type=Path, help="write the figure here (PNG)")
    args = ap.parse_args(argv)
    tables = {"fixed 5500 K": _load(args.fixed, args.strategy)}
    if args.metering is not None:
        tables["metering"] = _load(args.metering, args.strategy)
    print("\n".join(compact_table(tables)), end="\n\n")
    fixed = tables["fixed 5500 K"]
    if all(any(k[2] == learner for k in fixed) for learner in LEARNED):
        print("The pre-trained learner on the learned light, fixed 5500 K camera:", end="\n\n")
        print("\n".join(learned_table(fixed)), end="\n\n")
    for cam, t in tables.items():
        print("\n".join(accuracy_table(t, cam)), end="\n\n")
    print("\n".join(gap_table(tables)), end="\n\n")
    print("\n".join(pretrained_table(tables)))
    if args.figure is not None:
        figure(tables, args.figure)
        print(f"\nwrote {args.figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
