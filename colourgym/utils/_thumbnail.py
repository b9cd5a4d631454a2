"""The learned illuminant estimator's thumbnail of a frame, and the arrays that hold it.

Below render and learners (the patch sampler draws the thumbnail, the estimator reads it;
a model file holds the estimator's arrays), and light to import.
"""

from __future__ import annotations

#: The learned estimator's thumbnail: about this many columns, every
#: :func:`thumb_stride`-th pixel of each row and column (every 8th of a 640x480 frame), so
#: that its statistics mean the same at every frame size. (With every 8th pixel whatever
#: the size, the estimator fitted on 640x480 frames was 2.7 degrees off at 160x120, median
#: reproduction error over 80 held-out frames, against 0.8 with the thumbnail of 80 columns.)
THUMB_WIDTH = 80


def thumb_stride(width: int) -> int:
    """The step between the thumbnail's pixels of a frame ``width`` pixels wide (at least 1)."""
    return max(1, round(width / THUMB_WIDTH))


#: A fitted learned estimator as arrays (``LearnedIlluminant.to_arrays``): name, dtype and
#: number of dimensions.
LEARNED_ARRAYS = {
    "mean": ("float64", 1),
    "scale": ("float64", 1),
    "offset": ("float64", 1),
    "X_fit": ("float64", 2),
    "dual_coef": ("float64", 2),
    "params": ("float64", 1),
}
