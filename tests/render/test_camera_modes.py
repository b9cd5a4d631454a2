"""Camera options seen through rendered frames: white balance, exposure, JPEG."""

import numpy as np
import pytest

from colourgym.optics import CameraModel, CameraPipeline
from colourgym.render import PyrenderRenderer
from colourgym.scene import LAMPS, REGIMES, make_scenario, reflectance_from_srgb
from colourgym.utils import ColourGymError

# Tolerance for "neutral": the spread of R, G, B of a white, in 8-bit levels.
NEUTRAL_LEVELS = 3.0


def _white_card(lamp, model):
    scene = make_scenario("webcam", regime=lamp).sample(np.random.default_rng(0))
    obj = scene.objects[0]
    card = obj.parts[0]
    white = type(card.surface)(
        "white card", (0.9, 0.9, 0.9), reflectance_from_srgb(np.full(3, 0.9))
    )
    import dataclasses

    part = dataclasses.replace(card, surface=white, rotation=(0.0, 0.0, 0.0))
    scene = dataclasses.replace(scene, objects=(dataclasses.replace(obj, parts=(part,)),))
    with PyrenderRenderer(camera=model) as r:
        frame = r.render(scene)
    return frame.image[frame.named_masks[0]].astype(float).mean(axis=0)


@pytest.mark.parametrize("lamp", LAMPS)
def test_scene_preset_makes_a_white_card_neutral_under_every_lamp(lamp):
    rgb = _white_card(lamp, CameraModel(white_balance="scene", read_noise=0, shot_noise=0))
    assert np.ptp(rgb) <= NEUTRAL_LEVELS


def test_daylight_preset_leaves_incandescent_light_orange():
    rgb = _white_card("A", CameraModel(white_balance="daylight", read_noise=0, shot_noise=0))
    assert rgb[0] - rgb[2] > 40


@pytest.mark.parametrize("regime", list(REGIMES))
def test_scene_preset_white_balances_white_in_every_outdoor_regime(regime):
    scene = make_scenario("totems", regime=regime).sample(np.random.default_rng(1))
    pipe = CameraPipeline(CameraModel(white_balance="scene"))
    light = scene.illuminant()
    raw = pipe.raw(np.full(81, 0.8), light) * 0.8 / pipe.raw(np.ones(81), light)[1]
    srgb = pipe.to_srgb(raw, pipe.gains(illuminant=light)) * 255
    assert np.ptp(srgb) <= NEUTRAL_LEVELS


def test_grey_world_neutralises_the_frame_mean(renderer, totems):
    scene = totems.sample(np.random.default_rng(2))
    with PyrenderRenderer(camera=CameraModel(white_balance="grey-world")) as r:
        frame = r.render(scene)
    mean = frame.image.reshape(-1, 3).astype(float).mean(0)
    assert np.ptp(mean) < 8


def test_fixed_exposure_makes_dusk_darker_than_auto():
    scene = make_scenario("totems", regime="dusk").sample(np.random.default_rng(3))
    with PyrenderRenderer(camera=CameraModel(exposure_mode="fixed")) as r:
        fixed = r.render(scene).image.mean()
    with PyrenderRenderer(camera=CameraModel(exposure_mode="auto")) as r:
        auto = r.render(scene).image.mean()
    assert fixed < 0.8 * auto


def test_jpeg_changes_pixels_a_little_and_is_deterministic(totems):
    scene = totems.sample(np.random.default_rng(4))
    with PyrenderRenderer(camera=CameraModel(jpeg_quality=60)) as r:
        a, b = r.render(scene).image, r.render(scene).image
    with PyrenderRenderer() as r:
        raw = r.render(scene).image
    np.testing.assert_array_equal(a, b)
    diff = np.abs(a.astype(int) - raw.astype(int))
    assert 0 < diff.mean() < 6


@pytest.mark.parametrize(
    "kwargs, match",
    [({"white_balance": "auto"}, "daylight, scene, grey-world"),
     ({"exposure_mode": "manual"}, "auto, fixed"), ({"jpeg_quality": 0}, "1-100"),
     ({"white_balance_cct": 2000}, "4000-25000")],
)  # fmt: skip
def test_camera_model_refuses_bad_options(kwargs, match):
    with pytest.raises(ColourGymError, match=match):
        CameraModel(**kwargs)
