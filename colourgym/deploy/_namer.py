"""Naming colours in a camera's frames with a model file: regions, pixels, answers, retraining."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.deploy._lut import FilledTable, LookupTable, SunLookupTable, answerer, load_table
from colourgym.deploy._model import ColourModel, load_model, save_model
from colourgym.utils._errors import ColourGymError


@dataclass(frozen=True)
class Naming:
    """The name of one region.

    Attributes
    ----------
    name
        The most probable class.
    confidence
        Its probability under the model.
    rgb
        The region's mean sRGB (0-255), ``(3,)``: what the model was asked about.
    """

    name: str
    confidence: float
    rgb: np.ndarray


@dataclass(frozen=True, eq=False)
class Region:
    """A region of one colour found in a frame.

    Attributes
    ----------
    mask
        ``(height, width)`` bool.
    bbox
        ``(x, y, width, height)`` in pixels.
    name, confidence
        The model's name for the region's mean colour and its probability.
    area
        Pixels in the region.
    """

    mask: np.ndarray
    bbox: tuple[int, int, int, int]
    name: str
    confidence: float
    area: int


@dataclass(frozen=True)
class TrainReport:
    """What a retrain did.

    Attributes
    ----------
    n_samples
        Samples fitted on (the file's and the answers added).
    n_answers
        Of them, answers from real people.
    k
        The K the paper's k-NN chose (``None`` for other learners).
    validation_accuracy
        Accuracy on a random quarter held out (the paper's 3:1 split): for the paper's k-NN,
        that of the chosen K; for others, of the learner refitted on the other three
        quarters. ``None`` with fewer than 4 samples.
    """

    n_samples: int
    n_answers: int
    k: int | None
    validation_accuracy: float | None


def _check_image(image) -> np.ndarray:
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ColourGymError(
            f"expected an RGB image, (height, width, 3) uint8; got {image.dtype} {image.shape}"
        )
    return image


def _check_mask(mask, image: np.ndarray) -> np.ndarray:
    mask = np.asarray(mask)
    if mask.shape != image.shape[:2]:
        raise ColourGymError(f"mask shape {mask.shape} does not match image {image.shape[:2]}")
    return mask.astype(bool, copy=False)


def region_mean(image: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Mean sRGB (0-255) of the masked pixels, as :func:`colourgym.learners.mean_rgb` gives.

    ``mask`` is ``(height, width)`` bool, or a box ``(x, y, width, height)``.
    """
    import cv2

    image = _check_image(image)
    if isinstance(mask, tuple | list) and len(mask) == 4:
        x, y, w, h = (int(v) for v in mask)
        H, W = image.shape[:2]
        if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > W or y + h > H:
            raise ColourGymError(f"box {tuple(mask)} is not inside the {W}x{H} image")
        return np.array(cv2.mean(image[y : y + h, x : x + w])[:3])
    mask = _check_mask(mask, image).view(np.uint8)
    # The bounding box first: a small region of a large frame costs its own size.
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        raise ColourGymError("the mask selects no pixel")
    sub = (slice(y, y + h), slice(x, x + w))
    return np.array(cv2.mean(image[sub], mask=mask[sub])[:3])


class ColourNamer:
    """A model file's learner, ready to name regions and pixels of camera frames.

    Parameters
    ----------
    model
        A :class:`~colourgym.deploy.ColourModel` (or use :meth:`load`).
    lut_cells
        Cells per channel of the lookup table :meth:`label` uses (built on first use): 256,
        the default, holds every 8-bit colour and agrees with the model on every pixel
        (:meth:`LookupTable.from_estimator`); 64 builds in a fifteenth of the time.
    lut
        A table exported from this model (``colourgym export --format lut``) to use
        instead of building one: a :class:`LookupTable`, or for a model that sees the sun's
        position a :class:`~colourgym.deploy._lut.SunLookupTable`.

    A model whose pipeline gives the learner the frame's light (``+light``) or the sun's
    position (``+sun``) names a colour by them as well: it has no one table, and names
    pixels and regions by a table for each frame's light and sun, filled where the frame's
    pixels ask (:meth:`table_at`), or, for a ``+sun`` model given its exported sun table,
    by that file's table of the grid sun nearest the frame's. Such a model's methods take
    the frame's ``sun``: its elevation and its azimuth from the camera's heading, degrees
    (:func:`~colourgym.deploy.camera_sun` gives it from the time, the place and the
    heading).
    """

    #: Lights and suns whose tables a namer of a ``+light`` or ``+sun`` model keeps (the
    #: latest frames').
    LIGHT_TABLES = 4
    #: The steps of elevation and azimuth (degrees) a ``+sun`` model's tables are made at:
    #: a frame's sun is rounded to them, so that the frames of one sun share a table while
    #: the boat holds its heading (the learner's units are 2 and 15 degrees,
    #: :data:`~colourgym.learners.SUN_UNITS_DEG`).
    SUN_STEP_DEG = (0.5, 2.0)

    def __init__(
        self, model: ColourModel, *, lut_cells: int = 256,
        lut: LookupTable | SunLookupTable | None = None,
    ) -> None:  # fmt: skip
        self.model = model
        self.lut_cells = lut_cells if lut is None else lut.cells
        self._estimator = model.estimator()
        if lut is not None and tuple(lut.names) != tuple(model.names):
            raise ColourGymError(
                f"the table names {', '.join(lut.names)}; the model {', '.join(model.names)}"
            )
        self._cols = np.array([model.names.index(str(c)) for c in self._estimator.classes_])
        self.pipeline = model.pipeline
        self._sun_lut: SunLookupTable | None = None
        if isinstance(lut, SunLookupTable):
            self._check_sun_table(lut)
            self._sun_lut, lut = lut, None
        elif lut is not None and self.pipeline.contextual:
            raise ColourGymError(self._no_table())
        self._lut: LookupTable | None = lut
        self._coarse: LookupTable | None = None
        self._at_light: dict[tuple, dict[int, FilledTable]] = {}

    def _check_sun_table(self, table: SunLookupTable) -> None:
        """Refuse a sun table for a model that does not see the sun alone, or another model."""
        p = self.pipeline
        if not p.sun_feature or p.light_feature:
            raise ColourGymError(
                f"the table is a sun lookup table, and the model's pipeline {p.name!r} "
                + ("sees the frame's light as well" if p.sun_feature
                   else "does not see the sun's position")
                + ": give it a table exported from itself, or none"
            )  # fmt: skip
        made = table.meta.get("model") or {}
        want = json.loads(json.dumps(self._meta(), default=str))  # as the file holds it
        differs = [k for k in ("learner", "params", "vocabulary", "features", "samples",
                               "answers") if made.get(k) != want[k]]  # fmt: skip
        if differs:
            raise ColourGymError(
                f"the sun table was exported from another model (its {', '.join(differs)} "
                "differ from this one's); export it again from this model"
            )

    @classmethod
    def load(
        cls, path: str | Path, *, verify: bool = True, lut_cells: int = 256,
        lut: str | Path | None = None,
    ) -> ColourNamer:  # fmt: skip
        """Load a model file (checked; see :func:`~colourgym.deploy.load_model`).

        ``lut`` is the path of a table exported from it (``colourgym export --format lut``),
        to skip building one: a lookup table, or a sun table for a model that sees the sun.
        """
        table = load_table(lut) if lut is not None else None
        return cls(load_model(path, verify=verify), lut_cells=lut_cells, lut=table)

    @property
    def names(self) -> tuple[str, ...]:
        """The vocabulary, in class-index order."""
        return self.model.names

    @property
    def estimator(self):
        """The fitted scikit-learn classifier."""
        return self._estimator

    @property
    def sees(self) -> str:
        """What the model names a colour by beside it, in words ("the frame's light"...)."""
        return " and ".join(w for w, on in (("the frame's light", self.pipeline.light_feature),
                                           ("the sun's position", self.pipeline.sun_feature))
                            if on)  # fmt: skip

    def _no_table(self) -> str:
        onnx = ", and ONNX export takes the light's colour as input" if (
            self.pipeline.light_feature and not self.pipeline.sun_feature) else ""  # fmt: skip
        sun = ("; its sun table (colourgym export --format lut) holds one for each sun of a "
               "grid" if self.pipeline.sun_feature and not self.pipeline.light_feature
               else "")  # fmt: skip
        return (
            f"the model's pipeline {self.pipeline.name!r} gives the learner {self.sees}: "
            "its name for a colour changes with them, so it has no one lookup table; "
            f"ColourNamer names frames by a table filled for each frame (table_at){onnx}{sun}"
        )

    @property
    def sun_lut(self) -> SunLookupTable | None:
        """The sun table this namer names frames by (given, not yet retrained), or ``None``."""
        return self._sun_lut

    @property
    def lut(self) -> LookupTable:
        """The lookup table of the current model (built on first use, after each retrain).

        A model that sees the frame's light or the sun has none (:meth:`table_at` gives a
        frame's, :attr:`sun_lut` a ``+sun`` model's exported tables).
        """
        if self.pipeline.contextual:
            raise ColourGymError(self._no_table())
        if self._lut is None:
            self._lut = LookupTable.from_estimator(
                self._estimator, self.names, cells=self.lut_cells, samples=self.model.X,
                meta={"model": self._meta()},
            )  # fmt: skip
        return self._lut

    @property
    def coarse_lut(self) -> LookupTable:
        """A 64-cell table of the current model, for finding regions (fast to rebuild)."""
        if self.pipeline.contextual:
            raise ColourGymError(self._no_table())
        if self._coarse is None:
            self._coarse = LookupTable.from_estimator(self._estimator, self.names, cells=64)
        return self._coarse

    def _meta(self) -> dict[str, Any]:
        m = self.model
        return {
            "learner": m.learner, "params": dict(m.params), "vocabulary": m.vocabulary.name,
            "features": dict(m.features), "samples": len(m), "answers": int(m.real.sum()),
        }  # fmt: skip

    def table_at(self, light=None, cells: int | None = None, *, sun=None) -> LookupTable:
        """The table of a model that sees the frame's light or sun, under them; else :attr:`lut`.

        ``light`` is the frame's estimate (:meth:`light`), ``sun`` its sun's position (for a
        ``+sun`` model, rounded to :attr:`SUN_STEP_DEG`: the table names as the model does
        under the rounded sun). The table is filled as frames ask
        (:class:`~colourgym.deploy.FilledTable`): the first lookup of a colour under a
        light and sun asks the model, at the cell's centre; later ones, and those of the
        next frame under the same light and sun, read the table. ``cells``:
        :attr:`lut_cells` by default; 64 is what :meth:`find_regions` finds regions with.
        With a sun table (:attr:`sun_lut`), that file's table of the grid sun nearest
        ``sun``, at the file's cells, whatever ``cells`` asks.
        """
        if self._sun_lut is not None:
            if sun is None:
                self._context(light, sun)  # the one line saying what to give
            return self._sun_lut.at(sun)
        cells = self.lut_cells if cells is None else cells
        if not self.pipeline.contextual:
            if cells not in (self.lut_cells, 64):
                have = " and ".join(str(c) for c in sorted({self.lut_cells, 64}))
                raise ColourGymError(
                    f"this namer's tables have {have} cells a channel, not {cells!r}"
                )
            return self.lut if cells == self.lut_cells else self.coarse_lut
        if self.pipeline.sun_feature and sun is not None:
            sun = self.table_sun(sun)
        context = self._context(light, sun)[0]
        key = tuple(float(v) for v in context)
        tables = self._at_light.pop(key, None) or {}
        self._at_light[key] = tables  # the latest light last
        while len(self._at_light) > self.LIGHT_TABLES:
            self._at_light.pop(next(iter(self._at_light)))
        if cells not in tables:

            def proba(X):
                return self._estimator_proba(np.hstack([X, np.tile(context, (len(X), 1))]))

            answer = answerer(proba, self._estimator.classes_, self.names)
            tables[cells] = FilledTable(answer, self.names, cells)
        return tables[cells]

    def table_sun(self, sun) -> np.ndarray:
        """The sun position ``(2,)`` a table is made at: ``sun`` to :attr:`SUN_STEP_DEG`.

        With a sun table (:attr:`sun_lut`), the grid's sun nearest ``sun``.
        """
        from colourgym.learners._pipeline import check_sun

        if self._sun_lut is not None:
            return self._sun_lut.grid_sun(sun)
        el, az = check_sun(sun)[0]
        el_step, az_step = self.SUN_STEP_DEG
        az = (round(az / az_step) * az_step + 180.0) % 360.0 - 180.0
        return np.array([round(el / el_step) * el_step, 180.0 if az == -180.0 else az])

    def _context(self, light, sun, n: int = 1) -> np.ndarray:
        """The columns after the colour's the model takes, ``(n, k)``; a clear error if missing."""
        if self.pipeline.light_feature and light is None:
            raise ColourGymError(
                f"the model's pipeline {self.pipeline.name!r} sees the frame's light: give "
                "light= (ColourNamer.light of the frame)"
            )
        if self.pipeline.sun_feature and sun is None:
            raise ColourGymError(
                f"the model's pipeline {self.pipeline.name!r} sees the sun's position: give "
                "sun=(elevation, azimuth from the camera's heading), degrees (camera_sun "
                "gives it from the time, the place and the heading)"
            )
        return self.pipeline.context(light, sun, n)

    def _estimator_proba(self, X: np.ndarray) -> np.ndarray:
        from sklearn import config_context

        with config_context(assume_finite=True, skip_parameter_validation=True):
            return self._estimator.predict_proba(X)

    def light(self, image) -> np.ndarray | None:
        """The frame's light as the model's pipeline estimates it (green = 1), or ``None``.

        ``None`` for a model of the camera's colours as they are (no constancy). Naming
        several regions of one frame, estimate once and pass it as ``light``.
        """
        return self.pipeline.estimate(_check_image(image))

    def correct(self, rgb, light=None) -> np.ndarray:
        """Mean colours (0-255) with the frame's light divided out, as the model corrects them.

        The identity for a model without constancy; otherwise ``light`` (from
        :meth:`light`) is needed.
        """
        return self.pipeline.correct(np.asarray(rgb, dtype=np.float64), light)

    def inputs(self, rgb, light=None, sun=None) -> np.ndarray:
        """Mean colours (0-255) as the model takes them: :meth:`correct`, ``(n, 3)``.

        For a model that sees the frame's light, ``(n, 6)``: the corrected colour, then the
        light's colour (:meth:`~colourgym.learners.FeaturePipeline.light_colour`); for one
        that sees the sun, its elevation and azimuth (``sun``) after them.
        """
        return self.pipeline.inputs(np.asarray(rgb, dtype=np.float64), light, sun)

    def _asked(self, rgb, light=None, sun=None) -> np.ndarray:
        """Colours as the model takes them, ``(n, inputs)``, from corrected colours.

        For a model that sees the light or the sun, ``rgb`` holds their columns already
        (:meth:`inputs`), or ``light`` (the frame's estimate) and ``sun`` give them.
        """
        X = np.asarray(rgb, dtype=np.float64)
        width = self.pipeline.n_inputs
        given = (light is not None) if self.pipeline.light_feature else (sun is not None)
        if self.pipeline.contextual and given:
            if X.shape[-1:] != (3,):
                raise ColourGymError(
                    f"with {self.sees} given, colours are (n, 3); got shape {X.shape}"
                )
            X = X.reshape(-1, 3)
            return np.hstack([X, self._context(light, sun, len(X))])
        if X.ndim == 0 or X.shape[-1] != width:
            more = ""
            if self.pipeline.contextual:
                colour = "the corrected colour" if self.pipeline.constancy else "the colour"
                more = (f": {colour}'s R, G, B, then {self.sees} (or give "
                        "the frame's " + " and ".join(
                            w for w, on in (("light=", self.pipeline.light_feature),
                                            ("sun=", self.pipeline.sun_feature)) if on)
                        + ")")  # fmt: skip
            raise ColourGymError(
                f"the model takes {width} values a colour{more}; got shape {X.shape}"
            )
        return X.reshape(-1, width)

    def _frame(self, image, light) -> tuple[np.ndarray, np.ndarray | None]:
        """The frame checked, and its light (estimated unless given) where the model needs it."""
        image = _check_image(image)
        if self.pipeline.constancy is None:
            return image, None
        return image, self.light(image) if light is None else light

    def proba(self, rgb, *, light=None, sun=None) -> np.ndarray:
        """Probability of each vocabulary term for mean RGB values ``(n, 3)``: ``(n, terms)``.

        The colours are as the model takes them (see :meth:`inputs`; for a model that sees
        the light, ``(n, 6)``, or ``(n, 3)`` corrected colours and the frame's ``light``; for
        one that sees the sun, the frame's ``sun`` too, or its two columns after them).
        """
        X = self._asked(rgb, light, sun)
        out = np.zeros((len(X), len(self.names)))
        out[:, self._cols] = self._estimator_proba(X)
        return out

    def predict(self, rgb, *, light=None, sun=None) -> np.ndarray:
        """Class index (into :attr:`names`) of mean RGB values ``(n, 3)``, as the model names them.

        The colours as :meth:`proba` takes them. Ties go as the fitted estimator breaks them
        (its first class), as in the lookup table.
        """
        X = self._asked(rgb, light, sun)
        return self._cols[self._estimator_proba(X).argmax(axis=1)]

    def name_rgb(self, rgb, *, light=None, sun=None) -> Naming:
        """The name of one mean colour (0-255), as the model takes it (see :meth:`proba`)."""
        x = self._asked(np.asarray(rgb, dtype=np.float64).reshape(-1), light, sun)
        if len(x) != 1 or not np.all(np.isfinite(x)):
            raise ColourGymError(f"one finite colour is named at a time, got {np.ravel(rgb)}")
        p = self._estimator_proba(x)[0]
        best = int(p.argmax())
        return Naming(self.names[self._cols[best]], float(p[best]), x[0, :3])

    def name(self, image, mask, *, light=None, sun=None) -> Naming:
        """The name of the region ``mask`` of ``image`` (uint8 RGB), from its mean colour.

        ``mask`` is a bool mask or a box ``(x, y, width, height)``. The mean colour (with
        the frame's light divided out, for a model whose pipeline does: ``light``, or
        estimated from ``image``), rounded to 8 bits, is looked up in :attr:`lut`: the
        model's own name for that colour (see :meth:`LookupTable.from_estimator`), in
        microseconds. :meth:`name_rgb` asks the model itself about the exact mean.
        ``Naming.rgb`` is the colour the model was asked about. A model that sees the sun
        takes the frame's ``sun`` (elevation, azimuth from the camera's heading, degrees).
        """
        image, light = self._frame(image, light)
        rgb = self.correct(region_mean(image, mask), light)
        labels, conf = self.table_at(light, sun=sun).lookup_values(rgb)
        return Naming(self.names[int(labels)], float(conf), rgb)

    def label(self, image, *, light=None, sun=None) -> tuple[np.ndarray, np.ndarray]:
        """Every pixel's class index (into :attr:`names`) and confidence, by the lookup table.

        For a model whose pipeline divides out the frame's light, every pixel is corrected
        first (``light``, or estimated from ``image``), one table lookup per channel; a
        model that sees the sun takes the frame's ``sun``.

        Returns
        -------
        labels : numpy.ndarray
            ``(height, width)`` uint8.
        confidence : numpy.ndarray
            ``(height, width)`` float32.
        """
        image, light = self._frame(image, light)
        if light is not None:
            image = self.pipeline.correct_frame(image, light)
        return self.table_at(light, sun=sun).lookup(image)

    def find_regions(
        self, image, *, min_area: int = 30, min_confidence: float = 0.5,
        max_area_fraction: float = 0.25, light=None, sun=None,
    ) -> list[Region]:  # fmt: skip
        """Regions of one colour: connected pixels the table gives one name with confidence.

        Pixels are named by the 64-cell table (:attr:`coarse_lut`; with a sun table, its
        table of the frame's sun), corrected first for a
        model whose pipeline divides out the frame's light (``light``, or estimated from
        ``image`` once). Regions smaller than ``min_area`` pixels are noise; larger than
        ``max_area_fraction`` of the frame, background (sky, water). Each region is then
        named from its mean colour as :meth:`name` names it, largest first. A model that
        sees the sun takes the frame's ``sun``.
        """
        import cv2

        raw, light = self._frame(image, light)
        image = raw if light is None else self.pipeline.correct_frame(raw, light)
        table = self.table_at(light, 64, sun=sun)
        threshold = int(np.ceil(min_confidence * 255 - 1e-9))

        def coded(pixels):
            # Names, with the unsure pixels apart (255).
            labels, codes = table.lookup_codes(pixels)
            labels[codes < threshold] = 255
            return labels

        H, W = image.shape[:2]
        limit = max_area_fraction * H * W
        # Frames 320 pixels wide or more are searched at half resolution (a quarter of the
        # cost); each region's pixels are then those of its name at full resolution.
        step = 2 if W >= 320 else 1
        small = coded(image[::step, ::step])
        counts = np.bincount(small.ravel(), minlength=256)[:255] * step**2
        present = np.flatnonzero(counts >= min_area)
        # The frame's names at full resolution, once: regions' boxes overlap, and a hundred
        # lookups of boxes cost more than one of the frame.
        whole = coded(image) if step > 1 and len(present) else small
        found, means = [], []
        for c in present:
            m = (small == c).view(np.uint8)
            n, comp, stats, _ = cv2.connectedComponentsWithStats(m, connectivity=8)
            area = stats[1:, cv2.CC_STAT_AREA] * step**2
            # Specks of sea and sky are most components: drop them before any Python loop.
            for i in np.flatnonzero((area >= min_area) & (area <= limit)) + 1:
                x, y, w, h = (int(v) * step for v in stats[i, :4])
                box = (slice(y, y + h), slice(x, x + w))
                inside = comp[y // step : (y + h) // step, x // step : (x + w) // step] == i
                if step > 1:
                    inside = np.repeat(np.repeat(inside, step, 0), step, 1)
                full = whole[box]
                inside = inside[: full.shape[0], : full.shape[1]] & (full == c)
                a = int(inside.sum())
                if a < min_area:
                    continue
                bx, by, bw, bh = cv2.boundingRect(inside.view(np.uint8))
                mask = np.zeros((H, W), bool)
                mask[box] = inside
                found.append((mask, (x + bx, y + by, bw, bh), a))
                means.append(cv2.mean(raw[box], mask=inside.view(np.uint8))[:3])
        if not found:
            return []
        # Every region named at once, from its mean colour as name() names it.
        labels, conf = self.table_at(light, sun=sun).lookup_values(
            self.correct(np.array(means), light)
        )
        out = [Region(mask, bbox, self.names[int(lab)], float(cf), a)
               for (mask, bbox, a), lab, cf in zip(found, labels, conf, strict=True)]  # fmt: skip
        out.sort(key=lambda r: -r.area)
        return out

    def add_rgb(self, rgb, name: str, *, light=None, sun=None) -> str:
        """Add a person's answer for a mean colour; returns the name as the vocabulary has it.

        The colour is as the model takes it (see :meth:`proba`: for a model that sees the
        light, six values or the corrected colour and ``light``); :meth:`add` corrects a
        region's mean by its frame's light itself.

        Unknown names are refused (one line listing the valid ones). Call :meth:`retrain`
        to use the answers.
        """
        x = self._asked(np.asarray(rgb, dtype=np.float64).reshape(-1), light, sun)
        colour = self.pipeline.colour_columns(x)
        if len(x) != 1 or not np.all(np.isfinite(x)) or colour.min() < 0 or colour.max() > 255:
            raise ColourGymError(f"a colour must be mean RGB within 0-255, got {np.ravel(rgb)}")
        term = self.model.vocabulary.normalise(str(name))
        self.model = self.model.with_samples(x, [term])
        return term

    def add(self, image, mask, name: str, *, light=None, sun=None) -> str:
        """Add a person's answer for the region ``mask`` of ``image`` (the paper's Add).

        The region's mean colour is corrected as :meth:`name` corrects it; a model that
        sees the sun keeps the frame's ``sun`` (as given, not rounded) beside it.
        """
        image, light = self._frame(image, light)
        rgb = self.correct(region_mean(image, mask), light)
        return self.add_rgb(rgb, name, light=light, sun=sun)

    def undo(self) -> None:
        """Remove the last answer added (not yet retrained on, or retrained: retrain again)."""
        if not self.model.real.any() or not self.model.real[-1]:
            raise ColourGymError("there is no answer to undo")
        self.model = self.model.without_last(1)

    def retrain(self, *, tables: bool = False) -> TrainReport:
        """Refit on every sample, the answers added included (the paper's Train).

        The lookup tables are rebuilt on their next use, or now with ``tables``; a sun
        table given is dropped (it is the old model's), and frames are named by tables
        filled as they ask.
        """
        est = self.model.estimator()
        self._estimator = est
        self._cols = np.array([self.names.index(str(c)) for c in est.classes_])
        self._lut = None
        self._coarse = None
        self._sun_lut = None
        self._at_light = {}
        if tables and not self.pipeline.contextual:
            _ = self.lut, self.coarse_lut
        return TrainReport(
            len(self.model), int(self.model.real.sum()), getattr(est, "k_", None),
            _validation(self.model, est),
        )  # fmt: skip

    def save(self, path: str | Path) -> Path:
        """Write the model, with the answers added, as a model file."""
        return save_model(self.model, path, estimator=self._estimator)

    def info(self) -> dict[str, Any]:
        """What the namer runs: the model file's header fields and the table's size."""
        out = {**self._meta(), "names": list(self.names), "lut_cells": self.lut_cells,
               "provenance": dict(self.model.provenance)}  # fmt: skip
        if self._sun_lut is not None:
            out["sun_lut"] = self._sun_lut.describe()
        return out


def _validation(model: ColourModel, est) -> float | None:
    scores = getattr(est, "k_scores_", None)
    if scores:
        return float(max(scores.values()))
    if len(model) < 4:
        return None
    from dataclasses import replace

    rng = np.random.default_rng(model.seed)
    order = rng.permutation(len(model))
    n_val = max(1, round(len(model) * 0.25))
    val, train = order[:n_val], np.sort(order[n_val:])
    part = replace(model, X=model.X[train], y=model.y[train], real=model.real[train],
                   group=model.group[train])  # fmt: skip
    try:
        fitted = part.estimator()
    except ColourGymError:
        return None
    pred = fitted.predict(model.X[val])
    return float(np.mean(pred == model.labels[val]))
