"""Pre-trained across the day, asked nothing: each light pipeline scored regime by regime.

    python benchmarks/illuminant_pipelines.py [--out benchmarks/results/illuminant-pipelines]

For each pipeline (``lab``, ``grey-world+lab``, ``learned+lab``, ``learned+lab+light``): k-NN
pre-trained on 2,000 objects of buoys and totems in image mode through the fixed 5500 K
camera (``colourgym pretrain ... --white-balance-cct default``), then scored by one person
on 80 other objects per regime (``colourgym evaluate ... --obs-mode image``): buoys at noon,
golden hour, sunset, under cloud and in haze, totems at noon, golden hour and sunset. Each
evaluation's JSON is kept in ``--out`` (what ``docs/experiments/illuminant.md``'s table is
made from: :func:`table`); about 10 minutes of CPU.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

PIPELINES = ("lab", "grey-world+lab", "learned+lab", "learned+lab+light")
#: Each scenario's regimes, in the table's order.
SCORED = {"buoys": ("noon", "golden-hour", "sunset", "overcast", "haze"),
          "totems": ("noon", "golden-hour", "sunset")}  # fmt: skip
PER_REGIME = 80


def _colourgym(*args: str) -> str:
    done = subprocess.run([sys.executable, "-m", "colourgym.cli", *args, "--quiet"],
                          capture_output=True, text=True)  # fmt: skip
    if done.returncode != 0:
        raise SystemExit(f"colourgym {' '.join(args)} failed: {done.stderr.strip()}")
    return done.stdout


def record(out: Path) -> None:
    """Pre-train and score every pipeline; keep each evaluation's JSON in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for pipeline in PIPELINES:
            model = Path(tmp) / f"{pipeline}.cgm"
            _colourgym("pretrain", "--scenario", "buoys,totems", "--learner", "knn",
                       "--features", pipeline, "--n", "2000", "--obs-mode", "image",
                       "--white-balance-cct", "default", "--out", str(model))  # fmt: skip
            for scenario, regimes in SCORED.items():
                text = _colourgym("evaluate", "--model", str(model), "--scenario", scenario,
                                  "--regimes", ",".join(regimes), "--obs-mode", "image",
                                  "--n", str(PER_REGIME * len(regimes)), "--json")  # fmt: skip
                (out / f"{pipeline}-{scenario}.json").write_text(text)
                print(f"{pipeline} on {scenario}: {json.loads(text)['accuracy']:.3f}")


def table(folder: Path) -> str:
    """The pipelines' accuracy by scenario and regime, as a Markdown table."""
    head = ["pipeline (5500 K camera)"]
    for scenario, regimes in SCORED.items():
        head += [f"{scenario} {regimes[0]}", *[r.replace("-", " ") for r in regimes[1:]]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for pipeline in PIPELINES:
        cells = []
        for scenario, regimes in SCORED.items():
            result = json.loads((folder / f"{pipeline}-{scenario}.json").read_text())
            by_regime = {g["regime"]: g["accuracy"] for g in result["groups"]}
            cells += [f"{by_regime[r]:.3f}" for r in regimes]
        lines.append(f"| `{pipeline}` | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--out",
        type=Path,
        default=Path(__file__).resolve().parent / "results" / "illuminant-pipelines",
    )
    args = ap.parse_args(argv)
    record(args.out)
    print(table(args.out), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
