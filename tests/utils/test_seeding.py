"""Seed streams: independent per stage, reproducible, copyable."""

import numpy as np
import pytest

from colourgym.utils._seeding import STREAMS, copy_generator, spawn_streams


def test_streams_are_reproducible_and_independent():
    a, b = spawn_streams(7), spawn_streams(7)
    draws = {name: getattr(a, name).random(3) for name in STREAMS}
    for name in STREAMS:
        np.testing.assert_array_equal(getattr(b, name).random(3), draws[name])
    assert len({tuple(v) for v in draws.values()}) == len(STREAMS)


def test_a_copied_generator_draws_what_the_original_would_next_and_leaves_it_alone():
    rng = np.random.default_rng(3)
    rng.random(5)
    copy = copy_generator(rng)
    ahead = copy.standard_normal(10)
    np.testing.assert_array_equal(rng.standard_normal(10), ahead)  # the original, untouched
    assert copy.bit_generator is not rng.bit_generator


def test_streams_made_on_first_use_are_the_children_spawned_at_once():
    ss = np.random.SeedSequence(99)
    children = ss.spawn(len(STREAMS))
    streams = spawn_streams(np.random.SeedSequence(99))
    for name, child in zip(reversed(STREAMS), reversed(children), strict=True):  # any order
        np.testing.assert_array_equal(getattr(streams, name).random(4),
                                      np.random.default_rng(child).random(4))  # fmt: skip
    assert streams.scene is streams.scene  # one generator per stream, kept


def test_replaced_streams_share_the_others():
    streams = spawn_streams(3)
    other = np.random.default_rng(0)
    swapped = streams.replace(scene=other)
    assert swapped.scene is other and streams.scene is not other
    assert swapped.render is streams.render  # made after the copy, still shared
    assert swapped.seed == streams.seed
    with pytest.raises(ValueError, match="unknown stream"):
        streams.replace(noise=other)
    with pytest.raises(ValueError, match="unknown stream 'noise'; valid: scene"):
        streams.int_seed("noise")
