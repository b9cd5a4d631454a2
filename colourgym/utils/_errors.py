"""colourgym's errors: bad input apart from what goes wrong at run time.

Every error colourgym raises on purpose is a :class:`ColourGymException` whose message is one
line that says what was wrong and what is valid; the command line prints it as
``colourgym: error: <message>`` instead of a traceback and exits with

- 2 for :class:`ColourGymError`, bad input (also a :class:`ValueError`);
- 1 for :class:`ColourGymRuntimeError`, a state met at run time (also a
  :class:`RuntimeError`), and for :class:`MissingExtraError` (also an :class:`ImportError`).
"""

from __future__ import annotations


class ColourGymException(Exception):
    """Base of every error colourgym raises on purpose; catch it to catch them all."""


class ColourGymError(ColourGymException, ValueError):
    """Bad input: an unknown name, a bad option value, a bad action, a damaged file.

    Fix the input and it goes away. The command line exits with status 2.
    """


class ColourGymRuntimeError(ColourGymException, RuntimeError):
    """Not bad input but the state things are in at run time.

    A spent question budget, a folder another process holds, a frame no longer kept, a
    cluster that cannot be reached: the same input may succeed later. The command line
    exits with status 1.
    """


class MissingExtraError(ColourGymException, ImportError):
    """An optional dependency is missing; the message names the pip extra that installs it."""


def exit_status(exc: BaseException) -> int:
    """The command line's exit status for ``exc``: 2 for bad input, 1 otherwise."""
    return 2 if isinstance(exc, ColourGymError) else 1


def require(module: str, extra: str | None = None):
    """Import ``module`` or raise :class:`MissingExtraError` naming what installs it.

    Parameters
    ----------
    module
        Dotted module name, e.g. ``"colour"``.
    extra
        The pip package or extra that provides it, e.g. ``"colour-science"``.
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:  # pragma: no cover - exercised only without the dependency
        what = extra or module
        raise MissingExtraError(
            f"{module!r} is needed here but could not be imported ({exc}); "
            f"install it with: pip install {what}"
        ) from exc
