"""Names stage: vocabularies, synonyms, naming data, the naming model and the normaliser."""

from colourgym.names._model import Agreement, held_out_agreement, soft_naming
from colourgym.names._vocabulary import (
    ABSTENTIONS,
    BASIC11,
    BASIC_TERMS,
    COLOUR_WORDS,
    PAPER9,
    ROBOTX,
    Reading,
    Vocabulary,
    custom_vocabulary,
    list_vocabularies,
    make_vocabulary,
)
from colourgym.names._xkcd import NamingData, head_term, xkcd_naming_data

__all__ = [
    "ABSTENTIONS",
    "BASIC11",
    "BASIC_TERMS",
    "COLOUR_WORDS",
    "PAPER9",
    "ROBOTX",
    "Agreement",
    "NamingData",
    "Reading",
    "Vocabulary",
    "custom_vocabulary",
    "head_term",
    "held_out_agreement",
    "list_vocabularies",
    "make_vocabulary",
    "soft_naming",
    "xkcd_naming_data",
]
