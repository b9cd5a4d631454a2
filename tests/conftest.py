"""Shared fixtures. Rendering is core: a missing GL backend makes these tests fail, not skip."""

from __future__ import annotations

import os

import numpy as np
import pytest

if os.environ.get("PYTEST_XDIST_WORKER"):
    # Each xdist worker already has a core of its own: one thread each for BLAS and OpenMP.
    # Their spare threads spin while they wait, and with as many workers as cores (or other
    # work on the machine) the spinning takes the cores from the tests: `-n 2` on 2 cores
    # ran tests/learners in 95-163 s with two threads a worker, 51-68 s with one.
    # The variables reach the libraries loaded from here on (and subprocesses); numpy's
    # BLAS, loaded before this file, is limited through threadpoolctl.
    for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")
    from threadpoolctl import threadpool_limits

    threadpool_limits(int(os.environ["OPENBLAS_NUM_THREADS"]), user_api="blas")
    threadpool_limits(int(os.environ["OMP_NUM_THREADS"]), user_api="openmp")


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


class DocsPages:
    """The documentation site's Markdown pages, and the code blocks the tests run from them."""

    root = __import__("pathlib").Path(__file__).parents[1] / "docs"

    def page(self, name: str) -> str:
        """The text of ``docs/<name>``."""
        return (self.root / name).read_text(encoding="utf-8")

    def block(self, name: str, lang: str = "python", containing: str = "") -> str:
        """The first fenced ``lang`` block of ``docs/<name>`` that holds ``containing``."""
        blocks = [b.split("```", 1)[0] for b in self.page(name).split(f"```{lang}\n")[1:]]
        found = [b for b in blocks if containing in b]
        assert found, f"no {lang} block holding {containing!r} in docs/{name}"
        return found[0]


@pytest.fixture(scope="session")
def docs() -> DocsPages:
    """The documentation pages (``docs/``), read as a user reads them."""
    return DocsPages()
