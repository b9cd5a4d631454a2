"""The learner registry."""

from __future__ import annotations

from typing import Any

from sklearn.base import BaseEstimator

from colourgym.learners._baselines import (
    ForestClassifier,
    GaussianNBClassifier,
    LogisticRegressionClassifier,
    NearestCentroidClassifier,
    NeuralNetClassifier,
    RBFSVMClassifier,
)
from colourgym.learners._gaussian import RegularisedQDAClassifier
from colourgym.learners._knn import KNNClassifier, PaperKNNClassifier, PriorKNNClassifier
from colourgym.learners._parzen import ParzenClassifier, PriorParzenClassifier
from colourgym.learners._semi import LabelSpreadingClassifier
from colourgym.learners._spheres import SpheresClassifier
from colourgym.utils._registry import Registry

LEARNERS: Registry[BaseEstimator] = Registry("learner")
LEARNERS.add("paper-knn", PaperKNNClassifier)
LEARNERS.add("spheres", SpheresClassifier)
LEARNERS.add("knn", KNNClassifier)
LEARNERS.add("nearest-centroid", NearestCentroidClassifier)
LEARNERS.add("gnb", GaussianNBClassifier)
LEARNERS.add("qda", RegularisedQDAClassifier)
LEARNERS.add("logreg", LogisticRegressionClassifier)
LEARNERS.add("svm", RBFSVMClassifier)
LEARNERS.add("rf", ForestClassifier)
LEARNERS.add("mlp", NeuralNetClassifier)
LEARNERS.add("parzen", ParzenClassifier)
LEARNERS.add("label-spreading", LabelSpreadingClassifier)
LEARNERS.add("prior", PriorParzenClassifier)
LEARNERS.add("prior-knn", PriorKNNClassifier)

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


class _Clones:
    """A factory of clones of one estimator, its parameters set from the options given."""

    def __init__(self, estimator: BaseEstimator) -> None:
        self.estimator = estimator
        self.accepted_parameters = frozenset(estimator.get_params(deep=False))
        self.__doc__ = f"clones of {type(estimator).__name__}"

    def __call__(self, **params: Any) -> BaseEstimator:
        from sklearn.base import clone

        return clone(self.estimator).set_params(**params)


def register_learner(name: str, entry, *, doc: str | None = None, override: bool = False) -> None:
    """Make a learner of your own available by name, to suites, the bench and ``make_learner``.

    Parameters
    ----------
    name
        Its name (letters, digits and ``-_.``).
    entry
        A scikit-learn classifier class or a function that builds one from keyword options, an
        estimator instance (each learner built is a clone of it, the options set on it), or a
        ``"module:attr"`` string naming a class or function, imported when first built (also
        in the bench's worker processes, which import it themselves).
    doc
        One line for ``colourgym list``.
    override
        Replace a learner of the same name.

    Examples
    --------
    >>> from sklearn.neighbors import KNeighborsClassifier
    >>> register_learner("knn-7", KNeighborsClassifier(n_neighbors=7), override=True)
    >>> make_learner("knn-7").n_neighbors
    7

    A learner whose parameters include ``random_state`` gets each run's seed in the bench.
    Its fits should follow scikit-learn's conventions (``fit(X, y)`` on the answers so far,
    ``predict_proba``, ``classes_``); strategies other than random sampling read
    ``predict_proba``.
    """
    if isinstance(entry, BaseEstimator):
        entry = _Clones(entry)
    LEARNERS.register(name, entry, doc=doc, override=override)


def list_learners() -> list[str]:
    """Names of the registered learners."""
    return LEARNERS.names()
