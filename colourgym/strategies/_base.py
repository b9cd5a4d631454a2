"""Pool query strategies: which unlabelled object to ask a person about next.

The pool convention follows scikit-activeml: ``y`` holds a label for each answered sample and
``np.nan`` for each unanswered one. A strategy never refits the caller's learner; it clones it.
"""

from __future__ import annotations

import numpy as np
from sklearn.base import clone

from colourgym.utils._errors import ColourGymError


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
    proba = np.asarray(proba, dtype=float)
    if proba.ndim != 2:
        raise ColourGymError(f"proba must be 2-D (n, n_classes), got shape {proba.shape}")
    if proba.shape[1] < 2:
        return np.zeros(len(proba))
    top2 = np.sort(proba, axis=1)[:, -2:]
    return 1.0 - (top2[:, 1] - top2[:, 0])


def labelled_mask(y) -> np.ndarray:
    """Which samples of a pool label vector are labelled (not ``nan``)."""
    y = np.asarray(y, dtype=object)
    return np.array([not (isinstance(v, float) and np.isnan(v)) for v in y], dtype=bool)


class QueryStrategy:
    """Base class: validates inputs, picks the best-scoring candidates, breaks ties at random.

    Parameters
    ----------
    random_state
        Seed or Generator for tie-breaks (the strategy stream of a run).
    """

    def __init__(self, *, random_state: int | np.random.Generator | None = None) -> None:
        self.random_state = random_state
        self._rng = np.random.default_rng(random_state)

    def utilities(self, X, y, learner, candidates: np.ndarray) -> np.ndarray:
        """Score each candidate; higher is asked first."""
        raise NotImplementedError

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
            An unfitted or fitted scikit-learn classifier; it is cloned, never changed.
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
        y = np.asarray(y, dtype=object)
        if len(X) != len(y):
            raise ColourGymError(f"X has {len(X)} samples but y has {len(y)}")
        unlabelled = ~labelled_mask(y)
        if candidates is None:
            cand = np.flatnonzero(unlabelled)
        else:
            cand = np.asarray(candidates, dtype=int)
            if cand.size and (cand.min() < 0 or cand.max() >= len(X)):
                raise ColourGymError(f"candidate indices must be within [0, {len(X) - 1}]")
        if not isinstance(batch_size, int | np.integer) or batch_size < 1:
            raise ColourGymError(f"batch_size must be an int >= 1, got {batch_size!r}")
        if len(cand) < batch_size:
            raise ColourGymError(
                f"asked for {batch_size} queries but only {len(cand)} candidates remain"
            )
        util = np.asarray(self.utilities(X, y, learner, cand), dtype=float)
        # Random tie-breaks: order by utility, then by a random key.
        keys = self._rng.random(len(cand))
        order = np.lexsort((keys, -util))
        picked = cand[order[:batch_size]]
        if return_utilities:
            full = np.full(len(X), np.nan)
            full[cand] = util
            return picked, full
        return picked


def fitted_clone(learner, X, y):
    """A clone of ``learner`` fitted on the labelled part of the pool, or ``None`` if none is."""
    lab = labelled_mask(y)
    if not lab.any():
        return None
    labels = np.asarray(y, dtype=object)[lab]
    return clone(learner).fit(np.asarray(X)[lab], labels.astype(str))
