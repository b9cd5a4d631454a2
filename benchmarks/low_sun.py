"""What a buoy's colour allows at low sun: k-NN on many of one person's answers in one light.

    python benchmarks/low_sun.py [--scenario buoys] [--n 1500] [--test 500] [--seed 3]
        [--json benchmarks/results/low-sun/scores.json]

For each regime (noon, golden hour, sunset): ``--n`` objects of the scenario and ``--test``
others, observed as the day suite observes them (features mode, the fixed 5500 K camera, the
learned estimator's light), answered by the suite's person; k-NN (K = 15) fitted on the
person's answers (slips and all) is scored on the held-out objects against the person's
names, on the camera's CIELAB (``lab``), on the CIELAB with the learned light divided out
(``learned+lab``) and with the sun's position beside the colour (``lab+sun``). This is the
ceiling of a pipeline that has seen the light it is scored in, at length: what pre-training
across the day, and 20 answers of the person, try to reach.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

PIPELINES = ("lab", "learned+lab", "lab+sun")
REGIMES = ("noon", "golden-hour", "sunset")


def ceilings(scenario: str, n: int, n_test: int, seed: int) -> dict:
    from colourgym.bench._dataset import make_datasets
    from colourgym.bench._runner import _person, _source
    from colourgym.bench._suites import make_suite
    from colourgym.learners import make_learner
    from colourgym.learners._pipeline import FeaturePipeline

    suite = make_suite("day-sun")
    out = {}
    for regime in REGIMES:
        source = _source(suite, scenario, regime)
        try:
            data = make_datasets(source, {"person": _person("person", {})}, seed, n_pool=n,
                                 n_test=n_test)["person"]  # fmt: skip
        finally:
            source.close()
        for name in PIPELINES:
            X_pool, X_test = data.features(FeaturePipeline.parse(name))
            model = make_learner("knn", n_neighbors=15).fit(X_pool, data.answers_pool)
            out[(regime, name)] = float(np.mean(model.predict(X_test) == data.y_test))
        out[(regime, "agreement")] = float(np.mean(data.answers_pool == data.names_pool))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="buoys")
    ap.add_argument("--n", type=int, default=1500)
    ap.add_argument("--test", type=int, default=500)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--json", type=Path, help="also write the scores here, as the table reads them")
    args = ap.parse_args(argv)
    res = ceilings(args.scenario, args.n, args.test, args.seed)
    scores = {regime: {key: float(res[(regime, key)]) for key in (*PIPELINES, "agreement")}
              for regime in REGIMES}  # fmt: skip
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        record = {"scenario": args.scenario, "n": args.n, "test": args.test, "seed": args.seed,
                  "scores": scores}  # fmt: skip
        args.json.write_text(json.dumps(record, indent=2) + "\n")
    print(table(scores), end="")
    return 0


def table(scores: dict[str, dict[str, float]]) -> str:
    """The scores by regime and pipeline as a Markdown table."""
    head = ["regime", *PIPELINES, "answers = names"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for regime in REGIMES:
        cells = [f"{scores[regime][p]:.3f}" for p in PIPELINES]
        lines.append(
            f"| {regime} | " + " | ".join(cells) + f" | {scores[regime]['agreement']:.3f} |"
        )
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    raise SystemExit(main())
