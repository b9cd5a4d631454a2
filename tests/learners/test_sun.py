"""The sun's position as a feature (``+sun``) and k-NN pre-trained on a prior (``prior-knn``)."""

import numpy as np
import pytest

from colourgym.learners import (
    SUN_UNITS_DEG,
    FeaturePipeline,
    KNNClassifier,
    PriorKNNClassifier,
    make_learner,
    sun_columns,
)
from colourgym.learners._incremental import RefitPool, pool_posteriors
from colourgym.utils import ColourGymError


@pytest.mark.parametrize(
    "text,n_inputs",
    [("lab+sun", 5), ("rgb+sun", 5), ("sun", 5), ("learned+lab+sun", 5),
     ("grey-world+lab+light+sun", 8)],
)  # fmt: skip
def test_sun_pipelines_read_back(text, n_inputs):
    p = FeaturePipeline.parse(text)
    assert p.sun_feature and p.n_inputs == n_inputs and not p.plain
    assert FeaturePipeline.parse(p.name) == p
    assert FeaturePipeline.of_features(p.describe()) == p
    assert not FeaturePipeline.parse("lab").sun_feature
    with pytest.raises(ColourGymError, match=r"\+sun"):
        FeaturePipeline.parse("lab+sun+sun")


def test_sun_columns_are_in_their_units_and_the_azimuth_wraps():
    el_unit, az_unit = SUN_UNITS_DEG
    a = sun_columns([[10.0, 0.0], [10.0 + el_unit, 0.0], [10.0, 360.0], [10.0, -180.0]])
    assert a[1, 0] - a[0, 0] == pytest.approx(1.0)  # one unit a unit of elevation
    np.testing.assert_allclose(a[2], a[0], atol=1e-12)  # 0 and 360 degrees: one place
    # half a turn apart: the circle's diameter, 2 x 180 / (pi x unit) units
    assert np.linalg.norm(a[3] - a[0]) == pytest.approx(360.0 / (np.pi * az_unit))
    # a small turn of one unit's degrees is one unit of distance (the arc)
    b = sun_columns([[10.0, 40.0], [10.0, 40.0 + az_unit / 100]])
    assert 100 * np.linalg.norm(b[1] - b[0]) == pytest.approx(1.0, rel=1e-4)


def test_the_sun_sits_after_the_colour_and_is_checked():
    p = FeaturePipeline.parse("lab+sun")
    X = np.array([[200.0, 40.0, 30.0], [30.0, 200.0, 60.0]])
    sun = np.array([[5.0, 170.0], [60.0, -20.0]])
    inputs = p.inputs(X, sun=sun)
    np.testing.assert_array_equal(inputs, np.hstack([X, sun]))
    features = p.transform(X, sun=sun)
    np.testing.assert_allclose(features[:, :3], FeaturePipeline.parse("lab").transform(X))
    np.testing.assert_allclose(features[:, 3:], sun_columns(sun))
    # the estimator takes the inputs and sees the same features
    y = np.array(["low", "high"])
    est = p.estimator(make_learner("knn", n_neighbors=1)).fit(inputs, y)
    assert np.array_equal(est.predict(inputs), y)
    np.testing.assert_allclose(est[0].transform(inputs), features)
    assert p.inputs(X, sun=[5.0, 170.0]).shape == (2, 5)  # one position for every colour
    with pytest.raises(ColourGymError, match="sun's position"):
        p.inputs(X)
    bad_suns = [([[95.0, 0.0]], "within -90 to 90"), ([[np.nan, 0.0]], "finite"),
                ([1.0, 2.0, 3.0], "two numbers"), ([[1.0, 2.0]] * 3, "3 sun"),
                ("high", "two numbers"), ({"el": 3}, "two numbers")]  # fmt: skip
    for bad, said in bad_suns:
        with pytest.raises(ColourGymError, match=said):
            p.inputs(X, sun=bad)


def _prior():
    rng = np.random.default_rng(0)
    X = rng.uniform(0, 255, (300, 3))
    y = np.where(X[:, 0] > X[:, 1], "reddish", "green")
    return X, y


def test_prior_knn_is_knn_on_the_prior_and_the_answers_together():
    pX, py = _prior()
    rng = np.random.default_rng(1)
    X = rng.uniform(0, 255, (12, 3))
    y = np.array(["blue"] * 12)  # a name the prior does not have, and shorter ones' dtype
    model = PriorKNNClassifier(prior_X=pX, prior_y=py, n_neighbors=7).fit(X, y)
    direct = KNNClassifier(n_neighbors=7).fit(np.vstack([pX, X]), np.concatenate([py, y]))
    Q = rng.uniform(0, 255, (200, 3))
    np.testing.assert_array_equal(model.predict(Q), direct.predict(Q))
    np.testing.assert_array_equal(model.predict_proba(Q), direct.predict_proba(Q))
    assert set(model.classes_) == {"reddish", "green", "blue"}  # labels kept whole
    before = PriorKNNClassifier(prior_X=pX, prior_y=py, n_neighbors=7).fit_prior()
    np.testing.assert_array_equal(
        before.predict(Q), KNNClassifier(n_neighbors=7).fit(pX, py).predict(Q)
    )
    plain = PriorKNNClassifier(n_neighbors=7).fit(X[:8], np.array(["a", "b"] * 4))
    assert plain.predict(X[:1])[0] in {"a", "b"}
    with pytest.raises(ColourGymError, match="no prior"):
        PriorKNNClassifier().fit_prior()
    with pytest.raises(ColourGymError, match="features"):
        PriorKNNClassifier(prior_X=pX, prior_y=py).fit(np.zeros((2, 5)), ["a", "b"])
    # the active loop refits it (the incremental k-NN would leave the prior out)
    assert isinstance(pool_posteriors(model, Q), RefitPool)
    assert make_learner("prior-knn").n_neighbors == 15
