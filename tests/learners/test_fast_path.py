"""The active loop's fast path (validated_input) gives the checked path's results, bit for bit."""

import os

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.neighbors import KNeighborsClassifier

from colourgym.learners import list_learners, make_learner, select_k
from colourgym.learners._base import input_validated, validated_input

LEARNERS = [name for name in list_learners() if name != "prior"]


def _data(seed, n=24, n_classes=4):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, 255, size=(n_classes, 3))
    codes = np.arange(n) % n_classes
    X = centres[codes] + rng.normal(0, 20, size=(n, 3))
    y = np.array([f"c{c}" for c in codes])
    return X, y, rng.uniform(0, 255, size=(40, 3))


def _outputs(model, X_test):
    out = [model.predict(X_test), model.predict_proba(X_test)]
    if hasattr(model, "query_proba"):
        out.append(model.query_proba(X_test))
    if hasattr(model, "decision_function"):
        out.append(model.decision_function(X_test))
    return out


@pytest.mark.parametrize("name", LEARNERS)
@pytest.mark.parametrize("n", [1, 3, 8, 24])
def test_fast_path_equals_checked_path(name, n):
    X, y, X_test = _data(n)
    X, y = X[:n], y[:n]
    learner = make_learner(name, random_state=7)
    if name == "label-spreading":  # fitted on the pool, nan where unanswered
        y_pool = np.full(len(X_test) + n, np.nan, dtype=object)
        y_pool[:n] = y
        X = np.vstack([X, X_test])
        y = y_pool
    plain = clone(learner).fit(X, y)
    expected = _outputs(plain, X_test)
    with validated_input():
        assert input_validated()
        fast = clone(learner).fit(X, y)
        got = _outputs(fast, X_test)
    assert not input_validated()
    assert len(got) == len(expected)
    for a, b in zip(expected, got, strict=True):
        assert a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)  # exact: same bits, not close
    assert fast.n_features_in_ == plain.n_features_in_ == X.shape[1]


@pytest.mark.parametrize("name", LEARNERS)
def test_public_fit_and_predict_still_refuse_bad_input(name):
    X, y, X_test = _data(0)
    bad = X.copy()
    bad[2, 1] = np.nan
    learner = make_learner(name, random_state=0)
    with pytest.raises(ValueError, match="NaN"):
        clone(learner).fit(bad, y)
    model = clone(learner).fit(X, y)
    with pytest.raises(ValueError, match="NaN"):
        model.predict(np.vstack([X_test, bad]))
    with pytest.raises(ValueError, match="features"):
        model.predict_proba(X_test[:, :2])
    # Inside the fast path, input that is not a plain float array is still checked in full.
    with validated_input(), pytest.raises(ValueError, match="features"):
        model.predict_proba(X_test[:, :2])


def _select_k_refitting(X, y, k_values, random_state):
    """The K search with one k-NN fitted per K, as the seed paper describes it."""
    from sklearn.utils import check_random_state

    rng = check_random_state(random_state)
    n_val = max(1, int(round(len(y) * 0.25)))
    order = rng.permutation(len(y))
    val, train = order[:n_val], order[n_val:]
    scores = {}
    for k in k_values:
        if k > len(train):
            break
        model = KNeighborsClassifier(n_neighbors=k).fit(X[train], y[train])
        scores[k] = float(np.mean(model.predict(X[val]) == y[val]))
    return max(scores, key=lambda k: (scores[k], -k)), scores


@pytest.mark.parametrize("seed", range(40))
def test_select_k_equals_one_fit_per_k(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 50))
    X = rng.normal(size=(n, int(rng.integers(1, 4))))
    if seed % 3 == 0:
        X = np.round(X, 1)  # distance ties at the K-th neighbour
    if seed % 4 == 0:
        X[: n // 2] = X[0]  # duplicate points
    y = rng.choice(["a", "b", "c"], size=n)
    assert select_k(X, y, k_values=range(1, 11), random_state=seed) == _select_k_refitting(
        X, y, range(1, 11), seed
    )


def _scaled_data(seed):
    rng = np.random.default_rng(seed)
    n, d = int(rng.integers(2, 40)), int(rng.integers(1, 12))
    X = rng.normal(size=(n, d))
    if seed % 5 == 0:
        X = np.round(X, 1)  # ties between thresholds
    n_classes = 2 if seed % 3 == 0 else int(rng.integers(2, 7))
    y = np.arange(n) % n_classes  # every class present, encoded as the learners encode them
    rng.shuffle(y)
    return X, y, rng.normal(size=(30, d))


def _gate_open() -> bool:
    from colourgym.learners._fastpaths import fast_paths

    return fast_paths()


#: The tests that drive a private-code path directly: only where the gate would open it.
needs_gate = pytest.mark.skipif(not _gate_open(), reason="scikit-learn or scipy is not the "
                                "release the private-code paths are checked against")  # fmt: skip


@needs_gate
@pytest.mark.parametrize("seed", range(12))
def test_forest_built_in_turn_equals_scikit_learn(seed):
    from sklearn.ensemble import RandomForestClassifier

    from colourgym.learners._fastpaths import _Forest

    X, y, X_test = _scaled_data(seed)
    options = {"n_estimators": 1 + seed % 12, "random_state": seed}
    if seed % 4 == 1:
        options["max_depth"] = 2
    if seed % 4 == 2:
        options.update(criterion="entropy", max_features=None, min_samples_leaf=2)
    if seed % 4 == 3:
        options.update(min_samples_split=0.3, min_samples_leaf=0.1, max_features=0.5)
    plain = RandomForestClassifier(**options).fit(X, y)
    with validated_input():
        fast = _Forest(**options).fit(X, y)
        direct = _Forest(**options)._fit_in_turn(X, y)  # the fast path, whatever the version
    assert not hasattr(fast, "_tree_params")
    assert direct._plain_fit(None) and direct._plain_trees()  # these options take it
    np.testing.assert_array_equal(plain.predict_proba(X_test), direct.predict_proba(X_test))
    np.testing.assert_array_equal(fast.classes_, plain.classes_)
    assert fast.n_classes_ == plain.n_classes_ and fast.n_outputs_ == plain.n_outputs_
    assert len(fast.estimators_) == len(plain.estimators_)
    for a, b in zip(plain.estimators_, fast.estimators_, strict=True):
        assert a.get_params() == b.get_params()  # the same random_state drawn for each tree
        np.testing.assert_array_equal(a.classes_, b.classes_)
        assert a.classes_.dtype == b.classes_.dtype
        assert (a.n_classes_, a.n_outputs_, a.max_features_, a.n_features_in_) == (
            b.n_classes_, b.n_outputs_, b.max_features_, b.n_features_in_
        )  # fmt: skip
        for field in ("feature", "threshold", "value", "children_left", "n_node_samples"):
            np.testing.assert_array_equal(getattr(a.tree_, field), getattr(b.tree_, field))
    np.testing.assert_array_equal(plain.predict_proba(X_test), fast.predict_proba(X_test))


@pytest.mark.parametrize("seed", range(12))
def test_mlp_lbfgs_driven_directly_equals_scikit_learn(seed):
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPClassifier

    from colourgym.learners._fastpaths import _MLP

    X, y, X_test = _scaled_data(seed)
    layers = [(8,), (32,), (6, 5)][seed % 3]
    options = dict(hidden_layer_sizes=layers, alpha=1e-3, solver="lbfgs", random_state=seed)
    options["max_iter"] = [500, 7, 60][seed % 3]  # also stopped by the iteration limit
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        plain = MLPClassifier(**options).fit(X, y)
        with validated_input():
            fast = _MLP(**options).fit(X, y)
    assert fast.n_iter_ == plain.n_iter_
    assert fast.loss_ == plain.loss_
    for a, b in zip(plain.coefs_ + plain.intercepts_, fast.coefs_ + fast.intercepts_, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(plain.predict_proba(X_test), fast.predict_proba(X_test))


@pytest.mark.parametrize("name", ["logreg", "rf", "mlp"])
def test_dataframes_keep_their_checks_inside_the_fast_path(name):
    pd = pytest.importorskip("pandas")
    X, y, X_test = _data(3)
    frame = pd.DataFrame(X, columns=["r", "g", "b"])
    learner = make_learner(name, random_state=1)
    plain = clone(learner).fit(frame, y)
    with validated_input():
        fast = clone(learner).fit(frame, y)
        np.testing.assert_array_equal(fast.feature_names_in_, ["r", "g", "b"])
        with pytest.warns(UserWarning, match="feature names"):  # named fit, unnamed predict
            fast.predict_proba(X_test)
    np.testing.assert_array_equal(plain.feature_names_in_, fast.feature_names_in_)
    test_frame = pd.DataFrame(X_test, columns=["r", "g", "b"])
    np.testing.assert_array_equal(plain.predict_proba(test_frame), fast.predict_proba(test_frame))


@needs_gate
@pytest.mark.parametrize("seed", range(8))
def test_lbfgsb_loop_equals_scipy_minimize(seed):
    from scipy.optimize import minimize, rosen, rosen_der

    from colourgym.learners._fastpaths import _lbfgsb

    x0 = np.random.default_rng(seed).normal(size=2 + seed)
    maxiter = [1000, 5][seed % 2]  # converged, and stopped by the iteration limit

    def fun(x):
        return rosen(x), rosen_der(x)

    options = {"maxfun": 15000, "maxiter": maxiter, "gtol": 1e-5}
    want = minimize(fun, x0, method="L-BFGS-B", jac=True, options=options)
    x, f, nit, status, message = _lbfgsb(fun, x0, **options)
    np.testing.assert_array_equal(x, want.x)
    assert (f, nit, status, message) == (want.fun, want.nit, want.status, want.message)


@pytest.mark.parametrize("name", list_learners())
def test_parameter_names_kept_per_class_equal_scikit_learns(name):
    from sklearn.base import BaseEstimator

    from colourgym.learners._fastpaths import ParamNamesOnce

    learner = make_learner(name)
    cls = type(learner)
    assert issubclass(cls, ParamNamesOnce)
    read = BaseEstimator._get_param_names.__func__(cls)  # from the signature, each time
    assert cls._get_param_names() == read
    cls._get_param_names().append("not-a-parameter")  # a copy: the kept names stay as read
    assert cls._get_param_names() == read
    assert clone(learner).get_params() == learner.get_params()


@pytest.mark.parametrize("seed", range(30))
def test_k_nn_vote_equals_scikit_learns_predict(seed):
    from colourgym.learners._knn import _vote

    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(2, 40)), int(rng.integers(1, 12))
    X = np.round(rng.normal(size=(n, 2)), 1)  # ties in distance
    y = rng.choice(["a", "b", "c", "d"][: 2 + seed % 3], size=n)  # ties in the vote
    X_test = np.round(rng.normal(size=(50, 2)), 1)
    model = KNeighborsClassifier(n_neighbors=min(k, n)).fit(X, y)
    assert model._fit_method == ("brute" if min(k, n) >= n // 2 else "kd_tree")  # both paths
    np.testing.assert_array_equal(_vote(model, X_test), model.predict(X_test))
    learner = make_learner("paper-knn", random_state=seed).fit(X, y)
    np.testing.assert_array_equal(learner.predict(X_test), learner.knn_.predict(X_test))


def test_one_gate_opens_every_private_path_only_for_the_tested_releases(monkeypatch):
    import scipy
    import sklearn

    from colourgym.learners import _fastpaths

    status = _fastpaths.fast_paths_status()
    assert set(status) == {"enabled", "reason", "tested_with", "installed"}
    assert status["installed"] == {"scikit-learn": sklearn.__version__, "scipy": scipy.__version__}
    tested = all(
        ".".join(status["installed"][k].split(".")[:2]) == v
        for k, v in _fastpaths.TESTED_WITH.items()
    )  # fmt: skip
    assert status["enabled"] == (tested and os.environ.get(_fastpaths.ENV_VAR) != "0")
    try:
        _fastpaths.fast_paths_status.cache_clear()
        monkeypatch.setattr(sklearn, "__version__", "1.99.0")
        off = _fastpaths.fast_paths_status()
        assert not off["enabled"] and not _fastpaths.fast_paths()
        assert "scikit-learn 1.99.0 is not the tested" in off["reason"]
        _fastpaths.fast_paths_status.cache_clear()
        monkeypatch.undo()
        monkeypatch.setenv(_fastpaths.ENV_VAR, "0")
        assert _fastpaths.fast_paths_status()["reason"] == f"{_fastpaths.ENV_VAR}=0"
    finally:
        _fastpaths.fast_paths_status.cache_clear()


def test_a_closed_gate_keeps_every_fit_on_the_public_paths(monkeypatch):
    """With the gate closed no private path runs, and the results are the same."""
    import warnings

    from sklearn.base import BaseEstimator
    from sklearn.exceptions import ConvergenceWarning

    from colourgym.learners import _fastpaths

    X, y, X_test = _data(5, n=16)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ConvergenceWarning)
        with validated_input():
            fast = {n: _outputs(clone(make_learner(n, random_state=3)).fit(X, y), X_test)
                    for n in ("mlp", "rf", "logreg")}  # fmt: skip

        def refuse(*args, **kwargs):
            raise AssertionError("a private path ran with the gate closed")

        monkeypatch.setattr(_fastpaths, "fast_paths", lambda: False)
        monkeypatch.setattr(_fastpaths, "_lbfgsb", refuse)
        monkeypatch.setattr(_fastpaths, "_TreeGrower", refuse)
        monkeypatch.setattr(_fastpaths, "_init_parameters", refuse)
        with validated_input():
            for name, want in fast.items():
                got = _outputs(clone(make_learner(name, random_state=3)).fit(X, y), X_test)
                for a, b in zip(want, got, strict=True):
                    np.testing.assert_array_equal(a, b)
    cls = type(make_learner("mlp"))
    assert cls._get_param_names() == BaseEstimator._get_param_names.__func__(cls)
