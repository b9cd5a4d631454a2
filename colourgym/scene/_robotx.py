"""RobotX scenarios beyond totems: buoys, the scan-the-code light buoy, the dock, the platform."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from colourgym.scene._batch import PART_SHAPES, SceneBatch
from colourgym.scene._lighting import LIGHT_DRAWS, outdoor_lights, sample_outdoor_light
from colourgym.scene._outdoor import (
    BLACK_PAINT,
    WATER_PAINT,
    WHITE_PAINT,
    OutdoorConfig,
    boat_camera,
    jittered,
    jittered_paints,
    linear_to_srgb,
    place,
    sky_radiance,
    surface,
)
from colourgym.scene._scene import Part, Scene, SceneObject, Surface
from colourgym.scene._sea_batch import (
    LAYOUT_DRAWS,
    MAX_OBJECTS,
    lay_out,
    pick,
    reflectances,
    sea_batch,
)
from colourgym.scene._spectral import led_spd
from colourgym.utils._errors import ColourGymError

#: Buoy kinds and paints as the RobotX simulator (VRX) lists them, in linear RGB.
BUOY_PAINTS: dict[str, dict[str, tuple[float, float, float]]] = {
    "marker": {
        "red": (0.792, 0.004, 0.027), "green": (0.063, 0.439, 0.259),
        "white": (0.8, 0.8, 0.8), "black": (0.003, 0.003, 0.003),
    },
    "round": {"orange": (0.992, 0.188, 0.0), "white": (0.8, 0.8, 0.8), "black": (0.003,) * 3},
    "can": {"red": (0.663, 0.278, 0.255), "green": (0.337, 0.580, 0.475)},
}  # fmt: skip

#: The colours of the light buoy, the dock's symbols and the delivery platform's faces.
SIGNAL_COLOURS: dict[str, tuple[float, float, float]] = {
    "red": (1.0, 0.0, 0.0),
    "green": (0.0, 1.0, 0.0),
    "blue": (0.0, 0.0, 1.0),
    "yellow": (1.0, 1.0, 0.0),
}

#: LED peak wavelengths of the light buoy's colours, nm (a 585-590 nm "amber" LED looks orange).
LED_PEAKS = {"red": 630.0, "green": 525.0, "blue": 465.0, "yellow": 578.0}

#: The dock's symbols.
DOCK_SHAPES = ("circle", "cross", "triangle", "rectangle")


def _sea_scene(objects, lights, conditions, fog, config, props=()) -> Scene:
    return Scene(
        objects=tuple(objects),
        lights=lights,
        camera=boat_camera(config),
        water=surface("water", WATER_PAINT),
        sky_radiance=sky_radiance(lights[1]),
        conditions=conditions,
        props=tuple(props),
        fog_density=fog,
    )


def _check_colours(colours, valid, what: str) -> None:
    bad = [c for c in colours if c not in valid]
    if bad or not colours:
        raise ColourGymError(f"unknown {what} {bad}; valid: {', '.join(valid)}")


@dataclass(frozen=True)
class BuoysConfig(OutdoorConfig):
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
BUOY_BODIES: dict[str, tuple[str, tuple[float, float, float], tuple[float, float, float]]] = {
    "marker": ("cylinder", (0.16, 0.16, 1.1), (0.0, 0.0, -0.1)),
    "round": ("sphere", (0.3, 0.3, 0.3), (0.0, 0.0, 0.15)),
    "can": ("cylinder", (0.25, 0.25, 0.6), (0.0, 0.0, -0.1)),
}

#: Uniform draws per ``buoys`` scene: the lights, the layout, then a kind, a colour and three
#: jitters per buoy (see :mod:`colourgym.scene._sea_batch`).
BUOY_DRAWS = LIGHT_DRAWS + LAYOUT_DRAWS + 5 * MAX_OBJECTS


def sample_buoys_batch(
    rng: np.random.Generator, n: int, config: BuoysConfig = BuoysConfig()
) -> SceneBatch:
    """Sample ``n`` ``buoys`` scenes, vectorised: the scenes of ``n`` calls with one."""
    u = rng.random((n, BUOY_DRAWS))
    light = outdoor_lights(u[:, :LIGHT_DRAWS], config.lighting())
    layout = lay_out(u[:, LIGHT_DRAWS:], config.n_buoys, config, 0.9)
    kinds = config.kinds
    kind = pick(layout.draws(0)[:, 0], len(kinds))
    names = [list(BUOY_PAINTS[k]) for k in kinds]
    colour = pick(layout.draws(MAX_OBJECTS)[:, 0], np.array([len(c) for c in names])[kind])
    table = np.zeros((len(kinds), max(len(c) for c in names), 3))
    for i, k in enumerate(kinds):
        for j, c in enumerate(names[i]):
            table[i, j] = linear_to_srgb(BUOY_PAINTS[k][c])
    paint = jittered_paints(
        table[kind, colour], layout.draws(2 * MAX_OBJECTS, 3), config.paint_jitter
    )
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
            skin = Surface(f"{name} buoy {paint_name}", tuple(float(v) for v in paint[k]),
                           refl[k])  # fmt: skip
            parts = (Part(shape_name, size, offset, skin, True, gloss=gloss),)
            x, y = (float(v) for v in layout.positions[k])
            attrs = {"paint": paint_name, "buoy": name}
            objects.append(SceneObject(index, f"{name}-buoy", (x, y, 0.0), 0.0, parts, attrs))
        return objects

    return sea_batch(
        light, config, layout, shape=shape, pose=pose, reflectance=refl, objects_of=objects_of
    )


def sample_buoys(rng: np.random.Generator, config: BuoysConfig = BuoysConfig()) -> Scene:
    """Sample one ``buoys`` scene."""
    return sample_buoys_batch(rng, 1, config).scene(0)


@dataclass(frozen=True)
class LightBuoyConfig(OutdoorConfig):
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
    return [s for s in itertools.product(colours, repeat=3) if s[0] != s[1] and s[1] != s[2]]


def light_state(sequence, time_s: float) -> str:
    """The panel's colour at ``time_s`` of the cycle of ``sequence``, or ``"off"``."""
    t = float(time_s) % LIGHT_CYCLE_S
    return sequence[int(t)] if t < LIGHT_LIT_S else "off"


def sample_light_buoy(
    rng: np.random.Generator, config: LightBuoyConfig = LightBuoyConfig()
) -> Scene:
    """Sample the light buoy at a random moment of its sequence."""
    return light_buoy_at(rng, config)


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
    if sequence is not None:
        sequence = tuple(sequence)
        if sequence not in light_sequences(config.colours):
            raise ColourGymError(
                f"a light sequence is three of {', '.join(config.colours)} with no colour "
                f"twice in a row, got {sequence!r}"
            )
    if time_s is not None and not math.isfinite(time_s):
        raise ColourGymError(f"time_s must be a finite number of seconds, got {time_s!r}")
    light_rng, rng = rng.spawn(2)  # lighting never shifts the layout
    lights, conditions, fog, _ = sample_outdoor_light(light_rng, config.lighting())
    drawn = [config.colours[int(rng.integers(len(config.colours)))]]
    while len(drawn) < 3:
        c = config.colours[int(rng.integers(len(config.colours)))]
        if c != drawn[-1]:
            drawn.append(c)
    t = float(rng.uniform(0.0, LIGHT_CYCLE_S))
    if sequence is not None:
        drawn = list(sequence)
    if time_s is not None:
        t = float(time_s) % LIGHT_CYCLE_S
    state = light_state(drawn, t)
    (x, y), *_ = place(rng, 1, config, config.distance, 1.0, spread=0.5)
    sun_white = lights[0].irradiance + lights[1].irradiance
    emission = (
        None if state == "off" else led_spd(LED_PEAKS[state]) * config.led_radiance * sun_white
    )
    panel = Part("box", (0.5, 0.04, 0.5), (0.0, -0.27, 1.3), surface("led panel", BLACK_PAINT),
                 named=True, emission=emission)  # fmt: skip
    body = Part("box", (0.5, 0.5, 1.6), (0.0, 0.0, 0.7), surface("light buoy black", BLACK_PAINT))
    yaw = math.atan2(x, y) * -1.0  # face the panel (on the body's -y side) to the camera
    obj = SceneObject(0, "light-buoy", (x, y, 0.0), yaw, (body, panel), {"state": state})
    conditions = {**conditions, "sequence": drawn, "time_s": t, "state": state}
    return _sea_scene([obj], lights, conditions, fog, config)


@dataclass(frozen=True)
class DockConfig(OutdoorConfig):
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


def _symbol(shape: str, paint, gloss: float) -> tuple[Part, ...]:
    """A symbol 0.5 m across on the front (-y) face of a placard centred at the origin."""
    y = -0.05
    # A prism's axis turned from +z to -y (towards the camera), its +y corner turned up.
    face = (math.pi / 2, 0.0, 0.0)
    if shape == "circle":
        return (Part("cylinder", (0.25, 0.25, 0.04), (0, -0.03, 0), paint, True, face, gloss),)
    if shape == "triangle":
        return (Part("triangle", (0.3, 0.3, 0.04), (0, -0.03, -0.05), paint, True, face, gloss),)
    if shape == "rectangle":
        return (Part("box", (0.5, 0.04, 0.32), (0, y, 0), paint, True, gloss=gloss),)
    return (
        Part("box", (0.5, 0.04, 0.12), (0, y, 0), paint, True, gloss=gloss),
        Part("box", (0.12, 0.04, 0.5), (0, y - 0.001, 0), paint, True, gloss=gloss),
    )


def sample_dock(rng: np.random.Generator, config: DockConfig = DockConfig()) -> Scene:
    """Sample the dock: three placards in a row, each with a symbol of a colour and a shape."""
    light_rng, rng = rng.spawn(2)  # lighting never shifts the layout
    lights, conditions, fog, gloss = sample_outdoor_light(light_rng, config.lighting())
    y = rng.uniform(*config.distance)
    x0 = rng.uniform(-0.6, 0.6)
    white = surface("placard white", WHITE_PAINT)
    objects, props = [], []
    for index in range(3):
        x = x0 + (index - 1) * 1.6
        colour = config.colours[int(rng.integers(len(config.colours)))]
        shape = config.shapes[int(rng.integers(len(config.shapes)))]
        paint = surface(
            f"symbol {colour}", jittered(rng, SIGNAL_COLOURS[colour], config.paint_jitter)
        )
        # The symbol's parts are placed relative to the placard centre, 1.1 m up.
        symbol = tuple(
            Part(
                p.shape,
                p.size,
                (p.offset[0], p.offset[1], p.offset[2] + 1.1),
                p.surface,
                True,
                p.rotation,
                p.gloss,
            )  # fmt: skip
            for p in _symbol(shape, paint, gloss)
        )
        placard = Part("box", (1.0, 0.06, 1.0), (0.0, 0.0, 1.1), white)
        attrs = {"paint": colour, "shape": shape, "bay": index}
        objects.append(SceneObject(index, "placard", (x, y, 0.0), 0.0, (placard, *symbol), attrs))
        props.append(Part("box", (0.12, 0.12, 0.8), (x, y + 0.1, 0.2), surface("post", (0.4,) * 3)))
    return _sea_scene(objects, lights, conditions, fog, config, props)


@dataclass(frozen=True)
class DeliverConfig(OutdoorConfig):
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


def sample_deliver(rng: np.random.Generator, config: DeliverConfig = DeliverConfig()) -> Scene:
    """Sample the detect-and-deliver platform at a random heading."""
    light_rng, rng = rng.spawn(2)  # lighting never shifts the layout
    lights, conditions, fog, gloss = sample_outdoor_light(light_rng, config.lighting())
    (x, y), *_ = place(rng, 1, config, config.distance, 1.0, spread=0.4)
    yaw = float(rng.uniform(-math.pi, math.pi))
    order = rng.permutation(len(config.colours))[:4]
    objects = []
    c, s = math.cos(yaw), math.sin(yaw)
    for face in range(4):
        colour = config.colours[int(order[face])]
        paint = surface(
            f"face {colour}", jittered(rng, SIGNAL_COLOURS[colour], config.paint_jitter)
        )
        angle = face * math.pi / 2
        # Each face is a panel on one side of a 1.2 m tower standing on the platform.
        px, py = 0.62 * math.sin(angle), -0.62 * math.cos(angle)
        wx, wy = x + c * px - s * py, y + s * px + c * py
        panel = Part("box", (1.1, 0.04, 1.0), (0.0, 0.0, 1.05), paint, True, gloss=gloss)
        objects.append(
            SceneObject(
                face,
                "platform-face",
                (wx, wy, 0.0),
                yaw + angle,
                (panel,),
                {"paint": colour, "face": face},
            )  # fmt: skip
        )
    grey = surface("platform grey", (0.45, 0.45, 0.45))
    props = (
        Part("box", (2.4, 2.4, 0.4), (x, y, 0.1), grey, rotation=(0.0, 0.0, yaw)),
        Part("box", (1.2, 1.2, 1.2), (x, y, 1.0), grey, rotation=(0.0, 0.0, yaw)),
    )
    conditions = {**conditions, "platform_yaw_deg": math.degrees(yaw)}
    return _sea_scene(objects, lights, conditions, fog, config, props)
