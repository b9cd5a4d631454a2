"""Long runs of ColourQuery-v0: a random agent and a learner-driven policy, with memory.

    python benchmarks/env_soak.py [--steps 10000] [--obs-mode features|image]

Prints, for each agent, the wall time, steps per second, resets, and the peak RSS after the
first 1,000 steps and at the end.
"""

from __future__ import annotations

import argparse
import json
import resource
import time


def _rss_mib() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024


def soak(agent: str, steps: int, obs_mode: str) -> dict:
    import gymnasium as gym

    import colourgym  # noqa: F401
    from colourgym.envs import LearnerPolicy
    from colourgym.learners import make_learner

    env = gym.make("colourgym/ColourQuery-v0", obs_mode=obs_mode, episode_length=1000)
    obs, _ = env.reset(seed=0)
    env.action_space.seed(0)
    policy = None
    if agent == "learner":
        policy = LearnerPolicy(make_learner("paper-knn", random_state=0), env.unwrapped.names)
    resets, rss_1000 = 0, None
    start = time.perf_counter()
    for i in range(1, steps + 1):
        action = env.action_space.sample() if policy is None else policy(obs)
        obs, reward, term, trunc, info = env.step(action)
        if term or trunc:
            obs, _ = env.reset()
            resets += 1
            if policy is not None:  # a new episode, a new person's answers to learn
                policy = LearnerPolicy(make_learner("paper-knn", random_state=0),
                                       env.unwrapped.names)  # fmt: skip
        if i == 1000:
            rss_1000 = _rss_mib()
    wall = time.perf_counter() - start
    env.close()
    return {"agent": agent, "obs_mode": obs_mode, "steps": steps, "wall_s": round(wall, 1),
            "steps_per_s": round(steps / wall), "resets": resets,
            "rss_after_1000_mib": rss_1000, "rss_end_mib": _rss_mib()}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=10_000)
    parser.add_argument("--obs-mode", default="features")
    args = parser.parse_args()
    for agent in ("random", "learner"):
        print(json.dumps(soak(agent, args.steps, args.obs_mode)))


if __name__ == "__main__":
    main()
