"""Memory of a long render: resident set size every 500 frames, on the backend in use.

    python benchmarks/render_memory.py [--frames 10000]
    PYOPENGL_PLATFORM=osmesa python benchmarks/render_memory.py --frames 10000

Prints the peak RSS (MiB) after the first 500 frames and at the end, and their difference.
"""

from __future__ import annotations

import argparse
import json
import resource
import time

import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=10_000)
    args = parser.parse_args()

    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems")
    rng = np.random.default_rng(0)
    renderer = PyrenderRenderer()
    marks = []
    start = time.perf_counter()
    for i in range(1, args.frames + 1):
        renderer.render(scenario.sample(rng), rng)
        if i % 500 == 0 or i == args.frames:
            marks.append((i, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024))
    wall = time.perf_counter() - start
    first = marks[0][1]
    print(json.dumps({
        "platform": renderer.platform,
        "frames": args.frames,
        "wall_s": round(wall, 1),
        "rss_mib": marks,
        "growth_after_first_500_mib": marks[-1][1] - first,
    }))  # fmt: skip


if __name__ == "__main__":
    main()
