"""Name-to-factory registries with strict validation of names and keyword arguments.

Each stage has one (learners, strategies, scenarios, oracles, suites), filled with the built-in
entries; users add their own through the stage's ``register_*`` function, which calls
:meth:`Registry.register`. An entry is a callable that builds the thing from keyword options,
or a ``"module:attr"`` string naming one (imported when first built, as Gymnasium's entry
points are). Entries a user registered are remembered (:meth:`Registry.user_entries`), so that
the bench can install them in its worker processes, on this machine or on a cluster.
"""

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
        self._entries: dict[str, Any] = {}  # what each name was registered with
        self._user: set[str] = set()

    def add(self, name: str, factory: Callable[..., T] | str, doc: str | None = None) -> None:
        """Register a built-in ``factory`` (or ``"module:attr"``) under ``name``.

        Registering the same factory twice is a no-op; another one under a taken name is an
        error. Users register through :meth:`register`.
        """
        known = self._entries.get(name)
        if known is not None and known is not factory:
            raise ValueError(f"{self.kind} {name!r} is already registered")
        self._set(name, factory, doc)

    def _set(self, name: str, entry: Callable[..., T] | str, doc: str | None) -> None:
        self._entries[name] = entry
        self._factories[name] = _EntryPoint(entry) if isinstance(entry, str) else entry
        if doc is None and not isinstance(entry, str):
            doc = inspect.getdoc(entry)
        first = (doc or (f"from {entry}" if isinstance(entry, str) else "")).strip().splitlines()
        self._docs[name] = first[0] if first else ""

    def register(self, name: str, entry: Callable[..., T] | str, *, doc: str | None = None,
                 override: bool = False) -> None:  # fmt: skip
        """Register a user's ``entry`` under ``name``.

        Parameters
        ----------
        name
            The name suites, the command line and ``make_*`` take: letters, digits and
            ``-_.``, starting with a letter or digit.
        entry
            A callable that builds the entry from keyword options (a class, a function), or
            a ``"module:attr"`` string naming one; a string is imported when first built.
        doc
            One line for ``colourgym list`` (default: the first line of its docstring).
        override
            Replace an entry of the same name (a built-in one included).

        Raises
        ------
        ColourGymError
            A bad name or entry, or a name taken without ``override``.
        """
        _check_entry_name(self.kind, name)
        if not (callable(entry) or isinstance(entry, str)):
            raise ColourGymError(
                f"a {self.kind} entry is a callable or a 'module:attr' string, "
                f"got {type(entry).__name__}"
            )
        if isinstance(entry, str):
            _split_entry(entry)  # its form now; the import when first built
        if name in self._entries and not override and self._entries[name] is not entry:
            raise ColourGymError(
                f"{self.kind} {name!r} is already registered; pass override=True to replace it"
            )
        self._set(name, entry, doc)
        self._user.add(name)

    def unregister(self, name: str) -> None:
        """Remove a user's entry ``name`` (built-in entries stay)."""
        if name not in self._user:
            raise ColourGymError(f"{self.kind} {name!r} was not registered by a user")
        self._user.discard(name)
        for table in (self._entries, self._factories, self._docs):
            table.pop(name, None)

    def factory(self, name: str) -> Callable[..., T]:
        """The callable ``name`` builds with (an entry point imported now)."""
        found = self._factories[self.check_name(name)]
        return found.resolve() if isinstance(found, _EntryPoint) else found

    def user_entries(self) -> dict[str, tuple[Any, str]]:
        """The entries users registered: ``{name: (entry, doc)}``, for :meth:`install`."""
        return {n: (self._entries[n], self._docs[n]) for n in sorted(self._user)}

    def install(self, entries: dict[str, tuple[Any, str]]) -> None:
        """Register ``entries`` of :meth:`user_entries` (in another process), replacing any."""
        for name, (entry, doc) in entries.items():
            self.register(name, entry, doc=doc, override=True)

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


def _check_entry_name(kind: str, name: object) -> None:
    import re

    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.\-]*", name):
        raise ColourGymError(
            f"bad {kind} name {name!r}: letters, digits and -_. only, starting with a letter or "
            "digit"
        )


def _split_entry(entry: str) -> tuple[str, str]:
    module, sep, attr = entry.partition(":")
    if not sep or not module or not attr or any(c.isspace() for c in entry):
        raise ColourGymError(
            f"bad entry point {entry!r}: give 'module:attr', as 'my_package.learners:MyLearner'"
        )
    return module, attr


class _EntryPoint:
    """A ``"module:attr"`` entry, imported when first built (in each process that builds it)."""

    def __init__(self, entry: str) -> None:
        self.entry = entry
        self._target: Callable[..., Any] | None = None

    def resolve(self, callable_only: bool = True) -> Any:
        """What the entry names (a callable, unless ``callable_only`` is false)."""
        if self._target is None:
            import importlib

            module, attr = _split_entry(self.entry)
            try:
                target: Any = importlib.import_module(module)
            except ImportError as exc:
                raise ColourGymError(f"entry point {self.entry!r}: cannot import {module!r} "
                                     f"({exc})") from None  # fmt: skip
            for part in attr.split("."):
                if not hasattr(target, part):
                    raise ColourGymError(f"entry point {self.entry!r}: {module!r} has no {attr!r}")
                target = getattr(target, part)
            self._target = target
        if callable_only and not callable(self._target):
            raise ColourGymError(f"entry point {self.entry!r} is not callable")
        return self._target

    def __call__(self, **kwargs: Any) -> Any:
        return self.resolve()(**kwargs)


def _accepted_parameters(factory: Callable[..., Any]) -> frozenset[str] | None:
    """Keyword names ``factory`` accepts, or ``None`` when it takes ``**kwargs``."""
    if isinstance(factory, _EntryPoint):
        factory = factory.resolve()
    accepted = None if isinstance(factory, type) else getattr(factory, "accepted_parameters", None)
    if accepted is not None:  # a factory object that says what it takes (an estimator's clones)
        return frozenset(accepted)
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
