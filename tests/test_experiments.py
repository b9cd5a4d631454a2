"""The experiments pages' tables are those of the runs recorded under benchmarks/results/."""

import gzip
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from colourgym.bench._report import load_results
from colourgym.cli import main
from colourgym.utils import ColourGymError

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow  # end to end (subprocesses or a whole run): CI runs it
def test_every_table_is_what_its_recorded_run_gives():
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "experiments.py"), "tables",
                           "--check"], capture_output=True, text=True, cwd=ROOT)  # fmt: skip
    assert done.returncode == 0, done.stderr


def test_a_table_edited_by_hand_is_found(tmp_path, monkeypatch):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        import experiments
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    page = tmp_path / "standard.md"
    text = (ROOT / "docs" / "experiments" / "standard.md").read_text()
    page.write_text(text.replace("| paper-knn | random | 0.", "| paper-knn | random | 1.", 1))
    monkeypatch.setattr(experiments, "PAGES", tmp_path)
    monkeypatch.setattr(experiments, "BUILDERS", {"standard": experiments.standard})
    assert experiments.tables(check=True) == 1
    assert experiments.tables(check=False) == 0  # rewritten from the recorded run
    assert page.read_text() == text
    page.write_text(text.replace("<!-- table: standard -->", ""))
    assert experiments.tables(check=True) == 1  # no place for it


def test_a_folder_kept_with_curves_gzipped_reads_as_the_plain_one(tmp_path):
    out = tmp_path / "run"
    argv = ["bench", "--learners", "spheres", "--strategies", "random", "--seeds", "1",
            "--budget", "3", "--obs-mode", "features", "--quiet", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    kept = tmp_path / "kept"
    kept.mkdir()
    shutil.copyfile(out / "manifest.json", kept / "manifest.json")
    with (out / "curves.csv").open("rb") as src, gzip.open(kept / "curves.csv.gz", "wb") as dst:
        shutil.copyfileobj(src, dst)
    assert repr(load_results(kept)) == repr(load_results(out))  # nan is not nan: by text
    (kept / "curves.csv.gz").write_bytes(b"not gzip at all")
    with pytest.raises(ColourGymError, match="cannot read .*curves.csv.gz"):
        load_results(kept)
