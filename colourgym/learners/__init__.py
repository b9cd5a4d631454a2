"""Learners stage: scikit-learn classifiers on features of an object's pixels."""

from colourgym.learners._features import mean_rgb
from colourgym.learners._knn import PaperKNN, select_k
from colourgym.learners._registry import list_learners, make_learner
from colourgym.learners._spheres import ClassSpheres

__all__ = ["ClassSpheres", "PaperKNN", "list_learners", "make_learner", "mean_rgb", "select_k"]
