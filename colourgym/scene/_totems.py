"""The ``totems`` scenario: RobotX totems on open water."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.scene._batch import PART_SHAPES, SceneBatch
from colourgym.scene._lighting import LIGHT_DRAWS, outdoor_lights
from colourgym.scene._outdoor import (
    BLACK_PAINT,
    SKY_HORIZON,
    WATER_PAINT,
    WHITE_PAINT,
    OutdoorConfig,
    boat_camera,
    candidate_places,
    keep_apart,
    surface,
)
from colourgym.scene._scene import Part, Scene, SceneObject, Surface
from colourgym.scene._spectral import WAVELENGTHS, reflectance_from_srgb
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
        Inclusive range of the number of totems per scene (1-12). Totems stand at least 0.9 m
        apart, at the first of 48 tried places that are; at 12 a scene in about 150 has room
        for only 10 or 11.
    colours
        Cover paints to draw from (keys of :data:`TOTEM_PAINTS`).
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


#: Most totems a scene can have (:attr:`TotemsConfig.n_totems`).
MAX_TOTEMS = 12
#: Places tried per scene, in order, keeping each that is far enough from those kept.
_CANDIDATES = 4 * MAX_TOTEMS
_MIN_GAP = 0.9
#: Uniform draws per scene: the lights, then the number of totems, the places tried, a colour
#: and three jitters per totem. A fixed number, whatever the config: a batch of scenes is the
#: scenes drawn one at a time, and the lighting regime never shifts the layout.
DRAWS = LIGHT_DRAWS + 1 + 2 * _CANDIDATES + 4 * MAX_TOTEMS


def sample_totems_batch(
    rng: np.random.Generator, n: int, config: TotemsConfig = TotemsConfig()
) -> SceneBatch:
    """Sample ``n`` ``totems`` scenes from the scene stream ``rng``, vectorised.

    Each scene takes :data:`DRAWS` uniform draws, so ``n`` scenes at once are the scenes of
    ``n`` calls with one.
    """
    u = rng.random((n, DRAWS))
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    u = u[:, LIGHT_DRAWS:]
    lo, hi = config.n_totems
    wanted = lo + np.minimum((u[:, 0] * (hi - lo + 1)).astype(np.int64), hi - lo)
    xy = candidate_places(u[:, 1 : 1 + 2 * _CANDIDATES], config, config.distance)
    keep = keep_apart(xy, wanted, _MIN_GAP)
    scene_of, candidate = np.nonzero(keep)
    n_objects = keep.sum(axis=1)
    offsets = np.concatenate([[0], np.cumsum(n_objects)])
    slot = np.arange(len(scene_of)) - offsets[scene_of]
    colours = config.colours
    at = 1 + 2 * _CANDIDATES
    colour = np.minimum((u[scene_of, at + slot] * len(colours)).astype(np.int64),
                        len(colours) - 1)  # fmt: skip
    at += MAX_TOTEMS
    jitter = u[scene_of[:, None], at + 3 * slot[:, None] + np.arange(3)]
    j = config.paint_jitter
    base = np.array([TOTEM_PAINTS[c] for c in colours])[colour]
    paint = np.clip(base + (-j + 2 * j * jitter), 0.02, 0.98)
    refl = reflectance_from_srgb(paint) if len(paint) else np.zeros((0, len(WAVELENGTHS)))
    positions = xy[scene_of, candidate]

    r = light.regime
    sun_spd, sky_spd = light.sun_spd.reshape(n, -1), light.sky_spd.reshape(n, -1)
    sun_irradiance = np.full(n, r.sun_irradiance)
    sky_irradiance = np.full(n, r.sky_irradiance)
    sun_cos = np.maximum(0.0, -light.sun_direction[:, 2])
    camera = boat_camera(config)
    pose = np.zeros((len(scene_of), 13))
    pose[:, 0:6] = COVER_SIZE + COVER_OFFSET
    pose[:, 10:12] = positions
    sky_radiance = sky_spd * sky_irradiance[:, None] * SKY_HORIZON

    # Builds scene i from the arrays; it must not refer to the batch, or each batch would be
    # a reference cycle that only the garbage collector's rare full passes free.
    def build(i: int) -> Scene:
        a, b = int(offsets[i]), int(offsets[i + 1])
        white = surface("totem white", WHITE_PAINT)
        gloss = float(light.gloss[i])
        objects = []
        for index, k in enumerate(range(a, b)):
            name = colours[int(colour[k])]
            cover = Surface(f"totem {name}", tuple(float(v) for v in paint[k]), refl[k])
            parts = (
                Part("cylinder", (0.2, 0.2, 0.9), (0.0, 0.0, -0.1), white),
                Part("cylinder", COVER_SIZE, COVER_OFFSET, cover, named=True, gloss=gloss),
            )
            x, y = (float(v) for v in positions[k])
            objects.append(SceneObject(index, "totem", (x, y, 0.0), 0.0, parts, {"paint": name}))
        return Scene(
            objects=tuple(objects),
            lights=light.lights(i),
            camera=camera,
            water=surface("water", WATER_PAINT),
            sky_radiance=sky_radiance[i],
            conditions=light.conditions(i),
            fog_density=float(light.fog_density[i]),
        )

    return SceneBatch(
        n_objects=n_objects,
        camera=np.tile(
            [*camera.position, *camera.target, camera.yfov, camera.width, camera.height], (n, 1)
        ),
        fog_density=light.fog_density,
        sun_spd=sun_spd,
        sun_irradiance=sun_irradiance,
        sun_direction=light.sun_direction,
        sky_spd=sky_spd,
        sky_irradiance=sky_irradiance,
        sky_radiance=sky_radiance,
        # Scene.illuminant: the sun on a horizontal surface, then the sky.
        illuminant=(sun_irradiance * sun_cos)[:, None] * sun_spd
        + sky_irradiance[:, None] * sky_spd,
        part_object=np.arange(len(scene_of)),
        part_shape=np.full(len(scene_of), PART_SHAPES.index("cylinder")),
        part_pose=pose,
        part_reflectance=refl,
        part_emission=np.zeros_like(refl),
        part_emits=np.zeros(len(scene_of), dtype=bool),
        lit=np.ones(n, dtype=bool),
        build=build,
    )


#: The totem's coloured cover: radius, radius, height; its base above the anchor.
COVER_SIZE = (0.22, 0.22, 0.45)
COVER_OFFSET = (0.0, 0.0, 0.8)


def sample_totems(rng: np.random.Generator, config: TotemsConfig = TotemsConfig()) -> Scene:
    """Sample one ``totems`` scene from the scene stream ``rng``."""
    return sample_totems_batch(rng, 1, config).scene(0)
