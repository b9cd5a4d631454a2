"""Features of an object's pixels."""

from __future__ import annotations

import numpy as np

from colourgym.utils._errors import ColourGymError


def mean_rgb(image: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Mean R, G, B of the masked pixels of an 8-bit image, in 0-255, as the seed paper uses.

    Parameters
    ----------
    image
        ``(height, width, 3)`` uint8 image.
    mask
        ``(height, width)`` bool mask, or ``(n, height, width)`` for several objects.

    Returns
    -------
    numpy.ndarray
        ``(3,)``, or ``(n, 3)`` for a stack of masks; float64.

    Raises
    ------
    ColourGymError
        If shapes disagree or a mask selects no pixel.
    """
    image = np.asarray(image)
    mask = np.asarray(mask, dtype=bool)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ColourGymError(f"image must have shape (height, width, 3), got {image.shape}")
    single = mask.ndim == 2
    masks = mask[None] if single else mask
    if masks.shape[1:] != image.shape[:2]:
        raise ColourGymError(f"mask shape {mask.shape} does not match image {image.shape[:2]}")
    counts = masks.reshape(len(masks), -1).sum(axis=1)
    if np.any(counts == 0):
        raise ColourGymError("a mask selects no pixel; the object is not visible")
    flat = image.reshape(-1, 3).astype(np.float64)
    sums = masks.reshape(len(masks), -1).astype(np.float64) @ flat
    out = sums / counts[:, None]
    return out[0] if single else out
