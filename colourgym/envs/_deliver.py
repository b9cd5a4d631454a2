"""``colourgym/DetectDeliver-v0``: deliver to the platform's face of the announced colour."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from colourgym.envs._checks import check_number
from colourgym.envs._colour_query import check_action
from colourgym.envs._objects import ObsMode
from colourgym.envs._task_base import TaskEnv, fresh, image_fields
from colourgym.utils._deprecation import UNSET

#: Faces of the delivery platform's tower.
N_FACES = 4


def facing_camera(scene) -> np.ndarray:
    """Whether each face of the platform turns towards the camera, ``(4,)`` bool.

    A face's outward normal is its object's -y axis turned by its yaw. The patch sampler
    does not model occlusion, so the far faces (seen through the tower) are ruled out here,
    the same way in every observation mode.
    """
    cx, cy, _ = scene.camera.position
    out = []
    for o in scene.objects:
        nx, ny = math.sin(o.yaw), -math.cos(o.yaw)
        out.append(nx * (cx - o.position[0]) + ny * (cy - o.position[1]) > 0.0)
    return np.array(out, dtype=bool)


class DetectDeliverEnv(TaskEnv):
    """Detect and deliver: pick the face of the platform in the announced colour.

    ## Description
    The ``deliver`` scenario's floating platform has a tower with a differently coloured
    panel on each of its four sides, at a random heading. At reset a colour of a face the
    camera sees is announced (so the announced face is always in view); the agent picks the
    face to deliver to, and the episode ends there, as each delivery is one shot.

    ## Action Space
    ``Discrete(4)``: the face, by its index on the platform (the slots of the observation).

    ## Observation Space
    ``Dict`` of ``mean_rgb`` (``(4, 3)`` float32, 0-255: each face's mean colour, from the
    image's pixels or the analytic patch sampler in ``features`` mode; 0 for a face not in
    view), ``visible`` (``MultiBinary(4)``: faces turned to the camera with enough pixels),
    ``target_colour`` (``Discrete(len(colours))``: the announced colour's index in
    ``env.unwrapped.colours``), and in ``image`` and ``both`` modes ``image``
    (``(height, width, 3)`` uint8 sRGB) and ``masks`` (``(4, height, width)`` uint8).

    ## Rewards
    ``correct_reward`` (+10, the points of VRX's small target hole) for the face of the
    announced colour, ``wrong_reward`` (0) for another.

    ## Starting State
    ``reset(seed=...)`` fixes the platform, its heading and light, the sensor noise and the
    announcement. ``reset(options={"regime": "overcast"})`` lights that episode by another
    regime.

    ## Episode End
    Terminates after the one delivery (``info["correct"]``, ``info["correct_face"]``).
    Never truncates.

    ## Arguments
    scenario_options
        Options of the ``deliver`` scenario (``{"regime": "low-sun"}``).
    obs_mode
        ``"image"`` (pyrender), ``"features"`` (patch sampler, no GL) or ``"both"``.
        Unset, ``"image"`` with a :class:`FutureWarning`: the default is ``"features"``
        from the next release, as everywhere else in colourgym.
    correct_reward, wrong_reward
        The rewards.
    min_pixels
        A face covering fewer pixels counts as not in view.
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v0: Initial version.
    """

    scenarios = ("deliver",)

    def __init__(
        self,
        *,
        scenario_options: dict | None = None,
        obs_mode: ObsMode = UNSET,
        correct_reward: float = 10.0,
        wrong_reward: float = 0.0,
        min_pixels: int = 20,
        render_mode: str | None = None,
    ) -> None:
        super().__init__("deliver", scenario_options=scenario_options, obs_mode=obs_mode,
                         min_pixels=min_pixels, render_mode=render_mode)  # fmt: skip
        self.correct_reward = check_number("correct_reward", correct_reward)
        self.wrong_reward = check_number("wrong_reward", wrong_reward)
        cfg = self.scenario.config
        self.colours = tuple(cfg.colours)
        self.action_space = spaces.Discrete(N_FACES)
        fields: dict[str, spaces.Space] = {
            "mean_rgb": spaces.Box(0.0, 255.0, (N_FACES, 3), np.float32),
            "visible": spaces.MultiBinary(N_FACES),
            "target_colour": spaces.Discrete(len(self.colours)),
        }
        if self._images:
            fields.update(image_fields(cfg.height, cfg.width, N_FACES))
        self.observation_space = spaces.Dict(fields)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Sample the platform and announce the colour of one face in view."""
        self._begin(seed, options)

        def in_view(view) -> np.ndarray:
            facing = facing_camera(view.scene)
            return np.array([k for k in view.visible if facing[int(k)]], dtype=np.int64)

        self._view = view = self._draw_view(lambda v: len(in_view(v)) > 0, "a platform face")
        shown = in_view(view)
        face = view.scene.objects[int(shown[self.np_random.integers(len(shown))])]
        self._target = face.attributes["paint"]
        self._face = face.attributes["face"]
        slots = np.where(np.isin(np.arange(N_FACES), shown), np.arange(N_FACES), -1)
        obs: dict[str, Any] = self._slots(view, slots, N_FACES)
        obs["target_colour"] = self.colours.index(self._target)
        self._last = obs
        return fresh(obs), {"regime": self._feed.config.regime, "target": self._target}

    def step(self, action):
        """Deliver to face ``action``."""
        self._check_running()
        face = check_action(self.action_space, action, f"use a face 0-{N_FACES - 1}")
        correct = face == self._face
        self._done = True
        reward = self.correct_reward if correct else self.wrong_reward
        info = {"correct": correct, "correct_face": self._face}
        return fresh(self._last), reward, True, False, info
