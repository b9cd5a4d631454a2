"""Shared pieces of the baseline learners: one-class fallback, encoded labels, input checks."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import numpy as np
from sklearn import config_context
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.pipeline import Pipeline
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from colourgym.learners._fastpaths import ParamNamesOnce, answer_arrays_at_once
from colourgym.learners._validated import _VALIDATED, input_validated  # noqa: F401  (re-exported)


@contextlib.contextmanager
def validated_input() -> Iterator[None]:
    """Within: learners take plain float arrays as already checked (the active loop's refits).

    The active loop refits on a few rows of a pool it has checked once, so scikit-learn's input
    checks (dataframe detection, finiteness, target type, parameter constraints) cost more than
    the fits. Inside this context a learner of this package takes a C-ordered float64 ``X`` of
    two dimensions and a 1-D string ``y`` as they are, and scikit-learn runs with
    ``assume_finite`` and ``skip_parameter_validation``, its dataframe tests answering numpy
    arrays at once (:func:`~colourgym.learners._fastpaths.answer_arrays_at_once`, behind the
    gate of the private-code speed paths). Every other input still goes through
    the full checks, and the results are those of the checked path, bit for bit. Callers must
    pass only finite arrays they have checked, and hyperparameters checked by a fit outside
    the context.
    """
    answer_arrays_at_once()
    token = _VALIDATED.set(True)
    try:
        with config_context(assume_finite=True, skip_parameter_validation=True):
            yield
    finally:
        _VALIDATED.reset(token)


def _plain(X) -> bool:
    return (
        type(X) is np.ndarray and X.dtype == np.float64 and X.ndim == 2
        and X.shape[0] > 0 and X.shape[1] > 0 and X.flags.c_contiguous
    )  # fmt: skip


def check_fit_input(estimator, X, y) -> tuple[np.ndarray, np.ndarray]:
    """``validate_data(estimator, X, y)`` and ``check_classification_targets(y)``.

    Inside :func:`validated_input`, a plain float ``X`` and 1-D string ``y`` of its length are
    returned as they are (what the checks return for them), with ``n_features_in_`` set.
    """
    if (
        _VALIDATED.get() and _plain(X) and is_label_vector(y) and len(y) == len(X)
        and not hasattr(estimator, "feature_names_in_")
    ):  # fmt: skip
        estimator.n_features_in_ = X.shape[1]
        return X, y
    X, y = validate_data(estimator, X, y)
    check_classification_targets(y)
    return X, y


def check_prior(prior_X, prior_y, n_features: int) -> tuple[np.ndarray, np.ndarray]:
    """A pre-trained learner's prior as arrays: one label per sample, the answers' features."""
    from sklearn.utils.validation import check_array

    from colourgym.utils._errors import ColourGymError

    pX = check_array(prior_X)
    py = np.asarray(prior_y)
    if py.shape != (len(pX),):
        raise ColourGymError(f"prior_y has {py.shape} labels for {len(pX)} prior samples")
    if pX.shape[1] != n_features:
        raise ColourGymError(f"prior_X has {pX.shape[1]} features but X has {n_features}")
    return pX, py


def check_predict_input(estimator, X, *, reset: bool = False) -> np.ndarray:
    """``validate_data(estimator, X, reset=reset)``.

    Inside :func:`validated_input`, a plain float ``X`` (with the fitted number of features,
    unless ``reset``) is returned as it is, with ``n_features_in_`` set if ``reset``.
    """
    if (
        _VALIDATED.get() and _plain(X) and not hasattr(estimator, "feature_names_in_")
        and (reset or X.shape[1] == getattr(estimator, "n_features_in_", None))
    ):  # fmt: skip
        if reset:
            estimator.n_features_in_ = X.shape[1]
        return X
    return validate_data(estimator, X, reset=reset)


def is_label_vector(y) -> bool:
    """Whether ``y`` is a 1-D numpy array of strings: a classification target as it is."""
    return type(y) is np.ndarray and y.ndim == 1 and y.dtype.kind == "U"


def fit_estimator(estimator, X, y):
    """``estimator.fit(X, y)``; inside :func:`validated_input`, a pipeline step by step.

    Each step is fitted as :class:`~sklearn.pipeline.Pipeline` fits it (``fit_transform`` of
    each transformer, then ``fit`` of the last step), without its routing and bookkeeping.
    """
    if _VALIDATED.get() and isinstance(estimator, Pipeline):
        Xt = X
        for _, step in estimator.steps[:-1]:
            Xt = step.fit_transform(Xt, y)
        estimator.steps[-1][1].fit(Xt, y)
        return estimator
    return estimator.fit(X, y)


def call_estimator(estimator, method: str, X):
    """``estimator.method(X)``; inside :func:`validated_input`, a pipeline step by step."""
    if _VALIDATED.get() and isinstance(estimator, Pipeline):
        for _, step in estimator.steps[:-1]:
            X = step.transform(X)
        estimator = estimator.steps[-1][1]
    return getattr(estimator, method)(X)


def softmax(scores: np.ndarray) -> np.ndarray:
    """Row-wise softmax of ``(n, n_classes)`` scores, stable for large magnitudes.

    Parameters
    ----------
    scores
        Unnormalised log-probabilities.

    Returns
    -------
    numpy.ndarray
        Same shape; each row sums to 1.
    """
    z = scores - scores.max(axis=1, keepdims=True)
    np.exp(z, out=z)
    z /= z.sum(axis=1, keepdims=True)
    return z


def query_proba(model, X) -> np.ndarray:
    """The posteriors a query strategy weighs uncertainty by (``query_proba`` or ``predict_proba``).

    A learner whose names rest on more than the person's answers (a prior) may say that its
    uncertainty is the answers' alone (:class:`~colourgym.learners.PriorParzenClassifier`'s
    ``query_from``), so that questions go where this person has said little, not where the
    prior happens to be unsure. Columns follow ``model.classes_``.
    """
    method = getattr(model, "query_proba", None)
    return method(X) if method is not None else model.predict_proba(X)


class ProbaPredictMixin:
    """``predict`` as the most probable class of ``predict_proba``, for every learner."""

    def predict(self, X):
        """The most probable class of each sample.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            Labels from ``classes_``.
        """
        check_is_fitted(self)
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]


class WrappedClassifier(ParamNamesOnce, ProbaPredictMixin, ClassifierMixin, BaseEstimator):
    """Base of the learners that wrap a scikit-learn classifier.

    The active loop refits after every answer, so a learner is fitted on one sample, then two,
    often all of one class. Many scikit-learn classifiers refuse a single class; this base
    answers that class with probability 1 until a second class arrives, and otherwise fits the
    wrapped estimator (built by :meth:`_build`) on labels encoded as ``0..n_classes - 1``.

    Attributes
    ----------
    classes_ : ndarray
        Class labels, sorted.
    estimator_ : estimator or None
        The fitted wrapped classifier; ``None`` while only one class has been seen.
    """

    #: Whether a subclass's own ``_proba`` gives the wrapped estimator's ``predict_proba``
    #: (a faster way to the same numbers), so that converting the estimator converts it.
    proba_is_estimators = False

    def _build(self, X: np.ndarray, y: np.ndarray):
        """Return the unfitted wrapped estimator for encoded labels ``y`` (``X`` for sizes)."""
        raise NotImplementedError

    def _check_params(self) -> None:
        """Raise ``ValueError`` on bad hyperparameters (called at the start of ``fit``)."""

    def fit(self, X, y):
        """Fit on features ``X`` and labels ``y``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.
        y : array-like of shape (n_samples,)
            Class labels.

        Returns
        -------
        self
            The fitted learner.
        """
        X, y = check_fit_input(self, X, y)
        self._check_params()
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        if len(self.classes_) == 1:
            self.estimator_ = None
        else:
            self.estimator_ = fit_estimator(self._build(X, y_idx), X, y_idx)
        return self

    def _proba(self, X: np.ndarray) -> np.ndarray:
        """Class probabilities of validated ``X`` from the fitted wrapped estimator."""
        return call_estimator(self.estimator_, "predict_proba", X)

    def predict_proba(self, X):
        """Probability of each class, shape ``(n_samples, n_classes)``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            Rows sum to 1; columns follow ``classes_``.
        """
        check_is_fitted(self)
        X = check_predict_input(self, X)
        if self.estimator_ is None:
            return np.ones((len(X), 1))
        return self._proba(X)


def labelled_mask(y) -> np.ndarray:
    """Which samples of a pool label vector are labelled (not ``nan`` or ``None``).

    Parameters
    ----------
    y : array-like of shape (n_samples,)
        Labels, with ``np.nan`` (or ``None``) for each unlabelled sample.

    Returns
    -------
    numpy.ndarray
        Boolean mask, ``True`` where labelled.
    """
    y = np.asarray(y)
    if y.dtype.kind == "f":
        return ~np.isnan(y)
    if y.dtype.kind != "O":
        return np.ones(len(y), dtype=bool)
    return np.array([not (v is None or (isinstance(v, float) and v != v)) for v in y], bool)


def draws_random(estimator) -> bool:
    """Whether ``estimator``'s fit draws from its ``random_state``.

    Every registered learner takes ``random_state`` (``make_learner(name, random_state=0)``
    works for all), but most fit deterministically and ignore it (they set the class
    attribute ``_draws_random = False``). A caller that draws a seed from its own generator
    for each fit asks this first, so that its generator moves on only where a seed is used.

    Parameters
    ----------
    estimator
        A scikit-learn estimator.

    Returns
    -------
    bool
        ``True`` if it has a ``random_state`` parameter that its fit uses.
    """
    return "random_state" in estimator.get_params() and getattr(estimator, "_draws_random", True)
