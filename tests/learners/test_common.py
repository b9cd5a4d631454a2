"""Every registered learner is a scikit-learn classifier that passes sklearn's checks."""

from sklearn.utils.estimator_checks import parametrize_with_checks

from colourgym.learners import list_learners, make_learner

# The checks test the estimator API, not the fit's quality at its defaults; as scikit-learn's
# own suite does for MLPClassifier and RandomForestClassifier (`_set_checking_parameters`),
# the two costliest learners run them with a smaller budget. That is ~3/4 of the checks'
# time saved (MLP 105 s, RF 26 s of 165 s, -n 2 on 2 busy cores). check_classifiers_train
# still asks both for accuracy > 0.83 on its blobs, which 100 L-BFGS iterations and five trees
# reach; every learner is also fitted at its defaults by the tests below.
CHECKING_PARAMS = {"mlp": {"max_iter": 100}, "rf": {"n_estimators": 5}}


@parametrize_with_checks(
    [make_learner(name, **CHECKING_PARAMS.get(name, {})) for name in list_learners()]
)
def test_sklearn_compatible(estimator, check):
    check(estimator)


def _data():
    import numpy as np

    rng = np.random.default_rng(0)
    X = rng.uniform(0, 255, (40, 3))
    y = np.array(["red", "green", "blue", "grey"])[np.arange(40) % 4]
    return X, y


def test_every_learner_takes_random_state_as_the_readme_writes_it():
    import numpy as np

    X, y = _data()
    for name in list_learners():
        kwargs = {"prior_X": X, "prior_y": y} if name == "prior" else {}
        a = make_learner(name, random_state=0, **kwargs).fit(X, y)
        b = make_learner(name, random_state=0, **kwargs).fit(X, y)
        assert a.get_params()["random_state"] == 0
        np.testing.assert_array_equal(a.predict_proba(X), b.predict_proba(X), err_msg=name)


def test_learners_that_ignore_their_seed_say_so():
    import numpy as np

    from colourgym.learners import draws_random

    X, y = _data()
    drawing = {name for name in list_learners() if draws_random(make_learner(name))}
    assert drawing == {"paper-knn", "rf", "mlp"}
    for name in set(list_learners()) - drawing - {"prior"}:
        # Their fits do not depend on the seed: two seeds, the same model.
        a = make_learner(name, random_state=0).fit(X, y).predict_proba(X)
        b = make_learner(name, random_state=1).fit(X, y).predict_proba(X)
        np.testing.assert_array_equal(a, b, err_msg=name)
    fits = [make_learner("rf", random_state=s).fit(X, y).predict_proba(X) for s in (0, 1)]
    assert not np.array_equal(*fits)
