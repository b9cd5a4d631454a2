"""Parzen-window classifiers: Gaussian kernel votes, optionally on top of a prior."""

from __future__ import annotations

import numpy as np
from scipy.special import logsumexp
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted

from colourgym.learners._base import (
    ProbaPredictMixin,
    check_fit_input,
    check_predict_input,
    check_prior,
    softmax,
)
from colourgym.learners._fastpaths import ParamNamesOnce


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


#: :class:`ParzenClassifier`'s kernel width, sRGB units: what ``"auto"`` is without a prior.
PLAIN_BANDWIDTH = 10.0


class ParzenClassifier(ParamNamesOnce, ProbaPredictMixin, ClassifierMixin, BaseEstimator):
    """Parzen-window classifier: each class scores the sum of Gaussian kernels at its samples.

    The posterior of class ``k`` at ``x`` is proportional to
    ``sum_{i in k} exp(-|x - x_i|^2 / (2 h^2))``, computed in log space so it stays defined far
    from every sample (where the nearest class wins).

    Parameters
    ----------
    bandwidth
        Kernel standard deviation ``h``, in feature units.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.

    Attributes
    ----------
    X_train_ : ndarray of shape (n_samples, n_features)
        Kernel centres.
    classes_ : ndarray
        Class labels.
    bandwidth_ : float
        The kernel standard deviation the model uses.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(self, *, bandwidth: float = PLAIN_BANDWIDTH, random_state=None) -> None:
        # A number here; a subclass may take "auto" too (PriorParzenClassifier).
        self.bandwidth: float | str = bandwidth
        self.random_state = random_state

    def _check_params(self):
        if not self.bandwidth > 0:
            raise ValueError(f"bandwidth must be > 0, got {self.bandwidth!r}")

    def _centres(self, X, y):
        """Kernel centres, their labels and log weights (the answers, weight 1)."""
        return X, y, np.zeros(len(X))

    def _fitted_bandwidth(self) -> float:
        return float(self.bandwidth)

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
        X, y = check_fit_input(self, X, y)
        self._check_params()
        self.bandwidth_ = self._fitted_bandwidth()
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
        return softmax(self._log_scores(X))

    def _log_scores(self, X, first: int = 0) -> np.ndarray:
        """Each class's log vote at ``X`` from the kernel centres ``first`` onwards."""
        check_is_fitted(self)
        X = check_predict_input(self, X)
        return parzen_log_scores(
            X, self.X_train_[first:], self.codes_[first:], self.log_weights_[first:],
            len(self.classes_), self.bandwidth_,
        )  # fmt: skip


#: What :meth:`PriorParzenClassifier.query_proba` may give query strategies.
QUERY_FROM = ("answers", "model")


class PriorParzenClassifier(ParzenClassifier):
    """Names colours before any answer from a prior, and adapts to each answer that arrives.

    The prior is a set of labelled feature vectors made in simulation (for example a pool
    rendered in the same scenario and named by a simulated person), or the XKCD survey's
    centroids for mean-sRGB features (:func:`xkcd_prior`). Each prior sample is a kernel of
    weight ``prior_weight``, each answer one of weight 1, so answers outvote the prior where
    they are dense and the prior still names colours nobody has been asked about. Classes are
    the union of the prior's and the answers'.

    With ``adapt_weight`` (the default) ``prior_weight`` is the most a prior sample weighs:
    at each fit the weight is the one under which the answers best predict each other
    (:func:`loo_prior_weight`). A person who names colours as the prior does keeps it whole;
    one who differs (a colour-blind person, a real camera unlike the simulated one) turns it
    down, so the prior no longer outvotes them where they have said little. On the
    ``persona-shift`` suite (BENCHMARKS.md) this keeps the population's accuracy (area under
    the curve 0.986 with random sampling, as with the weight held at 0.2) and lifts a
    deuteranope's (0.603 held, 0.693 adapted), and no seed's accuracy falls more than 5
    points below its first answer's.

    Query strategies weigh uncertainty by :meth:`query_proba`: with ``query_from="answers"``
    (the default) the answers' own votes, so questions go where this person has said little;
    a confident prior would otherwise keep margin sampling away from the colours on which
    the person differs from it. Names (:meth:`predict`, :meth:`predict_proba`) always come
    from the prior and the answers together.

    Without a prior it is a :class:`ParzenClassifier`. :meth:`fit_prior` fits on the prior
    alone, for naming with no answers at all.

    Parameters
    ----------
    prior_X
        Prior features, ``(n_prior, n_features)``, or ``None`` for no prior.
    prior_y
        Prior labels, ``(n_prior,)``.
    prior_weight
        Weight of each prior sample relative to an answer (with ``adapt_weight``, the most).
    bandwidth
        Kernel standard deviation, in feature units, or ``"auto"`` (the default): the one
        of :data:`BANDWIDTHS` (10 units and narrower) under which the prior names its own
        samples best, each from the others (:func:`select_bandwidth`), chosen once per
        prior, so it suits the prior's feature space and density. A prior pooled over a
        day at sea is dense where colours are seen often and sparse where the sun is low:
        a fixed 10 sRGB units (the default before) smoothed the low sun's few samples into
        their neighbours'. Without a prior, ``"auto"`` is :class:`ParzenClassifier`'s
        default, 10.
    adapt_weight
        Choose the prior's weight at each fit from the answers (leave-one-out likelihood).
    query_from
        What :meth:`query_proba` gives query strategies: ``"answers"``, the answers' votes
        alone, or ``"model"``, the prior and the answers (:meth:`predict_proba`).
    random_state
        Accepted so that every learner takes one; the fit draws nothing.

    Attributes
    ----------
    prior_weight_ : float
        The weight of each prior sample in the fitted model (``prior_weight`` or less).
    bandwidth_ : float
        The kernel standard deviation in use (``bandwidth``, or the one chosen for ``"auto"``).
    n_prior_ : int
        Prior samples among the kernel centres (``X_train_``), which come first.
    """

    def __init__(
        self, *, prior_X=None, prior_y=None, prior_weight: float = 0.2,
        bandwidth: float | str = "auto",
        adapt_weight: bool = True, query_from: str = "answers", random_state=None,
    ) -> None:  # fmt: skip
        self.prior_X = prior_X
        self.prior_y = prior_y
        self.prior_weight = prior_weight
        self.bandwidth = bandwidth
        self.adapt_weight = adapt_weight
        self.query_from = query_from
        self.random_state = random_state

    def _prior(self, n_features):
        if self.prior_X is None:
            return None
        pX, py = check_prior(self.prior_X, self.prior_y, n_features)
        if not self.prior_weight > 0:
            raise ValueError(f"prior_weight must be > 0, got {self.prior_weight!r}")
        return pX, py

    def _check_params(self):
        if self.bandwidth != "auto" and not (
            isinstance(self.bandwidth, (int, float, np.number))
            and not isinstance(self.bandwidth, (bool, np.bool_))
            and self.bandwidth > 0
        ):
            raise ValueError(f"bandwidth must be > 0 or 'auto', got {self.bandwidth!r}")
        if not isinstance(self.adapt_weight, (bool, np.bool_)):
            raise ValueError(f"adapt_weight must be True or False, got {self.adapt_weight!r}")
        if self.query_from not in QUERY_FROM:
            raise ValueError(
                f"query_from must be one of {', '.join(QUERY_FROM)}, got {self.query_from!r}"
            )

    def _centres(self, X, y):
        prior = self._prior(X.shape[1])
        if prior is None:
            return X, y, np.zeros(len(X))
        pX, py = prior
        yc = np.concatenate([py.astype(object), y.astype(object)])
        if all(isinstance(v, str) for v in yc):
            yc = yc.astype(str)
        weight = float(self.prior_weight)
        if self.adapt_weight:
            weight = loo_prior_weight(pX, py, X, y, weight, self.bandwidth_)
        self.prior_weight_ = weight
        self.n_prior_ = len(pX)
        lw = np.concatenate([np.full(len(pX), np.log(weight)), np.zeros(len(X))])
        return np.vstack([pX, X]), yc, lw

    def _fitted_bandwidth(self) -> float:
        if self.bandwidth != "auto":
            return float(self.bandwidth)
        if self.prior_X is None:  # nothing to choose on: a plain Parzen classifier's width
            return PLAIN_BANDWIDTH
        pX, py = self._prior(np.shape(self.prior_X)[1])
        return select_bandwidth(pX, py)

    def query_proba(self, X):
        """Posteriors for query strategies, shape ``(n_samples, n_classes)``.

        With ``query_from="answers"`` and at least one answer, the answers' kernel votes
        alone (classes nobody has answered get 0); otherwise :meth:`predict_proba`.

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
        m = getattr(self, "n_prior_", 0)
        if self.query_from != "answers" or m == 0 or m == len(self.X_train_):
            return self.predict_proba(X)
        return softmax(self._log_scores(X, first=m))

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
        self.n_prior_ = len(pX)
        self.bandwidth_ = self._fitted_bandwidth()
        self.prior_weight_ = float(self.prior_weight)
        self.log_weights_ = np.full(len(pX), np.log(self.prior_weight))
        return self


#: Kernel widths :func:`select_bandwidth` tries, in feature units: :data:`PLAIN_BANDWIDTH`
#: and half-octave steps below it, to a sixteenth of it. Never wider: the answers' kernels
#: have its width too, and at 10 sRGB units a few answers already outvote the prior around
#: them (wider, they outvote it far away, and a person who names as the prior does loses
#: accuracy with their answers).
BANDWIDTHS = PLAIN_BANDWIDTH * 2.0 ** -np.arange(4.0, -0.25, -0.5)
#: Samples :func:`select_bandwidth` names, each from all the others: evenly spaced over the
#: prior, so a large prior costs a bounded number of distances.
SELECT_ROWS = 1000
_SELECTED: dict[bytes, float] = {}
_SELECTED_KEEP = 16


def select_bandwidth(X, y, bandwidths=BANDWIDTHS, max_rows: int = SELECT_ROWS) -> float:
    """The kernel width under which labelled samples best name each other, leave one out.

    Each of up to ``max_rows`` samples (evenly spaced over ``X``) is named by the Parzen
    vote of all the others; of ``bandwidths`` the widest whose share of right names is the
    best is kept (the widest: the smoothest model that names as well, so a prior whose
    colours lie apart keeps :data:`PLAIN_BANDWIDTH`). Leave-one-out
    accuracy rather than likelihood: the likelihood rewards smoothing wherever labels
    disagree (a population naming a colour two ways) and so picks widths that blur the
    sparse regions. The choice is a function of the samples alone and is remembered for the
    last few priors, so refits on one prior choose once.

    Parameters
    ----------
    X, y
        Features ``(n, d)`` and labels ``(n,)``.
    bandwidths
        Widths tried, in feature units.
    max_rows
        Most samples named.

    Returns
    -------
    float
        The chosen width.
    """
    import hashlib

    X = np.ascontiguousarray(X, dtype=np.float64)
    labels = np.asarray(y).astype(str)
    widths = np.sort(np.asarray(bandwidths, dtype=np.float64))
    digest = hashlib.sha256(X.tobytes())
    digest.update(repr(X.shape).encode())
    digest.update("\0".join(labels.tolist()).encode())
    digest.update(widths.tobytes() + repr(int(max_rows)).encode())
    key = digest.digest()
    if key in _SELECTED:
        return _SELECTED[key]
    if len(X) < 2:
        return float(widths[-1])
    classes, codes = np.unique(labels, return_inverse=True)
    onehot = np.zeros((len(X), len(classes)))
    onehot[np.arange(len(X)), codes] = 1.0
    rows = np.unique(np.linspace(0, len(X) - 1, min(int(max_rows), len(X))).astype(np.int64))
    right = np.zeros(len(widths))
    for s in range(0, len(rows), 250):
        part = rows[s : s + 250]
        d2 = ((X[part, None, :] - X[None]) ** 2).sum(-1)
        d2[np.arange(len(part)), part] = np.inf  # leave each one out
        nearest = d2.min(axis=1, keepdims=True)
        for j, h in enumerate(widths):
            # Relative to the nearest other sample, so far samples keep a vote.
            votes = np.exp(-(d2 - nearest) / (2.0 * h * h)) @ onehot
            right[j] += np.count_nonzero(votes.argmax(axis=1) == codes[part])
    best = int(np.flatnonzero(right == right.max())[-1])
    if len(_SELECTED) >= _SELECTED_KEEP:
        _SELECTED.pop(next(iter(_SELECTED)))
    _SELECTED[key] = float(widths[best])
    return _SELECTED[key]


#: Prior weights tried by :func:`loo_prior_weight`, as fractions of the largest.
WEIGHT_STEPS = 2.0 ** -np.arange(0, 13)

#: Where neither the answers nor the prior say anything, the leave-one-out prediction is a
#: uniform guess, with as much vote as one answer casts at this many bandwidths.
BACKGROUND_DISTANCE = 3.0

#: The prior keeps the heaviest weight whose leave-one-out log-likelihood is within this of
#: the best: half the 95 % point of chi-squared with one degree of freedom, so the answers
#: turn the prior down only when a likelihood-ratio test at 5 % rejects the heavier weight.
LIKELIHOOD_TOLERANCE = 0.5 * 3.841458820694124


def loo_prior_weight(pX, py, X, y, max_weight: float, bandwidth: float) -> float:
    """The heaviest prior weight, at most ``max_weight``, that the answers do not reject.

    Each answer is named from the prior and the other answers (leave one out), over a
    uniform background of :data:`BACKGROUND_DISTANCE`: an answer far from the others is then
    predicted by the prior if the prior is heavy and by a guess if it is light, so answers
    the prior names rightly speak for it and answers it names wrongly against it, and two
    close answers that agree do not, alone, send the weight to the floor. Of the weights
    ``max_weight * WEIGHT_STEPS`` the heaviest whose total log-likelihood of the answers'
    labels is within :data:`LIKELIHOOD_TOLERANCE` of the best is kept. A person who names as
    the prior does keeps it whole; one who differs (a deuteranope) turns it down, so the
    prior stops outvoting them where they have said little. With one answer there is
    nothing to compare, and the weight is ``max_weight``; an answer whose name neither the
    prior nor another answer knows says nothing about the weight.

    Parameters
    ----------
    pX, py
        The prior's features and labels.
    X, y
        The answers' features and labels.
    max_weight
        The heaviest weight tried.
    bandwidth
        Kernel standard deviation, in feature units.
    """
    if len(X) < 2:
        return float(max_weight)
    labels = np.unique(np.concatenate([np.asarray(py).astype(str), np.asarray(y).astype(str)]))
    pc = np.searchsorted(labels, np.asarray(py).astype(str))
    yc = np.searchsorted(labels, np.asarray(y).astype(str))
    n_classes = len(labels)
    prior = parzen_log_scores(X, pX, pc, np.zeros(len(pX)), n_classes, bandwidth)
    # The answers' votes at each answer, its own left out, over the uniform background.
    d2 = ((X[:, None, :] - X[None]) ** 2).sum(-1)
    lk = -d2 / (2 * bandwidth**2)
    np.fill_diagonal(lk, -np.inf)
    answers = np.full((len(X), n_classes), -(BACKGROUND_DISTANCE**2) / 2)
    for k in range(n_classes):
        idx = np.flatnonzero(yc == k)
        if len(idx):
            answers[:, k] = np.logaddexp(answers[:, k], logsumexp(lk[:, idx], axis=1))
    # An answer whose name neither the prior nor another answer has is left out.
    known = np.isin(yc, pc) | (np.bincount(yc, minlength=n_classes)[yc] > 1)
    rows = np.flatnonzero(known)
    per_step = []
    for step in WEIGHT_STEPS:
        scores = np.logaddexp(answers[rows], np.log(float(max_weight) * step) + prior[rows])
        ll = scores[np.arange(len(rows)), yc[rows]] - logsumexp(scores, axis=1)
        per_step.append(ll.sum())
    totals = np.asarray(per_step)
    keep = int(np.flatnonzero(totals >= totals.max() - LIKELIHOOD_TOLERANCE)[0])
    return float(max_weight) * float(WEIGHT_STEPS[keep])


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
