"""The metrics against the maintained libraries that compute the same things."""

import warnings

import numpy as np
import pytest

from colourgym.bench import bootstrap_ci, confusion_matrix

NAMES = np.array(["grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow"])


def _labels(rng, n=60):
    y = NAMES[rng.integers(0, 9, n)]
    pred = np.where(rng.uniform(size=n) < 0.6, y, NAMES[rng.integers(0, 9, n)])
    return y, pred


def test_confusion_matrix_is_scikit_learns_and_refuses_unknown_labels():
    rng = np.random.default_rng(0)
    y, pred = _labels(rng)
    cm = confusion_matrix(y, pred, list(NAMES))
    counted = np.zeros((9, 9), dtype=int)
    index = {c: i for i, c in enumerate(NAMES)}
    for a, b in zip(y, pred, strict=True):
        counted[index[a], index[b]] += 1
    np.testing.assert_array_equal(cm, counted)
    assert cm.dtype.kind == "i" and cm.sum() == len(y)
    with pytest.raises(ValueError, match="labels not in classes: pink"):
        confusion_matrix(["red"], ["pink"], ["red"])
    assert confusion_matrix([], [], ["red", "blue"]).tolist() == [[0, 0], [0, 0]]


def test_the_runners_balanced_accuracy_is_scikit_learns_to_the_bit():
    # Kept hand-written: scikit-learn's takes ~15x longer per call, and it is called after
    # every answer of every run. Equal to the bit, classes only in the prediction included.
    from sklearn.metrics import balanced_accuracy_score

    from colourgym.bench._runner import _scores

    class Fixed:
        def __init__(self, pred):
            self.pred = pred

        def predict(self, X):
            return self.pred

    rng = np.random.default_rng(1)
    for trial in range(300):
        y, pred = _labels(rng, int(rng.integers(5, 120)))
        if trial % 4 == 0:
            pred[:] = NAMES[0]
        data = type("D", (), {"y_test": y, "X_test": None, "answers_test": None})
        _, _, ours = _scores(Fixed(pred), data)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "y_pred contains classes not in y_true"
            assert ours == balanced_accuracy_score(y, pred)


def test_bootstrap_intervals_are_scipys_percentile_intervals():
    # The same resamples (the same generator draws the same indices) and the same percentile
    # interval; kept hand-written because scipy averages each resample in another order, and
    # means of answers counted to a few decimals often sit on a rounding edge: one in about
    # 200 intervals differs in the third decimal, which the tables print.
    import inspect

    from scipy import stats

    # scipy took the generator as random_state until 1.15, as rng since
    seeded = "rng" if "rng" in inspect.signature(stats.bootstrap).parameters else "random_state"
    rng = np.random.default_rng(2)
    for trial in range(40):
        x = rng.uniform(0, 1, int(rng.integers(3, 40)))
        est, lo, hi = bootstrap_ci(x, n_boot=1000, seed=trial)
        ref = stats.bootstrap((x,), np.mean, n_resamples=1000, method="percentile",
                              **{seeded: np.random.default_rng(trial)})  # fmt: skip
        assert est == pytest.approx(x.mean(), abs=1e-15)
        assert lo == pytest.approx(ref.confidence_interval.low, abs=1e-12)
        assert hi == pytest.approx(ref.confidence_interval.high, abs=1e-12)
        # With a statistic of paired arrays: resampled together, as scipy's paired=True.
        a, b = x, rng.uniform(0, 1, len(x))

        def median_diff(u, v):
            return float(np.median(u - v))

        _, lo, hi = bootstrap_ci((a, b), median_diff, n_boot=300, seed=trial)
        ref = stats.bootstrap(
            (a, b), median_diff, n_resamples=300, method="percentile", paired=True,
            vectorized=False, **{seeded: np.random.default_rng(trial)},
        )  # fmt: skip
        assert lo == pytest.approx(ref.confidence_interval.low, abs=1e-12)
        assert hi == pytest.approx(ref.confidence_interval.high, abs=1e-12)
