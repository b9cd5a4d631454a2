"""Sun and sky from a model of the atmosphere: where the sun is, and what light reaches the water.

The sun's place at a venue, date and time comes from ``pvlib.solarposition`` (the NREL solar
position algorithm). The clear sky's spectral direct-normal and diffuse irradiance come from
SPECTRL2 (Bird and Riordan 1986, J. Climate Appl. Meteor. 25: 87-97), ``pvlib.spectrum.
spectrl2``, from the sun's zenith, the air mass (Kasten and Young 1989), the aerosol turbidity
at 500 nm, the precipitable water and the ozone. SPECTRL2 is run once, on a table over zenith x
turbidity x water (:func:`clear_sky_table`), and scenes interpolate it (:func:`clear_sky`), so
drawing thousands of scenes costs a few array operations.

Where SPECTRL2 does not reach, standards stand in (:func:`twilight_sky`, :func:`overcast_sky`):
the CIE D series (CIE 015:2018) for the shape of the light under full cloud and in twilight,
the cloud's transmission of Kasten and Czeplak (1980, Solar Energy 24: 177-189), and the fall
of the twilight sky's light with the sun's depression from the illuminances of the US Naval
Observatory's tables (about 3 lx at the end of civil twilight against about 700 lx at sunset).
"""

from __future__ import annotations

import datetime as _dt
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from colourgym.scene._spectral import WAVELENGTHS, daylight_spd
from colourgym.utils._errors import ColourGymError, require

#: Spectral irradiance at 560 nm, W m-2 nm-1, that counts as irradiance 1 in a scene's
#: :class:`~colourgym.scene.Light` (about the direct beam of a high sun in clean air, so a
#: noon scene's sun and sky add up to a little over 1, as they always have).
REFERENCE_560 = 1.5

#: Ozone column, atm-cm, held at the mid-latitude mean: it moves the sun's colour far less
#: than the aerosols and the air mass do.
OZONE = 0.31
#: Surface pressure at sea level, Pa.
PRESSURE = 101325.0
#: Day of the year for the sun's distance when no date is given (an equinox).
DAY_OF_YEAR = 80

#: Ranges the atmosphere may be drawn from (any regime's ranges lie within them).
TURBIDITY_RANGE = (0.02, 1.0)
WATER_RANGE = (0.3, 6.0)

#: Grid of the precomputed table: zenith in degrees (finer near the horizon, where the light
#: changes fastest), aerosol turbidity at 500 nm, precipitable water in cm.
ZENITH_NODES = np.concatenate([np.arange(0.0, 80.0, 2.0), np.arange(80.0, 90.001, 0.25)])
TURBIDITY_NODES = np.array([0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.45, 0.65, 1.0])
WATER_NODES = np.array([0.3, 1.0, 2.0, 3.5, 6.0])

#: The floor pvlib's Hay-Davies model puts under the cosine of the sun's zenith.
_MIN_COS_ZENITH = 0.01745

#: Reflectance of a calm water surface, averaged over an isotropic sky (Fresnel, n = 1.34).
WATER_SKY_REFLECTANCE = 0.066
#: Refractive index of sea water.
WATER_INDEX = 1.34

#: Venues by name: latitude, longitude (degrees), time zone. The RobotX courses.
VENUES: dict[str, tuple[float, float, str]] = {
    "sydney": (-33.7236, 150.6719, "Australia/Sydney"),  # Sydney International Regatta Centre
    "sarasota": (27.3730, -82.4470, "America/New_York"),  # Nathan Benderson Park
    "pearl-harbor": (21.3545, -157.9668, "Pacific/Honolulu"),  # Pearl Harbor, Oahu
    "ko-olina": (21.3381, -158.1260, "Pacific/Honolulu"),  # Ko Olina, Oahu
}


def parse_venue(venue) -> tuple[float, float, str]:
    """Latitude, longitude and time zone of a venue name or of ``"lat,lon"`` / ``(lat, lon)``.

    A place given by its coordinates keeps its times in UTC unless they carry an offset.
    """
    if isinstance(venue, str) and venue in VENUES:
        return VENUES[venue]
    try:
        if isinstance(venue, str):
            lat, lon = (float(v) for v in venue.split(","))
        else:
            lat, lon = (float(v) for v in venue)
    except (TypeError, ValueError):
        raise ColourGymError(
            f"unknown venue {venue!r}; valid venues: {', '.join(VENUES)}, or 'lat,lon' in "
            "degrees (latitude -90-90, longitude -180-180)"
        ) from None
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        raise ColourGymError(
            f"venue coordinates must be latitude -90-90 and longitude -180-180, got {lat}, {lon}"
        )
    return lat, lon, "UTC"


def parse_when(date: str, time: str, zone: str):
    """A timezone-aware ``pandas.Timestamp`` from ISO ``date`` (YYYY-MM-DD) and ``time`` (HH:MM).

    ``time`` may carry a UTC offset (``"18:30+10:00"``); otherwise it is the venue's local time.
    """
    pd = require("pandas", "pandas")
    try:
        day = _dt.date.fromisoformat(str(date))
    except ValueError:
        raise ColourGymError(f"cannot parse date {date!r}; valid: YYYY-MM-DD") from None
    try:
        clock = _dt.time.fromisoformat(str(time))
    except ValueError:
        raise ColourGymError(f"cannot parse time {time!r}; valid: HH:MM[:SS][+HH:MM]") from None
    stamp = pd.Timestamp(_dt.datetime.combine(day, clock))
    return stamp if stamp.tzinfo is not None else stamp.tz_localize(zone)


def sun_position(venue, date: str, time: str) -> tuple[float, float]:
    """The sun's apparent elevation and azimuth (degrees, azimuth east of north) at a venue.

    ``pvlib.solarposition.get_solarposition`` (NREL SPA), with refraction.
    """
    lat, lon, zone = parse_venue(venue)
    when = parse_when(date, time, zone)
    pd = require("pandas", "pandas")
    solarposition = require("pvlib", "pvlib").solarposition
    pos = solarposition.get_solarposition(pd.DatetimeIndex([when]), lat, lon)
    return float(pos["apparent_elevation"].iloc[0]), float(pos["azimuth"].iloc[0])


def check_atmosphere(name: str, value: tuple[float, float], valid: tuple[float, float]) -> None:
    """Fail with the valid range if ``value`` is not an ordered range within ``valid``."""
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        lo = hi = math.nan
    if not (valid[0] <= lo <= hi <= valid[1]):
        raise ColourGymError(
            f"{name} must be a range within {valid[0]:g}-{valid[1]:g}, got {value!r}"
        )


@dataclass(frozen=True, eq=False)
class ClearSkyTable:
    """SPECTRL2 on the grid :data:`ZENITH_NODES` x :data:`TURBIDITY_NODES` x :data:`WATER_NODES`.

    Attributes
    ----------
    log_dni, log_dhi
        ``(Z, T, W, 81)`` natural logarithms of the spectral direct-normal and
        diffuse-horizontal irradiance on :data:`~colourgym.scene.WAVELENGTHS`, W m-2 nm-1
        (floored at :data:`_FLOOR`). The beam falls exponentially with turbidity and air
        mass (Beer-Lambert), so its logarithm interpolates far better than its value.
    anisotropy
        ``(Z, T, W)`` the broadband direct-normal over the extraterrestrial irradiance,
        Hay and Davies' (1980) anisotropy index: the share of the diffuse light that comes
        from around the sun.
    """

    log_dni: np.ndarray
    log_dhi: np.ndarray
    anisotropy: np.ndarray

    @property
    def dni(self) -> np.ndarray:
        """Spectral direct-normal irradiance at the nodes."""
        return _unlog(self.log_dni)

    @property
    def dhi(self) -> np.ndarray:
        """Spectral diffuse-horizontal irradiance at the nodes."""
        return _unlog(self.log_dhi)


#: Irradiances below this (W m-2 nm-1) count as none.
_FLOOR = 1e-12


def _unlog(values: np.ndarray) -> np.ndarray:
    out = np.exp(values)
    out[out <= _FLOOR * 1.0001] = 0.0
    return out


@lru_cache(maxsize=1)
def clear_sky_table() -> ClearSkyTable:
    """Run SPECTRL2 once over the grid (about 18,000 atmospheres, well under a second)."""
    pvlib = require("pvlib", "pvlib")
    z, t, w = np.meshgrid(ZENITH_NODES, TURBIDITY_NODES, WATER_NODES, indexing="ij")
    z, t, w = z.ravel(), t.ravel(), w.ravel()
    airmass = pvlib.atmosphere.get_relative_airmass(z, model="kastenyoung1989")
    out = pvlib.spectrum.spectrl2(
        apparent_zenith=z, aoi=z, surface_tilt=0.0, ground_albedo=0.06,
        surface_pressure=PRESSURE, relative_airmass=airmass, precipitable_water=w,
        ozone=OZONE, aerosol_turbidity_500nm=t, dayofyear=DAY_OF_YEAR,
    )  # fmt: skip
    wl = np.asarray(out["wavelength"], dtype=float)

    # Linear interpolation onto the grid is linear in the values: one matrix for all spectra.
    resample = np.stack([np.interp(WAVELENGTHS, wl, e) for e in np.eye(len(wl))], axis=1)

    def on_grid(values: np.ndarray) -> np.ndarray:
        values = np.nan_to_num(np.asarray(values, dtype=float), nan=0.0)
        return (resample @ values).T

    dni, dhi = on_grid(out["dni"]), on_grid(out["dhi"])
    extra = np.trapezoid(np.asarray(out["dni_extra"], dtype=float), wl, axis=0)
    beam = np.trapezoid(np.nan_to_num(np.asarray(out["dni"], dtype=float)), wl, axis=0)
    shape = (len(ZENITH_NODES), len(TURBIDITY_NODES), len(WATER_NODES))
    table = ClearSkyTable(
        log_dni=np.log(np.maximum(dni, _FLOOR)).reshape(*shape, -1),
        log_dhi=np.log(np.maximum(dhi, _FLOOR)).reshape(*shape, -1),
        anisotropy=np.clip(beam / extra, 0.0, 1.0).reshape(shape),
    )
    for a in (table.log_dni, table.log_dhi, table.anisotropy):
        a.setflags(write=False)
    return table


def _corners(nodes: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The lower node of each ``x`` and its linear weight on the upper one."""
    x = np.clip(x, nodes[0], nodes[-1])
    i = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, len(nodes) - 2)
    return i, (x - nodes[i]) / (nodes[i + 1] - nodes[i])


def clear_sky(
    zenith_deg: np.ndarray, turbidity: np.ndarray, water: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Spectral DNI and DHI (``(n, 81)``, W m-2 nm-1) and the anisotropy index (``(n,)``).

    Trilinear interpolation of :func:`clear_sky_table`'s logarithms; zeniths past 90 degrees
    (the sun below the horizon) get the table's values at 90. SPECTRL2's diffuse light is
    proportional to the cosine of the zenith, so it vanishes at the horizon, where the real
    sky does not (its logarithm would fall to the floor within a quarter of a degree): past
    :data:`TWILIGHT_START_ZENITH` the diffuse light is held at its value there, the level the
    twilight sky (:func:`twilight_sky`) continues from below the horizon.
    """
    table = clear_sky_table()
    zenith_deg = np.atleast_1d(np.asarray(zenith_deg, dtype=float))
    dni, _, anisotropy = _interpolated(table, zenith_deg, turbidity, water)
    _, dhi, _ = _interpolated(table, np.minimum(zenith_deg, TWILIGHT_START_ZENITH), turbidity,
                              water)  # fmt: skip
    return dni, dhi, anisotropy


def _interpolated(table: ClearSkyTable, zenith_deg: np.ndarray, turbidity, water):
    """:func:`clear_sky` at the zeniths as given: the table's trilinear interpolation."""
    iz, fz = _corners(ZENITH_NODES, zenith_deg)
    it, ft = _corners(TURBIDITY_NODES, np.asarray(turbidity, dtype=float))
    iw, fw = _corners(WATER_NODES, np.asarray(water, dtype=float))
    dni = np.zeros((len(zenith_deg), len(WAVELENGTHS)))
    dhi = np.zeros_like(dni)
    anisotropy = np.zeros(len(zenith_deg))
    for a in (0, 1):
        wa = fz if a else 1.0 - fz
        for b in (0, 1):
            wb = wa * (ft if b else 1.0 - ft)
            for c in (0, 1):
                weight = wb * (fw if c else 1.0 - fw)
                key = (iz + a, it + b, iw + c)
                dni += weight[:, None] * table.log_dni[key]
                dhi += weight[:, None] * table.log_dhi[key]
                anisotropy += weight * table.anisotropy[key]
    return _unlog(dni), _unlog(dhi), anisotropy


#: The sun's depression (degrees) over which the twilight sky's light falls tenfold: about
#: 2.3 decades from sunset (700 lx) to the end of civil twilight (3 lx, 6 degrees down).
TWILIGHT_DECADE_DEG = 6.0 / math.log10(700.0 / 3.0)
#: The zenith whose clear-sky light the twilight sky starts from.
TWILIGHT_START_ZENITH = 89.5


def twilight_sky(elevation_deg: np.ndarray, cct: np.ndarray, turbidity, water) -> np.ndarray:
    """Spectral irradiance of the sky with the sun below the horizon, ``(n, 81)``.

    The CIE D series of ``cct`` (twilight skies measure bluer than daylight, above 10,000 K:
    Spitschan et al. 2016, Sci. Rep. 6: 26756), scaled to the clear sky's diffuse light with
    the sun at the horizon (SPECTRL2's global light with the sun half a degree up: its diffuse
    light, proportional to the cosine of the zenith, vanishes at 90 degrees) and falling
    tenfold every :data:`TWILIGHT_DECADE_DEG` degrees of depression.
    """
    elevation_deg = np.atleast_1d(np.asarray(elevation_deg, dtype=float))
    zenith = np.full(len(elevation_deg), TWILIGHT_START_ZENITH)
    dni, dhi, _ = clear_sky(zenith, turbidity, water)
    i560 = int(np.searchsorted(WAVELENGTHS, 560.0))
    horizon = dni[:, i560] * math.cos(math.radians(TWILIGHT_START_ZENITH)) + dhi[:, i560]
    level = horizon * 10.0 ** (np.minimum(elevation_deg, 0.0) / TWILIGHT_DECADE_DEG)
    shape = np.array([daylight_spd(float(t)) for t in np.atleast_1d(cct).tolist()])
    return shape * level[:, None]


def overcast_sky(
    zenith_deg: np.ndarray, cct: np.ndarray, cloud_oktas: np.ndarray, turbidity, water
) -> np.ndarray:
    """Spectral irradiance under cloud, all of it diffuse, ``(n, 81)``.

    The clear sky's global horizontal irradiance at 560 nm times Kasten and Czeplak's (1980)
    cloud factor ``1 - 0.75 (N / 8) ** 3.4`` for ``N`` oktas, in the shape of the CIE D series
    of ``cct`` (overcast daylight is near D65, CIE 015:2018).
    """
    zenith_deg = np.atleast_1d(np.asarray(zenith_deg, dtype=float))
    dni, dhi, _ = clear_sky(zenith_deg, turbidity, water)
    cos = np.maximum(np.cos(np.radians(np.minimum(zenith_deg, 90.0))), 0.0)
    i560 = int(np.searchsorted(WAVELENGTHS, 560.0))
    ghi = dni[:, i560] * cos + dhi[:, i560]
    factor = 1.0 - 0.75 * (np.asarray(cloud_oktas, dtype=float) / 8.0) ** 3.4
    shape = np.array([daylight_spd(float(t)) for t in np.atleast_1d(cct).tolist()])
    return shape * (ghi * factor)[:, None]


def fresnel_water(cos_incidence: np.ndarray) -> np.ndarray:
    """Fresnel reflectance of unpolarised light on calm water (:data:`WATER_INDEX`)."""
    ci = np.clip(np.asarray(cos_incidence, dtype=float), 1e-6, 1.0)
    st = np.sqrt(np.clip(1.0 - ci**2, 0.0, None)) / WATER_INDEX
    ct = np.sqrt(np.clip(1.0 - st**2, 0.0, None))
    rs = (ci - WATER_INDEX * ct) / (ci + WATER_INDEX * ct)
    rp = (ct - WATER_INDEX * ci) / (ct + WATER_INDEX * ci)
    return 0.5 * (rs**2 + rp**2)


@lru_cache(maxsize=1)
def _cct_tools():
    colour = require("colour", "colour-science")
    from colourgym.scene._spectral import observer_cmfs

    return colour, observer_cmfs()


def spectrum_cct(spd: np.ndarray) -> np.ndarray:
    """Correlated colour temperature of spectra ``(n, 81)`` (Ohno 2013, colour-science), K.

    Ohno's method holds from 1,000 K, so the sun at the horizon (about 1,460 K half a degree
    up in clean air) gets its own temperature; Robertson's (1968) stops at 1,667 K. ``nan``
    for spectra with no light. Each spectrum's value is computed on its own, so it does not
    depend on the others in the call.
    """
    colour, cmfs = _cct_tools()
    spd = np.atleast_2d(np.asarray(spd, dtype=float))
    # Summed wavelength by wavelength, not through BLAS: a spectrum's CCT must not depend on
    # how many come with it (OpenBLAS's small-matrix kernels on AVX-512 sum in another order).
    xyz = (spd[:, :, None] * cmfs).sum(axis=1)
    total = xyz.sum(axis=1)
    out = np.full(len(spd), np.nan)
    ok = total > 1e-12
    if ok.any():
        xy = xyz[ok, :2] / total[ok, None]
        uv = colour.xy_to_UCS_uv(xy)
        out[ok] = np.asarray(colour.temperature.uv_to_CCT(uv, "Ohno 2013"))[..., 0]
    return out
