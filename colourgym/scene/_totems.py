"""The ``totems`` scenario: RobotX totems on open water."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.scene._lighting import sample_outdoor_light
from colourgym.scene._outdoor import (
    BLACK_PAINT,
    WATER_PAINT,
    WHITE_PAINT,
    OutdoorConfig,
    boat_camera,
    jittered,
    place,
    sky_radiance,
    surface,
    surfaces,
)
from colourgym.scene._scene import Part, Scene, SceneObject
from colourgym.utils._errors import ColourGymError

#: Totem cover paints as the RobotX simulator (VRX) models them: pure primaries, and black.
#: Black paint is given a realistic 5 % sRGB level instead of zero reflectance.
TOTEM_PAINTS: dict[str, tuple[float, float, float]] = {
    "red": (1.0, 0.0, 0.0),
    "green": (0.0, 1.0, 0.0),
    "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0),
    "black": BLACK_PAINT,
}


@dataclass(frozen=True)
class TotemsConfig(OutdoorConfig):
    """Settings of the ``totems`` scenario.

    Attributes
    ----------
    n_totems
        Inclusive range of the number of totems per scene (1-12).
    colours
        Cover paints to draw from (keys of :data:`TOTEM_PAINTS`).
    """

    n_totems: tuple[int, int] = (3, 6)
    colours: tuple[str, ...] = tuple(TOTEM_PAINTS)

    def __post_init__(self) -> None:
        super().__post_init__()
        lo, hi = self.n_totems
        if not (1 <= lo <= hi <= 12):
            raise ColourGymError(
                f"n_totems must satisfy 1 <= low <= high <= 12, got {self.n_totems}"
            )
        bad = [c for c in self.colours if c not in TOTEM_PAINTS]
        if bad or not self.colours:
            raise ColourGymError(
                f"unknown totem colour(s) {bad}; valid colours: {', '.join(TOTEM_PAINTS)}"
            )


def sample_totems(rng: np.random.Generator, config: TotemsConfig = TotemsConfig()) -> Scene:
    """Sample one ``totems`` scene from the scene stream ``rng``."""
    light_rng, rng = rng.spawn(2)  # lighting never shifts the layout
    lights, conditions, fog, gloss = sample_outdoor_light(light_rng, config.lighting())
    n = int(rng.integers(config.n_totems[0], config.n_totems[1] + 1))
    white = surface("totem white", WHITE_PAINT)
    positions = place(rng, n, config, config.distance, 0.9)
    draws = []
    for _ in positions:
        colour = config.colours[int(rng.integers(len(config.colours)))]
        draws.append((colour, jittered(rng, TOTEM_PAINTS[colour], config.paint_jitter)))
    covers = surfaces([f"totem {c}" for c, _ in draws], [p for _, p in draws])
    objects = []
    for index, ((x, y), (colour, _), cover) in enumerate(
        zip(positions, draws, covers, strict=True)
    ):
        parts = (
            Part("cylinder", (0.2, 0.2, 0.9), (0.0, 0.0, -0.1), white),
            Part("cylinder", (0.22, 0.22, 0.45), (0.0, 0.0, 0.8), cover, named=True, gloss=gloss),
        )
        objects.append(SceneObject(index, "totem", (x, y, 0.0), 0.0, parts, {"paint": colour}))
    return Scene(
        objects=tuple(objects),
        lights=lights,
        camera=boat_camera(config),
        water=surface("water", WATER_PAINT),
        sky_radiance=sky_radiance(lights[1]),
        conditions=conditions,
        fog_density=fog,
    )
