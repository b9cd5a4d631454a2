"""An interrupted suite resumes with nothing lost and nothing duplicated."""

import json
import os
import signal
import subprocess
import sys

import pytest
from _wait import wait_until

from colourgym.bench import make_suite, rows_to_csv, run_suite
from colourgym.bench._journal import PARTIAL, SUITE_FILE, run_suite_resumable
from colourgym.cli import main
from colourgym.utils import ColourGymError

SMALL = dict(n_seeds=2, budget=6, n_pool=20, n_test=20, checkpoints=(5,), obs_mode="features")
# Three seeds of one run each: units that take a tenth of a second.
TINY = dict(n_seeds=3, budget=3, n_pool=10, n_test=10, checkpoints=(3,), obs_mode="features",
            learners=("spheres",), strategies=("random",))  # fmt: skip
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


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_killed_midway_and_resumed_equals_an_uninterrupted_run(tmp_path, grid, workers):
    suite, full = grid
    with pytest.raises(Stop):
        run_suite_resumable(suite, 3, tmp_path, on_unit=_interrupt_after(2), workers=workers)
    assert (tmp_path / PARTIAL).exists()
    # A half-written line at the end, as a kill during a write leaves it.
    with (tmp_path / PARTIAL).open("a") as f:
        f.write('0c1d2e {"unit":["totems","dusk","dusk",4],"rows":[["quick","totems",0.5')
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True, workers=workers)
    assert resumed == 2 * suite.runs_per_unit
    assert rows_to_csv(rows) == full


def test_a_unit_cut_short_is_run_again(tmp_path, grid):
    suite, full = grid
    with pytest.raises(Stop):
        run_suite_resumable(suite, 3, tmp_path, on_unit=_interrupt_after(2))
    text = (tmp_path / PARTIAL).read_text()
    assert text.count("\n") == 2
    (tmp_path / PARTIAL).write_text(text[:-300])  # the second unit lost its end, mid-number
    notes = []
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True, on_note=notes.append)
    assert resumed == suite.runs_per_unit
    assert len(notes) == 1 and "line 2" in notes[0] and "\n" not in notes[0]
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
    assert json.loads((tmp_path / "a" / SUITE_FILE).read_text())["finished"] is True
    # Resuming a finished run rewrites its outputs from the journal and runs nothing.
    (tmp_path / "a" / "curves.csv").unlink()
    capsys.readouterr()
    assert main([*argv, "--out", str(tmp_path / "a"), "--resume", "--json"]) == 0
    err = capsys.readouterr().err
    assert "already finished" in err and "nothing is run again" in err
    assert (tmp_path / "a" / "curves.csv").read_bytes() == a
    meta = json.loads((tmp_path / "a" / "manifest.json").read_text())
    assert meta["resumed_runs"] == meta["runs"]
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
    journal = cut / PARTIAL
    try:
        # Kill it once a few units are on disk, before it is done.
        wait_until(lambda: journal.exists() and journal.read_text().count("\n") >= 3,
                   timeout=120, interval=0.05, what=f"three units in {journal}")  # fmt: skip
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    assert (cut / SUITE_FILE).exists() and not (cut / "curves.csv").exists()
    assert subprocess.run([*argv, "--out", str(cut), "--resume"],
                          capture_output=True).returncode == 0  # fmt: skip
    assert (cut / "curves.csv").read_bytes() == (whole / "curves.csv").read_bytes()
    assert json.loads((cut / SUITE_FILE).read_text())["finished"] is True


@pytest.fixture(scope="module")
def tiny():
    suite = make_suite("quick", **TINY)
    return suite, rows_to_csv(run_suite(suite, base_seed=3)[0])


def _lines(tmp_path):
    return (tmp_path / PARTIAL).read_text().splitlines(keepends=True)


def _edit(line, edit):
    """A journal line whose rows were changed by ``edit``, its checksum made to match."""
    import hashlib

    data = json.loads(line.split(" ", 1)[1])
    edit(data["rows"])
    body = json.dumps(data, separators=(",", ":"))
    return f"{hashlib.sha256(body.encode()).hexdigest()} {body}\n"


def _set(col, value):
    from colourgym.bench._runner import COLUMNS

    def edit(rows):
        rows[-1][COLUMNS.index(col)] = value

    return edit


@pytest.mark.parametrize(
    "damage, why",
    [
        (lambda line: line.replace("0.", "0.9", 1), "checksum"),  # edited, checksum kept
        (lambda line: line[:40], "cut off"),
        (lambda line: "\x00\xff" * 20 + "\n", "cut off"),
        (lambda line: _edit(line, _set("accuracy", 7.5)), "accuracy 7.5 is outside 0..1"),
        (lambda line: _edit(line, _set("accuracy", float("nan"))), "accuracy is NaN"),
        (lambda line: _edit(line, _set("ceiling", float("inf"))), "ceiling inf"),
        (lambda line: _edit(line, _set("person_seconds", -1.0)), "person_seconds -1.0"),
        (lambda line: _edit(line, _set("classes_discovered", -2)), "classes_discovered -2"),
        (lambda line: _edit(line, _set("n_answers", 99)), "n_answers 99 is outside"),
        (lambda line: _edit(line, _set("seed", 1.5)), "seed 1.5 is not an integer"),
        (lambda line: _edit(line, lambda rows: rows.pop()), "not the unit's runs"),
        (lambda line: _edit(line, _set("suite", "other")), "suite 'other'"),
    ],
)
def test_a_damaged_or_edited_unit_is_reported_and_run_again(tmp_path, tiny, damage, why):
    suite, full = tiny
    with pytest.raises(Stop):
        run_suite_resumable(suite, 3, tmp_path, on_unit=_interrupt_after(2))
    first, second = _lines(tmp_path)
    (tmp_path / PARTIAL).write_text(first + damage(second))
    notes = []
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True, on_note=notes.append)
    assert resumed == suite.runs_per_unit  # the first unit only
    assert len(notes) == 1 and why in notes[0] and "line 2" in notes[0]
    assert rows_to_csv(rows) == full
    # The journal now holds whole units only: a second resume reads every unit back.
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True)
    assert resumed == suite.n_runs and rows_to_csv(rows) == full


@pytest.mark.parametrize(
    "content",
    [b"\x89PNG\x00\xff", b"{not json", b"[1, 2, 3]", b'"a string"', None],
    ids=["binary", "invalid", "array", "string", "folder"],
)
def test_a_damaged_suite_record_is_one_line(tmp_path, tiny, content):
    suite = tiny[0]
    with pytest.raises(Stop):
        run_suite_resumable(suite, 0, tmp_path, on_unit=_interrupt_after(1))
    (tmp_path / SUITE_FILE).unlink()
    if content is None:
        (tmp_path / SUITE_FILE).mkdir()
    else:
        (tmp_path / SUITE_FILE).write_bytes(content)
    with pytest.raises(ColourGymError, match="choose another --out") as info:
        run_suite_resumable(suite, 0, tmp_path, resume=True)
    assert "\n" not in str(info.value)


def test_a_second_writer_is_refused_with_the_pid_of_the_first(tmp_path, capsys):
    code = (
        "import sys, time; from pathlib import Path; "
        "from colourgym.bench._journal import folder_lock\n"
        "with folder_lock(Path(sys.argv[1])):\n"
        "    print('locked', flush=True); time.sleep(60)"
    )
    holder = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE,
                              text=True)  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "locked"
        argv = ["bench", "--seeds", "1", "--budget", "3", "--learners", "spheres",
                "--strategies", "random", "--obs-mode", "features", "--out", str(tmp_path),
                "--quiet"]  # fmt: skip
        assert main(argv) == 1  # a state (another writer), not bad input
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"PID {holder.pid}" in err
        assert not (tmp_path / PARTIAL).exists()  # refused before any work
    finally:
        holder.kill()
        holder.wait()
    # Once the first writer is gone, the folder is free.
    assert main(argv) == 0
