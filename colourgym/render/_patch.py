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

The camera's exposure and white balance are set as the renderer's camera sets them
(:mod:`~colourgym.render._metering`): from the scene's light, or from the frame's statistics
computed from the same points (:func:`~colourgym.render._metering.frame_statistics`): the
sky, the water and the sun's glint on a grid of the camera's rays, and every part over them,
named or not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property, lru_cache
from typing import Literal, overload

import numpy as np

from colourgym.optics._camera import METERED_MODES, CameraModel, CameraPipeline
from colourgym.render._background import sea_background
from colourgym.render._geometry import camera_rays, unit_mesh
from colourgym.render._metering import (
    FramePoints,
    Layer,
    exposure_from_frame,
    exposure_from_light,
    fogged,
    frame_statistics,
)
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
        computed analytically (:func:`~colourgym.render._metering.frame_statistics`): the
        sky (and its glow), the water (and the sun's glint) from the camera's rays, every
        part (named or not: a totem's white body, a dock's frame) from its points.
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
        """Each scene's frame statistics as the camera meters them (:func:`.frame_statistics`).

        Arrays with one row per scene of :meth:`CameraPipeline.frame_means`' keys, of the
        raw signal before exposure; scenes on the water only.
        """
        return self._observe_chunk(SceneBatch.from_scenes(scenes), None, means_only=True)

    @overload
    def _observe_chunk(
        self,
        batch: SceneBatch,
        rng: np.random.Generator | Sequence[np.random.Generator] | None,
        means_only: Literal[False] = False,
    ) -> list[PatchObservation]: ...

    @overload
    def _observe_chunk(
        self,
        batch: SceneBatch,
        rng: np.random.Generator | Sequence[np.random.Generator] | None,
        means_only: Literal[True],
    ) -> dict[str, np.ndarray]: ...

    def _observe_chunk(
        self,
        batch: SceneBatch,
        rng: np.random.Generator | Sequence[np.random.Generator] | None,
        means_only: bool = False,
    ) -> list[PatchObservation] | dict[str, np.ndarray]:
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
        assert batch.indoors is not None and batch.water_irradiance is not None  # __post_init__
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
        # Metered scenes' exposure is set from the frame below.
        exposure, gains = exposure_from_light(pipe, batch, modes)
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
            points: list[FramePoints] | None = [] if self.thumbnails and not means_only else None
            layers = _frame_layers(batch, sens, n, [(shaded, raw0, scene_of, g)])
            means = frame_statistics(batch, pipe, layers, everything=means_only, points=points)
            if means_only:
                return means
            exposure, gains = exposure_from_frame(pipe, modes, means, exposure, gains)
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
            assert points is not None  # counted with the frame's statistics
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


def _shade(batch: SceneBatch, sens, n, scene_of, shape_of, params, refl) -> _Shaded:
    """Parts' points in their scenes, posed, seen and shaded.

    The parts are ``shape_of``, ``params`` (as :attr:`SceneBatch.part_pose`) and ``refl``,
    of scenes ``scene_of`` of ``batch``.
    """
    P_all, N_all, area_all = _unit_tables(n)
    # All set by SceneBatch.__post_init__.
    assert batch.water_spd is not None and batch.water_irradiance is not None
    assert batch.indoors is not None and batch.sky_dome is not None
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


#: A point of the sampler covers the thumbnail's pixels within this many times the radius of
#: the disc of its pixels: points placed area-uniformly leave a third of a surface's
#: pixels outside every disc of their own area, and the nearest one in depth wins.
THUMB_COVER = 1.5


@lru_cache(maxsize=32)
def _thumbnail_rays(row: tuple[float, ...]) -> np.ndarray:
    """The rays of a camera's thumbnail pixels (every ``thumb_stride``-th), ``(th, tw, 3)``."""
    from colourgym.scene._scene import CameraPose, float3

    pose = CameraPose(float3(row[0:3]), float3(row[3:6]), row[6], int(row[7]), int(row[8]))
    step = thumb_stride(pose.width)
    return np.ascontiguousarray(camera_rays(pose)[::step, ::step])


def _thumbnails(batch: SceneBatch, pipe: CameraPipeline, points: FramePoints,
                to_linear: np.ndarray) -> list[np.ndarray]:  # fmt: skip
    """Each scene's thumbnail as the frame would show it, 8-bit sRGB, without sensor noise.

    The pixels the learned illuminant estimator looks at (every ``thumb_stride``-th of the
    frame, :func:`~colourgym.learners.frame_statistics`): the background along each one's
    ray (sky, glow, water, glint and fog, as
    :func:`~colourgym.render._metering.frame_statistics` has it), and over it the points of
    the parts, the ``points`` it counted, each covering the thumbnail pixels within
    :data:`THUMB_COVER` times its pixels' disc, the nearest in depth in front. Through each
    scene's exposure, white balance and colour correction (``to_linear``), encoded as the
    camera encodes. What the frame statistics leave out (cast shadows, reflections,
    highlights) the thumbnail leaves out too.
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
        raw = fogged(sea_background(flat_rays, light.take(np.array([s]))), flat_rays,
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


def _frame_layers(batch: SceneBatch, sens, n, named: list[Layer]) -> list[Layer]:
    """Every part of the frame as the meter sees it: ``named``, then the unnamed parts.

    The unnamed parts (:meth:`SceneBatch.unnamed_parts`: a totem's white body, a dock's
    frame, props) are shaded as the named ones, with ``n`` points each, less the points
    inside a named part of their object (:func:`_hide_inside_named`).
    """
    layers = list(named)
    extra = batch.unnamed_parts()
    if len(extra):
        shaded = _shade(batch, sens, n, extra.scene, extra.shape, extra.pose,
                        extra.reflectance)  # fmt: skip
        _hide_inside_named(batch, extra, shaded)
        layers.append((shaded, shaded.weights @ shaded.basis, extra.scene, extra.owner))
    return layers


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
