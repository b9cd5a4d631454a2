import numpy as np
import pytest

from colourgym.learners import SpheresClassifier


def test_centres_are_class_means_and_radii_shrink_to_the_prior():
    X = np.array([[0.0, 0, 0], [2.0, 0, 0], [100.0, 100, 100]])
    y = np.array(["a", "a", "b"])
    m = SpheresClassifier(prior_radius=10.0, prior_count=2.0).fit(X, y)
    np.testing.assert_allclose(m.centres_, [[1.0, 0, 0], [100.0, 100, 100]])
    # class a: mean squared deviation per feature 1/3 per sample -> (2/3 + 2*100) / 4
    assert m.radii_[0] == pytest.approx(np.sqrt((2 / 3 + 200) / 4))
    assert m.radii_[1] == pytest.approx(np.sqrt(200 / 3))


def test_predicts_the_nearer_sphere_and_proba_sums_to_one():
    X = np.array([[0.0, 0, 0], [100.0, 100, 100]])
    m = SpheresClassifier().fit(X, np.array([0, 1]))
    p = m.predict_proba(np.array([[10.0, 10, 10], [90.0, 95, 99]]))
    np.testing.assert_allclose(p.sum(axis=1), 1)
    assert list(m.predict(np.array([[10.0, 10, 10], [90.0, 95, 99]]))) == [0, 1]


def test_refuses_bad_prior():
    with pytest.raises(ValueError, match="prior_radius"):
        SpheresClassifier(prior_radius=0).fit(np.zeros((2, 3)), [0, 1])
