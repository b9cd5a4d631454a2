"""Illuminant estimation: the colour of the light, from the frame the camera sees.

The classical estimators are members of one framework (van de Weijer, Gevers and Gijsenij
2007, "Edge-based color constancy", IEEE TIP 16(9)): the light's colour in each channel is
the Minkowski ``p``-norm of the image's ``n``-th order derivative after a Gaussian of scale
``sigma``,

    e(n, p, sigma) = ( sum_x |d^n f_sigma(x) / dx^n|^p )^(1/p),

so that grey world is ``e(0, 1, 0)`` (Buchsbaum 1980), white patch ``e(0, inf, 0)`` (Land
1977), shades of grey ``e(0, p, 0)`` (Finlayson and Trezzi 2004), general grey world
``e(0, p, sigma)``, and the first- and second-order grey edge ``e(1, p, sigma)`` and
``e(2, p, sigma)``. :data:`ESTIMATORS` holds each one's ``(n, p, sigma)``.

Estimates are in the frame's linear RGB (the sRGB codes decoded), green = 1: what a white
surface under the light looks like in the frame. Clipped pixels (any channel at 255) say
nothing about the light and are left out, with, for the derivative estimators, the pixels
whose smoothed derivative they reach. An estimate can be of the whole frame or of a region
(:func:`region_around`: an object with its surround), since outdoors the light on a face
turned from the sun is not the light on one turned to it.

Errors (:func:`recovery_error`, :func:`reproduction_error`) are the two angular errors of
Finlayson and Zakizadeh (2014), "Reproduction angular error", BMVC.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, cast

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.utils.validation import check_is_fitted

from colourgym.utils._errors import ColourGymError, require
from colourgym.utils._thumbnail import LEARNED_ARRAYS, thumb_stride


@dataclass(frozen=True)
class Framework:
    """One member of the grey-edge framework: derivative ``order``, norm ``p``, scale ``sigma``.

    ``p = inf`` is the maximum; ``sigma = 0`` is no smoothing (derivatives by central
    differences).
    """

    order: int
    p: float
    sigma: float

    def __post_init__(self) -> None:
        if self.order not in (0, 1, 2):
            raise ColourGymError(f"derivative order must be 0, 1 or 2, got {self.order!r}")
        if not self.p >= 1:
            raise ColourGymError(f"Minkowski norm p must be >= 1 (or inf), got {self.p!r}")
        if not self.sigma >= 0:
            raise ColourGymError(f"sigma must be >= 0 pixels, got {self.sigma!r}")


#: The classical estimators by name, as members of the framework: p = 6 for the Minkowski
#: norms, which Finlayson and Trezzi (2004) found best, and Gaussian scales of 1-2 pixels.
#: Published comparisons tune p and sigma per data set; these are fixed, not tuned on the
#: simulator's frames.
ESTIMATORS: dict[str, Framework] = {
    "grey-world": Framework(0, 1.0, 0.0),
    "white-patch": Framework(0, np.inf, 0.0),
    "shades-of-grey": Framework(0, 6.0, 0.0),
    "general-grey-world": Framework(0, 6.0, 2.0),
    "grey-edge": Framework(1, 6.0, 1.0),
    "grey-edge-2": Framework(2, 6.0, 1.0),
}

#: The learned estimator's name (:func:`learned_illuminant`), beside the classical ones.
LEARNED = "learned"
#: Every estimator of a frame's light by name: the classical ones, then the learned one.
CONSTANCY = (*ESTIMATORS, LEARNED)

#: Published mean and median recovery errors (degrees) of the same methods on the
#: Gehler-Shi set of 568 images (reprocessed linear images; as compiled by Cheng et al.,
#: CVPR 2015), for tables to print beside the simulator's.
GEHLER_SHI = {
    "grey-world": (6.36, 6.28),
    "white-patch": (7.55, 5.68),
    "shades-of-grey": (4.93, 4.01),
    "general-grey-world": (4.66, 3.48),
    "grey-edge": (5.33, 4.52),
    "grey-edge-2": (5.13, 4.44),
}

#: Gaussians are cut at this many sigmas (scipy.ndimage's default).
GAUSSIAN_TRUNCATE = 4.0

#: The highest 8-bit code: a pixel with any channel there is clipped.
CLIPPED = 255


@lru_cache(maxsize=1)
def _decode_table() -> np.ndarray:
    colour = require("colour", "colour-science")
    return colour.cctf_decoding(np.arange(256) / 255.0, function="sRGB").astype(np.float64)


def _check_frame(image) -> np.ndarray:
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ColourGymError(f"a frame must have shape (height, width, 3), got {image.shape}")
    if image.dtype != np.uint8:
        raise ColourGymError(f"a frame must be 8-bit (uint8) sRGB, got dtype {image.dtype}")
    return image


def linear_frame(image: np.ndarray) -> np.ndarray:
    """An 8-bit sRGB frame decoded to linear RGB in 0-1, ``(h, w, 3)`` float64."""
    return _decode_table()[_check_frame(image)]


def _check_method(method: str | Framework) -> Framework:
    if isinstance(method, Framework):
        return method
    if method == LEARNED:
        raise ColourGymError(
            f"the {LEARNED} estimator is of a frame's light (estimate_light), not of regions'; "
            f"for regions use one of {', '.join(ESTIMATORS)}"
        )
    if method not in ESTIMATORS:
        raise ColourGymError(
            f"unknown illuminant estimator {method!r}; valid: {', '.join(CONSTANCY)}"
        )
    return ESTIMATORS[method]


def _responses(linear: np.ndarray, fw: Framework) -> np.ndarray:
    """``(h, w, 3)`` what the framework takes the norm of: values or derivative magnitudes."""
    if fw.order == 0 and fw.sigma == 0:
        return linear
    from scipy.ndimage import gaussian_filter

    out = np.empty_like(linear)
    for c in range(3):
        f = linear[..., c]
        if fw.order == 0:
            out[..., c] = gaussian_filter(f, fw.sigma, mode="nearest", truncate=GAUSSIAN_TRUNCATE)
            continue
        if fw.sigma > 0:

            def d(oy, ox, f=f):
                return gaussian_filter(
                    f, fw.sigma, order=(oy, ox), mode="nearest", truncate=GAUSSIAN_TRUNCATE
                )

        else:

            def d(oy, ox, f=f):
                g = f
                for axis, k in ((0, oy), (1, ox)):
                    for _ in range(k):
                        g = np.gradient(g, axis=axis)
                return g

        if fw.order == 1:
            out[..., c] = np.hypot(d(1, 0), d(0, 1))
        else:
            out[..., c] = np.sqrt(d(2, 0) ** 2 + d(0, 2) ** 2 + 2.0 * d(1, 1) ** 2)
    return out


def _reach(fw: Framework) -> int:
    """Pixels a clipped pixel's value reaches through the smoothing and the derivatives."""
    if fw.order == 0 and fw.sigma == 0:
        return 0
    return int(np.ceil(GAUSSIAN_TRUNCATE * fw.sigma)) + fw.order


def _usable(image: np.ndarray, fw: Framework) -> np.ndarray:
    """Pixels that may vote: unclipped, and out of a clipped pixel's reach."""
    ok = (image[..., 0] < CLIPPED) & (image[..., 1] < CLIPPED) & (image[..., 2] < CLIPPED)
    reach = _reach(fw)
    if reach > 0 and not ok.all():
        from scipy.ndimage import binary_erosion

        # Square: a separable Gaussian reaches as far along a diagonal as along an axis.
        ok = binary_erosion(ok, np.ones((3, 3), bool), iterations=reach, border_value=1)
    return ok


def _check_region(region, shape) -> np.ndarray | None:
    if region is None:
        return None
    region = np.asarray(region, dtype=bool)
    if region.shape != shape:
        raise ColourGymError(f"region shape {region.shape} does not match the frame {shape}")
    return region


def _norm(values: np.ndarray, p: float) -> np.ndarray:
    """Each column's Minkowski ``p``-mean of ``values`` (rows: pixels), green = 1."""
    if np.isinf(p):
        est = values.max(axis=0)
    elif p == 1:
        est = values.mean(axis=0)
    else:
        # Scaled by the largest value first so that high powers do not underflow.
        top = max(float(values.max()), 1e-300)
        est = top * np.mean((values / top) ** p, axis=0) ** (1.0 / p)
    est = np.maximum(est, 1e-9)
    return est / est[1]


def _plain(image: np.ndarray, ok: np.ndarray, p: float) -> np.ndarray:
    """:func:`_norm` of the decoded codes of ``image`` where ``ok``, by their histograms."""
    table = _decode_table()
    whole = ok.all()
    hist = np.stack([
        np.bincount((image[..., c].ravel() if whole else image[..., c][ok]), minlength=256)
        for c in range(3)
    ]).astype(np.float64)  # fmt: skip
    n = hist[0].sum()
    if np.isinf(p):
        est = table[[int(np.flatnonzero(h)[-1]) for h in hist]]
    elif p == 1:
        est = hist @ table / n
    else:
        top = max(float(table[max(int(np.flatnonzero(h)[-1]) for h in hist)]), 1e-300)
        est = top * (hist @ (table / top) ** p / n) ** (1.0 / p)
    est = np.maximum(est, 1e-9)
    return est / est[1]


def _estimate(image, responses, fw: Framework, usable, region) -> np.ndarray:
    """The estimate from the usable pixels of ``region`` (``None``: the frame).

    ``responses`` is ``None`` for a plain norm of the values (by their histograms).
    """
    ok = usable if region is None else usable & region
    if not ok.any():
        # A frame blown out everywhere still has a colour: use every pixel of the region.
        ok = np.ones(image.shape[:2], bool) if region is None else region
        if not ok.any():
            raise ColourGymError("the region selects no pixel")
    if responses is None:
        return _plain(image, ok, fw.p)
    return _norm(np.abs(responses[ok]), fw.p)


def estimate_regions(image: np.ndarray, regions, method: str | Framework = "grey-world"):
    """The light's colour, green = 1, in each of ``regions``, ``(n, 3)``.

    Each region is a ``(height, width)`` bool mask, or ``None`` for the whole frame; the
    frame's derivatives and its usable pixels are computed once for all of them.
    :func:`estimate_light` and :func:`estimate_lights` are this for one region and for the
    regions around objects.
    """
    fw = _check_method(method)
    image = _check_frame(image)
    regions = [_check_region(r, image.shape[:2]) for r in regions]
    responses = None if fw.order == 0 and fw.sigma == 0 else _responses(linear_frame(image), fw)
    usable = _usable(image, fw)
    return np.stack([_estimate(image, responses, fw, usable, r) for r in regions]).reshape(-1, 3)


def estimate_light(
    image: np.ndarray, method: str | Framework = "grey-world", *, region: np.ndarray | None = None
) -> np.ndarray:
    """The light's colour in the frame's linear RGB, green = 1, ``(3,)``.

    Parameters
    ----------
    image
        The camera's 8-bit sRGB frame, ``(height, width, 3)`` uint8.
    method
        A name in :data:`CONSTANCY` (a classical estimator of :data:`ESTIMATORS`, or
        :data:`LEARNED`, the estimator shipped with colourgym: :func:`learned_illuminant`),
        or a :class:`Framework`.
    region
        ``(height, width)`` bool: estimate from these pixels only (the derivatives are
        still taken on the whole frame). ``None``: the whole frame. Not with the learned
        estimator, which is of frames.

    Raises
    ------
    ColourGymError
        For an unknown method, a frame of the wrong shape or type, or a region that leaves
        no usable pixel.
    """
    if isinstance(method, str) and method == LEARNED:
        if region is not None:
            raise ColourGymError(
                f"the {LEARNED} estimator is of a frame's light, not of a region's; use a "
                f"classical one for regions: {', '.join(ESTIMATORS)}"
            )
        return learned_illuminant().predict([image])[0]
    return estimate_regions(image, [region], method)[0]


def region_around(mask: np.ndarray, grow: float = 1.0) -> np.ndarray:
    """The bounding box of ``mask`` grown by ``grow`` times its size on every side, as a mask.

    An object with its surround: what a local estimate of the light on it looks at.
    """
    mask = np.asarray(mask, dtype=bool)
    if mask.ndim != 2 or not mask.any():
        raise ColourGymError("an object's region needs a 2-D mask with at least one pixel")
    if not grow >= 0:
        raise ColourGymError(f"grow must be >= 0, got {grow!r}")
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    h, w = mask.shape
    dy = int(np.ceil(grow * (rows[-1] - rows[0] + 1)))
    dx = int(np.ceil(grow * (cols[-1] - cols[0] + 1)))
    out = np.zeros_like(mask)
    out[max(rows[0] - dy, 0) : min(rows[-1] + dy + 1, h),
        max(cols[0] - dx, 0) : min(cols[-1] + dx + 1, w)] = True  # fmt: skip
    return out


def estimate_lights(
    image: np.ndarray, masks: np.ndarray, method: str | Framework = "grey-world", *,
    grow: float = 1.0,
) -> np.ndarray:  # fmt: skip
    """The light on each object, estimated from its region (:func:`region_around`), ``(n, 3)``.

    ``masks`` is ``(n, height, width)`` bool, one per object, each selecting a pixel.
    """
    _check_method(method)
    image = _check_frame(image)
    masks = np.asarray(masks, dtype=bool)
    if masks.ndim != 3 or masks.shape[1:] != image.shape[:2]:
        raise ColourGymError(
            f"masks of shape {masks.shape} do not match the frame {image.shape[:2]}"
        )
    return estimate_regions(image, [region_around(m, grow) for m in masks], method)


def _unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    if v.shape[-1] != 3:
        raise ColourGymError(f"a light's colour has three channels, got shape {v.shape}")
    if np.any(v <= 0):
        raise ColourGymError("a light's colour must be positive in every channel")
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cos = np.clip((_unit(a) * _unit(b)).sum(axis=-1), -1.0, 1.0)
    return np.degrees(np.arccos(cos))


def recovery_error(estimate, truth) -> np.ndarray:
    """Degrees between the estimated and the true light's RGB (rows of ``(..., 3)``)."""
    return _angle(estimate, truth)


def reproduction_error(estimate, truth) -> np.ndarray:
    """Degrees between a white corrected by the estimate and a true white.

    The angle of ``truth / estimate`` to ``(1, 1, 1)`` (Finlayson and Zakizadeh 2014): unlike
    the recovery error, it does not change when the camera's channels are scaled.
    """
    ratio = np.asarray(truth, dtype=np.float64) / np.asarray(estimate, dtype=np.float64)
    return _angle(ratio, np.ones_like(ratio))


#: Horizontal bands of the thumbnail whose mean colour and level the statistics hold: a
#: RobotX frame is sky above, water below, the objects between, the sun's glow near the
#: horizon.
N_BANDS = 10
#: A thumbnail pixel stands out of its row (an object, not the sky or the water, which
#: change slowly along a row) where its log RGB is this far from the row's median, summed
#: over the channels.
FOREGROUND_STEP = 0.25
_LUMA = np.array([0.2126, 0.7152, 0.0722])


def log_chroma(rgb) -> np.ndarray:
    """``(..., 2)``: ``log(g / r)`` and ``log(g / b)`` of positive RGB rows."""
    rgb = np.maximum(np.asarray(rgb, dtype=np.float64), 1e-6)
    return np.stack([np.log(rgb[..., 1] / rgb[..., 0]), np.log(rgb[..., 1] / rgb[..., 2])], -1)


def from_log_chroma(uv) -> np.ndarray:
    """RGB with green = 1 of ``(..., 2)`` log-chroma: the inverse of :func:`log_chroma`."""
    uv = np.asarray(uv, dtype=np.float64)
    return np.stack([np.exp(-uv[..., 0]), np.ones(uv.shape[:-1]), np.exp(-uv[..., 1])], -1)


def frame_statistics(image: np.ndarray, region: np.ndarray | None = None) -> np.ndarray:
    """What the learned estimator sees of a frame (or of a region of it), ``(d,)``.

    From a thumbnail (every :func:`thumb_stride`-th pixel; "usable": unclipped and not
    black): the log-chroma of its usable pixels' grey world, white patch and shades of
    grey, and of its edges' (absolute differences to the next pixel, as the grey edge
    uses) mean and 6-norm; the 5th, 50th and 95th percentiles of its usable pixels'
    log-chroma; the logarithm of their mean and 99th-percentile luminance
    (:data:`N_SIMPLE` values in all). Then where in the frame the colours are: the
    log-chroma and log luminance of the mean of each of :data:`N_BANDS` horizontal bands
    (:func:`_band_statistics`), and of the pixels that stand out of their row, the
    objects (:func:`_foreground_statistics`).

    With ``region`` the simple statistics of the region's pixels follow (from its bounding
    box at a step that leaves about 1,200 pixels), and where the box is: its centre's row
    and column and its height and width, as fractions of the frame's.
    """
    image = _check_frame(image)
    stride = thumb_stride(image.shape[1])
    thumb = _channel_first(image[::stride, ::stride])
    linear, ok = _decode(thumb)
    parts = [_simple(thumb, linear, ok), _band_statistics(linear, ok),
             _foreground_statistics(thumb, linear, ok)]  # fmt: skip
    if region is not None:
        region = _check_region(region, image.shape[:2])
        assert region is not None  # as it was given
        rows, cols = np.flatnonzero(region.any(axis=1)), np.flatnonzero(region.any(axis=0))
        if not len(rows):
            raise ColourGymError("the region selects no pixel")
        box = image[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1]
        step = max(1, int(np.sqrt(box.shape[0] * box.shape[1] / 1200)))
        codes = _channel_first(box[::step, ::step])
        h, w = region.shape
        where = [(rows[0] + rows[-1] + 1) / (2 * h), (cols[0] + cols[-1] + 1) / (2 * w),
                 (rows[-1] + 1 - rows[0]) / h, (cols[-1] + 1 - cols[0]) / w]  # fmt: skip
        parts += [_simple(codes, *_decode(codes)), np.array(where, dtype=np.float64)]
    return np.concatenate(parts)


#: How many of :func:`frame_statistics`' values are the simple ones (of the frame, or of a
#: region).
N_SIMPLE = 18


def _channel_first(thumb: np.ndarray) -> np.ndarray:
    # Channel-first, so that every reduction runs along contiguous memory.
    return np.ascontiguousarray(np.moveaxis(thumb, 2, 0))


def _decode(codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Channel-first codes' linear values, and which pixels are usable (unclipped, not black)."""
    usable = cast("np.ndarray", ((codes < CLIPPED) & (codes > 0)).all(axis=0))
    return _decode_table()[codes], usable


def _sixth_mean(values: np.ndarray) -> np.ndarray:
    """Each row's Minkowski 6-mean (the power by multiplications: faster than ``**``)."""
    sq = values * values
    return (np.einsum("ij,ij->i", sq * sq, sq) / values.shape[1]) ** (1 / 6)


def _log_chroma_rows(rgb: np.ndarray) -> np.ndarray:
    """:func:`log_chroma` of channel-first ``(3, m)`` values, as ``(2, m)``."""
    rgb = np.maximum(rgb, 1e-6)
    log = np.log(rgb)
    return np.stack([log[1] - log[0], log[1] - log[2]])


def _percentiles(values: np.ndarray, qs) -> np.ndarray:
    """``np.percentile(values, qs, axis=-1)`` (linear), by one partial sort: ``(len(qs), ...)``."""
    n = values.shape[-1]
    h = (n - 1) * np.asarray(qs, dtype=np.float64) / 100.0
    lo = np.floor(h).astype(np.int64)
    hi = np.minimum(lo + 1, n - 1)
    part = np.partition(values, np.unique(np.concatenate([lo, hi])), axis=-1)
    a, b = np.take(part, lo, axis=-1), np.take(part, hi, axis=-1)
    out = a + (h - lo) * (b - a)
    return np.moveaxis(out, -1, 0)


def _colour_and_level(rgb: np.ndarray) -> np.ndarray:
    """``(3, k)`` channel-first means to ``(k, 3)``: their log-chroma and log luminance."""
    rgb = np.maximum(rgb, 1e-6)
    return np.column_stack([_log_chroma_rows(rgb).T, np.log(np.maximum(_LUMA @ rgb, 1e-6))])


def _simple(codes: np.ndarray, linear: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """The :data:`N_SIMPLE` simple statistics of channel-first codes and their linear values."""
    lifted = bool(ok.sum() < 8)  # too few usable pixels: every pixel, lifted off zero
    table = _decode_table() + 1e-4 if lifted else _decode_table()
    if lifted:
        usable = codes.reshape(3, -1)
    else:
        usable = np.take(codes.reshape(3, -1), np.flatnonzero(ok), axis=1)
    # The pixels' norms from their codes' histograms: 256 values a channel, not thousands.
    hist = np.stack([np.bincount(c, minlength=256) for c in usable]).astype(np.float64)
    n = usable.shape[1]
    sq = table * table
    plain = np.stack([hist @ table / n, table[[int(np.flatnonzero(h)[-1]) for h in hist]],
                      (hist @ (sq * sq * sq) / n) ** (1 / 6)], axis=1)  # fmt: skip
    pixels = table[usable]
    summaries = _log_chroma_rows(np.concatenate([plain, _edge_norms(linear, pixels)], axis=1))
    log = _log_table(lifted)[usable]
    uv = np.stack([log[1] - log[0], log[1] - log[2]])
    luma = _LUMA @ pixels
    spread = _percentiles(uv, [5.0, 50.0, 95.0]).ravel()
    # With a fixed exposure the level is a cue too: the sun low in the sky is dim.
    level = np.log(np.maximum([luma.mean(), _percentiles(luma, [99.0])[0]], 1e-6))
    return np.concatenate([summaries.T.ravel(), spread, level])


@lru_cache(maxsize=4)
def _log_table(lifted: bool = False, floor: float = 1e-6) -> np.ndarray:
    """The logarithm of each code's linear value (``lifted``: plus 1e-4), at least ``floor``."""
    return np.log(np.maximum(_decode_table() + (1e-4 if lifted else 0.0), floor))


def _edge_norms(linear: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """``(3, 2)``: the mean and the 6-norm of the thumbnail's edges, in each channel.

    Edges are the absolute differences to the next pixel down and to the right, where
    every channel's is above 1e-4 (a step in one channel alone is noise or clipping); with
    fewer than eight such edges, the ``pixels``' norms stand in for them.
    """
    s1, s6, n = np.zeros(3), np.zeros(3), 0
    for axis in (1, 2):
        edges = np.abs(np.diff(linear, axis=axis)).reshape(3, -1)
        keep = (edges.min(axis=0) > 1e-4).astype(np.float64)
        sq = edges * edges
        s1, s6, n = s1 + edges @ keep, s6 + (sq * sq * sq) @ keep, n + keep.sum()
    if n < 8:
        return np.stack([pixels.mean(axis=1), _sixth_mean(pixels)], axis=1)
    return np.stack([s1 / n, (s6 / n) ** (1 / 6)], axis=1)


def _band_statistics(linear: np.ndarray, ok: np.ndarray, n_bands: int = N_BANDS) -> np.ndarray:
    """``(3 * n_bands,)``: each horizontal band's usable mean, as log-chroma and log luminance.

    ``linear`` is a channel-first ``(3, h, w)`` thumbnail's linear values, ``ok`` its usable
    pixels. Row ``i`` of ``h`` is in band ``i * n_bands // h``, top first; a band with no
    usable pixel (or no row: a thumbnail of fewer rows than bands) takes the thumbnail's
    mean. The log-chroma of every band first, then the levels.
    """
    h = linear.shape[1]
    member = (np.arange(h) * n_bands // h)[None] == np.arange(n_bands)[:, None]
    sums = member @ np.einsum("chw,hw->hc", linear, ok.astype(np.float64))
    counts = member @ ok.sum(axis=1).astype(np.float64)
    whole = sums.sum(axis=0) / max(counts.sum(), 1.0)
    means = np.where(counts[:, None] > 0, sums / np.maximum(counts, 1.0)[:, None], whole)
    out = _colour_and_level(means.T)
    return np.concatenate([out[:, :2].ravel(), out[:, 2]])


def _foreground_statistics(codes: np.ndarray, linear: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """``(12,)``: the colour of the thumbnail's pixels that stand out of their row.

    A usable pixel stands out where its log RGB is :data:`FOREGROUND_STEP` or more from its
    row's median (summed over the channels): the objects, lit by the sun and the sky
    together as the water and the sky are not. Their share of the thumbnail; the
    log-chroma and log luminance of their mean, of the mean of their brightest quarter
    (faces to the sun) and of their darkest quarter (faces from it); the median of their
    log-chroma. With fewer than three such pixels, of every usable pixel.
    """
    logs = _log_table(floor=1e-4)
    log = logs[codes]
    # The median of a row's logarithms is the logarithm of its codes' median (the table
    # rises with the code), and a partial sort of bytes is the cheaper.
    w = codes.shape[2]
    middle = sorted({(w - 1) // 2, w // 2})
    centre = logs[np.partition(codes, middle, axis=2)[..., middle]].mean(axis=2)
    step = np.abs(log - centre[..., None]).sum(axis=0)
    fg = (step > FOREGROUND_STEP) & ok
    share = fg.mean()
    if fg.sum() < 3:
        fg = ok if ok.sum() >= 3 else np.ones_like(ok)
    px = np.take(linear.reshape(3, -1), np.flatnonzero(fg), axis=1)
    luma = _LUMA @ px
    n = px.shape[1]
    k = max(1, n // 4)
    order = np.argpartition(luma, [k - 1, n - k]) if n > 1 else np.zeros(1, np.int64)
    means = np.stack([px.mean(axis=1), px[:, order[n - k :]].mean(axis=1),
                      px[:, order[:k]].mean(axis=1)], axis=1)  # fmt: skip
    median = _percentiles(_log_chroma_rows(px), [50.0])[0]
    return np.concatenate([[share], _colour_and_level(means).ravel(), median])


class LearnedIlluminant(BaseEstimator):
    """The light's colour regressed from frame statistics, fitted on frames of known light.

    The statistics are :func:`frame_statistics`: the log-chroma of simple estimates (as
    Cheng et al. 2015 regress from) and of the pixels' spread, the level, and where the
    colours are in the frame (horizontal bands, the pixels that stand out of their row);
    the regression is kernel ridge with an RBF kernel on the standardised statistics, to
    the light's log-chroma. Fitted on simulated frames, whose light the simulator knows, it
    learns what the scenes it will see look like under each light: the sky and the water's
    colour from the zenith to the horizon, the objects' sunlit and shaded faces.

    Parameters
    ----------
    regions
        Estimate the light on an object from its region and the frame (``predict`` takes
        ``regions``), not the frame's.
    alpha
        Ridge penalty.
    gamma
        RBF kernel width, per standardised statistic; ``None`` for ``1 / n_statistics``.

    Attributes
    ----------
    n_statistics_ : int
        Length of the statistics vector it was fitted on.
    """

    def __init__(self, *, regions: bool = False, alpha: float = 1e-2, gamma: float | None = None):
        self.regions = regions
        self.alpha = alpha
        self.gamma = gamma

    def _statistics(self, images, regions) -> np.ndarray:
        images = list(images)
        if self.regions:
            if regions is None or len(regions) != len(images):
                raise ColourGymError(
                    "this estimator is of objects' lights: pass one region per image"
                )
            pairs = zip(images, regions, strict=True)
            return np.array([frame_statistics(im, r) for im, r in pairs])
        if regions is not None:
            raise ColourGymError("this estimator is of frames' lights: it takes no regions")
        return np.array([frame_statistics(im) for im in images])

    def fit(self, images, lights, regions=None):
        """Fit on frames (8-bit sRGB) and their lights (``(n, 3)`` linear RGB)."""
        return self.fit_statistics(self._statistics(images, regions), lights)

    def fit_statistics(self, X, lights):
        """Fit on precomputed :func:`frame_statistics` rows ``X`` and their lights."""
        from sklearn.kernel_ridge import KernelRidge

        X = np.asarray(X, dtype=np.float64)
        lights = np.asarray(lights, dtype=np.float64)
        if X.ndim != 2 or len(X) != len(lights) or len(X) < 2:
            raise ColourGymError(
                f"need at least two frames with one light each, got {X.shape} and {lights.shape}"
            )
        if not self.alpha > 0:
            raise ColourGymError(f"alpha must be > 0, got {self.alpha!r}")
        self.mean_ = X.mean(axis=0)
        self.scale_ = np.where(X.std(axis=0) > 1e-9, X.std(axis=0), 1.0)
        gamma = 1.0 / X.shape[1] if self.gamma is None else float(self.gamma)
        self.model_ = KernelRidge(alpha=self.alpha, kernel="rbf", gamma=gamma)
        target = log_chroma(lights)
        self.offset_ = target.mean(axis=0)
        self.model_.fit((X - self.mean_) / self.scale_, target - self.offset_)
        # In C order, as a model file loads it (some scikit-learn releases leave it in Fortran
        # order, and the product then rounds otherwise): a saved estimator names as this one.
        self.model_.dual_coef_ = np.ascontiguousarray(self.model_.dual_coef_)
        # Each training row's squared norm, for the kernel at prediction time.
        self.fit_norms_ = (self.model_.X_fit_**2).sum(axis=1)
        self.n_statistics_ = X.shape[1]
        return self

    def predict_statistics(self, X) -> np.ndarray:
        """Lights, green = 1, ``(n, 3)``, of precomputed statistics rows."""
        check_is_fitted(self)
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        if X.shape[1] != self.n_statistics_:
            raise ColourGymError(
                f"statistics have {X.shape[1]} columns but the estimator was fitted on "
                f"{self.n_statistics_}"
            )
        Z = (X - self.mean_) / self.scale_
        # The kernel ridge's prediction, written out: scikit-learn's checks cost more than
        # the arithmetic for a frame at a time.
        d2 = (Z * Z).sum(axis=1)[:, None] + self.fit_norms_[None] - 2.0 * Z @ self.model_.X_fit_.T
        weights = np.exp(-self.model_.gamma * np.maximum(d2, 0.0))
        return from_log_chroma(weights @ self.model_.dual_coef_ + self.offset_)

    def predict(self, images, regions=None) -> np.ndarray:
        """The light of each frame (or each object's region), green = 1, ``(n, 3)``."""
        return self.predict_statistics(self._statistics(images, regions))

    #: The arrays :meth:`to_arrays` gives: name, dtype and number of dimensions.
    ARRAYS = LEARNED_ARRAYS

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The fitted estimator as plain arrays (:data:`ARRAYS`), for a file that holds no code.

        ``params`` is ``[alpha, gamma, regions]`` (the kernel's width as fitted, regions as 0
        or 1). :meth:`from_arrays` reads them back.
        """
        check_is_fitted(self)
        return {
            "mean": self.mean_, "scale": self.scale_, "offset": self.offset_,
            "X_fit": np.asarray(self.model_.X_fit_, dtype=np.float64),
            "dual_coef": np.asarray(self.model_.dual_coef_, dtype=np.float64),
            "params": np.array([self.alpha, self.model_.gamma, float(self.regions)]),
        }  # fmt: skip

    @classmethod
    def from_arrays(cls, arrays, where: str = "the learned estimator's arrays"):
        """The estimator :meth:`to_arrays` gave, its arrays checked (``where`` names them)."""
        from sklearn.kernel_ridge import KernelRidge

        missing = sorted(set(cls.ARRAYS) - set(arrays))
        if missing:
            raise ColourGymError(f"{where} lack {', '.join(missing)}")
        got = {}
        for name, (dtype, ndim) in cls.ARRAYS.items():
            a = np.asarray(arrays[name])
            if a.dtype != np.dtype(dtype) or a.ndim != ndim or not np.all(np.isfinite(a)):
                raise ColourGymError(
                    f"{where}: {name!r} must be finite {dtype} of {ndim} dimension(s), got "
                    f"{a.dtype} of shape {a.shape}"
                )
            got[name] = a
        n, d = got["X_fit"].shape
        params = got["params"] if got["params"].shape == (3,) else np.full(3, np.nan)
        alpha, gamma, regions = (float(v) for v in params)
        if (
            any(got[k].shape != (d,) for k in ("mean", "scale")) or got["offset"].shape != (2,)
            or got["dual_coef"].shape != (n, 2) or n < 2 or not alpha > 0 or not gamma > 0
            or regions not in (0.0, 1.0) or np.any(got["scale"] <= 0)
        ):  # fmt: skip
            raise ColourGymError(
                f"{where} do not fit together: {n} training rows of {d} statistics, "
                f"dual_coef {got['dual_coef'].shape}, mean {got['mean'].shape}, scale "
                f"{got['scale'].shape}, offset {got['offset'].shape}, params {got['params']!r}"
            )
        expected = N_STATISTICS + (N_SIMPLE + 4 if regions else 0)
        if d != expected:
            raise ColourGymError(
                f"{where} are of {d} statistics; this colourgym's frame_statistics gives {expected}"
            )
        est = cls(regions=bool(regions), alpha=alpha, gamma=gamma)
        est.mean_, est.scale_, est.offset_ = got["mean"], got["scale"], got["offset"]
        est.model_ = KernelRidge(alpha=alpha, kernel="rbf", gamma=gamma)
        est.model_.X_fit_, est.model_.dual_coef_ = got["X_fit"], got["dual_coef"]
        est.fit_norms_ = (got["X_fit"] ** 2).sum(axis=1)
        est.n_statistics_ = d
        return est

    def save(self, path) -> None:
        """Write :meth:`to_arrays` to an ``.npz`` file of arrays alone (:func:`load_learned`)."""
        from pathlib import Path

        from colourgym.utils._files import write_atomic

        buf = io.BytesIO()
        arrays: dict[str, Any] = self.to_arrays()
        np.savez_compressed(buf, **arrays)
        write_atomic(Path(path), buf.getvalue())


#: Statistics of a whole frame (:func:`frame_statistics` without a region).
N_STATISTICS = N_SIMPLE + 3 * N_BANDS + 12


def load_learned(path) -> LearnedIlluminant:
    """A learned estimator from the ``.npz`` :meth:`LearnedIlluminant.save` wrote.

    Read with ``allow_pickle=False``: the file holds arrays only, and one that holds
    anything else, or arrays that do not fit together, is refused with one line.
    """
    import zipfile

    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except FileNotFoundError:
        raise ColourGymError(f"no learned estimator at {path}") from None
    except (ValueError, OSError, zipfile.BadZipFile, EOFError) as exc:
        raise ColourGymError(f"{path} is not a learned estimator's .npz file ({exc})") from None
    return LearnedIlluminant.from_arrays(arrays, where=str(path))


#: The estimators colourgym ships (:func:`learned_illuminant`), beside this module: of the
#: frames the camera takes, and of the thumbnails the patch sampler draws of the same scenes
#: (features mode, where no frame is rendered).
LEARNED_FILES = {
    "frames": "data/learned-illuminant.npz",
    "sampler": "data/learned-illuminant-sampler.npz",
}


@lru_cache(maxsize=2)
def learned_illuminant(of: str = "frames") -> LearnedIlluminant:
    """A learned estimator of a frame's light that colourgym ships (:data:`LEARNED`).

    ``of="frames"``: of a frame's statistics (:func:`frame_statistics`), what image mode,
    ``ColourNamer``, the lookup-table path and the ROS node use. ``of="sampler"``: of the
    statistics of the thumbnail the patch sampler draws of a scene (``PatchSampler(
    thumbnails=True)``), what features mode uses; fitted against the same rendered frames'
    true light, so both estimate the same light. Both are fitted by ``colourgym
    illuminant-report --save-estimators DIR`` (its defaults: 640x480 frames of totems, buoys,
    the dock and the delivery platform in each daylight regime, through the default camera,
    seeds from ``TRAIN_SEED_BASE``, disjoint from the report's held-out ones) and stored as
    plain arrays; their errors are the report's ``learned`` rows.
    """
    from importlib.resources import files

    if of not in LEARNED_FILES:
        raise ColourGymError(f"learned estimators are of {' or '.join(LEARNED_FILES)}, not {of!r}")
    return load_learned(files("colourgym.learners").joinpath(LEARNED_FILES[of]))


def learned_digest(of: str = "frames") -> str:
    """The SHA-256 of a shipped estimator's arrays, in :data:`LearnedIlluminant.ARRAYS` order."""
    return arrays_digest(learned_illuminant(of).to_arrays())


def arrays_digest(arrays) -> str:
    """SHA-256 over a learned estimator's arrays (names, dtypes, shapes and bytes)."""
    import hashlib

    h = hashlib.sha256()
    for name in LearnedIlluminant.ARRAYS:
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape}:".encode())
        h.update(a.tobytes())
    return h.hexdigest()
