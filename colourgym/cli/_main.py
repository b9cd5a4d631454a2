"""``colourgym``'s parser and ``main``, both built from one table of commands."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from colourgym._version import __version__
from colourgym.cli import (
    _bench,
    _dataset,
    _evaluate,
    _export,
    _illuminant_report,
    _info,
    _list,
    _model,
    _oracle_fit,
    _oracle_report,
    _pretrain,
    _render,
    _replicate,
    _report,
    _ros,
    _teach,
)
from colourgym.cli._command import ColourGymParser, Command
from colourgym.cli._output import (
    add_output_flags,
    output_flags,
    output_level,
    setup_logging,
    teardown_logging,
)
from colourgym.utils._errors import ColourGymError, ColourGymException, exit_status

#: Every subcommand, in the order ``colourgym --help`` lists them.
COMMANDS: tuple[Command, ...] = (
    _bench.COMMAND,
    _info.COMMAND,
    _render.COMMAND,
    _oracle_report.COMMAND,
    _illuminant_report.COMMAND,
    _replicate.COMMAND,
    _report.COMMAND,
    _list.COMMAND,
    _ros.COMMAND,
    _pretrain.COMMAND,
    _evaluate.COMMAND,
    _export.COMMAND,
    _model.COMMAND,
    _dataset.COMMAND,
    _teach.COMMAND,
    _oracle_fit.COMMAND,
)

_BY_NAME = {command.name: command for command in COMMANDS}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``colourgym``: one subparser per entry of :data:`COMMANDS`.

    ``-q/--quiet`` and ``-v/--verbose`` are accepted before the command's name and after it.
    """
    parser = ColourGymParser(
        prog="colourgym",
        description="Robots learn colour names from (simulated) people; measure how many "
        "answers they need.",
    )
    parser.add_argument("--version", action="version", version=f"colourgym {__version__}")
    add_output_flags(parser)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=ColourGymParser)
    parents = [output_flags()]
    for command in COMMANDS:
        command.add_to(sub, parents)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``colourgym``; returns the exit status (2 for bad input, 1 for a failure)."""
    parser = build_parser()
    argv_list = list(sys.argv[1:] if argv is None else argv)
    handler = None
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 0
        args.quiet, args.verbose = output_level(args)
        if args.quiet and args.verbose:
            raise ColourGymError("--quiet and --verbose contradict each other: give one")
        handler = setup_logging(args.quiet, args.verbose)
        return _BY_NAME[args.command].run(args)
    except ColourGymException as exc:  # bad input exits 2, a state at run time 1
        print(f"colourgym: error: {exc}", file=sys.stderr)
        return exit_status(exc)
    except KeyboardInterrupt:
        hint = " (the runs that finished are kept: add --resume to continue)" if (
            argv_list[:1] == ["bench"] and "--out" in argv_list
        ) else ""  # fmt: skip
        print(f"colourgym: interrupted{hint}", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0
    finally:
        if handler is not None:
            teardown_logging(handler)
