import io

import numpy as np
import pytest

from colourgym.oracle import BudgetExhausted, TerminalPerson, make_oracle
from colourgym.scene._totems import TotemsConfig, sample_totems
from colourgym.utils import ColourGymError


@pytest.fixture
def scene(rng):
    return sample_totems(rng, TotemsConfig(n_totems=(2, 2), colours=("red",), paint_jitter=0.0))


def test_terminal_refuses_unknown_words_lists_the_names_and_asks_again(scene, tmp_path):
    out = io.StringIO()
    person = make_oracle(
        "terminal", stream=io.StringIO("banana\nteal\nLight Blue\n"), out=out,
        image_dir=str(tmp_path),
    )  # fmt: skip
    pixels = np.tile(np.array([30, 60, 200], np.uint8), (4, 4, 1))
    answer = person.ask(scene, scene.objects[1], pixels=pixels)
    assert (answer.text, answer.term, answer.question) == ("Light Blue", "blue", 1)
    assert answer.response_time >= 0 and person.questions_asked == 1
    shown = out.getvalue()
    assert shown.count("Question 1: what colour is object 1 (totem)?") == 3
    assert (
        "'banana' is not one of the names (the word 'banana' names no colour); "
        "valid names: grey, blue, brown, green, orange, red, violet, white, yellow" in shown
    )
    assert "lies between blue and green" in shown
    assert (tmp_path / "question-0001.png").read_bytes().startswith(b"\x89PNG")


def test_terminal_not_sure_is_an_abstention_unless_a_name_is_needed(scene):
    person = TerminalPerson(stream=io.StringIO("not sure\nnot sure\nred\n"), out=io.StringIO())
    assert person.ask(scene, 0).abstained
    assert person.answer(scene, [scene.objects[0]], np.random.default_rng(0)) == ["red"]
    assert person.questions_asked == 2


def test_terminal_input_ending_or_too_many_refusals_is_an_error(scene):
    with pytest.raises(ColourGymError, match="the input ended"):
        TerminalPerson(stream=io.StringIO(""), out=io.StringIO()).ask(scene, 0)
    stubborn = TerminalPerson(stream=io.StringIO("x\n" * 5), out=io.StringIO(), max_tries=3)
    with pytest.raises(ColourGymError, match="after 3 tries; valid names: grey"):
        stubborn.ask(scene, 0)


def test_terminal_budget_stops_before_asking(scene):
    stream = io.StringIO("red\nred\nred\n")
    person = TerminalPerson(stream=stream, out=io.StringIO(), budget=1)
    with pytest.raises(BudgetExhausted, match="budget of 1"):
        person.answer(scene, None, np.random.default_rng(0))
    assert stream.tell() == 0 and person.questions_asked == 0
    with pytest.raises(ColourGymError, match="only by asking"):
        person.true_names(scene)
