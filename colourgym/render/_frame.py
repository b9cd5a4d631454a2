"""What a render produces."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Frame:
    """One rendered camera image with its per-object ground truth.

    Attributes
    ----------
    image
        The camera's sRGB image, ``(height, width, 3)`` uint8.
    masks
        Every visible pixel of each object, ``(n_objects, height, width)`` bool, in
        ``Scene.objects`` order.
    named_masks
        The visible pixels of each object's named part (a totem's cover), same shape.
    depth
        Distance along the optical axis, metres, ``(height, width)`` float32; 0 where the
        ray meets nothing (sky).
    backend
        What drew the geometry (``"pyrender/egl"``...).
    """

    image: np.ndarray
    masks: np.ndarray
    named_masks: np.ndarray
    depth: np.ndarray
    backend: str

    def visible_pixels(self) -> np.ndarray:
        """Number of visible named-part pixels of each object."""
        return self.named_masks.reshape(len(self.named_masks), -1).sum(axis=1)
