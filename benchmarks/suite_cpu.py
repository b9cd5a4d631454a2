"""CPU and wall time per unit of the standard suite: this checkout against a baseline checkout.

    git worktree add /tmp/base <commit>
    python benchmarks/suite_cpu.py --base /tmp/base
    python benchmarks/suite_cpu.py --base /tmp/base --units 0,1,2,3,4,5,6,7 --rounds 2

A unit is one seed in one cell (every learner x strategy x oracle on one set of objects). The
sample is units of the suite by index (default: the 8 cells of seed 0, one per scenario and
regime). Each side runs the whole sample in a fresh Python process, its package imported from
its own checkout (``PYTHONPATH``), after one untimed unit of 2 answers that loads every
module; the sides take turns (baseline, this, baseline, this, ...). Per unit it records the
process's CPU time (user + system, ``os.times``) and wall time, and checks that both sides give
the same rows, value for value. The load average is printed before and after each turn: the
machines are shared, and CPU time is the steadier figure on a loaded one.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

#: Runs in each side's process: the sample's units, timed, and their rows.
CHILD = r"""
import json, os, sys, time
from colourgym.bench._runner import run_unit, units
from colourgym.bench._suites import make_suite

name, picks = sys.argv[1], [int(i) for i in sys.argv[2].split(",")]
suite = make_suite(name)
every = units(suite)
run_unit(make_suite(name, budget=2), every[picks[0]])  # loads every module, untimed
out = []
for i in picks:
    t0, w0 = os.times(), time.perf_counter()
    rows = run_unit(suite, every[i])
    t1, w1 = os.times(), time.perf_counter()
    cpu = (t1.user - t0.user) + (t1.system - t0.system)
    out.append({"unit": list(every[i]), "cpu": cpu, "wall": w1 - w0,
                "rows": json.dumps(rows, sort_keys=True)})
print(json.dumps({"file": __import__("colourgym").__file__, "units": out}))
"""


def _same_rows(base: list[str], this: list[str]) -> tuple[bool, dict[str, list[str]]]:
    """Whether both sides gave the same rows, on the fields both have; and the others."""
    only: dict[str, list[str]] = {"baseline": [], "this": []}
    for b_unit, t_unit in zip(base, this, strict=True):
        b_rows, t_rows = json.loads(b_unit), json.loads(t_unit)
        if len(b_rows) != len(t_rows):
            return False, only
        for b, t in zip(b_rows, t_rows, strict=True):
            common = b.keys() & t.keys()
            only["baseline"] = sorted(b.keys() - common)
            only["this"] = sorted(t.keys() - common)
            if any(b[k] != t[k] for k in common):
                return False, only
    return True, only


def run_side(root: Path, suite: str, picks: str) -> dict:
    """Run the sample in a fresh process with the package of the checkout at ``root``."""
    env = dict(os.environ, PYTHONPATH=str(root), OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-c", CHILD, suite, picks], env=env, cwd=root, check=True,
        capture_output=True, text=True,
    )  # fmt: skip
    result = json.loads(done.stdout.strip().splitlines()[-1])
    expected = (root / "colourgym" / "__init__.py").resolve()
    if Path(result["file"]).resolve() != expected:
        raise SystemExit(f"{root}: imported {result['file']}, not its own package")
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True, type=Path, help="checkout of the baseline")
    parser.add_argument("--suite", default="standard")
    parser.add_argument("--units", default="0,1,2,3,4,5,6,7", help="unit indices, comma-separated")
    parser.add_argument("--rounds", type=int, default=2, help="turns of each side")
    args = parser.parse_args()
    here = Path(__file__).resolve().parents[1]
    sides = {"baseline": args.base.resolve(), "this": here}
    head = {
        name: subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True).stdout.strip()
        for name, root in sides.items()
    }  # fmt: skip
    print(f"{args.suite} suite, units {args.units}, {args.rounds} rounds; "
          f"baseline {head['baseline']} ({sides['baseline']}), this {head['this']} "
          f"(+ working tree); {platform.platform()}, {os.cpu_count()} cores")  # fmt: skip
    print("| turn | side | CPU s/unit | wall s/unit | load before | load after |")
    print("|---|---|---|---|---|---|")
    times: dict[str, dict[str, list[float]]] = {s: {"cpu": [], "wall": []} for s in sides}
    rows: dict[str, list[str]] = {}
    turn = 0
    for _ in range(args.rounds):
        for side, root in sides.items():
            turn += 1
            before = os.getloadavg()[0]
            result = run_side(root, args.suite, args.units)
            after = os.getloadavg()[0]
            cpu = [u["cpu"] for u in result["units"]]
            wall = [u["wall"] for u in result["units"]]
            times[side]["cpu"] += cpu
            times[side]["wall"] += wall
            got = [u["rows"] for u in result["units"]]
            if rows.setdefault(side, got) != got:
                raise SystemExit(f"{side}: rows differ between turns")
            print(f"| {turn} | {side} | {statistics.mean(cpu):.2f} | {statistics.mean(wall):.2f} "
                  f"| {before:.2f} | {after:.2f} |", flush=True)  # fmt: skip
    same, only = _same_rows(rows["baseline"], rows["this"])
    b, t = times["baseline"], times["this"]
    print()
    print(
        "| side | CPU s/unit, mean | CPU s/unit, median | wall s/unit, mean | wall s/unit, median |"
    )
    print("|---|---|---|---|---|")
    for side in sides:
        c, w = times[side]["cpu"], times[side]["wall"]
        print(f"| {side} | {statistics.mean(c):.2f} | {statistics.median(c):.2f} | "
              f"{statistics.mean(w):.2f} | {statistics.median(w):.2f} |")  # fmt: skip
    print()
    print(f"baseline / this, CPU: {statistics.mean(b['cpu']) / statistics.mean(t['cpu']):.2f}x; "
          f"wall: {statistics.mean(b['wall']) / statistics.mean(t['wall']):.2f}x; "
          f"same rows in every unit: {'yes' if same else 'NO'}")  # fmt: skip
    for side, fields in only.items():
        if fields:
            print(f"(compared on the fields both sides have; only {side} has {', '.join(fields)})")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
