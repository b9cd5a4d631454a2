"""What the light buoy, dock, platform and webcam samplers draw: ranges, choices, geometry."""

import itertools
import math

import numpy as np
import pytest

from colourgym.scene import DOCK_SHAPES, LAMPS, PROTOTYPE_PAINTS, SIGNAL_COLOURS, make_scenario
from colourgym.scene._lighting import indoor_lights, sample_indoor_light


def _half_tan(config) -> float:
    """Tangent of half the horizontal field of view."""
    return math.tan(math.radians(config.yfov_deg) / 2) * config.width / config.height


def _roughly_even(counts, n_kinds: int) -> None:
    """``counts`` of ``n_kinds`` equally likely kinds, all seen and none far from the mean."""
    counts = np.asarray(counts)
    total = counts.sum()
    mean, sd = total / n_kinds, math.sqrt(total / n_kinds * (1 - 1 / n_kinds))
    assert len(counts) == n_kinds and np.all(np.abs(counts - mean) < 5 * sd), counts


def test_the_light_buoy_stands_in_view_with_its_panel_to_the_camera():
    scenario = make_scenario("light-buoy", distance=(5.0, 12.0))
    batch = scenario.sample_batch(np.random.default_rng(0), 500)
    pose = batch.part_pose
    yaw, x, y = pose[:, 9], pose[:, 10], pose[:, 11]
    assert y.min() >= 5.0 and y.max() <= 12.0 and np.ptp(y) > 6.0
    spread = np.abs(x) / (_half_tan(scenario.config) * y)
    assert spread.max() <= 0.5 and spread.max() > 0.45
    # The panel is on the body's -y side: turned by yaw, it faces back along the line of sight.
    facing = np.stack([np.sin(yaw), -np.cos(yaw)], axis=1)
    to_camera = -np.stack([x, y], axis=1) / np.hypot(x, y)[:, None]
    np.testing.assert_allclose(facing, to_camera, atol=1e-12)


def test_the_dock_is_three_bays_in_a_row_of_every_colour_and_shape():
    scenario = make_scenario("dock")
    batch = scenario.sample_batch(np.random.default_rng(1), 400)
    colours, shapes, bays = [], [], []
    for i in range(len(batch)):
        scene = batch.scene(i)
        xy = np.array([o.position[:2] for o in scene.objects])
        np.testing.assert_allclose(np.diff(xy[:, 0]), 1.6)
        assert len(set(xy[:, 1])) == 1 and 6.0 <= xy[0, 1] <= 9.0
        assert abs(xy[1, 0]) <= 0.6
        assert [p.offset[:2] for p in scene.props] == [(x, y + 0.1) for x, y in xy]
        for o in scene.objects:
            colours.append(o.attributes["paint"])
            shapes.append(o.attributes["shape"])
            bays.append(o.attributes["bay"])
            assert not o.parts[0].named and o.parts[0].surface.name == "placard white"
    _roughly_even([colours.count(c) for c in SIGNAL_COLOURS], 4)
    _roughly_even([shapes.count(s) for s in DOCK_SHAPES], 4)
    # The arrays hold each symbol's parts: a cross's two bars, one part of any other.
    per_object = np.bincount(batch.part_object, minlength=len(shapes))
    np.testing.assert_array_equal(per_object, [2 if s == "cross" else 1 for s in shapes])
    assert bays == [0, 1, 2] * len(batch)


def test_the_platform_turns_as_one_with_four_distinct_faces():
    scenario = make_scenario("deliver")
    batch = scenario.sample_batch(np.random.default_rng(2), 960)
    orders, yaws = [], []
    for i in range(len(batch)):
        scene = batch.scene(i)
        paints = tuple(o.attributes["paint"] for o in scene.objects)
        assert len(set(paints)) == 4
        orders.append(paints)
        yaw = math.radians(scene.conditions["platform_yaw_deg"])
        yaws.append(yaw)
        centre = np.array(scene.props[0].offset[:2])
        for prop in scene.props:
            np.testing.assert_allclose(prop.rotation, (0.0, 0.0, yaw), atol=1e-12)
        assert 6.0 <= centre[1] <= 10.0
        assert abs(centre[0]) <= 0.4 * _half_tan(scenario.config) * centre[1]
        for k, o in enumerate(scene.objects):
            assert o.attributes["face"] == k
            assert math.isclose(o.yaw, yaw + k * math.pi / 2, abs_tol=1e-12)
            # Each face 0.62 m out from the tower's axis, along its own -y.
            out = np.array(o.position[:2]) - centre
            np.testing.assert_allclose(out, 0.62 * np.array([math.sin(o.yaw), -math.cos(o.yaw)]),
                                       atol=1e-12)  # fmt: skip
    every = list(itertools.permutations(SIGNAL_COLOURS))
    _roughly_even([orders.count(p) for p in every], 24)
    assert min(yaws) >= -math.pi and max(yaws) < math.pi
    _roughly_even(np.histogram(yaws, bins=8, range=(-math.pi, math.pi))[0], 8)


@pytest.mark.parametrize("paints", ["uniform", "prototypes", "colorchecker"])
def test_the_webcam_card_fills_the_view_tilted_a_little(paints):
    scenario = make_scenario("webcam", paints=paints, distance=(0.3, 0.6))
    config = scenario.config
    batch = scenario.sample_batch(np.random.default_rng(3), 400)
    pose = batch.part_pose
    d = pose[:, 11]
    assert d.min() >= 0.3 and d.max() <= 0.6
    view_h = 2 * d * math.tan(math.radians(config.yfov_deg) / 2)
    np.testing.assert_allclose(pose[:, 2] / view_h, 0.7)
    np.testing.assert_allclose(pose[:, 0] / pose[:, 2], 1.4)
    assert np.abs(pose[:, 6]).max() <= 0.25 and np.abs(pose[:, 8]).max() <= 0.3
    assert not pose[:, 7].any() and np.ptp(pose[:, 6]) > 0.4
    labels = [batch.scene(i).objects[0].attributes["paint"] for i in range(len(batch))]
    srgb = np.array([batch.scene(i).objects[0].named_part.surface.srgb for i in range(400)])
    if paints == "uniform":
        assert set(labels) == {"card"}
        assert srgb.min() >= 0.03 and srgb.max() <= 0.97 and np.all(np.ptp(srgb, axis=0) > 0.85)
    elif paints == "prototypes":
        _roughly_even([labels.count(c) for c in PROTOTYPE_PAINTS], len(PROTOTYPE_PAINTS))
        base = np.array([PROTOTYPE_PAINTS[c] for c in labels])
        assert np.abs(srgb - base).max() <= config.prototype_jitter + 1e-12
    else:
        assert len(set(labels)) == 24


def test_lamps_are_drawn_evenly_from_behind_the_camera():
    u = np.random.default_rng(4).random((2000, 3))
    lights = indoor_lights(u, LAMPS)
    _roughly_even(np.bincount(lights.lamp, minlength=len(LAMPS)), len(LAMPS))
    elevation, azimuth = np.degrees(lights.elevation), np.degrees(lights.azimuth)
    assert elevation.min() >= 35.0 and elevation.max() <= 70.0 and np.ptp(elevation) > 30
    assert azimuth.min() >= -120.0 and azimuth.max() <= -60.0 and np.ptp(azimuth) > 50
    np.testing.assert_allclose(np.linalg.norm(lights.direction, axis=1), 1.0)
    # From above and behind the camera (which looks along +y): down and ahead.
    assert np.all(lights.direction[:, 2] < 0) and np.all(lights.direction[:, 1] > 0)
    for i in (0, 5):
        one, conditions = sample_indoor_light(np.random.default_rng(i), LAMPS)
        many = indoor_lights(np.random.default_rng(i).random((1, 3)), LAMPS)
        assert conditions == many.conditions(0)
        assert [light.direction for light in one] == [light.direction for light in many.lights(0)]


def test_one_lamp_takes_the_same_draws_as_any():
    any_lamp, one_lamp = np.random.default_rng(5), np.random.default_rng(5)
    sample_indoor_light(any_lamp, LAMPS)
    _, conditions = sample_indoor_light(one_lamp, ("FL11",))
    assert conditions["lamp"] == "FL11"
    assert any_lamp.bit_generator.state == one_lamp.bit_generator.state
