"""The camera's meter on the patch sampler's frame: exposure and white balance from the scene.

A camera whose exposure is set by the light (``"auto"``: the incident meter, ``"fixed"``)
or whose white balance is the scene's is set from the scene's light alone
(:func:`exposure_from_light`). One that meters the frame (``"average"``,
``"centre-weighted"``, ``"matrix"``) or balances white on it (``"grey-world"``,
``"shades-of-grey"``, ``"white-patch"``) is set from the frame's statistics
(:func:`exposure_from_frame`), which :func:`frame_statistics` computes without an image:
the sky with its glow about the sun, the water and the sun's glint on it
(``render._background``, the renderer's own functions) on a grid of the camera's rays, and
every part over them, named or not, from the sampler's points. The matrix meter's log mean
and highlight (the brightest pixels' level, which it keeps from clipping) and white patch's
bright level are weighted quantiles over the same grid and points.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import TYPE_CHECKING, NamedTuple, cast

import numpy as np

from colourgym.optics._camera import (
    HIGHLIGHT_SHARE,
    METER_FLOOR,
    METERED_MODES,
    SHADES_OF_GREY_P,
    WHITE_PATCH_SHARE,
    CameraPipeline,
    centre_weights,
    top_mean,
)
from colourgym.render._background import SeaLight, sea_background
from colourgym.render._geometry import camera_rays
from colourgym.scene._batch import SceneBatch

if TYPE_CHECKING:
    from colourgym.render._patch import _Shaded

#: A layer of the frame's parts: their points (:func:`~colourgym.render._patch._shade`), the
#: points' raw signal before exposure ``(P, n, 3)``, each part's scene and each part's
#: object (``-1`` for a prop of no object).
Layer = tuple["_Shaded", np.ndarray, np.ndarray, np.ndarray]


def exposure_from_light(
    pipe: CameraPipeline, batch: SceneBatch, modes: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Each scene's exposure and white balance gains as far as its light sets them.

    ``modes`` is each scene's exposure mode (:meth:`CameraPipeline.exposure_mode_for`). The
    incident meter (``"auto"``) exposes for the sun's and the sky's light on the sensor's
    green, ``"fixed"`` whatever the light; white balance ``"scene"`` takes the scene's
    illuminant, every other the camera's preset gains. Metered scenes' exposure is 1, and
    a white balance on the frame the preset's, until :func:`exposure_from_frame` sets them.
    Returns ``(S,)`` exposures and ``(S, 3)`` gains.
    """
    sens = pipe.response
    sun_spd = batch.sun_spd * batch.sun_irradiance[:, None]
    sky_spd = batch.sky_spd * batch.sky_irradiance[:, None]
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
    return exposure, gains


def exposure_from_frame(
    pipe: CameraPipeline,
    modes: np.ndarray,
    means: dict[str, np.ndarray],
    exposure: np.ndarray,
    gains: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The exposure and gains of :func:`exposure_from_light`, the frame's set from its statistics.

    Each metered scene's exposure (``exposure``, set in place) is its mode's meter
    (:meth:`CameraPipeline.frame_exposure`) on its frame statistics ``means``
    (:func:`frame_statistics`); with a white balance on the frame, the gains are
    :meth:`CameraPipeline.frame_gains` of them.
    """
    metered = np.isin(modes, METERED_MODES)
    for mode in dict.fromkeys(modes[metered].tolist()):
        rows = modes == mode
        exposure[rows] = pipe.frame_exposure({k: v[rows] for k, v in means.items()}, mode)
    if pipe.frame_white_balance:
        gains = pipe.frame_gains(means)
    return exposure, gains


#: The frame's background (sky and water) is sampled on every this many pixels, each way.
_RAY_STEP = 4


@lru_cache(maxsize=32)
def _background_rays(row: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, float, float]:
    """A camera's rays on a grid of every :data:`_RAY_STEP` pixels, with their meter weights.

    Returns the rays, their centre weights, the mean centre weight over the frame and the
    share of the frame's pixels above the horizon.
    """
    from colourgym.scene._scene import CameraPose

    position, target = (row[0], row[1], row[2]), (row[3], row[4], row[5])
    pose = CameraPose(position, target, row[6], int(row[7]), int(row[8]))
    every = camera_rays(pose)
    above = float((every[..., 2] >= 0).mean())
    rays = every[_RAY_STEP // 2 :: _RAY_STEP, _RAY_STEP // 2 :: _RAY_STEP]
    h, w = pose.height, pose.width
    y = (np.arange(h) + 0.5 - h / 2) / (h / 2)
    x = (np.arange(w) + 0.5 - w / 2) / (h / 2)
    cw = centre_weights(x[None, :], y[:, None])
    sub = cw[_RAY_STEP // 2 :: _RAY_STEP, _RAY_STEP // 2 :: _RAY_STEP]
    return rays.reshape(-1, 3), sub.reshape(-1), float(cw.mean()), above


def fogged(
    value: np.ndarray, rays: np.ndarray, fog: np.ndarray, height: np.ndarray, sky_raw: np.ndarray
) -> np.ndarray:
    """The background ``value`` (``(A, M, 3)``) seen through fog of ``fog`` (``(A,)``).

    ``rays`` are its rays (``(A, M, 3)``), ``height`` the camera's above the water and
    ``sky_raw`` the sky's signal, the fog's airlight (``(A, 3)``).
    """
    if not (fog > 0).any():
        return value
    below = rays[..., 2] < 0
    dist = np.where(below, height[:, None] / np.maximum(-rays[..., 2], 1e-9), np.inf)
    t = np.exp(-fog[:, None] * dist)[..., None]
    return value * t + (1.0 - t) * sky_raw[:, None, :]


class FramePoints(NamedTuple):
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


def frame_statistics(
    batch: SceneBatch,
    pipe: CameraPipeline,
    layers: Sequence[Layer],
    everything: bool = True,
    points: list[FramePoints] | None = None,
) -> dict[str, np.ndarray]:
    """Each scene's :meth:`CameraPipeline.frame_means`, computed without an image.

    The frame is the background (:func:`~colourgym.render._background.sea_background`: the
    sky and its glow about the sun above the horizon, the water and the sun's glint below,
    then the fog) on a grid of the camera's rays, every :data:`_RAY_STEP` pixels, with the
    parts put over it: ``layers`` (:data:`Layer`), the named parts' and the unnamed ones'
    (:meth:`SceneBatch.unnamed_parts`: a totem's white body, a dock's frame, props), shaded
    the same way, without the points of unnamed parts inside a named part of their object
    (a body's top inside its cover). Each visible point adds its pixels' signal and takes
    away the background's along its ray, so a part that hides the glint hides it here too.
    Points behind another object that lies wholly in front of them are not seen
    (:func:`_behind_other_objects`); other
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
    to it, as :class:`FramePoints` (what the sampler's thumbnails draw).
    """
    sens = pipe.response
    p = SHADES_OF_GREY_P
    n_scenes = len(batch)
    light = SeaLight.of_batch(batch, sens)
    sky_raw = light.sky
    indoors = cast(np.ndarray, batch.indoors)  # set by SceneBatch whenever made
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
        bg = fogged(sea_background(rays[:, None, :], one), rays[:, None, :], *fog_args)[:, 0]
        if everything:
            plain = fogged(sea_background(rays[:, None, :], one, glint=False),
                           rays[:, None, :], *fog_args)[:, 0]  # fmt: skip
            point_glint.append(bg[:, 1] - plain[:, 1])
        else:
            point_glint.append(np.zeros(len(bg)))
        point_up.append(rays[:, 2] >= 0)
        point_scene.append(scenes)
        point_pix.append(shaded.pixels[rows, cols])
        point_cw.append(centre_weights(x, y)[rows, cols])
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
        up_all, glint_all = np.concatenate(point_up), np.concatenate(point_glint)
        if points is not None:
            points.append(FramePoints(
                ps[order], np.concatenate(point_x)[order], np.concatenate(point_y)[order],
                np.concatenate(point_depth)[order], pp[order], pr[order], light,
            ))  # fmt: skip
        ps, pp, pc, pr, pb = ps[order], pp[order], pc[order], pr[order], pb[order]
    else:
        ps, pp, pc = np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0)
        pr = pb = np.zeros((0, 3))
        order = np.zeros(0, dtype=np.int64)
        up_all, glint_all = np.zeros(0, dtype=bool), np.zeros(0)
        if points is not None:
            points.append(FramePoints(ps, pp, pp, pp, pp, pr, light))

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
    want_matrix = everything or bool((pipe.exposure_mode_for(indoors) == "matrix").any())
    if want_matrix:
        pv_high, pb_high = pipe.highlight(pv), pipe.highlight(pb)
    # The shares of the frame: the sky's, the water's and the parts' pixels, and the glint's
    # part of the mean green signal.
    up = np.zeros(len(ps), dtype=bool)
    if len(ps):
        up = up_all[order]
    part_pix = np.bincount(ps, pp, minlength=n_scenes)
    sky_hidden = np.bincount(ps, pp * up, minlength=n_scenes)
    glint_hidden = (np.bincount(ps, pp * glint_all[order], minlength=n_scenes) if len(ps)
                    else np.zeros(n_scenes))  # fmt: skip
    rows_ = [tuple(float(v) for v in r) for r in batch.camera]
    for row in dict.fromkeys(rows_):
        scenes = np.array([i for i, r in enumerate(rows_) if r == row])
        rays, cw, cw_mean, above = _background_rays(row)
        m = len(rays)
        grid = np.broadcast_to(rays, (len(scenes), m, 3))
        value = sea_background(grid, light.take(scenes))
        value = fogged(value, grid, batch.fog_density[scenes], batch.camera[scenes, 2],
                       sky_raw[scenes])  # fmt: skip
        n_pix = row[7] * row[8]
        out["mean"][scenes] = value.mean(axis=1) + obj_sum[scenes] / n_pix
        out["minkowski"][scenes] = _power(value, p).mean(axis=1) + (obj_pow[scenes] / n_pix)
        cw_total = cw_mean * n_pix
        bg_cg = (cw[None, :] * value[..., 1]).sum(axis=1) / cw.sum()
        out["centre"][scenes] = bg_cg + obj_cg[scenes] / cw_total
        if everything:
            no_glint = fogged(sea_background(grid, light.take(scenes), glint=False), grid,
                              batch.fog_density[scenes], batch.camera[scenes, 2],
                              sky_raw[scenes])  # fmt: skip
            glint_g = (value[..., 1] - no_glint[..., 1]).mean(axis=1) - (
                glint_hidden[scenes] / n_pix
            )
            room = indoors[scenes]
            sky_share = np.where(room, 0.0, above - sky_hidden[scenes] / n_pix)
            part_share = part_pix[scenes] / n_pix
            water_share = np.where(room, 0.0, 1.0 - part_share - sky_share)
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


def _highlights(
    grid: np.ndarray,
    grid_weight: float,
    scenes: np.ndarray,
    ps: np.ndarray,
    pv: np.ndarray,
    pb: np.ndarray,
    pw: np.ndarray,
) -> np.ndarray:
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


def _behind_other_objects(
    batch: SceneBatch,
    scene: np.ndarray,
    owner: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    depth: np.ndarray,
) -> np.ndarray:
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
