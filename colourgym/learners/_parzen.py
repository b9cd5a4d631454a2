"""Parzen-window classifiers: Gaussian kernel votes, optionally on top of a prior."""

from __future__ import annotations

import numpy as np
from scipy.special import logsumexp
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_array, check_is_fitted, validate_data

from colourgym.learners._base import ProbaPredictMixin, softmax


def parzen_log_scores(
    X: np.ndarray, X_train: np.ndarray, codes: np.ndarray, log_weights: np.ndarray,
    n_classes: int, bandwidth: float, *, chunk: int = 4096,
) -> np.ndarray:  # fmt: skip
    """Log of each class's kernel-weighted vote at each sample.

    Parameters
    ----------
    X
        Query points, ``(n, d)``.
    X_train
        Kernel centres, ``(m, d)``.
    codes
        Class index of each centre, ``(m,)``.
    log_weights
        Log weight of each centre, ``(m,)``.
    n_classes
        Number of classes (columns of the result).
    bandwidth
        Standard deviation of the Gaussian kernel, in feature units.
    chunk
        Rows of ``X`` handled at a time, to bound memory.

    Returns
    -------
    numpy.ndarray
        ``(n, n_classes)``: ``log sum_i w_i exp(-|x - x_i|^2 / (2 h^2))`` over each class's
        centres; ``-inf`` for a class without centres.
    """
    out = np.full((len(X), n_classes), -np.inf)
    members = [np.flatnonzero(codes == k) for k in range(n_classes)]
    for s in range(0, len(X), chunk):
        xs = X[s : s + chunk]
        d2 = ((xs[:, None, :] - X_train[None]) ** 2).sum(-1)
        lk = -d2 / (2 * bandwidth**2) + log_weights[None]
        for k, idx in enumerate(members):
            if len(idx):
                out[s : s + chunk, k] = logsumexp(lk[:, idx], axis=1)
    return out


class ParzenClassifier(ProbaPredictMixin, ClassifierMixin, BaseEstimator):
    """Parzen-window classifier: each class scores the sum of Gaussian kernels at its samples.

    The posterior of class ``k`` at ``x`` is proportional to
    ``sum_{i in k} exp(-|x - x_i|^2 / (2 h^2))``, computed in log space so it stays defined far
    from every sample (where the nearest class wins).

    Parameters
    ----------
    bandwidth
        Kernel standard deviation ``h``, in feature units.

    Attributes
    ----------
    X_train_ : ndarray of shape (n_samples, n_features)
        Kernel centres.
    classes_ : ndarray
        Class labels.
    """

    def __init__(self, *, bandwidth: float = 10.0) -> None:
        self.bandwidth = bandwidth

    def _check_params(self):
        if not self.bandwidth > 0:
            raise ValueError(f"bandwidth must be > 0, got {self.bandwidth!r}")

    def _centres(self, X, y):
        """Kernel centres, their labels and log weights (the answers, weight 1)."""
        return X, y, np.zeros(len(X))

    def fit(self, X, y):
        """Store the samples as kernel centres.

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
        X, y = validate_data(self, X, y)
        check_classification_targets(y)
        self._check_params()
        Xc, yc, lw = self._centres(X, y)
        self.classes_, codes = np.unique(yc, return_inverse=True)
        self.X_train_, self.codes_, self.log_weights_ = Xc, codes, lw
        return self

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
        X = validate_data(self, X, reset=False)
        scores = parzen_log_scores(
            X, self.X_train_, self.codes_, self.log_weights_, len(self.classes_),
            float(self.bandwidth),
        )  # fmt: skip
        return softmax(scores)


class PriorParzen(ParzenClassifier):
    """Names colours before any answer from a prior, and adapts to each answer that arrives.

    The prior is a set of labelled feature vectors made in simulation (for example a pool
    rendered in the same scenario and named by a simulated person), or the XKCD survey's
    centroids for mean-sRGB features (:func:`xkcd_prior`). Each prior sample is a kernel of
    weight ``prior_weight``, each answer one of weight 1, so answers outvote the prior where
    they are dense and the prior still names colours nobody has been asked about. Classes are
    the union of the prior's and the answers'.

    Without a prior it is a :class:`ParzenClassifier`. :meth:`fit_prior` fits on the prior
    alone, for naming with no answers at all.

    Parameters
    ----------
    prior_X
        Prior features, ``(n_prior, n_features)``, or ``None`` for no prior.
    prior_y
        Prior labels, ``(n_prior,)``.
    prior_weight
        Weight of each prior sample relative to an answer.
    bandwidth
        Kernel standard deviation, in feature units.
    """

    def __init__(
        self, *, prior_X=None, prior_y=None, prior_weight: float = 0.2, bandwidth: float = 10.0
    ) -> None:
        self.prior_X = prior_X
        self.prior_y = prior_y
        self.prior_weight = prior_weight
        self.bandwidth = bandwidth

    def _prior(self, n_features):
        if self.prior_X is None:
            return None
        pX = check_array(self.prior_X)
        py = np.asarray(self.prior_y)
        if len(py) != len(pX):
            raise ValueError(f"prior_y has {len(py)} labels for {len(pX)} prior samples")
        if pX.shape[1] != n_features:
            raise ValueError(f"prior_X has {pX.shape[1]} features but X has {n_features}")
        if not self.prior_weight > 0:
            raise ValueError(f"prior_weight must be > 0, got {self.prior_weight!r}")
        return pX, py

    def _centres(self, X, y):
        prior = self._prior(X.shape[1])
        if prior is None:
            return X, y, np.zeros(len(X))
        pX, py = prior
        yc = np.concatenate([py.astype(object), y.astype(object)])
        if all(isinstance(v, str) for v in yc):
            yc = yc.astype(str)
        lw = np.concatenate([np.full(len(pX), np.log(self.prior_weight)), np.zeros(len(X))])
        return np.vstack([pX, X]), yc, lw

    def fit_prior(self):
        """Fit on the prior alone: the model before any answer.

        Returns
        -------
        self
            The fitted learner.

        Raises
        ------
        ColourGymError
            If there is no prior.
        """
        from colourgym.utils._errors import ColourGymError

        if self.prior_X is None:
            raise ColourGymError("this learner has no prior; pass prior_X and prior_y")
        self._check_params()
        pX, py = self._prior(np.shape(self.prior_X)[1])
        self.n_features_in_ = pX.shape[1]
        self.classes_, self.codes_ = np.unique(py, return_inverse=True)
        self.X_train_ = pX
        self.log_weights_ = np.full(len(pX), np.log(self.prior_weight))
        return self


def xkcd_prior() -> tuple[np.ndarray, np.ndarray]:
    """A prior for mean-sRGB features (0-255): the XKCD survey centroids and their basic terms.

    Returns
    -------
    X : numpy.ndarray
        ``(n, 3)`` sRGB in 0-255 of each named centroid (and neutral anchors).
    y : numpy.ndarray
        Its basic colour term.
    """
    from colourgym.names import xkcd_naming_data
    from colourgym.utils._errors import require

    colour = require("colour", "colour-science")
    data = xkcd_naming_data()
    rgb = np.clip(colour.XYZ_to_sRGB(colour.Lab_to_XYZ(data.lab)), 0, 1) * 255
    return rgb, np.asarray(data.terms).astype(str)
