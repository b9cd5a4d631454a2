"""Runs that share their fits on the same answers give the curves of runs that refit."""

import dataclasses

import numpy as np
import pytest

from colourgym.bench import Dataset, run_curve
from colourgym.bench._runner import SharedFits


def _dataset(seed):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, 1, size=(5, 3))
    names = np.array(["red", "green", "blue", "grey", "brown"])

    def draw(n):
        codes = rng.integers(0, 5, n)
        X = centres[codes] + rng.normal(0, 0.08, (n, 3))
        said = names[codes].copy()
        slips = rng.random(n) < 0.1  # a person's slips: another colour's name
        said[slips] = names[rng.integers(0, 5, slips.sum())]
        return X, names[codes], said

    X_pool, _, answers = draw(40)
    X_test, y_test, answers_test = draw(30)
    return Dataset(X_pool, answers, X_test, y_test, 0, answers_test=answers_test)


@pytest.mark.parametrize("learner", ["paper-knn", "knn", "mlp", "label-spreading", "parzen"])
@pytest.mark.parametrize("seed", [0, 1])
def test_shared_fits_give_the_refitted_curves(learner, seed):
    data = _dataset(seed)
    strategies = ["random", "margin"]
    alone = [run_curve(data, learner, s, seed, 15) for s in strategies]
    shared = SharedFits()
    together = [run_curve(data, learner, s, seed, 15, shared=shared) for s in strategies]
    assert together == alone  # every step's scores, bit for bit, and every query
    # The first answer is the same pick for both strategies: fitted once, not twice.
    assert alone[0][0].query == alone[1][0].query
    assert len(shared) < 2 * 15


def test_keys_tell_the_answers_and_where_they_are():
    y = np.full(4, np.nan, dtype=object)
    labelled = np.zeros(4, dtype=bool)
    y[1], labelled[1] = "red", True
    key = SharedFits.key(labelled, y)
    other = y.copy()
    other[1] = "blue"
    moved_y, moved = np.full(4, np.nan, dtype=object), np.zeros(4, dtype=bool)
    moved_y[2], moved[2] = "red", True
    assert key == SharedFits.key(labelled.copy(), y.copy())
    assert key != SharedFits.key(labelled, other)
    assert key != SharedFits.key(moved, moved_y)


@pytest.mark.parametrize("where", ["X_pool", "X_test"])
def test_a_run_refuses_features_that_are_not_finite(where):
    # Checked once, where the run starts: the refits inside take them as checked.
    data = _dataset(0)
    bad = getattr(data, where).copy()
    bad[3, 1] = np.nan
    data = dataclasses.replace(data, **{where: bad})
    with pytest.raises(ValueError, match=f"{where} contains NaN"):
        run_curve(data, "knn", "random", 0, 5)


@pytest.mark.parametrize("strategy", ["random", "margin", "entropy"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_paper_knn_s_incremental_path_gives_the_refitted_curves(strategy, seed, monkeypatch):
    """A run of the paper's k-NN (K chosen on its 3:1 split after every answer) follows it
    from distances made once; refitting it after every answer gives the same steps."""
    import colourgym.learners._incremental as incremental

    data = _dataset(seed)
    path = run_curve(data, "paper-knn", strategy, seed, 25)
    monkeypatch.setattr(
        incremental, "PaperKNNClassifier", type("NotPaperKNN", (), {})
    )  # refit instead
    assert run_curve(data, "paper-knn", strategy, seed, 25) == path
