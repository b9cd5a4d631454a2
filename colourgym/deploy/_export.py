"""Export a model for the boat: an RGB lookup table, or ONNX where the learner allows it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.deploy._lut import LUT_SIZES
from colourgym.deploy._namer import ColourNamer
from colourgym.utils._errors import ColourGymError, require

#: What ``colourgym export --format`` writes.
EXPORT_FORMATS = ("lut", "onnx")
#: Share of test colours on which an ONNX export must name as the model does.
ONNX_AGREEMENT = 0.99


def _sklearn_model(namer: ColourNamer):
    """The plain scikit-learn estimator inside the namer's learner, and how its labels map.

    Returns ``(estimator, classes)`` with ``classes[i]`` the name of the estimator's label
    ``i``; raises for learners whose probabilities are colourgym's own maths.
    """
    from colourgym.learners._base import WrappedClassifier
    from colourgym.learners._knn import PaperKNN

    if namer.pipeline.sun_feature:
        raise ColourGymError(
            f"the model's pipeline {namer.pipeline.name!r} sees the sun's position through "
            "sun_columns, which ONNX export does not build into the graph; name frames with "
            "ColourNamer (sun=) or the ROS node"
        )
    if namer.pipeline.space != "rgb":
        other = (
            "pre-train it in sRGB (--features grey-world+light) for ONNX, or name frames with "
            "ColourNamer"
            if namer.pipeline.light_feature
            else "--format lut works for every pipeline"
        )
        raise ColourGymError(
            f"the model's learner sees {namer.pipeline.space}, a colour space ONNX export does "
            f"not build into the graph; {other}"
        )
    est = namer.estimator
    if isinstance(est, PaperKNN):
        return est.knn_, [str(c) for c in est.knn_.classes_]
    own = isinstance(est, WrappedClassifier) and (
        type(est)._proba is WrappedClassifier._proba or type(est).proba_is_estimators
    )
    if own:
        if est.estimator_ is None:
            raise ColourGymError("the model knows one name only; there is nothing to export")
        inner = _plain(est.estimator_)
        return inner, [str(est.classes_[int(i)]) for i in est.estimator_.classes_]
    raise ColourGymError(
        f"learner {namer.model.learner!r} computes its probabilities with colourgym's own "
        f"maths, which ONNX cannot express; ONNX export works for {', '.join(onnx_learners())}; "
        "--format lut works for every learner"
    )


def _plain(est):
    """A fitted estimator as scikit-learn's own classes, which skl2onnx knows by exact type.

    colourgym's learners fit some scikit-learn estimators through subclasses that only fit
    faster (the same fitted attributes); the copy is of the scikit-learn class they extend,
    with those attributes. A ``Pipeline``'s steps are copied in turn.
    """
    from sklearn.base import BaseEstimator
    from sklearn.pipeline import Pipeline

    if isinstance(est, Pipeline):
        return Pipeline([(name, _plain(step)) for name, step in est.steps])
    base = next(
        c for c in type(est).__mro__
        if c.__module__.startswith("sklearn.") and issubclass(c, BaseEstimator)
    )  # fmt: skip
    if base is type(est):
        return est
    plain = base.__new__(base)
    plain.__dict__.update(est.__dict__)
    return plain


def onnx_learners() -> list[str]:
    """Learners whose fitted models convert to ONNX."""
    return ["paper-knn", "knn", "logreg", "rf", "mlp"]


def export_lut(namer: ColourNamer, out: str | Path, *, cells: int = 256) -> dict[str, Any]:
    """Write the namer's lookup table (``cells`` per channel) to ``out``."""
    from colourgym.deploy._lut import LookupTable

    if cells not in LUT_SIZES:
        raise ColourGymError(
            f"--cells must be one of {', '.join(map(str, LUT_SIZES))}, not {cells!r}"
        )
    _check_out(out)
    if namer.pipeline.contextual:
        onnx = (
            "export --format onnx (its graph takes the light's colour beside the colour's) or "
            if not namer.pipeline.sun_feature
            else ""
        )
        raise ColourGymError(
            f"--format lut: the model's pipeline {namer.pipeline.name!r} names a colour by "
            f"{namer.sees} as well, so no one table holds it; {onnx}name frames with "
            "ColourNamer or the ROS node, which fill a table for each frame as it comes"
        )
    lut = namer.lut if cells == namer.lut_cells else LookupTable.from_estimator(
        namer.estimator, namer.names, cells=cells, samples=namer.model.X,
        meta={"model": namer.info()},
    )  # fmt: skip
    lut.save(out)
    return {"format": "lut", "cells": cells, "path": str(out), "bytes": Path(out).stat().st_size}


def export_onnx(namer: ColourNamer, out: str | Path, *, check_n: int = 20_000, seed: int = 0):
    """Write the namer's learner as ONNX and check it with onnxruntime against the model.

    The graph takes ``input``, float32 ``(n, 3)`` mean sRGB 0-255 (with the frame's light
    divided out first for a model whose pipeline does: :meth:`ColourNamer.correct`; the
    metadata's ``colourgym_model`` records the pipeline; ``(n, 6)`` with the light's colour
    beside each for a model that sees the light: :meth:`ColourNamer.inputs`), and gives ``label``
    (the name, for ``paper-knn``; for the others an int64 index into the list of names in
    the graph's metadata under ``colourgym_names``) and ``probabilities`` (float32,
    ``(n, classes)``, columns in that list's order). It is checked on
    ``check_n`` colours (the probe grid, the model's samples and uniform random colours):
    an export that names fewer than :data:`ONNX_AGREEMENT` of them as the model does is not
    written.

    Returns
    -------
    dict
        The path, the agreement and the number of colours checked.
    """
    skl2onnx = require("skl2onnx", "skl2onnx")
    ort = require("onnxruntime", "onnxruntime")
    from skl2onnx.common.data_types import FloatTensorType

    from colourgym.deploy._model import probe_inputs

    _check_out(out)
    est, classes = _sklearn_model(namer)
    options = {id(est): {"zipmap": False}} if hasattr(est, "predict_proba") else None
    width = namer.pipeline.n_inputs
    try:
        onx = skl2onnx.convert_sklearn(
            est, initial_types=[("input", FloatTensorType([None, width]))], options=options,
            target_opset=17,
        )  # fmt: skip
    except Exception as exc:  # skl2onnx raises many kinds for unsupported models
        raise ColourGymError(f"skl2onnx cannot convert this {type(est).__name__}: {exc}") from None
    meta = onx.metadata_props.add()
    meta.key, meta.value = "colourgym_names", json.dumps(classes)
    meta = onx.metadata_props.add()
    meta.key, meta.value = "colourgym_model", json.dumps(namer.info(), default=str)
    blob = onx.SerializeToString()
    rng = np.random.default_rng(seed)
    uniform = rng.uniform(0, 255, (check_n, 3))
    if width == 6:  # random colours under the lights of the model's own samples
        lights = namer.model.X[rng.integers(0, len(namer.model), check_n), 3:]
        uniform = np.hstack([uniform, lights])
    X = np.vstack([probe_inputs(namer.pipeline), namer.model.X, uniform])[:check_n]
    X32 = X.astype(np.float32)
    session = ort.InferenceSession(blob, providers=["CPUExecutionProvider"])
    outputs = session.run(None, {session.get_inputs()[0].name: X32})
    raw = np.asarray(outputs[0])
    named = [str(v) for v in raw] if raw.dtype.kind not in "iu" else [classes[int(i)] for i in raw]
    got = np.array([namer.names.index(v) for v in named])
    want = namer.predict(X32.astype(np.float64))
    agreement = float(np.mean(got == want))
    if agreement < ONNX_AGREEMENT:
        raise ColourGymError(
            f"the ONNX graph names only {agreement:.1%} of {len(X)} test colours as the model "
            f"does (at least {ONNX_AGREEMENT:.0%} needed); it was not written"
        )
    Path(out).write_bytes(blob)
    return {"format": "onnx", "path": str(out), "agreement": agreement, "checked": len(X),
            "bytes": len(blob)}  # fmt: skip


def _check_out(out: str | Path) -> None:
    out = Path(out)
    if out.is_dir():
        raise ColourGymError(f"--out {out} is a folder; give a file name")
    if not out.parent.is_dir():
        raise ColourGymError(f"cannot write {out}: folder {out.parent} does not exist")
