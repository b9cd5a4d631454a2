"""The analytic patch sampler: an object's visible pixels without a rasteriser.

Each named part is covered by a fixed set of points, area-uniform on its primitive. For a
scene, the points are posed, those facing the camera, in its view and (at sea) above the
water's surface are kept, as the renderer's waterline hides what lies below z = 0, and each
is given the colour the renderer would give it: the same sun, sky and water shading terms
(the sun's cosine, the sky dome's irradiance at the point's normal, or the uniform sky's
(1 + n_z) / 2, and the water's (1 - n_z) / 2), the same spectral response of its surface to
each light, emission, fog and camera pipeline. A point stands for
the pixels around it, weighted by its area's projection, foreshortening over distance
squared; its colour is their average, so its sensor noise is a pixel's over the square root
of their number. Shadows cast by other objects, occlusion by other objects and specular
highlights are not modelled.

For a white balance or an exposure taken from the frame, the frame's statistics are computed
the same way (:func:`frame_statistics`): the sky with its glow about the sun, the water and
the sun's glint on it (``render._background``, the renderer's own functions) on a grid of
the camera's rays, and every part over them, named or not, from its points.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property, lru_cache
from typing import NamedTuple

import numpy as np

from colourgym.optics._camera import (
    HIGHLIGHT_SHARE,
    METER_FLOOR,
    METERED_MODES,
    SHADES_OF_GREY_P,
    WHITE_PATCH_SHARE,
    CameraModel,
    CameraPipeline,
    centre_weights,
    top_mean,
)
from colourgym.render._background import SeaLight, sea_background
from colourgym.render._geometry import camera_rays, unit_mesh
from colourgym.render._water import WET_BAND, wet, wet_reflectance
from colourgym.scene._batch import PART_SHAPES, SceneBatch
from colourgym.scene._scene import Scene
from colourgym.scene._skydome import sh_basis
from colourgym.utils._errors import ColourGymError
from colourgym.utils._thumbnail import thumb_stride

#: Scenes per vectorised chunk of :meth:`PatchSampler.observe_many`.
_CHUNK = 128


@lru_cache(maxsize=16)
def unit_area(shape: str) -> float:
    """Surface area of a unit primitive."""
    return float(unit_mesh(shape).area)


@lru_cache(maxsize=16)
def unit_samples(shape: str, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` points, area-uniform, and their normals on a unit primitive (the renderer's).

    The points are quasi-random (a scrambled Halton sequence, fixed seed): the first
    coordinate picks the face by its share of the area (faces in raster order over the
    primitive), and the other two the place on the face. They cover the
    surface more evenly than independent draws, so fewer points give the same agreement with
    the image.
    """
    from scipy.stats import qmc

    mesh = unit_mesh(shape)
    u = qmc.Halton(3, scramble=True, seed=0).random(n)
    # Faces in raster order, by how far their normal tilts up, then by their direction
    # around the axis, so that spreading the first coordinate spreads the points over the
    # primitive (the mesh's own face order is periodic and would line up with the sequence).
    centre = mesh.triangles_center
    tilt = np.round(mesh.face_normals[:, 2], 1)
    order = np.lexsort((np.arctan2(centre[:, 1], centre[:, 0]), tilt))
    cum = np.cumsum(mesh.area_faces[order]) / mesh.area
    face = order[np.minimum(np.searchsorted(cum, u[:, 0]), len(cum) - 1)]
    tri = mesh.triangles[face]
    r1, r2 = np.sqrt(u[:, 1]), u[:, 2]
    points = (
        (1.0 - r1)[:, None] * tri[:, 0]
        + (r1 * (1.0 - r2))[:, None] * tri[:, 1]
        + (r1 * r2)[:, None] * tri[:, 2]
    )
    if shape == "sphere":
        normals = points / np.linalg.norm(points, axis=1, keepdims=True)
    else:
        normals = mesh.face_normals[face]
    return np.asarray(points, dtype=float), np.asarray(normals, dtype=float)


class PatchSampler:
    """Observe every object's named surface in a scene from its spectra, without rendering.

    Parameters
    ----------
    camera
        The camera's colour pipeline. A white balance or an exposure computed from the frame
        (``"grey-world"``, ``"shades-of-grey"``, ``"white-patch"``; ``"average"``,
        ``"centre-weighted"``, ``"matrix"``, the default at sea) uses the frame's statistics
        computed analytically (:func:`frame_statistics`): the sky (and its glow), the water
        (and the sun's glint) from the camera's rays, every part (named or not: a totem's
        white body, a dock's frame) from its points.
    n_points
        Points per named part.
    frame_levels
        Also give each observation the frame's mean in the camera's linear sRGB
        (:attr:`PatchObservation.levels`), from which grey world estimates the frame's
        light without drawing it.
    """

    def __init__(
        self, camera: CameraModel = CameraModel(), n_points: int = 32, *,
        frame_levels: bool = False, thumbnails: bool = False,
    ) -> None:  # fmt: skip
        if not (8 <= n_points <= 100_000):
            raise ColourGymError(f"n_points must be within 8-100000, got {n_points}")
        self.pipeline = CameraPipeline(camera)
        self.n_points = int(n_points)
        self.frame_levels = bool(frame_levels)
        self.thumbnails = bool(thumbnails)

    def observe(self, scene: Scene, rng: np.random.Generator | None = None) -> PatchObservation:
        """Colour statistics of each object; ``rng`` adds the sensor noise per point."""
        return self.observe_many([scene], rng)[0]

    def observe_many(
        self, scenes: list[Scene], rng: np.random.Generator | None = None
    ) -> list[PatchObservation]:
        """:meth:`observe` for many scenes at once (:meth:`observe_batch` of their batch)."""
        return self.observe_batch(SceneBatch.from_scenes(scenes), rng)

    def observe_batch(
        self,
        batch: SceneBatch,
        rng: np.random.Generator | Sequence[np.random.Generator] | None = None,
    ) -> list[PatchObservation]:
        """The observation of each scene of ``batch``, vectorised over chunks of scenes.

        Chunks keep the working arrays small enough to stay in the processor's cache. The
        noise is drawn scene after scene, so a batch sees what its scenes one at a time do;
        ``rng`` may also be one generator per scene (scenes of different episodes), each
        drawing its scene's noise as that scene observed alone would.
        """
        batch.check_lit("the patch sampler")
        if rng is not None and not isinstance(rng, np.random.Generator):
            rng = list(rng)
            if len(rng) != len(batch):
                raise ColourGymError(
                    f"one noise generator per scene: {len(batch)} scenes, {len(rng)} generators"
                )
        out: list[PatchObservation] = []
        for start in range(0, len(batch), _CHUNK):
            stop = min(start + _CHUNK, len(batch))
            chunk = batch if (start, stop) == (0, len(batch)) else batch.chunk(start, stop)
            chunk_rng = rng if rng is None or isinstance(rng, np.random.Generator) else (
                rng[start:stop]
            )  # fmt: skip
            out.extend(self._observe_chunk(chunk, chunk_rng))
        return out

    def frame_means(self, scenes: list[Scene]) -> dict[str, np.ndarray]:
        """Each scene's frame statistics as the camera meters them (:func:`frame_statistics`).

        Arrays with one row per scene of :meth:`CameraPipeline.frame_means`' keys, of the
        raw signal before exposure; scenes on the water only.
        """
        return self._observe_chunk(SceneBatch.from_scenes(scenes), None, means_only=True)

    def _observe_chunk(
        self, batch: SceneBatch, rng: np.random.Generator | None, means_only: bool = False
    ) -> list[PatchObservation]:
        pipe = self.pipeline
        n = self.n_points
        sens = pipe.response
        n_objects = batch.n_objects
        g = batch.part_object
        if not len(g) and not means_only:
            return [
                _statistics(np.full((m, 0, 3), np.nan), np.zeros((m, 0)), np.zeros(m))
                for m in n_objects.tolist()
            ]
        scene_of = batch.scene_of_object[g]
        # Per-scene camera and light terms, vectorised over the chunk's scenes.
        modes = pipe.exposure_mode_for(batch.indoors)
        metered = np.isin(modes, METERED_MODES)
        from_frame = (metered.any() or pipe.frame_white_balance or means_only
                      or self.frame_levels or self.thumbnails)  # fmt: skip
        if from_frame and not ((batch.water_irradiance > 0) | batch.indoors).all():
            raise ColourGymError(
                "the patch sampler models the frame of scenes on the water or in a room only; "
                f"for white_balance {pipe.model.white_balance!r} and exposure_mode "
                f"{str(modes[0])!r} elsewhere, render the frame"
            )
        sun_spd = batch.sun_spd * batch.sun_irradiance[:, None]
        sky_spd = batch.sky_spd * batch.sky_irradiance[:, None]
        # Metered scenes' exposure is set from the frame below.
        exposure = np.ones(len(batch))
        auto = modes == "auto"
        exposure[auto] = pipe.model.exposure / ((sun_spd + sky_spd)[auto] @ sens[:, 1])
        fixed = modes == "fixed"
        if fixed.any():
            exposure[fixed] = pipe.exposure_scale(None, None)  # whatever the light
        if pipe.model.white_balance == "scene":
            white = batch.illuminant @ sens
            gains = white[:, 1:2] / white
        else:
            gains = np.broadcast_to(pipe.white_balance, (len(batch), 3))
        # Everything after the light's arrival is linear up to the clip: fold white balance,
        # colour correction and exposure into one 3x3 map per scene.
        to_linear = (gains * exposure[:, None])[:, :, None] * pipe.correction.T[None]

        shaded = _shade(batch, sens, n, scene_of, batch.part_shape, batch.part_pose,
                        batch.part_reflectance)  # fmt: skip
        weights, basis, w, point_pixels, trans = (
            shaded.weights,
            shaded.basis,
            shaded.w,
            shaded.pixels,
            shaded.trans,
        )
        first = int(batch.offsets[-1])
        pixels = np.bincount(g, point_pixels.sum(axis=1), minlength=first)
        emitters = np.flatnonzero(batch.part_emits)
        # Emitted light passes the fog like reflected light.
        emitted = (batch.part_emission[emitters] @ sens)[:, None, :]
        if from_frame:
            # The frame's statistics, then the exposure and gains they give.
            raw0 = weights @ basis
            if len(emitters):
                raw0[emitters] += trans[emitters][..., None] * emitted
            points: list = [] if self.thumbnails and not means_only else None
            means = frame_statistics(
                batch, pipe, [(shaded, raw0, scene_of, g)], self.n_points, everything=means_only,
                points=points,
            )  # fmt: skip
            if means_only:
                return means
            for mode in dict.fromkeys(modes[metered].tolist()):
                rows = modes == mode
                exposure[rows] = pipe.frame_exposure({k: v[rows] for k, v in means.items()}, mode)
            if pipe.frame_white_balance:
                gains = pipe.frame_gains(means)
            to_linear = (gains * exposure[:, None])[:, :, None] * pipe.correction.T[None]
        if rng is None:
            # Straight to linear sRGB: each part's basis mapped once.
            to_part = to_linear[scene_of]
            colour = weights @ (basis @ to_part)
            if len(emitters):
                colour[emitters] += trans[emitters][..., None] * (emitted @ to_part[emitters])
        else:
            # Noise is added to the raw signal, so go through it.
            raw = weights @ (basis * exposure[scene_of][:, None, None])
            if len(emitters):
                raw[emitters] += (trans[emitters][..., None] * emitted
                                  * exposure[scene_of[emitters]][:, None, None])  # fmt: skip
            # A point's colour is the average of the pixels it stands for: their sensor
            # noise, averaged, shrinks with the square root of their number.
            scale = 1.0 / np.sqrt(np.maximum(point_pixels, 1.0))
            if isinstance(rng, np.random.Generator):
                raw = pipe.add_noise(raw, rng, scale=scale)
            else:  # each scene's parts (contiguous, scene after scene) from its own generator
                ends = np.searchsorted(scene_of, np.arange(len(batch) + 1))
                raw = np.concatenate([
                    pipe.add_noise(raw[a:b], g, scale=scale[a:b])
                    for g, a, b in zip(rng, ends[:-1], ends[1:], strict=True)
                ])  # fmt: skip
            colour = raw @ (gains[:, :, None] * pipe.correction.T[None])[scene_of]
        colour = pipe.encode8(colour, float)
        out = _observations(colour, w, g, pixels, batch.offsets)
        if self.frame_levels:
            for s, obs in enumerate(out):
                obs.levels = _linear_levels(means, to_linear[s], s)
        if self.thumbnails:
            for obs, thumb in zip(out, _thumbnails(batch, pipe, points[0], to_linear), strict=True):
                obs.thumbnail = thumb
        return out


_SHAPES = PART_SHAPES


class _Shaded:
    """Points of parts posed in their scenes, with the renderer's shading terms.

    Attributes
    ----------
    weights
        ``(P, n, 4)`` each point's weights of its part's four colours: the sun's shading,
        the sky's, the fog's airlight and the water's, each times the fog's transmission;
        ``(P, n, 6)`` where a scene has a sky dome, the sky's then the dome's irradiance
        on the point's face of its first spectrum, and of the other two after the water.
        Where a point of the chunk lies in the wet band, twice as many: the same weights
        for the dry paint, then for the wet paint, split by the point's wet share.
    basis
        ``(P, 4, 3)`` those colours: the surface's raw response to the sun, to the sky, the
        airlight and the surface's response to the water's light; ``(P, 6, 3)`` with a
        dome, its response to the dome's three spectra in the sky's place and last; with
        the wet band, the same colours of the wet paint after them.
    w
        ``(P, n)`` each point's weight (its area's projection over distance squared; 0 if
        unseen).
    pixels
        ``(P, n)`` how many pixels each point stands for.
    trans
        ``(P, n)`` the fog's transmission.
    """

    __slots__ = ("weights", "basis", "w", "pixels", "trans", "_geometry")

    def __init__(self, weights, basis, w, pixels, trans, geometry) -> None:
        self.weights, self.basis, self.w, self.pixels, self.trans = (
            weights, basis, w, pixels, trans
        )  # fmt: skip
        self._geometry = geometry

    def rays(self) -> np.ndarray:
        """``(P, n, 3)`` the unit ray from the camera to each point, in the world."""
        R, d, dist = self._geometry[:3]
        return -np.einsum("pij,pnj->pni", R, d) / np.maximum(dist, 1e-12)[..., None]

    def image(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(P, n)`` each point's place in the image, and its depth along the optical axis.

        The place is in units of half the image's height from its centre, ``y`` up.
        """
        local, depth, tan = self._geometry[3:]
        safe = np.where(depth > 0, tan, 1.0)
        return local[..., 0] / safe, local[..., 1] / safe, depth

    def centre(self) -> np.ndarray:
        """``(P, n)`` the centre-weighted meter's weight at each point's place in the image."""
        x, y, _ = self.image()
        return centre_weights(x, y)


def _shade(batch: SceneBatch, sens, n, scene_of, shape_of, params, refl) -> _Shaded:
    """Parts' points in their scenes, posed, seen and shaded.

    The parts are ``shape_of``, ``params`` (as :attr:`SceneBatch.part_pose`) and ``refl``,
    of scenes ``scene_of`` of ``batch``.
    """
    P_all, N_all, area_all = _unit_tables(n)
    views = batch.camera
    cam_pos, yfov, width, height = views[:, 0:3], views[:, 6], views[:, 7], views[:, 8]
    fog = batch.fog_density
    cam_rots = _camera_rotations(cam_pos, views[:, 3:6])
    aspect = width / height
    sun_dir = batch.sun_direction
    sun_spd = batch.sun_spd * batch.sun_irradiance[:, None]
    sky_spd = batch.sky_spd * batch.sky_irradiance[:, None]
    water_spd = batch.water_spd * batch.water_irradiance[:, None]
    has_water = batch.water_irradiance > 0

    # Work in each part's own frame: with its map R @ diag(size) + t, a point p's offset to
    # the camera is R @ (size * (c - p)), c the camera in the frame divided by size, and
    # a unit normal n turns into R @ (n / size), up to length; R keeps lengths and angles.
    R, t = _poses(params)
    size = params[:, 0:3]
    cam = ((cam_pos[scene_of] - t)[:, None, :] @ R)[:, 0] / size
    d = (cam[:, None, :] - P_all[shape_of]) * size[:, None, :]
    Ns = N_all[shape_of] / size[:, None, :]
    n_len = np.sqrt(np.einsum("pni,pni->pn", Ns, Ns))
    area = np.abs(size.prod(axis=1))[:, None] * n_len
    # Cosines of each normal with the sun's direction and with the vertical.
    towards = np.stack([(sun_dir[scene_of][:, None, :] @ R)[:, 0], R[:, 2, :]], axis=2)
    cosines = (Ns @ towards) / n_len[..., None]

    # Visibility: facing the camera and inside its view.
    dist = np.sqrt(np.einsum("pni,pni->pn", d, d))
    cos_view = np.einsum("pni,pni->pn", Ns, d) / (n_len * dist)
    local = d @ (R.transpose(0, 2, 1) @ cam_rots[scene_of])  # minus the camera-frame point
    depth = local[..., 2]
    tan = np.tan(yfov / 2)[scene_of][:, None] * depth
    inside = (
        (depth > 0.05)
        & (np.abs(local[..., 1]) <= tan)
        & (np.abs(local[..., 0]) <= tan * aspect[scene_of][:, None])
    )
    # The waterline: at sea a point under the water's surface (z < 0) is not seen, and one
    # in the wet band above it is wet in part. A point stands for a patch of its part (its
    # share of the area), as tall as it is wide where the surface is upright: the share of
    # the patch's dry part in the band is wet, so that the points resolve the thin band as
    # the pixels do. (The line itself is taken at the point: the lowest points' patches
    # reach past the bottom of a part that ends just under the water.)
    z = t[:, 2][:, None] + np.einsum("pnj,pj->pn", P_all[shape_of] * size[:, None, :], R[:, 2])
    upright = 1.0 - np.minimum(cosines[..., 1] ** 2, 1.0)
    tall = np.sqrt(area * area_all[shape_of][:, None] * upright)
    indoors = batch.indoors[scene_of][:, None]
    dry = (z >= 0.0) | indoors
    top, bottom = z + 0.5 * tall, np.maximum(z - 0.5 * tall, 0.0)
    damp = (np.minimum(top, WET_BAND) - bottom) / np.maximum(top - bottom, 1e-9)
    damp = np.where(tall < 1e-6, wet(z), np.clip(damp, 0.0, 1.0))
    damp = np.where(dry & ~indoors, damp, 0.0)
    w = np.where((cos_view > 0) & inside & dry, area * cos_view / dist**2, 0.0)
    # Pixels a point stands for: its share of the unit area, as solid angle, over a pixel's.
    focal = height / 2 / np.tan(yfov / 2)
    point_pixels = w * (area_all[shape_of] * focal[scene_of] ** 2)[:, None]

    # Colour: the renderer's shading terms and spectral responses.
    sun_cos = np.clip(-cosines[..., 0], 0.0, None)
    # The surface's view of the sky, (1 + n_z) / 2, and of the water, (1 - n_z) / 2; in a
    # scene without light from the water, the sky's (1 + max(n_z, 0)) / 2, as rendered.
    n_z = cosines[..., 1]
    if has_water.all():
        sky_term = 0.5 + 0.5 * n_z
    else:
        water_part = has_water[scene_of][:, None]
        sky_term = 0.5 + 0.5 * np.where(water_part, n_z, np.clip(n_z, 0.0, None))
    trans = np.exp(-fog[scene_of][:, None] * dist)
    # Where a scene has a dome, each face is lit by the part of it the face looks at: the
    # irradiance of each of the dome's spectra at the point's world normal, from its
    # harmonics (the renderer's, at the normal it draws).
    dome = batch.sky_dome
    domed = dome.domed[scene_of]
    n_cols = 6 if domed.any() else 4
    # Each point's signal is a weighted sum of four per-part colours, the surface's
    # response to the sun, to the sky and to the water and the fog's airlight, weighted
    # by the shading terms and the fog's transmission: one small matrix product per part.
    # Points in the wet band above the waterline take their paint under a film of water
    # (:mod:`~colourgym.render._water`): their weights move to a second set of columns,
    # the same colours of the wet paint.
    band = np.where(w > 0, damp, 0.0)  # the share of each seen point that is wet
    wet_rows = np.flatnonzero((band > 0).any(axis=1))
    weights = np.empty((*trans.shape, n_cols))
    np.multiply(sun_cos, trans, out=weights[..., 0])
    np.multiply(sky_term, trans, out=weights[..., 1])
    np.subtract(1.0, trans, out=weights[..., 2])
    np.subtract(trans, weights[..., 1], out=weights[..., 3])  # (1 - sky term) x trans
    if n_cols == 6:
        rows = np.flatnonzero(domed)
        world = np.einsum("pnj,pij->pni", Ns[rows], R[rows]) / n_len[rows][..., None]
        e = np.einsum("pnj,pkj->pnk", sh_basis(world), dome.sh[scene_of[rows]])
        e *= trans[rows][..., None]
        weights[rows, :, 1], weights[rows, :, 4:6] = e[..., 0], e[..., 1:]
        weights[~domed, :, 4:6] = 0.0

    def colours(paint, parts):
        """``(len(parts), n_cols, 3)`` the colours of ``paint`` on parts ``parts``."""
        scenes = scene_of[parts]
        out = np.empty((len(parts), n_cols, 3))
        out[:, 0] = (paint * sun_spd[scenes]) @ sens
        out[:, 1] = (paint * sky_spd[scenes]) @ sens
        out[:, 2] = (batch.sky_radiance @ sens)[scenes]
        out[:, 3] = (paint * water_spd[scenes]) @ sens
        if n_cols == 6:
            on = domed[parts]
            spectra = dome.spectra[scenes[on]]
            out[on, 1] = (paint[on] * spectra[:, 0]) @ sens
            out[on, 4:6] = (paint[on][:, None] * spectra[:, 1:]) @ sens
            out[~on, 4:6] = 0.0
        return out

    basis = colours(refl, np.arange(len(scene_of)))
    if len(wet_rows):
        both = np.zeros((len(scene_of), 2 * n_cols, 3))
        both[:, :n_cols] = basis
        both[wet_rows, n_cols:] = colours(wet_reflectance(refl[wet_rows]), wet_rows)
        split = np.zeros((*weights.shape[:2], 2 * n_cols))
        np.multiply(weights, 1.0 - band[..., None], out=split[..., :n_cols])
        np.multiply(weights, band[..., None], out=split[..., n_cols:])
        weights, basis = split, both
    return _Shaded(weights, basis, w, point_pixels, trans, (R, d, dist, local, depth, tan))


#: The frame's background (sky and water) is sampled on every this many pixels, each way.
_RAY_STEP = 4


@lru_cache(maxsize=32)
def _background_rays(row: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, float, float]:
    """A camera's rays on a grid of every :data:`_RAY_STEP` pixels, with their meter weights.

    Returns the rays, their centre weights, the mean centre weight over the frame and the
    share of the frame's pixels above the horizon.
    """
    from colourgym.scene._scene import CameraPose

    pose = CameraPose(row[0:3], row[3:6], row[6], int(row[7]), int(row[8]))
    every = camera_rays(pose)
    above = float((every[..., 2] >= 0).mean())
    rays = every[_RAY_STEP // 2 :: _RAY_STEP, _RAY_STEP // 2 :: _RAY_STEP]
    h, w = pose.height, pose.width
    y = (np.arange(h) + 0.5 - h / 2) / (h / 2)
    x = (np.arange(w) + 0.5 - w / 2) / (h / 2)
    cw = centre_weights(x[None, :], y[:, None])
    sub = cw[_RAY_STEP // 2 :: _RAY_STEP, _RAY_STEP // 2 :: _RAY_STEP]
    return rays.reshape(-1, 3), sub.reshape(-1), float(cw.mean()), above


def _fogged(value, rays, fog, height, sky_raw):
    """The background ``value`` (``(A, M, 3)``) seen through fog of ``fog`` (``(A,)``)."""
    if not (fog > 0).any():
        return value
    below = rays[..., 2] < 0
    dist = np.where(below, height[:, None] / np.maximum(-rays[..., 2], 1e-9), np.inf)
    t = np.exp(-fog[:, None] * dist)[..., None]
    return value * t + (1.0 - t) * sky_raw[:, None, :]


class _FramePoints(NamedTuple):
    """The visible points of a chunk's frames, and the chunk's light.

    Each point's scene, place in the image, depth, pixels and signal; the light is the one
    the background along the thumbnail's rays is of (computed once, by frame_statistics).
    """

    scene: np.ndarray
    x: np.ndarray
    y: np.ndarray
    depth: np.ndarray
    pixels: np.ndarray
    raw: np.ndarray
    light: SeaLight


#: A point of the sampler covers the thumbnail's pixels within this many times the radius of
#: the disc of its pixels: points placed area-uniformly leave a third of a surface's
#: pixels outside every disc of their own area, and the nearest one in depth wins.
THUMB_COVER = 1.5


@lru_cache(maxsize=32)
def _thumbnail_rays(row: tuple[float, ...]) -> np.ndarray:
    """The rays of a camera's thumbnail pixels (every ``thumb_stride``-th), ``(th, tw, 3)``."""
    from colourgym.scene._scene import CameraPose

    pose = CameraPose(row[0:3], row[3:6], row[6], int(row[7]), int(row[8]))
    step = thumb_stride(pose.width)
    return np.ascontiguousarray(camera_rays(pose)[::step, ::step])


def _thumbnails(batch: SceneBatch, pipe: CameraPipeline, points: _FramePoints,
                to_linear: np.ndarray) -> list[np.ndarray]:  # fmt: skip
    """Each scene's thumbnail as the frame would show it, 8-bit sRGB, without sensor noise.

    The pixels the learned illuminant estimator looks at (every ``thumb_stride``-th of the
    frame, :func:`~colourgym.learners.frame_statistics`): the background along each one's
    ray (sky, glow, water, glint and fog, as :func:`frame_statistics` has it), and over it
    the points of the parts, each covering the thumbnail pixels within :data:`THUMB_COVER`
    times its pixels' disc, the nearest in depth in front. Through each scene's exposure,
    white balance and colour correction (``to_linear``), encoded as the camera encodes.
    What the frame statistics leave out (cast shadows, reflections, highlights) the
    thumbnail leaves out too.
    """
    light = points.light
    out = []
    for s in range(len(batch)):
        row = tuple(float(v) for v in batch.camera[s])
        rays = _thumbnail_rays(row)
        th, tw = rays.shape[:2]
        step = thumb_stride(int(row[7]))
        h, w = int(row[8]), int(row[7])
        flat_rays = rays.reshape(1, -1, 3)
        raw = _fogged(sea_background(flat_rays, light.take(np.array([s]))), flat_rays,
                      batch.fog_density[s : s + 1], batch.camera[s : s + 1, 2],
                      light.sky[s : s + 1])[0]  # fmt: skip
        a, b = np.searchsorted(points.scene, [s, s + 1])
        if b > a:
            # The points' places (half-heights from the centre, the camera's local axes)
            # as pixel rows and columns: x grows to the left, y downwards.
            col = w / 2 - points.x[a:b] * (h / 2) - 0.5
            line = h / 2 + points.y[a:b] * (h / 2) - 0.5
            reach = THUMB_COVER * np.sqrt(np.maximum(points.pixels[a:b], 0.0) / np.pi)
            cells, owners = [], []
            span = np.ceil(reach / step).astype(np.int64)
            for k in np.unique(span).tolist():
                sel = np.flatnonzero(span == k)
                ci, ri = np.round(col[sel] / step).astype(np.int64), np.round(line[sel] / step)
                ri = ri.astype(np.int64)
                for di in range(-k, k + 1):
                    for dj in range(-k, k + 1):
                        ti, tj = ri + di, ci + dj
                        ok = ((ti >= 0) & (ti < th) & (tj >= 0) & (tj < tw)
                              & ((ti * step - line[sel]) ** 2 + (tj * step - col[sel]) ** 2
                                 <= reach[sel] ** 2))  # fmt: skip
                        cells.append(ti[ok] * tw + tj[ok])
                        owners.append(sel[ok])
            cell, owner = np.concatenate(cells), np.concatenate(owners)
            if len(cell):
                # The nearest point over each covered pixel.
                order = np.lexsort((points.depth[a:b][owner], cell))
                first = np.unique(cell[order], return_index=True)[1]
                raw[cell[order][first]] = points.raw[a:b][owner[order][first]]
        linear = raw @ to_linear[s]
        out.append(pipe.encode8(linear).reshape(th, tw, 3))
    return out


def frame_statistics(
    batch: SceneBatch,
    pipe: CameraPipeline,
    named: list,
    n_points: int,
    everything: bool = True,
    points: list | None = None,
) -> dict[str, np.ndarray]:
    """Each scene's :meth:`CameraPipeline.frame_means`, computed without an image.

    The frame is the background (:func:`~colourgym.render._background.sea_background`: the
    sky and its glow about the sun above the horizon, the water and the sun's glint below,
    then the fog) on a grid of the camera's rays, every :data:`_RAY_STEP` pixels, with the
    parts put over it: the named parts (``named``: ``(shaded, raw, scene_of, object)`` of
    :func:`_shade`, ``raw`` their points' signal before exposure) and the unnamed ones
    (:meth:`SceneBatch.unnamed_parts`: a totem's white body, a dock's frame, props), shaded
    the same way. Each visible point adds its pixels' signal and takes away the background's
    along its ray, so a part that hides the glint hides it here too. Points inside a named
    part of their object (a body's top inside its cover) are not seen, nor points behind
    another object that lies wholly in front of them (:func:`_behind_other_objects`); other
    occlusion between parts, cast shadows and glossy highlights on parts are not modelled,
    nor the parts' reflections in the water (the water there reflects the sky).

    Besides :meth:`CameraPipeline.frame_means`' keys, ``shares`` (``(S, 4)``): the sky's,
    the water's and the parts' shares of the frame's pixels, and the glint's share of its
    mean green signal; with ``everything`` false, ``shares`` is left 0, ``bright`` too
    unless the camera's white balance is white patch, and ``log_mean`` and ``highlight``
    unless a scene is metered by the matrix meter. In a room (the webcam's) the
    background is the wall, lit by the room's light and a share of the lamp's, as the
    renderer draws it; the rest of the frame after the parts is the wall's, and sky, water
    and glint are 0. With ``points`` (a list), the visible points it counted are appended
    to it, as :class:`_FramePoints` (what :func:`_thumbnails` draws).
    """
    sens = pipe.response
    p = SHADES_OF_GREY_P
    n_scenes = len(batch)
    light = SeaLight.of_batch(batch, sens)
    sky_raw = light.sky
    layers = list(named)
    extra = batch.unnamed_parts()
    if len(extra):
        shaded = _shade(batch, sens, n_points, extra.scene, extra.shape, extra.pose,
                        extra.reflectance)  # fmt: skip
        _hide_inside_named(batch, extra, shaded)
        layers.append((shaded, shaded.weights @ shaded.basis, extra.scene, extra.owner))
    # Every visible point of every layer: its scene, pixels, centre weight, signal, and the
    # background's signal along its ray.
    point_scene, point_pix, point_cw, point_raw, point_bg = [], [], [], [], []
    point_owner, point_x, point_y, point_depth, point_up, point_glint = [], [], [], [], [], []
    for shaded, raw, scene_of, owner in layers:
        seen = shaded.w > 0
        if not seen.any():
            continue
        rows, cols = np.nonzero(seen)
        scenes = scene_of[rows]
        x, y, depth = shaded.image()
        point_owner.append(owner[rows])
        point_x.append(x[rows, cols])
        point_y.append(y[rows, cols])
        point_depth.append(depth[rows, cols])
        rays = shaded.rays()[rows, cols]
        one = light.take(scenes)
        fog_args = (batch.fog_density[scenes], batch.camera[scenes, 2], one.sky)
        bg = _fogged(sea_background(rays[:, None, :], one), rays[:, None, :], *fog_args)[:, 0]
        if everything:
            plain = _fogged(sea_background(rays[:, None, :], one, glint=False),
                            rays[:, None, :], *fog_args)[:, 0]  # fmt: skip
            point_glint.append(bg[:, 1] - plain[:, 1])
        else:
            point_glint.append(np.zeros(len(bg)))
        point_up.append(rays[:, 2] >= 0)
        point_scene.append(scenes)
        point_pix.append(shaded.pixels[rows, cols])
        point_cw.append(shaded.centre()[rows, cols])
        point_raw.append(raw[rows, cols])
        point_bg.append(bg)
    if point_scene:
        ps, pp, pc = (np.concatenate(point_scene), np.concatenate(point_pix),
                      np.concatenate(point_cw))  # fmt: skip
        pr, pb = np.concatenate(point_raw), np.concatenate(point_bg)
        hidden = _behind_other_objects(
            batch, ps, np.concatenate(point_owner), np.concatenate(point_x),
            np.concatenate(point_y), np.concatenate(point_depth),
        )  # fmt: skip
        keep = np.flatnonzero(~hidden)
        order = keep[np.argsort(ps[keep], kind="stable")]
        point_up, point_glint = np.concatenate(point_up), np.concatenate(point_glint)
        if points is not None:
            points.append(_FramePoints(
                ps[order], np.concatenate(point_x)[order], np.concatenate(point_y)[order],
                np.concatenate(point_depth)[order], pp[order], pr[order], light,
            ))  # fmt: skip
        ps, pp, pc, pr, pb = ps[order], pp[order], pc[order], pr[order], pb[order]
    else:
        ps, pp, pc = np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0)
        pr = pb = np.zeros((0, 3))
        order = np.zeros(0, dtype=np.int64)
        if points is not None:
            points.append(_FramePoints(ps, pp, pp, pp, pp, pr, light))

    def per_scene(values):
        return np.stack([np.bincount(ps, values[:, c], minlength=n_scenes) for c in range(3)], 1)

    # Each statistic is a sum over the frame: the background's, plus what the points bring
    # (their signal) less what they hide (the background along their rays).
    obj_sum = per_scene(pp[:, None] * (pr - pb))
    # A point that stands for less than a pixel is mixed into one pixel with the background
    # there, as a pixel integrates the light over its area: the power and the bright level
    # see that pixel (the mean is the same either way).
    small = pp < 1.0
    pv = np.where(small[:, None], pp[:, None] * pr + (1.0 - pp[:, None]) * pb, pr)
    pw = np.maximum(pp, 1.0)
    obj_pow = per_scene(pw[:, None] * (_power(pv, p) - _power(pb, p)))
    obj_cg = np.bincount(ps, pp * pc * (pr[:, 1] - pb[:, 1]), minlength=n_scenes)
    out = {"mean": np.zeros((n_scenes, 3)), "centre": np.zeros(n_scenes),
           "minkowski": np.zeros((n_scenes, 3)), "bright": np.zeros((n_scenes, 3)),
           "log_mean": np.zeros(n_scenes), "highlight": np.zeros(n_scenes),
           "shares": np.zeros((n_scenes, 4))}  # fmt: skip
    # The levels ruled by the brightest pixels: each channel's (white patch) and the
    # brightest channel's through the daylight preset (the matrix meter's highlight); and
    # the matrix meter's log mean.
    want_bright = everything or pipe.model.white_balance == "white-patch"
    want_matrix = everything or bool((pipe.exposure_mode_for(batch.indoors) == "matrix").any())
    if want_matrix:
        pv_high, pb_high = pipe.highlight(pv), pipe.highlight(pb)
    # The shares of the frame: the sky's, the water's and the parts' pixels, and the glint's
    # part of the mean green signal.
    up = np.zeros(len(ps), dtype=bool)
    if len(ps):
        up = point_up[order]
    part_pix = np.bincount(ps, pp, minlength=n_scenes)
    sky_hidden = np.bincount(ps, pp * up, minlength=n_scenes)
    glint_hidden = (np.bincount(ps, pp * point_glint[order], minlength=n_scenes) if len(ps)
                    else np.zeros(n_scenes))  # fmt: skip
    rows_ = [tuple(float(v) for v in r) for r in batch.camera]
    for row in dict.fromkeys(rows_):
        scenes = np.array([i for i, r in enumerate(rows_) if r == row])
        rays, cw, cw_mean, above = _background_rays(row)
        m = len(rays)
        grid = np.broadcast_to(rays, (len(scenes), m, 3))
        value = sea_background(grid, light.take(scenes))
        value = _fogged(value, grid, batch.fog_density[scenes], batch.camera[scenes, 2],
                        sky_raw[scenes])  # fmt: skip
        n_pix = row[7] * row[8]
        out["mean"][scenes] = value.mean(axis=1) + obj_sum[scenes] / n_pix
        out["minkowski"][scenes] = _power(value, p).mean(axis=1) + (obj_pow[scenes] / n_pix)
        cw_total = cw_mean * n_pix
        bg_cg = (cw[None, :] * value[..., 1]).sum(axis=1) / cw.sum()
        out["centre"][scenes] = bg_cg + obj_cg[scenes] / cw_total
        if everything:
            no_glint = _fogged(sea_background(grid, light.take(scenes), glint=False), grid,
                               batch.fog_density[scenes], batch.camera[scenes, 2],
                               sky_raw[scenes])  # fmt: skip
            glint_g = (value[..., 1] - no_glint[..., 1]).mean(axis=1) - (
                glint_hidden[scenes] / n_pix
            )
            sky_share = np.where(batch.indoors[scenes], 0.0, above - sky_hidden[scenes] / n_pix)
            part_share = part_pix[scenes] / n_pix
            water_share = np.where(batch.indoors[scenes], 0.0, 1.0 - part_share - sky_share)
            out["shares"][scenes] = np.stack([
                sky_share, water_share, glint_g / out["mean"][scenes, 1], part_share
            ], axis=1)  # fmt: skip
        if want_matrix:
            floor = out["mean"][scenes, 1:2] * METER_FLOOR
            out["log_mean"][scenes] = np.log(np.maximum(value[..., 1], floor)).mean(axis=1)
            out["highlight"][scenes] = _highlights(
                pipe.highlight(value), n_pix / m, scenes, ps, pv_high, pb_high, pw
            )
        if not want_bright:
            continue
        # The bright level: a weighted quantile over the grid's rays (each for n_pix / m
        # pixels), the points (their pixels) and what they hide (their pixels, taken away).
        for k, s in enumerate(scenes.tolist()):
            a, b = np.searchsorted(ps, [s, s + 1]) if len(ps) else (0, 0)
            values = np.concatenate([value[k], pv[a:b], pb[a:b]])
            weights = np.concatenate([np.full(m, n_pix / m), pw[a:b], -pw[a:b]])
            out["bright"][s] = _top_quantile(values, weights, WHITE_PATCH_SHARE)
    if want_matrix:
        # The log mean: the grid's, plus each point's pixels' log less the log of the
        # background they hide, at the floor of its scene.
        floor = out["mean"][ps, 1] * METER_FLOOR
        obj_log = np.bincount(ps, pw * (np.log(np.maximum(pv[:, 1], floor))
                                        - np.log(np.maximum(pb[:, 1], floor))),
                              minlength=n_scenes)  # fmt: skip
        n_pix = batch.camera[:, 7] * batch.camera[:, 8]
        out["log_mean"] = np.exp(out["log_mean"] + obj_log / n_pix)
    return out


def _highlights(grid, grid_weight, scenes, ps, pv, pb, pw) -> np.ndarray:
    """The matrix meter's highlight of each of ``scenes``, all at once.

    Each scene's values are its grid's ``grid`` (``(S, m)``, each for ``grid_weight``
    pixels), its points' ``pv`` (their pixels ``pw``) and the background they hide ``pb``
    (the same pixels, taken away), ``ps`` each point's scene; rows are padded with weight 0.
    """
    first, last = np.searchsorted(ps, scenes), np.searchsorted(ps, scenes, side="right")
    count = last - first
    width = int(count.max(initial=0))
    slot = first[:, None] + np.arange(width)[None, :]
    real = slot < last[:, None]
    slot = np.where(real, slot, 0)
    if len(ps):
        point_w = np.where(real, pw[slot], 0.0)
        values = np.concatenate([grid, np.where(real, pv[slot], 0.0), pb[slot]], axis=1)
    else:
        point_w = np.zeros((len(scenes), 0))
        values = np.concatenate([grid, point_w, point_w], axis=1)
    weights = np.concatenate([np.full(grid.shape, grid_weight), point_w, -point_w], axis=1)
    return top_mean(values, HIGHLIGHT_SHARE, weights)


def _power(values: np.ndarray, p: float) -> np.ndarray:
    """``max(values, 0) ** p``, by multiplications for the sixth power."""
    v = np.clip(values, 0.0, None)
    if p == 6.0:
        v *= v
        return v * v * v
    return v**p


def _behind_other_objects(batch, scene, owner, x, y, depth) -> np.ndarray:
    """Which points are hidden by another object of their scene, wholly in front of them.

    Each object stands for the box its visible points span in the image and for its
    farthest point's depth: a point (of a part or a prop) inside another object's box and
    farther than all of that object is hidden. Objects side by side, or one in another's
    depth range, do not hide each other here.
    """
    n_total = int(batch.offsets[-1])
    is_obj = owner >= 0
    if not is_obj.any():
        return np.zeros(len(scene), dtype=bool)
    o = owner[is_obj]
    inf = np.full(n_total, np.inf)
    x0, y0, x1, y1, far = inf.copy(), inf.copy(), -inf, -inf, -inf
    np.minimum.at(x0, o, x[is_obj])
    np.maximum.at(x1, o, x[is_obj])
    np.minimum.at(y0, o, y[is_obj])
    np.maximum.at(y1, o, y[is_obj])
    np.maximum.at(far, o, depth[is_obj])
    hidden = np.zeros(len(scene), dtype=bool)
    first = batch.offsets[scene]
    count = batch.n_objects[scene]
    for k in range(int(batch.n_objects.max(initial=0))):
        j = np.minimum(first + k, max(n_total - 1, 0))
        other = (k < count) & (j != owner)
        hidden |= (other & (x >= x0[j]) & (x <= x1[j]) & (y >= y0[j]) & (y <= y1[j])
                   & (depth > far[j]))  # fmt: skip
    return hidden


def _hide_inside_named(batch: SceneBatch, extra, shaded: _Shaded) -> None:
    """Take away the points of unnamed parts inside (or on) a named part of their object.

    A totem's body's top, inside its cover, is never seen.
    """
    owner = extra.owner
    if not len(owner) or not len(batch.part_object):
        return
    seen = (shaded.w > 0) & (owner >= 0)[:, None]
    if not seen.any():
        return
    dist = shaded._geometry[2]
    world = batch.camera[extra.scene, None, 0:3] + shaded.rays() * dist[..., None]
    R, t = _poses(batch.part_pose)
    size = batch.part_pose[:, 0:3]
    # Named parts of one object are consecutive: try each of an object's, first to last.
    start = np.searchsorted(batch.part_object, np.maximum(owner, 0))
    stop = np.searchsorted(batch.part_object, np.maximum(owner, 0), side="right")
    hidden = np.zeros_like(seen)
    for k in range(int((stop - start).max(initial=0))):
        has = seen.any(axis=1) & (start + k < stop) & (owner >= 0)
        if not has.any():
            continue
        q = np.flatnonzero(has)
        j = start[q] + k
        u = np.einsum("qni,qij->qnj", world[q] - t[j][:, None, :], R[j]) / size[j][:, None, :]
        hidden[q] |= _inside(u, batch.part_shape[j])
    hidden &= seen
    if hidden.any():
        shaded.w = np.where(hidden, 0.0, shaded.w)
        shaded.pixels = np.where(hidden, 0.0, shaded.pixels)


def _inside(u: np.ndarray, shape: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """Whether points are inside or on their primitive.

    ``u`` is ``(Q, n, 3)`` in unit-primitive coordinates, ``shape`` ``(Q,)`` indices into
    ``PART_SHAPES``.
    """
    x, y, z = u[..., 0], u[..., 1], u[..., 2]
    r2 = x * x + y * y
    name = np.array(_SHAPES)[shape][:, None]
    in_z = (z >= -eps) & (z <= 1.0 + eps)
    cylinder = in_z & (r2 <= 1.0 + eps)
    cone = in_z & (np.sqrt(r2) <= 1.0 - z + eps)
    box = (np.abs(u) <= 0.5 + eps).all(axis=-1)
    sphere = r2 + z * z <= 1.0 + eps
    # The prism's triangle has its corners on the unit circle, one along +y: its sides are
    # half a unit from the axis, facing the directions at 270, 30 and 150 degrees.
    tri = in_z & (-y <= 0.5 + eps)
    for a in (math.radians(30.0), math.radians(150.0)):
        tri &= x * math.cos(a) + y * math.sin(a) <= 0.5 + eps
    return np.select(
        [name == "cylinder", name == "cone", name == "box", name == "sphere"],
        [cylinder, cone, box, sphere], tri,
    )  # fmt: skip


def _top_quantile(values: np.ndarray, weights: np.ndarray, share: float) -> np.ndarray:
    """Per channel, the value above which ``share`` of the (signed) weight lies."""
    total = weights.sum()
    out = np.empty(values.shape[1])
    for c in range(values.shape[1]):
        order = np.argsort(-values[:, c], kind="stable")
        cum = np.cumsum(weights[order])
        i = min(int(np.searchsorted(cum, share * total)), len(order) - 1)
        out[c] = values[order[i], c]
    return out


@lru_cache(maxsize=16)
def _unit_tables(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points, normals and each point's share of the area of every unit primitive."""
    samples = [unit_samples(shape, n) for shape in _SHAPES]
    points = np.stack([p for p, _ in samples])
    normals = np.stack([q for _, q in samples])
    return points, normals, np.array([unit_area(shape) / n for shape in _SHAPES])


class _Points:
    """Per-point colours and weights of a chunk of objects, with their statistics on demand.

    The mean is what most callers need; the gathered samples, the median and the trimmed
    mean are computed for the whole chunk at once, the first time any object asks.
    """

    def __init__(self, gather) -> None:
        self._gather = gather

    @cached_property
    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``samples`` (objects, points, 3) with nan where unseen, ``weights``, ``share``."""
        samples, weights = self._gather()
        total = weights.sum(axis=1)
        share = np.divide(
            weights, total[:, None], out=np.zeros_like(weights), where=total[:, None] > 0
        )
        return samples, weights, share

    @cached_property
    def median(self) -> np.ndarray:
        samples, _, share = self.arrays
        filled = np.nan_to_num(samples)
        if not filled.shape[1]:
            return np.full((len(filled), 3), np.nan)
        median = np.stack([_weighted_quantile(filled[..., c], share, 0.5) for c in range(3)], 1)
        median[share.sum(axis=1) == 0] = np.nan
        return median

    @cached_property
    def trimmed_mean(self) -> np.ndarray:
        samples, _, share = self.arrays
        filled = np.nan_to_num(samples)
        mean = np.einsum("kn,kni->ki", share, filled)
        seen = share.sum(axis=1) > 0
        if filled.shape[1]:
            # Drop the darkest and brightest 10 % of the weight, by luminance.
            luma = filled @ np.array([0.2126, 0.7152, 0.0722])
            order = np.argsort(luma, axis=1, kind="stable")
            w_sorted = np.take_along_axis(share, order, axis=1)
            cum = np.cumsum(w_sorted, axis=1)
            # Each point keeps the part of its weight that lies within [0.1, 0.9] of the total.
            kept = np.clip(np.minimum(cum, 0.9) - np.maximum(cum - w_sorted, 0.1), 0.0, None)
            wk = np.zeros_like(share)
            np.put_along_axis(wk, order, kept, axis=1)
            norm = wk.sum(axis=1, keepdims=True)
            mean = np.where(
                norm > 0, np.einsum("kn,kni->ki", wk, filled) / np.maximum(norm, 1e-12), mean
            )
        mean[~seen] = np.nan
        return mean


def _linear_levels(means: dict, to_linear: np.ndarray, s: int) -> dict[str, np.ndarray]:
    """Scene ``s``'s frame levels in the camera's linear sRGB, before the clip.

    ``mean``: the frame's mean, exactly (the map to linear sRGB is linear). Norms of higher
    order are not linear in the signal, and the clip weighs on them, so none is given.
    """
    return {"mean": np.clip(np.asarray(means["mean"][s], dtype=float) @ to_linear, 1e-12, None)}


class PatchObservation:
    """Colour statistics of each object's visible named surface in one scene.

    Attributes
    ----------
    mean
        ``(n_objects, 3)`` encoded sRGB in 0-255, as a mean over pixels would give; ``nan``
        for objects with no visible point.
    median, trimmed_mean
        As ``mean``; the trimmed mean drops the brightest and darkest 10 % of the weight
        (highlights, shadow). Computed on first use.
    samples
        ``(n_objects, n_points, 3)`` the colour of every point (0-255; ``nan`` for points of
        no part).
    weights
        ``(n_objects, n_points)`` each point's weight, its share of the object's pixels up
        to a factor (0 if unseen).
    visible
        ``(n_objects,)`` whether any point of the object is seen.
    pixels
        ``(n_objects,)`` about how many pixels of the image the visible named surface covers
        (its solid angle over a pixel's), to compare with a rendered mask's size.
    levels
        With ``PatchSampler(frame_levels=True)``: the whole frame's ``mean`` level in the
        camera's linear sRGB, ``(3,)``; otherwise ``None``.
    thumbnail
        With ``PatchSampler(thumbnails=True)``: the pixels of the frame the learned
        illuminant estimator looks at, ``(th, tw, 3)`` uint8 (:func:`_thumbnails`);
        otherwise ``None``.
    """

    __slots__ = ("mean", "visible", "pixels", "levels", "thumbnail", "_points", "_span")

    def __init__(self, mean, visible, pixels, points: _Points, span: slice) -> None:
        self.mean = mean
        self.visible = visible
        self.pixels = pixels
        self.levels: dict[str, np.ndarray] | None = None
        self.thumbnail: np.ndarray | None = None
        self._points = points
        self._span = span

    @property
    def samples(self) -> np.ndarray:
        return self._points.arrays[0][self._span]

    @property
    def weights(self) -> np.ndarray:
        return self._points.arrays[1][self._span]

    @property
    def median(self) -> np.ndarray:
        return self._points.median[self._span]

    @property
    def trimmed_mean(self) -> np.ndarray:
        return self._points.trimmed_mean[self._span]


def _observations(colour, w, g, pixels, offsets) -> list[PatchObservation]:
    """Each scene's observation from per-part point colours ``colour`` and weights ``w``.

    ``g`` is each part's object (over the chunk), ``offsets`` the first object of each scene.
    """
    n_total = int(offsets[-1])
    w_part = w.sum(axis=1)
    c_part = np.einsum("pn,pni->pi", w, colour)
    if np.array_equal(g, np.arange(n_total)):  # one named part per object, the usual case
        w_sum, c_sum = w_part, c_part
    else:
        w_sum = np.bincount(g, w_part, minlength=n_total)
        c_sum = np.stack([np.bincount(g, c_part[:, c], minlength=n_total) for c in range(3)], 1)
    visible = w_sum > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = c_sum / w_sum[:, None]
    mean[~visible] = np.nan

    def gather():
        # Parts of one object are consecutive rows: each one's slot is its place in the run.
        n = colour.shape[1]
        starts = np.flatnonzero(np.r_[True, g[1:] != g[:-1]])
        slot = np.arange(len(g)) - np.repeat(starts, np.diff(np.r_[starts, len(g)]))
        width = (int(slot.max()) + 1) * n
        samples = np.full((n_total, width, 3), np.nan)
        weights = np.zeros((n_total, width))
        cols = slot[:, None] * n + np.arange(n)
        samples[g[:, None], cols] = colour
        weights[g[:, None], cols] = w
        return samples, weights

    points = _Points(gather)
    return [
        PatchObservation(mean[a:b], visible[a:b], pixels[a:b], points, slice(a, b))
        for a, b in zip(offsets[:-1], offsets[1:], strict=True)
    ]


def _statistics(
    samples: np.ndarray, weights: np.ndarray, pixels: np.ndarray | None = None
) -> PatchObservation:
    """The observation of objects whose point colours and weights are given."""
    total = weights.sum(axis=1)
    visible = total > 0
    share = np.divide(weights, total[:, None], out=np.zeros_like(weights), where=visible[:, None])
    mean = np.einsum("kn,kni->ki", share, np.nan_to_num(samples))
    mean[~visible] = np.nan
    if pixels is None:
        pixels = np.zeros(len(samples))
    points = _Points(lambda: (samples, weights))
    return PatchObservation(mean, visible, pixels, points, slice(None))


def _camera_rotations(position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Camera-to-world rotations of many cameras (``render._geometry.look_at``, vectorised)."""
    forward = target - position
    forward /= np.sqrt((forward * forward).sum(axis=1))[:, None]
    # right = forward x up and true up = right x forward, with up = +z, written out.
    right = np.stack([forward[:, 1], -forward[:, 0], np.zeros(len(forward))], axis=1)
    right /= np.sqrt((right * right).sum(axis=1))[:, None]
    true_up = np.stack(
        [
            right[:, 1] * forward[:, 2],
            -right[:, 0] * forward[:, 2],
            right[:, 0] * forward[:, 1] - right[:, 1] * forward[:, 0],
        ],
        axis=1,
    )
    return np.stack([right, true_up, -forward], axis=2)


def _poses(params: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World rotations and translations of parts, vectorised (``render._geometry`` rules).

    ``params`` rows: size (3), offset (3), rotation about x, y, z (3), object yaw, object
    position (3). A part's map is ``rotation @ diag(size)`` with rotation yaw @ Rz @ Ry @ Rx;
    the translation is yaw @ offset + position.
    """
    offset, rot, yaw, pos = params[:, 3:6], params[:, 6:9], params[:, 9], params[:, 10:13]
    # yaw @ Rz(c) @ Ry(b) @ Rx(a) = Rz(yaw + c) @ Ry(b) @ Rx(a), written out.
    sa, ca = np.sin(rot[:, 0]), np.cos(rot[:, 0])
    sb, cb = np.sin(rot[:, 1]), np.cos(rot[:, 1])
    sc, cc = np.sin(yaw + rot[:, 2]), np.cos(yaw + rot[:, 2])
    rotation = np.empty((len(params), 3, 3))
    rotation[:, 0, 0] = cc * cb
    rotation[:, 0, 1] = cc * sb * sa - sc * ca
    rotation[:, 0, 2] = cc * sb * ca + sc * sa
    rotation[:, 1, 0] = sc * cb
    rotation[:, 1, 1] = sc * sb * sa + cc * ca
    rotation[:, 1, 2] = sc * sb * ca - cc * sa
    rotation[:, 2, 0] = -sb
    rotation[:, 2, 1] = cb * sa
    rotation[:, 2, 2] = cb * ca
    sy, cy = np.sin(yaw), np.cos(yaw)
    translation = np.stack(
        [cy * offset[:, 0] - sy * offset[:, 1], sy * offset[:, 0] + cy * offset[:, 1],
         offset[:, 2]], axis=1,
    ) + pos  # fmt: skip
    return rotation, translation


def _weighted_quantile(values: np.ndarray, share: np.ndarray, q: float) -> np.ndarray:
    """Weighted quantile along axis 1 of ``values`` (objects x points)."""
    order = np.argsort(values, axis=1, kind="stable")
    cum = np.cumsum(np.take_along_axis(share, order, axis=1), axis=1)
    pos = np.minimum((cum < q).sum(axis=1), values.shape[1] - 1)
    return np.take_along_axis(values, np.take_along_axis(order, pos[:, None], axis=1), axis=1)[:, 0]
