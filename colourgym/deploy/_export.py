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
#: Colour spaces an ONNX graph computes from sRGB itself (:func:`_features_graph`).
ONNX_SPACES = ("rgb", "lab")
#: The ONNX operator set the graphs use.
ONNX_OPSET = 17


def _sklearn_model(namer: ColourNamer):
    """The plain scikit-learn estimator inside the namer's learner, and how its labels map.

    Returns ``(estimator, classes)`` with ``classes[i]`` the name of the estimator's label
    ``i``; raises for learners whose probabilities are colourgym's own maths.
    """
    from sklearn.pipeline import Pipeline

    from colourgym.learners._base import WrappedClassifier
    from colourgym.learners._knn import PaperKNNClassifier

    if namer.pipeline.space not in ONNX_SPACES:
        other = (
            "pre-train it in sRGB or CIELAB (--features grey-world+light) for ONNX, or name "
            "frames with ColourNamer"
            if namer.pipeline.contextual
            else "--format lut works for every pipeline"
        )
        raise ColourGymError(
            f"the model's learner sees {namer.pipeline.space}, a colour space ONNX export does "
            f"not build into the graph (it builds {' and '.join(ONNX_SPACES)}); {other}"
        )
    est = namer.estimator
    if isinstance(est, Pipeline):  # the colour space before it is built into the graph
        est = est.steps[-1][1]
    if isinstance(est, PaperKNNClassifier):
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


def _features_graph(pipeline, learner_graph):
    """An ONNX model from the pipeline's inputs (``input``) to its learner's features.

    Its operator sets and IR version are those of ``learner_graph``, the graph it goes before.

    What :meth:`FeaturePipeline.input_transformer` computes, in float32 operators: each
    sRGB colour (the colour, and the light's with ``light_feature``) to CIELAB (D65) as
    colour-science's ``XYZ_to_Lab(sRGB_to_XYZ(rgb / 255))`` does, or as it is; the sun's
    elevation and azimuth (the last two columns, with ``sun_feature``) to
    :func:`~colourgym.learners.sun_columns`. ``None`` where the learner takes the inputs as
    they are.
    """
    if pipeline.input_transformer() is None:
        return None
    import colour
    from onnx import TensorProto, helper, numpy_helper

    from colourgym.learners._pipeline import SUN_UNITS_DEG

    nodes, inits = [], []

    def const(name, value):
        inits.append(numpy_helper.from_array(np.asarray(value, dtype=np.float32), name))
        return name

    def node(op, inputs, name, **attrs):
        nodes.append(helper.make_node(op, inputs, [name], **attrs))
        return name

    def columns(start, stop, tag):  # columns start:stop of the input (a Slice on axis 1)
        for what, value in (("start", start), ("stop", stop), ("axis", 1)):
            inits.append(numpy_helper.from_array(np.array([value], dtype=np.int64),
                                                 f"{tag}_{what}"))  # fmt: skip
        return node("Slice", ["input", f"{tag}_start", f"{tag}_stop", f"{tag}_axis"],
                    f"{tag}_cols")  # fmt: skip

    if pipeline.space == "lab":  # the constants of the sRGB decoding and of CIELAB
        matrix = colour.RGB_COLOURSPACES["sRGB"].matrix_RGB_to_XYZ
        white = colour.xy_to_XYZ(
            colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
        )
        const("to_xyz", matrix.T / white)  # XYZ over the white, at once
        const("scale", 1 / 255.0)
        const("knee", 0.04045)
        const("linear_slope", 1 / 12.92)
        const("offset", 0.055)
        const("gain", 1 / 1.055)
        const("gamma", 2.4)
        const("epsilon", (24 / 116) ** 3)
        const("third", 1 / 3)
        const("f_slope", 841 / 108)
        const("f_offset", 16 / 116)
        const("zero", 0.0)
        const("to_lab", [[0, 500, 0], [116, -500, 200], [0, 0, -200]])
        const("lab_offset", [-16, 0, 0])

    def lab(cols, tag):
        v = node("Mul", [cols, "scale"], f"{tag}_v")
        low = node("Mul", [v, "linear_slope"], f"{tag}_low")
        high = node("Pow", [node("Mul", [node("Add", [v, "offset"], f"{tag}_vo"), "gain"],
                                 f"{tag}_vg"), "gamma"], f"{tag}_high")  # fmt: skip
        lin = node("Where", [node("LessOrEqual", [v, "knee"], f"{tag}_dark"), low, high],
                   f"{tag}_lin")  # fmt: skip
        t = node("MatMul", [lin, "to_xyz"], f"{tag}_t")
        # The cube root of the bright part only (Pow is nan below 0, where it is not taken).
        root = node("Pow", [node("Max", [t, "zero"], f"{tag}_tpos"), "third"], f"{tag}_root")
        line = node("Add", [node("Mul", [t, "f_slope"], f"{tag}_ts"), "f_offset"],
                    f"{tag}_line")  # fmt: skip
        f = node("Where", [node("Greater", [t, "epsilon"], f"{tag}_bright"), root, line],
                 f"{tag}_f")  # fmt: skip
        return node("Add", [node("MatMul", [f, "to_lab"], f"{tag}_m"), "lab_offset"],
                    f"{tag}_lab")  # fmt: skip

    def colour_part(start, tag):
        cols = columns(start, start + 3, tag)
        return lab(cols, tag) if pipeline.space == "lab" else cols

    parts = [colour_part(0, "colour")]
    if pipeline.light_feature:
        parts.append(colour_part(3, "light"))
    if pipeline.sun_feature:
        at = pipeline.n_inputs - 2
        el_unit, az_unit = SUN_UNITS_DEG
        const("per_el_unit", 1 / el_unit)
        const("radians", np.pi / 180)
        const("radius", 180.0 / (np.pi * az_unit))
        elevation = node("Mul", [columns(at, at + 1, "el"),
                                 "per_el_unit"], "el_units")  # fmt: skip
        azimuth = node("Mul", [columns(at + 1, at + 2, "az"),
                               "radians"], "az_rad")  # fmt: skip
        parts += [
            elevation,
            node("Mul", [node("Cos", [azimuth], "az_cos"), "radius"], "az_x"),
            node("Mul", [node("Sin", [azimuth], "az_sin"), "radius"], "az_y"),
        ]
    node("Concat", parts, "features", axis=1)
    graph = helper.make_graph(
        nodes, "colourgym_features",
        [helper.make_tensor_value_info("input", TensorProto.FLOAT, [None, pipeline.n_inputs])],
        [helper.make_tensor_value_info("features", TensorProto.FLOAT, [None, None])],
        initializer=inits,
    )  # fmt: skip
    # The learner's graph's operator sets and IR version, so that the two merge.
    return helper.make_model(graph, opset_imports=list(learner_graph.opset_import),
                             ir_version=learner_graph.ir_version)  # fmt: skip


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


def export_lut(
    namer: ColourNamer, out: str | Path, *, cells: int | None = None, elevation=None,
    step=None, progress=None, check_n: int = 20_000, seed: int = 0,
) -> dict[str, Any]:  # fmt: skip
    """Write the namer's lookup table to ``out``: ``cells`` per channel (256 by default).

    For a model that sees the sun's position (and not the frame's light), a
    :class:`~colourgym.deploy._lut.SunLookupTable`: a table of ``cells`` per channel (32 by
    default) for each sun of the grid of ``elevation`` (a range, degrees) and ``step``
    (of elevation and azimuth), by default :data:`~colourgym.deploy._lut.SUN_ELEVATION_DEG`
    and :data:`~colourgym.deploy._lut.SUN_STEP_DEG`; ``progress(done, total)`` is called
    after each sun. The table is then checked on ``check_n`` random 8-bit colours under as
    many random suns within the grid's elevations (all round): the share the table names as
    the model does is returned and recorded in the file (``agreement``).
    """
    from colourgym.deploy._lut import (
        SUN_ELEVATION_DEG,
        SUN_LUT_CELLS,
        SUN_LUT_SIZES,
        SUN_STEP_DEG,
        LookupTable,
        SunLookupTable,
    )

    p = namer.pipeline
    sun_table = p.sun_feature and not p.light_feature
    sizes = SUN_LUT_SIZES if sun_table else LUT_SIZES
    cells = (SUN_LUT_CELLS if sun_table else 256) if cells is None else cells
    if cells not in sizes:
        raise ColourGymError(
            f"--cells must be one of {', '.join(map(str, sizes))}"
            + (" for a sun table" if sun_table else "") + f", not {cells!r}"
        )  # fmt: skip
    if not sun_table and (elevation is not None or step is not None):
        raise ColourGymError(
            f"--sun-elevation and --sun-step are for a model that sees the sun's position; "
            f"the model's pipeline {p.name!r} does not"
        )
    _check_out(out)
    if p.contextual and not sun_table:
        raise ColourGymError(
            f"--format lut: the model's pipeline {p.name!r} names a colour by "
            f"{namer.sees} as well, so no one table holds it; export --format onnx (its graph "
            f"takes {namer.sees} beside the colour) or name frames with ColourNamer or the "
            "ROS node, which fill a table for each frame as it comes"
        )
    if sun_table:
        elevation = SUN_ELEVATION_DEG if elevation is None else elevation
        table = SunLookupTable.from_estimator(
            namer.estimator, namer.names, cells=cells, elevation=elevation,
            step=SUN_STEP_DEG if step is None else step, meta={"model": namer.info()},
            progress=progress,
        )  # fmt: skip
        rng = np.random.default_rng(seed)
        colours = rng.integers(0, 256, (check_n, 3)).astype(np.uint8)
        lo, hi = float(table.elevation[0]), float(table.elevation[-1])
        suns = np.column_stack([rng.uniform(lo, hi, check_n), rng.uniform(-180, 180, check_n)])
        want = namer.predict(np.hstack([colours, suns]).astype(np.float64))
        got = table.lookup_each(colours, suns)[0]
        agreement = float(np.mean(got == want))
        table.meta["agreement"] = {
            "share": agreement, "pairs": int(check_n), "seed": int(seed),
            "of": "random 8-bit colours under random suns within the grid's elevations, "
                  "against the model's predict",
        }  # fmt: skip
        table.save(out)
        return {"format": "lut", "kind": "sun", "cells": cells, "path": str(out),
                "bytes": Path(out).stat().st_size, "suns": table.labels.shape[:2],
                "grid": table.describe(), "agreement": agreement,
                "checked": int(check_n)}  # fmt: skip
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
    metadata's ``colourgym_model`` records the pipeline), then the light's colour (``(n, 6)``)
    for a model that sees the light and the sun's elevation and azimuth in degrees (two
    columns more) for one that sees the sun: :meth:`ColourNamer.inputs`. It puts them in
    the learner's colour space (sRGB or CIELAB) and the sun's columns itself
    (:func:`_features_graph`), and gives ``label``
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
    space = namer.pipeline.input_transformer()
    features = width if space is None else space.fit_transform(namer.model.X[:1]).shape[1]
    try:
        onx = skl2onnx.convert_sklearn(
            est, initial_types=[("input", FloatTensorType([None, features]))], options=options,
            target_opset=ONNX_OPSET,
        )  # fmt: skip
    except Exception as exc:  # skl2onnx raises many kinds for unsupported models
        raise ColourGymError(f"skl2onnx cannot convert this {type(est).__name__}: {exc}") from None
    pre = _features_graph(namer.pipeline, onx)
    if pre is not None:  # the colour space and the sun's columns, then the learner
        from onnx import compose

        onx = compose.merge_models(
            pre, compose.add_prefix(onx, "learner_"), io_map=[("features", "learner_input")]
        )  # fmt: skip
    meta = onx.metadata_props.add()
    meta.key, meta.value = "colourgym_names", json.dumps(classes)
    meta = onx.metadata_props.add()
    meta.key, meta.value = "colourgym_model", json.dumps(namer.info(), default=str)
    blob = onx.SerializeToString()
    rng = np.random.default_rng(seed)
    uniform = rng.uniform(0, 255, (check_n, 3))
    if width > 3:  # random colours under the lights and suns of the model's own samples
        context = namer.model.X[rng.integers(0, len(namer.model), check_n), 3:]
        uniform = np.hstack([uniform, context])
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
