"""Names that changed: old ones keep working for one release with a warning naming the new.

A renamed class or function stays importable under its old name through the module's
``__getattr__`` (:func:`renamed_attributes`), a renamed keyword argument is still taken
(:func:`renamed_argument`), and a default that will change warns with :class:`FutureWarning`
when the caller left it unset (:data:`UNSET`), as scikit-learn does.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from typing import Any

#: When what is deprecated now goes (the changelog names each).
REMOVED_IN = "the next release"


class _Unset:
    """The default of an argument whose default changes: tells "not given" from any value."""

    _instance: _Unset | None = None

    def __new__(cls) -> _Unset:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "<unset>"

    def __reduce__(self) -> str:
        return "UNSET"


#: The default of an argument whose default value changes in the next release.
UNSET: Any = _Unset()


def warn_deprecated(old: str, new: str, *, stacklevel: int = 3) -> None:
    """Warn that ``old`` is ``new`` now and goes in the next release."""
    warnings.warn(
        f"{old} is deprecated: use {new}; {old} goes in {REMOVED_IN}",
        DeprecationWarning,
        stacklevel=stacklevel,
    )


def renamed_attributes(module: str, renamed: Mapping[str, Callable[[], Any]]) -> Callable:
    """A module ``__getattr__`` that serves each old name with a :class:`DeprecationWarning`.

    Parameters
    ----------
    module
        The module's ``__name__``, for the message and the :class:`AttributeError`.
    renamed
        Old name to a function returning its successor (so nothing is imported early).
    """

    def __getattr__(name: str) -> Any:
        if name in renamed:
            new = renamed[name]()
            warn_deprecated(f"{module}.{name}", f"{module}.{new.__name__}")
            return new
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return __getattr__


def renamed_argument(owner: str, old: str, new: str, old_value: Any, new_value: Any,
                     default: Any) -> Any:  # fmt: skip
    """The value of argument ``new`` when a caller may still pass it as ``old``.

    ``old_value`` is :data:`UNSET` unless the caller used the old name; ``default`` is
    ``new``'s default, used to tell whether both were given.
    """
    if old_value is UNSET:
        return new_value
    from colourgym.utils._errors import ColourGymError

    if new_value is not UNSET and new_value != default:
        raise ColourGymError(f"{owner}: give {new} or {old} (its old name), not both")
    warn_deprecated(f"{owner}({old}=...)", f"{new}=...", stacklevel=4)
    return old_value


def changing_default(owner: str, argument: str, value: Any, old: Any, new: Any) -> Any:
    """``value``, or ``old`` with a :class:`FutureWarning` when the caller left it unset.

    The default of ``argument`` is ``old`` in this release and ``new`` from the next.
    """
    if value is not UNSET:
        return value
    warnings.warn(
        f"{owner}: the default {argument} changes from {old!r} to {new!r} in {REMOVED_IN}; "
        f"pass {argument}={old!r} to keep what it does now, or {argument}="
        f"{new!r} for the new default (and no warning)",
        FutureWarning,
        stacklevel=3,
    )
    return old
