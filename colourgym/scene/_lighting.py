"""Lighting regimes: the noon, sunset, twilight, cloud, haze and glare a boat meets; lamps."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from colourgym.scene._atmosphere import (
    _MIN_COS_ZENITH,
    REFERENCE_560,
    VENUES,
    WATER_SKY_REFLECTANCE,
    clear_sky,
    fresnel_water,
    overcast_sky,
    spectrum_cct,
    twilight_sky,
)
from colourgym.scene._scene import Light, float3
from colourgym.scene._spectral import WAVELENGTHS, _on_grid, daylight_spd, reflectance_of_paint
from colourgym.utils._errors import ColourGymError, require


@dataclass(frozen=True)
class Regime:
    """How an outdoor scene is lit: ranges of the physics a scene's light is drawn from.

    The sun and the sky come from a model of the atmosphere (:mod:`colourgym.scene.
    _atmosphere`): SPECTRL2 for a clear sky with the sun up, standards under cloud and in
    twilight. Nothing here is a colour or an irradiance; those follow from the sun's height,
    the air and the cloud.

    Attributes
    ----------
    name
        Registry name, typed on the command line.
    description
        One line for listings.
    elevation_deg
        Range of the sun's elevation, degrees (-6-90; below 0 the sun is under the horizon).
    turbidity
        Range of the aerosol optical depth at 500 nm (0.02 clean maritime air to 1 thick haze).
    water
        Range of the precipitable water, cm.
    cloud_oktas
        Range of the cloud cover, eighths of the sky; above 0 the sun's disc is hidden and
        all light is diffuse (Kasten and Czeplak 1980).
    diffuse_cct
        Range of the colour temperature of the diffuse light under cloud, or of the twilight
        sky with the sun below the horizon (CIE D series), kelvin, uniform in mired.
    fog_density
        Range of the fog's extinction coefficient, per metre.
    gloss
        Range of the paints' specular share; glossy paint shows the sun's highlights.
    sun_behind
        Put the sun behind the camera (within 50 degrees of straight behind), where its
        highlights on glossy paint face the camera.
    times
        When the regime happens, in words (local solar time).
    venues
        The venues (:data:`~colourgym.scene.VENUES`) where it happens.
    cct
        ``None`` (the model's light), or a range of colour temperatures: the sun and the sky
        are then CIE daylight of that temperature (the sky's 1.5 times it), with the model's
        irradiances; for studies of one colour temperature.
    place
        Where and when the sun's position was computed (venue, date, time), for records.
    wind_ms
        Wind speed over the water, m/s, which sets the waves' slopes and so the spread of the
        sun's glint (:func:`wave_slope_variance`).
    """

    name: str
    description: str
    elevation_deg: tuple[float, float]
    turbidity: tuple[float, float] = (0.05, 0.2)
    water: tuple[float, float] = (1.0, 4.0)
    cloud_oktas: tuple[float, float] = (0.0, 0.0)
    diffuse_cct: tuple[float, float] = (10000.0, 25000.0)
    fog_density: tuple[float, float] = (0.0, 0.0)
    gloss: tuple[float, float] = (0.0, 0.0)
    sun_behind: bool = False
    times: str = ""
    venues: tuple[str, ...] = tuple(VENUES)
    cct: tuple[float, float] | None = None
    place: str = ""
    wind_ms: float = 5.0


#: Angular scale of the circumsolar glow, degrees: its radiance falls as exp(-angle / this)
#: from the sun, so 96 % of it lies within 25 degrees (Perez et al. 1990's circumsolar
#: region) and it falls tenfold from 3 to 15 degrees off the sun, as the aureole does.
CIRCUMSOLAR_SCALE_DEG = 5.0


def wave_slope_variance(wind_ms) -> np.ndarray:
    """Mean square slope of wind waves, Cox and Munk (1954, JOSA 44: 838-850): 0.003 + 5.12e-3 W.

    The sum of the up- and cross-wind variances of a clean sea surface at wind speed ``W``
    (m/s, 12.5 m up); the slopes are taken as isotropic and Gaussian.
    """
    return 0.003 + 5.12e-3 * np.asarray(wind_ms, dtype=float)


_ALL = "any RobotX venue"

#: The outdoor lighting regimes, by name.
REGIMES: dict[str, Regime] = {
    r.name: r
    for r in (
        Regime("daylight", "any daylight: sun 10-70 degrees up, clean to hazy air", (10.0, 70.0),
               turbidity=(0.05, 0.3), times="08:00-16:00, any season, " + _ALL),
        Regime("noon", "high sun 50-80 degrees up, clean air", (50.0, 80.0),
               turbidity=(0.05, 0.2), times="solar noon +- 2 h; in winter at Sydney the sun "
               "stays below 50 degrees"),
        Regime("afternoon", "sun 25-50 degrees up", (25.0, 50.0), turbidity=(0.05, 0.25),
               times="mid-morning or mid-afternoon, " + _ALL),
        Regime("golden-hour", "low sun 5-15 degrees up, warm direct light", (5.0, 15.0),
               turbidity=(0.05, 0.25), times="the hour after sunrise or before sunset"),
        Regime("sunset", "sun 0-5 degrees up: orange sun, blue sky", (0.0, 5.0),
               turbidity=(0.03, 0.2), times="the 20 minutes before sunset (after sunrise)"),
        Regime("blue-hour", "sun 0-6 degrees below the horizon: sky only", (-6.0, 0.0),
               turbidity=(0.03, 0.2), diffuse_cct=(10000.0, 25000.0),
               times="civil twilight, the 25 minutes after sunset (before sunrise)"),
        Regime("overcast", "7-8 oktas of cloud: no sun, diffuse light of 6500-7500 K",
               (30.0, 60.0), cloud_oktas=(7.0, 8.0), diffuse_cct=(6500.0, 7500.0),
               times="any daylight hour under cloud"),
        Regime("haze", "aerosol haze (optical depth 0.3-0.7): dimmer, yellower sun",
               (20.0, 60.0), turbidity=(0.3, 0.7), water=(2.0, 5.0),
               times="humid or smoky days, " + _ALL),
        Regime("fog", "thick haze; airlight grows with distance", (20.0, 60.0),
               turbidity=(0.5, 1.0), water=(3.0, 6.0), fog_density=(0.03, 0.15),
               times="morning sea fog, " + _ALL),
        Regime("glare", "low sun behind the camera, its highlights on glossy paint", (8.0, 25.0),
               turbidity=(0.05, 0.2), gloss=(0.5, 0.9), sun_behind=True,
               times="early morning or late afternoon, heading away from the sun"),
    )
}  # fmt: skip

#: Old names of regimes that keep working: ``dusk`` is now ``sunset``, ``low-sun`` is
#: ``golden-hour``.
REGIME_ALIASES = {"dusk": "sunset", "low-sun": "golden-hour"}


#: Every outdoor regime of a day at sea, noon to blue hour, cloud, haze, fog and glare: what
#: pre-training draws over by default, and what the reports score.
DAY_REGIMES = (
    "noon", "afternoon", "golden-hour", "sunset", "blue-hour", "overcast", "haze", "fog", "glare",
)  # fmt: skip


def check_regime(name: str, valid: tuple[str, ...] | None = None) -> str:
    """Return ``name`` if it is a regime of ``valid`` (default: all, or an old name of one)."""
    valid = tuple(REGIMES) if valid is None else valid
    if name not in valid and REGIME_ALIASES.get(name) not in valid:
        raise ColourGymError(f"unknown regime {name!r}; valid regimes: {', '.join(valid)}")
    return name


def regime_named(name: str) -> Regime:
    """The regime called ``name`` (or an old name of it)."""
    check_regime(name)
    return REGIMES[REGIME_ALIASES.get(name, name)]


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


#: Uniform draws per scene that :func:`outdoor_lights` uses, one column each: the sun's
#: elevation, its azimuth, the turbidity, the water, the cloud, the diffuse light's (or the
#: override's) colour temperature, the fog, the gloss.
LIGHT_DRAWS = 8

#: Irradiance of the sun and the sky on a white surface facing a high sun in clean air (the
#: model's, in units of :data:`~colourgym.scene.REFERENCE_560`): what "full sun" means.
NOON_WHITE = 1.1

#: The paint of the water's body (what it scatters back from below its surface).
WATER_PAINT = (0.06, 0.16, 0.2)

_I560 = int(np.searchsorted(WAVELENGTHS, 560.0))


def _normalised(spd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Spectra ``(n, 81)`` as relative spectra (1 at 560 nm) and irradiances (over 1 at 560)."""
    level = spd[:, _I560]
    ok = level > 1e-12
    rel = np.zeros_like(spd)
    rel[ok] = spd[ok] / level[ok, None]
    return rel, np.where(ok, level / REFERENCE_560, 0.0)


@dataclass(frozen=True, eq=False)
class OutdoorLights:
    """Sun, sky and the water's light of many scenes, as arrays (one row per scene).

    Attributes
    ----------
    elevation, azimuth
        The sun's position, radians (the azimuth counter-clockwise from +x, the camera
        looking along +y).
    sun_direction
        ``(n, 3)`` unit vectors the sunlight travels along.
    turbidity, water, cloud_oktas
        The atmosphere drawn: aerosol optical depth at 500 nm, precipitable water (cm), cloud
        cover (eighths).
    sun_spd, sky_spd, water_spd
        ``(n, 81)`` relative spectra (1 at 560 nm) of the sun's beam (with the circumsolar
        sky, Hay and Davies 1980), of the rest of the sky (isotropic) and of the light the
        water sends up (on a surface facing straight down).
    sun_irradiance, sky_irradiance, water_irradiance
        ``(n,)`` their irradiances at 560 nm over :data:`~colourgym.scene.REFERENCE_560`: the
        sun's on a surface facing it, the sky's on a horizontal surface, the water's on a
        surface facing down.
    circumsolar
        ``(n,)`` the part of ``sun_irradiance`` that is the circumsolar sky (Hay and Davies'
        share), not the sun's disc: the glow the camera sees around the sun.
    fog_density
        Per metre.
    gloss
        The paints' specular share.
    regime
        The regime they were drawn for.
    """

    elevation: np.ndarray
    azimuth: np.ndarray
    sun_direction: np.ndarray
    turbidity: np.ndarray
    water: np.ndarray
    cloud_oktas: np.ndarray
    sun_spd: np.ndarray
    sky_spd: np.ndarray
    water_spd: np.ndarray
    sun_irradiance: np.ndarray
    sky_irradiance: np.ndarray
    water_irradiance: np.ndarray
    fog_density: np.ndarray
    gloss: np.ndarray
    regime: Regime
    circumsolar: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.circumsolar is None:
            object.__setattr__(self, "circumsolar", np.zeros(len(self.elevation)))

    @property
    def wave_slope_variance(self) -> float:
        """The waves' mean square slope (:func:`wave_slope_variance` of the regime's wind)."""
        return float(wave_slope_variance(self.regime.wind_ms))

    @cached_property
    def _ccts(self) -> np.ndarray:
        both = spectrum_cct(np.concatenate([self.sun_spd, self.sky_spd]))
        both = both.reshape(2, len(self.sun_spd))
        both[0, self.sun_irradiance <= 0] = np.nan
        both[1, self.sky_irradiance <= 0] = np.nan
        both.setflags(write=False)
        return both

    @property
    def cct(self) -> np.ndarray:
        """``(n,)`` the sun's beam's colour temperature (``nan`` with no sun), computed on use."""
        return self._ccts[0]

    @property
    def sky_cct(self) -> np.ndarray:
        """``(n,)`` the sky's colour temperature, computed on use."""
        return self._ccts[1]

    def lights(self, i: int) -> tuple[Light, ...]:
        """Scene ``i``'s sun (directional), sky (diffuse, from above) and water (from below)."""
        return (
            Light("sun", self.sun_spd[i], float(self.sun_irradiance[i]),
                  float3(self.sun_direction[i])),
            Light("sky", self.sky_spd[i], float(self.sky_irradiance[i]), (0.0, 0.0, -1.0)),
            Light("water", self.water_spd[i], float(self.water_irradiance[i]), (0.0, 0.0, 1.0)),
        )  # fmt: skip

    def conditions(self, i: int) -> dict:
        """What was sampled for scene ``i``, for records."""
        assert self.circumsolar is not None  # set by __post_init__
        out = {
            "regime": self.regime.name,
            "sun_elevation_deg": math.degrees(float(self.elevation[i])),
            "sun_azimuth_deg": math.degrees(float(self.azimuth[i])),
            "turbidity": float(self.turbidity[i]),
            "precipitable_water_cm": float(self.water[i]),
            "cloud_oktas": float(self.cloud_oktas[i]),
            "cct": _or_none(self.cct[i]),
            "sky_cct": _or_none(self.sky_cct[i]),
            "sun_irradiance": float(self.sun_irradiance[i]),
            "sky_irradiance": float(self.sky_irradiance[i]),
            "water_irradiance": float(self.water_irradiance[i]),
            "fog_density": float(self.fog_density[i]),
            "gloss": float(self.gloss[i]),
            "circumsolar_irradiance": float(self.circumsolar[i]),
            "wind_speed_ms": float(self.regime.wind_ms),
        }
        if self.regime.place:
            out["place"] = self.regime.place
        return out


def _or_none(value) -> float | None:
    """A float, or ``None`` for ``nan`` (no such light): records stay valid JSON."""
    value = float(value)
    return None if math.isnan(value) else value


@lru_cache(maxsize=1)
def _water_body() -> np.ndarray:
    return reflectance_of_paint(WATER_PAINT)


def outdoor_lights(
    u: np.ndarray, regime: Regime, view_azimuth: float = math.pi / 2
) -> OutdoorLights:
    """Sun, sky and water light for ``regime`` of many scenes from uniform draws ``u``.

    ``u`` is ``(n, LIGHT_DRAWS)``; each quantity takes its own column (see
    :data:`LIGHT_DRAWS`), whether the regime varies it or not, so a regime never moves what
    the other columns draw.
    """
    u = np.asarray(u, dtype=float).reshape(-1, LIGHT_DRAWS)
    n = len(u)

    def draw(column: int, lo: float, hi: float) -> np.ndarray:
        return lo + (hi - lo) * u[:, column]

    elevation_deg = draw(0, *regime.elevation_deg)
    elevation = np.radians(elevation_deg)
    if regime.sun_behind:
        azimuth = view_azimuth + math.pi + draw(1, -math.radians(50), math.radians(50))
    else:
        azimuth = draw(1, -math.pi, math.pi)
    # The light travels from the sun at (azimuth, elevation) into the scene.
    sun_direction = np.stack(
        [-np.cos(elevation) * np.cos(azimuth), -np.cos(elevation) * np.sin(azimuth),
         -np.sin(elevation)], axis=1,
    )  # fmt: skip
    turbidity = draw(2, *regime.turbidity)
    water = draw(3, *regime.water)
    cloud = draw(4, *regime.cloud_oktas)
    zenith = 90.0 - elevation_deg
    cos_zenith = np.maximum(np.sin(elevation), 0.0)
    dni, dhi, anisotropy = clear_sky(np.minimum(zenith, 90.0), turbidity, water)
    up = elevation_deg > 0.0
    cloudy = cloud > 0.0
    if (~up).any() or cloudy.any():
        t = _mired_uniform(u[:, 5], *regime.diffuse_cct)
        below = ~up & ~cloudy
        if below.any():
            dhi[below] = twilight_sky(elevation_deg[below], t[below], turbidity[below],
                                      water[below])  # fmt: skip
        if cloudy.any():
            dhi[cloudy] = overcast_sky(zenith[cloudy], t[cloudy], cloud[cloudy],
                                       turbidity[cloudy], water[cloudy])  # fmt: skip
        hidden = ~up | cloudy
        dni[hidden] = 0.0
        anisotropy = np.where(hidden, 0.0, anisotropy)
    # Hay and Davies (1980): a share of the diffuse light, the anisotropy index, comes from
    # around the sun and falls on a surface as the beam does; the rest is isotropic. The
    # circumsolar light is sunlight scattered forward by aerosols, so it takes the beam's
    # colour; its amount is Hay and Davies' at 560 nm.
    circumsolar = anisotropy / np.maximum(cos_zenith, _MIN_COS_ZENITH) * dhi[:, _I560]
    beam = dni[:, _I560]
    with np.errstate(divide="ignore", invalid="ignore"):
        boost = np.where(beam > 1e-9, circumsolar / beam, 0.0)
    sun = dni * (1.0 + boost)[:, None]
    sky = (1.0 - np.where(beam > 1e-9, anisotropy, 0.0))[:, None] * dhi
    # The light the water sends up: its body's diffuse reflection of all the light, and its
    # surface's mirror reflection (Fresnel) of the sun's beam and of the sky.
    ghi = sun * cos_zenith[:, None] + sky
    up_light = (_water_body() * ghi + (fresnel_water(cos_zenith) * cos_zenith)[:, None] * dni
                + WATER_SKY_REFLECTANCE * sky)  # fmt: skip
    sun_spd, sun_irr = _normalised(sun)
    circumsolar_irr = sun_irr * (boost / (1.0 + boost))
    sky_spd, sky_irr = _normalised(sky)
    water_spd, water_irr = _normalised(up_light)
    if regime.cct is not None:
        cct = _mired_uniform(u[:, 5], *regime.cct)
        sun_spd = np.array([daylight_spd(t) for t in cct.tolist()])
        sky_spd = np.array([daylight_spd(min(25000.0, 1.5 * t)) for t in cct.tolist()])
    zero = np.zeros(n)
    fog = draw(6, *regime.fog_density) if regime.fog_density[1] > 0 else zero
    gloss = draw(7, *regime.gloss) if regime.gloss[1] > 0 else zero
    return OutdoorLights(
        elevation, azimuth, sun_direction, turbidity, water, cloud, sun_spd, sky_spd,
        water_spd, sun_irr, sky_irr, water_irr, fog, gloss, regime, circumsolar_irr,
    )  # fmt: skip


def sample_outdoor_light(
    rng: np.random.Generator, regime: Regime, view_azimuth: float = math.pi / 2
) -> tuple[tuple[Light, ...], dict, float, float]:
    """Sample sun and sky of one scene for ``regime`` (:func:`outdoor_lights` of one).

    Returns
    -------
    lights : tuple of Light
        The sun (directional), the sky (diffuse, from above) and the water (from below).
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
            Light("sun", spd, 1.0, float3(self.direction[i])),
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
