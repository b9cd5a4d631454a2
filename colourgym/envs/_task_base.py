"""What the RobotX task environments share: options, seeding, observing objects, rendering."""

from __future__ import annotations

import dataclasses
from collections import deque
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from colourgym.envs._checks import check_int
from colourgym.envs._colour_query import InvalidAction
from colourgym.envs._objects import ObjectSource, ObsMode, SceneView, check_modes
from colourgym.scene._batch import SceneBatch
from colourgym.scene._lighting import REGIME_ALIASES
from colourgym.scene._scenarios import Scenario, make_scenario
from colourgym.utils._deprecation import changing_default
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import SeedStreams, copy_generator, spawn_streams

#: Scenes drawn at most to find one that shows what a task needs, before giving up.
MAX_DRAWS = 1000

#: Episodes whose first scene is drawn and observed ahead, at most (``features`` mode).
MAX_AHEAD = 64

#: An episode's first view drawn ahead (:meth:`TaskEnv._draw_ahead`): the scenario it was
#: drawn for, the view, and the episode's scene and render streams after it.
FirstView = tuple[Scenario, SceneView, np.random.Generator, np.random.Generator]


def check_multi_action(space: spaces.MultiDiscrete, action, what: str) -> np.ndarray:
    """Return ``action`` as an int64 array if ``space`` contains it, else :class:`InvalidAction`.

    Integers only (a list, tuple or integer array of the space's shape): bools, floats and
    strings are refused, as :func:`check_action` refuses them for a ``Discrete`` space.
    """
    try:
        a = np.asarray(action)
    except (TypeError, ValueError):
        a = np.asarray(None)
    if a.dtype.kind not in "iu" or a.shape != space.shape or not space.contains(a.astype(np.int64)):
        raise InvalidAction(f"invalid action {action!r}: {what}")
    return a.astype(np.int64)


def fresh(obs: dict[str, Any]) -> dict[str, Any]:
    """A copy of ``obs`` that shares no array with it (users keep what they are given)."""
    return {k: v.copy() if isinstance(v, np.ndarray) else v for k, v in obs.items()}


class _SceneFeed:
    """What an :class:`ObjectSource` samples from: a scenario, or a batch draw chosen per view.

    The task environments keep one source (one renderer) for their life and change what it
    samples per episode (a reset's ``regime``) or per frame (the light buoy's moment).
    ``draw(rng, n)``, when given, returns a :class:`SceneBatch` of ``n`` scenes.
    """

    def __init__(self, scenario: Scenario) -> None:
        self.use(scenario)

    def use(self, scenario: Scenario, draw=None) -> None:
        self.scenario = scenario
        self.name = scenario.name
        self.config = scenario.config
        self.width, self.height = scenario.width, scenario.height
        self.draw = draw

    def sample_batch(self, rng: np.random.Generator, n: int) -> SceneBatch:
        if self.draw is None:
            return self.scenario.sample_batch(rng, n)
        return self.draw(rng, n)


def image_fields(height: int, width: int, n: int | None) -> dict[str, spaces.Space]:
    """The ``image`` field and the named-surface ``mask`` (one) or ``masks`` (``n``) fields."""
    fields: dict[str, spaces.Space] = {"image": spaces.Box(0, 255, (height, width, 3), np.uint8)}
    if n is None:
        fields["mask"] = spaces.Box(0, 1, (height, width), np.uint8)
    else:
        fields["masks"] = spaces.Box(0, 1, (n, height, width), np.uint8)
    return fields


class TaskEnv(gym.Env):
    """Base of the RobotX task environments: one scenario, observed in one of the modes.

    Subclasses set :attr:`scenarios` (the scenario names they accept) and implement
    ``reset`` and ``step`` with :meth:`_begin`, :meth:`_draw_view` and :meth:`_slots`.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}
    #: Scenario names the task accepts; the first is the default.
    scenarios: tuple[str, ...] = ()
    #: Whether an episode begins with :meth:`_draw_view` (its first scene can be drawn ahead).
    draws_first_view: bool = True
    #: Reset options beyond ``regime`` that the task accepts.
    reset_options: tuple[str, ...] = ()

    def __init__(
        self,
        scenario: str,
        *,
        scenario_options: dict | None,
        obs_mode: ObsMode,
        min_pixels: int,
        render_mode: str | None,
    ) -> None:
        obs_mode = changing_default(type(self).__name__, "obs_mode", obs_mode, "image", "features")
        check_modes(self.metadata, render_mode, obs_mode)
        if scenario not in self.scenarios:
            raise ColourGymError(
                f"{type(self).__name__} takes scenario {', '.join(map(repr, self.scenarios))}, "
                f"got {scenario!r}"
            )
        check_int("min_pixels", min_pixels, 1)
        if scenario_options is not None and not isinstance(scenario_options, dict):
            raise ColourGymError(f"scenario_options must be a dict, got {scenario_options!r}")
        self.scenario = make_scenario(scenario, **(scenario_options or {}))
        self.obs_mode = obs_mode
        self.render_mode = render_mode
        self._feed = _SceneFeed(self.scenario)
        self._source = ObjectSource(self._feed, obs_mode, min_pixels=min_pixels)
        self._view: SceneView | None = None
        self._done = True
        self._streams: SeedStreams | None = None
        # The episodes' seed streams are children of one SeedSequence, so those of the next
        # episodes are known ahead and their first scenes can be drawn and observed together.
        self._episode_seeds: np.random.SeedSequence | None = None
        self._ahead: deque[tuple[SeedStreams, FirstView | None]] = deque()
        self._ahead_size = 1
        self._first: FirstView | None = None

    @property
    def regimes(self) -> tuple[str, ...]:
        """The lighting regimes a reset's ``regime`` option may name."""
        return self.scenario.regimes

    @property
    def _images(self) -> bool:
        return self.obs_mode != "features"

    def _begin(self, seed: int | None, options: dict[str, Any] | None) -> dict[str, Any]:
        """Seed the episode and apply its options; returns the task's own options."""
        super().reset(seed=seed)
        options = dict(options or {})
        valid = ("regime", *self.reset_options)
        unknown = sorted(set(options) - set(valid))
        if unknown:
            raise ColourGymError(
                f"unknown reset option(s) {', '.join(unknown)}; valid: {', '.join(valid)}"
            )
        scenario = self.scenario
        if "regime" in options:
            regime = options.pop("regime")
            if regime not in self.regimes and REGIME_ALIASES.get(regime) not in self.regimes:
                raise ColourGymError(
                    f"unknown regime {regime!r} for scenario {scenario.name!r}; "
                    f"valid: {', '.join(self.regimes)}"
                )
            scenario = Scenario(scenario.name, dataclasses.replace(scenario.config, regime=regime))
        self._feed.use(scenario)
        if seed is not None or self._episode_seeds is None:
            self._episode_seeds = np.random.SeedSequence(int(self.np_random.integers(2**63 - 1)))
            self._ahead.clear()
            self._ahead_size = 1
        if not self._ahead:
            self._ahead.extend(self._draw_ahead())
        self._streams, self._first = self._ahead.popleft()
        self._done = False
        return options

    def _draw_ahead(self) -> list[tuple[SeedStreams, FirstView | None]]:
        """The seed streams of the next episodes, each with its first view drawn ahead.

        In ``features`` mode the first scene of each of the next episodes is sampled from a
        copy of its scene stream and observed with a copy of its render stream, all in one
        batch: the view and the streams after it are those the episode would reach alone.
        The batch doubles while its views are used, up to :data:`MAX_AHEAD`, and falls back
        to one when an episode asks for another scenario (a reset's ``regime``).
        """
        assert self._episode_seeds is not None  # set by _begin
        if self.obs_mode != "features" or not self.draws_first_view:
            return [(spawn_streams(self._episode_seeds.spawn(1)[0]), None)]
        ahead = self._ahead_size
        # The next batch: twice as many while the episodes use them (one after a miss).
        self._ahead_size = min(MAX_AHEAD, 2 * ahead)
        streams = [spawn_streams(c) for c in self._episode_seeds.spawn(ahead)]
        scenario = self._feed.scenario
        scene = [copy_generator(s.scene) for s in streams]
        render = [copy_generator(s.render) for s in streams]
        u = np.stack([g.random(scenario.draws_per_scene) for g in scene])
        views = self._source.views_of(scenario.from_draws(u), render)
        return [
            (s, (scenario, view, sg, rg))
            for s, view, sg, rg in zip(streams, views, scene, render, strict=True)
        ]

    def _draw_view(self, ok, what: str, streams: SeedStreams | None = None) -> SceneView:
        """Observe scenes until one satisfies ``ok(view)`` (at most :data:`MAX_DRAWS`).

        The episode's first view may have been drawn ahead (:meth:`_draw_ahead`); it is used
        when the episode asks for the scenario it was drawn for.
        """
        first, self._first = self._first, None
        tries = MAX_DRAWS
        if first is not None and streams is None:
            scenario, view, scene, render = first
            if scenario == self._feed.scenario and self._feed.draw is None:
                assert self._streams is not None  # the episode's, set with its first view
                self._streams = self._streams.replace(scene=scene, render=render)
                if ok(view):
                    return view
                tries -= 1
            else:
                self._ahead_size = 1
        streams = self._streams if streams is None else streams
        assert streams is not None  # an episode's, set by _begin
        for _ in range(tries):
            view = self._source.view(streams)
            if ok(view):
                return view
        raise ColourGymError(
            f"no scene of {MAX_DRAWS} showed {what}; check the scenario options "
            f"(distance, width, height) and min_pixels"
        )

    def _slots(self, view: SceneView, objects, n: int) -> dict[str, np.ndarray]:
        """The ``mean_rgb``, ``visible`` (and ``masks``) fields of ``n`` slots.

        ``objects`` holds each slot's index into the scene's objects, ``-1`` for an empty one.
        """
        mean = np.zeros((n, 3), np.float32)
        visible = np.zeros(n, np.int8)
        row = {int(k): r for r, k in enumerate(view.visible)}
        for slot, k in enumerate(objects):
            if int(k) in row:
                mean[slot] = view.features[row[int(k)]]
                visible[slot] = 1
        obs: dict[str, np.ndarray] = {"mean_rgb": mean, "visible": visible}
        if self._images:
            frame = view.frame
            assert frame is not None  # rendered in the image modes
            masks = np.zeros((n, *frame.image.shape[:2]), np.uint8)
            for slot, k in enumerate(objects):
                if visible[slot]:
                    masks[slot] = frame.named_masks[int(k)]
            obs["image"] = frame.image.copy()
            obs["masks"] = masks
        return obs

    def _check_running(self) -> None:
        if self._streams is None:
            raise ColourGymError("call reset() before step()")
        if self._done:
            raise ColourGymError("the episode has ended; call reset() before step()")

    def render(self):
        """The current camera image (``rgb_array``), or ``None`` without a render mode."""
        if self.render_mode != "rgb_array" or self._view is None:
            return None
        frame = self._view.frame
        if frame is None:  # features mode renders only when asked to
            frame = self._source.renderer.render(self._view.scene)
        return frame.image.copy()

    def close(self) -> None:
        """Release the renderer's GL context, if one was opened."""
        self._source.close()
