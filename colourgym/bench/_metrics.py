"""Query-efficiency metrics of learning curves, and their summary over paired seeds.

One module for every number colourgym reports about a learner and a strategy: the bench table,
the Markdown report, the paper replication and the benchmarks all call these functions.

A *curve* is one run's accuracy (or another per-answer value) against the number of answers
the person has given, ``n_answers`` (1, 2, ... budget in the runner's tables). The functions
on one curve are pure numpy and agree on three conventions:

- ``nan`` values are missing measurements: they never reach a target, and the area under the
  curve steps over them (the last recorded value holds).
- A run *reaches* a target at the first answer count whose value is at least the target (less
  a rounding tolerance of ``1e-9``, so that 27 right of 30 reaches 0.9). A run that never gets
  there is *censored* at its budget: its answers-to-reach is ``nan``, and summaries report the
  share of runs that got there beside the median over those that did.
- Answer counts a curve does not record take the value of the last count recorded before them
  (a step curve: the learner holds its accuracy until the next answer).
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Callable, Iterable, Sequence

import numpy as np

#: Columns that identify a run, where present in a results table.
RUN_COLUMNS = (
    "suite", "scenario", "regime", "test_regime", "oracle", "learner", "strategy", "seed",
)  # fmt: skip
#: Columns of one summary record: runs differing only in seed are summarised together.
GROUP_COLUMNS = ("scenario", "regime", "test_regime", "oracle", "learner", "strategy")
#: Within these, runs of the same seed are paired (same scenes, person, answers, cold start).
PAIR_COLUMNS = ("scenario", "regime", "test_regime", "oracle")
#: Values recorded after each answer.
CURVE_METRICS = (
    "accuracy", "accuracy_answers", "balanced_accuracy", "classes_discovered", "person_seconds",
)  # fmt: skip
#: Values recorded once per run (repeated in each of its rows).
RUN_METRICS = ("ceiling", "accuracy_before", "person_agreement")
#: Tolerance under a target that still counts as reaching it (float rounding of k / n).
TOLERANCE = 1e-9


def _curve(n_answers, values) -> tuple[np.ndarray, np.ndarray]:
    n = np.asarray(n_answers, dtype=float).ravel()
    v = np.asarray(values, dtype=float).ravel()
    if n.shape != v.shape:
        raise ValueError(f"n_answers and values differ in length: {n.shape} vs {v.shape}")
    order = np.argsort(n, kind="stable")
    return n[order], v[order]


def accuracy_at(n_answers: np.ndarray, accuracy: np.ndarray, budget: int) -> float:
    """Accuracy after exactly ``budget`` answers.

    Returns ``nan`` if the curve records no value at ``budget`` (it stopped earlier, or that
    value is missing).
    """
    n, acc = _curve(n_answers, accuracy)
    hit = np.flatnonzero(n == budget)
    return float(acc[hit[0]]) if len(hit) else float("nan")


def answers_to_reach(n_answers: np.ndarray, accuracy: np.ndarray, target: float) -> float:
    """Fewest answers after which accuracy first reaches ``target``; ``nan`` if never.

    A run that never gets there is censored at its budget: report the share that got there
    (``nan`` targets, e.g. an unknown ceiling, are never reached).
    """
    n, acc = _curve(n_answers, accuracy)
    if math.isnan(target):
        return float("nan")
    with np.errstate(invalid="ignore"):
        hit = np.flatnonzero(acc >= target - TOLERANCE)
    return float(n[hit[0]]) if len(hit) else float("nan")


def answers_to_fraction_of_ceiling(
    n_answers: np.ndarray, accuracy: np.ndarray, ceiling: float, fraction: float = 0.95
) -> float:
    """Fewest answers after which accuracy first reaches ``fraction`` of ``ceiling``.

    The ceiling is the accuracy the same learner reaches with every pool object answered: the
    most the person's answers can teach it. ``nan`` if never reached (censored) or the ceiling
    is unknown.
    """
    return answers_to_reach(n_answers, accuracy, fraction * float(ceiling))


def step_values(n_answers: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """A curve's values at the answer counts ``grid``, as a step curve.

    Each count takes the value of the last count recorded at or before it; counts before the
    first record or after the last one are ``nan``, and so are missing values.
    """
    n, v = _curve(n_answers, values)
    grid = np.asarray(grid, dtype=float)
    idx = np.searchsorted(n, grid, side="right") - 1
    out = np.where(idx >= 0, v[np.clip(idx, 0, None)], np.nan) if len(n) else grid * np.nan
    if len(n):
        out = np.where(grid > n[-1], np.nan, out)
    return out


def normalised_auc(n_answers: np.ndarray, accuracy: np.ndarray, budget: int | None = None) -> float:
    """Area under the learning curve divided by its length: mean accuracy over the budget.

    Precisely: the mean, over the answer counts from the curve's first recorded count to
    ``budget`` (default: its last), of the accuracy after that many answers, where a count the
    curve does not record (or records as ``nan``) takes the last value recorded before it. For a
    curve recorded after every answer 1..B this is the plain mean of its B accuracies: the area
    under the step curve over [0, B], divided by B. ``nan`` if the curve stops before
    ``budget`` or has no values.
    """
    n, acc = _curve(n_answers, accuracy)
    if not len(n):
        return float("nan")
    last = n[-1] if budget is None else float(budget)
    ok = ~np.isnan(acc)
    if not ok.any() or n[-1] < last:
        return float("nan")
    n_ok, acc_ok = n[ok], acc[ok]
    grid = np.arange(n_ok[0], last + 1)
    if not len(grid):
        return float("nan")
    return float(np.mean(acc_ok[np.searchsorted(n_ok, grid, side="right") - 1]))


def deficiency(accuracy: np.ndarray, random_accuracy: np.ndarray) -> float:
    """Deficiency of a strategy against random sampling (Baram, El-Yaniv and Luz 2004).

    With both curves on the same answer counts t = 1..n (mean curves over paired seeds)::

        deficiency = sum_t (acc_max - acc(t)) / sum_t (acc_max - acc_random(t))

    where ``acc_max = acc_random(n)`` is the accuracy random sampling reaches at the end of the
    budget. 1 is random's own value; below 1 the strategy learns faster than random, above 1
    slower; negative if it stays above random's final accuracy throughout. ``nan`` if random's
    curve is flat (the denominator is not positive) or a value is missing.
    """
    a = np.asarray(accuracy, dtype=float)
    r = np.asarray(random_accuracy, dtype=float)
    if a.shape != r.shape or a.ndim != 1 or not len(a):
        raise ValueError(f"curves must be 1-D and of one length, got {a.shape} and {r.shape}")
    acc_max = r[-1]
    den = float(np.sum(acc_max - r))
    if not den > 0:
        return float("nan")
    return float(np.sum(acc_max - a)) / den


@functools.lru_cache(maxsize=32)
def _resample_counts(n: int, n_boot: int, seed: int) -> np.ndarray:
    """How often each of ``n`` runs is drawn in each of ``n_boot`` resamples, ``(n_boot, n)``.

    A summary asks for the same counts for every group and metric (one run count, one seed),
    so they are drawn once and kept, read-only.
    """
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(n_boot, n))
    counts = np.zeros((n_boot, n))
    np.add.at(counts, (np.repeat(np.arange(n_boot), n), idx.ravel()), 1.0)
    counts.flags.writeable = False
    return counts


def _percentiles(stats: np.ndarray, level: float) -> tuple[np.ndarray, np.ndarray]:
    """Percentile interval of resampled statistics ``(n_boot, ...)``, skipping ``nan``."""
    tail = 100 * (1 - level) / 2
    finite = np.isfinite(stats).any(axis=0)
    lo = np.full(stats.shape[1:], np.nan)
    hi = np.full(stats.shape[1:], np.nan)
    if finite.any():
        kept = stats[:, finite]
        # nanpercentile goes column by column; without nan, percentile gives the same values
        quantiles = np.nanpercentile if np.isnan(kept).any() else np.percentile
        lo[finite], hi[finite] = quantiles(kept, [tail, 100 - tail], axis=0)
    return lo, hi


def bootstrap_ci(
    values,
    statistic: Callable[..., float] | None = None,
    *,
    n_boot: int = 2000,
    level: float = 0.95,
    seed: int = 0,
):
    """Percentile bootstrap over runs: (estimate, low, high).

    Parameters
    ----------
    values
        One value per run, ``(n_runs,)``, or one curve per run, ``(n_runs, n_points)`` (the
        band of the mean curve, point by point); or a tuple of such arrays, paired row by row
        (row ``i`` of each is seed ``i``), resampled together.
    statistic
        ``None`` for the mean (computed for all resamples at once); otherwise a function of the
        resampled arrays (one argument per array) returning a number.
    n_boot
        Resamples (seeded: the same ``seed`` and run count resample the same rows).
    level
        Coverage of the interval.
    seed
        Seed of the resampling.

    Returns
    -------
    tuple
        The statistic on the runs themselves, and the interval's bounds. A mean is ``nan``
        where a value is missing; give ``statistic`` to skip missing values instead (resamples
        where it is ``nan`` are left out of the interval).
    """
    arrays = values if isinstance(values, tuple) else (values,)
    arrays = tuple(np.asarray(a, dtype=float) for a in arrays)
    n = len(arrays[0])
    if any(len(a) != n for a in arrays):
        raise ValueError("paired arrays must have one row per run each")
    if n == 0:
        return float("nan"), float("nan"), float("nan")
    if not (0 < level < 1) or n_boot < 1:
        raise ValueError(f"need 0 < level < 1 and n_boot >= 1, got {level}, {n_boot}")
    if statistic is None:
        if len(arrays) != 1:
            raise ValueError("the mean takes one array; give a statistic for paired arrays")
        data = arrays[0]
        estimate = data.mean(axis=0)
        counts = _resample_counts(n, n_boot, seed)
        flat = data.reshape(n, -1)
        stats = (counts @ np.where(np.isnan(flat), 0.0, flat)) / n
        missing = np.isnan(flat).any(axis=0)
        stats[:, missing] = np.nan
        lo, hi = _percentiles(stats, level)
        shape = data.shape[1:]
        if shape:
            return estimate, lo.reshape(shape), hi.reshape(shape)
        return float(estimate), float(lo[0]), float(hi[0])
    estimate = float(statistic(*arrays))
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, n, size=(n_boot, n))
    with warnings.catch_warnings():  # a resample with nothing to average: nan, skipped
        warnings.simplefilter("ignore", RuntimeWarning)
        stats = np.array([statistic(*(a[i] for a in arrays)) for i in idx], dtype=float)
    lo, hi = _percentiles(stats[:, None], level)
    return estimate, float(lo[0]), float(hi[0])


def paired_bootstrap_ci(
    a, b, *, n_boot: int = 2000, level: float = 0.95, seed: int = 0
) -> tuple[float, float, float]:
    """Mean paired difference ``a - b`` over seeds and its percentile bootstrap interval.

    ``a[i]`` and ``b[i]`` are two strategies' values on seed ``i``; pairs with a missing value
    are dropped.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"a and b must be 1-D and paired, got {a.shape} and {b.shape}")
    keep = ~(np.isnan(a) | np.isnan(b))
    return bootstrap_ci(a[keep] - b[keep], n_boot=n_boot, level=level, seed=seed)


def deficiency_ci(
    curves: np.ndarray,
    random_curves: np.ndarray,
    *,
    n_boot: int = 2000,
    level: float = 0.95,
    seed: int = 0,
) -> tuple[float, float, float]:
    """:func:`deficiency` of the mean curves over paired seeds, with a bootstrap interval.

    ``curves[i]`` and ``random_curves[i]`` are seed ``i``'s curves, ``(n_seeds, n_points)``, on
    the answer counts 1..budget. Each resample of seeds recomputes both mean curves and their
    deficiency (a ratio of sums, not a mean of per-seed ratios, which blow up where random's
    curve is flat).
    """
    s, r = np.asarray(curves, dtype=float), np.asarray(random_curves, dtype=float)
    if s.shape != r.shape or s.ndim != 2:
        raise ValueError(f"curves must be (n_seeds, n_points) and paired, got {s.shape}, {r.shape}")
    if np.isnan(s).any() or np.isnan(r).any() or not s.size:
        return float("nan"), float("nan"), float("nan")
    n = len(s)
    counts = _resample_counts(n, n_boot, seed)
    ms, mr = counts @ s / n, counts @ r / n
    acc_max = mr[:, -1:]
    den = np.sum(acc_max - mr, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        stats = np.where(den > 0, np.sum(acc_max - ms, axis=1) / den, np.nan)
    lo, hi = _percentiles(stats[:, None], level)
    return deficiency(s.mean(axis=0), r.mean(axis=0)), float(lo[0]), float(hi[0])


def censored_median(answers: np.ndarray) -> float:
    """Median answers-to-reach over all runs, censored runs counted as beyond the budget.

    ``nan`` entries are censored runs. Every run shares the budget, so this is the
    Kaplan-Meier median: ``inf`` when half or more of the runs never got there.
    """
    a = np.asarray(answers, dtype=float)
    if not len(a):
        return float("nan")
    return float(np.median(np.where(np.isnan(a), np.inf, a)))


def confusion_matrix(y_true, y_pred, classes: Sequence[str]) -> np.ndarray:
    """Counts of (actual, predicted) pairs: rows ``y_true``, columns ``y_pred``, in ``classes``.

    scikit-learn's ``confusion_matrix`` with ``labels=classes``, except that labels not in
    ``classes`` are refused (scikit-learn drops them silently), so that no instance drops out.
    """
    from sklearn.metrics import confusion_matrix as sklearn_confusion_matrix

    y_true = np.asarray(y_true).astype(str)
    y_pred = np.asarray(y_pred).astype(str)
    if len(y_true) != len(y_pred):
        raise ValueError(f"y_true has {len(y_true)} labels and y_pred {len(y_pred)}")
    classes = [str(c) for c in classes]
    unknown = sorted({*y_true.tolist(), *y_pred.tolist()} - set(classes))
    if unknown:
        raise ValueError(f"labels not in classes: {', '.join(unknown)}")
    if not len(y_true):
        return np.zeros((len(classes), len(classes)), dtype=int)
    return sklearn_confusion_matrix(y_true, y_pred, labels=classes).astype(int)


# --- tables of rows -> runs -> summaries -------------------------------------------------


def _number(value) -> float:
    if value is None or (isinstance(value, str) and value.strip().lower() in ("", "nan")):
        return float("nan")
    return float(value)


def _numbers(values: list) -> np.ndarray:
    """:func:`_number` of each value, as a float array (numbers and ``None`` converted at once)."""
    if set(map(type, values)) <= _PLAIN_NUMBERS:  # None is nan, as _number has it
        return np.array(values, dtype=float)
    return np.array([_number(v) for v in values], dtype=float)


_PLAIN_NUMBERS = {float, int, type(None)}


def _key(value):
    if value is None or value == "":
        return None
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, str) and value.lstrip("-").isdigit():
        return int(value)
    return value


class Run:
    """One run's curves, from its rows of a results table.

    Attributes
    ----------
    key
        ``{column: value}`` of the run's identity columns present in the rows.
    n_answers
        Answer counts, sorted.
    curves
        ``{metric: values}`` of every per-answer metric (all ``nan`` where absent).
    values
        ``{metric: value}`` of the per-run metrics (``nan`` where absent).
    """

    def __init__(self, key: dict, rows: list[dict]) -> None:
        self.key = key
        answers = [_number(r["n_answers"]) for r in rows]
        # A stable sort by answer count, each row's count converted once.
        order = sorted(range(len(rows)), key=answers.__getitem__)
        rows = [rows[i] for i in order]
        self.n_answers = np.array([answers[i] for i in order])
        self.curves = {m: _numbers([r.get(m) for r in rows]) for m in CURVE_METRICS}
        self.values = {}
        for m in RUN_METRICS:
            # The first recorded value (they repeat on every row of the run).
            values = _numbers([r.get(m) for r in rows])
            seen = np.flatnonzero(~np.isnan(values))
            self.values[m] = float(values[seen[0]]) if len(seen) else float("nan")

    @property
    def budget(self) -> int:
        """The run's last answer count."""
        return int(self.n_answers[-1])

    @functools.cached_property
    def _complete(self) -> bool:
        # Recorded after every answer 1..budget: each count's value is the row at count - 1.
        n = self.n_answers
        return len(n) > 0 and np.array_equal(n, np.arange(1, len(n) + 1))

    def on_grid(self, metric: str, grid: np.ndarray) -> np.ndarray:
        """The run's ``metric`` curve at the answer counts ``grid`` (see :func:`step_values`)."""
        values = self.curves[metric]
        if self._complete and np.array_equal(grid, np.arange(1, len(values) + 1)):
            return values.copy()  # what step_values gives for this grid
        return step_values(self.n_answers, values, grid)

    def at(self, metric: str, budget: int) -> float:
        """:func:`accuracy_at` of the run's ``metric`` curve after ``budget`` answers."""
        values = self.curves[metric]
        if self._complete and 1 <= budget <= len(values):
            return float(values[budget - 1])
        return accuracy_at(self.n_answers, values, budget)

    def auc(self, metric: str, budget: int | None = None) -> float:
        """:func:`normalised_auc` of the run's ``metric`` curve (over ``budget`` answers)."""
        values = self.curves[metric]
        if self._complete and budget in (None, len(values)) and not np.isnan(values).any():
            return float(np.mean(values))  # every count recorded: the plain mean
        return normalised_auc(self.n_answers, values, budget)


class RunTable(list):
    """A results table (a list of rows) split into runs once, however often it is asked.

    The bench's outputs (the summary, the pooled summary, their curves and figures) each
    read the table's runs; given a ``RunTable``, :func:`runs_of` splits it on its first call
    and hands the same runs to the others. Its rows must not change after that.
    """

    _runs: list[Run] | None = None


def runs_of(rows: Iterable[dict]) -> list[Run]:
    """Split a results table (one row per run x answer) into runs, in first-seen order.

    A run is the rows whose identity columns (:data:`RUN_COLUMNS`, read by :func:`_key`, so
    ``"3"``, ``3`` and ``3.0`` are one seed) agree. The rows are grouped by their columns'
    values as they are first, and each distinct group's identity read once: a table holds
    many rows per run. A :class:`RunTable` is split once; each call gets a new list of its
    runs (the same :class:`Run` objects, read by the callers, not changed).
    """
    if isinstance(rows, RunTable):
        if rows._runs is None:
            rows._runs = _split_runs(rows)
        return list(rows._runs)
    return _split_runs(rows)


def _split_runs(rows: Iterable[dict]) -> list[Run]:
    missing = object()
    raw: dict[tuple, list[int]] = {}
    rows = list(rows)
    for i, r in enumerate(rows):
        raw.setdefault(tuple(r.get(c, missing) for c in RUN_COLUMNS), []).append(i)
    grouped: dict[tuple, list[list[int]]] = {}
    keys: dict[tuple, dict] = {}
    for values, index in raw.items():
        key = {c: k for c, v in zip(RUN_COLUMNS, values, strict=True)
               if v is not missing and (k := _key(v)) is not None}  # fmt: skip
        ident = tuple(sorted(key.items(), key=lambda kv: kv[0]))
        keys.setdefault(ident, key)
        grouped.setdefault(ident, []).append(index)
    runs = []
    for ident, parts in grouped.items():
        # Groups of one run written differently ("3" and 3) keep the table's row order.
        index = parts[0] if len(parts) == 1 else sorted(i for part in parts for i in part)
        runs.append(Run(keys[ident], [rows[i] for i in index]))
    return runs


def group_runs(runs: Iterable[Run]) -> dict[tuple, list[Run]]:
    """Runs by :data:`GROUP_COLUMNS` (absent columns as ``None``), in first-seen order."""
    out: dict[tuple, list[Run]] = {}
    for run in runs:
        out.setdefault(tuple(run.key.get(c) for c in GROUP_COLUMNS), []).append(run)
    return out


def _pair_id(run: Run) -> tuple:
    return (run.key.get("suite"), run.key.get("seed"))


def default_checkpoints(budget: int) -> tuple[int, ...]:
    """Budgets reported when none are given: 5, 10, 20, 40, ... below ``budget``, and it."""
    out, c = [], 5
    while c < budget:
        out.append(c)
        c *= 2
    return (*out, budget)


def _pc(fraction: float) -> str:
    return f"{100 * fraction:g}".replace(".", "_")


def _put(rec: dict, name: str, triple) -> None:
    est, lo, hi = (None if v is None or math.isnan(v) else float(v) for v in triple)
    rec[name], rec[f"{name}_lo"], rec[f"{name}_hi"] = est, lo, hi


def _present(runs: list[Run], metric: str) -> bool:
    if metric in CURVE_METRICS:
        return any(not np.isnan(r.curves[metric]).all() for r in runs)
    return any(not math.isnan(r.values[metric]) for r in runs)


def summarise(
    rows: Iterable[dict],
    checkpoints: Sequence[int] | None = None,
    targets: Sequence[float] = (0.8, 0.9, 0.95),
    ceiling_fraction: float = 0.95,
    n_boot: int = 2000,
    seed: int = 0,
    level: float = 0.95,
) -> list[dict]:
    """One tidy record per (scenario, regime, test_regime, oracle, learner, strategy).

    Works on the full results table and on older ones with only some of its columns; a metric
    whose column is missing (or empty) is ``None`` in every record and listed in ``absent``.
    Each ``NAME`` below with an interval also has ``NAME_lo`` and ``NAME_hi``: the percentile
    bootstrap interval (``level``, ``n_boot`` resamples of the runs, seeded by ``seed``).

    Notes
    -----
    A record's fields:

    scenario, regime, test_regime, oracle, learner, strategy
        The group (``None`` where the table has no such column).
    runs, budget
        Runs summarised; the largest answer count of any of them.
    accuracy_at_C, accuracy_answers_at_C, balanced_accuracy_at_C
        Mean held-out accuracy after ``C`` answers, for each checkpoint ``C``: against the
        person's slip-free names, against their answers (slips included), balanced over
        classes. With interval.
    auc, auc_answers, balanced_auc
        Mean :func:`normalised_auc` over the budget. With interval.
    ceiling
        Mean accuracy of the same learner with every pool object answered. With interval.
    accuracy_at_0, before_of_ceiling
        Mean accuracy before any answer, of a pre-trained learner (``None`` for learners
        that start from nothing), and the mean of its ratio to each run's ceiling. With
        interval.
    answers_to_ceiling, reached_ceiling, answers_to_ceiling_all
        Answers to reach ``ceiling_fraction`` of the run's own ceiling: the median over the
        runs that got there within the budget, the share that did (with interval), and the
        median over all runs with censored ones counted as beyond the budget (``None`` when
        half or more never got there).
    answers_to_P, reached_P, answers_to_P_all
        The same for each absolute accuracy target, ``P`` its percentage (``answers_to_90``).
        Computed against the slip-free names (``accuracy``).
    person_seconds_to_ceiling
        Median, over the runs that reached ``ceiling_fraction`` of the ceiling, of the
        person's cumulative response time when they did.
    deficiency
        :func:`deficiency` of the mean accuracy curve against random sampling with the same
        learner, paired by seed within (scenario, regime, test_regime, oracle); ``None`` if the
        table has no random runs to pair with. With interval.
    auc_vs_random
        Mean paired difference of the run's AUC and its random twin's (same seed). With
        interval.
    classes_discovered
        Mean number of distinct names among the answers, at the budget. With interval.
    person_agreement
        Mean share of the pool's answers equal to the person's own slip-free names: the bound
        no learner scored against those names can be sure to beat. With interval.
    person_seconds
        Mean cumulative response time of the person over the budget, seconds. With interval.
    absent
        Metrics the table does not have.
    """
    from threadpoolctl import threadpool_limits

    # Its bootstrap products are small: BLAS threads cost more than they save (a paired
    # deficiency interval took 5-7x longer with two threads than with one).
    with threadpool_limits(limits=1):
        return _summarise(rows, checkpoints, targets, ceiling_fraction, n_boot, seed, level)


def _summarise(rows, checkpoints, targets, ceiling_fraction, n_boot, seed, level) -> list[dict]:
    runs = runs_of(rows)
    groups = group_runs(runs)
    targets = tuple(float(t) for t in targets)
    boot = {"n_boot": n_boot, "level": level, "seed": seed}
    # Random runs to pair with: (pair columns, learner) -> {(suite, seed): run}.
    randoms: dict[tuple, dict[tuple, Run]] = {}
    for g, rs in groups.items():
        if g[GROUP_COLUMNS.index("strategy")] == "random":
            randoms[(*g[:4], g[4])] = {_pair_id(r): r for r in rs}
    out = []
    for g, rs in groups.items():
        budget = max(r.budget for r in rs)
        grid = np.arange(1, budget + 1)
        cps = tuple(checkpoints) if checkpoints is not None else default_checkpoints(budget)
        rec: dict = dict(zip(GROUP_COLUMNS, g, strict=True))
        rec["runs"], rec["budget"] = len(rs), budget
        # A learner that starts from nothing has no accuracy before its answers: not absent.
        absent = [m for m in (*CURVE_METRICS, *RUN_METRICS)
                  if m != "accuracy_before" and not _present(rs, m)]  # fmt: skip
        rec["absent"] = absent
        for metric, auc_name in (
            ("accuracy", "auc"), ("accuracy_answers", "auc_answers"),
            ("balanced_accuracy", "balanced_auc"),
        ):  # fmt: skip
            have = metric not in absent
            for c in cps:
                vals = [r.at(metric, c) for r in rs]
                _put(rec, f"{metric}_at_{c}", bootstrap_ci(vals, **boot) if have else (None,) * 3)
            aucs = [r.auc(metric) for r in rs]
            _put(rec, auc_name, bootstrap_ci(aucs, **boot) if have else (None,) * 3)
        # Answers to reach targets: relative to the run's ceiling, then absolute.
        acc_ok = "accuracy" not in absent
        have_ceiling = acc_ok and "ceiling" not in absent
        _put(rec, "ceiling",
             bootstrap_ci([r.values["ceiling"] for r in rs], **boot) if have_ceiling
             else (None,) * 3)  # fmt: skip
        before = [r.values["accuracy_before"] for r in rs]
        have_before = acc_ok and all(math.isfinite(v) for v in before)
        _put(rec, "accuracy_at_0", bootstrap_ci(before, **boot) if have_before else (None,) * 3)
        _put(rec, "before_of_ceiling",
             bootstrap_ci([b / max(r.values["ceiling"], 1e-12) for b, r in zip(before, rs,
                                                                                strict=True)],
                          **boot) if have_before and have_ceiling else (None,) * 3)  # fmt: skip
        rec["ceiling_fraction"] = ceiling_fraction
        reach = {
            "ceiling": [
                answers_to_fraction_of_ceiling(
                    r.n_answers, r.curves["accuracy"], r.values["ceiling"], ceiling_fraction
                )
                for r in rs
            ]
            if have_ceiling
            else None
        }
        for t in targets:
            reach[_pc(t)] = (
                [answers_to_reach(r.n_answers, r.curves["accuracy"], t) for r in rs]
                if acc_ok
                else None
            )
        for name, hits in reach.items():
            if hits is None:
                rec[f"answers_to_{name}"] = rec[f"answers_to_{name}_all"] = None
                _put(rec, f"reached_{name}", (None,) * 3)
                continue
            arr = np.array(hits)
            got = arr[~np.isnan(arr)]
            rec[f"answers_to_{name}"] = float(np.median(got)) if len(got) else None
            _put(rec, f"reached_{name}", bootstrap_ci((~np.isnan(arr)).astype(float), **boot))
            med = censored_median(arr)
            rec[f"answers_to_{name}_all"] = med if math.isfinite(med) else None
        secs = None
        if reach["ceiling"] is not None and "person_seconds" not in absent:
            at = [
                float(r.on_grid("person_seconds", np.array([h]))[0])
                for r, h in zip(rs, reach["ceiling"], strict=True)
                if not math.isnan(h)
            ]
            at = [s for s in at if not math.isnan(s)]
            secs = float(np.median(at)) if at else None
        rec["person_seconds_to_ceiling"] = secs
        # Against random with the same learner, paired by seed.
        twins = randoms.get((*g[:4], g[4]), {})
        pairs = [(r, twins[_pair_id(r)]) for r in rs if _pair_id(r) in twins]
        if pairs and acc_ok:
            s = np.vstack([r.on_grid("accuracy", grid) for r, _ in pairs])
            q = np.vstack([t.on_grid("accuracy", grid) for _, t in pairs])
            _put(rec, "deficiency", deficiency_ci(s, q, **boot))
            a = [r.auc("accuracy", budget) for r, _ in pairs]
            b = [t.auc("accuracy", budget) for _, t in pairs]
            _put(rec, "auc_vs_random", paired_bootstrap_ci(a, b, **boot))
        else:
            _put(rec, "deficiency", (None,) * 3)
            _put(rec, "auc_vs_random", (None,) * 3)
        for metric in ("classes_discovered", "person_seconds"):
            vals = [r.on_grid(metric, np.array([r.budget]))[0] for r in rs]
            _put(rec, metric, bootstrap_ci(vals, **boot) if metric not in absent else (None,) * 3)
        _put(rec, "person_agreement",
             bootstrap_ci([r.values["person_agreement"] for r in rs], **boot)
             if "person_agreement" not in absent else (None,) * 3)  # fmt: skip
        out.append(rec)
    return out
