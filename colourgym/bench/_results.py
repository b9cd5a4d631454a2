"""Summaries, tables, CSV files and plots of suite results."""

from __future__ import annotations

import csv
import io
import json
import math
import platform
from pathlib import Path

import numpy as np

from colourgym._version import __version__
from colourgym.bench._metrics import accuracy_at, answers_to_reach, normalised_auc
from colourgym.bench._runner import COLUMNS
from colourgym.bench._suites import Suite


def _curves(rows: list[dict]) -> dict[tuple[str, str], dict[int, tuple[np.ndarray, np.ndarray]]]:
    """Group rows into learning curves: (learner, strategy) -> seed -> (n_answers, accuracy)."""
    grouped: dict[tuple[str, str], dict[int, list]] = {}
    for r in rows:
        grouped.setdefault((r["learner"], r["strategy"]), {}).setdefault(r["seed"], []).append(
            (r["n_answers"], r["accuracy"])
        )
    out = {}
    for key, seeds in grouped.items():
        out[key] = {}
        for seed, pts in seeds.items():
            pts.sort()
            out[key][seed] = (np.array([p[0] for p in pts]), np.array([p[1] for p in pts]))
    return out


def summarise(rows: list[dict], suite: Suite) -> list[dict]:
    """One summary record per learner x strategy: accuracy at checkpoints, answers to target.

    ``answers_to_target`` is the median over the runs that reached the target; ``reached`` is
    how many of the runs did (the rest are censored at the budget).
    """
    out = []
    for (learner, strategy), seeds in _curves(rows).items():
        rec: dict = {"learner": learner, "strategy": strategy, "runs": len(seeds)}
        for c in suite.checkpoints:
            rec[f"accuracy_at_{c}"] = float(
                np.mean([accuracy_at(n, a, c) for n, a in seeds.values()])
            )
        hits = [answers_to_reach(n, a, suite.target) for n, a in seeds.values()]
        reached = [h for h in hits if not math.isnan(h)]
        rec["target"] = suite.target
        rec["answers_to_target"] = float(np.median(reached)) if reached else None
        rec["reached"] = len(reached)
        rec["auc"] = float(np.mean([normalised_auc(n, a) for n, a in seeds.values()]))
        out.append(rec)
    return out


def format_table(summary: list[dict], suite: Suite) -> str:
    """A plain-text table of :func:`summarise`'s records."""
    head = ["learner", "strategy"] + [f"acc@{c}" for c in suite.checkpoints]
    head += [f"answers to {suite.target:.0%}", "runs reaching"]
    lines = [head]
    for rec in summary:
        to = rec["answers_to_target"]
        lines.append(
            [rec["learner"], rec["strategy"]]
            + [f"{rec[f'accuracy_at_{c}']:.3f}" for c in suite.checkpoints]
            + [("-" if to is None else f"{to:g}"), f"{rec['reached']}/{rec['runs']}"]
        )
    widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
    text = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)) for row in lines]
    text.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(text)


def rows_to_csv(rows: list[dict]) -> str:
    """Rows as CSV text with fixed column order and number formatting (byte-stable)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(COLUMNS)
    for r in rows:
        writer.writerow([f"{r[c]:.6f}" if isinstance(r[c], float) else r[c] for c in COLUMNS])
    return buf.getvalue()


def plot_curves(rows: list[dict], suite: Suite, path: Path) -> None:
    """Learning curves (mean and range over seeds) of every learner x strategy, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=100)
    for (learner, strategy), seeds in sorted(_curves(rows).items()):
        n = next(iter(seeds.values()))[0]
        accs = np.vstack([a for _, a in seeds.values()])
        mean = accs.mean(axis=0)
        (line,) = ax.plot(n, mean, label=f"{learner} / {strategy}")
        ax.fill_between(n, accs.min(axis=0), accs.max(axis=0), color=line.get_color(), alpha=0.12)
    ax.axhline(suite.target, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("answers from the person")
    ax.set_ylabel("accuracy on held-out objects")
    ax.set_ylim(0, 1.02)
    ax.set_title(
        f"{suite.name} suite on {suite.scenario}: mean and range over {suite.n_seeds} seeds"
    )
    ax.legend(loc="lower right", fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def manifest(suite: Suite, base_seed: int, wall_time: float, extra: dict | None = None) -> dict:
    """What a result file needs to be reproduced: versions, seeds, the suite definition."""
    import sklearn

    versions = {
        "colourgym": __version__,
        "numpy": np.__version__,
        "scikit-learn": sklearn.__version__,
    }
    try:
        import colour

        versions["colour-science"] = colour.__version__
    except ImportError:  # pragma: no cover
        pass
    return {
        "suite": suite.to_dict(),
        "base_seed": base_seed,
        "seeds": [base_seed + i for i in range(suite.n_seeds)],
        "versions": versions,
        "python": platform.python_version(),
        "machine": platform.platform(),
        "wall_time_s": round(wall_time, 3),
        **(extra or {}),
    }


def write_results(out: Path, rows, suite: Suite, summary, meta: dict) -> dict[str, Path]:
    """Write ``curves.csv``, ``curves.png``, ``summary.json`` and ``manifest.json`` to ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "csv": out / "curves.csv",
        "png": out / "curves.png",
        "summary": out / "summary.json",
        "manifest": out / "manifest.json",
    }
    paths["csv"].write_text(rows_to_csv(rows))
    plot_curves(rows, suite, paths["png"])
    paths["summary"].write_text(json.dumps(summary, indent=2) + "\n")
    paths["manifest"].write_text(json.dumps(meta, indent=2) + "\n")
    return paths
