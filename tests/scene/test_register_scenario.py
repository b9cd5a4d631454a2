"""Scenarios of one's own, registered by name: variants of built-ins and scenes of one's own."""

import dataclasses
from functools import partial

import gymnasium as gym
import numpy as np
import pytest

from colourgym.bench import make_suite, run_suite
from colourgym.bench._plugins import install_plugins, user_plugins
from colourgym.scene import (
    BuoysConfig,
    Scenario,
    Scene,
    SceneBatch,
    list_scenarios,
    make_scenario,
    register_scenario,
    scenario_regimes,
)
from colourgym.scene._scenarios import SCENARIOS
from colourgym.utils import ColourGymError

SMALL = dict(n_seeds=2, budget=6, n_pool=20, n_test=20, checkpoints=(3, 6),
             obs_mode="features", learners=("spheres",), strategies=("random",))  # fmt: skip


def nearest_two(rng: np.random.Generator, config) -> Scene:
    """A buoys scene with its first two objects only."""
    scene = make_scenario("buoys", **config).sample(rng)
    kept = tuple(dataclasses.replace(o, index=i) for i, o in enumerate(scene.objects[:2]))
    return dataclasses.replace(scene, objects=kept)


def two_buoys(**options) -> Scenario:
    """Two buoys a scene, as the buoys scenario draws them."""
    return Scenario("two-buoys", dict(options), sampler=nearest_two)


@pytest.fixture
def registered():
    made = []

    def register(name, entry, **kwargs):
        register_scenario(name, entry, **kwargs)
        made.append(name)

    yield register
    for name in made:
        if name in SCENARIOS._user:
            SCENARIOS.unregister(name)


def test_a_variant_of_a_built_in_is_known_by_its_own_name(registered):
    registered("two-totems", partial(make_scenario, "totems", n_totems=(2, 2)),
               doc="two totems a scene")  # fmt: skip
    assert "two-totems" in list_scenarios()
    assert SCENARIOS.describe()["two-totems"] == "two totems a scene"
    mine = make_scenario("two-totems", regime="dusk")
    built_in = make_scenario("totems", n_totems=(2, 2), regime="dusk")
    assert mine.name == "two-totems" and mine.config == built_in.config
    a = mine.sample_batch(np.random.default_rng(4), 5)
    b = built_in.sample_batch(np.random.default_rng(4), 5)
    assert [len(a.scene(i).objects) for i in range(5)] == [2] * 5
    np.testing.assert_array_equal(a.part_reflectance, b.part_reflectance)
    assert scenario_regimes("two-totems") == scenario_regimes("totems")


def test_scenes_of_ones_own_from_a_sampler(registered):
    registered("two-buoys", two_buoys)
    scenario = make_scenario("two-buoys", regime="noon")
    batch = scenario.sample_batch(np.random.default_rng(1), 4)
    assert isinstance(batch, SceneBatch) and len(batch) == 4
    assert all(len(batch.scene(i).objects) == 2 for i in range(4))
    again = scenario.sample_batch(np.random.default_rng(1), 4)  # seeded: the same scenes
    np.testing.assert_array_equal(batch.part_reflectance, again.part_reflectance)
    one = scenario.sample(np.random.default_rng(1))
    first = batch.scene(0).objects[0].named_part.surface.reflectance
    np.testing.assert_array_equal(one.objects[0].named_part.surface.reflectance, first)
    assert scenario.regimes == scenario_regimes("buoys")
    with pytest.raises(ColourGymError, match="draws its scenes one at a time"):
        scenario.from_draws(np.zeros((1, 3)))
    env = gym.make("colourgym/ColourQuery-v0", scenario="two-buoys", obs_mode="features",
                   scenario_options={"regime": "dusk"})  # fmt: skip
    obs, _ = env.reset(seed=0)
    assert obs["mean_rgb"].shape == (3,)


def test_a_suite_runs_on_a_scenario_of_ones_own(registered):
    registered("two-buoys", two_buoys)
    suite = make_suite("quick", scenarios=("two-buoys",), regimes=("noon",), **SMALL)
    rows, _ = run_suite(suite, workers=1)
    assert {r["scenario"] for r in rows} == {"two-buoys"}
    again, _ = run_suite(suite, workers=1)
    assert rows == again


@pytest.mark.slow
def test_a_scenario_by_entry_point_reaches_the_workers(registered):
    registered("two-buoys", f"{__name__}:two_buoys")
    suite = make_suite("quick", scenarios=("two-buoys",), regimes=("noon",), **SMALL)
    here, _ = run_suite(suite, workers=1)
    there, _ = run_suite(suite, workers=2)
    assert here == there


def test_plugins_carry_scenarios(registered):
    registered("two-buoys", two_buoys)
    plugins = user_plugins()
    SCENARIOS.unregister("two-buoys")
    install_plugins(plugins)  # as a worker does
    assert make_scenario("two-buoys").name == "two-buoys"
    SCENARIOS.unregister("two-buoys")


def test_bad_scenarios_are_one_line_errors(registered):
    with pytest.raises(ColourGymError, match="already registered"):
        register_scenario("buoys", two_buoys)
    with pytest.raises(ColourGymError, match="needs a sampler"):
        Scenario("mine", {"a": 1})
    with pytest.raises(ColourGymError, match="sampler must be a callable"):
        Scenario("mine", {}, sampler=3)
    registered("not-a-scenario", lambda **options: 42)
    with pytest.raises(ColourGymError, match="built as int, not a colourgym.scene.Scenario"):
        make_scenario("not-a-scenario")
    registered("bad-scenes", lambda **o: Scenario("bad-scenes", o, sampler=lambda rng, c: 1))
    with pytest.raises(ColourGymError, match="its sampler returned int"):
        make_scenario("bad-scenes").sample(np.random.default_rng(0))
    with pytest.raises(ColourGymError, match="an integer >= 0, got -1"):
        make_scenario("totems").sample_batch(np.random.default_rng(0), -1)
    assert isinstance(make_scenario("buoys").config, BuoysConfig)


@pytest.mark.slow  # end to end (subprocesses or a whole run): CI runs it
def test_the_guides_example_runs(docs):
    code = docs.block("guide/extend.md", "python", "register_scenario")
    namespace = {"__name__": "__main__"}  # as a user's script
    try:
        exec(compile(code, "extend.md", "exec"), namespace)
        rows = namespace["rows"]
        assert {r["scenario"] for r in rows} == {"two-buoys"}
        assert {r["regime"] for r in rows} == {"noon", "dusk"}
        assert make_scenario("two-totems").name == "two-totems"
    finally:
        for name in ("two-totems", "two-buoys"):
            if name in SCENARIOS._user:
                SCENARIOS.unregister(name)
