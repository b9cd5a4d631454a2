import numpy as np
import pytest

from colourgym.learners import mean_rgb
from colourgym.utils import ColourGymError


def test_mean_rgb_of_masked_pixels():
    img = np.zeros((4, 5, 3), np.uint8)
    img[1:3, 1:3] = (200, 100, 50)
    img[0, 0] = (255, 255, 255)
    mask = np.zeros((4, 5), bool)
    mask[1:3, 1:3] = True
    np.testing.assert_allclose(mean_rgb(img, mask), [200, 100, 50])
    both = np.stack([mask, ~mask])
    out = mean_rgb(img, both)
    assert out.shape == (2, 3)
    np.testing.assert_allclose(out[1], np.array([255, 255, 255]) / 16)


def test_mean_rgb_refuses_empty_and_mismatched_masks():
    img = np.zeros((4, 5, 3), np.uint8)
    with pytest.raises(ColourGymError, match="no pixel"):
        mean_rgb(img, np.zeros((4, 5), bool))
    with pytest.raises(ColourGymError, match="does not match"):
        mean_rgb(img, np.ones((5, 4), bool))
