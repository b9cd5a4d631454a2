import colour
import numpy as np
import pytest

from colourgym.oracle import (
    SimulatedPerson,
    ViewingConditions,
    cvd_matrix,
    make_oracle,
    perceive_pixels,
    perceive_surfaces,
)
from colourgym.scene import daylight_spd, illuminant_d65, reflectance_from_srgb
from colourgym.utils import ColourGymError


@pytest.mark.parametrize(
    "viewing, expected",
    [(ViewingConditions(), 1.0), (ViewingConditions(adapting_luminance=20.0), 0.8584),
     (ViewingConditions(surround="dark", adapting_luminance=5.0), 0.6667)],
)  # fmt: skip
def test_degree_of_adaptation_is_ciecam02s(viewing, expected):
    assert viewing.degree(illuminant_d65()) == pytest.approx(expected, abs=1e-4)


def test_degree_falls_at_dusk_as_the_light_dims():
    viewing = ViewingConditions()
    noon, dusk = illuminant_d65(), illuminant_d65() * 1e-3
    assert viewing.degree(noon) > viewing.degree(dusk)
    ref = colour.appearance.ciecam02.degree_of_adaptation(1.0, viewing.luminance(dusk))
    assert viewing.degree(dusk) == pytest.approx(float(ref))


def test_person_with_viewing_conditions_uses_cat16_at_that_degree():
    refl = reflectance_from_srgb(np.array([[0.8, 0.3, 0.2], [0.3, 0.5, 0.9]]))
    spd = daylight_spd(3000.0)
    indoors = ViewingConditions(adapting_luminance=20.0)
    person = SimulatedPerson(adaptation_degree=None, transform="CAT16", viewing=indoors)
    fixed = SimulatedPerson(adaptation_degree=indoors.degree(spd), transform="CAT16")
    np.testing.assert_allclose(person.perceive(refl, spd), fixed.perceive(refl, spd))
    full = SimulatedPerson(adaptation_degree=1.0, transform="CAT16")
    assert not np.allclose(person.perceive(refl, spd), full.perceive(refl, spd))


def test_severity_zero_is_normal_vision_and_full_severity_is_machados():
    refl = reflectance_from_srgb(np.array([[0.8, 0.3, 0.2]]))
    d65 = illuminant_d65()
    normal = perceive_surfaces(refl, d65, degree=1.0)
    np.testing.assert_allclose(
        perceive_surfaces(refl, d65, degree=1.0, deficiency="deutan", severity=0.0), normal
    )
    np.testing.assert_allclose(
        cvd_matrix("protan", 1.0), colour.blindness.matrix_cvd_Machado2009("Protanomaly", 1.0)
    )
    # neutrals stay neutral for every deficiency (the matrices keep white)
    grey = np.full((1, 81), 0.4)
    for kind in ("protan", "deutan", "tritan"):
        lab = perceive_surfaces(grey, d65, degree=1.0, deficiency=kind)
        assert np.hypot(lab[0, 1], lab[0, 2]) < 1.5


def test_pixels_on_screen_are_named_by_their_srgb():
    lab = perceive_pixels(np.array([[255, 0, 0]], np.uint8))
    np.testing.assert_allclose(
        lab, colour.XYZ_to_Lab(colour.sRGB_to_XYZ([1.0, 0.0, 0.0])), atol=0.1
    )
    # the mean is taken in linear light: half black, half white pixels look mid grey (L* 76)
    half = perceive_pixels(np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]))
    assert half[0] == pytest.approx(76.07, abs=0.1)


@pytest.mark.parametrize(
    "kwargs, match",
    [({"surround": "bright"}, "valid surrounds: average, dim, dark"),
     ({"adapting_luminance": 0.0}, "adapting_luminance"), ({"illuminance_at_unit": -1}, "lux")],
)  # fmt: skip
def test_viewing_conditions_refuse_bad_values(kwargs, match):
    with pytest.raises(ColourGymError, match=match):
        ViewingConditions(**kwargs)


def test_person_refuses_a_vocabulary_that_leaves_basic_terms_out():
    with pytest.raises(ColourGymError, match="no class for the basic term.*brown"):
        make_oracle("person", vocabulary={"warm": ["red", "orange", "yellow", "pink"],
                                          "cool": ["green", "blue", "purple"],
                                          "neutral": ["black", "white", "grey"]})  # fmt: skip
