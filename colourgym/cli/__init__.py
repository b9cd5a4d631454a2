"""The ``colourgym`` command: :func:`main`, and :func:`build_parser`, its argument parser.

Each subcommand is a module of this package holding its arguments and its handler; the parser
and ``main``'s dispatch are both built from their one table, ``colourgym.cli._main.COMMANDS``.
"""

from colourgym.cli._main import build_parser, main

__all__ = ["build_parser", "main"]
