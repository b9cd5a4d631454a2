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

A model that sees the sun's position (``+sun``) names a colour by the sun as well; its table
file (:class:`SunLookupTable`, the same ``colourgym export --format lut``) holds one such
table for each sun of a grid, in one ``.npz`` archive:

``labels``, ``confidence``
    ``(E, A, N, N, N)`` uint8: the table of grid sun ``(elevation[i], azimuth[j])`` is
    ``[i, j]``, its cells as above.
``elevation``
    ``(E,)`` float64: the grid's elevations, degrees, evenly spaced upwards.
``azimuth``
    ``(A,)`` float64: its azimuths from the camera's heading, degrees, ``j * 360 / A``
    (counter-clockwise, 0 with the sun ahead: the whole circle).
``names``
    As above.
``meta``
    JSON: ``{"format": "colourgym-sun-lut", "format_version": 1, "cells": N,
    "elevation_deg": [min, max, step], "azimuth_deg": [0, 360, step], "sha256": ...,
    "agreement": {...}, "model": {...}}``; ``sha256`` is that of ``labels`` then
    ``confidence`` (their bytes, C order), ``agreement`` what the export measured.

A frame's sun is looked up at the nearest grid sun (the elevation clipped to the grid's
range, the azimuth around the circle).
"""

from __future__ import annotations

import hashlib
import json
import zipfile
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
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
SUN_LUT_FORMAT = "colourgym-sun-lut"
SUN_LUT_FORMAT_VERSION = 1
#: Cells per channel a sun table may have at each sun (256 would be 32 MiB a sun).
SUN_LUT_SIZES = (16, 32, 64, 128)
#: The default sun table: cells per channel, the elevations it spans and the steps of its
#: grid of suns (elevation, azimuth), degrees: 33 x 24 suns of 32^3 cells (6.8 MB for a k-NN
#: of 2,000 buoy and totem samples).
SUN_LUT_CELLS = 32
SUN_ELEVATION_DEG = (-6.0, 90.0)
SUN_STEP_DEG = (3.0, 15.0)
#: What a file read as a table may fail with (a damaged archive, a foreign file).
_READ_ERRORS = (OSError, ValueError, EOFError, KeyError, UnicodeDecodeError, zipfile.BadZipFile,
                zlib.error, json.JSONDecodeError)  # fmt: skip


#: Confidence codes (0-255) as probabilities.
_CODES = np.arange(256, dtype=np.float32) / np.float32(255)


def cell_centres(cells: int) -> np.ndarray:
    """The centre colour (0-255) of each of ``cells`` bins of one channel."""
    return (np.arange(cells) + 0.5) * (256.0 / cells) - 0.5


def cell_colours(cells: int) -> np.ndarray:
    """``(cells ** 3, 3)`` every cell's centre colour, in the table's C order (r, g, b)."""
    c = cell_centres(cells)
    r, g, b = np.meshgrid(c, c, c, indexing="ij")
    return np.stack([r.ravel(), g.ravel(), b.ravel()], axis=1)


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
        labels, conf = answer(cell_colours(grid_cells))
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
        return _write_npz(path, meta, labels=self.labels, confidence=self.confidence,
                          names=np.array(self.names, dtype=str))  # fmt: skip

    @classmethod
    def load(cls, path: str | Path) -> LookupTable:
        """Read a table written by :meth:`save`; anything else is refused in one line."""
        path = Path(path)
        arrays, meta = _read_npz(path, ("labels", "confidence", "names"), LUT_FORMAT)
        labels, conf = arrays["labels"], arrays["confidence"]
        names = tuple(str(n) for n in arrays["names"].reshape(-1))
        n = labels.shape[0] if labels.ndim == 3 else -1
        if (
            meta.get("format") != LUT_FORMAT or n not in LUT_SIZES
            or labels.shape != (n, n, n) or conf.shape != labels.shape
            or labels.dtype != np.uint8 or conf.dtype != np.uint8
            or (len(names) and labels.max() >= len(names))
        ):  # fmt: skip
            raise ColourGymError(f"{path} is not a valid colourgym lookup table")
        _check_version(path, meta, "lookup-table", LUT_FORMAT_VERSION)
        return cls(labels, conf, names, meta)


def _check_version(path: Path, meta: dict, what: str, version: int) -> None:
    if (
        not isinstance(meta.get("format_version", 0), int)
        or meta.get("format_version", 0) > version
    ):
        raise ColourGymError(
            f"{path} is {what} format {meta.get('format_version')!r}, from a newer colourgym; "
            f"this one reads {version}"
        )


def _write_npz(path: Path, meta: dict, **arrays: Any) -> Path:
    """Write ``arrays`` and ``meta`` (as JSON) to the npz file ``path``, for :func:`_read_npz`."""
    try:
        with open(path, "wb") as f:
            np.savez_compressed(f, **arrays, meta=np.array(json.dumps(meta)))
    except OSError as exc:
        raise ColourGymError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


def _read_npz(path: Path, members: tuple[str, ...], fmt: str) -> tuple[dict, dict]:
    """The arrays ``members`` and the JSON ``meta`` of a table file, read without pickle.

    Anything but a ``.npz`` archive of exactly those members and ``meta`` (a damaged, cut or
    foreign file, or the other kind of table) is refused in one line.
    """
    kinds = {LUT_FORMAT: "lookup table", SUN_LUT_FORMAT: "sun lookup table"}
    what = kinds[fmt]
    if not path.is_file():
        raise ColourGymError(f"{path} is not a file; give a {what} (colourgym export --format lut)")
    try:
        with open(path, "rb") as f:
            head = f.read(6)
        if head[:1] == b"\x80":
            raise ColourGymError(
                f"{path} holds pickled data, which colourgym never loads; it is not a {what}"
            )
        if head[:2] != b"PK" and head != b"\x93NUMPY":
            raise ColourGymError(f"{path} is not a readable {what} (not a ZIP archive)")
        loaded = np.load(path, allow_pickle=False)
        if not isinstance(loaded, np.lib.npyio.NpzFile):
            raise ColourGymError(f"{path} is not a colourgym {what} (a .npy array, not a .npz)")
        with loaded as z:
            if "meta" not in z.files:
                raise ColourGymError(f"{path} is not a colourgym {what}")
            meta = json.loads(str(z["meta"]))
            if not isinstance(meta, dict):
                raise ColourGymError(f"{path} is not a colourgym {what}")
            other = meta.get("format")
            if other in kinds and other != fmt:
                raise ColourGymError(
                    f"{path} is a colourgym {kinds[other]}, not a {what}: "
                    + ("a model that sees the sun's position takes it"
                       if other == SUN_LUT_FORMAT else "one for a model that sees only the colour")
                )  # fmt: skip
            if set(z.files) != {*members, "meta"}:
                raise ColourGymError(f"{path} is not a colourgym {what}")
            arrays = {k: z[k] for k in members}
    except _READ_ERRORS as exc:
        if isinstance(exc, ColourGymError):
            raise
        if "pickle" in str(exc).lower():  # a .npy of objects
            raise ColourGymError(
                f"{path} holds pickled data, which colourgym never loads; it is not a {what}"
            ) from None
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ColourGymError(f"{path} is not a readable {what} ({why})") from None
    return arrays, meta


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


def sun_grid(elevation=SUN_ELEVATION_DEG, step=SUN_STEP_DEG) -> tuple[np.ndarray, np.ndarray]:
    """The grid of suns of a :class:`SunLookupTable`: its elevations and azimuths, degrees.

    ``elevation`` is the range ``(min, max)`` (within -90 to 90, min below max) and
    ``step`` the steps ``(elevation, azimuth)``; the elevations run from the minimum to the
    maximum (their difference a whole number of steps), the azimuths round the circle from
    0 (360 a whole number of steps).
    """
    try:
        lo, hi = (float(v) for v in elevation)
        el_step, az_step = (float(v) for v in step)
    except (TypeError, ValueError):
        raise ColourGymError(
            "a sun grid is an elevation range (min, max) and steps (elevation, azimuth), "
            f"degrees; got {elevation!r} and {step!r}"
        ) from None
    if not (np.isfinite([lo, hi, el_step, az_step]).all() and -90.0 <= lo < hi <= 90.0):
        raise ColourGymError(
            f"the sun's elevations run from -90 to 90 degrees, min < max; got {lo:g} to {hi:g}"
        )
    n_el = (hi - lo) / el_step + 1 if el_step > 0 else 0.0
    n_az = 360.0 / az_step if az_step > 0 else 0.0
    if (
        el_step <= 0
        or abs(n_el - round(n_el)) > 1e-6
        or az_step <= 0
        or abs(n_az - round(n_az)) > 1e-6
    ):
        raise ColourGymError(
            f"the sun's steps must be positive, the elevation's a whole number in {lo:g} to "
            f"{hi:g} degrees and the azimuth's in 360 (e.g. 3 and 15); got {el_step:g} and "
            f"{az_step:g}"
        )
    elevations = lo + el_step * np.arange(round(n_el))
    elevations[-1] = hi
    return elevations, az_step * np.arange(round(n_az))


@dataclass(frozen=True, eq=False)
class SunLookupTable:
    """The lookup tables of a model that sees the sun's position, one per sun of a grid.

    ``[i, j]`` of :attr:`labels` and :attr:`confidence` is the :class:`LookupTable` of the
    grid sun ``(elevation[i], azimuth[j])`` (:meth:`at`), each cell the model's answer at
    the cell's centre colour under that sun. A frame's sun is looked up at the nearest grid
    sun: the elevation clipped to the grid's range, the azimuth (from the camera's heading,
    counter-clockwise) around the whole circle. The file is documented in this module.

    Attributes
    ----------
    labels, confidence
        ``(E, A, N, N, N)`` uint8.
    names
        Class names in index order.
    elevation, azimuth
        ``(E,)`` and ``(A,)`` float64: the grid's suns, degrees (:func:`sun_grid`).
    meta
        What the table was made from.
    """

    labels: np.ndarray
    confidence: np.ndarray
    names: tuple[str, ...]
    elevation: np.ndarray
    azimuth: np.ndarray
    meta: dict[str, Any]
    _tables: dict = field(default_factory=dict, repr=False)

    @property
    def cells(self) -> int:
        """Cells per channel of each sun's table."""
        return self.labels.shape[2]

    @property
    def step(self) -> tuple[float, float]:
        """The grid's steps of elevation and azimuth, degrees."""
        return float(self.elevation[1] - self.elevation[0]), 360.0 / len(self.azimuth)

    def describe(self) -> str:
        """The grid in words: its cells, suns, elevations and steps."""
        el_step, az_step = self.step
        return (
            f"{self.cells}^3 cells at {len(self.elevation)} x {len(self.azimuth)} suns (elevation "
            f"{self.elevation[0]:g} to {self.elevation[-1]:g} deg every {el_step:g}, azimuth "
            f"every {az_step:g})"
        )

    @classmethod
    def from_estimator(
        cls, estimator, names, *, cells: int = SUN_LUT_CELLS, elevation=SUN_ELEVATION_DEG,
        step=SUN_STEP_DEG, meta: dict | None = None, progress=None, chunk: int = 32768,
    ) -> SunLookupTable:  # fmt: skip
        """Evaluate a fitted classifier at every cell centre under every sun of the grid.

        Parameters
        ----------
        estimator
            A fitted classifier of ``(n, 5)`` inputs, a colour (0-255) then the sun's
            elevation and azimuth (degrees), whose classes are names in ``names``.
        names
            The vocabulary's terms.
        cells
            Cells per channel, one of :data:`SUN_LUT_SIZES`.
        elevation, step
            The grid of suns (:func:`sun_grid`).
        progress
            Called as ``progress(done, total)`` after each sun.
        """
        if cells not in SUN_LUT_SIZES:
            raise ColourGymError(
                f"a sun table has {', '.join(map(str, SUN_LUT_SIZES))} cells per channel, "
                f"not {cells!r}"
            )
        names = tuple(names)
        if len(names) > 255:
            raise ColourGymError(f"a table holds at most 255 classes, not {len(names)}")
        elevations, azimuths = sun_grid(elevation, step)
        colours = cell_colours(cells)
        shape = (len(elevations), len(azimuths), cells, cells, cells)
        labels, codes = np.empty(shape, np.uint8), np.empty(shape, np.uint8)
        answer = answerer(estimator.predict_proba, estimator.classes_, names, chunk)
        total = len(elevations) * len(azimuths)
        for i, el in enumerate(elevations):
            for j, az in enumerate(azimuths):
                lab, conf = answer(np.hstack([colours, np.tile([el, az], (len(colours), 1))]))
                labels[i, j] = lab.reshape(shape[2:])
                codes[i, j] = np.round(conf * 255).astype(np.uint8).reshape(shape[2:])
                if progress is not None:
                    progress(i * len(azimuths) + j + 1, total)
        return cls(labels, codes, names, elevations, azimuths, dict(meta or {}))

    def _indices(self, sun) -> tuple[np.ndarray, np.ndarray]:
        from colourgym.learners._pipeline import check_sun

        sun = check_sun(sun)
        el_step, az_step = self.step
        i = np.clip(np.rint((sun[:, 0] - self.elevation[0]) / el_step), 0,
                    len(self.elevation) - 1).astype(int)  # fmt: skip
        j = np.rint((sun[:, 1] % 360.0) / az_step).astype(int) % len(self.azimuth)
        return i, j

    def index(self, sun) -> tuple[int, int]:
        """The grid's indices ``(i, j)`` of the sun nearest ``sun`` (elevation, azimuth)."""
        i, j = self._indices(sun)
        if len(i) != 1:
            raise ColourGymError(f"one sun position at a time, got {len(i)}")
        return int(i[0]), int(j[0])

    def lookup_each(self, rgb: np.ndarray, sun) -> tuple[np.ndarray, np.ndarray]:
        """Class index and confidence of 8-bit colours ``(n, 3)``, each under its sun ``(n, 2)``."""
        rgb = np.asarray(rgb)
        if rgb.dtype != np.uint8 or rgb.ndim != 2 or rgb.shape[1] != 3:
            raise ColourGymError(
                f"expected 8-bit colours, (n, 3) uint8; got {rgb.dtype} {rgb.shape}"
            )
        i, j = self._indices(sun)
        if len(i) not in (1, len(rgb)):
            raise ColourGymError(f"{len(i)} sun positions for {len(rgb)} colours; give one each")
        q = rgb >> (8 - int(np.log2(self.cells)))
        at = (i, j, q[:, 0], q[:, 1], q[:, 2])
        return self.labels[at], _CODES.take(self.confidence[at])

    def grid_sun(self, sun) -> np.ndarray:
        """The grid's sun nearest ``sun``: ``(2,)``, the azimuth in ``(-180, 180]``."""
        i, j = self.index(sun)
        az = float(self.azimuth[j])
        return np.array([float(self.elevation[i]), az - 360.0 if az > 180.0 else az])

    def at(self, sun) -> LookupTable:
        """The :class:`LookupTable` of the grid's sun nearest ``sun`` (views of the arrays)."""
        key = self.index(sun)
        table = self._tables.get(key)
        if table is None:
            i, j = key
            meta = {**self.meta, "sun": [float(self.elevation[i]), float(self.azimuth[j])]}
            table = LookupTable(self.labels[i, j], self.confidence[i, j], self.names, meta)
            self._tables[key] = table
        return table

    def lookup(self, image: np.ndarray, sun) -> tuple[np.ndarray, np.ndarray]:
        """Class index and confidence of each pixel of an 8-bit RGB image under ``sun``."""
        return self.at(sun).lookup(image)

    def lookup_codes(self, image: np.ndarray, sun) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`lookup` with the confidences as stored: uint8, x 255."""
        return self.at(sun).lookup_codes(image)

    def lookup_values(self, rgb: np.ndarray, sun) -> tuple[np.ndarray, np.ndarray]:
        """Class index and confidence of float RGB values 0-255 ``(..., 3)`` under ``sun``."""
        return self.at(sun).lookup_values(rgb)

    def _digest(self) -> str:
        h = hashlib.sha256()
        h.update(np.ascontiguousarray(self.labels).data)
        h.update(np.ascontiguousarray(self.confidence).data)
        return h.hexdigest()

    def save(self, path: str | Path) -> Path:
        """Write the table as documented in this module."""
        path = Path(path)
        el_step, az_step = self.step
        meta = {
            **{k: v for k, v in self.meta.items() if k not in ("sun", "sha256")},
            "format": SUN_LUT_FORMAT, "format_version": SUN_LUT_FORMAT_VERSION,
            "cells": self.cells,
            "elevation_deg": [float(self.elevation[0]), float(self.elevation[-1]), el_step],
            "azimuth_deg": [0.0, 360.0, az_step], "sha256": self._digest(),
        }  # fmt: skip
        return _write_npz(path, meta, labels=self.labels, confidence=self.confidence,
                          names=np.array(self.names, dtype=str),
                          elevation=np.asarray(self.elevation, np.float64),
                          azimuth=np.asarray(self.azimuth, np.float64))  # fmt: skip

    @classmethod
    def load(cls, path: str | Path) -> SunLookupTable:
        """Read a table written by :meth:`save`; anything else is refused in one line.

        Each array's type and shape, the grid, the names and the checksum are checked.
        """
        path = Path(path)
        members = ("labels", "confidence", "names", "elevation", "azimuth")
        arrays, meta = _read_npz(path, members, SUN_LUT_FORMAT)
        _check_version(path, meta, "sun lookup-table", SUN_LUT_FORMAT_VERSION)

        def bad(why: str) -> ColourGymError:
            return ColourGymError(f"{path} is not a valid colourgym sun lookup table: {why}")

        labels, conf = arrays["labels"], arrays["confidence"]
        el, az, names = arrays["elevation"], arrays["azimuth"], arrays["names"]
        if labels.dtype != np.uint8 or conf.dtype != np.uint8 or labels.ndim != 5:
            raise bad(f"labels are {labels.dtype} {labels.shape}, not (E, A, N, N, N) uint8")
        n = labels.shape[2]
        if n not in SUN_LUT_SIZES or labels.shape[2:] != (n, n, n) or conf.shape != labels.shape:
            raise bad(f"labels {labels.shape} and confidence {conf.shape} are not one grid of "
                      f"N^3 tables, N one of {', '.join(map(str, SUN_LUT_SIZES))}")  # fmt: skip
        if names.dtype.kind != "U" or names.ndim != 1 or not 1 <= len(names) <= 255:
            raise bad("names must be 1-255 texts")
        names_t = tuple(str(v) for v in names)
        if len(set(names_t)) != len(names_t) or int(labels.max(initial=0)) >= len(names_t):
            raise bad(f"its labels must index its {len(names_t)} distinct names")
        try:
            lo, hi, el_step = (float(v) for v in meta["elevation_deg"])
            az_step = float(meta["azimuth_deg"][2])
            want_el, want_az = sun_grid((lo, hi), (el_step, az_step))
        except (TypeError, ValueError, IndexError, KeyError, ColourGymError):
            raise bad("its meta has no valid elevation_deg and azimuth_deg") from None
        for got, want, what in ((el, want_el, "elevation"), (az, want_az, "azimuth")):
            if got.dtype != np.float64 or got.shape != want.shape or not np.allclose(got, want):
                raise bad(f"its {what} grid is not the one its meta states")
        if labels.shape[:2] != (len(el), len(az)) or meta.get("cells") != n:
            raise bad(f"labels {labels.shape} do not hold {len(el)} x {len(az)} suns of "
                      f"{meta.get('cells')!r} cells")  # fmt: skip
        table = cls(labels, conf, names_t, want_el, want_az, meta)
        if meta.get("sha256") != table._digest():
            raise bad("its tables do not match their checksum (damaged or edited)")
        return table


def load_table(path: str | Path) -> LookupTable | SunLookupTable:
    """A table file of either kind (:meth:`LookupTable.load`, :meth:`SunLookupTable.load`)."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            fmt = json.loads(str(z["meta"])).get("format")
    except (*_READ_ERRORS, AttributeError, TypeError):
        fmt = None  # LookupTable.load says what is wrong with it
    return SunLookupTable.load(path) if fmt == SUN_LUT_FORMAT else LookupTable.load(path)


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
