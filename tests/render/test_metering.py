"""The default camera meters its frame at sea: the sky over the water, neither clipped.

Measured at 640x480 over totems, buoys and dock, seeds 0-3, every daylight regime (the
table in docs/guide/scenes.md's camera section): at noon the sky's luma 105 against the water's 66
(the incident meter's 59 against 35), no sky pixel at 255 away from the sun (the incident
meter clipped every sky pixel at blue hour and under cloud before the sky dome). These
tests take seeds 0-1 at the renderer's 160x120.
"""

import dataclasses
import math

import numpy as np
import pytest

from colourgym.optics import CameraModel
from colourgym.render import PatchSampler, PyrenderRenderer
from colourgym.scene import make_scenario
from colourgym.scene._lighting import DAY_REGIMES

LUMA = np.array([0.2126, 0.7152, 0.0722])
#: Share of the sky's pixels (away from the sun's glow) allowed at 255: 1 %, a few pixels
#: of 3000 at 160x120, so that a regime's sky is never clipped but a sliver at the edge of
#: an object (a pixel mixing a sunlit top with the sky) may be.
SKY_CLIP_SHARE = 0.01
#: Degrees from the sun within which the sky is its glow, which may clip.
GLOW_DEG = 15.0


def _sky_and_water(renderer, scene, frame):
    """Luma of the sky's top rows and of the water's bottom rows, and the sky's clipped share."""
    rays = renderer._camera_rays(scene.camera)
    parts = frame.masks.any(axis=0)
    h = parts.shape[0]
    top, bottom = np.zeros_like(parts), np.zeros_like(parts)
    top[: h // 6], bottom[-(h // 6) :] = True, True
    sun = next(light for light in scene.lights if light.kind == "sun")
    away = np.degrees(np.arccos(np.clip(rays @ -np.asarray(sun.direction), -1, 1))) > GLOW_DEG
    sky = ~parts & (rays[..., 2] >= 0)
    luma = frame.image.astype(float) @ LUMA
    clipped = (frame.image == 255).any(axis=-1)
    return (
        luma[sky & top].mean(),
        luma[~parts & (rays[..., 2] < 0) & bottom].mean(),
        clipped[sky & away].mean(),
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", ["totems", "buoys", "dock"])
def test_default_camera_shows_the_sky_over_the_water_unclipped_in_every_regime(name):
    default = PyrenderRenderer(camera=CameraModel(read_noise=0, shot_noise=0))
    incident = PyrenderRenderer(camera=CameraModel(exposure_mode="auto", read_noise=0,
                                                   shot_noise=0))  # fmt: skip
    with default, incident:
        for regime in DAY_REGIMES:
            scenario = make_scenario(name, regime=regime)
            for seed in range(2):
                scene = scenario.sample(np.random.default_rng(seed))
                composed = default.raw(scene)
                frame, _, scale = default._finish(scene, composed, None)
                sky, water, clipped = _sky_and_water(default, scene, frame)
                assert sky > water, (regime, seed, sky, water)
                assert clipped < SKY_CLIP_SHARE, (regime, seed, clipped)
                # The frame is metered: its mean lies within a stop of middle grey's 118 in
                # every regime, where the incident meter's ranges from 54 at noon to 186
                # under cloud.
                mean = float(frame.image.mean())
                assert 55 < mean < 170, (regime, seed, mean)
                old, _, old_scale = incident._finish(scene, composed, None)
                if regime == "noon":
                    # Noon was underexposed: the meter opens up at least a stop.
                    assert scale > 2.0 * old_scale and float(old.image.mean()) < 70


def test_default_camera_in_a_room_is_the_incident_meter():
    scene = make_scenario("webcam", regime="A").sample(np.random.default_rng(0))
    with PyrenderRenderer(camera=CameraModel()) as r:
        _, _, scale = r._finish(scene, r.raw(scene), None)
    with PyrenderRenderer(camera=CameraModel(exposure_mode="auto")) as r:
        _, _, auto = r._finish(scene, r.raw(scene), None)
    assert scale == auto
    # The sampler agrees, and needs no frame for it.
    sampler = PatchSampler()
    np.testing.assert_allclose(
        sampler.observe(scene).mean, PatchSampler(CameraModel(exposure_mode="auto")).observe(
            scene).mean, rtol=0, atol=1e-9, equal_nan=True,
    )  # fmt: skip


def test_incident_meter_ignores_the_frame(totems):
    # "auto" as before: a perfect white facing the light at the exposure level, whatever
    # else is in view; the frame meter moves with what is in view.
    scene = totems.sample(np.random.default_rng(0))
    empty = dataclasses.replace(scene, objects=(), props=())
    sun = next(light for light in scene.lights if light.kind == "sun")
    sky = next(light for light in scene.lights if light.kind == "sky")
    with PyrenderRenderer(camera=CameraModel(exposure_mode="auto")) as r:
        scales = [r._finish(s, r.raw(s), None)[2] for s in (scene, empty)]
        white = r.pipeline.raw(np.ones(81), sun.irradiance * sun.spd + sky.irradiance * sky.spd)
    assert scales[0] == scales[1] == pytest.approx(0.8 / white[1], rel=1e-12)
    with PyrenderRenderer() as r:
        metered = [r._finish(s, r.raw(s), None)[2] for s in (scene, empty)]
    assert abs(metered[0] / metered[1] - 1) > 0.02


def _sun_ahead(scene, seed):
    g = np.random.default_rng(100 + seed)
    e, a = math.radians(g.uniform(2, 12)), math.radians(g.uniform(70, 110))
    d = (-math.cos(e) * math.cos(a), -math.cos(e) * math.sin(a), -math.sin(e))
    lights = tuple(dataclasses.replace(light, direction=d) if light.kind == "sun" else light
                   for light in scene.lights)  # fmt: skip
    return dataclasses.replace(scene, lights=lights)


# The sampler's matrix exposure against the image's: the log mean agrees within 8 % and the
# mean of the brightest 1 % within 30 % for totems and buoys (a buoy's sunlit top, a few
# pixels that the points resolve coarsely) and 44 % for dock (where it does not bind), so
# the exposure, where that highlight sets it, follows it. Measured at 160x120 over seeds 0-3
# of every daylight regime and of golden hour and sunset with the sun ahead, under the sky
# dome, through EGL and OSMesa (both llvmpipe): medians 3.6, 3.9 and 2.1 % on EGL (totems,
# buoys, dock), 1.8, 4.2 and 2.2 % on OSMesa; worst 10, 25 and 8 % on EGL, 11, 30 and 16 %
# on OSMesa. The image itself is not the same on both: OSMesa's rasterizer covers a few edge
# pixels of a dock post seen edge-on in the sun that EGL leaves to the sky behind it (golden
# hour, seed 1: 18 pixels of 0.39 against 0.05), and the image's highlight-protected exposure
# moves by 14 % between the two.
EXPOSURE_BOUNDS = {"totems": 0.15, "buoys": 0.36, "dock": 0.2}
EXPOSURE_MEDIAN = 0.05


@pytest.mark.parametrize("name", ["totems", "buoys", "dock"])
def test_patch_sampler_meters_the_frame_as_the_image_does(name):
    matrix = CameraModel(exposure_mode="matrix")
    sampler = PatchSampler(matrix)
    errors = []
    with PyrenderRenderer(camera=matrix) as r:
        for regime in (*DAY_REGIMES, "golden-hour ahead", "sunset ahead"):
            scenario = make_scenario(name, regime=regime.split()[0])
            scenes = [scenario.sample(np.random.default_rng(s)) for s in range(4)]
            if regime.endswith("ahead"):
                scenes = [_sun_ahead(scene, s) for s, scene in enumerate(scenes)]
            analytic = sampler.frame_means(scenes)
            for i, scene in enumerate(scenes):
                _, _, image = r._finish(scene, r.raw(scene), None)
                ours = sampler.pipeline.frame_exposure(
                    {k: v[i] for k, v in analytic.items()}, "matrix"
                )
                errors.append(abs(float(ours) / image - 1))
                assert errors[-1] < EXPOSURE_BOUNDS[name], (regime, i, errors[-1])
    assert np.median(errors) < EXPOSURE_MEDIAN, np.median(errors)
