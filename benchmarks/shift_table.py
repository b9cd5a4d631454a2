"""The lighting-shift table (docs/experiments/shift.md) from the shift and shift-awb suites.

    colourgym bench --suite shift --workers 2 --out results-shift
    colourgym bench --suite shift-awb --workers 2 --out results-shift-awb
    python benchmarks/shift_table.py results-shift results-shift-awb

Mean held-out accuracy after the budget's answers, for each scenario, test regime and
learner, on the fixed camera and on the grey-world one; in brackets the change from noon in
points.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path


def _read(folder: Path) -> dict:
    with open(folder / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    budget = rows[0]["budget"]
    return {(r["scenario"], r["test_regime"], r["learner"]): float(r[f"accuracy_at_{budget}"])
            for r in rows}  # fmt: skip


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    fixed, awb = (_read(Path(a)) for a in argv[:2])
    learners = sorted({k[2] for k in fixed}, key=lambda n: (n != "paper-knn", n))
    cols = [(fixed, learner) for learner in learners] + [(awb, learner) for learner in learners]
    names = [f"{n}, fixed 5500 K" for n in learners] + [f"{n}, grey world" for n in learners]
    print("| scenario | scored under | " + " | ".join(names) + " |")
    print("|---|---|" + "---|" * len(names))
    scenarios = list(dict.fromkeys(k[0] for k in fixed))
    regimes = list(dict.fromkeys(k[1] for k in fixed))
    regimes = ["noon"] + [r for r in regimes if r != "noon"]
    for s in scenarios:
        for r in regimes:
            cells = []
            for table, learner in cols:
                v = table[(s, r, learner)]
                if r == "noon":
                    cells.append(f"{v:.3f}")
                else:
                    cells.append(f"{v:.3f} ({100 * (v - table[(s, 'noon', learner)]):+.1f})")
            print(f"| {s} | {r} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
