"""The ``webcam`` scenario: the seed paper's setting, a coloured card held up to a laptop camera."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from colourgym.scene._lighting import LAMPS, sample_indoor_light
from colourgym.scene._outdoor import ViewConfig, jittered, surface
from colourgym.scene._scene import CameraPose, Part, Scene, SceneObject, Surface
from colourgym.utils._errors import ColourGymError, require

#: Paints near the prototypes of the paper's nine classes: the everyday objects people held up.
PROTOTYPE_PAINTS: dict[str, tuple[float, float, float]] = {
    "grey": (0.5, 0.5, 0.5), "blue": (0.12, 0.25, 0.75), "brown": (0.45, 0.28, 0.13),
    "green": (0.15, 0.6, 0.2), "orange": (0.98, 0.5, 0.08), "red": (0.85, 0.1, 0.12),
    "violet": (0.5, 0.22, 0.68), "white": (0.93, 0.93, 0.92), "yellow": (0.96, 0.86, 0.12),
}  # fmt: skip

WALL_PAINT = (0.62, 0.6, 0.56)

#: How the webcam scenario's cards are painted.
PAINT_SETS = ("uniform", "prototypes", "colorchecker")


@lru_cache(maxsize=1)
def colorchecker_surfaces() -> tuple[Surface, ...]:
    """The 24 ColorChecker N Ohta patches as surfaces with their measured reflectances."""
    from colourgym.scene._spectral import _on_grid

    colour = require("colour", "colour-science")

    patches = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
    out = []
    for name, sd in patches.items():
        refl = np.clip(_on_grid(sd), 0.0, 1.0)
        xyz = colour.sd_to_XYZ(sd, illuminant=colour.SDS_ILLUMINANTS["D65"]) / 100
        srgb = tuple(float(v) for v in np.clip(colour.XYZ_to_sRGB(xyz), 0, 1))
        out.append(Surface(name=f"colorchecker {name}", srgb=srgb, reflectance=refl))
    return tuple(out)


@dataclass(frozen=True)
class WebcamConfig(ViewConfig):
    """Settings of the ``webcam`` scenario.

    Attributes
    ----------
    regime
        Lamp: one of :data:`colourgym.scene.LAMPS`, or ``"indoor"`` for any of them.
    paints
        ``"uniform"``: cards drawn uniformly over the sRGB cube, boundaries included;
        ``"prototypes"``: near the nine classes' prototypes, as everyday objects are;
        ``"colorchecker"``: the 24 patches of the ColorChecker with their measured
        reflectances (N. Ohta's data, shipped with colour-science), not recovered ones.
    prototype_jitter
        Half-width of the sRGB variation around a prototype (0-0.5).
    distance
        Range of the card's distance from the camera, metres.
    """

    regime: str = "indoor"
    paints: Literal["uniform", "prototypes", "colorchecker"] = "uniform"
    prototype_jitter: float = 0.12
    distance: tuple[float, float] = (0.35, 0.5)
    yfov_deg: float = 45.0

    @property
    def max_objects(self) -> int:
        """The most objects a scene can hold (fewer may be visible)."""
        return 1

    def __post_init__(self) -> None:
        super().__post_init__()
        valid = ("indoor", *LAMPS)
        if self.regime not in valid:
            raise ColourGymError(
                f"unknown regime {self.regime!r}; valid regimes: {', '.join(valid)}"
            )
        if self.paints not in PAINT_SETS:
            raise ColourGymError(f"unknown paints {self.paints!r}; valid: {', '.join(PAINT_SETS)}")
        if not (0.0 <= self.prototype_jitter <= 0.5):
            raise ColourGymError(
                f"prototype_jitter must be within [0, 0.5], got {self.prototype_jitter}"
            )
        if not (0.1 <= self.distance[0] <= self.distance[1] <= 3.0):
            raise ColourGymError(f"distance must be a range within 0.1-3 m, got {self.distance}")


def sample_webcam(rng: np.random.Generator, config: WebcamConfig = WebcamConfig()) -> Scene:
    """Sample one card in front of the webcam, under one lamp."""
    lamps = LAMPS if config.regime == "indoor" else (config.regime,)
    light_rng, rng = rng.spawn(2)  # lighting never shifts the layout
    lights, conditions = sample_indoor_light(light_rng, lamps)
    measured = None
    if config.paints == "uniform":
        paint = tuple(float(v) for v in rng.uniform(0.03, 0.97, 3))
        label = "card"
    elif config.paints == "colorchecker":
        patches = colorchecker_surfaces()
        measured = patches[int(rng.integers(len(patches)))]
        paint, label = measured.srgb, measured.name.removeprefix("colorchecker ")
    else:
        label = list(PROTOTYPE_PAINTS)[int(rng.integers(len(PROTOTYPE_PAINTS)))]
        paint = jittered(rng, PROTOTYPE_PAINTS[label], config.prototype_jitter)
    d = float(rng.uniform(*config.distance))
    # The card fills most of the view: about 70 % of its height.
    view_h = 2 * d * math.tan(math.radians(config.yfov_deg) / 2)
    h = 0.7 * view_h
    w = h * 1.4
    tilt = (rng.uniform(-0.25, 0.25), 0.0, rng.uniform(-0.3, 0.3))
    x, z = rng.uniform(-0.1, 0.1) * view_h, 1.0 + rng.uniform(-0.1, 0.1) * view_h
    skin = measured if measured is not None else surface(f"card {label}", paint)
    card = Part("box", (w, 0.004, h), (0.0, 0.0, 0.0), skin, True, tilt)
    obj = SceneObject(0, "card", (x, d, z), 0.0, (card,), {"paint": label})
    camera = CameraPose(
        position=(0.0, 0.0, 1.0),
        target=(0.0, 1.0, 1.0),
        yfov=math.radians(config.yfov_deg),
        width=config.width,
        height=config.height,
    )
    return Scene(
        objects=(obj,),
        lights=lights,
        camera=camera,
        water=surface("wall", WALL_PAINT),
        sky_radiance=lights[1].spd * 0.4,
        conditions={**conditions, "distance_m": d},
        environment="room",
    )
