"""The model file: a colour model that can leave colourgym, safe to load from anyone.

A model file holds no code and no pickled object. It is a ZIP archive of

- ``model.json``: the header (format and version, vocabulary, the feature pipeline the samples
  were taken with, the learner and its parameters, provenance, and the SHA-256 of each array);
- ``header.sha256``: the SHA-256 of ``model.json``'s bytes;
- ``.npy`` arrays, read with ``allow_pickle=False`` and checked for dtype, shape and range (and, for
  a pipeline that estimates the light by the learned estimator, that estimator's arrays,
  ``illuminant_*.npy``, so the file names colours on the boat as it did here): ``X`` (mean sRGB
  0-255 of each sample's pixels, ``(n, 3)`` float64, as the feature pipeline corrects them;
  ``(n, 6)`` with the light's colour beside each where the pipeline gives the learner the frame's
  light; two columns more, the sun's elevation and azimuth from the camera's heading in degrees,
  where it gives the learner the sun's position), ``y`` (class index into the vocabulary, ``(n,)``
  int16), ``real`` (``True`` for answers of a real person, ``(n,)`` bool), ``group`` (index into
  the header's ``groups``: the scenario, regime and oracle each sample came from, ``(n,)`` int16)
  and ``probe`` (the fitted model's class index at each colour of an 8 x 8 x 8 grid of the RGB
  cube, ``(512,)`` int16; under each of three lights, ``(1536,)``, for a model that sees the
  light, and under each of three suns, three times as many, for one that sees the sun).

The archive's comment, its last 64 bytes, is the SHA-256 of every byte before it.

The learner is refitted from the samples when the file is loaded (every registered learner is
a deterministic function of its samples, parameters and seed), and its names on the probe grid
are compared with those it gave when it was saved, so a file that loads is the model that was
written. A file that is not a ZIP (a pickle renamed), holds other members (a skops file), fails
a checksum (bit flips, truncation, hand edits), was written by a newer format, or holds values
out of range is refused with one line saying which. The checksums catch damage and edits by
hand; they are not a signature.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import io
import json
import struct
import zipfile
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.names._vocabulary import Vocabulary, make_vocabulary
from colourgym.utils._errors import ColourGymError
from colourgym.utils._thumbnail import LEARNED_ARRAYS

#: What the header's ``format`` field says.
FORMAT = "colourgym-model"
#: The format version this colourgym writes and the newest it reads.
FORMAT_VERSION = 1
HEADER = "model.json"
HEADER_HASH = "header.sha256"
#: Arrays of a model file: dtype and the number of dimensions of each.
ARRAYS = {
    "X": ("float64", 2),
    "y": ("int16", 1),
    "real": ("bool", 1),
    "group": ("int16", 1),
    "probe": ("int16", 1),
}
MEMBERS = frozenset({HEADER, HEADER_HASH, *(f"{k}.npy" for k in ARRAYS)})
#: Arrays of a model whose pipeline estimates the light by the learned estimator: the
#: estimator itself (:meth:`~colourgym.learners.LearnedIlluminant.to_arrays`), all or none.
ILLUMINANT_PREFIX = "illuminant_"
ILLUMINANT_ARRAYS = {ILLUMINANT_PREFIX + k: v for k, v in LEARNED_ARRAYS.items()}
ILLUMINANT_MEMBERS = frozenset(f"{k}.npy" for k in ILLUMINANT_ARRAYS)
#: Most samples a file may hold, and the largest member (bytes), so a hostile file cannot
#: ask for unbounded memory.
MAX_SAMPLES = 2_000_000
MAX_MEMBER_BYTES = 64 * 2**20
MAX_FILE_BYTES = 256 * 2**20
#: The probe grid: 8 levels per channel at the centres of 8 equal bins of 0-255.
PROBE_LEVELS = 8

#: What the samples' features are: the seed paper's mean RGB of the object's pixels.
DEFAULT_FEATURES: dict[str, Any] = {
    "input": "mean of the object's pixels, 8-bit sRGB (0-255), R, G, B",
    "colour_space": "sRGB (IEC 61966-2-1), as the camera encodes it",
}


def probe_grid() -> np.ndarray:
    """The RGB colours a model file's ``probe`` names: ``(512, 3)``, R slowest."""
    levels = (np.arange(PROBE_LEVELS) + 0.5) * (256.0 / PROBE_LEVELS) - 0.5
    r, g, b = np.meshgrid(levels, levels, levels, indexing="ij")
    return np.stack([r.ravel(), g.ravel(), b.ravel()], axis=1)


#: The suns a model that sees the sun's position (``+sun``) is probed under: elevation and
#: azimuth from the camera's heading, degrees: high behind the camera, low ahead of it
#: (objects backlit) and low behind it (lit from the front).
PROBE_SUNS = np.array([[60.0, 180.0], [6.0, 0.0], [6.0, 180.0]])

#: The lights a model that sees the frame's light (``+light``) is probed under: the colour
#: of a white under a neutral, a warm (low sun) and a cool (blue hour) light, brightest
#: channel full, 8-bit sRGB, as :meth:`~colourgym.learners.FeaturePipeline.light_colour`
#: gives it.
PROBE_LIGHTS = np.array([[255.0, 255.0, 255.0], [255.0, 200.0, 140.0], [200.0, 225.0, 255.0]])


def probe_inputs(pipeline) -> np.ndarray:
    """What a model file's ``probe`` names: :func:`probe_grid`, as the model takes it.

    ``(512, 3)``; for a pipeline with the light as a feature, the grid under each of
    :data:`PROBE_LIGHTS` in turn, ``(1536, 6)``; with the sun's position, under each of
    :data:`PROBE_SUNS` (after each light), two columns more.
    """
    import itertools

    grid = probe_grid()
    lights = PROBE_LIGHTS if pipeline.light_feature else np.zeros((1, 0))
    suns = PROBE_SUNS if pipeline.sun_feature else np.zeros((1, 0))
    return np.vstack([
        np.hstack([grid, np.tile(np.concatenate([light, sun]), (len(grid), 1))])
        for light, sun in itertools.product(lights, suns)
    ])  # fmt: skip


def _json_scalar(value) -> bool:
    return value is None or isinstance(value, bool | int | float | str)


@dataclass(frozen=True, eq=False)
class ColourModel:
    """A colour model as a model file holds it: samples and the recipe of the learner.

    Attributes
    ----------
    learner
        A registered learner name (:func:`colourgym.learners.list_learners`).
    params
        The learner's hyperparameters: JSON scalars only.
    vocabulary
        The names, in class-index order.
    X
        Mean sRGB (0-255) of each sample, ``(n, 3)``, as the feature pipeline corrects it;
        ``(n, 6)``, the light's colour beside each, where the pipeline gives the learner the
        frame's light, and two columns more, the sun's elevation and azimuth from the
        camera's heading (degrees), where it gives the sun's position
        (:meth:`~colourgym.learners.FeaturePipeline.inputs`).
    y
        Each sample's class index into ``vocabulary.terms``, ``(n,)``.
    real
        ``True`` for a real person's answers (topped up on the boat), ``(n,)``.
    group
        Index of each sample's group into ``groups``, ``(n,)``.
    groups
        Where samples came from: dicts with ``source`` (``"simulation"`` or a file or
        ``"answers"``), ``scenario``, ``regime``, ``oracle``.
    seed
        The learner's ``random_state``, where it takes one.
    features
        The feature pipeline the samples were taken with (input, colour space, camera:
        white balance, exposure, sensor).
    provenance
        What made the model: colourgym and library versions, scenarios, regimes, oracle,
        seeds, date.
    """

    learner: str
    params: Mapping[str, Any]
    vocabulary: Vocabulary
    X: np.ndarray
    y: np.ndarray
    real: np.ndarray
    group: np.ndarray
    groups: tuple[Mapping[str, Any], ...]
    seed: int = 0
    features: Mapping[str, Any] = field(default_factory=lambda: dict(DEFAULT_FEATURES))
    provenance: Mapping[str, Any] = field(default_factory=dict)
    illuminant: Mapping[str, np.ndarray] | None = None

    def __post_init__(self) -> None:
        from colourgym.learners._registry import LEARNERS

        LEARNERS.check_name(self.learner)
        self._set_pipeline()
        bad = {k: v for k, v in dict(self.params).items() if not _json_scalar(v)}
        if bad or not all(isinstance(k, str) for k in self.params):
            raise ColourGymError(
                f"learner parameters must be names with numbers, strings, booleans or null; "
                f"got {bad}"
            )
        if self.learner == "prior" and {"prior_X", "prior_y"} & set(self.params):
            raise ColourGymError(
                "the prior learner's prior is the model's simulated samples; "
                "do not pass prior_X or prior_y"
            )
        width = self.pipeline.n_inputs  # an unknown estimator or space fails here
        X = np.asarray(self.X, dtype=np.float64)
        if X.ndim != 2 or X.shape[1] != width:
            raise ColourGymError(
                f"the feature pipeline {self.pipeline.name!r} takes {width} columns per sample "
                f"({_columns(self.pipeline)}); got samples of shape {X.shape}"
            )
        n = len(X)
        y = np.asarray(self.y)
        real = np.asarray(self.real, dtype=bool)
        group = np.asarray(self.group)
        if y.shape != (n,) or real.shape != (n,) or group.shape != (n,):
            raise ColourGymError(
                f"a model needs one label, source and group per sample: {n} samples, "
                f"{y.shape}, {real.shape}, {group.shape}"
            )
        if n == 0:
            raise ColourGymError("a model needs at least one sample")
        colours = self.pipeline.colour_columns(X)
        if not np.all(np.isfinite(colours)) or colours.min() < 0 or colours.max() > 255:
            raise ColourGymError(
                f"sample colours must be finite values within 0-255 ({_columns(self.pipeline)})"
            )
        if self.pipeline.sun_feature:
            from colourgym.learners._pipeline import check_sun

            check_sun(X[:, -2:])
        if y.dtype.kind not in "iu" or y.min() < 0 or y.max() >= len(self.vocabulary):
            raise ColourGymError(
                f"labels must be class indices 0-{len(self.vocabulary) - 1} of vocabulary "
                f"{self.vocabulary.name!r}"
            )
        if group.dtype.kind not in "iu" or group.min() < 0 or group.max() >= len(self.groups):
            raise ColourGymError(f"groups must be indices 0-{len(self.groups) - 1}")
        object.__setattr__(self, "X", X)
        object.__setattr__(self, "y", y.astype(np.int16))
        object.__setattr__(self, "real", real)
        object.__setattr__(self, "group", group.astype(np.int16))
        object.__setattr__(self, "groups", tuple(dict(g) for g in self.groups))
        object.__setattr__(self, "params", dict(self.params))

    @property
    def names(self) -> tuple[str, ...]:
        """The vocabulary's terms, in class-index order."""
        return self.vocabulary.terms

    @property
    def labels(self) -> np.ndarray:
        """Each sample's name."""
        return np.asarray(self.names)[self.y]

    def __len__(self) -> int:
        return len(self.X)

    def with_samples(
        self, X, names: Sequence[str], *, real: bool = True, group: Mapping[str, Any] | None = None
    ) -> ColourModel:
        """The model with more samples (a person's answers by default), names normalised.

        ``X`` is as the model takes it: ``(n, 3)`` colours, or ``(n, 6)`` with the light's
        colour beside each for a pipeline with the light as a feature.
        """
        X = np.asarray(X, dtype=np.float64).reshape(-1, self.pipeline.n_inputs)
        if len(names) != len(X):
            raise ColourGymError(f"{len(names)} names for {len(X)} samples")
        idx = np.array([self.vocabulary.index(self.vocabulary.normalise(n)) for n in names],
                       dtype=np.int16)  # fmt: skip
        g = dict(group or {"source": "answers" if real else "simulation"})
        groups = list(self.groups)
        if g not in groups:
            groups.append(g)
        gi = groups.index(g)
        return replace(
            self, X=np.vstack([self.X, X]), y=np.concatenate([self.y, idx]),
            real=np.concatenate([self.real, np.full(len(X), real)]),
            group=np.concatenate([self.group, np.full(len(X), gi, dtype=np.int16)]),
            groups=tuple(groups),
        )  # fmt: skip

    def without_last(self, n: int = 1) -> ColourModel:
        """The model without its last ``n`` samples (undo)."""
        if not 0 <= n < len(self):
            raise ColourGymError(f"can remove 0-{len(self) - 1} samples, not {n}")
        k = len(self) - n
        return replace(self, X=self.X[:k], y=self.y[:k], real=self.real[:k], group=self.group[:k])

    def estimator(self):
        """The learner fitted on the samples (deterministic: same file, same model).

        For the ``prior`` learner the simulated samples are its prior and the real answers
        what it adapts to; every other learner is fitted on all samples.
        """
        import warnings

        from colourgym.learners._registry import make_learner

        params = dict(self.params)
        labels = self.labels
        space = self.pipeline.input_transformer()
        X = self.X if space is None else space.fit_transform(self.X)
        try:
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", module=r"sklearn\.")
                if self.learner == "prior":
                    sim = ~self.real
                    if not sim.any():
                        raise ColourGymError(
                            "the prior learner needs simulated samples for its prior"
                        )
                    model = make_learner("prior", prior_X=X[sim], prior_y=labels[sim], **params)
                    if self.real.any():
                        model.fit(X[self.real], labels[self.real])
                    else:
                        model.fit_prior()
                else:
                    model = make_learner(self.learner, **params)
                    if "random_state" in model.get_params():
                        model.set_params(random_state=int(self.seed))
                    model.fit(X, labels)
        except ColourGymError:
            raise
        except (ValueError, TypeError) as exc:
            raise ColourGymError(
                f"learner {self.learner!r} refuses parameters {params}: {exc}"
            ) from None
        if space is None:
            return model
        from sklearn.pipeline import Pipeline

        # The space is stateless (fitted above); the learner behind it takes its values.
        return Pipeline([(self.pipeline.space, space), ("learner", model)])

    def _set_pipeline(self) -> None:
        """The pipeline of ``features``, with the learned estimator of ``illuminant``."""
        from colourgym.learners._illuminant import LEARNED, LearnedIlluminant, arrays_digest
        from colourgym.learners._pipeline import FeaturePipeline

        pipeline = FeaturePipeline.of_features(self.features)
        arrays = None if self.illuminant is None else dict(self.illuminant)
        if pipeline.constancy != LEARNED:
            if arrays is not None:
                raise ColourGymError(
                    f"an illuminant estimator's arrays go with the {LEARNED!r} constancy; the "
                    f"model's pipeline is {pipeline.name!r}"
                )
        else:
            if arrays is None:  # the one colourgym ships
                learned = pipeline.learned
                assert learned is not None  # the learned constancy has an estimator
                arrays = learned.to_arrays()
            arrays = {k.removeprefix(ILLUMINANT_PREFIX): v for k, v in arrays.items()}
            est = LearnedIlluminant.from_arrays(arrays, where="the model's illuminant estimator")
            said = dict(self.features).get("estimator", {})
            digest = arrays_digest(est.to_arrays())
            if isinstance(said, Mapping) and said.get("sha256") not in (None, digest):
                raise ColourGymError(
                    "the model's features name a learned estimator (SHA-256 "
                    f"{str(said.get('sha256'))[:16]}) other than the one it holds ({digest[:16]})"
                )
            pipeline = replace(pipeline, illuminant=est)
            held = {ILLUMINANT_PREFIX + k: v for k, v in est.to_arrays().items()}
            object.__setattr__(self, "illuminant", held)
        object.__setattr__(self, "_pipeline", pipeline)

    @property
    def pipeline(self):
        """The :class:`~colourgym.learners.FeaturePipeline` its ``features`` record.

        The samples ``X`` are the colours as the pipeline corrects them (sRGB 0-255), with
        the light's colour beside each where the pipeline gives the learner the light
        (:meth:`~colourgym.learners.FeaturePipeline.inputs`); the estimator puts them in
        its colour space itself. With the learned constancy, its estimator is the one the
        model holds (:attr:`illuminant`).
        """
        return self._pipeline

    def probe(self, estimator=None) -> np.ndarray:
        """The fitted model's class index at each input of :func:`probe_inputs`."""
        est = self.estimator() if estimator is None else estimator
        pred = est.predict(probe_inputs(self.pipeline))
        return np.array([self.vocabulary.index(str(p)) for p in pred], dtype=np.int16)


def _columns(pipeline) -> str:
    """What a pipeline's sample columns are, in words."""
    words = ("the colour's R, G, B, then the light's colour's R, G, B, 0-255"
             if pipeline.light_feature else "mean R, G, B, 0-255")  # fmt: skip
    if pipeline.sun_feature:
        words += "; then the sun's elevation and azimuth from the heading, degrees"
    return words


def provenance(**fields) -> dict[str, Any]:
    """What made a model: ``fields`` plus versions and the date (UTC)."""
    import platform
    import sys

    import sklearn

    from colourgym._version import __version__

    versions = {
        "colourgym": __version__, "python": platform.python_version(), "numpy": np.__version__,
        "scikit-learn": sklearn.__version__,
    }  # fmt: skip
    if "colour" in sys.modules:
        versions["colour-science"] = sys.modules["colour"].__version__
    now = _dt.datetime.now(_dt.UTC).replace(microsecond=0).isoformat()
    return {"versions": versions, "date": now, **fields}


def _npy(array: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, np.ascontiguousarray(array), allow_pickle=False)
    return buf.getvalue()


#: The ``prior`` learner's kernel width in files that do not name one: they were written
#: when it was fixed at 10 sRGB units, before it was chosen on the prior by default.
OLD_PRIOR_BANDWIDTH = 10.0


def _saved_params(model: ColourModel) -> dict:
    """The learner's parameters as the header records them: a prior's width always named."""
    params = dict(model.params)
    if model.learner == "prior":
        params.setdefault("bandwidth", "auto")
    return params


def _read_params(learner: Mapping[str, Any]) -> dict:
    """The learner's parameters of a header; a prior's width as it was when unnamed."""
    params = dict(learner.get("params", {}))
    if learner.get("name") == "prior":
        params.setdefault("bandwidth", OLD_PRIOR_BANDWIDTH)
    return params


def save_model(model: ColourModel, path: str | Path, *, estimator=None) -> Path:
    """Write ``model`` to ``path`` (a model file; see the module's description).

    Parameters
    ----------
    model
        The model.
    path
        File to write (its folder must exist); written whole to a temporary name, then
        renamed, so a reader never sees half a file.
    estimator
        The model's fitted estimator, if already fitted (saves a refit).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    if path.is_dir():
        raise ColourGymError(f"{path} is a folder; give a file name for the model")
    if not path.parent.is_dir():
        raise ColourGymError(f"cannot write {path}: folder {path.parent} does not exist")
    arrays = {
        "X": model.X, "y": model.y, "real": model.real, "group": model.group,
        "probe": model.probe(estimator),
    }  # fmt: skip
    specs = dict(ARRAYS)
    if model.illuminant is not None:
        arrays.update(model.illuminant)
        specs.update(ILLUMINANT_ARRAYS)
    blobs = {f"{k}.npy": _npy(v.astype(specs[k][0])) for k, v in arrays.items()}
    voc = model.vocabulary
    header = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "vocabulary": {"name": voc.name, "terms": list(voc.terms), "aliases": dict(voc.aliases)},
        "features": dict(model.features),
        "learner": {"name": model.learner, "params": _saved_params(model), "seed": int(model.seed)},
        "samples": {"n": len(model), "real": int(model.real.sum())},
        "groups": [dict(g) for g in model.groups],
        "provenance": dict(model.provenance),
        "arrays": {
            k: {
                "shape": list(arrays[k].shape),
                "dtype": specs[k][0],
                "sha256": hashlib.sha256(blobs[f"{k}.npy"]).hexdigest(),
            }
            for k in arrays
        },  # fmt: skip
    }
    head = json.dumps(header, indent=1, sort_keys=True).encode()
    members = {HEADER: head, HEADER_HASH: (hashlib.sha256(head).hexdigest() + "\n").encode(),
               **blobs}  # fmt: skip
    data = pack(members)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            import os

            os.fsync(f.fileno())
        tmp.replace(path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise ColourGymError(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


#: Bytes of the whole-file checksum at the end of a model file (the ZIP archive's comment).
CHECKSUM_BYTES = 64


def pack(members: Mapping[str, bytes]) -> bytes:
    """A model file's bytes: ``members`` in a ZIP whose comment is the SHA-256 of the rest.

    The comment closes the archive, so the checksum covers every byte before it, the
    archive's own directory included: any changed, missing or added byte is found.
    """
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name, blob in members.items():
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, blob)
        z.comment = b"0" * CHECKSUM_BYTES
    raw = buf.getvalue()
    body = raw[:-CHECKSUM_BYTES]
    return body + hashlib.sha256(body).hexdigest().encode("ascii")


def _refuse(path: Path, why: str) -> ColourGymError:
    return ColourGymError(f"{path} {why}")


def read_header(path: str | Path) -> dict[str, Any]:
    """The header of a model file, checked (see :func:`load_model`), without its arrays."""
    return _read(Path(path), arrays=False)[0]


def _read(path: Path, *, arrays: bool = True):
    if not path.exists():
        raise ColourGymError(f"no model file at {path}")
    if path.is_dir():
        raise _refuse(path, "is a folder, not a model file")
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise _refuse(path, f"is {size / 2**20:.0f} MiB; a model file is at most "
                          f"{MAX_FILE_BYTES // 2**20} MiB")  # fmt: skip
        raw = path.read_bytes()
    except OSError as exc:
        raise _refuse(path, f"cannot be read: {exc.strerror or exc}") from None
    if not raw:
        raise _refuse(path, "is empty (0 bytes): truncated, or not a model file")
    if raw[:4] != b"PK\x03\x04":
        what = "a pickle" if raw[:1] == b"\x80" else "not a ZIP archive"
        raise _refuse(
            path, f"is not a colourgym model file ({what}; model files are ZIP archives "
            f"written by colourgym pretrain or ColourNamer.save)"
        )  # fmt: skip
    try:
        with zipfile.ZipFile(io.BytesIO(raw)) as z:
            infos = {i.filename: i for i in z.infolist()}
            names = set(infos)
            if HEADER not in names:
                hint = " (it looks like a skops file)" if "schema.json" in names else ""
                raise _refuse(
                    path, f"is not a colourgym model file{hint}: it has no {HEADER}; members "
                    f"{', '.join(sorted(names)[:6])}"
                )  # fmt: skip
            body, tail = raw[:-CHECKSUM_BYTES], raw[-CHECKSUM_BYTES:]
            if z.comment != tail or hashlib.sha256(body).hexdigest().encode() != tail:
                raise _refuse(path, "is damaged, truncated or was edited: its checksum does "
                              "not match its contents")  # fmt: skip
            extra = names - MEMBERS - ILLUMINANT_MEMBERS
            if extra:
                raise _refuse(
                    path, f"holds members a colourgym model never has: {', '.join(sorted(extra))}"
                )
            missing = MEMBERS - names
            if names & ILLUMINANT_MEMBERS:
                missing |= ILLUMINANT_MEMBERS - names
            if missing:
                raise _refuse(path, f"is incomplete: no {', '.join(sorted(missing))}")
            keys = [*ARRAYS, *(ILLUMINANT_ARRAYS if names & ILLUMINANT_MEMBERS else ())]
            big = [n for n, i in infos.items() if i.file_size > MAX_MEMBER_BYTES]
            if big:
                raise _refuse(
                    path, f"member {big[0]} would take {infos[big[0]].file_size / 2**20:.0f} "
                    f"MiB; the most a model file member may take is "
                    f"{MAX_MEMBER_BYTES // 2**20} MiB"
                )  # fmt: skip
            head = z.read(HEADER)
            want = z.read(HEADER_HASH).decode("ascii", "replace").strip()
            if hashlib.sha256(head).hexdigest() != want:
                raise _refuse(path, f"is damaged or was edited: {HEADER} fails its checksum")
            header = _check_header(path, head)
            blobs = {k: z.read(f"{k}.npy") for k in keys} if arrays else {}
    except (zipfile.BadZipFile, zlib.error, struct.error, NotImplementedError, RuntimeError) as exc:
        raise _refuse(path, f"is damaged or truncated ({exc})") from None
    except (OSError, EOFError, ValueError, KeyError) as exc:
        if isinstance(exc, ColourGymError):
            raise
        raise _refuse(path, f"is damaged or truncated ({exc})") from None
    out = {}
    for key, blob in blobs.items():
        meta = header["arrays"].get(key)
        if not isinstance(meta, dict) or not isinstance(meta.get("shape"), list):
            raise _refuse(path, f"has a header without the shape of array {key!r}")
        if hashlib.sha256(blob).hexdigest() != meta.get("sha256"):
            raise _refuse(path, f"is damaged or was edited: {key}.npy fails its checksum")
        try:
            arr = np.lib.format.read_array(io.BytesIO(blob), allow_pickle=False)
        except ValueError as exc:
            raise _refuse(path, f"holds an array colourgym does not write ({key}: {exc})") from None
        dtype, ndim = {**ARRAYS, **ILLUMINANT_ARRAYS}[key]
        if arr.dtype != np.dtype(dtype) or arr.ndim != ndim or list(arr.shape) != meta["shape"]:
            raise _refuse(
                path, f"array {key} is {arr.dtype} {arr.shape}; expected {dtype} with "
                f"{ndim} dimension(s), shape {tuple(meta['shape'])}"
            )  # fmt: skip
        out[key] = arr
    return header, out


def _check_header(path: Path, head: bytes) -> dict[str, Any]:
    try:
        header = json.loads(head.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise _refuse(path, f"has a damaged header ({exc.__class__.__name__})") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise _refuse(path, f"is not a colourgym model file (format {header.get('format')!r})"
                      if isinstance(header, dict) else "is not a colourgym model file")  # fmt: skip
    version = header.get("format_version")
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise _refuse(path, f"has an invalid format version {version!r}")
    if version > FORMAT_VERSION:
        raise _refuse(
            path, f"was written in model format {version} by a newer colourgym; this one "
            f"reads format {FORMAT_VERSION} and older: upgrade colourgym"
        )  # fmt: skip
    need = {"vocabulary": dict, "features": dict, "learner": dict, "groups": list,
            "provenance": dict, "arrays": dict, "samples": dict}  # fmt: skip
    for key, kind in need.items():
        if not isinstance(header.get(key), kind):
            raise _refuse(path, f"has a header without a valid {key!r} ({kind.__name__})")
    n = header["samples"].get("n")
    if not isinstance(n, int) or not 1 <= n <= MAX_SAMPLES:
        raise _refuse(path, f"says it holds {n!r} samples; valid: 1-{MAX_SAMPLES}")
    arrays = header["arrays"]
    for key in ARRAYS:
        if not isinstance(arrays.get(key), dict) or not isinstance(arrays[key].get("shape"), list):
            raise _refuse(path, f"has a header without the shape of array {key!r}")
    return header


def load_model(path: str | Path, *, verify: bool = True) -> ColourModel:
    """Read and check a model file; refuse anything colourgym does not write.

    Parameters
    ----------
    path
        The model file.
    verify
        Refit the learner and compare its names on the probe grid with those stored; a
        model that refits differently here (another scikit-learn, say) is refused.

    Returns
    -------
    ColourModel
        The model.

    Raises
    ------
    ColourGymError
        One line saying what is wrong with the file: missing, not a model file (a pickle, a
        skops file), damaged or truncated, edited, of a newer format, values out of range, a
        learner or parameters this colourgym does not have, or (with ``verify``) a model
        that refits to other names.
    """
    return _load(Path(path), verify)[0]


def _load(path: Path, verify: bool) -> tuple[ColourModel, dict[str, Any]]:
    """The model of a file and its header, read once."""
    header, arrays = _read(path)
    voc = header["vocabulary"]
    learner = header["learner"]
    try:
        vocabulary = make_vocabulary(
            Vocabulary(
                name=str(voc["name"]),
                terms=tuple(voc["terms"]),
                aliases=dict(voc.get("aliases", {})),
            )  # fmt: skip
        )
        model = ColourModel(
            learner=learner["name"], params=_read_params(learner), vocabulary=vocabulary,
            X=arrays["X"], y=arrays["y"], real=arrays["real"], group=arrays["group"],
            groups=tuple(header["groups"]), seed=int(learner.get("seed", 0)),
            features=header["features"], provenance=header["provenance"],
            illuminant={k: v for k, v in arrays.items() if k in ILLUMINANT_ARRAYS} or None,
        )  # fmt: skip
    except ColourGymError as exc:
        raise _refuse(path, f"holds an invalid model: {exc}") from None
    except (KeyError, TypeError, ValueError) as exc:
        raise _refuse(path, f"has an invalid header ({exc.__class__.__name__}: {exc})") from None
    if len(model) != header["samples"]["n"]:
        raise _refuse(path, f"says {header['samples']['n']} samples but holds {len(model)}")
    probe = arrays["probe"]
    n_probe = len(probe_inputs(model.pipeline))
    if probe.shape != (n_probe,) or probe.min() < 0 or probe.max() >= len(vocabulary):
        raise _refuse(path, "holds a probe of names out of range")
    if verify:
        try:
            here = model.probe()
        except ColourGymError as exc:
            raise _refuse(path, f"holds a model that cannot be fitted: {exc}") from None
        differ = int(np.sum(here != probe))
        if differ:
            saved = header["provenance"].get("versions", {}).get("scikit-learn", "unknown")
            import sklearn

            raise _refuse(
                path, f"refits to other names here for {differ} of {len(probe)} probe colours "
                f"(scikit-learn {sklearn.__version__} here, {saved} where it was written); "
                f"load with verify=False (--no-verify) to use it anyway"
            )  # fmt: skip
    return model, header


def describe_model(path: str | Path) -> dict[str, Any]:
    """Everything a model file says about itself (its header, checked), for ``model info``."""
    model, header = _load(Path(path), verify=False)
    counts = np.bincount(model.y, minlength=len(model.names))
    header["samples"]["per_name"] = {n: int(c) for n, c in zip(model.names, counts, strict=True)}
    header["samples"]["per_group"] = [
        {**g, "n": int(np.sum(model.group == i))} for i, g in enumerate(model.groups)
    ]
    header.pop("arrays", None)
    if model.learner == "prior" and model.params.get("bandwidth", "auto") == "auto":
        # The width is chosen on the prior when the model is fitted: say which it is.
        fitted = model.estimator()
        fitted = fitted[-1] if hasattr(fitted, "steps") else fitted
        header["learner"]["chosen"] = {"bandwidth": float(fitted.bandwidth_)}
    return header


def format_model_info(info: Mapping[str, Any], path: str | Path) -> str:
    """:func:`describe_model` as text."""
    voc, lrn, prov = info["vocabulary"], info["learner"], info["provenance"]
    chosen = lrn.get("chosen", {})
    params = ", ".join(
        f"{k}={v!r}" + (f" ({chosen[k]:g} chosen)" if k in chosen else "")
        for k, v in lrn["params"].items()
    ) or "defaults"  # fmt: skip
    lines = [
        f"{path}: colourgym model, format {info['format_version']}",
        f"learner      {lrn['name']} ({params}; seed {lrn['seed']})",
        f"vocabulary   {voc['name']}: {', '.join(voc['terms'])}",
        f"samples      {info['samples']['n']} ({info['samples']['real']} from real people)",
        "  per name   " + ", ".join(f"{k} {v}" for k, v in info["samples"]["per_name"].items()),
        "features",
        *(f"  {k:10s} {v}" for k, v in info["features"].items()),
        "groups",
        *(
            "  " + ", ".join(f"{k} {v}" for k, v in g.items() if k != "n") + f": {g['n']}"
            for g in info["samples"]["per_group"]
        ),
        "provenance",
        *(f"  {k:10s} {v}" for k, v in prov.items() if k != "versions"),
        "  versions   " + ", ".join(f"{k} {v}" for k, v in prov.get("versions", {}).items()),
    ]
    return "\n".join(lines)
