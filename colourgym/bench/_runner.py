"""Run a suite: for each seed and cell, one set of objects shared by every run.

The unit of work is one seed in one cell (:class:`Unit`): :func:`run_unit` draws its objects,
has each oracle name them, runs every learner x strategy on each oracle's answers and returns
the rows. A unit depends on the suite and its seed alone, so units run in any order, in any
process, on any backend (:mod:`colourgym.bench._execute`), and give the same rows.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Callable, Iterable, Iterator
from typing import NamedTuple

import numpy as np
from sklearn.base import clone

from colourgym.bench._dataset import Dataset, check_sun_known, make_datasets, name, observe
from colourgym.bench._suites import Cell, Suite
from colourgym.envs._objects import ObjectSource
from colourgym.learners._base import input_validated, validated_input
from colourgym.learners._incremental import PaperKNNPath, RefitPool, pool_posteriors
from colourgym.learners._pipeline import FeaturePipeline, split_pipeline
from colourgym.learners._registry import PRIOR_LEARNERS, make_learner
from colourgym.oracle._registry import make_oracle
from colourgym.scene._scenarios import make_scenario
from colourgym.strategies._strategies import make_strategy, teacher_order
from colourgym.utils._errors import ColourGymError, ColourGymException
from colourgym.utils._seeding import spawn_streams

#: The fields that name a run, in the order rows are sorted.
RUN_FIELDS = ("scenario", "regime", "test_regime", "oracle", "learner", "strategy", "seed")

#: The light of the scene the answer's object was seen in (``Scene.conditions``), after the
#: run's columns: the regime or lamp drawn, the sun's elevation and azimuth (degrees), the
#: aerosol optical depth at 500 nm, the colour temperature (K) and irradiance (relative to
#: full sun) of the sun's beam and of the sky. Numbers are empty where the scene has no such
#: value (indoors, or no sun).
LIGHT_COLUMNS = (
    "scene_regime", "sun_elevation_deg", "sun_azimuth_deg", "turbidity", "sun_cct", "sky_cct",
    "sun_irradiance", "sky_irradiance",
)  # fmt: skip
#: Light columns that hold a number or nothing; the rest of them hold strings.
LIGHT_FLOAT_COLUMNS = frozenset(LIGHT_COLUMNS[1:])
#: Where each light column's value is in ``Scene.conditions``.
_CONDITION_KEYS = {"scene_regime": "regime", "sun_cct": "cct"}


def light_columns(conditions: dict | None) -> dict:
    """The :data:`LIGHT_COLUMNS` of a scene's conditions (``None`` for what it lacks)."""
    conditions = conditions or {}
    out = {}
    for column in LIGHT_COLUMNS:
        value = conditions.get(_CONDITION_KEYS.get(column, column))
        if column in LIGHT_FLOAT_COLUMNS and value is not None:
            value = float(value)
        out[column] = value
    return out


#: Columns of a results table, one row per run x answer.
COLUMNS = (
    "suite", "scenario", "regime", "test_regime", "oracle", "learner", "strategy", "seed",
    "n_answers", "accuracy", "accuracy_answers", "balanced_accuracy", "classes_discovered",
    "person_seconds", "ceiling", "accuracy_before", "person_agreement", *LIGHT_COLUMNS,
)  # fmt: skip

#: Column types (the rest are strings).
INT_COLUMNS = frozenset({"seed", "n_answers", "classes_discovered"})
FLOAT_COLUMNS = frozenset({
    "accuracy", "accuracy_answers", "balanced_accuracy", "person_seconds", "ceiling",
    "accuracy_before", "person_agreement",
})  # fmt: skip

#: Spawn key of the prior pool's seed stream: apart from every stream of the run's seed.
PRIOR_STREAM = 1_000


class RunKey(NamedTuple):
    """Identifies one run of a suite."""

    scenario: str
    regime: str
    test_regime: str
    oracle: str
    learner: str
    strategy: str
    seed: int


class Unit(NamedTuple):
    """One seed in one cell: the runs that share a set of objects."""

    scenario: str
    regime: str
    test_regime: str
    seed: int

    @property
    def cell(self) -> Cell:
        """The unit's cell."""
        return Cell(self.scenario, self.regime, self.test_regime)


class Step(NamedTuple):
    """Scores after one answer of a run."""

    n_answers: int
    accuracy: float
    accuracy_answers: float
    balanced_accuracy: float
    classes_discovered: int
    person_seconds: float
    query: int = -1


def _class_counts(y_test: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Class codes of ``y_test`` (sorted: balanced accuracy's order) and each class's count."""
    classes, codes = np.unique(y_test, return_inverse=True)
    return codes, np.bincount(codes, minlength=len(classes))


def _scores(model, dataset: Dataset, classes: tuple[np.ndarray, np.ndarray] | None = None):
    return _scores_of(model.predict(dataset.X_test), dataset, classes)


def _scores_of(pred, dataset: Dataset, classes: tuple[np.ndarray, np.ndarray] | None = None):
    """Accuracy, accuracy against the person's answers and balanced accuracy of ``pred``."""
    y_test = dataset.y_test
    correct = pred == y_test
    # each class's recall: its objects named right over its objects, as a boolean mean is
    # (an exact count over an exact count)
    codes, counts = classes if classes is not None else _class_counts(y_test)
    recall = np.bincount(codes[correct], minlength=len(counts)) / counts
    said = dataset.answers_test
    acc_answers = float(np.mean(pred == said)) if said is not None else float("nan")
    return float(correct.mean()), acc_answers, float(np.mean(recall))


def _checked_once(func):
    """Check ``func``'s dataset's features once; its refits then take them as checked.

    The features are checked as scikit-learn checks a fit's (finite numbers, two dimensions);
    the learners' fits and predictions inside ``func`` skip those checks
    (:func:`~colourgym.learners._base.validated_input`), with the same results.
    """

    @functools.wraps(func)
    def wrapper(dataset: Dataset, *args, **kwargs):
        if input_validated():  # a caller checked them (a unit checks its features once)
            return func(dataset, *args, **kwargs)
        _check_features(dataset)
        with validated_input():
            return func(dataset, *args, **kwargs)

    return wrapper


def _check_features(dataset: Dataset) -> None:
    """Check a dataset's features as scikit-learn checks a fit's; a clear error if they fail."""
    from sklearn.utils.validation import check_array

    check_array(dataset.X_pool, input_name="X_pool")
    check_array(dataset.X_test, input_name="X_test")


def _learner(learner_name, seed: int, params: dict | None):
    """The learner of a run, its ``random_state`` the run's seed's.

    A registered name is built with ``params``; an estimator given itself is cloned and
    ``params`` set on it.
    """
    if isinstance(learner_name, str):
        learner = make_learner(learner_name, **(params or {}))
    else:
        learner = clone(learner_name)
        if params:
            learner.set_params(**params)
    if "random_state" in learner.get_params():
        learner.set_params(random_state=spawn_streams(seed).int_seed("learner"))
    return learner


def _failed(learner, strategy: str, n: int, names: int, exc: Exception) -> ColourGymError:
    """One line for a fit or query that failed inside a run (a user's learner, usually)."""
    what = learner if isinstance(learner, str) else type(learner).__name__
    return ColourGymError(
        f"learner {what!r} with strategy {strategy!r} failed at answer {n} ({names} name"
        f"{'' if names == 1 else 's'} so far): {type(exc).__name__}: {exc}; a learner must fit "
        "from the first answer on (one sample of one class), as the loop refits after each"
    )


class SharedFits:
    """The fits of one learner on one set of objects, and their predictions, by the answers.

    The runs of a learner on one person's answers (one per strategy) start from the same
    streams, so they often ask the same first questions (the first pick is the same random
    one for every strategy; where every candidate ties, margin sampling picks at random as
    random sampling does); some ask the same questions throughout. Their fits on the same
    answers are the same: every learner's fit depends on its parameters (its
    ``random_state`` is the run's seed's) and on the answers alone. So are the runs on
    another person's answers over the same objects where the two people have answered
    alike so far (random sampling asks both the same questions). Runs given one
    :class:`SharedFits` fit such answers and predict the held-out objects once; each run
    scores the predictions against its own person's names. A key is the pool's answered
    mask and the answers, in pool order: what the fit sees.
    """

    def __init__(self) -> None:
        self._fits: dict[tuple, tuple] = {}

    @staticmethod
    def key(labelled: np.ndarray, y: np.ndarray) -> tuple:
        """The key of the answers ``y[labelled]`` over a pool."""
        return labelled.tobytes(), tuple(y[labelled].tolist())

    def get(self, key: tuple):
        """``(model, predictions)`` fitted on the answers of ``key``, or ``None``."""
        return self._fits.get(key)

    def put(self, key: tuple, model, predictions: np.ndarray) -> None:
        """Keep ``model``, fitted on the answers of ``key``, and its held-out predictions."""
        self._fits[key] = (model, predictions)

    def __len__(self) -> int:
        return len(self._fits)


@_checked_once
def run_curve(
    dataset: Dataset,
    learner_name,
    strategy_name: str,
    seed: int,
    budget: int,
    *,
    params: dict | None = None,
    shared: SharedFits | None = None,
) -> list[Step]:
    """One active-learning run: ask, refit, score on the held-out set, ``budget`` times.

    Every learner x strategy of a seed starts from the same streams, so runs are paired: the
    first query (made before any answer) is the same random pick for every strategy.

    Parameters
    ----------
    dataset
        The objects and one person's answers.
    learner_name
        A registered learner's name, or a scikit-learn classifier (each run fits clones of
        it; a ``random_state`` parameter gets the run's seed).
    strategy_name
        A registered strategy's name.
    seed
        The run's seed (its strategy and learner streams).
    budget
        Answers.
    params
        The learner's hyperparameters.
    shared
        Fits on the same answers made by other runs of this learner (same parameters and
        seed) on these objects (the same ``X_pool`` and ``X_test``, whoever answered),
        taken rather than refitted; this run's are added.

    Returns
    -------
    list of Step
        One per answer.
    """
    streams = spawn_streams(seed)
    learner = _learner(learner_name, seed, params)
    options = {"random_state": streams.strategy}
    if strategy_name == "teacher":  # the person shows each colour's clearest example in turn
        options["order"] = teacher_order(dataset.names_pool, dataset.confidence_pool)
    strategy = make_strategy(strategy_name, **options)
    X = dataset.X_pool
    y = np.full(len(X), np.nan, dtype=object)
    seconds = dataset.seconds_pool
    # Pool posteriors the strategies read: updated exactly per answer for k-NN, Parzen and
    # the paper's k-NN, refitted otherwise; answered samples are tracked by the pool's mask.
    # A refitted pool's model is the model scored, so each answer costs one fit; the paper's
    # k-NN's path names the held-out objects itself, as the model refitted would.
    pool = pool_posteriors(learner, X, dataset.X_test)
    own_path = isinstance(pool, PaperKNNPath)
    # fitted on the whole pool, nan where unanswered (label spreading says so of itself)
    semi_supervised = getattr(learner, "learns_from_unanswered", False)
    classes = _class_counts(dataset.y_test)
    curve, said, elapsed = [], set(), 0.0
    try:
        for n in range(1, budget + 1):
            (idx,) = strategy.query(X, y, pool)
            y[idx] = dataset.answers_pool[idx]
            said.add(y[idx])
            if seconds is not None:
                elapsed += float(seconds[idx])
            pool.add(idx, y[idx])
            done = None
            if shared is not None:
                key = SharedFits.key(pool.labelled_, y)
                done = shared.get(key)
            if done is not None:  # another run fitted these answers and predicted
                model, pred = done
                if isinstance(pool, RefitPool) and not (semi_supervised or own_path):
                    pool.adopt(model)  # the pool's own fit
            else:
                if isinstance(pool, PaperKNNPath):  # own_path
                    model, pred = None, pool.predict_eval()
                elif semi_supervised:  # learns from the unanswered pool too (nan = unanswered)
                    model = clone(learner).fit(X, y)
                elif isinstance(pool, RefitPool):
                    model = pool.fitted()
                else:
                    lab = pool.labelled_
                    model = clone(learner).fit(X[lab], y[lab].astype(str))
                if model is not None:
                    pred = model.predict(dataset.X_test)
                if shared is not None:
                    shared.put(key, model, pred)
            acc, acc_answers, bal = _scores_of(pred, dataset, classes)
            curve.append(Step(n, acc, acc_answers, bal, len(said), elapsed, int(idx)))
    except (ColourGymException, MemoryError):
        raise
    except Exception as exc:  # a learner or strategy of a user's that cannot take these
        raise _failed(learner_name, strategy_name, len(curve) + 1, len(said), exc) from exc
    return curve


@_checked_once
def ceiling(dataset: Dataset, learner_name, seed: int, params: dict | None = None) -> float:
    """Accuracy of the learner fitted on every pool object answered: what more answers buy."""
    learner = _learner(learner_name, seed, params)
    model = clone(learner).fit(dataset.X_pool, dataset.answers_pool.astype(str))
    return _scores(model, dataset)[0]


@_checked_once
def accuracy_before(
    dataset: Dataset, learner_name, seed: int, params: dict | None = None
) -> float | None:
    """Held-out accuracy before any answer; ``None`` for a learner that starts from nothing.

    Of the learners, ``prior`` and ``prior-knn`` are pre-trained: before any answer they name
    by their prior.
    """
    if not isinstance(learner_name, str) or learner_name not in PRIOR_LEARNERS:
        return None
    model = _learner(learner_name, seed, params).fit_prior()
    return _scores(model, dataset)[0]


def units(suite: Suite, base_seed: int = 0) -> list[Unit]:
    """Every unit of ``suite``, in the order results are reported: seed, then cell."""
    return [Unit(*cell, base_seed + i) for i in range(suite.n_seeds) for cell in suite.cells()]


def unit_keys(suite: Suite, unit: Unit) -> list[RunKey]:
    """The runs of ``unit``, in the order of its rows."""
    return [
        RunKey(
            unit.scenario, unit.regime, unit.test_regime, oracle, learner, strategy, unit.seed
        )  # fmt: skip
        for oracle in suite.oracles
        for learner in suite.learners
        for strategy in suite.strategies
    ]


def run_keys(suite: Suite, base_seed: int = 0) -> list[RunKey]:
    """Every run of ``suite``, in the order results are reported."""
    return [key for unit in units(suite, base_seed) for key in unit_keys(suite, unit)]


def _source(suite: Suite, scenario: str, regime: str) -> ObjectSource:
    options = suite.scenario_for(scenario, regime)
    return ObjectSource(
        make_scenario(scenario, **options), suite.obs_mode, camera=suite.camera_model(),
        estimators=suite.estimators,
    )  # fmt: skip


def _person(name_: str, options: dict):
    return make_oracle(name_, **options)


def prior_pool(suite: Suite, unit: Unit, source: ObjectSource) -> tuple[list, np.ndarray]:
    """The prior pool of ``unit``, observed and named once for every pipeline that uses it.

    Objects of its cell (or of the prior's regimes, each share from a stream of its own),
    drawn from a seed stream of their own (spawn key :data:`PRIOR_STREAM` of the unit's
    seed), so the prior never shares a draw with the run it pre-trains for, and named by the
    suite's prior people. Returns each part's :class:`Observed` and all the answers.
    """
    spec = suite.prior
    assert spec is not None, "a suite with a prior learner has a prior (Suite checks)"
    people = [_person(spec.oracle, options) for options in spec.oracles()]
    parts: list[tuple[ObjectSource, tuple[int, ...], int]]
    if not spec.regimes:
        parts = [(source, (PRIOR_STREAM,), spec.n_pool)]
    else:  # shared over the regimes, each share from a stream of its own
        shares = np.full(len(spec.regimes), spec.n_pool // len(spec.regimes))
        shares[: spec.n_pool % len(spec.regimes)] += 1
        parts = [
            (_source(suite, unit.scenario, r), (PRIOR_STREAM, i + 1), int(k))
            for i, (r, k) in enumerate(zip(spec.regimes, shares, strict=True))
        ]  # fmt: skip
    seen, answers = [], []
    for part_source, key, k in parts:
        streams = spawn_streams(np.random.SeedSequence(unit.seed, spawn_key=key))
        try:
            part = observe(part_source, streams, k)
        finally:
            if part_source is not source:
                part_source.close()
        seen.append(part)
        answers.append(name(part, people[0], streams.oracle, people=people).answers.astype(str))
    return seen, np.concatenate(answers)


def prior_features(seen: list, pipeline: FeaturePipeline | None = None) -> np.ndarray:
    """The prior pool's features as ``pipeline`` gives them (mean sRGB by default)."""
    pipeline = pipeline or FeaturePipeline()
    return np.vstack([
        pipeline.transform(part.X, (part.lights or {}).get(pipeline.constancy),
                           check_sun_known(part.sun) if pipeline.sun_feature else None)
        for part in seen
    ])  # fmt: skip


def prior_data(
    suite: Suite, unit: Unit, source: ObjectSource, pipeline: FeaturePipeline | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The prior pool of ``unit`` (:func:`prior_pool`): its features and the answers."""
    seen, answers = prior_pool(suite, unit, source)
    return prior_features(seen, pipeline), answers


def run_unit(suite: Suite, unit: Unit) -> list[dict]:
    """Every run of one seed in one cell; rows in :func:`unit_keys` order, one per answer.

    BLAS and OpenMP use one thread here: the fits are small, and on a shared machine threads
    cost more than they save (a logistic regression's fit took 8x longer with two).
    scikit-learn's warnings about fits on one or two answers per class are not shown.
    """
    import warnings

    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1), warnings.catch_warnings():
        warnings.filterwarnings("ignore", module=r"sklearn\.")
        return _run_unit(suite, unit)


def _run_unit(suite: Suite, unit: Unit) -> list[dict]:
    source = _source(suite, unit.scenario, unit.regime)
    test_source = None
    if unit.test_regime != unit.regime:
        test_source = _source(suite, unit.scenario, unit.test_regime)
    try:
        people = {o: _person(o, suite.oracle_options.get(o, {})) for o in suite.oracles}
        data = make_datasets(
            source, people, unit.seed, n_pool=suite.n_pool, n_test=suite.n_test,
            test_source=test_source,
        )  # fmt: skip
        uses_prior = [e for e in suite.learners if split_pipeline(e)[0] in PRIOR_LEARNERS]
        priors = {}
        if uses_prior:
            seen_prior, answers_prior = prior_pool(suite, unit, source)
            priors = {
                e: (prior_features(seen_prior, split_pipeline(e)[1]), answers_prior)
                for e in uses_prior
            }
    finally:
        source.close()
        if test_source is not None:
            test_source.close()
    rows = []
    # Each learner's fits, with the features they were fitted on and scored on: the oracles'
    # datasets share their objects' features (a feature pipeline's are its own).
    fits: dict[str, tuple[np.ndarray, np.ndarray, SharedFits]] = {}
    for oracle in suite.oracles:
        dataset = data[oracle]
        agreement = float(np.mean(dataset.answers_pool == dataset.names_pool))
        for learner in suite.learners:
            base, pipeline = split_pipeline(learner)
            params = suite.learner_params(learner)
            if base in PRIOR_LEARNERS:
                params.update(prior_X=priors[learner][0], prior_y=priors[learner][1])
            seen = dataset
            if not pipeline.plain:
                X_pool, X_test = dataset.features(pipeline)
                seen = dataclasses.replace(dataset, X_pool=X_pool, X_test=X_test)
            kept = fits.get(learner)
            if kept is None or kept[0] is not seen.X_pool or kept[1] is not seen.X_test:
                _check_features(seen)  # once for the learner's runs on these features
                kept = fits[learner] = (seen.X_pool, seen.X_test, SharedFits())
            shared = kept[2]
            curves = []
            with validated_input():
                top = ceiling(seen, base, unit.seed, params)
                before = accuracy_before(seen, base, unit.seed, params)
                for strategy in suite.strategies:
                    curves.append(run_curve(
                        seen, base, strategy, unit.seed, suite.budget, params=params,
                        shared=shared,
                    ))  # fmt: skip
            for strategy, curve in zip(suite.strategies, curves, strict=True):
                head = {
                    "suite": suite.name, "scenario": unit.scenario, "regime": unit.regime,
                    "test_regime": unit.test_regime, "oracle": oracle, "learner": learner,
                    "strategy": strategy, "seed": unit.seed,
                }  # fmt: skip
                for step in curve:
                    scores = step._asdict()
                    light = light_columns(dataset.conditions_of(scores.pop("query")))
                    rows.append(
                        {
                            **head,
                            **scores,
                            "ceiling": top,
                            "accuracy_before": before,
                            "person_agreement": agreement,
                            **light,
                        }  # fmt: skip
                    )
    return rows


def order_rows(suite: Suite, base_seed: int, done: dict[Unit, list[dict]]) -> list[dict]:
    """The rows of finished units in the suite's order, whatever order they finished in."""
    return [row for unit in units(suite, base_seed) for row in done[unit]]


def iter_runs(
    suite: Suite,
    base_seed: int = 0,
    *,
    skip: Iterable[Unit] = (),
    backend: str = "local",
    workers: int | None = 1,
    address: str | None = None,
) -> Iterator[tuple[Unit, list[dict]]]:
    """Run every unit of ``suite`` not in ``skip``; yield each one's rows as it finishes.

    Units finish in any order on parallel backends; :func:`order_rows` puts them back.
    """
    from colourgym.bench._execute import map_units

    skip = set(skip)
    todo = [u for u in units(suite, base_seed) if u not in skip]
    yield from map_units(suite, todo, backend=backend, workers=workers, address=address)


def run_suite(
    suite: Suite,
    base_seed: int = 0,
    *,
    on_unit: Callable[[Unit], None] | None = None,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
) -> tuple[list[dict], float]:
    """All rows of ``suite`` in a fixed order, and the wall time it took, seconds."""
    start = time.perf_counter()
    done = {}
    for unit, rows in iter_runs(
        suite, base_seed, backend=backend, workers=workers, address=address
    ):
        done[unit] = rows
        if on_unit is not None:
            on_unit(unit)
    return order_rows(suite, base_seed, done), time.perf_counter() - start


def iter_suite(suite: Suite, base_seed: int = 0, **options) -> Iterator[dict]:
    """Yield the result rows of ``suite`` (one per run and answer) as each unit finishes.

    A unit's rows come together, in their fixed order; the units come in the order they
    finish (the suite's order with one worker). ``options`` are :func:`run_suite`'s
    (``backend``, ``workers``, ``address``); :func:`run_suite` gives every row in the suite's
    order at the end.
    """
    for _unit, rows in iter_runs(suite, base_seed, **options):
        yield from rows
