"""Whether a learner's input was checked already: the flag :func:`validated_input` sets.

Its own module, so that the learners' base and their private-code speed paths, which each
import the other's pieces, both read it at module level.
"""

from __future__ import annotations

import contextvars

_VALIDATED = contextvars.ContextVar("colourgym_validated_input", default=False)


def input_validated() -> bool:
    """Whether this runs inside :func:`~colourgym.learners.validated_input`."""
    return _VALIDATED.get()
