"""Scoring a model file on simulated people under chosen light, or on a team's own samples."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.deploy._namer import ColourNamer
from colourgym.envs._objects import ObsMode
from colourgym.utils._errors import ColourGymError
from colourgym.utils._figure import subplots


def score(
    names: Sequence[str], truth: Sequence[str] | np.ndarray, predicted: Sequence[str] | np.ndarray
) -> dict[str, Any]:
    """Accuracy, balanced accuracy and the confusion matrix (rows: truth) over ``names``."""
    from sklearn.metrics import balanced_accuracy_score, confusion_matrix

    truth, predicted = np.asarray(truth, dtype=str), np.asarray(predicted, dtype=str)
    import warnings

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", module=r"sklearn\.")
        balanced = balanced_accuracy_score(truth, predicted)
    return {
        "n": len(truth),
        "accuracy": float(np.mean(truth == predicted)),
        "balanced_accuracy": float(balanced),
        "confusion": confusion_matrix(truth, predicted, labels=list(names)).tolist(),
    }


def evaluate(
    namer: ColourNamer,
    *,
    scenarios: Sequence[str] | None = None,
    regimes: Sequence[str] | None = None,
    data=None,
    oracle: str = "person",
    oracle_options: Mapping[str, Any] | None = None,
    people: int = 1,
    n: int = 500,
    seed: int = 0,
    obs_mode: ObsMode = "features",
    scenario_options: Mapping[str, Mapping[str, Any]] | None = None,
) -> dict[str, Any]:
    """How the model names held-out objects: overall and per group (scenario x regime).

    Give ``scenarios`` (and ``regimes``): ``n`` new simulated objects, shared over the
    cells, scored against the person's slip-free names (the bench's accuracy). Their streams
    are spawned with a key of their own, so even the model's own pre-training seed never
    shows the same objects. Or give ``data`` (:func:`colourgym.deploy.read_samples`): real
    samples scored against their labels, normalised through the model's vocabulary; a
    model that sees the sun's position (``+sun``) names each under its own sun
    (:attr:`~colourgym.deploy.Samples.sun`), and data without one are refused.

    Returns
    -------
    dict
        ``n``, ``accuracy``, ``balanced_accuracy``, ``confusion`` (rows: the person's names,
        columns: the model's, in ``names`` order), ``names`` and ``groups``: the same scores
        for each scenario x regime (or data source).
    """
    from colourgym.deploy._pretrain import (
        EVALUATE_STREAM,
        check_cells,
        check_sun_cells,
        make_crowd,
        simulate,
    )

    if (data is None) == (scenarios is None):
        raise ColourGymError("evaluate on simulated objects (--scenario) or on --data, one of them")
    voc = namer.model.vocabulary
    if data is None:
        if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 1_000_000:
            raise ColourGymError(f"n must be an integer within 1-1000000, got {n!r}")
        assert scenarios is not None  # one of data and scenarios, checked above
        cells = check_cells(scenarios, regimes)
        check_sun_cells(namer.pipeline, cells)
        crowd = make_crowd(oracle, oracle_options or {}, people, voc)
        sim = simulate(cells, crowd, n, seed, stream=EVALUATE_STREAM, obs_mode=obs_mode,
                       scenario_options=scenario_options, oracle=oracle,
                       pipeline=namer.pipeline)  # fmt: skip
        X, truth, group, groups = sim.X, sim.names, sim.group, sim.groups
    else:
        X = data.model_inputs(namer.pipeline)  # each sample's sun after it for a +sun model
        group, groups = data.group, data.groups
        truth = np.array([voc.normalise(str(t)) for t in data.labels])
    predicted = np.asarray(namer.names)[namer.predict(X)]
    out = {"names": list(namer.names), **score(namer.names, truth, predicted), "groups": []}
    for gi, g in enumerate(groups):
        sel = group == gi
        if sel.any():
            s = score(namer.names, truth[sel], predicted[sel])
            out["groups"].append({**g, **{k: v for k, v in s.items() if k != "confusion"}})
    return out


def format_evaluation(result: Mapping[str, Any]) -> str:
    """:func:`evaluate`'s result as text: the per-group table and the confusion matrix."""
    keys = [k for k in ("scenario", "regime", "source") if any(k in g for g in result["groups"])]
    head = [*keys, "n", "accuracy", "balanced accuracy"]

    def scores(r):
        return [str(r["n"]), f"{r['accuracy']:.3f}", f"{r['balanced_accuracy']:.3f}"]

    rows = [[str(g.get(k, "")) for k in keys] + scores(g) for g in result["groups"]]
    rows.append(["all"] + [""] * (len(keys) - 1) + scores(result))
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(head)]
    line = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True))  # noqa: E731
    lines = [line(head), line(["-" * w for w in widths]), *(line(r) for r in rows), ""]
    names = result["names"]
    w = max(6, *(len(n) for n in names))
    lines.append("confusion (rows: the person's names; columns: the model's)")
    lines.append(" " * w + "  " + " ".join(n[:6].rjust(6) for n in names))
    for name, row in zip(names, result["confusion"], strict=True):
        lines.append(name.ljust(w) + "  " + " ".join(str(v).rjust(6) for v in row))
    return "\n".join(lines)


def plot_confusion(result: Mapping[str, Any], path: str | Path, *, title: str = "") -> Path:
    """The confusion matrix as a PNG (scikit-learn's ``ConfusionMatrixDisplay``)."""
    from sklearn.metrics import ConfusionMatrixDisplay

    names = result["names"]
    fig, ax = subplots(figsize=(1.0 + 0.62 * len(names), 0.8 + 0.55 * len(names)),
                       layout="constrained")  # fmt: skip
    ConfusionMatrixDisplay(np.asarray(result["confusion"]), display_labels=names).plot(
        ax=ax, colorbar=False, cmap="Blues", xticks_rotation=45
    )
    ax.set_xlabel("the model's name")
    ax.set_ylabel("the person's name")
    ax.set_title(
        title or f"accuracy {result['accuracy']:.1%}, balanced {result['balanced_accuracy']:.1%}"
        f" ({result['n']} objects)", fontsize=10,
    )  # fmt: skip
    fig.savefig(path, dpi=110)
    return Path(path)
