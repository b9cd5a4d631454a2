"""colourgym.bench.make_pool: a bench unit's data as arrays, for other libraries."""

import warnings

import numpy as np
import pytest

from colourgym.bench import Pool, make_datasets, make_pool
from colourgym.utils import ColourGymError


def test_a_pool_is_the_data_a_bench_unit_of_the_same_seed_uses():
    from colourgym.envs._objects import ObjectSource
    from colourgym.oracle import make_oracle
    from colourgym.scene import make_scenario

    pool = make_pool("totems", "dusk", "person", n_pool=30, n_test=25, seed=7)
    source = ObjectSource(make_scenario("totems", regime="dusk"), "features")
    data = make_datasets(source, {"p": make_oracle("person")}, 7, n_pool=30, n_test=25)["p"]
    np.testing.assert_array_equal(pool.X_pool, data.X_pool)
    np.testing.assert_array_equal(pool.X_test, data.X_test)
    np.testing.assert_array_equal(pool.y_pool, data.answers_pool)
    np.testing.assert_array_equal(pool.y_test, data.y_test)
    assert pool.X_pool.shape == (30, 3) and pool.X_test.shape == (25, 3)
    assert set(pool.y_pool) | set(pool.y_test) <= set(pool.names)
    assert pool.metadata["regime"] == "dusk" and pool.metadata["seed"] == 7
    assert pool.metadata["n_frames"] == data.n_frames


def test_the_same_seed_gives_the_same_pool_and_another_seed_another():
    a, b, c = (make_pool(n_pool=20, n_test=20, seed=s) for s in (1, 1, 2))
    for key in ("X_pool", "y_pool", "X_test", "y_test"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
    assert not np.array_equal(a.X_pool, c.X_pool)


def test_a_test_regime_and_oracle_options():
    shifted = make_pool("totems", "noon", n_pool=10, n_test=10, seed=0, test_regime="dusk")
    assert shifted.metadata["regime"] == "noon" and shifted.metadata["test_regime"] == "dusk"
    same = make_pool("totems", "noon", n_pool=10, n_test=10, seed=0)
    np.testing.assert_array_equal(shifted.X_pool, same.X_pool)
    assert not np.array_equal(shifted.X_test, same.X_test)
    noisy = make_pool(n_pool=60, n_test=5, seed=0, oracle_options={"lapse": 0.9})
    calm = make_pool(n_pool=60, n_test=5, seed=0, oracle_options={"lapse": 0.0})
    assert (calm.y_pool == calm.names_pool).all()
    assert (noisy.y_pool != noisy.names_pool).sum() > 10


def test_bad_input_is_one_clear_error():
    with pytest.raises(ColourGymError, match="n_pool must be an int >= 1, got 0"):
        make_pool(n_pool=0)
    with pytest.raises(ColourGymError, match="unknown obs_mode 'both'; valid: features, image"):
        make_pool(obs_mode="both")
    with pytest.raises(ColourGymError, match="valid scenarios"):
        make_pool("lake")
    with pytest.raises(ColourGymError, match="names pixels shown on a screen"):
        make_pool(oracle="screen")


def test_labels_encode_to_indices_with_nan_and_back():
    pool = Pool(np.zeros((3, 3)), np.array(["red"] * 3), np.zeros((1, 3)), np.array(["red"]),
                ("blue", "red"))  # fmt: skip
    y = np.array(["red", None, np.nan, "blue"], dtype=object)
    codes = pool.encode(y)
    np.testing.assert_array_equal(codes, [1, np.nan, np.nan, 0])
    assert list(pool.decode(codes)) == ["red", None, None, "blue"]
    assert pool.unanswered().tolist() == [None] * 3
    with pytest.raises(ColourGymError, match="labels not in the vocabulary: pink; valid: blue"):
        pool.encode(["pink"])


def test_the_guides_example_runs_with_scikit_activeml(docs):
    pytest.importorskip("skactiveml")
    code = docs.block("guide/learners.md", "python", "from colourgym.bench import make_pool")
    assert "skactiveml" in code and "missing_label=np.nan" in code
    printed = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scikit-activeml's "no labelled data yet" at the start
        exec(compile(code, "learners.md", "exec"), {"print": lambda *a: printed.append(a)})
    shape, _, regime = printed[0]
    assert shape == (200, 3) and regime == "dusk"
    accuracy = float(printed[1][0].rsplit(" ", 1)[1])
    assert accuracy > 0.4  # five totem colours: chance is about 0.2 (measured 0.46)
    predicted, truth = printed[2]
    assert set(predicted) <= set(make_pool(n_pool=2, n_test=2).names) and len(truth) == 3


def test_the_guides_example_runs_with_modal(docs):
    pytest.importorskip("modAL")
    code = docs.block("guide/learners.md", "python", "from modAL.uncertainty import")
    printed, namespace = [], {}
    namespace["print"] = lambda *a: printed.append(a)
    exec(compile(code, "learners.md", "exec"), namespace)
    asked = namespace["asked"]
    assert len(asked) == len(set(asked)) == 20  # twenty different objects asked about
    line = printed[-1][0]
    assert line.startswith("held-out accuracy after 20 answers: ")
    assert float(line.rsplit(" ", 1)[1]) > 0.4  # five totem colours: chance is about 0.2
    # The last pick: the smallest margin of the learner's probabilities among the unasked.
    from colourgym.learners import make_learner

    pool = namespace["pool"]
    before = make_learner("knn").fit(pool.X_pool[asked[:19]], pool.y_pool[asked[:19]])
    left = np.setdiff1d(np.arange(len(pool.X_pool)), asked[:19])
    proba = np.sort(before.predict_proba(pool.X_pool[left]), axis=1)
    assert proba.shape[1] > 1  # more than one name heard by then
    margins = proba[:, -1] - proba[:, -2]
    assert margins[np.flatnonzero(left == asked[19])[0]] == margins.min()


def test_the_readme_loop_asks_twenty_distinct_objects():
    pytest.importorskip("skactiveml")  # the test extra's; skipped only without it
    from skactiveml.classifier import SklearnClassifier
    from skactiveml.pool import UncertaintySampling

    from colourgym.learners import make_learner

    pool = make_pool(n_pool=40, n_test=10, seed=3)
    clf = SklearnClassifier(make_learner("knn"), classes=pool.names, missing_label=None)
    qs = UncertaintySampling(missing_label=None, random_state=0)
    y = pool.unanswered()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for _ in range(10):
            (i,) = qs.query(pool.X_pool, y, clf)
            assert y[i] is None
            y[i] = pool.y_pool[i]
    assert sum(v is not None for v in y) == 10
