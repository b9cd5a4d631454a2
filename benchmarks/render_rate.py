"""Render rate of the totems scenario against a bare pyrender pass, in the same process.

    python benchmarks/render_rate.py [--frames 200] [--width 160 --height 120] [--json]

Cases (each over the same pre-sampled scenes):
- baseline: one pyrender pass of the same geometry with a shadowing sun (what a simulator
  that multiplies RGB light by RGB material pays per frame);
- colourgym frame: PyrenderRenderer.render (sun pass with shadows, sky pass, segmentation,
  spectral compositing, camera pipeline, sensor noise);
- scene sampling: make_scenario("totems").sample alone.
The ratio colourgym / baseline is what the spectral pipeline costs; it is stable across
machines where absolute times are not.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np


def _time(fn, items) -> float:
    start = time.perf_counter()
    for item in items:
        fn(item)
    return (time.perf_counter() - start) / len(items)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=200)
    parser.add_argument("--width", type=int, default=160)
    parser.add_argument("--height", type=int, default=120)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems", width=args.width, height=args.height)
    rng = np.random.default_rng(0)
    scenes = [scenario.sample(rng) for _ in range(args.frames)]
    renderer = PyrenderRenderer(args.width, args.height)
    renderer.render(scenes[0])  # compile shaders, allocate the shadow map
    gl = renderer.gl_info()

    import pyrender

    def baseline(scene):
        prs = renderer._build(scene)[0]
        renderer._renderer.render(prs, flags=pyrender.RenderFlags.SHADOWS_DIRECTIONAL)

    noise = np.random.default_rng(1)
    t_base = _time(baseline, scenes)
    t_frame = _time(lambda s: renderer.render(s, noise), scenes)
    t_sample = _time(lambda _: scenario.sample(rng), range(args.frames))
    renderer.close()
    result = {
        "size": f"{args.width}x{args.height}",
        "frames": args.frames,
        "baseline_ms": round(t_base * 1e3, 2),
        "frame_ms": round(t_frame * 1e3, 2),
        "frame_fps": round(1.0 / t_frame, 1),
        "ratio_frame_to_baseline": round(t_frame / t_base, 2),
        "scene_sampling_ms": round(t_sample * 1e3, 3),
        "gl_renderer": gl["renderer"],
        "platform": renderer.platform,
        "machine": platform.platform(),
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for k, v in result.items():
            print(f"{k:26s} {v}")


if __name__ == "__main__":
    main()
