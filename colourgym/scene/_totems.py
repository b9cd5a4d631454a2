"""The ``totems`` scenario: RobotX totems on open water under sampled daylight."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from colourgym.scene._scene import CameraPose, Light, Part, Scene, SceneObject, Surface
from colourgym.scene._spectral import daylight_spd, reflectance_from_srgb
from colourgym.utils._errors import ColourGymError

#: Totem cover paints as the RobotX simulator (VRX) models them: pure primaries, and black.
#: Black paint is given a realistic 5 % sRGB level instead of zero reflectance.
TOTEM_PAINTS: dict[str, tuple[float, float, float]] = {
    "red": (1.0, 0.0, 0.0),
    "green": (0.0, 1.0, 0.0),
    "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0),
    "black": (0.05, 0.05, 0.05),
}
WHITE_PAINT = (0.92, 0.92, 0.92)
WATER_PAINT = (0.06, 0.16, 0.2)


@dataclass(frozen=True)
class TotemsConfig:
    """Settings of the ``totems`` scenario.

    Attributes
    ----------
    n_totems
        Inclusive range of the number of totems per scene.
    colours
        Cover paints to draw from (keys of :data:`TOTEM_PAINTS`).
    cct
        Range of the daylight's correlated colour temperature, kelvin (uniform in mired).
    sun_elevation_deg
        Range of the sun's elevation, degrees.
    paint_jitter
        Half-width of the uniform per-channel variation of each paint in sRGB, so no two
        totems are exactly alike.
    distance
        Range of a totem's distance ahead of the camera, metres.
    width, height
        Image size, pixels.
    yfov_deg
        Vertical field of view, degrees.
    """

    n_totems: tuple[int, int] = (3, 6)
    colours: tuple[str, ...] = tuple(TOTEM_PAINTS)
    cct: tuple[float, float] = (4000.0, 10000.0)
    sun_elevation_deg: tuple[float, float] = (10.0, 70.0)
    paint_jitter: float = 0.08
    distance: tuple[float, float] = (4.0, 9.0)
    width: int = 160
    height: int = 120
    yfov_deg: float = 40.0

    def __post_init__(self) -> None:
        lo, hi = self.n_totems
        if not (1 <= lo <= hi <= 12):
            raise ColourGymError(
                f"n_totems must satisfy 1 <= low <= high <= 12, got {self.n_totems}"
            )
        bad = [c for c in self.colours if c not in TOTEM_PAINTS]
        if bad or not self.colours:
            raise ColourGymError(
                f"unknown totem colour(s) {bad}; valid colours: {', '.join(TOTEM_PAINTS)}"
            )
        if not (1000 <= self.cct[0] <= self.cct[1] <= 25000):
            raise ColourGymError(f"cct must be a range within 1000-25000 K, got {self.cct}")
        if not (0 < self.sun_elevation_deg[0] <= self.sun_elevation_deg[1] <= 90):
            raise ColourGymError(
                f"sun_elevation_deg must be a range within (0, 90], got {self.sun_elevation_deg}"
            )
        if not (16 <= self.width <= 4096 and 16 <= self.height <= 4096):
            raise ColourGymError(
                f"image size must be 16-4096 pixels, got {self.width}x{self.height}"
            )


def _jittered(rng: np.random.Generator, srgb, jitter: float) -> tuple[float, float, float]:
    value = np.clip(np.asarray(srgb) + rng.uniform(-jitter, jitter, 3), 0.02, 0.98)
    return tuple(float(v) for v in value)


def _surface(name: str, srgb) -> Surface:
    return Surface(name=name, srgb=tuple(srgb), reflectance=reflectance_from_srgb(np.asarray(srgb)))


def daylight(
    rng: np.random.Generator, cct_range, elevation_range
) -> tuple[tuple[Light, ...], dict]:
    """Sample sun and sky for daylight of a random colour temperature and sun position.

    The colour temperature is drawn uniformly in reciprocal megakelvin (mired), the scale on
    which daylight chromaticities are evenly spaced. The sky is the bluer part of daylight.
    """
    lo, hi = 1e6 / cct_range[1], 1e6 / cct_range[0]
    cct = 1e6 / rng.uniform(lo, hi)
    elevation = math.radians(rng.uniform(*elevation_range))
    azimuth = rng.uniform(-math.pi, math.pi)
    sun_dir = (
        -math.cos(elevation) * math.cos(azimuth),
        -math.cos(elevation) * math.sin(azimuth),
        -math.sin(elevation),
    )
    sky_cct = min(25000.0, cct * 1.5)
    lights = (
        Light(kind="sun", spd=daylight_spd(cct), irradiance=1.0, direction=sun_dir),
        Light(kind="sky", spd=daylight_spd(sky_cct), irradiance=0.3, direction=(0.0, 0.0, -1.0)),
    )
    conditions = {
        "cct": float(cct),
        "sun_elevation_deg": math.degrees(elevation),
        "sun_azimuth_deg": math.degrees(azimuth),
    }
    return lights, conditions


def sample_totems(rng: np.random.Generator, config: TotemsConfig = TotemsConfig()) -> Scene:
    """Sample one ``totems`` scene.

    Parameters
    ----------
    rng
        The scene stream of the run.
    config
        Scenario settings.
    """
    lights, conditions = daylight(rng, config.cct, config.sun_elevation_deg)
    camera = CameraPose(
        position=(0.0, 0.0, 1.6),
        target=(0.0, 8.0, 0.6),
        yfov=math.radians(config.yfov_deg),
        width=config.width,
        height=config.height,
    )
    aspect = config.width / config.height
    half_h = math.atan(math.tan(camera.yfov / 2) * aspect)
    n = int(rng.integers(config.n_totems[0], config.n_totems[1] + 1))
    positions: list[tuple[float, float]] = []
    tries = 0
    while len(positions) < n and tries < 1000:
        tries += 1
        y = rng.uniform(*config.distance)
        x = rng.uniform(-0.8, 0.8) * math.tan(half_h) * y
        if all(math.hypot(x - px, y - py) > 0.9 for px, py in positions):
            positions.append((x, y))
    white = _surface("totem white", WHITE_PAINT)
    objects = []
    for index, (x, y) in enumerate(positions):
        colour = config.colours[int(rng.integers(len(config.colours)))]
        paint = _jittered(rng, TOTEM_PAINTS[colour], config.paint_jitter)
        cover = _surface(f"totem {colour}", paint)
        parts = (
            Part("cylinder", (0.2, 0.2, 0.9), (0.0, 0.0, -0.1), white),
            Part("cylinder", (0.22, 0.22, 0.45), (0.0, 0.0, 0.8), cover, named=True),
        )
        objects.append(SceneObject(index, "totem", (x, y, 0.0), 0.0, parts))
    sky = lights[1].spd * 0.9
    return Scene(
        objects=tuple(objects),
        lights=lights,
        camera=camera,
        water=_surface("water", WATER_PAINT),
        sky_radiance=sky,
        conditions=conditions,
    )
