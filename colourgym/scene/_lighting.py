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


def _mired_uniform(u: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Colour temperatures uniform in mired between ``lo`` and ``hi`` kelvin, on the steps.

    ``u`` are uniform draws in [0, 1), one per temperature.
    """
    if hi <= lo:
        return np.full(np.shape(u), float(lo))
    a, b = 1e6 / hi, 1e6 / lo
    mired = np.round((a + (b - a) * u) / MIRED_STEP) * MIRED_STEP
    return np.clip(1e6 / mired, float(lo), float(hi))


#: Uniform draws per scene that :func:`outdoor_lights` may use.
LIGHT_DRAWS = 6


@dataclass(frozen=True, eq=False)
class OutdoorLights:
    """Sun and sky of many scenes, as arrays (one row per scene).

    Attributes
    ----------
    cct, sky_cct
        Colour temperatures of the sun and the sky, kelvin.
    elevation, azimuth
        The sun's position, radians.
    sun_direction
        ``(n, 3)`` unit vectors the sunlight travels along.
    fog_density
        Per metre.
    gloss
        The paints' specular share.
    regime
        The regime they were drawn for.
    """

    cct: np.ndarray
    sky_cct: np.ndarray
    elevation: np.ndarray
    azimuth: np.ndarray
    sun_direction: np.ndarray
    fog_density: np.ndarray
    gloss: np.ndarray
    regime: Regime

    @property
    def sun_spd(self) -> np.ndarray:
        """``(n, 81)`` the sun's relative spectral power."""
        return np.array([daylight_spd(t) for t in self.cct.tolist()])

    @property
    def sky_spd(self) -> np.ndarray:
        """``(n, 81)`` the sky's relative spectral power."""
        return np.array([daylight_spd(t) for t in self.sky_cct.tolist()])

    def lights(self, i: int) -> tuple[Light, ...]:
        """Scene ``i``'s sun (directional) and sky (diffuse)."""
        r = self.regime
        return (
            Light("sun", daylight_spd(float(self.cct[i])), r.sun_irradiance,
                  tuple(float(v) for v in self.sun_direction[i])),
            Light("sky", daylight_spd(float(self.sky_cct[i])), r.sky_irradiance,
                  (0.0, 0.0, -1.0)),
        )  # fmt: skip

    def conditions(self, i: int) -> dict:
        """What was sampled for scene ``i``, for records."""
        return {
            "regime": self.regime.name,
            "cct": float(self.cct[i]),
            "sky_cct": float(self.sky_cct[i]),
            "sun_elevation_deg": math.degrees(float(self.elevation[i])),
            "sun_azimuth_deg": math.degrees(float(self.azimuth[i])),
            "fog_density": float(self.fog_density[i]),
            "gloss": float(self.gloss[i]),
        }


def outdoor_lights(
    u: np.ndarray, regime: Regime, view_azimuth: float = math.pi / 2
) -> OutdoorLights:
    """Sun and sky for ``regime`` of many scenes from uniform draws ``u``, ``(n, LIGHT_DRAWS)``.

    Each quantity the regime varies takes the next column, in the order temperature,
    elevation, azimuth, sky temperature, fog, gloss: the values ``rng.uniform`` would give,
    drawn one after another.
    """
    u = np.asarray(u, dtype=float).reshape(-1, LIGHT_DRAWS)
    columns = iter(range(LIGHT_DRAWS))

    def draw(lo: float, hi: float) -> np.ndarray:
        return lo + (hi - lo) * u[:, next(columns)]

    lo, hi = regime.cct
    cct = _mired_uniform(u[:, next(columns)] if hi > lo else u[:, 0], lo, hi)
    elevation = np.radians(draw(*regime.elevation_deg))
    if regime.sun_behind:
        azimuth = view_azimuth + math.pi + draw(-math.radians(50), math.radians(50))
    else:
        azimuth = draw(-math.pi, math.pi)
    # The light travels from the sun at (azimuth, elevation) into the scene.
    sun_direction = np.stack(
        [-np.cos(elevation) * np.cos(azimuth), -np.cos(elevation) * np.sin(azimuth),
         -np.sin(elevation)], axis=1,
    )  # fmt: skip
    if regime.sky_cct is None:
        sky_cct = np.minimum(25000.0, cct * 1.5)
    else:
        lo, hi = regime.sky_cct
        sky_cct = _mired_uniform(u[:, next(columns)] if hi > lo else u[:, 0], lo, hi)
    zero = np.zeros(len(u))
    fog = draw(*regime.fog_density) if regime.fog_density[1] > 0 else zero
    gloss = draw(*regime.gloss) if regime.gloss[1] > 0 else zero
    return OutdoorLights(cct, sky_cct, elevation, azimuth, sun_direction, fog, gloss, regime)


def sample_outdoor_light(
    rng: np.random.Generator, regime: Regime, view_azimuth: float = math.pi / 2
) -> tuple[tuple[Light, ...], dict, float, float]:
    """Sample sun and sky of one scene for ``regime`` (:func:`outdoor_lights` of one).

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
    drawn = outdoor_lights(rng.random(LIGHT_DRAWS), regime, view_azimuth)
    return (drawn.lights(0), drawn.conditions(0), float(drawn.fog_density[0]),
            float(drawn.gloss[0]))  # fmt: skip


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


#: Uniform draws per scene that :func:`indoor_lights` uses: the lamp, its elevation and its
#: azimuth.
INDOOR_LIGHT_DRAWS = 3

#: The range of the lamp's elevation and of its azimuth (behind the camera, which looks
#: along +y), degrees.
LAMP_ELEVATION_DEG = (35.0, 70.0)
LAMP_AZIMUTH_DEG = (-120.0, -60.0)

#: Irradiance of the room's diffuse light, the lamp's light bounced off the room (the lamp's
#: own is 1).
ROOM_IRRADIANCE = 0.4


@dataclass(frozen=True, eq=False)
class IndoorLights:
    """Lamps of many scenes, as arrays (one row per scene).

    Attributes
    ----------
    lamp
        Index of each scene's lamp in ``lamps``.
    elevation, azimuth
        The lamp's position, radians.
    direction
        ``(n, 3)`` unit vectors the lamp's light travels along.
    lamps
        The lamps they were drawn from (of :data:`LAMPS`).
    """

    lamp: np.ndarray
    elevation: np.ndarray
    azimuth: np.ndarray
    direction: np.ndarray
    lamps: tuple[str, ...]

    @property
    def spd(self) -> np.ndarray:
        """``(n, 81)`` each scene's lamp's relative spectral power (the room's light too)."""
        table = np.array([lamp_spd(name) for name in self.lamps])
        return table[self.lamp]

    def lights(self, i: int) -> tuple[Light, ...]:
        """Scene ``i``'s lamp (the key light, as a ``"sun"``) and the room's diffuse light.

        The diffuse light has the lamp's spectrum: it is the lamp's light bounced off the room.
        """
        spd = lamp_spd(self.lamps[int(self.lamp[i])])
        return (
            Light("sun", spd, 1.0, tuple(float(v) for v in self.direction[i])),
            Light("sky", spd, ROOM_IRRADIANCE, (0.0, 0.0, -1.0)),
        )

    def conditions(self, i: int) -> dict:
        """What was sampled for scene ``i``, for records."""
        name = self.lamps[int(self.lamp[i])]
        return {
            "regime": name,
            "lamp": name,
            "lamp_elevation_deg": math.degrees(float(self.elevation[i])),
            "lamp_azimuth_deg": math.degrees(float(self.azimuth[i])),
        }


def indoor_lights(u: np.ndarray, lamps: tuple[str, ...]) -> IndoorLights:
    """A lamp of ``lamps`` for many scenes from uniform draws ``u``, ``(n, INDOOR_LIGHT_DRAWS)``.

    The columns are the lamp (uniform over ``lamps``; drawn with a single lamp too, so the
    lamp never moves the layout), its elevation and its azimuth (uniform in degrees).
    """
    for name in lamps:
        lamp_spd(name)  # an unknown lamp fails here, listing the valid ones
    u = np.asarray(u, dtype=float).reshape(-1, INDOOR_LIGHT_DRAWS)
    lamp = np.minimum((u[:, 0] * len(lamps)).astype(np.int64), len(lamps) - 1)
    lo, hi = LAMP_ELEVATION_DEG
    elevation = np.radians(lo + (hi - lo) * u[:, 1])
    lo, hi = LAMP_AZIMUTH_DEG
    azimuth = np.radians(lo + (hi - lo) * u[:, 2])
    # The light travels from the lamp at (azimuth, elevation) into the room.
    direction = np.stack(
        [-np.cos(elevation) * np.cos(azimuth), -np.cos(elevation) * np.sin(azimuth),
         -np.sin(elevation)], axis=1,
    )  # fmt: skip
    return IndoorLights(lamp, elevation, azimuth, direction, tuple(lamps))


def sample_indoor_light(
    rng: np.random.Generator, lamps: tuple[str, ...]
) -> tuple[tuple[Light, ...], dict]:
    """A lamp and the room's diffuse light of one scene (:func:`indoor_lights` of one).

    Returns
    -------
    lights : tuple of Light
        The lamp (the key light, from above and in front of the card) and the room's diffuse
        light, of the lamp's spectrum.
    conditions : dict
        What was sampled, for records.
    """
    drawn = indoor_lights(rng.random(INDOOR_LIGHT_DRAWS), lamps)
    return drawn.lights(0), drawn.conditions(0)
