"""Illuminant estimation: the grey-edge framework, the learned estimator, and their errors."""

import numpy as np
import pytest

from colourgym.learners import (
    ESTIMATORS,
    LearnedIlluminant,
    estimate_light,
    estimate_lights,
    recovery_error,
    region_around,
    reproduction_error,
)
from colourgym.utils import ColourGymError


def _encode(linear):
    import colour

    return np.round(colour.cctf_encoding(np.clip(linear, 0, 1), function="sRGB") * 255).astype(
        np.uint8
    )


def _mondrian(rng, light, size=96, patch=8, bias=(1.0, 1.0, 1.0), level=0.25):
    """Flat patches of random reflectance (grey on average, times ``bias``) under ``light``."""
    n = size // patch
    refl = rng.uniform(0.05, 0.95, (n, n, 3))
    refl = refl / refl.reshape(-1, 3).mean(axis=0) * 0.5 * np.asarray(bias)
    img = np.kron(refl, np.ones((patch, patch, 1)))
    return _encode(img * level * np.asarray(light) / np.max(light) * 2)


def test_the_framework_holds_every_classical_estimator():
    assert {k: (v.order, v.p, v.sigma) for k, v in ESTIMATORS.items()} == {
        "grey-world": (0, 1.0, 0.0),
        "white-patch": (0, np.inf, 0.0),
        "shades-of-grey": (0, 6.0, 0.0),
        "general-grey-world": (0, 6.0, 2.0),
        "grey-edge": (1, 6.0, 1.0),
        "grey-edge-2": (2, 6.0, 1.0),
    }


@pytest.mark.parametrize("method", list(ESTIMATORS))
def test_each_estimator_finds_a_sunset_cast_on_a_grey_mondrian(method):
    rng = np.random.default_rng(0)
    light = np.array([1.9, 1.0, 0.5])
    est = estimate_light(_mondrian(rng, light), method)
    assert est[1] == 1.0
    # Every method points at the cast; none is 20 degrees off (the cast is 30 degrees).
    assert recovery_error(est, light) < 8.0
    assert recovery_error(est, light) < recovery_error([1, 1, 1], light) / 3


def test_grey_world_is_exact_on_a_grey_world_and_white_patch_on_a_white():
    rng = np.random.default_rng(1)
    light = np.array([0.7, 1.0, 1.4])
    assert recovery_error(estimate_light(_mondrian(rng, light), "grey-world"), light) < 1.0
    linear = rng.uniform(0.02, 0.3, (40, 40, 3)) * light / 1.4
    linear[5:9, 5:9] = 0.6 * light / 1.4  # one white patch, the brightest surface
    assert recovery_error(estimate_light(_encode(linear), "white-patch"), light) < 0.5


def test_clipped_pixels_say_nothing_about_the_light():
    from scipy.ndimage import binary_dilation

    from colourgym.learners._illuminant import GAUSSIAN_TRUNCATE

    rng = np.random.default_rng(2)
    light = np.array([1.2, 1.0, 0.8])
    frame = _mondrian(rng, light)
    blown = frame.copy()
    area = np.zeros(frame.shape[:2], bool)
    area[10:30, 40:60] = True
    blown[area] = [255, 255, 60]  # a highlight clipped in red and green
    for method, fw in ESTIMATORS.items():
        # The estimate is the one of the frame without the highlight and the pixels that
        # the highlight reaches through the smoothing and the derivatives.
        reach = 0 if fw.order == fw.sigma == 0 else int(np.ceil(GAUSSIAN_TRUNCATE * fw.sigma))
        reach += fw.order
        near = binary_dilation(area, np.ones((3, 3), bool), iterations=reach) if reach else area
        np.testing.assert_allclose(
            estimate_light(blown, method), estimate_light(frame, method, region=~near), rtol=1e-9
        )
    assert recovery_error(estimate_light(blown, "white-patch"), light) < 5.0


def test_a_region_sees_its_own_light():
    rng = np.random.default_rng(3)
    sun, shade = np.array([1.6, 1.0, 0.6]), np.array([0.7, 1.0, 1.5])
    frame = np.concatenate([_mondrian(rng, sun), _mondrian(rng, shade)], axis=1)
    left = np.zeros(frame.shape[:2], bool)
    left[:, :96] = True
    est_left = estimate_light(frame, "grey-world", region=left)
    est_right = estimate_light(frame, "grey-world", region=~left)
    assert recovery_error(est_left, sun) < 1.5 and recovery_error(est_right, shade) < 1.5
    whole = estimate_light(frame, "grey-world")
    assert recovery_error(whole, sun) > 10 and recovery_error(whole, shade) > 10
    # One object in each half: each region (its box grown by its size) stays in its half.
    masks = np.zeros((2, *frame.shape[:2]), bool)
    masks[0, 40:56, 30:46] = True
    masks[1, 40:56, 126:142] = True
    lights = estimate_lights(frame, masks, "grey-world")
    # (A 48x48 region holds 36 patches: grey world on it is off by a few degrees.)
    assert recovery_error(lights[0], sun) < 6 and recovery_error(lights[1], shade) < 6
    assert recovery_error(lights[0], shade) > 25 and recovery_error(lights[1], sun) > 25
    box = region_around(masks[0], 1.0)
    assert box.sum() == 48 * 48 and box[24:72, 14:62].all()


def test_angular_errors():
    assert recovery_error([2.0, 2.0, 2.0], [1.0, 1.0, 1.0]) == pytest.approx(0.0, abs=1e-6)
    assert recovery_error([1.0, 1e-12, 1e-12], [1.0, 1.0, 1.0]) == pytest.approx(54.7356, 1e-4)
    est, truth = np.array([1.3, 1.0, 0.6]), np.array([1.1, 1.0, 0.9])
    gains = np.array([0.5, 1.0, 3.0])  # another camera's channel scaling
    assert reproduction_error(est * gains, truth * gains) == pytest.approx(
        reproduction_error(est, truth)
    )
    assert recovery_error(est * gains, truth * gains) != pytest.approx(recovery_error(est, truth))
    rows = reproduction_error(np.stack([est, truth]), np.stack([truth, truth]))
    assert rows.shape == (2,) and rows[1] == pytest.approx(0.0, abs=1e-6)


def test_bad_input_is_refused_with_what_is_valid():
    frame = np.zeros((8, 8, 3), np.uint8) + 100
    with pytest.raises(ColourGymError, match="unknown illuminant estimator 'retinex'; valid: grey"):
        estimate_light(frame, "retinex")
    with pytest.raises(ColourGymError, match="8-bit"):
        estimate_light(frame.astype(float), "grey-world")
    with pytest.raises(ColourGymError, match=r"region shape \(4, 4\) does not match"):
        estimate_light(frame, region=np.ones((4, 4), bool))
    with pytest.raises(ColourGymError, match="positive"):
        recovery_error([1.0, 0.0, 1.0], [1.0, 1.0, 1.0])
    with pytest.raises(ColourGymError, match="at least one pixel"):
        region_around(np.zeros((8, 8), bool))


def _sea_set(rng, n):
    """Mondrians biased blue, as a frame of sea and sky is, under random daylight."""
    lights = np.stack([rng.uniform(0.5, 2.0, n), np.ones(n), rng.uniform(0.5, 2.0, n)], -1)
    frames = [_mondrian(rng, li, size=64, bias=(0.8, 1.0, 1.3)) for li in lights]
    return frames, lights


def test_learned_estimator_learns_what_grey_world_gets_wrong():
    rng = np.random.default_rng(4)
    frames, lights = _sea_set(rng, 160)
    test_frames, test_lights = _sea_set(rng, 40)
    model = LearnedIlluminant().fit(frames, lights)
    learned = reproduction_error(model.predict(test_frames), test_lights)
    grey = reproduction_error(
        np.array([estimate_light(f, "grey-world") for f in test_frames]), test_lights
    )
    assert np.median(learned) < 0.5 * np.median(grey)
    again = LearnedIlluminant().fit(frames, lights).predict(test_frames)
    np.testing.assert_array_equal(again, model.predict(test_frames))  # deterministic


def test_learned_estimator_refuses_what_it_cannot_use():
    rng = np.random.default_rng(5)
    frames, lights = _sea_set(rng, 6)
    with pytest.raises(ColourGymError, match="pass one region per image"):
        LearnedIlluminant(regions=True).fit(frames, lights)
    with pytest.raises(ColourGymError, match="takes no regions"):
        LearnedIlluminant().fit(frames, lights, regions=[np.ones((64, 64), bool)] * 6)
    model = LearnedIlluminant().fit(frames, lights)
    with pytest.raises(ColourGymError, match="statistics have 3 columns"):
        model.predict_statistics(np.zeros((1, 3)))
    regions = [np.ones((64, 64), bool)] * 6
    objects = LearnedIlluminant(regions=True).fit(frames, lights, regions=regions)
    assert objects.predict(frames[:2], regions=regions[:2]).shape == (2, 3)


@pytest.mark.parametrize("n", [1, 2, 7, 4800])
def test_the_statistics_percentiles_are_numpys(n):
    from colourgym.learners._illuminant import _percentiles

    values = np.random.default_rng(n).normal(size=(2, n))
    np.testing.assert_allclose(
        _percentiles(values, [5.0, 50.0, 95.0]), np.percentile(values, [5.0, 50.0, 95.0], axis=1)
    )
    np.testing.assert_allclose(_percentiles(values[0], [99.0]), np.percentile(values[0], [99.0]))


def _two_halves(top, bottom, size=(48, 81)):
    """A frame of one linear colour above the middle row and another below."""
    h, w = size
    linear = np.empty((h, w, 3))
    linear[: h // 2], linear[h // 2 :] = top, bottom
    return _encode(linear)


def test_the_band_statistics_see_the_sky_above_and_the_water_below():
    from colourgym.learners._illuminant import (
        N_BANDS,
        N_SIMPLE,
        _decode_table,
        frame_statistics,
        log_chroma,
    )

    top, bottom = np.array([0.20, 0.30, 0.50]), np.array([0.30, 0.25, 0.10])
    frame = _two_halves(top, bottom, size=(80 * 8, 81))  # a thumbnail of 80 rows, 8 a band
    stats = frame_statistics(frame)
    bands = stats[N_SIMPLE : N_SIMPLE + 3 * N_BANDS]
    chroma, level = bands[: 2 * N_BANDS].reshape(N_BANDS, 2), bands[2 * N_BANDS :]
    # What the 8-bit codes decode to: the colours as the frame holds them.
    held = _decode_table()[frame[[0, -1], 0]]
    np.testing.assert_allclose(chroma[: N_BANDS // 2], np.tile(log_chroma(held[0]), (5, 1)))
    np.testing.assert_allclose(chroma[N_BANDS // 2 :], np.tile(log_chroma(held[1]), (5, 1)))
    luma = held @ [0.2126, 0.7152, 0.0722]
    np.testing.assert_allclose(level, np.repeat(np.log(luma), N_BANDS // 2))
    # Turned upside down, the bands turn too (and a blue sky is not a red one).
    flipped = frame_statistics(frame[::-1])[N_SIMPLE : N_SIMPLE + 2 * N_BANDS].reshape(-1, 2)
    np.testing.assert_allclose(flipped, chroma[::-1])
    assert chroma[0, 1] < 0 < chroma[-1, 1]


def test_the_foreground_is_what_stands_out_of_its_row():
    from colourgym.learners._illuminant import N_BANDS, N_SIMPLE, frame_statistics, log_chroma

    sky, paint = np.array([0.20, 0.30, 0.50]), np.array([0.60, 0.12, 0.08])
    linear = np.empty((64 * 8, 81 * 8, 3))  # 648 pixels wide: a thumbnail of every 8th
    linear[:] = sky
    linear[200:328, 16:48] = paint  # a red object: 16 by 4 thumbnail pixels of 64 by 81
    frame = _encode(linear)
    fg = frame_statistics(frame)[N_SIMPLE + 3 * N_BANDS :]
    assert fg.shape == (12,)
    assert fg[0] == pytest.approx(16 * 4 / (64 * 81))
    from colourgym.learners._illuminant import _decode_table

    held = _decode_table()[frame[200, 16]]
    # Mean, brightest and darkest quarter, median: all the object's colour, not the sky's.
    for at in (1, 4, 7):
        np.testing.assert_allclose(fg[at : at + 2], log_chroma(held), atol=1e-9)
    np.testing.assert_allclose(fg[10:], log_chroma(held), atol=1e-9)
    # A frame of sky alone has no foreground: its statistics are of every pixel.
    plain = frame_statistics(_encode(np.broadcast_to(sky, linear.shape).copy()))
    assert plain[N_SIMPLE + 3 * N_BANDS] == 0.0


def test_the_statistics_do_not_care_which_side_the_sun_is_on():
    from colourgym.learners import frame_statistics

    rng = np.random.default_rng(6)
    # 81 columns: the thumbnail of the mirrored frame takes the mirrored pixels.
    frame = _mondrian(rng, [1.4, 1.0, 0.6], size=96)[:, :81]
    frame = np.ascontiguousarray(frame)
    a, b = frame_statistics(frame), frame_statistics(frame[:, ::-1])
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(a, frame_statistics(frame.copy()))  # deterministic


def test_a_regions_statistics_say_where_it_is():
    from colourgym.learners import frame_statistics

    frame = _mondrian(np.random.default_rng(7), [1.0, 1.0, 1.0], size=96)
    region = np.zeros((96, 96), bool)
    region[24:48, 60:96] = True
    whole, with_region = frame_statistics(frame), frame_statistics(frame, region)
    np.testing.assert_array_equal(with_region[: len(whole)], whole)
    np.testing.assert_allclose(with_region[-4:], [36 / 96, 78 / 96, 24 / 96, 36 / 96])


def test_the_thumbnail_is_of_the_same_share_of_the_frame_at_every_size():
    from colourgym.learners import frame_statistics
    from colourgym.utils._thumbnail import THUMB_WIDTH, thumb_stride

    assert [thumb_stride(w) for w in (40, 160, 320, 640, 1280)] == [1, 2, 4, 8, 16]
    assert thumb_stride(THUMB_WIDTH) == 1
    rng = np.random.default_rng(3)
    frame = _mondrian(rng, [1.3, 1.0, 0.7], size=160)[:120]
    # The same frame at twice the size (each pixel 2 x 2): its thumbnail takes the same pixels.
    big = np.repeat(np.repeat(frame, 2, axis=0), 2, axis=1)
    np.testing.assert_array_equal(frame_statistics(big), frame_statistics(frame))


def test_a_learned_estimator_as_arrays_is_the_same_estimator(tmp_path):
    from colourgym.learners import LearnedIlluminant, load_learned

    rng = np.random.default_rng(2)
    frames = [_mondrian(rng, light) for light in rng.uniform(0.5, 1.5, (12, 3))]
    lights = np.array([[1.0, 1.0, 1.0]] * 12) * rng.uniform(0.5, 1.5, (12, 3))
    est = LearnedIlluminant().fit(frames, lights)
    est.save(tmp_path / "e.npz")
    back = load_learned(tmp_path / "e.npz")
    probe = [_mondrian(rng, [1.2, 1.0, 0.8]) for _ in range(3)]
    np.testing.assert_array_equal(back.predict(probe), est.predict(probe))
    with np.load(tmp_path / "e.npz", allow_pickle=False) as z:
        assert sorted(z.files) == sorted(LearnedIlluminant.ARRAYS)


def test_a_learned_estimator_file_of_anything_else_is_refused(tmp_path):
    import pickle

    from colourgym.learners import learned_illuminant, load_learned

    p = tmp_path / "bad.npz"
    p.write_bytes(pickle.dumps({"mean": 1}))
    with pytest.raises(ColourGymError, match="is not a learned estimator's .npz file"):
        load_learned(p)
    with pytest.raises(ColourGymError, match="no learned estimator at"):
        load_learned(tmp_path / "missing.npz")
    arrays = learned_illuminant().to_arrays()
    np.savez(p, **{**arrays, "X_fit": arrays["X_fit"][:, :-1]})
    with pytest.raises(ColourGymError, match="do not fit together"):
        load_learned(p)
    np.savez(p, **{k: v for k, v in arrays.items() if k != "offset"})
    with pytest.raises(ColourGymError, match="lack offset"):
        load_learned(p)
    np.savez(p, **{**arrays, "params": np.array([1e-2, -1.0, 0.0])})
    with pytest.raises(ColourGymError, match="do not fit together"):
        load_learned(p)


def test_the_shipped_estimator_finds_the_light_of_frames_it_never_saw(renderer):
    """On held-out frames (seeds below its training seeds) at 160x120, beside grey world."""
    from colourgym.learners import estimate_light, learned_illuminant, reproduction_error
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    est = learned_illuminant()
    for regime in ("noon", "sunset"):
        learned, grey = [], []
        for scenario in ("totems", "buoys"):
            sc = make_scenario(scenario, regime=regime)
            for seed in range(4):
                s = spawn_streams(seed)
                frame, light = renderer.render_with_light(sc.sample(s.scene), s.render)
                drawn = np.isfinite(light[..., 0])
                truth = light[drawn].mean(axis=0)
                learned.append(reproduction_error(est.predict([frame.image])[0], truth))
                grey.append(reproduction_error(estimate_light(frame.image), truth))
                assert np.array_equal(estimate_light(frame.image, "learned"),
                                      est.predict([frame.image])[0])  # fmt: skip
        assert np.median(learned) < 3.0, (regime, learned)
        assert np.median(learned) < np.median(grey), (regime, learned, grey)
    with pytest.raises(ColourGymError, match="of a frame's light, not of a region's"):
        estimate_light(frame.image, "learned", region=drawn)
