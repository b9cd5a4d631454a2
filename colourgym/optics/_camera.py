"""Light to camera signal: raw RGB through the sensor, white balance, correction, sRGB."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal, cast

import numpy as np

from colourgym.scene._spectral import (
    WAVELENGTHS,
    camera_sensitivities,
    daylight_spd,
    observer_cmfs,
)
from colourgym.utils._channels import by_channel
from colourgym.utils._errors import ColourGymError, require

if TYPE_CHECKING:
    from concurrent.futures import Executor

_LUT_SIZE = 65536
#: Pixels in each band of rows that :meth:`CameraPipeline.frame8` takes at a time: about
#: half a megabyte of raw signal, what a core's cache holds beside its temporaries.
_BAND_PIXELS = 20480

#: Pixels in each band that :meth:`CameraPipeline.highlight` takes at a time.
_HIGHLIGHT_BAND = 16384
#: White-balance modes; the last three are computed from the frame.
WHITE_BALANCES = ("daylight", "scene", "grey-world", "shades-of-grey", "white-patch")
#: The white-patch white balance's bright level: each channel's value above which this share
#: of the frame's pixels lies (its 99th percentile, as the learners' ``white-patch``
#: constancy): a robust form of the frame's maximum (Land's white patch), so that one hot
#: pixel does not set the balance.
WHITE_PATCH_SHARE = 0.01
#: Exposure modes; the last three are metered on the frame.
EXPOSURE_MODES = ("auto", "fixed", "average", "centre-weighted", "matrix")
#: The exposure modes metered on the frame.
METERED_MODES = ("average", "centre-weighted", "matrix")
#: What ``exposure_mode=None`` (the default) meters with in each :attr:`Scene.environment`.
DEFAULT_EXPOSURE = {"sea": "matrix", "room": "auto"}
#: Minkowski order of shades-of-grey white balance (Finlayson and Trezzi 2004 found 6 best).
SHADES_OF_GREY_P = 6.0
#: Raw green a metered frame's mean is brought to (at ``exposure`` 0.8): middle grey.
METERED_GREY = 0.18
#: The matrix meter's range below the frame's mean green: darker pixels read as this share of
#: it (ten stops down), so that a black pixel does not take the log mean to nothing.
METER_FLOOR = 2.0**-10
#: The matrix meter's highlight protection: the share of the frame's brightest pixels (each
#: pixel's brightest channel through the daylight preset) whose mean is kept at or below
#: ``exposure`` (0.8 by default, a fifth below the clip). Fewer than 1 % of the pixels can
#: then clip (the sun's glint, its glow or a glossy highlight may), while a sunlit white or
#: the sky stays clear of it; a mean over them, unlike their least (a percentile), does not
#: jump when an object's bright face covers a little more or less than that share.
HIGHLIGHT_SHARE = 0.01
#: The most the matrix meter's highlight protection takes away from the exposure its log mean
#: gives: a factor of 4, two stops. With the sun's glint or glow over more than 1 % of the
#: frame, an unbounded protection would sink the rest of it into the dark, where a camera
#: lets the glint clip instead.
MATRIX_MAX_CUT = 4.0
#: The statistics of a frame that :meth:`CameraPipeline.frame_means` computes.
_FRAME_STATISTICS = ("mean", "centre", "minkowski", "bright", "log_mean", "highlight")
#: Standard deviation of the centre-weighted meter's Gaussian, in units of half the image
#: height (about 60 % of the weight within the central half of the frame).
CENTRE_SIGMA = 0.5


def centre_weights(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The centre-weighted meter's weight at image coordinates ``x``, ``y``.

    Coordinates are in units of half the image height from its centre (``y`` within -1-1).
    """
    return np.exp(-(np.square(x) + np.square(y)) / (2.0 * CENTRE_SIGMA**2))


def top_mean(values: np.ndarray, share: float, weights: np.ndarray | None = None):
    """The mean of the largest ``values`` that make up ``share`` of their (signed) weight.

    Each value stands for its weight (1 if ``weights`` is ``None``; a negative weight takes
    that much of its value away). Taken from the largest down until the weight reaches
    ``share`` of the total, the last one for the part of its weight that fills it: unlike a
    percentile, the mean moves little when a value's weight moves a little. With
    ``weights``, ``values`` may be ``(rows, n)``: one mean per row.
    """
    values = np.asarray(values, dtype=float)
    if weights is None:
        values = values.ravel()
        n = share * len(values)
        k = min(int(math.ceil(n)), len(values))
        top = _largest(values, k)
        top, weights = np.sort(top)[::-1], np.ones(k)
    else:
        weights = np.broadcast_to(np.asarray(weights, dtype=float), values.shape)
        order = np.argsort(-values, axis=-1, kind="stable")
        top = np.take_along_axis(values, order, axis=-1)
        weights = np.take_along_axis(weights, order, axis=-1)
        n = share * weights.sum(axis=-1, keepdims=True)
    taken = np.diff(np.minimum(np.cumsum(weights, axis=-1), n), axis=-1, prepend=0.0)
    total = (taken * top).sum(axis=-1)
    out = total / np.maximum(np.reshape(n, np.shape(total)), 1e-300)
    return float(out) if np.ndim(out) == 0 else out


def _largest(values: np.ndarray, k: int) -> np.ndarray:
    """The ``k`` largest of ``values`` (1-D), in no order: those ``np.partition`` finds.

    Of a large array, first only those not below a level that at least ``k`` of them
    reach (from every 16th value, the level about ``2 k`` of all reach; NaN, which
    partition takes for the largest, is never below it; all of them where fewer than ``k``
    reach it): the same values, for a pass over them instead of a partition of them all.
    """
    size = len(values)
    if 0 < k and size >= 4096 and 16 * k <= size:
        sample = values[::16]
        j = min(len(sample), 2 * (k // 16) + 8)
        level = np.partition(sample, len(sample) - j)[len(sample) - j]
        above = values[~(values < level)]
        if len(above) >= k:
            return np.partition(above, len(above) - k)[len(above) - k :]
    return np.partition(values, size - k)[size - k :]


def _above_floor(green: np.ndarray) -> bool:
    """Whether every one of ``green`` (1-D) lies above the matrix meter's floor, surely.

    The floor is :data:`METER_FLOOR` times their mean as :func:`_column_means` sums it,
    in order; of positive numbers that sum and numpy's pairwise one are each within a
    relative ``n 2^-53`` of the exact sum, so the pairwise mean a millionth higher bounds
    it. Where all lie above that bound, the floor takes none of them, whatever it is to the
    last bit, and need not be summed.
    """
    if not len(green):
        return False
    least = float(green.min())
    if not least > 0.0:  # (NaN too)
        return False
    bound = float(green.mean()) * (1.0 + 1e-6) * METER_FLOOR
    return bool(np.isfinite(bound)) and least > max(bound, 1e-30)


def _column_means(values: np.ndarray) -> np.ndarray:
    """``values.mean(axis=0)`` of ``(n, c)`` values, the same to the last bit, faster.

    numpy sums along the outer axis of a C-ordered array row after row, one add per row for
    ``c`` numbers (some ten times slower than a column's sum for ``c = 3``); a cumulative sum
    down each column adds in the same order, a column at a time.
    """
    if not len(values):
        return values.mean(axis=0)
    return np.array([np.cumsum(values[:, i])[-1] for i in range(values.shape[1])]) / len(values)


@dataclass(frozen=True)
class CameraModel:
    """A camera's colour pipeline.

    Attributes
    ----------
    sensor
        Name of spectral sensitivities shipped with colour-science.
    white_balance
        ``"daylight"``: fixed gains for daylight of ``white_balance_cct``, whatever the scene's
        light (a camera set to its daylight preset; other light gives a colour cast).
        ``"scene"``: the preset that matches the scene's light (a white surface comes out
        neutral). Automatic, from the frame as a camera does it: ``"grey-world"``, gains that
        make the frame's mean neutral (Buchsbaum 1980); ``"shades-of-grey"``, its Minkowski
        mean of order :data:`SHADES_OF_GREY_P` (Finlayson and Trezzi 2004); ``"white-patch"``,
        its brightest pixels, each channel's level above which :data:`WHITE_PATCH_SHARE` of
        the frame lies (Land's white patch, max-RGB, in a percentile form; the sun's glint
        and the glow about it, when in view, are the brightest and so set it).
    white_balance_cct
        Colour temperature of the fixed preset (2500-25000 K: CIE daylight from 4000 K, a
        Planckian light below); the colour correction is fitted for it.
    exposure_mode
        ``None`` (the default): a camera's own meter for the scene, :data:`DEFAULT_EXPOSURE`:
        ``"matrix"`` at sea, ``"auto"`` in a room (the webcam's card fills half its frame, so
        a frame meter would let the card's own lightness set its exposure: a brown card
        metered up towards orange, a white one down towards grey). ``"auto"``: an incident
        meter, a perfect white facing the light reaches ``exposure`` (the default at sea
        before the matrix meter). ``"fixed"``: the exposure that does so in bright daylight
        (sun and sky irradiance 1.3), kept whatever the light, so dusk comes out dark.
        Metered on the frame, sky, water and all: ``"average"``, the frame's mean green
        reaches :data:`METERED_GREY` times ``exposure`` over 0.8; ``"centre-weighted"``, the
        same for a mean weighted by a Gaussian of :data:`CENTRE_SIGMA` about the centre;
        ``"matrix"``, the frame's log mean green (its geometric mean, as a meter reading in
        stops averages) to the same level, with highlight protection: no more exposure than
        keeps the mean of the frame's brightest 1 % (:data:`HIGHLIGHT_SHARE`, each pixel's
        brightest channel through the daylight preset) at ``exposure``, nor less than the
        log mean's over :data:`MATRIX_MAX_CUT`. A bright sky behind the objects then darkens
        them.
    exposure
        Raw level (green) of a perfect white in full light; 1 would clip.
    read_noise, shot_noise
        Standard deviations of additive and signal-dependent noise on the raw signal.
    jpeg_quality
        Encode each frame as a JPEG of this quality (1-100) and decode it, as a streaming
        camera does; ``None`` for none.
    """

    sensor: str = "Nikon 5100 (NPL)"
    white_balance: Literal["daylight", "scene", "grey-world", "shades-of-grey", "white-patch"] = (
        "daylight"
    )
    white_balance_cct: float = 5500.0
    exposure_mode: Literal["auto", "fixed", "average", "centre-weighted", "matrix"] | None = None
    exposure: float = 0.8
    read_noise: float = 0.002
    shot_noise: float = 0.006
    jpeg_quality: int | None = None

    def __post_init__(self) -> None:
        if self.white_balance not in WHITE_BALANCES:
            raise ColourGymError(
                f"unknown white_balance {self.white_balance!r}; valid: " + ", ".join(WHITE_BALANCES)
            )
        if self.exposure_mode is not None and self.exposure_mode not in EXPOSURE_MODES:
            raise ColourGymError(
                f"unknown exposure_mode {self.exposure_mode!r}; valid: "
                + ", ".join(EXPOSURE_MODES)
                + " or None (matrix at sea, auto in a room)"
            )
        if not (0.05 <= self.exposure <= 1.0):
            raise ColourGymError(f"exposure must be within [0.05, 1], got {self.exposure}")
        if not (2500.0 <= self.white_balance_cct <= 25000.0):
            raise ColourGymError(
                f"white_balance_cct must be within 2500-25000 K, got {self.white_balance_cct}"
            )
        if self.read_noise < 0 or self.shot_noise < 0:
            raise ColourGymError("noise levels must be >= 0")
        if self.jpeg_quality is not None and not (1 <= self.jpeg_quality <= 100):
            raise ColourGymError(f"jpeg_quality must be within 1-100, got {self.jpeg_quality}")


class CameraPipeline:
    """The numeric pipeline of a :class:`CameraModel`, with its matrices precomputed.

    Raw signals are in units where a perfect white lit by the white-balance preset's daylight at
    irradiance 1 gives a green raw value of 1.
    """

    def __init__(self, model: CameraModel = CameraModel()) -> None:
        self.model = model
        self.sensitivities = camera_sensitivities(model.sensor)
        preset = daylight_spd(model.white_balance_cct)
        white_raw = preset @ self.sensitivities
        self._norm = float(white_raw[1])
        #: Sensitivities in raw units: the raw RGB of light ``spd`` is ``spd @ response``.
        self.response = self.sensitivities / self._norm
        self.white_balance = white_raw[1] / white_raw
        self.preset = preset

    def raw(self, reflectance: np.ndarray, spd: np.ndarray) -> np.ndarray:
        """Raw RGB of surfaces under a light, shape ``(..., 3)``.

        Parameters
        ----------
        reflectance
            Reflectances, shape ``(..., 81)``; pass ones for the light itself.
        spd
            Spectral irradiance of the light, shape ``(81,)``.
        """
        return (np.asarray(reflectance) * spd) @ self.sensitivities / self._norm

    @cached_property
    def correction(self) -> np.ndarray:
        """3x3 matrix from white-balanced raw to linear sRGB, fitted on the ColorChecker.

        Fitted by least squares (Cheung 2004) on the 24 ColorChecker N Ohta reflectances
        under the preset daylight; the targets are their CIE XYZ under that daylight,
        adapted to D65 (Bradford) and converted to linear sRGB.
        """
        colour = require("colour", "colour-science")
        from colourgym.scene._spectral import _on_grid  # the shared resampling helper

        patches = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
        refl = np.stack([_on_grid(sd) for sd in patches.values()])
        cmfs = observer_cmfs()
        xyz = (refl * self.preset) @ cmfs / float(self.preset @ cmfs[:, 1])
        white = self.preset @ cmfs / float(self.preset @ cmfs[:, 1])
        d65 = colour.xy_to_XYZ(colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"])
        xyz_d65 = colour.adaptation.chromatic_adaptation_VonKries(
            xyz, white, d65, transform="Bradford"
        )
        target = colour.XYZ_to_RGB(xyz_d65, "sRGB", apply_cctf_encoding=False)
        camera = self.raw(refl, self.preset) * self.white_balance
        return np.asarray(colour.characterisation.matrix_colour_correction(camera, target))

    def exposure_mode_for(self, indoors=False):
        """The exposure mode a scene gets: the model's, or :data:`DEFAULT_EXPOSURE`'s for it.

        ``indoors`` is whether the scene is in a room; an array of them gives an array of
        mode names.
        """
        mode = self.model.exposure_mode
        if isinstance(indoors, np.ndarray):
            if mode is not None:
                return np.full(indoors.shape, mode)
            return np.where(indoors, DEFAULT_EXPOSURE["room"], DEFAULT_EXPOSURE["sea"])
        if mode is not None:
            return mode
        return DEFAULT_EXPOSURE["room" if indoors else "sea"]

    def exposure_scale(self, sun, sky, indoors: bool = False) -> float:
        """Factor from scene raw to exposed raw, for an exposure mode set without the frame.

        ``"auto"`` brings a perfect white facing the sun, under the open sky, to the set level;
        ``"fixed"`` keeps the exposure of bright daylight (irradiance 1.3) whatever the light.
        ``indoors`` picks the default mode's (:meth:`exposure_mode_for`).
        """
        ones = np.ones_like(self.preset)
        mode = self.exposure_mode_for(indoors)
        if mode in METERED_MODES:
            raise ValueError(f"exposure_mode {mode!r} needs the frame: use frame_exposure")
        if mode == "auto":
            white = self.raw(ones, sun.irradiance * sun.spd + sky.irradiance * sky.spd)
        else:
            white = self.raw(ones, 1.3 * self.preset)
        return self.model.exposure / float(white[1])

    def metered(self, indoors=False) -> bool:
        """Whether the exposure of a scene (in a room, with ``indoors``) is metered on the frame."""
        return self.exposure_mode_for(bool(indoors)) in METERED_MODES

    @property
    def frame_white_balance(self) -> bool:
        """Whether the white balance is computed from the frame."""
        return self.model.white_balance in ("grey-world", "shades-of-grey", "white-patch")

    def metered_scale(self, mean_green) -> np.ndarray:
        """Exposure factor that brings a frame's metered mean green to the metered level."""
        target = METERED_GREY * self.model.exposure / 0.8
        return target / np.maximum(np.asarray(mean_green, dtype=float), 1e-12)

    def frame_exposure(self, means: dict, mode: str) -> np.ndarray:
        """The exposure factor of metered ``mode`` from :meth:`frame_means` (arrays work too).

        ``"average"`` and ``"centre-weighted"``: :meth:`metered_scale` of the mean green and
        of the centre-weighted one. ``"matrix"``: that of the log mean green (``log_mean``),
        cut to keep the frame's ``highlight`` at ``exposure``, by at most
        :data:`MATRIX_MAX_CUT`. The sun's glow and glint, when in view, weigh on a log mean
        far less than on the mean, so the frame is not sunk into the dark around them.
        """
        if mode not in METERED_MODES:
            raise ColourGymError(
                f"exposure_mode {mode!r} is not metered on the frame; metered: "
                + ", ".join(METERED_MODES)
            )
        if mode == "centre-weighted":
            return self.metered_scale(means["centre"])
        if mode == "average":
            return self.metered_scale(np.asarray(means["mean"], dtype=float)[..., 1])
        key = self.metered_scale(means["log_mean"])
        highlight = np.maximum(np.asarray(means["highlight"], dtype=float), 1e-12)
        protected = np.minimum(key, self.model.exposure / highlight)
        return np.maximum(protected, key / MATRIX_MAX_CUT)

    def highlight(self, raw: np.ndarray, executor: Executor | None = None) -> np.ndarray:
        """Each pixel's brightest channel in linear sRGB through the daylight preset, ``(...)``.

        What the matrix meter protects: where it passes 1 the pixel clips. It is taken with
        the preset's gains whatever the white balance, as a camera meters before balancing.
        ``executor`` (a thread pool) may take half of the bands: the same numbers.
        """
        raw = np.asarray(raw, dtype=float)
        m = self._highlight_map
        if raw.shape[-1:] != (3,) or raw.ndim < 2:
            r, g, b = raw[..., 0], raw[..., 1], raw[..., 2]
            out = r * m[0, 0] + g * m[1, 0] + b * m[2, 0]
            for c in (1, 2):  # channel by channel: faster than a product with a 3x3 matrix
                np.maximum(out, r * m[0, c] + g * m[1, c] + b * m[2, c], out=out)
            return out
        # The same, each column ``(r m0 + g m1) + b m2``, a band of pixels at a time into
        # buffers the processor's cache holds.
        flat = raw.reshape(-1, 3)
        out = np.empty(len(flat))

        def bands(starts: range) -> None:
            column, term = np.empty(_HIGHLIGHT_BAND), np.empty(_HIGHLIGHT_BAND)
            for start in starts:
                band = flat[start : start + _HIGHLIGHT_BAND]
                r, g, b = band[:, 0], band[:, 1], band[:, 2]
                n = len(band)
                best, col, t = out[start : start + n], column[:n], term[:n]
                for c in (0, 1, 2):
                    into = best if c == 0 else col
                    np.multiply(r, m[0, c], out=into)
                    np.multiply(g, m[1, c], out=t)
                    into += t
                    np.multiply(b, m[2, c], out=t)
                    into += t
                    if c:
                        np.maximum(best, col, out=best)

        starts = range(0, len(flat), _HIGHLIGHT_BAND)
        if executor is not None and len(starts) > 1:
            half = len(starts) // 2
            other = executor.submit(bands, starts[half:])
            try:
                bands(starts[:half])
            finally:
                other.result()
        else:
            bands(starts)
        return out.reshape(raw.shape[:-1])

    @cached_property
    def _highlight_map(self) -> np.ndarray:
        """Raw to linear sRGB through the daylight preset, as a right-hand 3x3 matrix."""
        return self.white_balance[:, None] * self.correction.T

    def frame_statistics(self, indoors: bool = False) -> tuple[str, ...]:
        """The keys of :meth:`frame_means` this camera reads for a scene (in a room: ``indoors``).

        Those its exposure mode meters on, if it meters on the frame, and those its white
        balance balances on, if it balances on the frame; none otherwise.
        """
        keys = []
        if self.metered(indoors):
            mode = self.exposure_mode_for(bool(indoors))
            keys += {"average": ["mean"], "centre-weighted": ["centre"],
                     "matrix": ["log_mean", "highlight"]}[mode]  # fmt: skip
        if self.frame_white_balance:
            keys.append({"shades-of-grey": "minkowski", "white-patch": "bright"}.get(
                self.model.white_balance, "mean"))  # fmt: skip
        return tuple(dict.fromkeys(keys))

    def frame_means(
        self,
        raw: np.ndarray,
        keys: tuple[str, ...] | None = None,
        executor: Executor | None = None,
    ) -> dict[str, np.ndarray | float]:
        """The statistics a camera meters and balances on: of a raw frame ``(h, w, 3)``.

        ``mean`` (3), ``centre`` (the centre-weighted mean green), ``minkowski`` (3, the
        mean of each channel to the power :data:`SHADES_OF_GREY_P`), ``bright`` (3, each
        channel's level above which :data:`WHITE_PATCH_SHARE` of the pixels lie),
        ``log_mean`` (the geometric mean green, each pixel's at least :data:`METER_FLOOR`
        times the mean's) and ``highlight`` (the mean of :meth:`highlight` over the brightest
        :data:`HIGHLIGHT_SHARE` of the pixels). ``keys``: only those (as
        :meth:`frame_statistics` names them; each a pass over the frame, the Minkowski
        mean's power the dearest), all if ``None``. ``executor``: a thread pool that may
        take half of :meth:`highlight`'s bands.
        """
        wanted = set(_FRAME_STATISTICS if keys is None else keys)
        raw = np.asarray(raw, dtype=float)
        flat = raw.reshape(-1, 3)
        out: dict[str, Any] = {}
        if "mean" in wanted:
            out["mean"] = _column_means(flat)
        if "centre" in wanted:
            h, w = raw.shape[:2]
            y = (np.arange(h) + 0.5 - h / 2) / (h / 2)
            x = (np.arange(w) + 0.5 - w / 2) / (h / 2)
            cw = centre_weights(x[None, :], y[:, None])
            out["centre"] = float((cw * raw[..., 1]).sum() / cw.sum())
        if "minkowski" in wanted:
            out["minkowski"] = (np.clip(flat, 0.0, None) ** SHADES_OF_GREY_P).mean(axis=0)
        if "bright" in wanted:
            out["bright"] = np.quantile(
                flat, 1.0 - WHITE_PATCH_SHARE, axis=0, method="inverted_cdf"
            )
        if "log_mean" in wanted:
            logs = np.ascontiguousarray(flat[:, 1], dtype=float)
            if "mean" in out or not _above_floor(logs):
                green = out["mean"][1] if "mean" in out else _column_means(logs[:, None])[0]
                floor = max(float(green) * METER_FLOOR, 1e-30)
                np.maximum(logs, floor, out=logs)
            out["log_mean"] = float(np.exp(np.log(logs, out=logs).mean()))
        if "highlight" in wanted:
            out["highlight"] = top_mean(self.highlight(flat, executor), HIGHLIGHT_SHARE)
        return {k: out[k] for k in _FRAME_STATISTICS if k in out}

    def frame_gains(self, means: dict) -> np.ndarray:
        """Automatic white-balance gains from :meth:`frame_means` (arrays of them work too)."""
        if self.model.white_balance == "shades-of-grey":
            level = np.asarray(means["minkowski"], dtype=float) ** (1.0 / SHADES_OF_GREY_P)
        elif self.model.white_balance == "white-patch":
            level = np.asarray(means["bright"], dtype=float)
        else:
            level = np.asarray(means["mean"], dtype=float)
        level = np.clip(level, 1e-12, None)
        return level[..., 1:2] / level

    def gains(self, raw: np.ndarray | None = None, illuminant: np.ndarray | None = None):
        """White-balance gains of the model's mode.

        Parameters
        ----------
        raw
            The frame's raw signal, ``(..., 3)``, for ``"grey-world"``.
        illuminant
            The scene's light, ``(81,)``, for ``"scene"``.
        """
        mode = self.model.white_balance
        if mode == "daylight":
            return self.white_balance
        if mode == "scene":
            if illuminant is None:
                raise ValueError("white_balance='scene' needs the scene's illuminant")
            white = self.raw(np.ones_like(illuminant), illuminant)
            return white[1] / white
        if raw is None:
            raise ValueError(f"white_balance={mode!r} needs the frame's raw signal")
        return self.frame_gains(self.frame_means(raw))

    def to_linear_srgb(self, raw: np.ndarray, gains: np.ndarray | None = None) -> np.ndarray:
        """White balance (the preset's, or ``gains``) and colour-correct, unclipped."""
        g = self.white_balance if gains is None else gains
        return by_channel(raw, g) @ self.correction.T

    def to_srgb(self, raw: np.ndarray, gains: np.ndarray | None = None) -> np.ndarray:
        """The full pipeline: white balance, correction, clipping, sRGB encoding, in [0, 1]."""
        colour = require("colour", "colour-science")
        linear = np.clip(self.to_linear_srgb(raw, gains), 0.0, 1.0)
        return colour.cctf_encoding(linear, function="sRGB")

    @cached_property
    def _encode_lut(self) -> np.ndarray:
        """8-bit sRGB codes of 65536 linear levels: the encoding a camera applies by table."""
        colour = require("colour", "colour-science")
        levels = np.linspace(0.0, 1.0, _LUT_SIZE)
        return np.round(colour.cctf_encoding(levels, function="sRGB") * 255.0).astype(np.uint8)

    def to_srgb8(self, raw: np.ndarray, gains: np.ndarray | None = None) -> np.ndarray:
        """The full pipeline to 8-bit sRGB, encoding by a 16-bit table (a camera's tone table).

        Matches ``round(to_srgb(raw) * 255)`` to within one code value.
        """
        return self.encode8(self.to_linear_srgb(raw, gains))

    def frame8(self, raw: np.ndarray, exposure: float, gains: np.ndarray,
               rng: np.random.Generator | None = None, *, normals: np.ndarray | None = None,
               executor: Executor | None = None) -> np.ndarray:  # fmt: skip
        """A raw frame ``(h, w, 3)`` to the camera's 8-bit image.

        Exposed (``raw * exposure``), with sensor noise from ``rng`` (:meth:`add_noise`;
        none if ``None``), white balanced by ``gains`` and encoded (:meth:`to_srgb8`), then
        through the codec (:meth:`jpeg`). A band of rows at a time
        (:data:`_BAND_PIXELS`), so that each step's temporaries stay in the processor's
        cache (about a third less time at 640x480): the same numbers as the whole frame at
        once, each step being pixel by pixel, the noise drawn in the frame's order and the
        colour correction a product per row of pixels, as numpy's matmul takes a frame.

        ``normals`` are the noise's standard normal draws, ``raw``'s shape, already drawn
        from the render stream in the frame's order (``rng.standard_normal(raw.shape)``, the
        same numbers as drawn band by band), in place of ``rng``; they are overwritten.
        With them, or without noise, the bands are independent, and ``executor`` (a thread
        pool) may take half of them: the same numbers again, numpy's loops running beside
        each other.
        """
        h, w = raw.shape[:2]
        rows = max(1, _BAND_PIXELS // max(w, 1))
        image = np.empty(raw.shape, dtype=np.uint8)
        gains = np.asarray(gains)
        if normals is not None and normals.shape != raw.shape:
            raise ColourGymError(f"normals of shape {normals.shape} for a frame of {raw.shape}")
        if normals is not None and rng is not None:
            raise ColourGymError("give the noise's rng or its normals, not both")
        if (raw.dtype != np.float64 or raw.ndim != 3 or not isinstance(exposure, float)
                or gains.shape != raw.shape[-1:]):  # fmt: skip
            for top in range(0, h, rows):
                band = raw[top : top + rows] * exposure
                if normals is not None:
                    band = band + self._sigma(band) * normals[top : top + rows]
                elif rng is not None:
                    band = self.add_noise(band, rng)
                image[top : top + rows] = self.to_srgb8(band, gains)
            return self.jpeg(image)
        bands = range(0, h, rows)
        if executor is not None and rng is None and len(bands) > 1:
            half = bands[len(bands) // 2]
            other = executor.submit(self._frame_bands, raw, exposure, gains, None, normals,
                                    image, half, h, rows)  # fmt: skip
            try:
                self._frame_bands(raw, exposure, gains, None, normals, image, 0, half, rows)
            finally:
                other.result()
        else:
            self._frame_bands(raw, exposure, gains, rng, normals, image, 0, h, rows)
        return self.jpeg(image)

    def _frame_bands(self, raw, exposure, gains, rng, normals, image, start, stop, rows) -> None:
        """:meth:`frame8`'s rows ``start:stop`` into ``image``, a band of ``rows`` at a time.

        The same steps into buffers kept from band to band (each step the same product,
        sum, clip or conversion of each number as in add_noise, to_linear_srgb and
        encode8, the noise drawn into place as standard_normal draws it, or taken from
        ``normals``).
        """
        matrix = self.correction.T
        shape = (min(rows, stop - start), *raw.shape[1:])
        signal, sigma = np.empty(shape), np.empty(shape)
        noise = np.empty(shape) if normals is None else None
        index = np.empty(shape, dtype=np.intp)
        lut = self._encode_lut
        for top in range(start, stop, rows):
            m = min(rows, stop - top)
            a, b, k = signal[:m], sigma[:m], index[:m]
            np.multiply(raw[top : top + m], exposure, out=a)
            x = a
            if rng is not None or normals is not None:
                self._sigma(a, out=b)
                if normals is None:
                    c = cast("np.ndarray", noise)[:m]
                    cast("np.random.Generator", rng).standard_normal(out=c)
                else:
                    c = normals[top : top + m]
                c *= b
                c += a
                x = c
            for ch in range(b.shape[-1]):  # the white balance, a channel at a time
                np.multiply(x[..., ch], gains[ch], out=b[..., ch])
            np.matmul(b, matrix, out=a)  # the colour correction, row by row
            np.clip(a, 0.0, 1.0, out=a)
            a *= _LUT_SIZE - 1
            a += 0.5
            np.copyto(k, a, casting="unsafe")  # truncated, as astype(np.int32)
            np.take(lut, k, out=image[top : top + m])

    def encode8(self, linear: np.ndarray, dtype=np.uint8) -> np.ndarray:
        """Linear sRGB (unclipped) to 8-bit sRGB codes, by the camera's tone table.

        ``dtype`` is the codes' type: ``uint8``, or ``float`` for the same values as floats.
        """
        scaled = np.clip(linear, 0.0, 1.0)  # in place from here: frames are large
        if not np.issubdtype(scaled.dtype, np.floating):
            scaled = scaled.astype(float)
        scaled *= _LUT_SIZE - 1
        scaled += 0.5
        index = scaled.astype(np.int32)
        if np.dtype(dtype) == np.uint8:
            return self._encode_lut[index]
        return self._encode_lut_float[index].astype(dtype, copy=False)

    @cached_property
    def _encode_lut_float(self) -> np.ndarray:
        return self._encode_lut.astype(np.float64)

    def jpeg(self, image: np.ndarray) -> np.ndarray:
        """Encode an 8-bit RGB image as JPEG at the model's quality and decode it again."""
        if self.model.jpeg_quality is None:
            return image
        cv2 = require("cv2", "opencv-python-headless")
        ok, buf = cv2.imencode(
            ".jpg", image[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, int(self.model.jpeg_quality)]
        )
        if not ok:  # pragma: no cover
            raise RuntimeError("JPEG encoding failed")
        return cv2.imdecode(buf, cv2.IMREAD_COLOR)[..., ::-1].copy()

    def _sigma(self, raw: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """The noise's standard deviation at each value of ``raw``: shot and read noise.

        Into ``out`` (``raw``'s shape) if given.
        """
        sigma = np.maximum(raw, 0.0, out=out)
        np.sqrt(sigma, out=sigma)
        sigma *= self.model.shot_noise
        sigma += self.model.read_noise
        return sigma

    def add_noise(
        self, raw: np.ndarray, rng: np.random.Generator, scale: np.ndarray | None = None
    ) -> np.ndarray:
        """Add read and shot noise from the render stream ``rng``.

        ``scale`` multiplies the noise of each pixel (shape ``raw.shape[:-1]``): for a value
        that averages several pixels, one over the square root of their number.
        """
        sigma = self._sigma(raw)
        if scale is not None:
            sigma *= scale[..., None]
        noise = rng.standard_normal(raw.shape)
        noise *= sigma
        noise += raw
        return noise


__all__ = [
    "CameraModel",
    "CameraPipeline",
    "DEFAULT_EXPOSURE",
    "EXPOSURE_MODES",
    "HIGHLIGHT_SHARE",
    "METERED_MODES",
    "WAVELENGTHS",
    "WHITE_BALANCES",
    "WHITE_PATCH_SHARE",
]
