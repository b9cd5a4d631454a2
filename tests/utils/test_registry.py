import numpy as np
import pytest

from colourgym.utils import ColourGymError, Registry, spawn_streams


def test_registry_validates_names_and_options():
    reg = Registry("widget")

    def make(*, size=1):
        """A widget."""
        return ("widget", size)

    reg.add("w", make)
    reg.add("w", make)  # the same factory twice is fine
    with pytest.raises(ValueError):
        reg.add("w", lambda: None)
    assert reg.make("w", size=3) == ("widget", 3)
    assert reg.describe() == {"w": "A widget."}
    with pytest.raises(ColourGymError, match="unknown widget 'x'; valid widgets: w"):
        reg.make("x")
    with pytest.raises(ColourGymError, match="unknown option.* colour .*valid options: size"):
        reg.make("w", colour="red")


def test_streams_are_independent_and_reproducible():
    a, b = spawn_streams(1), spawn_streams(1)
    assert a.scene.random() == b.scene.random()
    assert spawn_streams(1).scene.random() != spawn_streams(1).oracle.random()
    # Drawing from one stream does not shift another.
    c = spawn_streams(1)
    c.render.random(1000)
    assert c.oracle.random() == spawn_streams(1).oracle.random()
    assert isinstance(a.int_seed("learner"), int)
    assert np.random.SeedSequence(1).entropy == a.seed
