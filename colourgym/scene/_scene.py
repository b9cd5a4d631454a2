"""What exists in a scene: surfaces, parts, objects, lights and the camera."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np


@dataclass(frozen=True, eq=False)
class Surface:
    """A diffuse surface and its reflectance spectrum.

    Attributes
    ----------
    name
        What the paint is called by whoever made it (``"totem red"``); never shown to learners.
    srgb
        The paint's encoded sRGB under D65, the value the reflectance was recovered from.
    reflectance
        Reflectance on :data:`colourgym.scene.WAVELENGTHS`, shape ``(81,)``, in [0, 1].
    """

    name: str
    srgb: tuple[float, float, float]
    reflectance: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class Part:
    """One primitive of an object, with one surface.

    Attributes
    ----------
    shape
        ``"cylinder"`` (axis along +z, base at ``offset``) or ``"box"`` (centred on ``offset``).
    size
        Cylinder: (radius, radius, height). Box: extents along x, y, z, metres.
    offset
        Position of the part relative to the object's anchor, metres.
    surface
        The part's surface.
    named
        Whether this is the part a person names when asked about the object.
    """

    shape: Literal["cylinder", "box"]
    size: tuple[float, float, float]
    offset: tuple[float, float, float]
    surface: Surface
    named: bool = False


@dataclass(frozen=True)
class SceneObject:
    """A thing a person can be asked about.

    Attributes
    ----------
    index
        Position of the object in :attr:`Scene.objects`; masks use the same order.
    kind
        What it is (``"totem"``).
    position
        Anchor on the water plane (x, y, z), metres; z is up.
    yaw
        Rotation about z, radians.
    parts
        Its primitives; exactly one is ``named``.
    """

    index: int
    kind: str
    position: tuple[float, float, float]
    yaw: float
    parts: tuple[Part, ...]

    @property
    def named_part(self) -> Part:
        """The part whose colour the object is named by."""
        return next(p for p in self.parts if p.named)


@dataclass(frozen=True, eq=False)
class Light:
    """A light source with a spectral power distribution.

    Attributes
    ----------
    kind
        ``"sun"`` (directional, casts shadows) or ``"sky"`` (diffuse, from the whole sky).
    spd
        Relative spectral power on the grid, shape ``(81,)``.
    irradiance
        Irradiance on a surface facing the light, relative units (sun + sky on a horizontal
        surface at noon is about 1).
    direction
        Unit vector the light travels along (from the light into the scene); for the sky, down.
    """

    kind: Literal["sun", "sky"]
    spd: np.ndarray = field(repr=False)
    irradiance: float
    direction: tuple[float, float, float]


@dataclass(frozen=True)
class CameraPose:
    """A pinhole camera looking at the scene.

    Attributes
    ----------
    position
        Camera centre, metres.
    target
        Point the optical axis passes through, metres.
    yfov
        Vertical field of view, radians.
    width, height
        Image size, pixels.
    """

    position: tuple[float, float, float]
    target: tuple[float, float, float]
    yfov: float
    width: int
    height: int


@dataclass(frozen=True, eq=False)
class Scene:
    """Everything a frame is rendered from and a person looks at.

    Attributes
    ----------
    objects
        The objects that can be named, in mask order.
    lights
        The light sources (sun, sky).
    camera
        The camera pose and image size.
    water
        The water plane's surface.
    sky_radiance
        Spectral radiance of the sky background seen by the camera, shape ``(81,)``, in the same
        units as a white surface lit by the lights.
    conditions
        The sampled conditions (``cct``, ``sun_elevation_deg``...), for records and plots.
    """

    objects: tuple[SceneObject, ...]
    lights: tuple[Light, ...]
    camera: CameraPose
    water: Surface
    sky_radiance: np.ndarray = field(repr=False)
    conditions: dict = field(default_factory=dict)

    def illuminant(self) -> np.ndarray:
        """Total spectral irradiance on a horizontal surface in full light, shape ``(81,)``.

        This is the light a person adapts to when looking at the scene.
        """
        total = np.zeros_like(self.lights[0].spd)
        for light in self.lights:
            d = np.asarray(light.direction)
            cos = max(0.0, -float(d[2])) if light.kind == "sun" else 1.0
            total = total + light.irradiance * cos * light.spd
        return total
