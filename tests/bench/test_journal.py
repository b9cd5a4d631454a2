"""An interrupted suite resumes with nothing lost and nothing duplicated."""

import pytest

from colourgym.bench import make_suite, rows_to_csv, run_suite
from colourgym.bench._journal import PARTIAL, run_suite_resumable
from colourgym.cli import main
from colourgym.utils import ColourGymError

SMALL = dict(n_seeds=2, budget=6, n_pool=20, n_test=20, checkpoints=(5,), obs_mode="features")


class Stop(Exception):
    pass


def _interrupt_after(n):
    seen = []

    def on_run(key):
        seen.append(key)
        if len(seen) == n:
            raise Stop

    return on_run


def test_killed_midway_and_resumed_equals_an_uninterrupted_run(tmp_path):
    suite = make_suite("quick", **SMALL)
    full = rows_to_csv(run_suite(suite, base_seed=3)[0])
    with pytest.raises(Stop):
        run_suite_resumable(suite, 3, tmp_path, on_run=_interrupt_after(3))
    assert (tmp_path / PARTIAL).exists()
    # A half-written row at the end, as a kill during a write leaves it.
    with (tmp_path / PARTIAL).open("a") as f:
        f.write("quick,totems,person,spheres,margin,4,1,0.5")
    rows, _, resumed = run_suite_resumable(suite, 3, tmp_path, resume=True)
    assert resumed == 3
    assert rows_to_csv(rows) == full


def test_an_unfinished_run_is_not_overwritten_or_mixed(tmp_path):
    suite = make_suite("quick", **SMALL)
    with pytest.raises(Stop):
        run_suite_resumable(suite, 0, tmp_path, on_run=_interrupt_after(1))
    with pytest.raises(ColourGymError, match="--resume"):
        run_suite_resumable(suite, 0, tmp_path)
    with pytest.raises(ColourGymError, match="another suite or base seed"):
        run_suite_resumable(suite, 1, tmp_path, resume=True)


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
