"""One interface for every oracle: ask() returns an answer record; counts and budgets."""

import io

import numpy as np
import pytest

from colourgym.oracle import ORACLES, Answer, BudgetExhausted, Oracle, make_oracle
from colourgym.scene._totems import TotemsConfig, sample_totems
from colourgym.utils import ColourGymError

RED_PIXELS = np.tile(np.array([200, 30, 20], np.uint8), (5, 4, 1))


@pytest.fixture
def scene(rng):
    return sample_totems(
        rng,
        TotemsConfig(n_totems=(3, 3), colours=("red",), paints="vrx-primaries", paint_jitter=0.0),
    )


def _options(name, persona_file=None):
    if name == "fitted":
        return {"path": str(persona_file)}
    return {"stream": io.StringIO("red\n" * 10), "out": io.StringIO()} if name == "terminal" else {}


@pytest.fixture(scope="module")
def persona_file(tmp_path_factory):
    from colourgym.oracle import Persona, save_persona

    return save_persona(tmp_path_factory.mktemp("persona") / "p.json", Persona(lapse=0.0))


@pytest.mark.parametrize("name", ORACLES.names())
def test_every_oracle_answers_a_record_in_its_vocabulary(name, scene, persona_file):
    oracle = make_oracle(name, vocabulary="basic11", **_options(name, persona_file))
    assert isinstance(oracle, Oracle) and oracle.questions_asked == 0
    answer = oracle.ask(scene, 0, np.random.default_rng(1), pixels=RED_PIXELS)
    assert isinstance(answer, Answer) and answer.question == 1
    # red-green deficient people lose the red: a protan sees it dark (brown), a deutan at
    # its full lightness, a mustard on the border of yellow and brown (which side depends on
    # the sampled daylight)
    expected = {"protan": {"brown"}, "deutan": {"yellow", "brown"}}.get(name, {"red"})
    assert answer.term in expected and answer.index == oracle.vocabulary.terms.index(answer.term)
    assert answer.refusal is None and answer.response_time >= 0
    assert oracle.questions_asked == 1


@pytest.mark.parametrize("name", ORACLES.names())
def test_budget_is_never_exceeded(name, scene, persona_file):
    oracle = make_oracle(name, budget=3, **_options(name, persona_file))
    rng = np.random.default_rng(0)
    for i in range(3):
        assert oracle.ask(scene, i, rng, pixels=RED_PIXELS).question == i + 1
    assert oracle.remaining == 0
    with pytest.raises(BudgetExhausted, match="budget of 3 questions is spent"):
        oracle.ask(scene, 0, rng, pixels=RED_PIXELS)
    assert oracle.questions_asked == 3


def test_answer_counts_against_the_budget_and_refuses_a_batch_that_would_exceed_it(scene):
    person = make_oracle("person", budget=4)
    rng = np.random.default_rng(0)
    assert len(person.answer(scene, None, rng)) == 3
    with pytest.raises(BudgetExhausted):
        person.answer(scene, None, rng)  # 3 more would make 6
    assert person.questions_asked == 3 and person.remaining == 1
    assert person.ask(scene, 0, rng).question == 4


def test_counting_without_a_budget(scene):
    person = make_oracle("person")
    rng = np.random.default_rng(0)
    for _ in range(5):
        person.ask(scene, scene.objects[1], rng)
    person.answer(scene, None, rng)
    assert person.questions_asked == 8 and person.remaining is None


@pytest.mark.parametrize("budget", [-1, 2.5, "3", True])
def test_bad_budget_is_refused(budget):
    with pytest.raises(ColourGymError, match="budget must be an int >= 0"):
        make_oracle("person", budget=budget)


@pytest.mark.parametrize("name", ["person", "population", "deutan", "screen"])
def test_same_seed_same_answers(name, scene):
    def run(seed):
        oracle = make_oracle(name)
        rng = np.random.default_rng(seed)
        return [oracle.ask(scene, i % 3, rng, pixels=RED_PIXELS) for i in range(50)]

    assert run(7) == run(7)


def test_different_seeds_give_different_answers_for_a_noisy_person(scene):
    def run(seed):
        oracle = make_oracle("population", member=3)
        rng = np.random.default_rng(seed)
        return [oracle.ask(scene, 0, rng).response_time for _ in range(20)]

    assert run(1) != run(2)


def test_scene_people_need_the_scene_and_the_stream(scene):
    person = make_oracle("person")
    with pytest.raises(ColourGymError, match="pass the scene and the object"):
        person.ask(pixels=RED_PIXELS)
    with pytest.raises(ColourGymError, match="valid indices: 0-2"):
        person.ask(scene, 7, np.random.default_rng(0))
    with pytest.raises(ColourGymError, match="pass rng"):
        person.ask(scene, 0)


def test_screen_person_names_pixels_not_the_scene(scene):
    screen = make_oracle("screen", vocabulary="basic11")
    blue = np.tile(np.array([0.1, 0.2, 0.8]), (3, 3, 1))
    # the scene's object is red, the screen shows blue: the screen person says blue
    assert screen.ask(scene, 0, np.random.default_rng(0), pixels=blue).term == "blue"
    assert screen.names_of_pixels([RED_PIXELS, blue]) == ["red", "blue"]
    with pytest.raises(ColourGymError, match="needs the object's pixels"):
        screen.ask(scene, 0, np.random.default_rng(0))
    with pytest.raises(ColourGymError, match="names displayed pixels"):
        screen.true_names(scene)
    with pytest.raises(ColourGymError, match="last axis of 3"):
        screen.names_of_pixels(np.zeros((4, 4)))
    with pytest.raises(ColourGymError, match="within \\[0, 1\\]"):
        screen.names_of_pixels(np.full((2, 3), 2.0))


@pytest.mark.parametrize(
    "name, options, match",
    [("population", {"member": 100}, "member must be"), ("deutan", {"severity": 2}, "severity"),
     ("screen", {"deficiency": "achromat"}, "valid deficiencies: protan, deutan, tritan"),
     ("protan", {"kind": "x"}, "valid options"), ("zebra", {}, "valid oracles: deutan")],
)  # fmt: skip
def test_registry_refuses_bad_names_and_options(name, options, match):
    with pytest.raises(ColourGymError, match=match):
        make_oracle(name, **options)


def test_every_registered_oracle_is_documented():
    assert all(doc for doc in ORACLES.describe().values())
