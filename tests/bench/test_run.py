"""The bench as a library call: bench.run journals, resumes and writes what the CLI writes."""

import json

import pytest

from colourgym.bench import BenchResult, make_suite, rows_to_csv, run
from colourgym.cli import main
from colourgym.utils import ColourGymError

# Today's default obs_mode and its FutureWarning are tests/test_deprecations.py's.
pytestmark = pytest.mark.filterwarnings("ignore:.*default obs_mode changes:FutureWarning")

SMALL = dict(n_seeds=2, budget=4, n_pool=12, n_test=12, checkpoints=(2, 4),
             obs_mode="features", learners=("spheres",))  # fmt: skip


def test_run_writes_what_the_command_line_writes(tmp_path, capsys):
    suite = make_suite("quick", **SMALL)
    result = run(suite, 3, out=tmp_path / "py")
    assert isinstance(result, BenchResult) and result.resumed == 0 and result.workers == 1
    argv = ["bench", "--learners", "spheres", "--seeds", "2", "--budget", "4", "--obs-mode",
            "features", "--seed", "3", "--quiet", "--out", str(tmp_path / "cli")]  # fmt: skip
    # the quick suite's pool and held-out sizes differ from SMALL's: compare with run() of it
    assert main(argv) == 0
    capsys.readouterr()
    cli_suite = make_suite("quick", learners=("spheres",), n_seeds=2, budget=4,
                           checkpoints=(2, 4), obs_mode="features")  # fmt: skip
    again = run(cli_suite, 3)
    assert (tmp_path / "cli" / "curves.csv").read_text() == rows_to_csv(again.rows)
    rows = (tmp_path / "py" / "curves.csv").read_text()
    assert rows == rows_to_csv(result.rows)
    assert set(result.files) >= {"csv", "parquet", "summary", "manifest", "pooled"}
    meta = json.loads((tmp_path / "py" / "manifest.json").read_text())
    assert meta["base_seed"] == 3 and meta["execution"]["workers"] == 1


def test_run_resumes_and_reads_a_finished_run_back(tmp_path):
    suite = make_suite("quick", **SMALL)
    first = run(suite, 0, out=tmp_path)
    again = run(suite, 0, out=tmp_path, resume=True)
    assert again.resumed == suite.n_runs
    assert rows_to_csv(again.rows) == rows_to_csv(first.rows)
    assert again.summary == first.summary


def test_run_refuses_bad_arguments_before_any_work(tmp_path):
    suite = make_suite("quick", **SMALL)
    with pytest.raises(ColourGymError, match="give --out"):
        run(suite, resume=True)
    with pytest.raises(ColourGymError, match="expected a Suite"):
        run("quick")
    with pytest.raises(ColourGymError, match="base seed must be an int >= 0"):
        run(suite, -1)
    with pytest.raises(ColourGymError, match="valid backends"):
        run(suite, backend="spark")
    assert not any(tmp_path.iterdir())


def test_the_guides_example_runs(docs, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = docs.block("guide/bench.md", "python", "from colourgym.bench import format_table")
    printed = []
    namespace = {"print": lambda *a: printed.append(a)}
    exec(compile(code, "bench.md", "exec"), namespace)
    assert namespace["result"].resumed == namespace["suite"].n_runs  # the second call
    assert "paper-knn" in printed[0][0] and (tmp_path / "results-py" / "curves.csv").exists()


def test_suite_from_takes_the_bench_options(tmp_path):
    from colourgym.bench._run import suite_from

    assert suite_from("quick", learners=None, n_seeds=None) == make_suite("quick")
    assert suite_from("quick", budget=7).checkpoints == (5,)
    assert suite_from("quick", budget=3).checkpoints == (3,)
    suite = suite_from("quick", learners=("spheres",), n_seeds=2, obs_mode="features")
    assert suite.learners == ("spheres",) and suite.n_seeds == 2
    path = tmp_path / "mine.toml"
    path.write_text('[suite]\nlearners = ["knn"]\nbudget = 6\ncheckpoints = [2, 6]\n')
    from_file = suite_from(str(path), n_seeds=1, budget=4)
    assert from_file.name == "mine" and from_file.learners == ("knn",)
    assert from_file.budget == 4 and from_file.checkpoints == (2,)
    with pytest.raises(ColourGymError, match="unknown suite 'nope'"):
        suite_from("nope")


def test_format_run_is_what_the_command_prints(tmp_path, capsys, monkeypatch):
    from colourgym.bench import _run
    from colourgym.bench._run import format_run, run_record, suite_from

    argv = ["bench", "--learners", "spheres", "--seeds", "1", "--budget", "4", "--obs-mode",
            "features", "--quiet", "--workers", "1"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out.splitlines()
    suite = suite_from("quick", learners=("spheres",), n_seeds=1, budget=4, obs_mode="features")
    result = run(suite, 0)
    text = format_run(result).splitlines()
    wall = [i for i, line in enumerate(text) if line.startswith("wall time ")]
    assert len(text) == len(printed) and len(wall) == 1
    assert text[: wall[0]] == printed[: wall[0]] and text[0].startswith("quick suite on totems")
    assert printed[wall[0]].endswith("(local, 1 worker)")
    record = run_record(result)
    assert record["runs"] == suite.n_runs and record["summary"] == result.summary
    monkeypatch.setattr(_run, "MAX_TABLE_LINES", 0)
    assert format_run(result) == "\n".join(text)  # no folder: the table all the same
    short = format_run(result, out=tmp_path).splitlines()
    assert short[1] == (f"the table by group has {len(result.summary)} lines: see "
                        f"{tmp_path / 'summary.csv'} or `colourgym report {tmp_path}`")  # fmt: skip
