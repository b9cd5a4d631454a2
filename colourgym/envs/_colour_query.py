"""``colourgym/ColourQuery-v0``: name each object shown, or ask the person."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from colourgym.learners._features import mean_rgb
from colourgym.names._vocabulary import make_vocabulary
from colourgym.oracle._registry import make_oracle
from colourgym.render._pyrender import PyrenderRenderer
from colourgym.scene._scenarios import make_scenario
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import spawn_streams


class ColourQueryEnv(gym.Env):
    """A stream of objects; for each, the agent names its colour or asks the person.

    ## Description
    Each step shows one object of a rendered scene (a RobotX totem on the water, say): the
    camera image, the mask of the object's named part, and the mean RGB of those pixels. The
    agent either names the colour, scored against what the person would call it, or asks
    the person, who answers (with the occasional slip) at a cost. Then the next object is
    shown; a new scene is rendered when the current one has no more visible objects.

    ## Action Space
    ``Discrete(n_names + 1)``: actions ``0 .. n_names - 1`` say the name of that index
    (``env.unwrapped.names``); action ``n_names`` asks the person.

    ## Observation Space
    ``Dict`` of ``image`` (``(height, width, 3)`` uint8 sRGB), ``mask`` (``(height, width)``
    uint8, 1 on the object's named part) and ``mean_rgb`` (``(3,)`` float32, 0-255).

    ## Rewards
    +1 for a name the person agrees with, -1 for one they do not, ``-query_cost`` for asking.

    ## Starting State
    ``reset(seed=...)`` splits the seed into independent scene, render-noise and person
    streams, so the same seed shows the same objects and gets the same answers.

    ## Episode End
    Never terminates; truncates after ``episode_length`` steps.

    ## Arguments
    scenario
        Registered scenario name.
    oracle
        Registered oracle name.
    vocabulary
        Registered vocabulary name.
    episode_length
        Steps per episode.
    query_cost
        Cost of asking, in reward units.
    min_pixels
        Objects with fewer visible named pixels are skipped.
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v0: Initial version.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        scenario: str = "totems",
        oracle: str = "person",
        vocabulary: str = "paper9",
        *,
        episode_length: int = 100,
        query_cost: float = 0.1,
        min_pixels: int = 20,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ColourGymError(
                f"unknown render_mode {render_mode!r}; valid: None, "
                + ", ".join(self.metadata["render_modes"])
            )
        if not (isinstance(episode_length, int) and episode_length >= 1):
            raise ColourGymError(f"episode_length must be an int >= 1, got {episode_length!r}")
        if query_cost < 0:
            raise ColourGymError(f"query_cost must be >= 0, got {query_cost!r}")
        self.scenario = make_scenario(scenario)
        self.vocabulary = make_vocabulary(vocabulary)
        self.person = make_oracle(oracle, vocabulary=self.vocabulary)
        self.names = self.vocabulary.terms
        self.ask_action = len(self.names)
        self.episode_length = episode_length
        self.query_cost = float(query_cost)
        self.min_pixels = int(min_pixels)
        self.render_mode = render_mode
        h, w = self.scenario.config.height, self.scenario.config.width
        self.observation_space = spaces.Dict(
            {
                "image": spaces.Box(0, 255, (h, w, 3), np.uint8),
                "mask": spaces.Box(0, 1, (h, w), np.uint8),
                "mean_rgb": spaces.Box(0.0, 255.0, (3,), np.float32),
            }
        )
        self.action_space = spaces.Discrete(len(self.names) + 1)
        self._renderer: PyrenderRenderer | None = None
        self._queue: list = []
        self._current = None

    def _next_object(self) -> None:
        while not self._queue:
            scene = self.scenario.sample(self._streams.scene)
            frame = self._renderer.render(scene, self._streams.render)
            visible = np.flatnonzero(frame.visible_pixels() >= self.min_pixels)
            self._queue = [(scene, frame, int(i)) for i in visible]
        self._current = self._queue.pop(0)

    def _obs(self) -> dict[str, np.ndarray]:
        _, frame, i = self._current
        mask = frame.named_masks[i]
        return {
            "image": frame.image.copy(),
            "mask": mask.astype(np.uint8),
            "mean_rgb": mean_rgb(frame.image, mask).astype(np.float32),
        }

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode; the seed fixes the objects shown and the person's answers."""
        super().reset(seed=seed)
        if self._renderer is None:
            cfg = self.scenario.config
            self._renderer = PyrenderRenderer(cfg.width, cfg.height)
        self._streams = spawn_streams(int(self.np_random.integers(2**63 - 1)))
        self._queue = []
        self._steps = 0
        self._answers = 0
        self._next_object()
        return self._obs(), {"n_answers": 0}

    def step(self, action):
        """Say a name (``0 .. n_names - 1``) or ask the person (``n_names``)."""
        if self._current is None:
            raise ColourGymError("call reset() before step()")
        if not (isinstance(action, int | np.integer) or (
            isinstance(action, np.ndarray) and action.shape == () and action.dtype.kind in "iu"
        )) or not self.action_space.contains(int(action)):  # fmt: skip
            raise ColourGymError(
                f"invalid action {action!r}: use an int 0-{self.ask_action - 1} to say a name "
                f"({', '.join(f'{i}={n}' for i, n in enumerate(self.names))}) or "
                f"{self.ask_action} to ask the person"
            )
        action = int(action)
        scene, _, i = self._current
        obj = [scene.objects[i]]
        info: dict[str, Any] = {"asked": action == self.ask_action}
        if action == self.ask_action:
            answer = self.person.answer(scene, obj, self._streams.oracle)[0]
            self._answers += 1
            reward = -self.query_cost
            info.update(answer=answer, answer_index=self.vocabulary.index(answer))
        else:
            correct = self.names[action] == self.person.true_names(scene, obj)[0]
            reward = 1.0 if correct else -1.0
            info["correct"] = bool(correct)
        info["n_answers"] = self._answers
        self._steps += 1
        self._next_object()
        truncated = self._steps >= self.episode_length
        return self._obs(), reward, False, truncated, info

    def render(self):
        """The current camera image (``rgb_array``), or ``None`` without a render mode."""
        if self.render_mode == "rgb_array" and self._current is not None:
            return self._current[1].image.copy()
        return None

    def close(self) -> None:
        """Release the renderer's GL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
