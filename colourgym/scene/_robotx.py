"""RobotX scenarios beyond totems: buoys, the scan-the-code light buoy, the dock, the platform."""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np

from colourgym.scene._batch import PART_SHAPES, FrameParts, SceneBatch
from colourgym.scene._lighting import LIGHT_DRAWS, NOON_WHITE, outdoor_lights
from colourgym.scene._outdoor import candidate_places, surface
from colourgym.scene._paints import BUOY_PAINTS, SIGNAL_COLOURS, PaintedConfig, wear_attrs
from colourgym.scene._scene import Part, PartShape, Scene, SceneObject, Surface, float3
from colourgym.scene._sea_batch import (
    LAYOUT_DRAWS,
    MAX_OBJECTS,
    fixed_layout,
    lay_out,
    pick,
    reflectances,
    sea_batch,
)
from colourgym.scene._spectral import led_spd
from colourgym.utils._errors import ColourGymError

#: LED peak wavelengths of the light buoy's colours, nm (a 585-590 nm "amber" LED looks orange).
LED_PEAKS = {"red": 630.0, "green": 525.0, "blue": 465.0, "yellow": 578.0}

#: The dock's symbols.
DOCK_SHAPES = ("circle", "cross", "triangle", "rectangle")


def _check_colours(colours, valid, what: str) -> None:
    bad = [c for c in colours if c not in valid]
    if bad or not colours:
        raise ColourGymError(f"unknown {what} {bad}; valid: {', '.join(valid)}")


@dataclass(frozen=True)
class BuoysConfig(PaintedConfig):
    """Settings of the ``buoys`` scenario: marker, round and can buoys.

    Attributes
    ----------
    n_buoys
        Inclusive range of buoys per scene (1-12).
    kinds
        Buoy kinds to draw from (keys of :data:`BUOY_PAINTS`).
    """

    n_buoys: tuple[int, int] = (3, 6)
    kinds: tuple[str, ...] = tuple(BUOY_PAINTS)

    @property
    def max_objects(self) -> int:
        """The most objects a scene can hold (fewer may be visible)."""
        return self.n_buoys[1]

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (1 <= self.n_buoys[0] <= self.n_buoys[1] <= 12):
            raise ColourGymError(f"n_buoys must satisfy 1 <= low <= high <= 12, got {self.n_buoys}")
        _check_colours(self.kinds, tuple(BUOY_PAINTS), "buoy kind(s)")


#: Each buoy kind's (named) body: shape, size, offset of its base or centre.
BUOY_BODIES: dict[str, tuple[PartShape, tuple[float, float, float], tuple[float, float, float]]] = {
    "marker": ("cylinder", (0.16, 0.16, 1.1), (0.0, 0.0, -0.1)),
    "round": ("sphere", (0.3, 0.3, 0.3), (0.0, 0.0, 0.15)),
    "can": ("cylinder", (0.25, 0.25, 0.6), (0.0, 0.0, -0.1)),
}

#: Uniform draws per ``buoys`` scene: the lights, the layout, then a kind, a colour and three
#: draws of its paint's variation (wear or jitter) per buoy (see :mod:`colourgym.scene._sea_batch`).
BUOY_DRAWS = LIGHT_DRAWS + LAYOUT_DRAWS + 5 * MAX_OBJECTS


def sample_buoys_batch(
    rng: np.random.Generator, n: int, config: BuoysConfig = BuoysConfig()
) -> SceneBatch:
    """Sample ``n`` ``buoys`` scenes, vectorised: the scenes of ``n`` calls with one."""
    return buoys_from_draws(rng.random((n, BUOY_DRAWS)), config)


def buoys_from_draws(u: np.ndarray, config: BuoysConfig = BuoysConfig()) -> SceneBatch:
    """The ``buoys`` scenes of the uniform draws ``u``: ``(n, BUOY_DRAWS)``, a row per scene."""
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    layout = lay_out(u[:, LIGHT_DRAWS:], config.n_buoys, config, 0.9)
    kinds = config.kinds
    kind = pick(layout.draws(0)[:, 0], len(kinds))
    names = [list(BUOY_PAINTS[k]) for k in kinds]
    colour = pick(layout.draws(MAX_OBJECTS)[:, 0], np.array([len(c) for c in names])[kind])
    table = np.zeros((len(kinds), max(len(c) for c in names), 3))
    paints = config.paint_table("buoy")
    for i, k in enumerate(kinds):
        for j, c in enumerate(names[i]):
            table[i, j] = paints[k][c]
    paint, wear = config.vary(table[kind, colour], layout.draws(2 * MAX_OBJECTS, 3))
    refl = reflectances(paint)
    bodies = [BUOY_BODIES[k] for k in kinds]
    shape = np.array([PART_SHAPES.index(b[0]) for b in bodies], dtype=np.int64)[kind]
    pose = np.zeros((len(kind), 13))
    pose[:, 0:6] = np.array([(*b[1], *b[2]) for b in bodies]).reshape(-1, 6)[kind]
    pose[:, 10:12] = layout.positions
    offsets = layout.offsets

    def objects_of(i: int) -> list[SceneObject]:
        gloss = float(light.gloss[i])
        objects = []
        for index, k in enumerate(range(int(offsets[i]), int(offsets[i + 1]))):
            name = kinds[int(kind[k])]
            paint_name = names[int(kind[k])][int(colour[k])]
            shape_name, size, offset = BUOY_BODIES[name]
            skin = Surface(f"{name} buoy {paint_name}", float3(paint[k]), refl[k])
            parts = (Part(shape_name, size, offset, skin, True, gloss=gloss),)
            x, y = (float(v) for v in layout.positions[k])
            attrs = {"paint": paint_name, "buoy": name, **wear_attrs(wear, k)}
            objects.append(SceneObject(index, f"{name}-buoy", (x, y, 0.0), 0.0, parts, attrs))
        return objects

    return sea_batch(
        light, config, layout, shape=shape, pose=pose, reflectance=refl, objects_of=objects_of,
        frame_parts=_no_parts(refl.shape[1]),  # a buoy is all named, and there are no props
    )  # fmt: skip


def sample_buoys(rng: np.random.Generator, config: BuoysConfig = BuoysConfig()) -> Scene:
    """Sample one ``buoys`` scene."""
    return sample_buoys_batch(rng, 1, config).scene(0)


@dataclass(frozen=True)
class LightBuoyConfig(PaintedConfig):
    """Settings of the ``light-buoy`` scenario (scan the code).

    The panel shows three colours (no colour twice in a row), 1 s each, then is off for 2 s;
    a scene is the buoy at a random time of its 5 s cycle.

    Attributes
    ----------
    colours
        Colours of the sequence (keys of :data:`SIGNAL_COLOURS`).
    led_radiance
        The lit panel's radiance relative to a white surface in full sun (0-20).
    """

    colours: tuple[str, ...] = tuple(SIGNAL_COLOURS)
    led_radiance: float = 1.5
    distance: tuple[float, float] = (5.0, 10.0)

    @property
    def max_objects(self) -> int:
        """The most objects a scene can hold (fewer may be visible)."""
        return 1

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_colours(self.colours, tuple(SIGNAL_COLOURS), "light colour(s)")
        if len(self.colours) < 2:
            raise ColourGymError("a light sequence needs at least 2 colours")
        if not (0.0 < self.led_radiance <= 20.0):
            raise ColourGymError(f"led_radiance must be within (0, 20], got {self.led_radiance}")


#: The light buoy's cycle, seconds: three colours of 1 s each, then dark for the rest.
LIGHT_CYCLE_S = 5.0

#: How long the panel is lit in each cycle, seconds (1 s per colour).
LIGHT_LIT_S = 3.0


def light_sequences(colours: tuple[str, ...] = tuple(SIGNAL_COLOURS)) -> list[tuple[str, ...]]:
    """Every sequence the light buoy can show: three of ``colours``, none twice in a row.

    In ``itertools.product`` order (of ``colours``), so the list is the same in any process.
    """
    return list(_sequences(tuple(colours))[0])


@functools.lru_cache(maxsize=32)
def _sequences(colours: tuple[str, ...]) -> tuple[tuple[tuple[str, ...], ...], np.ndarray]:
    """The light sequences of ``colours`` and each one's colours as indices into ``colours``."""
    seqs = tuple(s for s in itertools.product(colours, repeat=3) if s[0] != s[1] and s[1] != s[2])
    index = np.array([[colours.index(c) for c in s] for s in seqs], dtype=np.int64)
    index.setflags(write=False)
    return seqs, index


def light_state(sequence, time_s: float) -> str:
    """The panel's colour at ``time_s`` of the cycle of ``sequence``, or ``"off"``."""
    t = float(time_s) % LIGHT_CYCLE_S
    return sequence[int(t)] if t < LIGHT_LIT_S else "off"


#: Uniform draws per ``light-buoy`` scene: the lights, the sequence (an index into
#: :func:`light_sequences`), the moment of the cycle, then the buoy's place (distance ahead,
#: place across). The sequence and the moment are drawn even when they are chosen, so a
#: chosen moment never moves the buoy.
LIGHT_BUOY_DRAWS = LIGHT_DRAWS + 4
#: The light buoy's black body under its panel: size, then offset of its centre (m).
LIGHT_BUOY_BODY = (0.5, 0.5, 1.6, 0.0, 0.0, 0.7)


def _no_parts(grid: int) -> FrameParts:
    """No unnamed parts and no props: a scenario whose objects are all named."""
    return FrameParts.of_parts(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros((0, 13)),
                               np.zeros((0, grid)))  # fmt: skip


#: The light buoy's LED panel (named) on its body's -y side: size, offset.
PANEL_SIZE = (0.5, 0.04, 0.5)
PANEL_OFFSET = (0.0, -0.27, 1.3)


def _check_moment(config: LightBuoyConfig, sequence, time_s) -> tuple | None:
    """``sequence`` as a tuple, or ``None``, having refused a bad sequence or moment."""
    if sequence is not None:
        sequence = tuple(sequence)
        if sequence not in light_sequences(config.colours):
            raise ColourGymError(
                f"a light sequence is three of {', '.join(config.colours)} with no colour "
                f"twice in a row, got {sequence!r}"
            )
    if time_s is not None and not math.isfinite(time_s):
        raise ColourGymError(f"time_s must be a finite number of seconds, got {time_s!r}")
    return sequence


def sample_light_buoy_batch(
    rng: np.random.Generator,
    n: int,
    config: LightBuoyConfig = LightBuoyConfig(),
    *,
    sequence=None,
    time_s: float | None = None,
) -> SceneBatch:
    """Sample ``n`` ``light-buoy`` scenes, vectorised: the scenes of ``n`` calls with one.

    ``sequence`` and ``time_s``, when given, replace the drawn ones in every scene (as in
    :func:`light_buoy_at`); the draws are the same either way.
    """
    sequence = _check_moment(config, sequence, time_s)  # before anything is drawn
    return light_buoy_from_draws(
        rng.random((n, LIGHT_BUOY_DRAWS)), config, sequence=sequence, time_s=time_s
    )


def light_buoy_from_draws(
    u: np.ndarray,
    config: LightBuoyConfig = LightBuoyConfig(),
    *,
    sequence=None,
    time_s: float | None = None,
) -> SceneBatch:
    """The ``light-buoy`` scenes of the uniform draws ``u``: ``(n, LIGHT_BUOY_DRAWS)``, a row each.

    ``sequence`` and ``time_s``, when given, replace the drawn ones (as in
    :func:`sample_light_buoy_batch`).
    """
    sequence = _check_moment(config, sequence, time_s)
    n = len(u)
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    own = u[:, LIGHT_DRAWS:]
    sequences = light_sequences(config.colours)
    seq = pick(own[:, 0], len(sequences))
    t = LIGHT_CYCLE_S * own[:, 1]
    if sequence is not None:
        seq = np.full(n, sequences.index(sequence))
    if time_s is not None:
        t = np.full(n, float(time_s) % LIGHT_CYCLE_S)
    xy = candidate_places(own[:, 2:4], config, config.distance, spread=0.5)[:, 0]
    layout = fixed_layout(xy[:, None], own[:, 4:])
    # The panel's colour (an index into config.colours) as light_state gives it; -1: off.
    phase = np.mod(t, LIGHT_CYCLE_S)
    step = np.minimum(phase.astype(np.int64), 2)
    colour_of = _sequences(tuple(config.colours))[1]
    panel_on = phase < LIGHT_LIT_S
    state = np.where(panel_on, colour_of[seq, step], -1)
    # The lit panel's radiance: relative to a white surface in full noon sun and sky (an LED
    # is as bright at dusk as at noon).
    led = np.array([led_spd(LED_PEAKS[c]) * config.led_radiance * NOON_WHITE
                    for c in config.colours])  # fmt: skip
    emission = np.where(panel_on[:, None], led[np.maximum(state, 0)], 0.0)
    yaw = -np.arctan2(xy[:, 0], xy[:, 1])  # face the panel (on the body's -y side) to the camera
    pose = np.zeros((n, 13))
    pose[:, 0:6] = PANEL_SIZE + PANEL_OFFSET
    pose[:, 9] = yaw
    pose[:, 10:12] = xy
    black = surface("led panel", config.paint_table("black"))
    refl = np.tile(black.reflectance, (n, 1))
    # The frame's unnamed parts: each buoy's black body under its panel.
    body_pose = np.zeros((n, 13))
    body_pose[:, 0:6] = LIGHT_BUOY_BODY
    body_pose[:, 9] = yaw
    body_pose[:, 10:12] = xy
    body_refl = surface("light buoy black", black.srgb).reflectance
    bodies = FrameParts.of_parts(
        np.arange(n), np.arange(n), np.full(n, PART_SHAPES.index("box")), body_pose,
        np.tile(body_refl, (n, 1)),
    )  # fmt: skip

    def state_of(i: int) -> str:
        return "off" if state[i] < 0 else config.colours[int(state[i])]

    def objects_of(i: int) -> list[SceneObject]:
        panel = Part("box", PANEL_SIZE, PANEL_OFFSET, black, named=True,
                     emission=emission[i] if panel_on[i] else None)  # fmt: skip
        body = Part("box", LIGHT_BUOY_BODY[:3], LIGHT_BUOY_BODY[3:],
                    surface("light buoy black", black.srgb))  # fmt: skip
        x, y = (float(v) for v in xy[i])
        return [SceneObject(0, "light-buoy", (x, y, 0.0), float(yaw[i]), (body, panel),
                            {"state": state_of(i)})]  # fmt: skip

    def conditions_of(i: int) -> dict:
        return {"sequence": list(sequences[int(seq[i])]), "time_s": float(t[i]),
                "state": state_of(i)}  # fmt: skip

    return sea_batch(
        light, config, layout, shape=np.full(n, PART_SHAPES.index("box")), pose=pose,
        reflectance=refl, objects_of=objects_of, emission=emission, emits=panel_on,
        conditions_of=conditions_of, frame_parts=bodies,
    )  # fmt: skip


def sample_light_buoy(
    rng: np.random.Generator, config: LightBuoyConfig = LightBuoyConfig()
) -> Scene:
    """Sample the light buoy at a random moment of its sequence."""
    return sample_light_buoy_batch(rng, 1, config).scene(0)


def light_buoy_at(
    rng: np.random.Generator,
    config: LightBuoyConfig = LightBuoyConfig(),
    *,
    sequence=None,
    time_s: float | None = None,
) -> Scene:
    """The light buoy :func:`sample_light_buoy` draws from ``rng``, shown at a chosen moment.

    The same draws are made whether or not ``sequence`` and ``time_s`` are given, so
    generators in the same state give the same buoy, position and light, and only the panel
    differs: a seed followed through the cycle is one buoy seen frame by frame.

    Parameters
    ----------
    rng
        The scene stream.
    config
        The scenario's settings.
    sequence
        Three colours of ``config.colours``, none twice in a row; ``None``: the drawn one.
    time_s
        Time within the cycle, seconds (taken modulo :data:`LIGHT_CYCLE_S`); ``None``: the
        drawn one.
    """
    return sample_light_buoy_batch(rng, 1, config, sequence=sequence, time_s=time_s).scene(0)


@dataclass(frozen=True)
class DockConfig(PaintedConfig):
    """Settings of the ``dock`` scenario: three bays, each with a placard and a symbol.

    Attributes
    ----------
    colours
        Symbol colours (keys of :data:`SIGNAL_COLOURS`).
    shapes
        Symbol shapes (of :data:`DOCK_SHAPES`).
    """

    colours: tuple[str, ...] = tuple(SIGNAL_COLOURS)
    shapes: tuple[str, ...] = DOCK_SHAPES
    distance: tuple[float, float] = (6.0, 9.0)

    @property
    def max_objects(self) -> int:
        """The most objects a scene can hold (fewer may be visible)."""
        return 3

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_colours(self.colours, tuple(SIGNAL_COLOURS), "symbol colour(s)")
        _check_colours(self.shapes, DOCK_SHAPES, "shape(s)")


#: Height of a placard's centre above its anchor, metres.
PLACARD_Z = 1.1
#: A placard's white board: size, then offset of its centre (m).
PLACARD_BOARD = (1.0, 0.06, 1.0, 0.0, 0.0, PLACARD_Z)
#: Each bay's post under its placard: size, grey, how far behind the placard, height of
#: its centre (m).
DOCK_POST_SIZE = (0.12, 0.12, 0.8)
DOCK_POST_GREY = (0.4, 0.4, 0.4)
DOCK_POST_BEHIND = 0.1
DOCK_POST_Z = 0.2

#: A prism's axis turned from +z to -y (towards the camera), its +y corner turned up.
_FACING = (math.pi / 2, 0.0, 0.0)
_UPRIGHT = (0.0, 0.0, 0.0)

#: Each symbol's (named) parts, 0.5 m across on the front (-y) face of its placard: shape,
#: size, offset from the placard's anchor and rotation. A cross is two bars.
SYMBOL_PARTS: dict[str, tuple[tuple[PartShape, tuple, tuple, tuple], ...]] = {
    "circle": (("cylinder", (0.25, 0.25, 0.04), (0.0, -0.03, PLACARD_Z), _FACING),),
    "cross": (
        ("box", (0.5, 0.04, 0.12), (0.0, -0.05, PLACARD_Z), _UPRIGHT),
        ("box", (0.12, 0.04, 0.5), (0.0, -0.051, PLACARD_Z), _UPRIGHT),
    ),
    "triangle": (("triangle", (0.3, 0.3, 0.04), (0.0, -0.03, PLACARD_Z - 0.05), _FACING),),
    "rectangle": (("box", (0.5, 0.04, 0.32), (0.0, -0.05, PLACARD_Z), _UPRIGHT),),
}

#: Bays of the dock, their spacing across (metres) and the range of the dock's offset across.
DOCK_BAYS = 3
BAY_SPACING = 1.6
DOCK_OFFSET = (-0.6, 0.6)

#: Uniform draws per ``dock`` scene: the lights, the dock's distance ahead and its offset
#: across, then per bay a colour (a block of one per bay), a shape (likewise), and three
#: draws of its paint's variation, wear or jitter (three per bay).
DOCK_DRAWS = LIGHT_DRAWS + 2 + 5 * DOCK_BAYS


def _symbol_table(shapes: tuple[str, ...]) -> tuple[np.ndarray, ...]:
    """The parts of the symbols ``shapes`` as rows of one table.

    Returns each symbol's first row and its number of rows, then each row's shape (an index
    into ``PART_SHAPES``) and its size, offset and rotation.
    """
    first: list[int] = []
    count: list[int] = []
    part_shape: list[int] = []
    geometry: list[tuple[float, ...]] = []
    for name in shapes:
        first.append(len(part_shape))
        count.append(len(SYMBOL_PARTS[name]))
        for shape, size, offset, rotation in SYMBOL_PARTS[name]:
            part_shape.append(PART_SHAPES.index(shape))
            geometry.append((*size, *offset, *rotation))
    return np.array(first), np.array(count), np.array(part_shape), np.array(geometry)


def sample_dock_batch(
    rng: np.random.Generator, n: int, config: DockConfig = DockConfig()
) -> SceneBatch:
    """Sample ``n`` ``dock`` scenes, vectorised: the scenes of ``n`` calls with one.

    Three placards in a row, each with a symbol of a colour and a shape; the symbol's parts
    are the placard's named parts, its white body and its post are not.
    """
    return dock_from_draws(rng.random((n, DOCK_DRAWS)), config)


def dock_from_draws(u: np.ndarray, config: DockConfig = DockConfig()) -> SceneBatch:
    """The ``dock`` scenes of the uniform draws ``u``: ``(n, DOCK_DRAWS)``, a row per scene."""
    n = len(u)
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    near, far = config.distance
    ahead = near + (far - near) * u[:, LIGHT_DRAWS]
    lo, hi = DOCK_OFFSET
    across = lo + (hi - lo) * u[:, LIGHT_DRAWS + 1]
    # The middle bay at the dock's offset, the others a bay's spacing either side.
    positions = np.empty((n, DOCK_BAYS, 2))
    positions[..., 0] = across[:, None] + (np.arange(DOCK_BAYS) - 1) * BAY_SPACING
    positions[..., 1] = ahead[:, None]
    layout = fixed_layout(positions, u[:, LIGHT_DRAWS + 2 :])
    colours, shapes = config.colours, config.shapes
    colour = pick(layout.draws(0)[:, 0], len(colours))
    shape = pick(layout.draws(DOCK_BAYS)[:, 0], len(shapes))
    signal = config.paint_table("signal")
    base = np.array([signal[c] for c in colours])[colour]
    paint, wear = config.vary(base, layout.draws(2 * DOCK_BAYS, 3))
    refl = reflectances(paint)
    # Each placard's named parts, object after object.
    first, count, part_shape, geometry = _symbol_table(shapes)
    part_object = np.repeat(np.arange(len(shape)), count[shape])
    part_start = np.concatenate([[0], np.cumsum(count[shape])])
    row = first[shape][part_object] + np.arange(len(part_object)) - part_start[part_object]
    pose = np.zeros((len(part_object), 13))
    pose[:, 0:9] = geometry[row]
    pose[:, 10:12] = layout.positions[part_object]
    offsets = layout.offsets
    # The frame's unnamed parts: each placard's white board, then the scene's posts.
    k = len(shape)
    board, post = np.zeros((k, 13)), np.zeros((k, 13))
    board[:, 0:6] = PLACARD_BOARD
    board[:, 10:12] = layout.positions
    post[:, 0:3] = DOCK_POST_SIZE
    post[:, 3] = layout.positions[:, 0]
    post[:, 4] = layout.positions[:, 1] + DOCK_POST_BEHIND
    post[:, 5] = DOCK_POST_Z
    frame_parts = FrameParts.of_parts(
        np.concatenate([layout.scene_of, layout.scene_of]),
        np.concatenate([np.arange(k), np.full(k, -1)]),
        np.full(2 * k, PART_SHAPES.index("box")), np.concatenate([board, post]),
        np.concatenate([
            np.tile(surface("placard white", config.paint_table("white")).reflectance, (k, 1)),
            np.tile(surface("post", DOCK_POST_GREY).reflectance, (k, 1)),
        ]),
    )  # fmt: skip

    def objects_of(i: int) -> list[SceneObject]:
        gloss = float(light.gloss[i])
        white = surface("placard white", config.paint_table("white"))
        objects = []
        for index, k in enumerate(range(int(offsets[i]), int(offsets[i + 1]))):
            colour_name, shape_name = colours[int(colour[k])], shapes[int(shape[k])]
            skin = Surface(f"symbol {colour_name}", float3(paint[k]), refl[k])
            symbol = tuple(
                Part(part, size, offset, skin, True, rotation, gloss)
                for part, size, offset, rotation in SYMBOL_PARTS[shape_name]
            )
            placard = Part("box", PLACARD_BOARD[:3], PLACARD_BOARD[3:], white)
            x, y = (float(v) for v in layout.positions[k])
            attrs = {"paint": colour_name, "shape": shape_name, "bay": index,
                     **wear_attrs(wear, k)}  # fmt: skip
            objects.append(
                SceneObject(index, "placard", (x, y, 0.0), 0.0, (placard, *symbol), attrs)
            )
        return objects

    def props_of(i: int) -> list[Part]:
        post = surface("post", DOCK_POST_GREY)
        return [
            Part(
                "box", DOCK_POST_SIZE, (float(x), float(y) + DOCK_POST_BEHIND, DOCK_POST_Z), post
            )  # fmt: skip
            for x, y in layout.positions[int(offsets[i]) : int(offsets[i + 1])]
        ]

    return sea_batch(
        light, config, layout, shape=part_shape[row], pose=pose, reflectance=refl[part_object],
        objects_of=objects_of, part_object=part_object, props_of=props_of,
        frame_parts=frame_parts,
    )  # fmt: skip


def sample_dock(rng: np.random.Generator, config: DockConfig = DockConfig()) -> Scene:
    """Sample the dock: three placards in a row, each with a symbol of a colour and a shape."""
    return sample_dock_batch(rng, 1, config).scene(0)


@dataclass(frozen=True)
class DeliverConfig(PaintedConfig):
    """Settings of the ``deliver`` scenario: a floating platform with one colour per face.

    Attributes
    ----------
    colours
        Face colours, four distinct ones drawn per platform (keys of :data:`SIGNAL_COLOURS`).
    """

    colours: tuple[str, ...] = tuple(SIGNAL_COLOURS)
    distance: tuple[float, float] = (6.0, 10.0)

    @property
    def max_objects(self) -> int:
        """The most objects a scene can hold (fewer may be visible)."""
        return 4

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_colours(self.colours, tuple(SIGNAL_COLOURS), "face colour(s)")
        if len(set(self.colours)) < 4:
            raise ColourGymError("the platform's four faces need 4 distinct colours")


#: The platform's faces: panels on the four sides of a 1.2 m tower standing on it.
PLATFORM_FACES = 4
FACE_SIZE = (1.1, 0.04, 1.0)
#: The platform's grey deck and tower: size and height of the centre (m), and their grey.
PLATFORM_PROPS = (((2.4, 2.4, 0.4), 0.1), ((1.2, 1.2, 1.2), 1.0))
PLATFORM_GREY = (0.45, 0.45, 0.45)
FACE_OFFSET = (0.0, 0.0, 1.05)
#: How far each face stands from the tower's axis, metres.
FACE_RADIUS = 0.62

#: Uniform draws per ``deliver`` scene: the lights, the platform's place (distance ahead,
#: place across), its heading, the faces' colours (an index into the orders of four distinct
#: colours), then three draws of each face's paint's variation (wear or jitter).
DELIVER_DRAWS = LIGHT_DRAWS + 4 + 3 * PLATFORM_FACES


def sample_deliver_batch(
    rng: np.random.Generator, n: int, config: DeliverConfig = DeliverConfig()
) -> SceneBatch:
    """Sample ``n`` ``deliver`` scenes, vectorised: the scenes of ``n`` calls with one.

    The platform stands at a random heading, each face of its tower a distinct colour.
    """
    return deliver_from_draws(rng.random((n, DELIVER_DRAWS)), config)


def deliver_from_draws(u: np.ndarray, config: DeliverConfig = DeliverConfig()) -> SceneBatch:
    """The ``deliver`` scenes of the uniform draws ``u``: ``(n, DELIVER_DRAWS)``, a row each."""
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    own = u[:, LIGHT_DRAWS:]
    centre = candidate_places(own[:, 0:2], config, config.distance, spread=0.4)[:, 0]
    yaw = -math.pi + 2 * math.pi * own[:, 2]
    colours = tuple(dict.fromkeys(config.colours))  # four distinct faces
    orders = np.array(list(itertools.permutations(range(len(colours)), PLATFORM_FACES)))
    colour = orders[pick(own[:, 3], len(orders))].reshape(-1)
    # Each face on its side of the tower, turned with the platform.
    angle = np.arange(PLATFORM_FACES) * math.pi / 2
    px, py = FACE_RADIUS * np.sin(angle), -FACE_RADIUS * np.cos(angle)
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    positions = np.stack(
        [centre[:, :1] + c * px - s * py, centre[:, 1:] + s * px + c * py], axis=-1
    )
    face_yaw = (yaw[:, None] + angle).reshape(-1)
    layout = fixed_layout(positions, own[:, 4:])
    signal = config.paint_table("signal")
    base = np.array([signal[name] for name in colours])[colour]
    paint, wear = config.vary(base, layout.draws(0, 3))
    refl = reflectances(paint)
    pose = np.zeros((len(colour), 13))
    pose[:, 0:6] = FACE_SIZE + FACE_OFFSET
    pose[:, 9] = face_yaw
    pose[:, 10:12] = layout.positions

    def objects_of(i: int) -> list[SceneObject]:
        gloss = float(light.gloss[i])
        objects = []
        for face, k in enumerate(range(i * PLATFORM_FACES, (i + 1) * PLATFORM_FACES)):
            name = colours[int(colour[k])]
            skin = Surface(f"face {name}", float3(paint[k]), refl[k])
            panel = Part("box", FACE_SIZE, FACE_OFFSET, skin, True, gloss=gloss)
            x, y = (float(v) for v in layout.positions[k])
            attrs = {"paint": name, "face": face, **wear_attrs(wear, k)}
            objects.append(
                SceneObject(face, "platform-face", (x, y, 0.0), float(face_yaw[k]), (panel,), attrs)
            )
        return objects

    def props_of(i: int) -> tuple[Part, ...]:
        grey = surface("platform grey", PLATFORM_GREY)
        x, y = (float(v) for v in centre[i])
        turn = (0.0, 0.0, float(yaw[i]))
        return tuple(Part("box", size, (x, y, z), grey, rotation=turn)
                     for size, z in PLATFORM_PROPS)  # fmt: skip

    # The frame's unnamed parts: the platform's deck and tower, turned with it.
    n = len(u)
    props = np.zeros((n, len(PLATFORM_PROPS), 13))
    for j, (size, z) in enumerate(PLATFORM_PROPS):
        props[:, j, 0:3] = size
        props[:, j, 3:5] = centre
        props[:, j, 5] = z
        props[:, j, 8] = yaw
    frame_parts = FrameParts.of_parts(
        np.repeat(np.arange(n), len(PLATFORM_PROPS)), np.full(n * len(PLATFORM_PROPS), -1),
        np.full(n * len(PLATFORM_PROPS), PART_SHAPES.index("box")), props.reshape(-1, 13),
        np.tile(surface("platform grey", PLATFORM_GREY).reflectance,
                (n * len(PLATFORM_PROPS), 1)),
    )  # fmt: skip

    def conditions_of(i: int) -> dict:
        return {"platform_yaw_deg": math.degrees(float(yaw[i]))}

    return sea_batch(
        light, config, layout, shape=np.full(len(colour), PART_SHAPES.index("box")), pose=pose,
        reflectance=refl, objects_of=objects_of, props_of=props_of, conditions_of=conditions_of,
        frame_parts=frame_parts,
    )  # fmt: skip


def sample_deliver(rng: np.random.Generator, config: DeliverConfig = DeliverConfig()) -> Scene:
    """Sample the detect-and-deliver platform at a random heading."""
    return sample_deliver_batch(rng, 1, config).scene(0)
