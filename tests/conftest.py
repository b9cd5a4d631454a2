"""Shared fixtures. Rendering is core: a missing GL backend makes these tests fail, not skip."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture(scope="session")
def renderer():
    """One pyrender renderer (one GL context) for the whole session, 160x120."""
    from colourgym.render import PyrenderRenderer

    r = PyrenderRenderer(160, 120)
    yield r
    r.close()


@pytest.fixture(scope="session")
def totems():
    from colourgym.scene import make_scenario

    return make_scenario("totems")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
