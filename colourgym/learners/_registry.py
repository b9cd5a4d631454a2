"""The learner registry."""

from __future__ import annotations

from typing import Any

from sklearn.base import BaseEstimator

from colourgym.learners._baselines import (
    GaussianNBClassifier,
    LogisticRegressionClassifier,
    MLPLearner,
    NearestCentroidClassifier,
    RandomForestLearner,
    RBFSVMClassifier,
)
from colourgym.learners._gaussian import RegularisedQDA
from colourgym.learners._knn import KNNClassifier, PaperKNN, PriorKNN
from colourgym.learners._parzen import ParzenClassifier, PriorParzen
from colourgym.learners._semi import LabelSpreadingClassifier
from colourgym.learners._spheres import ClassSpheres
from colourgym.utils._registry import Registry

LEARNERS: Registry[BaseEstimator] = Registry("learner")
LEARNERS.add("paper-knn", PaperKNN)
LEARNERS.add("spheres", ClassSpheres)
LEARNERS.add("knn", KNNClassifier)
LEARNERS.add("nearest-centroid", NearestCentroidClassifier)
LEARNERS.add("gnb", GaussianNBClassifier)
LEARNERS.add("qda", RegularisedQDA)
LEARNERS.add("logreg", LogisticRegressionClassifier)
LEARNERS.add("svm", RBFSVMClassifier)
LEARNERS.add("rf", RandomForestLearner)
LEARNERS.add("mlp", MLPLearner)
LEARNERS.add("parzen", ParzenClassifier)
LEARNERS.add("label-spreading", LabelSpreadingClassifier)
LEARNERS.add("prior", PriorParzen)
LEARNERS.add("prior-knn", PriorKNN)

#: Learners pre-trained on a prior pool (``prior_X``, ``prior_y``; a suite's ``[suite.prior]``).
PRIOR_LEARNERS = ("prior", "prior-knn")


def make_learner(name: str, **params: Any) -> BaseEstimator:
    """Build a registered learner (a scikit-learn classifier) with hyperparameters ``params``.

    Parameters
    ----------
    name
        A name from :func:`list_learners`.
    **params
        Hyperparameters of that learner; unknown ones are refused.

    Returns
    -------
    sklearn.base.BaseEstimator
        The unfitted learner.
    """
    return LEARNERS.make(name, **params)


def list_learners() -> list[str]:
    """Names of the registered learners."""
    return LEARNERS.names()
