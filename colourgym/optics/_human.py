"""Light to percept: what a person sees of a surface, with colour constancy.

References
----------
- Lam, K. M. (1985). *Metamerism and colour constancy*. PhD thesis, University of Bradford:
  the Bradford transform, fitted to corresponding-colour data.
- Foster, D. H. (2011). Color constancy. *Vision Research* 51(7), 674-700: constancy indices of
  about 0.7-0.9 in natural scenes.
- Kraft, J. M. and Brainard, D. H. (1999). Mechanisms of color constancy under nearly natural
  viewing. *PNAS* 96(1), 307-312: the local surround is a strong cue to the light.
- Delahunt, P. B. and Brainard, D. H. (2004). Color constancy under changes in reflected
  illumination. *J. Vision* 4(9):8: constancy to a change of the light reflected onto a
  surface follows its local surround almost entirely.
- Arend, L. E., Reeves, A., Schirillo, J. and Goldstein, R. (1991). Simultaneous color
  constancy: papers with diverse Munsell values. *JOSA A* 8(4), 661-672: the constancy index
  in CIE 1976 u'v'.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from colourgym.scene._spectral import illuminant_d65, observer_cmfs
from colourgym.utils._errors import ColourGymError, require

#: Chromatic adaptation transforms accepted by :func:`adapted_lab`.
ADAPTATION_TRANSFORMS = ("CAT02", "CAT16", "Bradford", "Von Kries")

#: The transform simulated people adapt with. Of :data:`ADAPTATION_TRANSFORMS`, Bradford (Lam
#: 1985, fitted to corresponding colours) brings surfaces under another light closest to their
#: colours under D65 (the ColorChecker under illuminant A: 2.1 CIEDE2000 on average, against
#: 2.5 for CAT02, 3.2 for CAT16 and 4.1 for von Kries), and people's names hold across lights
#: nearly as if constancy were complete (Hansen, Walter and Gegenfurtner 2007): it keeps the
#: most names of the RobotX objects at sunset (``benchmarks/person_calibration.py``).
PERSON_TRANSFORM = "Bradford"

#: People's degree of adaptation by default. With it a neutral face lit as the adapting white
#: is seen with a constancy index of 0.9, at the top of the 0.7-0.9 that observers reach in
#: natural scenes (Foster 2011), and names hold across daylight about as well as when a
#: person is asked twice (Olkkonen, Hansen and Gegenfurtner 2009).
ADAPTATION_DEGREE = 0.9

#: The share of the light on the surface in the white a person adapts to, against the scene's
#: light, each taken by its chromaticity (relative, not by irradiance). Constancy follows a
#: surface's local surround almost entirely (Kraft and Brainard 1999; Delahunt and Brainard
#: 2004): a face in shadow or turned from the sun is seen in its own light, with a trace of the
#: scene's (the faint blue of shadows under a low sun: a constancy index of about 0.7 there).
SURFACE_WEIGHT = 0.95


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
    degree: float | np.ndarray = 1.0,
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
    degrees = np.broadcast_to(np.asarray(degree, dtype=float), white.shape[:1])[:, None]
    gain = degrees * lms_wr / (white @ m.T) + (1.0 - degrees)
    matrix = _cat_inverse(transform) @ (gain[:, :, None] * m)
    return np.einsum("nij,nj->ni", matrix, np.asarray(xyz))


def adapted_xyz(
    reflectance: np.ndarray,
    spd: np.ndarray,
    *,
    degree: float | np.ndarray = 1.0,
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


def adapting_white(
    face: np.ndarray, scene: np.ndarray, surface_weight: float = SURFACE_WEIGHT
) -> np.ndarray:
    """The white a person adapts to, looking at a surface in the light ``face`` in a scene.

    The lights are mixed by their chromaticities, not their irradiances: each is scaled to
    one luminance first, so a face that gets a tenth of the scene's light (turned from the
    sun, in a shadow) still has ``surface_weight`` of the say. The white has the face's
    luminance.

    Parameters
    ----------
    face
        Spectral irradiance on the surface, ``(81,)`` or ``(n, 81)``.
    scene
        The scene's light (:meth:`~colourgym.scene.Scene.illuminant`), same shape.
    surface_weight
        The face's share, in [0, 1] (:data:`SURFACE_WEIGHT`).
    """
    if not (0.0 <= surface_weight <= 1.0):
        raise ColourGymError(f"surface_weight must be within [0, 1], got {surface_weight}")
    face = np.asarray(face, dtype=float)
    scene = np.asarray(scene, dtype=float)
    ybar = observer_cmfs()[:, 1]
    y_face = np.maximum(face @ ybar, 1e-30)[..., None]
    y_scene = np.maximum(scene @ ybar, 1e-30)[..., None]
    return surface_weight * face + (1.0 - surface_weight) * scene * (y_face / y_scene)


def uv_of(xyz: np.ndarray) -> np.ndarray:
    """CIE 1976 UCS chromaticity ``(u', v')`` of XYZ, shape ``(..., 2)``."""
    xyz = np.asarray(xyz, dtype=float)
    d = np.maximum(xyz[..., 0] + 15.0 * xyz[..., 1] + 3.0 * xyz[..., 2], 1e-30)
    return np.stack([4.0 * xyz[..., 0] / d, 9.0 * xyz[..., 1] / d], axis=-1)


def constancy_index(seen: np.ndarray, light: np.ndarray, reference: np.ndarray) -> float:
    """Colour constancy index of a neutral surface, pooled: ``1 - sum |b - a| / sum |c - a|``.

    Arend et al. (1991)'s index in CIE 1976 u'v': ``a`` the reference white (perfect
    constancy: the neutral looks as under the reference light), ``b`` what is seen (the
    chromaticity the percept has under the reference), ``c`` the light's own chromaticity (no
    constancy). 1 discounts the light fully, 0 not at all; below 0 the cast seen is stronger
    than the light's. The distances are summed over the surfaces before the ratio, so faces
    lit nearly as the reference weigh little.

    Parameters
    ----------
    seen
        XYZ of the neutral as seen, referred to ``reference`` (:func:`adapted_xyz`),
        ``(n, 3)``.
    light
        XYZ of the light on each, ``(n, 3)``.
    reference
        XYZ of the reference white, ``(3,)``.
    """
    a = uv_of(np.asarray(reference, dtype=float))
    seen_d = np.linalg.norm(uv_of(seen) - a, axis=-1).sum()
    light_d = np.linalg.norm(uv_of(light) - a, axis=-1).sum()
    if light_d <= 0:
        raise ColourGymError("the light is the reference's own colour: no cast to discount")
    return float(1.0 - seen_d / light_d)


def adapted_lab(
    reflectance: np.ndarray,
    spd: np.ndarray,
    *,
    degree: float | np.ndarray = 1.0,
    transform: str = "CAT02",
) -> np.ndarray:
    """CIELAB (D65 reference) of surfaces as a person adapted to the light ``spd`` sees them.

    The surface's XYZ under ``spd`` is adapted from the light's white to D65's white; with full
    adaptation a surface looks nearly as it would in daylight: colour constancy.
    """
    return lab_of_adapted(adapted_xyz(reflectance, spd, degree=degree, transform=transform))
