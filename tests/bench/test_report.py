import json

import numpy as np
import pytest

from colourgym.bench._report import (
    PAPER_ORDER,
    ReportData,
    confusion_markdown,
    decision_models,
    load_results,
    plot_decision_regions,
    plot_rgb_scatter,
    report_data_from_manifest,
    write_report,
)
from colourgym.cli import main

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A small real bench result, as `colourgym bench --out` writes it."""
    out = tmp_path_factory.mktemp("bench")
    argv = ["bench", "--learners", "paper-knn", "--strategies", "random,margin", "--seeds", "2",
            "--budget", "10", "--obs-mode", "features", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    return out


@pytest.fixture(scope="module")
def report(results, tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    assert main(["report", str(results), "--out", str(out), "--boot", "200"]) == 0
    return out


def test_report_has_the_summary_and_every_figure(report):
    text = (report / "report.md").read_text()
    assert text.startswith("# colourgym report: quick")
    for name in ("learning-curves.png", "answers-to-90.png", "confusion.png",
                 "training-data-rgb.png", "decision-regions.png"):  # fmt: skip
        assert f"]({name})" in text
        assert (report / name).read_bytes()[:8] == PNG
    table = [line for line in text.splitlines() if line.startswith("| random")]
    assert len(table) == 2  # the accuracy table and the questions table
    assert "| margin" in text and "deficiency" in text
    # The bench table has every column the metrics read: nothing is reported absent.
    assert "Not in this results table" not in text
    assert "ceiling" in text and "person" in text


def test_report_has_the_pooled_summary_of_the_results(results, report):
    from colourgym.bench._pooled import pooled_summary

    text = (report / "report.md").read_text()
    assert "## Pooled summary" in text and "](report-pooled-curves.png)" in text
    rows, meta = load_results(results)
    records = json.loads((report / "report-pooled.json").read_text())
    assert records == pooled_summary(rows, meta["suite"]["checkpoints"], n_boot=200)
    assert [(r["learner"], r["strategy"]) for r in records] == [
        ("paper-knn", "random"),
        ("paper-knn", "margin"),
    ]
    assert all(r["seeds"] == 2 and r["groups"] == 1 for r in records)
    with (report / "report-pooled.csv").open() as f:
        assert len(f.read().strip().splitlines()) == 1 + len(records)
    for rec in records:  # each pooled line is in the report, as the bench prints it
        assert f"| {rec['learner']} | {rec['strategy']} | {rec['accuracy_at_5']:.3f}" in text


def test_report_command_prints_stage_lines_and_the_pooled_table(results, tmp_path, capsys):
    argv = ["report", str(results), "--out", str(tmp_path), "--boot", "50", "--no-data-figures"]
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert "Learners x strategies pooled over 1 group" in out
    stages = [line for line in err.splitlines() if line.startswith("colourgym: report: ")]
    assert len(stages) >= 4 and stages[-1].startswith("colourgym: report: done, 6 stages")
    assert main(["--quiet", *argv]) == 0
    assert capsys.readouterr().err == ""


def test_report_confusion_matrix_in_table_one_layout(report):
    lines = (report / "report.md").read_text().splitlines()
    start = next(i for i, x in enumerate(lines) if x.startswith("|  | "))
    header = [c.strip() for c in lines[start].strip("|").split("|")][1:]
    assert header == [c for c in PAPER_ORDER if c in header]  # the paper's order
    body = lines[start + 2 : start + 2 + len(header)]
    assert [r.split("|")[1].strip().strip("*") for r in body] == header


def test_report_is_deterministic(results, report, tmp_path):
    assert main(["report", str(results), "--out", str(tmp_path), "--boot", "200"]) == 0
    for path in report.iterdir():
        assert (tmp_path / path.name).read_bytes() == path.read_bytes(), path.name


def test_report_without_data_figures(results, tmp_path):
    assert main(["report", str(results), "--out", str(tmp_path), "--no-data-figures",
                 "--boot", "50"]) == 0  # fmt: skip
    assert not (tmp_path / "confusion.png").exists()
    assert "Table I" not in (tmp_path / "report.md").read_text()


def full_rows():
    """Rows with every column of the results table: random reaches 90 % on one seed of two."""
    curves = {
        ("random", 0): [0.2, 0.5, 0.8, 0.9],
        ("random", 1): [0.4, 0.5, 0.6, 0.7],
        ("margin", 0): [0.2, 0.9, 0.9, 1.0],
        ("margin", 1): [0.4, 0.7, 0.95, 0.95],
    }
    return [
        {"suite": "hand", "scenario": "webcam", "regime": "indoor", "test_regime": "A",
         "oracle": "person", "learner": "paper-knn", "strategy": strategy, "seed": seed,
         "n_answers": i + 1, "accuracy": a, "accuracy_answers": a - 0.1,
         "balanced_accuracy": a, "classes_discovered": i + 1, "person_seconds": 2.0 * (i + 1),
         "ceiling": 0.9, "person_agreement": 0.85}
        for (strategy, seed), acc in curves.items()
        for i, a in enumerate(acc)
    ]  # fmt: skip


def test_report_of_rows_with_every_column(tmp_path):
    paths = write_report(full_rows(), tmp_path, n_boot=100)
    text = paths["report"].read_text()
    assert "Not in this results table" not in text
    assert "| random |" in text and "(1/2)" in text  # random reached 90 % on one seed of two
    assert paths["curves_answers"].read_bytes()[:8] == PNG


def test_load_results_parses_numbers(results):
    rows, manifest = load_results(results)
    assert isinstance(rows[0]["seed"], int) and isinstance(rows[0]["accuracy"], float)
    assert manifest["suite"]["name"] == "quick"
    assert report_data_from_manifest({}) is None


def test_bad_results_folder(tmp_path):
    assert main(["report", str(tmp_path)]) == 2


def test_data_figures_from_arrays(tmp_path):
    rng = np.random.default_rng(0)
    centres = {"red": (200, 30, 30), "green": (40, 160, 60), "blue": (30, 50, 190),
               "white": (235, 235, 230)}  # fmt: skip
    y = np.repeat(list(centres), 25)
    X = np.vstack([rng.normal(centres[c], 10, (25, 3)) for c in centres]).clip(0, 255)
    data = ReportData(X, y, X[::2], y[::2], "four blobs")
    assert data.classes == ["blue", "green", "red", "white"]  # the paper's order
    plot_rgb_scatter(X, y, tmp_path / "rgb.png", classes=data.classes)
    models = decision_models(X, y)
    assert len(models) == 3
    plot_decision_regions(models, X, y, tmp_path / "regions.png", brightness=[100])
    for name in ("rgb.png", "regions.png"):
        assert (tmp_path / name).read_bytes()[:8] == PNG
    md = confusion_markdown(np.array([[2, 0], [1, 3]]), ["grey", "blue"])
    assert md.splitlines() == ["|  | grey | blue |", "|---|---|---|",
                               "| **grey** | 2 | 0 |", "| **blue** | 1 | 3 |"]  # fmt: skip
