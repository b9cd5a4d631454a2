"""The README's and the site's pictures: rendered scenes, contact sheets, the quick curves.

    python benchmarks/figures.py [--out docs]

The contact sheets come from `colourgym render SCENARIO --grid` and the curves from
`colourgym bench --out`, the same code users run; sheets are stored as JPEG to keep the
repository small.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

import numpy as np

from colourgym.cli import main as colourgym


def scene_picture(path: Path, seed: int = 5) -> None:
    import cv2

    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems", width=320, height=240)
    rng = np.random.default_rng(seed)
    tiles = []
    with PyrenderRenderer(320, 240) as renderer:
        for _ in range(3):
            scene = scenario.sample(rng)
            frame = renderer.render(scene, rng)
            image = frame.image.copy()
            # Outline each named cover in white, to show the masks.
            for mask in frame.named_masks:
                edge = mask & ~cv2.erode(mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(
                    bool
                )
                image[edge] = 255
            c = scene.conditions
            big, mbig = frame.image.copy(), image
            label = f"{c['cct']:.0f} K, sun {c['sun_elevation_deg']:.0f} deg"
            cv2.putText(big, label, (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1)
            tiles.append(np.vstack([big, mbig]))
    cv2.imwrite(str(path), np.hstack(tiles)[..., ::-1])


#: First seed of a scenario's contact sheet, where seed 0 would hide what it shows: the light
#: buoy's panel is dark 2 s in every 5, and seeds 0-2 catch it dark (3 and 4 show blue, green).
SHEET_SEEDS = {"light-buoy": 3}


#: Contact sheets: seeds per regime, and the size each frame is rendered at (large enough to
#: see the objects; a row per regime, so the sheet stays narrow enough to show).
SHEET_SEEDS_PER_REGIME = 3
SHEET_SIZE = (320, 240)


def contact_sheets(out: Path) -> None:
    """One sheet per scenario: a row per regime, a column per seed, as the renderer draws them.

    The same scenes as ``colourgym render NAME --grid`` (seed ``s`` of each regime from
    ``spawn_streams(s)``), laid out a regime to a row at 320x240.
    """
    import cv2

    from colourgym.render import PyrenderRenderer, contact_sheet
    from colourgym.scene import list_scenarios, make_scenario
    from colourgym.scene._scenarios import scenario_regimes
    from colourgym.utils import spawn_streams

    out.mkdir(parents=True, exist_ok=True)
    width, height = SHEET_SIZE
    with PyrenderRenderer(width, height) as renderer:
        for name in list_scenarios():
            first = SHEET_SEEDS.get(name, 0)
            seeds = range(first, first + SHEET_SEEDS_PER_REGIME)
            regimes = scenario_regimes(name)
            rows = []
            for regime in regimes:
                scenario = make_scenario(name, regime=regime, width=width, height=height)
                row = []
                for seed in seeds:
                    streams = spawn_streams(seed)
                    scene = scenario.sample(streams.scene)
                    row.append(renderer.render(scene, streams.render).image)
                rows.append(row)
            sheet = contact_sheet(rows, [f"seed {s}" for s in seeds], list(regimes), scale=1)
            cv2.imwrite(str(out / f"{name}.jpg"), sheet[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, 88])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("docs"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    scene_picture(args.out / "scene.png")
    contact_sheets(args.out / "sheets")
    with tempfile.TemporaryDirectory() as tmp:
        assert colourgym(["bench", "--out", tmp]) == 0
        shutil.copy(Path(tmp) / "curves.png", args.out / "curves.png")


if __name__ == "__main__":
    main()
