"""Render rate against a raw pyrender colour pass of the same scenes, in the same process.

    python benchmarks/render_rate.py [--frames 200] [--sizes 160x120,320x240,640x480]
        [--turns 1] [--renders-only] [--json]
    PYOPENGL_PLATFORM=osmesa python benchmarks/render_rate.py      # the OSMesa backend

Cases (each over the same pre-sampled totems scenes):
- baseline: one pyrender colour pass of the same geometry with a shadowing sun, what a
  simulator that multiplies RGB light by RGB material pays per frame;
- frame: PyrenderRenderer.render (one shading pass with the sun's shadow map and the sky,
  segmentation, spectral compositing, camera pipeline, sensor noise);
- patch sampler: PatchSampler.observe_many over the same scenes, and observe_batch over them
  sampled as arrays (objects observed per s of
  CPU time, one core), against the image path (render, then each mask's mean colour);
- the same through a camera that balances white (grey world, white patch) and meters on the
  frame, whose statistics the sampler then computes too;
- scene sampling: make_scenario("totems").sample alone.
The ratio frame / baseline is what the spectral pipeline costs; it is comparable across
machines where absolute times are not. Each size also reports per-frame medians of the raw
pass and of the frame's stages (GL passes, compositing, camera), which hold steadier than
the means where other work shares the machine, and the process's CPU time besides the wall
time (GL's own threads included). ``--turns N`` measures every size N times, the sizes in
turn, each turn with the machine's load average before it (compare ratios within one run on a
shared machine); ``--renders-only`` leaves out the patch sampler and scene sampling.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import numpy as np


def _time(fn, items) -> tuple[float, float]:
    """Mean wall and CPU time (this process's, every thread) of ``fn`` over ``items``."""
    start, cpu = time.perf_counter(), time.process_time()
    for item in items:
        fn(item)
    return (time.perf_counter() - start) / len(items), (time.process_time() - cpu) / len(items)


def _stages(renderer, scenes, baseline) -> dict:
    """Per-frame medians (ms) of the raw pass and of the frame's stages, scene by scene.

    The stages: the GL passes (shading, segmentation), the compositing (spectra, the sky and
    the water; from 320x240 up the noise's draws and the reflections on a second thread
    beside it), the camera (metering, the rest of the noise's wait, encoding). Medians of each
    scene's time, one stage after another on the same scene, are steadier than means on a
    shared machine.
    """
    names = ("baseline", "passes", "compose", "camera")
    times = {k: [] for k in names}
    cpu = {k: [] for k in names}
    noise = np.random.default_rng(1)
    for scene in scenes:
        t0, c0 = time.perf_counter(), time.process_time()
        baseline(scene)
        t1, c1 = time.perf_counter(), time.process_time()
        passes = renderer._passes(scene)
        t2, c2 = time.perf_counter(), time.process_time()
        pool, normals = renderer._beside(passes, noise)  # as PyrenderRenderer._frame
        composed = renderer._compose(scene, passes, pool=pool)
        t3, c3 = time.perf_counter(), time.process_time()
        renderer._finish(scene, composed, noise, normals, pool)
        t4, c4 = time.perf_counter(), time.process_time()
        for k, dt, dc in zip(names, (t1 - t0, t2 - t1, t3 - t2, t4 - t3),
                             (c1 - c0, c2 - c1, c3 - c2, c4 - c3), strict=True):  # fmt: skip
            times[k].append(dt * 1e3)
            cpu[k].append(dc * 1e3)
    out = {k: round(float(np.median(v)), 1) for k, v in times.items()}
    out["frame"] = round(out["passes"] + out["compose"] + out["camera"], 1)
    out["ratio"] = round(out["frame"] / out["baseline"], 2)
    cpu_out = {k: round(float(np.median(v)), 1) for k, v in cpu.items()}
    cpu_out["frame"] = round(cpu_out["passes"] + cpu_out["compose"] + cpu_out["camera"], 1)
    cpu_out["ratio"] = round(cpu_out["frame"] / cpu_out["baseline"], 2)
    return {**out, "cpu": cpu_out}


def measure(width: int, height: int, frames: int) -> dict:
    import pyrender

    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems", width=width, height=height)
    rng = np.random.default_rng(0)
    scenes = [scenario.sample(rng) for _ in range(frames)]
    renderer = PyrenderRenderer(width, height)
    renderer.render(scenes[0])  # compile shaders, allocate the shadow map
    gl = renderer.gl_info()

    def baseline(scene):
        prs = renderer._build(scene)[0]
        renderer._renderer.render(prs, flags=pyrender.RenderFlags.SHADOWS_DIRECTIONAL)

    noise = np.random.default_rng(1)
    load = os.getloadavg()[0]
    t_base, c_base = _time(baseline, scenes)
    t_frame, c_frame = _time(lambda s: renderer.render(s, noise), scenes)
    stages = _stages(renderer, scenes, baseline)
    renderer.close()
    return {
        "size": f"{width}x{height}",
        "frames": frames,
        "load_before": round(load, 2),
        "baseline_ms": round(t_base * 1e3, 2),
        "frame_ms": round(t_frame * 1e3, 2),
        "frame_fps": round(1.0 / t_frame, 1),
        "ratio_frame_to_baseline": round(t_frame / t_base, 2),
        "baseline_cpu_ms": round(c_base * 1e3, 2),
        "frame_cpu_ms": round(c_frame * 1e3, 2),
        "ratio_cpu": round(c_frame / c_base, 2),
        "median_ms": stages,
        "gl_renderer": gl["renderer"],
        "platform": renderer.platform,
    }


def patch_rate(n_scenes: int = 2000, repeats: int = 5) -> dict:
    """Objects observed per second of CPU time (one core), best and median of ``repeats``.

    CPU time of this process, not wall time: the machine is shared, and the target is a rate
    on one core. ``with_noise`` adds the sensor noise from a seeded stream, as the envs and
    the bench do. The baseline is the image path on the same scenes: render, then the mean
    colour of each object's mask.
    """
    from colourgym.learners import mean_rgb
    from colourgym.render import PatchSampler, PyrenderRenderer
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems")
    scenario.sample_batch(np.random.default_rng(1), n_scenes)  # daylight spectra cached
    start = time.perf_counter()
    scenario.sample_batch(np.random.default_rng(0), n_scenes)
    t_batch = (time.perf_counter() - start) / n_scenes
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    scenes = [scenario.sample(rng) for _ in range(n_scenes)]
    t_sample = (time.perf_counter() - start) / n_scenes
    batch = scenario.sample_batch(np.random.default_rng(0), n_scenes)  # the same scenes
    n_obj = sum(len(s.objects) for s in scenes)
    out = {
        "scene_sampling_ms": round(t_sample * 1e3, 3),
        "scene_sampling_in_a_batch_ms": round(t_batch * 1e3, 4),
        "objects": n_obj,
    }
    for n_points in (32, 96):
        sampler = PatchSampler(n_points=n_points)
        sampler.observe_many(scenes[:128])  # tables and caches
        # Scene objects (gathered into arrays first), and scenes sampled as arrays.
        paths = {"": lambda r, s=sampler: s.observe_many(scenes, r),
                 "_batch": lambda r, s=sampler: s.observe_batch(batch, r)}  # fmt: skip
        for path, observe in paths.items():
            for noise in (False, True):
                rates = []
                for _ in range(repeats):
                    start = time.process_time()
                    observe(np.random.default_rng(1) if noise else None)
                    rates.append(n_obj / (time.process_time() - start))
                key = f"patch_{n_points}pts{path}{'_with_noise' if noise else ''}"
                out[f"{key}_best"] = round(max(rates))
                out[f"{key}_median"] = round(float(np.median(rates)))
    # A camera that balances and meters on the frame: the sampler computes the frame's sky,
    # water, glint and every part, named or not, as well.
    from colourgym.optics import CameraModel

    for wb in ("grey-world", "white-patch"):
        sampler = PatchSampler(CameraModel(white_balance=wb, exposure_mode="average"))
        sampler.observe_batch(batch.chunk(0, 128))
        rates = []
        for _ in range(repeats):
            start = time.process_time()
            sampler.observe_batch(batch, np.random.default_rng(1))
            rates.append(n_obj / (time.process_time() - start))
        out[f"patch_32pts_batch_with_noise_{wb}_average_median"] = round(float(np.median(rates)))
    renderer = PyrenderRenderer(160, 120)
    try:
        some = scenes[:100]
        start = time.process_time()
        for scene in some:
            frame = renderer.render(scene, np.random.default_rng(1))
            mean_rgb(frame.image, frame.named_masks)
        dt = time.process_time() - start
    finally:
        renderer.close()
    out["image_path_objects_per_s"] = round(sum(len(s.objects) for s in some) / dt)
    out["ratio_patch_32pts_with_noise_to_image"] = round(
        out["patch_32pts_with_noise_median"] / out["image_path_objects_per_s"], 1
    )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=200)
    parser.add_argument("--sizes", default="160x120,320x240,640x480")
    parser.add_argument("--turns", type=int, default=1)
    parser.add_argument("--renders-only", action="store_true")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    sizes = [tuple(int(v) for v in size.split("x")) for size in args.sizes.split(",")]
    results = []
    for turn in range(1, args.turns + 1):
        for width, height in sizes:
            results.append({"turn": turn, **measure(width, height, args.frames)})
            if not args.json:
                _print(results[-1])
    extra = {} if args.renders_only else patch_rate()
    extra["machine"] = platform.platform()
    if args.json:
        print(json.dumps({"renders": results, **extra}, indent=2))
        return
    for k, v in extra.items():
        print(f"{k}: {v}")


def _print(r: dict) -> None:
    m, c = r["median_ms"], r["median_ms"]["cpu"]
    print(
        f"turn {r['turn']} {r['size']:>8s} {r['platform']} (load {r['load_before']}): "
        f"baseline {r['baseline_ms']:6.2f} ms, frame {r['frame_ms']:6.2f} ms "
        f"({r['frame_fps']} fps), ratio {r['ratio_frame_to_baseline']} (CPU "
        f"{r['baseline_cpu_ms']:.2f} / {r['frame_cpu_ms']:.2f} ms, {r['ratio_cpu']}); "
        f"per-frame medians: raw pass {m['baseline']}, GL passes {m['passes']}, compositing "
        f"{m['compose']}, camera {m['camera']}, frame {m['frame']} ms, ratio {m['ratio']} "
        f"(CPU {c['baseline']}, {c['passes']}, {c['compose']}, {c['camera']}, {c['frame']} ms, "
        f"ratio {c['ratio']})",
        flush=True,
    )


if __name__ == "__main__":
    main()
