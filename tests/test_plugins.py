"""Users' own learners, strategies, people and suites, registered by name: to workers too."""

import numpy as np
import pytest
from sklearn.neighbors import KNeighborsClassifier

from colourgym.bench import make_suite, register_suite, run_suite
from colourgym.bench._plugins import install_plugins, user_plugins
from colourgym.bench._runner import run_curve
from colourgym.bench._suites import SUITES
from colourgym.cli import main
from colourgym.learners import list_learners, make_learner, register_learner
from colourgym.learners._registry import LEARNERS
from colourgym.oracle import make_oracle, register_oracle
from colourgym.oracle._registry import ORACLES
from colourgym.strategies import RandomSampling, make_strategy, register_strategy
from colourgym.strategies._strategies import STRATEGIES
from colourgym.utils import ColourGymError

SMALL = dict(n_seeds=2, budget=6, n_pool=20, n_test=20, checkpoints=(3, 6),
             obs_mode="features")  # fmt: skip


class Brightest(RandomSampling):
    """Ask about the brightest object not yet answered."""

    def utilities(self, X, y, learner, candidates):
        return np.asarray(X)[candidates].sum(axis=1)


@pytest.fixture
def registered():
    """Registers through the public functions; removes what it registered afterwards."""
    made = []

    def register(function, registry, name, entry, **kwargs):
        function(name, entry, **kwargs)
        made.append((registry, name))

    yield register
    for registry, name in made:
        if name in registry._user:
            registry.unregister(name)


def test_a_learner_by_class_instance_or_entry_point(registered):
    registered(register_learner, LEARNERS, "my-knn", KNeighborsClassifier)
    registered(register_learner, LEARNERS, "knn-7", KNeighborsClassifier(n_neighbors=7))
    registered(register_learner, LEARNERS, "sk-knn", "sklearn.neighbors:KNeighborsClassifier",
               doc="scikit-learn's k-NN")  # fmt: skip
    assert {"my-knn", "knn-7", "sk-knn"} <= set(list_learners())
    assert make_learner("knn-7").n_neighbors == 7
    assert make_learner("knn-7", n_neighbors=2).n_neighbors == 2  # a clone, its option set
    assert make_learner("knn-7").n_neighbors == 7  # the registered instance is untouched
    assert isinstance(make_learner("sk-knn", n_neighbors=3), KNeighborsClassifier)
    assert LEARNERS.describe()["sk-knn"] == "scikit-learn's k-NN"
    with pytest.raises(ColourGymError, match="unknown option.*valid options"):
        make_learner("knn-7", no_such_option=1)
    assert "my-knn" in user_plugins()["learner"]


def test_bad_registrations_are_one_line_errors(registered):
    registered(register_learner, LEARNERS, "mine", KNeighborsClassifier)
    with pytest.raises(ColourGymError, match="already registered; pass override=True"):
        register_learner("mine", KNeighborsClassifier(n_neighbors=2))
    with pytest.raises(ColourGymError, match="already registered"):
        register_learner("knn", KNeighborsClassifier)  # a built-in name
    for bad in ("", "two words", "-dash", 3):
        with pytest.raises(ColourGymError, match="bad learner name"):
            register_learner(bad, KNeighborsClassifier)
    with pytest.raises(ColourGymError, match="a callable or a 'module:attr' string"):
        register_learner("number", 42)
    with pytest.raises(ColourGymError, match="give 'module:attr'"):
        register_learner("no-colon", "sklearn.neighbors.KNeighborsClassifier")
    registered(register_learner, LEARNERS, "gone", "no_such_module_here:Thing")
    with pytest.raises(ColourGymError, match="cannot import 'no_such_module_here'"):
        make_learner("gone")
    registered(register_learner, LEARNERS, "typo", "sklearn.neighbors:KNeighboursClassifier")
    with pytest.raises(ColourGymError, match="has no 'KNeighboursClassifier'"):
        make_learner("typo")
    with pytest.raises(ColourGymError, match="was not registered by a user"):
        LEARNERS.unregister("knn")
    registered(register_learner, LEARNERS, "mine", KNeighborsClassifier(n_neighbors=2),
               override=True)  # fmt: skip
    assert make_learner("mine").n_neighbors == 2


def test_an_estimator_instance_runs_where_a_name_does():
    dataset = _dataset()
    by_name = run_curve(dataset, "knn", "random", 3, 6)
    by_instance = run_curve(dataset, make_learner("knn"), "random", 3, 6)
    assert by_name == by_instance


def _dataset():
    from colourgym.bench._dataset import make_datasets
    from colourgym.envs._objects import ObjectSource
    from colourgym.scene import make_scenario

    source = ObjectSource(make_scenario("totems"), "features")
    try:
        return make_datasets(source, {"person": make_oracle("person")}, 0, n_pool=20,
                             n_test=20)["person"]  # fmt: skip
    finally:
        source.close()


def test_a_strategy_of_ones_own_asks_what_it_says(registered):
    registered(register_strategy, STRATEGIES, "brightest", Brightest)
    assert isinstance(make_strategy("brightest", random_state=0), Brightest)
    dataset = _dataset()
    steps = run_curve(dataset, "knn", "brightest", 0, 5)
    asked = [s.query for s in steps]
    brightness = dataset.X_pool.sum(axis=1)
    # The first question is every strategy's same random pick (paired runs); then its own.
    order = [int(i) for i in np.argsort(-brightness, kind="stable") if i != asked[0]]
    assert asked[1:] == order[:4]


def test_a_person_of_ones_own(registered):
    from colourgym.oracle import SimulatedPerson

    def careful(**options):
        return SimulatedPerson(lapse=0.0, **options)

    registered(register_oracle, ORACLES, "careful", careful, doc="never slips")
    assert "careful" in ORACLES and ORACLES.describe()["careful"] == "never slips"
    assert isinstance(make_oracle("careful"), SimulatedPerson)


def test_a_suite_of_ones_own_by_name_in_python_and_the_command_line(registered, tmp_path,
                                                                     capsys):  # fmt: skip
    registered(register_suite, SUITES, "tiny", make_suite("quick", learners=("spheres",),
                                                          **SMALL))  # fmt: skip
    suite = make_suite("tiny", n_seeds=1)
    assert suite.name == "tiny" and suite.n_seeds == 1 and suite.learners == ("spheres",)
    assert main(["bench", "--suite", "tiny", "--quiet", "--out", str(tmp_path / "r")]) == 0
    assert "tiny" in (tmp_path / "r" / "manifest.json").read_text()
    path = tmp_path / "file.toml"
    path.write_text('[suite]\nname = "whatever"\nlearners = ["spheres"]\nn_seeds = 1\n'
                    'budget = 3\nn_pool = 10\nn_test = 10\ncheckpoints = [3]\n'
                    'obs_mode = "features"\n')  # fmt: skip
    registered(register_suite, SUITES, "from-file", path)
    assert make_suite("from-file").name == "from-file"
    with pytest.raises(ColourGymError, match="a suite entry is"):
        register_suite("bad", 42)


@pytest.mark.slow
def test_registrations_reach_the_workers(registered):
    """A worker process imports colourgym afresh: the bench sends it what users registered."""
    registered(register_learner, LEARNERS, "sk-knn", "sklearn.neighbors:KNeighborsClassifier")
    registered(register_strategy, STRATEGIES, "brightest", Brightest)
    suite = make_suite("quick", learners=("sk-knn", "spheres"),
                       strategies=("brightest", "random"),
                       learner_options={"sk-knn": {"n_neighbors": 1}}, **SMALL)  # fmt: skip
    here, _ = run_suite(suite, workers=1)
    there, _ = run_suite(suite, workers=2)
    assert here == there and {r["learner"] for r in there} == {"sk-knn", "spheres"}


def test_plugins_install_in_another_registry_state(registered):
    registered(register_learner, LEARNERS, "knn-3", KNeighborsClassifier(n_neighbors=3))
    plugins = user_plugins()
    LEARNERS.unregister("knn-3")
    assert "knn-3" not in list_learners()
    install_plugins(plugins)  # as a worker does
    assert make_learner("knn-3").n_neighbors == 3


@pytest.mark.slow
def test_the_guides_example_runs(docs):
    code = docs.block("guide/extend.md", "python", "register_learner")
    namespace = {"__name__": "__main__"}  # as a user's script
    try:
        exec(compile(code, "extend.md", "exec"), namespace)
        rows = namespace["rows"]
        assert {r["learner"] for r in rows} == {"nn-1", "paper-knn"}
        assert {r["strategy"] for r in rows} == {"brightest", "random"}
    finally:
        for registry, name in ((LEARNERS, "nn-1"), (LEARNERS, "my-forest"),
                               (STRATEGIES, "brightest"), (SUITES, "nn-1-dusk")):  # fmt: skip
            if name in registry._user:
                registry.unregister(name)


def test_a_learner_that_cannot_fit_one_answer_is_one_line(registered, capsys):
    registered(register_learner, LEARNERS, "knn-7", KNeighborsClassifier(n_neighbors=7))
    with pytest.raises(
        ColourGymError,
        match=r"learner 'knn-7' with strategy 'random' failed at "
        r"answer 1 \(1 name so far\): ValueError: Expected n_neighbors",
    ):
        run_curve(_dataset(), "knn-7", "random", 0, 3)
    argv = ["bench", "--learners", "knn-7", "--strategies", "random", "--seeds", "1",
            "--budget", "3", "--obs-mode", "features", "--quiet"]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "failed at answer 1" in err and "Traceback" not in err
