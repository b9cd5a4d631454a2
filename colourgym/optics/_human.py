"""Light to percept: what a person sees of a surface, with colour constancy."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from colourgym.scene._spectral import illuminant_d65, observer_cmfs
from colourgym.utils._errors import ColourGymError, require

#: Chromatic adaptation transforms accepted by :func:`adapted_lab`.
ADAPTATION_TRANSFORMS = ("CAT02", "CAT16", "Bradford", "Von Kries")


def surface_xyz(reflectance: np.ndarray, spd: np.ndarray) -> np.ndarray:
    """CIE XYZ (1931 2 degree) of surfaces under a light, scaled so a perfect white has Y = 1.

    ``spd`` is one light, ``(81,)``, or one per surface, ``(n, 81)``.
    """
    cmfs = observer_cmfs()
    spd = np.asarray(spd)
    if spd.ndim == 1:
        return (np.asarray(reflectance) * spd) @ cmfs / float(spd @ cmfs[:, 1])
    return (np.asarray(reflectance) * spd) @ cmfs / (spd @ cmfs[:, 1])[:, None]


@lru_cache(maxsize=8)
def _cat_matrix(transform: str) -> np.ndarray:
    colour = require("colour", "colour-science")
    return np.asarray(colour.CHROMATIC_ADAPTATION_TRANSFORMS[transform])


@lru_cache(maxsize=8)
def _cat_inverse(transform: str) -> np.ndarray:
    return np.linalg.inv(_cat_matrix(transform))


def adapt(
    xyz: np.ndarray,
    white: np.ndarray,
    white_reference: np.ndarray,
    *,
    degree: float = 1.0,
    transform: str = "CAT02",
) -> np.ndarray:
    """Von Kries adaptation in a cone space with a degree of adaptation ``degree``.

    With ``degree = 1`` this is ``colour.adaptation.chromatic_adaptation_VonKries``; lower
    degrees blend the cone gains towards 1 as CIECAM02 does, for incomplete constancy.

    Parameters
    ----------
    xyz
        Colours to adapt, shape ``(..., 3)``.
    white, white_reference
        XYZ of the adapting (test) and reference whites, same luminance. ``white`` may be
        one per colour, ``(n, 3)`` for ``xyz`` of ``(n, 3)``.
    degree
        Degree of adaptation in [0, 1]; one per colour (``(n,)``) with ``white`` per colour.
    transform
        One of :data:`ADAPTATION_TRANSFORMS`.
    """
    if transform not in ADAPTATION_TRANSFORMS:
        raise ColourGymError(
            f"unknown adaptation transform {transform!r}; valid: {', '.join(ADAPTATION_TRANSFORMS)}"
        )
    if not np.all((np.asarray(degree) >= 0.0) & (np.asarray(degree) <= 1.0)):
        raise ColourGymError(f"degree of adaptation must be within [0, 1], got {degree}")
    m = _cat_matrix(transform)
    white = np.asarray(white, dtype=float)
    lms_wr = m @ np.asarray(white_reference, dtype=float)
    if white.ndim == 1:
        lms_w = m @ white
        gain = degree * lms_wr / lms_w + (1.0 - degree)
        matrix = _cat_inverse(transform) @ (gain[:, None] * m)
        return np.asarray(xyz) @ matrix.T
    # One white (and degree) per colour: a matrix per colour.
    degree = np.broadcast_to(np.asarray(degree, dtype=float), white.shape[:1])[:, None]
    gain = degree * lms_wr / (white @ m.T) + (1.0 - degree)
    matrix = _cat_inverse(transform) @ (gain[:, :, None] * m)
    return np.einsum("nij,nj->ni", matrix, np.asarray(xyz))


def adapted_xyz(
    reflectance: np.ndarray,
    spd: np.ndarray,
    *,
    degree: float = 1.0,
    transform: str = "CAT02",
) -> np.ndarray:
    """CIE XYZ of surfaces under ``spd``, adapted from the light's white to D65's white.

    ``spd`` is one light, or one per surface (``(n, 81)``, with ``degree`` one per surface).
    """
    xyz = surface_xyz(reflectance, spd)
    white = surface_xyz(np.ones(np.shape(spd)[-1]), spd)
    return adapt(xyz, white, _d65_white()[0], degree=degree, transform=transform)


@lru_cache(maxsize=1)
def _d65_white() -> tuple[np.ndarray, np.ndarray]:
    """XYZ of a perfect white under D65 (Y = 1), and its chromaticity."""
    colour = require("colour", "colour-science")
    d65 = illuminant_d65()
    white = surface_xyz(np.ones_like(d65), d65)
    return white, np.asarray(colour.XYZ_to_xy(white))


def lab_of_adapted(xyz: np.ndarray) -> np.ndarray:
    """CIELAB of colours adapted to D65 (:func:`adapted_xyz`), D65 white."""
    colour = require("colour", "colour-science")
    return colour.XYZ_to_Lab(xyz, _d65_white()[1])


def adapted_lab(
    reflectance: np.ndarray,
    spd: np.ndarray,
    *,
    degree: float = 1.0,
    transform: str = "CAT02",
) -> np.ndarray:
    """CIELAB (D65 reference) of surfaces as a person adapted to the light ``spd`` sees them.

    The surface's XYZ under ``spd`` is adapted from the light's white to D65's white; with full
    adaptation a surface looks nearly as it would in daylight: colour constancy.
    """
    return lab_of_adapted(adapted_xyz(reflectance, spd, degree=degree, transform=transform))
