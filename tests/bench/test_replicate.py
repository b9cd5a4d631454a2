import numpy as np
import pytest

from colourgym.bench._replicate import format_paper_report, replicate_paper
from colourgym.cli import main
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def report():
    return replicate_paper(seed=1, n_train=60, n_test=30)


def test_k_sweep_and_the_odd_k(report):
    assert list(report["k_sweep"]) == list(range(1, 11))
    best = report["best_k"]
    assert report["k_sweep"][best] == max(report["k_sweep"].values())
    assert report["used_k"] == (best + 1 if best % 2 == 0 else best)


def test_confusion_matrix_is_table_one(report):
    cm = np.array(report["confusion"])
    assert report["classes"] == [
        "grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow",
    ]  # fmt: skip
    assert cm.shape == (9, 9) and cm.sum() == 30
    assert np.trace(cm) / 30 == pytest.approx(report["test_accuracy"])
    lines = format_paper_report(report).splitlines()
    header = lines.index(next(x for x in lines if x.startswith("Confusion matrix"))) + 1
    assert lines[header].split() == report["classes"]
    for t, row, line in zip(report["classes"], cm, lines[header + 1 : header + 10], strict=True):
        assert line.split() == [t, *map(str, row)]


def test_same_seed_same_report():
    a = replicate_paper(seed=3, n_train=20, n_test=5)
    b = replicate_paper(seed=3, n_train=20, n_test=5)
    assert a == b


def test_bad_input():
    with pytest.raises(ColourGymError, match="n_train"):
        replicate_paper(n_train=2)
    assert main(["replicate", "nature2020"]) == 2
    assert main(["replicate", "paper", "--paints", "neon"]) == 2
