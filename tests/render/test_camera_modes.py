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
     ({"exposure_mode": "manual"}, "auto, fixed, average, centre-weighted, matrix or None"),
     ({"jpeg_quality": 0}, "1-100"),
     ({"white_balance_cct": 2000}, "2500-25000")],
)  # fmt: skip
def test_camera_model_refuses_bad_options(kwargs, match):
    with pytest.raises(ColourGymError, match=match):
        CameraModel(**kwargs)


# The patch sampler's frame statistics against the rendered frame's: the background (sky and
# its glow, water and the sun's glint, fog) from a grid of rays, every part (named or not: a
# totem's white body) from its points. Stated bounds, relative, per scenario: on the mean and
# the centre-weighted green (the grey-world gains too), on the shades-of-grey level and on
# the white-patch level (each channel's 99th percentile). Measured over 8 seeds of noon,
# sunset, golden hour, glare, blue hour, fog, overcast and haze: means within 5.4 % (totems)
# and 9 % (buoys), centre within 12 % and 4 %; the sixth-power mean within 22-42 % but once
# 88 % at noon (a totem's sunlit top seen edge-on: a sliver of one or two pixels that the
# rasteriser draws or not, which a sixth power of a nearly black frame magnifies); the
# 99th percentile within 36 % (totems) and once 93 % (buoys at noon, a few caps again).
FRAME_BOUNDS = {
    # name: (mean and centre, shades-of-grey level, white-patch level)
    "buoys": (0.12, 0.35, 1.0),
    "totems": (0.15, 1.0, 0.5),
}


@pytest.mark.parametrize("name", ["totems", "buoys"])
@pytest.mark.parametrize("regime", ["noon", "sunset", "blue-hour", "fog", "overcast"])
def test_patch_frame_statistics_match_the_rendered_frame(name, regime):
    mean_rel, minkowski_rel, bright_rel = FRAME_BOUNDS[name]
    from colourgym.optics._camera import SHADES_OF_GREY_P
    from colourgym.render import PatchSampler

    camera = CameraModel(white_balance="grey-world", exposure_mode="average")
    sampler = PatchSampler(camera)
    scenario = make_scenario(name, regime=regime)
    scenes = [scenario.sample(np.random.default_rng(s)) for s in range(4)]
    analytic = sampler.frame_means(scenes)
    with PyrenderRenderer(camera=camera) as r:
        for i, scene in enumerate(scenes):
            image = r.pipeline.frame_means(r.raw(scene)[0])
            rel = np.abs(analytic["mean"][i] / image["mean"] - 1)
            assert rel.max() < mean_rel, (rel, i)
            rel = abs(analytic["centre"][i] / image["centre"] - 1)
            assert rel < mean_rel, (rel, i)
            p = 1 / SHADES_OF_GREY_P
            rel = np.abs((analytic["minkowski"][i] / image["minkowski"]) ** p - 1)
            assert rel.max() < minkowski_rel, (rel, i)
            rel = np.abs(analytic["bright"][i] / image["bright"] - 1)
            assert rel.max() < bright_rel, (rel, i)
            # The automatic gains from both agree as closely.
            gains = r.pipeline.frame_gains(image)
            ours = r.pipeline.frame_gains({k: v[i] for k, v in analytic.items()})
            assert np.abs(ours / gains - 1).max() < mean_rel


def _sun_ahead(scene, elevation_deg, azimuth_deg):
    import dataclasses
    import math

    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    d = (-math.cos(e) * math.cos(a), -math.cos(e) * math.sin(a), -math.sin(e))
    lights = tuple(
        dataclasses.replace(light, direction=d) if light.kind == "sun" else light
        for light in scene.lights
    )
    return dataclasses.replace(scene, lights=lights)


# With the sun ahead (3-25 degrees up, within 30 degrees of the view), its glint and glow in
# the frame: the shares of sky, water, glint and parts from the sampler against the image's
# (the parts' pixels from the masks, the glint's part of the mean green from the background
# with and without it). Measured: the sky's and the water's shares within 0.02, the glint's
# within 0.03 of the frame's signal, the parts' within 25 % (the points count a few pixels
# fewer at the silhouettes; 33 % for buoys since the waterline hides a sphere's lowest
# quarter, which the image and 1024 points a part both lose 7.4 % of the parts' pixels to,
# 32 points 12 %); the mean within 8 % and the white-patch level within 14 %.
SHARE_BOUNDS = {"sky": 0.02, "water": 0.03, "glint": 0.05, "parts": 0.36}


@pytest.mark.parametrize("name", ["totems", "buoys"])
def test_patch_frame_shares_of_sky_water_glint_and_parts_match_the_image(name):
    from colourgym.render import PatchSampler
    from colourgym.render._background import sea_background
    from colourgym.render._pyrender import _sea_light

    camera = CameraModel(white_balance="white-patch", exposure_mode="average")
    sampler = PatchSampler(camera)
    scenario = make_scenario(name, regime="golden-hour")
    rng = np.random.default_rng(5)
    scenes = [
        _sun_ahead(scenario.sample(np.random.default_rng(s)), rng.uniform(3, 25),
                   rng.uniform(60, 120))
        for s in range(4)
    ]  # fmt: skip
    analytic = sampler.frame_means(scenes)
    glints = []
    with PyrenderRenderer(camera=camera) as r:
        for i, scene in enumerate(scenes):
            raw, masks, _, depth = r.raw(scene)
            image = r.pipeline.frame_means(r._metered(scene, raw, depth))
            rays = r._camera_rays(scene.camera)
            parts = masks.any(axis=0)
            light = _sea_light(scene, r.pipeline)
            empty = rays[~parts][None]
            glint = sea_background(empty, light)[0] - sea_background(empty, light, glint=False)[0]
            shares = {
                "sky": (~parts & (rays[..., 2] >= 0)).mean(),
                "water": (~parts & (rays[..., 2] < 0)).mean(),
                "glint": glint[:, 1].sum() / parts.size / image["mean"][1],
            }
            ours = dict(zip(("sky", "water", "glint", "parts"), analytic["shares"][i], strict=True))
            for key in ("sky", "water", "glint"):
                assert abs(ours[key] - shares[key]) < SHARE_BOUNDS[key], (key, ours, shares)
            assert abs(ours["parts"] / parts.mean() - 1) < SHARE_BOUNDS["parts"], (ours, i)
            assert np.abs(analytic["mean"][i] / image["mean"] - 1).max() < 0.12
            assert np.abs(analytic["bright"][i] / image["bright"] - 1).max() < 0.2
            glints.append(shares["glint"])
    # The sun's glint is a large part of what the camera meters with the sun low ahead.
    assert max(glints) > 0.3


def test_white_patch_balances_the_brightest_pixels(totems):
    scene = _sun_ahead(totems.sample(np.random.default_rng(2)), 12.0, 95.0)
    model = CameraModel(white_balance="white-patch", exposure_mode="average")
    pipe = CameraPipeline(model)
    with PyrenderRenderer(camera=model) as r:
        raw = r.raw(scene)[0]
    # The frame's bright level, balanced, is neutral; the sun's colour in the glint sets it,
    # so the gains are those of the sun's light (orange at 12 degrees: less red gain and
    # more blue than the 5500 K daylight preset's).
    means = pipe.frame_means(raw)
    gains = pipe.frame_gains(means)
    balanced = means["bright"] * gains
    assert np.ptp(balanced) < 1e-9 * balanced.max()
    sun = next(light for light in scene.lights if light.kind == "sun")
    sun_raw = pipe.raw(np.ones(81), sun.spd)
    np.testing.assert_allclose(gains, sun_raw[1] / sun_raw, rtol=0.1)
    relative = gains / pipe.white_balance
    assert relative[0] < 0.9 and relative[2] > 1.1


@pytest.mark.parametrize(
    "white_balance, exposure_mode",
    [
        ("grey-world", "average"),
        ("shades-of-grey", "centre-weighted"),
        ("daylight", "average"),
        ("white-patch", "average"),
        ("daylight", "matrix"),
    ],
)
def test_patch_colours_under_frame_metering_match_the_image(white_balance, exposure_mode):
    import dataclasses

    import colour

    from colourgym.learners import mean_rgb
    from colourgym.render import PatchSampler

    def lab(rgb):
        return colour.XYZ_to_Lab(colour.sRGB_to_XYZ(np.clip(np.asarray(rgb) / 255.0, 0, 1)))

    camera = CameraModel(white_balance=white_balance, exposure_mode=exposure_mode)
    sampler = PatchSampler(camera)
    des = []
    with PyrenderRenderer(camera=camera) as r:
        for regime in ("noon", "sunset", "blue-hour"):
            scenario = make_scenario("buoys", regime=regime)
            for s in range(4):
                scene = scenario.sample(np.random.default_rng(s))
                for obj in scene.objects:
                    alone = dataclasses.replace(
                        scene, objects=(dataclasses.replace(obj, index=0),), props=()
                    )
                    frame = r.render(alone)
                    if frame.visible_pixels()[0] < 40:
                        continue
                    image = mean_rgb(frame.image, frame.named_masks[0])
                    patch = sampler.observe(alone).mean[0]
                    des.append(float(colour.delta_E(lab(image), lab(patch), method="CIE 2000")))
    # The median and 95th percentile bounds of tests/render/test_patch.py for the fixed
    # camera; the worst case looser (measured 17.9: a face at a grazing angle at sunset).
    # White patch's 95th percentile and worst case looser (measured 7.6 and 22.1): its level
    # is the frame's brightest pixels', a few of them on the object's sunlit top, which the
    # points resolve coarsely.
    p95, worst = (9.0, 25.0) if white_balance == "white-patch" else (7.0, 20.0)
    assert np.median(des) < 2.5 and np.percentile(des, 95) < p95 and max(des) < worst, des


def test_metered_exposure_follows_the_frame():
    from colourgym.render import PatchSampler

    sampler = PatchSampler(CameraModel(white_balance="grey-world", exposure_mode="average"))
    noon = make_scenario("buoys", regime="noon").sample(np.random.default_rng(0))
    blue = make_scenario("buoys", regime="blue-hour").sample(np.random.default_rng(0))
    means = sampler.frame_means([noon, blue])
    # Twilight is hundreds of times dimmer: the meter opens up by as much.
    scale = sampler.pipeline.metered_scale(means["mean"][:, 1])
    assert scale[1] > 30 * scale[0]


# The webcam's room: the frame is the card over the wall (lit by the room's light and 0.3 of
# the lamp's). Measured over 8 cards under each lamp: the frame's mean within 9.2 % of the
# image's, grey-world gains within 5.4 %, the card's colour under those gains within 0.6-0.9
# dE00 (median) and 3.0 (worst) of its pixels' mean.
def test_patch_frame_statistics_of_the_webcams_room_match_the_image():
    import colour

    from colourgym.learners import mean_rgb
    from colourgym.render import PatchSampler

    def lab(rgb):
        return colour.XYZ_to_Lab(colour.sRGB_to_XYZ(np.clip(np.asarray(rgb) / 255.0, 0, 1)))

    camera = CameraModel(white_balance="grey-world", exposure_mode="auto")
    sampler = PatchSampler(camera)
    des = []
    with PyrenderRenderer(camera=camera) as r:
        for lamp in ("A", "FL11", "window"):
            scenes = [
                make_scenario("webcam", regime=lamp).sample(np.random.default_rng(s))
                for s in range(3)
            ]
            analytic = sampler.frame_means(scenes)
            for i, scene in enumerate(scenes):
                image = r.pipeline.frame_means(r.raw(scene)[0])
                assert np.abs(analytic["mean"][i] / image["mean"] - 1).max() < 0.12
                ours = r.pipeline.frame_gains({k: v[i] for k, v in analytic.items()})
                assert np.abs(ours / r.pipeline.frame_gains(image) - 1).max() < 0.08
                frame = r.render(scene)
                seen = mean_rgb(frame.image, frame.named_masks[0])
                patch = sampler.observe(scene).mean[0]
                des.append(float(colour.delta_E(lab(seen), lab(patch), method="CIE 2000")))
            assert analytic["shares"][:, :3].max() == 0.0  # no sky, water or glint indoors
    assert np.median(des) < 1.5 and max(des) < 4.5, des
