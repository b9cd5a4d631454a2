"""Where the sun is, from a boat's clock, position and heading: what a ``+sun`` model needs.

:func:`solar_position` is the NOAA solar calculator's algorithm (after Meeus, *Astronomical
Algorithms*, 1991: the sun's apparent longitude, the obliquity of the ecliptic, the equation
of time), with the atmosphere's refraction by the same calculator's formula scaled to the
air's pressure and temperature. Against the worked example of NREL's Solar Position
Algorithm (Reda and Andreas 2004: 17 October 2003, 12:30:30 at UTC-7, 39.742476 N,
105.1786 W, 820 hPa, 11 degrees C: zenith 50.11162, azimuth 194.34024 degrees) it is within
0.01 degrees. :func:`camera_sun` turns the sun's compass azimuth into the azimuth from the
camera's heading, as :meth:`~colourgym.scene.Scene.sun_position` gives it in simulation.
"""

from __future__ import annotations

import datetime as _dt

import numpy as np

from colourgym.utils._errors import ColourGymError

#: The air a refraction is computed for by default: the standard atmosphere at sea level.
STANDARD_PRESSURE_HPA = 1010.0
STANDARD_TEMPERATURE_C = 10.0
_UNIX_EPOCH_JD = 2440587.5
_J2000 = 2451545.0


def _seconds(when) -> np.ndarray:
    """POSIX seconds (UTC) of ``when``: an aware datetime, or seconds, one or many."""
    if isinstance(when, _dt.datetime):
        if when.tzinfo is None or when.utcoffset() is None:
            raise ColourGymError(
                f"the time {when.isoformat()} has no time zone; give an aware datetime "
                "(datetime(..., tzinfo=timezone.utc)) or POSIX seconds"
            )
        return np.array(when.timestamp(), dtype=np.float64)
    try:
        seconds = np.asarray(when, dtype=np.float64)
    except (TypeError, ValueError):
        raise ColourGymError(
            f"a time is an aware datetime or POSIX seconds (UTC), got {when!r}"
        ) from None
    if not np.all(np.isfinite(seconds)):
        raise ColourGymError("a time in POSIX seconds must be finite")
    return seconds


def _degrees(value, what: str) -> np.ndarray:
    """``value`` as float64 degrees, or one line saying what ``what`` must be."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ColourGymError(f"{what} must be a number of degrees, got {value!r}") from None


def finite_degrees(value, what: str) -> float:
    """One finite number of degrees from ``value`` (a number or its text).

    Anything else is one line saying that ``what`` must be one.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = float("nan")
    if not np.isfinite(number):
        raise ColourGymError(f"{what} must be a finite number of degrees, got {value!r}")
    return number


def _check_place(latitude, longitude) -> tuple[np.ndarray, np.ndarray]:
    lat = _degrees(latitude, "latitude")
    lon = _degrees(longitude, "longitude")
    if not (np.all(np.isfinite(lat)) and np.all(np.abs(lat) <= 90.0)):
        raise ColourGymError(f"latitude must be within -90 to 90 degrees (north), got {latitude!r}")
    if not (np.all(np.isfinite(lon)) and np.all(np.abs(lon) <= 180.0)):
        raise ColourGymError(
            f"longitude must be within -180 to 180 degrees (east), got {longitude!r}"
        )
    return lat, lon


def refraction_deg(elevation, pressure_hpa=STANDARD_PRESSURE_HPA,
                   temperature_c=STANDARD_TEMPERATURE_C) -> np.ndarray:  # fmt: skip
    """How much the air lifts the sun at a true ``elevation`` (degrees): degrees.

    The NOAA solar calculator's piecewise formula (arcseconds: Saemundsson's above 5
    degrees, a polynomial near the horizon, Meeus' below it), scaled by pressure over
    1010 hPa and 283 K over the air's temperature.
    """
    e = np.asarray(elevation, dtype=np.float64)
    t = np.tan(np.radians(np.clip(e, -89.9, 89.9)))
    with np.errstate(divide="ignore", invalid="ignore"):
        high = 58.1 / t - 0.07 / t**3 + 0.000086 / t**5
        low = 1735.0 + e * (-518.2 + e * (103.4 + e * (-12.79 + e * 0.711)))
        below = -20.772 / t
    arcsec = np.where(e > 85.0, 0.0, np.where(e > 5.0, high, np.where(e > -0.575, low, below)))
    scale = (float(pressure_hpa) / 1010.0) * (283.0 / (273.0 + float(temperature_c)))
    return arcsec / 3600.0 * scale


def solar_position(
    when, latitude, longitude, *, refraction: bool = True,
    pressure_hpa: float = STANDARD_PRESSURE_HPA, temperature_c: float = STANDARD_TEMPERATURE_C,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The sun's elevation and compass azimuth seen from a place at a time, degrees.

    Parameters
    ----------
    when
        An aware :class:`datetime.datetime`, or POSIX seconds (UTC; ROS stamps are), one or
        an array.
    latitude, longitude
        Degrees north and east (WGS 84, as GPS gives them).
    refraction
        Whether the elevation is the apparent one, lifted by the air (the sun a camera
        sees), for ``pressure_hpa`` and ``temperature_c``.

    Returns
    -------
    elevation, azimuth : numpy.ndarray
        Degrees above the horizon, and clockwise from true north (90: east).
    """
    seconds = _seconds(when)
    lat, lon = _check_place(latitude, longitude)
    jd = seconds / 86400.0 + _UNIX_EPOCH_JD
    T = (jd - _J2000) / 36525.0
    rad = np.radians
    L0 = (280.46646 + T * (36000.76983 + T * 0.0003032)) % 360.0
    M = 357.52911 + T * (35999.05029 - 0.0001537 * T)
    e = 0.016708634 - T * (0.000042037 + 0.0000001267 * T)
    C = (
        np.sin(rad(M)) * (1.914602 - T * (0.004817 + 0.000014 * T))
        + np.sin(rad(2 * M)) * (0.019993 - 0.000101 * T)
        + np.sin(rad(3 * M)) * 0.000289
    )
    omega = 125.04 - 1934.136 * T
    apparent = L0 + C - 0.00569 - 0.00478 * np.sin(rad(omega))
    eps0 = 23.0 + (26.0 + (21.448 - T * (46.815 + T * (0.00059 - T * 0.001813))) / 60.0) / 60.0
    eps = eps0 + 0.00256 * np.cos(rad(omega))
    decl = np.arcsin(np.sin(rad(eps)) * np.sin(rad(apparent)))
    y = np.tan(rad(eps / 2.0)) ** 2
    eot = 4.0 * np.degrees(
        y * np.sin(2 * rad(L0)) - 2 * e * np.sin(rad(M))
        + 4 * e * y * np.sin(rad(M)) * np.cos(2 * rad(L0))
        - 0.5 * y * y * np.sin(4 * rad(L0)) - 1.25 * e * e * np.sin(2 * rad(M))
    )  # minutes  # fmt: skip
    minutes = (seconds % 86400.0) / 60.0
    solar_time = (minutes + eot + 4.0 * lon) % 1440.0
    hour = rad(solar_time / 4.0 - 180.0)
    phi = rad(lat)
    sin_el = np.sin(phi) * np.sin(decl) + np.cos(phi) * np.cos(decl) * np.cos(hour)
    elevation = np.degrees(np.arcsin(np.clip(sin_el, -1.0, 1.0)))
    # Clockwise from north: from the south, westward (the hour angle's sense), plus 180.
    azimuth = (np.degrees(np.arctan2(np.sin(hour), np.cos(hour) * np.sin(phi)
                                     - np.tan(decl) * np.cos(phi))) + 180.0) % 360.0  # fmt: skip
    if refraction:
        elevation = elevation + refraction_deg(elevation, pressure_hpa, temperature_c)
    return elevation, azimuth


def relative_azimuth(azimuth, heading) -> np.ndarray:
    """The sun's azimuth from the camera's heading: counter-clockwise, ``(-180, 180]``.

    ``azimuth`` and ``heading`` are compass degrees (clockwise from north); the result is
    positive with the sun to the camera's left, 0 with it ahead, 180 behind, as
    :meth:`~colourgym.scene.Scene.sun_position` measures it.
    """
    heading = _degrees(heading, "a heading")
    if not np.all(np.isfinite(heading)):
        raise ColourGymError(f"a heading must be finite compass degrees, got {heading!r}")
    rel = (heading - _degrees(azimuth, "the sun's azimuth") + 180.0) % 360.0 - 180.0
    return np.where(rel == -180.0, 180.0, rel)


def camera_sun(when, latitude, longitude, heading, **options) -> np.ndarray:
    """The sun's position a ``+sun`` model takes: elevation and azimuth from ``heading``.

    ``heading`` is the compass heading the camera looks along (degrees clockwise from true
    north: the boat's heading plus the camera's yaw on it); ``options`` go to
    :func:`solar_position`. Returns ``(2,)`` for one time and heading, else ``(n, 2)``.
    """
    elevation, azimuth = solar_position(when, latitude, longitude, **options)
    out = np.stack(np.broadcast_arrays(elevation, relative_azimuth(azimuth, heading)), axis=-1)
    return out.astype(np.float64)


def heading_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """The compass heading (degrees clockwise from north) of an ENU orientation quaternion.

    ROS's convention (REP 103): x east, y north, z up, yaw counter-clockwise from east, as
    ``sensor_msgs/Imu`` gives a boat's orientation; the heading is that of its x axis.
    """
    q = np.array([x, y, z, w], dtype=np.float64)
    norm = float(np.linalg.norm(q))
    if not np.isfinite(norm) or norm < 1e-9:
        raise ColourGymError(f"an orientation quaternion must be finite and non-zero, got {q}")
    x, y, z, w = q / norm
    yaw = np.degrees(np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))
    heading = float((90.0 - yaw) % 360.0)
    return heading if heading < 360.0 - 1e-9 else 0.0  # north, not a rounding below 360
