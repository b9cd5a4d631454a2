"""Policies for the environments, built from a learner."""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.base import clone

from colourgym.utils._errors import ColourGymError


class LearnerPolicy:
    """Act in ``ColourQuery-v0`` with a learner: ask when unsure, else say its name.

    The policy keeps every answer it has been given (the ``answer`` field of the next
    observation), refits a clone of ``learner`` on them, and asks the person whenever the
    learner's most probable name is below ``confidence`` or it has fewer than ``warmup``
    answers.

    Parameters
    ----------
    learner
        A scikit-learn classifier with ``predict_proba`` (e.g. ``make_learner("paper-knn")``).
    names
        The environment's names (``env.unwrapped.names``).
    confidence
        Probability below which the policy asks, in [0, 1].
    warmup
        Answers to collect before naming anything.
    """

    def __init__(self, learner, names, *, confidence: float = 0.8, warmup: int = 5) -> None:
        if not (0.0 <= confidence <= 1.0):
            raise ColourGymError(f"confidence must be within [0, 1], got {confidence}")
        if warmup < 1:
            raise ColourGymError(f"warmup must be >= 1, got {warmup}")
        self.learner = learner
        self.names = list(names)
        self.ask = len(self.names)
        self.confidence = float(confidence)
        self.warmup = int(warmup)
        self.X: list[np.ndarray] = []
        self.y: list[str] = []
        self._model: Any | None = None  # the learner fitted on the answers so far
        self._pending: np.ndarray | None = None

    def __call__(self, obs: dict) -> int:
        """The action for observation ``obs``; records the answer it carries, if any."""
        answer = int(obs["answer"])
        if self._pending is not None and answer < self.ask:
            self.X.append(self._pending)
            self.y.append(self.names[answer])
            self._model = None
        self._pending = None
        x = np.asarray(obs["mean_rgb"], dtype=float)
        if len(self.y) >= self.warmup:
            if self._model is None:
                self._model = clone(self.learner).fit(np.array(self.X), np.array(self.y))
            proba = self._model.predict_proba(x[None])[0]
            best = int(np.argmax(proba))
            if proba[best] >= self.confidence:
                return self.names.index(str(self._model.classes_[best]))
        self._pending = x
        return self.ask
