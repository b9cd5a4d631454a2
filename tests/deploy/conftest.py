"""Fixtures of the deploy tests: one small model pre-trained in simulation."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def small_model():
    """paper-knn pre-trained on 400 totem covers named by 5 simulated people, noon and dusk."""
    from colourgym.deploy import pretrain

    return pretrain(["totems"], ["noon", "dusk"], learner="paper-knn", n=400, people=5, seed=3)


@pytest.fixture(scope="session")
def model_file(small_model, tmp_path_factory):
    from colourgym.deploy import save_model

    return save_model(small_model, tmp_path_factory.mktemp("model") / "totems.cgm")


@pytest.fixture(scope="session")
def sunset_frame(renderer):
    """A 160x120 frame of buoys at sunset (seed 11): a warm light to divide out."""
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    s = spawn_streams(11)
    return renderer.render(make_scenario("buoys", regime="sunset").sample(s.scene), s.render)
