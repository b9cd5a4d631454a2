import gymnasium as gym
import numpy as np
import pytest
from sklearn.neighbors import KNeighborsClassifier

import colourgym  # noqa: F401  (registers the environments)
from colourgym.bench import make_dataset
from colourgym.envs import TASK_ENV_IDS, task_policy
from colourgym.learners import make_learner
from colourgym.oracle import make_oracle
from colourgym.utils import ColourGymError
from colourgym.utils._seeding import spawn_streams

#: Episodes per agent, and the least a learner-driven policy must score on average (random:
#: about 0.3 on ScanTheCode, 13.3 on Dock, 2.5 on DetectDeliver, 0.11 a name on Totems).
EPISODES = 40
LEARNER_AT_LEAST = {
    "colourgym/ScanTheCode-v0": 8.0,
    "colourgym/Dock-v0": 19.0,
    "colourgym/DetectDeliver-v0": 9.0,
    "colourgym/Totems-v0": 0.85,  # a share of the names
}
RANDOM_AT_MOST = {
    "colourgym/ScanTheCode-v0": 1.5,
    "colourgym/Dock-v0": 15.5,
    "colourgym/DetectDeliver-v0": 4.5,
    "colourgym/Totems-v0": 0.25,
}


def score(env, act, episodes, seed):
    """Mean return over ``episodes`` (for Totems: the share of names right)."""
    obs, info = env.reset(seed=seed)
    env.action_space.seed(seed)
    total, right, named, done = 0.0, 0, 0, 0
    while done < episodes:
        obs, reward, term, trunc, info = env.step(act(obs))
        total += reward
        if term or trunc:
            right += info.get("n_right", 0)
            named += info.get("n_objects", 0)
            done += 1
            obs, _ = env.reset()
    return right / named if named else total / episodes


@pytest.mark.slow  # whole episodes; in CI
@pytest.mark.parametrize("env_id", TASK_ENV_IDS)
def test_a_bench_learner_scores_clearly_above_a_random_agent(env_id, task_learners):
    env = gym.make(env_id, obs_mode="features")
    policy = task_policy(env, task_learners[env_id])
    learned = score(env, policy, EPISODES, seed=100)
    random = score(env, lambda obs: env.action_space.sample(), EPISODES, seed=100)
    env.close()
    assert learned >= LEARNER_AT_LEAST[env_id], (learned, random)
    assert random <= RANDOM_AT_MOST[env_id], (learned, random)


def test_scan_the_code_policy_watches_a_whole_run_before_it_reports(task_learners):
    env = gym.make("colourgym/ScanTheCode-v0", obs_mode="features")
    policy = task_policy(env, task_learners["colourgym/ScanTheCode-v0"])
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        lit = [bool(obs["lit"])]
        while (action := policy(obs)) == 0:
            obs, _, _, _, _ = env.step(action)
            lit.append(bool(obs["lit"]))
        # dark, then a lit run of three colours (two frames each at 2 per second), then dark
        assert lit[-8:] == [False] + [True] * 6 + [False]
        _, reward, term, _, info = env.step(action)
        assert term and info["reported"] == env.unwrapped.sequences[action - 1]
    env.close()


def test_scan_the_code_policy_guesses_on_the_last_frame(task_learners):
    env = gym.make("colourgym/ScanTheCode-v0", obs_mode="features", max_frames=4)
    policy = task_policy(env, task_learners["colourgym/ScanTheCode-v0"])
    reports = 0
    for seed in range(8):
        obs, _ = env.reset(seed=seed)
        seen_lit = False
        for _ in range(4):
            seen_lit |= bool(obs["lit"])
            obs, _, term, trunc, _ = env.step(policy(obs))
            if term or trunc:
                break
        # Too few frames for a whole run: it guesses from what it saw, if it saw a colour.
        assert (term, trunc) == (seen_lit, not seen_lit)
        reports += term
    assert reports > 0


def test_a_policy_from_an_id_and_from_index_classes(task_learners):
    env_id = "colourgym/DetectDeliver-v0"
    fitted = task_learners[env_id]
    names = list(fitted.classes_)
    env = gym.make(env_id, obs_mode="features")
    data_policy = task_policy(env_id, fitted)
    obs, _ = env.reset(seed=0)
    # The same learner, fitted on class indices, with the names of the indices.
    from colourgym.envs._objects import ObjectSource

    source = ObjectSource(env.unwrapped.scenario, "features")
    data = make_dataset(source, make_oracle("person"), spawn_streams(0), n_pool=200, n_test=2)
    y = np.array([names.index(a) for a in data.answers_pool])
    indexed = make_learner("paper-knn", random_state=0).fit(data.X_pool, y)
    index_policy = task_policy(env, indexed, names)
    assert index_policy(obs) == data_policy(obs)
    np.testing.assert_allclose(index_policy.reader.proba(obs["mean_rgb"]),
                               data_policy.reader.proba(obs["mean_rgb"]))  # fmt: skip
    with pytest.raises(ColourGymError, match="pass names"):
        task_policy(env, indexed)
    env.close()


def test_policies_refuse_what_they_cannot_use(task_learners):
    env = gym.make("colourgym/Dock-v0", obs_mode="features")
    with pytest.raises(ColourGymError, match="fitted learner"):
        task_policy(env, make_learner("paper-knn"))
    only_grey = KNeighborsClassifier(1).fit([[1.0, 1, 1], [2, 2, 2]], ["grey", "white"])
    with pytest.raises(ColourGymError, match="names none of red, green, blue, yellow"):
        task_policy(env, only_grey)
    env.close()
    query = gym.make("colourgym/ColourQuery-v0", obs_mode="features")
    with pytest.raises(ColourGymError, match="no task policy for ColourQueryEnv"):
        task_policy(query, task_learners["colourgym/Dock-v0"])
    query.close()


def test_totems_policy_reads_the_learners_names_through_the_vocabulary():
    env = gym.make("colourgym/Totems-v0", obs_mode="features")
    # A learner that says "black" (not a paper9 term: paper9 calls it "grey").
    X = np.array([[10.0, 10, 10], [200, 30, 30], [30, 200, 30]])
    fitted = KNeighborsClassifier(1).fit(X, ["black", "red", "green"])
    policy = task_policy(env, fitted)
    obs, _ = env.reset(seed=0)
    obs["mean_rgb"][:3] = X
    obs["visible"][:3] = 1
    names = env.unwrapped.names
    assert [names[i] for i in policy(obs)[:3]] == ["grey", "red", "green"]
    env.close()
