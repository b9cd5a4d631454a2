"""Scenes on the water drawn as arrays: their lights, where their objects stand, their parts.

A scenario that samples this way takes a fixed number of uniform draws per scene: first the
lights' (:data:`~colourgym.scene._lighting.LIGHT_DRAWS`), then the layout's, then its own per
object. Scenes of many objects placed apart take :data:`LAYOUT_DRAWS` for the layout (how many
objects, the places tried: :func:`lay_out`); scenes of objects placed together or alone (a
dock, a platform, a light buoy) take a few of their own (:func:`fixed_layout`). A batch of
scenes is then exactly the scenes drawn one at a time, and the lighting regime never moves
the layout.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np

from colourgym.scene._batch import FrameParts, SceneBatch, camera_row
from colourgym.scene._lighting import OutdoorLights
from colourgym.scene._outdoor import (
    WATER_PAINT,
    OutdoorConfig,
    boat_camera,
    candidate_places,
    keep_apart,
    surface,
)
from colourgym.scene._scene import Part, Scene, SceneObject
from colourgym.scene._skydome import horizon_radiance, sky_domes
from colourgym.scene._spectral import WAVELENGTHS, reflectance_from_srgb

#: Most objects a scene can have.
MAX_OBJECTS = 12
#: Places tried per scene, in order, keeping each that is far enough from those kept.
CANDIDATES = 4 * MAX_OBJECTS
#: Uniform draws of the layout: the number of objects, then two per place tried.
LAYOUT_DRAWS = 1 + 2 * CANDIDATES


@dataclass(frozen=True, eq=False)
class Layout:
    """Where the objects of many scenes stand, and their own draws.

    Attributes
    ----------
    scene_of, slot
        ``(O,)`` each object's scene and its place among that scene's objects.
    n_objects
        ``(S,)`` objects per scene.
    offsets
        ``(S + 1,)`` the first object of each scene, then the total.
    positions
        ``(O, 2)`` ground positions (x across, y ahead), metres.
    own
        ``(S, k)`` each scene's draws after the layout's, for its objects (:meth:`draws`).
    """

    scene_of: np.ndarray
    slot: np.ndarray
    n_objects: np.ndarray
    offsets: np.ndarray
    positions: np.ndarray
    own: np.ndarray

    def draws(self, at: int, k: int = 1) -> np.ndarray:
        """Each object's ``k`` draws of the block that starts ``at`` after the layout's.

        Blocks hold :data:`MAX_OBJECTS` times ``k`` draws, ``k`` per object slot.
        """
        cols = at + k * self.slot[:, None] + np.arange(k)
        return self.own[self.scene_of[:, None], cols]


def pick(u: np.ndarray, n) -> np.ndarray:
    """Indices below ``n`` (an int, or one per draw) from uniform draws ``u``."""
    return np.minimum((u * n).astype(np.int64), np.asarray(n) - 1)


def lay_out(u: np.ndarray, count: tuple[int, int], config: OutdoorConfig, min_gap: float) -> Layout:
    """The layout of each scene from its draws after the lights' (``(S, >= LAYOUT_DRAWS)``).

    The number of objects is uniform within ``count``; they stand at the first places tried
    that are more than ``min_gap`` apart (:func:`keep_apart`).
    """
    lo, hi = count
    wanted = lo + pick(u[:, 0], hi - lo + 1)
    xy = candidate_places(u[:, 1:LAYOUT_DRAWS], config, config.distance)
    keep = keep_apart(xy, wanted, min_gap)
    scene_of, candidate = np.nonzero(keep)
    n_objects = keep.sum(axis=1)
    offsets = np.concatenate([[0], np.cumsum(n_objects)])
    slot = np.arange(len(scene_of)) - offsets[scene_of]
    return Layout(scene_of, slot, n_objects, offsets, xy[scene_of, candidate], u[:, LAYOUT_DRAWS:])


def fixed_layout(positions: np.ndarray, own: np.ndarray) -> Layout:
    """The layout of scenes of ``k`` objects each, standing at ``positions`` (``(S, k, 2)``).

    For scenarios whose objects are placed together (a dock's bays, a platform's faces) or
    alone, which need no places tried; ``own`` are each scene's draws for its objects.
    """
    n, k = positions.shape[:2]
    return Layout(
        scene_of=np.repeat(np.arange(n), k),
        slot=np.tile(np.arange(k), n),
        n_objects=np.full(n, k, dtype=np.int64),
        offsets=np.arange(n + 1) * k,
        positions=positions.reshape(n * k, 2),
        own=own,
    )


def reflectances(paints: np.ndarray) -> np.ndarray:
    """:func:`reflectance_from_srgb` of ``(O, 3)`` paints, none too."""
    return reflectance_from_srgb(paints) if len(paints) else np.zeros((0, len(WAVELENGTHS)))


def sea_batch(
    light: OutdoorLights,
    config: OutdoorConfig,
    layout: Layout,
    *,
    shape: np.ndarray,
    pose: np.ndarray,
    reflectance: np.ndarray,
    objects_of: Callable[[int], list[SceneObject]],
    part_object: np.ndarray | None = None,
    emission: np.ndarray | None = None,
    emits: np.ndarray | None = None,
    props_of: Callable[[int], Iterable[Part]] | None = None,
    conditions_of: Callable[[int], dict] | None = None,
    frame_parts: FrameParts | None = None,
) -> SceneBatch:
    """The batch of scenes on the water with these lights and objects.

    ``shape`` (indices into ``PART_SHAPES`` of ``scene._batch``), ``pose`` and
    ``reflectance`` describe each named part; ``objects_of(i)`` makes scene ``i``'s objects
    when its :class:`Scene` is built.

    Parameters
    ----------
    part_object
        ``(P,)`` the object of each named part; ``None``: one named part per object.
    emission, emits
        ``(P, 81)`` what each named part emits and ``(P,)`` whether it does; ``None``:
        nothing.
    props_of
        Scene ``i``'s props (parts never asked about); ``None``: none.
    conditions_of
        What scene ``i`` records beyond its lights' conditions; ``None``: nothing.
    frame_parts
        The scenes' unnamed parts and props, for the frame's statistics; ``None``: taken
        from the built scenes when needed.
    """
    n = len(layout.n_objects)
    sun_spd, sky_spd = light.sun_spd.reshape(n, -1), light.sky_spd.reshape(n, -1)
    sun_irradiance, sky_irradiance = light.sun_irradiance, light.sky_irradiance
    sun_cos = np.maximum(0.0, -light.sun_direction[:, 2])
    camera = boat_camera(config)
    # The sky's dome (Preetham's clear sky, the CIE overcast sky), integrating to the sky's
    # irradiance; the background seen at the horizon, and fog's airlight, is its radiance
    # there.
    domes = sky_domes(light.elevation, light.azimuth, light.turbidity, light.cloud_oktas > 0,
                      sky_spd * sky_irradiance[:, None])  # fmt: skip
    sky_radiance = horizon_radiance(domes)
    waves = light.wave_slope_variance

    # Builds scene i; it must not refer to the batch, or each batch would be a reference
    # cycle that only the garbage collector's rare full passes free.
    def build(i: int) -> Scene:
        assert light.circumsolar is not None  # set by OutdoorLights.__post_init__
        conditions = light.conditions(i)
        if conditions_of is not None:
            conditions.update(conditions_of(i))
        return Scene(
            objects=tuple(objects_of(i)),
            lights=light.lights(i),
            camera=camera,
            water=surface("water", WATER_PAINT),
            sky_radiance=sky_radiance[i],
            conditions=conditions,
            props=() if props_of is None else tuple(props_of(i)),
            fog_density=float(light.fog_density[i]),
            circumsolar=float(light.circumsolar[i]),
            wave_slope_variance=waves,
            sky_dome=domes.take(slice(i, i + 1)),
        )

    if part_object is None:
        part_object = np.arange(len(layout.scene_of))
    n_parts = len(part_object)
    if emission is None:
        emission = np.zeros_like(reflectance)
        emits = np.zeros(n_parts, dtype=bool)
    return SceneBatch(
        n_objects=layout.n_objects,
        camera=np.tile(camera_row(camera), (n, 1)),
        fog_density=light.fog_density,
        sun_spd=sun_spd,
        sun_irradiance=sun_irradiance,
        sun_direction=light.sun_direction,
        sky_spd=sky_spd,
        sky_irradiance=sky_irradiance,
        water_spd=light.water_spd,
        water_irradiance=light.water_irradiance,
        sky_radiance=sky_radiance,
        # Scene.illuminant: the sun on a horizontal surface, then the sky.
        illuminant=(sun_irradiance * sun_cos)[:, None] * sun_spd
        + sky_irradiance[:, None] * sky_spd,
        part_object=np.asarray(part_object, dtype=np.int64),
        part_shape=np.asarray(shape, dtype=np.int64),
        part_pose=pose,
        part_reflectance=reflectance,
        part_emission=emission,
        part_emits=np.asarray(emits, dtype=bool),
        lit=np.ones(n, dtype=bool),
        build=build,
        circumsolar=light.circumsolar,
        wave_slope_variance=np.full(n, waves),
        frame_parts=frame_parts,
        sky_dome=domes,
    )
