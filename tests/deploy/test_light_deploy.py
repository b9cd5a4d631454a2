"""A model that sees the frame's light (``+light``): file, namer, tables, exports, top-up."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from colourgym.deploy import ColourNamer, FilledTable, LookupTable, pretrain, save_model
from colourgym.deploy._lut import answerer
from colourgym.learners import FeaturePipeline, estimate_light, mean_rgb
from colourgym.utils import ColourGymError

PIPELINE = FeaturePipeline("grey-world", "rgb", light_feature=True)


@pytest.fixture(scope="module")
def light_model():
    return pretrain(
        ["buoys"], ["noon", "sunset"], learner="knn", n=300, people=5, seed=4,
        features="grey-world+light", white_balance_cct=None,
    )  # fmt: skip


@pytest.fixture(scope="module")
def light_file(light_model, tmp_path_factory):
    return save_model(light_model, tmp_path_factory.mktemp("m") / "light.cgm")


@pytest.fixture(scope="module")
def namer(light_file):
    return ColourNamer.load(light_file, lut_cells=256)


def _by_model(namer, colours, light):
    """The model's own class index for corrected colours (n, 3) under a frame's light."""
    return namer.predict(np.asarray(colours, dtype=np.float64), light=light)


def test_pretraining_keeps_each_sample_s_light_beside_its_colour(light_model):
    X = light_model.X
    assert X.shape == (300, 6)
    # the light's colour: a white under the light, its brightest channel full
    assert np.allclose(X[:, 3:].max(axis=1), 255.0)
    noon = np.array([light_model.groups[g]["regime"] == "noon" for g in light_model.group])
    # the low sun's light is warmer than noon's: blue below red, much more so at sunset
    warmth = X[:, 3] - X[:, 5]
    assert np.median(warmth[~noon]) > np.median(warmth[noon]) + 20
    assert light_model.pipeline == PIPELINE


def test_the_file_reads_back_the_same_model(namer, light_model, light_file):
    from colourgym.deploy import read_header

    header = read_header(light_file)
    assert header["features"]["light_feature"] is True
    assert "the light's colour" in header["features"]["input"]
    assert header["arrays"]["X"]["shape"] == [300, 6]
    assert header["arrays"]["probe"]["shape"] == [512 * 3]
    assert np.array_equal(namer.model.X, light_model.X)
    assert np.array_equal(namer.estimator.predict(light_model.X),
                          light_model.estimator().predict(light_model.X))  # fmt: skip


def test_samples_without_their_light_are_refused(light_model):
    with pytest.raises(ColourGymError, match=r"takes 6 columns.*light's colour"):
        replace(light_model, X=light_model.X[:, :3])
    with pytest.raises(ColourGymError, match=r"takes 6 values a colour.*light="):
        ColourNamer(light_model).name_rgb([200.0, 30.0, 20.0])


def test_the_light_changes_what_the_model_says(namer):
    """The same corrected colour under a noon and a sunset light: the learner sees both."""
    colours = np.random.default_rng(0).uniform(0, 255, (400, 3))
    noon = namer.proba(colours, light=np.array([0.95, 1.0, 1.05]))
    sunset = namer.proba(colours, light=np.array([1.9, 1.0, 0.35]))
    assert np.abs(noon - sunset).max() > 0.3
    assert np.any(noon.argmax(axis=1) != sunset.argmax(axis=1))


def test_a_region_is_named_by_the_model_under_its_frame_s_light(namer, sunset_frame):
    image = sunset_frame.image
    light = estimate_light(image, "grey-world")
    shown = [m for m in sunset_frame.named_masks if m.sum() >= 30]
    assert shown
    for mask in shown:
        got = namer.name(image, mask)
        corrected = PIPELINE.correct(mean_rgb(image, mask), light)
        assert np.allclose(got.rgb, corrected)
        # the table's cell is the 8-bit colour: the model's own name there
        want = _by_model(namer, np.clip(np.rint(corrected), 0, 255)[None], light)[0]
        assert got.name == namer.names[want]
        assert namer.name_rgb(corrected, light=light).rgb.shape == (3,)


def test_every_pixel_is_named_as_the_model_names_it(namer, sunset_frame):
    image = sunset_frame.image
    light = namer.light(image)
    labels, conf = namer.label(image)
    corrected = PIPELINE.correct_frame(image, light).reshape(-1, 3)
    colours, inverse = np.unique(corrected, axis=0, return_inverse=True)
    want = _by_model(namer, colours, light)[inverse.ravel()]
    assert np.array_equal(labels.ravel(), want)
    assert conf.min() > 0
    # a second frame under the same light reads the filled table: the same answers
    again, _ = namer.label(image, light=light)
    assert np.array_equal(again, labels)


def test_found_regions_are_named_as_name_names_them(namer, sunset_frame):
    image = sunset_frame.image
    regions = namer.find_regions(image, min_area=20)
    assert regions
    for r in regions[:5]:
        assert namer.name(image, r.mask).name == r.name


def test_a_filled_table_is_the_whole_table_where_it_was_asked(small_model):
    """Filled cell by cell, a table answers as the table made over the whole cube does."""
    est = small_model.estimator()
    names = small_model.names
    whole = LookupTable.from_estimator(est, names, cells=64)
    filled = FilledTable(answerer(est.predict_proba, est.classes_, names), names, 64)
    pixels = np.random.default_rng(1).integers(0, 256, (50, 40, 3), dtype=np.uint8)
    for table in (filled, filled):  # the second time from the filled cells
        labels, codes = table.lookup_codes(pixels)
        want_labels, want_codes = whole.lookup_codes(pixels)
        assert np.array_equal(labels, want_labels) and np.array_equal(codes, want_codes)
    with pytest.raises(ColourGymError, match="no one table"):
        filled.save("x.npz")


def test_an_answer_on_the_boat_keeps_its_frame_s_light(namer, sunset_frame):
    image = sunset_frame.image
    mask = next(m for m in sunset_frame.named_masks if m.sum() >= 30)
    fresh = ColourNamer(namer.model, lut_cells=64)
    fresh.add(image, mask, "red")
    light = namer.light(image)
    want = PIPELINE.inputs(mean_rgb(image, mask), light)[0]
    assert fresh.model.X.shape == (301, 6) and np.allclose(fresh.model.X[-1], want)
    report = fresh.retrain()
    assert report.n_samples == 301 and report.n_answers == 1


def test_exports(namer, tmp_path):
    from colourgym.deploy import export_lut, export_onnx

    with pytest.raises(ColourGymError, match=r"--format lut.*frame's light.*--format onnx"):
        export_lut(namer, tmp_path / "t.npz")
    with pytest.raises(ColourGymError, match="no one lookup table"):
        _ = namer.lut
    pytest.importorskip("skl2onnx")
    pytest.importorskip("onnxruntime")
    import onnxruntime as ort

    out = export_onnx(namer, tmp_path / "m.onnx", check_n=3000)
    assert out["agreement"] >= 0.99
    session = ort.InferenceSession(str(tmp_path / "m.onnx"), providers=["CPUExecutionProvider"])
    assert session.get_inputs()[0].shape[1] == 6


def test_evaluation_on_simulated_people_gives_the_model_each_frame_s_light(namer):
    from colourgym.deploy._evaluate import evaluate

    result = evaluate(namer, scenarios=["buoys"], regimes=["sunset"], n=60, people=3, seed=9)
    assert result["n"] == 60
    # the model learned sunset: far above the one-in-nine of guessing
    assert result["accuracy"] > 0.5


def test_a_plain_model_s_tables_are_its_own_two(small_model):
    namer = ColourNamer(small_model, lut_cells=64)
    # the namer's own table whichever way it is asked for (here both have 64 cells)
    assert namer.table_at(None) is namer.lut and namer.table_at(None, 64) is namer.lut
    with pytest.raises(ColourGymError, match="tables have 64 cells a channel, not 128"):
        namer.table_at(None, 128)
