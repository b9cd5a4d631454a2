"""Colour vocabularies and the normaliser that turns a free-text answer into a label."""

from __future__ import annotations

from dataclasses import dataclass, field

from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry

#: Berlin and Kay's eleven basic colour terms.
BASIC_TERMS = (
    "black", "white", "red", "green", "yellow", "blue", "brown", "purple", "pink", "orange", "grey",
)  # fmt: skip


@dataclass(frozen=True)
class Vocabulary:
    """The names a person may answer with, and how other words map onto them.

    Attributes
    ----------
    name
        Registry name.
    terms
        The labels, in class-index order.
    aliases
        Other words (basic terms, synonyms, spellings) mapped to one of ``terms``; a basic
        term missing from the vocabulary maps to the term a person would use instead.
    """

    name: str
    terms: tuple[str, ...]
    aliases: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        bad = {k: v for k, v in self.aliases.items() if v not in self.terms}
        if bad:
            raise ValueError(f"aliases {bad} point outside the vocabulary {self.terms}")

    def __len__(self) -> int:
        return len(self.terms)

    def index(self, term: str) -> int:
        """Class index of a term of this vocabulary."""
        return self.terms.index(self.normalise(term))

    def normalise(self, answer: str) -> str:
        """Turn a free-text answer into one of :attr:`terms`, or refuse it clearly.

        Case, surrounding spaces and a trailing full stop are ignored; aliases are followed.

        Raises
        ------
        ColourGymError
            If the answer names no term of the vocabulary; the message lists the valid terms.
        """
        if not isinstance(answer, str):
            raise ColourGymError(f"a colour name must be text, got {type(answer).__name__}")
        word = " ".join(answer.strip().lower().rstrip(".!").split())
        if word in self.terms:
            return word
        if word in self.aliases:
            return self.aliases[word]
        raise ColourGymError(
            f"{answer!r} is not a colour name of vocabulary {self.name!r}; "
            f"valid names: {', '.join(self.terms)}"
        )


#: The seed paper's nine classes (the ntc.js shades without black).
PAPER9 = Vocabulary(
    name="paper9",
    terms=("grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow"),
    aliases={"gray": "grey", "black": "grey", "purple": "violet", "pink": "red"},
)

#: Berlin and Kay's eleven basic terms.
BASIC11 = Vocabulary(
    name="basic11", terms=BASIC_TERMS, aliases={"gray": "grey", "violet": "purple"}
)

VOCABULARIES: Registry[Vocabulary] = Registry("vocabulary")
VOCABULARIES.add("paper9", lambda: PAPER9, doc="The seed paper's nine classes.")
VOCABULARIES.add("basic11", lambda: BASIC11, doc="Berlin and Kay's eleven basic colour terms.")


def make_vocabulary(name: str | Vocabulary) -> Vocabulary:
    """Return a registered vocabulary by name (a :class:`Vocabulary` passes through)."""
    if isinstance(name, Vocabulary):
        return name
    return VOCABULARIES.make(name)


def list_vocabularies() -> list[str]:
    """Names of the registered vocabularies."""
    return VOCABULARIES.names()
