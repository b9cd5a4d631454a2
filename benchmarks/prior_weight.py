"""How much a pre-trained prior should weigh: the ``persona-shift`` suite across prior weights.

    python benchmarks/prior_weight.py
    python benchmarks/prior_weight.py --weights 0.001,0.005,0.02 --seeds 10 --workers 2

The ``prior`` learner (PriorParzenClassifier) starts from 300 totem covers named by 20 people of one
population; each prior sample weighs ``prior_weight`` answers. The suite then has it learn from
a person of another population (who names much as the prior does) and from a deuteranope (who
does not). A heavy prior names colours well before any answer; a light one lets a person who
differs from the population be heard sooner. The table gives both sides for each weight, in
three forms of the learner: the weight held fixed, the weight adapted to the answers
(``adapt_weight``: the weight given is the most a prior sample weighs), and adapted with the
query strategy weighing uncertainty by the answers alone (``query_from="answers"``; these two
are the learner's defaults). ``parzen`` (no prior) is the baseline, in the same run and on the
same objects and answers.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

from colourgym.bench import make_suite, run_suite, summarise

#: The forms of the learner compared: a name, and its options beyond the weight.
FORMS = (
    ("fixed", {"adapt_weight": False, "query_from": "model"}),
    ("adapted", {"adapt_weight": True, "query_from": "model"}),
    ("adapted, asks by answers", {"adapt_weight": True, "query_from": "answers"}),
)


def _fmt(value) -> str:
    return "-" if value is None else f"{value:.3f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--weights", default="0.001,0.002,0.005,0.01,0.02,0.05,0.2",
                        help="comma-separated prior weights")  # fmt: skip
    parser.add_argument("--seeds", type=int, default=20, help="seeds per cell")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    weights = [float(w) for w in args.weights.split(",")]
    base = make_suite("persona-shift", n_seeds=args.seeds)
    checkpoints = base.checkpoints
    print(f"persona-shift, {args.seeds} seeds, {base.budget} answers; {platform.platform()}, "
          f"{os.cpu_count()} cores")  # fmt: skip
    head = " | ".join(f"acc@{c}" for c in checkpoints)
    print(f"| prior weight | form | person | strategy | {head} | AUC | answers to 90% |")
    print("|---" * (6 + len(checkpoints)) + "|")
    runs = [(None, "-", {})] + [(w, kind, form) for w in weights for kind, form in FORMS]
    for weight, kind, form in runs:
        learner = "parzen" if weight is None else "prior"
        options = {} if weight is None else {"prior": {"prior_weight": weight, **form}}
        suite = make_suite(
            "persona-shift", n_seeds=args.seeds, learners=[learner], learner_options=options
        )
        start = time.perf_counter()
        rows, _ = run_suite(suite, workers=args.workers)
        wall = time.perf_counter() - start
        for rec in summarise(rows, suite):
            accs = " | ".join(_fmt(rec.get(f"accuracy_at_{c}")) for c in checkpoints)
            to = rec.get("answers_to_target")
            reach = f"{'-' if to is None else f'{to:g}'} ({rec['reached']}/{rec['runs']})"
            label = "none (parzen)" if weight is None else f"{weight:g}"
            print(f"| {label} | {kind} | {rec['oracle']} | {rec['strategy']} | {accs} | "
                  f"{_fmt(rec.get('auc'))} | {reach} |", flush=True)  # fmt: skip
        print(f"<!-- {label} {kind}: {wall:.1f} s -->", flush=True)


if __name__ == "__main__":
    main()
