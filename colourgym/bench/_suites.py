"""Benchmark suites: grids of scenario x regime x oracle x learner x strategy x seed.

A suite's runs are grouped in *cells*: one scenario lit by one regime, scored on a held-out
set drawn under one test regime (the same regime, unless the suite tests a shift). For each
seed and cell one set of objects is drawn; every oracle names those same objects and every
learner x strategy learns from that oracle's answers, so runs are paired.

Regimes are applied as the scenario option ``regime``. Outdoor scenarios take the daylight
regimes (:data:`colourgym.scene.REGIMES`); ``webcam`` is indoors and takes lamps, so a suite's
``noon`` means its ``window`` lamp (daylight through a window) there and ``dusk`` its ``A``
lamp (incandescent), see :data:`INDOOR_LAMPS`; webcam's own regime names work too.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from typing import Any, NamedTuple

from colourgym.envs._objects import OBS_MODES, ObsMode, check_estimators
from colourgym.learners._pipeline import split_pipeline
from colourgym.learners._registry import LEARNERS, PRIOR_LEARNERS, make_learner
from colourgym.oracle._registry import ORACLES
from colourgym.scene._scenarios import SCENARIOS, make_scenario
from colourgym.strategies._strategies import STRATEGIES, list_strategies
from colourgym.utils._deprecation import UNSET, changing_default
from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry

#: The lamp an indoor scenario (``webcam``) uses for a suite's daylight regime.
INDOOR_LAMPS = {"noon": "window", "dusk": "A", "sunset": "A"}

#: Scenarios that are indoors: their ``regime`` option is a lamp.
INDOOR_SCENARIOS = frozenset({"webcam"})


class Cell(NamedTuple):
    """One scenario lit by one regime, scored under ``test_regime``.

    The regimes are the suite's names (the table's ``regime`` and ``test_regime``); see
    :meth:`Suite.scenario_for` for the scenario options they become.
    """

    scenario: str
    regime: str
    test_regime: str


@dataclass(frozen=True)
class PriorSpec:
    """Simulated pre-training data for the ``prior`` learner.

    For each seed and cell, ``n_pool`` objects are drawn in the cell's scenario and regime from
    a seed stream of their own (never the run's), and named by ``people`` members of a
    population: the frames in turn, member 0 naming the first frame's objects, member 1 the
    next, and so on. The ``prior`` learner starts from those answers and adapts to the run's
    person.

    Attributes
    ----------
    oracle
        Who names the prior pool: ``population`` (each member an ``oracle`` of that name with
        ``member=i``) or another oracle (``people`` must then be 1).
    options
        Options of that oracle (``{"seed": 0, "cvd_rate": 0.04}``); ``member`` and ``size``
        are set by ``people``.
    n_pool
        Objects in the prior pool.
    people
        Members of the population who name it.
    regimes
        Lighting regimes the prior pool is shared over (pre-training across the day:
        ``["noon", "golden-hour", ...]``, or ``["day"]`` for every regime of
        :data:`~colourgym.scene.DAY_REGIMES`), each share drawn from a stream of its own;
        empty for the cell's own regime.
    """

    oracle: str = "population"
    options: dict = dataclasses.field(default_factory=dict)
    n_pool: int = 300
    people: int = 20
    regimes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.oracle, str):
            raise ColourGymError(f"prior oracle must be a name, got {self.oracle!r}")
        ORACLES.check_name(self.oracle)
        if not isinstance(self.options, dict):
            raise ColourGymError("prior options must be a table of oracle options")
        check_int("prior n_pool", self.n_pool, 1, MAX_OBJECTS)
        check_int("prior people", self.people, 1, MAX_PEOPLE)
        if self.oracle != "population" and self.people != 1:
            raise ColourGymError(
                f"a prior named by {self.oracle!r} has one person: set people = 1, or use "
                "oracle = 'population'"
            )
        taken = sorted({"member", "size"} & set(self.options))
        if self.oracle == "population" and taken:
            raise ColourGymError(f"prior options {', '.join(taken)} are set by people; remove them")
        for oracle in self.oracles():
            oracle_check(self.oracle, oracle)
        regimes = _names(self.regimes, "prior regimes")
        if regimes == ("day",):
            from colourgym.scene._lighting import DAY_REGIMES

            regimes = tuple(DAY_REGIMES)
        if len(regimes) > self.n_pool:
            raise ColourGymError(
                f"a prior of {self.n_pool} objects cannot be shared over {len(regimes)} regimes"
            )
        object.__setattr__(self, "regimes", regimes)

    def oracles(self) -> list[dict]:
        """Options of each person who names the prior pool, in turn."""
        if self.oracle != "population":
            return [dict(self.options)]
        return [{**self.options, "member": i, "size": self.people} for i in range(self.people)]


#: Most objects in a pool, a held-out set or a prior pool; most seeds; most prior people.
MAX_OBJECTS = 100_000
MAX_SEEDS = 1_000_000
MAX_PEOPLE = 10_000

#: Bytes a result row takes in memory and in the journal, about; and an object of a unit.
ROW_BYTES = 1_500
OBJECT_BYTES = 2_000


def _memory_bytes() -> int:
    """Memory of this machine, bytes (a large number where it cannot be read)."""
    import os

    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not on Linux
        return 1 << 40


def _gib(n: float) -> str:
    return f"{n / 2**30:,.1f} GiB"


def _fail(what: str, value, valid: str) -> None:
    raise ColourGymError(f"{what} must be {valid}, got {value!r}")


def check_int(what: str, value, lo: int, hi: int) -> int:
    """``value`` if an integer (not a bool, not a float) within ``lo..hi``; else one line."""
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        _fail(what, value, f"an integer within {lo}-{hi:,}")
    return value


#: Answer counts a suite reports unless told (those within its budget).
DEFAULT_CHECKPOINTS = (5, 10, 20, 40)

#: Points a learner is fitted on once, to check its options: three colours, three each.
_CHECK_X = (
    (250, 10, 10), (10, 250, 10), (10, 10, 250), (240, 20, 30), (20, 240, 30), (30, 20, 240),
    (200, 40, 40), (40, 200, 40), (40, 40, 200),
)  # fmt: skip
_CHECK_Y = ("red", "green", "blue") * 3


def learner_check(name: str, options: dict) -> None:
    """Build learner ``name`` and fit it once on a few points, so bad options fail here."""
    import numpy as np

    X, y = np.array(_CHECK_X, dtype=float), np.array(_CHECK_Y)
    extra = {"prior_X": X, "prior_y": y} if name in PRIOR_LEARNERS else {}
    learner = make_learner(name, **options, **extra)
    if not options:
        return  # the defaults are known to fit
    import warnings

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            learner.fit(X, y).predict(X)
    except Exception as exc:  # what a learner refuses, whatever it raises
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ColourGymError(
            f"learner_options.{name} {options!r}: the learner refuses them ({first})"
        ) from None


def oracle_check(name: str, options: dict) -> None:
    """Build oracle ``name`` once, so that bad options fail listing the valid ones."""
    try:
        oracle = ORACLES.make(name, **options)
    except ColourGymError:
        raise
    except Exception as exc:  # a wrong type deep inside, found here rather than in a run
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ColourGymError(f"oracle {name!r} refuses options {options!r} ({first})") from None
    from colourgym.oracle._person import ScreenPerson, SimulatedPerson

    if not isinstance(oracle, SimulatedPerson) or isinstance(oracle, ScreenPerson):
        raise ColourGymError(
            f"oracle {name!r} cannot answer a suite: suites need a simulated person who looks "
            "at the scene (person, noiseless, perfect, population, protan, deutan, tritan, "
            "fitted:PATH)"
        )


def _names(value, what: str) -> tuple[str, ...]:
    if isinstance(value, str):
        return (value,)
    try:
        names = tuple(value)
    except TypeError:
        raise ColourGymError(f"{what} must be a list of names, got {value!r}") from None
    if not all(isinstance(n, str) for n in names):
        raise ColourGymError(f"{what} must be a list of names, got {value!r}")
    return names


@dataclass(frozen=True)
class Suite:
    """A grid of runs.

    Attributes
    ----------
    name
        Registry name.
    scenarios
        Scenarios crossed with the regimes.
    regimes
        Lighting regimes every scenario is learned in (see the module's docstring for indoor
        scenarios); empty for each scenario's default regime.
    test_regimes
        Regimes the held-out sets are drawn under, crossed with ``regimes``: learn in one
        regime, be scored in another. Empty to score in the regime learned in.
    oracles
        Who answers; each names the same objects.
    learners, strategies
        Names crossed with each other, the cells, the oracles and the seeds. A learner may
        name its feature pipeline after ``@`` (:func:`~colourgym.learners.split_pipeline`):
        ``"knn@grey-world+lab"`` is k-NN on CIELAB of each object's colour with its frame's
        light, estimated by grey world, divided out, and ``"prior@grey-world+lab+light"``
        the prior learner on that with the light's own colour beside it; plain ``"knn"``
        sees mean sRGB.
    n_seeds
        Runs per combination; seed ``i`` of a suite run is ``base_seed + i``.
    budget
        Answers per run.
    n_pool, n_test
        Objects the learner may ask about, and held-out objects it is scored on.
    checkpoints
        Answer counts reported in the summary table.
    target
        Accuracy whose answers-to-reach is reported.
    obs_mode
        How objects are observed: ``"image"`` (pyrender images, the mean RGB of the named
        part's pixels) or ``"features"`` (the analytic patch sampler, no GL, faster). Unset,
        ``"image"`` with a :class:`FutureWarning`: ``"features"`` from the next release, the
        default everywhere else; every shipped suite names its own.
    scenario_options, oracle_options, learner_options
        Options per name: ``{"webcam": {"paints": "prototypes"}}``,
        ``{"deutan": {"severity": 0.6}}``, ``{"rf": {"n_estimators": 20}}``. A scenario's
        ``regime`` comes from ``regimes``, not from here.
    prior
        Simulated pre-training data for the ``prior`` learner, or ``None``.
    camera
        Options of the camera every object is seen through (:class:`colourgym.optics.
        CameraModel`): ``{"white_balance": "grey-world", "exposure_mode": "average"}``;
        empty for the default camera (its fixed 5500 K daylight preset, the frame metered
        at sea, the light in a room).
    """

    name: str
    scenarios: tuple[str, ...] = ("totems",)
    regimes: tuple[str, ...] = ()
    test_regimes: tuple[str, ...] = ()
    oracles: tuple[str, ...] = ("person",)
    learners: tuple[str, ...] = ("paper-knn", "spheres")
    strategies: tuple[str, ...] = ("random", "margin")
    n_seeds: int = 5
    budget: int = 40
    n_pool: int = 150
    n_test: int = 200
    checkpoints: tuple[int, ...] = DEFAULT_CHECKPOINTS
    target: float = 0.9
    obs_mode: ObsMode = UNSET
    scenario_options: dict = dataclasses.field(default_factory=dict)
    oracle_options: dict = dataclasses.field(default_factory=dict)
    learner_options: dict = dataclasses.field(default_factory=dict)
    prior: PriorSpec | None = None
    camera: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            _fail("name", self.name, "a non-empty string")
        if any(c in self.name for c in "\n\r\x00"):
            _fail("name", self.name, "one line of text")
        for name in ("scenarios", "regimes", "test_regimes", "oracles", "learners",
                     "strategies"):  # fmt: skip
            object.__setattr__(self, name, _names(getattr(self, name), name))
        check_int("n_seeds", self.n_seeds, 1, MAX_SEEDS)
        check_int("n_pool", self.n_pool, 1, MAX_OBJECTS)
        check_int("n_test", self.n_test, 1, MAX_OBJECTS)
        check_int("budget", self.budget, 1, self.n_pool)
        if isinstance(self.checkpoints, str | bytes | dict) or not hasattr(
            self.checkpoints, "__iter__"
        ):
            _fail(
                "checkpoints", self.checkpoints, f"a list of answer counts within 1-{self.budget}"
            )
        checkpoints = tuple(self.checkpoints)
        if checkpoints == DEFAULT_CHECKPOINTS:  # the default: those the budget reaches
            checkpoints = tuple(c for c in checkpoints if c <= self.budget) or (self.budget,)
        for c in checkpoints:
            if isinstance(c, bool) or not isinstance(c, int) or not 1 <= c <= self.budget:
                raise ColourGymError(
                    f"checkpoints must be integers within 1-{self.budget} (the budget), "
                    f"got {c!r} in {list(checkpoints)!r}"
                )
        object.__setattr__(self, "checkpoints", checkpoints)
        if not isinstance(self.target, int | float) or isinstance(self.target, bool):
            _fail("target", self.target, "a number within (0, 1]")
        object.__setattr__(self, "obs_mode", changing_default(
            "Suite", "obs_mode", self.obs_mode, "image", "features"))  # fmt: skip
        if self.obs_mode not in OBS_MODES:
            _fail("obs_mode", self.obs_mode, f"one of {', '.join(map(repr, OBS_MODES))}")
        if isinstance(self.prior, dict):
            object.__setattr__(self, "prior", _prior(self.prior))
        if self.prior is not None and not isinstance(self.prior, PriorSpec):
            _fail("prior", self.prior, "a table: oracle, options, n_pool, people")
        for field in ("scenarios", "oracles", "learners", "strategies"):
            if not getattr(self, field):
                raise ColourGymError(f"a suite needs at least one of {field}")
            if len(set(getattr(self, field))) != len(getattr(self, field)):
                raise ColourGymError(f"{field} repeats a name: {', '.join(getattr(self, field))}")
        for name in self.scenarios:
            SCENARIOS.check_name(name)
        self.camera_model()  # bad camera options fail here, naming the valid ones
        self._check_options("scenario_options", self.scenarios)
        self._check_options("oracle_options", self.oracles)
        self._check_options("learner_options", self.learners + self.base_learners)
        # Build each once, so that bad options fail here, with the valid ones listed.
        for cell in self.cells():
            for regime in {cell.regime, cell.test_regime}:
                make_scenario(cell.scenario, **self.scenario_for(cell.scenario, regime))
        for name in self.oracles:
            ORACLES.check_name(name)
            oracle_check(name, self.oracle_options.get(name, {}))
        for entry in self.learners:
            name, pipeline = split_pipeline(entry)
            LEARNERS.check_name(name)
            if pipeline.constancy is not None and self.obs_mode == "features":
                check_estimators((pipeline.constancy,), "features")
            options = self.learner_params(entry)
            if "random_state" in options:
                raise ColourGymError(
                    f"learner_options.{name}.random_state: each run seeds its learner from "
                    "its own seed; remove it"
                )
            if name in PRIOR_LEARNERS and {"prior_X", "prior_y"} & set(options):
                raise ColourGymError(f"the {name} learner's data come from [suite.prior]")
            learner_check(name, options)
        pool_strategies = list_strategies("pool")
        for name in self.strategies:
            STRATEGIES.check_name(name)
            if name not in pool_strategies:
                raise ColourGymError(
                    f"strategy {name!r} decides whether to ask about a stream; a suite picks "
                    f"from a pool: use one of {', '.join(pool_strategies)}"
                )
        pre_trained = [n for n in self.base_learners if n in PRIOR_LEARNERS]
        if pre_trained and self.prior is None:
            raise ColourGymError(
                f"learner {pre_trained[0]!r} needs simulated pre-training data: give the suite "
                "a prior ([suite.prior] in a suite file: oracle, options, n_pool, people)"
            )
        if self.obs_mode not in ("image", "features"):
            raise ColourGymError(f"unknown obs_mode {self.obs_mode!r}; valid: image, features")
        if not (0.0 < self.target <= 1.0):
            raise ColourGymError(f"target must be within (0, 1], got {self.target}")
        self._check_size()

    def _check_size(self) -> None:
        """Refuse a suite whose results, or one unit's objects, cannot fit in memory."""
        memory = _memory_bytes()
        rows = self.n_runs * self.budget
        need = rows * ROW_BYTES
        if need > memory:
            raise ColourGymError(
                f"the suite's {rows:,} result rows ({self.n_runs:,} runs x {self.budget} "
                f"answers) would need about {_gib(need)} of memory, and this machine has "
                f"{_gib(memory)}: fewer seeds, names or answers"
            )
        objects = len(self.oracles) * (self.n_pool + self.n_test)
        if self.prior is not None:
            objects += self.prior.n_pool
        need = objects * OBJECT_BYTES
        if need > memory:
            raise ColourGymError(
                f"one unit's {objects:,} objects (n_pool {self.n_pool:,} + n_test "
                f"{self.n_test:,} per oracle) would need about {_gib(need)} of memory, and "
                f"this machine has {_gib(memory)}: smaller n_pool and n_test"
            )

    def _check_options(self, field: str, names: tuple[str, ...]) -> None:
        table = getattr(self, field)
        if not isinstance(table, dict) or not all(isinstance(v, dict) for v in table.values()):
            raise ColourGymError(
                f"{field} is a table per name ({{'{names[0]}': {{...}}}}; in a suite file "
                f"[suite.{field}.{names[0]}])"
            )
        unknown = sorted(set(table) - set(names))
        if unknown:
            raise ColourGymError(
                f"{field} for {', '.join(unknown)}, which the suite does not run; "
                f"its {field.split('_')[0]}s: {', '.join(names)}"
            )
        if field == "scenario_options":
            for name, options in table.items():
                if "regime" in options:
                    raise ColourGymError(
                        f"scenario_options.{name}.regime: a suite's regimes are its regimes "
                        "field (regimes = ['dusk'])"
                    )

    @property
    def scenario(self) -> str:
        """The scenarios, comma-separated, for titles."""
        return ", ".join(self.scenarios)

    @property
    def oracle(self) -> str:
        """The oracles, comma-separated, for titles."""
        return ", ".join(self.oracles)

    def regimes_of(self, scenario: str) -> tuple[str, ...]:
        """The regimes ``scenario`` is learned in: the suite's, or the scenario's default."""
        if self.regimes:
            return self.regimes
        config = make_scenario(scenario, **self.scenario_options.get(scenario, {})).config
        return (config.regime,)

    def cells(self) -> list[Cell]:
        """Every scenario x regime x test regime, in the order results are reported."""
        return [
            Cell(scenario, regime, test)
            for scenario in self.scenarios
            for regime in self.regimes_of(scenario)
            for test in (self.test_regimes or (regime,))
        ]

    def camera_model(self):
        """The :class:`colourgym.optics.CameraModel` of :attr:`camera`."""
        from colourgym.optics._camera import CameraModel

        valid = {f.name for f in dataclasses.fields(CameraModel)}
        unknown = sorted(set(self.camera) - valid)
        if unknown:
            raise ColourGymError(
                f"unknown camera option(s) {', '.join(unknown)}; valid: {', '.join(sorted(valid))}"
            )
        return CameraModel(**self.camera)

    def scenario_for(self, scenario: str, regime: str) -> dict:
        """Options that build ``scenario`` lit by the suite's ``regime``."""
        options = dict(self.scenario_options.get(scenario, {}))
        if scenario in INDOOR_SCENARIOS:
            options["regime"] = INDOOR_LAMPS.get(regime, regime)
        else:
            options["regime"] = regime
        return options

    @property
    def base_learners(self) -> tuple[str, ...]:
        """The registered learners of :attr:`learners`, each once (``knn@lab`` is ``knn``)."""
        return tuple(dict.fromkeys(split_pipeline(e)[0] for e in self.learners))

    @property
    def estimators(self) -> tuple[str, ...]:
        """The illuminant estimators the learners' feature pipelines divide out, each once."""
        out = (split_pipeline(e)[1].constancy for e in self.learners)
        return tuple(dict.fromkeys(m for m in out if m is not None))

    def learner_params(self, entry: str) -> dict:
        """The options of a :attr:`learners` entry: its registered learner's, then its own."""
        name = split_pipeline(entry)[0]
        options = dict(self.learner_options.get(name, {}))
        if entry != name:
            options.update(self.learner_options.get(entry, {}))
        return options

    @property
    def runs_per_unit(self) -> int:
        """Runs of one seed in one cell: oracles x learners x strategies."""
        return len(self.oracles) * len(self.learners) * len(self.strategies)

    @property
    def n_runs(self) -> int:
        """Runs in the whole suite."""
        return self.n_seeds * len(self.cells()) * self.runs_per_unit

    def to_dict(self) -> dict[str, Any]:
        """The suite as plain data, for result files."""
        return dataclasses.asdict(self)


def _prior(table) -> PriorSpec:
    if not isinstance(table, dict):
        raise ColourGymError("prior must be a table: oracle, options, n_pool, people")
    fields = {f.name for f in dataclasses.fields(PriorSpec)}
    unknown = sorted(set(table) - fields)
    if unknown:
        raise ColourGymError(
            f"unknown prior field(s) {', '.join(unknown)}; "
            f"valid fields: {', '.join(sorted(fields))}"
        )
    return PriorSpec(**table)


#: Fields of the first suite files (one scenario, one oracle), read as the grid's fields.
LEGACY_FIELDS = ("scenario", "oracle")


def _upgrade(values: dict) -> dict:
    """Read the single-scenario fields (``scenario``, ``oracle``, flat options) as a grid's.

    ``scenario = "totems"`` is ``scenarios = ["totems"]``; a flat ``scenario_options`` table is
    that scenario's options, its ``regime`` the suite's ``regimes``; likewise for the oracle.
    """
    values = dict(values)
    for old, new in (("scenario", "scenarios"), ("oracle", "oracles")):
        if old in values:
            if new in values:
                raise ColourGymError(f"give {new} or {old}, not both")
            values[new] = (values.pop(old),)
    scenarios = _names(values.get("scenarios", Suite.scenarios), "scenarios")
    oracles = _names(values.get("oracles", Suite.oracles), "oracles")
    opts = values.get("scenario_options")
    if isinstance(opts, dict) and opts and not all(isinstance(v, dict) for v in opts.values()):
        if len(scenarios) != 1:
            raise ColourGymError(
                "scenario_options is a table per scenario: [suite.scenario_options.NAME]"
            )
        opts = dict(opts)
        if "regime" in opts:
            if values.get("regimes"):
                raise ColourGymError("give regimes or scenario_options.regime, not both")
            values["regimes"] = (opts.pop("regime"),)
        values["scenario_options"] = {scenarios[0]: opts} if opts else {}
    opts = values.get("oracle_options")
    if isinstance(opts, dict) and opts and not all(isinstance(v, dict) for v in opts.values()):
        if len(oracles) != 1:
            raise ColourGymError(
                "oracle_options is a table per oracle: [suite.oracle_options.NAME]"
            )
        values["oracle_options"] = {oracles[0]: dict(opts)}
    return values


def _fields() -> set[str]:
    return {f.name for f in dataclasses.fields(Suite)}


def _build(values: dict, where: str = "") -> Suite:
    fields = _fields() | set(LEGACY_FIELDS)
    unknown = sorted(set(values) - fields)
    if unknown:
        raise ColourGymError(
            f"unknown suite field(s) {', '.join(unknown)}{where}; "
            f"valid fields: {', '.join(sorted(_fields()))}"
        )
    values = _upgrade(_tuples(values))
    try:
        return Suite(**values)
    except TypeError as exc:
        raise ColourGymError(f"bad suite{where}: {exc}") from None


def _replace(suite: Suite, overrides: dict, where: str = "") -> Suite:
    if not overrides:
        return suite
    if "name" in overrides and not where:
        raise ColourGymError("a registered suite keeps its name; copy it to a suite file")
    data = {f.name: getattr(suite, f.name) for f in dataclasses.fields(Suite)}
    for old, new in (("scenario", "scenarios"), ("oracle", "oracles")):
        if old in overrides:
            data.pop(new)
    merged = _upgrade({**data, **_tuples(overrides)})
    # A new budget keeps the checkpoints it reaches (or only itself), as --budget does.
    budget = merged.get("budget")
    if "checkpoints" not in overrides and isinstance(budget, int) and not isinstance(budget, bool):
        kept = tuple(c for c in data["checkpoints"] if c <= budget)
        merged["checkpoints"] = kept or (budget,)
    # Options of names the suite no longer runs would be refused; keep those that still apply.
    for options, names in (("scenario_options", "scenarios"), ("oracle_options", "oracles"),
                           ("learner_options", "learners")):  # fmt: skip
        if options not in overrides and isinstance(merged.get(options), dict):
            keep = set(_names(merged[names], names))
            if names == "learners":  # a learner's options apply to it on every pipeline
                keep |= {entry.partition("@")[0] for entry in keep}
            merged[options] = {k: v for k, v in merged[options].items() if k in keep}
    return _build(merged, where)


def _tuples(values: dict) -> dict:
    return {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}


SUITES: Registry[Suite] = Registry("suite")


def _builtin(name: str) -> Suite:
    from importlib.resources import files

    return load_suite(files("colourgym.bench").joinpath("suites", f"{name}.toml"))


for _name, _doc in {
    "quick": "Two learners x random and margin x 5 seeds on totems, 40 answers: the README's.",
    "standard": "Every learner x random and margin x 30 seeds on totems, dock, light-buoy and "
    "webcam at noon and dusk, for a person and a colour-blind one (features mode).",
    "shift": "Learn at noon, be scored under each lighting regime (fixed 5500 K white balance).",
    "shift-awb": "The shift suite through a camera with grey-world white balance and average "
    "metering.",
    "persona-shift": "Pre-train on a population's answers, adapt to one person (or a "
    "colour-blind one); the same learners without the prior beside them.",
    "day": "Every daylight regime on totems, buoys and the dock: pipelines from scratch and "
    "pre-trained across the day, through the fixed 5500 K camera.",
    "day-metering": "The day suite through a camera that meters and white-balances on its frame.",
    "day-sun": "The day suite's scenes and regimes, pre-trained k-NN with the sun's position "
    "as a feature (lab+sun) against the day suite's best on 3,600 pre-training objects.",
    "day-sun-metering": "The day-sun suite through a camera that meters and white-balances on "
    "its frame.",
}.items():
    SUITES.add(_name, (lambda n=_name: _builtin(n)), doc=_doc)


class _Registered:
    """A suite registered as a :class:`Suite`, a TOML file or a function; built with its name."""

    def __init__(self, name: str, entry) -> None:
        self.name, self.entry = name, entry
        self.__doc__ = f"the suite {name!r}"

    def __call__(self) -> Suite:
        from colourgym.utils._registry import _EntryPoint

        entry = self.entry
        if isinstance(entry, _EntryPoint):
            entry = entry.resolve(callable_only=False)
        if isinstance(entry, Suite):
            suite = entry
        elif isinstance(entry, str | os.PathLike):  # a TOML file ("module:attr" is resolved above)
            suite = load_suite(entry)
        else:
            suite = entry() if callable(entry) else entry
            if not isinstance(suite, Suite):
                raise ColourGymError(
                    f"suite {self.name!r}: its entry gave a {type(suite).__name__}, not a Suite"
                )
        return suite if suite.name == self.name else dataclasses.replace(suite, name=self.name)


def register_suite(name: str, entry, *, doc: str | None = None, override: bool = False) -> None:
    """Make a suite of your own available by name, to ``make_suite`` and ``colourgym bench``.

    Parameters
    ----------
    name
        Its name (letters, digits and ``-_.``); the suite built carries it.
    entry
        A :class:`Suite`, the path of a suite's TOML file (read when the suite is built), a
        function that returns a :class:`Suite`, or a ``"module:attr"`` string naming one.
    doc
        One line for ``colourgym list``.
    override
        Replace a suite of the same name.

    Examples
    --------
    >>> register_suite("quick-3", make_suite("quick", n_seeds=3), override=True)
    >>> make_suite("quick-3").n_seeds
    3
    """
    from colourgym.utils._registry import _EntryPoint

    if isinstance(entry, str) and ":" in entry:
        entry = _EntryPoint(entry)  # checked now, imported when the suite is built
        entry_doc = f"from {entry.entry}"
    else:
        entry_doc = None
    if not isinstance(entry, Suite | str | os.PathLike) and not callable(entry):
        raise ColourGymError(
            "a suite entry is a Suite, a TOML file's path, a function returning a Suite or a "
            f"'module:attr' string, got {type(entry).__name__}"
        )
    SUITES.register(name, _Registered(name, entry), doc=doc or entry_doc, override=override)


def make_suite(name: str, /, **overrides: Any) -> Suite:
    """A registered suite, with fields replaced by ``overrides`` (e.g. ``n_seeds=3``)."""
    return _replace(SUITES.make(name), overrides)


def load_suite(path, /, **overrides: Any) -> Suite:
    """A suite from a TOML file: a ``[suite]`` table of :class:`Suite` fields.

    Example::

        [suite]
        name = "dusk-knn"
        scenarios = ["totems", "dock"]
        regimes = ["dusk"]
        oracles = ["person", "deutan"]
        learners = ["paper-knn", "knn"]
        strategies = ["random", "margin"]
        n_seeds = 10
        budget = 60
        [suite.learner_options.knn]
        n_neighbors = 3

    The first suite files' single ``scenario`` and ``oracle`` (with flat
    ``scenario_options`` holding the regime) are read as one-element grids.
    """
    import tomllib
    from pathlib import Path

    path = Path(str(path))
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ColourGymError(f"no suite file {str(path)!r}") from None
    except IsADirectoryError:
        raise ColourGymError(f"suite file {str(path)!r} is a folder; give a TOML file") from None
    except UnicodeDecodeError:
        raise ColourGymError(f"{path} is not UTF-8 text; a suite file is TOML") from None
    except OSError as exc:
        raise ColourGymError(f"cannot read suite file {str(path)!r}: {exc.strerror}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ColourGymError(f"{path} is not valid TOML: {exc}") from None
    table = data.get("suite")
    if not isinstance(table, dict):
        raise ColourGymError(f"{path} needs a [suite] table of suite fields")
    table = dict(table)
    table.setdefault("name", path.stem)
    suite = _build(table, f" in {path.name}")
    return _replace(suite, overrides, f" in {path.name}")


def list_suites() -> list[str]:
    """Names of the registered suites."""
    return SUITES.names()


def replace_fields(suite: Suite, **overrides: Any) -> Suite:
    """``suite`` with fields replaced, validated as a new suite (its name may change too)."""
    return _replace(suite, overrides, " (overrides)")
