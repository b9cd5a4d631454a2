"""``colourgym/ScanTheCode-v0``: watch the light buoy, then report its three colours."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from gymnasium import spaces

from colourgym.envs._checks import check_number
from colourgym.envs._colour_query import check_action
from colourgym.envs._objects import ObsMode
from colourgym.envs._task_base import MAX_DRAWS, TaskEnv, image_fields
from colourgym.scene._robotx import light_sequences, sample_light_buoy_batch
from colourgym.utils._deprecation import UNSET
from colourgym.utils._errors import ColourGymError

#: The action that watches one more frame; ``1 + i`` reports ``env.sequences[i]``.
WATCH = 0


class ScanTheCodeEnv(TaskEnv):
    """Scan the code: watch the light buoy's panel frame by frame, then report its sequence.

    ## Description
    The RobotX light buoy shows three colours, 1 s each (no colour twice in a row), then is
    dark for 2 s, over and over. An episode is one buoy (the ``light-buoy`` scenario's, at a
    random moment of its cycle, under the scenario's lighting) seen ``frames_per_s`` times a
    second. Each step the agent watches another frame or reports the sequence; as in VRX's
    scan-and-dock scoring, one report is allowed and only an exactly right one scores.

    ## Action Space
    ``Discrete(1 + len(env.unwrapped.sequences))``: ``0`` watches the next frame; ``1 + i``
    reports ``env.unwrapped.sequences[i]``, every sequence of three of the scenario's colours
    with none twice in a row (36 of red, green, blue and yellow), in ``itertools.product``
    order. ``env.unwrapped.report_action(("red", "green", "blue"))`` gives the action of one.

    ## Observation Space
    ``Dict`` of ``mean_rgb`` (``(3,)`` float32, 0-255: the panel's mean colour, from the
    image's pixels, or from the analytic patch sampler in ``features`` mode), ``lit``
    (``Discrete(2)``: 1 while the panel shows a colour), ``frame`` (``Discrete(max_frames)``:
    this frame's number in the episode, 0 at reset), and in ``image`` and ``both`` modes
    ``image`` (``(height, width, 3)`` uint8 sRGB) and ``mask`` (``(height, width)`` uint8, 1
    on the panel).

    ## Rewards
    ``correct_reward`` (+10, VRX's ``color_bonus_points``) for reporting the right sequence;
    0 for a wrong one and for watching.

    ## Starting State
    ``reset(seed=...)`` fixes the buoy, its sequence, its moment at the first frame, the light
    and the sensor noise. ``reset(options={"regime": "dusk"})`` lights that episode by
    another regime of the scenario (``env.unwrapped.regimes``).

    ## Episode End
    Terminates on a report (``info["sequence"]`` then holds the true sequence and
    ``info["correct"]`` whether it was reported); truncates when the agent watches past frame
    ``max_frames - 1`` (the observation is then the last frame again).

    ## Arguments
    scenario_options
        Options of the ``light-buoy`` scenario (``{"regime": "fog", "led_radiance": 0.5}``).
    obs_mode
        ``"image"`` (pyrender), ``"features"`` (patch sampler, no GL) or ``"both"``.
        Unset, ``"image"`` with a :class:`FutureWarning`: the default is ``"features"``
        from the next release, as everywhere else in colourgym.
    frames_per_s
        Frames per second of the cycle (0.5-30): at 2, each colour shows in two frames.
    max_frames
        Frames in an episode (1-10000); 20 at 2 frames a second is two cycles.
    correct_reward
        Reward of the right report.
    min_pixels
        A buoy whose panel covers fewer pixels is not used (another is drawn).
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v0: Initial version.
    """

    scenarios = ("light-buoy",)
    draws_first_view = False  # each frame is drawn from the buoy's own seed (see _show)

    def __init__(
        self,
        *,
        scenario_options: dict | None = None,
        obs_mode: ObsMode = UNSET,
        frames_per_s: float = 2.0,
        max_frames: int = 20,
        correct_reward: float = 10.0,
        min_pixels: int = 20,
        render_mode: str | None = None,
    ) -> None:
        if not (isinstance(frames_per_s, int | float) and 0.5 <= frames_per_s <= 30):
            raise ColourGymError(f"frames_per_s must be within 0.5-30, got {frames_per_s!r}")
        if not (isinstance(max_frames, int) and 1 <= max_frames <= 10_000):
            raise ColourGymError(f"max_frames must be an int within 1-10000, got {max_frames!r}")
        super().__init__("light-buoy", scenario_options=scenario_options, obs_mode=obs_mode,
                         min_pixels=min_pixels, render_mode=render_mode)  # fmt: skip
        self.frames_per_s = float(frames_per_s)
        self.max_frames = max_frames
        self.correct_reward = check_number("correct_reward", correct_reward)
        self.colours = tuple(self.scenario.config.colours)
        self.sequences = light_sequences(self.colours)
        self.action_space = spaces.Discrete(1 + len(self.sequences))
        cfg = self.scenario.config
        fields: dict[str, spaces.Space] = {
            "mean_rgb": spaces.Box(0.0, 255.0, (3,), np.float32),
            "lit": spaces.Discrete(2),
            "frame": spaces.Discrete(max_frames),
        }
        if self._images:
            fields.update(image_fields(cfg.height, cfg.width, None))
        self.observation_space = spaces.Dict(fields)

    def report_action(self, sequence) -> int:
        """The action that reports ``sequence`` (three colour names)."""
        sequence = tuple(sequence)
        if sequence not in self.sequences:
            raise ColourGymError(
                f"{sequence!r} is not a light sequence: three of {', '.join(self.colours)}, "
                "none twice in a row"
            )
        return 1 + self.sequences.index(sequence)

    def _show(self, frame: int):
        """Observe the episode's buoy at frame ``frame``."""
        t = self._t0 + frame / self.frames_per_s
        draw = functools.partial(
            sample_light_buoy_batch, config=self._feed.config, sequence=self._sequence, time_s=t
        )
        self._feed.use(self._feed.scenario, draw)
        assert self._streams is not None  # the episode's, set by reset
        streams = self._streams.replace(scene=np.random.default_rng(self._buoy_seed))
        self._view = self._source.view(streams)
        self._frame = frame

    def _obs(self) -> dict[str, Any]:
        view = self._view
        assert view is not None  # set by reset and each step
        state = view.scene.conditions["state"]
        obs: dict[str, Any] = {
            "mean_rgb": np.zeros(3, np.float32),
            "lit": int(state != "off"),
            "frame": int(self._frame),
        }
        if len(view.visible):
            obs["mean_rgb"] = view.features[0].astype(np.float32)
        if self._images:
            assert view.frame is not None  # rendered in the image modes
            obs["image"] = view.frame.image.copy()
            obs["mask"] = view.frame.named_masks[0].astype(np.uint8)
        return obs

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start watching a new buoy; the seed fixes the buoy, its sequence and its moment."""
        self._begin(seed, options)
        assert self._streams is not None  # set by _begin
        # A buoy whose panel the camera sees: its first frame is the scenario's own sample.
        for _ in range(MAX_DRAWS):
            self._buoy_seed = int(self._streams.scene.integers(2**63 - 1))
            buoy = np.random.default_rng(self._buoy_seed)
            first = sample_light_buoy_batch(buoy, 1, self._feed.config)
            conditions = first.scene(0).conditions
            self._sequence = tuple(conditions["sequence"])
            self._t0 = float(conditions["time_s"])
            # Frame 0 is this very scene (the buoy's own sequence and moment): observe it as is.
            self._view = self._source.views_of(first, self._streams.render)[0]
            self._frame = 0
            if len(self._view.visible):
                break
        else:
            raise ColourGymError(
                f"no light buoy of {MAX_DRAWS} showed its panel; check the scenario options "
                "(distance, width, height) and min_pixels"
            )
        return self._obs(), {"regime": self._feed.config.regime}

    def step(self, action):
        """Watch the next frame (``0``) or report sequence ``action - 1``."""
        self._check_running()
        action = check_action(
            self.action_space,
            action,
            f"use 0 to watch the next frame or 1-{len(self.sequences)} to report "
            "env.unwrapped.sequences[action - 1]",
        )
        info: dict[str, Any] = {}
        if action == WATCH:
            truncated = self._frame + 1 >= self.max_frames
            if not truncated:
                self._show(self._frame + 1)
            self._done = truncated
            return self._obs(), 0.0, False, truncated, info
        reported = self.sequences[action - 1]
        correct = reported == self._sequence
        info.update(sequence=self._sequence, reported=reported, correct=correct)
        self._done = True
        return self._obs(), self.correct_reward if correct else 0.0, True, False, info
