"""The analytic patch sampler against the pyrender image, and its statistics."""

import dataclasses

import colour
import numpy as np
import pytest

from colourgym.learners import mean_rgb
from colourgym.optics import CameraModel
from colourgym.render import PatchSampler
from colourgym.render._patch import _statistics
from colourgym.scene import list_scenarios, make_scenario, scenario_regimes
from colourgym.utils import ColourGymError

# The sampler models the renderer's shading terms but not cast shadows, occlusion by other
# objects or highlights: each object is rendered alone, and highlights (glare) get a looser
# bound. Stated tolerances, CIEDE2000 between the mean colours of the same object over the
# objects of SEEDS scenes per regime: the median, the 95th percentile and the worst. Measured
# over 20 seeds per scenario and regime: medians 0.0-2.1 (2.5 with glare), 95th percentiles at
# most 6.4, the worst 9.4 (12.6 with glare, a highlight on a face seen at a grazing angle).
SEEDS = 10
MEDIAN_DE00, P95_DE00, MAX_DE00 = 2.5, 7.0, 12.0
MEDIAN_DE00_GLARE, P95_DE00_GLARE, MAX_DE00_GLARE = 4.0, 7.0, 16.0


def _lab(rgb):
    return colour.XYZ_to_Lab(colour.sRGB_to_XYZ(np.clip(np.asarray(rgb) / 255.0, 0, 1)))


# The colours are compared at one exposure, the incident meter's, which both take from the
# scene's light: the frame meter's exposure from the sampler's frame statistics against the
# image's has its own bounds (tests/render/test_metering.py), and its colours under it are
# compared in tests/render/test_camera_modes.py.
INCIDENT = CameraModel(exposure_mode="auto")


@pytest.fixture(scope="module")
def sampler():
    return PatchSampler(INCIDENT)


@pytest.fixture(scope="module")
def renderer():
    from colourgym.render import PyrenderRenderer

    with PyrenderRenderer(camera=INCIDENT) as r:
        yield r


@pytest.mark.slow
@pytest.mark.parametrize("name", list_scenarios())
def test_patch_mean_matches_the_image_in_every_scenario_and_regime(renderer, sampler, name):
    for regime in scenario_regimes(name):
        scenario = make_scenario(name, regime=regime)
        des = []
        for s in range(SEEDS):
            scene = scenario.sample(np.random.default_rng(s))
            for obj in scene.objects:
                alone = dataclasses.replace(
                    scene, objects=(dataclasses.replace(obj, index=0),), props=()
                )
                frame = renderer.render(alone)
                if frame.visible_pixels()[0] < 40:
                    continue
                image_mean = mean_rgb(frame.image, frame.named_masks[0])
                patch_mean = sampler.observe(alone).mean[0]
                des.append(float(colour.delta_E(_lab(image_mean), _lab(patch_mean),
                                                method="CIE 2000")))  # fmt: skip
        assert des, f"no visible object in {name}/{regime}"
        glare = regime == "glare"
        median, p95, worst = (
            (MEDIAN_DE00_GLARE, P95_DE00_GLARE, MAX_DE00_GLARE)
            if glare
            else (MEDIAN_DE00, P95_DE00, MAX_DE00)
        )
        assert np.median(des) <= median, (name, regime, np.median(des))
        assert np.quantile(des, 0.95) <= p95, (name, regime, np.quantile(des, 0.95))
        assert max(des) <= worst, (name, regime, des)


def test_many_scenes_at_once_equal_one_at_a_time(sampler, totems):
    scenes = [totems.sample(np.random.default_rng(s)) for s in range(4)]
    together = sampler.observe_many(scenes)
    for scene, obs in zip(scenes, together, strict=True):
        alone = sampler.observe(scene)
        np.testing.assert_allclose(obs.mean, alone.mean, equal_nan=True)
        np.testing.assert_array_equal(obs.visible, alone.visible)


def test_noise_is_seeded(sampler, totems):
    scene = totems.sample(np.random.default_rng(1))
    a = sampler.observe(scene, np.random.default_rng(5)).samples
    b = sampler.observe(scene, np.random.default_rng(5)).samples
    c = sampler.observe(scene).samples
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(np.nan_to_num(a), np.nan_to_num(c))


def test_objects_behind_the_camera_are_not_visible(sampler, totems):
    scene = totems.sample(np.random.default_rng(2))
    behind = dataclasses.replace(
        scene,
        objects=tuple(
            dataclasses.replace(o, position=(0.0, -5.0, 0.0)) for o in scene.objects
        ),  # fmt: skip
    )
    obs = sampler.observe(behind)
    assert not obs.visible.any() and np.isnan(obs.mean).all()


def test_statistics_on_known_samples():
    samples = np.array([[[10.0, 10, 10], [20, 20, 20], [30, 30, 30], [250, 250, 250]]])
    weights = np.array([[1.0, 1.0, 1.0, 1.0]])
    obs = _statistics(samples, weights)
    np.testing.assert_allclose(obs.mean[0], [77.5] * 3)
    np.testing.assert_allclose(obs.median[0], [20.0] * 3)
    # The trimmed mean drops the darkest and the brightest 10 % of the weight: 10 and 250
    # each carry 25 %, of which 15 % stays: (10*.15 + 20*.25 + 30*.25 + 250*.15) / 0.8.
    np.testing.assert_allclose(obs.trimmed_mean[0], [64.375] * 3)


def test_refuses_bad_point_counts():
    # Grey world is computed from the frame's statistics now (tests/render/test_camera_modes.py).
    PatchSampler(CameraModel(white_balance="grey-world"))
    with pytest.raises(ColourGymError, match="n_points"):
        PatchSampler(n_points=2)


@pytest.mark.parametrize("name", ["totems", "dock", "buoys", "webcam"])
def test_pixel_estimate_is_close_to_the_mask_size(renderer, sampler, name):
    ratios = []
    for s in range(3):
        scene = make_scenario(name).sample(np.random.default_rng(s))
        for obj in scene.objects:
            alone = dataclasses.replace(scene, objects=(dataclasses.replace(obj, index=0),),
                                        props=())  # fmt: skip
            frame = renderer.render(alone)
            if frame.visible_pixels()[0] > 20:
                ratios.append(sampler.observe(alone).pixels[0] / frame.visible_pixels()[0])
    assert 0.75 < np.median(ratios) < 1.25, ratios


def test_camera_rotations_match_look_at():
    from colourgym.render._geometry import look_at
    from colourgym.render._patch import _camera_rotations

    rng = np.random.default_rng(3)
    pos, target = rng.normal(size=(6, 3)), rng.normal(size=(6, 3)) + (0.0, 5.0, 0.0)
    want = np.stack([look_at(p, t)[:3, :3] for p, t in zip(pos, target, strict=True)])
    np.testing.assert_allclose(_camera_rotations(pos, target), want, atol=1e-12)


@pytest.mark.parametrize("shape", ["box", "cone", "cylinder", "sphere", "triangle"])
def test_unit_samples_cover_the_surface_by_area(shape):
    from colourgym.render._geometry import unit_mesh
    from colourgym.render._patch import unit_samples

    mesh = unit_mesh(shape)
    points, normals = unit_samples(shape, 32)
    assert points.shape == normals.shape == (32, 3)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)
    # Every point lies on a face: in its plane and within its triangle.
    tri = mesh.triangles  # (faces, 3, 3)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    v0, v1 = b - a, c - a
    rel = points[:, None, :] - a[None]
    plane = np.abs((rel * mesh.face_normals[None]).sum(-1))
    d00, d01, d11 = (v0 * v0).sum(-1), (v0 * v1).sum(-1), (v1 * v1).sum(-1)
    d20, d21 = (rel * v0).sum(-1), (rel * v1).sum(-1)
    den = d00 * d11 - d01 * d01
    v, w = (d11 * d20 - d01 * d21) / den, (d00 * d21 - d01 * d20) / den
    on = (plane < 1e-9) & (v >= -1e-9) & (w >= -1e-9) & (v + w <= 1 + 1e-9)
    assert on.any(axis=1).all()
    # Points facing up, down and sideways in proportion to those faces' areas (within 2 of
    # the 32 points), and spread all around the axis: no quadrant is left empty.
    up = mesh.face_normals[:, 2]
    for sel_faces, sel_points in ((up > 0.5, normals[:, 2] > 0.5),
                                  (up < -0.5, normals[:, 2] < -0.5)):  # fmt: skip
        share = mesh.area_faces[sel_faces].sum() / mesh.area
        assert abs(sel_points.sum() - 32 * share) <= 2, (shape, share, sel_points.sum())
    side = np.abs(normals[:, 2]) < 0.5
    if side.sum() >= 8:
        angle = np.arctan2(points[side, 1], points[side, 0])
        assert len(np.unique(np.floor((angle + np.pi) / (np.pi / 2)))) == 4


def test_each_scene_may_draw_its_noise_from_its_own_generator(sampler, totems):
    rows = [np.random.default_rng(s).random(totems.draws_per_scene) for s in range(4)]
    batch = totems.from_draws(np.stack(rows))
    together = sampler.observe_batch(batch, [np.random.default_rng(50 + s) for s in range(4)])
    for s in range(4):
        one = totems.from_draws(rows[s][None])
        alone = sampler.observe_batch(one, np.random.default_rng(50 + s))
        np.testing.assert_array_equal(together[s].mean, alone[0].mean)
    # One generator for the whole batch is another draw: the noise differs.
    shared = sampler.observe_batch(batch, np.random.default_rng(50))
    assert not np.array_equal(np.nan_to_num(shared[1].mean), np.nan_to_num(together[1].mean))
    with pytest.raises(ColourGymError, match="one noise generator per scene: 4 scenes, 3"):
        sampler.observe_batch(batch, [np.random.default_rng(0)] * 3)


@pytest.mark.parametrize("exposure_mode", [None, "auto"])
def test_thumbnails_change_no_observation(exposure_mode):
    """Drawing the thumbnail (the frame's statistics with it) leaves every object's colour."""
    from colourgym.scene._batch import SceneBatch
    from colourgym.utils import spawn_streams

    camera = CameraModel(exposure_mode=exposure_mode)
    sc = make_scenario("buoys", regime="sunset")
    batch = SceneBatch.from_scenes([sc.sample(spawn_streams(s).scene) for s in range(4)])
    plain = PatchSampler(camera).observe_batch(batch, np.random.default_rng(1))
    drawn = PatchSampler(camera, thumbnails=True).observe_batch(batch, np.random.default_rng(1))
    for a, b in zip(plain, drawn, strict=True):
        np.testing.assert_array_equal(a.mean, b.mean)
        assert a.thumbnail is None and b.thumbnail.dtype == np.uint8


def test_the_thumbnail_shows_the_frame_s_sky_water_and_objects(renderer):
    """The sampler's thumbnail against the rendered frame's own pixels at the same places.

    Through this module's camera (the incident meter), the renderer's.
    """
    from colourgym.scene._batch import SceneBatch
    from colourgym.utils import spawn_streams
    from colourgym.utils._thumbnail import thumb_stride

    sc = make_scenario("totems", regime="noon")
    scenes = [sc.sample(spawn_streams(s).scene) for s in range(4)]
    thumbs = PatchSampler(INCIDENT, thumbnails=True).observe_batch(SceneBatch.from_scenes(scenes))
    for scene, obs in zip(scenes, thumbs, strict=True):
        frame = renderer.render(scene, spawn_streams(0).render)
        step = thumb_stride(frame.image.shape[1])
        seen = frame.image[::step, ::step]
        assert obs.thumbnail.shape == seen.shape
        # The named parts cover about the same thumbnail pixels in both.
        named = frame.named_masks.any(axis=0)[::step, ::step]
        diff = np.abs(obs.thumbnail.astype(int) - seen.astype(int)).sum(axis=2)
        # Sky and water (no part there) within a few codes a channel, as the frame's sensor
        # noise and glitter allow (the thumbnail has neither).
        assert np.median(diff[~named]) < 24, np.median(diff[~named])
        # Over the parts, many thumbnail pixels show the part's colour (the points' discs
        # leave some of the background, and take no cast shadow): at least 0.47 of them in
        # these scenes, 0.14 where the points were drawn mirrored.
        assert np.mean(diff[named] < 40) > 0.35, np.mean(diff[named] < 40)
