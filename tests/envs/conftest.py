"""Learners for the task environments, trained as the bench trains them."""

from __future__ import annotations

import pytest


def fit_on_the_bench(env, n_pool: int = 200, seed: int = 0):
    """A paper-knn fitted on a person's answers to a pool of the env's scenario's objects."""
    from colourgym.bench import make_dataset
    from colourgym.envs._objects import ObjectSource
    from colourgym.learners import make_learner
    from colourgym.oracle import make_oracle
    from colourgym.utils._seeding import spawn_streams

    source = ObjectSource(env.unwrapped.scenario, "features")
    data = make_dataset(source, make_oracle("person"), spawn_streams(seed), n_pool=n_pool,
                        n_test=2)  # fmt: skip
    return make_learner("paper-knn", random_state=0).fit(data.X_pool, data.answers_pool)


@pytest.fixture(scope="session")
def task_learners():
    """One learner per task environment id, fitted on its scenario's objects."""
    import gymnasium as gym

    from colourgym.envs import TASK_ENV_IDS

    out = {}
    for env_id in TASK_ENV_IDS:
        env = gym.make(env_id, obs_mode="features")
        out[env_id] = fit_on_the_bench(env)
        env.close()
    return out
