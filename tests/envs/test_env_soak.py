"""Long runs: a random agent and a learner-driven policy, with no error and flat memory.

Each run takes ``COLOURGYM_SOAK_STEPS`` steps (3,000 by default, about a minute for all of
them on 2 cores; the scan-the-code ones are a reset a step) in features mode; the long runs
are benchmarks/env_soak.py's (10,000 steps and more, in image mode too). The resident memory
after the first fifth of the steps may grow by at most :data:`GROWTH_MIB` by the end:
keeping one 160x120 frame (56 KiB) or one scene a step would exceed it within 800 steps,
a third of the 2,400 after the first fifth.
"""

import os
import resource

import gymnasium as gym
import pytest

import colourgym  # noqa: F401  (registers the environments)
from colourgym.envs import TASK_ENV_IDS, LearnerPolicy, task_policy
from colourgym.learners import make_learner

STEPS = int(os.environ.get("COLOURGYM_SOAK_STEPS", "3000"))
GROWTH_MIB = 8.0
QUERY = "colourgym/ColourQuery-v0"


def rss_mib() -> float:
    """The process's resident memory now (Linux), or its peak elsewhere."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:  # pragma: no cover - not Linux
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _query_policy(env):
    return LearnerPolicy(make_learner("paper-knn", random_state=0), env.unwrapped.names)


@pytest.mark.slow
@pytest.mark.parametrize("agent", ["random", "learner"])
@pytest.mark.parametrize("env_id", [*TASK_ENV_IDS, QUERY])
def test_soak(env_id, agent, task_learners):
    kwargs = {"episode_length": 200} if env_id == QUERY else {}
    env = gym.make(env_id, obs_mode="features", **kwargs)
    obs, _ = env.reset(seed=0)
    env.action_space.seed(0)
    policy = None
    if agent == "learner":
        policy = _query_policy(env) if env_id == QUERY else task_policy(env, task_learners[env_id])
    warm = STEPS // 5
    episodes, total = 0, 0.0
    for i in range(1, STEPS + 1):
        action = env.action_space.sample() if policy is None else policy(obs)
        obs, reward, term, trunc, _ = env.step(action)
        total += reward
        if term or trunc:
            obs, _ = env.reset()
            episodes += 1
            if env_id == QUERY and policy is not None:  # a new person's answers to learn
                policy = _query_policy(env)
        if i == warm:
            after_warmup = rss_mib()
    env.close()
    assert episodes >= 1 and total == total  # episodes ended; no nan reward
    assert rss_mib() - after_warmup < GROWTH_MIB
