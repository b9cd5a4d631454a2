"""An interrupted suite resumes with nothing lost and nothing duplicated."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from colourgym.bench import make_suite, rows_to_csv, run_suite
from colourgym.bench._journal import PARTIAL, SUITE_FILE, run_suite_resumable
from colourgym.cli import main
from colourgym.utils import ColourGymError

SMALL = dict(n_seeds=2, budget=6, n_pool=20, n_test=20, checkpoints=(5,), obs_mode="features")
# Two seeds x two regimes x two oracles: four units of 2 x 2 x 2 runs.
GRID = dict(SMALL, regimes=("noon", "dusk"), oracles=("person", "deutan"), learners=("spheres",))


class Stop(Exception):
    pass


def _interrupt_after(n):
    seen = []

    def on_unit(unit):
        seen.append(unit)
        if len(seen) == n:
            raise Stop

    return on_unit


@pytest.fixture(scope="module")
def grid():
    suite = make_suite("quick", **GRID)
    return suite, rows_to_csv(run_suite(suite, base_seed=3)[0])


@pytest.mark.parametrize("workers", [1, 2])
def test_killed_midway_and_resumed_equals_an_uninterrupted_run(tmp_path, grid, workers):
    suite, full = grid
    with pytest.raises(Stop):
        run_suite_resumable(suite, 3, tmp_path, on_unit=_interrupt_after(2), workers=workers)
    assert (tmp_path / PARTIAL).exists()
    # A half-written row at the end, as a kill during a write leaves it.
    with (tmp_path / PARTIAL).open("a") as f:
        f.write("quick,totems,dusk,dusk,deutan,spheres,margin,4,1,0.5")
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True, workers=workers)
    assert resumed == 2 * suite.runs_per_unit
    assert rows_to_csv(rows) == full


def test_a_unit_cut_short_is_run_again(tmp_path, grid):
    suite, full = grid
    with pytest.raises(Stop):
        run_suite_resumable(suite, 3, tmp_path, on_unit=_interrupt_after(2))
    lines = (tmp_path / PARTIAL).read_text().splitlines(keepends=True)
    (tmp_path / PARTIAL).write_text("".join(lines[:-5]))  # the second unit lost its end
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True)
    assert resumed == suite.runs_per_unit
    assert rows_to_csv(rows) == full


def test_an_unfinished_run_is_not_overwritten_or_mixed(tmp_path):
    suite = make_suite("quick", **SMALL)
    with pytest.raises(Stop):
        run_suite_resumable(suite, 0, tmp_path, on_unit=_interrupt_after(1))
    with pytest.raises(ColourGymError, match="--resume"):
        run_suite_resumable(suite, 0, tmp_path)
    with pytest.raises(ColourGymError, match="another suite or base seed"):
        run_suite_resumable(suite, 1, tmp_path, resume=True)
    ident = json.loads((tmp_path / SUITE_FILE).read_text())
    ident["versions"]["scikit-learn"] = "0.1"
    (tmp_path / SUITE_FILE).write_text(json.dumps(ident))
    with pytest.raises(ColourGymError, match="other versions of scikit-learn"):
        run_suite_resumable(suite, 0, tmp_path, resume=True)


def test_cli_resume_writes_the_same_csv(tmp_path, capsys):
    argv = ["bench", "--seeds", "2", "--budget", "5", "--learners", "spheres",
            "--obs-mode", "features"]  # fmt: skip
    assert main([*argv, "--out", str(tmp_path / "a")]) == 0
    assert main([*argv, "--out", str(tmp_path / "b"), "--resume"]) == 0  # nothing to resume
    a = (tmp_path / "a" / "curves.csv").read_bytes()
    assert a == (tmp_path / "b" / "curves.csv").read_bytes()
    assert not (tmp_path / "a" / PARTIAL).exists()
    assert main(["bench", "--resume"]) == 2
    assert "give --out" in capsys.readouterr().err


@pytest.mark.slow
def test_a_killed_process_resumes_to_the_uninterrupted_table(tmp_path):
    argv = [sys.executable, "-m", "colourgym.cli", "bench", "--seeds", "6", "--budget", "8",
            "--learners", "spheres,knn", "--regimes", "noon,dusk", "--obs-mode", "features",
            "--quiet"]  # fmt: skip
    whole = tmp_path / "whole"
    assert subprocess.run([*argv, "--out", str(whole)], capture_output=True).returncode == 0
    cut = tmp_path / "cut"
    proc = subprocess.Popen([*argv, "--out", str(cut)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        # Kill it once a few units are on disk, before it is done.
        while time.monotonic() < deadline:
            journal = cut / PARTIAL
            if journal.exists() and journal.read_text().count("\n") > 1 + 3 * 4 * 8:
                break
            time.sleep(0.05)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert (cut / SUITE_FILE).exists() and not (cut / "curves.csv").exists()
    assert subprocess.run([*argv, "--out", str(cut), "--resume"],
                          capture_output=True).returncode == 0  # fmt: skip
    assert (cut / "curves.csv").read_bytes() == (whole / "curves.csv").read_bytes()
    assert not (cut / PARTIAL).exists()
