"""Seed streams: independent per stage, reproducible, copyable."""

import numpy as np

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
