"""The RobotX objects' paints: real references, or the RobotX simulator's primaries.

``paints="real"`` (the default) gives every object the colour of a published reference; the
sRGB values below are those references converted once with colour-science 0.4.7 (encoded sRGB,
D65), and each object's paint is then worn within stated ranges (:func:`worn_paints`).
``paints="vrx-primaries"`` keeps the simulator's colours (totems, dock and platform in pure
sRGB primaries) with the uniform sRGB jitter of ``paint_jitter``, so runs can compare.

References
----------
- ANSI Z535.1-2017, *Safety Colors* (NEMA), Munsell notations of the safety colours: red
  7.5R 4.0/14, yellow 5.0Y 8.0/12, white N9.0, black N1.5. Converted with
  ``colour.munsell_colour_to_xyY`` (illuminant C), adapted to D65 (CAT02), to sRGB. Safety
  yellow lies just outside sRGB: its chroma is scaled by 0.950 at constant L* and hue to fit
  (0.9 CIEDE2000 from the notation). Safety green (7.5G 4.0/9) and blue (2.5PB 3.5/10) lie
  3-6 CIEDE2000 outside sRGB, which a recovered reflectance cannot reach, so the signal green
  and blue are the ColorChecker's.
- VRX, the RobotX simulator (github.com/osrf/vrx), its buoy materials: the Ogre material
  scripts of mb_marker_buoy_red and _green, mb_round_buoy_orange (the 2022 buoys, whose
  colours follow Marine Buoys Australia's colour chart, osrf/vrx pull request 264) and of
  surmark950410 and surmark950400 (the Sur-Mark can buoys). Their values are 8-bit codes over
  255 (``0.7921 0.0039 0.0274`` is 202, 1, 7), which Gazebo puts into the image as they are,
  without decoding: encoded sRGB, the colours the simulator shows. Marker red #CA0107, marker
  green #107042, round orange #FD3000, can red #A94741, can green #569479. (Read as linear RGB
  and encoded again, as this module once did, they came out pale: can red pink, can green
  mint, marker green teal, 9-24 CIEDE2000 from what the simulator shows.)
- The ColorChecker's "green" and "blue" patches (McCamy, Marcus and Davidson 1976, *J. Appl.
  Photogr. Eng.* 2(3)), as measured by N. Ohta and shipped with colour-science
  (``colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]``), their sRGB under D65. (VRX's
  marker green, a blue-green, is named blue more often than green by the simulated person,
  so it stays on the marker buoys it was made for.)
- Grime: Munsell 10YR 3/2, a dark greyish brown of the Munsell soil colour charts.
- Wet patches: Lekner and Dorf 1988, "Why some things are darker when wet", *Applied Optics*
  27(7) 1278-1280.
- Weathering: a new glossy surface (polyethylene, a paint's binder: refractive index about
  1.5) reflects 4 % of the light as a mirror (Fresnel at normal incidence), which a colour
  measurement leaves out (CIE 15, geometry d:8 with the specular component excluded); a
  surface roughened by sun and salt scatters that light in every direction instead, a white
  veil over its colour.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from colourgym.scene._outdoor import (
    BLACK_PAINT,
    WHITE_PAINT,
    OutdoorConfig,
    jittered_paints,
)
from colourgym.utils._errors import ColourGymError

#: The paint sets of the RobotX scenarios.
PAINT_SETS = ("real", "vrx-primaries")

# The references, encoded sRGB (see the module's references).
SAFETY_RED = (0.7299, 0.1306, 0.1269)  # ANSI Z535.1 safety red, 7.5R 4.0/14
SAFETY_YELLOW = (0.9149, 0.7779, 0.0002)  # ANSI Z535.1 safety yellow, 5.0Y 8.0/12, fitted
SAFETY_WHITE = (0.8896, 0.8896, 0.8896)  # ANSI Z535.1 safety white, N9.0
SAFETY_BLACK = (0.1504, 0.1504, 0.1504)  # ANSI Z535.1 safety black, N1.5
CHECKER_GREEN = (0.272, 0.5888, 0.2731)  # ColorChecker "green" (N. Ohta's measurement)
CHECKER_BLUE = (0.18, 0.2422, 0.5919)  # ColorChecker "blue" (N. Ohta's measurement)
GRIME = (0.3302, 0.2705, 0.2074)  # Munsell 10YR 3/2


def _codes(red: int, green: int, blue: int) -> tuple[float, float, float]:
    return (red / 255, green / 255, blue / 255)


#: VRX's buoy materials, encoded sRGB: the 8-bit codes of its material scripts over 255 (see
#: the module's references); its white and black buoys as it lists them.
VRX_BUOY_MATERIALS: dict[str, dict[str, tuple[float, float, float]]] = {
    "marker": {
        "red": _codes(202, 1, 7), "green": _codes(16, 112, 66),
        "white": (0.8, 0.8, 0.8), "black": (0.003, 0.003, 0.003),
    },
    "round": {"orange": _codes(253, 48, 0), "white": (0.8, 0.8, 0.8), "black": (0.003,) * 3},
    "can": {"red": _codes(169, 71, 65), "green": _codes(86, 148, 121)},
}  # fmt: skip

#: Buoy kinds and paints as the RobotX simulator (VRX) shows them, encoded sRGB (the
#: ``vrx-primaries`` buoys).
BUOY_PAINTS = VRX_BUOY_MATERIALS

#: Totem cover paints as the RobotX simulator models them: pure primaries, and black given a
#: 5 % sRGB level instead of zero reflectance (the ``vrx-primaries`` totems).
TOTEM_PAINTS: dict[str, tuple[float, float, float]] = {
    "red": (1.0, 0.0, 0.0),
    "green": (0.0, 1.0, 0.0),
    "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0),
    "black": BLACK_PAINT,
}

#: The colours of the light buoy, the dock's symbols and the delivery platform's faces as the
#: simulator has them (the ``vrx-primaries`` signals).
SIGNAL_COLOURS: dict[str, tuple[float, float, float]] = {
    "red": (1.0, 0.0, 0.0),
    "green": (0.0, 1.0, 0.0),
    "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0),
}

#: Real signal paints (totem covers, dock symbols, platform faces), encoded sRGB.
REAL_SIGNAL_PAINTS: dict[str, tuple[float, float, float]] = {
    "red": SAFETY_RED,
    "green": CHECKER_GREEN,
    "blue": CHECKER_BLUE,
    "yellow": SAFETY_YELLOW,
}

#: Real totem cover paints, encoded sRGB.
REAL_TOTEM_PAINTS: dict[str, tuple[float, float, float]] = {
    **REAL_SIGNAL_PAINTS,
    "black": SAFETY_BLACK,
}


def _buoy_table(white, black) -> dict[str, dict[str, tuple[float, float, float]]]:
    out = {}
    for kind, paints in VRX_BUOY_MATERIALS.items():
        out[kind] = dict(paints)
        out[kind].update({k: v for k, v in (("white", white), ("black", black)) if k in paints})
    return out


#: Each paint set's tables, encoded sRGB: ``totem`` covers, ``signal`` colours, ``buoy`` paints
#: per kind, and the ``white`` and ``black`` of bodies and placards.
PAINTS: dict[str, dict] = {
    "real": {
        "totem": REAL_TOTEM_PAINTS,
        "signal": REAL_SIGNAL_PAINTS,
        "buoy": _buoy_table(SAFETY_WHITE, SAFETY_BLACK),
        "white": SAFETY_WHITE,
        "black": SAFETY_BLACK,
    },
    "vrx-primaries": {
        "totem": TOTEM_PAINTS,
        "signal": SIGNAL_COLOURS,
        "buoy": {k: dict(p) for k, p in VRX_BUOY_MATERIALS.items()},
        "white": WHITE_PAINT,
        "black": BLACK_PAINT,
    },
}

#: Where each real paint comes from, by table and name.
REFERENCES: dict[str, str] = {
    "red": "ANSI Z535.1 safety red, Munsell 7.5R 4.0/14",
    "green": "ColorChecker green (N. Ohta's measurement)",
    "blue": "ColorChecker blue (N. Ohta's measurement)",
    "yellow": "ANSI Z535.1 safety yellow, Munsell 5.0Y 8.0/12 (chroma x0.950 to fit sRGB)",
    "black": "ANSI Z535.1 safety black, Munsell N1.5",
    "white": "ANSI Z535.1 safety white, Munsell N9.0",
    "marker red": "VRX marker buoy red, sRGB #CA0107 (Marine Buoys Australia's chart)",
    "marker green": "VRX marker buoy green, sRGB #107042 (Marine Buoys Australia's chart)",
    "round orange": "VRX round buoy orange, sRGB #FD3000 (Marine Buoys Australia's chart)",
    "can red": "VRX Sur-Mark 950410 can buoy red, sRGB #A94741",
    "can green": "VRX Sur-Mark 950400 can buoy green, sRGB #569479",
}

#: Refractive index of a buoy's polyethylene skin, or of a paint's binder.
SURFACE_INDEX = 1.5

#: The share of the light a new, glossy surface of :data:`SURFACE_INDEX` reflects as a mirror
#: (Fresnel at normal incidence, ``((n - 1) / (n + 1))^2``, 0.04): what a colour measurement
#: leaves out with the specular component, and what a surface roughened by sun and salt
#: scatters every way instead, a flat veil over its colour. A buoy's colour is its material's,
#: through and through (rotomoulded, pigmented polyethylene): there is no white beneath it to
#: wear down to.
WEATHERED_VEIL = ((SURFACE_INDEX - 1) / (SURFACE_INDEX + 1)) ** 2

#: Ranges of the wear of a fully worn (``wear=1``) real paint: the share of its surface
#: weathered matte (each share adds that share of :data:`WEATHERED_VEIL`), under grime
#: (Munsell 10YR 3/2) and wet (darkened as Lekner and Dorf 1988 give). Each object draws each
#: share uniformly within ``wear`` times its range. Weathering lightens and dulls a colour and
#: turns a saturated red towards pink, as any veil of white does (VRX's marker red, the most
#: saturated paint, by 8 degrees of CIELAB hue at most); grime and water dull and darken it
#: and keep its hue within 2.
FADING = (0.0, 1.0)
DIRT = (0.0, 0.1)
WETNESS = (0.0, 0.3)

#: Water's refractive index and its reflectance for diffuse light from outside (Lekner and
#: Dorf 1988), and the share of diffuse light it reflects back from inside.
WATER_INDEX = 1.333
WATER_DIFFUSE_REFLECTANCE = 0.066
WATER_INTERNAL_REFLECTANCE = 1.0 - (1.0 - WATER_DIFFUSE_REFLECTANCE) / WATER_INDEX**2


def _decode(srgb: npt.ArrayLike) -> np.ndarray:
    srgb = np.asarray(srgb, dtype=float)
    return np.where(srgb <= 0.04045, srgb / 12.92, ((srgb + 0.055) / 1.055) ** 2.4)


def _encode(linear: np.ndarray) -> np.ndarray:
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)


def wet_albedo(albedo: np.ndarray) -> np.ndarray:
    """The diffuse albedo of a surface under a film of water (Lekner and Dorf 1988).

    Light enters the film (losing the share the water reflects), and what the surface
    reflects is partly reflected back by the water's underside, again and again:
    ``(1 - r_e) (1 - r_i) a / (1 - r_i a)``. The film's own specular reflection is not added
    here (a scene's gloss is its regime's).
    """
    a = np.asarray(albedo, dtype=float)
    r_e, r_i = WATER_DIFFUSE_REFLECTANCE, WATER_INTERNAL_REFLECTANCE
    return (1 - r_e) * (1 - r_i) * a / (1 - r_i * a)


def worn_paints(base: np.ndarray, u: np.ndarray, wear: float) -> tuple[np.ndarray, np.ndarray]:
    """Real paints ``base`` (``(n, 3)`` encoded sRGB) worn from draws ``u`` in [0, 1).

    The three draws of each object are its shares weathered, under grime and wet (of
    :data:`FADING`, :data:`DIRT` and :data:`WETNESS`, scaled by ``wear``), applied in linear
    RGB in that order: the weathered share adds its share of :data:`WEATHERED_VEIL` (a flat
    reflectance), then grime and water are mixed over the surface. A reflectance recovered
    from linear RGB is linear in it, so this adds and mixes the reflectances themselves.

    Returns
    -------
    paint : numpy.ndarray
        ``(n, 3)`` the worn paints, encoded sRGB.
    shares : numpy.ndarray
        ``(n, 3)`` each object's shares weathered, under grime and wet.
    """
    u = np.asarray(u, dtype=float).reshape(len(base), 3)
    ranges = np.array([FADING, DIRT, WETNESS])
    shares = wear * (ranges[:, 0] + (ranges[:, 1] - ranges[:, 0]) * u)
    linear = _decode(base)
    f, d, w = (shares[:, i : i + 1] for i in range(3))
    linear = np.minimum(linear + f * WEATHERED_VEIL, 1.0)
    linear = (1 - d) * linear + d * _decode(GRIME)
    linear = (1 - w) * linear + w * wet_albedo(linear)
    return _encode(linear), shares


def wear_attrs(shares: np.ndarray | None, k: int) -> dict:
    """Object ``k``'s wear as its record gives it (empty for unworn paints)."""
    if shares is None:
        return {}
    f, d, w = (round(float(v), 4) for v in shares[k])
    return {"fading": f, "dirt": d, "wetness": w}


@dataclass(frozen=True)
class PaintedConfig(OutdoorConfig):
    """Settings of a RobotX scenario's paints.

    Attributes
    ----------
    paints
        ``"real"``: the published references of :mod:`colourgym.scene._paints`, each object
        worn by ``wear``; ``"vrx-primaries"``: the RobotX simulator's colours, varied by
        ``paint_jitter`` in sRGB.
    wear
        How worn real paints are (0: new, 1: the full ranges :data:`FADING`, :data:`DIRT`,
        :data:`WETNESS`).
    """

    paints: str = "real"
    wear: float = 1.0

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.paints not in PAINT_SETS:
            raise ColourGymError(f"unknown paints {self.paints!r}; valid: {', '.join(PAINT_SETS)}")
        if not (0.0 <= self.wear <= 1.0):
            raise ColourGymError(f"wear must be within [0, 1], got {self.wear}")

    def paint_table(self, which: str):
        """The table ``which`` (``totem``, ``signal``, ``buoy``...) of this config's paint set."""
        return PAINTS[self.paints][which]

    def vary(self, base: np.ndarray, u: np.ndarray):
        """Paints ``base`` varied from the draws ``u`` (``(n, 3)``): worn, or jittered.

        Returns the paints and the wear shares (``None`` for ``vrx-primaries``).
        """
        if self.paints == "real":
            return worn_paints(base, u, self.wear)
        return jittered_paints(base, u, self.paint_jitter), None
