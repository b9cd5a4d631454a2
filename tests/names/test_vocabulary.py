import pytest

from colourgym.names import (
    BASIC11,
    PAPER9,
    ROBOTX,
    custom_vocabulary,
    list_vocabularies,
    make_vocabulary,
)
from colourgym.utils import ColourGymError


def test_paper9_is_the_papers_nine_classes():
    assert set(PAPER9.terms) == {
        "grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow",
    }  # fmt: skip
    assert len(BASIC11) == 11


# Realistic answers, as people type them, with the paper9 class and how it was read.
ANSWERS = [
    ("red", "red", "exact"),
    ("  Red. ", "red", "exact"),
    ("GRAY", "grey", "alias"),
    ("purple", "violet", "alias"),
    ("black", "grey", "alias"),
    ("pink", "red", "alias"),
    ("navy", "blue", "alias"),
    ("maroon", "red", "alias"),
    ("lavender", "violet", "alias"),
    ("blue?", "blue", "alias"),
    ("light blue", "blue", "modified"),
    ("Dark Green", "green", "modified"),
    ("pale yellow", "yellow", "modified"),
    ("sky blue", "blue", "modified"),
    ("navy blue", "blue", "modified"),
    ("kind of blue", "blue", "modified"),
    ("off-white", "white", "modified"),
    ("reddish", "red", "modified"),
    ("bluish", "blue", "modified"),
    ("yellowy", "yellow", "modified"),
    ("orangey", "orange", "modified"),
    ("grey-ish", "grey", "modified"),
    ("purpleish", "violet", "modified"),
    ("blue-green", "green", "compound"),
    ("blue green", "green", "compound"),
    ("greenish blue", "blue", "compound"),
    ("Purplish-blue", "blue", "compound"),
    ("yellow-orange", "orange", "compound"),
    ("teal blue", "blue", "compound"),
    ("yelow", "yellow", "spelling"),
    ("purpel", "violet", "spelling"),
    ("bleu", "blue", "spelling"),
    ("oragne", "orange", "spelling"),
    ("greem", "green", "spelling"),
    ("brwn", "brown", "spelling"),
    ("violett", "violet", "spelling"),
]


@pytest.mark.parametrize("answer, expected, how", ANSWERS)
def test_read_accepts_realistic_answers(answer, expected, how):
    reading = PAPER9.read(answer)
    assert (reading.term, reading.how, reading.refusal) == (expected, how, None)
    assert reading.index == PAPER9.terms.index(expected)
    assert PAPER9.normalise(answer) == expected


@pytest.mark.parametrize("answer", ["not sure", "Not sure.", "I don't know", "dunno?", "?", "idk"])
def test_not_sure_is_an_abstention(answer):
    reading = PAPER9.read(answer)
    assert reading.abstained and reading.term is None and reading.refusal == "abstained"
    with pytest.raises(ColourGymError, match="abstention, not a name.*valid names: grey, blue"):
        PAPER9.normalise(answer)


# Garbage and answers that name no single class, with the reason given.
REFUSALS = [
    ("", "empty"),
    ("42", "no words"),
    ("asdf", "'asdf' names no colour"),
    ("the ball", "'ball' names no colour"),
    ("light", "modifiers but no colour name"),
    ("red and blue", "more than one colour"),
    ("red or orange", "more than one colour"),
    ("not red", "what the colour is not"),
    ("teal", "between blue and green"),
    ("chartreuse-ish", "between yellow and green"),
    ("gren", "misspelling of green or grey"),
    ("blue banana", "'banana' is not a colour word"),
]


@pytest.mark.parametrize("answer, reason", REFUSALS)
def test_read_refuses_garbage_with_the_reason(answer, reason):
    reading = PAPER9.read(answer)
    assert reading.term is None and not reading.abstained
    assert reason in reading.refusal
    with pytest.raises(ColourGymError, match="valid names: grey, blue, brown") as err:
        PAPER9.normalise(answer)
    assert reason in str(err.value) and "\n" not in str(err.value)


def test_normalise_refuses_non_text():
    with pytest.raises(ColourGymError, match="must be text"):
        PAPER9.normalise(3)


def test_a_vocabulary_decides_what_a_word_means():
    assert BASIC11.normalise("violet") == "purple" and PAPER9.normalise("violet") == "violet"
    assert BASIC11.normalise("pink") == "pink" and PAPER9.normalise("pink") == "red"
    assert ROBOTX.normalise("orange") == "red" and ROBOTX.normalise("light grey") == "black"
    # two words of one class are not "more than one colour" there
    assert ROBOTX.normalise("red or orange") == "red"


def test_custom_vocabulary_maps_words_to_classes():
    buoys = custom_vocabulary(
        "buoys", {"danger": ["red", "orange", "pink"], "safe": ["green"], "other": ["blue"]}
    )
    assert buoys.terms == ("danger", "safe", "other")
    assert buoys.normalise("Light Orange") == "danger"
    assert buoys.normalise("greenish") == "safe"
    assert buoys.index("SAFE") == 1
    assert make_vocabulary({"a": ["red"], "b": ["blue"]}).terms == ("a", "b")
    with pytest.raises(ColourGymError, match="given to both 'a' and 'b'"):
        custom_vocabulary("bad", {"a": ["red"], "b": ["Red"]})
    with pytest.raises(ColourGymError, match="distinct"):
        make_vocabulary({})


def test_vocabularies_compare_and_hash_by_value():
    again = custom_vocabulary("robotx", {t: [] for t in ROBOTX.terms})
    assert again != ROBOTX
    assert hash(PAPER9) == hash(make_vocabulary("paper9"))
    assert {PAPER9: 1}[make_vocabulary("paper9")] == 1


def test_registry():
    assert list_vocabularies() == ["basic11", "paper9", "robotx"]
    assert make_vocabulary("paper9") is PAPER9
    with pytest.raises(ColourGymError, match="valid vocabularies: basic11, paper9, robotx"):
        make_vocabulary("klingon")
