"""``colourgym render``: a scenario's frame, masks and ground truth, or a contact sheet."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command
from colourgym.utils._errors import ColourGymError
from colourgym.utils._files import check_out

#: The widest or tallest image rendered, pixels.
MAX_PIXELS = 8192


def add(parser: argparse.ArgumentParser) -> None:
    """The scenario, its seed and regime, the output folder, and the grid's and image's sizes."""
    parser.add_argument("scenario", help="scenario name (see `colourgym list`)")
    parser.add_argument("--seed", type=types.seed(), default=0, help="scene seed (default 0)")
    parser.add_argument("--regime", help="lighting regime (default: the scenario's default)")
    parser.add_argument("--out", type=Path, default=Path("render"), help="output folder")
    parser.add_argument(
        "--grid", action="store_true", help="a contact sheet of the scenario across all regimes"
    )
    parser.add_argument(
        "--rows", type=types.integer(1, 100), default=3, help="scenes per regime in --grid"
    )
    parser.add_argument(
        "--scale", type=types.integer(1, 16), default=2, help="tile enlargement in --grid"
    )
    parser.add_argument("--width", type=types.integer(1, MAX_PIXELS), help="image width, pixels")
    parser.add_argument("--height", type=types.integer(1, MAX_PIXELS), help="image height, pixels")
    parser.add_argument("--spectra", action="store_true", help="put spectra in the JSON too")


def run(args: argparse.Namespace) -> int:
    """Render one scene (image, masks, ground truth), or a contact sheet with ``--grid``."""
    import numpy as np

    from colourgym.render import PyrenderRenderer, contact_sheet, write_frame, write_png
    from colourgym.scene import make_scenario, scene_to_dict
    from colourgym.scene._lighting import REGIME_ALIASES
    from colourgym.scene._scenarios import SCENARIOS, scenario_regimes
    from colourgym.utils import spawn_streams

    SCENARIOS.check_name(args.scenario)
    size = {k: v for k, v in (("width", args.width), ("height", args.height)) if v}
    if args.regime is not None:
        valid = scenario_regimes(args.scenario)
        if args.regime not in valid and REGIME_ALIASES.get(args.regime) not in valid:
            raise ColourGymError(
                f"unknown regime {args.regime!r} for {args.scenario}; valid regimes: "
                + ", ".join(valid)
            )
        size["regime"] = args.regime
    scenario = make_scenario(args.scenario, **size)
    check_out(args.out)
    with PyrenderRenderer(scenario.width, scenario.height) as renderer:
        if args.grid:
            from colourgym.utils._progress import Progress

            regimes = scenario_regimes(args.scenario)
            rows = []
            with Progress(args.rows * len(regimes), f"{args.scenario} grid", "frame") as bar:
                for r in range(args.rows):
                    row = []
                    for regime in regimes:
                        streams = spawn_streams(args.seed + r)
                        sc = make_scenario(args.scenario, **{**size, "regime": regime})
                        scene = sc.sample(streams.scene)
                        row.append(renderer.render(scene, streams.render).image)
                        bar.update(1, f"seed {args.seed + r} {regime}")
                    rows.append(row)
            labels = [f"seed {args.seed + r}" for r in range(args.rows)]
            args.out.mkdir(parents=True, exist_ok=True)
            path = args.out / f"{args.scenario}_regimes.png"
            write_png(path, contact_sheet(rows, list(regimes), labels, scale=args.scale))
            print(f"wrote {path}")
            return 0
        streams = spawn_streams(args.seed)
        scene = scenario.sample(streams.scene)
        frame = renderer.render(scene, streams.render)
        truth = {"scenario": args.scenario, "seed": args.seed,
                 **scene_to_dict(scene, spectra=args.spectra)}  # fmt: skip
        paths = write_frame(args.out, frame, truth, stem=f"{args.scenario}_seed{args.seed}")
    n_vis = int(np.sum(frame.visible_pixels() > 0))
    print(f"{args.scenario} seed {args.seed}: {len(scene.objects)} objects, {n_vis} visible")
    for key in ("image", "labels", "truth"):
        print(f"wrote {paths[key]}")
    return 0


COMMAND = Command(
    "render", help="render a scenario: PNG image, masks and a ground-truth JSON", add=add, run=run
)
