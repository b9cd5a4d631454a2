"""Every registered learner is a scikit-learn classifier that passes sklearn's checks."""

from sklearn.utils.estimator_checks import parametrize_with_checks

from colourgym.learners import list_learners, make_learner


@parametrize_with_checks([make_learner(name) for name in list_learners()])
def test_sklearn_compatible(estimator, check):
    check(estimator)
