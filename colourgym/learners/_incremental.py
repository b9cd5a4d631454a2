"""Posteriors over a fixed pool, kept up to date as answers arrive.

One protocol: :class:`IncrementalKNN` updates the cached pool posteriors of a uniform-weight
k-NN exactly after each answer (one distance per pool sample), :class:`IncrementalParzen`
those of the Parzen classifier, :class:`PaperKNNPath` follows the seed paper's k-NN (its K
chosen again on a 3:1 split after every answer) from distances made once, and
:class:`RefitPool` refits any other learner. Labelled samples are tracked by a mask and label
codes over the pool, never by copying the pool.
"""

from __future__ import annotations

from typing import Protocol, cast, runtime_checkable

import numpy as np
from sklearn.base import clone
from sklearn.utils.validation import check_random_state

from colourgym.learners._base import query_proba, softmax
from colourgym.learners._knn import KNNClassifier, PaperKNNClassifier
from colourgym.learners._parzen import ParzenClassifier
from colourgym.utils._errors import ColourGymError


@runtime_checkable
class PoolPosteriors(Protocol):
    """Posteriors over a pool, updated one answer at a time.

    Attributes
    ----------
    learner
        The estimator whose posteriors these are (never fitted in place).
    labelled_
        Boolean mask over the pool: which samples have an answer.
    classes_
        Labels answered so far, sorted, as a refitted classifier's ``classes_``.
    """

    learner: object
    labelled_: np.ndarray
    classes_: np.ndarray

    def add(self, index: int, label) -> None:
        """Record the answer ``label`` for pool sample ``index``."""

    def pool_proba(self) -> np.ndarray:
        """Posteriors of every pool sample, ``(n_pool, n_classes)`` (``classes_`` order)."""


class _PoolBase:
    def __init__(self, learner, X_pool) -> None:
        X = np.asarray(X_pool, dtype=float)
        if X.ndim != 2 or len(X) == 0:
            raise ColourGymError(f"X_pool must be a non-empty 2-D array, got shape {X.shape}")
        self.learner = learner
        self.X = X
        self.labelled_ = np.zeros(len(X), dtype=bool)
        self.codes_ = np.full(len(X), -1)
        self.classes_ = np.array([], dtype=object)
        self._cache: np.ndarray | None = None

    def _code(self, label) -> tuple[int, np.ndarray | None]:
        """Code of ``label``, inserting it in sorted order; also the old-to-new code map."""
        if len(self.classes_) and label in set(self.classes_.tolist()):
            return int(np.flatnonzero(self.classes_ == label)[0]), None
        new = np.array(sorted([*self.classes_.tolist(), label]))
        remap = np.searchsorted(new, self.classes_) if len(self.classes_) else np.array([], int)
        self.classes_ = new
        lab = self.codes_ >= 0
        if len(remap):
            self.codes_[lab] = remap[self.codes_[lab]]
        return int(np.searchsorted(new, label)), remap

    def _check_index(self, index) -> int:
        i = int(index)
        if not 0 <= i < len(self.X):
            raise ColourGymError(f"pool index must be within [0, {len(self.X) - 1}], got {i}")
        if self.labelled_[i]:
            raise ColourGymError(f"pool sample {i} already has an answer")
        return i


class RefitPool(_PoolBase):
    """Pool posteriors by refitting a clone of ``learner`` on the answers after each one.

    Parameters
    ----------
    learner
        Any scikit-learn classifier with ``predict_proba``.
    X_pool
        Pool features, ``(n_pool, n_features)``.
    """

    def __init__(self, learner, X_pool) -> None:
        super().__init__(learner, X_pool)
        self._model = None

    def add(self, index, label) -> None:
        """Record the answer ``label`` for pool sample ``index``."""
        i = self._check_index(index)
        code, _ = self._code(label)
        self.labelled_[i] = True
        self.codes_[i] = code
        self._cache = None
        self._model = None

    def adopt(self, model) -> None:
        """Take ``model``, a clone of the learner fitted on this pool's answers so far, as the fit.

        For a caller that has the fit already (another run with the same answers over the
        same pool); it saves refitting, and gives what :meth:`fitted` would.
        """
        self._model = model
        self._cache = None

    def fitted(self):
        """A clone of the learner fitted on the answers so far (one fit per answer: kept).

        Callers must not refit it; clone it to fit something else.
        """
        if self._model is None:
            lab = self.labelled_
            self._model = clone(self.learner).fit(self.X[lab], self.classes_[self.codes_[lab]])
        return self._model

    def pool_proba(self) -> np.ndarray:
        """Posteriors of every pool sample, ``(n_pool, n_classes)``.

        The classes are the answers' and any more the model knows (a prior model names
        classes nobody has answered yet), in sorted order.
        """
        if not self.labelled_.any():
            raise ColourGymError("no answers yet; pool posteriors need at least one")
        if self._cache is None:
            model = self.fitted()
            p = query_proba(model, self.X)
            classes = np.union1d(self.classes_, model.classes_)
            full = np.zeros((len(self.X), len(classes)))
            full[:, np.searchsorted(classes, model.classes_)] = p
            self._cache = full
        return self._cache


class IncrementalKNN(_PoolBase):
    """Exact incremental posteriors of a uniform k-NN over a fixed pool.

    For every pool sample it keeps the squared distances and label codes of its ``K``
    nearest answered samples. An answer costs one distance per pool sample and a merge into
    the rows it enters. Distance ties are broken by the order the answers arrived (the
    earlier wins); elsewhere the posteriors equal those of :class:`KNNClassifier` refitted on
    the same answers.

    Parameters
    ----------
    learner
        A :class:`KNNClassifier` with ``weights="uniform"``.
    X_pool
        Pool features, ``(n_pool, n_features)``.
    """

    def __init__(self, learner, X_pool) -> None:
        if not isinstance(learner, KNNClassifier) or learner.weights != "uniform":
            raise ColourGymError("IncrementalKNN needs a KNNClassifier with weights='uniform'")
        super().__init__(learner, X_pool)
        k = int(learner.n_neighbors)
        self.k = k
        # Neighbour j of every pool sample: its squared distance and label code, one
        # contiguous array per j (nearest first); empty places are inf and -1.
        self.dist_ = np.full((k, len(self.X)), np.inf)
        self.nbr_codes_ = np.full((k, len(self.X)), -1, dtype=np.intp)
        self.counts_ = np.zeros((len(self.X), 0), order="F")
        self._k_eff = 0
        self._n_answers = 0
        self._columns = np.ascontiguousarray(self.X.T)

    def add(self, index, label) -> None:
        """Record the answer ``label`` for pool sample ``index`` and update the posteriors."""
        i = self._check_index(index)
        code, remap = self._code(label)
        if remap is not None:
            valid = self.nbr_codes_ >= 0
            self.nbr_codes_[valid] = remap[self.nbr_codes_[valid]]
            self.counts_ = np.asfortranarray(np.insert(self.counts_, code, 0.0, axis=1))
        self.labelled_[i] = True
        self.codes_[i] = code
        self._n_answers += 1
        # Squared distances column by column: (x0 - a)^2 + (x1 - b)^2 + ..., summed in the
        # order einsum sums them, on the pool's contiguous columns.
        d = (self._columns[0] - self.X[i, 0]) ** 2
        for c in range(1, self.X.shape[1]):
            d += (self._columns[c] - self.X[i, c]) ** 2
        k = self.k
        rows = np.flatnonzero(d < self.dist_[k - 1])
        if len(rows):
            new_d = d[rows]
            old_d = [self.dist_[j, rows] for j in range(k)]
            old_c = [self.nbr_codes_[j, rows] for j in range(k)]
            dropped = old_c[-1]
            # Each row is sorted: the answer goes after the neighbours at most as far (the
            # earlier answer wins a tie), the ones beyond move down and the farthest drops.
            pos = np.zeros(len(rows), dtype=np.intp)
            for j in range(k - 1):
                pos += old_d[j] <= new_d
            for j in range(k):
                here = pos == j
                if j == 0:
                    dist_j = np.where(here, new_d, old_d[0])
                    code_j = np.where(here, code, old_c[0])
                else:
                    before = pos > j
                    dist_j = np.where(before, old_d[j], np.where(here, new_d, old_d[j - 1]))
                    code_j = np.where(before, old_c[j], np.where(here, code, old_c[j - 1]))
                self.dist_[j, rows] = dist_j
                self.nbr_codes_[j, rows] = code_j
            full = dropped >= 0
            self.counts_[rows[full], dropped[full]] -= 1.0  # rows are distinct
            self.counts_[rows, code] += 1.0
        k_eff = min(k, self._n_answers)
        if self._cache is None or remap is not None or k_eff != self._k_eff:
            self._cache = self.counts_ / k_eff
        elif len(rows):
            self._cache[rows] = self.counts_[rows] / k_eff
        self._k_eff = k_eff

    def pool_proba(self) -> np.ndarray:
        """Posteriors of every pool sample, ``(n_pool, n_classes)``: neighbour vote shares."""
        if self._cache is None:
            raise ColourGymError("no answers yet; pool posteriors need at least one")
        return self._cache  # column-major, updated in place by the next answer


class IncrementalParzen(_PoolBase):
    """Exact incremental posteriors of a Parzen-window classifier over a fixed pool.

    For every pool sample it keeps each class's log kernel sum; an answer adds its kernel to
    its class's sum (one distance per pool sample, a log-add-exp), and the posteriors are the
    softmax of the sums, as :class:`ParzenClassifier` computes them from scratch.

    Parameters
    ----------
    learner
        A :class:`ParzenClassifier` (not a prior model: its prior centres would need refits).
    X_pool
        Pool features, ``(n_pool, n_features)``.
    """

    def __init__(self, learner, X_pool) -> None:
        if type(learner) is not ParzenClassifier:
            raise ColourGymError("IncrementalParzen needs a plain ParzenClassifier")
        if not cast("float", learner.bandwidth) > 0:  # a number: "auto" is a subclass's
            raise ColourGymError(f"bandwidth must be > 0, got {learner.bandwidth!r}")
        super().__init__(learner, X_pool)
        self._two_h2 = 2.0 * float(learner.bandwidth) ** 2
        self.log_sums_ = np.zeros((len(self.X), 0))

    def add(self, index, label) -> None:
        """Record the answer ``label`` for pool sample ``index`` and update the posteriors."""
        i = self._check_index(index)
        code, remap = self._code(label)
        if remap is not None:
            self.log_sums_ = np.insert(self.log_sums_, code, -np.inf, axis=1)
        self.labelled_[i] = True
        self.codes_[i] = code
        diff = self.X - self.X[i]
        log_kernel = -np.einsum("ij,ij->i", diff, diff) / self._two_h2
        self.log_sums_[:, code] = np.logaddexp(self.log_sums_[:, code], log_kernel)
        self._cache = None

    def pool_proba(self) -> np.ndarray:
        """Posteriors of every pool sample, ``(n_pool, n_classes)``."""
        if not self.labelled_.any():
            raise ColourGymError("no answers yet; pool posteriors need at least one")
        if self._cache is None:
            self._cache = softmax(self.log_sums_)
        return self._cache


def pool_posteriors(learner, X_pool, X_eval=None) -> PoolPosteriors:
    """Pool posteriors for ``learner``: exact incremental where the maths allows, else refits.

    Parameters
    ----------
    learner
        A scikit-learn classifier with ``predict_proba``.
    X_pool
        Pool features, ``(n_pool, n_features)``.
    X_eval
        Held-out features the run is scored on, if any: the paper's k-NN's path names them
        itself (:meth:`PaperKNNPath.predict_eval`).

    Returns
    -------
    PoolPosteriors
        :class:`IncrementalKNN` for a uniform :class:`KNNClassifier` (without a prior),
        :class:`IncrementalParzen` for a :class:`ParzenClassifier`, :class:`PaperKNNPath`
        for a :class:`PaperKNNClassifier` given ``X_eval``, else :class:`RefitPool`.
    """
    if type(learner) is PaperKNNClassifier and X_eval is not None:
        return PaperKNNPath(learner, X_pool, X_eval)
    if type(learner) is KNNClassifier and learner.weights == "uniform":
        return IncrementalKNN(learner, X_pool)
    if type(learner) is ParzenClassifier:
        return IncrementalParzen(learner, X_pool)
    return RefitPool(learner, X_pool)


class PaperKNNPath(RefitPool):
    """:class:`~colourgym.learners.PaperKNNClassifier` along an active-learning run, no refits.

    The same model as refitting ``PaperKNNClassifier`` on the answers after each one (the same
    random 3:1 split from its ``random_state``, the K sweep, the odd K, the Euclidean vote with ties
    to the first class in sorted order), computed from distance matrices made once per pool:
    a 614-answer run takes a second or two instead of half a minute.

    Parameters
    ----------
    learner
        A :class:`PaperKNNClassifier` (its parameters are read, it is never fitted).
    X_pool
        Pool features, ``(n_pool, n_features)``.
    X_eval
        Held-out features the run is scored on.
    """

    def __init__(self, learner: PaperKNNClassifier, X_pool, X_eval) -> None:
        super().__init__(learner, X_pool)
        X_eval = np.asarray(X_eval, dtype=float)
        self._d_pool = _sq_distances(self.X, self.X)
        self._d_eval = _sq_distances(X_eval, self.X)
        self._k: int | None = None
        self.k_scores_: dict[int, float] = {}
        # Each pool and held-out sample's nearest answered samples, nearest first: enough of
        # them for any K the sweep can pick (k_max, made odd), kept up to date per answer.
        self._m = learner.get_params()["k_max"] + 1
        self._near = {
            "pool": (np.zeros((len(self.X), 0)), np.zeros((len(self.X), 0), dtype=int)),
            "eval": (np.zeros((len(X_eval), 0)), np.zeros((len(X_eval), 0), dtype=int)),
        }

    def add(self, index, label) -> None:
        """Record the answer ``label`` for pool sample ``index``."""
        super().add(index, label)
        self._k = None
        for which, d in (("pool", self._d_pool), ("eval", self._d_eval)):
            dist, idx = self._near[which]
            dist = np.hstack([dist, d[:, [int(index)]]])
            idx = np.hstack([idx, np.full((len(d), 1), int(index))])
            order = np.argsort(dist, axis=1, kind="stable")[:, : self._m]
            self._near[which] = (
                np.take_along_axis(dist, order, axis=1),
                np.take_along_axis(idx, order, axis=1),
            )

    @property
    def k_(self) -> int:
        """The K PaperKNNClassifier would pick on the answers so far."""
        if self._k is None:
            self._k = self._select_k()
        return self._k

    def _select_k(self) -> int:
        p = self.learner.get_params()
        lab = np.flatnonzero(self.labelled_)
        codes = self.codes_[lab]
        n = len(lab)
        self.k_scores_ = {}
        if n < max(2, p["min_samples_for_selection"]):
            return 1
        rng = check_random_state(p["random_state"])
        n_val = max(1, int(round(n * p["validation_fraction"])))
        order = rng.permutation(n)
        val, train = order[:n_val], order[n_val:]
        k_max = min(p["k_max"], len(train))
        d = self._d_pool[np.ix_(lab[val], lab[train])]
        if k_max < len(train):
            part = np.argpartition(d, k_max - 1, axis=1)[:, :k_max]
            near = np.take_along_axis(
                part, np.argsort(np.take_along_axis(d, part, axis=1), axis=1), axis=1
            )
        else:
            near = np.argsort(d, axis=1, kind="stable")
        votes = codes[train][near[:, :k_max]]
        counts = np.zeros((n_val, len(self.classes_)))
        rows = np.arange(n_val)
        for k in range(1, k_max + 1):
            counts[rows, votes[:, k - 1]] += 1
            self.k_scores_[k] = float(np.mean(counts.argmax(axis=1) == codes[val]))
        best = max(self.k_scores_, key=lambda k: (self.k_scores_[k], -k))
        k = best + 1 if (p["make_odd"] and best % 2 == 0) else best
        return int(min(k, n))

    def _votes(self, which: str) -> np.ndarray:
        """Neighbour votes per class, ``(n, n_classes)``, of the pool or held-out samples."""
        codes = self.codes_[self._near[which][1][:, : self.k_]]
        counts = np.zeros((len(codes), len(self.classes_)))
        rows = np.arange(len(codes))
        for column in codes.T:
            counts[rows, column] += 1
        return counts

    def pool_proba(self) -> np.ndarray:
        """Posteriors of every pool sample, ``(n_pool, n_classes)``: neighbour vote shares."""
        if not self.labelled_.any():
            raise ColourGymError("no answers yet; pool posteriors need at least one")
        if self._cache is None:
            self._cache = self._votes("pool") / self.k_
        return self._cache

    def predict_eval(self) -> np.ndarray:
        """The model's names for the held-out objects."""
        return self.classes_[self._votes("eval").argmax(axis=1)]


def _sq_distances(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    return ((A[:, None, :] - B[None, :, :]) ** 2).sum(axis=-1)
