"""How well each illuminant estimator recovers the light, on simulated frames whose light is known.

Frames are rendered by pyrender (:meth:`~colourgym.render.PyrenderRenderer.render_with_light`),
which also gives the light on every drawn pixel's surface as the frame shows it. A frame's
true light is the mean of that over the objects' pixels (the light the objects to be named
are in); an object's is the mean over its own pixels. The learned estimator is fitted on
frames of one set of scene seeds and scored on frames of another.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import numpy.typing as npt

from colourgym.learners._illuminant import (
    ESTIMATORS,
    GEHLER_SHI,
    LEARNED_FILES,
    LearnedIlluminant,
    arrays_digest,
    estimate_light,
    estimate_regions,
    frame_statistics,
    learned_digest,
    recovery_error,
    region_around,
    reproduction_error,
)
from colourgym.scene._lighting import DAY_REGIMES

#: Scenarios and regimes of the report: the RobotX scenes in every outdoor light.
ILLUMINANT_SCENARIOS = ("totems", "buoys", "dock", "deliver")
ILLUMINANT_REGIMES = DAY_REGIMES
#: Scene seeds of the training frames start here; held-out frames take seeds from 0.
TRAIN_SEED_BASE = 1_000_000
#: An object's region: its bounding box grown by this much of its size on every side.
REGION_GROW = 1.0
#: Regimes where the light varies most from scene to scene (the sun near the horizon, its
#: colour changing fast with its height), and how many times ``n_train`` frames they get.
VARIED_REGIMES = ("golden-hour", "sunset")
VARIED_FACTOR = 2
#: Frames per scenario and regime: fitting the learned estimator, and held out. (The
#: estimator's time per frame grows little with its training frames: 3,960 at these
#: defaults.)
N_TRAIN, N_TEST = 90, 12
#: Objects with fewer visible pixels are left out of the per-object figures.
MIN_OBJECT_PIXELS = 30


def lit_frames(
    scenario: str, regime: str, seeds, *, width: int = 640, height: int = 480, renderer=None,
    classical: bool = True, keep_images: int = 0, sampler=None,
) -> dict[str, Any]:  # fmt: skip
    """What the estimators make of frames of ``scenario`` under ``regime``, one per seed.

    Each frame is rendered with its light, looked at and let go (frames are large). Returns
    a dict of arrays: ``truth`` (n, 3) each frame's true light and ``statistics`` (n, d) its
    :func:`~colourgym.learners.frame_statistics`; ``object_truth`` (m, 3) and
    ``object_statistics`` (m, d') the same of each object with at least
    :data:`MIN_OBJECT_PIXELS` visible pixels, in its region; with ``classical``,
    ``estimates`` and ``object_estimates``, each method's estimates; ``images``, the first
    ``keep_images`` frames; with ``sampler`` (a ``PatchSampler(thumbnails=True)`` of the
    renderer's camera), ``sampler_statistics`` (n, d): the frame statistics of the thumbnail
    it draws of each frame's scene. Lights are in the frame's linear RGB, green = 1.
    """
    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    sc = make_scenario(scenario, regime=regime, width=width, height=height)
    own = renderer is None
    if own:
        renderer = PyrenderRenderer(width, height)
    out: dict[str, Any] = {k: [] for k in (
        "truth", "statistics", "object_truth", "object_statistics", "images",
        "sampler_statistics",
    )}  # fmt: skip
    est: dict[str, list[Any]] = {m: [] for m in ESTIMATORS} if classical else {}
    obj_est: dict[str, list[Any]] = {m: [] for m in ESTIMATORS} if classical else {}
    try:
        for seed in seeds:
            streams = spawn_streams(int(seed))
            scene = sc.sample(streams.scene)
            frame, light = renderer.render_with_light(scene, streams.render)
            drawn = np.isfinite(light[..., 0])
            if not drawn.any():
                continue
            image = frame.image
            out["truth"].append(_green1(light[drawn].mean(axis=0)))
            out["statistics"].append(frame_statistics(image))
            if sampler is not None:
                from colourgym.scene._batch import SceneBatch

                thumb = sampler.observe_batch(SceneBatch.from_scenes([scene]))[0].thumbnail
                out["sampler_statistics"].append(frame_statistics(thumb))
            if len(out["images"]) < keep_images:
                out["images"].append(image)
            masks = [m for m in frame.masks if m.sum() >= MIN_OBJECT_PIXELS]
            regions = [region_around(m, REGION_GROW) for m in masks]
            for mask, region in zip(masks, regions, strict=True):
                out["object_truth"].append(_green1(light[mask].mean(axis=0)))
                out["object_statistics"].append(frame_statistics(image, region))
            for method in est:
                # The frame and every object's region from one pass over the frame.
                both = estimate_regions(image, [None, *regions], method)
                est[method].append(both[0])
                obj_est[method].append(both[1:])
    finally:
        if own:
            renderer.close()
    data: dict[str, Any] = {
        k: np.asarray(v, dtype=np.uint8 if k == "images" else np.float64) for k, v in out.items()
    }
    for key in ("truth", "object_truth"):
        data[key] = data[key].reshape(-1, 3)
    data["estimates"] = {m: np.reshape(v, (-1, 3)) for m, v in est.items()}
    data["object_estimates"] = {
        m: np.vstack(v) if v else np.zeros((0, 3)) for m, v in obj_est.items()
    }
    return data


def _green1(rgb: np.ndarray) -> np.ndarray:
    rgb = np.maximum(np.asarray(rgb, dtype=np.float64), 1e-9)
    return rgb / rgb[1]


def _summary(errors: npt.ArrayLike) -> dict[str, Any]:
    errors = np.asarray(errors, dtype=float)
    if not len(errors):
        return {"n": 0, "median": None, "mean": None, "worst25": None, "values": []}
    worst = np.sort(errors)[-max(1, len(errors) // 4) :]
    return {
        "n": len(errors),
        "median": float(np.median(errors)),
        "mean": float(errors.mean()),
        "worst25": float(worst.mean()),
        "values": [round(float(e), 3) for e in errors],
    }


def _errors(estimates: np.ndarray, truth: np.ndarray) -> dict[str, Any]:
    if not len(truth):
        return {"recovery": _summary([]), "reproduction": _summary([])}
    return {
        "recovery": _summary(recovery_error(estimates, truth)),
        "reproduction": _summary(reproduction_error(estimates, truth)),
    }


def score_estimators(data: dict[str, Any], frame_model, object_model) -> dict[str, Any]:
    """Recovery and reproduction errors of every estimator on ``data``'s frames and objects."""
    out: dict[str, Any] = {}
    for name in ESTIMATORS:
        out[name] = {
            "frame": _errors(data["estimates"][name], data["truth"]),
            "object": _errors(data["object_estimates"][name], data["object_truth"]),
        }
    objs, frames = data["object_statistics"], data["statistics"]
    out["learned"] = {
        "frame": _errors(
            frame_model.predict_statistics(frames) if len(frames) else np.zeros((0, 3)),
            data["truth"],
        ),
        "object": _errors(
            object_model.predict_statistics(objs) if len(objs) else np.zeros((0, 3)),
            data["object_truth"],
        ),
    }
    return out


def time_estimators(images, frame_model, repeats: int = 3) -> dict[str, float]:
    """Milliseconds per frame of each estimator on ``images``, best of ``repeats``."""
    out = {}
    for name in (*ESTIMATORS, "learned"):
        best = np.inf
        for _ in range(repeats):
            start = time.perf_counter()
            for im in images:
                if name == "learned":
                    frame_model.predict([im])
                else:
                    estimate_light(im, name)
            best = min(best, (time.perf_counter() - start) / len(images))
        out[name] = 1000.0 * best
    return out


def fit_learned(train: list[dict[str, Any]]):
    """The learned estimators fitted on :func:`lit_frames`: frames', objects' and sampler's.

    Of frames' lights, of objects' lights, and of frames' lights from the patch sampler's
    thumbnails of the same scenes (``None`` without them).
    """

    def stack(key):
        return np.vstack([d[key] for d in train if len(d[key])])

    frame_model = LearnedIlluminant().fit_statistics(stack("statistics"), stack("truth"))
    object_model = LearnedIlluminant(regions=True).fit_statistics(
        stack("object_statistics"), stack("object_truth")
    )
    sampler_model = None
    if all(len(d["sampler_statistics"]) == len(d["truth"]) for d in train):
        sampler_model = LearnedIlluminant().fit_statistics(
            stack("sampler_statistics"), stack("truth")
        )
    return frame_model, object_model, sampler_model


def illuminant_report(
    *, n_train: int = N_TRAIN, n_test: int = N_TEST, scenarios=ILLUMINANT_SCENARIOS,
    regimes=ILLUMINANT_REGIMES, width: int = 640, height: int = 480, on_stage=None,
    save_estimators=None,
) -> dict[str, Any]:  # fmt: skip
    """Every estimator's errors by scenario and regime on held-out frames, and its time.

    ``n_train`` frames per scenario and regime (:data:`VARIED_FACTOR` times as many in
    :data:`VARIED_REGIMES`; seeds from :data:`TRAIN_SEED_BASE`) fit the learned estimator;
    ``n_test`` others (seeds from 0) score every estimator. The learned estimator of the
    patch sampler's thumbnails (features mode) is fitted on the thumbnails of the same
    training scenes, against the same rendered frames' lights, and scored on the held-out
    scenes' thumbnails. ``save_estimators``: a folder to write both fitted estimators of
    frames' lights to (:meth:`LearnedIlluminant.save`, named as colourgym ships them; at
    the defaults they are the ones it ships, :func:`~colourgym.learners.learned_illuminant`).
    The report's ``estimators`` say which they were: the SHA-256 of their arrays, and
    whether that is the shipped one's.
    """
    from colourgym.render import PatchSampler, PyrenderRenderer

    start = time.perf_counter()
    cpu = time.process_time()
    train, test = [], {}
    with PyrenderRenderer(width, height) as renderer:
        sampler = PatchSampler(renderer.pipeline.model, thumbnails=True)
        for scenario in scenarios:
            for regime in regimes:
                n = n_train * (VARIED_FACTOR if regime in VARIED_REGIMES else 1)
                seeds = range(TRAIN_SEED_BASE, TRAIN_SEED_BASE + n)
                train.append(lit_frames(scenario, regime, seeds, width=width, height=height,
                                        renderer=renderer, classical=False,
                                        sampler=sampler))  # fmt: skip
                test[scenario, regime] = lit_frames(
                    scenario, regime, range(n_test), width=width, height=height,
                    renderer=renderer, keep_images=2, sampler=sampler,
                )  # fmt: skip
                if on_stage is not None:
                    on_stage(f"{scenario} {regime}")
    render_s = time.perf_counter() - start
    frame_model, object_model, sampler_model = fit_learned(train)
    fitted = {"frames": frame_model, "sampler": sampler_model}
    if save_estimators is not None:
        from pathlib import Path

        for of, model in fitted.items():
            model.save(Path(save_estimators) / Path(LEARNED_FILES[of]).name)
    digests = {of: arrays_digest(m.to_arrays()) for of, m in fitted.items()}
    cells = {}
    for (scenario, regime), data in test.items():
        cells[f"{scenario}/{regime}"] = score_estimators(data, frame_model, object_model)
        thumbs = data["sampler_statistics"]
        cells[f"{scenario}/{regime}"]["learned"]["sampler"] = _errors(
            sampler_model.predict_statistics(thumbs) if len(thumbs) else np.zeros((0, 3)),
            data["truth"],
        )
    some = [im for d in test.values() for im in d["images"]][:: max(1, len(test) // 4)]
    ms = time_estimators(some, frame_model)
    return {
        "parameters": {
            "n_train": n_train,
            "n_test": n_test,
            "scenarios": list(scenarios),
            "regimes": list(regimes),
            "width": width,
            "height": height,
            "estimators": {
                k: [v.order, "inf" if np.isinf(v.p) else v.p, v.sigma]
                for k, v in ESTIMATORS.items()
            },
            "region_grow": REGION_GROW,
            "varied_regimes": list(VARIED_REGIMES),
            "varied_factor": VARIED_FACTOR,
        },  # fmt: skip
        "estimators": {
            of: {"sha256": d, "shipped": d == learned_digest(of)} for of, d in digests.items()
        },
        "cells": cells,
        "ms_per_frame": ms,
        "gehler_shi": GEHLER_SHI,
        "seconds": {
            "wall": time.perf_counter() - start,
            "cpu": time.process_time() - cpu,
            "render": render_s,
        },  # fmt: skip
    }


_SHORT = {
    "grey-world": "GW", "white-patch": "WP", "shades-of-grey": "SoG",
    "general-grey-world": "GGW", "grey-edge": "GE1", "grey-edge-2": "GE2", "learned": "learned",
}  # fmt: skip


def pooled_median(report, regime, name, level, error) -> float:
    """The median error of ``name`` over every scenario's held-out frames (or objects)."""
    values = []
    for key, cell in report["cells"].items():
        if key.split("/")[1] == regime:
            values += cell[name][level][error]["values"]
    return float(np.median(values)) if values else float("nan")


def format_illuminant_report(report: dict[str, Any]) -> str:
    """The report as text: errors by regime and estimator, pooled and by scenario, and time."""
    par = report["parameters"]
    names = [*ESTIMATORS, "learned"]
    lines = [
        f"Illuminant estimation on held-out simulated frames ({par['width']}x{par['height']}): "
        f"{par['n_test']} frames per scenario and regime scored, the learned estimator fitted "
        f"on {par['n_train']} others of disjoint seeds ({par['varied_factor']}x in "
        f"{', '.join(par['varied_regimes'])}); scenarios {', '.join(par['scenarios'])}.",
        "Median angular error in degrees over the scenarios' frames (reproduction error, "
        "Finlayson and Zakizadeh 2014; recovery error in brackets).",
        "",
    ]
    for level, title in (("frame", "the frame's light"), ("object", "the light on each object")):
        lines.append(f"Of {title}:")
        head = f"{'regime':<12}" + "".join(f"{_SHORT[n]:>14}" for n in names)
        lines += [head, "-" * len(head)]
        for regime in par["regimes"]:
            row = f"{regime:<12}"
            for name in names:
                rep = pooled_median(report, regime, name, level, "reproduction")
                rec = pooled_median(report, regime, name, level, "recovery")
                row += f"{rep:>7.2f} ({rec:>4.1f})"
            lines.append(row)
        lines.append("")
    if all("sampler" in c["learned"] for c in report["cells"].values()):
        lines.append(
            "Of the frame's light, learned, from the patch sampler's thumbnail of the "
            "same scene (features mode; median reproduction, recovery in brackets):"
        )
        for regime in par["regimes"]:
            rep = pooled_median(report, regime, "learned", "sampler", "reproduction")
            rec = pooled_median(report, regime, "learned", "sampler", "recovery")
            lines.append(f"{regime:<12}{rep:>7.2f} ({rec:>4.1f})")
        lines.append("")
    lines.append("Of the frame's light, by scenario (median reproduction error):")
    head = f"{'scenario':<9}{'regime':<12}" + "".join(f"{_SHORT[n]:>8}" for n in names)
    lines += [head, "-" * len(head)]
    for key, cell in report["cells"].items():
        scenario, regime = key.split("/")
        medians = [cell[n]["frame"]["reproduction"]["median"] for n in names]
        lines.append(f"{scenario:<9}{regime:<12}" + "".join(
            f"{'-':>8}" if m is None else f"{m:>8.2f}" for m in medians
        ))  # fmt: skip
    lines.append("")
    gs = report["gehler_shi"]
    lines.append("Published on Gehler-Shi (568 images; mean / median recovery error):")
    lines.append("  " + ", ".join(f"{_SHORT[n]} {gs[n][0]:.2f} / {gs[n][1]:.2f}" for n in gs))
    ms = report["ms_per_frame"]
    lines.append(
        f"Milliseconds per {par['width']}x{par['height']} frame, one process: "
        + ", ".join(f"{_SHORT[n]} {ms[n]:.1f}" for n in names if n in ms)
    )
    sec = report["seconds"]
    lines.append(
        f"Took {sec['wall']:.0f} s wall, {sec['cpu']:.0f} s CPU ({sec['render']:.0f} s to render "
        "and look at the frames)."
    )
    lines.append("Estimators: " + ", ".join(
        f"{_SHORT[k]} = {k} e(n={o}, p={p}, sigma={s:g})"
        for k, (o, p, s) in par["estimators"].items()
    ) + "; learned = LearnedIlluminant (kernel ridge on frame statistics).")  # fmt: skip
    for of, est in report.get("estimators", {}).items():
        which = ("the one colourgym ships (the 'learned' feature pipelines')" if est["shipped"]
                 else "not the one colourgym ships")  # fmt: skip
        what = {"frames": "frames", "sampler": "the patch sampler's thumbnails"}.get(of, of)
        lines.append(f"The learned estimator of {what} fitted here: SHA-256 "
                     f"{est['sha256'][:16]}, {which}.")  # fmt: skip
    return "\n".join(lines)
