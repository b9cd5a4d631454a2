"""Human naming data: the XKCD colour survey centroids, mapped to basic terms.

``matplotlib.colors.XKCD_COLORS`` holds the centroid of each of 949 names given in the XKCD
colour survey (CC0). A name is mapped to a basic term by its head (last) word, or by a hand list
of heads that are unambiguous (navy is blue, maroon is red). Names whose head is not clearly one
basic term (teal, turquoise, beige...) are left out. The survey ran on uncalibrated monitors, so
"white" and "black" exist only near #FFFFFF and #000000; neutral anchor points (L* >= 92 white,
L* <= 25 black) stand in for real white and black surfaces. Grey anchors along the neutral axis
between them (L* 35-80) keep those dense anchors from outvoting the survey's few neutral greys,
so a mid or dark grey card is called grey, as people call it, not white or black; with them the
held-out agreement is unchanged (87.3 %) and grey's recall rises from 43 % to 50 %.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from colourgym.names._vocabulary import BASIC_TERMS
from colourgym.utils._errors import require

#: Head words that are not basic terms but name one basic term without doubt.
EXTRA_HEADS: dict[str, str] = {
    "gray": "grey", "navy": "blue", "sapphire": "blue", "azul": "blue", "darkblue": "blue",
    "indigo": "purple", "violet": "purple", "lilac": "purple", "liliac": "purple",
    "lavender": "purple", "lavendar": "purple", "plum": "purple", "eggplant": "purple",
    "purply": "purple", "burple": "purple",
    "maroon": "red", "burgundy": "red", "wine": "red", "blood": "red", "carmine": "red",
    "ruby": "red", "claret": "red", "orangered": "red",
    "rose": "pink", "salmon": "pink", "fuchsia": "pink", "pinky": "pink", "rosa": "pink",
    "peach": "orange", "tangerine": "orange", "orangeish": "orange",
    "tan": "brown", "umber": "brown", "sienna": "brown", "siena": "brown", "chocolate": "brown",
    "cocoa": "brown", "cinnamon": "brown", "leather": "brown", "poo": "brown", "poop": "brown",
    "olive": "green", "lime": "green", "mint": "green", "sage": "green", "fern": "green",
    "darkgreen": "green", "algae": "green", "camo": "green", "swamp": "green",
    "gold": "yellow", "mustard": "yellow", "canary": "yellow", "dandelion": "yellow",
    "custard": "yellow", "straw": "yellow",
    "cream": "white", "creme": "white",
    "cement": "grey", "putty": "grey",
}  # fmt: skip

#: Lightness limits of the neutral anchors.
WHITE_MIN_L = 92.0
BLACK_MAX_L = 25.0

#: Lightness of the white, grey and black anchors (each a 3 x 3 grid of a*, b* in -3..3).
WHITE_LEVELS = (92.0, 95.0, 98.0, 100.0)
GREY_LEVELS = (35.0, 50.0, 65.0, 80.0)
BLACK_LEVELS = (0.0, 8.0, 16.0, 25.0)


@dataclass(frozen=True, eq=False)
class NamingData:
    """Named colour samples in CIELAB (D65).

    Attributes
    ----------
    lab
        Sample colours, shape ``(n, 3)``.
    terms
        The basic term of each sample, shape ``(n,)``.
    names
        The survey name of each sample (``"anchor"`` for neutral anchors).
    """

    lab: np.ndarray
    terms: np.ndarray
    names: tuple[str, ...]


def head_term(name: str) -> str | None:
    """The basic term a survey name maps to by its head word, or ``None``."""
    head = name.replace("xkcd:", "").split()[-1]
    if head in BASIC_TERMS:
        return head
    return EXTRA_HEADS.get(head)


@lru_cache(maxsize=1)
def xkcd_naming_data(anchors: bool = True) -> NamingData:
    """The XKCD survey centroids mapped to basic terms, with neutral anchors.

    Parameters
    ----------
    anchors
        Add neutral white (L* 92-100), grey (L* 35-80) and black (L* 0-25) anchor samples.
    """
    colour = require("colour", "colour-science")
    from matplotlib.colors import XKCD_COLORS, to_rgb

    names, terms, rgbs = [], [], []
    for name, hexcode in XKCD_COLORS.items():
        term = head_term(name)
        if term is None:
            continue
        names.append(name.replace("xkcd:", ""))
        terms.append(term)
        rgbs.append(to_rgb(hexcode))
    lab = colour.XYZ_to_Lab(colour.sRGB_to_XYZ(np.array(rgbs)))
    if anchors:
        grid = np.array([(a, b) for a in (-3.0, 0.0, 3.0) for b in (-3.0, 0.0, 3.0)])
        extra = []
        levels = (
            [(v, "white") for v in WHITE_LEVELS] + [(v, "grey") for v in GREY_LEVELS]
            + [(v, "black") for v in BLACK_LEVELS]
        )  # fmt: skip
        for lightness, term in levels:
            for a, b in grid:
                extra.append((lightness, a, b))
                terms.append(term)
                names.append("anchor")
        lab = np.vstack([lab, np.array(extra)])
    return NamingData(lab=lab, terms=np.array(terms), names=tuple(names))
