"""Wall time of a suite on one and two local workers, on a dask LocalCluster and on Ray.

    python benchmarks/suite_scaling.py --suite standard --seeds 3
    python benchmarks/suite_scaling.py --suite standard --seeds 3 --backends local:1,dask:2

Each configuration runs the same suite from a fresh start (worker start-up included) and the
script checks that every table equals the first one, byte for byte. The load average before
and after each run is printed with it: these machines are shared.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

from colourgym.bench import make_suite, rows_to_csv, run_suite


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", default="standard")
    parser.add_argument("--seeds", type=int, default=3, help="seeds of the suite to run")
    parser.add_argument("--backends", default="local:1,local:2,dask:2",
                        help="comma-separated BACKEND:WORKERS")  # fmt: skip
    args = parser.parse_args()
    suite = make_suite(args.suite, n_seeds=args.seeds)
    print(f"{suite.name}, {args.seeds} seeds: {suite.n_runs} runs in "
          f"{args.seeds * len(suite.cells())} units; {platform.platform()}, "
          f"{os.cpu_count()} cores")  # fmt: skip
    print("| backend | workers | wall s | runs/s | load before | load after | same table |")
    print("|---|---|---|---|---|---|---|")
    first = None
    for item in args.backends.split(","):
        backend, workers = item.split(":")
        before = os.getloadavg()[0]
        start = time.perf_counter()
        rows, _ = run_suite(suite, backend=backend, workers=int(workers))
        wall = time.perf_counter() - start
        after = os.getloadavg()[0]
        table = rows_to_csv(rows)
        first = table if first is None else first
        print(f"| {backend} | {workers} | {wall:.1f} | {suite.n_runs / wall:.2f} | "
              f"{before:.1f} | {after:.1f} | {'yes' if table == first else 'NO'} |",
              flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
