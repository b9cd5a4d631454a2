"""The teaching station with a model that sees the sun's position (``+sun``)."""

from __future__ import annotations

import csv
import datetime as dt
import io
import json
import zipfile

import numpy as np
import pytest
from teach_helpers import PATCHES, teach_server

from colourgym.deploy import camera_sun, load_model, pretrain, save_model
from colourgym.teach import FrameHub, Station, TeachSession, create_app, make_source
from colourgym.teach._session import COLUMNS, COLUMNS_V1
from colourgym.teach._sources import FrameSun
from colourgym.utils import ColourGymError

pytest.importorskip("fastapi")
from fastapi.testclient import TestClient  # noqa: E402

JSON = {"Content-Type": "application/json"}
OCTET = {"Content-Type": "application/octet-stream"}


@pytest.fixture(scope="module")
def sun_file(tmp_path_factory):
    model = pretrain(["buoys"], ["noon", "sunset"], learner="knn", n=150, people=3, seed=4,
                     features="lab+sun", white_balance_cct=None)  # fmt: skip
    return save_model(model, tmp_path_factory.mktemp("m") / "sun.cgm")


def post(c, path, body):
    return c.post(path, content=json.dumps(body), headers=JSON)


@pytest.fixture
def scene_station(tmp_path, sun_file):
    session = TeachSession(tmp_path / "s", model=sun_file)
    hub = FrameHub(make_source("scene:buoys", regime="sunset", seed=0, width=160, height=120))
    hub.start()
    yield Station(session, hub, seed=0)
    hub.stop()
    session.close()


def test_a_simulated_source_gives_each_answer_its_scene_s_sun(scene_station, tmp_path):
    st = scene_station
    c = TestClient(create_app(st), base_url="http://127.0.0.1")
    state = c.get("/api/state").json()
    assert state["sees_sun"] is True and state["sun"] == "each scene's own sun"
    frame = st.hub.get(1)
    assert frame.sun is not None and frame.sun[0] < 15  # a sunset's sun, low
    shown = c.get("/api/regions/1").json()
    assert shown["info"]["sun"] == [round(v, 2) for v in frame.sun]
    regions = shown["regions"]
    assert len(regions) >= 2 and all(r["guess"] for r in regions)
    # the guess is the model's under the frame's sun
    namer = st.session.namer
    r0 = next(r for r in st.regions(1) if r["id"] == regions[0]["id"])
    rgb = frame.image[r0["mask"]].mean(axis=0)
    guess = post(c, "/api/guess", {"frame": 1, "region": regions[0]["id"]}).json()
    assert guess["guess"] == namer.name_rgb(rgb, sun=frame.sun).name
    assert guess["sun"] == [round(v, 2) for v in frame.sun]
    for r in regions[:2]:
        answer = {"frame": 1, "region": r["id"], "name": "red"}
        assert post(c, "/api/answers", answer).status_code == 200
    assert post(c, "/api/next", {}).json()["frame"] == 2
    second = st.hub.get(2)
    r = c.get("/api/regions/2").json()["regions"][0]
    answer = {"frame": 2, "region": r["id"], "name": "green"}
    assert post(c, "/api/answers", answer).status_code == 200
    suns = [frame.sun, frame.sun, second.sun]
    rows = list(csv.DictReader(open(st.session.labels_csv)))
    assert tuple(rows[0]) == COLUMNS
    for row, sun in zip(rows, suns, strict=True):
        kept = (float(row["sun_elevation"]), float(row["sun_azimuth"]))
        assert kept == pytest.approx(sun, abs=1e-4)
    assert c.get("/api/state").json()["answers"][-1]["sun"] == [round(v, 2) for v in second.sun]
    trained = post(c, "/api/train", {}).json()["trained"]
    assert trained["n_samples"] == 153 and trained["n_answers"] == 3
    model = load_model(st.session.folder / "model.cgm")
    assert model.pipeline.sun_feature and model.X.shape == (153, 5)
    np.testing.assert_allclose(model.X[-3:, 3:], suns, atol=1e-4)
    # Active mode and Find regions go by the frame's sun too
    ask = post(c, "/api/ask", {"strategy": "margin"}).json()["ask"]
    assert ask["frame"] == 2
    assert post(c, "/api/find", {"frame": 2}).status_code == 200
    # the answers travel with their sun: into a new session of the same model
    archive = c.get("/api/session/answers.zip").content
    other = TeachSession(tmp_path / "other", model=st.session.folder / "base.cgm")
    st2 = Station(other, st.hub)
    try:
        c2 = TestClient(create_app(st2), base_url="http://127.0.0.1")
        r = c2.post("/api/session/answers", content=archive, headers=OCTET)
        assert r.json() == {"added": 3}
        assert [a.sun for a in other.answers] == [a.sun for a in st.session.answers]
        with zipfile.ZipFile(io.BytesIO(archive)) as z:
            labels = z.read("labels.csv").decode()
            members = {n: z.read(n) for n in z.namelist() if n != "labels.csv"}

        def upload(rows):
            out, buf = io.StringIO(), io.BytesIO()
            w = csv.DictWriter(out, COLUMNS, lineterminator="\n")
            w.writeheader()
            w.writerows(rows)
            with zipfile.ZipFile(buf, "w") as z:
                z.writestr("labels.csv", out.getvalue())
                for n, data in members.items():
                    z.writestr(n, data)
            return c2.post("/api/session/answers", content=buf.getvalue(), headers=OCTET)

        for el, az, says in (("", "", "line 3: no sun_elevation"),
                             ("95", "10", "line 3: sun_elevation must be -90 to 90"),
                             ("20", "", "line 3: give both sun_elevation and")):  # fmt: skip
            rows = list(csv.DictReader(io.StringIO(labels)))
            rows[1]["sun_elevation"], rows[1]["sun_azimuth"] = el, az
            r = upload(rows)
            assert r.status_code == 422 and says in r.json()["error"], r.json()
        assert len(other.answers) == 3
    finally:
        other.close()


def test_a_source_without_the_sun_takes_it_from_the_person(tmp_path, sun_file, patch_folder):
    img = {"frame": 1, "box": list(PATCHES[0][2])}
    for given, want in (
        (FrameSun(sun="12,-170"), (12.0, -170.0)),
        (FrameSun(sun=(5, 200)), (5.0, -160.0)),
        (FrameSun(latitude=1.35, longitude=103.68, heading=280, camera_yaw=5,
                  time="2026-10-15T17:00+08:00"),
         tuple(camera_sun(dt.datetime(2026, 10, 15, 9, tzinfo=dt.UTC), 1.35, 103.68, 285.0))),
    ):  # fmt: skip
        folder = tmp_path / f"s{len(list(tmp_path.iterdir()))}"
        session = TeachSession(folder, model=sun_file)
        hub = FrameHub(make_source(str(patch_folder)), sun=given)
        hub.start()
        try:
            st = Station(session, hub)
            c = TestClient(create_app(st), base_url="http://127.0.0.1")
            assert post(c, "/api/answers", {**img, "name": "red"}).status_code == 200
            assert session.answers[-1].sun == pytest.approx(want, abs=1e-4)
            assert c.get("/api/state").json()["sun"] == given.describe()
        finally:
            hub.stop()
            session.close()
    # the place and heading at each frame's own time, when no time is given
    clock = FrameSun(latitude=-33.9, longitude=151.2, heading=10.0)
    hub = FrameHub(make_source(str(patch_folder)), sun=clock)
    hub.start()
    try:
        frame = hub.get(1)
        assert frame.time is not None
        np.testing.assert_allclose(frame.sun, camera_sun(frame.time, -33.9, 151.2, 10.0))
        # a session of the +sun model reopened without the sun is refused
        with TeachSession(folder) as resumed:
            bare = FrameHub(make_source(str(patch_folder)))
            with pytest.raises(ColourGymError, match=r"does not know it: give --sun") as e:
                Station(resumed, bare)
            assert "\n" not in str(e.value)
    finally:
        hub.stop()


def test_the_command_refuses_a_sun_model_without_a_sun_in_one_line(tmp_path, sun_file, capsys,
                                                                   patch_folder):  # fmt: skip
    from colourgym.cli import main

    base = ["teach", "--model", str(sun_file), "--port", "0"]
    for i, (extra, match) in enumerate((
        (["--source", str(patch_folder)], "does not know it: give --sun ELEVATION,AZIMUTH"),
        (["--source", "scene:webcam"], "is indoors, under lamps, with no sun"),
        (["--source", "scene:buoys", "--sun", "10,30"], "a simulated source knows each frame"),
        (["--source", str(patch_folder), "--latitude", "1.35"], "--heading missing"),
        (["--source", str(patch_folder), "--sun", "10,30", "--heading", "4"], "not both"),
        (["--source", str(patch_folder), "--sun", "100,30"], "within -90 to 90"),
        (["--source", str(patch_folder), "--latitude", "1", "--longitude", "2", "--heading",
          "3", "--time", "2026-10-15T17:00"], "has no time zone"),
    )):  # fmt: skip
        session = tmp_path / f"s{i}"
        assert main([*base, "--session", str(session), *extra]) == 2, extra
        err = capsys.readouterr().err.strip()
        assert match in err and len(err.splitlines()) == 1, (extra, err)
        assert not session.exists()  # refused before the session folder is made


def test_sessions_before_the_sun_columns_read_and_refuse_a_sun_model(tmp_path, sun_file,
                                                                     patch_folder):  # fmt: skip
    from teach_helpers import patch_image

    img = patch_image(0)
    mask = np.zeros(img.shape[:2], bool)
    mask[10:40, 10:50] = True
    with TeachSession(tmp_path / "s") as s:
        s.add(img, mask, "red")
        s.add(img, mask, "red", sun=(10.0, 20.0))
    labels = tmp_path / "s" / "answers" / "labels.csv"
    rows = list(csv.DictReader(open(labels)))
    out = io.StringIO()
    w = csv.DictWriter(out, COLUMNS_V1, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    w.writerows(rows[:1])
    labels.write_text(out.getvalue())  # as an older colourgym wrote it
    with TeachSession(tmp_path / "s") as s:
        assert len(s.answers) == 1 and s.answers[0].sun is None
        assert labels.read_text().splitlines()[0] == ",".join(COLUMNS)
        with pytest.raises(ColourGymError, match=r"1 of this session's answers \(#1...\) were "
                           "kept without it"):  # fmt: skip
            s.replace_base(sun_file)
    text = labels.read_text()
    labels.write_text(text.replace(",,\n", ",91,0\n"))  # the row's sun: elevation 91
    with pytest.raises(ColourGymError, match="line 2: sun_elevation must be -90 to 90"):
        TeachSession(tmp_path / "s")


@pytest.mark.slow
def test_teach_serves_a_sun_model_on_simulated_scenes_and_trains_it(tmp_path, sun_file):
    import urllib.request

    session = tmp_path / "s"
    args = ("--model", str(sun_file), "--source", "scene:buoys", "--regime", "golden-hour",
            "--width", "160", "--height", "120", "--session", str(session))  # fmt: skip

    def call(url, path, body=None):
        req = urllib.request.Request(url + path, method="GET" if body is None else "POST",
                                     headers=JSON, data=None if body is None else
                                     json.dumps(body).encode())  # fmt: skip
        with urllib.request.urlopen(req, timeout=60) as resp:
            return json.load(resp)

    with teach_server(*args) as (url, _):
        shown = call(url, "api/regions/1")
        sun = shown["info"]["sun"]
        assert -90 <= sun[0] <= 90 and shown["regions"]
        region = shown["regions"][0]["id"]
        call(url, "api/answers", {"frame": 1, "region": region, "name": "yellow"})
        trained = call(url, "api/train", {})["trained"]
        assert trained["n_answers"] == 1
        state = call(url, "api/state")
        assert state["sees_sun"] and state["answers"][0]["sun"] == sun
    model = load_model(session / "model.cgm")
    assert model.pipeline.sun_feature and model.X.shape[1] == 5
    np.testing.assert_allclose(model.X[-1, 3:], sun, atol=0.01)
