import colour
import numpy as np
import pytest

from colourgym.optics import adapt, adapted_lab, surface_xyz
from colourgym.scene import daylight_spd, illuminant_d65, reflectance_from_srgb
from colourgym.utils import ColourGymError


@pytest.mark.parametrize("transform", ["CAT02", "Bradford", "CAT16"])
def test_full_adaptation_is_colour_science_von_kries(transform):
    xyz = np.array([[0.3, 0.2, 0.1], [0.5, 0.6, 0.7]])
    w = surface_xyz(np.ones(81), daylight_spd(4000.0))
    wr = surface_xyz(np.ones(81), illuminant_d65())
    ours = adapt(xyz, w, wr, degree=1.0, transform=transform)
    ref = colour.adaptation.chromatic_adaptation_VonKries(xyz, w, wr, transform=transform)
    np.testing.assert_allclose(ours, ref, rtol=1e-10)


def test_no_adaptation_is_identity():
    xyz = np.array([0.3, 0.2, 0.1])
    w = surface_xyz(np.ones(81), daylight_spd(4000.0))
    wr = surface_xyz(np.ones(81), illuminant_d65())
    np.testing.assert_allclose(adapt(xyz, w, wr, degree=0.0), xyz)


def test_lab_under_d65_is_the_paints_srgb_lab():
    srgb = np.array([[0.8, 0.2, 0.1], [0.2, 0.3, 0.8]])
    ours = adapted_lab(reflectance_from_srgb(srgb), illuminant_d65())
    ref = colour.XYZ_to_Lab(colour.sRGB_to_XYZ(srgb))
    assert colour.delta_E(ours, ref, method="CIE 2000").max() < 1.0


def test_adaptation_keeps_white_white_under_warm_light():
    white = np.ones(81) * 0.9
    adapted = adapted_lab(white, daylight_spd(2500.0), degree=1.0)
    raw = adapted_lab(white, daylight_spd(2500.0), degree=0.0)
    assert np.hypot(adapted[1], adapted[2]) < 1.0  # neutral
    assert raw[2] > 20  # without constancy it is strongly yellow


def test_refuses_bad_degree_and_transform():
    with pytest.raises(ColourGymError, match="degree"):
        adapt(np.ones(3), np.ones(3), np.ones(3), degree=1.5)
    with pytest.raises(ColourGymError, match="CAT02"):
        adapt(np.ones(3), np.ones(3), np.ones(3), transform="CAT99")
