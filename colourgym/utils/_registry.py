"""Name-to-factory registries with strict validation of names and keyword arguments."""

from __future__ import annotations

import difflib
import functools
import inspect
from collections.abc import Callable, Iterator
from typing import Any, Generic, TypeVar

from colourgym.utils._errors import ColourGymError

T = TypeVar("T")


class Registry(Generic[T]):
    """Map user-facing names to factories; reject unknown names and unknown options.

    Parameters
    ----------
    kind
        What the registry holds, used in error messages (``"learner"``, ``"strategy"``...).

    Examples
    --------
    >>> reg = Registry("fruit")
    >>> reg.add("apple", dict)
    >>> reg.make("apple", colour="red")
    {'colour': 'red'}
    >>> reg.make("pear")
    Traceback (most recent call last):
    ...
    colourgym.utils._errors.ColourGymError: unknown fruit 'pear'; valid fruits: apple
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._factories: dict[str, Callable[..., T]] = {}
        self._docs: dict[str, str] = {}

    def add(self, name: str, factory: Callable[..., T], doc: str | None = None) -> None:
        """Register ``factory`` under ``name``; registering the same factory twice is a no-op."""
        known = self._factories.get(name)
        if known is not None and known is not factory:
            raise ValueError(f"{self.kind} {name!r} is already registered")
        self._factories[name] = factory
        first = (doc or inspect.getdoc(factory) or "").strip().splitlines()
        self._docs[name] = first[0] if first else ""

    def names(self) -> list[str]:
        """Registered names, sorted."""
        return sorted(self._factories)

    def describe(self) -> dict[str, str]:
        """Each name with the first line of its documentation."""
        return {name: self._docs[name] for name in self.names()}

    def __contains__(self, name: object) -> bool:
        return name in self._factories

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def check_name(self, name: str) -> str:
        """Return ``name`` if registered, else raise a one-line :class:`ColourGymError`."""
        if name in self._factories:
            return name
        close = difflib.get_close_matches(str(name), self.names(), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ColourGymError(
            f"unknown {self.kind} {name!r}{hint}; "
            f"valid {self.kind_plural}: {', '.join(self.names())}"
        )

    @property
    def kind_plural(self) -> str:
        """Plural of :attr:`kind` for messages."""
        return self.kind[:-1] + "ies" if self.kind.endswith("y") else self.kind + "s"

    def make(self, name: str, /, **kwargs: Any) -> T:
        """Build the entry ``name`` with ``kwargs``; unknown options are refused, not ignored."""
        factory = self._factories[self.check_name(name)]
        params = _accepted_parameters(factory)
        if params is not None:
            unknown = sorted(set(kwargs) - params)
            if unknown:
                valid = ", ".join(sorted(params)) or "none"
                raise ColourGymError(
                    f"unknown option(s) {', '.join(unknown)} for {self.kind} {name!r}; "
                    f"valid options: {valid}"
                )
        return factory(**kwargs)


def _accepted_parameters(factory: Callable[..., Any]) -> frozenset[str] | None:
    """Keyword names ``factory`` accepts, or ``None`` when it takes ``**kwargs``."""
    try:
        return _parameters_of(factory)
    except TypeError:  # an unhashable factory: read its signature each time
        return _parameters_of.__wrapped__(factory)


@functools.lru_cache(maxsize=256)
def _parameters_of(factory: Callable[..., Any]) -> frozenset[str] | None:
    # a signature read once per factory: a bench builds its learners thousands of times
    try:
        sig = inspect.signature(factory)
    except (TypeError, ValueError):  # pragma: no cover - builtins without signatures
        return None
    names = set()
    for p in sig.parameters.values():
        if p.kind is inspect.Parameter.VAR_KEYWORD:
            return None
        if p.kind in (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY):
            names.add(p.name)
    return frozenset(names)
