import colour
import numpy as np
import pytest

from colourgym.scene import WAVELENGTHS, daylight_spd


def on_grid(sd) -> np.ndarray:
    shape = colour.SpectralShape(WAVELENGTHS[0], WAVELENGTHS[-1], 5)
    return np.asarray(sd.copy().align(shape).values, dtype=float)


@pytest.fixture(scope="session")
def colorchecker():
    """The 24 'ColorChecker N Ohta' patches: names and reflectances on the grid."""
    patches = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
    return list(patches), np.stack([on_grid(sd) for sd in patches.values()])


@pytest.fixture(scope="session")
def lights():
    """Illuminants A, FL11 and 2500 K (a blackbody), normalised to 1 at 560 nm."""
    at560 = int(np.searchsorted(WAVELENGTHS, 560.0))
    out = {}
    for name in ("A", "FL11"):
        values = on_grid(colour.SDS_ILLUMINANTS[name])
        out[name] = values / values[at560]
    out["2500K"] = daylight_spd(2500.0)
    return out
