"""The scenario registry: names users type, mapped to scene samplers."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from colourgym.scene._batch import SceneBatch
from colourgym.scene._robotx import (
    BUOY_DRAWS,
    DELIVER_DRAWS,
    DOCK_DRAWS,
    LIGHT_BUOY_DRAWS,
    BuoysConfig,
    DeliverConfig,
    DockConfig,
    LightBuoyConfig,
    buoys_from_draws,
    deliver_from_draws,
    dock_from_draws,
    light_buoy_from_draws,
    sample_buoys,
    sample_deliver,
    sample_dock,
    sample_light_buoy,
)
from colourgym.scene._scene import Scene
from colourgym.scene._totems import DRAWS as TOTEM_DRAWS
from colourgym.scene._totems import (
    TotemsConfig,
    sample_totems,
    totems_from_draws,
)
from colourgym.scene._webcam import (
    WEBCAM_DRAWS,
    WebcamConfig,
    sample_webcam,
    webcam_from_draws,
)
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

    def sample_batch(self, rng: np.random.Generator, n: int) -> SceneBatch:
        """Draw ``n`` scenes from ``rng`` as a :class:`SceneBatch`: those of ``n`` :meth:`sample` s.

        Vectorised: each scene takes a fixed number of uniform draws
        (:attr:`draws_per_scene`), so all ``n`` rows are drawn at once and made into scenes
        as arrays (:meth:`from_draws`); each :class:`Scene` is built only when asked for.
        """
        return self.from_draws(rng.random((n, self.draws_per_scene)))

    @property
    def draws_per_scene(self) -> int:
        """Uniform draws each scene takes from its stream (``rng.random``), whatever the config."""
        return _FROM_DRAWS[self.name][0]

    def from_draws(self, u: np.ndarray) -> SceneBatch:
        """The scenes of uniform draws ``u``, ``(n, draws_per_scene)``, a row per scene.

        ``sample_batch(rng, n)`` is ``from_draws(rng.random((n, draws_per_scene)))``; rows may
        also come from different streams, one scene each (the task environments' episodes).
        """
        u = np.asarray(u, dtype=float)
        if u.ndim != 2 or u.shape[1] != self.draws_per_scene:
            raise ColourGymError(
                f"{self.name} scenes take {self.draws_per_scene} uniform draws each: u must be "
                f"(n, {self.draws_per_scene}), got shape {u.shape}"
            )
        return _FROM_DRAWS[self.name][1](u, self.config)

    @property
    def regimes(self) -> tuple[str, ...]:
        """The lighting regimes this scenario offers."""
        return scenario_regimes(self.name)


def scenario_regimes(name: str) -> tuple[str, ...]:
    """Lighting regimes a scenario offers: lamps indoors, daylight regimes outdoors."""
    from colourgym.scene._lighting import LAMPS, REGIMES

    return ("indoor", *LAMPS) if name == "webcam" else tuple(REGIMES)


_SAMPLERS = {
    "webcam": sample_webcam,
    "totems": sample_totems,
    "buoys": sample_buoys,
    "light-buoy": sample_light_buoy,
    "dock": sample_dock,
    "deliver": sample_deliver,
}
#: Each scenario's uniform draws per scene, and its scenes made from them.
_FROM_DRAWS = {
    "webcam": (WEBCAM_DRAWS, webcam_from_draws),
    "totems": (TOTEM_DRAWS, totems_from_draws),
    "buoys": (BUOY_DRAWS, buoys_from_draws),
    "light-buoy": (LIGHT_BUOY_DRAWS, light_buoy_from_draws),
    "dock": (DOCK_DRAWS, dock_from_draws),
    "deliver": (DELIVER_DRAWS, deliver_from_draws),
}
_CONFIGS = {
    "webcam": WebcamConfig,
    "totems": TotemsConfig,
    "buoys": BuoysConfig,
    "light-buoy": LightBuoyConfig,
    "dock": DockConfig,
    "deliver": DeliverConfig,
}
_DOCS = {
    "webcam": "The seed paper's setting: a coloured card filling a laptop webcam's view, indoors.",
    "totems": "RobotX totems (white body, coloured cover) on water under sampled daylight.",
    "buoys": "Marker, round and can buoys in the RobotX simulator's colours.",
    "light-buoy": "Scan the code: an LED panel showing three colours, then off.",
    "dock": "Three placards with a red, green, blue or yellow circle, cross, triangle, rectangle.",
    "deliver": "The detect-and-deliver platform: a tower with one colour per face.",
}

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


for _name, _cls in _CONFIGS.items():
    SCENARIOS.add(_name, _factory(_name, _cls), doc=_DOCS[_name])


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
