import math

import numpy as np
import pytest

from colourgym.bench import (
    COLUMNS,
    accuracy_at,
    answers_to_reach,
    format_table,
    make_suite,
    read_parquet,
    rows_to_csv,
    run_suite,
    summarise,
    write_results,
)
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def small():
    return make_suite("quick", n_seeds=2, budget=12, n_pool=40, n_test=40, checkpoints=(5, 10))


@pytest.fixture(scope="module")
def rows(small):
    return run_suite(small, base_seed=7)[0]


def test_rows_cover_the_grid(small, rows):
    keys = {(r["learner"], r["strategy"], r["seed"]) for r in rows}
    assert len(keys) == 2 * 2 * 2 and {r["seed"] for r in rows} == {7, 8}
    assert len(rows) == len(keys) * small.budget
    assert all(0.0 <= r["accuracy"] <= 1.0 for r in rows)


@pytest.mark.slow  # a second whole run; in CI
def test_same_seed_same_csv_bytes(small, rows):
    again = run_suite(small, base_seed=7)[0]
    assert rows_to_csv(rows).encode() == rows_to_csv(again).encode()
    other = run_suite(small, base_seed=8)[0]
    assert rows_to_csv(other) != rows_to_csv(rows)


def test_learning_curves_rise(rows):
    first = np.mean([r["accuracy"] for r in rows if r["n_answers"] == 1])
    last = np.mean([r["accuracy"] for r in rows if r["n_answers"] == 12])
    assert last > first + 0.2


def test_strategies_share_the_cold_start(rows):
    firsts = {}
    for r in rows:
        if r["n_answers"] == 1:
            firsts.setdefault((r["learner"], r["seed"]), set()).add(r["accuracy"])
    assert all(len(v) == 1 for v in firsts.values())


def test_metrics_known_values():
    n = np.array([1, 2, 3, 4])
    acc = np.array([0.2, 0.95, 0.85, 0.97])
    assert accuracy_at(n, acc, 3) == 0.85
    assert math.isnan(accuracy_at(n, acc, 10))
    assert answers_to_reach(n, acc, 0.9) == 2
    assert math.isnan(answers_to_reach(n, acc, 0.99))


def test_summary_and_table(small, rows):
    summary = summarise(rows, small)
    assert {(s["learner"], s["strategy"]) for s in summary} == {
        (a, b) for a in small.learners for b in small.strategies
    }
    for s in summary:
        assert 0 <= s["reached"] <= s["runs"] == 2
    table = format_table(summary, small)
    assert "acc@5" in table and "answers to 90%" in table and "paper-knn" in table


def test_write_results(tmp_path, small, rows):
    paths = write_results(tmp_path, rows, small, summarise(rows, small), {"x": 1})
    assert paths["csv"].read_text().startswith(",".join(COLUMNS) + "\n")
    assert paths["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    back, meta = read_parquet(paths["parquet"])
    assert meta == {"x": 1} and rows_to_csv(back) == rows_to_csv(rows)
    assert paths["summary_csv"].read_text().startswith("scenario,regime,test_regime,oracle,")


def test_rows_carry_the_light_of_the_answered_objects_scene(small, rows):
    from colourgym.bench import LIGHT_COLUMNS
    from colourgym.bench._dataset import make_datasets
    from colourgym.bench._runner import _person, _source, units
    from colourgym.scene import REGIMES

    # The light columns come last, after every column the table had before.
    assert COLUMNS[-len(LIGHT_COLUMNS) :] == LIGHT_COLUMNS
    assert COLUMNS.index("person_agreement") == len(COLUMNS) - len(LIGHT_COLUMNS) - 1
    for r in rows:
        assert r["scene_regime"] == r["regime"]
        lo, hi = REGIMES[r["regime"]].elevation_deg
        assert lo - 1e-9 <= r["sun_elevation_deg"] <= hi + 1e-9
        assert -180 <= r["sun_azimuth_deg"] <= 180 and 0.02 <= r["turbidity"] <= 1
        assert r["sun_irradiance"] > 0 and r["sky_irradiance"] > 0
        # A clear sky is bluer (a higher colour temperature) than the sun's beam.
        assert r["sky_cct"] > r["sun_cct"] > 1500
    # Each row is the light of the scene that the object asked at that answer was seen in:
    # the answers of one run come from different scenes, and the same pool draws the same.
    unit = units(small, 7)[0]
    source = _source(small, unit.scenario, unit.regime)
    try:
        person = {o: _person(o, small.oracle_options.get(o, {})) for o in small.oracles[:1]}
        data = next(iter(make_datasets(source, person, unit.seed, n_pool=small.n_pool,
                                       n_test=small.n_test).values()))  # fmt: skip
    finally:
        source.close()
    pool_elevations = {c["sun_elevation_deg"] for c in data.conditions_pool}
    run = [r for r in rows if r["seed"] == 7]
    assert {r["sun_elevation_deg"] for r in run} <= pool_elevations
    assert len({r["sun_elevation_deg"] for r in run}) > 1
    csv_head = rows_to_csv(rows).splitlines()[0].split(",")
    assert csv_head[-len(LIGHT_COLUMNS) :] == list(LIGHT_COLUMNS)


@pytest.mark.parametrize(
    "overrides, match",
    [({"learners": ("knn-x",)}, "valid learners"), ({"budget": 0}, "budget"),
     ({"colour": 1}, "valid fields"), ({"scenario": "pool"}, "valid scenarios")],
)  # fmt: skip
def test_bad_suites_fail_clearly(overrides, match):
    with pytest.raises(ColourGymError, match=match):
        make_suite("quick", **overrides)


@pytest.mark.parametrize("learner", ["knn", "label-spreading", "logreg"])
def test_other_learners_run_in_a_suite(learner):
    suite = make_suite("quick", n_seeds=1, budget=6, n_pool=20, n_test=20, checkpoints=(5,),
                       learners=(learner,), strategies=("margin", "entropy"))  # fmt: skip
    rows = run_suite(suite, base_seed=1)[0]
    assert len(rows) == 2 * 6 and all(0 <= r["accuracy"] <= 1 for r in rows)


def test_stream_strategies_and_a_prior_without_data_are_refused():
    with pytest.raises(ColourGymError, match="stream"):
        make_suite("quick", strategies=("stream-random",))
    with pytest.raises(ColourGymError, match=r"suite.prior"):
        make_suite("quick", learners=("prior",))


def test_teacher_shows_every_colour_first():
    # Through the incident meter, the camera this seed's figures were taken with. Through the
    # default frame meter seed 2 is the one of seeds 0-5 where random draws luckier (0.375
    # against the teacher's 0.25); over the six the teacher leads, 0.45 against 0.40.
    suite = make_suite("quick", n_seeds=1, budget=5, n_pool=40, n_test=40, checkpoints=(5,),
                       learners=("spheres",), strategies=("teacher", "random"),
                       camera={"exposure_mode": "auto"})  # fmt: skip
    rows = run_suite(suite, base_seed=2)[0]
    acc = {r["strategy"]: r["accuracy"] for r in rows if r["n_answers"] == 5}
    # Five answers, one per totem colour, clearest first: the teacher's curriculum beats chance.
    assert acc["teacher"] >= acc["random"]
    assert acc["teacher"] > 0.4  # twice chance (worn real paints: 0.5 at seed 2)
