"""``colourgym/ColourPool-v1``: choose which of a pool of objects to ask the person about."""

from __future__ import annotations

import os
from contextlib import nullcontext
from typing import Any, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from sklearn.base import clone

from colourgym.envs._checks import check_int, check_number
from colourgym.envs._colour_query import InvalidAction, check_action
from colourgym.envs._objects import (
    ObjectSource,
    ObsMode,
    SceneOracle,
    check_modes,
    check_scene_oracle,
)
from colourgym.learners._registry import make_learner
from colourgym.names._vocabulary import make_vocabulary
from colourgym.oracle._registry import make_oracle
from colourgym.scene._scenarios import make_scenario
from colourgym.utils._deprecation import UNSET, renamed_argument, warn_deprecated
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import spawn_streams

REWARDS = ("accuracy-gain", "cost")
#: What a pick of an object already answered does: ``"wasted"`` spends a turn and asks
#: nothing; ``"error"`` raises :class:`InvalidAction` (``ColourPool-v0``).
ON_REPEAT = ("wasted", "error")

# OpenMP's thread pool does not survive a fork: scikit-learn's k-NN started in a process
# forked from one that had already used it waits for ever (an async vector env under the
# "fork" start method). Envs living in a forked child therefore score on one thread.
_FORKED = False


def _mark_forked() -> None:
    global _FORKED
    _FORKED = True


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_mark_forked)

#: Side of one pool object's swatch in :meth:`ColourPoolEnv.render`, pixels.
SWATCH = 12


class ColourPoolEnv(gym.Env):
    """Active learning as an environment: pick the next object of a pool to ask about.

    ## Description
    At reset a pool of ``n_pool`` objects and a held-out set of ``n_test`` objects are drawn
    from the scenario. Each step the agent picks one pool object; if it is unanswered the
    person names it, and a named evaluator learner, refitted on all the answers so far, is
    scored on the held-out objects against the person's noise-free names. After a reset the
    pool and held-out set are public: :attr:`X_pool`, :attr:`X_test` and :attr:`y_test`
    (the held-out objects' names), in the vocabulary :attr:`names`.

    ## Action Space
    ``Discrete(n_pool)``: the pool index to ask about. Picking an object already answered
    asks nothing (see ``on_repeat``); :meth:`action_masks` and ``info["action_mask"]`` mark
    the objects still unanswered, as masked agents (sb3-contrib's ``MaskablePPO``) and
    ``action_space.sample(mask=info["action_mask"])`` read them.

    ## Observation Space
    ``Dict`` of ``features`` (``(n_pool, 3)`` float32: mean RGB, 0-255, of each pool object),
    ``labelled`` (``MultiBinary(n_pool)``: answered or not) and ``answers``
    (``(n_pool,)`` int64: the index of each answer, -1 where none).

    ## Rewards
    ``reward="accuracy-gain"``: the evaluator's held-out accuracy after the step minus
    before it (0 before the first answer, and for a repeated pick). ``reward="cost"``: -1 per
    step, a repeated pick included.

    ## Starting State
    ``reset(seed=...)`` draws the pool, the held-out set and the person's answers from
    independent streams of the seed.

    ## Episode End
    Terminates when the held-out accuracy reaches ``target_accuracy``; truncates when
    ``question_budget`` steps are taken (repeated picks count) or every pool object is
    answered. ``info["accuracy"]`` holds the held-out accuracy after each step,
    ``info["n_answers"]`` the answers so far and ``info["repeated"]`` whether the step picked
    an object already answered.

    ## Rendering
    ``render_mode="rgb_array"``: the pool as a grid of swatches of each object's mean RGB
    (:data:`SWATCH` pixels a side, in pool order, row by row), answered ones framed in black.
    Nothing is rendered with pyrender, so no GL is needed.

    ## Arguments
    scenario, scenario_options
        Registered scenario name and its options.
    oracle, oracle_options
        Who answers, and the oracle's options.
    vocabulary
        Registered vocabulary name.
    obs_mode
        ``"features"`` (patch sampler, no GL; the default) or ``"image"`` (pyrender).
    n_pool, n_test
        Objects in the pool and in the held-out set (``pool_size``, the old name of
        ``n_pool``, works until the next release, with a :class:`DeprecationWarning`).
    evaluator
        Registered learner scored on the held-out set.
    reward
        ``"accuracy-gain"`` or ``"cost"``.
    target_accuracy
        Held-out accuracy that ends the episode.
    question_budget
        Steps per episode (default: the pool size).
    on_repeat
        A pick of an object already answered: ``"wasted"`` (the default) spends the step and
        asks nothing: the observation and accuracy stay as they were; ``"error"`` raises
        :class:`~colourgym.envs.InvalidAction` (``ColourPool-v0``).
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v1: A repeated pick spends the step instead of raising; action masks; ``render_mode``;
      ``oracle_options``; the pool and held-out set public; one OpenMP thread in a forked
      process (async vector envs under ``fork``).
    * v0: Initial version (a repeated pick raises ``InvalidAction``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        scenario: str = "totems",
        oracle: str = "person",
        vocabulary: str = "paper9",
        *,
        scenario_options: dict | None = None,
        oracle_options: dict | None = None,
        obs_mode: ObsMode = "features",
        n_pool: int = 100,
        n_test: int = 100,
        evaluator: str = "paper-knn",
        reward: str = "accuracy-gain",
        target_accuracy: float = 0.9,
        question_budget: int | None = None,
        on_repeat: str = "wasted",
        render_mode: str | None = None,
        pool_size: int = UNSET,
    ) -> None:
        n_pool = renamed_argument("ColourPoolEnv", "pool_size", "n_pool", pool_size, n_pool, 100)
        check_modes(self.metadata, render_mode, obs_mode)
        if reward not in REWARDS:
            raise ColourGymError(f"unknown reward {reward!r}; valid: {', '.join(REWARDS)}")
        if on_repeat not in ON_REPEAT:
            raise ColourGymError(f"unknown on_repeat {on_repeat!r}; valid: {', '.join(ON_REPEAT)}")
        check_int("n_pool", n_pool, 2, 100_000)
        check_int("n_test", n_test, 2, 100_000)
        check_number("target_accuracy", target_accuracy, 0.0, 1.0, open_lo=True)
        if question_budget is not None:
            check_int("question_budget", question_budget, 0)
        if scenario_options is not None and not isinstance(scenario_options, dict):
            raise ColourGymError(f"scenario_options must be a dict, got {scenario_options!r}")
        if oracle_options is not None and not isinstance(oracle_options, dict):
            raise ColourGymError(f"oracle_options must be a dict, got {oracle_options!r}")
        self.scenario = make_scenario(scenario, **(scenario_options or {}))
        self.vocabulary = make_vocabulary(vocabulary)
        self.person = make_oracle(oracle, vocabulary=self.vocabulary, **(oracle_options or {}))
        check_scene_oracle(self.person, oracle)
        self.evaluator = make_learner(evaluator)
        self.names = self.vocabulary.terms
        self.n_pool, self.n_test = n_pool, n_test
        self.reward_mode = reward
        self.on_repeat = on_repeat
        self.render_mode = render_mode
        self.target_accuracy = float(target_accuracy)
        self.question_budget = n_pool if question_budget is None else int(question_budget)
        n = len(self.names)
        self.observation_space = spaces.Dict(
            {
                "features": spaces.Box(0.0, 255.0, (n_pool, 3), np.float32),
                "labelled": spaces.MultiBinary(n_pool),
                "answers": spaces.Box(-1, n - 1, (n_pool,), np.int64),
            }
        )
        self.action_space = spaces.Discrete(n_pool)
        self._source = ObjectSource(self.scenario, "image" if obs_mode == "both" else obs_mode)
        self._X: np.ndarray | None = None
        self._threads = None

    def _draw(self, count: int):
        feats, answers, truth = [], [], []
        person = cast("SceneOracle", self.person)  # one of the scene (check_scene_oracle)
        for view in self._source.views_showing(self._streams, count):
            if not len(view.visible):
                continue
            objects = [view.scene.objects[i] for i in view.visible]
            feats.append(view.features)
            truth.extend(person.true_names(view.scene, objects))
            answers.extend(person.answer(view.scene, objects, self._streams.oracle))
        return np.vstack(feats)[:count], np.array(answers[:count]), np.array(truth[:count])

    def _one_thread(self):
        if not _FORKED:
            return nullcontext()
        if self._threads is None:
            from threadpoolctl import ThreadpoolController

            self._threads = ThreadpoolController()
        return self._threads.limit(limits=1)

    def _accuracy(self) -> float:
        lab = self._answers >= 0
        if not lab.any():
            return 0.0
        y = np.array(self.names)[self._answers[lab]]
        assert self._X is not None  # drawn at reset
        model = clone(self.evaluator)
        if "random_state" in model.get_params():
            model.set_params(random_state=self._learner_seed)
        with self._one_thread():
            model.fit(self._X[lab], y)
            return float(np.mean(model.predict(self._X_test) == self._y_test))

    def _obs(self) -> dict[str, np.ndarray]:
        assert self._X is not None  # drawn at reset
        return {
            "features": self._X.astype(np.float32),
            "labelled": (self._answers >= 0).astype(np.int8),
            "answers": self._answers.copy(),
        }

    def _drawn(self, what: str) -> np.ndarray:
        if self._X is None:
            raise ColourGymError(f"{what} is drawn at reset(); call reset() first")
        return {"X_pool": self._X, "X_test": self._X_test, "y_test": self._y_test}[what].copy()

    @property
    def X_pool(self) -> np.ndarray:
        """Features of the pool objects, ``(n_pool, 3)`` mean RGB (after a reset)."""
        return self._drawn("X_pool")

    @property
    def X_test(self) -> np.ndarray:
        """Features of the held-out objects, ``(n_test, 3)`` mean RGB (after a reset)."""
        return self._drawn("X_test")

    @property
    def y_test(self) -> np.ndarray:
        """The person's slip-free names of the held-out objects (after a reset)."""
        return self._drawn("y_test")

    @property
    def pool_size(self) -> int:
        """Deprecated: :attr:`n_pool`."""
        warn_deprecated("ColourPoolEnv.pool_size", "ColourPoolEnv.n_pool")
        return self.n_pool

    def action_masks(self) -> np.ndarray:
        """Which pool objects are still unanswered: ``(n_pool,)`` bool, True = may ask.

        Returns
        -------
        numpy.ndarray
            The mask (all True before the first reset).
        """
        if self._X is None:
            return np.ones(self.n_pool, dtype=bool)
        return self._answers < 0

    def _info(self, **extra) -> dict[str, Any]:
        info: dict[str, Any] = {
            "accuracy": self._acc,
            "n_answers": int((self._answers >= 0).sum()),
        }
        info.update(extra)
        info["action_mask"] = self.action_masks().astype(np.int8)
        return info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Draw a new pool, held-out set and person's answers from the seed."""
        super().reset(seed=seed)
        if options:
            raise ColourGymError(f"unknown reset option(s) {', '.join(sorted(options))}")
        self._streams = spawn_streams(int(self.np_random.integers(2**63 - 1)))
        self._learner_seed = self._streams.int_seed("learner")
        self._X, self._pool_answers, _ = self._draw(self.n_pool)
        self._X_test, _, self._y_test = self._draw(self.n_test)
        self._answers = np.full(self.n_pool, -1, dtype=np.int64)
        self._steps = 0
        self._acc = 0.0
        self._last = None
        return self._obs(), self._info()

    def step(self, action):
        """Ask the person about pool object ``action``."""
        if self._X is None:
            raise ColourGymError("call reset() before step()")
        i = check_action(self.action_space, action, f"use a pool index 0-{self.n_pool - 1}")
        repeated = bool(self._answers[i] >= 0)
        if repeated and self.on_repeat == "error":
            raise InvalidAction(f"pool object {i} is already answered; pick an unanswered one")
        self._steps += 1
        extra: dict[str, Any] = {"repeated": repeated}
        if repeated:
            acc = self._acc
        else:
            self._answers[i] = self.vocabulary.index(str(self._pool_answers[i]))
            self._last = i
            acc = self._accuracy()
            extra["answer"] = str(self._pool_answers[i])
        reward = acc - self._acc if self.reward_mode == "accuracy-gain" else -1.0
        self._acc = acc
        terminated = acc >= self.target_accuracy
        truncated = self._steps >= self.question_budget or bool((self._answers >= 0).all())
        return self._obs(), float(reward), bool(terminated), bool(truncated), self._info(**extra)

    def render(self):
        """The pool as swatches (``rgb_array``), or ``None`` without a render mode."""
        if self.render_mode != "rgb_array" or self._X is None:
            return None
        cols = int(np.ceil(np.sqrt(self.n_pool)))
        rows = -(-self.n_pool // cols)
        image = np.full((rows * SWATCH, cols * SWATCH, 3), 255, dtype=np.uint8)
        colours = np.clip(np.rint(self._X), 0, 255).astype(np.uint8)
        for k, rgb in enumerate(colours):
            r, c = divmod(k, cols)
            cell = image[r * SWATCH : (r + 1) * SWATCH, c * SWATCH : (c + 1) * SWATCH]
            if self._answers[k] >= 0:
                cell[:] = 0
                cell[2:-2, 2:-2] = rgb
            else:
                cell[1:-1, 1:-1] = rgb
        return image

    def close(self) -> None:
        """Release the renderer's GL context, if one was opened."""
        self._source.close()
