"""Errors raised for bad user input: one line that says what was wrong and what is valid."""

from __future__ import annotations


class ColourGymError(ValueError):
    """Bad input from a user: an unknown name, a bad option value, a bad action.

    The message is one line that says what was wrong and lists the valid values; the command
    line prints it as ``colourgym: error: <message>`` instead of a traceback.
    """


class MissingExtraError(ImportError):
    """An optional dependency is missing; the message names the pip extra that installs it."""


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
