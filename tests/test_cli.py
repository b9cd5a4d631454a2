import json
import subprocess
import sys

import pytest

from colourgym.cli import main

SMALL = ["--seeds", "1", "--budget", "6", "--learners", "spheres", "--strategies", "random"]


@pytest.mark.parametrize(
    "argv, match",
    [
        (
            ["bench", "--suite", "nope"],
            "unknown suite 'nope'; valid suites: day, day-metering, day-sun, day-sun-metering, "
            "persona-shift, quick, shift, shift-awb, standard",
        ),
        (["bench", "--learners", "knn-x"], "unknown learner 'knn-x'"),
        (["bench", "--learners", "knn-x"], "paper-knn"),
        (["bench", "--strategies", "guess"], "unknown strategy 'guess'"),
        (["bench", "--strategies", "guess"], "margin"),
        (["bench", "--seed", "x"], f"--seed: expected a seed within 0-{2**63 - 1}, got 'x'"),
        (["bench", "--budget", "0"], "--budget: expected a positive integer"),
        (["bench", "--backend", "spark"], "invalid choice: 'spark'"),
        (["bench", "--address", "tcp://127.0.0.1:1"], "add --backend"),
        (["bench", "--regimes", "night"], "valid regimes: daylight, noon"),
        (["bench", "--oracles", "nobody"], "valid oracles"),
        (["frob"], "invalid choice: 'frob'"),
    ],
)
def test_bad_input_is_one_line_with_valid_values(argv, match, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("colourgym: error: ")
    assert match in err


@pytest.mark.slow  # the quick suite end to end; in CI
def test_bench_json_and_out(tmp_path, capsys):
    assert main(["bench", *SMALL, "--json", "--out", str(tmp_path / "r")]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["summary"][0]["learner"] == "spheres"
    assert set(payload["files"]) == {"csv", "parquet", "png", "summary", "summary_csv",
                                     "manifest", "pooled", "pooled_csv", "pooled_png"}  # fmt: skip
    assert payload["pooled"] == json.loads((tmp_path / "r" / "pooled.json").read_text())
    manifest = json.loads((tmp_path / "r" / "manifest.json").read_text())
    assert manifest["seeds"] == [0] and "colour-science" in manifest["versions"]
    assert manifest["suite"]["learners"] == ["spheres"] and "pyarrow" in manifest["versions"]
    from colourgym.learners._fastpaths import fast_paths_status

    assert manifest["fast_paths"] == fast_paths_status()  # whether the private paths ran


@pytest.mark.slow
def test_bench_csv_is_byte_identical_for_the_same_seed(tmp_path, capsys):
    for d in ("a", "b", "c"):
        seed = "5" if d != "c" else "6"
        assert main(["bench", *SMALL, "--seed", seed, "--out", str(tmp_path / d)]) == 0
    a, b, c = ((tmp_path / d / "curves.csv").read_bytes() for d in "abc")
    assert a == b and a != c


@pytest.mark.slow  # the quick suite end to end; in CI
def test_bench_table(capsys):
    assert main(["bench", *SMALL]) == 0
    out = capsys.readouterr().out
    assert "acc@5" in out and "spheres" in out and "wall time" in out


def test_info_reports_a_gl_backend(capsys):
    assert main(["info", "--json", "--require-gl"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["gl_backend"] in ("EGL", "OSMesa")
    assert data["gl_renderer"]
    assert isinstance(data["fast_paths"]["enabled"], bool) and data["fast_paths"]["reason"]


def test_list_names_every_registry(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for word in ("totems", "paper-knn", "margin", "person", "paper9", "quick"):
        assert word in out


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "colourgym.cli", "--version"], capture_output=True, text=True
    )
    assert out.returncode == 0 and out.stdout.startswith("colourgym ")
