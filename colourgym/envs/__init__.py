"""Envs stage: Gymnasium environments. Importing this registers them (safe to run twice)."""

from __future__ import annotations

import gymnasium as gym

#: Environment ids registered by colourgym, with their entry points and default kwargs.
ENV_SPECS: dict[str, dict] = {
    "colourgym/ColourQuery-v0": {
        "entry_point": "colourgym.envs._colour_query:ColourQueryEnv",
        "kwargs": {"scenario": "totems"},
        "max_episode_steps": None,
    },
    "colourgym/ColourPool-v0": {
        "entry_point": "colourgym.envs._colour_pool:ColourPoolEnv",
        "kwargs": {"scenario": "totems"},
        "max_episode_steps": None,
    },
}


def register_envs() -> None:
    """Register every id of :data:`ENV_SPECS` that is not registered yet."""
    for env_id, spec in ENV_SPECS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=spec["entry_point"],
                kwargs=dict(spec["kwargs"]),
                max_episode_steps=spec["max_episode_steps"],
            )


register_envs()


def __getattr__(name: str):
    # The env class pulls in the renderer and colour maths; load it only when asked for.
    if name in ("ColourQueryEnv", "InvalidAction"):
        from colourgym.envs import _colour_query

        return getattr(_colour_query, name)
    if name == "LearnerPolicy":
        from colourgym.envs._policies import LearnerPolicy

        return LearnerPolicy
    if name == "ColourPoolEnv":
        from colourgym.envs._colour_pool import ColourPoolEnv

        return ColourPoolEnv
    raise AttributeError(f"module 'colourgym.envs' has no attribute {name!r}")


__all__ = [
    "ENV_SPECS",
    "ColourPoolEnv",
    "ColourQueryEnv",
    "InvalidAction",
    "LearnerPolicy",
    "register_envs",
]
