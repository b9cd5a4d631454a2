"""The analytic patch sampler: an object's visible pixels without a rasteriser.

Each named part is covered by a fixed set of points, area-uniform on its primitive. For a
scene, the points are posed, those facing the camera and in its view are kept, and each is
given the colour the renderer would give it: the same sun and sky shading terms (the sun's
cosine, the sky's (1 + n_z) / 2), the same spectral response of its surface to each light,
emission, fog and camera pipeline. A point stands for the pixels around it, weighted by its
area's projection, foreshortening over distance squared. Shadows cast by other objects,
occlusion by other objects and specular highlights are not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from colourgym.optics._camera import CameraModel, CameraPipeline
from colourgym.render._geometry import look_at, unit_mesh
from colourgym.scene._scene import Scene
from colourgym.utils._errors import ColourGymError, require

#: Scenes per vectorised chunk of :meth:`PatchSampler.observe_many`.
_CHUNK = 32


@dataclass(frozen=True, eq=False)
class PatchObservation:
    """Colour statistics of each object's visible named surface in one scene.

    Attributes
    ----------
    mean, median, trimmed_mean
        ``(n_objects, 3)`` encoded sRGB in 0-255, as a mean over pixels would give; the
        trimmed mean drops the brightest and darkest 10 % of the weight (highlights, shadow).
        ``nan`` for objects with no visible point.
    samples
        ``(n_objects, n_points, 3)`` the colour of every point (0-255).
    weights
        ``(n_objects, n_points)`` each point's share of the object's pixels (0 if unseen).
    visible
        ``(n_objects,)`` whether any point of the object is seen.
    pixels
        ``(n_objects,)`` about how many pixels of the image the visible named surface covers
        (its solid angle over a pixel's), to compare with a rendered mask's size.
    """

    mean: np.ndarray
    median: np.ndarray
    trimmed_mean: np.ndarray
    samples: np.ndarray
    weights: np.ndarray
    visible: np.ndarray
    pixels: np.ndarray


@lru_cache(maxsize=16)
def unit_area(shape: str) -> float:
    """Surface area of a unit primitive."""
    return float(unit_mesh(shape).area)


@lru_cache(maxsize=16)
def unit_samples(shape: str, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` points, area-uniform, and their normals on a unit primitive (the renderer's)."""
    trimesh = require("trimesh", "trimesh")
    mesh = unit_mesh(shape)
    points, faces = trimesh.sample.sample_surface(mesh, n, seed=0)
    if shape == "sphere":
        normals = points / np.linalg.norm(points, axis=1, keepdims=True)
    else:
        normals = mesh.face_normals[faces]
    return np.asarray(points, dtype=float), np.asarray(normals, dtype=float)


class PatchSampler:
    """Observe every object's named surface in a scene from its spectra, without rendering.

    Parameters
    ----------
    camera
        The camera's colour pipeline (white balance ``"daylight"`` or ``"scene"``;
        ``"grey-world"`` needs a whole frame).
    n_points
        Points per named part.
    """

    def __init__(self, camera: CameraModel = CameraModel(), n_points: int = 96) -> None:
        if camera.white_balance == "grey-world":
            raise ColourGymError(
                "the patch sampler sees no whole frame, so it cannot white-balance by grey "
                "world; use white_balance 'daylight' or 'scene'"
            )
        if not (8 <= n_points <= 100_000):
            raise ColourGymError(f"n_points must be within 8-100000, got {n_points}")
        self.pipeline = CameraPipeline(camera)
        self.n_points = int(n_points)

    def observe(self, scene: Scene, rng: np.random.Generator | None = None) -> PatchObservation:
        """Colour statistics of each object; ``rng`` adds the sensor noise per point."""
        return self.observe_many([scene], rng)[0]

    def observe_many(
        self, scenes: list[Scene], rng: np.random.Generator | None = None
    ) -> list[PatchObservation]:
        """:meth:`observe` for many scenes at once, vectorised over chunks of scenes.

        Chunks keep the working arrays small enough to stay in the processor's cache.
        """
        out: list[PatchObservation] = []
        for start in range(0, len(scenes), _CHUNK):
            out.extend(self._observe_chunk(scenes[start : start + _CHUNK], rng))
        return out

    def _observe_chunk(
        self, scenes: list[Scene], rng: np.random.Generator | None
    ) -> list[PatchObservation]:
        pipe = self.pipeline
        n = self.n_points
        ones = np.ones_like(pipe.preset)
        # One row per named part: its surface, and the index of its scene and object.
        shapes, refl, rows, emitters, params = [], [], [], [], []
        per_scene = []
        for si, scene in enumerate(scenes):
            sun = next(light for light in scene.lights if light.kind == "sun")
            sky = next(light for light in scene.lights if light.kind == "sky")
            per_scene.append((sun, sky))
            for k, obj in enumerate(scene.objects):
                for part in obj.parts:
                    if not part.named:
                        continue
                    if part.emission is not None:
                        emitters.append((len(rows), part.emission))
                    shapes.append(part.shape)
                    refl.append(part.surface.reflectance)
                    rows.append((si, k))
                    params.append((*part.size, *part.offset, *part.rotation, obj.yaw,
                                   *obj.position))  # fmt: skip
        n_objects = [len(scene.objects) for scene in scenes]
        if not rows:
            return [
                _statistics(np.full((m, 0, 3), np.nan), np.zeros((m, 0)), np.zeros(m))
                for m in n_objects
            ]
        scene_of = np.array([r[0] for r in rows])
        unit = {shape: unit_samples(shape, n) for shape in set(shapes)}
        P = np.stack([unit[shape][0] for shape in shapes])  # (parts, n, 3)
        Nl = np.stack([unit[shape][1] for shape in shapes])
        M, t = _poses(np.array(params, dtype=float))
        W = P @ M.transpose(0, 2, 1) + t[:, None, :]
        Nw = Nl @ np.linalg.inv(M)  # normals transform by the inverse transpose
        n_len = np.sqrt((Nw * Nw).sum(axis=-1))
        area = np.abs(np.linalg.det(M))[:, None] * n_len
        Nw /= n_len[..., None]

        # Per-scene camera and light terms, spread to each part's row.
        cams = [_camera_pose(sc.camera.position, sc.camera.target) for sc in scenes]
        cam_pos = np.stack([c[:3, 3] for c in cams])[scene_of]
        cam_rot = np.stack([c[:3, :3] for c in cams])[scene_of]
        tan = np.array([np.tan(sc.camera.yfov / 2) for sc in scenes])[scene_of]
        aspect = np.array([sc.camera.width / sc.camera.height for sc in scenes])[scene_of]
        sun_dir = np.array([sun.direction for sun, _ in per_scene])[scene_of]
        sun_spd = np.stack([sun.irradiance * sun.spd for sun, _ in per_scene])[scene_of]
        sky_spd = np.stack([sky.irradiance * sky.spd for _, sky in per_scene])[scene_of]
        exposure = np.array([pipe.exposure_scale(sun, sky) for sun, sky in per_scene])[scene_of]
        gains = np.stack([pipe.gains(illuminant=sc.illuminant()) for sc in scenes])[scene_of]
        fog = np.array([sc.fog_density for sc in scenes])[scene_of]
        airlight = np.stack([pipe.raw(ones, sc.sky_radiance) for sc in scenes])[scene_of]

        # Visibility: facing the camera and inside its view.
        view = cam_pos[:, None, :] - W
        dist = np.sqrt((view * view).sum(axis=-1))
        cos_view = (Nw * view).sum(axis=-1) / dist
        local = -view @ cam_rot
        depth = -local[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            inside = (
                (depth > 0.05)
                & (np.abs(local[..., 0] / depth) <= (tan * aspect)[:, None])
                & (np.abs(local[..., 1] / depth) <= tan[:, None])
            )
        w = np.where((cos_view > 0) & inside, area * cos_view / dist**2, 0.0)
        # Pixels a point stands for: its share of the unit area, as solid angle, over a pixel's.
        focal = np.array([sc.camera.height / 2 / np.tan(sc.camera.yfov / 2) for sc in scenes])
        point_area = np.array([unit_area(shape) / n for shape in shapes])
        px = w * (point_area * focal[scene_of] ** 2)[:, None]

        # Colour: the renderer's shading terms and spectral responses.
        refl = np.stack(refl)
        sun_resp = pipe.raw(refl * sun_spd, ones)
        sky_resp = pipe.raw(refl * sky_spd, ones)
        sun_cos = np.clip(-(Nw @ sun_dir[:, :, None])[..., 0], 0.0, None)
        sky_term = 0.5 + 0.5 * np.clip(Nw[..., 2], 0.0, None)
        raw = sun_cos[..., None] * sun_resp[:, None] + sky_term[..., None] * sky_resp[:, None]
        for i, emission in emitters:
            raw[i] += pipe.raw(ones, emission)
        trans = np.exp(-fog[:, None] * dist)[..., None]
        raw = raw * trans + (1.0 - trans) * airlight[:, None, :]
        raw *= exposure[:, None, None]
        if rng is not None:
            raw = pipe.add_noise(raw, rng)
        colour = pipe.to_srgb8(raw, gains[:, None, :]).astype(np.float64)

        # Gather each object's parts (a cross has two), then statistics for all at once.
        offsets = np.concatenate([[0], np.cumsum(n_objects)])
        g = offsets[scene_of] + np.array([r[1] for r in rows])
        # Parts of one object are consecutive rows: each one's slot is its place in the run.
        _, first = np.unique(g, return_index=True)
        slot = np.arange(len(g)) - first[np.searchsorted(np.unique(g), g)]
        width = (int(slot.max()) + 1) * n
        samples = np.full((int(offsets[-1]), width, 3), np.nan)
        weights = np.zeros((int(offsets[-1]), width))
        cols = slot[:, None] * n + np.arange(n)
        samples[g[:, None], cols] = colour
        weights[g[:, None], cols] = w
        pixels = np.bincount(g, weights=px.sum(axis=1), minlength=int(offsets[-1]))
        stats = _statistics(samples, weights, pixels)
        return [
            PatchObservation(*(getattr(stats, f)[a:b] for f in _FIELDS))
            for a, b in zip(offsets[:-1], offsets[1:], strict=True)
        ]


_FIELDS = ("mean", "median", "trimmed_mean", "samples", "weights", "visible", "pixels")


@lru_cache(maxsize=64)
def _camera_pose(position, target) -> np.ndarray:
    """Camera-to-world pose; scenes of a scenario share their camera, so it is cached."""
    return look_at(position, target)


def _poses(params: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World linear maps and translations of parts, vectorised (``render._geometry`` rules).

    ``params`` rows: size (3), offset (3), rotation about x, y, z (3), object yaw, object
    position (3). The map is yaw @ Rz @ Ry @ Rx @ diag(size); the translation is
    yaw @ offset + position.
    """
    size, offset, rot, yaw, pos = (params[:, 0:3], params[:, 3:6], params[:, 6:9],
                                   params[:, 9], params[:, 10:13])  # fmt: skip

    def rz(a):
        c, s = np.cos(a), np.sin(a)
        z, o = np.zeros_like(a), np.ones_like(a)
        return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1),
                         np.stack([z, z, o], -1)], -2)  # fmt: skip

    def ry(a):
        c, s = np.cos(a), np.sin(a)
        z, o = np.zeros_like(a), np.ones_like(a)
        return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1),
                         np.stack([-s, z, c], -1)], -2)  # fmt: skip

    def rx(a):
        c, s = np.cos(a), np.sin(a)
        z, o = np.zeros_like(a), np.ones_like(a)
        return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1),
                         np.stack([z, s, c], -1)], -2)  # fmt: skip

    base = rz(yaw)
    linear = base @ rz(rot[:, 2]) @ ry(rot[:, 1]) @ rx(rot[:, 0]) * size[:, None, :]
    translation = (base @ offset[:, :, None])[..., 0] + pos
    return linear, translation


def _weighted_quantile(values: np.ndarray, share: np.ndarray, q: float) -> np.ndarray:
    """Weighted quantile along axis 1 of ``values`` (objects x points)."""
    order = np.argsort(values, axis=1, kind="stable")
    cum = np.cumsum(np.take_along_axis(share, order, axis=1), axis=1)
    pos = np.minimum((cum < q).sum(axis=1), values.shape[1] - 1)
    return np.take_along_axis(values, np.take_along_axis(order, pos[:, None], axis=1), axis=1)[:, 0]


def _statistics(
    samples: np.ndarray, weights: np.ndarray, pixels: np.ndarray | None = None
) -> PatchObservation:
    total = weights.sum(axis=1)
    visible = total > 0
    share = np.divide(weights, total[:, None], out=np.zeros_like(weights), where=visible[:, None])
    filled = np.nan_to_num(samples)
    mean = np.einsum("kn,kni->ki", share, filled)
    if filled.shape[1]:
        median = np.stack([_weighted_quantile(filled[..., c], share, 0.5) for c in range(3)], 1)
        # Trimmed mean: drop the darkest and brightest 10 % of the weight, by luminance.
        luma = filled @ np.array([0.2126, 0.7152, 0.0722])
        order = np.argsort(luma, axis=1, kind="stable")
        w_sorted = np.take_along_axis(share, order, axis=1)
        cum = np.cumsum(w_sorted, axis=1)
        # Each point keeps the part of its weight that lies within [0.1, 0.9] of the total.
        kept = np.clip(np.minimum(cum, 0.9) - np.maximum(cum - w_sorted, 0.1), 0.0, None)
        wk = np.zeros_like(share)
        np.put_along_axis(wk, order, kept, axis=1)
        norm = wk.sum(axis=1, keepdims=True)
        trimmed = np.where(
            norm > 0, np.einsum("kn,kni->ki", wk, filled) / np.maximum(norm, 1e-12), mean
        )
    else:
        median = trimmed = mean.copy()
    for a in (mean, median, trimmed):
        a[~visible] = np.nan
    if pixels is None:
        pixels = np.zeros(len(samples))
    return PatchObservation(mean, median, trimmed, samples, weights, visible, pixels)
