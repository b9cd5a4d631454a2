"""Bad input, as a new user types it: each is refused in one line before any work starts.

A table of bad command-line options, suite-file fields, results folders, environment options
and learner options. Every case of the command line must exit with status 2 and print exactly
one line, ``colourgym: error: ...``, with no traceback and nothing written; every env case must
raise :class:`ColourGymError` with a one-line message naming the option. (Model files of the
deploy stage have their own fuzz test in tests/deploy.)
"""

import json

import pytest

from colourgym.bench._journal import PARTIAL, SUITE_FILE
from colourgym.cli import main
from colourgym.utils import ColourGymError

# Options that make a run tiny, so that a case accepted by mistake costs little (and fails).
TINY = ["--obs-mode", "features", "--learners", "spheres", "--strategies", "random",
        "--budget", "3", "--seeds", "1", "--quiet"]  # fmt: skip

# (case id, argv after "bench", text the error must contain)
BENCH_OPTIONS = [
    ("seeds-zero", ["--seeds", "0"], "--seeds"),
    ("seeds-negative", ["--seeds", "-1"], "--seeds"),
    ("seeds-word", ["--seeds", "many"], "--seeds"),
    ("seeds-float", ["--seeds", "1.5"], "--seeds"),
    ("seeds-exp", ["--seeds", "1e3"], "--seeds"),
    ("seeds-billion", ["--seeds", "1000000000"], "n_seeds"),
    # A million seeds of every learner and pool strategy, 150 answers each: terabytes.
    (
        "seeds-million-rows",
        [
            "--seeds",
            "1000000",
            "--budget",
            "150",
            "--learners",
            "gnb,knn,label-spreading,logreg,mlp,nearest-centroid,paper-knn,"
            "parzen,qda,rf,spheres,svm",
            "--strategies",
            "density,diversity,eer,entropy,least-confident,margin,qbc,random",
        ],
        "GiB of memory",
    ),
    ("budget-zero", ["--budget", "0"], "--budget"),
    ("budget-negative", ["--budget", "-3"], "--budget"),
    ("budget-word", ["--budget", "lots"], "--budget"),
    ("budget-float", ["--budget", "2.5"], "--budget"),
    ("budget-over-pool", ["--budget", "100000"], "budget"),
    ("workers-negative", ["--workers", "-1"], "--workers"),
    ("workers-word", ["--workers", "all"], "--workers"),
    ("workers-float", ["--workers", "1.5"], "--workers"),
    ("seed-negative", ["--seed", "-1"], "--seed"),
    ("seed-word", ["--seed", "abc"], "--seed"),
    ("seed-float", ["--seed", "0.5"], "--seed"),
    ("seed-huge", ["--seed", str(2**64)], "--seed"),
    ("seed-overflow", ["--seed", str(2**63 - 1), "--seeds", "3"], "largest seed"),
    ("backend-unknown", ["--backend", "spark"], "--backend"),
    ("address-local", ["--address", "tcp://127.0.0.1:8786"], "add --backend"),
    (
        "address-dask-garbage",
        ["--backend", "dask", "--address", "tcp://host:port"],
        "bad cluster address",
    ),
    (
        "address-and-workers",
        ["--backend", "dask", "--address", "tcp://127.0.0.1:1", "--workers", "3"],
        "--workers",
    ),
    ("scenario-unknown", ["--scenarios", "moon"], "unknown scenario 'moon'"),
    ("scenario-empty", ["--scenarios", ","], "--scenarios"),
    ("scenario-repeated", ["--scenarios", "totems,totems"], "repeats"),
    ("regime-unknown", ["--regimes", "midnight"], "midnight"),
    ("oracle-unknown", ["--oracles", "nobody"], "unknown oracle"),
    ("oracle-screen", ["--oracles", "screen"], "cannot answer a suite"),
    ("oracle-terminal", ["--oracles", "terminal"], "cannot answer a suite"),
    ("learner-unknown", ["--learners", "magic"], "unknown learner"),
    ("learner-prior-alone", ["--learners", "prior"], "prior"),
    ("learner-empty", ["--learners", ""], "--learners"),
    ("strategy-unknown", ["--strategies", "guess"], "unknown strategy"),
    ("strategy-stream", ["--strategies", "stream-random"], "from a pool"),
    ("obs-mode-unknown", ["--obs-mode", "pixels"], "obs_mode"),
    ("suite-unknown", ["--suite", "enormous"], "unknown suite"),
    ("suite-missing-file", ["--suite", "/nonexistent/s.toml"], "no suite file"),
    ("resume-without-out", ["--resume"], "give --out"),
    ("unknown-option", ["--fast"], "unrecognized arguments"),
    ("extra-argument", ["now"], "unrecognized arguments"),
    ("json-with-value", ["--json=yes"], "--json"),
]


def _one_line(capsys, code, match, status=2):
    out = capsys.readouterr()
    assert code == status, out
    lines = out.err.strip().splitlines()
    assert len(lines) == 1, out.err
    assert lines[0].startswith("colourgym: error: "), out.err
    assert "Traceback" not in out.err
    assert match in lines[0], lines[0]


@pytest.mark.parametrize("argv, match", [c[1:] for c in BENCH_OPTIONS],
                         ids=[c[0] for c in BENCH_OPTIONS])  # fmt: skip
def test_bad_bench_options(argv, match, capsys):
    if "dask" in argv:  # the cluster extra's; skipped only without it
        pytest.importorskip("distributed")
    # The case's options win over TINY's (argparse keeps the last).
    _one_line(capsys, main(["bench", *TINY, *argv]), match)


@pytest.mark.parametrize("argv", [["--backend", "dask", "--address", "tcp://127.0.0.1:1"],
                                  ["--backend", "ray", "--address", "127.0.0.1:1"]],
                         ids=["dask", "ray"])  # fmt: skip
def test_an_unreachable_cluster_is_a_state_not_bad_input(argv, capsys):
    """Nothing listens there now: one line, exit 1 (the same command may work later)."""
    pytest.importorskip("distributed" if "dask" in argv else "ray")
    _one_line(capsys, main(["bench", *TINY, *argv]), "cannot reach", status=1)


# A valid tiny suite; each case replaces or adds one field.
BASE = {
    "name": '"fuzz"', "n_seeds": "1", "budget": "3", "n_pool": "10", "n_test": "10",
    "checkpoints": "[3]", "obs_mode": '"features"', "learners": '["spheres"]',
    "strategies": '["random"]',
}  # fmt: skip

# (case id, field, TOML value or None to drop it, text the error must contain);
# a field with a dot is a table: "learner_options.knn" = "{ n_neighbors = -1 }".
SUITE_FIELDS = [
    ("name-int", "name", "123", "name"),
    ("name-bool", "name", "true", "name"),
    ("name-empty", "name", '""', "name"),
    ("name-list", "name", '["a"]', "name"),
    ("name-newline", "name", '"a\\nb"', "name"),
    ("n_seeds-bool", "n_seeds", "true", "n_seeds"),
    ("n_seeds-float", "n_seeds", "1.5", "n_seeds"),
    ("n_seeds-float-whole", "n_seeds", "2.0", "n_seeds"),
    ("n_seeds-zero", "n_seeds", "0", "n_seeds"),
    ("n_seeds-negative", "n_seeds", "-4", "n_seeds"),
    ("n_seeds-string", "n_seeds", '"3"', "n_seeds"),
    ("n_seeds-billion", "n_seeds", "1000000000", "n_seeds"),
    ("n_seeds-list", "n_seeds", "[1]", "n_seeds"),
    ("budget-bool", "budget", "true", "budget"),
    ("budget-float", "budget", "2.5", "budget"),
    ("budget-zero", "budget", "0", "budget"),
    ("budget-over-pool", "budget", "11", "budget"),
    ("budget-string", "budget", '"3"', "budget"),
    ("budget-nan", "budget", "nan", "budget"),
    ("n_pool-zero", "n_pool", "0", "n_pool"),
    ("n_pool-float", "n_pool", "10.0", "n_pool"),
    ("n_pool-bool", "n_pool", "false", "n_pool"),
    ("n_pool-huge", "n_pool", "1000000000000", "n_pool"),
    ("n_test-zero", "n_test", "0", "n_test"),
    ("n_test-float", "n_test", "2.5", "n_test"),
    ("n_test-bool", "n_test", "true", "n_test"),
    ("n_test-huge", "n_test", "99999999999", "n_test"),
    ("n_pool-million", "n_pool", "900000", "n_pool"),
    ("checkpoints-float", "checkpoints", "[2.5]", "checkpoints"),
    ("checkpoints-whole-float", "checkpoints", "[3.0]", "checkpoints"),
    ("checkpoints-bool", "checkpoints", "[true]", "checkpoints"),
    ("checkpoints-zero", "checkpoints", "[0]", "checkpoints"),
    ("checkpoints-negative", "checkpoints", "[-1]", "checkpoints"),
    ("checkpoints-over-budget", "checkpoints", "[3, 40]", "checkpoints"),
    ("checkpoints-string", "checkpoints", '"3"', "checkpoints"),
    ("checkpoints-int", "checkpoints", "3", "checkpoints"),
    ("checkpoints-nested", "checkpoints", "[[3]]", "checkpoints"),
    ("checkpoints-strings", "checkpoints", '["3"]', "checkpoints"),
    ("target-zero", "target", "0", "target"),
    ("target-over-one", "target", "1.5", "target"),
    ("target-string", "target", '"high"', "target"),
    ("target-bool", "target", "true", "target"),
    ("target-nan", "target", "nan", "target"),
    ("target-inf", "target", "inf", "target"),
    ("obs_mode-int", "obs_mode", "3", "obs_mode"),
    ("obs_mode-unknown", "obs_mode", '"pixels"', "obs_mode"),
    ("obs_mode-list", "obs_mode", '["image"]', "obs_mode"),
    ("scenarios-empty", "scenarios", "[]", "scenarios"),
    ("scenarios-int", "scenarios", "[1]", "scenarios"),
    ("scenarios-unknown", "scenarios", '["moon"]', "unknown scenario"),
    ("scenarios-repeated", "scenarios", '["totems", "totems"]', "repeats"),
    ("scenarios-number", "scenarios", "7", "scenarios"),
    ("regimes-unknown", "regimes", '["midnight"]', "midnight"),
    ("regimes-int", "regimes", "[12]", "regimes"),
    ("test_regimes-unknown", "test_regimes", '["eclipse"]', "eclipse"),
    ("oracles-empty", "oracles", "[]", "oracles"),
    ("oracles-unknown", "oracles", '["nobody"]', "unknown oracle"),
    ("oracles-screen", "oracles", '["screen"]', "cannot answer a suite"),
    ("oracles-int", "oracles", "[3]", "oracles"),
    ("learners-empty", "learners", "[]", "learners"),
    ("learners-unknown", "learners", '["magic"]', "unknown learner"),
    ("learners-int", "learners", "[1]", "learners"),
    ("learners-prior-no-data", "learners", '["prior"]', "pre-training"),
    ("strategies-empty", "strategies", "[]", "strategies"),
    ("strategies-unknown", "strategies", '["guess"]', "unknown strategy"),
    ("strategies-stream", "strategies", '["stream-uncertainty"]', "from a pool"),
    ("unknown-field", "speed", "11", "unknown suite field"),
    ("scenario-and-scenarios", "scenario", '"dock"\nscenarios = ["totems"]', "not both"),
    ("scenario_options-int", "scenario_options", "3", "scenario_options"),
    ("scenario_options-other", "scenario_options.dock", "{ paints = 'x' }", "does not run"),
    ("scenario_options-regime", "scenario_options.totems", "{ regime = 'noon' }", "regime"),
    ("scenario_options-unknown", "scenario_options.totems", "{ bogus = 1 }", "bogus"),
    ("oracle_options-unknown", "oracle_options.person", "{ bogus = 1 }", "bogus"),
    ("oracle_options-other", "oracle_options.deutan", "{ severity = 0.5 }", "does not run"),
    ("learner_options-unknown", "learner_options.spheres", "{ radius = 1 }", "radius"),
    ("learner_options-other", "learner_options.knn", "{ n_neighbors = 3 }", "does not run"),
    (
        "learner_options-random-state",
        "learner_options.spheres",
        "{ random_state = 1 }",
        "random_state",
    ),
    ("learner_options-int", "learner_options", "5", "learner_options"),
]

# Learner options each learner refuses only when it fits: found by fitting once, at load.
LEARNER_OPTIONS = [
    ("knn-negative", "knn", "{ n_neighbors = -1 }"),
    ("knn-string", "knn", "{ n_neighbors = 'x' }"),
    ("knn-float", "knn", "{ n_neighbors = 2.5 }"),
    ("knn-zero", "knn", "{ n_neighbors = 0 }"),
    ("knn-weights", "knn", "{ weights = 'heaviest' }"),
    ("rf-zero-trees", "rf", "{ n_estimators = 0 }"),
    ("rf-string-trees", "rf", "{ n_estimators = 'many' }"),
    ("rf-negative-depth", "rf", "{ max_depth = -1 }"),
    ("logreg-negative-c", "logreg", "{ C = -1.0 }"),
    ("logreg-zero-c", "logreg", "{ C = 0.0 }"),
    ("svm-negative-c", "svm", "{ C = -2.0 }"),
    ("mlp-layers-string", "mlp", "{ hidden_layer_sizes = 'big' }"),
    ("mlp-negative-alpha", "mlp", "{ alpha = -1.0 }"),
    ("label-spreading-alpha", "label-spreading", "{ alpha = 5.0 }"),
    ("gnb-negative", "gnb", "{ var_smoothing = -1.0 }"),
    ("parzen-bandwidth", "parzen", "{ bandwidth = -1.0 }"),
    ("parzen-bandwidth-string", "parzen", "{ bandwidth = 'wide' }"),
    ("paper-knn-kmax", "paper-knn", "{ k_max = 0 }"),
    ("spheres-prior-count", "spheres", "{ prior_count = 'x' }"),
    ("nearest-centroid", "nearest-centroid", "{ shrink_threshold = -1.0 }"),
]

PRIOR = [
    ("prior-int", "prior", "3", "prior"),
    ("prior-people-zero", "prior", "{ people = 0 }", "people"),
    ("prior-people-float", "prior", "{ people = 2.5 }", "people"),
    ("prior-people-bool", "prior", "{ people = true }", "people"),
    ("prior-n_pool-float", "prior", "{ n_pool = 1.5 }", "n_pool"),
    ("prior-n_pool-huge", "prior", "{ n_pool = 10000000000 }", "n_pool"),
    ("prior-oracle-unknown", "prior", "{ oracle = 'nobody' }", "unknown oracle"),
    ("prior-oracle-int", "prior", "{ oracle = 3 }", "oracle"),
    ("prior-unknown-field", "prior", "{ crowd = 3 }", "unknown prior field"),
    ("prior-member", "prior", "{ options = { member = 1 } }", "set by people"),
    ("prior-options-int", "prior", "{ options = 3 }", "options"),
    ("prior-person-many", "prior", "{ oracle = 'person', people = 3 }", "people = 1"),
]


def _toml(fields):
    lines = ["[suite]"]
    tables = []
    for key, value in fields.items():
        if value is None:
            continue
        if "." in key:
            tables.append(f"[suite.{key.split('.', 1)[0]}]\n{key.split('.', 1)[1]} = {value}")
        else:
            lines.append(f"{key} = {value}")
    return "\n".join(lines + tables) + "\n"


def _suite_case(tmp_path, capsys, fields, match):
    path = tmp_path / "suite.toml"
    path.write_text(_toml({**BASE, **fields}))
    _one_line(capsys, main(["bench", "--suite", str(path), "--quiet"]), match)
    assert list(tmp_path.iterdir()) == [path]  # nothing written


def test_the_base_suite_is_valid(tmp_path, capsys):
    path = tmp_path / "suite.toml"
    path.write_text(_toml(BASE))
    from colourgym.bench import load_suite

    assert load_suite(path).n_runs == 1


@pytest.mark.parametrize("field, value, match", [c[1:] for c in SUITE_FIELDS],
                         ids=[c[0] for c in SUITE_FIELDS])  # fmt: skip
def test_bad_suite_fields(tmp_path, capsys, field, value, match):
    _suite_case(tmp_path, capsys, {field: value}, match)


@pytest.mark.parametrize("learner, options", [c[1:] for c in LEARNER_OPTIONS],
                         ids=[c[0] for c in LEARNER_OPTIONS])  # fmt: skip
def test_learner_options_refused_at_load(tmp_path, capsys, learner, options):
    fields = {"learners": f'["{learner}"]', f"learner_options.{learner}": options}
    _suite_case(tmp_path, capsys, fields, f"learner_options.{learner}")


@pytest.mark.parametrize("field, value, match", [c[1:] for c in PRIOR],
                         ids=[c[0] for c in PRIOR])  # fmt: skip
def test_bad_prior(tmp_path, capsys, field, value, match):
    fields = {"learners": '["prior"]'}
    if value.startswith("{"):
        fields["prior"] = None
        body = value[1:-1].strip()
        path = tmp_path / "suite.toml"
        path.write_text(_toml({**BASE, **fields}) + f"[suite.prior]\n{_lines(body)}\n")
        _one_line(capsys, main(["bench", "--suite", str(path), "--quiet"]), match)
        return
    _suite_case(tmp_path, capsys, {**fields, field: value}, match)


def _lines(body):
    # "a = 1, b = { c = 2 }" as TOML lines (the inline tables here hold one key each).
    parts, depth, cur = [], 0, ""
    for ch in body:
        depth += ch == "{"
        depth -= ch == "}"
        if ch == "," and depth == 0:
            parts.append(cur.strip())
            cur = ""
        else:
            cur += ch
    return "\n".join([*parts, cur.strip()])


SUITE_FILES = [
    ("not-utf8", b'[suite]\nname = "\xff\xfe"\n', "not UTF-8"),
    ("binary", b"\x89PNG\r\n\x1a\n\x00\x00", "not"),
    ("bad-toml", b"[suite\nname = 1", "not valid TOML"),
    ("no-suite-table", b"[other]\nname = 'x'\n", "[suite] table"),
    ("suite-not-table", b"suite = 3\n", "[suite] table"),
    ("empty", b"", "[suite] table"),
]


@pytest.mark.parametrize("content, match", [c[1:] for c in SUITE_FILES],
                         ids=[c[0] for c in SUITE_FILES])  # fmt: skip
def test_bad_suite_files(tmp_path, capsys, content, match):
    path = tmp_path / "s.toml"
    path.write_bytes(content)
    _one_line(capsys, main(["bench", "--suite", str(path), *TINY]), match)


def test_a_suite_file_that_is_a_folder(tmp_path, capsys):
    (tmp_path / "s.toml").mkdir()
    _one_line(capsys, main(["bench", "--suite", str(tmp_path / "s.toml"), *TINY]), "folder")


def _file(tmp_path):
    (tmp_path / "f").write_text("x")
    return tmp_path / "f"


# (case id, makes the --out path from tmp_path, text the error must contain)
OUT_FOLDERS = [
    ("a-file", _file, "is a file"),
    ("under-a-file", lambda t: _file(t) / "sub", "which is a file"),
    ("deep-under-a-file", lambda t: _file(t) / "a" / "b" / "c", "which is a file"),
    ("unwritable", lambda t: __import__("pathlib").Path("/proc/colourgym-out"), "cannot be"),
    ("dev-null", lambda t: __import__("pathlib").Path("/dev/null"), "is a file"),
]


@pytest.mark.parametrize("command", ["bench", "render", "report"])
@pytest.mark.parametrize("make, match", [c[1:] for c in OUT_FOLDERS],
                         ids=[c[0] for c in OUT_FOLDERS])  # fmt: skip
def test_bad_out_folders(tmp_path, capsys, command, make, match):
    out = make(tmp_path)
    if command == "bench":
        argv = ["bench", *TINY, "--out", str(out)]
    elif command == "render":
        argv = ["render", "totems", "--width", "32", "--height", "24", "--out", str(out)]
    else:
        results = tmp_path / "results"
        results.mkdir()
        (results / "curves.csv").write_text(
            "suite,learner,strategy,seed,n_answers,accuracy\nq,knn,random,0,1,0.5\n"
        )
        argv = ["report", str(results), "--no-data-figures", "--boot", "10", "--out", str(out)]
    _one_line(capsys, main(argv), match)


# A journal beside a damaged suite record: --resume is refused, nothing is run.
RECORDS = [
    ("binary", b"\x00\xff\xfe\x89", "damaged"),
    ("invalid-json", b"{suite: 1", "damaged"),
    ("array", b"[1, 2]", "not a suite record"),
    ("number", b"42", "not a suite record"),
    ("other-suite", json.dumps({"suite": {"name": "x"}, "base_seed": 0}).encode(), "another suite"),
    ("other-versions", None, "other versions"),
    ("folder", "dir", "damaged"),
]


@pytest.mark.parametrize("content, match", [c[1:] for c in RECORDS],
                         ids=[c[0] for c in RECORDS])  # fmt: skip
def test_resume_with_a_damaged_suite_record(tmp_path, capsys, content, match):
    out = tmp_path / "out"
    out.mkdir()
    (out / PARTIAL).write_text("")
    if content == "dir":
        (out / SUITE_FILE).mkdir()
    elif content is None:  # the record of this very suite, made with another scikit-learn
        from colourgym.bench._journal import _identity
        from colourgym.bench._suites import make_suite

        suite = make_suite("quick", obs_mode="features", learners=("spheres",),
                           strategies=("random",), n_seeds=1, budget=3)  # fmt: skip
        ident = json.loads(json.dumps(_identity(suite, 0)))
        ident["versions"]["scikit-learn"] = "0.0"
        (out / SUITE_FILE).write_text(json.dumps(ident))
    else:
        (out / SUITE_FILE).write_bytes(content)
    _one_line(capsys, main(["bench", *TINY, "--out", str(out), "--resume"]), match)
    assert (out / PARTIAL).read_text() == ""  # nothing run


def test_a_journal_that_is_a_folder(tmp_path, capsys):
    (tmp_path / PARTIAL).mkdir()
    _one_line(capsys, main(["bench", *TINY, "--out", str(tmp_path), "--resume"]), "folder")


def test_an_unfinished_run_needs_resume(tmp_path, capsys):
    (tmp_path / PARTIAL).write_text("")
    (tmp_path / SUITE_FILE).write_text("{}")
    _one_line(capsys, main(["bench", *TINY, "--out", str(tmp_path)]), "--resume")


CURVES_HEAD = "suite,learner,strategy,seed,n_answers,accuracy\n"

# (case id, curves.csv bytes or None, manifest.json bytes or None, text of the error)
REPORTS = [
    ("no-curves", None, None, "no results table"),
    ("binary-curves", b"\x89PNG\x00\xff\xfe\x00", None, "not UTF-8"),
    ("empty-curves", b"", None, "not a results table"),
    ("header-only", CURVES_HEAD.encode(), None, "no rows"),
    ("missing-columns", b"a,b\n1,2\n", None, "no column"),
    ("cut-row", (CURVES_HEAD + "q,knn,random,0,1").encode(), None, "damaged"),
    ("long-row", (CURVES_HEAD + "q,knn,random,0,1,0.5,9,9").encode(), None, "damaged"),
    ("word-accuracy", (CURVES_HEAD + "q,knn,random,0,1,high").encode(), None, "not a number"),
    ("word-seed", (CURVES_HEAD + "q,knn,random,zero,1,0.5").encode(), None, "not a number"),
    ("inf-seed", (CURVES_HEAD + "q,knn,random,inf,1,0.5").encode(), None, "not a number"),
    ("nul-bytes", (CURVES_HEAD + "q,knn,ran\x00dom,0,1,0.5").encode(), None, "NUL"),
    (
        "manifest-invalid",
        (CURVES_HEAD + "q,knn,random,0,1,0.5").encode(),
        b"{oops",
        "manifest.json is damaged",
    ),
    ("manifest-array", (CURVES_HEAD + "q,knn,random,0,1,0.5").encode(), b"[]", "not a manifest"),
    (
        "manifest-binary",
        (CURVES_HEAD + "q,knn,random,0,1,0.5").encode(),
        b"\xff\x00",
        "manifest.json is damaged",
    ),
    (
        "manifest-folder",
        (CURVES_HEAD + "q,knn,random,0,1,0.5").encode(),
        "dir",
        "manifest.json is damaged",
    ),
]


@pytest.mark.parametrize("curves, manifest, match", [c[1:] for c in REPORTS],
                         ids=[c[0] for c in REPORTS])  # fmt: skip
def test_report_on_a_damaged_results_folder(tmp_path, capsys, curves, manifest, match):
    if curves is not None:
        (tmp_path / "curves.csv").write_bytes(curves)
    if manifest == "dir":
        (tmp_path / "manifest.json").mkdir()
    elif manifest is not None:
        (tmp_path / "manifest.json").write_bytes(manifest)
    _one_line(capsys, main(["report", str(tmp_path), "--no-data-figures", "--boot", "10"]), match)


REPORT_OPTIONS = [
    ("boot-zero", ["--boot", "0"], "--boot"),
    ("boot-word", ["--boot", "many"], "--boot"),
    ("boot-huge", ["--boot", "1000000000"], "--boot"),
    ("results-a-file", "file", "is a file"),
    ("results-missing", ["/nonexistent/results"], "no results table"),
]


@pytest.mark.parametrize("argv, match", [c[1:] for c in REPORT_OPTIONS],
                         ids=[c[0] for c in REPORT_OPTIONS])  # fmt: skip
def test_bad_report_options(tmp_path, capsys, argv, match):
    (tmp_path / "curves.csv").write_text(CURVES_HEAD + "q,knn,random,0,1,0.5\n")
    if argv == "file":
        argv = [str(tmp_path / "curves.csv")]
    elif argv[0].startswith("--"):
        argv = [str(tmp_path), *argv]
    _one_line(capsys, main(["report", *argv]), match)


RENDER_OPTIONS = [
    ("scenario-unknown", ["moon"], "unknown scenario"),
    ("regime-unknown", ["totems", "--regime", "midnight"], "unknown regime"),
    ("width-zero", ["totems", "--width", "0"], "--width"),
    ("width-huge", ["totems", "--width", "100000"], "--width"),
    ("width-word", ["totems", "--width", "wide"], "--width"),
    ("height-negative", ["totems", "--height", "-1"], "--height"),
    ("height-huge", ["totems", "--height", "50000"], "--height"),
    ("rows-zero", ["totems", "--grid", "--rows", "0"], "--rows"),
    ("rows-huge", ["totems", "--grid", "--rows", "100000"], "--rows"),
    ("scale-huge", ["totems", "--grid", "--scale", "1000"], "--scale"),
    ("seed-negative", ["totems", "--seed", "-5"], "--seed"),
    ("seed-huge", ["totems", "--seed", str(2**70)], "--seed"),
    ("no-scenario", [], "scenario"),
]


@pytest.mark.parametrize("argv, match", [c[1:] for c in RENDER_OPTIONS],
                         ids=[c[0] for c in RENDER_OPTIONS])  # fmt: skip
def test_bad_render_options(tmp_path, capsys, argv, match):
    _one_line(capsys, main(["render", *argv, "--out", str(tmp_path / "r")]), match)
    assert not (tmp_path / "r").exists() or not list((tmp_path / "r").iterdir())


# (case id, env id, options, the option the message must name)
ENV_OPTIONS = [
    ("query-cost-word", "ColourQuery-v0", {"query_cost": "cheap"}, "query_cost"),
    ("query-cost-nan", "ColourQuery-v0", {"query_cost": float("nan")}, "query_cost"),
    ("query-cost-inf", "ColourQuery-v0", {"query_cost": float("inf")}, "query_cost"),
    ("query-cost-negative", "ColourQuery-v0", {"query_cost": -0.5}, "query_cost"),
    ("query-cost-bool", "ColourQuery-v0", {"query_cost": True}, "query_cost"),
    ("query-cost-none", "ColourQuery-v0", {"query_cost": None}, "query_cost"),
    ("budget-word", "ColourQuery-v0", {"question_budget": "x"}, "question_budget"),
    ("budget-negative", "ColourQuery-v0", {"question_budget": -1}, "question_budget"),
    ("budget-float", "ColourQuery-v0", {"question_budget": 2.5}, "question_budget"),
    ("budget-bool", "ColourQuery-v0", {"question_budget": True}, "question_budget"),
    ("length-zero", "ColourQuery-v0", {"episode_length": 0}, "episode_length"),
    ("length-float", "ColourQuery-v0", {"episode_length": 10.0}, "episode_length"),
    ("length-word", "ColourQuery-v0", {"episode_length": "long"}, "episode_length"),
    ("correct-word", "ColourQuery-v0", {"correct_reward": "yes"}, "correct_reward"),
    ("correct-nan", "ColourQuery-v0", {"correct_reward": float("nan")}, "correct_reward"),
    ("wrong-inf", "ColourQuery-v0", {"wrong_reward": float("-inf")}, "wrong_reward"),
    ("min-pixels-zero", "ColourQuery-v0", {"min_pixels": 0}, "min_pixels"),
    ("min-pixels-float", "ColourQuery-v0", {"min_pixels": 2.5}, "min_pixels"),
    ("scenario-options-int", "ColourQuery-v0", {"scenario_options": 3}, "scenario_options"),
    ("oracle-options-str", "ColourQuery-v0", {"oracle_options": "x"}, "oracle_options"),
    ("obs-mode", "ColourQuery-v0", {"obs_mode": "smell"}, "obs_mode"),
    ("length-bool", "ColourQuery-v0", {"episode_length": True}, "episode_length"),
    ("scenario", "ColourQuery-v0", {"scenario": "moon"}, "scenario"),
    ("oracle", "ColourQuery-v0", {"oracle": "nobody"}, "oracle"),
    ("vocabulary", "ColourQuery-v0", {"vocabulary": "klingon"}, "vocabular"),
    ("pool-size-one", "ColourPool-v0", {"n_pool": 1}, "n_pool"),
    ("pool-size-float", "ColourPool-v0", {"n_pool": 10.0}, "n_pool"),
    ("pool-size-bool", "ColourPool-v0", {"n_pool": True}, "n_pool"),
    ("pool-size-huge", "ColourPool-v0", {"n_pool": 10**9}, "n_pool"),
    ("pool-n-test-word", "ColourPool-v0", {"n_test": "x"}, "n_test"),
    ("pool-target-word", "ColourPool-v0", {"target_accuracy": "x"}, "target_accuracy"),
    ("pool-target-zero", "ColourPool-v0", {"target_accuracy": 0}, "target_accuracy"),
    ("pool-target-nan", "ColourPool-v0", {"target_accuracy": float("nan")}, "target_accuracy"),
    ("pool-budget-word", "ColourPool-v0", {"question_budget": "x"}, "question_budget"),
    ("pool-budget-negative", "ColourPool-v0", {"question_budget": -3}, "question_budget"),
    ("pool-budget-float", "ColourPool-v0", {"question_budget": 1.5}, "question_budget"),
    ("pool-reward", "ColourPool-v0", {"reward": "gold"}, "reward"),
    ("pool-evaluator", "ColourPool-v0", {"evaluator": "magic"}, "learner"),
    ("pool-scenario-options", "ColourPool-v0", {"scenario_options": [1]}, "scenario_options"),
    ("scan-fps-word", "ScanTheCode-v0", {"frames_per_s": "x"}, "frames_per_s"),
    ("scan-fps-zero", "ScanTheCode-v0", {"frames_per_s": 0}, "frames_per_s"),
    ("scan-frames-float", "ScanTheCode-v0", {"max_frames": 2.5}, "max_frames"),
    ("scan-reward-word", "ScanTheCode-v0", {"correct_reward": "x"}, "correct_reward"),
    ("scan-reward-nan", "ScanTheCode-v0", {"correct_reward": float("nan")}, "correct_reward"),
    ("dock-reward-word", "Dock-v0", {"dock_reward": "x"}, "dock_reward"),
    ("dock-correct-inf", "Dock-v0", {"correct_dock_reward": float("inf")}, "correct_dock"),
    ("dock-min-pixels-bool", "Dock-v0", {"min_pixels": True}, "min_pixels"),
    ("deliver-wrong-nan", "DetectDeliver-v0", {"wrong_reward": float("nan")}, "wrong_reward"),
    ("deliver-correct-list", "DetectDeliver-v0", {"correct_reward": [1]}, "correct_reward"),
    ("totems-max-zero", "Totems-v0", {"max_objects": 0}, "max_objects"),
    ("totems-reward-word", "Totems-v0", {"reward_per_name": "x"}, "reward_per_name"),
    ("totems-scenario-options", "Totems-v0", {"scenario_options": "x"}, "scenario_options"),
]


@pytest.mark.parametrize("env_id, options, match", [c[1:] for c in ENV_OPTIONS],
                         ids=[c[0] for c in ENV_OPTIONS])  # fmt: skip
def test_bad_env_options(env_id, options, match):
    import gymnasium as gym

    import colourgym.envs  # noqa: F401  (registers the ids)

    options = {"obs_mode": "features", **options}
    with pytest.raises(ColourGymError) as info:
        gym.make(f"colourgym/{env_id}", **options)
    message = str(info.value)
    assert "\n" not in message and match in message, message


def test_the_table_is_large():
    n = (len(BENCH_OPTIONS) + len(SUITE_FIELDS) + len(LEARNER_OPTIONS) + len(PRIOR)
         + len(SUITE_FILES) + 1 + 3 * len(OUT_FOLDERS) + len(RECORDS) + 2 + len(REPORTS)
         + len(REPORT_OPTIONS) + len(RENDER_OPTIONS) + len(ENV_OPTIONS))  # fmt: skip
    assert n >= 150, n


def test_workers_beyond_the_units_are_capped_and_reported(tmp_path, capsys):
    assert main(["bench", *TINY, "--workers", "100000", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr()
    notes = [line for line in out.err.splitlines() if "quick suite:" not in line]
    assert notes == [
        "colourgym: note: --workers 100000 capped at 1, the number of units "
        "(seeds x cells) the suite has"
    ]  # the rest are progress lines
    assert "(local, 1 worker)" in out.out
    meta = json.loads((tmp_path / "manifest.json").read_text())
    assert meta["execution"]["workers"] == 1
