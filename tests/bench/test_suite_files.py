import numpy as np
import pytest

from colourgym.bench import Suite, load_suite, rows_to_csv, run_suite
from colourgym.cli import main
from colourgym.utils import ColourGymError

# Today's default obs_mode and its FutureWarning are tests/test_deprecations.py's.
pytestmark = pytest.mark.filterwarnings("ignore:.*default obs_mode changes:FutureWarning")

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
    suite = load_suite(path)  # the single-scenario fields of the first suite files
    assert suite.name == "dusk-spheres" and suite.regimes == ("dusk",)
    assert suite.scenarios == ("totems",) and suite.scenario_options == {}
    same = Suite(name="dusk-spheres", learners=("spheres",),
                      strategies=("random", "margin"), n_seeds=1, budget=5, n_pool=20,
                      n_test=20, checkpoints=(5,), obs_mode="features",
                      regimes=("dusk",))  # fmt: skip
    assert rows_to_csv(run_suite(suite)[0]) == rows_to_csv(run_suite(same)[0])


def test_the_regime_reaches_the_scenes():
    from colourgym.bench import make_dataset
    from colourgym.envs._objects import ObjectSource
    from colourgym.oracle import make_oracle
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    def features(regime):
        suite = Suite(name="x", n_seeds=1, budget=5, n_pool=20, n_test=5, regimes=(regime,))
        options = suite.scenario_for("totems", regime)
        source = ObjectSource(make_scenario("totems", **options), "features")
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
     ("[suite]\n[suite.scenario_options]\nregime = 'night'", "valid regimes"),
     ("[suite]\nregimes = ['night']", "valid regimes"),
     ("[suite]\nscenarios = ['webcam']\nregimes = ['fog']", "valid regimes: indoor, A"),
     ("[suite]\nscenarios = ['totems']\n[suite.scenario_options.dock]\nn = 1", "does not run"),
     ("[suite]\n[suite.scenario_options.totems]\nregime = 'dusk'", "regimes field"),
     ("[suite]\n[suite.learner_options.knn]\nk = 1", "valid learners|does not run"),
     ("[suite]\nlearners = ['knn']\n[suite.learner_options.knn]\nk = 1", "valid options"),
     ("[suite]\noracles = ['screen']", "cannot answer a suite"),
     ("[suite]\nlearners = ['prior']\n[suite.prior]\npeople = 0", "prior people must be an"),
     ("[suite]\nlearners = ['prior']\n[suite.prior]\ncrowd = 3", "valid fields: n_pool"),
     ("[suite]\nscenario = 'totems'\nscenarios = ['dock']", "not both")],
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


def test_the_guides_suite_file_is_a_valid_suite(tmp_path, docs):
    block = docs.block("guide/bench.md", "toml", "[suite]")
    path = tmp_path / "readme.toml"
    path.write_text(block)
    suite = load_suite(path)
    assert suite.name == "dusk-dock" and len(suite.cells()) == 4
    assert suite.scenario_for("webcam", "dusk") == {"paints": "prototypes", "regime": "A"}
    assert suite.learner_options == {"rf": {"n_estimators": 20}}


def test_a_suite_names_its_camera():
    from colourgym.bench import make_suite

    awb = make_suite("shift-awb")
    model = awb.camera_model()
    assert (model.white_balance, model.exposure_mode) == ("grey-world", "average")
    assert make_suite("shift").camera_model().white_balance == "daylight"
    assert set(make_suite("shift").test_regimes) >= {"sunset", "blue-hour", "overcast"}
    with pytest.raises(ColourGymError, match="unknown camera option"):
        make_suite("shift", camera={"iso": 100})
    with pytest.raises(ColourGymError, match="valid: daylight, scene, grey-world"):
        make_suite("shift", camera={"white_balance": "auto"})
