"""The ``totems`` scenario: RobotX totems on open water."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.scene._batch import PART_SHAPES, FrameParts, SceneBatch
from colourgym.scene._lighting import LIGHT_DRAWS, outdoor_lights
from colourgym.scene._outdoor import surface
from colourgym.scene._paints import TOTEM_PAINTS, PaintedConfig, wear_attrs
from colourgym.scene._scene import Part, Scene, SceneObject, Surface, float3
from colourgym.scene._sea_batch import (
    LAYOUT_DRAWS,
    MAX_OBJECTS,
    lay_out,
    pick,
    reflectances,
    sea_batch,
)
from colourgym.utils._errors import ColourGymError


@dataclass(frozen=True)
class TotemsConfig(PaintedConfig):
    """Settings of the ``totems`` scenario.

    Attributes
    ----------
    n_totems
        Inclusive range of the number of totems per scene (1-12). Totems stand at least 0.9 m
        apart, at the first of 48 tried places that are; at 12 a scene in about 150 has room
        for only 10 or 11.
    colours
        Cover paints to draw from (keys of :data:`TOTEM_PAINTS`), in the paint set
        ``paints`` (see :class:`~colourgym.scene._paints.PaintedConfig`).
    """

    n_totems: tuple[int, int] = (3, 6)
    colours: tuple[str, ...] = tuple(TOTEM_PAINTS)

    @property
    def max_objects(self) -> int:
        """The most objects a scene can hold (fewer may be visible)."""
        return self.n_totems[1]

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


#: Uniform draws per scene: the lights, the layout, then a colour and three draws of its
#: paint's variation (wear or jitter) per totem.
#: A fixed number, whatever the config: a batch of scenes is the scenes drawn one at a time,
#: and the lighting regime never shifts the layout.
DRAWS = LIGHT_DRAWS + LAYOUT_DRAWS + 4 * MAX_OBJECTS


def sample_totems_batch(
    rng: np.random.Generator, n: int, config: TotemsConfig = TotemsConfig()
) -> SceneBatch:
    """Sample ``n`` ``totems`` scenes from the scene stream ``rng``, vectorised.

    Each scene takes :data:`DRAWS` uniform draws, so ``n`` scenes at once are the scenes of
    ``n`` calls with one.
    """
    return totems_from_draws(rng.random((n, DRAWS)), config)


def totems_from_draws(u: np.ndarray, config: TotemsConfig = TotemsConfig()) -> SceneBatch:
    """The ``totems`` scenes of the uniform draws ``u``: ``(n, DRAWS)``, a row per scene."""
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    layout = lay_out(u[:, LIGHT_DRAWS:], config.n_totems, config, 0.9)
    colours = config.colours
    colour = pick(layout.draws(0)[:, 0], len(colours))
    table = config.paint_table("totem")
    base = np.array([table[c] for c in colours])[colour]
    paint, wear = config.vary(base, layout.draws(MAX_OBJECTS, 3))
    refl = reflectances(paint)
    positions = layout.positions
    pose = np.zeros((len(colour), 13))
    pose[:, 0:6] = COVER_SIZE + COVER_OFFSET
    pose[:, 10:12] = positions
    offsets = layout.offsets
    white_refl = surface("totem white", config.paint_table("white")).reflectance
    body = np.zeros((len(colour), 13))
    body[:, 0:6] = BODY_SIZE + BODY_OFFSET
    body[:, 10:12] = positions
    bodies = FrameParts(
        layout.scene_of, np.arange(len(colour)),
        np.full(len(colour), PART_SHAPES.index("cylinder")), body,
        np.broadcast_to(white_refl, (len(colour), len(white_refl))).copy(),
    )  # fmt: skip

    def objects_of(i: int) -> list[SceneObject]:
        white = surface("totem white", config.paint_table("white"))
        gloss = float(light.gloss[i])
        objects = []
        for index, k in enumerate(range(int(offsets[i]), int(offsets[i + 1]))):
            name = colours[int(colour[k])]
            cover = Surface(f"totem {name}", float3(paint[k]), refl[k])
            parts = (
                Part("cylinder", BODY_SIZE, BODY_OFFSET, white),
                Part("cylinder", COVER_SIZE, COVER_OFFSET, cover, named=True, gloss=gloss),
            )
            x, y = (float(v) for v in positions[k])
            attrs = {"paint": name, **wear_attrs(wear, k)}
            objects.append(SceneObject(index, "totem", (x, y, 0.0), 0.0, parts, attrs))
        return objects

    return sea_batch(
        light, config, layout, shape=np.full(len(colour), PART_SHAPES.index("cylinder")),
        pose=pose, reflectance=refl, objects_of=objects_of, frame_parts=bodies,
    )  # fmt: skip


#: The totem's coloured cover: radius, radius, height; its base above the anchor.
COVER_SIZE = (0.22, 0.22, 0.45)
COVER_OFFSET = (0.0, 0.0, 0.8)
#: Its white body, below and inside the cover.
BODY_SIZE = (0.2, 0.2, 0.9)
BODY_OFFSET = (0.0, 0.0, -0.1)


def sample_totems(rng: np.random.Generator, config: TotemsConfig = TotemsConfig()) -> Scene:
    """Sample one ``totems`` scene from the scene stream ``rng``."""
    return sample_totems_batch(rng, 1, config).scene(0)
