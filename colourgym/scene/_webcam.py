"""The ``webcam`` scenario: the seed paper's setting, a coloured card held up to a laptop camera."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from colourgym.scene._batch import PART_SHAPES, FrameParts, SceneBatch, camera_row
from colourgym.scene._lighting import (
    INDOOR_LIGHT_DRAWS,
    LAMP_AZIMUTH_DEG,
    LAMP_ELEVATION_DEG,
    LAMPS,
    ROOM_IRRADIANCE,
    indoor_lights,
)
from colourgym.scene._outdoor import ViewConfig, jittered_paints, surface
from colourgym.scene._scene import CameraPose, Part, Scene, SceneObject, Surface, float3
from colourgym.scene._sea_batch import pick, reflectances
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
        srgb = float3(np.clip(colour.XYZ_to_sRGB(xyz), 0, 1))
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
    lamp_place_deg
        The lamp's elevation and azimuth, degrees, the same in every scene (within
        ``LAMP_ELEVATION_DEG`` and ``LAMP_AZIMUTH_DEG`` of ``scene._lighting``): one lamp
        through a session, as :func:`session_lamp` draws it. ``None``: drawn per scene. The
        draws are made either way, so fixing it never moves the cards.
    """

    regime: str = "indoor"
    paints: Literal["uniform", "prototypes", "colorchecker"] = "uniform"
    prototype_jitter: float = 0.12
    distance: tuple[float, float] = (0.35, 0.5)
    yfov_deg: float = 45.0
    lamp_place_deg: tuple[float, float] | None = None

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
        if self.lamp_place_deg is not None:
            (e_lo, e_hi), (a_lo, a_hi) = LAMP_ELEVATION_DEG, LAMP_AZIMUTH_DEG
            place = tuple(self.lamp_place_deg)
            if len(place) != 2 or not (e_lo <= place[0] <= e_hi and a_lo <= place[1] <= a_hi):
                raise ColourGymError(
                    f"lamp_place_deg is (elevation, azimuth) within ({e_lo:g}-{e_hi:g}, "
                    f"{a_lo:g}-{a_hi:g}) degrees, got {self.lamp_place_deg!r}"
                )


def session_lamp(rng: np.random.Generator, lamps: tuple[str, ...] = LAMPS) -> dict:
    """One room's lamp for a whole session: which lamp, and where it stands.

    Returns the :class:`WebcamConfig` options (``regime`` and ``lamp_place_deg``) that light
    every card of the session alike, drawn uniformly: a lamp of ``lamps``, its elevation
    within ``LAMP_ELEVATION_DEG`` and its azimuth within ``LAMP_AZIMUTH_DEG``.
    """
    if not lamps or any(lamp not in LAMPS for lamp in lamps):
        raise ColourGymError(f"unknown lamp(s) in {lamps!r}; valid lamps: {', '.join(LAMPS)}")
    u = rng.random(3)
    lamp = lamps[min(int(u[0] * len(lamps)), len(lamps) - 1)]
    (e_lo, e_hi), (a_lo, a_hi) = LAMP_ELEVATION_DEG, LAMP_AZIMUTH_DEG
    place = (e_lo + (e_hi - e_lo) * float(u[1]), a_lo + (a_hi - a_lo) * float(u[2]))
    return {"regime": lamp, "lamp_place_deg": place}


#: Uniform draws per ``webcam`` scene: the lamp's (:data:`INDOOR_LIGHT_DRAWS`), then the
#: paint (a choice of prototype or patch, then three channels: the uniform paint's, or the
#: jitters of a prototype), the distance, the tilt (about x, about z), and the card's place
#: across and up.
WEBCAM_DRAWS = INDOOR_LIGHT_DRAWS + 4 + 1 + 2 + 2

#: The range of the uniform paints' channels, sRGB.
UNIFORM_PAINTS = (0.03, 0.97)
#: The card's tilt about x and about z, radians (uniform within +-), and its place across
#: and up, as a share of the view's height (likewise).
CARD_TILT = (0.25, 0.3)
CARD_SHIFT = 0.1


def _card_paints(choice: np.ndarray, channels: np.ndarray, config: WebcamConfig):
    """The cards' paints from their draws: a choice, then three channels, per card.

    Returns
    -------
    labels : tuple of str
        What the cards are called, indexed by ``index``.
    index : numpy.ndarray
        ``(n,)`` each card's prototype or patch (all 0 for uniform paints).
    paint, reflectance : numpy.ndarray
        ``(n, 3)`` sRGB and ``(n, 81)`` reflectances: recovered from the paints, or measured.
    measured : tuple of Surface or None
        The ColorChecker's patches, indexed by ``index``; ``None``: painted cards.
    """
    if config.paints == "uniform":
        lo, hi = UNIFORM_PAINTS
        paint = lo + (hi - lo) * channels
        return ("card",), np.zeros(len(choice), dtype=np.int64), paint, reflectances(paint), None
    if config.paints == "colorchecker":
        patches = colorchecker_surfaces()
        index = pick(choice, len(patches))
        paint = np.array([p.srgb for p in patches])[index]
        refl = np.array([p.reflectance for p in patches])[index]
        labels = tuple(p.name.removeprefix("colorchecker ") for p in patches)
        return labels, index, paint, refl, patches
    labels = tuple(PROTOTYPE_PAINTS)
    index = pick(choice, len(labels))
    base = np.array([PROTOTYPE_PAINTS[name] for name in labels])[index]
    paint = jittered_paints(base, channels, config.prototype_jitter)
    return labels, index, paint, reflectances(paint), None


def sample_webcam_batch(
    rng: np.random.Generator, n: int, config: WebcamConfig = WebcamConfig()
) -> SceneBatch:
    """Sample ``n`` ``webcam`` scenes, vectorised: the scenes of ``n`` calls with one.

    Each a card filling most of the view, tilted a little, under one lamp.
    """
    return webcam_from_draws(rng.random((n, WEBCAM_DRAWS)), config)


def webcam_from_draws(u: np.ndarray, config: WebcamConfig = WebcamConfig()) -> SceneBatch:
    """The ``webcam`` scenes of the uniform draws ``u``: ``(n, WEBCAM_DRAWS)``, a row per scene."""
    n = len(u)
    lamps = LAMPS if config.regime == "indoor" else (config.regime,)
    lamp_draws = u[:, :INDOOR_LIGHT_DRAWS]
    if config.lamp_place_deg is not None:  # the draws that give this place, in every scene
        (e_lo, e_hi), (a_lo, a_hi) = LAMP_ELEVATION_DEG, LAMP_AZIMUTH_DEG
        elevation, azimuth = config.lamp_place_deg
        lamp_draws = lamp_draws.copy()
        lamp_draws[:, 1] = (elevation - e_lo) / (e_hi - e_lo)
        lamp_draws[:, 2] = (azimuth - a_lo) / (a_hi - a_lo)
    light = indoor_lights(lamp_draws, lamps)
    own = u[:, INDOOR_LIGHT_DRAWS:]
    labels, index, paint, refl, measured = _card_paints(own[:, 0], own[:, 1:4], config)
    near, far = config.distance
    d = near + (far - near) * own[:, 4]
    # The card fills most of the view: about 70 % of its height.
    view_h = 2 * d * math.tan(math.radians(config.yfov_deg) / 2)
    h = 0.7 * view_h
    w = h * 1.4
    tx, tz = CARD_TILT
    tilt_x = -tx + 2 * tx * own[:, 5]
    tilt_z = -tz + 2 * tz * own[:, 6]
    x = (-CARD_SHIFT + 2 * CARD_SHIFT * own[:, 7]) * view_h
    z = 1.0 + (-CARD_SHIFT + 2 * CARD_SHIFT * own[:, 8]) * view_h
    pose = np.zeros((n, 13))
    pose[:, 0], pose[:, 1], pose[:, 2] = w, 0.004, h
    pose[:, 6], pose[:, 8] = tilt_x, tilt_z
    pose[:, 10], pose[:, 11], pose[:, 12] = x, d, z
    camera = CameraPose(
        position=(0.0, 0.0, 1.0),
        target=(0.0, 1.0, 1.0),
        yfov=math.radians(config.yfov_deg),
        width=config.width,
        height=config.height,
    )
    spd = light.spd.reshape(n, -1)
    lamp_irradiance, room_irradiance = np.ones(n), np.full(n, ROOM_IRRADIANCE)
    sky_radiance = spd * ROOM_IRRADIANCE

    # Builds scene i; it must not refer to the batch (see scene._sea_batch.sea_batch).
    def build(i: int) -> Scene:
        label = labels[int(index[i])]
        if measured is not None:
            skin = measured[int(index[i])]
        else:
            skin = Surface(f"card {label}", float3(paint[i]), refl[i])
        size = (float(w[i]), 0.004, float(h[i]))
        tilt = (float(tilt_x[i]), 0.0, float(tilt_z[i]))
        card = Part("box", size, (0.0, 0.0, 0.0), skin, True, tilt)
        position = (float(x[i]), float(d[i]), float(z[i]))
        obj = SceneObject(0, "card", position, 0.0, (card,), {"paint": label})
        return Scene(
            objects=(obj,),
            lights=light.lights(i),
            camera=camera,
            water=surface("wall", WALL_PAINT),
            sky_radiance=sky_radiance[i],
            conditions={**light.conditions(i), "distance_m": float(d[i])},
            environment="room",
        )

    return SceneBatch(
        n_objects=np.ones(n, dtype=np.int64),
        camera=np.tile(camera_row(camera), (n, 1)),
        fog_density=np.zeros(n),
        sun_spd=spd,
        sun_irradiance=lamp_irradiance,
        sun_direction=light.direction,
        sky_spd=spd,
        sky_irradiance=room_irradiance,
        sky_radiance=sky_radiance,
        # Scene.illuminant indoors: the lamp whole (not on a horizontal surface), then the room.
        illuminant=lamp_irradiance[:, None] * spd + room_irradiance[:, None] * spd,
        part_object=np.arange(n),
        part_shape=np.full(n, PART_SHAPES.index("box")),
        part_pose=pose,
        part_reflectance=refl,
        part_emission=np.zeros_like(refl),
        part_emits=np.zeros(n, dtype=bool),
        lit=np.ones(n, dtype=bool),
        build=build,
        frame_parts=FrameParts.of_scenes([]),
        indoors=np.ones(n, dtype=bool),
        wall_reflectance=np.tile(surface("wall", WALL_PAINT).reflectance, (n, 1)),
    )


def sample_webcam(rng: np.random.Generator, config: WebcamConfig = WebcamConfig()) -> Scene:
    """Sample one card in front of the webcam, under one lamp."""
    return sample_webcam_batch(rng, 1, config).scene(0)
