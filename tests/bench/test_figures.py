"""Figures and the pooled summary, on hand-made results tables whose answers are known."""

import csv
import json

import numpy as np
import pytest
from matplotlib import colors
from PIL import Image
from scipy import stats

from colourgym.bench._figures import (
    DPI,
    MAX_INCHES,
    faceted_curves_figure,
    learner_colours,
    mean_interval,
    plot_answers_grid,
    plot_faceted_curves,
    plot_pooled_curves,
)
from colourgym.bench._metrics import summarise
from colourgym.bench._pooled import (
    format_pooled,
    pooled_curves,
    pooled_summary,
    write_pooled,
)

LEARNERS = ("paper-knn", "knn", "spheres")
STRATEGIES = ("random", "margin")


def table(scenarios=("totems", "dock"), regimes=("noon", "dusk"), seeds=4, budget=6,
          learners=LEARNERS, strategies=STRATEGIES):  # fmt: skip
    """A results table: accuracy a known function of the run, with seeded noise."""
    rng = np.random.default_rng(1)
    rows = []
    for si, scenario in enumerate(scenarios):
        for ri, regime in enumerate(regimes):
            for li, learner in enumerate(learners):
                for ki, strategy in enumerate(strategies):
                    for seed in range(seeds):
                        for n in range(1, budget + 1):
                            acc = min(1.0, 0.1 + 0.1 * n + 0.02 * (li + ki + si + ri)
                                      + rng.normal(0, 0.03))  # fmt: skip
                            rows.append({
                                "suite": "hand", "scenario": scenario, "regime": regime,
                                "test_regime": regime, "oracle": "person", "learner": learner,
                                "strategy": strategy, "seed": seed, "n_answers": n,
                                "accuracy": acc, "accuracy_answers": acc - 0.05,
                                "balanced_accuracy": acc, "classes_discovered": n,
                                "person_seconds": 2.0 * n, "ceiling": 0.8 + 0.02 * li,
                                "person_agreement": 0.9,
                            })  # fmt: skip
    return rows


def test_mean_interval_is_the_t_interval_of_the_mean():
    rng = np.random.default_rng(0)
    data = rng.normal(0.6, 0.1, (12, 5))
    data[3, 2] = np.nan  # a run without that point
    mean, lo, hi = mean_interval(data)
    for j in range(data.shape[1]):
        col = data[~np.isnan(data[:, j]), j]
        want = stats.t.interval(0.95, len(col) - 1, loc=col.mean(), scale=stats.sem(col))
        assert mean[j] == pytest.approx(col.mean())
        assert (lo[j], hi[j]) == pytest.approx(want)
    one = mean_interval(np.array([[0.3, 0.4]]))
    assert np.array_equal(one[1], one[0]) and np.array_equal(one[2], one[0])


def test_faceted_curves_draw_the_t_interval_of_each_groups_runs():
    rows = table()
    fig, drawn = faceted_curves_figure(rows)
    assert len(drawn) == 4  # 2 scenarios x 2 regimes
    key = ("dock", "dusk", "dusk", "person")
    grid, mean, lo, hi = drawn[key][("knn", "margin")]
    by_seed, want = {}, ("dock", "dusk", "knn", "margin")
    for r in rows:
        if (r["scenario"], r["regime"], r["learner"], r["strategy"]) == want:
            by_seed.setdefault(r["seed"], {})[r["n_answers"]] = r["accuracy"]
    data = np.array([[by_seed[s][n] for n in grid] for s in sorted(by_seed)])
    t = stats.t.ppf(0.975, len(data) - 1)
    half = t * data.std(axis=0, ddof=1) / np.sqrt(len(data))
    np.testing.assert_allclose(mean, data.mean(axis=0))
    np.testing.assert_allclose(hi - lo, 2 * half)
    np.testing.assert_allclose(lo, data.mean(axis=0) - half)
    # Bands are not the range of the runs.
    assert not np.allclose(lo, data.min(axis=0)) and not np.allclose(hi, data.max(axis=0))


def test_one_colour_per_learner_one_style_per_strategy_whole_answer_ticks():
    rows = table(learners=("a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k", "l"))
    fig, _ = faceted_curves_figure(rows)
    colour_of, style_of = {}, {}
    for ax in fig.axes:
        for line in ax.get_lines():
            if " / " not in str(line.get_label()):
                continue
            learner, strategy = line.get_label().split(" / ")
            colour_of.setdefault(learner, set()).add(colors.to_hex(line.get_color()))
            style_of.setdefault(strategy, set()).add(line.get_linestyle())
        if ax.get_visible() and ax.get_lines():
            ticks = [t for t in ax.get_xticks() if ax.get_xlim()[0] <= t <= ax.get_xlim()[1]]
            assert ticks and all(float(t).is_integer() for t in ticks)
    assert len(colour_of) == 12 and all(len(c) == 1 for c in colour_of.values())
    assert len({next(iter(c)) for c in colour_of.values()}) == 12  # twelve colours
    assert len(style_of) == 2 and all(len(s) == 1 for s in style_of.values())
    assert len({next(iter(s)) for s in style_of.values()}) == 2
    assert fig._suptitle is not None  # the title is the figure's, laid out inside it
    assert len(set(learner_colours([str(i) for i in range(21)]).values())) == 21


@pytest.mark.parametrize("shape", [(1, 1), (1, 7), (3, 8), (9, 2)])
def test_figure_sizes_are_bounded(tmp_path, shape):
    scenarios = tuple(f"s{i}" for i in range(shape[0]))
    regimes = tuple(f"r{i}" for i in range(shape[1]))
    rows = table(scenarios, regimes, seeds=2, budget=4, learners=LEARNERS[:2])
    plot_faceted_curves(rows, tmp_path / "curves.png")
    summary = summarise(rows, n_boot=20)
    med = plot_answers_grid(summary, tmp_path / "grid.png")
    plot_pooled_curves(pooled_curves(rows), tmp_path / "pooled.png")
    for name in ("curves.png", "grid.png", "pooled.png"):
        with Image.open(tmp_path / name) as img:
            w, h = img.size
        assert 300 <= w <= MAX_INCHES * DPI and 200 <= h <= MAX_INCHES * DPI, (name, w, h)
        if name == "curves.png" and shape[1] == 8:
            assert w == MAX_INCHES * DPI  # eight columns of panels: shrunk to the cap
        if name == "curves.png" and shape[0] == 9:
            assert h == MAX_INCHES * DPI
    assert med.shape == (2 * len(STRATEGIES), shape[0] * shape[1])


def test_answers_grid_shows_the_summary_medians(tmp_path):
    rows = table(seeds=5)
    summary = summarise(rows, targets=(0.5,), n_boot=20)
    med = plot_answers_grid(summary, tmp_path / "grid.png", target=0.5)
    lines = list(dict.fromkeys((r["learner"], r["strategy"]) for r in summary))
    groups = list(dict.fromkeys((r["scenario"], r["regime"]) for r in summary))
    for rec in summary:
        i = lines.index((rec["learner"], rec["strategy"]))
        j = groups.index((rec["scenario"], rec["regime"]))
        want = rec["answers_to_50"]
        assert (np.isnan(med[i, j]) and want is None) or med[i, j] == want


def test_pooled_summary_is_the_mean_over_groups_then_seeds(tmp_path):
    rows = table()
    records = pooled_summary(rows, (2, 5), n_boot=200)
    assert [(r["learner"], r["strategy"]) for r in records] == [
        (a, b) for a in LEARNERS for b in STRATEGIES
    ]
    for rec in records:
        assert rec["groups"] == 4 and rec["seeds"] == 4 and rec["runs"] == 16
        for c in (2, 5):
            per_seed = [
                np.mean([r["accuracy"] for r in rows
                         if (r["learner"], r["strategy"], r["seed"], r["n_answers"])
                         == (rec["learner"], rec["strategy"], s, c)])
                for s in range(4)
            ]  # fmt: skip
            assert rec[f"accuracy_at_{c}"] == pytest.approx(np.mean(per_seed))
            assert rec[f"accuracy_at_{c}_lo"] <= rec[f"accuracy_at_{c}"]
            assert rec[f"accuracy_at_{c}"] <= rec[f"accuracy_at_{c}_hi"]
        assert rec["ceiling"] == pytest.approx(0.8 + 0.02 * LEARNERS.index(rec["learner"]))
        assert (rec["deficiency"] is None) == (rec["strategy"] == "random")
    text = format_pooled(records)
    assert "pooled over 4 groups" in text and "1 (itself)" in text
    paths = write_pooled(tmp_path, rows, records)
    assert json.loads(paths["pooled"].read_text()) == records
    with paths["pooled_csv"].open() as f:
        table_rows = list(csv.DictReader(f))
    assert len(table_rows) == len(records)
    for got, rec in zip(table_rows, records, strict=True):
        assert (got["learner"], got["strategy"]) == (rec["learner"], rec["strategy"])
        assert float(got["accuracy_at_5"]) == pytest.approx(rec["accuracy_at_5"], abs=1e-6)
    assert paths["pooled_png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_pooled_summary_is_deterministic():
    rows = table(seeds=3)
    assert pooled_summary(rows, n_boot=100) == pooled_summary(rows, n_boot=100)


@pytest.mark.slow  # end to end (subprocesses or a whole run): CI runs it
def test_bench_prints_and_writes_the_pooled_summary(tmp_path, capsys, monkeypatch):
    from colourgym import cli
    from colourgym.bench import _run
    from colourgym.bench._report import load_results

    monkeypatch.setattr(_run, "MAX_TABLE_LINES", 3)  # the table by group: 4 lines
    argv = ["bench", "--oracles", "person,deutan", "--learners", "spheres", "--strategies",
            "random,margin", "--seeds", "2", "--budget", "4", "--obs-mode", "features",
            "--quiet", "--out", str(tmp_path)]  # fmt: skip
    assert cli.main(argv) == 0
    out = capsys.readouterr().out
    assert "Learners x strategies pooled over 2 groups" in out
    assert "the table by group has 4 lines: see" in out and "deutan  spheres" not in out
    records = json.loads((tmp_path / "pooled.json").read_text())
    assert [(r["learner"], r["strategy"], r["groups"], r["seeds"]) for r in records] == [
        ("spheres", "random", 2, 2), ("spheres", "margin", 2, 2),
    ]  # fmt: skip
    rows, meta = load_results(tmp_path)  # the CSV's six decimals
    again = pooled_summary(rows, meta["suite"]["checkpoints"])
    for got, want in zip(records, again, strict=True):
        for k, v in want.items():
            assert got[k] == (pytest.approx(v, abs=1e-5) if isinstance(v, float) else v), k
    printed = {tuple(line.split()[:3]) for line in out.splitlines() if line.startswith("spheres")}
    assert printed == {("spheres", r["strategy"], f"{r['accuracy_at_4']:.3f}") for r in records}
    with Image.open(tmp_path / "pooled-curves.png") as img:
        assert max(img.size) <= MAX_INCHES * DPI


def test_figures_leave_the_users_backend_and_pyplot_alone(tmp_path):
    """Drawing every kind of figure switches no backend and leaves no pyplot figure open."""
    import subprocess
    import sys

    script = f"""
import matplotlib
matplotlib.use("svg")  # a user's choice, as a notebook's inline backend would be
import matplotlib.pyplot as plt
import numpy as np
from pathlib import Path
from colourgym.bench._figures import plot_faceted_curves
from colourgym.bench._report import (
    decision_models, plot_confusion, plot_decision_regions, plot_rgb_scatter)
from colourgym.deploy._evaluate import plot_confusion as plot_evaluation
out = Path({str(tmp_path)!r})
rows = [dict(scenario="totems", regime="noon", test_regime="noon", oracle="person",
             learner="knn", strategy="random", seed=s, n_answers=n, accuracy=0.1 * n,
             ceiling=0.9, person_agreement=0.95) for s in range(3) for n in range(1, 5)]
plot_faceted_curves(rows, out / "curves.png")
cm = np.array([[3, 1], [0, 4]])
plot_confusion(cm, ["red", "green"], out / "cm.png")
X = np.random.default_rng(0).uniform(0, 255, (40, 3))
y = np.where(X[:, 0] > X[:, 1], "red", "green")
plot_rgb_scatter(X, y, out / "rgb.png")
plot_decision_regions(decision_models(X, y), X, y, out / "regions.png", resolution=20)
result = dict(names=["red", "green"], confusion=cm.tolist(), accuracy=0.875,
              balanced_accuracy=0.875, n=8)
plot_evaluation(result, out / "eval.png")
print(matplotlib.get_backend(), len(plt.get_fignums()))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["svg", "0"]
    for name in ("curves", "cm", "rgb", "regions", "eval"):
        with Image.open(tmp_path / f"{name}.png") as im:
            assert im.format == "PNG" and min(im.size) > 100
