"""``colourgym pretrain``: a colour model pre-trained on simulated people under many lights."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.utils._errors import ColourGymError

if TYPE_CHECKING:
    from colourgym.deploy._data import Samples


def add(parser: argparse.ArgumentParser) -> None:
    """The cells, the camera, the learner and its features, who names, and the model file."""
    parser.add_argument("--scenario", type=types.names, required=True,
                        help="comma-separated scenarios (see `colourgym list`)")  # fmt: skip
    parser.add_argument("--regimes", type=types.names, help="comma-separated lighting regimes "
                        "(default: every regime of a day at sea, noon to blue hour, cloud, haze, "
                        "fog and glare; an indoor scenario's default)")  # fmt: skip
    parser.add_argument("--white-balance-cct", type=types.kelvin_range,
                        help="range the camera's fixed white balance is drawn from per cell, "
                        "LOW-HIGH kelvin (default 4500-6500), or 'default' for the default "
                        "camera (5500 K) everywhere")  # fmt: skip
    parser.add_argument("--learner", default="paper-knn", help="learner (default paper-knn)")
    parser.add_argument("--features", default=None,
                        help="feature pipeline ESTIMATOR+SPACE[+light][+sun], e.g. "
                        "grey-world+lab (default: the seed paper's mean sRGB); the model file "
                        "records it and ColourNamer, the lookup table and the ROS node correct "
                        "each frame by it; +light gives the learner the frame's light too, "
                        "+sun the sun's position (lab+sun with --learner knn --learner-options "
                        "n_neighbors=15 holds best through the day)")  # fmt: skip
    parser.add_argument("--learner-options", type=types.options, default={},
                        help="hyperparameters, key=value,... (e.g. n_neighbors=5)")  # fmt: skip
    parser.add_argument("--oracle", default="population",
                        help="who names the objects (default population: many people)")  # fmt: skip
    parser.add_argument("--oracle-options", type=types.options, default={}, help="key=value,...")
    parser.add_argument("--people", type=types.integer(1, 10_000), default=20,
                        help="population members who name (default 20)")  # fmt: skip
    parser.add_argument("--n", type=types.integer(1, 1_000_000), default=2000,
                        help="simulated objects in all (default 2000)")  # fmt: skip
    parser.add_argument("--seed", type=types.seed(types.MAX_SEED_32), default=0,
                        help="seed (default 0)")  # fmt: skip
    parser.add_argument(
        "--obs-mode", default="features",
        help="'features' (patch sampler, default) or 'image' (pyrender)",
    )  # fmt: skip
    parser.add_argument("--data", type=Path, action="append", default=[],
                        help="real labelled samples to add (CSV, COCO folder, image folder, "
                        ".bag; a teaching session's answers/); repeatable; a +sun model takes "
                        "them with their sun_elevation, sun_azimuth columns")  # fmt: skip
    parser.add_argument("--vocabulary", default="paper9", help="names (default paper9)")
    parser.add_argument("--out", type=Path, required=True, help="the model file to write")


def read_data(paths: Sequence[Path]) -> Samples | None:
    """The labelled samples of every file in ``paths``, one after another (``None``: none).

    Each sample keeps its sun's position where its file gave one (NaN where it did not).
    """
    from colourgym.deploy._data import join_samples, read_samples

    return join_samples([read_samples(p) for p in paths]) if paths else None


def run(args: argparse.Namespace) -> int:
    """Check the model file's place, pre-train cell by cell, save and describe the model."""
    from colourgym.deploy._model import save_model
    from colourgym.deploy._pretrain import (
        PRETRAIN_WHITE_BALANCE_CCT,
        check_cells,
        describe_drawn,
        pretrain,
    )
    from colourgym.utils._progress import Progress

    out = args.out
    if out.is_dir():
        raise ColourGymError(f"--out {out} is a folder; give a file name for the model")
    if not out.parent.is_dir():
        raise ColourGymError(f"--out {out}: folder {out.parent} does not exist")
    cells = check_cells(args.scenario, args.regimes, day=True)
    white = {None: PRETRAIN_WHITE_BALANCE_CCT, "default": None}.get(
        args.white_balance_cct, args.white_balance_cct
    )
    data = read_data(args.data) if args.data else None
    bar = Progress(len(cells), "pretrain", "cell")

    def progress(done: int, total: int, what: str) -> None:
        bar.update(1, what)

    with bar:
        model = pretrain(
            args.scenario, args.regimes, learner=args.learner,
            learner_options=args.learner_options, oracle=args.oracle,
            oracle_options=args.oracle_options, people=args.people, n=args.n, seed=args.seed,
            obs_mode=args.obs_mode, vocabulary=args.vocabulary, data=data, progress=progress,
            white_balance_cct=white, features=args.features,
        )  # fmt: skip
    save_model(model, out)
    real = int(model.real.sum())
    extra = f" and {real} real samples" if real else ""
    print(
        f"pre-trained {model.learner} on {len(model) - real} simulated objects{extra} in "
        f"{len(cells)} cells; wrote {out}"
    )
    print("drawn from:")
    for line in describe_drawn(model):
        print(f"  {line}")
    return 0


COMMAND = Command(
    "pretrain",
    help="pre-train a colour model on simulated people under many lights",
    add=add,
    run=run,
)
