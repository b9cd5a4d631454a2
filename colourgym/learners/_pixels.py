"""Features of an object's pixels: a statistic of them, after optional colour constancy.

Statistics: ``mean`` (the seed paper's), ``median``, and ``trimmed-mean``, which drops the
brightest and darkest 10 % of the pixels by luminance (highlights and shadow). Colour constancy
on the whole image first estimates the light's colour in linear RGB and divides it out
(von Kries on the camera's channels): ``grey-world`` (the mean), ``white-patch`` (the 99th
percentile of each channel), ``shades-of-grey`` (the Minkowski 6-norm; Finlayson and Trezzi
2004) and ``grey-edge`` (the 6-norm of first-order derivatives after a Gaussian of sigma 1;
van de Weijer et al. 2007).
"""

from __future__ import annotations

import numpy as np

from colourgym.learners._features import mean_rgb
from colourgym.utils._errors import ColourGymError, require

PIXEL_STATISTICS = ("mean", "median", "trimmed-mean")
CONSTANCY_METHODS = ("grey-world", "white-patch", "shades-of-grey", "grey-edge")
_LUMA = np.array([0.2126, 0.7152, 0.0722])


def _check(name: str, valid: tuple[str, ...], what: str) -> str:
    if name not in valid:
        raise ColourGymError(f"unknown {what} {name!r}; valid: {', '.join(valid)}")
    return name


def pixel_statistic(image: np.ndarray, mask: np.ndarray, statistic: str = "mean") -> np.ndarray:
    """A statistic of the masked pixels of an 8-bit image, in 0-255, shape ``(3,)``.

    Parameters
    ----------
    image
        ``(height, width, 3)`` uint8.
    mask
        ``(height, width)`` bool; must select at least one pixel.
    statistic
        One of :data:`PIXEL_STATISTICS`.
    """
    _check(statistic, PIXEL_STATISTICS, "pixel statistic")
    if statistic == "mean":
        return mean_rgb(image, mask)
    mean_rgb(image, mask)  # the same shape checks and the same error for an empty mask
    pixels = np.asarray(image)[np.asarray(mask, dtype=bool)].astype(np.float64)
    if statistic == "median":
        return np.median(pixels, axis=0)
    luma = pixels @ _LUMA
    lo, hi = np.percentile(luma, [10.0, 90.0])
    keep = (luma >= lo) & (luma <= hi)
    return pixels[keep].mean(axis=0) if keep.any() else pixels.mean(axis=0)


def estimate_illuminant(image: np.ndarray, method: str = "grey-world") -> np.ndarray:
    """The light's colour in linear RGB (green = 1), estimated from an 8-bit sRGB image."""
    _check(method, CONSTANCY_METHODS, "colour constancy method")
    colour = require("colour", "colour-science")
    linear = colour.cctf_decoding(np.asarray(image, dtype=np.float64) / 255.0, function="sRGB")
    flat = linear.reshape(-1, 3)
    # Clipped pixels carry no information about the light.
    flat = flat[(flat < 0.99).all(axis=1)] if (flat < 0.99).all(axis=1).any() else flat
    if method == "grey-world":
        est = flat.mean(axis=0)
    elif method == "white-patch":
        est = np.percentile(flat, 99.0, axis=0)
    elif method == "shades-of-grey":
        est = np.mean(flat**6, axis=0) ** (1 / 6)
    else:
        from scipy.ndimage import gaussian_filter

        grads = []
        for c in range(3):
            smooth = gaussian_filter(linear[..., c], sigma=1.0)
            gy, gx = np.gradient(smooth)
            grads.append(np.hypot(gx, gy).ravel())
        est = np.array([np.mean(g**6) ** (1 / 6) for g in grads])
    est = np.maximum(est, 1e-9)
    return est / est[1]


def correct_image(image: np.ndarray, method: str = "grey-world") -> np.ndarray:
    """The image with the estimated light divided out (von Kries), 8-bit sRGB."""
    colour = require("colour", "colour-science")
    light = estimate_illuminant(image, method)
    linear = colour.cctf_decoding(np.asarray(image, dtype=np.float64) / 255.0, function="sRGB")
    corrected = np.clip(linear / light, 0.0, 1.0)
    return np.round(colour.cctf_encoding(corrected, function="sRGB") * 255.0).astype(np.uint8)


def object_features(
    image: np.ndarray, masks: np.ndarray, *, statistic: str = "mean", constancy: str | None = None
) -> np.ndarray:
    """Features of each masked object: ``(n, 3)`` in 0-255.

    Parameters
    ----------
    image
        The camera image, ``(height, width, 3)`` uint8.
    masks
        ``(n, height, width)`` bool, one per object.
    statistic
        One of :data:`PIXEL_STATISTICS`.
    constancy
        ``None``, or one of :data:`CONSTANCY_METHODS` applied to the whole image first.
    """
    if constancy is not None:
        image = correct_image(image, _check(constancy, CONSTANCY_METHODS, "constancy method"))
    return np.stack([pixel_statistic(image, m, statistic) for m in np.asarray(masks)])
