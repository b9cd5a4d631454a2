"""Names stage: vocabularies, synonyms, naming data and the answer normaliser."""

from colourgym.names._vocabulary import (
    BASIC11,
    BASIC_TERMS,
    PAPER9,
    Vocabulary,
    list_vocabularies,
    make_vocabulary,
)
from colourgym.names._xkcd import NamingData, head_term, xkcd_naming_data

__all__ = [
    "BASIC11",
    "BASIC_TERMS",
    "PAPER9",
    "NamingData",
    "Vocabulary",
    "head_term",
    "list_vocabularies",
    "make_vocabulary",
    "xkcd_naming_data",
]
