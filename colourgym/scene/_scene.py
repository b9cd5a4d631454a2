"""What exists in a scene: surfaces, parts, objects, lights and the camera."""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, cast

import numpy as np

from colourgym.utils._errors import ColourGymError

if TYPE_CHECKING:
    from colourgym.scene._skydome import SkyDomes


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


#: Primitive shapes a part can have.
SHAPES = ("cylinder", "box", "sphere", "cone", "triangle")

#: A part's shape, one of :data:`SHAPES`.
PartShape = Literal["cylinder", "box", "sphere", "cone", "triangle"]


def float3(values: Iterable[float]) -> tuple[float, float, float]:
    """Three numbers (an array's row) as the tuple of floats the classes here hold."""
    return cast("tuple[float, float, float]", tuple(float(v) for v in values))


@dataclass(frozen=True, eq=False)
class Part:
    """One primitive of an object, with one surface.

    Attributes
    ----------
    shape
        One of :data:`SHAPES`. ``"cylinder"``, ``"cone"`` and ``"triangle"`` (a prism with an
        equilateral cross-section, one corner along +y) have their axis along +z and their base
        at ``offset``; ``"box"`` and ``"sphere"`` are centred on ``offset``.
    size
        Extents: cylinder, cone, triangle: (radius, radius, height); box: extents along x, y, z;
        sphere: (radius, radius, radius). Metres.
    offset
        Position of the part relative to the object's anchor, metres.
    surface
        The part's surface.
    named
        Whether this is the part a person names when asked about the object.
    rotation
        Rotation of the part about its own x, y and z axes (applied in that order), radians.
    gloss
        Share of specular (mirror-like) reflection in [0, 1]; 0 is matte paint.
    emission
        Spectral radiance the part emits (an LED panel), shape ``(81,)``, in the units of a
        white matte surface under irradiance 1; ``None`` for no emission.
    """

    shape: PartShape
    size: tuple[float, float, float]
    offset: tuple[float, float, float]
    surface: Surface
    named: bool = False
    rotation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gloss: float = 0.0
    emission: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise ColourGymError(
                f"unknown part shape {self.shape!r}; valid shapes: {', '.join(SHAPES)}"
            )
        if not all(float(v) > 0 for v in self.size):
            raise ColourGymError(f"part sizes must be > 0, got {self.size}")
        if not (0.0 <= self.gloss <= 1.0):
            raise ColourGymError(f"gloss must be within [0, 1], got {self.gloss}")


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
        Its primitives; at least one is ``named``, and all named parts share one surface
        (the two bars of a cross).
    attributes
        What the object is beyond its colour (``{"shape": "triangle"}`` for a dock symbol,
        ``{"paint": "red"}``), for tasks and records; never shown to learners.
    """

    index: int
    kind: str
    position: tuple[float, float, float]
    yaw: float
    parts: tuple[Part, ...]
    attributes: dict = field(default_factory=dict)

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
        ``"sun"`` (directional, casts shadows), ``"sky"`` (diffuse, from the sky above) or
        ``"water"`` (diffuse, sent up by the water below).
    spd
        Relative spectral power on the grid, shape ``(81,)``.
    irradiance
        Irradiance on a surface facing the light, relative units (sun + sky on a horizontal
        surface at noon is about 1).
    direction
        Unit vector the light travels along (from the light into the scene); for the sky, down,
        for the water, up.
    """

    kind: Literal["sun", "sky", "water"]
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
        The water plane's surface (a room's wall when ``environment`` is ``"room"``).
    sky_radiance
        Spectral radiance of the sky background seen by the camera, shape ``(81,)``, in the same
        units as a white surface lit by the lights.
    conditions
        The sampled conditions (``cct``, ``sun_elevation_deg``...), for records and plots.
    props
        Parts drawn but never asked about (a dock's frame, a platform's body), placed in world
        coordinates by their ``offset`` and ``rotation``.
    environment
        ``"sea"``: rays that meet nothing hit the water plane z = 0 below the horizon and the
        sky above it. ``"room"``: they meet a wall of the ``water`` surface (a room's wall),
        lit by the diffuse light only.
    fog_density
        Extinction coefficient of fog, per metre; 0 for clear air. Light from distance d is
        attenuated by exp(-density d) and replaced by airlight (the sky's radiance).
    circumsolar
        Irradiance of the circumsolar sky, the part of the sun light's irradiance that comes
        from around the disc rather than from it (the sun's spectrum); the camera sees it as a
        glow about the sun (``render._background``). 0 for none.
    wave_slope_variance
        Mean square slope of the water's waves (Cox and Munk), which spreads the sun's glint.
    sky_dome
        The sky's radiance over the dome (:class:`~colourgym.scene._skydome.SkyDomes` of one
        row): what the background shows above the horizon and the water mirrors. ``None``:
        a uniform sky of :attr:`sky_radiance`.
    """

    objects: tuple[SceneObject, ...]
    lights: tuple[Light, ...]
    camera: CameraPose
    water: Surface
    sky_radiance: np.ndarray = field(repr=False)
    conditions: dict = field(default_factory=dict)
    props: tuple[Part, ...] = ()
    environment: Literal["sea", "room"] = "sea"
    fog_density: float = 0.0
    circumsolar: float = 0.0
    wave_slope_variance: float = 0.0286
    sky_dome: SkyDomes | None = field(default=None, repr=False)

    def sun_position(self) -> tuple[float, float] | None:
        """The sun's elevation and its azimuth from the camera's heading, degrees; ``None`` indoors.

        What a boat knows without its camera: the sun's position from its clock and GPS (a
        solar position algorithm), its heading from its compass. The azimuth is measured
        counter-clockwise (to the camera's left) from the direction the camera looks, in
        ``(-180, 180]``: 0 with the sun ahead (objects backlit), 180 with it behind the
        camera (lit from the front).
        """
        if self.environment == "room":
            return None
        sun = next((light for light in self.lights if light.kind == "sun"), None)
        if sun is None:
            return None
        towards = -np.asarray(sun.direction, dtype=float)
        towards = towards / np.linalg.norm(towards)
        elevation = math.degrees(math.asin(float(np.clip(towards[2], -1.0, 1.0))))
        forward = np.asarray(self.camera.target, dtype=float) - np.asarray(
            self.camera.position, dtype=float
        )
        heading = math.atan2(float(forward[1]), float(forward[0]))
        azimuth = math.degrees(math.atan2(float(towards[1]), float(towards[0])) - heading)
        azimuth = (azimuth + 180.0) % 360.0 - 180.0
        return elevation, (180.0 if azimuth == -180.0 else azimuth)

    def illuminant(self) -> np.ndarray:
        """Total spectral irradiance on a horizontal surface in full light, shape ``(81,)``.

        This is the light a person adapts to when looking at the scene.
        """
        total = np.zeros_like(self.lights[0].spd)
        for light in self.lights:
            if light.kind == "water":
                continue  # a horizontal surface sees none of it
            d = np.asarray(light.direction)
            cos = max(0.0, -float(d[2])) if light.kind == "sun" else 1.0
            if self.environment == "room" and light.kind == "sun":
                cos = 1.0  # indoors the lamp is the light a person adapts to
            total = total + light.irradiance * cos * light.spd
        return total
