"""What naming frames costs with a model that sees the frame's light (``+light``).

    python benchmarks/light_deploy_rate.py [--frames 6] [--learners knn,paper-knn] [--cells 256]

On one core (OpenCV and BLAS held to one thread). For each learner, two models pre-trained
in simulation on the same objects (totems and buoys at noon, golden hour and sunset, 2,000
objects, seed 0): ``grey-world`` (the frame's grey-world light divided out; its tables built
once, before any frame) and ``grey-world+light`` (the light's colour given to the learner as
well: no one table, a table per frame's light filled where the frame asks, see
``ColourNamer.table_at``). Frames: 640x480 buoys at sunset, each of its own scene, so each
its own light, as a camera's stream gives them. Per frame, taking turns between the two
models: ``find_regions`` (what the ROS node does without detector masks), naming one
region by its mask (``name``, what it does with them), and ``label`` (every pixel); for the
light model each first under the frame's light, then ``find_regions`` again under the same
light (the table filled). Wall and CPU time of this process, medians over frames, and the
load average.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time


def _timed(fn, *args, **kwargs):
    w, c = time.perf_counter(), time.process_time()
    fn(*args, **kwargs)
    return time.perf_counter() - w, time.process_time() - c


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=6)
    parser.add_argument("--learners", default="knn,paper-knn")
    parser.add_argument("--cells", type=int, default=256, help="the namers' lut_cells")
    args = parser.parse_args(argv)

    import cv2
    import numpy as np
    from threadpoolctl import threadpool_limits

    from colourgym.deploy import ColourNamer, pretrain
    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    cv2.setNumThreads(1)
    frames = []
    scenario = make_scenario("buoys", regime="sunset", width=640, height=480)
    with PyrenderRenderer(640, 480) as renderer:
        for seed in range(args.frames):
            s = spawn_streams(100 + seed)
            frame = renderer.render(scenario.sample(s.scene), s.render)
            big = max(frame.named_masks, key=lambda m: m.sum())
            frames.append((frame.image, big))
    print(json.dumps({"machine": platform.processor() or platform.machine(),
                      "frames": args.frames, "cells": args.cells,
                      "load_before": os.getloadavg()}), flush=True)  # fmt: skip
    with threadpool_limits(1):
        for learner in args.learners.split(","):
            namers = {}
            for features in ("grey-world", "grey-world+light"):
                model = pretrain(["totems", "buoys"], ["noon", "golden-hour", "sunset"],
                                 learner=learner, n=2000, seed=0, features=features,
                                 white_balance_cct=None)  # fmt: skip
                namer = ColourNamer(model, lut_cells=args.cells)
                if features == "grey-world":
                    build = _timed(lambda n: (n.lut, n.coarse_lut), namer)
                namers[features] = namer
            times: dict[str, list] = {}
            for image, mask in frames:
                for features, namer in namers.items():
                    light = namer.light(image)
                    tag = "light" if features.endswith("+light") else "plain"
                    cases = [
                        ("find_regions", namer.find_regions, (image,)),
                        ("name", namer.name, (image, mask)),
                        ("label", namer.label, (image,)),
                    ]
                    if tag == "light":
                        cases.append(("find_regions again", namer.find_regions, (image,)))
                    for what, fn, fn_args in cases:
                        t = _timed(fn, *fn_args, light=light)
                        times.setdefault(f"{tag} {what}", []).append(t)
            out = {learner: {
                "plain tables built once (wall s, cpu s)": [round(v, 2) for v in build],
                **{k: {"wall_ms": round(float(np.median([t[0] for t in v])) * 1e3, 1),
                       "cpu_ms": round(float(np.median([t[1] for t in v])) * 1e3, 1)}
                   for k, v in times.items()},
            }, "load": os.getloadavg()}  # fmt: skip
            print(json.dumps(out), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
