"""The feature pipeline: the frame's light divided out of an object's colour, then a space."""

import numpy as np
import pytest

from colourgym.learners import ESTIMATORS, FeaturePipeline, make_learner, split_pipeline
from colourgym.learners._pipeline import SPACES
from colourgym.utils import ColourGymError


def _srgb8(linear):
    import colour

    return colour.cctf_encoding(np.clip(linear, 0, 1), function="sRGB") * 255.0


@pytest.mark.parametrize(
    "text,constancy,space",
    [("rgb", None, "rgb"), ("lab", None, "lab"), ("grey-world", "grey-world", "rgb"),
     ("grey-world+lab", "grey-world", "lab"), ("rg+shades-of-grey", "shades-of-grey", "rg"),
     (None, None, "rgb")],
)  # fmt: skip
def test_names_read_back(text, constancy, space):
    p = FeaturePipeline.parse(text)
    assert (p.constancy, p.space) == (constancy, space)
    assert FeaturePipeline.parse(p.name) == p


@pytest.mark.parametrize(
    "text,said",
    [("grey-wrld+lab", "grey-wrld"), ("grey-world+lab+rg", "ESTIMATOR+SPACE"), ("", "a name"),
     ("+", "ESTIMATOR+SPACE")],
)  # fmt: skip
def test_bad_names_say_what_is_valid(text, said):
    with pytest.raises(ColourGymError, match=said.replace("+", r"\+")) as err:
        FeaturePipeline.parse(text)
    assert "grey-world" in str(err.value)


def test_a_white_surface_under_the_light_becomes_white():
    """Von Kries: a surface that reflects the light's colour comes out neutral, any light."""
    rng = np.random.default_rng(0)
    p = FeaturePipeline("grey-world")
    for _ in range(20):
        light = rng.uniform(0.3, 1.0, 3)
        light /= light[1]
        level = rng.uniform(0.05, 0.5)
        seen = _srgb8(level * light)
        out = p.correct(seen[None], light)[0]
        assert np.ptp(out) < 1e-6 * 255
        # brightness kept: the green channel is untouched
        assert out[1] == pytest.approx(seen[1])


def test_colours_of_one_surface_under_two_lights_meet():
    """A red paint seen under a warm and a neutral light: corrected, the two agree."""
    reflect = np.array([0.5, 0.08, 0.05])
    warm, neutral = np.array([1.6, 1.0, 0.45]), np.ones(3)
    p = FeaturePipeline("grey-world")
    a = p.correct(_srgb8(0.5 * reflect * warm)[None], warm)
    b = p.correct(_srgb8(0.5 * reflect * neutral)[None], neutral)
    assert np.abs(a - b).max() < 1e-6
    raw_gap = np.abs(_srgb8(0.5 * reflect * warm) - _srgb8(0.5 * reflect)).max()
    assert raw_gap > 20  # the uncorrected colours differ, so the test can fail


def test_the_frame_is_corrected_as_its_colours_are():
    rng = np.random.default_rng(1)
    image = rng.integers(0, 256, (30, 40, 3), dtype=np.uint8)
    light = np.array([1.3, 1.0, 0.6])
    p = FeaturePipeline("white-patch")
    frame = p.correct_frame(image, light)
    assert frame.dtype == np.uint8 and frame.shape == image.shape
    want = np.round(p.correct(image.reshape(-1, 3).astype(float), light)).reshape(image.shape)
    assert np.array_equal(frame, want.astype(np.uint8))
    assert not np.array_equal(frame, image)
    assert FeaturePipeline().correct_frame(image, light) is image


def test_without_constancy_colours_pass_unchanged_and_constancy_needs_a_light():
    x = np.array([[10.0, 200.0, 30.0]])
    assert np.array_equal(FeaturePipeline.parse("rgb").correct(x), x)
    with pytest.raises(ColourGymError, match="grey-world"):
        FeaturePipeline("grey-world").correct(x)
    with pytest.raises(ColourGymError, match="positive"):
        FeaturePipeline("grey-world").correct(x, [1.0, 0.0, 1.0])
    with pytest.raises(ColourGymError, match="2 lights for 1"):
        FeaturePipeline("grey-world").correct(x, np.ones((2, 3)))


@pytest.mark.parametrize("space", SPACES)
def test_the_estimator_takes_srgb_whatever_its_space(space):
    p = FeaturePipeline(None, space)
    rng = np.random.default_rng(2)
    X = rng.uniform(0, 255, (60, 3))
    y = np.where(X[:, 0] > X[:, 2], "red", "blue")
    est = p.estimator(make_learner("knn", n_neighbors=3)).fit(X, y)
    direct = make_learner("knn", n_neighbors=3).fit(p.transform(X), y)
    assert np.array_equal(est.predict(X), direct.predict(p.transform(X)))


def test_suite_entries_split_into_learner_and_pipeline():
    assert split_pipeline("knn") == ("knn", FeaturePipeline())
    assert split_pipeline("knn@grey-world+lab") == ("knn", FeaturePipeline("grey-world", "lab"))
    with pytest.raises(ColourGymError, match="after '@'"):
        split_pipeline("knn@")


def test_model_file_features_read_back():
    for name in ESTIMATORS:
        p = FeaturePipeline(name, "lab")
        assert FeaturePipeline.of_features(p.describe()) == p
    assert FeaturePipeline.of_features({}) == FeaturePipeline()
    with pytest.raises(ColourGymError, match="bradford"):
        FeaturePipeline.of_features({"constancy": "grey-world", "adaptation": "bradford"})


@pytest.mark.parametrize(
    "text,space", [("grey-world+lab+light", "lab"), ("light+grey-edge", "rgb"),
                   ("grey-world+rg+light", "rg")],
)  # fmt: skip
def test_the_light_feature_reads_back_and_needs_an_estimator(text, space):
    p = FeaturePipeline.parse(text)
    assert p.light_feature and p.space == space and p.n_inputs == 6
    assert FeaturePipeline.parse(p.name) == p
    assert FeaturePipeline.of_features(p.describe()) == p
    assert "light's colour" in p.describe()["input"]
    with pytest.raises(ColourGymError, match="name its estimator"):
        FeaturePipeline.parse("lab+light")
    with pytest.raises(ColourGymError, match="true or false"):
        FeaturePipeline.of_features({**p.describe(), "light_feature": "yes"})


def test_the_light_colour_is_a_white_under_it_at_any_strength():
    p = FeaturePipeline.parse("grey-world+light")
    warm = np.array([1.6, 1.0, 0.5])
    white = p.light_colour(warm * 7.0)
    assert white.shape == (1, 3)
    # the brightest channel full, the others as a white surface takes the light's ratios
    np.testing.assert_allclose(white[0], _srgb8(warm / 1.6), atol=1e-9)
    np.testing.assert_allclose(p.light_colour(warm, 4), np.repeat(white, 4, axis=0))
    np.testing.assert_allclose(p.light_colour([2.0, 2.0, 2.0])[0], 255.0)


@pytest.mark.parametrize("space", SPACES)
def test_the_light_feature_sits_beside_the_corrected_colour_in_its_space(space):
    p = FeaturePipeline("grey-world", space, light_feature=True)
    plain = FeaturePipeline("grey-world", space)
    rng = np.random.default_rng(3)
    X = rng.uniform(0, 255, (40, 3))
    lights = rng.uniform(0.4, 1.8, (40, 3))
    features = p.transform(X, lights)
    assert features.shape[0] == 40
    colour_part = plain.transform(X, lights)
    width = colour_part.shape[1]
    np.testing.assert_allclose(features[:, :width], colour_part)
    in_space = FeaturePipeline(None, space).transform(p.light_colour(lights))  # not corrected
    np.testing.assert_allclose(features[:, width:], in_space)
    # the model's estimator takes the corrected colour and the light's, and sees the same
    y = np.where(lights[:, 0] > lights[:, 2], "warm", "cool")  # a name only the light decides
    est = p.estimator(make_learner("knn", n_neighbors=1)).fit(p.inputs(X, lights), y)
    direct = make_learner("knn", n_neighbors=1).fit(features, y)
    assert np.array_equal(est.predict(p.inputs(X, lights)), direct.predict(features))
    assert np.array_equal(direct.predict(features), y)  # the light is there to be learned
