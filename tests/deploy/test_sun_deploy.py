"""A model that sees the sun's position (``+sun``): file, namer, tables, exports, top-up."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from colourgym.deploy import ColourNamer, pretrain, save_model
from colourgym.learners import FeaturePipeline, mean_rgb
from colourgym.utils import ColourGymError

PIPELINE = FeaturePipeline(None, "lab", sun_feature=True)


@pytest.fixture(scope="module")
def sun_model():
    return pretrain(
        ["buoys"], ["noon", "sunset"], learner="knn", n=300, people=5, seed=4,
        features="lab+sun", white_balance_cct=None,
    )  # fmt: skip


@pytest.fixture(scope="module")
def sun_file(sun_model, tmp_path_factory):
    return save_model(sun_model, tmp_path_factory.mktemp("m") / "sun.cgm")


@pytest.fixture(scope="module")
def namer(sun_file):
    return ColourNamer.load(sun_file, lut_cells=256)


@pytest.fixture(scope="module")
def sunset(sunset_frame):
    """The conftest's frame of buoys at sunset (seed 11) and its scene's sun position."""
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    scene = make_scenario("buoys", regime="sunset").sample(spawn_streams(11).scene)
    return sunset_frame, np.array(scene.sun_position())


def test_pretraining_keeps_each_sample_s_sun_beside_its_colour(sun_model):
    from colourgym.scene._lighting import REGIMES

    X = sun_model.X
    assert X.shape == (300, 5)
    assert np.all((X[:, :3] >= 0) & (X[:, :3] <= 255))
    regime = np.array([sun_model.groups[g]["regime"] for g in sun_model.group])
    for name in ("noon", "sunset"):
        lo, hi = REGIMES[name].elevation_deg  # what the regime draws its sun from
        el = X[regime == name, 3]
        assert el.min() >= lo - 0.5 and el.max() <= hi + 0.5  # refraction aside
    assert np.all(np.abs(X[:, 4]) <= 180.0)
    assert len(np.unique(X[:, 4])) > 5  # each scene's camera its own heading
    assert sun_model.pipeline == PIPELINE


def test_the_file_reads_back_the_same_model(namer, sun_model, sun_file):
    from colourgym.deploy import read_header

    header = read_header(sun_file)
    assert header["features"]["sun_feature"] is True
    assert "sun's elevation" in header["features"]["sun"]
    assert header["arrays"]["X"]["shape"] == [300, 5]
    assert header["arrays"]["probe"]["shape"] == [512 * 3]  # the grid under three suns
    assert np.array_equal(namer.model.X, sun_model.X)
    assert np.array_equal(namer.estimator.predict(sun_model.X),
                          sun_model.estimator().predict(sun_model.X))  # fmt: skip


def test_samples_without_their_sun_are_refused(sun_model):
    with pytest.raises(ColourGymError, match=r"takes 5 columns.*sun's elevation"):
        replace(sun_model, X=sun_model.X[:, :3])
    high = sun_model.X.copy()
    high[0, 3] = 120.0
    with pytest.raises(ColourGymError, match="within -90 to 90"):
        replace(sun_model, X=high)
    namer = ColourNamer(sun_model)
    with pytest.raises(ColourGymError, match=r"takes 5 values a colour.*sun="):
        namer.name_rgb([200.0, 30.0, 20.0])
    with pytest.raises(ColourGymError, match=r"sees the sun's position: give sun="):
        namer.table_at()


def test_the_sun_changes_what_the_model_says(namer):
    """The same colours under a high sun behind the camera and a low one ahead of it."""
    colours = np.random.default_rng(0).uniform(0, 255, (400, 3))
    high = namer.proba(colours, sun=(60.0, 180.0))
    low = namer.proba(colours, sun=(2.0, 10.0))
    assert np.abs(high - low).max() > 0.3
    assert np.any(high.argmax(axis=1) != low.argmax(axis=1))


def test_a_region_is_named_by_the_model_under_its_frame_s_sun(namer, sunset):
    frame, sun = sunset
    image = frame.image
    shown = [m for m in frame.named_masks if m.sum() >= 30]
    assert shown
    at = namer.table_sun(sun)  # the table's sun: to half a degree up, two around
    assert np.all(np.abs(at - sun) <= np.array(namer.SUN_STEP_DEG) / 2 + 1e-9)
    for mask in shown:
        got = namer.name(image, mask, sun=sun)
        rgb = mean_rgb(image, mask)
        assert np.allclose(got.rgb, rgb)
        want = namer.predict(np.clip(np.rint(rgb), 0, 255)[None], sun=at)[0]
        assert got.name == namer.names[want]
    with pytest.raises(ColourGymError, match="sun="):
        namer.name(image, shown[0])


def test_every_pixel_is_named_as_the_model_names_it(namer, sunset):
    frame, sun = sunset
    image = frame.image
    labels, conf = namer.label(image, sun=sun)
    colours, inverse = np.unique(image.reshape(-1, 3), axis=0, return_inverse=True)
    want = namer.predict(colours.astype(np.float64), sun=namer.table_sun(sun))[inverse.ravel()]
    assert np.array_equal(labels.ravel(), want) and conf.min() > 0
    # a next frame under nearly the same sun reads the same, filled table
    assert namer.table_at(sun=sun + [0.1, 0.5]) is namer.table_at(sun=sun)
    assert namer.table_at(sun=sun + [3.0, 0.0]) is not namer.table_at(sun=sun)
    regions = namer.find_regions(image, min_area=20, sun=sun)
    assert regions
    for r in regions[:5]:
        assert namer.name(image, r.mask, sun=sun).name == r.name


def test_an_answer_on_the_boat_keeps_its_frame_s_sun(namer, sunset):
    frame, sun = sunset
    mask = next(m for m in frame.named_masks if m.sum() >= 30)
    fresh = ColourNamer(namer.model, lut_cells=64)
    fresh.add(frame.image, mask, "red", sun=sun)
    want = np.concatenate([mean_rgb(frame.image, mask), sun])
    assert fresh.model.X.shape == (301, 5) and np.allclose(fresh.model.X[-1], want)
    assert fresh.retrain().n_answers == 1
    with pytest.raises(ColourGymError, match="sun="):
        fresh.add(frame.image, mask, "red")


def test_onnx_takes_the_sun_as_inputs(namer, tmp_path):
    """(Its lookup table, one for each sun of a grid: ``test_sun_lut.py``.)"""
    from colourgym.deploy import export_onnx

    with pytest.raises(ColourGymError, match=r"has no one lookup table.*its sun table"):
        _ = namer.lut
    pytest.importorskip("skl2onnx")
    ort = pytest.importorskip("onnxruntime")
    r = export_onnx(namer, tmp_path / "m.onnx", check_n=3000)
    assert r["agreement"] >= 0.99
    # The graph takes the colour, then the sun's elevation and azimuth, and puts them in
    # CIELAB and sun_columns itself: random colours under random suns name as the model does.
    rng = np.random.default_rng(5)
    colours = rng.uniform(0, 255, (2000, 3))
    suns = np.column_stack([rng.uniform(-5, 70, 2000), rng.uniform(-180, 180, 2000)])
    X = np.hstack([colours, suns]).astype(np.float32)
    session = ort.InferenceSession(r["path"], providers=["CPUExecutionProvider"])
    got = session.run(None, {"input": X})[0]
    import json

    names = json.loads(session.get_modelmeta().custom_metadata_map["colourgym_names"])
    want = np.asarray(namer.names)[namer.predict(X.astype(np.float64))]
    assert np.mean(np.array([names[int(i)] for i in got]) == want) >= 0.99


@pytest.mark.parametrize("features", ["lab+sun", "grey-world+lab+light", "rgb+sun", "lab"])
def test_the_onnx_features_are_the_pipeline_s(features):
    """The graph's colour space and sun columns, against the pipeline's own in float64."""
    pytest.importorskip("skl2onnx")
    ort = pytest.importorskip("onnxruntime")
    from onnx import helper

    from colourgym.deploy._export import _features_graph

    pipeline = FeaturePipeline.parse(features)
    rng = np.random.default_rng(0)
    n = 4000
    # Every corner and edge of the cube, dark colours about sRGB's knee, then random ones.
    corners = np.array(np.meshgrid(*[[0, 1, 10, 11, 128, 254, 255]] * 3)).reshape(3, -1).T
    colours = np.vstack([corners, rng.uniform(0, 255, (n - len(corners), 3))])
    columns = [colours]
    if pipeline.light_feature:
        columns.append(rng.uniform(1, 255, (n, 3)))
    if pipeline.sun_feature:
        columns.append(np.column_stack([rng.uniform(-90, 90, n), rng.uniform(-720, 720, n)]))
    X = np.hstack(columns)
    empty = helper.make_model(helper.make_graph([], "g", [], []),
                              opset_imports=[helper.make_opsetid("", 17)])  # fmt: skip
    graph = _features_graph(pipeline, empty)
    session = ort.InferenceSession(graph.SerializeToString(), providers=["CPUExecutionProvider"])
    got = session.run(None, {"input": X.astype(np.float32)})[0]
    want = pipeline.input_transformer().fit_transform(X)
    assert got.shape == want.shape
    np.testing.assert_allclose(got, want, atol=2e-3, rtol=1e-4)


def test_evaluation_gives_the_model_each_frame_s_sun(namer):
    from colourgym.deploy._evaluate import evaluate

    result = evaluate(namer, scenarios=["buoys"], regimes=["sunset"], n=60, people=3, seed=9)
    assert result["n"] == 60 and result["accuracy"] > 0.5
    with pytest.raises(ColourGymError, match=r"webcam is indoors"):
        evaluate(namer, scenarios=["webcam"], n=10)


def test_no_sun_no_model(tmp_path):
    """A room has no sun, a file of samples no sun positions; the teaching station takes it."""
    from colourgym.deploy import read_samples
    from colourgym.teach._session import check_plain

    with pytest.raises(ColourGymError, match=r"webcam is indoors.*leave out \+sun"):
        pretrain(["buoys", "webcam"], n=10, features="lab+sun")
    csv = tmp_path / "s.csv"
    csv.write_text("r,g,b,name\n200,30,20,red\n20,200,30,green\n")
    with pytest.raises(ColourGymError, match=r"without it.*sun="):
        pretrain(["buoys"], n=10, features="lab+sun", data=read_samples(csv))
    model = pretrain(["buoys"], ["noon"], learner="knn", n=12, people=2, features="lab+sun",
                     white_balance_cct=None)  # fmt: skip
    check_plain(model, "m.cgm")  # the station gives each answer its frame's sun
