"""Names that changed keep working for one release, each with a warning naming its successor."""

import pickle
import warnings

import gymnasium as gym
import pytest

import colourgym.learners as learners
from colourgym.bench import make_suite
from colourgym.bench._suites import Suite
from colourgym.utils import ColourGymError
from colourgym.utils._deprecation import UNSET

RENAMED_LEARNERS = {
    "PaperKNN": "PaperKNNClassifier",
    "PriorKNN": "PriorKNNClassifier",
    "PriorParzen": "PriorParzenClassifier",
    "RegularisedQDA": "RegularisedQDAClassifier",
    "ClassSpheres": "SpheresClassifier",
    "MLPLearner": "NeuralNetClassifier",
    "RandomForestLearner": "ForestClassifier",
}


@pytest.mark.parametrize("old", sorted(RENAMED_LEARNERS))
def test_an_old_learner_class_name_is_the_new_class_with_a_warning(old):
    new = RENAMED_LEARNERS[old]
    with pytest.warns(DeprecationWarning, match=f"learners.{old} is deprecated: use "
                      f"colourgym.learners.{new}; .* goes in the next release"):  # fmt: skip
        cls = getattr(learners, old)
    assert cls is getattr(learners, new)
    assert old not in learners.__all__ and new in learners.__all__


def test_every_learner_class_ends_in_classifier():
    from sklearn.base import ClassifierMixin

    classes = [getattr(learners, n) for n in learners.__all__]
    estimators = [c for c in classes if isinstance(c, type) and issubclass(c, ClassifierMixin)]
    assert len(estimators) >= 15
    assert [c.__name__ for c in estimators if not c.__name__.endswith("Classifier")] == []


def test_an_unknown_name_is_still_an_attribute_error():
    with pytest.raises(AttributeError, match="has no attribute 'NoSuchLearner'"):
        learners.NoSuchLearner  # noqa: B018


def test_the_pool_size_is_n_pool_and_the_old_name_still_works():
    new = gym.make("colourgym/ColourPool-v1", n_pool=12, n_test=20)
    with pytest.warns(DeprecationWarning, match=r"pool_size=\.\.\.\) is deprecated: use n_pool"):
        old = gym.make("colourgym/ColourPool-v1", pool_size=12, n_test=20)
    assert old.action_space == new.action_space
    a, _ = old.reset(seed=3)
    b, _ = new.reset(seed=3)
    assert (a["features"] == b["features"]).all()
    with pytest.warns(DeprecationWarning, match="ColourPoolEnv.pool_size is deprecated"):
        assert old.unwrapped.pool_size == 12
    with pytest.raises(ColourGymError, match="give n_pool or pool_size"):
        gym.make("colourgym/ColourPool-v1", n_pool=12, pool_size=13)


@pytest.mark.parametrize("env_id", ["colourgym/ColourQuery-v0", "colourgym/Dock-v0",
                                    "colourgym/DetectDeliver-v0", "colourgym/Totems-v0",
                                    "colourgym/ScanTheCode-v0"])  # fmt: skip
def test_an_env_whose_obs_mode_default_changes_says_so_when_it_is_not_given(env_id):
    with pytest.warns(FutureWarning, match="default obs_mode changes from 'image' to "
                      "'features' in the next release; pass obs_mode='image'"):  # fmt: skip
        env = gym.make(env_id)
    assert env.unwrapped.obs_mode == "image"  # today's default, kept for this release
    env.close()
    with warnings.catch_warnings():
        warnings.simplefilter("error", FutureWarning)
        for mode in ("image", "features"):
            env = gym.make(env_id, obs_mode=mode)
            assert env.unwrapped.obs_mode == mode
            env.close()


def test_a_suite_built_without_obs_mode_warns_and_shipped_suites_do_not():
    with pytest.warns(FutureWarning, match="Suite: the default obs_mode changes"):
        suite = Suite(name="mine")
    assert suite.obs_mode == "image"
    with warnings.catch_warnings():
        warnings.simplefilter("error", FutureWarning)
        for name in ("quick", "standard", "day", "shift", "persona-shift"):
            make_suite(name)
        assert Suite(name="mine", obs_mode="features").obs_mode == "features"
    with pytest.raises(ColourGymError, match="obs_mode must be one of 'image', 'features'"):
        Suite(name="mine", obs_mode="pixels")


def test_the_unset_marker_is_one_object_and_pickles_as_itself():
    assert pickle.loads(pickle.dumps(UNSET)) is UNSET
    assert repr(UNSET) == "<unset>"
