"""Pool query strategies: which unlabelled object to ask a person about next.

The pool convention follows scikit-activeml: ``y`` holds a label for each answered sample and
``np.nan`` for each unanswered one. A strategy never refits the caller's learner; it clones it.
A learner may also be given as ``colourgym.learners.PoolPosteriors`` (posteriors cached
over the pool and updated per answer), which strategies read instead of refitting.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import clone

from colourgym.learners._base import labelled_mask, query_proba
from colourgym.utils._errors import ColourGymError

__all__ = [
    "QueryStrategy",
    "base_learner",
    "candidate_proba",
    "fitted_clone",
    "is_pool_posteriors",
    "labelled_mask",
    "margin_scores",
    "select_top",
]


def _check_proba(proba) -> np.ndarray:
    proba = np.asarray(proba, dtype=float)
    if proba.ndim != 2:
        raise ColourGymError(f"proba must be 2-D (n, n_classes), got shape {proba.shape}")
    return proba


def margin_scores(proba: np.ndarray) -> np.ndarray:
    """Uncertainty by margin: 1 minus the gap between the two most probable classes.

    Parameters
    ----------
    proba
        Class probabilities, shape ``(n, n_classes)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``, in [0, 1]; higher is more uncertain. With one class, all zeros.
    """
    proba = _check_proba(proba)
    if proba.shape[1] < 2:
        return np.zeros(len(proba))
    # A running top two over the columns: a few passes over (n,), faster than a partition.
    first = proba[:, 0].copy()
    second = np.full(len(proba), -np.inf)
    for j in range(1, proba.shape[1]):
        col = proba[:, j]
        np.maximum(second, np.minimum(first, col), out=second)
        np.maximum(first, col, out=first)
    return 1.0 - (first - second)


def select_top(utilities: np.ndarray, keys: np.ndarray, batch_size: int) -> np.ndarray:
    """Positions of the ``batch_size`` highest utilities, ties broken by the smallest key.

    The result equals ``np.lexsort((keys, -utilities))[:batch_size]`` but costs O(n) rather
    than a full sort, which matters on large pools. ``nan`` utilities rank last.

    Parameters
    ----------
    utilities
        Score of each candidate, ``(n,)``.
    keys
        Random tie-break key of each candidate, ``(n,)``.
    batch_size
        How many to pick (at most ``n``).

    Returns
    -------
    numpy.ndarray
        Positions into ``utilities``, best first.
    """
    util = np.where(np.isnan(utilities), -np.inf, utilities)
    if batch_size == 1:
        ties = np.flatnonzero(util == util.max())
        return ties[[np.argmin(keys[ties])]]
    if batch_size >= len(util):
        return np.lexsort((keys, -util))[:batch_size]
    t = util[np.argpartition(-util, batch_size - 1)[:batch_size]].min()
    above = np.flatnonzero(util > t)
    at = np.flatnonzero(util == t)
    at = at[np.argsort(keys[at], kind="stable")[: batch_size - len(above)]]
    sel = np.concatenate([above, at])
    return sel[np.lexsort((keys[sel], -util[sel]))]


def is_pool_posteriors(learner) -> bool:
    """Whether ``learner`` is :class:`~colourgym.learners.PoolPosteriors` (a cheap check).

    Parameters
    ----------
    learner
        Anything given as a strategy's learner.

    Returns
    -------
    bool
        ``True`` if it has cached pool posteriors and a labelled mask.
    """
    return hasattr(learner, "pool_proba") and hasattr(learner, "labelled_")


def base_learner(learner):
    """The estimator behind ``learner`` (itself, or the learner of a :class:`PoolPosteriors`).

    Parameters
    ----------
    learner
        A scikit-learn classifier or pool posteriors.

    Returns
    -------
    estimator
        The unfitted-or-fitted scikit-learn classifier.
    """
    return learner.learner if is_pool_posteriors(learner) else learner


def fitted_clone(learner, X, y):
    """A clone of ``learner`` fitted on the labelled part of the pool.

    Parameters
    ----------
    learner
        A scikit-learn classifier (or pool posteriors, whose estimator is used).
    X
        Pool features.
    y
        Pool labels, ``np.nan`` where unlabelled.

    Returns
    -------
    estimator or None
        The fitted clone; with no labels, the clone fitted on its prior if it has one
        (``fit_prior``), else ``None``.
    """
    learner = base_learner(learner)
    lab = labelled_mask(y)
    if not lab.any():
        if hasattr(learner, "fit_prior") and getattr(learner, "prior_X", None) is not None:
            return clone(learner).fit_prior()
        return None
    labels = np.asarray(y, dtype=object)[lab]
    return clone(learner).fit(np.asarray(X)[lab], labels.astype(str))


def candidate_proba(learner, X, y, candidates) -> np.ndarray | None:
    """Class probabilities of the candidates under the model of the answers so far.

    Parameters
    ----------
    learner
        A scikit-learn classifier, or :class:`PoolPosteriors` (read, not refitted).
    X
        Pool features.
    y
        Pool labels, ``np.nan`` where unlabelled.
    candidates
        Pool indices.

    Returns
    -------
    numpy.ndarray or None
        ``(len(candidates), n_classes)``, or ``None`` when there is no model yet.
    """
    if is_pool_posteriors(learner):
        if not learner.labelled_.any():
            return None
        return learner.pool_proba()[candidates]
    model = fitted_clone(learner, X, y)
    if model is None:
        return None
    return query_proba(model, np.asarray(X)[candidates])


class QueryStrategy:
    """Base class: validates inputs, picks the best-scoring candidates, breaks ties at random.

    Before the first answer every strategy makes the same pick for the same seed: all
    candidates tie and the random keys decide (the same cold start for every strategy).

    Parameters
    ----------
    random_state
        Seed or Generator for tie-breaks (the strategy stream of a run).
    """

    def __init__(self, *, random_state: int | np.random.Generator | None = None) -> None:
        self.random_state = random_state
        self._rng = np.random.default_rng(random_state)

    def utilities(self, X, y, learner, candidates: np.ndarray) -> np.ndarray:
        """Score each candidate; higher is asked first.

        Parameters
        ----------
        X
            Pool features.
        y
            Pool labels, ``np.nan`` where unlabelled.
        learner
            The learner (or pool posteriors).
        candidates
            Pool indices to score.

        Returns
        -------
        numpy.ndarray
            One utility per candidate.
        """
        raise NotImplementedError

    def _select(self, X, y, candidates, util, keys, batch_size) -> np.ndarray:
        """Positions into ``candidates`` of the picks, best first (default: top utilities)."""
        return select_top(util, keys, batch_size)

    def _labelled(self, y, learner) -> np.ndarray:
        if is_pool_posteriors(learner) and len(learner.labelled_) == len(y):
            return learner.labelled_
        return labelled_mask(y)

    def query(
        self, X, y, learner, *, candidates=None, batch_size: int = 1,
        return_utilities: bool = False,
    ):  # fmt: skip
        """Pick ``batch_size`` unlabelled samples to ask about.

        Parameters
        ----------
        X
            Pool features, shape ``(n, n_features)``.
        y
            Pool labels, ``np.nan`` where unlabelled.
        learner
            An unfitted or fitted scikit-learn classifier (cloned, never changed), or
            :class:`~colourgym.learners.PoolPosteriors` for the same pool.
        candidates
            Indices of the samples that may be picked; default: every unlabelled one.
        batch_size
            How many to pick.
        return_utilities
            Also return the utility of every pool sample (``nan`` where not a candidate).

        Returns
        -------
        indices : ndarray of int
            The picked pool indices, most useful first.
        utilities : ndarray, optional
            Shape ``(n,)``.
        """
        X = np.asarray(X)
        y = np.asarray(y, dtype=object) if np.asarray(y).dtype.kind not in "f" else np.asarray(y)
        if len(X) != len(y):
            raise ColourGymError(f"X has {len(X)} samples but y has {len(y)}")
        labelled = self._labelled(y, learner)
        if candidates is None:
            cand = np.flatnonzero(~labelled)
        else:
            cand = np.asarray(candidates, dtype=int).reshape(-1)
            if cand.size and (cand.min() < 0 or cand.max() >= len(X)):
                raise ColourGymError(f"candidate indices must be within [0, {len(X) - 1}]")
        if not isinstance(batch_size, int | np.integer) or batch_size < 1:
            raise ColourGymError(f"batch_size must be an int >= 1, got {batch_size!r}")
        if len(cand) < batch_size:
            raise ColourGymError(
                f"asked for {batch_size} queries but only {len(cand)} candidates remain"
            )
        if labelled.any():
            util = np.asarray(self.utilities(X, y, learner, cand), dtype=float)
        else:
            util = np.zeros(len(cand))
        keys = self._rng.random(len(cand))
        picked = cand[self._select(X, y, cand, util, keys, batch_size)]
        if return_utilities:
            full = np.full(len(X), np.nan)
            full[cand] = util
            return picked, full
        return picked
