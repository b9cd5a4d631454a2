import numpy as np
import pytest

from colourgym.scene import (
    LIGHT_CYCLE_S,
    LightBuoyConfig,
    light_buoy_at,
    light_sequences,
    light_state,
    make_scenario,
)
from colourgym.utils import ColourGymError


def test_there_are_36_sequences_of_four_colours_none_twice_in_a_row():
    seqs = light_sequences()
    assert len(seqs) == 4 * 3 * 3 == len(set(seqs))
    assert all(a != b != c for a, b, c in seqs)
    assert light_sequences(("red", "green")) == [("red", "green", "red"), ("green", "red", "green")]


def test_the_state_follows_the_cycle():
    seq = ("red", "blue", "yellow")
    assert [light_state(seq, t) for t in (0.0, 0.99, 1.0, 2.5, 3.0, 4.99)] == [
        "red", "red", "blue", "yellow", "off", "off"
    ]  # fmt: skip
    assert light_state(seq, 5.2) == "red" == light_state(seq, -4.9)  # modulo the cycle


def test_without_a_moment_it_is_the_scenarios_buoy():
    scenario = make_scenario("light-buoy", regime="dusk")
    for s in range(20):
        a = scenario.sample(np.random.default_rng(s))
        b = light_buoy_at(np.random.default_rng(s), scenario.config)
        assert a.conditions == b.conditions
        assert a.objects[0].position == b.objects[0].position


def test_a_seed_followed_through_the_cycle_is_one_buoy():
    config = LightBuoyConfig(regime="noon")
    first = light_buoy_at(np.random.default_rng(7), config)
    seq = first.conditions["sequence"]
    for t in np.arange(0.0, 2 * LIGHT_CYCLE_S, 0.5):
        scene = light_buoy_at(np.random.default_rng(7), config, sequence=seq, time_s=t)
        assert scene.objects[0].position == first.objects[0].position
        assert scene.conditions["cct"] == first.conditions["cct"]
        assert scene.conditions["state"] == light_state(seq, t)
        panel = scene.objects[0].named_part
        assert (panel.emission is None) == (light_state(seq, t) == "off")


def test_a_chosen_sequence_is_shown():
    scene = light_buoy_at(np.random.default_rng(0), sequence=("green", "red", "blue"), time_s=1.5)
    assert scene.conditions["sequence"] == ["green", "red", "blue"]
    assert scene.conditions["state"] == "red"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"sequence": ("red", "red", "blue")}, "twice in a row"),
     ({"sequence": ("red", "pink", "blue")}, "three of"),
     ({"sequence": ("red", "blue")}, "three of"),
     ({"time_s": float("nan")}, "finite")],
)  # fmt: skip
def test_bad_moments_fail_clearly(kwargs, match):
    with pytest.raises(ColourGymError, match=match):
        light_buoy_at(np.random.default_rng(0), **kwargs)
