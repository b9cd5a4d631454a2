"""Metrics on hand-computed curves: every expected value below is worked out in the comments."""

import math

import numpy as np
import pytest

from colourgym.bench import (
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
    summarise,
    summarise_runs,
)

N = np.array([1, 2, 3, 4])
ACC = np.array([0.2, 0.95, 0.85, 0.97])


def test_accuracy_at_exact_counts_only():
    assert accuracy_at(N, ACC, 3) == 0.85
    assert accuracy_at(N[::-1], ACC[::-1], 3) == 0.85  # order of the rows does not matter
    assert math.isnan(accuracy_at(N, ACC, 10))  # the curve stopped earlier
    assert math.isnan(accuracy_at(N, [0.2, np.nan, 0.85, 0.97], 2))  # a missing value


def test_answers_to_reach_first_crossing_and_censoring():
    assert answers_to_reach(N, ACC, 0.9) == 2  # first reached at 2, even though 3 dips below
    assert answers_to_reach(N, ACC, 0.2) == 1  # reached at the first answer
    assert math.isnan(answers_to_reach(N, ACC, 0.99))  # censored at the budget
    assert answers_to_reach(N, [np.nan, np.nan, 0.91, 0.5], 0.9) == 3  # nan never reaches
    # A tie is a hit: 27 of 30 right reaches 90 %, and so does 0.95 * 0.8 against 0.76.
    assert answers_to_reach([1, 2], [26 / 30, 27 / 30], 0.9) == 2
    assert answers_to_reach([5], [0.76], 0.95 * 0.8) == 5
    assert math.isnan(answers_to_reach(N, ACC, float("nan")))


def test_answers_to_fraction_of_ceiling():
    n, acc = [1, 2, 3, 4], [0.5, 0.7, 0.76, 0.8]
    assert answers_to_fraction_of_ceiling(n, acc, 0.8, 0.95) == 3  # 0.95 * 0.8 = 0.76
    assert answers_to_fraction_of_ceiling(n, acc, 0.8, 1.0) == 4
    assert math.isnan(answers_to_fraction_of_ceiling(n, acc, 0.9, 0.95))  # 0.855: never
    assert math.isnan(answers_to_fraction_of_ceiling(n, acc, float("nan")))


def test_normalised_auc_is_the_mean_of_the_step_curve():
    assert normalised_auc([1, 2, 3], [0.2, 0.4, 0.6]) == pytest.approx(0.4)
    # Recorded at 1 and 3 only: 0.2 holds at 2, so (0.2 + 0.2 + 0.6) / 3.
    assert normalised_auc([1, 3], [0.2, 0.6]) == pytest.approx(1 / 3)
    assert normalised_auc([1, 2, 3], [0.2, np.nan, 0.6]) == pytest.approx(1 / 3)
    assert normalised_auc([1, 2, 3], [0.2, 0.4, 0.6], budget=2) == pytest.approx(0.3)
    assert math.isnan(normalised_auc([1, 2, 3], [0.2, 0.4, 0.6], budget=5))  # stops early
    assert math.isnan(normalised_auc([], []))
    assert normalised_auc([1], [0.7]) == pytest.approx(0.7)


def test_deficiency_baram_2004():
    # acc_max = random's last value 0.9; (0.4 + 0.1 + 0) / (0.6 + 0.3 + 0) = 5 / 9.
    assert deficiency([0.5, 0.8, 0.9], [0.3, 0.6, 0.9]) == pytest.approx(5 / 9)
    assert deficiency([0.3, 0.6, 0.9], [0.3, 0.6, 0.9]) == pytest.approx(1.0)
    # Slower than random: (0.7 + 0.5 + 0) / 0.9 = 4 / 3.
    assert deficiency([0.2, 0.4, 0.9], [0.3, 0.6, 0.9]) == pytest.approx(4 / 3)
    assert math.isnan(deficiency([0.5, 0.6], [0.5, 0.5]))  # random is flat
    with pytest.raises(ValueError):
        deficiency([0.5], [0.5, 0.6])


def test_deficiency_ci_uses_mean_curves():
    s = np.array([[0.2, 0.9, 0.9, 1.0], [0.4, 0.7, 0.95, 0.95]])
    r = np.array([[0.2, 0.5, 0.8, 0.9], [0.4, 0.5, 0.6, 0.7]])
    # Mean curves: margin 0.3 0.8 0.925 0.975, random 0.3 0.5 0.7 0.8; acc_max 0.8:
    # (0.5 + 0 - 0.125 - 0.175) / (0.5 + 0.3 + 0.1 + 0) = 0.2 / 0.9.
    est, lo, hi = deficiency_ci(s, r, n_boot=500, seed=1)
    assert est == pytest.approx(2 / 9)
    # Seed 0 alone: (0.7 + 0 + 0 - 0.1) / (0.7 + 0.4 + 0.1) = 0.5; seed 1 alone:
    # (0.3 + 0 - 0.25 - 0.25) / (0.3 + 0.2 + 0.1 + 0) = -1 / 3. Resamples lie between.
    assert -1 / 3 - 1e-9 <= lo <= est <= hi <= 0.5 + 1e-9
    assert all(math.isnan(v) for v in deficiency_ci(s * np.nan, r))


def test_bootstrap_ci():
    est, lo, hi = bootstrap_ci([0.5, 0.5, 0.5])
    assert (est, lo, hi) == (0.5, 0.5, 0.5)
    est, lo, hi = bootstrap_ci([1.0, 2.0, 3.0, 4.0], n_boot=4000, seed=3)
    assert est == 2.5 and 1.0 <= lo < est < hi <= 4.0
    assert bootstrap_ci([1.0, 2.0, 3.0, 4.0], seed=3) == bootstrap_ci([1.0, 2.0, 3.0, 4.0], seed=3)
    seven = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 9.0]
    assert bootstrap_ci(seven, n_boot=50, seed=3) != bootstrap_ci(seven, n_boot=50, seed=4)
    # One run: no spread to resample.
    assert bootstrap_ci([0.7]) == (0.7, 0.7, 0.7)
    assert all(math.isnan(v) for v in bootstrap_ci([]))
    assert math.isnan(bootstrap_ci([0.5, np.nan])[0])
    # Curves: a band point by point.
    est, lo, hi = bootstrap_ci(np.array([[0.1, 0.5], [0.3, 0.5]]), seed=0)
    assert est.tolist() == pytest.approx([0.2, 0.5])
    assert lo[1] == hi[1] == 0.5 and lo[0] >= 0.1 and hi[0] <= 0.3
    # A statistic of paired arrays (here: a median, with nan skipped).
    est, lo, hi = bootstrap_ci(([1.0, np.nan, 3.0],), lambda a: np.nanmedian(a), seed=0)
    assert est == 2.0 and 1.0 <= lo <= hi <= 3.0


def test_paired_bootstrap_ci():
    b = np.array([0.5, 0.6, 0.7])
    assert paired_bootstrap_ci(b + 0.1, b) == pytest.approx((0.1, 0.1, 0.1))
    est, lo, hi = paired_bootstrap_ci([0.9, 0.8, np.nan], [0.7, 0.7, 0.7], seed=2)
    assert est == pytest.approx(0.15)  # the pair with a missing value is dropped
    assert 0.1 - 1e-12 <= lo <= hi <= 0.2 + 1e-12


def test_censored_median():
    assert censored_median([3, np.nan, 5]) == 5  # median of 3, 5, beyond
    assert censored_median([2, 4]) == 3
    assert censored_median([3, np.nan]) == math.inf  # half never got there
    assert math.isnan(censored_median([]))


def test_confusion_matrix():
    cm = confusion_matrix(["red", "red", "blue"], ["red", "blue", "blue"], ["blue", "red"])
    assert cm.tolist() == [[1, 0], [1, 1]]
    with pytest.raises(ValueError, match="pink"):
        confusion_matrix(["pink"], ["red"], ["red"])


# --- summaries of a hand-made results table ----------------------------------------------

CURVES = {  # (strategy, seed): accuracy after answers 1..4
    ("random", 0): [0.2, 0.5, 0.8, 0.9],
    ("random", 1): [0.4, 0.5, 0.6, 0.7],  # never reaches 0.9: censored
    ("margin", 0): [0.2, 0.9, 0.9, 1.0],
    ("margin", 1): [0.4, 0.7, 0.95, 0.95],
}
CEILING = {0: 1.0, 1: 0.8}
AGREEMENT = {0: 0.9, 1: 0.8}
CLASSES = {
    ("random", 0): [1, 2, 3, 3], ("random", 1): [1, 1, 2, 4],
    ("margin", 0): [1, 2, 3, 4], ("margin", 1): [1, 2, 3, 4],
}  # fmt: skip
SECONDS = {0: [2, 4, 6, 8], 1: [3, 6, 9, 12]}


def full_rows():
    rows = []
    for (strategy, seed), acc in CURVES.items():
        for i, a in enumerate(acc):
            rows.append({
                "suite": "hand", "scenario": "webcam", "regime": "indoor",
                "test_regime": "indoor", "oracle": "person", "learner": "paper-knn",
                "strategy": strategy, "seed": seed, "n_answers": i + 1, "accuracy": a,
                "accuracy_answers": a - 0.1, "balanced_accuracy": a,
                "classes_discovered": CLASSES[strategy, seed][i],
                "person_seconds": SECONDS[seed][i], "ceiling": CEILING[seed],
                "person_agreement": AGREEMENT[seed],
            })  # fmt: skip
    return rows


OLD_COLUMNS = ("suite", "scenario", "oracle", "learner", "strategy", "seed", "n_answers",
               "accuracy", "balanced_accuracy")  # fmt: skip


@pytest.fixture(scope="module")
def summary():
    recs = summarise(full_rows(), checkpoints=(2, 4), n_boot=300, seed=0)
    return {r["strategy"]: r for r in recs}


def test_summary_groups_and_checkpoints(summary):
    assert set(summary) == {"random", "margin"}
    m, r = summary["margin"], summary["random"]
    assert (m["scenario"], m["regime"], m["test_regime"], m["oracle"], m["learner"]) == (
        "webcam", "indoor", "indoor", "person", "paper-knn",
    )  # fmt: skip
    assert m["runs"] == 2 and m["budget"] == 4 and m["absent"] == []
    assert r["accuracy_at_2"] == pytest.approx(0.5)  # (0.5 + 0.5) / 2
    assert r["accuracy_at_2_lo"] == r["accuracy_at_2_hi"] == pytest.approx(0.5)
    assert m["accuracy_at_2"] == pytest.approx(0.8)  # (0.9 + 0.7) / 2
    assert 0.7 - 1e-9 <= m["accuracy_at_2_lo"] <= 0.8 <= m["accuracy_at_2_hi"] <= 0.9 + 1e-9
    assert m["accuracy_answers_at_4"] == pytest.approx(0.875)  # (0.9 + 0.85) / 2
    assert r["auc"] == pytest.approx(0.575)  # means 0.6 and 0.55
    assert m["auc"] == pytest.approx(0.75)  # both 3.0 / 4
    assert r["auc_answers"] == pytest.approx(0.475)


def test_summary_answers_to_targets_with_censoring(summary):
    m, r = summary["margin"], summary["random"]
    # 90 %: random reached at 4 on seed 0, never on seed 1.
    assert r["answers_to_90"] == 4 and r["reached_90"] == 0.5
    assert r["answers_to_90_all"] is None  # median of (4, beyond) is beyond the budget
    assert m["answers_to_90"] == 2.5 and m["reached_90"] == 1.0 and m["answers_to_90_all"] == 2.5
    assert r["answers_to_80"] == 3 and m["answers_to_80"] == 2.5
    assert r["answers_to_95"] is None and r["reached_95"] == 0.0
    assert m["answers_to_95"] == 3.5 and m["reached_95"] == 1.0  # seed 0 at 4, seed 1 at 3
    # 95 % of the ceiling: seed 0 needs 0.95, seed 1 needs 0.76.
    assert r["answers_to_ceiling"] is None and r["reached_ceiling"] == 0.0
    assert m["answers_to_ceiling"] == 3.5 and m["reached_ceiling"] == 1.0  # at 4 and at 3
    assert m["ceiling"] == pytest.approx(0.9)
    # The person's time when margin got there: 8 s (seed 0, answer 4), 9 s (seed 1, answer 3).
    assert m["person_seconds_to_ceiling"] == 8.5 and r["person_seconds_to_ceiling"] is None


def test_summary_against_random(summary):
    m, r = summary["margin"], summary["random"]
    assert m["deficiency"] == pytest.approx(2 / 9)  # see test_deficiency_ci_uses_mean_curves
    assert r["deficiency"] == pytest.approx(1.0)
    assert m["auc_vs_random"] == pytest.approx(0.175)  # mean of 0.15 and 0.2
    assert 0.15 - 1e-9 <= m["auc_vs_random_lo"] <= m["auc_vs_random_hi"] <= 0.2 + 1e-9
    assert r["auc_vs_random"] == 0.0


def test_summary_person_and_classes(summary):
    m, r = summary["margin"], summary["random"]
    assert r["classes_discovered"] == 3.5 and m["classes_discovered"] == 4.0
    assert m["person_seconds"] == 10.0  # 8 and 12
    assert m["person_agreement"] == pytest.approx(0.85)


def test_summary_of_an_older_table_reports_missing_metrics_as_absent():
    rows = [{k: r[k] for k in OLD_COLUMNS} for r in full_rows()]
    recs = {r["strategy"]: r for r in summarise(rows, checkpoints=(2,), n_boot=50)}
    m = recs["margin"]
    assert m["regime"] is None and m["test_regime"] is None
    assert set(m["absent"]) == {"accuracy_answers", "classes_discovered", "person_seconds",
                                "ceiling", "person_agreement"}  # fmt: skip
    for name in ("ceiling", "answers_to_ceiling", "reached_ceiling", "auc_answers",
                 "person_agreement", "person_seconds", "classes_discovered",
                 "accuracy_answers_at_2", "person_seconds_to_ceiling"):  # fmt: skip
        assert m[name] is None, name
    assert m["answers_to_90"] == 2.5 and m["deficiency"] == pytest.approx(2 / 9)


def test_summary_reads_csv_strings_and_default_checkpoints():
    rows = [{k: str(v) for k, v in r.items()} for r in full_rows()]
    recs = summarise(rows, n_boot=50)
    m = next(r for r in recs if r["strategy"] == "margin")
    assert m["accuracy_at_4"] == pytest.approx(0.975) and m["answers_to_90"] == 2.5
    assert not any(k.startswith("accuracy_at_5") for k in m)  # checkpoints stop at the budget


def test_summary_without_random_has_no_deficiency():
    rows = [r for r in full_rows() if r["strategy"] == "margin"]
    (m,) = summarise(rows, n_boot=50)
    assert m["deficiency"] is None and m["auc_vs_random"] is None


def test_summary_run_that_reaches_at_the_first_answer():
    rows = [{"learner": "l", "strategy": "s", "seed": 0, "n_answers": n, "accuracy": 0.95}
            for n in (1, 2)]  # fmt: skip
    (rec,) = summarise(rows, n_boot=10)
    assert rec["answers_to_90"] == 1 and rec["answers_to_95"] == 1 and rec["reached_95"] == 1.0


def test_resample_counts_are_drawn_once_and_read_only():
    from colourgym.bench._metrics import _resample_counts

    counts = _resample_counts(7, 300, 5)
    assert _resample_counts(7, 300, 5) is counts  # kept for the next group and metric
    assert not counts.flags.writeable
    np.testing.assert_array_equal(counts.sum(axis=1), 7)  # each resample draws 7 runs
    fresh = np.random.default_rng(5).integers(0, 7, size=(300, 7))
    expected = np.stack([np.bincount(row, minlength=7) for row in fresh])
    np.testing.assert_array_equal(counts, expected)


@pytest.mark.parametrize("seed", range(6))
def test_percentile_interval_with_and_without_missing_values(seed):
    from colourgym.bench._metrics import _percentiles

    rng = np.random.default_rng(seed)
    stats = rng.random((400, 6))
    if seed % 2:
        stats[rng.random((400, 6)) < 0.1] = np.nan  # resamples with nothing to average
    stats[:, 2] = np.nan  # a column no resample could compute
    lo, hi = _percentiles(stats, 0.9)
    for j in range(6):
        column = stats[:, j][~np.isnan(stats[:, j])]
        if not len(column):
            assert np.isnan(lo[j]) and np.isnan(hi[j])
            continue
        # numpy's linear percentiles of the column's values, one column at a time
        tail = 100 * (1 - 0.9) / 2
        assert (lo[j], hi[j]) == tuple(np.percentile(column, [tail, 100 - tail]))


def test_runs_are_the_rows_whose_identity_agrees_however_it_is_written():
    """A run's rows, grouped by their identity columns as read (``"3"``, 3 and 3.0 one seed).

    Against grouping each row on its own: the same runs, keys, order and curves.
    """
    from colourgym.bench._metrics import RUN_COLUMNS, _key, runs_of

    rng = np.random.default_rng(0)
    rows = []
    for i in range(300):
        seed = int(rng.integers(0, 4))
        written = [seed, str(seed), float(seed)][int(rng.integers(0, 3))]
        row = {"learner": ["knn", "gnb"][int(rng.integers(0, 2))], "seed": written,
               "n_answers": int(rng.integers(1, 6)), "accuracy": float(rng.random()),
               "ceiling": 0.9 if i % 7 == 0 else None}  # fmt: skip
        if i % 5:
            row["regime"] = "noon"
        rows.append(row)
    runs = runs_of(rows)
    # The definition, row by row.
    want: dict[tuple, list[dict]] = {}
    for r in rows:
        key = {c: _key(r[c]) for c in RUN_COLUMNS if c in r and _key(r[c]) is not None}
        want.setdefault(tuple(sorted(key.items())), []).append(r)
    assert [tuple(sorted(run.key.items())) for run in runs] == list(want)
    for run, members in zip(runs, want.values(), strict=True):
        ordered = sorted(members, key=lambda r: r["n_answers"])
        assert run.n_answers.tolist() == [r["n_answers"] for r in ordered]
        assert run.curves["accuracy"].tolist() == [r["accuracy"] for r in ordered]
        ceilings = [r["ceiling"] for r in ordered if r["ceiling"] is not None]
        if ceilings:
            assert run.values["ceiling"] == ceilings[0]
        else:
            assert np.isnan(run.values["ceiling"])


@pytest.mark.parametrize(
    "n_answers, accuracy",
    [
        ([1, 2, 3, 4], [0.2, 0.95, 0.85, 0.97]),  # every answer recorded: read directly
        ([4, 1, 3, 2], [0.97, 0.2, 0.85, 0.95]),  # the same, rows out of order
        ([1, 2, 3, 4], [0.2, np.nan, 0.85, 0.97]),  # a missing value
        ([1, 3, 4, 6], [0.2, 0.5, 0.85, 0.97]),  # counts skipped: the step curve
        ([2, 3, 4, 5], [0.3, 0.5, 0.85, 0.97]),  # starting after the first answer
    ],
)
def test_a_runs_values_are_the_metric_functions(n_answers, accuracy):
    from colourgym.bench._metrics import runs_of, step_values

    rows = [{"seed": 0, "learner": "knn", "n_answers": n, "accuracy": a}
            for n, a in zip(n_answers, accuracy, strict=True)]  # fmt: skip
    (run,) = runs_of(rows)
    n, acc = run.n_answers, run.curves["accuracy"]
    for c in range(0, 8):
        np.testing.assert_array_equal(run.at("accuracy", c), accuracy_at(n, acc, c))
    for budget in (None, 3, 4, 6, 7):
        np.testing.assert_array_equal(run.auc("accuracy", budget), normalised_auc(n, acc, budget))
    for grid in (np.arange(1, 5), np.arange(1, 8), np.array([2, 4]), np.array([4, 1, 3, 2])):
        np.testing.assert_array_equal(run.on_grid("accuracy", grid), step_values(n, acc, grid))


def test_summarise_runs_is_summarise_without_a_suite_and_says_so():
    rows = full_rows()
    with pytest.warns(DeprecationWarning, match="summarise_runs goes in the next release"):
        old = summarise_runs(rows, checkpoints=(2, 4), n_boot=50, seed=1)
    assert old == summarise(rows, checkpoints=(2, 4), n_boot=50, seed=1)
