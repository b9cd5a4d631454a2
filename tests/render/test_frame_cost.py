"""The frame's cheaper paths give what the plain computations they replace give, to the bit."""

import itertools
import math

import numpy as np
import pytest

from colourgym.optics import CameraModel
from colourgym.optics._camera import CameraPipeline, _column_means
from colourgym.render._geometry import scene_parts
from colourgym.scene import make_scenario
from colourgym.utils._errors import ColourGymError

STATISTICS = ("mean", "centre", "minkowski", "bright", "log_mean", "highlight")


@pytest.mark.parametrize("n", [1, 2, 7, 1000, 19200, 76800])
def test_column_means_are_numpys_to_the_bit(n):
    values = np.random.default_rng(n).random((n, 3)) * 10.0 ** np.linspace(-4, 3, n)[:, None]
    assert np.array_equal(_column_means(values), values.mean(axis=0))
    assert _column_means(values[:, 1:2])[0] == values.mean(axis=0)[1]


def test_frame_means_of_some_keys_are_those_of_all():
    pipe = CameraPipeline()
    raw = np.random.default_rng(0).gamma(0.5, 0.3, (60, 80, 3))
    everything = pipe.frame_means(raw)
    assert tuple(everything) == STATISTICS
    for k in (1, 2):
        for keys in itertools.combinations(STATISTICS, k):
            some = pipe.frame_means(raw, keys)
            assert tuple(some) == keys
            for key in keys:
                assert np.array_equal(some[key], everything[key]), key


@pytest.mark.parametrize(
    ("white_balance", "exposure_mode", "indoors", "keys"),
    [
        ("daylight", None, False, ("log_mean", "highlight")),
        ("daylight", None, True, ()),
        ("scene", "fixed", False, ()),
        ("grey-world", "average", False, ("mean",)),
        ("shades-of-grey", "centre-weighted", False, ("centre", "minkowski")),
        ("white-patch", "matrix", True, ("log_mean", "highlight", "bright")),
        ("grey-world", "auto", False, ("mean",)),
    ],
)
def test_frame_statistics_are_what_the_camera_reads(white_balance, exposure_mode, indoors, keys):
    pipe = CameraPipeline(CameraModel(white_balance=white_balance, exposure_mode=exposure_mode))
    assert pipe.frame_statistics(indoors) == keys
    raw = np.random.default_rng(1).gamma(0.5, 0.3, (30, 40, 3))
    means, everything = pipe.frame_means(raw, keys), pipe.frame_means(raw)
    if pipe.metered(indoors):
        mode = pipe.exposure_mode_for(indoors)
        assert pipe.frame_exposure(means, mode) == pipe.frame_exposure(everything, mode)
    if pipe.frame_white_balance:
        assert np.array_equal(pipe.frame_gains(means), pipe.frame_gains(everything))


def _lone_scene(regime="glare"):
    return make_scenario("totems", regime=regime).sample(np.random.default_rng(3))


def test_the_frames_read_back_is_pyrenders(renderer):
    """The colour and depth the frame's passes read back are those pyrender reads."""
    import pyrender

    flags = pyrender.RenderFlags
    scene = _lone_scene()
    renderer.render(scene)  # the context open
    prs, seg_map, *_ = renderer._build(scene)
    gl = renderer._renderer
    for pass_flags, seg in ((flags.SHADOWS_DIRECTIONAL, None), (flags.SEG | flags.RGBA, seg_map)):
        colour, depth = gl.render(prs, flags=pass_flags, seg_node_map=seg)
        both = renderer._gl_pass(prs, pass_flags, seg)
        alone = renderer._gl_pass(prs, pass_flags, seg, depth=False)
        assert np.array_equal(both[0], colour) and np.array_equal(alone, colour)
        assert both[1].dtype == depth.dtype and np.array_equal(both[1], depth)
        assert (depth > 0).any()


def test_a_pass_that_keeps_the_shadow_map_shades_as_one_that_draws_it(renderer):
    import pyrender

    scene = _lone_scene()
    renderer.render(scene)
    prs, _, light_node, glossy = renderer._build(scene)
    sun = next(light for light in scene.lights if light.kind == "sun")
    from colourgym.render._pyrender import _light_pose

    prs.set_pose(light_node, _light_pose(sun.direction))
    shadows = pyrender.RenderFlags.SHADOWS_DIRECTIONAL
    drawn = renderer._gl_pass(prs, shadows, depth=False)
    kept = renderer._gl_pass(prs, shadows, depth=False, shadows=False)
    assert np.array_equal(drawn, kept)
    assert (drawn[..., 0] > 0).any()


@pytest.mark.parametrize("regime", ["noon", "glare", "fog"])
def test_masks_and_heights_at_the_covered_pixels_are_the_whole_frames(renderer, regime):
    """The masks set at the parts' pixels are the codes' owners; heights as over the frame."""
    scene = _lone_scene(regime)
    passes = renderer._passes(scene)
    code, depth = passes[4], passes[5]
    _, masks, named, _ = renderer._compose(scene, passes)
    owner = np.full(1 + max(c for c, *_ in scene_parts(scene)), -1)
    is_named = np.zeros(len(owner), dtype=bool)
    for c, _, _, k, name in scene_parts(scene):
        owner[c], is_named[c] = k, name
    expected = owner[code][None] == np.arange(len(scene.objects))[:, None, None]
    assert masks.any() and np.array_equal(masks, expected)
    assert np.array_equal(named, expected & is_named[code][None])

    cam = scene.camera
    rays = renderer._camera_rays(cam)
    along = np.clip(rays @ renderer._forward(cam), 1e-6, None)
    whole = cam.position[2] + rays[..., 2] * (depth / along)
    drawn = np.flatnonzero(code)
    assert np.array_equal(renderer._height_of(cam, depth, drawn), whole.ravel()[drawn])


@pytest.mark.parametrize("jpeg_quality", [None, 80])
@pytest.mark.parametrize("shape", [(480, 640), (37, 700), (5, 3)])
def test_a_frame_developed_a_band_at_a_time_is_the_whole_frames(shape, jpeg_quality):
    """:meth:`CameraPipeline.frame8` gives the whole frame's steps, noise and all, to the bit."""
    pipe = CameraPipeline(CameraModel(jpeg_quality=jpeg_quality))
    raw = np.random.default_rng(2).gamma(0.5, 0.4, (*shape, 3))
    gains = np.array([1.7, 1.0, 1.3])
    for rng in (None, 7):
        noise = None if rng is None else np.random.default_rng(rng)
        whole = raw * 0.61
        if noise is not None:
            whole = pipe.add_noise(whole, noise)
        whole = pipe.jpeg(pipe.to_srgb8(whole, gains))
        noise = None if rng is None else np.random.default_rng(rng)
        assert np.array_equal(pipe.frame8(raw, 0.61, gains, noise), whole)


@pytest.mark.parametrize("jpeg_quality", [None, 80])
@pytest.mark.parametrize("shape", [(480, 640), (37, 700), (5, 3)])
def test_a_frame_from_normals_drawn_before_in_two_threads_is_the_one_drawn_in_place(
    shape, jpeg_quality
):
    """The noise's normals drawn ahead (all at once), the bands shared with a thread pool:
    the frame of the draws made band by band, to the bit; without noise too."""
    from concurrent.futures import ThreadPoolExecutor

    pipe = CameraPipeline(CameraModel(jpeg_quality=jpeg_quality))
    raw = np.random.default_rng(3).gamma(0.5, 0.4, (*shape, 3))
    gains = np.array([1.2, 1.0, 1.9])
    in_place = pipe.frame8(raw, 0.7, gains, np.random.default_rng(11))
    quiet = pipe.frame8(raw, 0.7, gains)
    with ThreadPoolExecutor(1) as pool:
        for executor in (None, pool):
            normals = np.random.default_rng(11).standard_normal(raw.shape)
            ahead = pipe.frame8(raw, 0.7, gains, normals=normals, executor=executor)
            assert np.array_equal(ahead, in_place)
            assert np.array_equal(pipe.frame8(raw, 0.7, gains, executor=executor), quiet)
    assert not np.array_equal(in_place, quiet)
    with pytest.raises(ValueError, match="normals of shape"):
        pipe.frame8(raw, 0.7, gains, normals=np.zeros((2, 2, 3)))
    with pytest.raises(ValueError, match="not both"):
        pipe.frame8(raw, 0.7, gains, np.random.default_rng(1), normals=np.zeros(raw.shape))


def test_a_large_frame_on_two_threads_is_the_one_threads_frame(monkeypatch):
    """From THREADED_PIXELS up the noise is drawn beside the compositing and the camera's
    bands shared: the same frame, in a room too, and the render stream left where one thread
    leaves it; a scene of another size is refused before anything is drawn from it."""
    import colourgym.render._pyrender as module
    from colourgym.render import PyrenderRenderer

    scenes = [make_scenario(name, regime=regime, width=320, height=240)
              .sample(np.random.default_rng(seed))
              for seed, (name, regime) in enumerate(
                  [("totems", "noon"), ("buoys", "sunset"), ("dock", "overcast"),
                   ("webcam", "indoor")])]  # fmt: skip
    small = make_scenario("totems", width=160, height=120).sample(np.random.default_rng(0))

    def frames(threads=None):
        rng = np.random.default_rng(5)
        with PyrenderRenderer(320, 240, threads=threads) as r:
            out = [r.render(scene, rng).image for scene in scenes]
            out.append(r.render(scenes[0]).image)  # no noise
            out.append(r.render_with_light(scenes[1], rng)[0].image)
            threaded = r._pool is not None
            state = rng.bit_generator.state
            with pytest.raises(ColourGymError, match="renderer is 320x240"):
                r.render(small, rng)
            assert rng.bit_generator.state == state
        return out, rng.random(), threaded

    two, after_two, threaded = frames()
    asked, after_asked, single_asked = frames(threads=1)
    monkeypatch.setattr(module, "THREADED_PIXELS", 10**9)
    one, after_one, single = frames()
    assert threaded and not single and not single_asked
    assert after_two == after_one == after_asked
    for a, b, c in zip(two, one, asked, strict=True):
        assert np.array_equal(a, b) and np.array_equal(a, c)
    for bad in (0, 3, 1.5, True, "2"):
        with pytest.raises(ValueError, match="threads must be 1, 2 or None"):
            PyrenderRenderer(320, 240, threads=bad)


def test_the_meters_frame_takes_away_what_each_pixel_was_given():
    """:meth:`Unmetered.removed_from` is the pixel-by-pixel subtraction, fog and all."""
    from colourgym.render._background import Unmetered
    from colourgym.utils._channels import by_channel

    rng = np.random.default_rng(4)
    h, w, top = 30, 40, 12
    raw = rng.random((h, w, 3))
    where = rng.random((h - top, w)) < 0.6
    change = rng.standard_normal((h - top, w))
    sun = np.array([1.3, 1.0, 0.7])
    index = np.array([3, 17, 45, 200])  # the disc's pixels, above the glint's rows
    value = rng.random((4, 3))
    unmetered = Unmetered(top, where, change, sun, index, value)
    assert unmetered.any() and not Unmetered.none(w).any()
    for transmission in (None, rng.random((h, w))):
        expected = raw.copy().reshape(-1, 3)
        pixels = np.flatnonzero(where) + top * w
        excess = by_channel(change.reshape(-1)[pixels - top * w][:, None], sun)
        lit = value
        if transmission is not None:
            excess = excess * transmission.reshape(-1)[pixels][:, None]
            lit = value * transmission.reshape(-1)[index][:, None]
        expected[pixels] -= excess
        expected[index] -= lit
        got = unmetered.removed_from(raw, transmission)
        assert np.array_equal(got, expected.reshape(h, w, 3))
    assert np.array_equal(raw, np.random.default_rng(4).random((h, w, 3)))  # raw untouched


def test_the_normals_tables_are_the_decoded_normals():
    from colourgym.render._pyrender import (
        _code_index,
        _normals_of_codes,
        _sh_of_codes,
        _unit_normals,
    )
    from colourgym.scene._skydome import sh_basis

    codes = np.random.default_rng(5).integers(0, 256, (20, 30, 2)).astype(np.uint8)
    at = np.array([0, 7, 123, 599])
    index = _code_index(codes, at)
    decoded = _unit_normals(codes.reshape(-1, 2)[at])
    assert np.array_equal(_normals_of_codes()[index], decoded)
    assert np.array_equal(_sh_of_codes()[index], sh_basis(decoded))


def test_the_frames_grid_of_rays_is_kept_per_camera_and_read_only():
    from colourgym.render._background import _frame_grid, _node_rays, _stride

    camera = _lone_scene().camera
    nodes, centres = _frame_grid(camera)
    assert _frame_grid(camera)[0] is nodes
    assert not nodes.flags.writeable and not centres.flags.writeable
    k = _stride(camera)
    ys, xs = np.arange(-(-camera.height // k) + 1) * k, np.arange(-(-camera.width // k) + 1) * k
    assert np.array_equal(nodes, _node_rays(camera, ys, xs).reshape(-1, 3))
    assert np.array_equal(centres, _node_rays(camera, ys[:-1] + k // 2, xs[:-1] + k // 2)
                          .reshape(-1, 3))  # fmt: skip


def test_passes_drawn_and_read_about_the_parts_are_the_whole_frames(renderer, monkeypatch):
    """Only the rectangles about the parts cleared, drawn and read, each pass drawn into
    framebuffers of its own and read after the last: what the whole frames drawn and read one
    by one give, scene after scene (the shadow map cleared where the last scene drew), with
    plain pyrender passes between."""
    import pyrender

    from colourgym.render import PyrenderRenderer

    kinds = itertools.product(("dock", "totems", "buoys"), ("noon", "sunset", "glare", "overcast"))
    scenes = [make_scenario(name, regime=regime).sample(np.random.default_rng(seed))
              for seed, (name, regime) in enumerate(kinds)]  # fmt: skip
    shadows = pyrender.RenderFlags.SHADOWS_DIRECTIONAL

    def passes_of(r):
        out = []
        for i, scene in enumerate(scenes):
            out.append(r._passes(scene))
            if i % 3 == 1:  # a plain pass draws the shadow map anywhere
                r._renderer.render(r._build(scene)[0], flags=shadows)
        return out

    boxed = passes_of(renderer)
    build = PyrenderRenderer._build

    def build_whole(self, scene):
        out = build(self, scene)
        self._points = None  # no rectangle: every pass clears, draws and reads its whole frame
        return out

    monkeypatch.setattr(PyrenderRenderer, "_build", build_whole)
    monkeypatch.setattr(PyrenderRenderer, "_pipelined", False)
    whole = passes_of(renderer)
    for a, b in zip(boxed, whole, strict=True):
        for x, y in zip(a, b, strict=True):
            for u, v in zip(*((x, y) if isinstance(x, tuple) else ((x,), (y,))), strict=True):
                assert (u is None) == (v is None)
                if u is not None:
                    assert u.dtype == v.dtype and np.array_equal(u, v)


@pytest.mark.parametrize("kind", ["spread", "ties", "equal", "nan", "inf", "small"])
def test_the_largest_values_are_partitions(kind):
    """:func:`top_mean`'s ``k`` largest, found above a sampled level, are partition's."""
    from colourgym.optics._camera import _largest, top_mean

    rng = np.random.default_rng(len(kind))
    n = 4000 if kind == "small" else 307200
    values = rng.gamma(0.5, 1.0, n)
    if kind == "ties":
        values = np.round(values * 4.0) / 4.0
    elif kind == "equal":
        values[:] = 0.7
    elif kind == "nan":
        values[rng.random(n) < 0.001] = np.nan
    elif kind == "inf":
        values[rng.random(n) < 0.3] = -np.inf
    for k in sorted({1, min(3072, n), min(19200, n), n // 16, n // 15}):
        expected = np.sort(np.partition(values, n - k)[n - k :])
        assert np.array_equal(np.sort(_largest(values, k)), expected, equal_nan=True)
    for share in (0.01, 0.001, 0.5):
        top = np.sort(np.partition(values, n - math.ceil(share * n))[n - math.ceil(share * n) :])
        taken = np.diff(np.minimum(np.cumsum(np.ones(len(top))), share * n), prepend=0.0)
        plain = (taken * top[::-1]).sum() / (share * n)
        got = top_mean(values, share)
        assert got == plain or (np.isnan(got) and np.isnan(plain))


def test_the_highlight_a_band_at_a_time_is_the_whole_frames():
    """Band by band, and with half the bands on a thread pool's thread: the whole frame's."""
    from concurrent.futures import ThreadPoolExecutor

    pipe = CameraPipeline()
    m = pipe._highlight_map
    with ThreadPoolExecutor(1) as pool:
        for shape in ((480, 640, 3), (40000, 3), (7, 3), (2, 5, 7, 3)):
            raw = np.random.default_rng(6).gamma(0.5, 0.4, shape)
            r, g, b = raw[..., 0], raw[..., 1], raw[..., 2]
            plain = r * m[0, 0] + g * m[1, 0] + b * m[2, 0]
            for c in (1, 2):
                plain = np.maximum(plain, r * m[0, c] + g * m[1, c] + b * m[2, c])
            assert np.array_equal(pipe.highlight(raw), plain)
            assert np.array_equal(pipe.highlight(raw, pool), plain)


@pytest.mark.parametrize("dark", [None, 0.5, 1.0, 2.0, 0.0])
def test_the_log_mean_without_the_sum_for_its_floor_is_the_summed_ones(dark):
    """Where every pixel is above the matrix meter's floor, its log mean is the floor's."""
    from colourgym.optics._camera import METER_FLOOR, _above_floor

    pipe = CameraPipeline()
    raw = np.random.default_rng(7).gamma(2.0, 0.4, (120, 160, 3)) + 0.05
    flat = raw.reshape(-1, 3)
    for _ in range(0 if dark is None else 4):  # a pixel at (a share of) the floor
        flat[17, 1] = float(np.cumsum(flat[:, 1])[-1] / len(flat)) * METER_FLOOR * dark
    green = flat[:, 1].copy()
    floor = max(float(_column_means(green[:, None])[0]) * METER_FLOOR, 1e-30)
    assert _above_floor(green) == (dark is None or dark > 1.0 + 1e-5)
    expected = float(np.exp(np.log(np.maximum(green, floor)).mean()))
    assert pipe.frame_means(raw, ("log_mean",))["log_mean"] == expected
