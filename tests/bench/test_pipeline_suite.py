"""Suites run learners behind feature pipelines: ``knn@grey-world+lab``."""

import numpy as np
import pytest

from colourgym.bench import Suite
from colourgym.bench._runner import run_suite
from colourgym.utils import ColourGymError


def _suite(**kw):
    base = dict(name="t", scenarios=("buoys",), regimes=("sunset",), strategies=("random",),
                n_seeds=2, budget=10, n_pool=40, n_test=40, obs_mode="features",
                checkpoints=(10,))  # fmt: skip
    return Suite(**{**base, **kw})


def test_a_pipeline_is_a_learner_of_its_own_on_the_same_objects():
    suite = _suite(learners=("knn", "knn@grey-world", "knn@grey-world+lab"),
                   learner_options={"knn": {"n_neighbors": 3}})  # fmt: skip
    assert suite.estimators == ("grey-world",)
    assert suite.base_learners == ("knn",)
    rows, _ = run_suite(suite)
    again, _ = run_suite(suite)
    assert rows == again  # seeded: the same rows twice
    acc = {}
    for r in rows:
        acc.setdefault(r["learner"], []).append(r["accuracy"])
    assert set(acc) == set(suite.learners)
    # corrected features are other features: the curves differ
    assert not np.array_equal(acc["knn"], acc["knn@grey-world"])
    assert not np.array_equal(acc["knn@grey-world"], acc["knn@grey-world+lab"])


def test_pipelines_that_need_a_frame_are_refused_in_features_mode():
    with pytest.raises(ColourGymError, match="features mode draws no frame"):
        _suite(learners=("knn@grey-edge",))
    with pytest.raises(ColourGymError, match="unknown colour space|ESTIMATOR\\+SPACE"):
        _suite(learners=("knn@grey-world+xyz",))
    with pytest.raises(ColourGymError, match="unknown learner"):
        _suite(learners=("knm@lab",))


def test_a_learner_keeps_its_options_on_every_pipeline_when_learners_are_overridden():
    """`--learners knn@lab` on the day suite runs k-NN with the suite's K, not the default."""
    from colourgym.bench._suites import make_suite

    day = make_suite("day")
    assert day.learner_params("knn@lab") == {"n_neighbors": 5}
    picked = make_suite("day", learners=("knn@learned+lab", "prior"))
    assert picked.learner_params("knn@learned+lab") == {"n_neighbors": 5}
    # Options of a learner the suite no longer runs are left out, as before.
    assert "knn" not in make_suite("day", learners=("prior",)).learner_options


def test_pre_trained_knn_sees_the_sun_in_a_suite():
    """``prior-knn@lab+sun``: k-NN on the prior and the answers, the sun's position beside."""
    from colourgym.bench._suites import PriorSpec

    prior = PriorSpec(n_pool=60, people=2, regimes=("noon", "sunset"))
    suite = _suite(learners=("prior-knn@lab", "prior-knn@lab+sun"), prior=prior, n_seeds=1,
                   regimes=("golden-hour",))  # fmt: skip
    rows, _ = run_suite(suite)
    assert rows == run_suite(suite)[0]  # seeded: the same rows twice
    by = {}
    for r in rows:
        by.setdefault(r["learner"], []).append(r)
    assert set(by) == set(suite.learners)
    # pre-trained: named before any answer, as the prior learner is
    assert all(r["accuracy_before"] is not None for r in rows)
    # the objects' sun positions are their scenes', beside the colour in the features
    from colourgym.bench._dataset import make_datasets
    from colourgym.bench._runner import _source
    from colourgym.learners import FeaturePipeline, sun_columns
    from colourgym.oracle import make_oracle

    source = _source(suite, "buoys", "golden-hour")
    data = make_datasets(source, {"p": make_oracle("person")}, 0, n_pool=30, n_test=20)["p"]
    assert data.sun_pool.shape == (30, 2) and np.isfinite(data.sun_test).all()
    assert (data.sun_pool[:, 0] > 0).all()  # a golden hour's sun is up
    X_pool, _ = data.features(FeaturePipeline.parse("lab+sun"))
    np.testing.assert_allclose(X_pool[:, 3:], sun_columns(data.sun_pool))
    np.testing.assert_allclose(X_pool[:, :3], data.features(FeaturePipeline.parse("lab"))[0])
    with pytest.raises(ColourGymError, match="'prior-knn' needs simulated pre-training"):
        _suite(learners=("prior-knn@lab+sun",))


def test_the_sun_feature_is_refused_for_objects_in_a_room():
    suite = _suite(learners=("knn@lab+sun",), scenarios=("webcam",), regimes=("noon",),
                   n_seeds=1)  # fmt: skip
    with pytest.raises(ColourGymError, match="without one"):
        run_suite(suite)
