"""``colourgym/ColourQuery-v0``: name each object shown, or ask the person."""

from __future__ import annotations

from collections import deque
from typing import Any, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from colourgym.envs._checks import check_int, check_number
from colourgym.envs._objects import (
    ObjectSource,
    ObsMode,
    SceneOracle,
    SceneView,
    check_modes,
    check_scene_oracle,
)
from colourgym.names._vocabulary import make_vocabulary
from colourgym.oracle._person import SimulatedPerson
from colourgym.oracle._registry import make_oracle
from colourgym.scene._scenarios import make_scenario
from colourgym.utils._deprecation import UNSET, changing_default
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import spawn_streams

#: An object shown to the agent (:meth:`ColourQueryEnv._next_object`): its scene's view, its
#: place among the view's visible objects, its slip-free name, the person's percept of it
#: (``None`` where unknown) and its features.
Shown = tuple[SceneView, int, str, Any, np.ndarray]


class InvalidAction(ColourGymError, AssertionError):
    """An action outside the action space.

    Raised where Gymnasium's own environments fail an ``assert action_space.contains``, so it
    is an AssertionError as well as colourgym's one-line ValueError.
    """


def check_action(space: spaces.Discrete, action, what) -> int:
    """Return ``action`` as an int if ``space`` contains it, else raise :class:`InvalidAction`.

    ``what`` says what is valid: a string, or a function that makes it (only on error).
    """
    ok = isinstance(action, int | np.integer) or (
        isinstance(action, np.ndarray) and action.shape == () and action.dtype.kind in "iu"
    )
    # What Discrete.contains checks, for the int types accepted above.
    if ok and not isinstance(action, bool) and space.start <= action < space.start + space.n:
        return int(action)
    raise InvalidAction(f"invalid action {action!r}: {what() if callable(what) else what}")


def _observation_space(mode: str, height: int, width: int, n_names: int) -> spaces.Dict:
    fields: dict[str, spaces.Space] = {}
    if mode in ("image", "both"):
        fields["image"] = spaces.Box(0, 255, (height, width, 3), np.uint8)
        fields["mask"] = spaces.Box(0, 1, (height, width), np.uint8)
    fields["mean_rgb"] = spaces.Box(0.0, 255.0, (3,), np.float32)
    fields["answer"] = spaces.Discrete(n_names + 1)
    return spaces.Dict(fields)


class ColourQueryEnv(gym.Env):
    """A stream of objects; for each, the agent names its colour or asks the person.

    ## Description
    Each step shows one object of a scene (a RobotX totem on the water, say): the mean RGB
    of its named surface, and in ``image`` and ``both`` modes the camera image and the mask of
    that surface. The agent either says a name, scored against what the person would call the
    object, or asks the person, whose answer (with the occasional slip) arrives in the next
    observation. A new scene is sampled when the current one has no more objects to show.

    ## Action Space
    ``Discrete(n_names + 1)``: actions ``0 .. n_names - 1`` say the name of that index
    (``env.unwrapped.names``); action ``n_names`` asks the person.

    ## Observation Space
    ``Dict`` of ``mean_rgb`` (``(3,)`` float32, 0-255: from the image's pixels, or from the
    analytic patch sampler in ``features`` mode), ``answer`` (``Discrete(n_names + 1)``: the
    index of the person's answer to the previous step's question, ``n_names`` when there was
    none), and in ``image`` and ``both`` modes ``image`` (``(height, width, 3)`` uint8 sRGB)
    and ``mask`` (``(height, width)`` uint8, 1 on the object's named surface).

    ## Rewards
    ``correct_reward`` (+1) for a name the person agrees with, ``wrong_reward`` (-1) for one
    they do not, ``-query_cost`` (-0.1) for asking.

    ## Starting State
    ``reset(seed=...)`` splits the seed into independent scene, render-noise and person
    streams, so the same seed shows the same objects and gets the same answers.
    ``reset(options={"question_budget": n})`` changes the budget for that episode.

    ## Episode End
    Terminates when the question budget (if any) is spent; truncates after
    ``episode_length`` steps.

    ## Arguments
    scenario, scenario_options
        Registered scenario name and its options (``{"regime": "dusk"}``).
    oracle, oracle_options
        Registered oracle name and its options.
    vocabulary
        Registered vocabulary name.
    obs_mode
        ``"image"`` (pyrender), ``"features"`` (patch sampler, no GL) or ``"both"``.
        Unset, ``"image"`` with a :class:`FutureWarning`: the default is ``"features"``
        from the next release, as everywhere else in colourgym.
    episode_length
        Steps per episode.
    question_budget
        Questions per episode, or ``None`` for no limit.
    query_cost, correct_reward, wrong_reward
        The rewards.
    min_pixels
        Objects whose named surface covers fewer pixels are not shown.
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v0: Initial version: observation modes, the answer in the next observation, a question
      budget.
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
        obs_mode: ObsMode = UNSET,
        episode_length: int = 100,
        question_budget: int | None = None,
        query_cost: float = 0.1,
        correct_reward: float = 1.0,
        wrong_reward: float = -1.0,
        min_pixels: int = 20,
        render_mode: str | None = None,
    ) -> None:
        obs_mode = changing_default("ColourQueryEnv", "obs_mode", obs_mode, "image", "features")
        check_modes(self.metadata, render_mode, obs_mode)
        check_int("episode_length", episode_length, 1)
        if question_budget is not None:
            check_int("question_budget", question_budget, 0)
        check_number("query_cost", query_cost, 0)
        check_number("correct_reward", correct_reward)
        check_number("wrong_reward", wrong_reward)
        check_int("min_pixels", min_pixels, 1)
        for name, options in (("scenario_options", scenario_options),
                              ("oracle_options", oracle_options)):  # fmt: skip
            if options is not None and not isinstance(options, dict):
                raise ColourGymError(f"{name} must be a dict, got {options!r}")
        self.scenario = make_scenario(scenario, **(scenario_options or {}))
        self.vocabulary = make_vocabulary(vocabulary)
        self.person = make_oracle(oracle, vocabulary=self.vocabulary, **(oracle_options or {}))
        check_scene_oracle(self.person, oracle)
        self.names = self.vocabulary.terms
        self._index_of = {term: i for i, term in enumerate(self.names)}
        self.ask_action = len(self.names)
        self.obs_mode = obs_mode
        self.episode_length = episode_length
        self.question_budget = question_budget
        self.query_cost = float(query_cost)
        self.correct_reward = float(correct_reward)
        self.wrong_reward = float(wrong_reward)
        self.render_mode = render_mode
        self.observation_space = _observation_space(
            obs_mode, self.scenario.height, self.scenario.width, len(self.names)
        )
        self.action_space = spaces.Discrete(len(self.names) + 1)
        self._source = ObjectSource(self.scenario, obs_mode, min_pixels=min_pixels)
        # Scenes observed per refill of the queue: in features mode many at once is faster,
        # as many as the rest of the episode is likely to show (a batch sees what its scenes
        # one at a time would, so its size changes nothing but the speed).
        self._max_batch = 64 if obs_mode == "features" else 1
        self._seen = [1, 1]  # objects shown, scenes sampled: the running rate
        self._queue: deque[Shown] = deque()
        self._current: Shown | None = None

    def _next_object(self) -> None:
        while not self._queue:
            left = self.episode_length - self._steps
            n = min(self._max_batch, max(1, -(-left * self._seen[1] // self._seen[0])))
            views = self._source.views(self._streams, n)
            shown = [v for v in views if len(v.visible)]
            self._seen[0] += sum(len(v.visible) for v in shown)
            self._seen[1] += n
            if not shown:
                continue
            # What the person sees and calls each shown object, for the whole batch at once.
            labs: np.ndarray | list[None]
            if isinstance(self.person, SimulatedPerson):
                labs = self.person.batch_percepts(
                    shown[0].batch, np.concatenate([v.objects for v in shown])
                )
                names = self.person.names_of(labs)
            else:
                labs = [None] * sum(len(v.visible) for v in shown)
                person = cast("SceneOracle", self.person)  # one of the scene (check_scene_oracle)
                names = [
                    n
                    for v in shown
                    for n in person.true_names(
                        v.scene, [v.scene.objects[int(i)] for i in v.visible]
                    )
                ]
            # Each shown object: its scene's view, its place there, its name, its percept and
            # its features as the observation gives them.
            features = np.concatenate([v.features for v in shown]).astype(np.float32)
            self._queue.extend(
                zip(
                    (v for v in shown for _ in range(len(v.visible))),
                    (j for v in shown for j in range(len(v.visible))),
                    names,
                    labs,
                    features,
                    strict=True,
                )
            )
        self._current = self._queue.popleft()

    def _obs(self, answer: int) -> dict[str, np.ndarray]:
        assert self._current is not None  # drawn by _next_object
        view, j, *_ = self._current
        obs: dict[str, Any] = {}
        if view.frame is not None and self.obs_mode != "features":
            obs["image"] = view.frame.image.copy()
            obs["mask"] = view.frame.named_masks[view.visible[j]].astype(np.uint8)
        obs["mean_rgb"] = self._current[4].copy()
        obs["answer"] = int(answer)
        return obs

    def _object(self):
        view, j, *_ = self._current
        return view.scene, [view.scene.objects[int(view.visible[j])]]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode; the seed fixes the objects shown and the person's answers."""
        super().reset(seed=seed)
        options = dict(options or {})
        budget = options.pop("question_budget", self.question_budget)
        if options:
            raise ColourGymError(
                f"unknown reset option(s) {', '.join(sorted(options))}; valid: question_budget"
            )
        self._budget = budget
        self._streams = spawn_streams(int(self.np_random.integers(2**63 - 1)))
        self._queue = deque()
        self._steps = 0
        self._answers = 0
        self._next_object()
        return self._obs(self.ask_action), {"n_answers": 0}

    def step(self, action):
        """Say a name (an index below ``n_names``) or ask the person (``n_names``)."""
        if self._current is None:
            raise ColourGymError("call reset() before step()")
        action = check_action(
            self.action_space,
            action,
            lambda: (
                f"use an int 0-{self.ask_action - 1} to say a name "
                f"({', '.join(f'{i}={n}' for i, n in enumerate(self.names))}) or "
                f"{self.ask_action} to ask the person"
            ),
        )
        info: dict[str, Any] = {"asked": action == self.ask_action}
        answer_index = self.ask_action
        if action == self.ask_action:
            if self._budget is not None and self._answers >= self._budget:
                raise InvalidAction(f"the question budget of {self._budget} is spent")
            _, _, name, lab, _ = self._current
            if lab is None:
                answer = self.person.answer(*self._object(), self._streams.oracle)[0]
            else:  # the percept and the slip-free name are known from naming the batch
                answer = self.person.answer_percepts(lab, self._streams.oracle, names=[name])[0]
            self._answers += 1
            reward = -self.query_cost
            answer_index = self._index_of.get(answer)
            if answer_index is None:  # an answer in another form of a term
                answer_index = self.vocabulary.index(answer)
            info.update(answer=answer, answer_index=answer_index)
        else:
            correct = self.names[action] == self._current[2]
            reward = self.correct_reward if correct else self.wrong_reward
            info["correct"] = bool(correct)
        info["n_answers"] = self._answers
        self._steps += 1
        self._next_object()
        terminated = self._budget is not None and self._answers >= self._budget
        truncated = self._steps >= self.episode_length
        return self._obs(answer_index), reward, terminated, truncated, info

    def render(self):
        """The current camera image (``rgb_array``), or ``None`` without a render mode."""
        if self.render_mode != "rgb_array" or self._current is None:
            return None
        view = self._current[0]
        frame = view.frame
        if frame is None:  # features mode renders only when asked to
            frame = self._source.renderer.render(view.scene)
        return frame.image.copy()

    def close(self) -> None:
        """Release the renderer's GL context."""
        self._source.close()
