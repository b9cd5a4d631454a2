"""Figures of suite results: learning curves faceted by scene and light, questions to a target.

Every figure follows one legend: a colour per learner (:func:`learner_colours`) and a line
style per strategy (:func:`strategy_styles`). Curves are means over seeds with the 95 %
t-interval of the mean as a band (:func:`mean_interval`), one panel per scenario (rows) and
lighting regime, test regime and oracle (columns). Sizes are capped at :data:`MAX_INCHES` at
:data:`DPI`, titles and legends are laid out inside the figure (matplotlib's constrained
layout), and answer axes tick at whole answers.

Figures are written with matplotlib's Agg backend and no software tag, so the same inputs give
the same bytes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from colourgym.bench._metrics import PAIR_COLUMNS, Run, runs_of
from colourgym.utils._figure import subplots

#: Resolution of every figure, and the widest or tallest it gets, inches.
DPI = 100
MAX_INCHES = 24.0

#: Colours of learners in order of appearance: matplotlib's tab10 less its grey (grey draws
#: the strategies' legend and the reference lines), black, mustard and navy, then tab20's
#: light shades.
_PALETTE = (
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#bcbd22",
    "#17becf", "#000000", "#e6ab02", "#000080", "#aec7e8", "#ffbb78", "#98df8a", "#ff9896",
    "#c5b0d5", "#c49c94", "#f7b6d2", "#dbdb8d", "#9edae5",
)  # fmt: skip

#: Ticks of answer axes: whole answers, in steps of 1, 2, 5 or 10.
_STEPS = (1, 2, 5, 10)

#: Line styles of strategies in order of appearance.
_STYLES = ("-", "--", ":", "-.", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 3)), (0, (8, 2)))

_PNG = {"Software": None}


def learner_colours(learners: Sequence[str]) -> dict[str, str]:
    """One colour per learner, in the given order (distinct for up to 21 learners)."""
    return {name: _PALETTE[i % len(_PALETTE)] for i, name in enumerate(learners)}


def strategy_styles(strategies: Sequence[str]) -> dict[str, object]:
    """One matplotlib line style per strategy, in the given order."""
    return {name: _STYLES[i % len(_STYLES)] for i, name in enumerate(strategies)}


def mean_interval(values, level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over runs and its Student-t interval, point by point.

    Parameters
    ----------
    values
        ``(n_runs, n_points)``: one curve per run (``nan`` where a run has no value).
    level
        Coverage of the interval.

    Returns
    -------
    tuple of ndarray
        ``(mean, low, high)``, each ``(n_points,)``: ``mean -+ t(level, n - 1) * s / sqrt(n)``
        over the runs with a value at that point; the interval is the mean itself where one
        run has a value, and ``nan`` where none has.
    """
    from scipy import stats

    data = np.atleast_2d(np.asarray(values, dtype=float))
    n = np.sum(~np.isnan(data), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n > 0, np.nansum(data, axis=0) / np.maximum(n, 1), np.nan)
        dev = np.where(np.isnan(data), 0.0, data - mean)
        sd = np.sqrt(np.sum(dev**2, axis=0) / np.maximum(n - 1, 1))
        half = np.where(n > 1, stats.t.ppf(0.5 + level / 2, np.maximum(n - 1, 1)), 0.0)
        half = half * sd / np.sqrt(np.maximum(n, 1))
    return mean, mean - half, mean + half


# --- facets ------------------------------------------------------------------------------


def _order(values: Iterable) -> list:
    return list(dict.fromkeys(values))


def _facet_key(run: Run) -> tuple:
    return tuple(run.key.get(c) for c in PAIR_COLUMNS)


class Facets:
    """The panels of a results table: rows by scenario, columns by the other pair fields.

    Attributes
    ----------
    rows, columns
        Scenarios, and (regime, test regime, oracle) tuples, in order of appearance.
    learners, strategies
        In order of appearance.
    varying
        The column fields that take more than one value (they name the columns).
    """

    def __init__(self, runs: Sequence[Run]) -> None:
        keys = _order(_facet_key(r) for r in runs)
        self.rows = _order(k[0] for k in keys)
        self.columns = _order(k[1:] for k in keys)
        fields = PAIR_COLUMNS[1:]
        self.varying = [f for i, f in enumerate(fields) if len({c[i] for c in self.columns}) > 1]
        if "regime" in self.varying or "test_regime" in self.varying:
            # Name the test regime only where some cell is scored under another light.
            if all(c[0] == c[1] for c in self.columns) and "test_regime" in self.varying:
                self.varying.remove("test_regime")
        self.learners = _order(r.key.get("learner") for r in runs)
        self.strategies = _order(r.key.get("strategy") for r in runs)

    def column_label(self, column: tuple) -> str:
        """The column's varying fields, e.g. ``'noon, deutan'``."""
        parts = []
        for f in self.varying:
            v = column[PAIR_COLUMNS[1:].index(f)]
            parts.append(f"scored under {v}" if f == "test_regime" else str(v))
        return ", ".join(parts)

    def label(self, row, column) -> str:
        """A panel's title."""
        col = self.column_label(column)
        return f"{row or 'all runs'}" + (f": {col}" if col else "")


def _wrap(n: int, n_cols: int) -> tuple[int, int]:
    """Rows and columns for ``n`` panels in one facet row, wrapped at four columns."""
    cols = min(n, 4)
    return math.ceil(n / cols), cols


def _title_lines(text: str, width_in: float) -> list[str]:
    import textwrap

    return textwrap.wrap(text, max(int(width_in * DPI / 7.2), 30))


class _Frame:
    """A grid of panels with a title above and a legend below, sized and laid out by hand.

    matplotlib's constrained layout measures every tick label of every panel: tens of
    seconds for a grid of dozens. Here margins are fixed in inches and panels shrink so the
    whole stays within :data:`MAX_INCHES`.
    """

    def __init__(self, n_rows, n_cols, panel, title, n_entries, min_width=6.4):
        self.n_rows, self.n_cols = n_rows, n_cols
        left, right = 0.75, 0.35
        pw = min(panel[0], (MAX_INCHES - left - right) / n_cols)
        width = max(min_width, pw * n_cols + left + right)
        self.lines = _title_lines(title, width)
        self.ncol = max(1, min(n_entries, int(width * DPI / 130)))  # ~130 px an entry
        legend_rows = math.ceil(n_entries / self.ncol) if n_entries else 0
        top = 0.15 + 0.2 * len(self.lines) + 0.3  # title, and the first row's panel titles
        bottom = 0.55 + 0.2 * legend_rows + 0.1  # x labels and the legend
        ph = min(panel[1], (MAX_INCHES - top - bottom) / n_rows)
        height = ph * n_rows + top + bottom
        self.size = (width, height)
        self.margins = {
            "left": left / width, "right": 1 - right / width, "top": 1 - top / height,
            "bottom": bottom / height, "wspace": 0.12, "hspace": 0.5 / ph,
        }  # fmt: skip

    def finish(self, fig, handles, labels, ylabel: str) -> None:
        """Place the panels, the title, the y label and the legend."""
        w, h = self.size
        fig.subplots_adjust(**self.margins)
        fig.suptitle("\n".join(self.lines), y=1 - 0.1 / h, va="top", fontsize="medium")
        fig.supylabel(ylabel, x=0.12 / w, fontsize="small")
        if handles:
            fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.04 / h),
                       fontsize="small", frameon=False, ncol=self.ncol)  # fmt: skip


def _xlabels(axes, used: set, label: str) -> None:
    """Label the lowest panel of each column (a figure-wide label would meet the legend)."""
    for j in range(axes.shape[1]):
        rows = [i for i in range(axes.shape[0]) if (i, j) in used]
        if rows:
            ax = axes[max(rows), j]
            ax.set_xlabel(label, fontsize="small")
            ax.xaxis.set_tick_params(labelbottom=True)


def _entries(colours: dict, styles: dict, extras: Sequence = ()) -> tuple[list, list]:
    """Legend handles and labels: a colour per learner, a line style per strategy, extras."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, lw=2) for c in colours.values()]
    labels = list(colours)
    if len(styles) > 1:
        handles += [Line2D([], [], color="0.45", ls=s, lw=1.4) for s in styles.values()]
        labels += list(styles)
    for h, lab in extras:
        handles.append(h)
        labels.append(lab)
    return handles, labels


def plot_faceted_curves(
    rows: Iterable[dict],
    path: str | Path,
    *,
    metric: str = "accuracy",
    title: str | None = None,
    target: float | None = 0.9,
    level: float = 0.95,
) -> dict:
    """Mean learning curves with 95 % bands, a panel per scenario x regime x oracle.

    One colour per learner and one line style per strategy; a triangle at a panel's right edge
    marks each learner's mean ceiling, the dotted line the person's agreement with their own
    slip-free names and the dash-dotted one ``target``, where the table has them.

    Returns
    -------
    dict
        ``{(scenario, regime, test_regime, oracle): {(learner, strategy): (grid, mean, low,
        high)}}``: what is drawn.
    """
    fig, drawn = faceted_curves_figure(rows, metric=metric, title=title, target=target,
                                       level=level)  # fmt: skip
    fig.savefig(path, metadata=_PNG)
    return drawn


def faceted_curves_figure(
    rows: Iterable[dict],
    *,
    metric: str = "accuracy",
    title: str | None = None,
    target: float | None = 0.9,
    level: float = 0.95,
):
    """The figure of :func:`plot_faceted_curves`, unsaved: ``(figure, drawn)``."""
    from matplotlib.lines import Line2D
    from matplotlib.ticker import MaxNLocator

    runs = runs_of(rows)
    facets = Facets(runs)
    colours = learner_colours(facets.learners)
    styles = strategy_styles(facets.strategies)
    by_panel: dict[tuple, dict[tuple, list[Run]]] = {}
    for r in runs:
        line = (r.key.get("learner"), r.key.get("strategy"))
        by_panel.setdefault(_facet_key(r), {}).setdefault(line, []).append(r)
    n_rows, n_cols = len(facets.rows), len(facets.columns)
    layout = [(i, j) for i in range(n_rows) for j in range(n_cols)]
    if n_rows == 1 and n_cols > 4:  # one scene: wrap its columns
        n_rows, n_cols = _wrap(n_cols, 4)
        layout = [divmod(k, n_cols) for k in range(len(facets.columns))]
    seeds = sorted({r.key.get("seed") for r in runs if r.key.get("seed") is not None}, key=str)
    title = title or (
        f"Learning curves: mean over {len(seeds)} seeds, band the {100 * level:g} % t-interval "
        "of the mean; triangles: ceiling"
    )
    extras = []
    if any(not math.isnan(r.values["person_agreement"]) for r in runs):
        extras.append((Line2D([], [], color="0.25", lw=0.8, ls=":"), "person's agreement"))
    if target is not None:
        extras.append((Line2D([], [], color="0.6", lw=0.7, ls="-."), f"{100 * target:g} %"))
    handles, labels = _entries(colours, styles, extras)
    frame = _Frame(n_rows, n_cols, (3.6, 2.7), title, len(labels))
    fig, axes = subplots(
        n_rows, n_cols, figsize=frame.size, dpi=DPI, squeeze=False, sharex=True, sharey=True
    )
    drawn: dict = {}
    used = set()
    # Bands fade as lines share a panel, so that two dozen of them stay light where they meet.
    per_panel = max((len(v) for v in by_panel.values()), default=1)
    band_alpha = max(0.035, min(0.15, 0.6 / per_panel))
    for k, (row, column) in enumerate((r, c) for r in facets.rows for c in facets.columns):
        if len(facets.rows) == 1 and len(layout) == len(facets.columns):
            i, j = layout[k]
        else:
            i, j = facets.rows.index(row), facets.columns.index(column)
        ax = axes[i, j]
        used.add((i, j))
        panel = (row, *column)
        lines = by_panel.get(panel, {})
        drawn[panel] = {}
        agreement, budget = [], 1
        for rs in lines.values():
            budget = max(budget, *(r.budget for r in rs))
        grid = np.arange(1, budget + 1)
        for (learner, strategy), rs in lines.items():
            data = np.vstack([r.on_grid(metric, grid) for r in rs])
            if np.isnan(data).all():
                continue
            mean, lo, hi = mean_interval(data, level)
            drawn[panel][(learner, strategy)] = (grid, mean, lo, hi)
            c = colours[learner]
            ax.plot(grid, mean, color=c, ls=styles[strategy], lw=1.3,
                    label=f"{learner} / {strategy}")  # fmt: skip
            ax.fill_between(grid, lo, hi, color=c, alpha=band_alpha, lw=0)
            ceil = [r.values["ceiling"] for r in rs if not math.isnan(r.values["ceiling"])]
            if ceil and strategy == facets.strategies[0]:
                ax.plot([budget + 0.5], [np.mean(ceil)], marker="<", ms=5, color=c,
                        clip_on=False, ls="none")  # fmt: skip
            agreement += [
                r.values["person_agreement"]
                for r in rs
                if not math.isnan(r.values["person_agreement"])
            ]
        if agreement:
            ax.axhline(np.mean(agreement), color="0.25", lw=0.8, ls=":")
        if target is not None:
            ax.axhline(target, color="0.6", lw=0.7, ls="-.")
        ax.set_title(facets.label(row, column), fontsize="small")
        ax.set_xlim(0.5, budget + 1)
        ax.set_ylim(0, 1.02)
        ax.xaxis.set_major_locator(MaxNLocator(integer=True, nbins=6, steps=_STEPS))
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize="small")
    for i in range(n_rows):
        for j in range(n_cols):
            if (i, j) not in used:
                axes[i, j].set_visible(False)
    _xlabels(axes, used, "answers from the person")
    against = " (vs answers)" if metric == "accuracy_answers" else ""
    frame.finish(fig, handles, labels, f"held-out accuracy{against}")
    return fig, drawn


def plot_answers_grid(summary: list[dict], path: str | Path, *, target: float = 0.9) -> np.ndarray:
    """Median questions to reach ``target``: a cell per learner x strategy (rows) and panel.

    Columns are the scenario x regime x oracle groups. Each cell shows the median over the
    runs that got there and how many did; a cell none of whose runs got there within the budget
    is grey, marked with ``>`` and the budget.

    Returns
    -------
    ndarray
        The medians drawn, ``(rows, columns)``, ``nan`` where no run got there.
    """
    name = f"{100 * target:g}".replace(".", "_")
    lines = _order((rec.get("learner"), rec.get("strategy")) for rec in summary)
    groups = _order(tuple(rec.get(c) for c in PAIR_COLUMNS) for rec in summary)
    varying = [i for i in range(len(PAIR_COLUMNS)) if len({g[i] for g in groups}) > 1]
    if (
        PAIR_COLUMNS.index("test_regime") in varying
        and all(g[1] == g[2] for g in groups)
    ):  # fmt: skip
        varying.remove(PAIR_COLUMNS.index("test_regime"))
    med = np.full((len(lines), len(groups)), np.nan)
    text = [["" for _ in groups] for _ in lines]
    for rec in summary:
        i = lines.index((rec.get("learner"), rec.get("strategy")))
        j = groups.index(tuple(rec.get(c) for c in PAIR_COLUMNS))
        m, share = rec.get(f"answers_to_{name}"), rec.get(f"reached_{name}")
        k = 0 if share is None else round(share * rec["runs"])
        if m is not None:
            med[i, j] = m
            text[i][j] = f"{m:g}\n{k}/{rec['runs']}"
        else:
            text[i][j] = f">{rec['budget']}\n0/{rec['runs']}" if share is not None else "n/a"
    budget = max([rec["budget"] for rec in summary] or [1])
    cell_w, cell_h = 0.62, 0.36
    w = min(MAX_INCHES, 2.6 + cell_w * len(groups) + 1.2)
    h = min(MAX_INCHES, 1.6 + cell_h * len(lines) + 0.4 * max(len(varying), 1))
    fig, ax = subplots(figsize=(w, h), dpi=DPI, layout="constrained")
    import matplotlib

    cmap = matplotlib.colormaps["viridis_r"].with_extremes(bad="0.85")
    im = ax.imshow(np.ma.masked_invalid(med), cmap=cmap, vmin=1, vmax=budget, aspect="auto")
    pts = 72 * min(w / max(len(groups), 1), h / max(len(lines), 1))
    size = max(4.0, min(7.5, pts / 5))
    if size > 4.0 or len(groups) * len(lines) <= 400:
        for i in range(len(lines)):
            for j in range(len(groups)):
                dark = not np.isnan(med[i, j]) and med[i, j] < 0.55 * budget + 0.45
                ax.text(j, i, text[i][j], ha="center", va="center", fontsize=size,
                        color="white" if not dark and not np.isnan(med[i, j]) else "black",
                        linespacing=0.9)  # fmt: skip
    ax.set_yticks(range(len(lines)), [f"{a} / {b}" for a, b in lines], fontsize="small")
    labels = ["\n".join(str(g[i]) for i in varying) or "all runs" for g in groups]
    ax.set_xticks(range(len(groups)), labels, fontsize="x-small")
    ax.tick_params(top=True, labeltop=True, bottom=False, labelbottom=False)
    ax.set_xticks(np.arange(-0.5, len(groups)), minor=True)
    ax.set_yticks(np.arange(-0.5, len(lines)), minor=True)
    ax.grid(which="minor", color="white", lw=1)
    ax.tick_params(which="minor", length=0)
    bar = fig.colorbar(im, ax=ax, shrink=0.6, pad=0.01)
    bar.set_label("answers (median of runs that got there)", fontsize="small")
    from matplotlib.ticker import MaxNLocator

    bar.locator = MaxNLocator(integer=True)
    bar.update_ticks()
    title = (f"Questions to {100 * target:g} % accuracy: median, runs that got there / runs; "
             "grey: none within the budget")  # fmt: skip
    fig.suptitle("\n".join(_title_lines(title, w)), fontsize="medium")
    fig.savefig(path, metadata=_PNG)
    return med


def plot_pooled_curves(
    pooled: dict, path: str | Path, *, title: str | None = None, level: float = 0.95
) -> dict:
    """Pooled learning curves: a panel per strategy, a colour per learner, 95 % bands.

    ``pooled`` is :func:`colourgym.bench._pooled.pooled_curves`'s ``{(learner, strategy):
    (seeds, by_seed)}``, each seed's curve the mean over the table's groups. Returns what is
    drawn, ``{(learner, strategy): (grid, mean, low, high)}``.
    """
    from matplotlib.ticker import MaxNLocator

    learners = _order(k[0] for k in pooled)
    strategies = _order(k[1] for k in pooled)
    colours = learner_colours(learners)
    n = len(strategies)
    n_rows, n_cols = math.ceil(n / 3), min(n, 3)
    n_seeds = max((len(v[0]) for v in pooled.values()), default=0)
    title = title or (
        f"Pooled over every scene, light and oracle: mean over {n_seeds} seeds, band the "
        f"{100 * level:g} % t-interval of the mean"
    )
    handles, labels = _entries(colours, {})
    frame = _Frame(n_rows, n_cols, (4.6, 3.6), title, len(labels))
    fig, axes = subplots(n_rows, n_cols, figsize=frame.size, dpi=DPI, squeeze=False,
                             sharey=True)  # fmt: skip
    drawn = {}
    span = (1.0, 0.0)
    for ax, strategy in zip(axes.ravel(), strategies, strict=False):
        for learner in learners:
            if (learner, strategy) not in pooled:
                continue
            _, by_seed = pooled[(learner, strategy)]
            grid = np.arange(1, by_seed.shape[1] + 1)
            mean, lo, hi = mean_interval(by_seed, level)
            drawn[(learner, strategy)] = (grid, mean, lo, hi)
            ax.plot(grid, mean, color=colours[learner], lw=1.4, label=learner)
            ax.fill_between(grid, lo, hi, color=colours[learner], alpha=0.08, lw=0)
            span = (min(span[0], np.nanmin(lo)), max(span[1], np.nanmax(hi)))
        ax.set_title(f"{strategy}", fontsize="medium")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True, steps=_STEPS))
        ax.grid(alpha=0.3)
    if span[0] <= span[1]:  # the bands' range (the panels share their axes)
        axes[0, 0].set_ylim(max(0.0, span[0] - 0.03), min(1.0, span[1] + 0.03))
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    _xlabels(axes, {divmod(k, n_cols) for k in range(n)}, "answers from the person")
    frame.finish(fig, handles, labels, "held-out accuracy, mean over groups")
    fig.savefig(path, metadata=_PNG)
    return drawn
