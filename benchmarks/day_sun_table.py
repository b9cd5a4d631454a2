"""The day-sun suite's table and figure (docs/experiments/day.md): k-NN that knows the sun.

    colourgym bench --suite day-sun --workers 2 --out results-day-sun
    colourgym bench --suite day-sun-metering --workers 2 --out results-day-sun-metering
    python benchmarks/day_sun_table.py results-day-sun [results-day-sun-metering]
        [--figure docs/day-sun.png]

From the suite's ``curves.csv``, for one strategy (default margin), by scenario and regime and
for each pipeline: its accuracy before any answer and after 20, the points it loses to noon
after 20 (paired by seed: the same pre-training draw and answer order, other scenes; 95 %
bootstrap interval) and its start as a share of its ceiling; then the targets of the day
(sunset within 5 points of noon, golden hour, overcast and haze within 3, after 20 answers;
the start at least 90 % of the ceiling in every daylight regime), pipeline by pipeline; the
same for the metering camera's suite when given, and the figure with a row for each camera.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from day_table import _load, _order, figure, noon_gaps, pretrained_cells, pretrained_head

#: The regimes the targets name, and the points each may lose to noon after 20 answers.
TARGETS = {"sunset": 5.0, "golden-hour": 3.0, "overcast": 3.0, "haze": 3.0}
#: The share of its ceiling a pre-trained pipeline starts at, at least, in every regime.
START = 0.9


def sun_table(table: dict, budget: int = 20) -> list[str]:
    """Each pipeline's start, accuracy after ``budget``, points lost to noon, start / ceiling."""
    keys = list(table)
    learners = _order(keys, 2)
    lines = pretrained_head(learners, budget)
    for s in _order(keys, 0):
        for g in _order(keys, 1):
            cells = [
                c for learner in learners for c in pretrained_cells(table, s, g, learner, budget)
            ]
            lines.append(f"| {s} | {g} | " + " | ".join(cells) + " |")
    return lines


def targets(table: dict, budget: int = 20) -> list[str]:
    """The day's targets, pipeline by pipeline: each regime's mean loss to noon, met or not."""
    keys = list(table)
    scenarios, regimes = _order(keys, 0), _order(keys, 1)
    lines = []
    for learner in _order(keys, 2):
        missed, worst = [], 1.0
        for s in scenarios:
            for g, bound in TARGETS.items():
                if g in regimes:
                    gap = float(np.mean(noon_gaps(table, s, g, learner, budget)))
                    if gap < -bound:
                        missed.append(f"{s} {g} {gap:+.1f} (within {bound:g})")
            for g in regimes:
                vals = table[(s, g, learner)].values()
                share = np.mean([r.values["accuracy_before"] / r.values["ceiling"] for r in vals])
                worst = min(worst, float(share))
        met = "every loss target met" if not missed else "missed: " + "; ".join(missed)
        verdict = "met" if worst >= START else "missed"
        start = f"start at least {worst:.2f} of the ceiling ({verdict})"
        lines.append(f"- {learner}: {met}; {start}")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="results of the day-sun suite (several folders of the "
                    "same seeds comma-separated)")  # fmt: skip
    ap.add_argument("metering", nargs="?", help="results of day-sun-metering (the same way)")
    ap.add_argument("--strategy", default="margin")
    ap.add_argument("--figure", type=Path, help="write the figure here (PNG)")
    args = ap.parse_args(argv)
    tables = {"fixed 5500 K": _load(args.results, args.strategy)}
    if args.metering is not None:
        tables["metering"] = _load(args.metering, args.strategy)
    for camera, table in tables.items():
        print(f"{camera}:\n")
        print("\n".join(sun_table(table)), end="\n\n")
        print("\n".join(targets(table)), end="\n\n")
    if args.figure is not None:
        figure(tables, args.figure, ylim=(0.8, 1.0))  # where they differ
        print(f"\nwrote {args.figure}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
