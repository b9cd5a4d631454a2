"""The sky's radiance over the dome: where the diffuse light comes from, and in what colour.

Clear skies (and twilight) follow Preetham, Shirley and Smits (1999, "A practical analytic
model for daylight", SIGGRAPH 99: 91-100): the luminance ``Y`` and the chromaticity ``x, y``
over the dome each follow Perez et al.'s (1993, Solar Energy 50: 235-245) all-weather
function

    F(theta, gamma) = (1 + A exp(B / cos theta)) (1 + C exp(D gamma) + E cos^2 gamma)

of a direction's zenith angle ``theta`` and its angle ``gamma`` to the sun, relative to the
zenith: ``Y = Y_z F(theta, gamma) / F(0, theta_s)`` (their eq. 3), with the coefficients
``A..E`` linear in the turbidity ``T`` and the zenith's luminance and chromaticity from the
sun's zenith angle ``theta_s`` and ``T`` (their appendix A.2). Overcast skies follow the CIE
standard general sky (ISO 15469:2004 / CIE S 011/E:2003, Darula and Kittler 2002) of type 1,
the CIE overcast sky, ``L / L_z = f(chi) phi(Z) / (f(Z_s) phi(0))`` with the gradation
``phi(Z) = 1 + a exp(b / cos Z)`` and the indicatrix ``f(chi) = 1 + c (exp(d chi) -
exp(d pi / 2)) + e cos^2 chi``: the same form, with ``1 - c exp(d pi / 2)`` in place of
Perez's first 1, so one function evaluates both (:func:`relative_radiance`).

A direction's spectrum is the CIE daylight of its chromaticity (CIE 015:2018 section 4.1.2:
``S0 + M1 S1 + M2 S2``, the basis from colour-science) at its luminance, so the dome's
spectral radiance is three spatial weights ``w_k`` times three spectra ``B_k``. The spectra
are the daylight basis scaled per wavelength so that the dome's cosine-weighted integral over
the upper hemisphere is the scene's sky irradiance (SPECTRL2's diffuse light less the
circumsolar share that goes with the sun: :mod:`colourgym.scene._lighting`), band by band:
the model gives the dome's shape and its colour's variation, the atmosphere its spectrum and
level.

Faces are lit by the part of the dome they face: each weight's irradiance on a face of normal
``n`` is kept as its projection onto the real spherical harmonics of order 2, convolved with
the clamped cosine (Ramamoorthi and Hanrahan 2001, "An efficient representation for
irradiance environment maps", SIGGRAPH 01: 497-500; ``A_0 = pi``, ``A_1 = 2 pi / 3``,
``A_2 = pi / 4``), nine numbers per weight, evaluated at any normal (:func:`sh_basis`). For a
uniform sky they give ``(1 + n_z) / 2`` exactly, the isotropic sky the faces saw before.

Radiances here are times pi, in the units of irradiance (a white surface under a uniform sky
of this radiance would receive it), as everywhere in the background.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from colourgym.scene._spectral import WAVELENGTHS, _on_grid, observer_cmfs
from colourgym.utils._errors import ColourGymError, require

#: Preetham et al.'s (1999, appendix A.2) distribution coefficients: rows A..E, columns the
#: slope in T and the intercept, for the luminance Y and the chromaticities x and y.
PEREZ_Y = np.array([[0.1787, -1.4630], [-0.3554, 0.4275], [-0.0227, 5.3251],
                    [0.1206, -2.5771], [-0.0670, 0.3703]])  # fmt: skip
PEREZ_X = np.array([[-0.0193, -0.2592], [-0.0665, 0.0008], [-0.0004, 0.2125],
                    [-0.0641, -0.8989], [-0.0033, 0.0452]])  # fmt: skip
PEREZ_YC = np.array([[-0.0167, -0.2608], [-0.0950, 0.0092], [-0.0079, 0.2102],
                     [-0.0441, -1.6537], [-0.0109, 0.0529]])  # fmt: skip
#: The zenith's chromaticity, ``[T^2, T, 1] M [theta_s^3, theta_s^2, theta_s, 1]``.
ZENITH_X = np.array([[0.00166, -0.00375, 0.00209, 0.0],
                     [-0.02903, 0.06377, -0.03202, 0.00394],
                     [0.11693, -0.21196, 0.06052, 0.25886]])  # fmt: skip
ZENITH_YC = np.array([[0.00275, -0.00610, 0.00317, 0.0],
                      [-0.04214, 0.08970, -0.04153, 0.00516],
                      [0.15346, -0.26756, 0.06670, 0.26688]])  # fmt: skip

#: Preetham et al.'s turbidities over which their fits were made and are used here.
PREETHAM_T_RANGE = (2.0, 10.0)

#: CIE standard general skies (ISO 15469 / CIE S 011, table 1) by type: gradation ``a, b``
#: and indicatrix ``c, d, e``. Type 1 is the CIE overcast sky (steep gradation, uniform in
#: azimuth), 5 the uniform sky, 12 the CIE clear sky (low turbidity), 13 the clear sky of
#: a polluted atmosphere.
CIE_SKY_TYPES: dict[int, tuple[float, float, float, float, float]] = {
    1: (4.0, -0.70, 0.0, -1.0, 0.0),
    5: (0.0, -1.0, 0.0, -1.0, 0.0),
    12: (-1.0, -0.32, 10.0, -3.0, 0.45),
    13: (-1.0, -0.32, 16.0, -3.0, 0.30),
}

#: Rayleigh optical depth of the sea-level atmosphere at 550 nm (Bodhaine et al. 1999).
RAYLEIGH_550 = 0.0973
#: Angstrom exponent of the aerosol (pvlib's SPECTRL2 default), from 500 to 550 nm.
ANGSTROM_ALPHA = 1.14

#: Quadrature of the upper hemisphere: cells uniform in the cosine of the zenith angle and
#: in azimuth.
_N_MU, _N_PHI = 32, 64
#: The band of elevations, degrees, whose mean radiance is the sky a camera sees at the
#: horizon (:func:`horizon_radiance`): the airlight of fog.
HORIZON_BAND_DEG = 10.0


def preetham_turbidity(aod_500) -> np.ndarray:
    """Preetham et al.'s turbidity of air with aerosol optical depth ``aod_500`` at 500 nm.

    Their ``T`` is the ratio of the optical depth of haze and molecules to that of the
    molecules alone (Preetham et al. 1999, section 3.1): ``1 + tau_a(550) / tau_R(550)``,
    the aerosol's depth carried to 550 nm by :data:`ANGSTROM_ALPHA`. Clipped to
    :data:`PREETHAM_T_RANGE`, where their fits hold (below about 1.7 the zenith's
    gradation factor turns negative).
    """
    tau = np.asarray(aod_500, dtype=float) * (550.0 / 500.0) ** -ANGSTROM_ALPHA
    return np.clip(1.0 + tau / RAYLEIGH_550, *PREETHAM_T_RANGE)


def preetham_coefficients(turbidity) -> np.ndarray:
    """``(n, 3, 6)`` the distribution's ``A, B, C, D, E`` and leading 1, for ``Y, x, y``."""
    t = np.atleast_1d(np.asarray(turbidity, dtype=float))
    out = np.ones((len(t), 3, 6))
    for k, table in enumerate((PEREZ_Y, PEREZ_X, PEREZ_YC)):
        out[:, k, :5] = t[:, None] * table[:, 0] + table[:, 1]
    return out


def preetham_zenith(turbidity, sun_zenith) -> np.ndarray:
    """``(n, 3)`` the zenith's luminance (kcd m-2) and chromaticity ``x, y``.

    Preetham et al. (1999, appendix A.2): ``Y_z = (4.0453 T - 4.9710) tan(chi) - 0.2155 T +
    2.4192`` with ``chi = (4 / 9 - T / 120) (pi - 2 theta_s)``; ``sun_zenith`` in radians.
    """
    t = np.atleast_1d(np.asarray(turbidity, dtype=float))
    th = np.atleast_1d(np.asarray(sun_zenith, dtype=float))
    chi = (4.0 / 9.0 - t / 120.0) * (math.pi - 2.0 * th)
    lum = (4.0453 * t - 4.9710) * np.tan(chi) - 0.2155 * t + 2.4192
    tt = np.stack([t * t, t, np.ones_like(t)], axis=1)
    ss = np.stack([th**3, th**2, th, np.ones_like(th)], axis=1)
    x = np.einsum("ni,ij,nj->n", tt, ZENITH_X, ss)
    y = np.einsum("ni,ij,nj->n", tt, ZENITH_YC, ss)
    return np.stack([lum, x, y], axis=1)


def cie_coefficients(sky_type: int) -> np.ndarray:
    """``(6,)`` the CIE standard general sky of ``sky_type`` in :func:`relative_radiance`'s form."""
    if sky_type not in CIE_SKY_TYPES:
        raise ColourGymError(
            f"unknown CIE sky type {sky_type!r}; valid types: "
            f"{', '.join(str(k) for k in CIE_SKY_TYPES)}"
        )
    a, b, c, d, e = CIE_SKY_TYPES[sky_type]
    return np.array([a, b, c, d, e, 1.0 - c * math.exp(d * math.pi / 2.0)])


def relative_radiance(cos_theta, gamma, coeffs, *, cos_gamma=None) -> np.ndarray:
    """``(1 + a exp(b / cos theta)) (f0 + c exp(d gamma) + e cos^2 gamma)``.

    ``coeffs`` ``(..., 6)`` are ``a, b, c, d, e, f0`` (Perez: ``f0 = 1``; CIE:
    ``1 - c exp(d pi / 2)``), broadcast against ``cos_theta`` and ``gamma`` (radians) on
    their leading axes. At the horizon ``exp(b / cos theta)`` is taken as its limit, 0
    (every model's ``b`` is negative). ``cos_gamma``: ``cos(gamma)``, if at hand (and
    ``cos_theta`` clipped to ``[1e-4, 1]`` already): what the three distributions of one
    dome share.
    """
    a, b, c, d, e, f0 = (coeffs[..., i] for i in range(6))
    if cos_gamma is None:
        ct, cg = np.clip(cos_theta, 1e-4, 1.0), np.cos(gamma)
    else:
        ct, cg = cos_theta, cos_gamma
    return (1.0 + a * np.exp(b / ct)) * (f0 + c * np.exp(d * gamma) + e * cg * cg)


@lru_cache(maxsize=1)
def daylight_basis() -> tuple[np.ndarray, np.ndarray]:
    """``(3, 81)`` the CIE daylight basis S0, S1, S2 and ``(3,)`` their luminances (CIE 1931)."""
    colour = require("colour", "colour-science")
    basis = colour.colorimetry.SDS_BASIS_FUNCTIONS_CIE_ILLUMINANT_D_SERIES
    s = np.stack([_on_grid(basis[name]) for name in ("S0", "S1", "S2")])
    lum = s @ observer_cmfs()[:, 1]
    for a in (s, lum):
        a.setflags(write=False)
    return s, lum


def daylight_m1_m2(x, y) -> tuple[np.ndarray, np.ndarray]:
    """The CIE daylight factors ``M1, M2`` of chromaticity ``x, y`` (CIE 015:2018 eq. 4.8)."""
    m = 0.0241 + 0.2562 * x - 0.7341 * y
    return (-1.3515 - 1.7703 * x + 5.9114 * y) / m, (0.0300 - 31.4424 * x + 30.0717 * y) / m


#: Order-2 real spherical harmonics' constants and the clamped cosine's convolution
#: weights ``A_l / pi`` (Ramamoorthi and Hanrahan 2001, eqs. 3 and 8).
_SH_C = (0.282095, 0.488603, 1.092548, 0.315392, 0.546274)
_SH_CONV = np.array([1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25])


def sh_basis(n: np.ndarray) -> np.ndarray:
    """``(..., 9)`` the real spherical harmonics of order 2 at unit vectors ``n`` ``(..., 3)``.

    In the order ``Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), Y2-1 (yz), Y20, Y21 (xz),
    Y22 (x^2 - y^2)``.
    """
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    c0, c1, c2, c3, c4 = _SH_C
    terms = [np.full_like(x, c0), c1 * y, c1 * z, c1 * x, c2 * x * y, c2 * y * z,
             c3 * (3.0 * z * z - 1.0), c2 * x * z, c4 * (x * x - y * y)]  # fmt: skip
    return np.stack(terms, axis=-1)


@lru_cache(maxsize=1)
def _hemisphere() -> tuple[np.ndarray, np.ndarray]:
    """Directions of the upper hemisphere's quadrature cells and each cell's solid angle."""
    mu = (np.arange(_N_MU) + 0.5) / _N_MU
    phi = (np.arange(_N_PHI) + 0.5) * (2.0 * math.pi / _N_PHI)
    mu, phi = np.meshgrid(mu, phi, indexing="ij")
    s = np.sqrt(1.0 - mu * mu)
    dirs = np.stack([s * np.cos(phi), s * np.sin(phi), mu], axis=-1).reshape(-1, 3)
    d_omega = np.full(len(dirs), (1.0 / _N_MU) * (2.0 * math.pi / _N_PHI))
    for a in (dirs, d_omega):
        a.setflags(write=False)
    return dirs, d_omega


@dataclass(frozen=True, eq=False)
class SkyDomes:
    """The sky domes of many scenes, one row each.

    The radiance (times pi) towards a direction ``v`` of the upper hemisphere is
    ``sum_k w_k(v) spectra[k]`` with the weights ``w_k = Y / Y_S (1, M1, M2)``: the
    direction's luminance ``Y`` and daylight factors from its chromaticity, ``Y_S`` the
    luminance of ``S0 + M1 S1 + M2 S2`` (:meth:`weights`).

    Attributes
    ----------
    coeffs
        ``(S, 3, 6)`` the distributions of ``Y``, ``x`` and ``y`` (:func:`relative_radiance`).
    zenith
        ``(S, 3)`` the zenith's ``Y`` (any unit: the spectra carry the level), ``x``, ``y``.
    towards_sun
        ``(S, 3)`` unit vector towards the sun (at the horizon when it is below it).
    spectra
        ``(S, 3, 81)`` the spectra ``B_k``.
    sh
        ``(S, 3, 9)`` each weight's irradiance on a face, as order-2 spherical
        harmonics of the face's normal (:func:`sh_basis`), the sky below the horizon none.
    domed
        ``(S,)`` whether the row has a dome; a row without one is a uniform sky whose faces
        keep the renderer's ``(1 + n_z) / 2`` and whose background is the scene's
        :attr:`~colourgym.scene.Scene.sky_radiance`.
    """

    coeffs: np.ndarray
    zenith: np.ndarray
    towards_sun: np.ndarray
    spectra: np.ndarray
    sh: np.ndarray
    domed: np.ndarray

    def __post_init__(self) -> None:
        for f in self.__dataclass_fields__:
            getattr(self, f).setflags(write=False)

    def __len__(self) -> int:
        return len(self.domed)

    def __getitem__(self, index) -> SkyDomes:
        return self.take(index)

    def take(self, index) -> SkyDomes:
        """The domes of rows ``index`` (an index array or a slice)."""
        return SkyDomes(*(np.asarray(getattr(self, f)[index]) for f in self.__dataclass_fields__))

    @classmethod
    def uniform(cls, sky: np.ndarray) -> SkyDomes:
        """Rows without a dome for skies of spectral irradiance ``sky`` ``(S, 81)``."""
        n = len(sky)
        spectra = np.zeros((n, 3, sky.shape[1]))
        spectra[:, 0] = sky
        coeffs = np.tile(cie_coefficients(5), (n, 3, 1))
        zenith = np.tile([1.0, 0.3127, 0.3290], (n, 1))
        sh = np.zeros((n, 3, 9))
        sh[:, 0, :] = _UNIFORM_SH
        return cls(coeffs, zenith, np.tile([0.0, 0.0, 1.0], (n, 1)), spectra, sh,
                   np.zeros(n, dtype=bool))  # fmt: skip

    @classmethod
    def concatenate(cls, parts: list[SkyDomes]) -> SkyDomes:
        """The rows of ``parts``, one after another."""
        return cls(*(np.concatenate([getattr(p, f) for p in parts])
                     for f in cls.__dataclass_fields__))  # fmt: skip

    def weights(self, directions: np.ndarray) -> np.ndarray:
        """``(S, M, 3)`` the weights ``w_k`` along ``directions`` ``(S, M, 3)`` (unit vectors).

        Directions below the horizon get the horizon's weights.
        """
        cos_theta = np.clip(directions[..., 2], 1e-4, 1.0)
        cos_gamma = np.einsum("smi,si->sm", directions, self.towards_sun)
        gamma = np.arccos(np.clip(cos_gamma, -1.0, 1.0))
        cos_gamma = np.cos(gamma)  # as relative_radiance takes it, once for the three
        sun_theta = np.arccos(np.clip(self.towards_sun[:, 2], -1.0, 1.0))
        values = []
        for k in range(3):
            c = self.coeffs[:, k][:, None, :]
            at_zenith = relative_radiance(np.ones(len(self)), sun_theta, self.coeffs[:, k])
            radiance = relative_radiance(cos_theta, gamma, c, cos_gamma=cos_gamma)
            values.append(self.zenith[:, k, None] * radiance / at_zenith[:, None])
        lum, x, y = values
        m1, m2 = daylight_m1_m2(x, y)
        _, basis_lum = daylight_basis()
        scale = lum / (basis_lum[0] + m1 * basis_lum[1] + m2 * basis_lum[2])
        return np.stack([scale, scale * m1, scale * m2], axis=-1)

    def radiance(self, directions: np.ndarray) -> np.ndarray:
        """``(S, M, 81)`` the spectral radiance (times pi) along ``directions`` ``(S, M, 3)``."""
        return np.einsum("smk,skl->sml", self.weights(directions), self.spectra)

    def irradiance(self, normals: np.ndarray) -> np.ndarray:
        """``(S, M, 81)`` the sky's spectral irradiance on faces of unit ``normals`` ``(S, M, 3)``.

        From the spherical harmonics (:attr:`sh`); the water below is not included.
        """
        e = np.einsum("smj,skj->smk", sh_basis(normals), self.sh)
        return np.einsum("smk,skl->sml", e, self.spectra)


#: Normals the irradiance is fitted at (a Fibonacci lattice over the sphere), and the
#: weight of the one facing straight up, whose irradiance is the sky's on the water and the
#: light a person adapts to: the fit then holds it to within a fraction of a percent.
_N_NORMALS = 200
_UP_WEIGHT = 1000.0


@lru_cache(maxsize=1)
def _irradiance_fit() -> np.ndarray:
    """``(9, G)`` the map from a dome's weights on :func:`_hemisphere` to its irradiance's SH.

    The irradiance on a face is the clamped-cosine integral of the dome; at each normal of a
    lattice it is exact on the quadrature, and the nine coefficients are its weighted least
    squares fit (an irradiance is smooth, so order 2 follows it to a few percent where a
    projection of the radiance rings at the horizon's sharp edge).
    """
    dirs, d_omega = _hemisphere()
    i = np.arange(_N_NORMALS) + 0.5
    z = 1.0 - 2.0 * i / _N_NORMALS
    r = np.sqrt(1.0 - z * z)
    phi = math.pi * (1.0 + 5.0**0.5) * i
    normals = np.concatenate([[[0.0, 0.0, 1.0]], np.stack([r * np.cos(phi), r * np.sin(phi), z],
                                                             axis=1)])  # fmt: skip
    kernel = np.clip(normals @ dirs.T, 0.0, None) * d_omega / math.pi
    basis = sh_basis(normals)
    weight = np.ones(len(normals))
    weight[0] = _UP_WEIGHT
    lhs = basis.T @ (weight[:, None] * basis)
    out = np.linalg.solve(lhs, basis.T @ (weight[:, None] * kernel))
    out.setflags(write=False)
    return out


def _level(coeffs: np.ndarray, zenith: np.ndarray, sun_theta: np.ndarray) -> np.ndarray:
    """``(n,)`` the factor ``Y_z / F_Y(0, theta_s)`` that every weight of a dome carries.

    It swings widely with the turbidity (Preetham's zenith is dark in the clearest air), so
    the table holds the flux and harmonics divided by it, which vary smoothly.
    """
    return zenith[:, 0] / relative_radiance(np.ones(len(coeffs)), sun_theta, coeffs[:, 0])


def _fit(coeffs: np.ndarray, zenith: np.ndarray, sun_theta: np.ndarray):
    """The flux ``(n, 3)`` and irradiance SH ``(n, 3, 9)`` of domes with the sun along +x.

    Both over the domes' :func:`_level`.
    """
    n = len(coeffs)
    dirs, d_omega = _hemisphere()
    towards = np.stack([np.sin(sun_theta), np.zeros(n), np.cos(sun_theta)], axis=1)
    dome = SkyDomes(coeffs, zenith, towards, np.zeros((n, 3, len(WAVELENGTHS))),
                    np.zeros((n, 3, 9)), np.ones(n, dtype=bool))  # fmt: skip
    w = dome.weights(np.broadcast_to(dirs, (n, *dirs.shape)))
    flux = np.einsum("smk,m->sk", w, dirs[:, 2] * d_omega) / math.pi
    sh = np.einsum("smk,jm->skj", w, _irradiance_fit())
    level = _level(coeffs, zenith, sun_theta)
    return flux / level[:, None], sh / level[:, None, None]


_UNIFORM_SH = np.einsum("m,jm->j", np.ones(_N_MU * _N_PHI), _irradiance_fit())

#: Nodes of the table of clear domes: the sun's elevation (degrees, finer near the horizon)
#: and Preetham's turbidity (finer below 3, where the zenith's gradation changes fastest).
ELEVATION_NODES = np.concatenate([np.arange(0.0, 10.0, 1.0), np.arange(10.0, 90.001, 4.0)])
T_NODES = np.concatenate([np.arange(2.0, 2.95, 0.1), np.arange(3.0, 10.001, 0.5)])


@lru_cache(maxsize=1)
def _clear_table() -> tuple[np.ndarray, np.ndarray]:
    """Flux ``(E, T, 3)`` and SH ``(E, T, 3, 9)`` of Preetham's domes, the sun along +x."""
    e, t = np.meshgrid(np.radians(ELEVATION_NODES), T_NODES, indexing="ij")
    e, t = e.ravel(), t.ravel()
    theta = math.pi / 2.0 - e
    flux, sh = _fit(preetham_coefficients(t), preetham_zenith(t, theta), theta)
    shape = (len(ELEVATION_NODES), len(T_NODES))
    flux, sh = flux.reshape(*shape, 3), sh.reshape(*shape, 3, 9)
    for a in (flux, sh):
        a.setflags(write=False)
    return flux, sh


def _rotated(sh: np.ndarray, azimuth: np.ndarray) -> np.ndarray:
    """SH ``(n, 3, 9)`` of domes with the sun along +x, turned by ``azimuth`` about +z.

    A dome symmetric about the sun's vertical has no terms odd in ``y``; turning it moves
    the ``x`` terms of order ``m`` into their ``y`` partners by ``m`` times the angle.
    """
    out = sh.copy()
    c1, s1 = np.cos(azimuth)[:, None], np.sin(azimuth)[:, None]
    c2, s2 = np.cos(2 * azimuth)[:, None], np.sin(2 * azimuth)[:, None]
    out[..., 3], out[..., 1] = sh[..., 3] * c1, sh[..., 3] * s1  # x, y
    out[..., 7], out[..., 5] = sh[..., 7] * c1, sh[..., 7] * s1  # xz, yz
    out[..., 8], out[..., 4] = sh[..., 8] * c2, sh[..., 8] * s2  # x^2 - y^2, xy
    return out


def _corners(nodes: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x = np.clip(x, nodes[0], nodes[-1])
    i = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, len(nodes) - 2)
    return i, (x - nodes[i]) / (nodes[i + 1] - nodes[i])


def sky_domes(
    elevation: np.ndarray, azimuth: np.ndarray, aod_500: np.ndarray, overcast: np.ndarray,
    sky: np.ndarray,
) -> SkyDomes:  # fmt: skip
    """The domes of scenes whose sky has spectral irradiance ``sky`` on a horizontal face.

    Parameters
    ----------
    elevation, azimuth
        ``(S,)`` the sun's elevation and azimuth (radians, the azimuth counter-clockwise from
        +x); below the horizon the twilight sky is Preetham's with the sun at the horizon.
    aod_500
        ``(S,)`` the aerosol optical depth at 500 nm (:func:`preetham_turbidity`).
    overcast
        ``(S,)`` whether the sky is under cloud: the CIE overcast sky (type 1), of one colour.
    sky
        ``(S, 81)`` the irradiance the dome integrates to, band by band.

    Notes
    -----
    A clear dome's flux and irradiance come from a table over the sun's elevation and the
    turbidity (:data:`ELEVATION_NODES` x :data:`T_NODES`), built once and interpolated
    bilinearly, then turned to the sun's azimuth; its radiance (:meth:`SkyDomes.weights`)
    is evaluated exactly.
    """
    elevation = np.atleast_1d(np.asarray(elevation, dtype=float))
    azimuth = np.atleast_1d(np.asarray(azimuth, dtype=float))
    overcast = np.broadcast_to(np.asarray(overcast, dtype=bool), elevation.shape)
    sky = np.asarray(sky, dtype=float).reshape(len(elevation), -1)
    up = np.clip(elevation, 0.0, math.pi / 2.0)
    towards = np.stack([np.cos(up) * np.cos(azimuth), np.cos(up) * np.sin(azimuth), np.sin(up)],
                       axis=1)  # fmt: skip
    t = preetham_turbidity(np.broadcast_to(aod_500, elevation.shape))
    coeffs = preetham_coefficients(t)
    zenith = preetham_zenith(t, math.pi / 2.0 - up)
    table_flux, table_sh = _clear_table()
    ie, fe = _corners(ELEVATION_NODES, np.degrees(up))
    it, ft = _corners(T_NODES, t)
    flux = np.zeros((len(up), 3))
    sh = np.zeros((len(up), 3, 9))
    for a in (0, 1):
        for b in (0, 1):
            wgt = (fe if a else 1.0 - fe) * (ft if b else 1.0 - ft)
            flux += wgt[:, None] * table_flux[ie + a, it + b]
            sh += wgt[:, None, None] * table_sh[ie + a, it + b]
    if overcast.any():
        coeffs[overcast, 0] = cie_coefficients(1)
        coeffs[overcast, 1:] = cie_coefficients(5)
        zenith[overcast] = (1.0, 0.3127, 0.3290)
        o_flux, o_sh = _overcast_fit()
        flux[overcast], sh[overcast] = o_flux, o_sh
    level = _level(coeffs, zenith, math.pi / 2.0 - up)
    flux *= level[:, None]
    sh = _rotated(sh * level[:, None, None], azimuth)
    basis, _ = daylight_basis()
    model = flux @ basis  # the model's own irradiance spectrum, up to a constant
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(model > 0, sky / model, 0.0)
    spectra = ratio[:, None, :] * basis[None]
    return SkyDomes(coeffs, zenith, towards, spectra, sh, np.ones(len(up), dtype=bool))


@lru_cache(maxsize=1)
def _overcast_fit() -> tuple[np.ndarray, np.ndarray]:
    """The CIE overcast dome's flux ``(3,)`` and SH ``(3, 9)`` (it has no sun to turn to)."""
    coeffs = np.stack([cie_coefficients(1), cie_coefficients(5), cie_coefficients(5)])[None]
    flux, sh = _fit(coeffs, np.array([[1.0, 0.3127, 0.3290]]), np.zeros(1))
    return flux[0], sh[0]


def horizon_radiance(domes: SkyDomes, band_deg: float = HORIZON_BAND_DEG) -> np.ndarray:
    """``(S, 81)`` the mean radiance (times pi) of the sky within ``band_deg`` of the horizon.

    Over all azimuths, uniform in elevation: the sky a camera looking out to sea sees, and
    the light fog scatters towards it.
    """
    elev = np.radians((np.arange(8) + 0.5) * band_deg / 8.0)
    phi = (np.arange(32) + 0.5) * (2.0 * math.pi / 32.0)
    e, p = np.meshgrid(elev, phi, indexing="ij")
    dirs = np.stack([np.cos(e) * np.cos(p), np.cos(e) * np.sin(p), np.sin(e)], -1).reshape(-1, 3)
    out = domes.radiance(np.broadcast_to(dirs, (len(domes), *dirs.shape))).mean(axis=1)
    return np.where(domes.domed[:, None], out, 0.0)
