"""The oracle registry."""

from __future__ import annotations

from typing import Any

from colourgym.oracle._person import SimulatedPerson
from colourgym.utils._registry import Registry

ORACLES: Registry[SimulatedPerson] = Registry("oracle")
ORACLES.add("person", SimulatedPerson)


def _noiseless(vocabulary="paper9", *, adaptation_degree=1.0, transform="CAT02", k=12, kernel=6.0):
    """A simulated person who never slips (``lapse = 0``): the known-answer oracle."""
    return SimulatedPerson(
        vocabulary, lapse=0.0, adaptation_degree=adaptation_degree, transform=transform,
        k=k, kernel=kernel,
    )  # fmt: skip


ORACLES.add("noiseless", _noiseless)


def make_oracle(name: str, **options: Any) -> SimulatedPerson:
    """Build a registered oracle; unknown names and options fail listing the valid ones."""
    return ORACLES.make(name, **options)


def list_oracles() -> list[str]:
    """Names of the registered oracles."""
    return ORACLES.names()
