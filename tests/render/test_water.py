"""The water's surface in pyrender frames: the waterline and the parts' reflections.

The expectations come from geometry computed here, independently of the renderer: rays cast
from the camera (:func:`camera_rays`) against boxes in closed form, mirrored in z = 0.
"""

import dataclasses
import math

import numpy as np
import pytest

from colourgym.optics import CameraModel
from colourgym.render import PatchSampler, PyrenderRenderer, camera_rays
from colourgym.scene import make_scenario
from colourgym.scene._scene import CameraPose, Part, SceneObject

#: A camera whose exposure and white balance do not depend on what the frame holds, so that
#: two frames of one scene with and without an object differ only where the object acts.
STILL = CameraModel(white_balance="daylight", exposure_mode="fixed", read_noise=0, shot_noise=0)
CALM = 1e-6
ROUGH = 0.0286  # Cox and Munk's slopes at 5 m/s, the regimes' wind


@pytest.fixture(scope="module")
def still():
    with PyrenderRenderer(160, 120, camera=STILL) as r:
        yield r


@pytest.fixture(scope="module")
def sea():
    """A noon scene at sea, its objects removed, the sun behind the camera."""
    scene = make_scenario("totems", regime="noon").sample(np.random.default_rng(3))
    return dataclasses.replace(scene, objects=(), props=())


def _paint(name: str):
    from colourgym.scene import make_scenario

    for seed in range(40):
        scene = make_scenario("totems").sample(np.random.default_rng(seed))
        for obj in scene.objects:
            if obj.named_part.surface.name.endswith(name):
                return obj.named_part.surface
    raise AssertionError(f"no {name} paint in 40 totems scenes")


def _box_scene(sea, *, bottom, top, y=6.0, mss=CALM, camera=None, half=0.5):
    """``sea`` with one red box, ``half`` wide each way, from z = ``bottom`` to ``top``."""
    part = Part("box", (2 * half, 2 * half, top - bottom), (0.0, 0.0, (top + bottom) / 2),
                _paint("red"), named=True)  # fmt: skip
    box = SceneObject(index=0, kind="box", position=(0.0, y, 0.0), yaw=0.0, parts=(part,))
    changes = {"objects": (box,), "wave_slope_variance": mss}
    if camera is not None:
        changes["camera"] = camera
    return dataclasses.replace(sea, **changes)


def _hit_box(origin, rays, lo, hi):
    """Distance along each ray from ``origin`` (``(..., 3)``) to the box lo-hi; inf: none."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (np.asarray(lo) - origin) / rays
        t2 = (np.asarray(hi) - origin) / rays
    near = np.nanmax(np.minimum(t1, t2), axis=-1)
    far = np.nanmin(np.maximum(t1, t2), axis=-1)
    return np.where((far >= near) & (far > 0), np.maximum(near, 0.0), np.inf)


def _box_bounds(scene):
    obj = scene.objects[0]
    part = obj.parts[0]
    centre = np.asarray(obj.position) + np.asarray(part.offset)
    return centre - np.asarray(part.size) / 2, centre + np.asarray(part.size) / 2


def _mirror_hits(scene, lo, hi):
    """Which pixels' rays meet the water and then, reflected, the box; and where the water is."""
    rays = camera_rays(scene.camera)
    cam = np.asarray(scene.camera.position)
    down = rays[..., 2] < 0
    t = np.where(down, cam[2] / np.where(down, -rays[..., 2], 1.0), np.inf)
    water = cam + rays * np.where(down, t, 0.0)[..., None]
    up = rays * (1.0, 1.0, -1.0)
    hits = down & np.isfinite(_hit_box(water, up, lo, hi))
    direct = np.isfinite(_hit_box(cam, rays, lo, hi))
    return hits & ~direct, down & ~direct


def test_no_paint_below_the_waterline_and_masks_only_above_it(still, sea):
    """A box from z = -0.4 to 0.6 shows no paint where its faces lie under the water."""
    scene = _box_scene(sea, bottom=-0.4, top=0.6)
    frame = still.render(scene)
    rays = camera_rays(scene.camera)
    cam = np.asarray(scene.camera.position)
    lo, hi = _box_bounds(scene)
    t = _hit_box(cam, rays, lo, hi)
    z = cam[2] + rays[..., 2] * np.where(np.isfinite(t), t, 0.0)
    above = np.isfinite(t) & (z > 0.01)
    under = np.isfinite(t) & (z < -0.01)
    assert under.sum() > 40 and above.sum() > 100
    mask = frame.masks[0]
    assert not (mask & under).any()
    assert mask[above].all()
    # Where the box lies under the water the pixel is the water's: no red paint there.
    paint = frame.image[above].astype(float).mean(axis=0)
    below = frame.image[under].astype(float).mean(axis=0)
    assert paint[0] > paint[1] + 20
    assert below[0] < paint[0] - 40, (below, paint)
    # The box that straddles the water draws as the box cut at the waterline.
    cut = still.render(_box_scene(sea, bottom=0.0, top=0.6))
    assert (cut.masks[0] != mask).sum() <= 2 * mask.shape[1] // 20
    differ = np.abs(cut.image.astype(int) - frame.image.astype(int)).max(axis=2) > 3
    assert differ.mean() < 0.01


def _reflection(still, scene, lo, hi):
    """The raw signal the box adds to its mirror pixels, and those pixels and the water."""
    with_box = still.raw(scene)[0]
    without = still.raw(dataclasses.replace(scene, objects=()))[0]
    hits, water = _mirror_hits(scene, lo, hi)
    return with_box - without, hits, water


def test_calm_water_mirrors_the_red_box_and_reflects_only_the_sky_beside_it(still, sea):
    scene = _box_scene(sea, bottom=0.0, top=0.8)
    lo, hi = _box_bounds(scene)
    change, hits, water = _reflection(still, scene, lo, hi)
    assert hits.sum() > 60
    image = still.render(scene).image.astype(float)
    rows = np.flatnonzero(hits.any(axis=1))
    beside = water & ~hits
    beside[:, 60:100] = False  # away from the box's columns
    beside[~np.isin(np.arange(len(beside)), rows)] = False
    mirror, sky = image[hits].mean(axis=0), image[beside].mean(axis=0)
    # The reflection is redder than the sky's reflection in the same rows.
    redness = lambda c: c[0] - (c[1] + c[2]) / 2  # noqa: E731
    assert redness(mirror) > redness(sky) + 8, (mirror, sky)
    # Only the mirror pixels change (a pixel of slack at the image's edges of the box).
    far = water & ~hits
    far &= ~np.roll(hits, 1, 0) & ~np.roll(hits, -1, 0) & ~np.roll(hits, 1, 1)
    far &= ~np.roll(hits, -1, 1)
    assert np.abs(change[far]).max() < 1e-9
    assert (change[hits][:, 0] > 0).mean() > 0.9


def _mirror_strength(still, sea, height):
    """How much of the box's own signal its reflection adds, seen from ``height`` metres."""
    camera = CameraPose((0.0, 0.0, height), (0.0, 6.0, 0.4), math.radians(60.0), 160, 120)
    scene = _box_scene(sea, bottom=0.0, top=0.8, camera=camera)
    lo, hi = _box_bounds(scene)
    change, hits, _ = _reflection(still, scene, lo, hi)
    raw, masks, _, _ = still.raw(scene)
    core = hits & np.roll(hits, 1, 0) & np.roll(hits, -1, 0)
    return change[core][:, 0].mean() / raw[masks[0]][:, 0].mean(), core.sum()


def test_the_reflection_fades_with_fresnel_as_the_view_steepens(still, sea):
    from colourgym.scene._atmosphere import fresnel_water

    low, n_low = _mirror_strength(still, sea, 0.6)
    high, n_high = _mirror_strength(still, sea, 5.0)
    assert n_low > 20 and n_high > 20
    # Seen from 0.6 m the water 6 m out is viewed 6 degrees down, from 5 m some 40: Fresnel's
    # reflectance falls from 0.5 to 0.03 (less the sky that the box hides from the water).
    assert fresnel_water(math.sin(math.radians(6.0))) > 0.4
    assert low > 0.2 and high < 0.08 and low > 4 * high, (low, high)


def test_rough_water_smears_the_reflection_along_the_vertical(still, sea):
    calm = _box_scene(sea, bottom=0.0, top=0.3, mss=CALM)
    rough = _box_scene(sea, bottom=0.0, top=0.3, mss=ROUGH)
    lo, hi = _box_bounds(calm)
    spans, peaks = [], []
    for scene in (calm, rough):
        change, hits, water = _reflection(still, scene, lo, hi)
        column = np.where(water, change[..., 0], 0.0)[:, 80]
        spans.append(int((column > 0.1 * column.max()).sum()))
        peaks.append(float(column.max()))
    # The calm reflection spans the mirror image's rows (the box's 0.3 m at 6 m: some 9
    # rows); the waves' sqrt(2 mss) = 14 degrees spread it down to the frame's bottom and
    # dim it at its peak.
    assert spans[0] <= 12 and spans[1] > 2 * spans[0], spans
    assert peaks[1] < 0.5 * peaks[0], peaks
    # Nothing beyond the box: water farther out than the box never reflects it.
    change, _, _ = _reflection(still, rough, lo, hi)
    rays = camera_rays(rough.camera)
    cam = np.asarray(rough.camera.position)
    down = rays[..., 2] < 0
    reach = np.where(down, cam[2] * np.hypot(rays[..., 0], rays[..., 1]) / np.where(
        down, -rays[..., 2], 1.0), 0.0)  # fmt: skip
    beyond = down & (reach > hi[1] + 0.5) & ~still.render(rough).masks[0]
    assert np.abs(change[beyond]).max() < 1e-9


def test_frames_with_reflections_are_deterministic(still, sea):
    scene = _box_scene(sea, bottom=-0.3, top=0.8, mss=ROUGH)
    first, second = still.render(scene), still.render(scene)
    np.testing.assert_array_equal(first.image, second.image)
    np.testing.assert_array_equal(first.masks, second.masks)
    np.testing.assert_array_equal(first.depth, second.depth)


def test_sampler_sees_only_the_part_above_the_water(still, sea):
    """A box half under the water: the sampler's pixels and colour follow the mask's."""
    sampler = PatchSampler(STILL, n_points=2048)
    for bottom in (0.0, -0.5):
        scene = _box_scene(sea, bottom=bottom, top=0.5)
        frame = still.render(scene)
        obs = sampler.observe(scene)
        assert abs(obs.pixels[0] / frame.masks[0].sum() - 1) < 0.1, (bottom, obs.pixels)
        image_mean = frame.image[frame.masks[0]].astype(float).mean(axis=0)
        assert np.abs(obs.mean[0] - image_mean).max() < 6, (obs.mean[0], image_mean)


def _lekner_dorf(albedo, r_out=0.066, index=1.34):
    """Albedo under a film of water (Lekner and Dorf 1988), written out here."""
    r_in = 1.0 - (1.0 - r_out) / index**2
    return (1.0 - r_out) * (1.0 - r_in) * albedo / (1.0 - r_in * albedo)


def test_the_wet_band_above_the_waterline_is_the_paint_under_a_film(still, sea, monkeypatch):
    """A grey box's face: darker just above the water, by Lekner and Dorf's ratio."""
    from colourgym.render._water import WET_BAND
    from colourgym.scene._scene import Surface

    grey = Surface("grey", (0.8, 0.8, 0.8), np.full(81, 0.8))
    camera = CameraPose((0.0, 0.0, 0.3), (0.0, 2.0, 0.1), 0.5, 160, 120)
    part = Part("box", (1.0, 1.0, 1.0), (0.0, 0.0, 0.2), grey, named=True)
    box = SceneObject(index=0, kind="box", position=(0.0, 2.5, 0.0), yaw=0.0, parts=(part,))
    scene = dataclasses.replace(sea, objects=(box,), camera=camera, fog_density=0.0)
    raw, masks, _, _ = still.raw(scene)
    rays = camera_rays(camera)
    cam = np.asarray(camera.position)
    t = _hit_box(cam, rays, (-0.5, 2.0, -0.3), (0.5, 3.0, 0.7))
    z = cam[2] + rays[..., 2] * np.where(np.isfinite(t), t, 0.0)
    front = np.isfinite(t) & (np.abs(cam[1] + rays[..., 1] * t - 2.0) < 1e-6)
    band = front & (z > 0.005) & (z < WET_BAND - 0.005) & masks[0]
    above = front & (z > WET_BAND + 0.02) & (z < 0.2)
    assert band.sum() > 30 and above.sum() > 30
    ratio = raw[band][:, 1].mean() / raw[above][:, 1].mean()
    assert abs(ratio - _lekner_dorf(0.8) / 0.8) < 0.02, (ratio, _lekner_dorf(0.8) / 0.8)
    # The sampler's points in the band darken its mean as much as the image's pixels do.
    sampler = PatchSampler(STILL, n_points=4096)
    wet_image = still.render(scene).image[masks[0]].astype(float).mean()
    wet_points = sampler.observe(scene).mean[0].mean()
    monkeypatch.setattr("colourgym.render._water.WET_BAND", 0.0)
    monkeypatch.setattr("colourgym.render._patch.WET_BAND", 0.0)
    dry_image = still.render(scene).image[masks[0]].astype(float).mean()
    dry_points = sampler.observe(scene).mean[0].mean()
    assert dry_image - wet_image > 0.8, (dry_image, wet_image)
    assert abs((dry_points - wet_points) / (dry_image - wet_image) - 1) < 0.3, (
        dry_points - wet_points,
        dry_image - wet_image,
    )
