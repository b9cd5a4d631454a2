import json

import numpy as np
import pytest

from colourgym.cli import main


def test_render_writes_image_masks_and_truth(tmp_path, capsys):
    assert main(["render", "dock", "--seed", "2", "--out", str(tmp_path)]) == 0
    truth = json.loads((tmp_path / "dock_seed2.json").read_text())
    assert truth["scenario"] == "dock" and len(truth["objects"]) == 3
    assert {o["attributes"]["shape"] for o in truth["objects"]} <= {
        "circle", "cross", "triangle", "rectangle",
    }  # fmt: skip
    import cv2
    from PIL import Image

    # The label PNG keeps the ids as its pixels, and a palette shows them in colour.
    with Image.open(tmp_path / "dock_seed2_masks.png") as img:
        assert img.mode == "P"
        labels = np.asarray(img)
        palette = np.array(img.getpalette()).reshape(-1, 3)
    assert labels.shape == (120, 160)
    ids = set(np.unique(labels).tolist())
    assert ids <= {0, 1, 2, 3} and len(ids) > 1
    shown = cv2.imread(str(tmp_path / "dock_seed2_masks.png"))  # what a viewer shows
    for i in ids - {0}:
        assert tuple(palette[i]) != (0, 0, 0)
        assert shown[labels == i].max() > 100  # not black
    image = cv2.imread(str(tmp_path / "dock_seed2.png"))
    assert image.shape == (120, 160, 3)


def test_render_is_reproducible(tmp_path):
    for d in ("a", "b"):
        assert main(["render", "totems", "--seed", "4", "--out", str(tmp_path / d)]) == 0
    a = (tmp_path / "a" / "totems_seed4.png").read_bytes()
    assert a == (tmp_path / "b" / "totems_seed4.png").read_bytes()
    ta = (tmp_path / "a" / "totems_seed4.json").read_text()
    assert ta == (tmp_path / "b" / "totems_seed4.json").read_text()


def test_render_grid_makes_a_contact_sheet(tmp_path):
    assert main(["render", "light-buoy", "--grid", "--rows", "1", "--out", str(tmp_path)]) == 0
    import cv2

    sheet = cv2.imread(str(tmp_path / "light-buoy_regimes.png"))
    assert sheet.shape[1] > 7 * 320  # one column per regime, tiles at twice the size


@pytest.mark.parametrize(
    "argv, match",
    [(["render", "harbour"], "valid scenarios"),
     (["render", "dock", "--regime", "night"], "valid regimes: daylight"),
     (["render", "dock", "--width", "0"], "--width: expected an integer within 1-8192, got 0")],
)  # fmt: skip
def test_render_bad_input(argv, match, capsys):
    assert main(argv) == 2
    assert match in capsys.readouterr().err


def test_oracle_report_json_and_files(tmp_path, capsys):
    argv = ["oracle-report", "--people", "3", "--surfaces", "30", "--scenes", "5", "--json",
            "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert (tmp_path / "oracle-report.json").exists() and (tmp_path / "oracle-report.txt").exists()
    assert (tmp_path / "oracle-report.png").read_bytes()[:4] == b"\x89PNG"
    assert "pre-generated" not in captured.err
    assert json.loads((tmp_path / "oracle-report.json").read_text()) == report
    assert report["parameters"]["n_scenes"] == 5 and "buoys" in report["constancy"]


def test_oracle_report_refuses_unknown_vocabulary(capsys):
    assert main(["oracle-report", "--vocabulary", "klingon"]) == 2
    assert "valid vocabularies" in capsys.readouterr().err


def test_illuminant_report_writes_its_table_and_json(tmp_path, capsys):
    argv = ["illuminant-report", "--scenarios", "buoys", "--regimes", "noon,sunset",
            "--train", "3", "--test", "2", "--width", "160", "--height", "120",
            "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    report = json.loads((tmp_path / "illuminant-report.json").read_text())
    assert set(report["cells"]) == {"buoys/noon", "buoys/sunset"}
    assert (tmp_path / "illuminant-report.txt").read_text().strip() == out.strip()
    assert "Gehler-Shi" in out and "\nsunset " in out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--scenarios", "lake"], "unknown scenario 'lake'"),
        (["--regimes", "dawn"], "unknown regime 'dawn' for totems; valid regimes: daylight, noon"),
        (["--train", "0"], "--train: expected an integer within 1-10000, got 0"),
    ],
)
def test_illuminant_report_refuses_bad_input_in_one_line(argv, message, capsys):
    assert main(["illuminant-report", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
