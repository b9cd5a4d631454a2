"""Every registered learner copes with the first answers of an active run."""

import numpy as np
import pytest

from colourgym.learners import (
    GaussianNBClassifier,
    KNNClassifier,
    LabelSpreadingClassifier,
    ParzenClassifier,
    PriorParzenClassifier,
    RBFSVMClassifier,
    RegularisedQDAClassifier,
    list_learners,
    make_learner,
)
from colourgym.utils import ColourGymError


@pytest.fixture(params=list_learners())
def name(request):
    return request.param


@pytest.mark.parametrize(
    "X, y",
    [
        (np.array([[10.0, 20, 30]]), np.array(["red"])),
        (np.array([[10.0, 20, 30], [12.0, 22, 30]]), np.array(["red", "red"])),
        (np.array([[10.0, 20, 30], [10.0, 20, 30]]), np.array(["red", "blue"])),
        (np.array([[10.0, 20, 30], [200.0, 20, 30]]), np.array(["red", "blue"])),
    ],
    ids=["one-sample", "one-class", "equal-points", "two-classes"],
)
def test_fits_the_first_answers_and_gives_finite_probabilities(name, X, y):
    model = make_learner(name).fit(X, y)
    p = model.predict_proba(np.array([[10.0, 20, 30], [250.0, 250, 250], [0.0, 0, 0]]))
    assert p.shape == (3, len(np.unique(y)))
    assert np.isfinite(p).all()
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    assert set(model.predict(X)) <= set(y)


def test_two_well_separated_answers_are_told_apart(name):
    X = np.array([[10.0, 20, 30], [200.0, 20, 30]])
    model = make_learner(name).fit(X, ["red", "blue"])
    if name == "label-spreading":
        pytest.skip("needs the pool to spread over; tested below")
    if name in ("knn", "prior-knn"):
        pytest.skip("with K = 3 (15) both answers vote everywhere: a tie, by design")
    assert list(model.predict(X + 1.0)) == ["red", "blue"]


def test_registry_refuses_unknown_names_and_options():
    with pytest.raises(ColourGymError, match="valid learners: gnb, knn, label-spreading"):
        make_learner("kn")
    with pytest.raises(ColourGymError, match="valid options: n_neighbors, random_state, weights"):
        make_learner("knn", k=3)


def test_knn_uses_every_answer_until_there_are_k():
    model = KNNClassifier(n_neighbors=5).fit([[0.0], [1.0], [10.0]], ["a", "a", "b"])
    np.testing.assert_allclose(model.predict_proba([[0.5]]), [[2 / 3, 1 / 3]])


def test_gnb_floors_zero_variances():
    model = GaussianNBClassifier().fit(np.ones((2, 3)), ["a", "b"])
    assert np.all(model.estimator_.var_ >= 1e-9)
    np.testing.assert_allclose(model.predict_proba(np.ones((1, 3))), [[0.5, 0.5]])


def test_qda_covariance_is_shrunk_to_the_pooled_one():
    X = np.array([[0.0, 0.0], [2.0, 0.0], [10.0, 10.0]])
    model = RegularisedQDAClassifier(prior_count=1.0, ridge=1e-12).fit(X, [0, 0, 1])
    s0 = np.cov(X, rowvar=False, bias=True)
    s_a = np.array([[2.0, 0.0], [0.0, 0.0]])  # sum of squared deviations of class 0
    np.testing.assert_allclose(model.covariances_[0], (s_a + s0) / 3, atol=1e-9)
    np.testing.assert_allclose(model.covariances_[1], s0 / 2, atol=1e-9)
    np.testing.assert_allclose(model.means_, [[1.0, 0.0], [10.0, 10.0]])


def test_parzen_probabilities_match_the_kernel_sums():
    X = np.array([[0.0], [1.0], [4.0]])
    model = ParzenClassifier(bandwidth=2.0).fit(X, ["a", "a", "b"])
    k = np.exp(-((2.0 - X[:, 0]) ** 2) / 8)
    expected = np.array([k[0] + k[1], k[2]]) / k.sum()
    np.testing.assert_allclose(model.predict_proba([[2.0]])[0], expected)
    # far from every sample the nearest class still wins, with no nan
    assert model.predict([[1e4]])[0] == "b"


def test_prior_names_colours_before_any_answer_and_answers_override_it():
    prior_X = np.array([[250.0, 10, 10], [10.0, 250, 10]])
    model = PriorParzenClassifier(prior_X=prior_X, prior_y=["red", "green"], prior_weight=0.2)
    assert list(model.fit_prior().predict([[240.0, 20, 20], [20.0, 240, 20]])) == ["red", "green"]
    # one answer says this red-ish colour is "orange"; it outweighs the prior near it
    adapted = model.fit(np.array([[245.0, 15, 15]]), ["orange"])
    assert list(adapted.classes_) == ["green", "orange", "red"]
    assert adapted.predict([[244.0, 15, 15]])[0] == "orange"
    assert adapted.predict([[15.0, 245, 15]])[0] == "green"


def _two_colour_prior(rng, n=60):
    """A prior of reds and greens around two centres, 0-255 sRGB.

    The tests of the prior's weight on it hold the kernel at 10 units, the width they were
    written for (``"auto"`` takes the widest on two blobs that far apart).
    """
    centres = np.array([[220.0, 40, 40], [40.0, 200, 60]])
    labels = rng.integers(2, size=n)
    X = centres[labels] + rng.normal(0, 12, (n, 3))
    return X, np.array(["red", "green"])[labels]


def test_adapted_prior_keeps_its_weight_for_a_person_who_names_alike():
    rng = np.random.default_rng(0)
    prior_X, prior_y = _two_colour_prior(rng)
    X, y = _two_colour_prior(rng, 12)  # names just as the prior does
    model = PriorParzenClassifier(
        prior_X=prior_X, prior_y=prior_y, bandwidth=10.0, prior_weight=0.2
    ).fit(X, y)
    assert model.prior_weight_ == 0.2


def test_adapted_prior_yields_to_a_person_who_names_otherwise():
    rng = np.random.default_rng(1)
    prior_X, prior_y = _two_colour_prior(rng)
    # This person calls the prior's greens "brown", in four places, and its reds red.
    X = np.array([[40.0, 200, 60], [20.0, 215, 70], [60.0, 185, 50], [35.0, 180, 75],
                  [220.0, 40, 40]])  # fmt: skip
    y = np.array(["brown", "brown", "brown", "brown", "red"])
    fixed = PriorParzenClassifier(
        prior_X=prior_X, prior_y=prior_y, bandwidth=10.0, adapt_weight=False
    ).fit(X, y)
    adapted = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth=10.0).fit(X, y)
    assert fixed.prior_weight_ == 0.2
    assert adapted.prior_weight_ <= 0.2 / 8
    # A green a little way from the answers: the fixed prior's 30 greens outvote them.
    probe = [[30.0, 225, 66]]
    assert fixed.predict(probe)[0] == "green"
    assert adapted.predict(probe)[0] == "brown"
    # Two close answers against the prior, and one for it, are not enough to reject it
    # (a likelihood-ratio test at 5 %): the prior stays whole.
    few = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth=10.0).fit(
        X[[0, 0, 4]] + [[0, 0, 0], [4, -4, -2], [0, 0, 0]], y[[0, 0, 4]]
    )
    assert few.prior_weight_ == 0.2


def test_two_close_answers_that_agree_do_not_send_the_prior_to_the_floor():
    # The dip on persona-shift: two close answers that agree predict each other better the
    # lighter the prior, where the prior's people disagree; the isolated answers, named as
    # the prior names them, must speak for it, or one answer outvotes the prior far around.
    rng = np.random.default_rng(0)
    prior_X, prior_y = _two_colour_prior(rng, 200)
    mixed = np.array([130.0, 120, 50]) + rng.normal(0, 6, (40, 3))  # 70 % of people: red
    prior_X = np.vstack([prior_X, mixed])
    prior_y = np.concatenate([prior_y, np.where(rng.random(40) < 0.7, "red", "green")])
    X = np.array([[130.0, 120, 50], [132.0, 118, 50], [220.0, 40, 40], [40.0, 200, 60],
                  [205.0, 55, 45], [55.0, 185, 55]])  # fmt: skip
    y = np.array(["red", "red", "red", "green", "red", "green"])
    model = PriorParzenClassifier(
        prior_X=prior_X, prior_y=prior_y, bandwidth=10.0, prior_weight=0.2
    ).fit(X, y)
    assert model.prior_weight_ >= 0.2 / 4


def test_adapted_prior_needs_two_answers_to_judge():
    rng = np.random.default_rng(2)
    prior_X, prior_y = _two_colour_prior(rng)
    one = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth=10.0).fit(
        [[40.0, 200, 60]], ["brown"]
    )
    assert one.prior_weight_ == 0.2
    with pytest.raises(ValueError, match="adapt_weight must be True or False"):
        PriorParzenClassifier(
            prior_X=prior_X, prior_y=prior_y, bandwidth=10.0, adapt_weight="yes"
        ).fit([[40.0, 200, 60]], ["brown"])


def test_queries_weigh_the_answers_alone_while_names_use_the_prior_too():
    rng = np.random.default_rng(3)
    prior_X, prior_y = _two_colour_prior(rng)
    X = np.array([[40.0, 200, 60], [44.0, 196, 58], [220.0, 40, 40]])
    y = np.array(["brown", "brown", "red"])
    probe = rng.uniform(0, 255, (50, 3))
    model = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth=10.0).fit(X, y)
    alone = ParzenClassifier(bandwidth=model.bandwidth_).fit(X, y)
    assert list(model.classes_) == ["brown", "green", "red"]
    expected = np.zeros((len(probe), 3))
    expected[:, [0, 2]] = alone.predict_proba(probe)  # nobody answered "green"
    np.testing.assert_allclose(model.query_proba(probe), expected, atol=1e-12)
    assert not np.allclose(model.predict_proba(probe), expected)  # the prior speaks here
    asks_by_model = PriorParzenClassifier(
        prior_X=prior_X, prior_y=prior_y, bandwidth=10.0, query_from="model"
    ).fit(X, y)
    np.testing.assert_array_equal(asks_by_model.query_proba(probe), model.predict_proba(probe))
    # Before any answer there are only the prior's votes, whatever query_from says.
    before = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth=10.0).fit_prior()
    np.testing.assert_array_equal(before.query_proba(probe), before.predict_proba(probe))
    with pytest.raises(ValueError, match="query_from must be one of answers, model"):
        PriorParzenClassifier(
            prior_X=prior_X, prior_y=prior_y, bandwidth=10.0, query_from="prior"
        ).fit(X, y)


def test_prior_refuses_a_mismatched_prior_and_fit_prior_without_one():
    with pytest.raises(ValueError, match="prior_X has 3 features"):
        PriorParzenClassifier(prior_X=np.zeros((2, 3)), prior_y=["a", "b"]).fit(
            np.zeros((2, 2)), [0, 1]
        )
    with pytest.raises(ColourGymError, match="no prior"):
        PriorParzenClassifier().fit_prior()


def test_xkcd_prior_is_srgb_in_0_255_with_basic_terms():
    from colourgym.learners import xkcd_prior

    X, y = xkcd_prior()
    assert X.shape[1] == 3 and X.min() >= 0 and X.max() <= 255
    assert {"red", "green", "blue", "white", "black"} <= set(y)
    model = PriorParzenClassifier(prior_X=X, prior_y=y).fit_prior()
    assert list(model.predict([[230.0, 20, 20], [20.0, 40, 220]])) == ["red", "blue"]


def test_label_spreading_uses_the_unlabelled_pool():
    # A chain of unlabelled points links the "b" answer to the far end of the line.
    X = np.array([[float(i), 0.0] for i in range(0, 21)])
    y = np.full(21, np.nan, dtype=object)
    y[0], y[10] = "a", "b"
    semi = LabelSpreadingClassifier(gamma=20.0, alpha=0.9).fit(X, y)
    assert semi.transduction_[20] == "b" and semi.transduction_[1] == "a"
    assert semi.predict([[19.0, 0.0]])[0] == "b"


def test_svm_probabilities_follow_the_decision_values():
    X = np.array([[0.0, 0], [1.0, 0], [5.0, 0], [6.0, 0]])
    model = RBFSVMClassifier().fit(X, [0, 0, 1, 1])
    grid = np.linspace(-1, 7, 20)[:, None] * [1.0, 0.0]
    d = model.decision_function(grid)
    p = model.predict_proba(grid)[:, 1]
    assert np.all(np.diff(p)[np.diff(d) > 0] > 0)
    np.testing.assert_array_equal(model.predict(grid), (d > 0).astype(int))


def _stripes(rng, n, width):
    """Reds and greens in stripes ``width`` units wide along R: a fine pattern to resolve."""
    X = np.column_stack([rng.uniform(60, 200, n), 100 + rng.normal(0, 2, (n, 2))])
    y = np.where((X[:, 0] // width) % 2 == 0, "red", "green")
    return X, y


def test_auto_bandwidth_resolves_fine_patterns_and_smooths_coarse_ones():
    from colourgym.learners._parzen import BANDWIDTHS, select_bandwidth

    rng = np.random.default_rng(0)
    X, y = _stripes(rng, 1500, 6.0)
    fine = select_bandwidth(X, y)
    assert fine in BANDWIDTHS and fine <= 2.5  # a 10-unit kernel blurs 6-unit stripes away
    X, y = _two_colour_prior(rng, 300)  # two blobs far apart: every width names them right
    assert select_bandwidth(X, y) == BANDWIDTHS.max() == 10.0  # so the smoothest is kept
    # A fine pattern named by a model of the chosen width beats the old fixed 10 units.
    X, y = _stripes(rng, 1500, 6.0)
    probe_X, probe_y = _stripes(rng, 400, 6.0)
    auto = PriorParzenClassifier(prior_X=X, prior_y=y).fit_prior()  # the default
    fixed = PriorParzenClassifier(prior_X=X, prior_y=y, bandwidth=10.0).fit_prior()
    assert auto.bandwidth_ == select_bandwidth(X, y) <= 2.5 and fixed.bandwidth_ == 10.0
    assert auto.score(probe_X, probe_y) > fixed.score(probe_X, probe_y) + 0.2


def test_auto_bandwidth_is_the_same_model_as_its_width_given_and_is_repeatable():
    from colourgym.learners import _parzen

    rng = np.random.default_rng(1)
    prior_X, prior_y = _stripes(rng, 800, 10.0)
    X, y = _stripes(rng, 12, 10.0)
    auto = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth="auto").fit(X, y)
    given = PriorParzenClassifier(prior_X=prior_X, prior_y=prior_y, bandwidth=auto.bandwidth_).fit(
        X, y
    )
    probe = _stripes(rng, 100, 10.0)[0]
    np.testing.assert_array_equal(auto.predict_proba(probe), given.predict_proba(probe))
    assert auto.prior_weight_ == given.prior_weight_
    np.testing.assert_array_equal(auto.query_proba(probe), given.query_proba(probe))
    # Chosen from the samples alone: again from scratch, and for a copy of the prior.
    _parzen._SELECTED.clear()
    again = PriorParzenClassifier(prior_X=prior_X.copy(), prior_y=list(prior_y), bandwidth="auto")
    assert again.fit_prior().bandwidth_ == auto.bandwidth_


def test_auto_bandwidth_without_a_prior_is_the_plain_one_and_other_strings_are_refused():
    X, y = np.array([[10.0, 20, 30], [200.0, 20, 30]]), ["a", "b"]
    assert PriorParzenClassifier().fit(X, y).bandwidth_ == ParzenClassifier().bandwidth == 10.0
    with pytest.raises(ValueError, match=r"bandwidth must be > 0 or 'auto', got 'wide'"):
        PriorParzenClassifier(
            prior_X=np.zeros((2, 3)), prior_y=["a", "b"], bandwidth="wide"
        ).fit_prior()
    with pytest.raises(ValueError, match="bandwidth must be > 0 or 'auto', got -1"):
        PriorParzenClassifier(
            prior_X=np.zeros((2, 3)), prior_y=["a", "b"], bandwidth=-1
        ).fit_prior()
