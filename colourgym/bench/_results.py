"""Summaries, tables, CSV and Parquet files and plots of suite results."""

from __future__ import annotations

import csv
import io
import json
import platform
from pathlib import Path

from colourgym._version import __version__
from colourgym.bench._metrics import _pc
from colourgym.bench._runner import (
    COLUMNS,
    FLOAT_COLUMNS,
    INT_COLUMNS,
    LIGHT_FLOAT_COLUMNS,
    RUN_FIELDS,
)
from colourgym.bench._suites import Suite

#: What a summary record is grouped by: a run's fields less its seed.
GROUP_FIELDS = tuple(f for f in RUN_FIELDS if f != "seed")

#: Key of the manifest in a Parquet file's metadata.
PARQUET_MANIFEST_KEY = b"colourgym.manifest"


def summarise(
    rows,
    suite: Suite | None = None,
    *,
    checkpoints=None,
    targets=None,
    ceiling_fraction: float = 0.95,
    n_boot: int = 2000,
    seed: int = 0,
    level: float = 0.95,
) -> list[dict]:
    """One tidy record per scenario x regime x test regime x oracle x learner x strategy.

    Means over the seeds with bootstrap intervals (accuracy at each checkpoint, AUC, the
    ceiling, answers to a fraction of it and to each accuracy target, deficiency against
    random sampling, the person's agreement and time; the user guide's metrics page
    describes each field).

    Parameters
    ----------
    rows
        Result rows (``run_suite``'s, ``curves.csv``'s), or a ``RunTable`` of them.
    suite
        The suite they are of: its checkpoints and target are the defaults, and each record
        has the target under plain names too: ``target``, ``answers_to_target`` (the median
        over the runs that reached it) and ``reached`` (how many did; the rest are censored
        at the budget). ``None``: checkpoints from the budget, targets 80, 90 and 95 %.
    checkpoints, targets
        Answer counts to report accuracy at, and accuracy targets; default the suite's.
    ceiling_fraction, n_boot, seed, level
        The share of each run's ceiling to count answers to, and the bootstrap's resamples,
        seed and interval level.
    """
    from colourgym.bench._metrics import summarise as summarise_records

    if suite is not None:
        checkpoints = suite.checkpoints if checkpoints is None else checkpoints
        targets = (suite.target,) if targets is None else targets
    records = summarise_records(
        rows, checkpoints, targets if targets is not None else (0.8, 0.9, 0.95),
        ceiling_fraction, n_boot, seed, level,
    )  # fmt: skip
    if suite is None:
        return records
    name = _pc(suite.target)
    out = []
    for rec in records:
        share = rec.get(f"reached_{name}")
        out.append({
            **rec,
            "target": suite.target,
            "answers_to_target": rec.get(f"answers_to_{name}"),
            "reached": 0 if share is None else round(share * rec["runs"]),
        })  # fmt: skip
    return out


def summarise_runs(rows, *args, **kwargs) -> list[dict]:
    """Deprecated: :func:`summarise` without a suite (``summarise(rows, checkpoints=...)``)."""
    import warnings

    from colourgym.bench._metrics import summarise as summarise_records

    warnings.warn(
        "colourgym.bench.summarise_runs is summarise(rows, ...) without a suite now; "
        "summarise_runs goes in the next release",
        DeprecationWarning, stacklevel=2,
    )  # fmt: skip
    return summarise_records(rows, *args, **kwargs)


def _varying(summary: list[dict]) -> list[str]:
    """Group fields that take more than one value (learner and strategy always shown)."""
    return [
        f for f in GROUP_FIELDS
        if f in ("learner", "strategy") or len({rec[f] for rec in summary}) > 1
    ]  # fmt: skip


def format_table(summary: list[dict], suite: Suite) -> str:
    """A plain-text table of :func:`summarise`'s records."""
    fields = _varying(summary) if summary else ["learner", "strategy"]
    head = [f.replace("_", " ") for f in fields] + [f"acc@{c}" for c in suite.checkpoints]
    head += [f"answers to {suite.target:.0%}", "runs reaching", "ceiling"]
    lines = [head]
    for rec in summary:
        to = rec["answers_to_target"]
        lines.append(
            [str(rec[f]) for f in fields]
            + [f"{rec[f'accuracy_at_{c}']:.3f}" for c in suite.checkpoints]
            + [
                ("-" if to is None else f"{to:g}"),
                f"{rec['reached']}/{rec['runs']}",
                f"{rec['ceiling']:.3f}",
            ]  # fmt: skip
        )
    widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
    text = [
        "  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip()
        for row in lines
    ]
    text.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(text)


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.6f}"
    return str(value)


def rows_to_csv(rows: list[dict]) -> str:
    """Rows as CSV text with fixed column order and number formatting (byte-stable)."""
    return _csv(rows, COLUMNS)


def summary_to_csv(summary: list[dict]) -> str:
    """Summary records as CSV text, columns in record order (byte-stable)."""
    return _csv(summary, list(summary[0]) if summary else list(GROUP_FIELDS))


def _csv(records: list[dict], columns) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns)
    for r in records:
        writer.writerow([_cell(r[c]) for c in columns])
    return buf.getvalue()


def rows_to_arrow(rows: list[dict], meta: dict | None = None):
    """Rows as a ``pyarrow.Table`` of :data:`COLUMNS`, the manifest in its metadata."""
    import pyarrow as pa

    floats = FLOAT_COLUMNS | LIGHT_FLOAT_COLUMNS
    types = {c: pa.int64() if c in INT_COLUMNS else pa.float64() if c in floats
             else pa.string() for c in COLUMNS}  # fmt: skip
    schema = pa.schema([pa.field(c, types[c]) for c in COLUMNS])
    if meta is not None:
        schema = schema.with_metadata({PARQUET_MANIFEST_KEY: json.dumps(meta, sort_keys=True)})
    return pa.Table.from_pydict({c: [r[c] for r in rows] for c in COLUMNS}, schema=schema)


def write_parquet(path: Path, rows: list[dict], meta: dict) -> None:
    """Write the tidy table to ``path`` as Parquet, the manifest in the file's metadata."""
    import pyarrow.parquet as pq

    pq.write_table(rows_to_arrow(rows, meta), path)


def read_parquet(path: Path) -> tuple[list[dict], dict]:
    """The rows and the manifest of a Parquet table written by :func:`write_parquet`."""
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    meta = table.schema.metadata or {}
    manifest_ = json.loads(meta[PARQUET_MANIFEST_KEY]) if PARQUET_MANIFEST_KEY in meta else {}
    return table.to_pylist(), manifest_


def plot_curves(rows: list[dict], suite: Suite, path: Path) -> None:
    """Learning curves of every learner x strategy as a PNG, a panel per cell and oracle.

    Means over seeds with the 95 % t-interval of the mean as a band, one colour per learner
    and one line style per strategy (:func:`colourgym.bench._figures.plot_faceted_curves`).
    """
    from colourgym.bench._figures import plot_faceted_curves

    plot_faceted_curves(
        rows, path, target=suite.target,
        title=f"{suite.name} suite: mean over {suite.n_seeds} seeds, band the 95 % t-interval "
        "of the mean; triangles: ceiling",
    )  # fmt: skip


def versions() -> dict[str, str]:
    """Versions of colourgym and of the packages its results depend on."""
    from importlib.metadata import PackageNotFoundError, version

    out = {"colourgym": __version__}
    for dist in ("numpy", "scipy", "scikit-learn", "colour-science", "joblib", "pyarrow",
                 "pyrender-maintained"):  # fmt: skip
        try:
            out[dist] = version(dist)
        except PackageNotFoundError:  # pragma: no cover
            pass
    return out


def _fast_paths() -> dict:
    """The gate of the learners' private-code speed paths in this process (same results)."""
    from colourgym.learners._fastpaths import fast_paths_status

    return fast_paths_status()


def manifest(suite: Suite, base_seed: int, wall_time: float, extra: dict | None = None) -> dict:
    """What a result file needs to be reproduced: versions, seeds, the suite definition."""
    return {
        "suite": suite.to_dict(),
        "base_seed": base_seed,
        "seeds": [base_seed + i for i in range(suite.n_seeds)],
        "runs": suite.n_runs,
        "columns": list(COLUMNS),
        "versions": versions(),
        "fast_paths": _fast_paths(),
        "python": platform.python_version(),
        "machine": platform.platform(),
        "wall_time_s": round(wall_time, 3),
        **(extra or {}),
    }


def write_results(out: Path, rows, suite: Suite, summary, meta: dict) -> dict[str, Path]:
    """Write the tidy table, the summary, the plot and the manifest to ``out``.

    ``curves.csv`` and ``curves.parquet`` (one row per run x answer; the manifest in the
    Parquet file's metadata), ``summary.csv`` and ``summary.json``, ``curves.png`` and
    ``manifest.json`` (the CSV files' manifest).
    """
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "csv": out / "curves.csv",
        "parquet": out / "curves.parquet",
        "summary": out / "summary.json",
        "summary_csv": out / "summary.csv",
        "png": out / "curves.png",
        "manifest": out / "manifest.json",
    }
    paths["csv"].write_text(rows_to_csv(rows))
    write_parquet(paths["parquet"], rows, meta)
    paths["summary"].write_text(json.dumps(summary, indent=2) + "\n")
    paths["summary_csv"].write_text(summary_to_csv(summary))
    plot_curves(rows, suite, paths["png"])
    paths["manifest"].write_text(json.dumps(meta, indent=2) + "\n")
    return paths
