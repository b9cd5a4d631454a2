"""A shared template for every registered strategy, plus strategy-specific tests."""

import inspect

import numpy as np
import pytest

from colourgym.learners import KNNClassifier, PaperKNNClassifier, SpheresClassifier, pool_posteriors
from colourgym.strategies import (
    MarginSampling,
    QueryStrategy,
    entropy_scores,
    least_confident_scores,
    list_strategies,
    margin_scores,
    select_top,
    vote_entropy,
)
from colourgym.strategies import make_strategy as _registry_make_strategy
from colourgym.utils import ColourGymError


def _pool(n=30, n_labelled=6, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.uniform(0, 255, (n, 3))
    y = np.full(n, np.nan, dtype=object)
    y[:n_labelled] = np.where(X[:n_labelled, 0] > 127, "red", "grey")
    return X, y


def make_strategy(name, **options):
    """The registry's, with a scripted order for the teacher (last pool sample first)."""
    if name == "teacher":
        options.setdefault("order", np.arange(199, -1, -1) % 30)
    return _registry_make_strategy(name, **options)


@pytest.fixture(params=list_strategies("pool"))
def name(request):
    return request.param


def test_picks_only_unlabelled_samples(name):
    X, y = _pool()
    picks = make_strategy(name, random_state=0).query(
        X, y, PaperKNNClassifier(random_state=0), batch_size=10
    )
    assert len(set(picks)) == 10 and min(picks) >= 6


def test_same_seed_same_picks(name):
    X, y = _pool()
    a = make_strategy(name, random_state=3).query(
        X, y, PaperKNNClassifier(random_state=0), batch_size=5
    )
    b = make_strategy(name, random_state=3).query(
        X, y, PaperKNNClassifier(random_state=0), batch_size=5
    )
    np.testing.assert_array_equal(a, b)


def test_candidates_restrict_the_picks(name):
    X, y = _pool()
    picks = make_strategy(name, random_state=0).query(
        X, y, PaperKNNClassifier(random_state=0), candidates=[20, 21, 22]
    )
    assert picks[0] in (20, 21, 22)


def test_return_utilities_has_nan_outside_candidates(name):
    X, y = _pool()
    _, util = make_strategy(name, random_state=0).query(
        X, y, PaperKNNClassifier(random_state=0), return_utilities=True
    )
    assert util.shape == (30,)
    assert np.isnan(util[:6]).all() and np.isfinite(util[6:]).all()


def test_cold_start_works_without_labels(name):
    X, y = _pool(n_labelled=0)
    assert (
        len(make_strategy(name, random_state=0).query(X, y, PaperKNNClassifier(random_state=0)))
        == 1
    )


def test_learner_is_not_modified(name):
    X, y = _pool()
    learner = SpheresClassifier()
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
        make_strategy(name, random_state=0).query(
            X, y, PaperKNNClassifier(random_state=0), **kwargs
        )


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
    picked = MarginSampling(random_state=0).query(X, y, SpheresClassifier(prior_radius=40.0))
    assert picked[0] == 3


def test_random_spreads_its_picks():
    X, y = _pool(n=200, n_labelled=0)
    s = make_strategy("random", random_state=0)
    picks = [s.query(X, y, PaperKNNClassifier(random_state=0))[0] for _ in range(50)]
    assert len(set(picks)) > 35


def test_registry_refuses_unknown_names_and_options():
    with pytest.raises(ColourGymError, match="valid strategies: density, diversity, eer, entropy"):
        make_strategy("uncertainty")
    with pytest.raises(ColourGymError, match="valid options: n_members, random_state"):
        make_strategy("qbc", members=3)
    assert set(list_strategies("pool")) | set(list_strategies("stream")) == set(list_strategies())
    assert list_strategies("stream") == ["stream-random", "stream-uncertainty"]


def test_same_cold_start_for_every_strategy():
    X, y = _pool(n=50, n_labelled=0)
    picks = {
        n: tuple(make_strategy(n, random_state=7).query(X, y, PaperKNNClassifier(random_state=0)))
        for n in list_strategies("pool")
    }
    assert len(set(picks.values())) == 1


def test_select_top_equals_a_full_lexsort():
    rng = np.random.default_rng(0)
    for _ in range(50):
        util = rng.integers(0, 4, 40).astype(float)
        util[rng.integers(40)] = np.nan
        keys = rng.random(40)
        for b in (1, 3, 17, 40):
            expected = np.lexsort((keys, -np.where(np.isnan(util), -np.inf, util)))[:b]
            np.testing.assert_array_equal(select_top(util, keys, b), expected)


def test_uncertainty_scores_known_values():
    p = np.array([[0.5, 0.5], [1.0, 0.0], [0.7, 0.3]])
    np.testing.assert_allclose(least_confident_scores(p), [0.5, 0.0, 0.3])
    np.testing.assert_allclose(
        entropy_scores(p), [np.log(2), 0.0, -(0.7 * np.log(0.7) + 0.3 * np.log(0.3))]
    )
    votes = np.array([[0, 0, 1], [0, 1, 1], [0, 1, 1], [0, 0, 1]])
    np.testing.assert_allclose(vote_entropy(votes, 2), [0.0, np.log(2), 0.0])
    for f in (least_confident_scores, entropy_scores):
        with pytest.raises(ColourGymError):
            f(np.ones(3))


# A hand-made pool: two answered ends of a line and three unanswered points; the middle one
# (index 3) is where every uncertainty measure peaks.
_LINE_X = np.array([[0.0, 0, 0], [200.0, 200, 200], [10.0, 10, 10], [100.0, 100, 100], [190.0] * 3])
_LINE_Y = np.array(["grey", "white", np.nan, np.nan, np.nan], dtype=object)


@pytest.mark.parametrize("name", ["margin", "least-confident", "entropy", "density", "eer"])
def test_uncertainty_strategies_pick_the_point_between_two_classes(name):
    picked = make_strategy(name, random_state=0).query(
        _LINE_X, _LINE_Y, SpheresClassifier(prior_radius=40.0)
    )
    assert picked[0] == 3


def test_qbc_picks_where_the_committee_disagrees():
    # Two tight answered clusters; bootstrap members of a 1-NN disagree most between them.
    X = np.array([[0.0, 0, 0], [1.0, 0, 0], [100.0, 0, 0], [101.0, 0, 0], [-5.0, 0, 0],
                  [50.5, 0, 0], [106.0, 0, 0]])  # fmt: skip
    y = np.array(["a", "a", "b", "b", np.nan, np.nan, np.nan], dtype=object)
    s = make_strategy("qbc", n_members=25, random_state=0)
    _, util = s.query(X, y, KNNClassifier(n_neighbors=1), return_utilities=True)
    assert np.nanargmax(util) == 5 and util[5] > max(util[4], util[6])


def test_density_prefers_the_crowded_uncertain_point():
    # Two points equally uncertain (on the boundary); one sits in a crowd of unlabelled ones.
    X = np.array([[0.0, 0, 0], [100.0, 0, 0], [50.0, 50, 0], [50.0, -50, 0]]
                 + [[50.0, 50 + d, 0] for d in (1, 2, -1, -2, 3)])  # fmt: skip
    y = np.array(["a", "b"] + [np.nan] * 7, dtype=object)
    picked = make_strategy("density", random_state=0).query(
        X, y, SpheresClassifier(prior_radius=30.0), candidates=[2, 3]
    )
    assert picked[0] == 2


def test_coreset_picks_the_farthest_points_in_turn():
    X = np.array([[0.0, 0, 0], [1.0, 0, 0], [50.0, 0, 0], [100.0, 0, 0], [99.0, 0, 0]])
    y = np.array(["a", np.nan, np.nan, np.nan, np.nan], dtype=object)
    picks = make_strategy("diversity", random_state=0).query(
        X, y, PaperKNNClassifier(), batch_size=2
    )
    assert list(picks) == [3, 2]


def test_kmeans_batch_covers_both_clusters():
    rng = np.random.default_rng(0)
    X = np.vstack([[[0.0, 0, 0]], rng.normal(0, 1, (20, 3)), rng.normal(100, 1, (20, 3))])
    y = np.array(["a"] + [np.nan] * 40, dtype=object)
    picks = make_strategy("diversity", method="kmeans", random_state=0).query(
        X, y, PaperKNNClassifier(), batch_size=2
    )
    assert sorted(p > 20 for p in picks) == [False, True]


def test_strategies_read_incremental_pool_posteriors():
    rng = np.random.default_rng(1)
    X = rng.uniform(0, 255, (300, 3))
    y = np.full(300, np.nan, dtype=object)
    pool = pool_posteriors(KNNClassifier(n_neighbors=3), X)
    for i in range(12):
        label = "red" if X[i, 0] > 127 else "grey"
        y[i] = label
        pool.add(i, label)
    for name in ("margin", "entropy", "least-confident"):
        a = make_strategy(name, random_state=5).query(X, y, pool, batch_size=4)
        b = make_strategy(name, random_state=5).query(
            X, y, KNNClassifier(n_neighbors=3), batch_size=4
        )
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("kwargs", [{"uncertainty": "nope"}, {"method": "nope"}])
def test_bad_strategy_options_fail_clearly(kwargs):
    name = "density" if "uncertainty" in kwargs else "diversity"
    with pytest.raises(ColourGymError, match="valid"):
        make_strategy(name, **kwargs)


# Stream strategies: decide per arrival within a budget.


@pytest.fixture(params=list_strategies("stream"))
def stream_name(request):
    return request.param


def test_stream_asks_within_the_budget(stream_name):
    X, y = _pool(n=400, n_labelled=6)
    s = make_strategy(stream_name, query_rate=0.1, random_state=0)
    asked = [
        len(s.query(X, y, SpheresClassifier(), candidates=[i], batch_size=1)) for i in range(6, 400)
    ]
    assert 0 < sum(asked) <= 0.1 * 394
    assert s.n_seen_ == 394 and s.n_asked_ == sum(asked)


def test_stream_same_seed_same_decisions(stream_name):
    X, y = _pool(n=200)
    a = make_strategy(stream_name, query_rate=0.2, random_state=4).query(
        X, y, SpheresClassifier(), batch_size=50
    )
    b = make_strategy(stream_name, query_rate=0.2, random_state=4).query(
        X, y, SpheresClassifier(), batch_size=50
    )
    np.testing.assert_array_equal(a, b)
    assert len(a) and min(a) >= 6


def test_stream_refuses_a_bad_query_rate(stream_name):
    with pytest.raises(ColourGymError, match=r"query_rate must be within \(0, 1\], got 0.0"):
        make_strategy(stream_name, query_rate=0.0)


def test_stream_takes_its_old_argument_name_with_a_warning(stream_name):
    X, y = _pool(n=200)
    with pytest.warns(DeprecationWarning, match=r"budget=\.\.\.\) is deprecated: use query_rate"):
        old = make_strategy(stream_name, budget=0.2, random_state=4)
    new = make_strategy(stream_name, query_rate=0.2, random_state=4)
    assert old.query_rate == 0.2
    np.testing.assert_array_equal(old.query(X, y, SpheresClassifier(), batch_size=50),
                                  new.query(X, y, SpheresClassifier(), batch_size=50))  # fmt: skip
    with pytest.raises(ColourGymError, match="not both"):
        make_strategy(stream_name, budget=0.2, query_rate=0.3)


def test_stream_uncertainty_asks_the_uncertain_arrival():
    s = make_strategy("stream-uncertainty", query_rate=1.0, threshold=0.9, random_state=0)
    arrivals = [2, 3]  # 2 is near the grey answer (confident), 3 halfway (uncertain)
    asked = s.query(_LINE_X, _LINE_Y, SpheresClassifier(prior_radius=40.0), candidates=arrivals,
                    batch_size=2)  # fmt: skip
    assert list(asked) == [3]


def test_teacher_order_takes_each_name_in_turn_clearest_first():
    from colourgym.strategies import teacher_order

    names = np.array(["red", "blue", "red", "blue", "red"])
    confidence = np.array([0.5, 0.9, 0.8, 0.6, 0.7])
    # Blue has the clearest example (0.9), so blue goes first, then red, in turn.
    np.testing.assert_array_equal(teacher_order(names, confidence), [1, 2, 3, 4, 0])


def test_teacher_follows_its_order_and_needs_one():
    X, y = _pool()
    s = _registry_make_strategy("teacher", order=[7, 3, 12], random_state=0)
    picks = list(s.query(X, y, PaperKNNClassifier(random_state=0), batch_size=3))
    assert picks[:2] == [7, 12] and picks[2] >= 6  # 3 is already answered; then any other
    with pytest.raises(ColourGymError, match="order="):
        _registry_make_strategy("teacher").query(X, y, PaperKNNClassifier())
