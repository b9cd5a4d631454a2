import numpy as np
import pytest

from colourgym.learners import PaperKNNClassifier, select_k


def _blobs(n, noise, seed):
    rng = np.random.default_rng(seed)
    centres = np.array([[200.0, 30, 30], [30, 200, 30], [30, 30, 200]])
    y = rng.integers(3, size=n)
    return centres[y] + rng.normal(0, noise, (n, 3)), y


def test_select_k_scores_k_1_to_10_on_a_quarter_held_out():
    X, y = _blobs(40, 60.0, 0)
    best, scores = select_k(X, y, random_state=0)
    assert list(scores) == list(range(1, 11))
    # 40 samples split 3:1: 10 in validation, so every score is a multiple of 1/10.
    for s in scores.values():
        assert abs(s * 10 - round(s * 10)) < 1e-9
    assert scores[best] == max(scores.values())
    assert best == min(k for k, s in scores.items() if s == max(scores.values()))


def test_select_k_split_is_random_not_fixed():
    X, y = _blobs(60, 90.0, 1)
    results = {tuple(select_k(X, y, random_state=s)[1].values()) for s in range(8)}
    assert len(results) > 1


def test_select_k_skips_k_larger_than_the_training_part():
    X, y = _blobs(8, 10.0, 2)
    _, scores = select_k(X, y, random_state=0)
    assert max(scores) == 6  # 8 samples: 2 validate, 6 train


@pytest.mark.parametrize("seed", range(6))
def test_paper_knn_uses_the_best_k_made_odd(seed):
    X, y = _blobs(80, 70.0, seed)
    model = PaperKNNClassifier(random_state=seed).fit(X, y)
    best, scores = select_k(X, y, random_state=seed)
    assert model.k_scores_ == scores
    assert model.k_ == (best + 1 if best % 2 == 0 else best)
    assert model.k_ % 2 == 1


def test_paper_knn_without_make_odd_keeps_an_even_k():
    for seed in range(20):
        X, y = _blobs(80, 70.0, seed)
        best, _ = select_k(X, y, random_state=seed)
        if best % 2 == 0:
            assert PaperKNNClassifier(random_state=seed, make_odd=False).fit(X, y).k_ == best
            return
    pytest.fail("no seed gave an even best K")


def test_paper_knn_is_reproducible_and_predicts_neighbours():
    X, y = _blobs(50, 20.0, 3)
    a = PaperKNNClassifier(random_state=1).fit(X, y)
    b = PaperKNNClassifier(random_state=1).fit(X, y)
    assert a.k_ == b.k_
    np.testing.assert_array_equal(a.predict(X), b.predict(X))
    assert (a.predict(np.array([[210.0, 25, 35]])) == 0).all()


def test_paper_knn_with_few_samples_uses_k_1():
    model = PaperKNNClassifier().fit(
        np.array([[0.0, 0, 0], [255.0, 0, 0]]), np.array(["grey", "red"])
    )
    assert model.k_ == 1 and model.k_scores_ == {}
    assert model.predict(np.array([[250.0, 10, 0]]))[0] == "red"


@pytest.mark.parametrize("params", [{"k_max": 0}, {"validation_fraction": 1.0}])
def test_paper_knn_refuses_bad_parameters(params):
    X, y = _blobs(20, 10.0, 0)
    with pytest.raises(ValueError):
        PaperKNNClassifier(**params).fit(X, y)
