"""Bench stage: suites, runner, execution backends, metrics, results and plots."""

from colourgym.bench._dataset import Dataset, collect, make_dataset, make_datasets
from colourgym.bench._execute import BACKENDS, map_units
from colourgym.bench._metrics import accuracy_at, answers_to_reach, normalised_auc
from colourgym.bench._oracle_report import format_oracle_report, oracle_report
from colourgym.bench._results import (
    format_table,
    manifest,
    plot_curves,
    read_parquet,
    rows_to_csv,
    summarise,
    summary_to_csv,
    write_parquet,
    write_results,
)
from colourgym.bench._runner import (
    COLUMNS,
    RunKey,
    Unit,
    iter_runs,
    iter_suite,
    run_curve,
    run_keys,
    run_suite,
    run_unit,
    units,
)
from colourgym.bench._suites import Cell, PriorSpec, Suite, list_suites, load_suite, make_suite

__all__ = [
    "BACKENDS",
    "COLUMNS",
    "Cell",
    "Dataset",
    "PriorSpec",
    "RunKey",
    "Suite",
    "Unit",
    "accuracy_at",
    "answers_to_reach",
    "collect",
    "format_oracle_report",
    "format_table",
    "iter_runs",
    "iter_suite",
    "list_suites",
    "load_suite",
    "make_dataset",
    "make_datasets",
    "make_suite",
    "manifest",
    "map_units",
    "normalised_auc",
    "oracle_report",
    "plot_curves",
    "read_parquet",
    "rows_to_csv",
    "run_curve",
    "run_keys",
    "run_suite",
    "run_unit",
    "summarise",
    "summary_to_csv",
    "units",
    "write_parquet",
    "write_results",
]
