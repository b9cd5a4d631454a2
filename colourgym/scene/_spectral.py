"""The spectral grid and the spectra every scene is made of, through colour-science.

All spectra in colourgym live on one grid, 380-780 nm in 5 nm steps (81 samples), the grid of
the shipped camera sensitivities and of the Mallett 2019 sRGB basis.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from colourgym.utils._errors import ColourGymError, require

#: Wavelengths of the common spectral grid, nm.
WAVELENGTHS = np.arange(380.0, 781.0, 5.0)

#: Daylight is defined by the CIE D series from 4000 K up; below it, a blackbody stands in.
D_SERIES_MIN_CCT = 4000.0


def _colour():
    return require("colour", "colour-science")


def _shape():
    colour = _colour()
    return colour.SpectralShape(WAVELENGTHS[0], WAVELENGTHS[-1], WAVELENGTHS[1] - WAVELENGTHS[0])


def _on_grid(sd) -> np.ndarray:
    """Values of a colour-science spectral distribution resampled onto the grid."""
    sd = sd.copy()
    shape = _shape()
    if sd.shape != shape:
        sd = sd.align(shape)
    return np.asarray(sd.values, dtype=float)


@lru_cache(maxsize=1)
def _mallett2019_basis() -> np.ndarray:
    from colour.recovery import MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019

    return _on_grid(MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019)


@lru_cache(maxsize=64)
def _reflectance_of(srgb: tuple[float, float, float]) -> np.ndarray:
    out = reflectance_from_srgb(np.array(srgb))
    out.setflags(write=False)
    return out


def reflectance_of_paint(srgb) -> np.ndarray:
    """:func:`reflectance_from_srgb` of one paint, cached for paints used again and again."""
    return _reflectance_of(tuple(float(v) for v in srgb))


def reflectance_from_srgb(srgb: np.ndarray) -> np.ndarray:
    """Recover a reflectance spectrum from encoded sRGB with Mallett and Yuksel (2019).

    The method is linear in linear sRGB: the reflectance is the linear RGB weighted sum of three
    basis spectra, each bounded in [0, 1], so a batch is one matrix product. It matches
    ``colour.recovery.RGB_to_sd_Mallett2019`` sample for sample.

    Parameters
    ----------
    srgb
        Encoded sRGB values in [0, 1], shape ``(..., 3)``.

    Returns
    -------
    numpy.ndarray
        Reflectances on :data:`WAVELENGTHS`, shape ``(..., 81)``.
    """
    srgb = np.asarray(srgb, dtype=float)
    if srgb.shape[-1:] != (3,):
        raise ColourGymError(f"sRGB values need a last axis of 3, got shape {srgb.shape}")
    if not ((srgb >= 0.0) & (srgb <= 1.0)).all():  # nan fails both comparisons
        raise ColourGymError("sRGB values must be finite and within [0, 1]")
    levels, linear = _srgb_decoding_table()
    linear = np.interp(srgb, levels, linear)
    return np.clip(linear @ _mallett2019_basis().T, 0.0, 1.0)


@lru_cache(maxsize=1)
def _srgb_decoding_table() -> tuple[np.ndarray, np.ndarray]:
    """colour-science's sRGB decoding (``eotf_sRGB``) on 65,537 levels, for interpolation.

    Linear interpolation of the table is within 5e-9 of the function everywhere, and costs
    a fraction of a call to it: scenes decode a few paints each, thousands of times.
    """
    levels = np.linspace(0.0, 1.0, 65537)
    return levels, np.asarray(_colour().models.eotf_sRGB(levels), dtype=float)


def daylight_spd(cct: float) -> np.ndarray:
    """Relative spectral power of daylight at a correlated colour temperature.

    CIE D series from :data:`D_SERIES_MIN_CCT` up (via ``CCT_to_xy_CIE_D``), a blackbody below.
    Normalised to 1 at 560 nm. The array is shared between calls (cached) and read-only.

    Parameters
    ----------
    cct
        Correlated colour temperature in kelvin, 1000 to 25000.
    """
    if not (1000.0 <= float(cct) <= 25000.0):
        raise ColourGymError(f"colour temperature must be within 1000-25000 K, got {cct}")
    return _daylight_spd(float(cct))


@lru_cache(maxsize=4096)
def _daylight_spd(cct: float) -> np.ndarray:
    # Scenes draw their temperatures on mired steps (scene._lighting), so a few thousand
    # spectra cover them all; the arrays are shared, hence read-only.
    colour = _colour()
    if cct >= D_SERIES_MIN_CCT:
        xy = colour.temperature.CCT_to_xy_CIE_D(float(cct))
        sd = colour.sd_CIE_illuminant_D_series(xy)
        # The D series is linearly interpolated between its tabulated wavelengths; doing that
        # with np.interp gives the values align() gives, without its per-call overhead.
        values = np.interp(WAVELENGTHS, sd.wavelengths, sd.values)
    else:
        values = _on_grid(colour.sd_blackbody(float(cct)))
    values = values / values[np.searchsorted(WAVELENGTHS, 560.0)]
    values.setflags(write=False)
    return values


@lru_cache(maxsize=4)
def camera_sensitivities(name: str = "Nikon 5100 (NPL)") -> np.ndarray:
    """Spectral sensitivities of a camera shipped with colour-science, shape ``(81, 3)``.

    Normalised so the green channel peaks at 1.
    """
    colour = _colour()
    known = colour.characterisation.MSDS_CAMERA_SENSITIVITIES
    if name not in known:
        raise ColourGymError(f"unknown camera {name!r}; valid cameras: {', '.join(sorted(known))}")
    values = _on_grid(known[name])
    values = np.nan_to_num(values, nan=0.0)
    return values / values[:, 1].max()


@lru_cache(maxsize=1)
def observer_cmfs() -> np.ndarray:
    """CIE 1931 2 degree colour-matching functions on the grid, shape ``(81, 3)``."""
    colour = _colour()
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    return _on_grid(cmfs)


@lru_cache(maxsize=1)
def illuminant_d65() -> np.ndarray:
    """CIE illuminant D65 on the grid, normalised to 1 at 560 nm."""
    colour = _colour()
    values = _on_grid(colour.SDS_ILLUMINANTS["D65"])
    return values / values[np.searchsorted(WAVELENGTHS, 560.0)]


@lru_cache(maxsize=16)
def led_spd(peak_nm: float, half_width_nm: float = 25.0) -> np.ndarray:
    """Spectral power of a single LED (Ohno 2005) peaking at ``peak_nm``, peak normalised to 1."""
    if not (380.0 <= peak_nm <= 780.0):
        raise ColourGymError(f"LED peak must be within 380-780 nm, got {peak_nm}")
    colour = _colour()
    sd = colour.sd_single_led(peak_nm, shape=_shape(), half_spectral_width=half_width_nm)
    values = _on_grid(sd)
    return values / values.max()
