import colour
import numpy as np
import pytest

from colourgym.optics import CameraModel, CameraPipeline
from colourgym.scene import daylight_spd
from colourgym.utils import ColourGymError

# One tolerance for colour differences in this file, CIEDE2000.
DE00_MEAN_MAX = 3.0


@pytest.fixture(scope="module")
def pipeline():
    return CameraPipeline()


@pytest.fixture(scope="module")
def checker():
    from colourgym.scene._spectral import _on_grid

    patches = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
    return list(patches), np.stack([_on_grid(sd) for sd in patches.values()])


def test_white_under_preset_is_neutral_and_unclipped(pipeline):
    preset = daylight_spd(pipeline.model.white_balance_cct)
    raw = pipeline.raw(np.ones(81) * 0.8, preset)
    srgb = pipeline.to_srgb(raw)
    assert np.ptp(srgb) < 0.01
    assert 0.85 < srgb.mean() < 0.95


def test_colorchecker_under_preset_matches_its_d65_colours(pipeline, checker):
    _, refl = checker
    preset = daylight_spd(pipeline.model.white_balance_cct)
    ours = pipeline.to_srgb(pipeline.raw(refl, preset))
    # Reference: colour-science's own XYZ of each patch under D65, encoded as sRGB.
    sds = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"].values()
    xyz = np.stack([colour.sd_to_XYZ(sd, illuminant=colour.SDS_ILLUMINANTS["D65"]) for sd in sds])
    ref = colour.XYZ_to_sRGB(xyz / 100)
    lab = lambda rgb: colour.XYZ_to_Lab(colour.sRGB_to_XYZ(np.clip(rgb, 0, 1)))  # noqa: E731
    de = colour.delta_E(lab(ours), lab(ref), method="CIE 2000")
    assert de.mean() < DE00_MEAN_MAX


def test_warm_light_gives_a_colour_cast(pipeline):
    srgb = pipeline.to_srgb(pipeline.raw(np.ones(81) * 0.5, daylight_spd(3000.0)) * 0.8)
    assert srgb[0] > srgb[2] + 0.1  # a white looks orange to a daylight-balanced camera


def test_noise_is_seeded_and_scales_with_signal(pipeline):
    raw = np.full((1000, 3), 0.5)
    a = pipeline.add_noise(raw, np.random.default_rng(1))
    b = pipeline.add_noise(raw, np.random.default_rng(1))
    np.testing.assert_array_equal(a, b)
    low = pipeline.add_noise(np.full((1000, 3), 0.01), np.random.default_rng(2))
    assert (a - raw).std() > (low - 0.01).std()


def test_model_refuses_bad_exposure():
    with pytest.raises(ColourGymError, match="exposure"):
        CameraModel(exposure=3.0)


def test_table_encoding_matches_the_exact_pipeline(pipeline):
    raw = np.random.default_rng(0).uniform(0, 1.1, (5000, 3))
    exact = np.round(np.clip(pipeline.to_srgb(raw), 0, 1) * 255)
    table = pipeline.to_srgb8(raw).astype(float)
    assert np.abs(exact - table).max() <= 1
    assert np.mean(exact == table) > 0.99
