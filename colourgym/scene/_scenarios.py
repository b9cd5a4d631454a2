"""The scenario registry: names users type, mapped to scene samplers."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from colourgym.scene._scene import Scene
from colourgym.scene._totems import TotemsConfig, sample_totems
from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry


@dataclass(frozen=True)
class Scenario:
    """A named, configured scene sampler.

    Attributes
    ----------
    name
        Registry name (``"totems"``).
    config
        The scenario's frozen settings.
    """

    name: str
    config: Any

    def sample(self, rng: np.random.Generator) -> Scene:
        """Draw one scene from the scene stream ``rng``."""
        return _SAMPLERS[self.name](rng, self.config)


_SAMPLERS = {"totems": sample_totems}
_CONFIGS = {"totems": TotemsConfig}

SCENARIOS: Registry[Scenario] = Registry("scenario")


def _factory(name: str, config_cls):
    fields = {f.name for f in dataclasses.fields(config_cls)}

    def make(**options: Any) -> Scenario:
        unknown = sorted(set(options) - fields)
        if unknown:
            raise ColourGymError(
                f"unknown option(s) {', '.join(unknown)} for scenario {name!r}; "
                f"valid options: {', '.join(sorted(fields))}"
            )
        return Scenario(name, config_cls(**options))

    make.__doc__ = (config_cls.__doc__ or "").strip().splitlines()[0]
    return make


SCENARIOS.add(
    "totems",
    _factory("totems", TotemsConfig),
    doc="RobotX totems (white body, coloured cover) on water under sampled daylight.",
)


def make_scenario(name: str, **options: Any) -> Scenario:
    """Build a registered scenario; unknown names and options fail listing the valid ones.

    Parameters
    ----------
    name
        One of :func:`list_scenarios`.
    **options
        Fields of the scenario's config dataclass (e.g. ``n_totems=(3, 4)``).
    """
    return SCENARIOS.make(name, **options)


def list_scenarios() -> list[str]:
    """Names of the registered scenarios."""
    return SCENARIOS.names()
