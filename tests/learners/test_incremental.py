import numpy as np
import pytest

from colourgym.learners import (
    IncrementalKNN,
    IncrementalParzen,
    KNNClassifier,
    LogisticRegressionClassifier,
    ParzenClassifier,
    PoolPosteriors,
    RefitPool,
    pool_posteriors,
)
from colourgym.utils import ColourGymError


def _pool(n, seed):
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 255, (n, 3))
    names = np.array(["red", "green", "blue", "grey", "yellow"])
    # labels arrive in a random order, new classes appearing late and out of sorted order
    return X, names[rng.integers(5, size=n)], rng.permutation(n)


@pytest.mark.parametrize("k", [1, 3, 7])
@pytest.mark.parametrize("seed", [0, 1])
def test_incremental_and_refit_posteriors_are_identical(k, seed):
    X, labels, order = _pool(500, seed)
    inc = pool_posteriors(KNNClassifier(n_neighbors=k), X)
    assert isinstance(inc, IncrementalKNN) and isinstance(inc, PoolPosteriors)
    ref = RefitPool(KNNClassifier(n_neighbors=k), X)
    for step, i in enumerate(order[:40]):
        inc.add(i, labels[i])
        ref.add(i, labels[i])
        if step < 12 or step % 7 == 0:
            np.testing.assert_array_equal(inc.classes_, ref.classes_)
            np.testing.assert_array_equal(inc.pool_proba(), ref.pool_proba())
    np.testing.assert_array_equal(inc.labelled_, ref.labelled_)
    assert inc.labelled_.sum() == 40


@pytest.mark.parametrize("bandwidth", [5.0, 30.0])
def test_incremental_parzen_equals_refits(bandwidth):
    X, labels, order = _pool(400, 3)
    inc = pool_posteriors(ParzenClassifier(bandwidth=bandwidth), X)
    assert isinstance(inc, IncrementalParzen)
    ref = RefitPool(ParzenClassifier(bandwidth=bandwidth), X)
    for step, i in enumerate(order[:30]):
        inc.add(i, labels[i])
        ref.add(i, labels[i])
        if step < 8 or step % 5 == 0:
            np.testing.assert_array_equal(inc.classes_, ref.classes_)
            # The same sums in another order: equal to rounding.
            np.testing.assert_allclose(inc.pool_proba(), ref.pool_proba(), rtol=1e-9, atol=1e-12)


def test_refit_pool_serves_any_learner():
    X, labels, order = _pool(100, 2)
    pool = pool_posteriors(LogisticRegressionClassifier(), X)
    assert isinstance(pool, RefitPool)
    for i in order[:5]:
        pool.add(i, labels[i])
    model = LogisticRegressionClassifier().fit(X[order[:5]], labels[order[:5]])
    cols = np.searchsorted(pool.classes_, model.classes_)
    np.testing.assert_allclose(pool.pool_proba()[:, cols], model.predict_proba(X))


def test_pool_posteriors_refuse_bad_use():
    X, labels, _ = _pool(10, 0)
    pool = pool_posteriors(KNNClassifier(), X)
    with pytest.raises(ColourGymError, match="no answers"):
        pool.pool_proba()
    pool.add(3, "red")
    with pytest.raises(ColourGymError, match="already has an answer"):
        pool.add(3, "red")
    with pytest.raises(ColourGymError, match=r"within \[0, 9\]"):
        pool.add(10, "red")
    with pytest.raises(ColourGymError, match="weights='uniform'"):
        IncrementalKNN(KNNClassifier(weights="distance"), X)


def test_refit_pool_of_a_prior_model_has_the_classes_nobody_answered_yet():
    from colourgym.learners import make_learner
    from colourgym.strategies import make_strategy

    rng = np.random.default_rng(0)
    prior_X = rng.uniform(0, 255, (40, 3))
    prior_y = np.array(["red", "green", "blue", "grey"] * 10)
    learner = make_learner("prior", prior_X=prior_X, prior_y=prior_y)
    X = rng.uniform(0, 255, (30, 3))
    pool = pool_posteriors(learner, X)
    pool.add(0, "red")
    proba = pool.pool_proba()
    assert proba.shape == (30, 4)  # blue, green, grey, red: the prior's classes too
    np.testing.assert_allclose(proba.sum(axis=1), 1.0)
    (i,) = make_strategy("margin", random_state=0).query(X, np.r_[["red"], [np.nan] * 29], pool)
    assert 1 <= i < 30


def test_pool_and_strategies_weigh_uncertainty_by_query_proba():
    from colourgym.learners import make_learner
    from colourgym.strategies import candidate_proba

    rng = np.random.default_rng(1)
    prior_X = rng.uniform(0, 255, (40, 3))
    prior_y = np.array(["red", "green", "blue", "grey"] * 10)
    learner = make_learner("prior", prior_X=prior_X, prior_y=prior_y)
    X = rng.uniform(0, 255, (30, 3))
    pool = pool_posteriors(learner, X)
    y = np.full(30, np.nan, dtype=object)
    for i, name in ((0, "red"), (1, "blue")):
        pool.add(i, name)
        y[i] = name
    model = pool.fitted()
    np.testing.assert_allclose(pool.pool_proba(), model.query_proba(X))
    assert not np.allclose(pool.pool_proba(), model.predict_proba(X))
    # Without pool posteriors, the strategies' refitted model is asked the same way.
    np.testing.assert_allclose(candidate_proba(learner, X, y, np.arange(30)), model.query_proba(X))
