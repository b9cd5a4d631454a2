"""Colour vocabularies and the normaliser that turns a free-text answer into a label.

A person asked "what colour is it?" rarely types exactly one of the robot's class names. They
say "Light blue", "gray", "purple" where the robot knows "violet", "blue-green", "reddish",
"yelow", or "not sure". :meth:`Vocabulary.read` turns such an answer into a class, an
abstention, or a refusal that says why and lists the valid names.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from colourgym.utils._errors import ColourGymError
from colourgym.utils._registry import Registry

#: Berlin and Kay's eleven basic colour terms.
BASIC_TERMS = (
    "black", "white", "red", "green", "yellow", "blue", "brown", "purple", "pink", "orange", "grey",
)  # fmt: skip

#: Colour words that are not basic terms but name one basic term without doubt. The naming
#: data (:mod:`colourgym.names._xkcd`) maps survey names by the same table.
COLOUR_WORDS: dict[str, str] = {
    "gray": "grey", "navy": "blue", "sapphire": "blue", "azul": "blue", "darkblue": "blue",
    "indigo": "purple", "violet": "purple", "lilac": "purple", "liliac": "purple",
    "lavender": "purple", "lavendar": "purple", "plum": "purple", "eggplant": "purple",
    "purply": "purple", "burple": "purple",
    "maroon": "red", "burgundy": "red", "wine": "red", "blood": "red", "carmine": "red",
    "ruby": "red", "claret": "red", "orangered": "red", "scarlet": "red", "crimson": "red",
    "rose": "pink", "salmon": "pink", "fuchsia": "pink", "pinky": "pink", "rosa": "pink",
    "peach": "orange", "tangerine": "orange", "orangeish": "orange", "amber": "orange",
    "tan": "brown", "umber": "brown", "sienna": "brown", "siena": "brown", "chocolate": "brown",
    "cocoa": "brown", "cinnamon": "brown", "leather": "brown", "poo": "brown", "poop": "brown",
    "olive": "green", "lime": "green", "mint": "green", "sage": "green", "fern": "green",
    "darkgreen": "green", "algae": "green", "camo": "green", "swamp": "green", "emerald": "green",
    "gold": "yellow", "mustard": "yellow", "canary": "yellow", "dandelion": "yellow",
    "custard": "yellow", "straw": "yellow", "lemon": "yellow",
    "cream": "white", "creme": "white", "ivory": "white",
    "cement": "grey", "putty": "grey", "silver": "grey", "charcoal": "grey",
}  # fmt: skip

#: Colour words people use for colours between basic terms; an answer with only such a word
#: is refused (asking again for one of the vocabulary's names), never guessed.
BETWEEN_WORDS: dict[str, str] = {
    "teal": "blue and green", "turquoise": "blue and green", "aqua": "blue and green",
    "cyan": "blue and green", "aquamarine": "blue and green",
    "chartreuse": "yellow and green", "magenta": "pink and purple", "mauve": "pink and purple",
    "beige": "white, yellow and brown", "khaki": "yellow, green and brown",
    "ochre": "yellow and brown", "bronze": "brown and orange", "copper": "brown and orange",
    "coral": "pink and orange", "rust": "red, orange and brown",
}  # fmt: skip

#: Answers meaning "I cannot say": an abstention, not a refusal.
ABSTENTIONS = frozenset(
    {
        "not sure", "unsure", "no idea", "dont know", "don't know", "i dont know",
        "i don't know", "idk", "dunno", "cant tell", "can't tell", "cannot tell", "pass",
        "skip", "?", "??", "???", "no clue", "not certain", "hard to say",
    }
)  # fmt: skip

#: Words that qualify a colour name without changing its basic term.
MODIFIERS = frozenset(
    {
        "light", "dark", "pale", "bright", "deep", "very", "dull", "pastel", "neon", "dusty",
        "vivid", "muted", "medium", "mid", "faded", "dim", "rich", "strong", "soft", "hot",
        "kind", "sort", "of", "kinda", "sorta", "a", "bit", "little", "slightly", "quite",
        "mostly", "more", "like", "maybe", "probably", "its", "it's", "it", "is", "the",
        "colour", "color", "ish", "baby", "royal", "sky", "navy", "forest", "grass", "blood",
        "lemon", "fire", "brick", "sea", "off",
    }
)  # fmt: skip

_NEGATIONS = frozenset({"not", "no", "never", "isnt", "isn't", "nor"})
_CONJUNCTIONS = frozenset({"and", "or", "with", "plus", "but", "/", "&", ","})
_WORD = re.compile(r"[a-z']+|[/&,?]")


@dataclass(frozen=True)
class Reading:
    """What a free-text answer says, as read against one vocabulary.

    Attributes
    ----------
    text
        The answer as given.
    term
        The vocabulary term it names, or ``None`` if it was refused or an abstention.
    index
        Class index of ``term`` in the vocabulary, or ``None``.
    abstained
        Whether the answer says the person cannot tell ("not sure").
    refusal
        Why the answer names no term (``None`` when it does). An abstention's refusal is
        ``"abstained"``.
    how
        How the term was found: ``"exact"``, ``"alias"``, ``"modified"`` (light, dark, -ish),
        ``"compound"`` (blue-green, named by its head, the last word), ``"spelling"`` (a
        misspelling corrected), or ``""``.
    """

    text: str
    term: str | None
    index: int | None
    abstained: bool = False
    refusal: str | None = None
    how: str = ""

    @property
    def ok(self) -> bool:
        """Whether the answer names a term."""
        return self.term is not None


def _edit_distance(a: str, b: str) -> int:
    """Damerau-Levenshtein (optimal string alignment) distance between two words."""
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb))
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                cur[j] = min(cur[j], prev2[j - 2] + 1)
        prev2, prev = prev, cur
    return prev[-1]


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
    aliases: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        terms = tuple(" ".join(str(t).lower().split()) for t in self.terms)
        if not terms or len(set(terms)) != len(terms) or "" in terms:
            raise ColourGymError(
                f"a vocabulary needs distinct, non-empty terms, got {tuple(self.terms)}"
            )
        aliases = {" ".join(k.lower().split()): v for k, v in dict(self.aliases).items()}
        bad = {k: v for k, v in aliases.items() if v not in terms}
        if bad:
            raise ColourGymError(
                f"aliases {bad} point outside the vocabulary; valid terms: {', '.join(terms)}"
            )
        object.__setattr__(self, "terms", terms)
        object.__setattr__(self, "aliases", aliases)

    def __len__(self) -> int:
        return len(self.terms)

    def __hash__(self) -> int:
        return hash((self.name, self.terms, tuple(sorted(self.aliases.items()))))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Vocabulary):
            return NotImplemented
        return (self.name, self.terms, dict(self.aliases)) == (
            other.name, other.terms, dict(other.aliases),
        )  # fmt: skip

    def index(self, term: str) -> int:
        """Class index of a term of this vocabulary (any answer :meth:`normalise` accepts)."""
        return self.terms.index(self.normalise(term))

    def basic_term_classes(self) -> dict[str, str]:
        """The class each of the eleven basic terms falls in; missing ones are left out."""
        out = {}
        for basic in BASIC_TERMS:
            term = self._lookup(basic)
            if term is not None:
                out[basic] = term
        return out

    def _lookup(self, word: str) -> str | None:
        """The term one word or phrase names directly: a term, an alias or a colour word."""
        if word in self.terms:
            return word
        if word in self.aliases:
            return self.aliases[word]
        basic = COLOUR_WORDS.get(word)
        if basic is not None and basic != word:
            return self._lookup(basic)
        return None

    def _known_words(self) -> list[str]:
        words = set(self.terms) | set(self.aliases) | set(BASIC_TERMS) | set(COLOUR_WORDS)
        return sorted(w for w in words if " " not in w and self._lookup(w) is not None)

    def _stem(self, word: str) -> tuple[str | None, str]:
        """The term a single word names and how (exact, -ish/-y, misspelling), or why not."""
        hit = self._lookup(word)
        if hit is not None:
            return hit, "exact"
        for suffix in ("ish", "ey", "y"):
            if word.endswith(suffix) and len(word) > len(suffix) + 2:
                stem = word[: -len(suffix)]
                for cand in (stem, stem + "e", stem[:-1] if stem[-1:] == stem[-2:-1] else stem):
                    hit = self._lookup(cand)
                    if hit is not None:
                        return hit, "modified"
        if len(word) >= 4:
            limit = 1 if len(word) <= 5 else 2
            scored = sorted((_edit_distance(word, w), w) for w in self._known_words())
            best = [w for d, w in scored if d == scored[0][0] and d <= limit]
            targets = sorted({str(self._lookup(w)) for w in best})
            if len(targets) == 1:
                return targets[0], "spelling"
            if targets:
                return None, f"{word!r} could be a misspelling of {' or '.join(targets)}"
        return None, ""

    def _refuse(self, answer: str, reason: str) -> Reading:
        return Reading(text=answer, term=None, index=None, refusal=reason)

    def read(self, answer: str) -> Reading:
        """Read a free-text answer: the term it names, an abstention, or why it names none.

        Case, spacing and punctuation are ignored; aliases and colour words (navy, maroon)
        are followed; modifiers (light, dark, pale, -ish, -y) are dropped; a compound
        (blue-green, greenish blue) is named by its head, the last colour word, as in
        English and in the XKCD survey's mapping; one or two letters' misspelling of a known
        word is corrected when it is unambiguous. Answers such as "not sure" are abstentions.
        Anything else is refused with the reason.

        Parameters
        ----------
        answer
            What the person said or typed.

        Returns
        -------
        Reading
            The reading; never raises for text input.

        Raises
        ------
        ColourGymError
            If ``answer`` is not text.
        """
        if not isinstance(answer, str):
            raise ColourGymError(f"a colour name must be text, got {type(answer).__name__}")
        cleaned = " ".join(answer.strip().lower().replace("’", "'").split())
        cleaned = cleaned.strip(' .!"')
        if cleaned in ABSTENTIONS or cleaned.rstrip("?. ") in ABSTENTIONS:
            return Reading(answer, None, None, abstained=True, refusal="abstained")
        if not cleaned:
            return self._refuse(answer, "the answer is empty")
        direct = self._lookup(cleaned)
        if direct is not None:
            how = "exact" if cleaned in self.terms else "alias"
            return Reading(answer, direct, self.terms.index(direct), how=how)
        words = _WORD.findall(cleaned.replace("-", " "))
        if not words:
            return self._refuse(answer, "the answer has no words")
        if any(w in _NEGATIONS for w in words):
            return self._refuse(answer, "it says what the colour is not")
        found: list[tuple[str, str, str]] = []  # (word, term, how)
        between: list[str] = []
        unknown: list[str] = []
        notes: list[str] = []
        words = [w for w in words if w != "?"] or words
        for word in words:
            if word in _CONJUNCTIONS:
                found.append((word, "", "conjunction"))
                continue
            if word in MODIFIERS and (len(words) > 1 or self._lookup(word) is None):
                continue  # "light", and "navy" in "navy blue": a modifier here
            term, how = self._stem(word)
            if term is not None:
                found.append((word, term, how))
            elif word in BETWEEN_WORDS:
                between.append(word)
            else:
                unknown.append(word)
                if how:
                    notes.append(how)
        colours = [(w, t, h) for w, t, h in found if h != "conjunction"]
        joined = any(h == "conjunction" for _, _, h in found)
        if notes:
            return self._refuse(answer, f"{notes[0]}; type it again")
        if unknown and not colours:
            what = "one of the words" if len(unknown) > 1 else "the word"
            return self._refuse(answer, f"{what} {', '.join(map(repr, unknown))} names no colour")
        if unknown:
            return self._refuse(answer, f"{', '.join(map(repr, unknown))} is not a colour word")
        if between and not colours:
            word = between[0]
            return self._refuse(answer, f"{word!r} lies between {BETWEEN_WORDS[word]}; say which")
        if not colours:
            return self._refuse(answer, "it has modifiers but no colour name")
        if joined and len({t for _, t, _ in colours}) > 1:
            return self._refuse(answer, "it names more than one colour")
        head_word, term, how = colours[-1]
        if len(colours) > 1 or between:
            how = "compound"
        elif how == "exact" and len(words) > 1:
            how = "modified"
        elif how == "exact":
            how = "alias"
        return Reading(answer, term, self.terms.index(term), how=how)

    def normalise(self, answer: str) -> str:
        """Turn a free-text answer into one of :attr:`terms`, or refuse it clearly.

        See :meth:`read` for what is accepted.

        Raises
        ------
        ColourGymError
            If the answer names no term of the vocabulary (an abstention included); the
            one-line message says why and lists the valid terms.
        """
        reading = self.read(answer)
        if reading.term is not None:
            return reading.term
        reason = "that is an abstention, not a name" if reading.abstained else reading.refusal
        raise ColourGymError(
            f"{answer!r} is not a colour name of vocabulary {self.name!r} ({reason}); "
            f"valid names: {', '.join(self.terms)}"
        )


def custom_vocabulary(name: str, classes: Mapping[str, Iterable[str]]) -> Vocabulary:
    """A user-defined vocabulary: each class with the words that name it.

    Parameters
    ----------
    name
        What to call the vocabulary.
    classes
        Class name to the words (basic terms, colour words, synonyms) that fall in it, in
        class-index order, e.g. ``{"danger": ["red", "orange"], "safe": ["green"]}``.

    Returns
    -------
    Vocabulary
        With ``terms`` the class names and the words as aliases.

    Raises
    ------
    ColourGymError
        If a word is given to two classes.
    """
    aliases: dict[str, str] = {}
    for cls, words in classes.items():
        if isinstance(words, str):
            words = [words]
        for word in words:
            key = " ".join(str(word).lower().split())
            if key in aliases and aliases[key] != cls:
                raise ColourGymError(
                    f"word {word!r} is given to both {aliases[key]!r} and {cls!r}; "
                    "each word may name one class"
                )
            aliases[key] = cls
    return Vocabulary(name=name, terms=tuple(classes), aliases=aliases)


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

#: The colours of RobotX course elements (totems, buoys, light sequences), with the other
#: basic terms folded into the nearest course colour a crew would call out.
ROBOTX = custom_vocabulary(
    "robotx",
    {
        "red": ["red", "pink", "orange"],
        "green": ["green"],
        "blue": ["blue", "purple", "violet"],
        "yellow": ["yellow"],
        "black": ["black", "grey", "gray", "brown"],
        "white": ["white"],
    },
)

VOCABULARIES: Registry[Vocabulary] = Registry("vocabulary")
VOCABULARIES.add("paper9", lambda: PAPER9, doc="The seed paper's nine classes.")
VOCABULARIES.add("basic11", lambda: BASIC11, doc="Berlin and Kay's eleven basic colour terms.")
VOCABULARIES.add("robotx", lambda: ROBOTX, doc="RobotX course colours: six classes.")


def make_vocabulary(name: str | Vocabulary | Mapping[str, Iterable[str]]) -> Vocabulary:
    """Return a vocabulary: registered by name, a :class:`Vocabulary`, or user-defined.

    Parameters
    ----------
    name
        A registered name, a :class:`Vocabulary` (passed through), or a mapping of class names
        to their words (see :func:`custom_vocabulary`), named ``"custom"``.
    """
    if isinstance(name, Vocabulary):
        return name
    if isinstance(name, Mapping):
        return custom_vocabulary("custom", name)
    return VOCABULARIES.make(name)


def list_vocabularies() -> list[str]:
    """Names of the registered vocabularies."""
    return VOCABULARIES.names()
