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
        "kwargs": {"scenario": "totems", "on_repeat": "error"},
        "max_episode_steps": None,
    },
    "colourgym/ColourPool-v1": {
        "entry_point": "colourgym.envs._colour_pool:ColourPoolEnv",
        "kwargs": {"scenario": "totems"},
        "max_episode_steps": None,
    },
    "colourgym/ScanTheCode-v0": {
        "entry_point": "colourgym.envs._scan_the_code:ScanTheCodeEnv",
        "kwargs": {},
        "max_episode_steps": None,
    },
    "colourgym/Dock-v0": {
        "entry_point": "colourgym.envs._dock:DockEnv",
        "kwargs": {},
        "max_episode_steps": None,
    },
    "colourgym/DetectDeliver-v0": {
        "entry_point": "colourgym.envs._deliver:DetectDeliverEnv",
        "kwargs": {},
        "max_episode_steps": None,
    },
    "colourgym/Totems-v0": {
        "entry_point": "colourgym.envs._totems:TotemsEnv",
        "kwargs": {"scenario": "totems"},
        "max_episode_steps": None,
    },
}

#: The RobotX task environments' ids.
TASK_ENV_IDS = (
    "colourgym/ScanTheCode-v0",
    "colourgym/Dock-v0",
    "colourgym/DetectDeliver-v0",
    "colourgym/Totems-v0",
)

# Public names loaded on first use, and the private module that defines each.
_LAZY = {
    "ScanTheCodeEnv": "_scan_the_code",
    "DockEnv": "_dock",
    "DetectDeliverEnv": "_deliver",
    "TotemsEnv": "_totems",
    "ScanTheCodePolicy": "_task_policies",
    "DockPolicy": "_task_policies",
    "DetectDeliverPolicy": "_task_policies",
    "TotemsPolicy": "_task_policies",
    "LearnerNames": "_task_policies",
    "task_policy": "_task_policies",
    "ObsMode": "_objects",
    "OBS_MODES": "_objects",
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
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"colourgym.envs.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'colourgym.envs' has no attribute {name!r}")


__all__ = [
    "ENV_SPECS",
    "OBS_MODES",
    "ObsMode",
    "TASK_ENV_IDS",
    "ColourPoolEnv",
    "ColourQueryEnv",
    "DetectDeliverEnv",
    "DetectDeliverPolicy",
    "DockEnv",
    "DockPolicy",
    "InvalidAction",
    "LearnerNames",
    "LearnerPolicy",
    "ScanTheCodeEnv",
    "ScanTheCodePolicy",
    "TotemsEnv",
    "TotemsPolicy",
    "register_envs",
    "task_policy",
]
