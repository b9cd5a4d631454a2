"""A model whose features divide out the frame's light: file, namer, lookup table, bench."""

from __future__ import annotations

import numpy as np
import pytest

from colourgym.deploy import ColourNamer, pretrain, save_model
from colourgym.learners import FeaturePipeline, estimate_light, mean_rgb
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def corrected_model():
    return pretrain(
        ["buoys"], ["noon", "sunset"], learner="knn", n=300, people=5, seed=4,
        features="grey-world+lab", white_balance_cct=None,
    )  # fmt: skip


@pytest.fixture(scope="module")
def namer(corrected_model, tmp_path_factory):
    path = save_model(corrected_model, tmp_path_factory.mktemp("m") / "gw.cgm")
    return ColourNamer.load(path, lut_cells=64)


def test_the_file_records_the_pipeline_and_reads_it_back(namer, corrected_model):
    assert namer.pipeline == FeaturePipeline("grey-world", "lab")
    feats = namer.info()["features"]
    assert feats["constancy"] == "grey-world" and feats["space"] == "lab"
    assert "divided out" in feats["input"]
    # the estimator takes corrected sRGB and puts it in CIELAB itself
    assert namer.estimator.steps[0][0] == "lab"
    assert np.array_equal(namer.model.X, corrected_model.X)


def test_a_region_is_named_from_its_corrected_mean(namer, sunset_frame):
    image = sunset_frame.image
    light = estimate_light(image, "grey-world")
    assert np.allclose(namer.light(image), light)
    shown = [m for m in sunset_frame.named_masks if m.sum() >= 30]
    assert shown
    for mask in shown:
        got = namer.name(image, mask)
        want = FeaturePipeline("grey-world").correct(mean_rgb(image, mask), light)
        assert np.allclose(got.rgb, want)
        assert got.name == namer.names[int(namer.lut.lookup_values(want)[0])]
        # a light given is used as it is, not estimated again
        again = namer.name(image, mask, light=light)
        assert again.name == got.name and np.array_equal(again.rgb, got.rgb)
    # a different light changes the colour asked about: the correction is applied
    other = namer.name(image, shown[0], light=np.array([0.6, 1.0, 1.5]))
    assert not np.allclose(other.rgb, namer.name(image, shown[0]).rgb)


def test_pixels_meet_the_table_after_the_same_correction(namer, sunset_frame):
    image = sunset_frame.image
    light = namer.light(image)
    labels, _ = namer.label(image)
    corrected = FeaturePipeline("grey-world").correct_frame(image, light)
    want, _ = namer.lut.lookup(corrected)
    assert np.array_equal(labels, want)
    plain, _ = namer.lut.lookup(image)
    assert not np.array_equal(labels, plain)


def test_found_regions_are_named_as_name_names_them(namer, sunset_frame):
    image = sunset_frame.image
    regions = namer.find_regions(image, min_area=20)
    assert regions
    for r in regions[:5]:
        assert namer.name(image, r.mask).name == r.name


def test_answers_added_on_the_boat_are_corrected_by_their_frame(namer, sunset_frame):
    image = sunset_frame.image
    mask = next(m for m in sunset_frame.named_masks if m.sum() >= 30)
    fresh = ColourNamer(namer.model, lut_cells=64)
    fresh.add(image, mask, "red")
    want = FeaturePipeline("grey-world").correct(mean_rgb(image, mask), namer.light(image))
    assert np.allclose(fresh.model.X[-1], want)


def test_samples_without_frames_are_refused_for_a_corrected_model(namer):
    from colourgym.deploy._data import Samples
    from colourgym.deploy._evaluate import evaluate

    data = Samples(np.array([[200.0, 30.0, 20.0]]), np.array(["red"]), np.zeros(1, int),
                   ({"source": "x.csv"},))  # fmt: skip
    with pytest.raises(ColourGymError, match="without their frames"):
        evaluate(namer, data=data)


def test_a_model_file_from_elsewhere_with_an_unknown_pipeline_is_refused(corrected_model):
    from dataclasses import replace

    with pytest.raises(ColourGymError, match="valid: grey-world"):
        replace(corrected_model, features={**corrected_model.features, "constancy": "magic"})


def test_onnx_export_builds_cielab_and_refuses_a_space_it_cannot(namer, tmp_path):
    from colourgym.deploy import export_onnx

    pytest.importorskip("skl2onnx")
    pytest.importorskip("onnxruntime")
    # CIELAB of the corrected colour is computed in the graph: the model's names, nearly all.
    assert export_onnx(namer, tmp_path / "m.onnx", check_n=3000)["agreement"] >= 0.99
    hsv = pretrain(["buoys"], ["noon"], learner="knn", n=60, people=2, seed=1, features="hsv")
    with pytest.raises(ColourGymError, match="builds rgb and lab.*--format lut"):
        export_onnx(ColourNamer(hsv), tmp_path / "h.onnx")


def test_features_mode_grey_world_is_the_image_s(renderer):
    """The patch sampler's grey world (the frame's mean, analytic) against the rendered frame's.

    By day the two agree within a degree or two; at sunset the frame clips the sun's glow,
    which the image's estimator leaves out and the sampler keeps, so the bound there is wider.
    """
    from colourgym.envs._objects import ObjectSource
    from colourgym.learners import reproduction_error
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    for regime, bound in (("noon", 2.0), ("overcast", 2.0)):
        scenario = make_scenario("buoys", regime=regime)
        a = ObjectSource(scenario, "features", estimators=("grey-world",))
        b = ObjectSource(scenario, "image", estimators=("grey-world",))
        try:
            la = np.array([v.lights["grey-world"] for v in a.views(spawn_streams(3), 5)])
            lb = np.array([v.lights["grey-world"] for v in b.views(spawn_streams(3), 5)])
        finally:
            b.close()
        err = reproduction_error(la, lb)
        assert np.median(err) < bound, (regime, err)
    with pytest.raises(ColourGymError, match="features mode draws no frame"):
        ObjectSource(scenario, "features", estimators=("grey-edge",))
