"""Quadratic discriminant analysis with covariances shrunk towards a shared prior."""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted

from colourgym.learners._base import (
    ProbaPredictMixin,
    check_fit_input,
    check_predict_input,
    softmax,
)
from colourgym.learners._fastpaths import ParamNamesOnce


class RegularisedQDAClassifier(ParamNamesOnce, ProbaPredictMixin, ClassifierMixin, BaseEstimator):
    """QDA whose class covariances are shrunk towards the covariance of all the data.

    scikit-learn's ``QuadraticDiscriminantAnalysis`` refuses a class with one sample, which is
    every class early in an active run. Here each class covariance is
    ``(n_k S_k + prior_count S_0) / (n_k + prior_count)``, where ``S_k`` is the class's
    maximum-likelihood covariance and ``S_0`` the covariance of all samples plus a small ridge,
    so a class seen once is a Gaussian of the data's overall shape at its one sample.

    Parameters
    ----------
    prior_count
        Weight of the shared covariance, in samples.
    ridge
        Added to the diagonal of ``S_0``, relative to its mean variance (and at least this
        much in absolute terms), so it is always invertible.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.

    Attributes
    ----------
    means_ : ndarray of shape (n_classes, n_features)
        Class means.
    covariances_ : ndarray of shape (n_classes, n_features, n_features)
        Shrunk class covariances.
    class_prior_ : ndarray of shape (n_classes,)
        Share of each class in the training data.
    classes_ : ndarray
        Class labels.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(self, *, prior_count: float = 2.0, ridge: float = 1e-3, random_state=None) -> None:
        self.prior_count = prior_count
        self.ridge = ridge
        self.random_state = random_state

    def fit(self, X, y):
        """Estimate class means and shrunk covariances.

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
        if not (self.prior_count > 0 and self.ridge > 0):
            raise ValueError(
                f"prior_count and ridge must be > 0, got {self.prior_count!r}, {self.ridge!r}"
            )
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        n, d = X.shape
        s0 = np.atleast_2d(np.cov(X, rowvar=False, bias=True)) if n > 1 else np.zeros((d, d))
        s0 = s0 + np.eye(d) * max(self.ridge * np.trace(s0) / d, self.ridge)
        means, covs, counts = [], [], []
        for k in range(len(self.classes_)):
            Xk = X[y_idx == k]
            mk = Xk.mean(axis=0)
            dev = Xk - mk
            sk = dev.T @ dev
            covs.append((sk + self.prior_count * s0) / (len(Xk) + self.prior_count))
            means.append(mk)
            counts.append(len(Xk))
        self.means_ = np.array(means)
        self.covariances_ = np.array(covs)
        self.class_prior_ = np.array(counts, float) / n
        self._chol = np.linalg.cholesky(self.covariances_)
        return self

    def _log_joint(self, X):
        out = np.empty((len(X), len(self.classes_)))
        for k, (m, L) in enumerate(zip(self.means_, self._chol, strict=True)):
            z = np.linalg.solve(L, (X - m).T)
            logdet = 2 * np.log(np.diag(L)).sum()
            out[:, k] = np.log(self.class_prior_[k]) - 0.5 * (logdet + (z**2).sum(axis=0))
        return out

    def predict_proba(self, X):
        """Posterior probability of each class, shape ``(n_samples, n_classes)``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features.

        Returns
        -------
        numpy.ndarray
            Rows sum to 1.
        """
        check_is_fitted(self)
        X = check_predict_input(self, X)
        return softmax(self._log_joint(X))
