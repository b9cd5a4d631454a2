"""Label spreading over the unlabelled pool (semi-supervised)."""

from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.semi_supervised import LabelSpreading
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, column_or_1d

from colourgym.learners._base import (
    ProbaPredictMixin,
    call_estimator,
    check_predict_input,
    fit_estimator,
    input_validated,
    is_label_vector,
    labelled_mask,
)
from colourgym.learners._fastpaths import ParamNamesOnce


class LabelSpreadingClassifier(ParamNamesOnce, ProbaPredictMixin, ClassifierMixin, BaseEstimator):
    """Label spreading (Zhou et al. 2004) on standardised features, scikit-learn's.

    Follows the pool convention: ``fit(X_pool, y_pool)`` with ``np.nan`` (or ``None``) for
    each unanswered sample spreads the answers over the whole pool; with every sample
    labelled it is an RBF-kernel classifier. Where every kernel weight underflows (far from
    all samples) the probabilities fall back to the share of each class among the answers.

    Parameters
    ----------
    gamma
        RBF kernel coefficient on standardised features.
    alpha
        Share of a sample's label taken from its neighbours at each step (0 keeps answers).
    max_iter
        Spreading iterations.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.

    Attributes
    ----------
    classes_ : ndarray
        Labels among the answers.
    transduction_ : ndarray
        The label given to each training sample, answered or not.
    n_iter_ : int
        Spreading iterations run (0 while one class is known).
    """

    _draws_random = False  # see colourgym.learners.draws_random
    #: Fitted on the whole pool, ``nan`` where unanswered: the bench's runs fit it so.
    learns_from_unanswered = True

    def __init__(
        self, *, gamma: float = 2.0, alpha: float = 0.2, max_iter: int = 50, random_state=None
    ) -> None:
        self.gamma = gamma
        self.alpha = alpha
        self.max_iter = max_iter
        self.random_state = random_state

    def fit(self, X, y):
        """Spread the answers in ``y`` over all of ``X``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
            Features of the pool.
        y : array-like of shape (n_samples,)
            Labels, ``np.nan`` for unanswered samples.

        Returns
        -------
        self
            The fitted learner.
        """
        if y is None:
            raise ValueError("requires y to be passed, but the target y is None")
        X = check_predict_input(self, X, reset=True)
        if not (input_validated() and type(y) is np.ndarray and y.ndim == 1):
            y = column_or_1d(y, warn=True)
        if len(y) != len(X):
            raise ValueError(f"X has {len(X)} samples but y has {len(y)}")
        lab = labelled_mask(y)
        if not lab.any():
            raise ValueError("label spreading needs at least one labelled sample")
        y_lab = y[lab]
        if y_lab.dtype == object and all(isinstance(v, str) for v in y_lab):
            y_lab = y_lab.astype(str)
        if not (input_validated() and is_label_vector(y_lab)):
            check_classification_targets(y_lab)
        self.classes_, codes = np.unique(y_lab, return_inverse=True)
        self.class_prior_ = np.bincount(codes) / len(codes)
        if len(self.classes_) == 1:
            self.model_ = None
            self.transduction_ = np.full(len(X), self.classes_[0])
            self.n_iter_ = 0
            return self
        enc = np.full(len(X), -1)
        enc[lab] = codes
        model = make_pipeline(
            StandardScaler(),
            LabelSpreading(kernel="rbf", gamma=self.gamma, alpha=self.alpha,
                           max_iter=self.max_iter),
        )  # fmt: skip
        self.model_ = fit_estimator(model, X, enc)
        self.transduction_ = self.classes_[self.model_[-1].transduction_]
        self.n_iter_ = int(self.model_[-1].n_iter_)
        return self

    def predict_proba(self, X):
        """Probability of each class, shape ``(n_samples, n_classes)``.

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
        if self.model_ is None:
            return np.ones((len(X), 1))
        with np.errstate(invalid="ignore", divide="ignore"):
            p = call_estimator(self.model_, "predict_proba", X)
        bad = ~np.isfinite(p).all(axis=1)
        p[bad] = self.class_prior_
        return p
