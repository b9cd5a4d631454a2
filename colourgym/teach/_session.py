"""A teaching session: a person's answers, kept crash-safe in a folder, and the model they train.

A session folder holds

- ``session.json``: the vocabulary, the learner and the base model (if any) the answers top up;
- ``answers/``: every answer in the image-folder dataset format
  (:func:`colourgym.deploy.read_samples` reads it back): ``labels.csv`` with ``image``,
  ``mask`` and ``label``, and ``images/`` and ``masks/`` with each answer's crop of the frame
  and its region; the other columns say when (``time``, ``seconds`` to answer), the mean
  colour (``r``, ``g``, ``b``), what the model said before the answer (``guess``,
  ``confidence``), the light where the source knows it (``scenario``, ``regime``,
  ``scene_seed``, ``light``), where the frame came from (``source``, ``frame_x`` ...),
  whether the robot asked (``asked``, ``strategy``) and the sun's position the answer was
  given under where it was known (``sun_elevation``, ``sun_azimuth``: degrees, the azimuth
  from the camera's heading), which a model that sees the sun (``+sun``) is trained on;
- ``model.cgm``: the model of the last Train (a model file, answers included);
- ``base.cgm``: the model file the session started from, when one was given.

Each answer is written and ``fsync``-ed (crop, mask, then its CSV row, then the folder) before
it is acknowledged, so a killed server loses no acknowledged answer; a row torn by a crash
mid-write was never acknowledged and is dropped when the folder is opened again. Undo rewrites
``labels.csv`` to a temporary name and renames it over the old one. One process at a time
holds a session folder (an exclusive lock on ``.lock``); within it, one lock serialises every
change, and each change bumps :attr:`TeachSession.version`, which every open page watches.
"""

from __future__ import annotations

import csv
import datetime as _dt
import difflib
import io
import json
import os
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.deploy._data import read_sun
from colourgym.utils._errors import ColourGymError, ColourGymRuntimeError
from colourgym.utils._files import fsync_dir, write_atomic

#: Columns of ``answers/labels.csv``, in order.
COLUMNS = (
    "image", "mask", "label", "id", "time", "seconds", "r", "g", "b", "guess", "confidence",
    "source", "frame_x", "frame_y", "frame_width", "frame_height", "scenario", "regime",
    "scene_seed", "light", "asked", "strategy", "sun_elevation", "sun_azimuth",
)  # fmt: skip
#: The columns of sessions written before the sun's were kept (read, and given the sun's).
COLUMNS_V1 = COLUMNS[:-2]
#: Most answers a session holds, and the largest crop side kept (pixels).
MAX_ANSWERS = 100_000
MAX_CROP = 512
#: Pixels of context kept around a region in its crop.
CROP_MARGIN = 8


def _now() -> str:
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="milliseconds")


def _write_synced(path: Path, data: bytes) -> None:
    with open(path, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


def _png(array: np.ndarray) -> bytes:
    import cv2

    img = array[..., ::-1] if array.ndim == 3 else array
    ok, buf = cv2.imencode(".png", np.ascontiguousarray(img))
    if not ok:  # pragma: no cover - OpenCV encodes any uint8 array
        raise ColourGymError("cannot encode a PNG")
    return buf.tobytes()


def srgb_to_lab(rgb) -> np.ndarray:
    """CIELAB (D65) of sRGB colours 0-255, ``(n, 3)``, through colour-science."""
    import colour

    rgb = np.asarray(rgb, dtype=np.float64).reshape(-1, 3) / 255.0
    return np.asarray(colour.XYZ_to_Lab(colour.sRGB_to_XYZ(rgb)))


def check_plain(model, path) -> None:
    """Refuse a base model whose features divide out the frame's light (``+light`` does).

    The station records each answer's mean colour as the camera gave it, with a crop of the
    frame, not the whole frame a light is estimated from. A model that sees the sun's
    position (``+sun``) is taught with each frame's sun.
    """
    pipeline = model.pipeline
    if pipeline.constancy is not None:
        raise ColourGymError(
            f"{path}: the model divides the frame's light ({pipeline.constancy}) out of each "
            "colour, and the teaching station records the camera's colours as they are; top "
            "it up with `colourgym` on the boat (ColourNamer.add), or teach a model pre-trained "
            "without constancy"
        )


def sun_json(sun) -> list[float] | None:
    """A sun's elevation and azimuth as the page shows them (2 decimals), or ``None``."""
    return None if sun is None else [round(float(v), 2) for v in sun]


@dataclass
class Answer:
    """One answer of the person: what was named, and everything known when it was."""

    id: int
    label: str
    rgb: np.ndarray
    row: dict[str, str] = field(default_factory=dict)

    @property
    def sun(self) -> tuple[float, float] | None:
        """The sun's elevation and azimuth from the heading it was given under, or ``None``."""
        el, az = self.row.get("sun_elevation"), self.row.get("sun_azimuth")
        return (float(el), float(az)) if el and az else None

    def to_json(self) -> dict[str, Any]:
        """The answer as the page shows it."""
        r = self.row
        return {
            "sun": sun_json(self.sun),
            "id": self.id, "label": self.label, "rgb": [round(float(v), 2) for v in self.rgb],
            "guess": r.get("guess") or None,
            "confidence": float(r["confidence"]) if r.get("confidence") else None,
            "seconds": float(r["seconds"]) if r.get("seconds") else None,
            "asked": r.get("asked") == "1", "time": r.get("time"),
            "regime": r.get("regime") or None, "image": r.get("image"),
        }  # fmt: skip


@dataclass(frozen=True)
class TrainResult:
    """What Train did: the K chosen (the paper's k-NN) and the validation accuracy."""

    n_samples: int
    n_answers: int
    k: int | None
    validation_accuracy: float | None
    learner: str

    def to_json(self) -> dict[str, Any]:
        """As the page shows it."""
        return dict(self.__dict__)


class SessionLocked(ColourGymRuntimeError):
    """The session folder is open in another process."""


class TeachSession:
    """A session folder: answers appended crash-safe, a model trained on them.

    Parameters
    ----------
    folder
        The session folder (made if absent; an existing one is opened and its answers read).
    model
        A model file the answers top up (copied into the folder as ``base.cgm``); ``None``
        teaches from no sample at all.
    vocabulary, learner, params
        For a session without a base model: the names and the learner (default the seed
        paper's k-NN). A base model brings its own.
    seed
        The learner's seed, without a base model.
    """

    def __init__(
        self, folder: str | Path, *, model: str | Path | None = None,
        vocabulary: str | None = None, learner: str | None = None,
        params: dict[str, Any] | None = None, seed: int = 0,
    ) -> None:  # fmt: skip
        self.folder = Path(folder)
        self._lock = threading.RLock()
        self.version = 0
        self._lock_file: Any = None
        self._open_folder()
        try:
            self._load(model, vocabulary, learner, params, seed)
        except BaseException:
            self.close()
            raise

    def _load(self, model, vocabulary, learner, params, seed) -> None:
        from colourgym.deploy._model import load_model
        from colourgym.learners._registry import LEARNERS
        from colourgym.names._vocabulary import make_vocabulary

        meta_path = self.folder / "session.json"
        if meta_path.is_file():
            meta = self._read_meta(meta_path)
            if model is not None and meta.get("base") is None:
                raise ColourGymError(
                    f"session {self.folder} was started without a model; give none, or a new "
                    "session folder"
                )
            for key, given in (("vocabulary", vocabulary), ("learner", learner)):
                if given is not None and meta.get(key) != given:
                    raise ColourGymError(
                        f"session {self.folder} uses {key} {meta.get(key)!r}, not {given!r}; "
                        "give none, or a new session folder"
                    )
        else:
            meta = {"format": "colourgym-teach-session", "version": 1, "created": _now(),
                    "base": None, "seed": int(seed), "params": dict(params or {})}  # fmt: skip
            if model is not None:
                base = load_model(model)
                check_plain(base, model)
                meta["base"] = "base.cgm"
                meta["vocabulary"] = base.vocabulary.name
                meta["learner"] = base.learner
                self._copy_file(Path(model), self.folder / "base.cgm")
            else:
                meta["vocabulary"] = vocabulary or "paper9"
                meta["learner"] = learner or "paper-knn"
            LEARNERS.check_name(meta["learner"])
            self._write_meta(meta)
        self.meta = meta
        self.base = load_model(self.folder / meta["base"]) if meta.get("base") else None
        self.vocabulary = (
            self.base.vocabulary if self.base is not None else make_vocabulary(meta["vocabulary"])
        )
        self.answers: list[Answer] = []
        self._read_answers()
        self.namer = None
        self.trained: TrainResult | None = None
        model_path = self.folder / "model.cgm"
        if model_path.is_file():
            from colourgym.deploy._namer import ColourNamer

            self.namer = ColourNamer(load_model(model_path), lut_cells=64)
            info = self.meta.get("trained")
            if isinstance(info, dict):
                self.trained = TrainResult(**info)
        elif self.base is not None:
            from colourgym.deploy._namer import ColourNamer

            self.namer = ColourNamer(self.base, lut_cells=64)

    # -- the folder ---------------------------------------------------------------------------

    def _open_folder(self) -> None:
        import fcntl

        if self.folder.exists() and not self.folder.is_dir():
            raise ColourGymError(f"session {self.folder} is a file; give a folder")
        try:
            (self.folder / "answers" / "images").mkdir(parents=True, exist_ok=True)
            (self.folder / "answers" / "masks").mkdir(exist_ok=True)
            f = open(self.folder / ".lock", "a+")  # noqa: SIM115 - held for the session's life
        except OSError as exc:
            raise ColourGymError(
                f"cannot write in session folder {self.folder}: {exc.strerror or exc}"
            ) from None
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            raise SessionLocked(
                f"session {self.folder} is open in another colourgym teach; one writer per "
                "session (open it there, or give another folder)"
            ) from None
        self._lock_file = f

    def close(self) -> None:
        """Release the folder (the lock); the answers are already on disk."""
        if self._lock_file is not None:
            self._lock_file.close()
            self._lock_file = None

    def __enter__(self) -> TeachSession:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _read_meta(self, path: Path) -> dict[str, Any]:
        try:
            meta = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ColourGymError(
                f"{path} is not a session file ({exc.__class__.__name__})"
            ) from None
        if not isinstance(meta, dict) or meta.get("format") != "colourgym-teach-session":
            raise ColourGymError(f"{path} is not a colourgym teach session file")
        if meta.get("version") != 1:
            raise ColourGymError(f"{path}: session version {meta.get('version')!r}; valid: 1")
        base = meta.get("base")
        if base not in (None, "base.cgm"):
            raise ColourGymError(f"{path}: base must be null or 'base.cgm', got {base!r}")
        for key in ("vocabulary", "learner"):
            if not isinstance(meta.get(key), str):
                raise ColourGymError(f"{path}: {key} must be a name")
        if not isinstance(meta.get("params", {}), dict) or not isinstance(meta.get("seed", 0), int):
            raise ColourGymError(f"{path}: params must be an object and seed an integer")
        return meta

    def _write_meta(self, meta: dict[str, Any]) -> None:
        path = self.folder / "session.json"
        write_atomic(path, json.dumps(meta, indent=1) + "\n")

    def _copy_file(self, src: Path, dst: Path) -> None:
        write_atomic(dst, src.read_bytes())

    @property
    def labels_csv(self) -> Path:
        """The answers' ``labels.csv``."""
        return self.folder / "answers" / "labels.csv"

    def _read_answers(self) -> None:
        path = self.labels_csv
        if not path.is_file():
            _write_synced(path, (",".join(COLUMNS) + "\n").encode())
            fsync_dir(path.parent)
            return
        data = path.read_bytes()
        if not data.endswith(b"\n"):
            # A row torn by a crash mid-write: it was never acknowledged.
            data = data[: data.rfind(b"\n") + 1]
            write_atomic(path, data)
        try:
            reader = csv.DictReader(io.StringIO(data.decode("utf-8")))
            rows = list(reader)
        except (UnicodeDecodeError, csv.Error) as exc:
            raise ColourGymError(f"{path} is not a session's answers ({exc})") from None
        columns = tuple(reader.fieldnames or ())
        if columns not in (COLUMNS, COLUMNS_V1):
            raise ColourGymError(
                f"{path} has columns {', '.join(columns) or 'none'}; a session's "
                f"answers have {', '.join(COLUMNS)}"
            )
        for lineno, row in enumerate(rows, 2):
            row = {**row, "sun_elevation": row.get("sun_elevation") or "",
                   "sun_azimuth": row.get("sun_azimuth") or ""}  # fmt: skip
            read_sun(row["sun_elevation"], row["sun_azimuth"], f"{path} line {lineno}")
            try:
                rgb = np.array([float(row[c]) for c in "rgb"])
                ident = int(row["id"])
            except (TypeError, ValueError):
                raise ColourGymError(f"{path} line {lineno}: id, r, g, b must be numbers") from None
            if not np.all(np.isfinite(rgb)) or rgb.min() < 0 or rgb.max() > 255:
                raise ColourGymError(f"{path} line {lineno}: r, g, b must be 0-255")
            try:
                label = self.vocabulary.normalise(row["label"] or "")
            except ColourGymError as exc:
                raise ColourGymError(f"{path} line {lineno}: {exc}") from None
            if self.answers and ident <= self.answers[-1].id:
                raise ColourGymError(f"{path} line {lineno}: ids must increase, got {ident} "
                                     f"after {self.answers[-1].id}")  # fmt: skip
            for key in ("image", "mask"):
                name = row[key] or ""
                if not (name.startswith(f"{key}s/") and "/" not in name[len(key) + 2 :]
                        and ".." not in name and (path.parent / name).is_file()):  # fmt: skip
                    raise ColourGymError(
                        f"{path} line {lineno}: {key} {name!r} is not a file of "
                        f"{path.parent / (key + 's')}"
                    )
            self.answers.append(Answer(ident, label, rgb, dict(row)))
        if columns != COLUMNS:  # an older session: its answers, with the sun's columns empty
            self._rewrite_answers([a.row for a in self.answers])

    def _rewrite_answers(self, rows: list[dict[str, str]]) -> None:
        out = io.StringIO()
        w = csv.DictWriter(out, COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        write_atomic(self.labels_csv, out.getvalue())

    # -- names --------------------------------------------------------------------------------

    def words(self) -> list[str]:
        """The words the name box suggests: the vocabulary's terms first, then its synonyms."""
        voc = self.vocabulary
        extra = sorted(w for w in voc.aliases if w not in voc.terms)
        return [*voc.terms, *extra]

    def check_name(self, name: str) -> str:
        """The vocabulary's term for ``name``, or one line refusing it with suggestions."""
        text = str(name).strip()
        if not text:
            raise ColourGymError(
                f"type a colour name; valid names: {', '.join(self.vocabulary.terms)}"
            )
        try:
            return self.vocabulary.normalise(text)
        except ColourGymError as exc:
            close = difflib.get_close_matches(text.lower(), self.words(), n=3, cutoff=0.6)
            hint = f"did you mean {' or '.join(close)}? " if close else ""
            raise ColourGymError(f"{hint}{exc}") from None

    def suggestions(self, name: str) -> list[str]:
        """Names close to ``name`` (for a refused answer)."""
        return difflib.get_close_matches(str(name).strip().lower(), self.words(), n=3, cutoff=0.6)

    # -- answers ------------------------------------------------------------------------------

    @property
    def sees_sun(self) -> bool:
        """Whether the session's model sees the sun's position (``+sun``): answers need it."""
        return self.base is not None and self.base.pipeline.sun_feature

    def guess(self, rgb, sun=None) -> tuple[str | None, float | None]:
        """The current model's name for a mean colour and its confidence (``None`` untrained).

        ``sun`` is the frame's sun's position, which a model that sees it needs.
        """
        with self._lock:
            if self.namer is None:
                return None, None
            if self.namer.pipeline.sun_feature and sun is None:
                raise ColourGymError(
                    "the model sees the sun's position, and this frame has none to name it by"
                )
            n = self.namer.name_rgb(rgb, sun=sun)
            return n.name, n.confidence

    def add(
        self, image: np.ndarray, mask: np.ndarray, name: str, *, seconds: float | None = None,
        info: dict[str, Any] | None = None, sun=None,
    ) -> Answer:  # fmt: skip
        """Record one answer: the region ``mask`` of ``image`` is called ``name``.

        Written and synced to the folder before it returns (see the module's description).
        ``info`` holds the light and source columns (``source``, ``scenario``, ``regime``,
        ``scene_seed``, ``light``, ``asked``, ``strategy``); ``sun`` the frame's sun's
        elevation and azimuth from the camera's heading (degrees), which a session whose
        model sees the sun needs.
        """
        from colourgym.learners._pipeline import check_sun

        image = np.asarray(image)
        mask = np.asarray(mask, dtype=bool)
        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise ColourGymError(f"expected an RGB image, got {image.dtype} {image.shape}")
        if mask.shape != image.shape[:2] or not mask.any():
            raise ColourGymError("the region must select at least one pixel of the frame")
        if seconds is not None and (not np.isfinite(seconds) or not 0 <= seconds <= 86_400):
            raise ColourGymError(f"seconds must be within 0-86400, got {seconds!r}")
        term = self.check_name(name)
        if sun is not None:
            sun = tuple(float(v) for v in check_sun(sun)[0])
        elif self.sees_sun:
            raise ColourGymError(
                "the model sees the sun's position, and this answer's frame has none; an "
                "answer is kept with the sun it was given under"
            )
        ys, xs = np.nonzero(mask)
        x0, y0, x1, y1 = xs.min(), ys.min(), xs.max() + 1, ys.max() + 1
        H, W = mask.shape
        cx0, cy0 = max(0, x0 - CROP_MARGIN), max(0, y0 - CROP_MARGIN)
        cx1, cy1 = min(W, x1 + CROP_MARGIN), min(H, y1 + CROP_MARGIN)
        crop, crop_mask = image[cy0:cy1, cx0:cx1], mask[cy0:cy1, cx0:cx1]
        step = max(1, int(np.ceil(max(crop.shape[:2]) / MAX_CROP)))
        if step > 1:
            crop, crop_mask = crop[::step, ::step], crop_mask[::step, ::step]
            if not crop_mask.any():
                crop_mask = np.zeros_like(crop_mask)
                crop_mask[(y0 - cy0) // step, (x0 - cx0) // step] = True
        # The mean colour as read_samples reads it back from the crop and its mask.
        rgb = crop[crop_mask].mean(axis=0, dtype=np.float64)
        info = dict(info or {})
        with self._lock:
            if len(self.answers) >= MAX_ANSWERS:
                raise ColourGymError(f"a session holds at most {MAX_ANSWERS} answers")
            guess, conf = self.guess(rgb, sun)
            ident = self.answers[-1].id + 1 if self.answers else 1
            stem = f"{ident:06d}"
            row = {c: "" for c in COLUMNS}
            row.update({
                "image": f"images/{stem}.png", "mask": f"masks/{stem}.png", "label": term,
                "id": str(ident), "time": _now(),
                "seconds": "" if seconds is None else f"{seconds:.3f}",
                "r": f"{rgb[0]:.4f}", "g": f"{rgb[1]:.4f}", "b": f"{rgb[2]:.4f}",
                "guess": guess or "", "confidence": "" if conf is None else f"{conf:.4f}",
                "frame_x": str(int(x0)), "frame_y": str(int(y0)),
                "frame_width": str(int(x1 - x0)), "frame_height": str(int(y1 - y0)),
                "sun_elevation": "" if sun is None else f"{sun[0]:.4f}",
                "sun_azimuth": "" if sun is None else f"{sun[1]:.4f}",
            })  # fmt: skip
            for key in ("source", "scenario", "regime", "scene_seed", "light", "asked", "strategy"):
                value = info.get(key)
                if value is None:
                    continue
                if key == "light" and not isinstance(value, str):
                    value = json.dumps(value, separators=(",", ":"), sort_keys=True)
                row[key] = "1" if value is True else "0" if value is False else str(value)
            answers = self.folder / "answers"
            _write_synced(answers / row["image"], _png(crop))
            _write_synced(answers / row["mask"], _png(crop_mask.astype(np.uint8) * 255))
            fsync_dir(answers / "images")
            fsync_dir(answers / "masks")
            line = io.StringIO()
            csv.DictWriter(line, COLUMNS, lineterminator="\n").writerow(row)
            with open(self.labels_csv, "a", encoding="utf-8", newline="") as f:
                f.write(line.getvalue())
                f.flush()
                os.fsync(f.fileno())
            answer = Answer(ident, term, rgb, row)
            self.answers.append(answer)
            self.version += 1
            return answer

    def undo(self, last: int | None = None) -> Answer:
        """Remove the last answer; ``last`` is the id the caller saw last (refused if stale)."""
        with self._lock:
            if not self.answers:
                raise ColourGymError("there is no answer to undo")
            top = self.answers[-1]
            if last is not None and int(last) != top.id:
                raise ColourGymError(
                    f"the last answer is now #{top.id}, not #{last} (added in another tab); "
                    "look again before undoing"
                )
            self._rewrite_answers([a.row for a in self.answers[:-1]])
            for key in ("image", "mask"):
                (self.folder / "answers" / top.row[key]).unlink(missing_ok=True)
            self.answers.pop()
            self.version += 1
            return top

    # -- the model ----------------------------------------------------------------------------

    def model(self):
        """The model of the base model's samples (if any) and every answer, or ``None``."""
        from colourgym.deploy._model import ColourModel, provenance

        with self._lock:
            if not self.answers:
                return self.base
            X = np.array([a.rgb for a in self.answers])
            if self.sees_sun:
                self._check_suns()
                X = np.hstack([X, np.array([a.sun for a in self.answers])])
            labels = [a.label for a in self.answers]
            group = {"source": "answers", "session": self.folder.name}
            if self.base is not None:
                return self.base.with_samples(X, labels, group=group)
            voc = self.vocabulary
            return ColourModel(
                self.meta["learner"], self.meta.get("params", {}), voc, X,
                np.array([voc.index(t) for t in labels]), np.ones(len(X), bool),
                np.zeros(len(X), int), (group,), seed=int(self.meta.get("seed", 0)),
                provenance=provenance(made_by="colourgym teach", session=self.folder.name),
            )  # fmt: skip

    def train(self) -> TrainResult:
        """Refit on every sample (the paper's Train); the model file is written to the folder."""
        from colourgym.deploy._namer import ColourNamer

        with self._lock:
            model = self.model()
            if model is None:
                raise ColourGymError("add an answer before training")
            namer = ColourNamer(model, lut_cells=64)
            report = namer.retrain()
            namer.save(self.folder / "model.cgm")
            self.namer = namer
            self.trained = TrainResult(
                report.n_samples, report.n_answers, report.k, report.validation_accuracy,
                model.learner,
            )  # fmt: skip
            self.meta["trained"] = self.trained.to_json()
            self._write_meta(self.meta)
            self.version += 1
            return self.trained

    def replace_base(self, path: Path) -> None:
        """Top up the model file at ``path`` from now on (validated first; Train to use it)."""
        from colourgym.deploy._model import load_model

        with self._lock:
            base = load_model(path)
            check_plain(base, path)
            if base.pipeline.sun_feature:
                self._check_suns(path)
            if base.vocabulary.terms != self.vocabulary.terms:
                raise ColourGymError(
                    f"the model names {', '.join(base.vocabulary.terms)}; this session names "
                    f"{', '.join(self.vocabulary.terms)}"
                )
            self._copy_file(path, self.folder / "base.cgm")
            self.base = load_model(self.folder / "base.cgm")
            self.meta.update(base="base.cgm", learner=base.learner)
            self._write_meta(self.meta)
            self.version += 1

    def _check_suns(self, path=None) -> None:
        """Refuse a ``+sun`` model for answers kept without the sun they were given under."""
        without = [a.id for a in self.answers if a.sun is None]
        if without:
            where = f"{path}: " if path is not None else ""
            raise ColourGymError(
                f"{where}the model sees the sun's position, and {len(without)} of this "
                f"session's answers (#{without[0]}...) were kept without it; teach it in a new "
                "session"
            )

    def state(self) -> dict[str, Any]:
        """What every open page shows."""
        with self._lock:
            answers = [a.to_json() for a in self.answers]
            if self.answers:
                lab = srgb_to_lab([a.rgb for a in self.answers])
                for a, v in zip(answers, lab, strict=True):
                    a["lab"] = [round(float(x), 2) for x in v]
            return {
                "version": self.version, "answers": answers,
                "trained": self.trained.to_json() if self.trained else None,
                "has_model": self.namer is not None, "vocabulary": list(self.vocabulary.terms),
                "words": self.words(), "learner": self.meta["learner"],
                "base": self.meta.get("base"), "folder": str(self.folder),
                "sees_sun": self.sees_sun,
            }  # fmt: skip
