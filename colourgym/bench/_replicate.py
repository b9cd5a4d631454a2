"""The seed paper's protocol in simulation: webcam cards, 614 answers, the K sweep, Table I."""

from __future__ import annotations

import numpy as np

from colourgym.bench._dataset import collect
from colourgym.envs._objects import ObjectSource
from colourgym.learners._knn import PaperKNN
from colourgym.oracle._registry import make_oracle
from colourgym.scene._scenarios import make_scenario
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import spawn_streams

#: What the paper reports, for the side-by-side table.
PAPER_FIGURES = {
    "n_train": 614,
    "n_test": 30,
    "best_k": 2,
    "used_k": 3,
    "validation_accuracy": "over 90 %",
    "test_accuracy": "above 90 %",
}


def replicate_paper(
    *,
    seed: int = 0,
    paints: str = "prototypes",
    regime: str = "indoor",
    oracle: str = "person",
    n_train: int = 614,
    n_test: int = 30,
) -> dict:
    """Run the paper's protocol on the simulated ``webcam`` scenario.

    A person shows ``n_train`` cards to the webcam and names each (the simulated person, with
    slips); the learner stores the mean RGB of the card's pixels with the name, picks K from
    1..10 on a random 3:1 split, makes it odd, and is tested on ``n_test`` more cards.

    Parameters
    ----------
    seed
        Run seed.
    paints
        ``"prototypes"`` (everyday objects, near the nine colours' prototypes, as the paper's
        people showed) or ``"uniform"`` (cards over the whole sRGB cube).
    regime
        The webcam scenario's lamp (``"indoor"``: any).
    oracle
        Who names the cards.
    n_train, n_test
        Instances for training and testing (the paper: 614 and 30).
    """
    if n_train < 8 or n_test < 1:
        raise ColourGymError(f"need n_train >= 8 and n_test >= 1, got {n_train}, {n_test}")
    scenario = make_scenario("webcam", paints=paints, regime=regime)
    person = make_oracle(oracle)
    terms = list(person.vocabulary.terms)
    streams = spawn_streams(seed)
    source = ObjectSource(scenario, "image")
    try:
        X_train, y_train, _, _, _ = collect(source, person, streams, n_train)
        X_test, y_test, truth_test, _, _ = collect(source, person, streams, n_test)
    finally:
        source.close()
    model = PaperKNN(random_state=streams.int_seed("learner")).fit(X_train, y_train)
    pred = model.predict(X_test)
    index = {t: i for i, t in enumerate(terms)}
    confusion = np.zeros((len(terms), len(terms)), dtype=int)
    for actual, predicted in zip(y_test, pred, strict=True):
        confusion[index[actual], index[predicted]] += 1
    best_k = max(model.k_scores_, key=lambda k: (model.k_scores_[k], -k))
    return {
        "parameters": {
            "seed": seed,
            "paints": paints,
            "regime": regime,
            "oracle": oracle,
            "n_train": n_train,
            "n_test": n_test,
        },  # fmt: skip
        "k_sweep": {int(k): float(v) for k, v in model.k_scores_.items()},
        "best_k": int(best_k),
        "used_k": int(model.k_),
        "classes": terms,
        "confusion": confusion.tolist(),
        "test_accuracy": float(np.mean(pred == y_test)),
        "test_accuracy_vs_noise_free_names": float(np.mean(pred == truth_test)),
        "train_class_counts": {t: int(np.sum(y_train == t)) for t in terms},
        "paper": PAPER_FIGURES,
    }


def format_paper_report(report: dict) -> str:
    """The K sweep, the chosen K and a confusion matrix in the layout of the paper's Table I."""
    p = report["parameters"]
    lines = [
        f"The paper's protocol on webcam cards ({p['paints']} paints, {p['regime']} light), "
        f"seed {p['seed']}: {p['n_train']} named instances, {p['n_test']} test instances",
        "",
        "K sweep (validation accuracy on a random quarter):",
        "  " + "  ".join(f"K={k}: {v:.3f}" for k, v in report["k_sweep"].items()),
        f"best K = {report['best_k']}, used K = {report['used_k']} (made odd)",
        "",
        "Confusion matrix (rows: the person's name, columns: the learner's), as Table I:",
    ]
    terms = report["classes"]
    w = max(len(t) for t in terms) + 1
    lines.append(" " * w + "".join(f"{t:>{w}}" for t in terms))
    for t, row in zip(terms, report["confusion"], strict=True):
        lines.append(f"{t:<{w}}" + "".join(f"{v:>{w}}" for v in row))
    lines += [
        "",
        f"test accuracy {report['test_accuracy']:.1%} against the person's answers, "
        f"{report['test_accuracy_vs_noise_free_names']:.1%} against their noise-free names",
        "",
        f"{'':24s}{'paper':>14s}{'simulated':>14s}",
        f"{'instances':24s}{report['paper']['n_train']:>14d}{p['n_train']:>14d}",
        f"{'best K':24s}{report['paper']['best_k']:>14d}{report['best_k']:>14d}",
        f"{'K used':24s}{report['paper']['used_k']:>14d}{report['used_k']:>14d}",
        f"{'test instances':24s}{report['paper']['n_test']:>14d}{p['n_test']:>14d}",
        f"{'test accuracy':24s}{report['paper']['test_accuracy']:>14s}"
        f"{report['test_accuracy']:>14.1%}",
    ]
    return "\n".join(lines)
