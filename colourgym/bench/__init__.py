"""Bench stage: suites, runner, metrics, results and plots."""

from colourgym.bench._dataset import Dataset, collect, make_dataset
from colourgym.bench._metrics import (
    accuracy_at,
    answers_to_fraction_of_ceiling,
    answers_to_reach,
    bootstrap_ci,
    censored_median,
    confusion_matrix,
    deficiency,
    deficiency_ci,
    normalised_auc,
    paired_bootstrap_ci,
)
from colourgym.bench._metrics import summarise as summarise_runs
from colourgym.bench._oracle_report import format_oracle_report, oracle_report
from colourgym.bench._report import ReportData, load_results, report_data, write_report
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
    "ReportData",
    "RunKey",
    "Suite",
    "accuracy_at",
    "answers_to_fraction_of_ceiling",
    "answers_to_reach",
    "bootstrap_ci",
    "censored_median",
    "confusion_matrix",
    "deficiency",
    "deficiency_ci",
    "collect",
    "format_oracle_report",
    "format_table",
    "iter_suite",
    "list_suites",
    "load_results",
    "load_suite",
    "make_dataset",
    "make_suite",
    "manifest",
    "normalised_auc",
    "paired_bootstrap_ci",
    "oracle_report",
    "plot_curves",
    "report_data",
    "rows_to_csv",
    "run_curve",
    "run_suite",
    "summarise",
    "summarise_runs",
    "write_report",
    "write_results",
]
