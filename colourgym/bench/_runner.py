"""Run a suite: for each seed, one dataset shared by every learner x strategy."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from sklearn.base import clone

from colourgym.bench._dataset import Dataset, make_dataset
from colourgym.bench._suites import Suite
from colourgym.envs._objects import ObjectSource
from colourgym.learners._incremental import pool_posteriors
from colourgym.learners._registry import make_learner
from colourgym.oracle._registry import make_oracle
from colourgym.scene._scenarios import make_scenario
from colourgym.strategies._strategies import make_strategy, teacher_order
from colourgym.utils._seeding import spawn_streams

#: Learners fitted on the whole pool, answered or not.
SEMI_SUPERVISED = frozenset({"label-spreading"})

#: Columns of a results table, one row per run x answer.
COLUMNS = (
    "suite", "scenario", "oracle", "learner", "strategy", "seed", "n_answers", "accuracy",
    "balanced_accuracy",
)  # fmt: skip


@dataclass(frozen=True)
class RunKey:
    """Identifies one run of a suite."""

    learner: str
    strategy: str
    seed: int


def run_curve(
    dataset: Dataset, learner_name: str, strategy_name: str, seed: int, budget: int
) -> list[tuple[int, float, float]]:
    """One active-learning run: ask, refit, score on the held-out set, ``budget`` times.

    Every learner x strategy of a seed starts from the same streams, so runs are paired: the
    first query (made before any answer) is the same random pick for every strategy.

    Returns
    -------
    list of (n_answers, accuracy, balanced_accuracy)
    """
    streams = spawn_streams(seed)
    learner = make_learner(learner_name)
    if "random_state" in learner.get_params():
        learner.set_params(random_state=streams.int_seed("learner"))
    options = {"random_state": streams.strategy}
    if strategy_name == "teacher":  # the person shows each colour's clearest example in turn
        options["order"] = teacher_order(dataset.names_pool, dataset.confidence_pool)
    strategy = make_strategy(strategy_name, **options)
    X = dataset.X_pool
    y = np.full(len(X), np.nan, dtype=object)
    y_test = dataset.y_test
    classes = np.unique(y_test)
    # Pool posteriors the strategies read: updated exactly per answer for k-NN, refitted
    # otherwise; answered samples are tracked by the pool's mask.
    pool = pool_posteriors(learner, X)
    semi_supervised = learner_name in SEMI_SUPERVISED
    curve = []
    for n in range(1, budget + 1):
        (idx,) = strategy.query(X, y, pool)
        y[idx] = dataset.answers_pool[idx]
        pool.add(idx, y[idx])
        if semi_supervised:  # learns from the unanswered pool too (nan = unanswered)
            model = clone(learner).fit(X, y)
        else:
            lab = pool.labelled_
            model = clone(learner).fit(X[lab], y[lab].astype(str))
        pred = model.predict(dataset.X_test)
        correct = pred == y_test
        recall = [correct[y_test == c].mean() for c in classes]
        curve.append((n, float(correct.mean()), float(np.mean(recall))))
    return curve


def run_keys(suite: Suite, base_seed: int = 0) -> list[RunKey]:
    """Every run of ``suite``, in the order results are reported."""
    return [
        RunKey(learner, strategy, base_seed + i)
        for i in range(suite.n_seeds)
        for learner in suite.learners
        for strategy in suite.strategies
    ]


def iter_runs(
    suite: Suite, base_seed: int = 0, *, skip: set[RunKey] | frozenset = frozenset()
) -> Iterator[tuple[RunKey, list[dict]]]:
    """Run every run of ``suite`` not in ``skip``; yield each one's key and rows as it ends.

    A seed's dataset is only made when one of its runs is still to do, and every run depends
    on its seed, learner and strategy alone, so skipping runs changes no other run's rows.
    """
    scenario = make_scenario(suite.scenario, **suite.scenario_options)
    person = make_oracle(suite.oracle, **suite.oracle_options)
    source = ObjectSource(scenario, suite.obs_mode)
    try:
        for i in range(suite.n_seeds):
            seed = base_seed + i
            todo = [
                RunKey(learner, strategy, seed)
                for learner in suite.learners
                for strategy in suite.strategies
                if RunKey(learner, strategy, seed) not in skip
            ]
            if not todo:
                continue
            dataset = make_dataset(
                source, person, spawn_streams(seed),
                n_pool=suite.n_pool, n_test=suite.n_test,
            )  # fmt: skip
            for key in todo:
                curve = run_curve(dataset, key.learner, key.strategy, seed, suite.budget)
                rows = [
                    {
                        "suite": suite.name,
                        "scenario": suite.scenario,
                        "oracle": suite.oracle,
                        "learner": key.learner,
                        "strategy": key.strategy,
                        "seed": seed,
                        "n_answers": n,
                        "accuracy": acc,
                        "balanced_accuracy": bal,
                    }  # fmt: skip
                    for n, acc, bal in curve
                ]
                yield key, rows
    finally:
        source.close()


def iter_suite(
    suite: Suite,
    base_seed: int = 0,
    *,
    on_run: Callable[[RunKey], None] | None = None,
) -> Iterator[dict]:
    """Yield result rows of every run of ``suite`` (one row per answer), in a fixed order."""
    for key, rows in iter_runs(suite, base_seed):
        yield from rows
        if on_run is not None:
            on_run(key)


def run_suite(suite: Suite, base_seed: int = 0, *, on_run=None) -> tuple[list[dict], float]:
    """All rows of ``suite`` and the wall time it took, seconds."""
    start = time.perf_counter()
    rows = list(iter_suite(suite, base_seed, on_run=on_run))
    return rows, time.perf_counter() - start
