"""Query-efficiency metrics of learning curves."""

from __future__ import annotations

import numpy as np


def accuracy_at(n_answers: np.ndarray, accuracy: np.ndarray, budget: int) -> float:
    """Accuracy after ``budget`` answers (``nan`` if the curve stops earlier)."""
    hit = np.flatnonzero(np.asarray(n_answers) == budget)
    return float(np.asarray(accuracy)[hit[0]]) if len(hit) else float("nan")


def answers_to_reach(n_answers: np.ndarray, accuracy: np.ndarray, target: float) -> float:
    """Fewest answers after which accuracy first reaches ``target``; ``nan`` if never.

    A run that never gets there is censored at its budget; report the share that got there.
    """
    acc = np.asarray(accuracy)
    hit = np.flatnonzero(acc >= target)
    return float(np.asarray(n_answers)[hit[0]]) if len(hit) else float("nan")


def normalised_auc(n_answers: np.ndarray, accuracy: np.ndarray) -> float:
    """Area under the learning curve divided by its length: mean accuracy over the budget."""
    return float(np.mean(accuracy)) if len(accuracy) else float("nan")
