"""The seed paper's protocol in simulation: webcam cards, 614 answers, the K sweep, Table I.

The webcam is a laptop's: one room and one lamp through a session (a seed), and the camera's
automatic white balance (grey world, on the frame) and exposure. The K the protocol picks is
reported over many sessions, beside the paper's one.

Then the question the paper did not ask: had the robot chosen which of the 614 objects to ask
about, how many answers would it have needed to reach the same accuracy? Both object
distributions are run: ``prototypes`` (everyday objects near the nine colours' prototypes, as
the paper's people showed) and ``uniform`` (cards over the whole colour range).
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np

from colourgym.bench._dataset import collect
from colourgym.bench._metrics import TOLERANCE, confusion_matrix, summarise
from colourgym.envs._objects import ObjectSource, ObsMode
from colourgym.learners._incremental import PaperKNNPath
from colourgym.learners._knn import PaperKNNClassifier
from colourgym.optics._camera import CameraModel
from colourgym.oracle._registry import make_oracle
from colourgym.scene._lighting import LAMPS
from colourgym.scene._scenarios import make_scenario
from colourgym.scene._webcam import session_lamp
from colourgym.strategies._strategies import make_strategy, teacher_order
from colourgym.utils._errors import ColourGymError
from colourgym.utils._progress import Progress
from colourgym.utils._seeding import spawn_streams

#: The paper's nine classes in the order of its Table I.
PAPER_CLASSES = ("grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow")

#: Table I as printed in the copy of the paper we have (rows actual, columns predicted): only
#: 14 of its 30 test instances survive there (12 greys right, one orange called red, one red
#: called brown); the rest of the diagonal is blank. Two errors in 30 is 93.3 %, consistent
#: with the "above 90 %" the text reports.
PAPER_TABLE_ONE = [[0] * 9 for _ in range(9)]
PAPER_TABLE_ONE[0][0] = 12
PAPER_TABLE_ONE[4][5] = 1
PAPER_TABLE_ONE[5][2] = 1

#: What the paper reports, for the side-by-side table.
PAPER_FIGURES = {
    "n_train": 614,
    "n_classes": 9,
    "split": "3:1, random",
    "k_values": [1, 10],
    "best_k": 2,
    "used_k": 3,
    "validation_accuracy": "over 90 %",
    "n_test": 30,
    "test_accuracy": "above 90 %",
    "test_errors": 2,
    "accuracy_target": 0.9,
    "table_one_as_printed": PAPER_TABLE_ONE,
}

#: Object distributions the study runs: the paper's everyday objects, and the full range.
DISTRIBUTIONS = ("prototypes", "uniform")
_DESCRIBE = {
    "prototypes": "everyday objects near the nine prototypes",
    "uniform": "the full colour range",
    "colorchecker": "ColorChecker patches",
}


#: The webcam's lighting: ``session`` (one lamp of any kind through a session, where it
#: stands drawn once too), ``indoor`` (any lamp, drawn per card), or one lamp (placed once
#: per session).
REGIMES = ("session", "indoor", *LAMPS)

#: The webcam's white balance: ``grey-world`` (automatic, on the frame, as a laptop webcam
#: does it) or ``daylight`` (a fixed 5500 K preset).
WHITE_BALANCES = ("grey-world", "daylight")


#: How the webcam's cards are observed: the patch sampler, which computes the frame's
#: statistics for the grey-world balance analytically (``tests/render/test_camera_modes.py``
#: bounds it against images), or pyrender images.
OBS_MODES = ("features", "image")


def _check(regime: str, white_balance: str, obs_mode: ObsMode) -> None:
    if regime not in REGIMES:
        raise ColourGymError(f"unknown regime {regime!r}; valid: {', '.join(REGIMES)}")
    if white_balance not in WHITE_BALANCES:
        raise ColourGymError(
            f"unknown white_balance {white_balance!r}; valid: {', '.join(WHITE_BALANCES)}"
        )
    if obs_mode not in OBS_MODES:
        raise ColourGymError(f"unknown obs_mode {obs_mode!r}; valid: {', '.join(OBS_MODES)}")


def session_options(seed: int, regime: str = "session") -> dict:
    """The ``webcam`` scenario's lighting options of session ``seed``.

    ``session`` draws one lamp and its place from the seed's ``session`` stream; a lamp's
    name keeps that lamp, placed once per session likewise; ``indoor`` draws a lamp per card.
    """
    if regime == "indoor":
        return {"regime": "indoor"}
    lamps = LAMPS if regime == "session" else (regime,)
    return session_lamp(spawn_streams(seed).session, lamps)


def _observe(seed, paints, regime, oracle, obs_mode, counts, white_balance="grey-world",
             cache=None):  # fmt: skip
    """Objects shown, in order, from one seed: one (X, answers, names, confidence) per count.

    With a ``cache`` (a dict), a seed's objects are observed once: asking for fewer counts,
    or smaller ones in order, gives the first of those already seen.
    """
    _check(regime, white_balance, obs_mode)
    key = (seed, paints, regime, oracle, obs_mode, white_balance)
    if cache is not None and key in cache:
        person, seen_counts, seen = cache[key]
        if len(counts) <= len(seen_counts) and all(
            c == s for c, s in zip(counts, seen_counts, strict=False)
        ):
            return person, seen[: len(counts)]
    scenario = make_scenario("webcam", paints=paints, **session_options(seed, regime))
    person = make_oracle(oracle)
    streams = spawn_streams(seed)
    camera = CameraModel(white_balance=white_balance, exposure_mode="auto")
    source = ObjectSource(scenario, obs_mode, camera=camera)
    try:
        seen = [collect(source, person, streams, n)[:4] if n else None for n in counts]
    finally:
        source.close()
    if cache is not None:
        cache[key] = (person, tuple(counts), seen)
    return person, seen


def replicate_paper(
    *,
    seed: int = 0,
    paints: str = "prototypes",
    regime: str = "session",
    oracle: str = "person",
    n_train: int = 614,
    n_test: int = 30,
    obs_mode: ObsMode = "features",
    white_balance: str = "grey-world",
    cache: dict | None = None,
) -> dict:
    """Run the paper's protocol on the simulated ``webcam`` scenario.

    A person shows ``n_train`` cards to the webcam and names each (the simulated person, with
    slips); the learner stores the mean RGB of the card's pixels with the name, picks K from
    1..10 on a random 3:1 split, makes it odd, and is tested on ``n_test`` more cards. The
    webcam is a laptop's: one room, one lamp through the session, automatic white balance
    and exposure.

    Parameters
    ----------
    seed
        Run seed.
    paints
        ``"prototypes"`` (everyday objects, near the nine colours' prototypes, as the paper's
        people showed) or ``"uniform"`` (cards over the whole sRGB cube).
    regime
        The room's light, one of :data:`REGIMES`: ``"session"`` (one lamp of any kind
        through the session), ``"indoor"`` (any lamp, per card) or a lamp's name.
    oracle
        Who names the cards.
    n_train, n_test
        Instances for training and testing (the paper: 614 and 30).
    obs_mode
        ``"features"`` (the patch sampler: the card's mean RGB without rasterising, with the
        frame's statistics for the grey-world balance computed too; fast) or ``"image"``
        (pyrender frames, the mean RGB of the card's pixels).
    white_balance
        ``"grey-world"`` (the webcam's automatic white balance, on the frame) or
        ``"daylight"`` (a fixed 5500 K preset).
    cache
        A dict that keeps each seed's observed objects for other calls of this module.
    """
    if n_train < 8 or n_test < 1:
        raise ColourGymError(f"need n_train >= 8 and n_test >= 1, got {n_train}, {n_test}")
    person, (train, test) = _observe(
        seed, paints, regime, oracle, obs_mode, (n_train, n_test), white_balance, cache
    )
    terms = list(person.vocabulary.terms)
    X_train, y_train, truth_train, _ = train
    X_test, y_test, truth_test, _ = test
    model = PaperKNNClassifier(random_state=spawn_streams(seed).int_seed("learner")).fit(
        X_train, y_train
    )
    pred = model.predict(X_test)
    confusion = confusion_matrix(y_test, pred, terms)
    best_k = max(model.k_scores_, key=lambda k: (model.k_scores_[k], -k))
    return {
        "parameters": {
            "seed": seed,
            "paints": paints,
            "regime": regime,
            "oracle": oracle,
            "n_train": n_train,
            "n_test": n_test,
            "obs_mode": obs_mode,
            "white_balance": white_balance,
            "lamp": session_options(seed, regime),
        },  # fmt: skip
        "k_sweep": {int(k): float(v) for k, v in model.k_scores_.items()},
        "best_k": int(best_k),
        "used_k": int(model.k_),
        "validation_accuracy": float(model.k_scores_[best_k]),
        "classes": terms,
        "confusion": confusion.tolist(),
        "test_errors": int(confusion.sum() - np.trace(confusion)),
        "test_accuracy": float(np.mean(pred == y_test)),
        "test_accuracy_vs_noise_free_names": float(np.mean(pred == truth_test)),
        "person_agreement": float(np.mean(y_train == truth_train)),
        "train_class_counts": {t: int(np.sum(y_train == t)) for t in terms},
        "paper": PAPER_FIGURES,
    }


def active_curve(
    X_pool, answers_pool, names_pool, confidence_pool, X_eval, names_eval, *,
    strategy: str, seed: int, budget: int | None = None, stop_at: float | None = None,
    min_answers: int = 0, answers_eval=None,
) -> list[dict]:  # fmt: skip
    """One run of the paper's k-NN asking about the pool with ``strategy``.

    The streams, cold start and tie-breaks are those of the bench runner's runs of ``seed``.
    Stops after ``budget`` answers (default: the whole pool), or as soon as accuracy reaches
    ``stop_at`` with at least ``min_answers`` given.

    Returns
    -------
    list of dict
        One per answer: ``n_answers``, ``accuracy`` (against ``names_eval``),
        ``accuracy_answers`` (against ``answers_eval``, if given), ``classes_discovered``, ``k``.
    """
    streams = spawn_streams(seed)
    learner = PaperKNNClassifier(random_state=streams.int_seed("learner"))
    options: dict = {"random_state": streams.strategy}
    if strategy == "teacher":  # the person shows each colour's clearest example in turn
        options["order"] = teacher_order(names_pool, confidence_pool)
    picker = make_strategy(strategy, **options)
    X = np.asarray(X_pool, dtype=float)
    pool = PaperKNNPath(learner, X, X_eval)
    y = np.full(len(X), np.nan, dtype=object)
    names_eval = np.asarray(names_eval)
    out = []
    for n in range(1, (budget or len(X)) + 1):
        (idx,) = picker.query(X, y, pool)
        y[idx] = answers_pool[idx]
        pool.add(idx, y[idx])
        pred = pool.predict_eval()
        row = {"n_answers": n, "accuracy": float(np.mean(pred == names_eval)),
               "classes_discovered": len(pool.classes_), "k": pool.k_}  # fmt: skip
        if answers_eval is not None:
            row["accuracy_answers"] = float(np.mean(pred == np.asarray(answers_eval)))
        out.append(row)
        if stop_at is not None and n >= min_answers and row["accuracy"] >= stop_at - TOLERANCE:
            break
    return out


def active_answers(
    *,
    seed: int = 0,
    n_seeds: int = 5,
    paints: str = "prototypes",
    regime: str = "session",
    oracle: str = "person",
    strategies=("random", "margin", "entropy", "teacher"),
    n_train: int = 614,
    n_test: int = 30,
    n_eval: int = 300,
    target: float = 0.9,
    checkpoints=(10, 30, 100),
    obs_mode: ObsMode = "features",
    n_boot: int = 2000,
    white_balance: str = "grey-world",
    cache: dict | None = None,
) -> dict:
    """Answers the paper's k-NN needs, choosing what to ask, to reach the paper's accuracy.

    For each of ``n_seeds`` seeds (``seed``, ``seed + 1``, ...), the person shows ``n_train``
    objects as in :func:`replicate_paper` (the same objects for seed ``seed``), and the learner
    may ask about any of them, one at a time, with each strategy. Scored on ``n_eval`` more
    objects against the person's slip-free names. Three targets:

    - ``target``: the accuracy the paper reports (90 %);
    - ``protocol``: what the paper's protocol reaches on the same objects with all of them
      answered (the ceiling of the pool: every run reaches it by the last answer);
    - 95 % of it.

    Runs stop once they reach the highest target (after ``max(checkpoints)`` answers at least),
    so accuracy is reported at the checkpoints, not as an area under the curve. The webcam,
    its lamp and ``cache`` are as in :func:`replicate_paper`.
    """
    if n_seeds < 1 or n_train < 8 or n_eval < 1:
        raise ColourGymError(
            f"need n_seeds >= 1, n_train >= 8, n_eval >= 1; got {n_seeds}, {n_train}, {n_eval}"
        )
    rows = []
    for s in range(seed, seed + n_seeds):
        counts = (n_train, n_test, n_eval)  # the protocol's test objects are skipped
        _, (train, _, evals) = _observe(
            s, paints, regime, oracle, obs_mode, counts, white_balance, cache
        )
        X, answers, names, conf = train
        X_eval, answers_eval, names_eval, _ = evals
        full = PaperKNNPath(
            PaperKNNClassifier(random_state=spawn_streams(s).int_seed("learner")), X, X_eval
        )
        for i, a in enumerate(answers):
            full.add(i, a)
        ceiling = float(np.mean(full.predict_eval() == names_eval))
        agreement = float(np.mean(answers == names))
        for strategy in strategies:
            curve = active_curve(
                X, answers, names, conf, X_eval, names_eval, strategy=strategy, seed=s,
                stop_at=max(target, ceiling), min_answers=max(checkpoints),
                answers_eval=answers_eval,
            )  # fmt: skip
            base = {"suite": "paper", "scenario": "webcam", "regime": regime, "oracle": oracle,
                    "learner": "paper-knn", "strategy": strategy, "seed": s,
                    "ceiling": ceiling, "person_agreement": agreement}  # fmt: skip
            rows += [{**base, **{k: v for k, v in r.items() if k != "k"}} for r in curve]
    common = {"checkpoints": checkpoints, "targets": (target,), "n_boot": n_boot, "seed": seed}
    same = summarise(rows, ceiling_fraction=1.0, **common)
    near = summarise(rows, ceiling_fraction=0.95, **common)
    pc = f"{100 * target:g}".replace(".", "_")
    records = []
    for a, b in zip(same, near, strict=True):
        rec = {"strategy": a["strategy"], "runs": a["runs"]}
        for c in checkpoints:
            rec[f"accuracy_at_{c}"] = a[f"accuracy_at_{c}"]
            rec[f"accuracy_at_{c}_ci"] = [a[f"accuracy_at_{c}_lo"], a[f"accuracy_at_{c}_hi"]]
        rec["protocol_accuracy"] = a["ceiling"]
        rec["protocol_accuracy_ci"] = [a["ceiling_lo"], a["ceiling_hi"]]
        for name, src, key in (("paper", a, pc), ("protocol", a, "ceiling"),
                               ("protocol_95", b, "ceiling")):  # fmt: skip
            rec[f"answers_to_{name}"] = src[f"answers_to_{key}"]
            rec[f"reached_{name}"] = src[f"reached_{key}"]
            rec[f"answers_to_{name}_all"] = src[f"answers_to_{key}_all"]
        rec["classes_discovered_at_end"] = a["classes_discovered"]
        rec["person_agreement"] = a["person_agreement"]
        records.append(rec)
    return {
        "parameters": {
            "seed": seed,
            "n_seeds": n_seeds,
            "paints": paints,
            "regime": regime,
            "oracle": oracle,
            "strategies": list(strategies),
            "n_train": n_train,
            "n_eval": n_eval,
            "target": target,
            "checkpoints": list(checkpoints),
            "obs_mode": obs_mode,
            "white_balance": white_balance,
        },  # fmt: skip
        "strategies": records,
    }


def k_distribution(reports: list[dict]) -> dict:
    """The K the protocol chose over many sessions (:func:`replicate_paper` reports, a seed each).

    Returns how often each K was best and used, each K's validation accuracy over the
    sessions (mean, lowest, highest), the shares of sessions matching the paper (best K = 2,
    K used = 3, validation over 90 %), the test accuracies, and the lamps the sessions had.
    """
    if not reports:
        raise ColourGymError("the K distribution needs at least one session")
    ks = sorted(reports[0]["k_sweep"])
    sweeps = np.array([[r["k_sweep"][k] for k in ks] for r in reports])
    best = [r["best_k"] for r in reports]
    used = [r["used_k"] for r in reports]
    val = np.array([r["validation_accuracy"] for r in reports])
    test = np.array([r["test_accuracy"] for r in reports])
    lamps = [r["parameters"]["lamp"]["regime"] for r in reports]
    n = len(reports)
    return {
        "seeds": [r["parameters"]["seed"] for r in reports],
        "best_k": {k: best.count(k) for k in ks},
        "used_k": {k: used.count(k) for k in ks},
        "sweep_mean": dict(zip(ks, sweeps.mean(axis=0).tolist(), strict=True)),
        "sweep_min": dict(zip(ks, sweeps.min(axis=0).tolist(), strict=True)),
        "sweep_max": dict(zip(ks, sweeps.max(axis=0).tolist(), strict=True)),
        "share_best_k_2": best.count(2) / n,
        "share_used_k_3": used.count(3) / n,
        "share_validation_over_90": float(np.mean(val > 0.9)),
        "validation_accuracy": {
            "median": float(np.median(val)),
            "min": float(val.min()),
            "max": float(val.max()),
        },  # fmt: skip
        "test_accuracy": {
            "median": float(np.median(test)),
            "min": float(test.min()),
            "max": float(test.max()),
        },  # fmt: skip
        "lamps": {lamp: lamps.count(lamp) for lamp in dict.fromkeys(sorted(lamps))},
    }


class _Session(TypedDict):
    """The options :func:`replicate_study` passes to both halves of a study."""

    regime: str
    oracle: str
    n_train: int
    n_test: int
    obs_mode: ObsMode
    white_balance: str


def replicate_study(
    *,
    seed: int = 0,
    distributions=DISTRIBUTIONS,
    regime: str = "session",
    oracle: str = "person",
    n_train: int = 614,
    n_test: int = 30,
    n_seeds: int = 5,
    n_eval: int = 300,
    strategies=("random", "margin", "entropy", "teacher"),
    obs_mode: ObsMode = "features",
    n_boot: int = 2000,
    white_balance: str = "grey-world",
    k_seeds: int = 30,
) -> dict:
    """The paper's protocol and the active strategies' answers, for each object distribution.

    The protocol runs at ``seed`` (its K sweep and Table I), then over ``k_seeds`` sessions
    from ``seed`` for the distribution of the K it picks (:func:`k_distribution`; 0: none).
    Each seed's objects are observed once for both.
    """
    if k_seeds < 0 or n_seeds < 0:
        raise ColourGymError(f"need k_seeds >= 0 and n_seeds >= 0, got {k_seeds}, {n_seeds}")
    out = {"paper": PAPER_FIGURES, "distributions": {}}
    common: _Session = {"regime": regime, "oracle": oracle, "n_train": n_train, "n_test": n_test,
              "obs_mode": obs_mode, "white_balance": white_balance}  # fmt: skip
    bar = Progress(len(distributions) * (n_seeds + max(k_seeds, 1)), "replicate", "session")
    for paints in distributions:
        cache: dict = {}
        active = None
        if n_seeds:  # first: it observes the most objects of its seeds, which the rest reuse
            active = active_answers(
                seed=seed, n_seeds=n_seeds, paints=paints, strategies=strategies,
                n_eval=n_eval, n_boot=n_boot, cache=cache, **common,
            )  # fmt: skip
            bar.update(n_seeds, f"{paints}: active strategies")
        protocol = replicate_paper(seed=seed, paints=paints, cache=cache, **common)
        bar.update(1, f"{paints}: the protocol")
        ks = None
        if k_seeds:
            reports = [protocol]
            for s in range(seed + 1, seed + k_seeds):
                reports.append(replicate_paper(seed=s, paints=paints, cache=cache, **common))
                bar.update(1, f"{paints}: K of session {s}")
            ks = k_distribution(reports)
        out["distributions"][paints] = {"protocol": protocol, "active": active, "k": ks}
    bar.close()
    return out


def format_k_distribution(ks: dict, paper: dict = PAPER_FIGURES) -> str:
    """How often each K was chosen over the sessions, beside the paper's single choice."""
    kk = list(ks["best_k"])
    n = len(ks["seeds"])
    w = 7
    lamps = ", ".join(f"{lamp} {c}" for lamp, c in ks["lamps"].items())
    lines = [
        f"K chosen over {n} sessions (seeds {ks['seeds'][0]}-{ks['seeds'][-1]}; lamps: {lamps}):",
        f"{'K':16s}" + "".join(f"{k:>{w}d}" for k in kk),
        f"{'best K':16s}" + "".join(f"{ks['best_k'][k]:>{w}d}" for k in kk),
        f"{'K used':16s}" + "".join(f"{ks['used_k'][k]:>{w}d}" for k in kk),
        f"{'validation mean':16s}" + "".join(f"{ks['sweep_mean'][k]:>{w}.3f}" for k in kk),
        f"{'  lowest':16s}" + "".join(f"{ks['sweep_min'][k]:>{w}.3f}" for k in kk),
        f"{'  highest':16s}" + "".join(f"{ks['sweep_max'][k]:>{w}.3f}" for k in kk),
        "",
        f"{'':34s}{'paper':>14s}{'sessions':>14s}",
        f"{'best K = ' + str(paper['best_k']):34s}{'yes':>14s}{ks['share_best_k_2']:>14.0%}",
        f"{'K used = ' + str(paper['used_k']):34s}{'yes':>14s}{ks['share_used_k_3']:>14.0%}",
        f"{'validation accuracy over 90 %':34s}{'yes':>14s}{ks['share_validation_over_90']:>14.0%}",
        f"{'validation accuracy, median':34s}{paper['validation_accuracy']:>14s}"
        f"{ks['validation_accuracy']['median']:>14.1%}",
        f"{'test accuracy, median (range)':34s}{paper['test_accuracy']:>14s}"
        f"{ks['test_accuracy']['median']:>14.1%}"
        f" ({ks['test_accuracy']['min']:.1%}-{ks['test_accuracy']['max']:.1%})",
    ]
    return "\n".join(lines)


def format_paper_report(report: dict) -> str:
    """The K sweep, the chosen K and a confusion matrix in the layout of the paper's Table I."""
    p = report["parameters"]
    lines = [
        f"The paper's protocol on webcam cards ({p['paints']} paints, {p['regime']} light), "
        f"seed {p['seed']}: {p['n_train']} named instances, {p['n_test']} test instances",
        "",
        "K sweep (validation accuracy on a random quarter):",
        "  " + "  ".join(f"K={k}: {v:.3f}" for k, v in report["k_sweep"].items()),
        f"best K = {report['best_k']}, used K = {report['used_k']} (made odd)",
        "",
        "Confusion matrix (rows: the person's name, columns: the learner's), as Table I:",
    ]
    terms = report["classes"]
    w = max(len(t) for t in terms) + 1
    lines.append(" " * w + "".join(f"{t:>{w}}" for t in terms))
    for t, row in zip(terms, report["confusion"], strict=True):
        lines.append(f"{t:<{w}}" + "".join(f"{v:>{w}}" for v in row))
    lines += [
        "",
        f"test accuracy {report['test_accuracy']:.1%} against the person's answers, "
        f"{report['test_accuracy_vs_noise_free_names']:.1%} against their noise-free names",
        "",
        f"{'':24s}{'paper':>14s}{'simulated':>14s}",
        f"{'instances':24s}{report['paper']['n_train']:>14d}{p['n_train']:>14d}",
        f"{'best K':24s}{report['paper']['best_k']:>14d}{report['best_k']:>14d}",
        f"{'K used':24s}{report['paper']['used_k']:>14d}{report['used_k']:>14d}",
        f"{'test instances':24s}{report['paper']['n_test']:>14d}{p['n_test']:>14d}",
        f"{'test accuracy':24s}{report['paper']['test_accuracy']:>14s}"
        f"{report['test_accuracy']:>14.1%}",
    ]
    return "\n".join(lines)


def _fmt3(value) -> str:
    return "-" if value is None else f"{value:.3f}"


def _share(rec: dict, name: str) -> str:
    med, share = rec[f"answers_to_{name}"], rec[f"reached_{name}"]
    k = round(share * rec["runs"]) if share is not None else 0
    return f"{'-' if med is None else f'{med:g}'} ({k}/{rec['runs']})"


def _k_shares(dists: dict, report: dict) -> str:
    for d in dists.values():
        if d["protocol"] is report and d.get("k") is not None:
            ks = d["k"]
            return f"{ks['share_best_k_2']:.0%} / {ks['share_used_k_3']:.0%}"
    return "-"


def format_study(study: dict) -> str:
    """The side-by-side of the paper and each distribution, then their sweeps, tables, answers."""
    paper = study["paper"]
    dists = study["distributions"]
    short = {"prototypes": "everyday objects", "uniform": "full colour range"}
    cols = [("paper", None)] + [(short.get(k, k), v["protocol"]) for k, v in dists.items()]
    w0, w = 34, 24
    head = f"{'':{w0}s}" + "".join(f"{name:>{w}s}" for name, _ in cols)

    def line(label, paper_value, fn):
        cells = [paper_value] + [fn(r) for _, r in cols[1:]]
        return f"{label:{w0}s}" + "".join(f"{c:>{w}s}" for c in cells)

    lines = [
        "The seed paper's protocol in simulation (a laptop webcam: one lamp per session, "
        "automatic white balance and exposure; a person naming each object; the paper's "
        "k-NN on mean RGB)",
        "",
        head,
        line("instances named", str(paper["n_train"]), lambda r: str(r["parameters"]["n_train"])),
        line("classes", str(paper["n_classes"]),
             lambda r: str(sum(1 for v in r["train_class_counts"].values() if v))),
        line("split for K", paper["split"], lambda r: "3:1, random"),
        line("K swept", "1..10", lambda r: f"{min(r['k_sweep'])}..{max(r['k_sweep'])}"),
        line("best K", str(paper["best_k"]), lambda r: str(r["best_k"])),
        line("K used", str(paper["used_k"]), lambda r: str(r["used_k"])),
        line("sessions: best K = 2 / K used = 3", "-", lambda r: _k_shares(dists, r)),
        line("validation accuracy, best K", paper["validation_accuracy"],
             lambda r: f"{r['validation_accuracy']:.1%}"),
        line("test instances", str(paper["n_test"]), lambda r: str(r["parameters"]["n_test"])),
        line("test accuracy (their answers)", paper["test_accuracy"],
             lambda r: f"{r['test_accuracy']:.1%}"),
        line("test accuracy (noise-free names)", "-",
             lambda r: f"{r['test_accuracy_vs_noise_free_names']:.1%}"),
        line("errors in the test", f"{paper['test_errors']} (Table I)",
             lambda r: str(r["test_errors"])),
        line("person agrees with own names", "-", lambda r: f"{r['person_agreement']:.1%}"),
        "",
        "Table I as printed has 14 of its 30 instances (12 greys right, one orange called red, "
        "one red called brown); two errors in 30 is 93.3 %.",
    ]  # fmt: skip
    for paints, d in dists.items():
        r = d["protocol"]
        lines += ["", "=" * 78, f"{paints}: {_DESCRIBE.get(paints, paints)}", "",
                  format_paper_report(r)]  # fmt: skip
        if d.get("k") is not None:
            lines += ["", format_k_distribution(d["k"], paper)]
        a = d["active"]
        if a is None:
            continue
        p = a["parameters"]
        cps = p["checkpoints"]
        lines += [
            "",
            f"Asking actively: the paper's k-NN chooses which of the {p['n_train']} objects to "
            f"ask about ({p['n_seeds']} seeds from {p['seed']}, scored on {p['n_eval']} more "
            "objects against the person's noise-free names). Answers to reach the paper's "
            f"{p['target']:.0%}, the accuracy the protocol reaches with all {p['n_train']} "
            "answered (its ceiling here), and 95 % of it: median over the runs that got "
            "there (runs that did / runs).",
            "",
        ]
        hw = 14
        to_target = f"to {p['target']:.0%}"
        head = (f"{'strategy':10s}" + "".join(f"{f'acc@{c}':>9s}" for c in cps)
                + f"{'protocol':>10s}" + f"{to_target:>{hw}s}"
                + f"{'to protocol':>{hw}s}" + f"{'to 95 % of it':>{hw}s}")  # fmt: skip
        lines.append(head)
        for rec in a["strategies"]:
            accs = "".join(f"{_fmt3(rec[f'accuracy_at_{c}']):>9s}" for c in cps)
            lines.append(
                f"{rec['strategy']:10s}{accs}{rec['protocol_accuracy']:>10.3f}"
                f"{_share(rec, 'paper'):>{hw}s}{_share(rec, 'protocol'):>{hw}s}"
                f"{_share(rec, 'protocol_95'):>{hw}s}"
            )
    return "\n".join(lines)
