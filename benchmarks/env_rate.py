"""Steps per second of ColourQuery-v0 through gymnasium.make, against CartPole-v1.

    python benchmarks/env_rate.py [--steps 5000] [--repeats 10] [--image-steps 500]
                                  [--scenarios all|NAME,...] [--tasks] [--json]

Random actions, episodes of 100 steps. Rates are in CPU time of this process (one core; the
machine is shared): the best and the median of ``--repeats`` runs of ``--steps`` steps, the
features mode and CartPole-v1 taking turns so that both meet the same moments of load from
elsewhere. CartPole-v1 is the named baseline, the cost of Gymnasium's own wrappers around a
trivial env; the image mode is the best of five runs. Then the image mode in a vector env
(AsyncVectorEnv) with 1 and 2 workers, in wall time, for its scaling. ``--tasks`` adds the
features mode of the four task environments (best of 3), whose episodes are a step or a few,
so a step there mostly costs a reset: a new scene.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

#: The task environments ``--tasks`` times.
TASK_ENVS = (
    "colourgym/ScanTheCode-v0",
    "colourgym/Dock-v0",
    "colourgym/DetectDeliver-v0",
    "colourgym/Totems-v0",
)


class _Timed:
    """One env through gymnasium.make, stepped with fixed random actions in timed runs."""

    def __init__(self, env_id: str, steps: int, **kwargs) -> None:
        import gymnasium as gym

        import colourgym  # noqa: F401

        self.env = gym.make(env_id, **kwargs)
        self.env.reset(seed=0)
        self.env.action_space.seed(0)
        self.actions = [self.env.action_space.sample() for _ in range(steps)]
        self.rates: list[float] = []

    def run(self) -> None:
        """One run from a seeded reset: steps per second of CPU time."""
        env = self.env
        env.reset(seed=0)
        start = time.process_time()
        for a in self.actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        self.rates.append(len(self.actions) / (time.process_time() - start))


def _rates(timed: list[_Timed], repeats: int) -> None:
    """Run each env ``repeats`` times, taking turns, so both see the same moments of load."""
    for _ in range(repeats):
        for t in timed:
            t.run()
    for t in timed:
        t.env.close()


def _rate(env_id: str, steps: int, repeats: int = 5, **kwargs) -> float:
    timed = _Timed(env_id, steps, **kwargs)
    _rates([timed], repeats)
    return max(timed.rates)


def _vector_rate(workers: int, steps: int) -> float:
    import gymnasium as gym

    import colourgym  # noqa: F401

    envs = gym.make_vec(
        "colourgym/ColourQuery-v0",
        num_envs=workers,
        vectorization_mode="async",
        obs_mode="image",
        episode_length=100,
        # This process has a GL context open already: forked workers would inherit it.
        vector_kwargs={"context": "spawn"},
    )
    envs.reset(seed=0)
    envs.action_space.seed(0)
    for _ in range(5):  # workers start their renderers
        envs.step(envs.action_space.sample())
    start = time.perf_counter()
    for _ in range(steps):
        envs.step(envs.action_space.sample())
    dt = time.perf_counter() - start
    envs.close()
    return workers * steps / dt


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=5000, help="steps per timed run")
    parser.add_argument("--repeats", type=int, default=10, help="timed runs of each env")
    parser.add_argument(
        "--scenarios", default="",
        help="also the features mode on these scenarios (comma-separated, or 'all'): best of 3",
    )  # fmt: skip
    parser.add_argument(
        "--tasks", action="store_true", help="also the task envs' features mode: best of 3"
    )
    parser.add_argument("--image-steps", type=int, default=500)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    out: dict = {"machine": platform.platform()}
    cartpole = _Timed("CartPole-v1", args.steps)
    features = _Timed(
        "colourgym/ColourQuery-v0", args.steps, obs_mode="features", episode_length=100
    )
    _rates([cartpole, features], args.repeats)
    for key, t in (("cartpole", cartpole), ("features", features)):
        out[f"{key}_steps_per_s"] = round(max(t.rates))
        out[f"{key}_steps_per_s_median"] = round(sorted(t.rates)[len(t.rates) // 2])
    out["ratio_cartpole_to_features"] = round(
        out["cartpole_steps_per_s"] / out["features_steps_per_s"], 1
    )
    names = args.scenarios.split(",") if args.scenarios else []
    if names == ["all"]:
        from colourgym.scene import list_scenarios

        names = list_scenarios()
    for name in names:
        out[f"features_{name}_steps_per_s"] = round(
            _rate("colourgym/ColourQuery-v0", args.steps, repeats=3, scenario=name,
                  obs_mode="features", episode_length=100)
        )  # fmt: skip
    if args.tasks:
        for env_id in TASK_ENVS:
            out[f"features_{env_id.split('/')[1]}_steps_per_s"] = round(
                _rate(env_id, args.steps, repeats=3, obs_mode="features")
            )
    out["image_steps_per_s"] = round(
        _rate("colourgym/ColourQuery-v0", args.image_steps, obs_mode="image", episode_length=100)
    )
    for workers in (1, 2):
        out[f"image_vector_{workers}_workers_steps_per_s_wall"] = round(
            _vector_rate(workers, args.image_steps // workers), 1
        )
    out["image_vector_scaling_2_to_1"] = round(
        out["image_vector_2_workers_steps_per_s_wall"]
        / out["image_vector_1_workers_steps_per_s_wall"],
        2,
    )
    if args.json:
        print(json.dumps(out, indent=2))
        return
    for k, v in out.items():
        print(f"{k}: {v}")


if __name__ == "__main__":
    main()
