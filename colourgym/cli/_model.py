"""``colourgym model info``: everything a model file says about itself."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from colourgym.cli._command import Command
from colourgym.cli._output import output_flags
from colourgym.utils._errors import ColourGymError


def add(parser: argparse.ArgumentParser) -> None:
    """The ``info`` action and its model file."""
    actions = parser.add_subparsers(dest="model_command", metavar="ACTION")
    info = actions.add_parser("info", help="everything a model file says about itself",
                              parents=[output_flags()])  # fmt: skip
    info.add_argument("model", type=Path, help="model file")
    info.add_argument("--json", action="store_true", help="print as JSON")


def run(args: argparse.Namespace) -> int:
    """Describe the model file (text or JSON)."""
    from colourgym.deploy._model import describe_model, format_model_info

    if args.model_command != "info":
        raise ColourGymError("give an action: colourgym model info MODEL")
    info = describe_model(args.model)
    print(json.dumps(info, indent=2) if args.json else format_model_info(info, args.model))
    return 0


COMMAND = Command(
    "model", help="about a model file: `colourgym model info MODEL`", add=add, run=run
)
