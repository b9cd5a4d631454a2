"""Argument types of ``colourgym``'s options: each reads an option's text or refuses it.

A refusal is an :class:`argparse.ArgumentTypeError` that says what was expected and what was
given, which the parser prints as one line:
``colourgym: error: argument --rows: expected an integer within 1-100, got 0``.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from typing import Any

#: The largest base seed: seeds are written as 64-bit integers.
MAX_SEED = 2**63 - 1

#: The largest 32-bit seed: the range of ``--seed`` of the deploy and teach commands.
MAX_SEED_32 = 2**32 - 1


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def _describe(lo: int | None, hi: int | None, kind: str) -> str:
    if lo is not None and hi is not None:
        return f"{_article(kind)} {kind} within {lo}-{hi}"
    if lo == 0:
        return f"a non-negative {kind}"
    if lo == 1:
        return f"a positive {kind}"
    if lo is not None:
        return f"{_article(kind)} {kind} >= {lo}"
    if hi is not None:
        return f"{_article(kind)} {kind} <= {hi}"
    return f"{_article(kind)} {kind}"


def integer(
    lo: int | None = None, hi: int | None = None, *, kind: str = "integer"
) -> Callable[[str], int]:
    """An integer within ``lo``-``hi`` (either bound left out: none on that side).

    Parameters
    ----------
    lo, hi
        The smallest and the largest value accepted, both included.
    kind
        What the value is, in the message: ``"integer"``, ``"seed"``, ``"port"``.

    Returns
    -------
    callable
        The argparse type: text to ``int``, or :class:`argparse.ArgumentTypeError` saying
        ``expected an integer within 1-100, got 0`` (or ``got 'x'`` for text that is no
        integer).
    """
    expected = _describe(lo, hi, kind)

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}") from None
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {value}")
        return value

    parse.__name__ = kind
    return parse


def seed(hi: int = MAX_SEED) -> Callable[[str], int]:
    """A seed: an integer within 0-``hi``."""
    return integer(0, hi, kind="seed")


#: A TCP port, 0 being any free one.
port = integer(0, 65535, kind="port")


def number(*, above: float | None = None, below: float | None = None) -> Callable[[str], float]:
    """A finite number strictly between ``above`` and ``below`` (either left out: no bound).

    Returns
    -------
    callable
        The argparse type: text to ``float``, or :class:`argparse.ArgumentTypeError` saying
        ``expected a number within (0, 1), got '1.5'``.
    """
    if above is not None and below is not None:
        expected = f"a number within ({above:g}, {below:g})"
    elif above is not None:
        expected = f"a number > {above:g}"
    elif below is not None:
        expected = f"a number < {below:g}"
    else:
        expected = "a number"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}") from None
        if not (
            math.isfinite(value)
            and (above is None or value > above)
            and (below is None or value < below)
        ):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
        return value

    parse.__name__ = "number"
    return parse


def number_pair(expected: str) -> Callable[[str], tuple[float, float]]:
    """Two comma-separated finite numbers, e.g. ``-6,90``; ``expected`` says what they are.

    Returns
    -------
    callable
        The argparse type: text to ``(float, float)``, or
        :class:`argparse.ArgumentTypeError` saying ``expected <expected>, got '...'``.
    """

    def parse(text: str) -> tuple[float, float]:
        try:
            a, b = (float(v) for v in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}") from None
        if not (math.isfinite(a) and math.isfinite(b)):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
        return a, b

    parse.__name__ = "number pair"
    return parse


def names(text: str) -> tuple[str, ...]:
    """A comma-separated list of names, blanks dropped; at least one."""
    out = tuple(n.strip() for n in text.split(",") if n.strip())
    if not out:
        raise argparse.ArgumentTypeError("expected a comma-separated list of names")
    return out


def options(text: str) -> dict[str, Any]:
    """``key=value,key=value``, each value read as JSON where it parses (numbers, ``true``)."""
    out: dict[str, Any] = {}
    for part in (p for p in text.split(",") if p.strip()):
        if "=" not in part:
            raise argparse.ArgumentTypeError(f"expected key=value pairs, got {part!r}")
        key, value = (s.strip() for s in part.split("=", 1))
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def kelvin_range(text: str) -> str | tuple[float, float]:
    """``LOW-HIGH`` kelvin as ``(low, high)`` (checked where used), or ``"default"``."""
    if text.strip() == "default":
        return "default"
    try:
        lo, hi = (float(v) for v in text.split("-"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected LOW-HIGH kelvin (e.g. 4500-6500) or 'default', got {text!r}"
        ) from None
    return (lo, hi)
