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
  (the cosine of the angle is taken as 1 within the glow, where nearly all of it lies).
- The sun's disc in a frame (:func:`sun_disc`), inside the aureole: 0.2666 degrees in
  radius, limb darkened by Hestroffer and Magnan's (1998) law ``mu^alpha(lambda)`` band by
  band, carrying the beam's irradiance (the sun's less the glow's) in the sun's spectrum,
  each pixel the disc's mean over its area (the disc is about a pixel across at 160x120,
  4.5 at 640x480). Its reflection in the water is the glint, not drawn again.
- The water below the horizon: its body's diffuse reflection of sun and sky (as before), the
  Fresnel reflection (n = 1.34) of the sky, glow included, in the mirror direction, and the
  sun's glint: the reflection of the beam by wave facets whose slopes are isotropic Gaussian
  with Cox and Munk's (1954) mean square slope. A ray that views the water at zenith angle
  ``v`` sees, from facets tilted by ``b`` with incidence ``w``, radiance
  ``E rho(w) p / (4 cos(v) cos^4(b))`` (Cox and Munk; Zhang and Wang 2010, Opt. Express 18:
  5814), ``E`` the beam's normal irradiance (the sun's less its circumsolar part), ``p`` the
  slope density ``exp(-tan^2 b / mss) / (pi mss)``, times Smith's (1967) shadowing and
  masking of facets by other waves for Gaussian slopes, ``1 / (1 + L(v) + L(sun))``, which
  keeps the glint finite at grazing views. Multiple reflections are not modelled. That is
  the glint's expectation, which the patch sampler keeps; a frame (:func:`sea_frame`) draws
  it as glitter, the sparkle of discrete facets of :data:`FACET_SIZE` (:func:`glitter`),
  the same on average, seeded from the scene.

A frame's smooth terms are evaluated on a grid of rays about half a degree apart and
interpolated where that holds them to :data:`FRAME_TOLERANCE`, pixel by pixel elsewhere
(:func:`sea_frame`): within 0.5 % of :func:`sea_background` everywhere
(``tests/render/test_background.py``). The parts' reflections, where the mirror ray meets
a part rather than the sky, and the waterline are the renderer's
(:mod:`colourgym.render._pyrender`): these functions see only the sky in the water.

In a room (the webcam's) every such ray meets the wall, lit by the room's diffuse light and
:data:`WALL_LAMP_SHARE` of the lamp's.

Values are raw camera signals in the units of a white surface under irradiance 1 (a radiance
times pi), before exposure and fog.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from colourgym.render._geometry import look_at
from colourgym.scene._atmosphere import fresnel_water
from colourgym.scene._lighting import CIRCUMSOLAR_SCALE_DEG, _water_body
from colourgym.scene._skydome import SkyDomes
from colourgym.scene._spectral import WAVELENGTHS
from colourgym.utils._channels import by_channel

#: Share of the lamp's irradiance that a room's wall receives (its diffuse light is all).
WALL_LAMP_SHARE = 0.3


def _glow_norm() -> float:
    """Solid-angle integral of ``exp(-angle / s)`` over the sphere, steradians."""
    a = 1.0 / math.radians(CIRCUMSOLAR_SCALE_DEG)
    return 2.0 * math.pi * (1.0 + math.exp(-a * math.pi)) / (1.0 + a * a)


_GLOW_NORM = _glow_norm()

#: The sun's angular radius, degrees: the IAU 2015 nominal solar radius (695,700 km) seen
#: from 1 au.
SUN_RADIUS_DEG = 0.2666
_SUN_SIN = math.sin(math.radians(SUN_RADIUS_DEG))
#: The disc's solid angle, steradians (its tangent plane's, exact to 1e-5).
SUN_SOLID_ANGLE = math.pi * _SUN_SIN**2
#: Nodes in ``mu`` of each scene's table of the disc's raw signal.
_LIMB_NODES = np.linspace(0.0, 1.0, 129)


def limb_exponent(wavelength_nm) -> np.ndarray:
    """The exponent ``alpha`` of the sun's limb darkening ``I(mu) / I(1) = mu^alpha``.

    Hestroffer and Magnan's (1998, A&A 333: 338-342) one-parameter law, with their fit of
    its wavelength dependence ``alpha = -0.023 + 0.292 / lambda`` (``lambda`` in um):
    ``mu`` is the cosine of the angle between the line of sight and the normal of the sun's
    surface, ``sqrt(1 - (r / R)^2)`` at a fraction ``r / R`` of the disc's radius. The limb
    darkens more in the blue (``alpha`` 0.71 at 400 nm) than in the red (0.39 at 700 nm).
    """
    return -0.023 + 0.292 / (np.asarray(wavelength_nm, dtype=float) / 1000.0)


def _limb_table(sun_spd: np.ndarray, beam: np.ndarray, response: np.ndarray) -> np.ndarray:
    """``(A, K, 3)`` the disc's raw signal (radiance times pi) at :data:`_LIMB_NODES`.

    Band by band ``mu^alpha (alpha + 2) / 2``, whose mean over the disc's area is 1, times
    the beam's spectral irradiance over the disc's solid angle: the disc integrates to the
    beam's irradiance at every wavelength.
    """
    alpha = limb_exponent(WAVELENGTHS)
    profile = _LIMB_NODES[:, None] ** alpha[None, :] * (alpha + 2.0) / 2.0
    spectral = beam[:, None, None] * sun_spd[:, None, :] * profile[None]
    return (math.pi / SUN_SOLID_ANGLE) * spectral @ response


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
    limb
        ``(A, K, 3)`` the raw signal (radiance times pi) of the sun's disc at ``K`` values
        of ``mu`` from 0 (the limb) to 1 (the centre), limb darkened
        (:func:`limb_exponent`); ``None``: the disc is not drawn.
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
    limb: np.ndarray | None = None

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
            limb=_limb_table(batch.sun_spd, beam, response),
        )  # fmt: skip

    def take(self, index: np.ndarray) -> SeaLight:
        """The terms of scenes ``index``."""
        terms: list[Any] = [None if getattr(self, f) is None else getattr(self, f)[index]
                            for f in self.__dataclass_fields__]  # fmt: skip
        return SeaLight(*terms)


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
    domed: np.ndarray | list[int] = (
        np.flatnonzero(light.dome.domed) if light.dome is not None else []
    )
    if len(domed) and len(domed) == len(light.sky):  # every scene's dome: no uniform sky
        assert light.dome is not None and light.dome_raw is not None  # as of_batch sets them
        w = light.dome.take(domed).weights(rays[domed])
        return np.einsum("amk,akc->amc", w, light.dome_raw[domed])
    out = np.broadcast_to(light.sky[:, None, :], rays.shape).copy()
    if len(domed):
        assert light.dome is not None and light.dome_raw is not None
        w = light.dome.take(domed).weights(rays[domed])
        out[domed] = np.einsum("amk,akc->amc", w, light.dome_raw[domed])
    return out


def sky_glow(rays: np.ndarray, light: SeaLight) -> np.ndarray:
    """The sky's raw signal along ``rays`` (``(A, M, 3)``, pointing away from the camera)."""
    level = _glow_level(rays, light)
    return sky_dome(rays, light) + by_channel(level[..., None], light.sun[:, None, :])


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
    out = by_channel(sun_part[..., None], light.sun[:, None, :])
    out += by_channel(fresnel[..., None], sky_dome(mirror, light))
    if below.any():
        out += by_channel(below[..., None], light.diffuse[:, None, :])
    if light.indoors.any():
        out = np.where(light.indoors[:, None, None], light.wall[:, None, :], out)
    return out


def _glint(rays, below, cos_view, light: SeaLight) -> np.ndarray:
    """``(A, M)`` the glint's level (times the sun's raw colour) along ``rays``."""
    return _glint_terms(rays, below, cos_view, light)[0]


def _glint_terms(rays, below, cos_view, light: SeaLight) -> tuple[np.ndarray, np.ndarray]:
    """The glint's level and the chance that one facet glints, each ``(A, M)``.

    The chance is that of a facet's slope sending some of the sun's disc along the ray, and
    of the facet being neither shadowed nor masked: the slope density times the solid angle
    of normals that reflect the disc, ``SUN_SOLID_ANGLE / (4 cos(w))``, over ``cos^3(b)``
    (solid angle to slope), times Smith's term.
    """
    out = np.zeros(rays.shape[:2])
    chance = np.zeros(rays.shape[:2])
    # The facet that sends the beam along the ray: normal along (to camera + to sun).
    half = light.towards_sun[:, None, :] - rays
    norm = np.sqrt(np.einsum("ami,ami->am", half, half))
    ct = half[..., 2] / np.maximum(norm, 1e-12)
    mss = light.mss[:, None]
    ok = below & (ct > 1e-3) & (light.beam > 0)[:, None]
    ok &= (1.0 - ct * ct) < _GLINT_REACH * mss * ct * ct
    if not ok.any():
        return out, chance
    rows = np.nonzero(ok)[0]
    ctg, mg, cv = ct[ok], light.mss[rows], cos_view[ok]
    tan2 = (1.0 - ctg * ctg) / (ctg * ctg)
    density = np.exp(-tan2 / mg) / (math.pi * mg)
    cos_inc = np.einsum("ki,ki->k", -rays[ok], half[ok]) / norm[ok]
    shadow = 1.0 / (1.0 + _smith(cv, mg) + _smith(light.towards_sun[rows, 2], mg))
    radiance = light.beam[rows] * fresnel_water(cos_inc) * density * shadow / (4.0 * cv * ctg**4)
    out[ok] = math.pi * radiance
    chance[ok] = density * shadow * SUN_SOLID_ANGLE / (4.0 * cos_inc * ctg**3)
    return out, chance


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


#: Samples across the sun's disc (at least) when its coverage of each pixel is integrated.
_DISC_SAMPLES = 24


def sun_disc(camera, rays: np.ndarray, visible: np.ndarray, light: SeaLight):
    """The sun's disc in a frame: the pixels it covers and what it adds to each.

    Parameters
    ----------
    camera
        The frame's :class:`~colourgym.scene.CameraPose`.
    rays
        ``(h, w, 3)`` its pixels' rays (:func:`~colourgym.render._geometry.camera_rays`).
    visible
        ``(h, w)`` the pixels where the open sky shows (no part drawn, the ray above the
        horizon).
    light
        One scene's terms (its first row is used).

    Returns
    -------
    index, value
        The flat indices of the pixels the disc covers, ``(k,)``, and the raw signal it
        adds to each, ``(k, 3)``: the mean of the limb-darkened disc (:attr:`SeaLight.limb`)
        over the pixel, each pixel sampled on a grid of :data:`_DISC_SAMPLES` samples or
        more across the disc, the samples below the horizon left out (the sea hides them).
        Its sum times each pixel's solid angle is the beam's irradiance (times pi).
    """
    none = (np.zeros(0, dtype=np.int64), np.zeros((0, 3)))
    if light.limb is None or not light.beam[0] > 0 or light.indoors[0]:
        return none
    h, w = visible.shape
    rot = look_at(camera.position, camera.target)[:3, :3]
    s = rot.T @ light.towards_sun[0]  # in the camera's frame, which looks along -z
    if s[2] >= 0.0:
        return none
    t = math.tan(camera.yfov / 2.0)
    aspect = t * w / h
    # A disc wholly outside one of the frustum's four sides covers no pixel: off to the
    # side, it would be bounded by a box that grows with the square of the angle (a sun
    # 85 degrees off the axis boxed the whole frame: two seconds of samples for nothing).
    reach = math.sin(math.radians(SUN_RADIUS_DEG)) * 1.01 + 1e-9
    for nx, ny, nz in ((1.0, 0.0, aspect), (-1.0, 0.0, aspect), (0.0, 1.0, t), (0.0, -1.0, t)):
        if (nx * s[0] + ny * s[1] + nz * s[2]) / math.sqrt(nx * nx + ny * ny + nz * nz) > reach:
            return none
    pitch = 2.0 * t / h  # the image plane's units a pixel
    gx, gy = s[0] / -s[2], s[1] / -s[2]
    col = (gx / aspect + 1.0) / 2.0 * w - 0.5
    row = (1.0 - gy / t) / 2.0 * h - 0.5
    # The disc's radius in pixels, bounded above (it grows off the axis).
    radius = math.tan(math.radians(SUN_RADIUS_DEG)) * (1.0 + gx * gx + gy * gy) / pitch
    r0, r1 = max(0, math.floor(row - radius) - 1), min(h - 1, math.ceil(row + radius) + 1)
    c0, c1 = max(0, math.floor(col - radius) - 1), min(w - 1, math.ceil(col + radius) + 1)
    if r0 > r1 or c0 > c1:
        return none
    n = max(4, math.ceil(_DISC_SAMPLES / (2.0 * radius)))
    sub = (np.arange(n) + 0.5) / n - 0.5
    rows = (np.arange(r0, r1 + 1)[:, None] + sub[None, :]).ravel()
    cols = (np.arange(c0, c1 + 1)[:, None] + sub[None, :]).ravel()
    px, py = np.meshgrid(((cols + 0.5) / w * 2.0 - 1.0) * t * w / h,
                         (1.0 - (rows + 0.5) / h * 2.0) * t)  # fmt: skip
    d = np.stack([px, py, -np.ones_like(px)], axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    cos = d @ s
    x2 = (1.0 - cos * cos) / (_SUN_SIN * _SUN_SIN)
    inside = (cos > 0.0) & (x2 < 1.0) & ((d @ rot.T)[..., 2] >= 0.0)
    mu = np.sqrt(np.clip(1.0 - x2, 0.0, 1.0))
    limb = light.limb[0]
    value = np.stack([np.interp(mu, _LIMB_NODES, limb[:, c]) for c in range(3)], axis=-1)
    value *= inside[..., None]
    nr, nc = r1 - r0 + 1, c1 - c0 + 1
    pixel = value.reshape(nr, n, nc, n, 3).mean(axis=(1, 3))
    keep = visible[r0 : r1 + 1, c0 : c1 + 1] & (pixel.max(axis=-1) > 0.0)
    rr, cc = np.nonzero(keep)
    return (rr + r0) * w + (cc + c0), pixel[rr, cc]


#: The widest cell, degrees, between the nodes at which a frame's background is evaluated
#: (a whole number of pixels; a frame whose pixels are wider is evaluated at each), and the
#: relative error at a cell's centre above which the whole cell is evaluated pixel by pixel.
FRAME_CELL_DEG = 0.5
FRAME_TOLERANCE = 2e-3
#: The side of a wave facet, metres: the capillary waves' scale (their wavelength at the
#: least phase speed, where gravity and surface tension balance, is 1.7 cm).
FACET_SIZE = 0.01


def sea_frame(camera, rays: np.ndarray, empty: np.ndarray, light: SeaLight, facets=None,
              below=None):  # fmt: skip
    """The background of a whole frame at sea: sky, water, glitter and the sun's disc.

    :func:`sea_background` as a frame's pixels see it, ``(h, w, 3)`` (meaningful where
    ``empty``, the pixels no part covers), for one scene (``light``'s first row):

    - the background with its smooth glint, and each facet's chance to glint, are
      evaluated at nodes :data:`FRAME_CELL_DEG` or less apart (at every pixel of a frame
      whose pixels are wider) and interpolated bilinearly; a cell whose centre misses its
      exact background by more than :data:`FRAME_TOLERANCE` (relative, in any channel),
      one that the horizon crosses, and their neighbours are evaluated pixel by pixel;
    - the glint is drawn as the sparkle of discrete facets (:func:`glitter`);
    - the sun's disc is added where the open sky shows (:func:`sun_disc`); its reflection
      is the glint's.

    Returns the frame (C-contiguous) and what the sparkle and the disc add to the smooth
    background on the ``empty`` pixels (:class:`Unmetered`): what a camera's meter does
    not read (the disc saturates the sensor; the sparkle changes from frame to frame as the
    waves move, and the meter settles over many frames). ``facets``: :func:`facet_counts`
    of the frame's rays, ``(h * w,)``, if at hand (they are the camera's alone), as
    ``below``, ``rays[..., 2] < 0``.
    """
    one = light.take(np.zeros(1, dtype=np.int64))
    h, w = empty.shape
    if below is None:
        below = rays[..., 2] < 0
    glints = bool(one.beam[0] > 0)
    out, fields = _interpolated(lambda r: _sea_fields(r, one), camera, rays, empty, below,
                                one.sun[0], glint=glints)  # fmt: skip
    top, where, change = h, np.zeros((0, w), dtype=bool), np.zeros((0, w))
    if glints:
        flat = fields.reshape(-1, 2)
        glint = below & (fields[..., 0] > 0)
        index = np.flatnonzero(glint)
        level = flat[index, 0]
        # The rays only where the facets are not at hand (the renderer's are).
        sparkle = glitter(camera, rays.reshape(-1, 3)[index] if facets is None else None,
                          level, flat[index, 1], one,
                          None if facets is None else facets[index])  # fmt: skip
        lit = np.flatnonzero(sparkle)
        # Drawn wherever the glint is (the pattern is the scene's), added where no part is,
        # and only where a facet glints: most of the glint's pixels draw none, and adding
        # their 0 would change nothing.
        seen = empty.ravel()[index[lit]]
        out.reshape(-1, 3)[index[lit[seen]]] += by_channel(sparkle[lit[seen], None], one.sun[0])
        # What the sparkle adds, sparkle less smooth glint, over the rows from the glint's
        # first: as a frame, which the meter's frame takes away at once (numpy's indexed
        # arithmetic over the many pixels of the glint costs several times more).
        top = int(index[0]) // w if len(index) else h
        change = 0.0 - fields[top:, :, 0]
        change.reshape(-1)[index[lit] - top * w] = sparkle[lit] - level[lit]
        where = glint[top:] & empty[top:]
    disc, value = sun_disc(camera, rays, empty & ~below, one)
    out[np.unravel_index(disc, below.shape)] += value
    return out, Unmetered(top, where, change, one.sun[0], disc, value)


class Unmetered(NamedTuple):
    """What a frame's sparkle and the sun's disc add to its smooth background (:func:`sea_frame`).

    Attributes
    ----------
    top
        The first row of the frame that the glint reaches (its height if none).
    where, change, sun
        ``(h - top, w)`` the pixels from row ``top`` on where the sparkle is drawn (the
        glint's empty pixels), and ``(h - top, w)`` what it adds to each (the sparkle less
        the smooth glint; meaningful where ``where``) in the sun's raw colour ``sun``
        ``(3,)``: the camera reads it only if it meters on the frame.
    disc, value
        The flat indices of the pixels the sun's disc covers and what it adds to each
        (:func:`sun_disc`).
    """

    top: int
    where: np.ndarray
    change: np.ndarray
    sun: np.ndarray
    disc: np.ndarray
    value: np.ndarray

    @classmethod
    def none(cls, w: int = 0) -> Unmetered:
        """Nothing added."""
        return cls(0, np.zeros((0, w), dtype=bool), np.zeros((0, w)), np.zeros(3),
                   np.zeros(0, dtype=np.int64), np.zeros((0, 3)))  # fmt: skip

    def any(self) -> bool:
        """Whether anything is added to any pixel."""
        return bool(len(self.disc)) or bool(self.where.any())

    def removed_from(self, raw: np.ndarray, transmission: np.ndarray | None = None):
        """``raw`` ``(h, w, 3)`` less what is added, a new array.

        ``transmission``: ``(h, w)`` the share of each pixel's light that the fog lets
        through, if any, which what is added goes through too.
        """
        excess, value = by_channel(self.change[..., None], self.sun), self.value
        if transmission is not None:
            excess = excess * transmission[self.top :, :, None]
            value = value * transmission.reshape(-1)[self.disc][:, None]
        out = raw.copy()
        rows = out[self.top :]
        np.subtract(rows, excess, out=rows, where=self.where[..., None])
        out.reshape(-1, 3)[self.disc] -= value
        return out


def _sea_fields(rays: np.ndarray, light: SeaLight) -> np.ndarray:
    """``(M, 5)`` the background's fields along ``rays`` ``(M, 3)``.

    The background without the glint (3), the glint's level and each facet's chance to
    glint (:func:`_glint_terms`).
    """
    out = np.zeros((len(rays), 5))
    out[:, :3] = sea_background(rays[None], light, glint=False)[0]
    if light.beam[0] > 0:
        below = rays[:, 2] < 0
        level, chance = _glint_terms(rays[None], below[None],
                                     np.where(below, -rays[:, 2], 1.0)[None], light)  # fmt: skip
        out[:, 3], out[:, 4] = level[0], chance[0]
    return out


def _node_rays(camera, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """``(len(rows), len(cols), 3)`` the rays through pixels ``rows`` x ``cols``.

    Any pixels, in or beyond the frame, as :func:`~colourgym.render._geometry.camera_rays`
    makes them.
    """
    pose = look_at(camera.position, camera.target)
    aspect = camera.width / camera.height
    t = math.tan(camera.yfov / 2)
    gx = ((cols + 0.5) / camera.width * 2 - 1) * t * aspect
    gy = (1 - (rows + 0.5) / camera.height * 2) * t
    x, y = np.meshgrid(gx, gy)
    d = np.stack([x, y, -np.ones_like(x)], axis=-1) @ pose[:3, :3].T
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def _grow(flag: np.ndarray) -> np.ndarray:
    """Cells ``flag`` and their eight neighbours."""
    out = flag.copy()
    out[1:] |= flag[:-1]
    out[:-1] |= flag[1:]
    grown = out.copy()
    grown[:, 1:] |= out[:, :-1]
    grown[:, :-1] |= out[:, 1:]
    return grown


def _stride(camera) -> int:
    """Pixels between a frame's nodes: the most whose cell is :data:`FRAME_CELL_DEG` wide."""
    return max(1, int(FRAME_CELL_DEG / math.degrees(camera.yfov / camera.height)))


def _upsample(at: np.ndarray, h: int, w: int, k: int, out: np.ndarray | None = None):
    """Bilinear from nodes every ``k`` pixels (``(ny, nx, C)``) to pixels, ``(h, w, C)``.

    Each pixel is ``a (1 - f) + b f`` along the rows of nodes, then along the columns, in
    that order; written into ``out`` (``(h, w, C)``) if given, else a new C-contiguous
    array.
    """
    f = np.arange(k) / k
    ny, nx, c = at.shape
    # Across, field by field and an offset at a time, (C, ny, k, nx - 1) (with the fields
    # innermost numpy would take C numbers a loop), then in the frame's order, (ny, w, C).
    planar = np.ascontiguousarray(np.moveaxis(at, -1, 0))
    across = np.empty((c, ny, k, nx - 1))
    for j in range(k):
        across[:, :, j] = planar[..., :-1] * (1.0 - f[j]) + planar[..., 1:] * f[j]
    across = np.ascontiguousarray(across.transpose(1, 3, 2, 0)).reshape(ny, -1, c)[:, :w]
    # Then down, the frame's rows at one offset in their cells at a time, through a product
    # of that size: a temporary the size of the frame costs more than its products.
    out = np.empty((h, w, c)) if out is None else out
    step = np.empty((ny - 1, w, c))
    for i in range(min(k, h)):
        rows = out[i::k]
        m = len(rows)
        np.multiply(across[:m], 1.0 - f[i], out=rows)
        np.multiply(across[1 : m + 1], f[i], out=step[:m])
        rows += step[:m]
    return out


@functools.lru_cache(maxsize=8)
def _frame_grid(camera) -> tuple[np.ndarray, np.ndarray]:
    """The rays of a frame's nodes and of its cells' centres (:func:`_interpolated`), flat.

    The camera's alone, kept for the last few cameras (read-only): most scenarios keep one.
    """
    k = _stride(camera)
    ny, nx = -(-camera.height // k) + 1, -(-camera.width // k) + 1
    ys, xs = np.arange(ny) * k, np.arange(nx) * k
    nodes = _node_rays(camera, ys, xs).reshape(-1, 3)
    centres = _node_rays(camera, ys[:-1] + k // 2, xs[:-1] + k // 2).reshape(-1, 3)
    for a in (nodes, centres):
        a.setflags(write=False)
    return nodes, centres


def _interpolated(f, camera, rays, need, below, sun, glint=True):
    """``f`` (``(M, 5)`` of rays, :func:`_sea_fields`) over a frame, as two arrays.

    From a grid of nodes, exact where interpolation is not (``need``: the pixels that
    matter; ``below``: those whose rays meet the water; ``sun``: the sun's raw colour).
    Returns ``(h, w, 3)`` the background without the glint (fields 0-2, C-contiguous) and
    ``(h, w, 2)`` the glint's fields (3-4), meaningful where ``below`` (0 in the rows above
    the first that meets the water); ``None`` for them without ``glint``.
    """
    h, w = need.shape
    k = _stride(camera)

    def split(v):
        return np.ascontiguousarray(v[..., :3]), np.ascontiguousarray(v[..., 3:]) if glint else None

    if k == 1:
        return split(f(rays.reshape(-1, 3)).reshape(h, w, -1))
    ny, nx = -(-h // k) + 1, -(-w // k) + 1  # the last cells may overhang the frame
    node_rays, centre_rays = _frame_grid(camera)
    at = f(node_rays).reshape(ny, nx, -1)
    out = _upsample(at[..., :3], h, w, k)
    fields = None
    if glint:
        # Only from the first row of cells that meets the water: the glint is the water's.
        fields = np.empty((h, w, 2))
        water_rows = np.flatnonzero(below.any(axis=1))
        top = water_rows[0] // k if len(water_rows) else ny - 1
        fields[: top * k] = 0.0
        if top * k < h:
            _upsample(at[top:, :, 3:], h - top * k, w, k, out=fields[top * k :])
    # The cells' centres: the background with its glint, exact against interpolated.
    exact = f(centre_rays).reshape(ny - 1, nx - 1, -1)
    guess = (at[:-1, :-1] + at[1:, :-1] + at[:-1, 1:] + at[1:, 1:]) / 4.0  # bilinear there

    def total(v):
        return v[..., :3] + v[..., 3:4] * sun

    flag = (np.abs(total(guess) - total(exact)) > FRAME_TOLERANCE * np.abs(total(exact))).any(-1)
    # Cells the horizon crosses: sky on one side, water on the other.
    rows_below = below.any(axis=1), (~below).any(axis=1)
    cell_of_row = np.arange(h) // k
    cross = np.zeros(ny - 1, dtype=bool)
    cross[cell_of_row[rows_below[0]]] = True
    side = np.zeros(ny - 1, dtype=bool)
    side[cell_of_row[rows_below[1]]] = True
    flag |= (cross & side)[:, None]
    grown = _grow(flag)
    redo = np.repeat(np.repeat(grown, k, axis=0)[:h], k, axis=1)[:, :w] & need
    redo = np.flatnonzero(redo)  # once, for the three arrays indexed by it
    if len(redo):
        exact = f(np.take(rays.reshape(-1, 3), redo, axis=0))  # (as [redo], faster)
        out.reshape(-1, 3)[redo] = exact[:, :3]
        if glint:
            fields.reshape(-1, 2)[redo] = exact[:, 3:]
    return out, fields


def glitter_seed(camera, light: SeaLight) -> int:
    """The seed of a frame's facets: from its camera and its sun and waves, nothing else.

    The same scene gives the same sparkle, frame after frame, whatever the sensor's noise.
    """
    import hashlib

    key = np.concatenate([np.asarray(camera.position, dtype=float),
                          np.asarray(camera.target, dtype=float),
                          [camera.yfov, camera.width, camera.height],
                          light.towards_sun[0], light.mss[:1], light.beam[:1]])  # fmt: skip
    return int.from_bytes(hashlib.sha256(key.tobytes()).digest()[:8], "little")


def facet_counts(camera, rays: np.ndarray) -> np.ndarray:
    """``(M,)`` how many wave facets the footprint on the water of each of ``rays`` holds.

    ``n = Omega h^2 / (cos^3(v) FACET_SIZE^2)`` (:func:`glitter`), for rays ``(M, 3)`` that
    meet the water; meaningless for the others.
    """
    cv = -rays[:, 2]
    forward = np.asarray(camera.target, dtype=float) - np.asarray(camera.position, dtype=float)
    forward /= np.linalg.norm(forward)
    pixel = (2.0 * math.tan(camera.yfov / 2.0) / camera.height) ** 2 * (rays @ forward) ** 3
    with np.errstate(divide="ignore"):
        return pixel * camera.position[2] ** 2 / cv**3 / FACET_SIZE**2


def glitter(camera, rays: np.ndarray | None, level: np.ndarray, chance: np.ndarray,
            light: SeaLight, facets: np.ndarray | None = None):  # fmt: skip
    """The glint on pixels of the water as the sparkle of discrete wave facets, ``(M,)``.

    ``rays`` ``(M, 3)`` meet the water; ``level`` and ``chance`` are the smooth glint
    along them and each facet's chance to glint (:func:`_glint_terms`). A pixel's
    footprint on the water holds ``n = Omega h^2 / (cos^3(v) FACET_SIZE^2)`` facets
    (``Omega`` the pixel's solid angle, ``h`` the camera's height, ``v`` the ray's zenith
    angle). The pixel then shows ``N`` glinting facets, Poisson with mean ``lam = n q``,
    and its level is the smooth glint's times ``N / lam``: the same on average, sparkling
    where ``lam`` is small (few facets in a pixel, or few that can glint) and smooth where
    it is large. The draws come from :func:`glitter_seed`, one for each pixel whose ray
    meets the water where the glint is not 0, parts or not, in the frame's order: the
    pattern is the scene's. ``facets``: :func:`facet_counts` of ``rays``, if at hand
    (``rays`` may then be ``None``).
    """
    if facets is None:
        assert rays is not None, "glitter needs the rays or their facet counts"
        facets = facet_counts(camera, rays)
    lam = facets * chance
    rng = np.random.default_rng(glitter_seed(camera, light))
    count = rng.poisson(np.maximum(lam, 0.0))
    # Only the facets that glint: most pixels draw none (N = 0 is a level of 0), and a
    # draw is 0 wherever lam is.
    out = np.zeros(len(lam))
    some = np.flatnonzero(count)
    out[some] = level[some] * count[some] / lam[some]
    return out
