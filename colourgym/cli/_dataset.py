"""``colourgym dataset export``: rendered frames written as a COCO dataset."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.cli._output import output_flags
from colourgym.utils._errors import ColourGymError


def add(parser: argparse.ArgumentParser) -> None:
    """The ``export`` action: the scenario, regimes, frames, seed, oracle and folder."""
    actions = parser.add_subparsers(dest="dataset_command", metavar="ACTION")
    export = actions.add_parser(
        "export", help="rendered frames as COCO: images, masks, annotations",
        parents=[output_flags()],
    )  # fmt: skip
    export.add_argument("--scenario", required=True, help="scenario")
    export.add_argument("--regimes", type=types.names, help="comma-separated lighting regimes")
    export.add_argument("--n", type=types.integer(1, 100_000), default=20,
                        help="frames per regime (20)")  # fmt: skip
    export.add_argument("--seed", type=types.seed(types.MAX_SEED_32), default=0,
                        help="seed (default 0)")  # fmt: skip
    export.add_argument("--oracle", default="person", help="who names the objects")
    export.add_argument("--out", type=Path, required=True, help="folder to write")


def run(args: argparse.Namespace) -> int:
    """Render and write the frames, with a progress bar, and say what was written."""
    from colourgym.deploy._data import export_dataset
    from colourgym.deploy._pretrain import check_cells
    from colourgym.utils._progress import Progress

    if args.dataset_command != "export":
        raise ColourGymError("give an action: colourgym dataset export ...")
    cells = check_cells([args.scenario], args.regimes)
    bar = Progress(len(cells) * args.n, "dataset export", "frame")

    def progress(done: int, total: int) -> None:
        bar.update(1)

    with bar:
        r = export_dataset(args.out, args.scenario, args.regimes, n=args.n, seed=args.seed,
                           oracle=args.oracle, progress=progress)  # fmt: skip
    print(f"wrote {r['images']} frames with {r['annotations']} objects: {r['path']}")
    return 0


COMMAND = Command("dataset", help="datasets: `colourgym dataset export ...`", add=add, run=run)
