"""Users' registrations, carried to the bench's worker processes.

A learner, strategy, scenario, person or suite registered in the bench's process
(``register_learner`` and the like) is not registered in a worker process that imports
colourgym afresh: on this machine (joblib's processes), on dask or on Ray. The bench sends
the entries users registered with each unit (:func:`user_plugins`; a ``"module:attr"`` entry
travels as its string and is imported by the worker, a callable as joblib, dask or Ray pickle
it) and the worker registers them before it runs the unit (:func:`install_plugins`).
"""

from __future__ import annotations

from typing import Any


def _registries() -> dict[str, Any]:
    from colourgym.bench._suites import SUITES
    from colourgym.learners._registry import LEARNERS
    from colourgym.oracle._registry import ORACLES
    from colourgym.scene._scenarios import SCENARIOS
    from colourgym.strategies._strategies import STRATEGIES

    return {"learner": LEARNERS, "strategy": STRATEGIES, "scenario": SCENARIOS,
            "oracle": ORACLES, "suite": SUITES}  # fmt: skip


def user_plugins() -> dict[str, dict] | None:
    """What users registered in this process, by registry; ``None`` for nothing."""
    found = {kind: reg.user_entries() for kind, reg in _registries().items()}
    found = {kind: entries for kind, entries in found.items() if entries}
    return found or None


def install_plugins(plugins: dict[str, dict] | None) -> None:
    """Register :func:`user_plugins`' entries here (in a worker), replacing any of the names."""
    if not plugins:
        return
    registries = _registries()
    for kind, entries in plugins.items():
        registries[kind].install(entries)
