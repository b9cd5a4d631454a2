"""The README's view of the standard suite: one table and one figure over all its cells.

    colourgym bench --suite standard --workers 2 --out results-standard
    python benchmarks/standard_overview.py results-standard [--out docs]

The suite has 16 cell x oracle groups (4 scenes x noon and dusk x a person and a deuteranope)
of 12 learners x 2 strategies; the full per-group table is `colourgym report`'s. Here each
learner x strategy is pooled over the groups: for each of the 30 paired seeds, the mean curve
over the 16 groups, then the mean and a 95 % percentile bootstrap interval over the seeds
(colourgym.bench's metrics). Prints the Markdown table; writes `standard-curves.png`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from colourgym.bench._metrics import (
    answers_to_fraction_of_ceiling,
    bootstrap_ci,
    deficiency_ci,
    runs_of,
)
from colourgym.bench._report import load_results


def pooled(rows: list[dict]) -> dict[tuple[str, str], dict]:
    """(learner, strategy) -> seed x answers mean curves, ceilings, answers to 95 % ceiling."""
    out: dict[tuple[str, str], dict] = {}
    for run in runs_of(rows):
        k = run.key
        rec = out.setdefault((k["learner"], k["strategy"]), {"curves": {}, "ceil": {}, "hit": []})
        rec["curves"].setdefault(k["seed"], []).append(run.curves["accuracy"])
        rec["ceil"].setdefault(k["seed"], []).append(run.values["ceiling"])
        rec["hit"].append(answers_to_fraction_of_ceiling(
            run.n_answers, run.curves["accuracy"], run.values["ceiling"], 0.95))  # fmt: skip
    for rec in out.values():
        seeds = sorted(rec["curves"])
        rec["by_seed"] = np.stack([np.mean(rec["curves"][s], axis=0) for s in seeds])
        rec["ceiling"] = np.array([np.mean(rec["ceil"][s]) for s in seeds])
    return out


def table(data: dict, checkpoints=(5, 10, 20)) -> str:
    head = ["learner", "strategy"] + [f"acc@{c}" for c in checkpoints]
    head += ["ceiling", "answers to 95 % of ceiling", "runs reaching", "deficiency vs random"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for (learner, strategy), rec in data.items():
        cells = [learner, strategy]
        for c in checkpoints:
            est, lo, hi = bootstrap_ci(rec["by_seed"][:, c - 1], seed=0)
            cells.append(f"{est:.3f} ({lo:.3f}-{hi:.3f})")
        cells.append(f"{rec['ceiling'].mean():.3f}")
        hits = np.array(rec["hit"])
        got = hits[~np.isnan(hits)]
        cells.append(f"{np.median(got):g}" if len(got) else "-")
        cells.append(f"{len(got) / len(hits):.0%}")
        if strategy == "random":
            cells.append("1 (itself)")
        else:
            ref = data[(learner, "random")]["by_seed"]
            est, lo, hi = deficiency_ci(rec["by_seed"], ref, seed=0)
            cells.append(f"{est:.2f} ({lo:.2f}-{hi:.2f})")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def figure(data: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    learners = list(dict.fromkeys(k[0] for k in data))
    colours = plt.get_cmap("tab20")(np.linspace(0, 1, 20))[: len(learners)]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), dpi=100, sharey=True)
    for ax, strategy in zip(axes, ("random", "margin"), strict=True):
        for learner, colour in zip(learners, colours, strict=True):
            curves = data[(learner, strategy)]["by_seed"]
            n = np.arange(1, curves.shape[1] + 1)
            rng = np.random.default_rng(0)
            boot = curves[rng.integers(len(curves), size=(500, len(curves)))].mean(axis=1)
            ax.plot(n, curves.mean(axis=0), color=colour, label=learner)
            ax.fill_between(n, *np.percentile(boot, [2.5, 97.5], axis=0), color=colour,
                            alpha=0.15, lw=0)  # fmt: skip
        ax.set_title(f"{strategy} sampling")
        ax.set_xlabel("answers from the person")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("held-out accuracy (mean over 16 cells)")
    axes[0].set_ylim(0, 1)
    axes[1].legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize="small")
    fig.suptitle("standard suite: 4 scenes x noon, dusk x person, deuteranope; "
                 "mean and 95 % band over 30 seeds")  # fmt: skip
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results", type=Path)
    parser.add_argument("--out", type=Path, default=Path("docs"))
    args = parser.parse_args()
    rows, _ = load_results(args.results)
    data = pooled(rows)
    print(table(data))
    args.out.mkdir(parents=True, exist_ok=True)
    figure(data, args.out / "standard-curves.png")


if __name__ == "__main__":
    main()
