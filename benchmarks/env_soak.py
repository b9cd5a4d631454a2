"""Long runs of the envs: a random agent and a learner-driven policy, with memory.

    python benchmarks/env_soak.py [--steps 10000] [--obs-mode features|image]
                                  [--env colourgym/ColourQuery-v0 | tasks | all ...]

Prints, for each env and agent, the wall time, steps per second, resets, mean return per
episode, and the peak RSS after the first 1,000 steps and at the end. On ColourQuery-v0 the
learner is a LearnerPolicy that asks for its answers; on the task envs it is the env's
task_policy with a paper-knn fitted on 200 of a person's answers to the task's scenario.
"""

from __future__ import annotations

import argparse
import json
import resource
import time


def _rss_mib() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024


QUERY = "colourgym/ColourQuery-v0"
TASKS = ("colourgym/ScanTheCode-v0", "colourgym/Dock-v0", "colourgym/DetectDeliver-v0",
         "colourgym/Totems-v0")  # fmt: skip


def task_learner(env):
    """A paper-knn fitted on a person's answers to 200 objects of the env's scenario."""
    from colourgym.bench import make_dataset
    from colourgym.envs._objects import ObjectSource
    from colourgym.learners import make_learner
    from colourgym.oracle import make_oracle
    from colourgym.utils._seeding import spawn_streams

    source = ObjectSource(env.unwrapped.scenario, "features")
    data = make_dataset(source, make_oracle("person"), spawn_streams(0), n_pool=200, n_test=2)
    return make_learner("paper-knn", random_state=0).fit(data.X_pool, data.answers_pool)


def soak(agent: str, steps: int, obs_mode: str, env_id: str = QUERY) -> dict:
    import gymnasium as gym

    import colourgym  # noqa: F401
    from colourgym.envs import LearnerPolicy, task_policy
    from colourgym.learners import make_learner

    kwargs = {"episode_length": 1000} if env_id == QUERY else {}
    env = gym.make(env_id, obs_mode=obs_mode, **kwargs)
    obs, _ = env.reset(seed=0)
    env.action_space.seed(0)
    policy = None
    if agent == "learner" and env_id == QUERY:
        policy = LearnerPolicy(make_learner("paper-knn", random_state=0), env.unwrapped.names)
    elif agent == "learner":
        policy = task_policy(env, task_learner(env))
    resets, rss_1000, total = 0, None, 0.0
    start = time.perf_counter()
    for i in range(1, steps + 1):
        action = env.action_space.sample() if policy is None else policy(obs)
        obs, reward, term, trunc, info = env.step(action)
        total += reward
        if term or trunc:
            obs, _ = env.reset()
            resets += 1
            if policy is not None and env_id == QUERY:  # a new person's answers to learn
                policy = LearnerPolicy(make_learner("paper-knn", random_state=0),
                                       env.unwrapped.names)  # fmt: skip
        if i == 1000:
            rss_1000 = _rss_mib()
    wall = time.perf_counter() - start
    env.close()
    return {"env": env_id, "agent": agent, "obs_mode": obs_mode, "steps": steps,
            "wall_s": round(wall, 1), "steps_per_s": round(steps / wall), "resets": resets,
            "mean_return": round(total / max(resets, 1), 3),
            "rss_after_1000_mib": rss_1000, "rss_end_mib": _rss_mib()}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--obs-mode", default="features")
    parser.add_argument(
        "--env", action="append", default=None,
        help="env id, 'tasks' or 'all' (repeatable; default colourgym/ColourQuery-v0)",
    )  # fmt: skip
    args = parser.parse_args()
    groups = {"tasks": TASKS, "all": (QUERY, *TASKS)}
    env_ids = [e for name in (args.env or [QUERY]) for e in groups.get(name, (name,))]
    for env_id in env_ids:
        for agent in ("random", "learner"):
            print(json.dumps(soak(agent, args.steps, args.obs_mode, env_id)), flush=True)


if __name__ == "__main__":
    main()
