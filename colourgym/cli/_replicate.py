"""``colourgym replicate``: a paper's protocol reproduced in simulation."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.cli._output import print_and_keep
from colourgym.utils._errors import ColourGymError


def add(parser: argparse.ArgumentParser) -> None:
    """The paper, the seeds, the paints, the camera's white balance, the lighting, the outputs."""
    parser.add_argument("paper", help="which paper: 'paper' (the seed paper's KNN protocol)")
    parser.add_argument("--seed", type=types.integer(0), default=0, help="seed (default 0)")
    parser.add_argument(
        "--paints",
        help="only 'prototypes' (everyday objects) or only 'uniform' (the full colour range); "
        "default: both",
    )
    parser.add_argument(
        "--seeds", type=types.integer(0), default=5,
        help="seeds of the active strategies' runs (default 5; 0 skips them)",
    )  # fmt: skip
    parser.add_argument(
        "--k-seeds", type=types.integer(0), default=30,
        help="sessions (seeds) over which to report the K the protocol picks (default 30; "
        "0 skips it)",
    )  # fmt: skip
    parser.add_argument(
        "--white-balance", default="grey-world",
        help="the webcam's 'grey-world' (automatic, on the frame: the default) or 'daylight' "
        "(a fixed 5500 K preset)",
    )  # fmt: skip
    parser.add_argument(
        "--regime", default="session",
        help="'session' (one lamp of any kind per session: the default), 'indoor' (a lamp "
        "per card) or a lamp: A, FL2, FL11, LED, window",
    )  # fmt: skip
    parser.add_argument(
        "--obs-mode", default=None,
        help="'features' (the patch sampler, the frame's statistics computed: the default) "
        "or 'image' (pyrender frames)",
    )  # fmt: skip
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--out", type=Path, help="also write paper.json and paper.txt here")


def run(args: argparse.Namespace) -> int:
    """Run the study, print its report (text or JSON), and write it with ``--out``."""
    if args.paper != "paper":
        raise ColourGymError(f"unknown paper {args.paper!r}; valid: paper")
    if args.paints not in (None, "prototypes", "uniform"):
        raise ColourGymError(f"unknown paints {args.paints!r}; valid: prototypes, uniform")
    if args.obs_mode not in (None, "features", "image"):
        raise ColourGymError(f"unknown obs mode {args.obs_mode!r}; valid: features, image")
    from colourgym.bench._replicate import DISTRIBUTIONS, format_study, replicate_study

    study = replicate_study(
        seed=args.seed, distributions=(args.paints,) if args.paints else DISTRIBUTIONS,
        n_seeds=args.seeds, obs_mode=args.obs_mode or "features", k_seeds=args.k_seeds,
        white_balance=args.white_balance, regime=args.regime,
    )  # fmt: skip
    text = format_study(study)
    print_and_keep(study, text, args.out, "paper", as_json=args.json, announce=False)
    return 0


COMMAND = Command("replicate", help="reproduce a paper's protocol in simulation", add=add, run=run)
