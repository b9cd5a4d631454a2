"""What a person sees: adaptation from the viewing conditions, colour-vision deficiency, screens.

colour-science is imported inside the functions that need it, so importing the oracle stays
light.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from colourgym.optics._human import adapt, surface_xyz
from colourgym.scene._spectral import illuminant_d65, observer_cmfs
from colourgym.utils._errors import ColourGymError, require

#: Colour-vision deficiencies simulated with Machado et al. (2009), and the name colour-science
#: gives each.
DEFICIENCIES: dict[str, str] = {
    "protan": "Protanomaly",
    "deutan": "Deuteranomaly",
    "tritan": "Tritanomaly",
}

#: CIECAM02 surround factors ``F``.
SURROUNDS: dict[str, float] = {"average": 1.0, "dim": 0.9, "dark": 0.8}


@dataclass(frozen=True)
class ViewingConditions:
    """Where the person stands, which sets how completely they adapt to the light.

    Attributes
    ----------
    surround
        CIECAM02 surround: ``"average"`` (outdoors, a lit room), ``"dim"``, ``"dark"``.
    adapting_luminance
        Adapting field luminance ``L_A`` in cd/m2; ``None`` derives it from the scene's
        irradiance as 20 % of the white's luminance (grey-world), with
        ``illuminance_at_unit`` lux per unit of scene irradiance.
    illuminance_at_unit
        Illuminance, lux, of scene irradiance 1 (sun and sky at noon: about 100,000 lux).
    """

    surround: Literal["average", "dim", "dark"] = "average"
    adapting_luminance: float | None = None
    illuminance_at_unit: float = 100_000.0

    def __post_init__(self) -> None:
        if self.surround not in SURROUNDS:
            raise ColourGymError(
                f"unknown surround {self.surround!r}; valid surrounds: {', '.join(SURROUNDS)}"
            )
        if self.adapting_luminance is not None and not self.adapting_luminance > 0:
            raise ColourGymError(
                f"adapting_luminance must be > 0 cd/m2, got {self.adapting_luminance}"
            )
        if not self.illuminance_at_unit > 0:
            raise ColourGymError(
                f"illuminance_at_unit must be > 0 lux, got {self.illuminance_at_unit}"
            )

    def luminance(self, spd: np.ndarray) -> float | np.ndarray:
        """Adapting luminance, cd/m2, under the light ``spd`` (in scene irradiance units).

        One light, ``(81,)``, gives a float; lights ``(n, 81)`` give ``(n,)``.
        """
        spd = np.asarray(spd)
        if self.adapting_luminance is not None:
            value = np.full(spd.shape[:-1], float(self.adapting_luminance))
        else:
            d65 = illuminant_d65()
            y = observer_cmfs()[:, 1]
            relative = (spd @ y) / float(d65 @ y)
            value = np.maximum(relative * self.illuminance_at_unit * 0.2 / np.pi, 1e-6)
        return float(value) if spd.ndim == 1 else value

    def degree(self, spd: np.ndarray) -> float | np.ndarray:
        """Degree of adaptation ``D`` under the light ``spd``, CIECAM02's formula, in [0, 1].

        ``colour.appearance.ciecam02.degree_of_adaptation(F, L_A)``: about 0.86 at
        20 cd/m2, 1.0 outdoors by day. Lights ``(n, 81)`` give ``(n,)``.
        """
        require("colour", "colour-science")
        from colour.appearance.ciecam02 import degree_of_adaptation

        value = degree_of_adaptation(SURROUNDS[self.surround], self.luminance(spd))
        value = np.clip(value, 0.0, 1.0)
        return float(value) if np.ndim(spd) == 1 else np.asarray(value, dtype=float)


@lru_cache(maxsize=2)
def _srgb_matrices() -> tuple[np.ndarray, np.ndarray]:
    colour = require("colour", "colour-science")
    space = colour.RGB_COLOURSPACES["sRGB"]
    return np.asarray(space.matrix_XYZ_to_RGB), np.asarray(space.matrix_RGB_to_XYZ)


def check_deficiency(deficiency: str | None, severity: float) -> None:
    """Refuse an unknown deficiency or a severity outside [0, 1]."""
    if deficiency is not None and deficiency not in DEFICIENCIES:
        raise ColourGymError(
            f"unknown deficiency {deficiency!r}; valid deficiencies: {', '.join(DEFICIENCIES)}"
        )
    if not (0.0 <= float(severity) <= 1.0):
        raise ColourGymError(f"severity must be within [0, 1], got {severity}")


def cvd_matrix(deficiency: str, severity: float = 1.0) -> np.ndarray:
    """Machado et al. (2009) matrix on linear sRGB for a deficiency at a severity.

    Parameters
    ----------
    deficiency
        ``"protan"``, ``"deutan"`` or ``"tritan"``.
    severity
        0 for normal vision, 1 for dichromacy.
    """
    check_deficiency(deficiency, severity)
    colour = require("colour", "colour-science")
    import warnings

    with warnings.catch_warnings():
        # colour-science notes that its tritanomaly matrices use another shift domain than
        # protanomaly and deuteranomaly; that is how Machado et al. published them.
        warnings.filterwarnings("ignore", message="(?s).*pre-generated matrices")
        matrix = colour.blindness.matrix_cvd_Machado2009(DEFICIENCIES[deficiency], float(severity))
    return np.asarray(matrix)


def simulate_deficiency(
    xyz: np.ndarray, deficiency: str | None, severity: float = 1.0
) -> np.ndarray:
    """XYZ (D65-referred) as a person with the deficiency sees it: through linear sRGB."""
    if deficiency is None or severity == 0:
        return np.asarray(xyz, dtype=float)
    to_rgb, to_xyz = _srgb_matrices()
    m = to_xyz @ cvd_matrix(deficiency, severity) @ to_rgb
    return np.asarray(xyz, dtype=float) @ m.T


def _d65_white() -> np.ndarray:
    d65 = illuminant_d65()
    return surface_xyz(np.ones_like(d65), d65)


def xyz_to_lab_d65(xyz: np.ndarray) -> np.ndarray:
    """CIELAB of D65-referred XYZ (white Y = 1)."""
    colour = require("colour", "colour-science")
    white = _d65_white()
    return np.asarray(colour.XYZ_to_Lab(xyz, colour.XYZ_to_xy(white)))


#: Luminance factor at which an emitter's colour is judged: a light is named by its colour,
#: not by how much brighter than white it is (L* of about 60).
EMITTER_LUMINANCE = 0.3


def effective_reflectance(part, spd: np.ndarray) -> np.ndarray:
    """The reflectance that gives the stimulus a person sees of ``part`` under the light ``spd``.

    A plain surface is its reflectance. An emitter (an LED panel) is named by its light: its
    emission divided by the light, scaled to a luminance factor of ``EMITTER_LUMINANCE``, so that
    it passes through the same adaptation and naming as surfaces.
    """
    if part.emission is None:
        return part.surface.reflectance
    return emitter_reflectance(part.emission, spd)


def emitter_reflectance(emission: np.ndarray, spd: np.ndarray) -> np.ndarray:
    """:func:`effective_reflectance` of emitters: ``emission`` and ``spd`` ``(81,)`` or rows."""
    ybar = observer_cmfs()[:, 1]
    light = np.maximum(spd, 1e-9)
    k = EMITTER_LUMINANCE * (light @ ybar) / np.maximum(emission @ ybar, 1e-12)
    return emission / light * np.expand_dims(k, -1)


def perceive_surfaces(
    reflectance: np.ndarray,
    spd: np.ndarray,
    *,
    degree: float | np.ndarray,
    transform: str = "CAT16",
    deficiency: str | None = None,
    severity: float = 1.0,
) -> np.ndarray:
    """CIELAB (D65) of surfaces seen under ``spd`` by a person adapted to it.

    The surface's XYZ under the light is adapted from the light's white to D65 with the
    transform at the given degree, then passed through the deficiency's Machado (2009) matrix
    on linear sRGB (a simplification: the matrices are defined for display stimuli).

    Parameters
    ----------
    reflectance
        Reflectances, shape ``(n, 81)``.
    spd
        The light, shape ``(81,)``.
    degree
        Degree of adaptation in [0, 1].
    transform
        Chromatic adaptation transform (``colourgym.optics.ADAPTATION_TRANSFORMS``).
    deficiency, severity
        Colour-vision deficiency (``None`` for normal vision) and its severity.
    """
    check_deficiency(deficiency, severity)
    xyz = surface_xyz(reflectance, spd)
    white = surface_xyz(np.ones_like(spd), spd)
    adapted = adapt(xyz, white, _d65_white(), degree=degree, transform=transform)
    return xyz_to_lab_d65(simulate_deficiency(adapted, deficiency, severity))


def perceive_pixels(
    pixels: np.ndarray, *, deficiency: str | None = None, severity: float = 1.0
) -> np.ndarray:
    """CIELAB of what a screen shows: the mean colour of encoded sRGB pixels.

    The viewer is adapted to the screen's D65 white. The pixels are decoded to linear light
    and averaged (the colour the patch gives at a glance).

    Parameters
    ----------
    pixels
        Encoded sRGB, ``uint8`` in 0-255 or floats in [0, 1], shape ``(..., 3)``; all pixels
        of the array are one object.

    Returns
    -------
    numpy.ndarray
        Shape ``(3,)``.
    """
    colour = require("colour", "colour-science")
    arr = np.asarray(pixels)
    if arr.ndim == 0 or arr.shape[-1] != 3 or arr.size == 0:
        raise ColourGymError(f"pixels need a last axis of 3 (RGB), got shape {arr.shape}")
    if arr.dtype == np.uint8:
        arr = arr.astype(float) / 255.0
    arr = arr.astype(float).reshape(-1, 3)
    if not np.isfinite(arr).all() or arr.min() < 0 or arr.max() > 1:
        raise ColourGymError("pixels must be uint8, or floats within [0, 1]")
    linear = np.asarray(colour.cctf_decoding(arr, function="sRGB")).mean(axis=0)
    _, to_xyz = _srgb_matrices()
    return xyz_to_lab_d65(simulate_deficiency(to_xyz @ linear, deficiency, severity))


def perceive_colours(
    srgb: np.ndarray, *, deficiency: str | None = None, severity: float = 1.0
) -> np.ndarray:
    """CIELAB of colours shown one by one on a screen, as :func:`perceive_pixels` sees each.

    Each row is one colour (a region's mean colour from a white-balanced camera, say),
    decoded from sRGB to linear light and to XYZ by sRGB's matrix, seen through the
    deficiency, and taken to CIELAB by a viewer adapted to D65: sRGB's own white, so no
    chromatic adaptation is applied. The camera's white balance stands in for the person's
    adaptation to the light of the scene.

    Parameters
    ----------
    srgb
        Encoded sRGB in [0, 1], shape ``(n, 3)``.
    deficiency, severity
        Colour-vision deficiency (``None`` for normal vision) and its severity.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, 3)``.
    """
    colour = require("colour", "colour-science")
    arr = np.asarray(srgb, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ColourGymError(f"colours need shape (n, 3), got {arr.shape}")
    if not np.isfinite(arr).all() or (arr.size and (arr.min() < 0 or arr.max() > 1)):
        raise ColourGymError("colours must be encoded sRGB within [0, 1]")
    linear = np.asarray(colour.cctf_decoding(arr, function="sRGB"))
    _, to_xyz = _srgb_matrices()
    xyz = simulate_deficiency(linear @ to_xyz.T, deficiency, severity)
    return np.asarray(xyz_to_lab_d65(xyz)).reshape(-1, 3)
