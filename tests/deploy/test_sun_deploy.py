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
    """A room has no sun, a file of colours alone no sun positions; one with them is taken."""
    from colourgym.deploy import read_samples
    from colourgym.teach._session import check_plain

    with pytest.raises(ColourGymError, match=r"webcam is indoors.*leave out \+sun"):
        pretrain(["buoys", "webcam"], n=10, features="lab+sun")
    csv = tmp_path / "s.csv"
    csv.write_text("r,g,b,name\n200,30,20,red\n20,200,30,green\n")
    with pytest.raises(ColourGymError, match=r"2 of the 2 samples read from files have none "
                       r"\(from .*s\.csv\).*sun_elevation and sun_azimuth.*sun="):  # fmt: skip
        pretrain(["buoys"], n=10, features="lab+sun", data=read_samples(csv))
    csv.write_text("r,g,b,name,sun_elevation,sun_azimuth\n200,30,20,red,12.5,-40\n"
                   "20,200,30,green,3.25,170\n")  # fmt: skip
    model = pretrain(["buoys"], ["noon"], learner="knn", n=12, people=2, features="lab+sun",
                     white_balance_cct=None, data=read_samples(csv))  # fmt: skip
    assert model.X.shape == (14, 5) and model.real.sum() == 2
    assert model.X[model.real].tolist() == [[200, 30, 20, 12.5, -40], [20, 200, 30, 3.25, 170]]
    assert [model.vocabulary.terms[i] for i in model.y[model.real]] == ["red", "green"]
    check_plain(model, "m.cgm")  # the station gives each answer its frame's sun
    # A model that does not see the sun takes the colours alone.
    plain = pretrain(["buoys"], ["noon"], n=12, people=2, data=read_samples(csv))
    assert plain.X.shape == (14, 3)
    assert plain.X[plain.real].tolist() == [[200, 30, 20], [20, 200, 30]]
    with pytest.raises(ColourGymError, match=r"divides each frame's light out.*lab\+sun"):
        pretrain(["buoys"], n=10, features="grey-world+lab+sun", data=read_samples(csv))


#: The suns the session's answers are given under (elevation, azimuth from the heading).
SESSION_SUNS = [(12.345678, -40.5), (3.25, 170.0), (-2.0, 359.99)]


@pytest.fixture(scope="module")
def sun_session(sun_file, tmp_path_factory):
    """A teaching session of three answers, each with its sun, on the +sun model."""
    from colourgym.teach import TeachSession

    folder = tmp_path_factory.mktemp("teach") / "day1"
    img = np.full((40, 90, 3), 90, np.uint8)
    patches = [("red", (200, 30, 35), 5), ("green", (40, 160, 60), 35), ("blue", (30, 60, 190), 65)]
    with TeachSession(folder, model=sun_file) as session:
        for (name, rgb, x), sun in zip(patches, SESSION_SUNS, strict=True):
            img[10:30, x : x + 20] = rgb
            mask = np.zeros(img.shape[:2], bool)
            mask[12:28, x + 2 : x + 18] = True
            session.add(img, mask, name, sun=sun)
        written = session.model()
    return folder, written


def test_a_sun_session_s_answers_top_up_a_sun_model(sun_session):
    from colourgym.deploy import read_samples

    folder, written = sun_session
    samples = read_samples(folder / "answers")
    assert len(samples) == 3 and samples.sun is not None
    np.testing.assert_allclose(samples.sun, SESSION_SUNS, atol=5e-5)
    model = pretrain(["buoys"], ["noon"], learner="knn", n=30, people=2, features="lab+sun",
                     white_balance_cct=None, data=samples)  # fmt: skip
    real = model.X[model.real]
    assert real.shape == (3, 5)
    np.testing.assert_allclose(real[:, 3:], SESSION_SUNS, atol=5e-5)  # to 4 decimals
    # The answers as the session itself trains on them: the same colours and suns.
    np.testing.assert_allclose(real, written.X[written.real], atol=1e-9)
    assert [model.vocabulary.terms[i] for i in model.y[model.real]] == ["red", "green", "blue"]
    assert model.groups[model.group[model.real][0]]["source"] == str(folder / "answers")


def test_a_session_s_bad_sun_is_refused_naming_its_line(sun_session, tmp_path):
    import shutil

    from colourgym.deploy import read_samples

    answers = tmp_path / "answers"
    shutil.copytree(sun_session[0] / "answers", answers)
    labels = answers / "labels.csv"
    good = labels.read_text()
    lines = good.splitlines()
    lines[2] = lines[2].replace(",3.2500,", ",93.0000,")  # the second answer's elevation
    assert lines[2] != good.splitlines()[2]
    labels.write_text("\n".join(lines) + "\n")
    with pytest.raises(ColourGymError, match=r"labels\.csv line 3: sun_elevation must be -90 to "
                       r"90 degrees and sun_azimuth finite degrees, got '93\.0000'"):  # fmt: skip
        read_samples(answers)
    lines[2] = good.splitlines()[2].replace(",170.0000", ",")  # an elevation without azimuth
    labels.write_text("\n".join(lines) + "\n")
    with pytest.raises(ColourGymError, match=r"line 3: give both sun_elevation and sun_azimuth"):
        read_samples(answers)


def test_samples_with_and_without_suns_are_refused_for_a_sun_model(sun_session, tmp_path):
    from colourgym.cli._pretrain import read_data

    csv = tmp_path / "plain.csv"
    csv.write_text("200,30,20,red\n20,200,30,green\n")
    data = read_data([sun_session[0] / "answers", csv])
    assert len(data) == 5 and data.sun is not None
    np.testing.assert_allclose(data.sun[:3], SESSION_SUNS, atol=5e-5)
    assert np.isnan(data.sun[3:]).all() and [g["source"] for g in data.groups] == [
        str(sun_session[0] / "answers"), str(csv)]  # fmt: skip
    with pytest.raises(ColourGymError, match=r"2 of the 5 samples read from files have none "
                       r"\(from .*plain\.csv\)"):  # fmt: skip
        pretrain(["buoys"], n=10, features="lab+sun", data=data)
    plain = pretrain(["buoys"], ["noon"], n=12, people=2, data=data)  # no sun needed
    assert plain.X.shape == (17, 3) and plain.real.sum() == 5


def test_evaluate_names_each_sample_under_its_own_sun(namer, sun_session):
    from colourgym.deploy import read_samples
    from colourgym.deploy._evaluate import evaluate

    samples = read_samples(sun_session[0] / "answers")
    result = evaluate(namer, data=samples)
    names = [namer.name_rgb(c, sun=s).name for c, s in zip(samples.X, samples.sun, strict=True)]
    want = np.mean(np.array(names) == samples.labels)
    assert result["n"] == 3 and result["accuracy"] == pytest.approx(want)
    confusion = np.array(result["confusion"])
    for label, name in zip(samples.labels, names, strict=True):
        assert confusion[namer.names.index(label), namer.names.index(name)] >= 1


def test_the_command_line_tops_up_and_scores_a_sun_model_with_a_session(
    sun_session, tmp_path, capsys
):
    import json

    from colourgym.cli import main
    from colourgym.deploy import load_model

    answers = str(sun_session[0] / "answers")
    out = tmp_path / "m.cgm"
    argv = ["pretrain", "--features", "lab+sun", "--data", answers, "--scenario", "buoys",
            "--n", "50", "--people", "2", "--out", str(out), "--quiet"]  # fmt: skip
    assert main(argv) == 0
    model = load_model(out)
    assert model.pipeline.sun_feature and model.real.sum() == 3
    np.testing.assert_allclose(model.X[model.real][:, 3:], SESSION_SUNS, atol=5e-5)
    capsys.readouterr()
    assert main(["evaluate", "--model", str(out), "--data", answers, "--json", "--quiet"]) == 0
    assert json.loads(capsys.readouterr().out)["n"] == 3
    csv = tmp_path / "plain.csv"
    csv.write_text("200,30,20,red\n")
    assert main(["evaluate", "--model", str(out), "--data", str(csv), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "1 of the 1 samples read from files has none" in err and "\n" not in err
