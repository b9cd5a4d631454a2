"""Scenes turned into the visible objects an agent is shown, with their features."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, Literal, Protocol, cast, get_args

import numpy as np

from colourgym.learners._features import mean_rgb
from colourgym.learners._illuminant import CONSTANCY, LEARNED, estimate_light
from colourgym.learners._pipeline import SAMPLER_ESTIMATORS
from colourgym.optics._camera import CameraModel
from colourgym.render._frame import Frame
from colourgym.render._patch import PatchSampler
from colourgym.render._pyrender import PyrenderRenderer
from colourgym.scene._batch import SceneBatch
from colourgym.scene._scene import Scene, SceneObject
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import SeedStreams

#: How objects are observed: rendered images (pyrender), the analytic patch sampler (the same
#: colours without rasterising), or both.
ObsMode = Literal["image", "features", "both"]
OBS_MODES: tuple[str, ...] = get_args(ObsMode)


class SceneOracle(Protocol):
    """What the environments ask an oracle that looks at the scene (a simulated person)."""

    def true_names(self, scene: Scene, objects: list[SceneObject] | None = None) -> list[str]:
        """What each object is called, without slips (refused by a real person)."""
        ...

    def answer(
        self, scene: Scene, objects: list[SceneObject] | None, rng: np.random.Generator
    ) -> list[str]:
        """What the oracle answers about each object, as vocabulary terms (counted)."""
        ...


def check_scene_oracle(person, name: str) -> None:
    """Refuse an oracle that cannot be asked about a scene (it names pixels on a screen)."""
    from colourgym.oracle._person import ScreenPerson
    from colourgym.oracle._registry import list_oracles

    if isinstance(person, ScreenPerson):
        valid = [o for o in list_oracles() if o != name and o != "screen"]
        raise ColourGymError(
            f"oracle {name!r} names pixels shown on a screen, and this environment asks "
            f"about objects in the scene; use one of: {', '.join(valid)}"
        )


def check_modes(metadata: dict, render_mode: str | None, obs_mode: str) -> None:
    """Refuse a render mode an env's ``metadata`` does not list, or an unknown obs mode."""
    if render_mode is not None and render_mode not in metadata["render_modes"]:
        raise ColourGymError(
            f"unknown render_mode {render_mode!r}; valid: None, "
            + ", ".join(metadata["render_modes"])
        )
    if obs_mode not in OBS_MODES:
        raise ColourGymError(f"unknown obs_mode {obs_mode!r}; valid: {', '.join(OBS_MODES)}")


#: The patch sampler's frame level each analytic estimator is (see ``PatchObservation``).
_LEVELS = {"grey-world": "mean"}


def _green_one(level: np.ndarray) -> np.ndarray:
    level = np.maximum(np.asarray(level, dtype=float), 1e-9)
    return level / level[1]


def check_estimators(estimators, mode: str) -> tuple[str, ...]:
    """The estimators a source gives its views, checked for its observation mode."""
    if isinstance(estimators, str):
        estimators = (estimators,)
    estimators = tuple(dict.fromkeys(estimators))
    for m in estimators:
        if m not in CONSTANCY:
            raise ColourGymError(
                f"unknown illuminant estimator {m!r}; valid: {', '.join(CONSTANCY)}"
            )
        if mode == "features" and m not in SAMPLER_ESTIMATORS:
            raise ColourGymError(
                f"illuminant estimator {m!r} needs the frame's pixels, and features mode draws "
                f"no frame: use {' or '.join(SAMPLER_ESTIMATORS)}, or obs_mode 'image'"
            )
    return estimators


class SceneView:
    """One sampled scene and what the camera shows of it.

    Attributes
    ----------
    batch, index
        The batch of scenes sampled together and this scene's place in it.
    visible
        Indices of the objects shown (enough visible named pixels).
    features
        Mean RGB (0-255) of each shown object's named surface, ``(len(visible), 3)``: from the
        image in ``image`` and ``both`` modes, from the patch sampler in ``features`` mode.
    frame
        The rendered frame, or ``None`` in ``features`` mode.
    lights
        The frame's light, green = 1, by each of the source's ``estimators``: ``(3,)`` in
        the frame's linear RGB (:func:`~colourgym.learners.estimate_light` of the image; in
        ``features`` mode from the patch sampler's frame levels).
    """

    __slots__ = ("batch", "index", "visible", "features", "frame", "lights")

    def __init__(
        self, batch: SceneBatch, index: int, visible: np.ndarray, features: np.ndarray,
        frame: Frame | None, lights: dict[str, np.ndarray] | None = None,
    ) -> None:  # fmt: skip
        self.batch = batch
        self.index = index
        self.visible = visible
        self.features = features
        self.frame = frame
        self.lights = lights or {}

    @property
    def scene(self) -> Scene:
        """The scene (ground truth; for the person, never for learners), built on first use."""
        return self.batch.scene(self.index)

    @property
    def objects(self) -> np.ndarray:
        """Indices of the shown objects over the batch (:meth:`SimulatedPerson.batch_percepts`)."""
        return self.batch.offsets[self.index] + self.visible


class ScenarioLike(Protocol):
    """What an :class:`ObjectSource` samples: a scenario, or what stands for one.

    A :class:`~colourgym.scene.Scenario`, or a task environment's feed, which changes the
    scenario it samples per episode.
    """

    @property
    def name(self) -> str: ...

    @property
    def config(self) -> Any: ...

    @property
    def width(self) -> int: ...

    @property
    def height(self) -> int: ...

    def sample_batch(self, rng: np.random.Generator, n: int) -> SceneBatch: ...


class ObjectSource:
    """Sample scenes of a scenario and observe their objects in one of :data:`OBS_MODES`.

    Parameters
    ----------
    scenario
        The scenario (or a :class:`ScenarioLike`).
    mode
        ``"image"`` (pyrender), ``"features"`` (patch sampler, no GL) or ``"both"``.
    min_pixels
        Objects whose named surface covers fewer pixels are not shown.
    camera
        The camera model of both backends.
    estimators
        Illuminant estimators (:data:`~colourgym.learners.ESTIMATORS`) whose estimate of
        each frame's light every view carries (:attr:`SceneView.lights`). In ``features``
        mode grey world, from the frame's mean the patch sampler computes, and the learned
        estimator, of the thumbnail it draws (``learned_illuminant("sampler")``).
    """

    def __init__(
        self,
        scenario: ScenarioLike,
        mode: ObsMode = "image",
        *,
        min_pixels: int = 20,
        camera: CameraModel = CameraModel(),
        estimators: tuple[str, ...] = (),
    ) -> None:
        if mode not in OBS_MODES:
            raise ColourGymError(
                f"unknown observation mode {mode!r}; valid: {', '.join(OBS_MODES)}"
            )
        self.scenario = scenario
        self.mode = mode
        self.min_pixels = int(min_pixels)
        self.camera = camera
        self.estimators = check_estimators(estimators, mode)
        self._renderer: PyrenderRenderer | None = None
        self._sampler = (
            PatchSampler(camera, frame_levels=bool(self.estimators),
                         thumbnails=LEARNED in self.estimators) if mode == "features"
            else None
        )  # fmt: skip
        self.frames = 0

    @property
    def renderer(self) -> PyrenderRenderer:
        """The pyrender renderer, opened on first use."""
        if self._renderer is None:
            self._renderer = PyrenderRenderer(self.scenario.width, self.scenario.height,
                                              self.camera)  # fmt: skip
        return self._renderer

    def view(self, streams: SeedStreams) -> SceneView:
        """Sample a scene from ``streams.scene``, observe it (noise from ``streams.render``)."""
        return self.views(streams, 1)[0]

    def views(self, streams: SeedStreams, n: int) -> list[SceneView]:
        """The next ``n`` :meth:`view` s, sampled as one batch: the same scenes, in order.

        In ``features`` mode the ``n`` scenes are observed at once, which is much faster per
        scene than one at a time, and sees the same (noise included).
        """
        return self.views_of(self.scenario.sample_batch(streams.scene, n), streams.render)

    def views_of(self, batch: SceneBatch, render) -> list[SceneView]:
        """The views of the scenes of ``batch``, their noise from ``render``.

        ``render`` is the render stream, or in ``features`` mode one generator per scene
        (scenes of different episodes, each observed as it would be alone).
        """
        n = len(batch)
        self.frames += n
        if self._sampler is not None:
            out = []
            observed = self._sampler.observe_batch(batch, render)
            learned = None
            if LEARNED in self.estimators:
                # The learned estimator of the sampler's thumbnails, all the batch's at once
                # (the sampler draws them for it).
                from colourgym.learners._illuminant import frame_statistics, learned_illuminant

                stats = np.array(
                    [frame_statistics(cast("np.ndarray", obs.thumbnail)) for obs in observed]
                )
                learned = learned_illuminant("sampler").predict_statistics(stats)
            for i, obs in enumerate(observed):
                visible = np.flatnonzero(obs.visible & (obs.pixels >= self.min_pixels))
                lights = {}
                if obs.levels is not None:
                    lights = {m: cast("np.ndarray", learned)[i] if m == LEARNED
                              else _green_one(obs.levels[_LEVELS[m]])
                              for m in self.estimators}  # fmt: skip
                out.append(SceneView(batch, i, visible, obs.mean[visible], None, lights))
            return out
        out = []
        for i in range(n):
            frame = self.renderer.render(batch.scene(i), render)
            visible = np.flatnonzero(frame.visible_pixels() >= self.min_pixels)
            features = mean_rgb(frame.image, frame.named_masks[visible]) if len(visible) else (
                np.zeros((0, 3))
            )  # fmt: skip
            lights = {m: estimate_light(frame.image, m) for m in self.estimators}
            out.append(SceneView(batch, i, visible, features, frame, lights))
        return out

    def views_showing(self, streams: SeedStreams, n_objects: int) -> Iterator[SceneView]:
        """:meth:`view` s until they have shown ``n_objects`` objects, drawn in batches.

        Each batch is no larger than could show the objects still wanted (the scenario's
        ``max_objects`` a scene), so the scenes drawn, and the streams after them, are
        those of drawing one at a time. Every view is yielded, those showing nothing too.
        """
        most = getattr(getattr(self.scenario, "config", None), "max_objects", None)
        count = 0
        while count < n_objects:
            n = 1 if most is None else max(1, (n_objects - count) // most)
            for view in self.views(streams, n):
                count += len(view.visible)
                yield view

    def close(self) -> None:
        """Release the renderer's GL context, if one was opened."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
