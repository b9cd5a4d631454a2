"""Products over a small last axis (colour channels), a channel at a time."""

from __future__ import annotations

import numpy as np


def by_channel(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a * b`` where the last axis (of 3 channels, or 1 that broadcasts) is the short one.

    numpy runs its inner loop along the last axis, three numbers at a time when one operand
    is broadcast along it (a colour ``(3,)`` times ``(..., 3)`` pixels, or a level
    ``(..., 1)`` times a colour): some six times slower than one product a channel, which
    this takes. Each element is the same single product, so the result is the same to the
    bit.
    """
    a, b = np.asarray(a), np.asarray(b)
    shape = np.broadcast_shapes(a.shape, b.shape)
    out = np.empty(shape, dtype=np.result_type(a, b))
    if not shape or not out.size:
        return np.multiply(a, b, out=out)
    for c in range(shape[-1]):
        np.multiply(a[..., c % a.shape[-1]] if a.ndim else a,
                    b[..., c % b.shape[-1]] if b.ndim else b, out=out[..., c])  # fmt: skip
    return out
