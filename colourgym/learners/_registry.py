"""The learner registry."""

from __future__ import annotations

from typing import Any

from sklearn.base import BaseEstimator

from colourgym.learners._knn import PaperKNN
from colourgym.learners._spheres import ClassSpheres
from colourgym.utils._registry import Registry

LEARNERS: Registry[BaseEstimator] = Registry("learner")
LEARNERS.add("paper-knn", PaperKNN)
LEARNERS.add("spheres", ClassSpheres)


def make_learner(name: str, **params: Any) -> BaseEstimator:
    """Build a registered learner (a scikit-learn classifier) with hyperparameters ``params``."""
    return LEARNERS.make(name, **params)


def list_learners() -> list[str]:
    """Names of the registered learners."""
    return LEARNERS.names()
