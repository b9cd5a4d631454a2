"""The person names the ColorChecker as people do, under daylight and under other lights."""

import numpy as np
import pytest

from colourgym.optics import CameraPipeline
from colourgym.oracle import make_oracle
from colourgym.scene import illuminant_d65

# Each patch's name for a noiseless person under D65 (basic11), and why people say it.
EXPECTED = {
    "dark skin": ("brown", "a dark, weak orange: the colour of leather and dark skin"),
    "light skin": ("brown", "a light, weak orange: 'pinkish tan', 'pale brown' are nearest"),
    "blue sky": ("blue", "a mid, weak blue, 'faded blue' in the survey"),
    "foliage": ("green", "a dark olive green, as leaves are"),
    "blue flower": ("purple", "a greyish lavender; 'greyish purple' and 'faded blue' are both "
                    "near, purple wins the vote (0.66)"),
    "bluish green": ("blue", "a light blue-green; the survey's 'seafoam blue' and 'greeny blue' "
                     "are nearest (teal-like names are left out as between terms)"),
    "orange": ("orange", "a strong orange"),
    "purplish blue": ("blue", "a deep violet-blue, firmly blue"),
    "moderate red": ("pink", "a dusty rose; 'dark rose' and 'rose' (pink) edge out 'dusty red', "
                     "red is the runner-up"),
    "purple": ("purple", "a dark purple"),
    "yellow green": ("green", "a light yellow-green, 'lime'-like: the survey's head word green"),
    "orange yellow": ("orange", "a golden orange; 'light orange' is the nearest name, yellow the "
                      "runner-up"),
    "blue": ("blue", "a strong dark blue"),
    "green": ("green", "a mid green"),
    "red": ("red", "a strong red"),
    "yellow": ("yellow", "a strong yellow"),
    "magenta": ("pink", "a purplish pink; 'purplish pink' is the nearest name"),
    "cyan": ("blue", "a mid cyan; the survey names it 'teal blue', 'sea blue'"),
    "white 9.5 (.05 D)": ("white", "a white card (L* 96): the white anchors"),
    "neutral 8 (.23 D)": ("grey", "a light grey card (L* 81)"),
    "neutral 6.5 (.44 D)": ("grey", "a mid grey card"),
    "neutral 5 (.70 D)": ("grey", "a mid grey card"),
    "neutral 3.5 (1.05 D)": ("grey", "a dark grey card (L* 37), above the black anchors' L* 25"),
    "black 2 (1.5 D)": ("black", "a black card (L* 21): the black anchors"),
}  # fmt: skip


def test_noiseless_person_names_the_colorchecker_under_d65(colorchecker):
    names, refl = colorchecker
    assert list(EXPECTED) == names
    person = make_oracle("noiseless", vocabulary="basic11")
    said = person.names_of(person.perceive(refl, illuminant_d65()))
    assert dict(zip(names, said, strict=True)) == {k: v[0] for k, v in EXPECTED.items()}


def test_paper9_person_folds_the_colorchecker_into_nine_classes(colorchecker):
    names, refl = colorchecker
    person = make_oracle("noiseless")
    said = dict(zip(names, person.names_of(person.perceive(refl, illuminant_d65())), strict=True))
    assert said["purple"] == "violet" and said["black 2 (1.5 D)"] == "grey"
    assert said["magenta"] == "red"  # pink is red in the paper's nine


def _camera_names(refl, spd, screen, camera):
    raw = camera.raw(refl, spd)
    raw = raw * camera.model.exposure / camera.raw(np.ones_like(spd), spd)[1]  # auto-exposure
    return screen.names_of_pixels(list(camera.to_srgb(raw)[:, None, :]))


def test_person_names_stay_stable_across_lights_far_more_than_camera_names(colorchecker, lights):
    _, refl = colorchecker
    d65 = illuminant_d65()
    person = make_oracle("noiseless", vocabulary="basic11")
    screen = make_oracle("screen", vocabulary="basic11")
    camera = CameraPipeline()  # balanced for 5500 K daylight whatever the light
    person_d65 = person.names_of(person.perceive(refl, d65))
    camera_d65 = _camera_names(refl, d65, screen, camera)
    rates = {}
    for name, spd in lights.items():
        same_person = np.mean(np.array(person.names_of(person.perceive(refl, spd))) == person_d65)
        same_camera = np.mean(np.array(_camera_names(refl, spd, screen, camera)) == camera_d65)
        rates[name] = (same_person, same_camera)
    for name, (same_person, same_camera) in rates.items():
        assert same_person >= 0.9, (name, rates)
        assert same_camera <= 0.7, (name, rates)
        assert same_person - same_camera >= 0.25, (name, rates)


@pytest.mark.parametrize("light", ["A", "2500K"])
def test_without_adaptation_the_person_sees_the_cast_too(colorchecker, lights, light):
    _, refl = colorchecker
    adapted = make_oracle("noiseless", vocabulary="basic11")
    naive = make_oracle("noiseless", vocabulary="basic11", adaptation_degree=0.0)
    d65 = adapted.names_of(adapted.perceive(refl, illuminant_d65()))
    same_adapted = np.mean(np.array(adapted.names_of(adapted.perceive(refl, lights[light]))) == d65)
    same_naive = np.mean(np.array(naive.names_of(naive.perceive(refl, lights[light]))) == d65)
    assert same_naive < same_adapted - 0.3
