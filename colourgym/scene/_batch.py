"""Many scenes as arrays: what their colours are made of, for observers that vectorise.

The patch sampler and a simulated person look at a scene's named surfaces, its lights and its
camera, never at the rest. A :class:`SceneBatch` holds exactly that for many scenes at once,
as arrays, and builds the full :class:`~colourgym.scene.Scene` objects only when asked (to
render one, to describe it). A scenario with a vectorised sampler fills the arrays directly;
any list of scenes can be turned into a batch with :meth:`SceneBatch.from_scenes`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from colourgym.scene._scene import SHAPES, Scene
from colourgym.scene._skydome import SkyDomes
from colourgym.utils._errors import ColourGymError

#: Part shapes by index, as :attr:`SceneBatch.part_shape` numbers them.
PART_SHAPES = tuple(sorted(SHAPES))
_SHAPE_INDEX = {shape: i for i, shape in enumerate(PART_SHAPES)}


def camera_row(camera) -> tuple[float, ...]:
    """A camera pose as one row of :attr:`SceneBatch.camera`: position, target, yfov, size."""
    return (*camera.position, *camera.target, camera.yfov, camera.width, camera.height)


@dataclass(frozen=True, eq=False)
class SceneBatch:
    """Scenes as arrays: per scene, its camera and lights; per named part, what it is made of.

    Objects are numbered over the whole batch, scene after scene, in each scene's mask
    order; named parts are listed object by object. All arrays are read-only.

    Attributes
    ----------
    n_objects
        ``(S,)`` objects in each scene.
    camera
        ``(S, 9)`` camera position (3), target (3), vertical field of view (radians), image
        width and height.
    fog_density
        ``(S,)`` per metre.
    sun_spd, sky_spd
        ``(S, 81)`` relative spectral power of the sun and of the sky.
    sun_irradiance, sky_irradiance
        ``(S,)``.
    sun_direction
        ``(S, 3)`` the direction the sunlight travels.
    water_spd, water_irradiance
        ``(S, 81)`` and ``(S,)``: the light the water sends up (on a surface facing down);
        zero for scenes without it (indoors). Optional when made.
    sky_radiance
        ``(S, 81)`` radiance of the sky background (:attr:`Scene.sky_radiance`).
    illuminant
        ``(S, 81)`` the light a person adapts to (:meth:`Scene.illuminant`).
    part_object
        ``(P,)`` the object (over the batch) each named part belongs to, non-decreasing.
    part_shape
        ``(P,)`` index of the part's shape in :data:`PART_SHAPES`.
    part_pose
        ``(P, 13)`` size (3), offset (3), rotation about x, y, z, the object's yaw and
        position (3): what places the part in the world.
    part_reflectance
        ``(P, 81)``.
    part_emission
        ``(P, 81)`` emitted spectral radiance; zero for parts that emit nothing.
    part_emits
        ``(P,)`` whether the part emits light (an LED panel).
    lit
        ``(S,)`` whether the scene has a sun and a sky (the first of each is in the arrays).
    circumsolar
        ``(S,)`` the circumsolar share of the sun's irradiance (:attr:`Scene.circumsolar`);
        optional when made (none).
    wave_slope_variance
        ``(S,)`` :attr:`Scene.wave_slope_variance`; optional when made (the scene default).
    indoors, wall_reflectance
        ``(S,)`` whether the scene is in a room (:attr:`Scene.environment` ``"room"``) and
        ``(S, 81)`` the reflectance of its wall (:attr:`Scene.water`), zero at sea; optional
        when made (at sea).
    sky_dome
        The skies' radiance over the dome (:class:`~colourgym.scene._skydome.SkyDomes`);
        optional when made (a uniform sky of ``sky_radiance`` for every scene).
    frame_parts
        The parts that are not named (a totem's white body, a dock's frame, props): drawn,
        so in the frame the camera meters, though never asked about. :class:`FrameParts`,
        or ``None`` when made: then taken from the built scenes on first use
        (:meth:`unnamed_parts`).
    """

    n_objects: np.ndarray
    camera: np.ndarray
    fog_density: np.ndarray
    sun_spd: np.ndarray
    sun_irradiance: np.ndarray
    sun_direction: np.ndarray
    sky_spd: np.ndarray
    sky_irradiance: np.ndarray
    sky_radiance: np.ndarray
    illuminant: np.ndarray
    part_object: np.ndarray
    part_shape: np.ndarray
    part_pose: np.ndarray
    part_reflectance: np.ndarray
    part_emission: np.ndarray
    part_emits: np.ndarray
    lit: np.ndarray
    build: Callable[[int], Scene] = field(repr=False)
    water_spd: np.ndarray | None = None
    water_irradiance: np.ndarray | None = None
    circumsolar: np.ndarray | None = None
    wave_slope_variance: np.ndarray | None = None
    frame_parts: FrameParts | None = None
    indoors: np.ndarray | None = None
    wall_reflectance: np.ndarray | None = None
    sky_dome: SkyDomes | None = None

    def __post_init__(self) -> None:
        if self.sky_dome is None:
            sky = self.sky_spd * self.sky_irradiance[:, None]
            object.__setattr__(self, "sky_dome", SkyDomes.uniform(sky))
        if self.indoors is None:
            object.__setattr__(self, "indoors", np.zeros(len(self.n_objects), dtype=bool))
        if self.wall_reflectance is None:
            object.__setattr__(self, "wall_reflectance", np.zeros_like(self.sky_spd))
        if self.circumsolar is None:
            object.__setattr__(self, "circumsolar", np.zeros(len(self.n_objects)))
        if self.wave_slope_variance is None:
            default = Scene.__dataclass_fields__["wave_slope_variance"].default
            object.__setattr__(self, "wave_slope_variance", np.full(len(self.n_objects), default))
        if self.water_spd is None:
            object.__setattr__(self, "water_spd", np.zeros_like(self.sky_spd))
        if self.water_irradiance is None:
            object.__setattr__(self, "water_irradiance", np.zeros(len(self.n_objects)))
        for f in self.__dataclass_fields__:
            value = getattr(self, f)
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
        object.__setattr__(self, "_scenes", {})

    def __len__(self) -> int:
        return len(self.n_objects)

    def scene(self, i: int) -> Scene:
        """Scene ``i`` of the batch, built on first use and kept."""
        scenes = self._scenes  # type: ignore[attr-defined]
        if i not in scenes:
            if not 0 <= i < len(self):
                raise IndexError(f"scene {i} of a batch of {len(self)}")
            scenes[i] = self.build(i)
        return scenes[i]

    @cached_property
    def offsets(self) -> np.ndarray:
        """``(S + 1,)`` the first object of each scene over the batch, then the total."""
        return np.concatenate([[0], np.cumsum(self.n_objects)])

    @cached_property
    def scene_of_object(self) -> np.ndarray:
        """``(O,)`` the scene of each object."""
        return np.repeat(np.arange(len(self)), self.n_objects)

    @cached_property
    def object_part(self) -> np.ndarray:
        """``(O,)`` each object's first named part: the one a person names it by."""
        return np.searchsorted(self.part_object, np.arange(int(self.offsets[-1])))

    def chunk(self, start: int, stop: int) -> SceneBatch:
        """Scenes ``start`` to ``stop`` (a slice) as a batch of their own (array views)."""
        first, last = int(self.offsets[start]), int(self.offsets[stop])
        p0, p1 = np.searchsorted(self.part_object, [first, last])
        per_scene = {
            f: getattr(self, f)[start:stop]
            for f in ("n_objects", "camera", "fog_density", "sun_spd", "sun_irradiance",
                      "sun_direction", "sky_spd", "sky_irradiance", "sky_radiance",
                      "illuminant", "lit", "water_spd", "water_irradiance", "circumsolar",
                      "wave_slope_variance", "indoors", "wall_reflectance")
        }  # fmt: skip
        frame = None if self.frame_parts is None else self.frame_parts.chunk(start, stop, first)
        per_part = {
            f: getattr(self, f)[p0:p1]
            for f in ("part_shape", "part_pose", "part_reflectance", "part_emission",
                      "part_emits")
        }  # fmt: skip
        assert self.sky_dome is not None  # set by __post_init__
        return SceneBatch(
            **per_scene, **per_part, part_object=self.part_object[p0:p1] - first,
            build=lambda i: self.scene(start + i), frame_parts=frame,
            sky_dome=self.sky_dome.take(slice(start, stop)),
        )  # fmt: skip

    def unnamed_parts(self) -> FrameParts:
        """:attr:`frame_parts`, or the unnamed parts of the built scenes if not given."""
        if self.frame_parts is None:
            object.__setattr__(
                self, "frame_parts", FrameParts.of_scenes([self.scene(i) for i in range(len(self))])
            )
        assert self.frame_parts is not None  # given, or set just above
        return self.frame_parts

    @classmethod
    def from_scenes(cls, scenes: Sequence[Scene]) -> SceneBatch:
        """The batch of scenes made already (by a scenario without a vectorised sampler)."""
        scenes = list(scenes)
        n_scenes = len(scenes)
        grid = scenes[0].sky_radiance.shape[0] if scenes else 81
        none = np.zeros(grid)
        down = (0.0, 0.0, -1.0)
        camera, fog, spds, irradiances, sun_directions, lit = [], [], [], [], [], []
        circumsolar, waves, walls = [], [], []
        water_spd, water_irradiance = [], []
        part_object, part_shape, pose, refl, emitters = [], [], [], [], []
        # Scenes lit by other lights than one sun and one sky add up their own illuminant.
        other_lights, indoors = [], []
        first = 0
        for scene in scenes:
            cam = scene.camera
            camera.append(camera_row(cam))
            fog.append(scene.fog_density)
            circumsolar.append(scene.circumsolar)
            waves.append(scene.wave_slope_variance)
            walls.append(scene.water.reflectance if scene.environment == "room" else none)
            sun = sky = water = None
            for light in scene.lights:
                if light.kind == "sun" and sun is None:
                    sun = light
                elif light.kind == "sky" and sky is None:
                    sky = light
                elif light.kind == "water" and water is None:
                    water = light
            water_spd.append(none if water is None else water.spd)
            water_irradiance.append(0.0 if water is None else water.irradiance)
            spds.append(none if sun is None else sun.spd)
            spds.append(none if sky is None else sky.spd)
            irradiances.append((0.0 if sun is None else sun.irradiance,
                                0.0 if sky is None else sky.irradiance))  # fmt: skip
            sun_directions.append(down if sun is None else sun.direction)
            lit.append(sun is not None and sky is not None)
            indoors.append(scene.environment == "room")
            if not lit[-1] or len(scene.lights) != 2 + (water is not None):
                other_lights.append(len(lit) - 1)
            for k, obj in enumerate(scene.objects):
                for part in obj.parts:
                    if not part.named:
                        continue
                    part_object.append(first + k)
                    part_shape.append(_SHAPE_INDEX[part.shape])
                    pose.append((*part.size, *part.offset, *part.rotation, obj.yaw,
                                 *obj.position))  # fmt: skip
                    refl.append(part.surface.reflectance)
                    if part.emission is not None:
                        emitters.append((len(refl) - 1, part.emission))
            first += len(scene.objects)
        spd = np.array(spds, dtype=float).reshape(n_scenes, 2, grid)
        irradiance = np.array(irradiances, dtype=float).reshape(n_scenes, 2)
        sun_direction = np.array(sun_directions, dtype=float).reshape(n_scenes, 3)
        # Scene.illuminant(): the sun on a horizontal surface (indoors the lamp whole), then
        # the sky; the same sums in the same order.
        cos = np.where(indoors, 1.0, np.maximum(0.0, -sun_direction[:, 2]))
        illuminant = (irradiance[:, 0] * cos)[:, None] * spd[:, 0] + irradiance[:, 1:2] * spd[:, 1]
        for s in other_lights:
            illuminant[s] = scenes[s].illuminant()
        emission = np.zeros((len(refl), grid))
        for row, values in emitters:
            emission[row] = values
        emits = np.zeros(len(refl), dtype=bool)
        emits[[row for row, _ in emitters]] = True
        return cls(
            n_objects=np.array([len(sc.objects) for sc in scenes], dtype=np.int64),
            camera=np.array(camera, dtype=float).reshape(n_scenes, 9),
            fog_density=np.array(fog, dtype=float),
            sun_spd=spd[:, 0],
            sun_irradiance=irradiance[:, 0],
            sun_direction=sun_direction,
            sky_spd=spd[:, 1],
            sky_irradiance=irradiance[:, 1],
            sky_radiance=np.array([sc.sky_radiance for sc in scenes]).reshape(n_scenes, grid),
            illuminant=illuminant,
            part_object=np.array(part_object, dtype=np.int64),
            part_shape=np.array(part_shape, dtype=np.int64),
            part_pose=np.array(pose, dtype=float).reshape(-1, 13),
            part_reflectance=np.array(refl, dtype=float).reshape(-1, grid),
            part_emission=emission,
            part_emits=emits,
            lit=np.array(lit, dtype=bool),
            build=scenes.__getitem__,
            water_spd=np.array(water_spd, dtype=float).reshape(n_scenes, grid),
            water_irradiance=np.array(water_irradiance, dtype=float),
            circumsolar=np.array(circumsolar, dtype=float),
            wave_slope_variance=np.array(waves, dtype=float),
            frame_parts=None,  # the unnamed parts, from the scenes when first needed
            indoors=np.array(indoors, dtype=bool),
            wall_reflectance=np.array(walls, dtype=float).reshape(n_scenes, grid),
            sky_dome=_domes_of(scenes, spd[:, 1] * irradiance[:, 1:2]),
        )

    def check_lit(self, who: str) -> None:
        """Refuse a batch with a scene that lacks a sun or a sky, for ``who`` needs both."""
        if not self.lit.all():
            raise ColourGymError(f"{who} needs a scene lit by a sun and a sky")


def _domes_of(scenes: Sequence[Scene], sky: np.ndarray) -> SkyDomes | None:
    """The scenes' domes, a uniform row for each scene without one; ``None`` if none has."""
    if not any(sc.sky_dome is not None for sc in scenes):
        return None
    rows = [sc.sky_dome if sc.sky_dome is not None else SkyDomes.uniform(sky[i : i + 1])
            for i, sc in enumerate(scenes)]  # fmt: skip
    return SkyDomes.concatenate(rows)


@dataclass(frozen=True, eq=False)
class FrameParts:
    """Parts drawn but never named, of many scenes: what else the camera's frame holds.

    Attributes
    ----------
    scene
        ``(Q,)`` each part's scene, non-decreasing.
    owner
        ``(Q,)`` the object (numbered over the batch, as :attr:`SceneBatch.part_object`) the
        part belongs to; -1 for a prop.
    shape, pose, reflectance
        As :attr:`SceneBatch.part_shape`, :attr:`SceneBatch.part_pose` and
        :attr:`SceneBatch.part_reflectance`; a prop's pose has no object (yaw and position
        0).
    """

    scene: np.ndarray
    owner: np.ndarray
    shape: np.ndarray
    pose: np.ndarray
    reflectance: np.ndarray

    def __post_init__(self) -> None:
        for f in self.__dataclass_fields__:
            getattr(self, f).setflags(write=False)

    def __len__(self) -> int:
        return len(self.scene)

    def chunk(self, start: int, stop: int, first_object: int) -> FrameParts:
        """The parts of scenes ``start`` to ``stop``, their scenes and objects renumbered.

        Scenes count from ``start``, objects from ``first_object``.
        """
        a, b = np.searchsorted(self.scene, [start, stop])
        owner = np.where(self.owner[a:b] >= 0, self.owner[a:b] - first_object, -1)
        return FrameParts(self.scene[a:b] - start, owner, self.shape[a:b], self.pose[a:b],
                          self.reflectance[a:b])  # fmt: skip

    @classmethod
    def of_parts(
        cls,
        scene: np.ndarray,
        owner: np.ndarray,
        shape: np.ndarray,
        pose: np.ndarray,
        reflectance: np.ndarray,
    ) -> FrameParts:
        """Parts of many scenes, given in any order, in :meth:`of_scenes`' order.

        Each scene's objects' parts first (by owner, then as given), then its props
        (``owner`` -1, as given): what :meth:`of_scenes` gives for the scenes they make, without
        building them.
        """
        scene, owner = np.asarray(scene, dtype=np.int64), np.asarray(owner, dtype=np.int64)
        prop = owner < 0
        order = np.lexsort((np.arange(len(scene)), np.where(prop, 0, owner), prop, scene))
        return cls(
            scene[order], owner[order], np.asarray(shape, dtype=np.int64)[order],
            np.asarray(pose, dtype=float).reshape(-1, 13)[order],
            np.asarray(reflectance, dtype=float)[order],
        )  # fmt: skip

    @classmethod
    def of_scenes(cls, scenes: Sequence[Scene]) -> FrameParts:
        """The unnamed parts and the props of ``scenes``."""
        scene, owner, shape, pose, refl = [], [], [], [], []
        first = 0
        for i, sc in enumerate(scenes):
            for k, obj in enumerate(sc.objects):
                for part in obj.parts:
                    if not part.named:
                        scene.append(i)
                        owner.append(first + k)
                        shape.append(_SHAPE_INDEX[part.shape])
                        pose.append((*part.size, *part.offset, *part.rotation, obj.yaw,
                                     *obj.position))  # fmt: skip
                        refl.append(part.surface.reflectance)
            first += len(sc.objects)
            for part in sc.props:
                scene.append(i)
                owner.append(-1)
                shape.append(_SHAPE_INDEX[part.shape])
                pose.append((*part.size, *part.offset, *part.rotation, 0.0, 0.0, 0.0, 0.0))
                refl.append(part.surface.reflectance)
        grid = scenes[0].sky_radiance.shape[0] if len(scenes) else 81
        return cls(
            np.array(scene, dtype=np.int64), np.array(owner, dtype=np.int64),
            np.array(shape, dtype=np.int64),
            np.array(pose, dtype=float).reshape(-1, 13),
            np.array(refl, dtype=float).reshape(-1, grid),
        )  # fmt: skip
