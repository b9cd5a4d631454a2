"""What a camera ray that meets no part sees at sea: the sky, its glow, the water and the glint.

One function serves the renderer (every pixel) and the patch sampler (a grid of rays, and the
rays its points hide), so the two see the same background.

- The sky: its dome (:mod:`colourgym.scene._skydome`: Preetham et al.'s clear sky, the CIE
  overcast sky) along each ray, or :attr:`Scene.sky_radiance` for a scene without one, plus
  the circumsolar glow. The dome integrates to the sky's irradiance less the circumsolar
  share, which the glow carries, so none of the diffuse light is counted twice. The Hay and
  Davies (1980) split of the diffuse light already used for the lighting gives the glow's
  irradiance (:attr:`Scene.circumsolar`, the sun's spectrum); its radiance falls as
  ``exp(-angle / s)`` with the angle to the sun, ``s`` :data:`~colourgym.scene._lighting.
  CIRCUMSOLAR_SCALE_DEG`, normalised so that it integrates over the sphere to that irradiance
  (the cosine of the angle is taken as 1 within the glow, where nearly all of it lies). The
  sun's disc is not drawn (a pixel or two at 160x120, which a sensor clips).
- The water below the horizon: its body's diffuse reflection of sun and sky (as before), the
  Fresnel reflection (n = 1.34) of the sky, glow included, in the mirror direction, and the
  sun's glint: the reflection of the beam by wave facets whose slopes are isotropic Gaussian
  with Cox and Munk's (1954) mean square slope. A ray that views the water at zenith angle
  ``v`` sees, from facets tilted by ``b`` with incidence ``w``, radiance
  ``E rho(w) p / (4 cos(v) cos^4(b))`` (Cox and Munk; Zhang and Wang 2010, Opt. Express 18:
  5814), ``E`` the beam's normal irradiance (the sun's less its circumsolar part), ``p`` the
  slope density ``exp(-tan^2 b / mss) / (pi mss)``, times Smith's (1967) shadowing and
  masking of facets by other waves for Gaussian slopes, ``1 / (1 + L(v) + L(sun))``, which
  keeps the glint finite at grazing views. Multiple reflections are not modelled. The
  parts' reflections, where the mirror ray meets a part rather than the sky, and the
  waterline are the renderer's (:mod:`colourgym.render._pyrender`): this function sees
  only the sky in the water.

In a room (the webcam's) every such ray meets the wall, lit by the room's diffuse light and
:data:`WALL_LAMP_SHARE` of the lamp's.

Values are raw camera signals in the units of a white surface under irradiance 1 (a radiance
times pi), before exposure and fog.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from colourgym.scene._atmosphere import fresnel_water
from colourgym.scene._lighting import CIRCUMSOLAR_SCALE_DEG, _water_body
from colourgym.scene._skydome import SkyDomes

#: Share of the lamp's irradiance that a room's wall receives (its diffuse light is all).
WALL_LAMP_SHARE = 0.3


def _glow_norm() -> float:
    """Solid-angle integral of ``exp(-angle / s)`` over the sphere, steradians."""
    a = 1.0 / math.radians(CIRCUMSOLAR_SCALE_DEG)
    return 2.0 * math.pi * (1.0 + math.exp(-a * math.pi)) / (1.0 + a * a)


_GLOW_NORM = _glow_norm()


@dataclass(frozen=True, eq=False)
class SeaLight:
    """Per-scene terms of the background, rows of scenes (``(A, 3)`` raw colours).

    Attributes
    ----------
    sky
        The isotropic sky's raw signal (:attr:`Scene.sky_radiance`).
    sun
        The raw signal of the sun's spectrum at irradiance 1.
    circumsolar, beam
        ``(A,)`` the glow's irradiance and the beam's (the sun's less the glow's).
    towards_sun
        ``(A, 3)`` unit vector towards the sun.
    diffuse
        The water body's diffuse reflection of sun and sky.
    mss
        ``(A,)`` the waves' mean square slope.
    indoors, wall
        ``(A,)`` whether the scene is in a room, and ``(A, 3)`` its wall's raw signal.
    dome
        The skies' domes (:class:`~colourgym.scene._skydome.SkyDomes`); ``None``: every
        sky uniform, of :attr:`sky`.
    dome_raw
        ``(A, 3, 3)`` the raw signal of each dome's three spectra.
    """

    sky: np.ndarray
    sun: np.ndarray
    circumsolar: np.ndarray
    beam: np.ndarray
    towards_sun: np.ndarray
    diffuse: np.ndarray
    mss: np.ndarray
    indoors: np.ndarray
    wall: np.ndarray
    dome: SkyDomes | None = None
    dome_raw: np.ndarray | None = None

    @classmethod
    def of_batch(cls, batch, response: np.ndarray) -> SeaLight:
        """The terms of every scene of a :class:`~colourgym.scene.SceneBatch`."""
        sun_cos = np.maximum(0.0, -batch.sun_direction[:, 2])
        sun_spd = batch.sun_spd * batch.sun_irradiance[:, None]
        sky_spd = batch.sky_spd * batch.sky_irradiance[:, None]
        diffuse = (_water_body() * (sun_spd * sun_cos[:, None] + sky_spd)) @ response
        up = -batch.sun_direction[:, 2] > 0
        circ = np.where(up, batch.circumsolar, 0.0)
        beam = np.where(up, np.maximum(batch.sun_irradiance - batch.circumsolar, 0.0), 0.0)
        return cls(
            sky=batch.sky_radiance @ response, sun=batch.sun_spd @ response, circumsolar=circ,
            beam=beam, towards_sun=-batch.sun_direction, diffuse=diffuse,
            mss=np.asarray(batch.wave_slope_variance, dtype=float), indoors=batch.indoors,
            wall=(batch.wall_reflectance * (sky_spd + WALL_LAMP_SHARE * sun_spd)) @ response,
            dome=batch.sky_dome, dome_raw=batch.sky_dome.spectra @ response,
        )  # fmt: skip

    def take(self, index: np.ndarray) -> SeaLight:
        """The terms of scenes ``index``."""
        return SeaLight(*(None if getattr(self, f) is None else getattr(self, f)[index]
                          for f in self.__dataclass_fields__))  # fmt: skip


#: Angles from the sun beyond which the glow is not computed, where it has fallen below
#: exp(-16) (1e-7) of its peak.
_GLOW_REACH = math.cos(math.radians(16 * CIRCUMSOLAR_SCALE_DEG))
#: Facet slopes beyond which the glint is not computed: a density under exp(-40).
_GLINT_REACH = 40.0


def _glow_level(rays: np.ndarray, light: SeaLight) -> np.ndarray:
    """``(A, M)`` the glow's level (times the sun's raw colour) along ``rays``."""
    level = np.zeros(rays.shape[:2])
    if not (light.circumsolar > 0).any():
        return level
    cos = np.einsum("ami,ai->am", rays, light.towards_sun)
    near = (cos > _GLOW_REACH) & (light.circumsolar > 0)[:, None]
    rows = np.nonzero(near)[0]
    a = 1.0 / math.radians(CIRCUMSOLAR_SCALE_DEG)
    level[near] = (
        (math.pi / _GLOW_NORM)
        * light.circumsolar[rows]
        * np.exp(-a * np.arccos(np.minimum(cos[near], 1.0)))
    )
    return level


def sky_dome(rays: np.ndarray, light: SeaLight) -> np.ndarray:
    """``(A, M, 3)`` the dome's raw signal along ``rays`` (upward), without the glow.

    Scenes without a dome see their uniform :attr:`SeaLight.sky`.
    """
    out = np.broadcast_to(light.sky[:, None, :], rays.shape).copy()
    if light.dome is None:
        return out
    domed = np.flatnonzero(light.dome.domed)
    if len(domed):
        w = light.dome.take(domed).weights(rays[domed])
        out[domed] = np.einsum("amk,akc->amc", w, light.dome_raw[domed])
    return out


def sky_glow(rays: np.ndarray, light: SeaLight) -> np.ndarray:
    """The sky's raw signal along ``rays`` (``(A, M, 3)``, pointing away from the camera)."""
    level = _glow_level(rays, light)
    return sky_dome(rays, light) + level[..., None] * light.sun[:, None, :]


def sea_background(rays: np.ndarray, light: SeaLight, glint: bool = True) -> np.ndarray:
    """The raw signal of the sky above the horizon and the water below, along ``rays``.

    ``rays`` are ``(A, M, 3)`` unit vectors from the camera, ``M`` rays of each of ``A``
    scenes (rows of ``light``). Returns ``(A, M, 3)``, before exposure and fog; without the
    sun's glint if ``glint`` is false.
    """
    below = rays[..., 2] < 0
    mirror = rays.copy()
    np.abs(mirror[..., 2], out=mirror[..., 2])
    # Above the horizon the sky; below it, the sky in the mirror direction, reflected by
    # Fresnel's law, over the water body's own light; the sun's glint on top.
    level = _glow_level(mirror, light)
    cos_view = np.where(below, -rays[..., 2], 1.0)
    fresnel = np.where(below, fresnel_water(cos_view), 1.0)
    sun_part = fresnel * level
    if glint and (light.beam > 0).any():
        sun_part += _glint(rays, below, cos_view, light)
    out = sun_part[..., None] * light.sun[:, None, :]
    out += fresnel[..., None] * sky_dome(mirror, light)
    if below.any():
        out += below[..., None] * light.diffuse[:, None, :]
    if light.indoors.any():
        out = np.where(light.indoors[:, None, None], light.wall[:, None, :], out)
    return out


def _glint(rays, below, cos_view, light: SeaLight) -> np.ndarray:
    """``(A, M)`` the glint's level (times the sun's raw colour) along ``rays``."""
    out = np.zeros(rays.shape[:2])
    # The facet that sends the beam along the ray: normal along (to camera + to sun).
    half = light.towards_sun[:, None, :] - rays
    norm = np.sqrt(np.einsum("ami,ami->am", half, half))
    ct = half[..., 2] / np.maximum(norm, 1e-12)
    mss = light.mss[:, None]
    ok = below & (ct > 1e-3) & (light.beam > 0)[:, None]
    ok &= (1.0 - ct * ct) < _GLINT_REACH * mss * ct * ct
    if not ok.any():
        return out
    rows = np.nonzero(ok)[0]
    ctg, mg, cv = ct[ok], light.mss[rows], cos_view[ok]
    tan2 = (1.0 - ctg * ctg) / (ctg * ctg)
    density = np.exp(-tan2 / mg) / (math.pi * mg)
    cos_inc = np.einsum("ki,ki->k", -rays[ok], half[ok]) / norm[ok]
    shadow = 1.0 / (1.0 + _smith(cv, mg) + _smith(light.towards_sun[rows, 2], mg))
    radiance = light.beam[rows] * fresnel_water(cos_inc) * density * shadow / (4.0 * cv * ctg**4)
    out[ok] = math.pi * radiance
    return out


def _smith(cos_zenith: np.ndarray, mss: np.ndarray) -> np.ndarray:
    """Smith's shadowing term ``L`` of a direction at ``cos_zenith`` over Gaussian slopes.

    ``L = (exp(-n^2) / (n sqrt(pi)) - erfc(n)) / 2`` with ``n = cot(zenith) / sqrt(mss)``
    (Smith 1967, IEEE Trans. Antennas Propag. 15: 668-671; the slopes of one direction
    have variance ``mss / 2``).
    """
    from scipy.special import erfc

    c = np.clip(cos_zenith, 1e-6, 1.0 - 1e-12)
    nu = c / np.sqrt(1.0 - c * c) / np.sqrt(mss)
    return 0.5 * (np.exp(-nu * nu) / (nu * math.sqrt(math.pi)) - erfc(nu))
