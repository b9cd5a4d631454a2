"""Random and margin sampling, and the strategy registry."""

from __future__ import annotations

from typing import Any

import numpy as np

from colourgym.strategies._base import QueryStrategy, fitted_clone, margin_scores
from colourgym.utils._registry import Registry


class RandomSampling(QueryStrategy):
    """Ask about a uniformly random unlabelled sample: the baseline every strategy must beat."""

    def utilities(self, X, y, learner, candidates):
        """All candidates are equally useful; the random tie-break decides."""
        return np.zeros(len(candidates))


class MarginSampling(QueryStrategy):
    """Ask about the sample whose two most probable classes are closest (Scheffer et al. 2001).

    Before any answer there is no model, and every candidate ties (a random pick).
    """

    def utilities(self, X, y, learner, candidates):
        """One minus the margin between the two most probable classes."""
        model = fitted_clone(learner, X, y)
        if model is None or len(candidates) == 0:
            return np.zeros(len(candidates))
        return margin_scores(model.predict_proba(np.asarray(X)[candidates]))


STRATEGIES: Registry[QueryStrategy] = Registry("strategy")
STRATEGIES.add("random", RandomSampling)
STRATEGIES.add("margin", MarginSampling)


def make_strategy(name: str, **options: Any) -> QueryStrategy:
    """Build a registered query strategy; unknown names and options fail listing valid ones."""
    return STRATEGIES.make(name, **options)


def list_strategies() -> list[str]:
    """Names of the registered strategies."""
    return STRATEGIES.names()
