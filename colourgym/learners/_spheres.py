"""The seed paper's picture of its decision regions as a classifier: one sphere per class."""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted

from colourgym.learners._base import (
    ProbaPredictMixin,
    check_fit_input,
    check_predict_input,
)
from colourgym.learners._fastpaths import ParamNamesOnce


class SpheresClassifier(ParamNamesOnce, ProbaPredictMixin, ClassifierMixin, BaseEstimator):
    """One isotropic Gaussian per class: a centre (the mean) and a radius (the spread).

    The seed paper describes its learnt colour regions as spheres with a centre and a radius
    given by each class's mean and standard deviation; this baseline classifies with exactly
    that model. Each radius is shrunk towards ``prior_radius`` with the weight of
    ``prior_count`` pseudo-samples, so a class seen once still has a usable sphere.

    Parameters
    ----------
    prior_radius
        Radius a class has before it has data, in feature units.
    prior_count
        Weight of the prior radius, in samples.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.

    Attributes
    ----------
    centres_ : ndarray of shape (n_classes, n_features)
        Class means.
    radii_ : ndarray of shape (n_classes,)
        Class radii (root mean variance per feature, shrunk to the prior).
    class_prior_ : ndarray of shape (n_classes,)
        Share of each class in the training data.
    classes_ : ndarray
        Class labels.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(
        self, *, prior_radius: float = 12.0, prior_count: float = 2.0, random_state=None
    ) -> None:
        self.prior_radius = prior_radius
        self.prior_count = prior_count
        self.random_state = random_state

    def fit(self, X, y):
        """Estimate each class's centre and radius."""
        X, y = check_fit_input(self, X, y)
        if not (self.prior_radius > 0 and self.prior_count >= 0):
            raise ValueError(
                f"prior_radius must be > 0 and prior_count >= 0, got {self.prior_radius!r}, "
                f"{self.prior_count!r}"
            )
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        n_classes = len(self.classes_)
        counts = np.bincount(y_idx, minlength=n_classes).astype(float)
        centres = np.zeros((n_classes, X.shape[1]))
        np.add.at(centres, y_idx, X)
        centres /= counts[:, None]
        sq = ((X - centres[y_idx]) ** 2).mean(axis=1)
        ss = np.bincount(y_idx, weights=sq, minlength=n_classes)
        var = (ss + self.prior_count * self.prior_radius**2) / (counts + self.prior_count)
        self.centres_ = centres
        self.radii_ = np.sqrt(var)
        self.class_prior_ = counts / counts.sum()
        return self

    def _log_joint(self, X):
        d = X.shape[1]
        d2 = ((X[:, None, :] - self.centres_[None]) ** 2).sum(-1)
        var = self.radii_**2
        return np.log(self.class_prior_) - 0.5 * d * np.log(var) - d2 / (2 * var)

    def predict_proba(self, X):
        """Posterior probability of each class."""
        check_is_fitted(self)
        X = check_predict_input(self, X)
        lj = self._log_joint(X)
        lj -= lj.max(axis=1, keepdims=True)
        p = np.exp(lj)
        return p / p.sum(axis=1, keepdims=True)
