"""CPU and wall time per unit of the standard suite: this checkout against a baseline checkout.

    git worktree add /tmp/base <commit>
    python benchmarks/suite_cpu.py --base /tmp/base                 # the bench, as users run it
    python benchmarks/suite_cpu.py --base /tmp/base --seeds 30 --rounds 1
    python benchmarks/suite_cpu.py --base /tmp/base --units 0,1,2,3,4,5,6,7 --rounds 2

A unit is one seed in one cell (every learner x strategy x oracle on one set of objects).

By default each side runs the whole command users run, ``colourgym bench --suite standard
--seeds 3 --workers 2 --quiet`` (``--seeds``, ``--workers``), in a fresh process with its
package imported from its own checkout (``PYTHONPATH``): loky's worker processes, their one
BLAS/OpenMP thread, the tables and the figures. CPU is the command's user + system time with
every process it started and waited for (``RUSAGE_CHILDREN``), per unit of the suite; wall time
is the command's. The sides take turns (baseline, this, baseline, this, ...), and both must
write the same ``summary.csv`` byte for byte and the same ``curves.csv`` on the columns both
have.

With ``--units`` each side instead runs those units of the suite by index, one after another
in one process with one BLAS/OpenMP thread, after one untimed unit of 2 answers that loads
every module; per unit it records the process's CPU time (``os.times``) and wall time, and
checks that both sides give the same rows, value for value.

The load average is printed before and after each turn: the machines are shared, and CPU time
is the steadier figure on a loaded one.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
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


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _package_of(root: Path, env: dict) -> None:
    done = subprocess.run(
        [sys.executable, "-c", "import colourgym; print(colourgym.__file__)"], env=env,
        cwd=root, check=True, capture_output=True, text=True,
    )  # fmt: skip
    expected = (root / "colourgym" / "__init__.py").resolve()
    if Path(done.stdout.strip()).resolve() != expected:
        raise SystemExit(f"{root}: imports {done.stdout.strip()}, not its own package")


def bench_side(root: Path, suite: str, seeds: int, workers: int, out: Path) -> dict:
    """Run ``colourgym bench`` with the package at ``root``; its CPU, wall time and units."""
    env = dict(os.environ, PYTHONPATH=str(root))
    _package_of(root, env)
    command = [sys.executable, "-m", "colourgym", "bench", "--suite", suite, "--seeds",
               str(seeds), "--workers", str(workers), "--quiet", "--out", str(out)]  # fmt: skip
    cpu0, wall0 = _children_cpu(), time.perf_counter()
    subprocess.run(command, env=env, cwd=root, check=True, stdout=subprocess.DEVNULL)
    cpu, wall = _children_cpu() - cpu0, time.perf_counter() - wall0
    n_units = sum(1 for _ in (out / "journal.jsonl").open())
    return {"cpu": cpu, "wall": wall, "units": n_units}


def _read_curves(path: Path) -> tuple[list[str], list[list[str]]]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same_tables(base: Path, this: Path) -> tuple[bool, str]:
    """Whether both runs wrote the same summary (bytes) and curves (on their common columns)."""
    if (base / "summary.csv").read_bytes() != (this / "summary.csv").read_bytes():
        return False, "summary.csv differs"
    b_head, b_rows = _read_curves(base / "curves.csv")
    t_head, t_rows = _read_curves(this / "curves.csv")
    common = [c for c in b_head if c in t_head]
    bi, ti = [b_head.index(c) for c in common], [t_head.index(c) for c in common]
    if len(b_rows) != len(t_rows) or any(
        [b[i] for i in bi] != [t[i] for i in ti] for b, t in zip(b_rows, t_rows, strict=True)
    ):
        return False, "curves.csv differs"
    extra = sorted(set(b_head) ^ set(t_head))
    note = f"; curves compared on {len(common)} columns, not on {', '.join(extra)}" if extra else ""
    return True, "summary.csv byte for byte, curves.csv value for value" + note


def main_bench(args, sides: dict[str, Path]) -> None:
    print("| turn | side | wall | CPU (user + sys) | units | CPU s/unit | wall s/unit "
          "| load before | load after |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|")
    times: dict[str, list[dict]] = {s: [] for s in sides}
    turn = 0
    with tempfile.TemporaryDirectory(prefix="suite-cpu-") as tmp:
        outs = {}
        for r in range(args.rounds):
            for side, root in sides.items():
                turn += 1
                out = Path(tmp) / f"{side}-{r}"
                outs.setdefault(side, out)
                before = os.getloadavg()[0]
                got = bench_side(root, args.suite, args.seeds, args.workers, out)
                after = os.getloadavg()[0]
                times[side].append(got)
                n = got["units"]
                print(f"| {turn} | {side} | {got['wall']:.1f} s | {got['cpu']:.1f} s | {n} | "
                      f"{got['cpu'] / n:.2f} | {got['wall'] / n:.2f} | {before:.2f} | "
                      f"{after:.2f} |", flush=True)  # fmt: skip
        same, how = same_tables(outs["baseline"], outs["this"])
    b = sum(t["cpu"] for t in times["baseline"]) / sum(t["units"] for t in times["baseline"])
    t = sum(t["cpu"] for t in times["this"]) / sum(t["units"] for t in times["this"])
    bw = statistics.mean(t["wall"] for t in times["baseline"])
    tw = statistics.mean(t["wall"] for t in times["this"])
    print()
    print(f"baseline {b:.2f} s CPU per unit, this {t:.2f}: {b / t:.2f}x less CPU; wall "
          f"{bw:.1f} s against {tw:.1f} s: {bw / tw:.2f}x; same tables: "
          f"{'yes (' + how + ')' if same else 'NO: ' + how}")  # fmt: skip
    if not same:
        raise SystemExit(1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True, type=Path, help="checkout of the baseline")
    parser.add_argument("--suite", default="standard")
    parser.add_argument(
        "--units",
        default=None,
        help="unit indices, comma-separated: run these in one process instead",
    )
    parser.add_argument("--seeds", type=int, default=3, help="the bench's --seeds")
    parser.add_argument("--workers", type=int, default=2, help="the bench's --workers")
    parser.add_argument("--rounds", type=int, default=2, help="turns of each side")
    args = parser.parse_args()
    here = Path(__file__).resolve().parents[1]
    sides = {"baseline": args.base.resolve(), "this": here}
    head = {
        name: subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True).stdout.strip()
        for name, root in sides.items()
    }  # fmt: skip
    dirty = subprocess.run(
        ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
        capture_output=True, text=True,
    ).stdout.strip()  # fmt: skip
    state = "(+ uncommitted changes)" if dirty else "(clean)"
    what = (f"units {args.units}" if args.units is not None
            else f"colourgym bench --seeds {args.seeds} --workers {args.workers}")  # fmt: skip
    print(f"{args.suite} suite, {what}, {args.rounds} rounds; "
          f"baseline {head['baseline']} ({sides['baseline']}), this {head['this']} "
          f"{state}; {platform.platform()}, {os.cpu_count()} cores")  # fmt: skip
    if args.units is None:
        main_bench(args, sides)
        return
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
