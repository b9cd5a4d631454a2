"""What a camera ray that meets no part sees at sea: the sky, its glow, the water and the glint.

One function serves the renderer (every pixel) and the patch sampler (a grid of rays, and the
rays its points hide), so the two see the same background.

- The sky: isotropic, :attr:`Scene.sky_radiance`, plus the circumsolar glow. The Hay and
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
  keeps the glint finite at grazing views. Multiple reflections are not modelled.

Values are raw camera signals in the units of a white surface under irradiance 1 (a radiance
times pi), before exposure and fog.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from colourgym.scene._atmosphere import fresnel_water
from colourgym.scene._lighting import CIRCUMSOLAR_SCALE_DEG, _water_body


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
    """

    sky: np.ndarray
    sun: np.ndarray
    circumsolar: np.ndarray
    beam: np.ndarray
    towards_sun: np.ndarray
    diffuse: np.ndarray
    mss: np.ndarray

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
            mss=np.asarray(batch.wave_slope_variance, dtype=float),
        )  # fmt: skip

    def take(self, index: np.ndarray) -> SeaLight:
        """The terms of scenes ``index``."""
        return SeaLight(*(getattr(self, f)[index] for f in self.__dataclass_fields__))


def sky_glow(rays: np.ndarray, light: SeaLight) -> np.ndarray:
    """The sky's raw signal along ``rays`` (``(A, M, 3)``, pointing away from the camera)."""
    out = np.broadcast_to(light.sky[:, None, :], rays.shape).copy()
    has = light.circumsolar > 0
    if has.any():
        cos = np.clip(np.einsum("ami,ai->am", rays, light.towards_sun), -1.0, 1.0)
        angle = np.arccos(cos)
        a = 1.0 / math.radians(CIRCUMSOLAR_SCALE_DEG)
        level = (math.pi / _GLOW_NORM) * light.circumsolar[:, None] * np.exp(-a * angle)
        out += level[..., None] * light.sun[:, None, :]
    return out


def sea_background(rays: np.ndarray, light: SeaLight, glint: bool = True) -> np.ndarray:
    """The raw signal of the sky above the horizon and the water below, along ``rays``.

    ``rays`` are ``(A, M, 3)`` unit vectors from the camera, ``M`` rays of each of ``A``
    scenes (rows of ``light``). Returns ``(A, M, 3)``, before exposure and fog; without the
    sun's glint if ``glint`` is false.
    """
    below = rays[..., 2] < 0
    mirror = rays.copy()
    mirror[..., 2] = np.abs(mirror[..., 2])
    # Above the horizon the sky; below it, the sky in the mirror direction.
    sky = sky_glow(mirror, light)
    if not below.any():
        return sky
    cos_view = np.where(below, -rays[..., 2], 1.0)
    fresnel = np.where(below, fresnel_water(cos_view), 0.0)
    water = light.diffuse[:, None, :] + fresnel[..., None] * sky
    lit = light.beam > 0
    if glint and lit.any():
        # The facet that sends the beam along the ray: normal along (to camera + to sun).
        half = light.towards_sun[:, None, :] - rays
        norm = np.sqrt(np.einsum("ami,ami->am", half, half))
        cos_tilt = half[..., 2] / np.maximum(norm, 1e-12)
        cos_inc = np.einsum("ami,ami->am", -rays, half) / np.maximum(norm, 1e-12)
        ok = below & (cos_tilt > 1e-3) & lit[:, None]
        ct = np.where(ok, cos_tilt, 1.0)
        tan2 = (1.0 - ct * ct) / (ct * ct)
        mss = light.mss[:, None]
        density = np.exp(-tan2 / mss) / (math.pi * mss)
        shadow = 1.0 / (1.0 + _smith(cos_view, mss) + _smith(light.towards_sun[:, 2:3], mss))
        radiance = (
            light.beam[:, None] * fresnel_water(np.where(ok, cos_inc, 1.0)) * density * shadow
            / (4.0 * cos_view * ct**4)
        )  # fmt: skip
        glint = np.where(ok, math.pi * radiance, 0.0)
        water = water + glint[..., None] * light.sun[:, None, :]
    return np.where(below[..., None], water, sky)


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
