"""Lighting regimes: the daylight, dusk, overcast, fog and glare a boat meets; indoor lamps."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from colourgym.scene._scene import Light
from colourgym.scene._spectral import _on_grid, daylight_spd
from colourgym.utils._errors import ColourGymError, require


@dataclass(frozen=True)
class Regime:
    """How an outdoor scene is lit.

    Attributes
    ----------
    name
        Registry name, typed on the command line.
    description
        One line for listings.
    cct
        Range of the direct sunlight's correlated colour temperature, kelvin (uniform in mired).
    sky_cct
        Range of the skylight's colour temperature; ``None``: 1.5 times the sun's (capped at
        25000 K), the bluer diffuse part of the same daylight.
    elevation_deg
        Range of the sun's elevation, degrees.
    sun_irradiance, sky_irradiance
        Irradiance of the direct beam (on a surface facing it) and of the sky (on a horizontal
        surface), relative units.
    fog_density
        Range of the fog's extinction coefficient, per metre.
    gloss
        Range of the paints' specular share; glossy paint shows the sun's highlights.
    sun_behind
        Put the sun behind the camera (within 50 degrees of straight behind), where its
        highlights on glossy paint face the camera.
    """

    name: str
    description: str
    cct: tuple[float, float]
    elevation_deg: tuple[float, float]
    sun_irradiance: float = 1.0
    sky_irradiance: float = 0.3
    sky_cct: tuple[float, float] | None = None
    fog_density: tuple[float, float] = (0.0, 0.0)
    gloss: tuple[float, float] = (0.0, 0.0)
    sun_behind: bool = False


#: The outdoor lighting regimes, by name.
REGIMES: dict[str, Regime] = {
    r.name: r
    for r in (
        Regime("daylight", "any daylight: 4000-10000 K, sun 10-70 degrees up", (4000.0, 10000.0),
               (10.0, 70.0)),
        Regime("noon", "high sun, 5000-6500 K", (5000.0, 6500.0), (50.0, 75.0), 1.0, 0.25),
        Regime("low-sun", "morning or evening sun 5-20 degrees up, 3500-5000 K",
               (3500.0, 5000.0), (5.0, 20.0), 0.7, 0.3),
        Regime("dusk", "sun at the horizon, 2000-3500 K, under a blue sky", (2000.0, 3500.0),
               (0.5, 5.0), 0.2, 0.3, sky_cct=(7000.0, 12000.0)),
        Regime("overcast", "no direct sun, diffuse light of 6500-7500 K", (6500.0, 7500.0),
               (30.0, 60.0), 0.0, 1.0, sky_cct=(6500.0, 7500.0)),
        Regime("fog", "hazy daylight; airlight grows with distance", (5500.0, 7000.0),
               (20.0, 60.0), 0.5, 0.6, fog_density=(0.03, 0.15)),
        Regime("glare", "low sun behind the camera, its highlights on glossy paint",
               (5000.0, 6500.0), (8.0, 25.0), 1.0, 0.25, gloss=(0.5, 0.9), sun_behind=True),
    )
}  # fmt: skip


def check_regime(name: str, valid: tuple[str, ...] | None = None) -> str:
    """Return ``name`` if it is a regime of ``valid`` (default: all), else fail listing them."""
    valid = tuple(REGIMES) if valid is None else valid
    if name not in valid:
        raise ColourGymError(f"unknown regime {name!r}; valid regimes: {', '.join(valid)}")
    return name


#: Colour temperatures are drawn in steps of this many mired (micro reciprocal degrees): a
#: fifth of the smallest difference people notice (about 5.5 mired), at every temperature.
#: The D series is then one of about a thousand spectra, each computed once.
MIRED_STEP = 1.0


def _mired_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    """A colour temperature uniform in mired between ``lo`` and ``hi`` kelvin, on the steps."""
    if hi <= lo:
        return float(lo)
    mired = round(rng.uniform(1e6 / hi, 1e6 / lo) / MIRED_STEP) * MIRED_STEP
    return min(max(1e6 / mired, float(lo)), float(hi))


def sample_outdoor_light(
    rng: np.random.Generator, regime: Regime, view_azimuth: float = math.pi / 2
) -> tuple[tuple[Light, ...], dict, float, float]:
    """Sample sun and sky for ``regime``.

    Returns
    -------
    lights : tuple of Light
        The sun (directional) and the sky (diffuse).
    conditions : dict
        What was sampled, for records.
    fog_density : float
        Per metre.
    gloss : float
        The paints' specular share.
    """
    cct = _mired_uniform(rng, *regime.cct)
    elevation = math.radians(rng.uniform(*regime.elevation_deg))
    if regime.sun_behind:
        azimuth = view_azimuth + math.pi + rng.uniform(-math.radians(50), math.radians(50))
    else:
        azimuth = rng.uniform(-math.pi, math.pi)
    # The light travels from the sun at (azimuth, elevation) into the scene.
    sun_dir = (
        -math.cos(elevation) * math.cos(azimuth),
        -math.cos(elevation) * math.sin(azimuth),
        -math.sin(elevation),
    )
    if regime.sky_cct is None:
        sky_cct = min(25000.0, cct * 1.5)
    else:
        sky_cct = _mired_uniform(rng, *regime.sky_cct)
    fog = float(rng.uniform(*regime.fog_density)) if regime.fog_density[1] > 0 else 0.0
    gloss = float(rng.uniform(*regime.gloss)) if regime.gloss[1] > 0 else 0.0
    lights = (
        Light("sun", daylight_spd(cct), regime.sun_irradiance, sun_dir),
        Light("sky", daylight_spd(sky_cct), regime.sky_irradiance, (0.0, 0.0, -1.0)),
    )
    conditions = {
        "regime": regime.name,
        "cct": float(cct),
        "sky_cct": float(sky_cct),
        "sun_elevation_deg": math.degrees(elevation),
        "sun_azimuth_deg": math.degrees(azimuth),
        "fog_density": fog,
        "gloss": gloss,
    }
    return lights, conditions, fog, gloss


#: Indoor lamps: CIE illuminants from colour-science, and window daylight.
LAMPS = ("A", "FL2", "FL11", "LED", "window")


@lru_cache(maxsize=8)
def lamp_spd(name: str) -> np.ndarray:
    """Spectral power of an indoor lamp, normalised to 1 at 560 nm.

    ``A`` is an incandescent bulb (2856 K), ``FL2`` a cool-white and ``FL11`` a narrow-band
    tri-phosphor fluorescent tube, ``LED`` the CIE LED-B3 white LED; ``window`` is D65.
    """
    if name not in LAMPS:
        raise ColourGymError(f"unknown lamp {name!r}; valid lamps: {', '.join(LAMPS)}")
    colour = require("colour", "colour-science")
    key = {"LED": "LED-B3", "window": "D65"}.get(name, name)
    values = _on_grid(colour.SDS_ILLUMINANTS[key])
    return values / values[np.searchsorted(np.arange(380, 781, 5), 560)]


def sample_indoor_light(
    rng: np.random.Generator, lamps: tuple[str, ...]
) -> tuple[tuple[Light, ...], dict]:
    """A lamp (the key light, from above and in front of the card) and the room's diffuse light.

    The diffuse light has the lamp's spectrum: it is the lamp's light bounced off the room.
    """
    name = lamps[int(rng.integers(len(lamps)))]
    spd = lamp_spd(name)
    elevation = math.radians(rng.uniform(35.0, 70.0))
    azimuth = math.radians(rng.uniform(-120.0, -60.0))  # behind the camera, which looks along +y
    direction = (
        -math.cos(elevation) * math.cos(azimuth),
        -math.cos(elevation) * math.sin(azimuth),
        -math.sin(elevation),
    )
    lights = (
        Light("sun", spd, 1.0, direction),
        Light("sky", spd, 0.4, (0.0, 0.0, -1.0)),
    )
    conditions = {
        "regime": name,
        "lamp": name,
        "lamp_elevation_deg": math.degrees(elevation),
        "lamp_azimuth_deg": math.degrees(azimuth),
    }
    return lights, conditions
