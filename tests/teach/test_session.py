"""The session folder: answers in the dataset format, crash-safe, one writer, undo, Train."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from teach_helpers import PATCHES, patch_image

from colourgym.deploy import load_model, read_samples
from colourgym.teach import COLUMNS, TeachSession, srgb_to_lab
from colourgym.teach._session import SessionLocked
from colourgym.utils import ColourGymError


def box_mask(shape, box):
    x, y, w, h = box
    m = np.zeros(shape[:2], bool)
    m[y : y + h, x : x + w] = True
    return m


def teach_all(session, seeds=(0, 1)):
    for seed in seeds:
        img = patch_image(seed)
        for name, _, box in PATCHES:
            session.add(
                img,
                box_mask(img.shape, box),
                name,
                seconds=1.5,
                info={"source": "test", "regime": "noon", "light": {"cct": 5000.0}},
            )


def test_answers_read_back_as_a_dataset(tmp_path):
    with TeachSession(tmp_path / "s") as s:
        teach_all(s)
        rgb = np.array([a.rgb for a in s.answers])
    samples = read_samples(tmp_path / "s" / "answers")
    assert len(samples) == 2 * len(PATCHES)
    assert list(samples.labels) == [p[0] for p in PATCHES] * 2
    # The mean colour the session recorded is the one the dataset reader computes.
    np.testing.assert_allclose(samples.X, rgb, atol=1e-3)
    # Near the painted colour (noise is +-6).
    np.testing.assert_allclose(rgb[: len(PATCHES)], [p[1] for p in PATCHES], atol=2.0)
    with open(tmp_path / "s" / "answers" / "labels.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == COLUMNS
    assert rows[0]["regime"] == "noon" and json.loads(rows[0]["light"]) == {"cct": 5000.0}
    assert rows[0]["seconds"] == "1.500" and rows[0]["asked"] == ""
    assert rows[0]["frame_x"] == "10" and rows[0]["frame_width"] == "40"


def test_reopened_session_is_the_same_and_deterministic(tmp_path):
    for name in ("a", "b"):
        with TeachSession(tmp_path / name) as s:
            teach_all(s)
            s.train()
    with TeachSession(tmp_path / "a") as a, TeachSession(tmp_path / "b") as b:
        assert [x.label for x in a.answers] == [x.label for x in b.answers]
        np.testing.assert_array_equal([x.rgb for x in a.answers], [x.rgb for x in b.answers])
        assert a.trained == b.trained and a.trained.k is not None
        probe = np.array([[200, 40, 40], [40, 40, 200], [235, 200, 60]])
        np.testing.assert_array_equal(a.namer.predict(probe), b.namer.predict(probe))


def test_train_reports_k_and_accuracy_and_writes_the_model_file(tmp_path):
    with TeachSession(tmp_path / "s") as s:
        with pytest.raises(ColourGymError, match="add an answer"):
            s.train()
        assert s.guess([1, 2, 3]) == (None, None)
        teach_all(s, seeds=(0, 1, 2))
        t = s.train()
        assert t.n_answers == t.n_samples == 18
        assert isinstance(t.k, int) and t.k >= 1
        assert t.validation_accuracy is not None and t.validation_accuracy > 0.8
        name, conf = s.guess([205, 35, 30])
        assert name == "red" and conf > 0.5
    model = load_model(tmp_path / "s" / "model.cgm")
    assert len(model) == 18 and model.real.all()


def test_a_base_model_is_topped_up(tmp_path):
    with TeachSession(tmp_path / "first") as s:
        teach_all(s, seeds=(0,))
        s.train()
    with TeachSession(tmp_path / "s", model=tmp_path / "first" / "model.cgm") as s:
        assert s.namer is not None  # the base model names before any answer
        teach_all(s, seeds=(1,))
        assert s.train().n_samples == 12
    with pytest.raises(ColourGymError, match="vocabulary"):
        TeachSession(tmp_path / "s", vocabulary="basic11")


def test_a_torn_last_row_is_dropped(tmp_path):
    with TeachSession(tmp_path / "s") as s:
        teach_all(s, seeds=(0,))
    path = tmp_path / "s" / "answers" / "labels.csv"
    with open(path, "a") as f:
        f.write("images/000007.png,masks/000007.png,red,7,2026")  # a crash mid-row
    with TeachSession(tmp_path / "s") as s:
        assert [a.id for a in s.answers] == list(range(1, 7))
    assert path.read_text().endswith("\n")
    read_samples(tmp_path / "s" / "answers")


def test_one_writer_per_folder(tmp_path):
    with TeachSession(tmp_path / "s"):
        with pytest.raises(SessionLocked, match="one writer"):
            TeachSession(tmp_path / "s")
    TeachSession(tmp_path / "s").close()  # released


def test_undo_and_stale_undo(tmp_path):
    with TeachSession(tmp_path / "s") as s:
        teach_all(s, seeds=(0,))
        with pytest.raises(ColourGymError, match="now #6, not #5"):
            s.undo(5)
        gone = s.undo(6)
        assert gone.id == 6 and len(s.answers) == 5
        assert not (tmp_path / "s" / "answers" / gone.row["image"]).exists()
        img = patch_image(3)
        assert s.add(img, box_mask(img.shape, PATCHES[0][2]), "red").id == 6
    assert len(read_samples(tmp_path / "s" / "answers")) == 6
    with TeachSession(tmp_path / "e") as s, pytest.raises(ColourGymError, match="no answer"):
        s.undo()


def test_unknown_names_are_refused_with_suggestions(tmp_path):
    with TeachSession(tmp_path / "s") as s:
        with pytest.raises(ColourGymError, match="did you mean green or grey"):
            s.check_name("gren")
        with pytest.raises(ColourGymError, match="valid names: grey, blue"):
            s.check_name("xyzzy")
        assert s.check_name("Purple") == "violet"  # paper9 calls purple violet
        assert "pink" in s.words()


def test_bad_session_files_are_refused_in_one_line(tmp_path):
    with TeachSession(tmp_path / "s") as s:
        teach_all(s, seeds=(0,))
    meta = tmp_path / "s" / "session.json"
    good = meta.read_text()
    meta.write_text("{not json")
    with pytest.raises(ColourGymError, match="is not a session file") as e:
        TeachSession(tmp_path / "s")
    assert "\n" not in str(e.value)
    meta.write_text(good.replace('"base": null', '"base": "../../etc/passwd"'))
    with pytest.raises(ColourGymError, match="base must be null"):
        TeachSession(tmp_path / "s")
    meta.write_text(good)
    labels = tmp_path / "s" / "answers" / "labels.csv"
    text = labels.read_text()
    labels.write_text(text.replace(",red,", ",xyzzy,", 1))
    with pytest.raises(ColourGymError, match="line 2: 'xyzzy' is not a colour name"):
        TeachSession(tmp_path / "s")
    (tmp_path / "s" / "answers" / "masks" / "000002.png").unlink()
    labels.write_text(text)
    with pytest.raises(ColourGymError, match="line 3: mask 'masks/000002.png' is not a file"):
        TeachSession(tmp_path / "s")
    labels.write_text(text.replace("images/000001.png", "../../x.png", 1))
    with pytest.raises(ColourGymError, match="line 2: image '../../x.png' is not a file"):
        TeachSession(tmp_path / "s")
    labels.write_text("a,b\n1,2\n")
    with pytest.raises(ColourGymError, match="has columns a, b"):
        TeachSession(tmp_path / "s")
    (tmp_path / "f").write_text("x")
    with pytest.raises(ColourGymError, match="is a file"):
        TeachSession(tmp_path / "f")


def test_lab_is_colour_sciences():
    import colour

    rgb = np.array([[200, 30, 35], [40, 160, 60]])
    want = colour.XYZ_to_Lab(colour.sRGB_to_XYZ(rgb / 255))
    np.testing.assert_allclose(srgb_to_lab(rgb), want)
    # White is L* 100, neutral.
    np.testing.assert_allclose(srgb_to_lab([255, 255, 255])[0], [100, 0, 0], atol=0.01)
