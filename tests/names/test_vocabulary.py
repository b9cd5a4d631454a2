import pytest

from colourgym.names import BASIC11, PAPER9, list_vocabularies, make_vocabulary
from colourgym.utils import ColourGymError


def test_paper9_is_the_papers_nine_classes():
    assert set(PAPER9.terms) == {
        "grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow",
    }  # fmt: skip
    assert len(BASIC11) == 11


@pytest.mark.parametrize(
    "answer, expected",
    [("red", "red"), ("  Red. ", "red"), ("GRAY", "grey"), ("purple", "violet"), ("black", "grey")],
)
def test_normalise_accepts_variants(answer, expected):
    assert PAPER9.normalise(answer) == expected


@pytest.mark.parametrize("answer", ["chartreuse-ish", "", "blue green"])
def test_normalise_refuses_with_the_valid_names(answer):
    with pytest.raises(ColourGymError, match="valid names: grey, blue"):
        PAPER9.normalise(answer)


def test_normalise_refuses_non_text():
    with pytest.raises(ColourGymError, match="must be text"):
        PAPER9.normalise(3)


def test_registry():
    assert list_vocabularies() == ["basic11", "paper9"]
    assert make_vocabulary("paper9") is PAPER9
    with pytest.raises(ColourGymError, match="valid vocabularies: basic11, paper9"):
        make_vocabulary("klingon")
