"""The scenario registry: names users type, mapped to scene samplers."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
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

    The built-in scenarios draw their scenes from a fixed number of uniform draws each, in
    batches; a scenario of one's own (:func:`register_scenario`) gives a ``sampler`` that
    draws one :class:`Scene` at a time.

    Attributes
    ----------
    name
        Registry name (``"totems"``).
    config
        The scenario's frozen settings: a built-in scenario's config dataclass (which says
        how its scenes are drawn, whatever the name), or anything a ``sampler`` reads.
    sampler
        ``sampler(rng, config) -> Scene``: one scene from the scene stream ``rng``; for a
        scenario whose config is not a built-in one.
    offered_regimes
        The lighting regimes it offers (``regime`` options the bench may give it); by default
        the daylight regimes outdoors, or the lamps for a built-in indoor config.
    """

    name: str
    config: Any
    sampler: Callable[[np.random.Generator, Any], Scene] | None = None
    offered_regimes: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        if self.sampler is None and type(self.config) not in _KINDS:
            raise ColourGymError(
                f"scenario {self.name!r}: a config of type {type(self.config).__name__} needs a "
                f"sampler(rng, config) -> Scene; the built-in configs are "
                f"{', '.join(c.__name__ for c in _KINDS)}"
            )
        if self.sampler is not None and not callable(self.sampler):
            raise ColourGymError(
                f"scenario {self.name!r}: sampler must be a callable (rng, config) -> Scene, "
                f"got {type(self.sampler).__name__}"
            )
        if self.offered_regimes is not None:
            object.__setattr__(self, "offered_regimes", tuple(self.offered_regimes))

    def sample(self, rng: np.random.Generator) -> Scene:
        """Draw one scene from the scene stream ``rng``."""
        if self.sampler is not None:
            scene = self.sampler(rng, self.config)
            if not isinstance(scene, Scene):
                raise ColourGymError(
                    f"scenario {self.name!r}: its sampler returned {type(scene).__name__}, "
                    "not a colourgym.scene.Scene"
                )
            return scene
        return _KINDS[type(self.config)][0](rng, self.config)

    def sample_batch(self, rng: np.random.Generator, n: int) -> SceneBatch:
        """Draw ``n`` scenes from ``rng`` as a :class:`SceneBatch`: those of ``n`` :meth:`sample` s.

        Vectorised for the built-in scenarios: each scene takes a fixed number of uniform
        draws (:attr:`draws_per_scene`), so all ``n`` rows are drawn at once and made into
        scenes as arrays (:meth:`from_draws`); each :class:`Scene` is built only when asked
        for. A ``sampler``'s scenes are drawn one after another.
        """
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 0:
            raise ColourGymError(f"the number of scenes must be an integer >= 0, got {n!r}")
        if self.sampler is not None:
            return SceneBatch.from_scenes([self.sample(rng) for _ in range(int(n))])
        return self.from_draws(rng.random((int(n), self.draws_per_scene)))

    @property
    def draws_per_scene(self) -> int:
        """Uniform draws each scene takes from its stream (``rng.random``), whatever the config."""
        return self._kind()[1]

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
        return self._kind()[2](u, self.config)

    def _kind(self) -> tuple:
        if self.sampler is not None:
            raise ColourGymError(
                f"scenario {self.name!r} draws its scenes one at a time with its sampler: it "
                "has no uniform draws per scene (use sample or sample_batch)"
            )
        return _KINDS[type(self.config)]

    @property
    def width(self) -> int:
        """Width of the frames its scenes are seen in, pixels."""
        return self._size[0]

    @property
    def height(self) -> int:
        """Height of the frames its scenes are seen in, pixels."""
        return self._size[1]

    @functools.cached_property
    def _size(self) -> tuple[int, int]:
        if self.sampler is None:
            return int(self.config.width), int(self.config.height)
        camera = self.sample(np.random.default_rng(0)).camera  # a scene of its own stream
        return int(camera.width), int(camera.height)

    @property
    def regimes(self) -> tuple[str, ...]:
        """The lighting regimes this scenario offers."""
        if self.offered_regimes is not None:
            return self.offered_regimes
        from colourgym.scene._lighting import LAMPS, REGIMES

        return ("indoor", *LAMPS) if isinstance(self.config, WebcamConfig) else tuple(REGIMES)


def scenario_regimes(name: str) -> tuple[str, ...]:
    """Lighting regimes a scenario offers: lamps indoors, daylight regimes outdoors."""
    from colourgym.scene._lighting import LAMPS, REGIMES

    if name in _BUILT_IN:
        return ("indoor", *LAMPS) if name == "webcam" else tuple(REGIMES)
    return make_scenario(name).regimes


#: Each built-in config's sampler of one scene, uniform draws per scene, and scenes of draws.
_KINDS: dict[type, tuple[Callable, int, Callable]] = {
    WebcamConfig: (sample_webcam, WEBCAM_DRAWS, webcam_from_draws),
    TotemsConfig: (sample_totems, TOTEM_DRAWS, totems_from_draws),
    BuoysConfig: (sample_buoys, BUOY_DRAWS, buoys_from_draws),
    LightBuoyConfig: (sample_light_buoy, LIGHT_BUOY_DRAWS, light_buoy_from_draws),
    DockConfig: (sample_dock, DOCK_DRAWS, dock_from_draws),
    DeliverConfig: (sample_deliver, DELIVER_DRAWS, deliver_from_draws),
}
_CONFIGS = {
    "webcam": WebcamConfig,
    "totems": TotemsConfig,
    "buoys": BuoysConfig,
    "light-buoy": LightBuoyConfig,
    "dock": DockConfig,
    "deliver": DeliverConfig,
}
_BUILT_IN = frozenset(_CONFIGS)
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
    scenario = SCENARIOS.make(name, **options)
    if not isinstance(scenario, Scenario):
        raise ColourGymError(
            f"scenario {name!r} was built as {type(scenario).__name__}, not a "
            "colourgym.scene.Scenario"
        )
    if scenario.name != name:  # a variant of another scenario is known by its own name
        scenario = dataclasses.replace(scenario, name=name)
    return scenario


def register_scenario(name: str, entry, *, doc: str | None = None,
                      override: bool = False) -> None:  # fmt: skip
    """Make a scenario of your own available by name, to suites, the envs and ``make_scenario``.

    Parameters
    ----------
    name
        Its name (letters, digits and ``-_.``).
    entry
        A function that builds a :class:`Scenario` from keyword options (the bench passes
        ``regime`` among them), or a ``"module:attr"`` string naming one, imported when first
        built (also in the bench's worker processes). A variant of a built-in scenario is
        ``functools.partial(make_scenario, "buoys", ...)``; scenes of one's own come from a
        ``Scenario(name, config, sampler=...)``.
    doc
        One line for ``colourgym list``.
    override
        Replace a scenario of the same name.

    Examples
    --------
    >>> from functools import partial
    >>> register_scenario("two-totems", partial(make_scenario, "totems", n_totems=(2, 2)),
    ...                   override=True)
    >>> scenario = make_scenario("two-totems", regime="noon")
    >>> scenario.name, len(scenario.sample(np.random.default_rng(0)).objects)
    ('two-totems', 2)
    """
    SCENARIOS.register(name, entry, doc=doc, override=override)


def list_scenarios() -> list[str]:
    """Names of the registered scenarios."""
    return SCENARIOS.names()
