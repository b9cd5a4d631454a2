import numpy as np
import pytest

from colourgym.learners import (
    CONSTANCY_METHODS,
    correct_image,
    estimate_illuminant,
    object_features,
    pixel_statistic,
)
from colourgym.utils import ColourGymError


def _card(highlight=False):
    img = np.zeros((20, 20, 3), np.uint8)
    img[:] = (120, 60, 30)
    if highlight:
        img[:2] = 255  # a highlight on 10 % of the card
    return img, np.ones((20, 20), bool)


def test_statistics_on_known_pixels():
    img, mask = _card(highlight=True)
    np.testing.assert_allclose(pixel_statistic(img, mask, "median"), [120, 60, 30])
    np.testing.assert_allclose(pixel_statistic(img, mask, "trimmed-mean"), [120, 60, 30])
    assert pixel_statistic(img, mask, "mean")[2] > 30  # the highlight pulls the mean up


def test_statistic_errors():
    img, mask = _card()
    with pytest.raises(ColourGymError, match="valid: mean, median, trimmed-mean"):
        pixel_statistic(img, mask, "mode")
    with pytest.raises(ColourGymError, match="no pixel"):
        pixel_statistic(img, np.zeros_like(mask), "median")


def _scene_image(cast):
    """A grey-world scene (random greys and colours averaging to neutral) under a cast."""
    import colour

    rng = np.random.default_rng(0)
    linear = rng.uniform(0.05, 0.6, (40, 40, 3))
    linear[..., :] = linear.mean(axis=2, keepdims=True) * rng.uniform(0.7, 1.3, (40, 40, 3))
    linear = linear / linear.reshape(-1, 3).mean(0) * 0.3  # neutral on average
    lit = np.clip(linear * np.asarray(cast), 0, 1)
    return np.round(colour.cctf_encoding(lit, function="sRGB") * 255).astype(np.uint8)


@pytest.mark.parametrize("method", CONSTANCY_METHODS)
def test_constancy_recovers_a_reddish_light(method):
    cast = np.array([1.4, 1.0, 0.6])
    est = estimate_illuminant(_scene_image(cast), method)
    assert est[1] == pytest.approx(1.0)
    assert est[0] > 1.15 and est[2] < 0.85  # the cast's direction
    corrected = correct_image(_scene_image(cast), method).reshape(-1, 3).astype(float).mean(0)
    raw = _scene_image(cast).reshape(-1, 3).astype(float).mean(0)
    assert np.ptp(corrected) < np.ptp(raw)


def test_grey_world_recovers_the_cast_exactly_on_a_grey_world():
    cast = np.array([1.3, 1.0, 0.7])
    est = estimate_illuminant(_scene_image(cast), "grey-world")
    np.testing.assert_allclose(est, cast / cast[1], rtol=0.03)


def test_object_features_with_constancy(renderer, totems):
    scene = totems.sample(np.random.default_rng(0))
    frame = renderer.render(scene)
    vis = frame.visible_pixels() > 0
    plain = object_features(frame.image, frame.named_masks[vis])
    constant = object_features(frame.image, frame.named_masks[vis], constancy="grey-world")
    assert plain.shape == constant.shape == (vis.sum(), 3)
    with pytest.raises(ColourGymError, match="grey-world"):
        object_features(frame.image, frame.named_masks[vis], constancy="retinex")
