import numpy as np
import pytest

from colourgym.bench._replicate import format_paper_report, replicate_paper
from colourgym.cli import main
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def report():
    return replicate_paper(seed=1, n_train=60, n_test=30)


def test_k_sweep_and_the_odd_k(report):
    assert list(report["k_sweep"]) == list(range(1, 11))
    best = report["best_k"]
    assert report["k_sweep"][best] == max(report["k_sweep"].values())
    assert report["used_k"] == (best + 1 if best % 2 == 0 else best)


def test_confusion_matrix_is_table_one(report):
    cm = np.array(report["confusion"])
    assert report["classes"] == [
        "grey", "blue", "brown", "green", "orange", "red", "violet", "white", "yellow",
    ]  # fmt: skip
    assert cm.shape == (9, 9) and cm.sum() == 30
    assert np.trace(cm) / 30 == pytest.approx(report["test_accuracy"])
    lines = format_paper_report(report).splitlines()
    header = lines.index(next(x for x in lines if x.startswith("Confusion matrix"))) + 1
    assert lines[header].split() == report["classes"]
    for t, row, line in zip(report["classes"], cm, lines[header + 1 : header + 10], strict=True):
        assert line.split() == [t, *map(str, row)]


def test_same_seed_same_report():
    a = replicate_paper(seed=3, n_train=20, n_test=5)
    b = replicate_paper(seed=3, n_train=20, n_test=5)
    assert a == b


def test_bad_input():
    with pytest.raises(ColourGymError, match="n_train"):
        replicate_paper(n_train=2)
    with pytest.raises(ColourGymError, match="valid: features, image"):
        replicate_paper(n_train=20, obs_mode="pixels")
    with pytest.raises(ColourGymError, match="valid: session, indoor, A"):
        replicate_paper(regime="candle")
    with pytest.raises(ColourGymError, match="valid: grey-world, daylight"):
        replicate_paper(white_balance="auto")
    assert main(["replicate", "paper", "--white-balance", "auto"]) == 2
    assert main(["replicate", "nature2020"]) == 2
    assert main(["replicate", "paper", "--paints", "neon"]) == 2


def test_report_has_the_side_by_side_figures(report):
    assert report["validation_accuracy"] == report["k_sweep"][report["best_k"]]
    assert report["test_errors"] == 30 - np.trace(np.array(report["confusion"]))
    assert 0.5 < report["person_agreement"] <= 1.0
    assert report["paper"]["n_train"] == 614 and report["paper"]["used_k"] == 3
    assert np.array(report["paper"]["table_one_as_printed"]).sum() == 14


@pytest.fixture(scope="module")
def pool():
    from colourgym.bench._replicate import _observe

    # The path's maths, not the camera: the patch sampler with the fixed preset is enough.
    _, (train, evals) = _observe(
        4, "uniform", "indoor", "person", "features", (60, 40), white_balance="daylight"
    )
    return train, evals


def test_paper_knn_path_is_paper_knn_refitted(pool):
    from colourgym.learners import PaperKNNClassifier
    from colourgym.learners._incremental import PaperKNNPath

    (X, answers, _, _), (X_eval, _, _, _) = pool
    path = PaperKNNPath(PaperKNNClassifier(random_state=11), X, X_eval)
    order = np.random.default_rng(0).permutation(len(X))
    for n, i in enumerate(order, start=1):
        path.add(i, answers[i])
        lab = np.sort(order[:n])
        ref = PaperKNNClassifier(random_state=11).fit(X[lab], answers[lab])
        assert path.k_ == ref.k_, n
        assert path.k_scores_ == ref.k_scores_, n
        assert (path.predict_eval() == ref.predict(X_eval)).all(), n
        assert np.allclose(path.pool_proba(), ref.predict_proba(X)), n


@pytest.mark.parametrize("strategy", ["random", "margin", "teacher"])
def test_active_curve_matches_the_bench_runner(pool, strategy):
    from colourgym.bench import Dataset, run_curve
    from colourgym.bench._replicate import active_curve

    (X, answers, names, conf), (X_eval, _, names_eval, _) = pool
    ds = Dataset(X, answers, X_eval, names_eval, 0, names, conf)
    ref = [step.accuracy for step in run_curve(ds, "paper-knn", strategy, 5, 20)]
    mine = active_curve(X, answers, names, conf, X_eval, names_eval, strategy=strategy, seed=5,
                        budget=20)  # fmt: skip
    assert [r["accuracy"] for r in mine] == ref
    assert [r["n_answers"] for r in mine] == list(range(1, 21))


def test_active_curve_stops_at_its_target(pool):
    from colourgym.bench._replicate import active_curve

    (X, answers, names, conf), (X_eval, _, names_eval, _) = pool
    curve = active_curve(X, answers, names, conf, X_eval, names_eval, strategy="random",
                         seed=5, stop_at=0.3, min_answers=8)  # fmt: skip
    assert len(curve) >= 8 and curve[-1]["accuracy"] >= 0.3
    assert all(r["accuracy"] < 0.3 for r in curve[7:-1])


@pytest.fixture(scope="module")
def study():
    from colourgym.bench._replicate import replicate_study

    return replicate_study(seed=2, n_train=60, n_test=10, n_seeds=2, n_eval=40,
                           strategies=("random", "margin"), n_boot=100, k_seeds=3)  # fmt: skip


def test_study_runs_both_distributions(study):
    import json

    assert list(study["distributions"]) == ["prototypes", "uniform"]
    for d in study["distributions"].values():
        recs = {r["strategy"]: r for r in d["active"]["strategies"]}
        assert set(recs) == {"random", "margin"}
        for r in recs.values():
            assert r["runs"] == 2
            # The pool's last answer gives the protocol's accuracy: every run gets there.
            assert r["reached_protocol"] == 1.0 and 1 <= r["answers_to_protocol"] <= 60
            assert 0 <= r["reached_paper"] <= 1
    json.dumps(study)


def test_study_text(study):
    from colourgym.bench._replicate import format_study

    text = format_study(study)
    assert "everyday objects near" in text and "the full colour range" in text
    assert "full colour range" in text.splitlines()[2]
    assert text.count("Confusion matrix") == 2 and text.count("Asking actively") == 2
    side = next(line for line in text.splitlines() if line.startswith("instances named"))
    assert side.split()[2:] == ["614", "60", "60"]
    assert text.count("K chosen over 3 sessions (seeds 2-4") == 2


def test_the_k_distribution_counts_every_session(study):
    from colourgym.bench._replicate import replicate_paper

    for paints, d in study["distributions"].items():
        ks = d["k"]
        assert ks["seeds"] == [2, 3, 4]
        assert sum(ks["best_k"].values()) == 3 and sum(ks["used_k"].values()) == 3
        assert all(k % 2 == 1 for k, c in ks["used_k"].items() if c)  # made odd
        assert ks["share_used_k_3"] == ks["used_k"][3] / 3
        assert sum(ks["lamps"].values()) == 3
        # Each session is the protocol run alone at its seed (its objects observed once).
        alone = replicate_paper(seed=4, paints=paints, n_train=60, n_test=10)
        assert ks["sweep_max"][1] >= alone["k_sweep"][1] >= ks["sweep_min"][1]
        assert ks["best_k"][alone["best_k"]] >= 1
    assert (
        study["distributions"]["prototypes"]["protocol"]["parameters"]["lamp"]
        == (study["distributions"]["uniform"]["protocol"]["parameters"]["lamp"])
    )  # the session's lamp is the seed's, whatever is shown under it


def test_one_lamp_through_a_session():
    from colourgym.bench._replicate import session_options
    from colourgym.scene import make_scenario

    lamps = set()
    for seed in range(8):
        options = session_options(seed)
        assert session_options(seed) == options
        lamps.add(options["regime"])
        batch = make_scenario("webcam", **options).sample_batch(np.random.default_rng(seed), 20)
        conditions = [batch.scene(i).conditions for i in range(20)]
        for key in ("lamp", "lamp_elevation_deg", "lamp_azimuth_deg"):
            assert len({c[key] for c in conditions}) == 1
        elev, az = options["lamp_place_deg"]
        assert conditions[0]["lamp_elevation_deg"] == pytest.approx(elev)
        assert conditions[0]["lamp_azimuth_deg"] == pytest.approx(az)
        # The cards are where they would be with a lamp per card: the same draws.
        free = make_scenario("webcam").sample_batch(np.random.default_rng(seed), 20)
        np.testing.assert_array_equal(batch.part_pose, free.part_pose)
    assert len(lamps) > 1  # sessions differ in their lamp
    assert session_options(0, "A")["regime"] == "A"
    assert session_options(0, "indoor") == {"regime": "indoor"}


def test_the_webcam_balances_on_the_frame():
    # Grey world takes the frame's mean: the same cards under an incandescent lamp come out
    # nearer neutral than with the fixed daylight preset.
    a = replicate_paper(seed=5, regime="A", n_train=40, n_test=5, paints="prototypes")
    b = replicate_paper(seed=5, regime="A", n_train=40, n_test=5, paints="prototypes",
                        white_balance="daylight")  # fmt: skip
    assert a["parameters"]["white_balance"] == "grey-world"
    assert a["parameters"]["obs_mode"] == "features"  # the frame's statistics computed
    from colourgym.bench._replicate import _observe

    _, ((xa, *_),) = _observe(5, "prototypes", "A", "person", "features", (40,))
    _, ((xb, *_),) = _observe(5, "prototypes", "A", "person", "features", (40,), "daylight")
    cast = lambda x: np.mean(x[:, 0] - x[:, 2])  # noqa: E731  red over blue, on average
    assert cast(xb) > cast(xa) + 20
    assert b["parameters"]["white_balance"] == "daylight"
    # Rendered frames balance the same cards as the computed frame statistics do: the
    # same cards, their mean colours within a few levels (the bounds of the patch sampler
    # against images, tests/render/test_camera_modes.py).
    _, ((xi, *_),) = _observe(5, "prototypes", "A", "person", "image", (12,))
    diff = np.abs(xi - xa[:12])
    assert np.median(diff) < 4 and diff.max() < 20, diff
    assert cast(xb[:12]) > cast(xi) + 20


def test_cli_writes_both_distributions(tmp_path, capsys):
    import json

    args = ["--seeds", "0", "--k-seeds", "2", "--json", "--out", str(tmp_path)]
    assert main(["replicate", "paper", *args]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data["distributions"]) == {"prototypes", "uniform"}
    assert json.loads((tmp_path / "paper.json").read_text()) == data
    assert "Table I" in (tmp_path / "paper.txt").read_text()
    assert main(["replicate", "paper", "--obs-mode", "pixels"]) == 2
