"""``colourgym/Dock-v0``: dock in the bay whose placard shows the announced colour and shape."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from colourgym.envs._checks import check_number
from colourgym.envs._colour_query import check_action
from colourgym.envs._objects import ObsMode
from colourgym.envs._task_base import TaskEnv, fresh, image_fields
from colourgym.utils._deprecation import UNSET

#: Bays of the dock, one placard each.
N_BAYS = 3


class DockEnv(TaskEnv):
    """Dock: go to the bay whose placard shows the announced symbol.

    ## Description
    The ``dock`` scenario's three bays each carry a white placard with a symbol of one colour
    (red, green, blue, yellow) and one shape (circle, cross, triangle, rectangle). At reset
    the dock is sampled and one of the symbols the camera sees is announced, as VRX announces
    the symbol to dock by: the announced symbol is always on a placard in view. The agent
    picks a bay; the episode ends there, as VRX allows one dock a run.

    ## Action Space
    ``Discrete(3)``: the bay, 0 to 2 from left to right as the camera sees them.

    ## Observation Space
    ``Dict`` of ``mean_rgb`` (``(3, 3)`` float32, 0-255: each placard's symbol's mean colour,
    from the image's pixels or the analytic patch sampler in ``features`` mode; 0 for a
    placard not in view), ``visible`` (``MultiBinary(3)``), ``shapes`` (``MultiDiscrete``
    of ``len(shapes) + 1`` per bay: the index in ``env.unwrapped.shapes`` of each placard's
    shape, ``len(shapes)`` for one not in view; shapes are given because colour is what this
    environment asks about), ``target_colour`` (``Discrete(len(colours))``: the announced
    colour's index in ``env.unwrapped.colours``) and ``target_shape``
    (``Discrete(len(shapes))``), and in ``image`` and ``both`` modes ``image``
    (``(height, width, 3)`` uint8 sRGB) and ``masks`` (``(3, height, width)`` uint8, 1 on
    each placard's symbol).

    ## Rewards
    VRX's scan-and-dock scoring: ``dock_reward`` (+10, ``dock_bonus_points``) for docking in
    any bay and ``correct_dock_reward`` (+10 more, ``correct_dock_bonus_points``) for the
    bay of the announced symbol: 20 for the right bay, 10 for a wrong one. Where two
    placards show the announced symbol, either is right. ``dock_reward=0`` scores the colour
    alone.

    ## Starting State
    ``reset(seed=...)`` fixes the dock, its light, the sensor noise and the announcement.
    ``reset(options={"regime": "glare"})`` lights that episode by another regime.

    ## Episode End
    Terminates after the one dock; ``info["correct"]`` says whether the bay was right and
    ``info["correct_bays"]`` lists the right ones. Never truncates.

    ## Arguments
    scenario_options
        Options of the ``dock`` scenario (``{"regime": "dusk", "colours": ("red", "blue")}``).
    obs_mode
        ``"image"`` (pyrender), ``"features"`` (patch sampler, no GL) or ``"both"``.
        Unset, ``"image"`` with a :class:`FutureWarning`: the default is ``"features"``
        from the next release, as everywhere else in colourgym.
    dock_reward, correct_dock_reward
        The rewards.
    min_pixels
        A symbol covering fewer pixels counts as not in view.
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v0: Initial version.
    """

    scenarios = ("dock",)

    def __init__(
        self,
        *,
        scenario_options: dict | None = None,
        obs_mode: ObsMode = UNSET,
        dock_reward: float = 10.0,
        correct_dock_reward: float = 10.0,
        min_pixels: int = 20,
        render_mode: str | None = None,
    ) -> None:
        super().__init__("dock", scenario_options=scenario_options, obs_mode=obs_mode,
                         min_pixels=min_pixels, render_mode=render_mode)  # fmt: skip
        self.dock_reward = check_number("dock_reward", dock_reward)
        self.correct_dock_reward = check_number("correct_dock_reward", correct_dock_reward)
        cfg = self.scenario.config
        self.colours = tuple(cfg.colours)
        self.shapes = tuple(cfg.shapes)
        self.action_space = spaces.Discrete(N_BAYS)
        fields: dict[str, spaces.Space] = {
            "mean_rgb": spaces.Box(0.0, 255.0, (N_BAYS, 3), np.float32),
            "visible": spaces.MultiBinary(N_BAYS),
            "shapes": spaces.MultiDiscrete([len(self.shapes) + 1] * N_BAYS),
            "target_colour": spaces.Discrete(len(self.colours)),
            "target_shape": spaces.Discrete(len(self.shapes)),
        }
        if self._images:
            fields.update(image_fields(cfg.height, cfg.width, N_BAYS))
        self.observation_space = spaces.Dict(fields)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Sample the dock and announce one of the symbols in view."""
        self._begin(seed, options)
        self._view = view = self._draw_view(lambda v: len(v.visible) > 0, "a placard")
        objects = view.scene.objects
        announced = objects[int(view.visible[self.np_random.integers(len(view.visible))])]
        self._target = (announced.attributes["paint"], announced.attributes["shape"])
        self._correct = [
            o.attributes["bay"] for o in objects
            if (o.attributes["paint"], o.attributes["shape"]) == self._target
        ]  # fmt: skip
        obs: dict[str, Any] = self._slots(view, range(N_BAYS), N_BAYS)
        unseen = len(self.shapes)
        obs["shapes"] = np.array(
            [self.shapes.index(o.attributes["shape"]) if obs["visible"][i] else unseen
             for i, o in enumerate(objects)], dtype=np.int64,
        )  # fmt: skip
        obs["target_colour"] = self.colours.index(self._target[0])
        obs["target_shape"] = self.shapes.index(self._target[1])
        self._last = obs
        info = {"regime": self._feed.config.regime, "target": self._target}
        return fresh(obs), info

    def step(self, action):
        """Dock in bay ``action``."""
        self._check_running()
        bay = check_action(self.action_space, action, f"use a bay 0-{N_BAYS - 1}")
        correct = bay in self._correct
        reward = self.dock_reward + (self.correct_dock_reward if correct else 0.0)
        self._done = True
        info = {"correct": correct, "correct_bays": list(self._correct)}
        return fresh(self._last), reward, True, False, info
