"""A shared template for every registered strategy, plus strategy-specific tests."""

import inspect

import numpy as np
import pytest

from colourgym.learners import ClassSpheres, PaperKNN
from colourgym.strategies import (
    MarginSampling,
    QueryStrategy,
    list_strategies,
    make_strategy,
    margin_scores,
)
from colourgym.utils import ColourGymError


def _pool(n=30, n_labelled=6, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 255, (n, 3))
    y = np.full(n, np.nan, dtype=object)
    y[:n_labelled] = np.where(X[:n_labelled, 0] > 127, "red", "grey")
    return X, y


@pytest.fixture(params=list_strategies())
def name(request):
    return request.param


def test_picks_only_unlabelled_samples(name):
    X, y = _pool()
    picks = make_strategy(name, random_state=0).query(X, y, PaperKNN(random_state=0), batch_size=10)
    assert len(set(picks)) == 10 and min(picks) >= 6


def test_same_seed_same_picks(name):
    X, y = _pool()
    a = make_strategy(name, random_state=3).query(X, y, PaperKNN(random_state=0), batch_size=5)
    b = make_strategy(name, random_state=3).query(X, y, PaperKNN(random_state=0), batch_size=5)
    np.testing.assert_array_equal(a, b)


def test_candidates_restrict_the_picks(name):
    X, y = _pool()
    picks = make_strategy(name, random_state=0).query(
        X, y, PaperKNN(random_state=0), candidates=[20, 21, 22]
    )
    assert picks[0] in (20, 21, 22)


def test_return_utilities_has_nan_outside_candidates(name):
    X, y = _pool()
    _, util = make_strategy(name, random_state=0).query(
        X, y, PaperKNN(random_state=0), return_utilities=True
    )
    assert util.shape == (30,)
    assert np.isnan(util[:6]).all() and np.isfinite(util[6:]).all()


def test_cold_start_works_without_labels(name):
    X, y = _pool(n_labelled=0)
    assert len(make_strategy(name, random_state=0).query(X, y, PaperKNN(random_state=0))) == 1


def test_learner_is_not_modified(name):
    X, y = _pool()
    learner = ClassSpheres()
    make_strategy(name, random_state=0).query(X, y, learner)
    assert not hasattr(learner, "classes_")


@pytest.mark.parametrize(
    "kwargs, match",
    [({"batch_size": 0}, "batch_size"), ({"batch_size": 100}, "only 24"),
     ({"candidates": [99]}, "within")],
)  # fmt: skip
def test_bad_arguments_fail_clearly(name, kwargs, match):
    X, y = _pool()
    with pytest.raises(ColourGymError, match=match):
        make_strategy(name, random_state=0).query(X, y, PaperKNN(random_state=0), **kwargs)


def test_every_query_parameter_has_a_test():
    params = set(inspect.signature(QueryStrategy.query).parameters) - {"self", "X", "y", "learner"}
    tested = {"candidates", "batch_size", "return_utilities"}
    assert params == tested


def test_margin_scores_known_values():
    p = np.array([[0.5, 0.5, 0.0], [1.0, 0.0, 0.0], [0.6, 0.3, 0.1]])
    np.testing.assert_allclose(margin_scores(p), [1.0, 0.0, 0.7])
    assert margin_scores(np.ones((3, 1))).tolist() == [0, 0, 0]
    with pytest.raises(ColourGymError):
        margin_scores(np.ones(3))


def test_margin_asks_about_the_sample_between_two_classes():
    X = np.array([[0.0, 0, 0], [200.0, 200, 200], [10.0, 10, 10], [100.0, 100, 100], [190.0] * 3])
    y = np.array(["grey", "white", np.nan, np.nan, np.nan], dtype=object)
    picked = MarginSampling(random_state=0).query(X, y, ClassSpheres(prior_radius=40.0))
    assert picked[0] == 3


def test_random_spreads_its_picks():
    X, y = _pool(n=200, n_labelled=0)
    s = make_strategy("random", random_state=0)
    picks = [s.query(X, y, PaperKNN(random_state=0))[0] for _ in range(50)]
    assert len(set(picks)) > 35


def test_registry_refuses_unknown():
    with pytest.raises(ColourGymError, match="valid strategies: margin, random"):
        make_strategy("entropy")
