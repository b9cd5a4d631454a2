"""An RGB lookup table: every 8-bit colour to a class and a confidence, at frame rate.

The table file (``colourgym export --format lut``) is a NumPy ``.npz`` archive, readable
without pickle by any NumPy (``np.load(path, allow_pickle=False)``) and by anything that reads
ZIP and ``.npy`` (a C++ node on the boat):

``labels``
    ``(N, N, N)`` uint8: the class index of each cell, indexed ``[r >> s, g >> s, b >> s]``
    for 8-bit ``r, g, b`` with ``s = 8 - log2(N)`` (``N`` = 64: ``s`` = 2; 32: 3).
``confidence``
    ``(N, N, N)`` uint8: the model's probability of that class at the cell's centre, times
    255, rounded.
``names``
    ``(n_classes,)`` unicode: the class names, in index order.
``meta``
    a 0-d unicode array holding JSON: ``{"format": "colourgym-lut", "format_version": 1,
    "cells": N, "model": {...}}`` with the model file's learner, vocabulary and features.

Each cell holds the model's answer at the cell's centre colour, ``(i + 0.5) * 256 / N - 0.5``
in 0-255 units.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.utils._errors import ColourGymError

#: Cells per channel a table may have; 256 is one cell per 8-bit colour (see
#: :meth:`LookupTable.from_estimator`).
LUT_SIZES = (16, 32, 64, 128, 256)
#: The grid a 256-cell table is evaluated on before its blocks with a boundary are refined.
REFINE_FROM = 64
LUT_FORMAT = "colourgym-lut"
LUT_FORMAT_VERSION = 1


#: Confidence codes (0-255) as probabilities.
_CODES = np.arange(256, dtype=np.float32) / np.float32(255)


def cell_centres(cells: int) -> np.ndarray:
    """The centre colour (0-255) of each of ``cells`` bins of one channel."""
    return (np.arange(cells) + 0.5) * (256.0 / cells) - 0.5


@dataclass(frozen=True, eq=False)
class LookupTable:
    """Class and confidence of every cell of the RGB cube.

    Attributes
    ----------
    labels
        ``(N, N, N)`` uint8 class indices.
    confidence
        ``(N, N, N)`` uint8: the probabilities of those classes times 255, rounded.
    names
        Class names in index order.
    meta
        What the table was made from.
    """

    labels: np.ndarray
    confidence: np.ndarray
    names: tuple[str, ...]
    meta: dict[str, Any]

    @property
    def cells(self) -> int:
        """Cells per channel."""
        return self.labels.shape[0]

    @classmethod
    def from_estimator(
        cls, estimator, names, *, cells: int = 64, samples=None, meta: dict | None = None,
        chunk: int = 32768,
    ) -> LookupTable:  # fmt: skip
        """Evaluate a fitted classifier at every cell centre.

        A table of 256 cells per channel holds every 8-bit colour. It is made by evaluating
        the model at the centres of a :data:`REFINE_FROM`-cell grid, then, in every block of
        that grid whose 3 x 3 x 3 neighbourhood holds more than one name (a boundary runs
        near it) or a training sample (where a k-NN's small islands of another name lie),
        at each of the block's 64 colours; elsewhere a block's colours take its centre's
        answer.

        Parameters
        ----------
        estimator
            A fitted classifier on mean sRGB 0-255 whose classes are names in ``names``.
        names
            The vocabulary's terms.
        cells
            Cells per channel, one of :data:`LUT_SIZES`.
        samples
            The model's training colours ``(n, 3)``, for a 256-cell table.
        """
        if cells not in LUT_SIZES:
            raise ColourGymError(
                f"a table has {', '.join(map(str, LUT_SIZES))} cells per channel, not {cells!r}"
            )
        names = tuple(names)
        if len(names) > 255:
            raise ColourGymError(f"a table holds at most 255 classes, not {len(names)}")
        answer = answerer(estimator.predict_proba, estimator.classes_, names, chunk)
        grid_cells = REFINE_FROM if cells == 256 else cells
        c = cell_centres(grid_cells)
        r, g, b = np.meshgrid(c, c, c, indexing="ij")
        labels, conf = answer(np.stack([r.ravel(), g.ravel(), b.ravel()], axis=1))
        if cells == 256:
            labels, conf = _refine(labels, conf, grid_cells, answer, samples)
        shape = (cells, cells, cells)
        codes = np.round(conf * 255).astype(np.uint8)
        return cls(labels.reshape(shape), codes.reshape(shape), names, dict(meta or {}))

    def _index(self, rgb: np.ndarray) -> np.ndarray:
        shift = 8 - int(np.log2(self.cells))
        q = rgb >> shift if shift else rgb
        bits = 8 - shift
        return ((q[..., 0].astype(np.uint32) << (2 * bits)) | (q[..., 1].astype(np.uint32) << bits)
                | q[..., 2])  # fmt: skip

    def lookup(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Class index and confidence of each pixel of an 8-bit RGB image ``(..., 3)``."""
        labels, codes = self.lookup_codes(image)
        return labels, _CODES.take(codes)

    def lookup_codes(self, image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`lookup` with the confidences as the table stores them: uint8, x 255."""
        image = np.asarray(image)
        if image.dtype != np.uint8 or image.ndim < 1 or image.shape[-1] != 3:
            raise ColourGymError(
                f"expected 8-bit RGB pixels, (..., 3) uint8; got {image.dtype} {image.shape}"
            )
        i = self._index(image)
        self._fill(i)
        return self.labels.reshape(-1).take(i), self.confidence.reshape(-1).take(i)

    def _fill(self, index: np.ndarray) -> None:
        """Make sure the cells at ``index`` hold their answers (a whole table holds all)."""

    def lookup_values(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Class index and confidence of float RGB values 0-255 ``(..., 3)`` (rounded)."""
        rgb = np.clip(np.rint(np.asarray(rgb, dtype=np.float64)), 0, 255).astype(np.uint8)
        return self.lookup(rgb)

    def save(self, path: str | Path) -> Path:
        """Write the table as documented in this module."""
        path = Path(path)
        meta = {"format": LUT_FORMAT, "format_version": LUT_FORMAT_VERSION,
                "cells": self.cells, **self.meta}  # fmt: skip
        try:
            with open(path, "wb") as f:
                np.savez_compressed(
                    f, labels=self.labels,
                    confidence=self.confidence,
                    names=np.array(self.names, dtype=str), meta=np.array(json.dumps(meta)),
                )  # fmt: skip
        except OSError as exc:
            raise ColourGymError(f"cannot write {path}: {exc.strerror or exc}") from None
        return path

    @classmethod
    def load(cls, path: str | Path) -> LookupTable:
        """Read a table written by :meth:`save`; anything else is refused in one line."""
        import zipfile

        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                if not hasattr(z, "files") or set(z.files) != {
                    "labels", "confidence", "names", "meta"
                }:  # fmt: skip
                    raise ColourGymError(f"{path} is not a colourgym lookup table")
                labels, conf = z["labels"], z["confidence"]
                names, meta = tuple(str(n) for n in z["names"]), json.loads(str(z["meta"]))
        except (OSError, ValueError, EOFError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
            if isinstance(exc, ColourGymError):
                raise
            raise ColourGymError(f"{path} is not a readable lookup table ({exc})") from None
        n = labels.shape[0] if labels.ndim == 3 else -1
        if (
            meta.get("format") != LUT_FORMAT or n not in LUT_SIZES
            or labels.shape != (n, n, n) or conf.shape != labels.shape
            or labels.dtype != np.uint8 or conf.dtype != np.uint8
            or (len(names) and labels.max() >= len(names))
        ):  # fmt: skip
            raise ColourGymError(f"{path} is not a valid colourgym lookup table")
        if meta.get("format_version", 0) > LUT_FORMAT_VERSION:
            raise ColourGymError(
                f"{path} is lookup-table format {meta['format_version']}, from a newer "
                f"colourgym; this one reads {LUT_FORMAT_VERSION}"
            )
        return cls(labels, conf, names, meta)


def answerer(proba, classes, names, chunk: int = 32768):
    """A function of colours ``(m, 3)`` to the name (index into ``names``) and probability.

    ``proba`` gives the probabilities of ``classes`` (an estimator's ``predict_proba``);
    the best class wins, ties to the first, as in every table.
    """
    cols = np.array([tuple(names).index(str(k)) for k in classes])

    def answer(points):
        labels = np.empty(len(points), np.uint8)
        conf = np.empty(len(points), np.float32)
        for start in range(0, len(points), chunk):
            p = proba(points[start : start + chunk])
            best = p.argmax(axis=1)
            labels[start : start + chunk] = cols[best]
            conf[start : start + chunk] = p[np.arange(len(p)), best]
        return labels, conf

    return answer


class FilledTable(LookupTable):
    """A lookup table filled as it is asked: each cell the first time a colour falls in it.

    For a model whose names depend on more than the colour (one that sees the frame's
    light as well), a whole table for each frame's light would cost the model's answer at
    every cell; this one asks the model (``answer``, as :func:`answerer` makes it) only at
    the cells the frame's pixels fall in, at each cell's centre, as
    :meth:`LookupTable.from_estimator` does on its grid, and keeps the answers for the next
    frame under the same light. Lookups then agree with the model at every colour asked,
    up to the cell's width (exactly with 256 cells).
    """

    _known: np.ndarray
    _answer: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]

    def __init__(self, answer, names, cells: int) -> None:
        if cells not in LUT_SIZES:
            raise ColourGymError(
                f"a table has {', '.join(map(str, LUT_SIZES))} cells per channel, not {cells!r}"
            )
        n = cells**3
        super().__init__(np.zeros((cells,) * 3, np.uint8), np.zeros((cells,) * 3, np.uint8),
                         tuple(names), {})  # fmt: skip
        # The table's arrays fill in place; which cells hold an answer is kept beside them.
        object.__setattr__(self, "_known", np.zeros(n, bool))
        object.__setattr__(self, "_answer", answer)

    def _fill(self, index: np.ndarray) -> None:
        flat = index.reshape(-1)
        new = np.unique(flat[~self._known.take(flat)])
        if len(new):
            bits = int(np.log2(self.cells))
            mask = self.cells - 1
            centres = cell_centres(self.cells)
            cells = np.stack([new >> (2 * bits), (new >> bits) & mask, new & mask], axis=1)
            labels, conf = self._answer(centres[cells])
            self.labels.reshape(-1)[new] = labels
            self.confidence.reshape(-1)[new] = np.round(conf * 255).astype(np.uint8)
            self._known[new] = True

    def save(self, path: str | Path) -> Path:
        raise ColourGymError(
            "this table is filled only where frames asked; a model that sees the frame's "
            "light has no one table to save"
        )


def _refine(labels, conf, grid_cells: int, answer, samples=None):
    """The 256-cell table from a coarse one: exact in the blocks near a boundary or a sample."""
    from scipy.ndimage import binary_dilation, maximum_filter, minimum_filter

    g = grid_cells
    s = 256 // g
    L = labels.reshape(g, g, g)
    near = maximum_filter(L, size=3, mode="nearest") != minimum_filter(L, size=3, mode="nearest")
    if samples is not None and len(samples):
        cell = np.clip(np.asarray(samples, dtype=np.float64) // s, 0, g - 1).astype(int)
        seen = np.zeros_like(near)
        seen[cell[:, 0], cell[:, 1], cell[:, 2]] = True
        near |= binary_dilation(seen, structure=np.ones((3, 3, 3), bool))
    full_l = np.repeat(np.repeat(np.repeat(L, s, 0), s, 1), s, 2)
    C = conf.reshape(g, g, g)
    full_c = np.repeat(np.repeat(np.repeat(C, s, 0), s, 1), s, 2)
    blocks = np.argwhere(near)
    if len(blocks):
        off = np.stack(np.meshgrid(*[np.arange(s)] * 3, indexing="ij"), -1).reshape(-1, 3)
        pts = (blocks[:, None, :] * s + off[None]).reshape(-1, 3)
        lab, cf = answer(pts.astype(np.float64))
        full_l[pts[:, 0], pts[:, 1], pts[:, 2]] = lab
        full_c[pts[:, 0], pts[:, 1], pts[:, 2]] = cf
    return full_l.ravel(), full_c.ravel()
