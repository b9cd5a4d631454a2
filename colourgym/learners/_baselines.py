"""Baseline learners that wrap scikit-learn classifiers for the active loop."""

from __future__ import annotations

import warnings

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.naive_bayes import GaussianNB
from sklearn.neighbors import NearestCentroid
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import PolynomialFeatures, StandardScaler
from sklearn.svm import SVC
from sklearn.utils.validation import check_is_fitted

from colourgym.learners._base import (
    WrappedClassifier,
    call_estimator,
    check_fit_input,
    check_predict_input,
    input_validated,
    softmax,
)
from colourgym.learners._fastpaths import _MLP, _Forest


class NearestCentroidClassifier(WrappedClassifier):
    """Nearest class mean, Euclidean (scikit-learn's ``NearestCentroid``).

    Probabilities are ``softmax(-d^2 / (2 s^2))`` over the squared distances ``d^2`` to the
    centroids, with ``s^2`` the pooled within-class variance per feature (the overall
    variance while every class has one sample, 1 if that is zero too), so the most probable
    class is the nearest centroid. scikit-learn's own ``predict_proba`` divides by the
    within-class variance and is undefined while every class has one sample.

    Parameters
    ----------
    shrink_threshold
        Shrinks the centroids towards the overall mean (nearest shrunken centroids);
        ``None`` keeps the plain means.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(self, *, shrink_threshold: float | None = None, random_state=None) -> None:
        self.shrink_threshold = shrink_threshold
        self.random_state = random_state

    def _build(self, X, y):
        return NearestCentroid(shrink_threshold=self.shrink_threshold)

    def fit(self, X, y):
        """Fit the centroids and the spread used for probabilities.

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
        Xv, yv = check_fit_input(self, X, y)
        if np.all(Xv == Xv[0]) and len(np.unique(yv)) > 1:
            # scikit-learn refuses data without variance; every centroid is that one point.
            self.classes_ = np.unique(yv)
            self.estimator_ = None
            self.centroids_ = np.repeat(Xv[:1], len(self.classes_), axis=0)
            self.spread_ = 1.0
            return self
        super().fit(X, y)
        if self.estimator_ is None:
            self.centroids_ = Xv[:1].copy()
            self.spread_ = 1.0
            return self
        self.centroids_ = self.estimator_.centroids_
        dev = Xv - self.centroids_[np.searchsorted(self.classes_, yv)]
        var = float((dev**2).mean())
        if var <= 0:
            var = float(Xv.var(axis=0).mean())
        self.spread_ = var if var > 0 else 1.0
        return self

    def predict_proba(self, X):
        """Softmax of minus the scaled squared distances to the centroids.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            ``(n_samples, n_classes)``; rows sum to 1.
        """
        check_is_fitted(self)
        X = check_predict_input(self, X)
        d2 = ((X[:, None, :] - self.centroids_[None]) ** 2).sum(-1)
        return softmax(-d2 / (2 * self.spread_))


class GaussianNBClassifier(WrappedClassifier):
    """Gaussian naive Bayes (scikit-learn's ``GaussianNB``).

    scikit-learn adds ``var_smoothing`` times the largest feature variance to every variance;
    when all samples are equal (one answer per class at the start of a run) that is zero and
    the likelihoods are undefined, so the variances are also floored at ``var_smoothing``.

    Parameters
    ----------
    var_smoothing
        Share of the largest feature variance added to all variances, and their floor.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(self, *, var_smoothing: float = 1e-9, random_state=None) -> None:
        self.var_smoothing = var_smoothing
        self.random_state = random_state

    def _check_params(self):
        if not self.var_smoothing > 0:
            raise ValueError(f"var_smoothing must be > 0, got {self.var_smoothing!r}")

    def _build(self, X, y):
        return GaussianNB(var_smoothing=self.var_smoothing)

    def fit(self, X, y):
        """Fit the per-class Gaussians; see :meth:`WrappedClassifier.fit`."""
        super().fit(X, y)
        if self.estimator_ is not None:
            self.estimator_.var_ = np.maximum(self.estimator_.var_, self.var_smoothing)
        return self

    def _proba(self, X):
        # Renormalise: far from tiny variances the log-likelihoods reach 1e13 and scikit-learn's
        # log-sum-exp leaves rows summing to 1 only to about 1e-3.
        p = self.estimator_.predict_proba(X)
        return p / p.sum(axis=1, keepdims=True)


class LogisticRegressionClassifier(WrappedClassifier):
    """Multinomial logistic regression on standardised features (optionally quadratic).

    Parameters
    ----------
    C
        Inverse strength of the L2 penalty.
    degree
        1 for linear features; 2 adds the squares and products of the features.
    max_iter
        Iterations of the solver.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(
        self, *, C: float = 1.0, degree: int = 1, max_iter: int = 1000, random_state=None
    ) -> None:
        self.C = C
        self.degree = degree
        self.max_iter = max_iter
        self.random_state = random_state

    def _check_params(self):
        if self.degree not in (1, 2):
            raise ValueError(f"degree must be 1 or 2, got {self.degree!r}")

    def _build(self, X, y):
        from sklearn.linear_model import LogisticRegression

        steps = [StandardScaler()]
        if self.degree == 2:
            steps += [PolynomialFeatures(2, include_bias=False), StandardScaler()]
        return make_pipeline(*steps, LogisticRegression(C=self.C, max_iter=self.max_iter))

    def fit(self, X, y):
        """Fit the regression; see :meth:`WrappedClassifier.fit`."""
        super().fit(X, y)
        self.n_iter_ = 0 if self.estimator_ is None else int(np.max(self.estimator_[-1].n_iter_))
        return self


class RBFSVMClassifier(WrappedClassifier):
    """Support vector machine with an RBF kernel on standardised features.

    Probabilities are a softmax of the one-vs-rest decision values times ``temperature``
    (a sigmoid for two classes), which keeps the class ranking of the SVM itself. Platt
    scaling (scikit-learn's deprecated ``probability=True``) runs an internal 5-fold
    cross-validation that a handful of answers cannot support.

    Parameters
    ----------
    C
        Penalty of the margin violations.
    gamma
        Kernel coefficient, as in ``sklearn.svm.SVC``.
    temperature
        Scale of the decision values before the softmax.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(
        self, *, C: float = 1.0, gamma: str | float = "scale", temperature=2.0, random_state=None
    ):
        self.C = C
        self.gamma = gamma
        self.temperature = temperature
        self.random_state = random_state

    def _build(self, X, y):
        return make_pipeline(
            StandardScaler(), SVC(C=self.C, gamma=self.gamma, decision_function_shape="ovr")
        )

    def decision_function(self, X):
        """Decision values of the SVM, ``(n,)`` for two classes, else ``(n, n_classes)``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            Higher is more the (second) class.
        """
        check_is_fitted(self)
        X = check_predict_input(self, X)
        if self.estimator_ is None:
            return np.zeros(len(X))
        return call_estimator(self.estimator_, "decision_function", X)

    def _proba(self, X):
        d = call_estimator(self.estimator_, "decision_function", X) * self.temperature
        if d.ndim == 1:
            d = np.column_stack([-d / 2, d / 2])
        return softmax(d)


class ForestClassifier(WrappedClassifier):
    """Random forest (scikit-learn's ``RandomForestClassifier``).

    Parameters
    ----------
    n_estimators
        Number of trees.
    max_depth
        Depth limit of each tree; ``None`` grows them fully.
    random_state
        Seed of the bootstrap and feature draws.
    """

    def __init__(self, *, n_estimators: int = 100, max_depth: int | None = None, random_state=None):
        self.n_estimators = n_estimators
        self.max_depth = max_depth
        self.random_state = random_state

    #: Its probabilities are the forest's ``predict_proba`` (what ONNX export converts).
    proba_is_estimators = True

    def _build(self, X, y):
        return _Forest(
            n_estimators=self.n_estimators, max_depth=self.max_depth,
            random_state=self.random_state,
        )  # fmt: skip

    def _proba(self, X):
        if not input_validated():
            return self.estimator_.predict_proba(X)
        # The forest's predict_proba on one core: each tree's on float32 features, summed
        # in order and averaged, without the joblib round and the checks of each tree.
        forest = self.estimator_
        X32 = np.asarray(X, dtype=np.float32)
        proba = np.zeros((len(X32), forest.n_classes_))
        for tree in forest.estimators_:
            proba += tree.predict_proba(X32, check_input=False)
        proba /= len(forest.estimators_)
        return proba


class NeuralNetClassifier(WrappedClassifier):
    """A small multi-layer perceptron on standardised features (scikit-learn's ``MLPClassifier``).

    The solver's convergence warnings are silenced: the loop refits on a few answers after
    every question, where ``max_iter`` is a budget rather than a promise.

    Parameters
    ----------
    hidden_layer_sizes
        Units per hidden layer.
    alpha
        L2 penalty.
    max_iter
        Iterations of the solver.
    random_state
        Seed of the initial weights.

    Attributes
    ----------
    n_iter_ : int
        Solver iterations of the last fit (0 while one class is known).
    """

    def __init__(
        self, *, hidden_layer_sizes=(32,), alpha: float = 1e-3, max_iter: int = 500,
        random_state=None,
    ) -> None:  # fmt: skip
        self.hidden_layer_sizes = hidden_layer_sizes
        self.alpha = alpha
        self.max_iter = max_iter
        self.random_state = random_state

    def _build(self, X, y):
        return make_pipeline(
            StandardScaler(),
            _MLP(
                hidden_layer_sizes=self.hidden_layer_sizes, alpha=self.alpha,
                max_iter=self.max_iter, solver="lbfgs", random_state=self.random_state,
            ),
        )  # fmt: skip

    def fit(self, X, y):
        """Fit the network; see :meth:`WrappedClassifier.fit`."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            super().fit(X, y)
        self.n_iter_ = 0 if self.estimator_ is None else int(self.estimator_[-1].n_iter_)
        return self
