"""A subcommand of ``colourgym``: its name, its arguments and its handler, in one record."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NoReturn

from colourgym.utils._errors import ColourGymError


class ColourGymParser(argparse.ArgumentParser):
    """argparse with one-line errors: ``colourgym: error: <what was wrong>``."""

    def error(self, message: str) -> NoReturn:  # noqa: D102
        raise ColourGymError(message)


def _no_arguments(parser: argparse.ArgumentParser) -> None:
    """A command without arguments of its own."""


@dataclass(frozen=True)
class Command:
    """One subcommand: the parser is built from it, and ``main`` runs it.

    Attributes
    ----------
    name
        What is typed: ``colourgym NAME ...``.
    help
        The line ``colourgym --help`` shows for it.
    run
        The handler: called with the parsed arguments, returns the exit status.
    add
        Adds the command's arguments to its parser (nested actions included).
    description
        The paragraph of ``colourgym NAME --help``, if not ``help``.
    """

    name: str
    help: str
    run: Callable[[argparse.Namespace], int]
    add: Callable[[argparse.ArgumentParser], None] = _no_arguments
    description: str | None = None

    def add_to(
        self, sub: argparse._SubParsersAction[Any], parents: list[argparse.ArgumentParser]
    ) -> argparse.ArgumentParser:
        """Add the command to ``sub``, ``colourgym``'s subparsers, with the ``parents``' flags."""
        parser = sub.add_parser(self.name, help=self.help, description=self.description,
                                parents=parents)  # fmt: skip
        self.add(parser)
        return parser
