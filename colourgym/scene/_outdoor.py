"""What every scenario shares: image settings, the camera on the boat, paints, placement."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from colourgym.scene._lighting import REGIMES, Regime, check_regime
from colourgym.scene._scene import CameraPose, Surface
from colourgym.scene._spectral import reflectance_of_paint
from colourgym.utils._errors import ColourGymError

WHITE_PAINT = (0.92, 0.92, 0.92)
BLACK_PAINT = (0.05, 0.05, 0.05)
WATER_PAINT = (0.06, 0.16, 0.2)


@dataclass(frozen=True)
class ViewConfig:
    """Image settings every scenario has.

    Attributes
    ----------
    width, height
        Image size, pixels (16-4096).
    yfov_deg
        Vertical field of view, degrees (5-120).
    paint_jitter
        Half-width of the uniform per-channel variation of each paint in sRGB (0-0.5), so no
        two objects are exactly alike.
    """

    width: int = 160
    height: int = 120
    yfov_deg: float = 40.0
    paint_jitter: float = 0.08

    def __post_init__(self) -> None:
        for name in ("width", "height"):
            v = getattr(self, name)
            if not (isinstance(v, int | np.integer) and 16 <= v <= 4096):
                raise ColourGymError(f"{name} must be an int within 16-4096 pixels, got {v!r}")
        if not (5.0 <= self.yfov_deg <= 120.0):
            raise ColourGymError(f"yfov_deg must be within 5-120 degrees, got {self.yfov_deg}")
        if not (0.0 <= self.paint_jitter <= 0.5):
            raise ColourGymError(f"paint_jitter must be within [0, 0.5], got {self.paint_jitter}")


@dataclass(frozen=True)
class OutdoorConfig(ViewConfig):
    """Settings of a scenario on the water.

    Attributes
    ----------
    regime
        Lighting regime, one of :data:`colourgym.scene.REGIMES`.
    cct
        Override of the regime's range of sun colour temperatures, kelvin (1000-25000).
    sun_elevation_deg
        Override of the regime's range of sun elevations, degrees (0-90].
    distance
        Range of the objects' distance ahead of the camera, metres.
    """

    regime: str = "daylight"
    cct: tuple[float, float] | None = None
    sun_elevation_deg: tuple[float, float] | None = None
    distance: tuple[float, float] = (4.0, 9.0)

    def __post_init__(self) -> None:
        super().__post_init__()
        check_regime(self.regime)
        if self.cct is not None and not (1000 <= self.cct[0] <= self.cct[1] <= 25000):
            raise ColourGymError(f"cct must be a range within 1000-25000 K, got {self.cct}")
        e = self.sun_elevation_deg
        if e is not None and not (0 < e[0] <= e[1] <= 90):
            raise ColourGymError(f"sun_elevation_deg must be a range within (0, 90], got {e}")
        if not (0.5 <= self.distance[0] <= self.distance[1] <= 200):
            raise ColourGymError(f"distance must be a range within 0.5-200 m, got {self.distance}")

    def lighting(self) -> Regime:
        """The regime with this config's overrides applied."""
        regime = REGIMES[self.regime]
        if self.cct is not None:
            regime = dataclasses.replace(regime, cct=self.cct)
        if self.sun_elevation_deg is not None:
            regime = dataclasses.replace(regime, elevation_deg=self.sun_elevation_deg)
        return regime


def boat_camera(config: ViewConfig, height: float = 1.6, look_at_y: float = 8.0) -> CameraPose:
    """The camera on the boat's mast, looking ahead (+y) and slightly down at the water."""
    return CameraPose(
        position=(0.0, 0.0, height),
        target=(0.0, look_at_y, 0.6),
        yfov=math.radians(config.yfov_deg),
        width=config.width,
        height=config.height,
    )


#: How much brighter the sky near the horizon, where the camera sees it, is than the average.
SKY_HORIZON = 1.5


def jittered_paints(base: np.ndarray, u: np.ndarray, jitter: float) -> np.ndarray:
    """Paints ``base`` varied uniformly by up to ``jitter`` per channel, from draws ``u`` in [0, 1).

    Kept within [0.02, 0.98]; ``-jitter + 2 jitter u`` is what ``rng.uniform(-jitter, jitter)``
    computes from the same draw.
    """
    return np.clip(base + (-jitter + 2 * jitter * u), 0.02, 0.98)


def surface(name: str, srgb) -> Surface:
    """A matte surface of the paint ``srgb`` with its reflectance recovered (Mallett 2019)."""
    return Surface(name=name, srgb=tuple(srgb), reflectance=reflectance_of_paint(srgb))


def linear_to_srgb(linear) -> tuple[float, float, float]:
    """Encode linear RGB (as the RobotX simulator lists its buoy colours) to sRGB."""
    x = np.clip(np.asarray(linear, dtype=float), 0.0, 1.0)
    enc = np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)
    return (float(enc[0]), float(enc[1]), float(enc[2]))


def _half_width(config: ViewConfig) -> float:
    """Half the horizontal field of view, radians."""
    aspect = config.width / config.height
    return math.atan(math.tan(math.radians(config.yfov_deg) / 2) * aspect)


def candidate_places(
    u: np.ndarray, config: ViewConfig, distance: tuple[float, float], *, spread: float = 0.8
) -> np.ndarray:
    """Ground positions in view from uniform draws ``u`` (``(n, 2 m)``): ``(n, m, 2)``.

    Each pair of draws is a distance ahead, uniform within ``distance``, then a place across,
    uniform within ``spread`` of the half-width of the view at that distance.
    """
    u = np.asarray(u, dtype=float).reshape(len(u), -1, 2)
    y = distance[0] + (distance[1] - distance[0]) * u[..., 0]
    x = (-spread + 2 * spread * u[..., 1]) * math.tan(_half_width(config)) * y
    return np.stack([x, y], axis=-1)


def keep_apart(places: np.ndarray, wanted: np.ndarray, min_gap: float) -> np.ndarray:
    """Which of each row's candidate ``places`` (``(n, m, 2)``) to keep: ``(n, m)`` bool.

    Candidates are taken in order, each kept if it is more than ``min_gap`` from all kept
    before it, until ``wanted`` (per row) are kept: rejection sampling with a fixed number
    of draws.
    """
    n, m = places.shape[:2]
    x, y = places[..., 0], places[..., 1]
    keep = np.zeros((n, m), dtype=bool)
    have = np.zeros(n, dtype=np.int64)
    gap2 = min_gap**2
    for c in range(m):
        ok = have < wanted
        if c:
            dx, dy = x[:, :c] - x[:, c : c + 1], y[:, :c] - y[:, c : c + 1]
            ok &= ~((dx * dx + dy * dy <= gap2) & keep[:, :c]).any(axis=1)
        keep[:, c] = ok
        have += ok
        if (have >= wanted).all():
            break
    return keep
