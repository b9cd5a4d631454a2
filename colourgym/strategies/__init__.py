"""Strategies stage: which object to ask a person about next."""

from colourgym.strategies._base import QueryStrategy, fitted_clone, labelled_mask, margin_scores
from colourgym.strategies._strategies import (
    MarginSampling,
    RandomSampling,
    list_strategies,
    make_strategy,
)

__all__ = [
    "MarginSampling",
    "QueryStrategy",
    "RandomSampling",
    "fitted_clone",
    "labelled_mask",
    "list_strategies",
    "make_strategy",
    "margin_scores",
]
