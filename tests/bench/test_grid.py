"""Suites as grids: cells, paired oracles, lighting shifts, a population's prior, the table."""

from pathlib import Path

import numpy as np
import pytest

from colourgym.bench import (
    COLUMNS,
    Unit,
    load_suite,
    make_dataset,
    make_datasets,
    make_suite,
    run_suite,
    run_unit,
)
from colourgym.bench._runner import prior_data
from colourgym.envs._objects import ObjectSource
from colourgym.oracle import make_oracle
from colourgym.scene import make_scenario
from colourgym.utils import spawn_streams

ROOT = Path(__file__).parents[2]
SMALL = dict(n_seeds=2, budget=8, n_pool=30, n_test=30, checkpoints=(5,), obs_mode="features")


def test_builtin_suites():
    standard = make_suite("standard")
    assert len(standard.cells()) == 8 and standard.n_seeds == 30
    assert {c.regime for c in standard.cells()} == {"noon", "dusk"}
    assert standard.oracles == ("person", "deutan") and len(standard.learners) == 12
    shift = make_suite("shift")
    # Learned at noon, scored under every outdoor regime but the catch-all daylight.
    from colourgym.scene import REGIMES

    scored = {r for r in REGIMES if r != "daylight"}
    assert {(c.regime, c.test_regime) for c in shift.cells()} == {("noon", r) for r in scored}
    awb = make_suite("shift-awb")
    assert awb.cells() == shift.cells() and awb.camera["white_balance"] == "grey-world"
    persona = make_suite("persona-shift")
    assert persona.prior.oracle == "population" and "prior" in persona.learners
    quick = make_suite("quick")
    assert quick.cells() == [("totems", "daylight", "daylight")] and quick.n_runs == 20


def test_the_first_suite_files_still_load():
    suite = load_suite(ROOT / "benchmarks" / "suites" / "dusk-totems.toml")
    assert suite.scenarios == ("totems",) and suite.regimes == ("dusk",)
    assert suite.oracles == ("person",) and suite.n_runs == 10 * 4 * 4


def test_webcam_takes_lamps_for_the_daylight_regimes():
    suite = make_suite("quick", scenarios=("webcam", "totems"), regimes=("noon", "dusk"))
    assert suite.scenario_for("webcam", "noon")["regime"] == "window"
    assert suite.scenario_for("webcam", "dusk")["regime"] == "A"
    assert suite.scenario_for("totems", "dusk")["regime"] == "dusk"
    assert make_suite("quick", scenarios=("webcam",), regimes=("FL11",)).cells()[0].regime == "FL11"


def test_every_oracle_names_the_same_objects():
    source = ObjectSource(make_scenario("totems", regime="dusk"), "features")
    people = {"person": make_oracle("person"), "deutan": make_oracle("deutan")}
    both = make_datasets(source, people, 5, n_pool=30, n_test=20)
    np.testing.assert_array_equal(both["person"].X_pool, both["deutan"].X_pool)
    assert (both["person"].names_pool != both["deutan"].names_pool).any()
    alone = make_dataset(source, make_oracle("deutan"), spawn_streams(5), n_pool=30, n_test=20)
    for field in ("X_pool", "answers_pool", "X_test", "y_test", "answers_test", "seconds_pool"):
        np.testing.assert_array_equal(getattr(alone, field), getattr(both["deutan"], field))


@pytest.mark.parametrize("scenario", ["totems", "webcam"])  # water in the scene, or a room
@pytest.mark.parametrize(
    "oracle, options",
    [("person", {}), ("deutan", {"noise": 2.0, "lapse": 0.1}),
     ("population", {"seed": 4, "member": 3})],  # slips only; noise and slips; fatigue too
)  # fmt: skip
def test_answers_are_the_persons_own_answers_frame_by_frame(scenario, oracle, options):
    from colourgym.bench._dataset import name, observe

    source = ObjectSource(make_scenario(scenario), "features")
    try:
        seen = observe(source, spawn_streams(3), 40)
    finally:
        source.close()
    said = name(seen, make_oracle(oracle, **options), np.random.default_rng(9))
    person, rng = make_oracle(oracle, **options), np.random.default_rng(9)
    asked = [a for scene, objects in seen.views for a in person.answer(scene, objects, rng)]
    truth = [n for scene, objects in seen.views for n in person.true_names(scene, objects)]
    assert list(said.answers) == asked[: seen.n]
    assert list(said.names) == truth[: seen.n]


@pytest.fixture(scope="module")
def grid_rows():
    suite = make_suite(
        "quick", **SMALL, regimes=("noon", "dusk"), test_regimes=("noon", "dusk"),
        oracles=("person", "perfect"), learners=("spheres", "knn"),
    )  # fmt: skip
    return suite, run_suite(suite, base_seed=4)[0]


def _runs(rows):
    out = {}
    for r in rows:
        key = tuple(r[c] for c in COLUMNS[1:8])
        out.setdefault(key, []).append(r)
    return out


def test_the_table_columns(grid_rows):
    suite, rows = grid_rows
    assert all(list(r) == list(COLUMNS) for r in rows)
    assert len(rows) == suite.n_runs * suite.budget
    for run in _runs(rows).values():
        assert [r["n_answers"] for r in run] == list(range(1, suite.budget + 1))
        assert (
            len({r["ceiling"] for r in run}) == 1 and len({r["person_agreement"] for r in run}) == 1
        )
        found = [r["classes_discovered"] for r in run]
        assert found == sorted(found) and all(
            1 <= f <= r["n_answers"] for f, r in zip(found, run, strict=True)
        )
        for r in run:
            for c in ("accuracy", "accuracy_answers", "balanced_accuracy", "ceiling"):
                assert 0.0 <= r[c] <= 1.0
        secs = [r["person_seconds"] for r in run]
        if run[0]["oracle"] == "perfect":  # answers instantly, never slips
            assert secs == [0.0] * len(run) and run[0]["person_agreement"] == 1.0
            assert all(r["accuracy"] == r["accuracy_answers"] for r in run)
        else:
            assert all(b > a for a, b in zip(secs, secs[1:], strict=False))


def test_a_shifted_test_set_keeps_the_pool(grid_rows):
    _, rows = grid_rows
    runs = _runs(rows)
    accuracy = {}
    for seed in (4, 5):
        same = runs[("totems", "noon", "noon", "person", "knn", "margin", seed)]
        shifted = runs[("totems", "noon", "dusk", "person", "knn", "margin", seed)]
        # The same pool and answers (so the same queries), scored on the held-out set at dusk.
        for col in ("classes_discovered", "person_seconds"):
            assert [r[col] for r in same] == [r[col] for r in shifted]
        accuracy[seed] = ([r["accuracy"] for r in same], [r["accuracy"] for r in shifted])
    # Another test set: the scores differ (for a seed at least: 30 objects may score alike).
    assert any(a != b for a, b in accuracy.values())


def test_a_unit_alone_gives_its_rows_of_the_suite(grid_rows):
    suite, rows = grid_rows
    unit = Unit("totems", "dusk", "noon", 5)
    mine = [r for r in rows if (r["regime"], r["test_regime"], r["seed"]) == ("dusk", "noon", 5)]
    assert run_unit(suite, unit) == mine


def test_persona_shift_prior_pretrains():
    suite = make_suite("persona-shift", n_seeds=2, budget=5, n_pool=30, n_test=40,
                       checkpoints=(1, 5), strategies=("random",))  # fmt: skip
    rows = run_suite(suite, base_seed=0)[0]
    first = {}
    for r in rows:
        if r["n_answers"] == 1:
            first.setdefault(r["learner"], []).append(r["accuracy"])
    # One answer names one colour; the prior names the rest as the population does.
    # Measured on real paints under the physical light: 0.63 against 0.34.
    assert np.mean(first["prior"]) > np.mean(first["parzen"]) + 0.2
    unit = Unit("totems", "noon", "noon", 0)
    source = ObjectSource(make_scenario("totems", regime="noon"), "features")
    X, y = prior_data(suite, unit, source)
    assert X.shape == (suite.prior.n_pool, 3) and len(set(y)) > 3
    pool = make_dataset(source, make_oracle("person"), spawn_streams(0), n_pool=30, n_test=5)
    assert not np.isin(pool.X_pool, X).all(axis=1).any()  # its own objects, not the run's


@pytest.mark.parametrize("name", ["totems", "webcam", "dock"])
def test_objects_observed_in_batches_are_those_observed_one_scene_at_a_time(name):
    from colourgym.bench._dataset import observe

    source = ObjectSource(make_scenario(name), "features")
    streams = spawn_streams(3)
    got = observe(source, streams, 37)
    one = spawn_streams(3)
    X, frames, count = [], 0, 0
    while count < 37:
        view = source.view(one)
        frames += 1
        X.append(view.features)
        count += len(view.visible)
    np.testing.assert_array_equal(got.X, np.vstack(X)[:37])
    assert got.frames == frames
    # The streams are where one scene at a time leaves them: the next scenes agree too.
    np.testing.assert_array_equal(source.view(streams).features, source.view(one).features)
