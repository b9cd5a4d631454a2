"""Bench stage: suites, runner, metrics, results and plots."""

from colourgym.bench._dataset import Dataset, collect, make_dataset
from colourgym.bench._metrics import accuracy_at, answers_to_reach, normalised_auc
from colourgym.bench._oracle_report import format_oracle_report, oracle_report
from colourgym.bench._results import (
    format_table,
    manifest,
    plot_curves,
    rows_to_csv,
    summarise,
    write_results,
)
from colourgym.bench._runner import COLUMNS, RunKey, iter_suite, run_curve, run_suite
from colourgym.bench._suites import Suite, list_suites, load_suite, make_suite

__all__ = [
    "COLUMNS",
    "Dataset",
    "RunKey",
    "Suite",
    "accuracy_at",
    "answers_to_reach",
    "collect",
    "format_oracle_report",
    "format_table",
    "iter_suite",
    "list_suites",
    "load_suite",
    "make_dataset",
    "make_suite",
    "manifest",
    "normalised_auc",
    "oracle_report",
    "plot_curves",
    "rows_to_csv",
    "run_curve",
    "run_suite",
    "summarise",
    "write_results",
]
