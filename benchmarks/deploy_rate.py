"""How fast a model file names colours: pixels through the lookup table, one region, builds.

    python benchmarks/deploy_rate.py [--repeats 20] [--json]

On one core (OpenCV and BLAS held to one thread). A model is pre-trained in simulation
(paper-knn, 2,000 objects of totems and buoys at noon and dusk, seed 0) and a 640x480 frame
of the totems scenario is rendered. Then, taking turns in each of ``--repeats`` rounds so
both meet the same moments of load:

- per-pixel labelling of the frame through the 256- and the 64-cell tables
  (``ColourNamer.label``), against the named baseline, one ``cv2.cvtColor`` (RGB to HSV) of
  the same frame;
- naming one region (``ColourNamer.name``) by a mask and by a box, against asking the
  scikit-learn model itself about its mean (``name_rgb``);
- for a model that sees the sun's position (k-NN, K = 15, on CIELAB beside the sun,
  ``lab+sun``, pre-trained on 3,600 objects of totems, buoys and the dock over the day's
  regimes), labelling the frame and finding its regions (``find_regions``, what the ROS
  node does without ROIs or masks) under the same sun as the frame before (its tables
  filled) and under a new sun each frame (a boat turning: every frame fills a new table
  where its pixels fall).

Wall and CPU time of this process are both reported (best and median per round), and the
load average. Then the time to build each table once.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

from _timing import case_figures, timed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import cv2
    import numpy as np
    from threadpoolctl import threadpool_limits

    from colourgym.deploy import ColourNamer, LookupTable, pretrain
    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    cv2.setNumThreads(1)
    with threadpool_limits(1):
        model = pretrain(["totems", "buoys"], ["noon", "dusk"], n=2000, seed=0)
        namer = ColourNamer(model)
        builds = {}
        for cells in (256, 64):
            w, c = time.perf_counter(), time.process_time()
            table = LookupTable.from_estimator(
                namer.estimator, namer.names, cells=cells, samples=model.X
            )
            builds[cells] = {"wall_s": time.perf_counter() - w, "cpu_s": time.process_time() - c}
            if cells == 256:
                namer._lut = table
            else:
                coarse = table
        streams = spawn_streams(0)
        scenario = make_scenario("totems", width=640, height=480)
        scene = scenario.sample(streams.scene)
        with PyrenderRenderer(640, 480) as r:
            frame = r.render(scene, streams.render)
        image = frame.image
        mask = max(frame.named_masks, key=lambda m: m.sum())
        ys, xs = np.nonzero(mask)
        box = (int(xs.min()), int(ys.min()), int(np.ptp(xs)) + 1, int(np.ptp(ys)) + 1)
        rgb = namer.name(image, mask).rgb
        sun_model = pretrain(["totems", "buoys", "dock"], learner="knn", n=3600, seed=0,
                             learner_options={"n_neighbors": 15}, features="lab+sun")  # fmt: skip
        sun_namer = ColourNamer(sun_model)
        sun = np.array(scene.sun_position())
        turns = iter(range(10**9))

        def turning():  # the sun 2 degrees further round each frame: a new table every time
            return sun + [0.0, 2.0 * next(turns)]

        cases = {
            "cvtColor RGB2HSV (baseline)": (lambda: cv2.cvtColor(image, cv2.COLOR_RGB2HSV), 50),
            "label, 256-cell table": (lambda: namer.lut.lookup(image), 50),
            "label, 64-cell table": (lambda: coarse.lookup(image), 50),
            "name a region (mask)": (lambda: namer.name(image, mask), 500),
            "name a region (box)": (lambda: namer.name(image, box), 500),
            "name_rgb: the model itself": (lambda: namer.name_rgb(rgb), 200),
            "+sun: label, same sun": (lambda: sun_namer.label(image, sun=sun), 50),
            "+sun: label, new sun": (lambda: sun_namer.label(image, sun=turning()), 2),
            "+sun: find regions, same sun": (lambda: sun_namer.find_regions(image, sun=sun), 20),
            "+sun: find regions, new sun": (
                lambda: sun_namer.find_regions(image, sun=turning()),
                5,
            ),
        }
        runs = {k: [] for k in cases}
        for _ in range(args.repeats):
            for key, (fn, n) in cases.items():
                runs[key].append(timed(fn, n))
    out = {
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
        "load_average": os.getloadavg(),
        "region_pixels": int(mask.sum()),
        "builds": builds,
        "cases": {},
    }
    out["cases"] = case_figures(runs, "cvtColor RGB2HSV (baseline)")
    for figures in out["cases"].values():
        figures["per_second_cpu_median"] = 1e3 / figures["cpu_ms_median"]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"{out['machine']}; load average {', '.join(f'{v:.2f}' for v in out['load_average'])}")
    print(f"{'case':30s} {'wall best':>10s} {'wall med':>10s} {'cpu best':>10s} {'cpu med':>10s}"
          f" {'/s (cpu)':>10s} {'x baseline':>10s}")  # fmt: skip
    for key, v in out["cases"].items():
        print(f"{key:30s} {v['wall_ms_best']:9.3f}ms {v['wall_ms_median']:9.3f}ms "
              f"{v['cpu_ms_best']:9.3f}ms {v['cpu_ms_median']:9.3f}ms "
              f"{v['per_second_cpu_median']:10.0f} {v['cpu_vs_baseline']:10.2f}")  # fmt: skip
    for cells, b in builds.items():
        print(f"build the {cells}-cell table: {b['wall_s']:.1f} s wall, {b['cpu_s']:.1f} s CPU")
    print(f"region: {out['region_pixels']} pixels")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
