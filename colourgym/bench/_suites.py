"""Benchmark suites: named grids of scenario x learner x strategy x seeds."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from colourgym.learners._registry import LEARNERS
from colourgym.oracle._registry import ORACLES
from colourgym.scene._scenarios import SCENARIOS
from colourgym.strategies._strategies import STRATEGIES, list_strategies
from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry


@dataclass(frozen=True)
class Suite:
    """A grid of runs.

    Attributes
    ----------
    name
        Registry name.
    scenario
        Scenario of every run.
    learners, strategies
        Names crossed with each other and with the seeds.
    n_seeds
        Runs per learner x strategy; seed ``i`` of a suite run is ``base_seed + i``.
    budget
        Answers per run.
    n_pool, n_test
        Objects the learner may ask about, and held-out objects it is scored on.
    oracle
        Who answers.
    checkpoints
        Answer counts reported in the summary table.
    target
        Accuracy whose answers-to-reach is reported.
    obs_mode
        How objects are observed: ``"image"`` (pyrender images, the mean RGB of the named
        part's pixels) or ``"features"`` (the analytic patch sampler, no GL, faster).
    scenario_options, oracle_options
        Options of the scenario (``{"regime": "dusk"}``) and of the oracle.
    """

    name: str
    scenario: str = "totems"
    learners: tuple[str, ...] = ("paper-knn", "spheres")
    strategies: tuple[str, ...] = ("random", "margin")
    n_seeds: int = 5
    budget: int = 40
    n_pool: int = 150
    n_test: int = 200
    oracle: str = "person"
    checkpoints: tuple[int, ...] = (5, 10, 20, 40)
    target: float = 0.9
    obs_mode: str = "image"
    scenario_options: dict = dataclasses.field(default_factory=dict)
    oracle_options: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        SCENARIOS.check_name(self.scenario)
        ORACLES.check_name(self.oracle)
        # Build them once, so that bad options fail here, with the valid ones listed.
        SCENARIOS.make(self.scenario, **self.scenario_options)
        ORACLES.make(self.oracle, **self.oracle_options)
        for name in self.learners:
            LEARNERS.check_name(name)
        pool_strategies = list_strategies("pool")
        for name in self.strategies:
            STRATEGIES.check_name(name)
            if name not in pool_strategies:
                raise ColourGymError(
                    f"strategy {name!r} decides whether to ask about a stream; a suite picks "
                    f"from a pool: use one of {', '.join(pool_strategies)}"
                )
        if "prior" in self.learners:
            raise ColourGymError(
                "learner 'prior' needs simulated pre-training data, which suites do not make yet"
            )
        if self.n_seeds < 1:
            raise ColourGymError(f"n_seeds must be >= 1, got {self.n_seeds}")
        if not (1 <= self.budget <= self.n_pool):
            raise ColourGymError(
                f"budget must be within 1..n_pool ({self.n_pool}), got {self.budget}"
            )
        if self.n_test < 1:
            raise ColourGymError(f"n_test must be >= 1, got {self.n_test}")
        if self.obs_mode not in ("image", "features"):
            raise ColourGymError(f"unknown obs_mode {self.obs_mode!r}; valid: image, features")
        if not (0.0 < self.target <= 1.0):
            raise ColourGymError(f"target must be within (0, 1], got {self.target}")

    def to_dict(self) -> dict[str, Any]:
        """The suite as plain data, for result files."""
        return dataclasses.asdict(self)


SUITES: Registry[Suite] = Registry("suite")
SUITES.add(
    "quick",
    lambda: Suite("quick"),
    doc="Two learners x random and margin x 5 seeds on totems, 40 answers: about a minute.",
)


def make_suite(name: str, **overrides: Any) -> Suite:
    """A registered suite, with fields replaced by ``overrides`` (e.g. ``n_seeds=3``)."""
    suite = SUITES.make(name)
    fields = {f.name for f in dataclasses.fields(Suite)} - {"name"}
    unknown = sorted(set(overrides) - fields)
    if unknown:
        raise ColourGymError(
            f"unknown suite field(s) {', '.join(unknown)}; "
            f"valid fields: {', '.join(sorted(fields))}"
        )
    return dataclasses.replace(suite, **overrides) if overrides else suite


def load_suite(path, **overrides: Any) -> Suite:
    """A suite from a TOML file: a ``[suite]`` table of :class:`Suite` fields.

    Example::

        [suite]
        name = "dusk-knn"
        scenario = "totems"
        learners = ["paper-knn", "knn"]
        strategies = ["random", "margin"]
        n_seeds = 10
        budget = 60
        [suite.scenario_options]
        regime = "dusk"
    """
    import tomllib
    from pathlib import Path

    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise ColourGymError(f"no suite file {str(path)!r}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ColourGymError(f"{path} is not valid TOML: {exc}") from None
    table = data.get("suite")
    if not isinstance(table, dict):
        raise ColourGymError(f"{path} needs a [suite] table of suite fields")
    fields = {f.name for f in dataclasses.fields(Suite)}
    unknown = sorted(set(table) - fields)
    if unknown:
        raise ColourGymError(
            f"unknown suite field(s) {', '.join(unknown)} in {path}; "
            f"valid fields: {', '.join(sorted(fields))}"
        )
    values = {k: tuple(v) if isinstance(v, list) else v for k, v in table.items()}
    values.setdefault("name", path.stem)
    try:
        suite = Suite(**values)
    except TypeError as exc:
        raise ColourGymError(f"bad suite in {path}: {exc}") from None
    return dataclasses.replace(suite, **overrides) if overrides else suite


def list_suites() -> list[str]:
    """Names of the registered suites."""
    return SUITES.names()
