"""The sun's position from a clock, a place and a heading, against published figures."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

from colourgym.deploy import camera_sun, relative_azimuth, solar_position
from colourgym.deploy._sun import heading_from_quaternion, refraction_deg
from colourgym.utils import ColourGymError


def test_nrel_spa_worked_example():
    """Reda and Andreas (2004), NREL/TP-560-34302, Table A5.1: topocentric zenith and azimuth."""
    when = dt.datetime(2003, 10, 17, 12, 30, 30, tzinfo=dt.timezone(dt.timedelta(hours=-7)))
    el, az = solar_position(when, 39.742476, -105.1786, pressure_hpa=820.0, temperature_c=11.0)
    assert abs((90.0 - el) - 50.11162) < 0.01
    assert abs(az - 194.34024) < 0.01


def test_the_sun_of_equinoxes_and_solstices():
    utc = dt.UTC
    # March equinox 2024 (03:06 UTC, 20 March): at local noon on the equator the sun is
    # overhead within its day's change of declination; at 60 N it stands 30 degrees up.
    noon = dt.datetime(2024, 3, 20, 12, 7, tzinfo=utc)  # Greenwich's solar noon that day
    el, _ = solar_position(noon, 0.0, 0.0, refraction=False)
    assert el > 89.6
    el, az = solar_position(noon, 60.0, 0.0, refraction=False)
    assert abs(el - 30.0) < 0.5 and abs(az - 180.0) < 1.0  # due south
    el, az = solar_position(noon, -33.9, 0.0, refraction=False)
    assert abs(el - 56.1) < 0.5 and min(az, 360 - az) < 1.0  # due north, south of the equator
    # June solstice: the midnight sun above the Arctic circle, night at the Antarctic one
    midnight = dt.datetime(2024, 6, 21, 0, 0, tzinfo=utc)
    el, az = solar_position(midnight, 70.0, 0.0)
    assert 0.0 < el < 10.0 and min(az, 360 - az) < 5.0  # low, due north
    assert solar_position(midnight, -70.0, 0.0)[0] < -30.0
    # morning sun in the east, evening sun in the west (Singapore, UTC+8)
    sgt = dt.timezone(dt.timedelta(hours=8))
    morning = solar_position(dt.datetime(2026, 10, 15, 8, 0, tzinfo=sgt), 1.35, 103.68)[1]
    evening = solar_position(dt.datetime(2026, 10, 15, 17, 30, tzinfo=sgt), 1.35, 103.68)[1]
    assert 45.0 < morning < 135.0 and 225.0 < evening < 315.0


def test_seconds_and_datetimes_agree_and_arrays_work():
    when = dt.datetime(2026, 12, 24, 18, 0, tzinfo=dt.UTC)
    one = solar_position(when, 1.35, 103.68)
    many = solar_position(np.array([when.timestamp()] * 3), 1.35, 103.68)
    assert np.allclose(many[0], one[0]) and np.allclose(many[1], one[1])
    # the refraction: half a degree at the horizon, nothing overhead, less in thin air
    assert 0.45 < refraction_deg(0.0) < 0.6 and refraction_deg(89.0) == 0.0
    assert refraction_deg(10.0, pressure_hpa=800.0) < refraction_deg(10.0)


def test_the_azimuth_from_the_camera_s_heading():
    # looking east with the sun in the north: the sun is 90 degrees to the camera's left
    assert relative_azimuth(0.0, 90.0) == 90.0
    assert relative_azimuth(180.0, 90.0) == -90.0  # south: to its right
    assert relative_azimuth(90.0, 90.0) == 0.0 and relative_azimuth(270.0, 90.0) == 180.0
    assert relative_azimuth(350.0, 10.0) == 20.0  # across north
    when = dt.datetime(2026, 10, 15, 9, 0, tzinfo=dt.UTC)  # 17:00 in Singapore
    el, az = solar_position(when, 1.35, 103.68)
    sun = camera_sun(when, 1.35, 103.68, az)  # the camera looks at the sun
    assert sun.shape == (2,) and np.isclose(sun[0], el) and abs(sun[1]) < 1e-9


def test_headings_from_ros_orientations():
    # REP 103: x east, y north; yaw 0 faces east, a quarter turn counter-clockwise north
    assert heading_from_quaternion(0, 0, 0, 1) == pytest.approx(90.0)
    s = np.sqrt(0.5)
    assert heading_from_quaternion(0, 0, s, s) == pytest.approx(0.0, abs=1e-9)
    assert heading_from_quaternion(0, 0, 1, 0) == pytest.approx(270.0)
    assert heading_from_quaternion(0, 0, 0, 2) == pytest.approx(90.0)  # not normalised


def test_bad_input_is_one_clear_line():
    naive = dt.datetime(2026, 1, 1, 12)
    cases = [
        (lambda: solar_position(naive, 0, 0), "no time zone"),
        (lambda: solar_position("noon", 0, 0), "aware datetime or POSIX seconds"),
        (lambda: solar_position(np.nan, 0, 0), "finite"),
        (lambda: solar_position(0.0, 91.0, 0), "latitude must be within -90 to 90"),
        (lambda: solar_position(0.0, 0, 200.0), "longitude must be within -180 to 180"),
        (lambda: relative_azimuth(0.0, np.inf), "heading must be finite"),
        (lambda: relative_azimuth(0.0, "north"), "heading must be a number of degrees"),
        (lambda: solar_position(0.0, "1.35 N", 0), "latitude must be a number of degrees"),
        (lambda: heading_from_quaternion(0, 0, 0, 0), "non-zero"),
    ]
    for call, said in cases:
        with pytest.raises(ColourGymError, match=said):
            call()
