"""What ``colourgym`` shows on standard error: ``--quiet``, ``--verbose`` and the log lines."""

from __future__ import annotations

import argparse
import logging
import sys

_FLAGS = (
    (("-q", "--quiet"), "no progress bar or stage lines; warnings and errors only"),
    (("-v", "--verbose"), "also debug lines (what each step did, and how long it took)"),
)


def add_output_flags(parser: argparse.ArgumentParser) -> None:
    """``-q/--quiet`` and ``-v/--verbose`` on ``parser``.

    Their defaults are left out of the namespace, so that a subcommand's unset flag never
    hides the same flag given before the subcommand's name: both places work.
    """
    for flags, help_ in _FLAGS:
        parser.add_argument(*flags, action="store_true", default=argparse.SUPPRESS, help=help_)


def output_flags() -> argparse.ArgumentParser:
    """A parent parser (``parents=[...]``) holding the output flags, for each subcommand."""
    parent = argparse.ArgumentParser(add_help=False)
    add_output_flags(parent)
    return parent


def output_level(args: argparse.Namespace) -> tuple[bool, bool]:
    """``(quiet, verbose)`` of the parsed arguments, given before or after the command."""
    return getattr(args, "quiet", False), getattr(args, "verbose", False)


class _StderrHandler(logging.Handler):
    """Log records on standard error as ``colourgym: ...`` lines, clear of progress bars."""

    def __init__(self, restore_level: int) -> None:
        super().__init__()
        self.restore_level = restore_level

    def emit(self, record: logging.LogRecord) -> None:  # noqa: D102
        try:
            from tqdm import tqdm

            tqdm.write(self.format(record), file=sys.stderr)
        except Exception:  # noqa: BLE001 - logging's own contract
            self.handleError(record)


class _Formatter(logging.Formatter):
    def format(self, record: logging.LogRecord) -> str:  # noqa: D102
        text = record.getMessage()
        if record.levelno >= logging.WARNING:
            return f"colourgym: {record.levelname.lower()}: {text}"
        if record.levelno < logging.INFO:
            return f"colourgym: debug: {record.name}: {text}"
        return f"colourgym: {text}"


def setup_logging(quiet: bool = False, verbose: bool = False) -> logging.Handler:
    """Send the ``colourgym`` logger to standard error: the command's handler.

    ``INFO`` (stage lines and progress) by default, ``WARNING`` with ``quiet``, ``DEBUG`` with
    ``verbose``. Returns the handler, for :func:`teardown_logging`.
    """
    logger = logging.getLogger("colourgym")
    handler = _StderrHandler(logger.level)
    handler.setFormatter(_Formatter())
    logger.addHandler(handler)
    logger.setLevel(logging.WARNING if quiet else logging.DEBUG if verbose else logging.INFO)
    return handler


def teardown_logging(handler: logging.Handler) -> None:
    """Remove the handler of :func:`setup_logging` and restore the logger's level."""
    logger = logging.getLogger("colourgym")
    logger.removeHandler(handler)
    logger.setLevel(getattr(handler, "restore_level", logging.NOTSET))


def print_and_keep(report: dict, text: str, out, stem: str, *, as_json: bool,
                   file_indent: int | None = 2, announce: bool = True) -> None:  # fmt: skip
    """Print a report (``text``, or its JSON with ``--json``) and, with ``--out``, keep both.

    Writes ``<stem>.json`` (indented by ``file_indent``) and ``<stem>.txt`` in ``out`` (made
    if need be) and, with ``announce``, says so on stderr.
    """
    import json
    import sys

    print(json.dumps(report, indent=2) if as_json else text)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / f"{stem}.json").write_text(json.dumps(report, indent=file_indent) + "\n")
        (out / f"{stem}.txt").write_text(text + "\n")
        if announce:
            print(f"wrote {out / f'{stem}.json'}", file=sys.stderr)
