"""by_channel: the same products as numpy's broadcast, to the bit."""

import numpy as np
import pytest

from colourgym.utils._channels import by_channel

rng = np.random.default_rng(0)


@pytest.mark.parametrize(
    ("a", "b"),
    [
        (rng.normal(size=(40, 30, 3)), rng.normal(size=3)),
        (rng.normal(size=(500, 1)), rng.normal(size=(500, 3))),
        (rng.normal(size=(2, 70, 1)), rng.normal(size=(2, 1, 3))),
        (rng.normal(size=(0, 1)), rng.normal(size=3)),
        (rng.normal(size=(20, 3)) > 0, rng.normal(size=(1, 3))),
        (rng.normal(size=(9, 5)), 0.5),
    ],
)
def test_by_channel_matches_broadcast(a, b):
    want = np.asarray(a) * np.asarray(b)
    got = by_channel(a, b)
    assert got.shape == want.shape and got.dtype == want.dtype
    assert got.tobytes() == want.tobytes()
