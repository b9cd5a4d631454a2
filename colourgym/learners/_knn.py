"""The seed paper's learner: k nearest neighbours with K chosen on a random 3:1 split."""

from __future__ import annotations

import itertools

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.neighbors import KNeighborsClassifier
from sklearn.utils.validation import check_is_fitted, check_random_state

from colourgym.learners._base import (
    WrappedClassifier,
    check_fit_input,
    check_predict_input,
    check_prior,
)
from colourgym.learners._fastpaths import ParamNamesOnce


def select_k(
    X: np.ndarray,
    y: np.ndarray,
    *,
    k_values=range(1, 11),
    validation_fraction: float = 0.25,
    random_state=None,
) -> tuple[int, dict[int, float]]:
    """Choose K as the seed paper does: score each K on one random train/validation split.

    The data are split at random (not stratified) into training and validation sets in the
    ratio 3:1; each K is fitted on the training part and scored on the validation part. K
    larger than the training set is skipped. Ties go to the smallest K.

    Returns
    -------
    best_k : int
        The best-scoring K.
    scores : dict
        Validation accuracy of each K tried.
    """
    rng = check_random_state(random_state)
    n = len(y)
    n_val = max(1, int(round(n * validation_fraction)))
    order = rng.permutation(n)
    val, train = order[:n_val], order[n_val:]
    scores: dict[int, float] = {}
    X_train, y_train, X_val, y_val = X[train], y[train], X[val], y[val]
    ks = list(itertools.takewhile(lambda k: k <= len(train), k_values))
    # scikit-learn's "auto" searches by brute force from K >= half the training set (or
    # more than 15 features), with a k-d tree below; the tree does not depend on K.
    brute = [k for k in ks if X.shape[1] > 15 or k >= len(train) // 2]
    tree = [k for k in ks if k not in brute]
    if tree:
        # The k-d tree's K nearest are the first K of its largest K's, wherever the K-th and
        # the next are not at the same distance (there, that K is fitted on its own). The vote
        # is scipy's mode, as scikit-learn's: the most frequent class, ties to the first.
        model = KNeighborsClassifier(n_neighbors=tree[0]).fit(X_train, y_train)
        dist, ind = model.kneighbors(X_val, n_neighbors=tree[-1])
        codes = np.searchsorted(model.classes_, y_train)[ind]
        for k in tree:
            if k < tree[-1] and np.any(dist[:, k - 1] == dist[:, k]):
                model.n_neighbors = k
                pred = _vote(model, X_val)
            else:
                votes = np.zeros((len(val), len(model.classes_)), dtype=np.intp)
                np.add.at(votes, (np.arange(len(val))[:, None], codes[:, :k]), 1)
                pred = model.classes_[np.argmax(votes, axis=1)]
            scores[k] = float(np.mean(pred == y_val))
    if brute:
        # One brute-force fit predicts with each K exactly as one fitted with that K.
        model = KNeighborsClassifier(n_neighbors=brute[0]).fit(X_train, y_train)
        for k in brute:
            model.n_neighbors = k
            scores[k] = float(np.mean(_vote(model, X_val) == y_val))
    scores = {k: scores[k] for k in ks}
    best = max(scores, key=lambda k: (scores[k], -k))
    return best, scores


def _vote(model: KNeighborsClassifier, X) -> np.ndarray:
    """``model.predict(X)`` for a uniform k-NN of one output: the most frequent class, first.

    scikit-learn's ``predict`` takes the class of the neighbours' votes from its
    ``predict_proba`` on a brute-force fit, and from ``scipy.stats.mode`` of the same
    neighbours' classes on a tree (about a millisecond a call on a few answers). Both are
    the most frequent class among the K nearest, ties to the first in ``classes_``: the
    first largest share of ``predict_proba``, which shares are the votes over K.
    """
    return model.classes_[np.argmax(model.predict_proba(X), axis=1)]


class PaperKNNClassifier(ParamNamesOnce, ClassifierMixin, BaseEstimator):
    """k-NN in the input space with K picked by the seed paper's protocol.

    At each fit, the labelled data are split 3:1 at random; K = 1..10 are scored on the
    validation quarter; the best K is made odd (an even K becomes K + 1, as the paper used
    K = 3 when K = 2 won), capped at the number of samples; and the final classifier is fitted
    on all the data with Euclidean distance. With fewer than ``min_samples_for_selection``
    samples there is nothing to validate on, and K = 1 is used.

    Parameters
    ----------
    k_max
        Largest K scored (the paper: 10).
    validation_fraction
        Share of the data held out for choosing K (the paper: 1/4, a 3:1 split).
    make_odd
        Round an even best K up to the next odd number.
    min_samples_for_selection
        Fewest samples at which K is selected rather than set to 1.
    random_state
        Seed of the split.

    Attributes
    ----------
    k_ : int
        The K of the fitted classifier.
    k_scores_ : dict
        Validation accuracy of each K tried at the last fit (empty if none were).
    classes_ : ndarray
        Class labels.
    """

    def __init__(
        self,
        *,
        k_max: int = 10,
        validation_fraction: float = 0.25,
        make_odd: bool = True,
        min_samples_for_selection: int = 4,
        random_state=None,
    ) -> None:
        self.k_max = k_max
        self.validation_fraction = validation_fraction
        self.make_odd = make_odd
        self.min_samples_for_selection = min_samples_for_selection
        self.random_state = random_state

    def fit(self, X, y):
        """Choose K on a random 3:1 split of ``(X, y)``, then fit on all of it."""
        X, y = check_fit_input(self, X, y)
        if not (isinstance(self.k_max, int | np.integer) and self.k_max >= 1):
            raise ValueError(f"k_max must be an int >= 1, got {self.k_max!r}")
        if not (0.0 < self.validation_fraction < 1.0):
            raise ValueError(
                f"validation_fraction must be within (0, 1), got {self.validation_fraction!r}"
            )
        n = len(y)
        if n >= max(2, self.min_samples_for_selection):
            best, scores = select_k(
                X, y, k_values=range(1, self.k_max + 1),
                validation_fraction=self.validation_fraction, random_state=self.random_state,
            )  # fmt: skip
        else:
            best, scores = 1, {}
        k = best + 1 if (self.make_odd and best % 2 == 0) else best
        self.k_ = int(min(k, n))
        self.k_scores_ = scores
        self.knn_ = KNeighborsClassifier(n_neighbors=self.k_).fit(X, y)
        self.classes_ = self.knn_.classes_
        return self

    def predict_proba(self, X):
        """Share of the K neighbours in each class, shape ``(n, n_classes)``."""
        check_is_fitted(self)
        X = check_predict_input(self, X)
        return self.knn_.predict_proba(X)

    def predict(self, X):
        """The majority class of the K neighbours (the first in ``classes_`` of a tie)."""
        check_is_fitted(self)
        X = check_predict_input(self, X)
        return _vote(self.knn_, X)


class KNNClassifier(WrappedClassifier):
    """k nearest neighbours with a fixed K (scikit-learn's ``KNeighborsClassifier``).

    While fewer than ``n_neighbors`` answers exist, all of them vote. With uniform weights
    the active loop can update its pool posteriors exactly after each answer instead of
    refitting (:class:`~colourgym.learners.IncrementalKNN`).

    Parameters
    ----------
    n_neighbors
        K.
    weights
        ``"uniform"`` or ``"distance"``, as in ``KNeighborsClassifier``.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    _draws_random = False  # see colourgym.learners.draws_random

    def __init__(
        self, *, n_neighbors: int = 3, weights: str = "uniform", random_state=None
    ) -> None:
        self.n_neighbors = n_neighbors
        self.weights = weights
        self.random_state = random_state

    def _check_params(self):
        if not (isinstance(self.n_neighbors, int | np.integer) and self.n_neighbors >= 1):
            raise ValueError(f"n_neighbors must be an int >= 1, got {self.n_neighbors!r}")
        if self.weights not in ("uniform", "distance"):
            raise ValueError(f"weights must be 'uniform' or 'distance', got {self.weights!r}")

    def _build(self, X, y):
        return KNeighborsClassifier(n_neighbors=min(self.n_neighbors, len(X)), weights=self.weights)


class PriorKNNClassifier(KNNClassifier):
    """k-NN over a prior made in simulation and the answers together: pre-trained k-NN.

    What ``colourgym pretrain --learner knn`` puts in a model file, and the boat tops up
    with a person's answers (:meth:`~colourgym.deploy.ColourModel.with_samples`): the
    simulated samples and the answers are one set of neighbours, each a vote. A suite gives
    it its prior pool (``[suite.prior]``) as it gives the ``prior`` learner; before any
    answer it names by the prior alone (:meth:`fit_prior`).

    On a prior pooled over a day at sea, K-NN takes each colour's neighbours from however
    many samples lie near it, so it follows the sparse low sun as closely as the dense
    noon; with the sun's position as a feature (``+sun``) the neighbours come from suns like
    this frame's. The ``prior`` learner (:class:`~colourgym.learners.PriorParzenClassifier`) weighs
    its kernels by one width for the whole prior.

    Parameters
    ----------
    prior_X
        Prior features, ``(n_prior, n_features)``, or ``None`` for none (plain k-NN).
    prior_y
        Prior labels, ``(n_prior,)``.
    n_neighbors
        K (15: a day's pre-training of a few thousand objects; BENCHMARKS.md).
    weights
        ``"uniform"`` or ``"distance"``.
    random_state
        Accepted so that every learner takes one; the fit draws nothing.
    """

    def __init__(
        self, *, prior_X=None, prior_y=None, n_neighbors: int = 15, weights: str = "uniform",
        random_state=None,
    ) -> None:  # fmt: skip
        self.prior_X = prior_X
        self.prior_y = prior_y
        super().__init__(n_neighbors=n_neighbors, weights=weights, random_state=random_state)

    def fit(self, X, y):
        """Fit on the prior and the answers ``X``, ``y`` together.

        Returns
        -------
        self
            The fitted learner.
        """
        if self.prior_X is None:
            return super().fit(X, y)
        X, y = check_fit_input(self, X, y)
        pX, py = check_prior(self.prior_X, self.prior_y, X.shape[1])
        return super().fit(np.vstack([pX, X]), np.concatenate([py.astype(str), y.astype(str)]))

    def fit_prior(self):
        """Fit on the prior alone: the model before any answer."""
        from colourgym.utils._errors import ColourGymError

        if self.prior_X is None:
            raise ColourGymError("this learner has no prior; pass prior_X and prior_y")
        pX, py = check_prior(self.prior_X, self.prior_y, np.shape(self.prior_X)[1])
        return super().fit(pX, py.astype(str))
