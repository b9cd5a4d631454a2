"""A Markdown report of a results table: the summary, learning curves and the paper's figures.

:func:`write_report` turns a results folder (``curves.csv`` and ``manifest.json``, as
``colourgym bench --out`` writes them) or a list of rows into ``report.md`` with PNG figures:

- the pooled summary, each learner x strategy over every group (:mod:`colourgym.bench._pooled`),
  also written as ``report-pooled.json``, ``.csv`` and ``report-pooled-curves.png``;
- the summary tables by group (:func:`colourgym.bench._metrics.summarise`);
- learning curves, mean over seeds and the 95 % t-interval of the mean, one panel per
  scenario x regime x oracle (:mod:`colourgym.bench._figures`);
- a grid of the questions needed to reach 90 %, with the share of runs that got there;

and, from the arrays of one representative run (:class:`ReportData`, built by
:func:`report_data` from the public scene, oracle and bench API, or given by the caller):

- the confusion matrix in the layout of the seed paper's Table I;
- the training data in RGB space, coloured by the person's names (the paper's Fig. 3);
- decision regions of k-NN with K = 1 and K = 20 and of the class spheres on slices through
  RGB space (the paper's Figs. 1 and 2, and its Sec. III-E).

Figures are written with matplotlib's Agg backend and no software tag, so the same inputs give
the same bytes.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np

from colourgym.bench._metrics import (
    CURVE_METRICS,
    GROUP_COLUMNS,
    RUN_METRICS,
    _number,
    confusion_matrix,
    summarise,
)
from colourgym.bench._pooled import pooled_markdown, pooled_summary, write_pooled
from colourgym.utils._errors import ColourGymError
from colourgym.utils._figure import figure, subplots
from colourgym.utils._progress import Progress

if TYPE_CHECKING:  # the envs stage is imported when first used
    from colourgym.envs._objects import ObsMode
    from colourgym.oracle._person import SimulatedPerson

#: The seed paper's class order (its Table I).
PAPER_ORDER = ("grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow")
_INT_COLUMNS = ("seed", "n_answers")
_PNG = {"Software": None}


# --- reading results ---------------------------------------------------------------------


def load_results(results_dir: str | Path) -> tuple[list[dict], dict]:
    """Rows of ``results_dir/curves.csv`` (numbers parsed) and ``manifest.json`` (or ``{}``).

    A folder kept compressed, with ``curves.csv.gz`` in place of ``curves.csv`` (as the
    recorded runs under ``benchmarks/results/`` are), is read the same way.
    """
    import gzip

    results_dir = Path(results_dir)
    path = results_dir / "curves.csv"
    packed = results_dir / "curves.csv.gz"
    if not path.is_file() and packed.is_file():
        path = packed
    if not path.is_file():
        raise ColourGymError(f"no results table {str(path)!r} (run `colourgym bench --out DIR`)")
    numeric = set(CURVE_METRICS) | set(RUN_METRICS)
    rows = []
    try:
        opened = (gzip.open(path, "rt", newline="", encoding="utf-8") if path == packed
                  else path.open(newline="", encoding="utf-8"))  # fmt: skip
        with opened as f:
            if "\x00" in f.read():
                raise ColourGymError(f"{path} holds NUL bytes; the table is damaged")
            f.seek(0)
            reader = csv.DictReader(f)
            missing = [c for c in ("learner", "strategy", "seed", "n_answers", "accuracy")
                       if c not in (reader.fieldnames or ())]  # fmt: skip
            if missing:
                raise ColourGymError(
                    f"{path} is not a results table: no column {', '.join(missing)}"
                )
            for line, raw in enumerate(reader, start=2):
                if None in raw or None in raw.values():
                    raise ColourGymError(
                        f"{path} line {line}: {len(reader.fieldnames or ())} columns expected; the "
                        "table is damaged"
                    )
                row: dict = {}
                for k, v in raw.items():
                    try:
                        if k in _INT_COLUMNS:
                            row[k] = int(float(v))
                        elif k in numeric:
                            row[k] = float(v) if v != "" else float("nan")
                        else:
                            row[k] = v
                    except (ValueError, OverflowError):
                        raise ColourGymError(
                            f"{path} line {line}: {k} {v!r} is not a number; the table is damaged"
                        ) from None
                rows.append(row)
    except UnicodeDecodeError:
        raise ColourGymError(f"{path} is not UTF-8 text; the table is damaged") from None
    except csv.Error as exc:
        raise ColourGymError(f"{path} is not a CSV table ({exc})") from None
    except OSError as exc:
        raise ColourGymError(f"cannot read {str(path)!r}: {exc.strerror or exc}") from None
    if not rows:
        raise ColourGymError(f"{path} has no rows")
    man = results_dir / "manifest.json"
    if not man.exists():
        return rows, {}
    try:
        meta = json.loads(man.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        why = getattr(exc, "strerror", None) or type(exc).__name__
        raise ColourGymError(f"{man} is damaged ({why}); remove it or rerun the bench") from None
    if not isinstance(meta, dict):
        raise ColourGymError(f"{man} is not a manifest (a JSON object); remove it or rerun")
    return rows, meta


# --- the representative run's arrays -----------------------------------------------------


@dataclass(frozen=True, eq=False)
class ReportData:
    """Arrays of one run for the data figures.

    Attributes
    ----------
    X_train, y_train
        Features (mean RGB, 0-255) of the objects the person named, and their answers.
    X_test, y_test
        Held-out objects and the person's slip-free names for them.
    description
        Where they come from, for captions.
    """

    X_train: np.ndarray
    y_train: np.ndarray
    X_test: np.ndarray
    y_test: np.ndarray
    description: str = ""

    @property
    def classes(self) -> list[str]:
        """Names in the data, in the paper's order first, then alphabetically."""
        names = {str(v) for v in (*self.y_train, *self.y_test)}
        return [c for c in PAPER_ORDER if c in names] + sorted(names - set(PAPER_ORDER))


def report_data(
    scenario: str = "webcam",
    *,
    scenario_options: dict | None = None,
    oracle: str = "person",
    oracle_options: dict | None = None,
    obs_mode: ObsMode = "features",
    n_train: int = 300,
    n_test: int = 200,
    seed: int = 0,
) -> ReportData:
    """Objects of one seeded run of ``scenario``: the pool with answers, a held-out set."""
    from colourgym.bench._dataset import make_dataset
    from colourgym.envs._objects import ObjectSource
    from colourgym.oracle._registry import make_oracle
    from colourgym.scene._scenarios import make_scenario
    from colourgym.utils._seeding import spawn_streams

    source = ObjectSource(make_scenario(scenario, **(scenario_options or {})), obs_mode)
    try:
        ds = make_dataset(
            source, cast("SimulatedPerson", make_oracle(oracle, **(oracle_options or {}))),
            spawn_streams(seed),
            n_pool=n_train, n_test=n_test,
        )  # fmt: skip
    finally:
        source.close()
    opts = ", ".join(f"{k}={v}" for k, v in (scenario_options or {}).items())
    where = f"{scenario}{f' ({opts})' if opts else ''}"
    return ReportData(
        ds.X_pool, ds.answers_pool, ds.X_test, ds.y_test,
        f"{where}, seed {seed}, {obs_mode} mode: {n_train} objects named by the {oracle} "
        f"oracle, {n_test} held out",
    )  # fmt: skip


def report_data_from_manifest(manifest: dict, *, seed: int = 0) -> ReportData | None:
    """:func:`report_data` for the first cell of the suite a results manifest records.

    The suite is rebuilt from the manifest (single-scenario suites of older files are read as
    one-cell grids); the data come from its first scenario and regime and its first oracle.
    ``None`` if the manifest has no suite that can be rebuilt.
    """
    from colourgym.bench._suites import _build

    table = manifest.get("suite") if isinstance(manifest, dict) else None
    if not isinstance(table, dict):
        return None
    try:
        suite = _build(dict(table), " in the manifest")
    except ColourGymError:
        return None
    cell = suite.cells()[0]
    oracle = suite.oracles[0]
    return report_data(
        cell.scenario,
        scenario_options=suite.scenario_for(cell.scenario, cell.regime),
        oracle=oracle,
        oracle_options=suite.oracle_options.get(oracle, {}),
        obs_mode=suite.obs_mode,
        n_train=suite.n_pool,
        n_test=suite.n_test,
        seed=seed,
    )


# --- formatting --------------------------------------------------------------------------


def _fmt(value, spec: str = ".3f") -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    return format(value, spec)


def _with_ci(rec: dict, name: str, spec: str = ".3f") -> str:
    if rec.get(name) is None:
        return "n/a"
    lo, hi = rec.get(f"{name}_lo"), rec.get(f"{name}_hi")
    if lo is None or hi is None or lo == hi:
        return _fmt(rec[name], spec)
    return f"{_fmt(rec[name], spec)} [{_fmt(lo, spec)}, {_fmt(hi, spec)}]"


def _reach(rec: dict, name: str) -> str:
    share = rec.get(f"reached_{name}")
    if share is None:
        return "n/a"
    k = round(share * rec["runs"])
    med = rec.get(f"answers_to_{name}")
    return f"{_fmt(med, 'g') if med is not None else '-'} ({k}/{rec['runs']})"


def _varying(summary: list[dict], columns: Sequence[str]) -> list[str]:
    return [c for c in columns if len({rec.get(c) for rec in summary}) > 1]


def _label(rec: dict, columns: Sequence[str]) -> list[str]:
    return [str(rec.get(c)) for c in columns]


def _table(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def summary_markdown(summary: list[dict], targets: Sequence[float] = (0.8, 0.9, 0.95)) -> str:
    """The summary as two Markdown tables: accuracy, and the questions it takes."""
    if not summary:
        return "_no runs_"
    keys = [c for c in GROUP_COLUMNS if c in _varying(summary, GROUP_COLUMNS)] or ["strategy"]
    budgets = sorted({rec["budget"] for rec in summary})
    cps = sorted(
        {int(k[len("accuracy_at_") :]) for rec in summary for k in rec
         if k.startswith("accuracy_at_") and k[len("accuracy_at_") :].isdigit()}
    )  # fmt: skip
    head = [*keys, "runs", *[f"acc@{c}" for c in cps], "AUC", "AUC (answers)", "ceiling",
            "deficiency", "AUC - random"]  # fmt: skip
    rows = [
        [*_label(rec, keys), str(rec["runs"]),
         *[_with_ci(rec, f"accuracy_at_{c}") for c in cps],
         _with_ci(rec, "auc"), _with_ci(rec, "auc_answers"), _with_ci(rec, "ceiling"),
         _with_ci(rec, "deficiency", ".2f"), _with_ci(rec, "auc_vs_random")]
        for rec in summary
    ]  # fmt: skip
    frac = summary[0].get("ceiling_fraction", 0.95)
    pcs = [f"{100 * t:g}".replace(".", "_") for t in targets]
    head2 = [*keys, f"to {100 * frac:g} % of ceiling",
             *[f"to {p.replace('_', '.')} %" for p in pcs], "classes found",
             "person agreement", "person time, s", "time to ceiling, s"]  # fmt: skip
    rows2 = [
        [*_label(rec, keys), _reach(rec, "ceiling"), *[_reach(rec, p) for p in pcs],
         _with_ci(rec, "classes_discovered", ".1f"), _with_ci(rec, "person_agreement"),
         _with_ci(rec, "person_seconds", ".0f"), _fmt(rec.get("person_seconds_to_ceiling"), ".0f")]
        for rec in summary
    ]  # fmt: skip
    constant = [
        f"{c} `{summary[0].get(c)}`"
        for c in GROUP_COLUMNS
        if c not in keys and summary[0].get(c) is not None
    ]
    lines = []
    if constant:
        budget = ", ".join(map(str, budgets))
        lines.append("All runs: " + ", ".join(constant) + f"; budget {budget}.")
        lines.append("")
    lines += [
        "Accuracy on held-out objects against the person's slip-free names (mean over runs, "
        "95 % bootstrap interval in brackets):",
        "",
        _table(head, rows),
        "",
        "Questions to reach a target: median over the runs that reached it within the budget "
        "(runs that did / runs):",
        "",
        _table(head2, rows2),
    ]
    absent = sorted({m for rec in summary for m in rec.get("absent", [])})
    if absent:
        lines += ["", f"Not in this results table (shown as n/a): {', '.join(absent)}."]
    return "\n".join(lines)


def confusion_markdown(cm: np.ndarray, classes: Sequence[str]) -> str:
    """A confusion matrix as a Markdown table in Table I's layout: rows actual, columns said."""
    head = ["", *classes]
    rows = [[f"**{c}**", *[str(int(v)) for v in row]] for c, row in zip(classes, cm, strict=True)]
    return _table(head, rows)


# --- figures -----------------------------------------------------------------------------


def class_colours(classes: Sequence[str]) -> dict[str, tuple]:
    """A display colour per class: the colour its name names where matplotlib knows it."""
    from matplotlib import colors

    fallback = [colors.to_rgb(c) for c in ("tab:cyan", "tab:pink", "tab:olive", "tab:gray")]
    out = {}
    for i, c in enumerate(classes):
        try:
            out[c] = colors.to_rgb("xkcd:" + c) if c != "white" else (0.97, 0.97, 0.97)
        except ValueError:
            out[c] = fallback[i % len(fallback)]
    return out


def plot_learning_curves(
    rows: Iterable[dict],
    path: str | Path,
    *,
    metric: str = "accuracy",
    target: float | None = 0.9,
    title: str | None = None,
) -> dict:
    """Mean learning curves with 95 % bands, a panel per scenario x regime x oracle.

    See :func:`colourgym.bench._figures.plot_faceted_curves`: one colour per learner, one line
    style per strategy, triangles for each learner's mean ceiling and a dotted line for the
    person's agreement with their own slip-free names, where the table has them.
    """
    from colourgym.bench._figures import plot_faceted_curves

    return plot_faceted_curves(rows, path, metric=metric, target=target, title=title)


def plot_answers_to_target(summary: list[dict], path: str | Path, *, target: float = 0.9):
    """Median questions to reach ``target``, a cell per learner x strategy and group.

    See :func:`colourgym.bench._figures.plot_answers_grid`; runs that never got there are
    censored at the budget and counted beside the median.
    """
    from colourgym.bench._figures import plot_answers_grid

    return plot_answers_grid(summary, path, target=target)


def plot_confusion(
    cm: np.ndarray, classes: Sequence[str], path: str | Path, *, title: str = ""
) -> None:
    """A confusion matrix as a heat map with its counts, rows actual (Table I's layout)."""
    fig, ax = subplots(figsize=(5.6, 5.0), dpi=100)
    ax.imshow(cm, cmap="Blues")
    for i in range(len(classes)):
        for j in range(len(classes)):
            if cm[i, j]:
                ax.text(j, i, str(int(cm[i, j])), ha="center", va="center", fontsize="small",
                        color="white" if cm[i, j] > cm.max() / 2 else "black")  # fmt: skip
    ax.set_xticks(range(len(classes)), classes, rotation=45, ha="right")
    ax.set_yticks(range(len(classes)), classes)
    ax.set_xlabel("the learner's name")
    ax.set_ylabel("the person's name")
    ax.set_title(title or "Confusion matrix (Table I layout)", fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, metadata=_PNG)


def plot_rgb_scatter(
    X: np.ndarray,
    y: np.ndarray,
    path: str | Path,
    *,
    classes: Sequence[str] | None = None,
    title: str = "",
) -> None:
    """Training data in RGB space, one colour per name (the paper's Fig. 3)."""
    X, y = np.asarray(X, dtype=float), np.asarray(y).astype(str)
    classes = list(classes) if classes is not None else sorted(set(y))
    colours = class_colours(classes)
    fig = figure(figsize=(6.0, 5.4), dpi=100)
    ax = fig.add_subplot(projection="3d")
    for c in classes:
        m = y == c
        if m.any():
            ax.scatter(X[m, 0], X[m, 1], X[m, 2], color=colours[c], edgecolors="black",
                       linewidths=0.2, s=14, label=f"{c} ({int(m.sum())})")  # fmt: skip
    ax.set_xlabel("R")
    ax.set_ylabel("G")
    ax.set_zlabel("B")
    for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setter(0, 255)
    ax.view_init(elev=20, azim=-60)
    ax.legend(loc="upper left", fontsize="x-small", ncol=2)
    ax.set_title(title or f"{len(y)} named objects in RGB space (as Fig. 3)", fontsize="medium")
    fig.tight_layout()
    fig.savefig(path, metadata=_PNG)


#: Axes of the slices: two opponent directions, orthogonal to the grey axis and each other.
_U = np.array([1.0, -1.0, 0.0]) / math.sqrt(2)
_V = np.array([1.0, 1.0, -2.0]) / math.sqrt(6)


class _Predicts(Protocol):
    """A fitted model, as the decision-region figure uses it: classes of points."""

    def predict(self, X: np.ndarray) -> Any: ...


def decision_models(X: np.ndarray, y: np.ndarray) -> dict[str, _Predicts]:
    """The models of the decision-region figure, fitted on ``(X, y)``.

    k-NN with K = 1 and K = 20 (the paper's Figs. 1 and 2) and the class spheres (its picture of
    the regions as a centre and a radius per class). K is capped at the number of samples.
    """
    from sklearn.neighbors import KNeighborsClassifier

    from colourgym.learners._spheres import SpheresClassifier

    y = np.asarray(y).astype(str)
    return {
        "K = 1 (as Fig. 1)": KNeighborsClassifier(n_neighbors=1).fit(X, y),
        "K = 20 (as Fig. 2)": KNeighborsClassifier(n_neighbors=min(20, len(y))).fit(X, y),
        "class spheres (Sec. III-E)": SpheresClassifier().fit(X, y),
    }


def plot_decision_regions(
    models: Mapping[str, _Predicts],
    X: np.ndarray,
    y: np.ndarray,
    path: str | Path,
    *,
    classes: Sequence[str] | None = None,
    brightness: Sequence[float] | None = None,
    resolution: int = 160,
) -> None:
    """Each model's predicted class over slices of RGB space (the paper's Figs. 1 and 2).

    A slice is the plane of constant brightness ``(R + G + B) / 3`` (default: the 30th and 70th
    percentiles of the data), drawn in two opponent axes, ``(R - G) / sqrt 2`` and
    ``(R + G - 2B) / sqrt 6``, so grey sits at the centre and hues go round it. Parts of a slice
    outside the RGB cube are blank. The data within 12 levels of a slice's brightness are
    drawn on it, coloured by their names.
    """
    X, y = np.asarray(X, dtype=float), np.asarray(y).astype(str)
    classes = list(classes) if classes is not None else sorted(set(y))
    colours = class_colours(classes)
    index = {c: i for i, c in enumerate(classes)}
    lum = X.mean(axis=1)
    levels = list(brightness) if brightness is not None else [
        float(v) for v in np.percentile(lum, [30, 70])
    ]  # fmt: skip
    span = 255 * math.sqrt(2 / 3)
    a = np.linspace(-span, span, resolution)
    uu, vv = np.meshgrid(a, a)
    rgb_table = np.array([colours[c] for c in classes])
    fig, axes = subplots(
        len(levels), len(models), figsize=(3.4 * len(models), 3.3 * len(levels)), dpi=100,
        squeeze=False,
    )  # fmt: skip
    for row, level in zip(axes, levels, strict=True):
        grey = np.full(3, level)
        pts = grey + uu.reshape(-1, 1) * _U + vv.reshape(-1, 1) * _V
        inside = np.all((pts >= 0) & (pts <= 255), axis=1)
        near = np.abs(lum - level) <= 12
        for ax, (title, model) in zip(row, models.items(), strict=True):
            img = np.ones((len(pts), 3))
            if inside.any():
                pred = np.asarray(model.predict(pts[inside])).astype(str)
                img[inside] = rgb_table[[index.get(p, 0) for p in pred]]
                img[inside] = 0.35 + 0.65 * img[inside]  # lighter, so the points show
            ax.imshow(img.reshape(resolution, resolution, 3), origin="lower",
                      extent=(-span, span, -span, span))  # fmt: skip
            if near.any():
                d = X[near] - X[near].mean(axis=1, keepdims=True)
                ax.scatter(d @ _U, d @ _V, c=[colours.get(v, (0, 0, 0)) for v in y[near]],
                           edgecolors="black", linewidths=0.3, s=10)  # fmt: skip
            if inside.any():  # zoom to the slice's cross-section of the cube
                pu, pv = uu.ravel()[inside], vv.ravel()[inside]
                pad = 0.05 * max(np.ptp(pu), np.ptp(pv), 1.0)
                ax.set_xlim(pu.min() - pad, pu.max() + pad)
                ax.set_ylim(pv.min() - pad, pv.max() + pad)
            ax.set_title(f"{title}\nbrightness {level:.0f}", fontsize="x-small")
            ax.set_xticks([])
            ax.set_yticks([])
    fig.supxlabel("(R - G) / sqrt 2", fontsize="small")
    fig.supylabel("(R + G - 2B) / sqrt 6", fontsize="small")
    fig.tight_layout()
    fig.savefig(path, metadata=_PNG)


# --- the report --------------------------------------------------------------------------

_DEFINITIONS = """\
- **accuracy**: share of held-out objects the learner names as the person would without slips
  (their noise-free names); **accuracy (answers)** scores against the person's answers, slips
  included.
- **AUC**: normalised area under the learning curve, the mean accuracy after 1, 2, ... budget
  answers (1 is perfect from the first answer).
- **ceiling**: the accuracy the same learner reaches with every pool object answered.
- **to X % of ceiling / to X %**: answers after which accuracy first reaches the target; runs
  that never do are censored at the budget, so the median is over the runs that got there and
  the share that did is given beside it.
- **deficiency**: Baram, El-Yaniv and Luz (2004): sum over t of (acc_random(budget) - acc(t))
  over sum of (acc_random(budget) - acc_random(t)), on mean curves over paired seeds; 1 is
  random, lower is better. **AUC - random** is the paired difference of AUCs.
- **person agreement**: share of the pool's answers equal to the person's own noise-free names,
  the bound no learner scored against those names can count on beating.
- **person time**: the person's cumulative response time over the budget."""


def write_report(
    results: str | Path | list[dict],
    out_dir: str | Path,
    *,
    manifest: dict | None = None,
    data: ReportData | None = None,
    title: str | None = None,
    targets: Sequence[float] = (0.8, 0.9, 0.95),
    ceiling_fraction: float = 0.95,
    n_boot: int = 2000,
    seed: int = 0,
) -> dict[str, Path]:
    """Write ``report.md`` and its PNG figures to ``out_dir``; return their paths.

    Parameters
    ----------
    results
        A results folder (``curves.csv``, optional ``manifest.json``) or the rows themselves.
    manifest
        The results' manifest, if ``results`` are rows (read from the folder otherwise).
    data
        Arrays of a representative run for the confusion matrix, RGB scatter and decision
        regions (see :func:`report_data`); without them those figures are left out.
    title
        Heading of the report.
    targets, ceiling_fraction, n_boot, seed
        As :func:`colourgym.bench._metrics.summarise`.
    """
    if isinstance(results, str | Path):
        rows, found = load_results(results)
        manifest = manifest if manifest is not None else found
    else:
        rows = list(results)
        if not rows:
            raise ColourGymError("no result rows to report")
    manifest = manifest or {}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with_answers = any(not np.isnan(_number(r.get("accuracy_answers"))) for r in rows)
    stages = 5 + with_answers + (data is not None)
    with Progress(stages, "report", "stage") as bar:
        summary = summarise(rows, targets=targets, ceiling_fraction=ceiling_fraction,
                            n_boot=n_boot, seed=seed)  # fmt: skip
        bar.update(1, "summary by group")
        paths = {"report": out / "report.md", "summary": out / "report-summary.json",
                 "curves": out / "learning-curves.png",
                 "bars": out / "answers-to-90.png"}  # fmt: skip
        plot_learning_curves(rows, paths["curves"])
        bar.update(1, paths["curves"].name)
        if with_answers:
            paths["curves_answers"] = out / "learning-curves-answers.png"
            plot_learning_curves(rows, paths["curves_answers"], metric="accuracy_answers")
            bar.update(1, paths["curves_answers"].name)
        plot_answers_to_target(summary, paths["bars"], target=0.9)
        bar.update(1, paths["bars"].name)
        paths["summary"].write_text(json.dumps(summary, indent=2) + "\n")

        suite = manifest.get("suite", {}) if isinstance(manifest, dict) else {}
        checkpoints = suite.get("checkpoints") if isinstance(suite, dict) else None
        pooled = pooled_summary(rows, checkpoints, ceiling_fraction=ceiling_fraction,
                                n_boot=n_boot, seed=seed)  # fmt: skip
        bar.update(1, "pooled summary")
        paths.update(write_pooled(out, rows, pooled, stem="report-pooled"))
        bar.update(1, paths["pooled_png"].name)
        data_lines = _data_section(data, out, paths) if data is not None else []
        if data is not None:
            bar.update(1, "Table I, Fig. 3, Figs. 1-2")
    name = suite.get("name") or next(iter({r.get("suite") for r in rows}), None)
    heading = title or f"colourgym report: {name or 'results'}"
    lines = [f"# {heading}", ""]
    facts = []
    if suite:
        scenarios = suite.get("scenarios") or [suite.get("scenario")]
        facts.append(f"suite `{suite.get('name')}` on {', '.join(f'`{s}`' for s in scenarios)}")
        for k in ("n_pool", "n_test", "budget", "obs_mode"):
            if k in suite:
                facts.append(f"{k.replace('_', ' ')} {suite[k]}")
    seeds = sorted({r["seed"] for r in rows if "seed" in r})
    facts.append(f"{len(seeds)} seed{'s' if len(seeds) != 1 else ''}")
    versions = manifest.get("versions") if isinstance(manifest, dict) else None
    if versions:
        facts.append(", ".join(f"{k} {v}" for k, v in versions.items()))
    lines += ["; ".join(facts) + ".", ""]
    lines += ["## Pooled summary", "", pooled_markdown(pooled), "",
              f"![pooled learning curves]({paths['pooled_png'].name})", ""]  # fmt: skip
    lines += ["## Summary by group", "", summary_markdown(summary, targets)]
    lines += ["", "## Learning curves", "", f"![learning curves]({paths['curves'].name})", ""]
    if "curves_answers" in paths:
        figure = paths["curves_answers"].name
        lines += ["Scored against the person's answers (slips included):", "",
                  f"![learning curves against answers]({figure})", ""]  # fmt: skip
    lines += ["## Questions to 90 %", "", f"![questions to 90 %]({paths['bars'].name})", ""]
    lines += data_lines
    lines += ["## Definitions", "", _DEFINITIONS, ""]
    paths["report"].write_text("\n".join(lines))
    return paths


def _data_section(data: ReportData, out: Path, paths: dict[str, Path]) -> list[str]:
    """Table I, Fig. 3 and Figs. 1-2 of a representative run: report lines; adds the figures."""
    from colourgym.learners._knn import PaperKNNClassifier

    classes = data.classes
    model = PaperKNNClassifier(random_state=0).fit(
        data.X_train, np.asarray(data.y_train).astype(str)
    )
    pred = model.predict(data.X_test)
    cm = confusion_matrix(np.asarray(data.y_test).astype(str), pred, classes)
    acc = float(np.trace(cm) / max(cm.sum(), 1))
    paths["confusion"] = out / "confusion.png"
    paths["rgb"] = out / "training-data-rgb.png"
    paths["regions"] = out / "decision-regions.png"
    plot_confusion(cm, classes, paths["confusion"],
                   title=f"paper-knn (K = {model.k_}), accuracy {acc:.1%}")  # fmt: skip
    plot_rgb_scatter(data.X_train, data.y_train, paths["rgb"], classes=classes)
    plot_decision_regions(decision_models(data.X_train, data.y_train), data.X_train,
                          data.y_train, paths["regions"], classes=classes)  # fmt: skip
    return [
        "## A representative run",
        "",
        f"{data.description}. The paper's k-NN (K from a 3:1 split, made odd: K = {model.k_}) "
        f"is fitted on every named object and tested on the held-out ones: {acc:.1%} against "
        "the person's noise-free names.",
        "",
        "Confusion matrix in the layout of the paper's Table I (rows: the person's name, "
        "columns: the learner's):",
        "",
        confusion_markdown(cm, classes),
        "",
        f"![confusion matrix]({paths['confusion'].name})",
        "",
        "The named objects in RGB space, as the paper's Fig. 3:",
        "",
        f"![training data in RGB space]({paths['rgb'].name})",
        "",
        "Decision regions on two slices of constant brightness through RGB space, as the "
        "paper's Figs. 1 (K = 1) and 2 (K = 20), and the class spheres of its Sec. III-E:",
        "",
        f"![decision regions]({paths['regions'].name})",
        "",
    ]
