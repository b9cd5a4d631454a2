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


def test_a_chosen_moment_in_a_batch_changes_only_the_panel():
    from colourgym.scene._robotx import LED_PEAKS, sample_light_buoy_batch
    from colourgym.scene._spectral import WAVELENGTHS

    config = LightBuoyConfig(regime="glare")
    drawn = sample_light_buoy_batch(np.random.default_rng(2), 40, config)
    seq = ("yellow", "blue", "green")
    for t in (0.2, 1.7, 2.9, 3.5, 7.4):
        chosen = sample_light_buoy_batch(
            np.random.default_rng(2), 40, config, sequence=seq, time_s=t
        )
        for name in ("part_pose", "part_reflectance", "sun_spd", "sun_direction", "camera"):
            np.testing.assert_array_equal(getattr(chosen, name), getattr(drawn, name), name)
        state = light_state(seq, t)
        np.testing.assert_array_equal(chosen.part_emits, state != "off")
        # The same buoy one at a time, at the same moment.
        alone = light_buoy_at(np.random.default_rng(2), config, sequence=seq, time_s=t)
        assert alone.conditions == chosen.scene(0).conditions
        for i in (0, 17, 39):
            scene = chosen.scene(i)
            assert scene.conditions["sequence"] == list(seq)
            assert scene.conditions["time_s"] == t % LIGHT_CYCLE_S
            assert scene.conditions["state"] == state == scene.objects[0].attributes["state"]
            assert scene.objects[0].position == drawn.scene(i).objects[0].position
        if state != "off":
            # The panel glows at its LED's colour, brighter the brighter the config's LEDs.
            peak = WAVELENGTHS[np.argmax(chosen.part_emission, axis=1)]
            assert np.all(np.abs(peak - LED_PEAKS[state]) <= 5.0)
            brighter = sample_light_buoy_batch(
                np.random.default_rng(2), 40, LightBuoyConfig(regime="glare", led_radiance=3.0),
                sequence=seq, time_s=t,
            )  # fmt: skip
            np.testing.assert_allclose(brighter.part_emission, 2 * chosen.part_emission)
        else:
            assert not chosen.part_emission.any()


def test_bad_moments_fail_in_a_batch_too():
    from colourgym.scene._robotx import sample_light_buoy_batch

    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    with pytest.raises(ColourGymError, match="twice in a row"):
        sample_light_buoy_batch(rng, 3, sequence=("red", "red", "blue"))
    with pytest.raises(ColourGymError, match="finite"):
        sample_light_buoy_batch(rng, 3, time_s=float("inf"))
    assert rng.bit_generator.state == state  # refused before drawing anything


@pytest.mark.slow  # a draw-count sweep; in CI
def test_every_sequence_is_drawn_as_often():
    sequences = light_sequences()
    batch = make_scenario("light-buoy").sample_batch(np.random.default_rng(1), 200 * 36)
    drawn = [tuple(batch.scene(i).conditions["sequence"]) for i in range(len(batch))]
    counts = np.array([drawn.count(s) for s in sequences])
    assert counts.sum() == len(drawn)  # nothing drawn outside the list
    assert np.all(np.abs(counts - 200) < 5 * np.sqrt(200))
    times = np.array([batch.scene(i).conditions["time_s"] for i in range(len(batch))])
    assert times.min() >= 0.0 and times.max() < LIGHT_CYCLE_S
    assert np.all(np.abs(np.histogram(times, bins=5, range=(0, 5))[0] - 1440) < 5 * 38)


def test_a_chosen_moment_takes_the_draws_of_a_drawn_one():
    drawn, chosen = np.random.default_rng(3), np.random.default_rng(3)
    for t in (0.5, 4.0):
        light_buoy_at(drawn)
        light_buoy_at(chosen, sequence=("red", "green", "red"), time_s=t)
        assert drawn.bit_generator.state == chosen.bit_generator.state
