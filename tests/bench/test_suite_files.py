import numpy as np
import pytest

from colourgym.bench import Suite, load_suite, rows_to_csv, run_suite
from colourgym.cli import main
from colourgym.utils import ColourGymError

TOML = """
[suite]
name = "dusk-spheres"
scenario = "totems"
learners = ["spheres"]
strategies = ["random", "margin"]
n_seeds = 1
budget = 5
n_pool = 20
n_test = 20
checkpoints = [5]
obs_mode = "features"
[suite.scenario_options]
regime = "dusk"
"""


def test_a_toml_suite_is_the_suite_it_says(tmp_path):
    path = tmp_path / "dusk.toml"
    path.write_text(TOML)
    suite = load_suite(path)
    assert suite.name == "dusk-spheres" and suite.scenario_options == {"regime": "dusk"}
    same = Suite(name="dusk-spheres", learners=("spheres",),
                      strategies=("random", "margin"), n_seeds=1, budget=5, n_pool=20,
                      n_test=20, checkpoints=(5,), obs_mode="features",
                      scenario_options={"regime": "dusk"})  # fmt: skip
    assert rows_to_csv(run_suite(suite)[0]) == rows_to_csv(run_suite(same)[0])


def test_the_regime_reaches_the_scenes():
    from colourgym.bench import make_dataset
    from colourgym.envs._objects import ObjectSource
    from colourgym.oracle import make_oracle
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    def features(regime):
        suite = Suite(name="x", n_seeds=1, budget=5, n_pool=20, n_test=5,
                      scenario_options={"regime": regime})  # fmt: skip
        source = ObjectSource(make_scenario(suite.scenario, **suite.scenario_options), "features")
        data = make_dataset(source, make_oracle("person"), spawn_streams(0), n_pool=20, n_test=5)
        return data.X_pool

    noon, dusk, again = features("noon"), features("dusk"), features("dusk")
    # The same totems (layouts do not depend on the light), seen in another light.
    np.testing.assert_array_equal(dusk, again)
    assert np.abs(dusk - noon).mean() > 5


@pytest.mark.parametrize(
    "text, match",
    [("[suite]\nlearners = ['knn-x']", "unknown learner"), ("[suite]\ncolour = 1", "valid fields"),
     ("nonsense = [", "not valid TOML"), ("[other]\nx = 1", r"\[suite\] table"),
     ("[suite]\n[suite.scenario_options]\nregime = 'night'", "valid regimes")],
)  # fmt: skip
def test_bad_suite_files_fail_clearly(tmp_path, text, match):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ColourGymError, match=match):
        load_suite(path)


def test_cli_takes_a_suite_file(tmp_path, capsys):
    path = tmp_path / "dusk.toml"
    path.write_text(TOML)
    assert main(["bench", "--suite", str(path), "--json"]) == 0
    assert '"suite": "dusk-spheres"' in capsys.readouterr().out
    assert main(["bench", "--suite", str(tmp_path / "missing.toml")]) == 2
