"""Speed of the active loop: colourgym's incremental k-NN against scikit-activeml and modAL.

A 100-question loop on a pool of 10,000 colours (3-D, 9 classes), k-NN with K = 3 and margin
sampling, all three starting from the same 3 random answers; then one query selection on a
pool of 100,000. Run:

    python benchmarks/active_loop.py [--pool 10000] [--questions 100] [--seeds 3]

modAL 0.4.2.1 needs a shim on current scikit-learn: its learners pass ``force_all_finite`` to
``check_X_y`` (renamed ``ensure_all_finite`` in scikit-learn 1.6 and removed in 1.8), and its
``utils.data`` imports pandas at module level; the shim below renames the keyword and, only if
pandas is not installed, stands in an empty pandas module (the loop uses numpy arrays only).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import platform
import sys
import time
import types

import numpy as np
from sklearn.neighbors import KNeighborsClassifier

from colourgym.learners import KNNClassifier, pool_posteriors
from colourgym.strategies import make_strategy


def make_data(n_pool: int, n_test: int, seed: int):
    """Nine colour blobs in sRGB 0-255 with overlap, like mean-RGB features of objects."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(30, 225, (9, 3))
    y = rng.integers(9, size=n_pool + n_test)
    X = np.clip(centres[y] + rng.normal(0, 28, (len(y), 3)), 0, 255)
    names = np.array([f"c{i}" for i in range(9)])
    return X[:n_pool], names[y[:n_pool]], X[n_pool:], names[y[n_pool:]]


def run_colourgym(X, truth, X_test, y_test, start, n_questions, seed):
    strategy = make_strategy("margin", random_state=seed)
    y = np.full(len(X), np.nan, dtype=object)
    t0 = time.perf_counter()
    pool = pool_posteriors(KNNClassifier(n_neighbors=3), X)
    for i in start:
        y[i] = truth[i]
        pool.add(i, truth[i])
    for _ in range(n_questions):
        (i,) = strategy.query(X, y, pool)
        y[i] = truth[i]
        pool.add(i, truth[i])
    elapsed = time.perf_counter() - t0
    return elapsed, _accuracy(pool.labelled_, X, truth, X_test, y_test)


def run_skactiveml(X, truth, X_test, y_test, start, n_questions, seed):
    from skactiveml.classifier import SklearnClassifier
    from skactiveml.pool import UncertaintySampling

    # scikit-activeml wants numeric labels with np.nan for missing ones.
    classes, codes = np.unique(truth, return_inverse=True)
    clf = SklearnClassifier(KNeighborsClassifier(n_neighbors=3), classes=np.arange(len(classes)),
                            random_state=seed)  # fmt: skip
    qs = UncertaintySampling(method="margin_sampling", random_state=seed)
    y = np.full(len(X), np.nan)
    t0 = time.perf_counter()
    y[start] = codes[start]
    for _ in range(n_questions):
        (i,) = qs.query(X, y, clf, fit_clf=True)
        y[i] = codes[i]
    elapsed = time.perf_counter() - t0
    return elapsed, _accuracy(~np.isnan(y), X, truth, X_test, y_test)


def _modal_shim():
    if "pandas" not in sys.modules and importlib.util.find_spec("pandas") is None:
        stub = types.ModuleType("pandas")
        stub.DataFrame = type("DataFrame", (), {})
        stub.Series = type("Series", (), {})
        sys.modules["pandas"] = stub
    import modAL.models.learners as learners
    import sklearn.utils

    def check_X_y(*args, force_all_finite=True, **kwargs):
        return sklearn.utils.check_X_y(*args, ensure_all_finite=force_all_finite, **kwargs)

    learners.check_X_y = check_X_y


def run_modal(X, truth, X_test, y_test, start, n_questions, seed):
    _modal_shim()
    from modAL.models import ActiveLearner
    from modAL.uncertainty import margin_sampling

    labelled = np.zeros(len(X), dtype=bool)
    t0 = time.perf_counter()
    labelled[start] = True
    learner = ActiveLearner(KNeighborsClassifier(n_neighbors=3), query_strategy=margin_sampling,
                            X_training=X[start], y_training=truth[start])  # fmt: skip
    for _ in range(n_questions):
        # modAL queries from the pool it is given: the unlabelled rows, copied each time.
        rest = np.flatnonzero(~labelled)
        q, _ = learner.query(X[rest])
        i = rest[int(np.asarray(q).ravel()[0])]
        labelled[i] = True
        learner.teach(X[i : i + 1], truth[i : i + 1])
    elapsed = time.perf_counter() - t0
    return elapsed, _accuracy(labelled, X, truth, X_test, y_test)


def _accuracy(labelled, X, truth, X_test, y_test):
    model = KNeighborsClassifier(n_neighbors=3).fit(X[labelled], truth[labelled])
    return float(np.mean(model.predict(X_test) == y_test))


def selection_time(n_pool: int, n_answers: int = 100, reps: int = 30, seed: int = 0):
    """Median ms of one answer update plus one margin query on a pool of ``n_pool``."""
    X, truth, _, _ = make_data(n_pool, 1, seed)
    rng = np.random.default_rng(seed)
    y = np.full(n_pool, np.nan, dtype=object)
    pool = pool_posteriors(KNNClassifier(n_neighbors=3), X)
    for i in rng.choice(n_pool, n_answers, replace=False):
        y[i] = truth[i]
        pool.add(i, truth[i])
    strategy = make_strategy("margin", random_state=seed)
    query, update = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        (i,) = strategy.query(X, y, pool)
        t1 = time.perf_counter()
        y[i] = truth[i]
        pool.add(i, truth[i])
        t2 = time.perf_counter()
        query.append(t1 - t0)
        update.append(t2 - t1)
    return 1e3 * float(np.median(query)), 1e3 * float(np.median(update))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pool", type=int, default=10_000)
    parser.add_argument("--questions", type=int, default=100)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--large-pool", type=int, default=100_000)
    args = parser.parse_args(argv)

    runners = {"colourgym": run_colourgym, "scikit-activeml": run_skactiveml, "modAL": run_modal}
    records = []
    for seed in range(args.seeds):
        X, truth, X_test, y_test = make_data(args.pool, 2000, seed)
        start = np.random.default_rng(seed + 1000).choice(args.pool, 3, replace=False)
        for name, run in runners.items():
            elapsed, acc = run(X, truth, X_test, y_test, start, args.questions, seed)
            records.append({"library": name, "seed": seed, "seconds": elapsed, "accuracy": acc})
            print(f"seed {seed} {name:16s} {1e3 * elapsed:8.1f} ms  accuracy {acc:.3f}")
    summary = {}
    for name in runners:
        rows = [r for r in records if r["library"] == name]
        summary[name] = {
            "median_ms": 1e3 * float(np.median([r["seconds"] for r in rows])),
            "mean_accuracy": float(np.mean([r["accuracy"] for r in rows])),
        }
    base = summary["colourgym"]["median_ms"]
    for s in summary.values():
        s["ratio_to_colourgym"] = s["median_ms"] / base
    q_ms, u_ms = selection_time(args.large_pool)
    import modAL  # noqa: F401  (imported by the shim above)
    import skactiveml
    import sklearn

    out = {
        "loop": {"pool": args.pool, "questions": args.questions, "k": 3, "strategy": "margin",
                 "seeds": args.seeds, "summary": summary},
        "large_pool": {"pool": args.large_pool, "query_ms": q_ms, "update_ms": u_ms},
        "machine": {"python": platform.python_version(), "processor": platform.processor(),
                    "machine": platform.machine()},
        "versions": {"numpy": np.__version__, "scikit-learn": sklearn.__version__,
                     "scikit-activeml": skactiveml.__version__, "modAL": "0.4.2.1"},
    }  # fmt: skip
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
