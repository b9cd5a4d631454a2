"""How fast each illuminant estimator runs on a 640x480 frame, on one core.

    python benchmarks/illuminant_rate.py [--repeats 10] [--train-rows N] [--json]

Frames of the buoys scenario at sunset are rendered at 640x480. The learned estimator is the
one colourgym ships (``learned_illuminant()``, the ``learned`` feature pipelines', fitted on
3,960 frames); with ``--train-rows`` one fitted on that many rows of frame statistics instead
(a kernel ridge's time to predict depends on how many rows it holds, not on their values, so
the rows are the rendered frames' statistics with noise). Then, taking turns in each of
``--repeats`` rounds so every case meets the same moments of load: the named baseline, one
``cv2.cvtColor`` (RGB to HSV) of the frame; each classical estimator (``estimate_light``); the
learned one (``frame_statistics`` and the prediction), and ``frame_statistics`` alone. Wall and
CPU time of this process (best and median per round), and the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import platform

from _timing import case_figures, timed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--train-rows", type=int, default=None)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)

    import cv2
    import numpy as np
    from threadpoolctl import threadpool_limits

    from colourgym.bench._illuminants import lit_frames
    from colourgym.learners import (
        ESTIMATORS,
        LearnedIlluminant,
        estimate_light,
        frame_statistics,
        learned_illuminant,
    )

    cv2.setNumThreads(1)
    with threadpool_limits(1):
        data = lit_frames("buoys", "sunset", range(4), classical=False, keep_images=4)
        image = data["images"][0]
        if args.train_rows is None:
            model = learned_illuminant()
        else:
            rng = np.random.default_rng(0)
            pick = rng.integers(len(data["statistics"]), size=args.train_rows)
            rows = data["statistics"][pick] + rng.normal(
                0, 0.01, (args.train_rows, data["statistics"].shape[1])
            )
            lights = data["truth"][rng.integers(len(data["truth"]), size=args.train_rows)]
            model = LearnedIlluminant().fit_statistics(rows, lights)
        cases = {
            "cvtColor RGB2HSV (baseline)": (lambda: cv2.cvtColor(image, cv2.COLOR_RGB2HSV), 50)
        }
        for name in ESTIMATORS:
            cases[name] = (lambda name=name: estimate_light(image, name), 5)
        cases["learned"] = (lambda: model.predict([image]), 50)
        cases["frame_statistics alone"] = (lambda: frame_statistics(image), 50)
        runs = {k: [] for k in cases}
        for _ in range(args.repeats):
            for key, (fn, n) in cases.items():
                runs[key].append(timed(fn, n))
    out = {
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
        "load_average": os.getloadavg(),
        "train_rows": int(model.model_.X_fit_.shape[0]),
        "shipped": args.train_rows is None,
        "cases": {},
    }
    out["cases"] = case_figures(runs, "cvtColor RGB2HSV (baseline)")
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"{out['machine']}; load average {', '.join(f'{v:.2f}' for v in out['load_average'])}")
    print("| case | wall best | wall median | CPU best | CPU median | CPU x baseline |")
    print("|---|---|---|---|---|---|")
    for key, v in out["cases"].items():
        print(f"| {key} | {v['wall_ms_best']:.2f} ms | {v['wall_ms_median']:.2f} ms | "
              f"{v['cpu_ms_best']:.2f} ms | {v['cpu_ms_median']:.2f} ms | "
              f"{v['cpu_vs_baseline']:.1f} |")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
