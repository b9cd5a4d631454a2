"""Policies for the RobotX task environments, from a fitted colour-naming learner.

A learner of the bench (or any scikit-learn classifier fitted on the same features: the
mean RGB, 0-255, of an object's named surface) names what each observation shows; the
policies turn its names into the task's actions.
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np
from sklearn.exceptions import NotFittedError
from sklearn.utils.validation import check_is_fitted

from colourgym.envs._deliver import DetectDeliverEnv
from colourgym.envs._dock import DockEnv
from colourgym.envs._scan_the_code import WATCH, ScanTheCodeEnv
from colourgym.envs._totems import TotemsEnv
from colourgym.utils._errors import ColourGymError


class LearnerNames:
    """The probability of each of ``labels`` that a fitted learner gives features.

    Parameters
    ----------
    learner
        A fitted scikit-learn classifier (``predict_proba``, or ``predict`` alone).
    labels
        The names a task needs (``("red", "green", "blue", "yellow")``).
    names
        Needed when the learner's classes are indices: the name of each index.
    vocabulary
        Read the learner's names through this vocabulary (its aliases: "black" is paper9's
        "grey") before matching them to ``labels``; ``None`` matches them as they are.
    """

    def __init__(self, learner, labels, names=None, vocabulary=None) -> None:
        try:
            check_is_fitted(learner)
        except (NotFittedError, TypeError) as exc:
            raise ColourGymError(
                f"the policy needs a fitted learner; fit {type(learner).__name__} first ({exc})"
            ) from exc
        classes = np.asarray(learner.classes_)
        if classes.dtype.kind in "iu":
            if names is None:
                raise ColourGymError(
                    "the learner's classes are indices: pass names, the name of each index"
                )
            words = [str(names[int(c)]) for c in classes]
        else:
            words = [str(c) for c in classes]
        if vocabulary is not None:
            words = [vocabulary.read(w).term or w for w in words]
        self.labels = tuple(labels)
        self.learner = learner
        self._map = np.array([[w == lab for lab in self.labels] for w in words], dtype=float)
        if not self._map.any():
            raise ColourGymError(
                f"the learner names none of {', '.join(self.labels)} (its classes: "
                f"{', '.join(words)})"
            )

    def proba(self, X) -> np.ndarray:
        """``(n, len(labels))`` probabilities for features ``X`` (``(n, 3)`` or ``(3,)``)."""
        X = np.asarray(X, dtype=float).reshape(-1, 3)
        if hasattr(self.learner, "predict_proba"):
            p = self.learner.predict_proba(X)
        else:
            pred = np.asarray(self.learner.predict(X))
            p = (pred[:, None] == np.asarray(self.learner.classes_)[None, :]).astype(float)
        return p @ self._map


def _best(scores: np.ndarray, candidates: np.ndarray) -> int:
    """The candidate with the highest score (the first of ties); 0 without candidates."""
    candidates = np.flatnonzero(candidates)
    if not len(candidates):
        return 0
    return int(candidates[int(np.argmax(scores[candidates]))])


class ScanTheCodePolicy:
    """Watch the light buoy until one whole lit run is seen, then report its colours.

    A lit run with a dark frame before and after it is the whole sequence; its frames are
    split into the three colours by their time, and the sequence (of those with no colour
    twice in a row) with the highest product of the learner's mean probabilities is
    reported. On the episode's last frame it reports its best guess from what it has seen.
    """

    def __init__(self, env, learner, names=None) -> None:
        u = env.unwrapped
        self.sequences = list(u.sequences)
        self.frames_per_s = u.frames_per_s
        self.max_frames = u.max_frames
        self.reader = LearnerNames(learner, u.colours, names)
        self._index = {c: i for i, c in enumerate(u.colours)}
        self._codes = np.array([[self._index[c] for c in s] for s in self.sequences])
        self.reset()

    def reset(self) -> None:
        """Forget the frames seen (done by itself at each episode's frame 0)."""
        self._lit: list[bool] = []
        self._p: list[np.ndarray | None] = []

    def _runs(self):
        """``(start, end, closed)`` of each lit run; closed: dark frames on both sides."""
        runs, start = [], None
        for k, lit in enumerate([*self._lit, False]):
            if lit and start is None:
                start = k
            elif not lit and start is not None:
                runs.append((start, k, start > 0 and k < len(self._lit)))
                start = None
        return runs

    def decode(self, probas: list[np.ndarray]) -> tuple[str, ...]:
        """The likeliest sequence for one lit run's frames, in order."""
        n_colours = len(self._index)
        chunks = [np.zeros(n_colours) for _ in range(3)]
        for k, p in enumerate(probas):
            c = min(2, int(math.floor((k + 0.5) / self.frames_per_s)))
            chunks[c] += p
        chunks = [c / c.sum() if c.sum() > 0 else np.full(n_colours, 1 / n_colours)
                  for c in chunks]  # fmt: skip
        logp = np.log(np.stack(chunks) + 1e-9)
        scores = sum(logp[c, self._codes[:, c]] for c in range(3))
        return self.sequences[int(np.argmax(scores))]

    def __call__(self, obs) -> int:
        """Watch (``0``) or report (``1 + i``)."""
        frame = int(obs["frame"])
        if frame == 0:
            self.reset()
        lit = bool(obs["lit"])
        self._lit.append(lit)
        self._p.append(self.reader.proba(obs["mean_rgb"])[0] if lit else None)
        runs = self._runs()
        closed = [r for r in runs if r[2]]
        if closed:
            run = closed[0]
        elif frame >= self.max_frames - 1 and runs:
            run = max(runs, key=lambda r: r[1] - r[0])
        else:
            return WATCH
        lit_run = cast("list[np.ndarray]", self._p[run[0] : run[1]])  # lit frames: all read
        return 1 + self.sequences.index(self.decode(lit_run))


class DockPolicy:
    """Dock in the bay in view with the announced shape that looks most like its colour."""

    def __init__(self, env, learner, names=None) -> None:
        u = env.unwrapped
        self.reader = LearnerNames(learner, u.colours, names)

    def __call__(self, obs) -> int:
        """The bay."""
        p = self.reader.proba(obs["mean_rgb"])[:, int(obs["target_colour"])]
        visible = np.asarray(obs["visible"], bool)
        same_shape = visible & (np.asarray(obs["shapes"]) == int(obs["target_shape"]))
        return _best(p, same_shape if same_shape.any() else visible)


class DetectDeliverPolicy:
    """Deliver to the face in view that looks most like the announced colour."""

    def __init__(self, env, learner, names=None) -> None:
        self.reader = LearnerNames(learner, env.unwrapped.colours, names)

    def __call__(self, obs) -> int:
        """The face."""
        p = self.reader.proba(obs["mean_rgb"])[:, int(obs["target_colour"])]
        return _best(p, np.asarray(obs["visible"], bool))


class TotemsPolicy:
    """Name each object in view by the learner's likeliest name of the vocabulary."""

    def __init__(self, env, learner, names=None) -> None:
        u = env.unwrapped
        self.reader = LearnerNames(learner, u.names, names, vocabulary=u.vocabulary)

    def __call__(self, obs) -> np.ndarray:
        """One vocabulary index per slot (0 in empty slots)."""
        p = self.reader.proba(obs["mean_rgb"])
        names = np.argmax(p, axis=1).astype(np.int64)
        names[~np.asarray(obs["visible"], bool)] = 0
        return names


#: The policy of each task environment.
TASK_POLICIES = {
    ScanTheCodeEnv: ScanTheCodePolicy,
    DockEnv: DockPolicy,
    DetectDeliverEnv: DetectDeliverPolicy,
    TotemsEnv: TotemsPolicy,
}


def task_policy(env, learner, names=None):
    """A policy (observation -> action) that plays a task environment with a fitted learner.

    Parameters
    ----------
    env
        A task environment (made with ``gymnasium.make``, wrapped or not), or its id, made
        with its default arguments to read its colours and names.
    learner
        A fitted scikit-learn classifier on the bench's features (mean RGB, 0-255, of the
        object's named surface), such as one fitted on a :func:`colourgym.bench.make_dataset`
        pool and the person's answers.
    names
        The name of each class index, where the learner was fitted on indices.

    Returns
    -------
    One of :class:`ScanTheCodePolicy`, :class:`DockPolicy`, :class:`DetectDeliverPolicy`,
    :class:`TotemsPolicy`: call it on each observation for the action.
    """
    if isinstance(env, str):
        import gymnasium as gym

        made = gym.make(env, obs_mode="features")
        try:
            return task_policy(made, learner, names)
        finally:
            made.close()
    cls = TASK_POLICIES.get(type(getattr(env, "unwrapped", env)))
    if cls is None:
        raise ColourGymError(
            f"no task policy for {type(env.unwrapped).__name__}; task environments: "
            + ", ".join(c.__name__ for c in TASK_POLICIES)
        )
    return cls(env, learner, names)
