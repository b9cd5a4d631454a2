"""Every registered scenario and its lighting regimes."""

import json

import numpy as np
import pytest

from colourgym.scene import (
    LAMPS,
    REGIMES,
    list_scenarios,
    make_scenario,
    scenario_regimes,
    scene_to_dict,
)
from colourgym.utils import ColourGymError


@pytest.fixture(params=list_scenarios())
def name(request):
    return request.param


def test_every_scenario_samples_nameable_objects(name):
    scenario = make_scenario(name)
    rng = np.random.default_rng(0)
    for _ in range(10):
        scene = scenario.sample(rng)
        assert scene.objects
        for i, obj in enumerate(scene.objects):
            assert obj.index == i
            named = [p for p in obj.parts if p.named]
            assert named and len({id(p.surface) for p in named}) == 1


def test_every_regime_of_every_scenario_samples(name):
    for regime in scenario_regimes(name):
        scene = make_scenario(name, regime=regime).sample(np.random.default_rng(1))
        recorded = scene.conditions["regime"]
        if regime == "indoor":  # any lamp: the scene records the one it drew
            assert recorded == scene.conditions["lamp"] in LAMPS
        else:
            assert recorded == regime


def test_regime_does_not_shift_the_layout(name):
    layouts = set()
    for regime in scenario_regimes(name):
        scene = make_scenario(name, regime=regime).sample(np.random.default_rng(4))
        layouts.add(tuple(o.position for o in scene.objects))
    assert len(layouts) == 1


def test_same_seed_same_ground_truth(name):
    a = make_scenario(name).sample(np.random.default_rng(9))
    b = make_scenario(name).sample(np.random.default_rng(9))
    c = make_scenario(name).sample(np.random.default_rng(10))
    da, db = scene_to_dict(a, spectra=True), scene_to_dict(b, spectra=True)
    assert json.dumps(da) == json.dumps(db)
    assert json.dumps(da) != json.dumps(scene_to_dict(c, spectra=True))


def test_unknown_regime_lists_the_valid_ones(name):
    with pytest.raises(ColourGymError, match="valid regimes: "):
        make_scenario(name, regime="moonlight")


@pytest.mark.parametrize(
    "kwargs, match",
    [({"width": 0}, "width"), ({"height": 5000}, "height"), ({"yfov_deg": 0}, "yfov"),
     ({"paint_jitter": -1}, "paint_jitter")],
)  # fmt: skip
def test_bad_view_settings_fail_when_the_spec_is_made(name, kwargs, match):
    with pytest.raises(ColourGymError, match=match):
        make_scenario(name, **kwargs)


def test_regimes_sample_in_their_ranges():
    for regime in REGIMES.values():
        ccts = [
            make_scenario("totems", regime=regime.name).sample(np.random.default_rng(s)).conditions
            for s in range(20)
        ]
        assert all(regime.elevation_deg[0] <= c["sun_elevation_deg"] <= regime.elevation_deg[1]
                   for c in ccts)  # fmt: skip
        for key in ("turbidity", "cloud_oktas"):
            lo, hi = getattr(regime, key)
            assert all(lo <= c[key] <= hi for c in ccts), (regime.name, key)
        lo, hi = regime.water
        assert all(lo <= c["precipitable_water_cm"] <= hi for c in ccts)
        # No sun below the horizon or behind cloud; a sun of some colour otherwise.
        hidden = regime.elevation_deg[1] <= 0 or regime.cloud_oktas[0] > 0
        assert all((c["cct"] is None) == hidden for c in ccts), regime.name
        assert all(c["sun_irradiance"] == 0 for c in ccts) == hidden
        if regime.name == "fog":
            assert all(c["fog_density"] > 0 for c in ccts)
        if regime.name == "glare":
            assert all(c["gloss"] >= 0.5 for c in ccts)


def test_dusk_is_redder_than_noon():
    def red_blue(regime):
        scene = make_scenario("totems", regime=regime).sample(np.random.default_rng(0))
        sun = scene.lights[0].spd
        return sun[-10:].mean() / sun[10:20].mean()

    assert red_blue("dusk") > 2 * red_blue("noon")


def test_light_buoy_runs_its_sequence():
    scenario = make_scenario("light-buoy")
    states = []
    for s in range(200):
        scene = scenario.sample(np.random.default_rng(s))
        c = scene.conditions
        seq, t = c["sequence"], c["time_s"]
        assert len(seq) == 3 and seq[0] != seq[1] != seq[2]
        expected = seq[int(t)] if t < 3 else "off"
        assert c["state"] == expected == scene.objects[0].attributes["state"]
        panel = scene.objects[0].named_part
        assert (panel.emission is None) == (expected == "off")
        states.append(expected)
    share_off = states.count("off") / len(states)
    assert 0.3 < share_off < 0.5  # 2 s of every 5


def test_dock_has_three_bays_with_shapes_and_colours():
    seen = set()
    for s in range(40):
        scene = make_scenario("dock").sample(np.random.default_rng(s))
        assert [o.attributes["bay"] for o in scene.objects] == [0, 1, 2]
        for o in scene.objects:
            seen.add(o.attributes["shape"])
            n_named = sum(p.named for p in o.parts)
            assert n_named == (2 if o.attributes["shape"] == "cross" else 1)
    assert seen == {"circle", "cross", "triangle", "rectangle"}


def test_deliver_faces_have_four_distinct_colours():
    scene = make_scenario("deliver").sample(np.random.default_rng(0))
    assert len({o.attributes["paint"] for o in scene.objects}) == 4


def test_webcam_paints_span_the_colour_range():
    scenario = make_scenario("webcam")
    paints = np.array(
        [scenario.sample(np.random.default_rng(s)).objects[0].named_part.surface.srgb
         for s in range(300)]
    )  # fmt: skip
    assert paints.min() < 0.06 and paints.max() > 0.94
    assert np.all(np.ptp(paints, axis=0) > 0.85)
    protos = make_scenario("webcam", paints="prototypes").sample(np.random.default_rng(0))
    assert protos.objects[0].attributes["paint"] in (
        "grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow",
    )  # fmt: skip


@pytest.mark.parametrize(
    "name, kwargs, match",
    [("totems", {"cct": (-5.0, 3000.0)}, "1000-25000"), ("buoys", {"kinds": ("spar",)}, "valid"),
     ("dock", {"shapes": ("star",)}, "valid: circle"), ("deliver", {"colours": ("red",)}, "4"),
     ("light-buoy", {"led_radiance": 0.0}, "led_radiance"),
     ("webcam", {"regime": "noon"}, "valid regimes: indoor, A"),
     ("totems", {"distance": (0.0, 3.0)}, "distance")],
)  # fmt: skip
def test_out_of_range_options_fail_with_the_valid_range(name, kwargs, match):
    with pytest.raises(ColourGymError, match=match):
        make_scenario(name, **kwargs)


def test_webcam_colorchecker_cards_carry_measured_reflectances():
    import colour

    from colourgym.scene._spectral import _on_grid

    measured = {
        name: np.clip(_on_grid(sd), 0, 1)
        for name, sd in colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"].items()
    }
    seen = set()
    for s in range(60):
        scene = make_scenario("webcam", paints="colorchecker").sample(np.random.default_rng(s))
        obj = scene.objects[0]
        name = obj.attributes["paint"]
        np.testing.assert_array_equal(obj.named_part.surface.reflectance, measured[name])
        seen.add(name)
    assert len(seen) > 15


@pytest.mark.parametrize("place", [(10.0, -90.0), (50.0, 0.0), (50.0,)])
def test_a_lamp_placed_outside_the_room_is_one_clear_line(place):
    with pytest.raises(ColourGymError, match=r"lamp_place_deg is \(elevation, azimuth\) within"):
        make_scenario("webcam", lamp_place_deg=place)


def test_session_lamp_draws_a_lamp_and_its_place():
    from colourgym.scene._lighting import LAMP_AZIMUTH_DEG, LAMP_ELEVATION_DEG, LAMPS
    from colourgym.scene._webcam import session_lamp

    drawn = [session_lamp(np.random.default_rng(s)) for s in range(40)]
    assert {d["regime"] for d in drawn} == set(LAMPS)
    for d in drawn:
        elev, az = d["lamp_place_deg"]
        assert LAMP_ELEVATION_DEG[0] <= elev <= LAMP_ELEVATION_DEG[1]
        assert LAMP_AZIMUTH_DEG[0] <= az <= LAMP_AZIMUTH_DEG[1]
        make_scenario("webcam", **d)  # a valid config
    assert session_lamp(np.random.default_rng(0)) == drawn[0]
    with pytest.raises(ColourGymError, match="valid lamps"):
        session_lamp(np.random.default_rng(0), ("candle",))


def test_the_sun_position_is_the_scene_sun_from_the_camera_heading():
    import math

    from colourgym.scene import make_scenario

    for regime in ("noon", "sunset", "glare"):
        sc = make_scenario("buoys", regime=regime)
        rng = np.random.default_rng(4)
        for _ in range(5):
            scene = sc.sample(rng)
            elevation, azimuth = scene.sun_position()
            assert elevation == pytest.approx(scene.conditions["sun_elevation_deg"], abs=1e-9)
            assert -180.0 < azimuth <= 180.0
            # the camera looks along +y: the azimuth is the scene's from +x less 90 degrees
            expect = (scene.conditions["sun_azimuth_deg"] - 90.0 + 180.0) % 360.0 - 180.0
            assert math.isclose(azimuth, expect, abs_tol=1e-9) or abs(abs(azimuth) - 180) < 1e-9
            if regime == "glare":  # the sun behind the camera, within 50 degrees
                assert abs(azimuth) >= 130.0 - 1e-9
    assert make_scenario("webcam").sample(np.random.default_rng(0)).sun_position() is None
