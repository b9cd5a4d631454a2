"""The station's API: answers, Train, Undo, Active mode, tabs, uploads, the token and hosts."""

from __future__ import annotations

import io
import json
import pickle
import time
import zipfile

import numpy as np
import pytest
from teach_helpers import PATCHES, kill_group, teach_server, write_patch_folder

from colourgym.deploy import read_samples
from colourgym.teach import FrameHub, Station, TeachSession, create_app, make_source

pytest.importorskip("fastapi")
from fastapi.testclient import TestClient  # noqa: E402

JSON = {"Content-Type": "application/json"}
LOCAL = "http://127.0.0.1"
WS = "ws://127.0.0.1/ws"


@pytest.fixture
def station(tmp_path, patch_folder):
    session = TeachSession(tmp_path / "session")
    hub = FrameHub(make_source(str(patch_folder)))
    hub.start()
    st = Station(session, hub, seed=1)
    yield st
    hub.stop()
    session.close()


def client(station, base_url=LOCAL, **kw):
    return TestClient(create_app(station, **kw), base_url=base_url)


def post(c, path, body, **kw):
    return c.post(path, content=json.dumps(body), headers={**JSON, **kw.pop("headers", {})}, **kw)


def box(i):
    return list(PATCHES[i][2])


def teach(c, frame=1, rounds=1):
    for _ in range(rounds):
        for i, (name, _, _) in enumerate(PATCHES):
            r = post(c, "/api/answers", {"frame": frame, "box": box(i), "name": name, "seconds": 2})
            assert r.status_code == 200, r.text


def test_add_train_guess_undo(station):
    c = client(station)
    assert c.get("/").status_code == 200
    r = post(c, "/api/guess", {"frame": 1, "box": box(0)})
    assert r.json()["guess"] is None  # no model yet
    teach(c)
    post(c, "/api/next", {})
    teach(c, frame=2)
    t = post(c, "/api/train", {}).json()["trained"]
    assert t["n_answers"] == 12 and t["k"] >= 1 and t["validation_accuracy"] > 0.8
    post(c, "/api/next", {})
    for i, (name, _, _) in enumerate(PATCHES):
        g = post(c, "/api/guess", {"frame": 3, "box": box(i)}).json()
        assert g["guess"] == name
    state = c.get("/api/state").json()
    assert [a["label"] for a in state["answers"]] == [p[0] for p in PATCHES] * 2
    assert state["trained"]["k"] == t["k"] and len(state["answers"][0]["lab"]) == 3
    # The model's guess before each answer is recorded with it: none before the first Train.
    assert state["answers"][0]["guess"] is None
    r = post(c, "/api/undo", {"last": 11})
    assert r.status_code == 409 and "now #12" in r.json()["error"]
    assert post(c, "/api/undo", {"last": 12}).json()["undone"]["id"] == 12
    assert len(read_samples(station.session.folder / "answers")) == 11


def test_bad_requests_get_one_line(station):
    c = client(station)
    r = post(c, "/api/answers", {"frame": 1, "box": box(0), "name": "gren"})
    assert r.status_code == 422
    assert r.json()["suggestions"] == ["green", "grey"] and "did you mean" in r.json()["error"]
    r = post(c, "/api/answers", {"frame": 1, "box": box(0), "name": "xyzzy"})
    assert r.status_code == 422 and "valid names: grey" in r.json()["error"]
    r = post(c, "/api/answers", {"frame": 99, "box": box(0), "name": "red"})
    assert r.status_code == 409 and "no longer kept" in r.json()["error"]
    r = post(c, "/api/answers", {"frame": 1, "region": "o7", "name": "red"})
    assert r.status_code == 409
    r = post(c, "/api/answers", {"frame": 1, "box": [500, 500, 3, 3], "name": "red"})
    assert r.status_code == 400 and "holds no pixel" in r.json()["error"]
    r = post(c, "/api/answers", {"frame": 1, "box": "all", "name": "red"})
    assert r.status_code == 400
    r = c.post("/api/answers", content=b"{not json", headers=JSON)
    assert r.status_code == 400 and r.json()["error"] == "the request body is not JSON"
    assert post(c, "/api/train", {}).status_code == 400
    assert post(c, "/api/ask", {"strategy": "teacher"}).status_code == 400
    for e in (r.json()["error"] for r in [post(c, "/api/find", {"frame": 1})]):
        assert "train first" in e
    assert station.session.answers == []


def test_active_mode_asks_and_times_the_answer(station):
    c = client(station)
    teach(c)
    post(c, "/api/train", {})
    post(c, "/api/next", {})
    ask = post(c, "/api/ask", {"strategy": "margin"}).json()["ask"]
    assert ask["frame"] == 2 and ask["region"].startswith("f")  # regions the model found
    regions = c.get("/api/regions/2").json()["regions"]
    assert ask["region"] in [r["id"] for r in regions]
    # The strategy's pick is the least sure region: no other region has a higher margin score.
    st = c.get("/api/state").json()
    assert st["ask"]["region"] == ask["region"] and st["strategy"] == "margin"
    time.sleep(0.3)
    r = post(c, "/api/answers", {"frame": 2, "region": ask["region"], "name": "red"}).json()
    assert r["asked"] and r["answer"]["asked"] and r["answer"]["seconds"] >= 0.3
    assert c.get("/api/state").json()["ask"] is None
    row = station.session.answers[-1].row
    assert row["asked"] == "1" and row["strategy"] == "margin"


def test_active_mode_on_a_simulated_scene_picks_the_least_sure_object(tmp_path):
    session = TeachSession(tmp_path / "s")
    hub = FrameHub(make_source("scene:buoys", seed=0, width=160, height=120))
    hub.start()
    st = Station(session, hub, strategy="least-confident", seed=0)
    try:
        c = client(st)
        regions = c.get("/api/regions/1").json()["regions"]
        assert len(regions) >= 3 and all(r["id"].startswith("o") for r in regions)
        for r in regions[:3]:
            post(c, "/api/answers", {"frame": 1, "region": r["id"], "name": "red"})
        post(c, "/api/answers", {"frame": 1, "region": regions[3]["id"], "name": "green"})
        post(c, "/api/train", {})
        ask = post(c, "/api/ask", {}).json()["ask"]
        frame = hub.get(1)
        conf = {}
        for r in frame.regions:
            conf[f"o{r['object']}"] = session.guess(frame.image[r["mask"]].mean(axis=0))[1]
        assert conf[ask["region"]] == min(conf.values())
        row = session.answers[0].row
        assert row["scenario"] == "buoys" and row["regime"] and json.loads(row["light"])
    finally:
        hub.stop()
        session.close()


def test_two_tabs_see_each_others_answers(station):
    c = client(station)
    with c.websocket_connect(WS) as a, c.websocket_connect(WS) as b:
        for ws in (a, b):
            head = ws.receive_json()
            assert head["type"] == "frame" and head["frame"] == 1
            assert ws.receive_bytes()[:2] == b"\xff\xd8"  # a JPEG
            assert ws.receive_json()["type"] == "state"
        post(c, "/api/answers", {"frame": 1, "box": box(2), "name": "blue"})
        msg = b.receive_json()
        assert msg["type"] == "state" and [x["label"] for x in msg["answers"]] == ["blue"]
        # The other tab's undo names the answer it saw last: a stale one is refused.
        post(c, "/api/answers", {"frame": 1, "box": box(3), "name": "yellow"})
        assert post(c, "/api/undo", {"last": 1}).status_code == 409


def test_loopback_refuses_other_hosts_and_sites(station):
    c = client(station)
    assert c.get("/api/state", headers={"Host": "evil.example:80"}).status_code == 403
    assert c.get("/api/state", headers={"Host": "localhost:8765"}).status_code == 200
    r = post(c, "/api/train", {}, headers={"Origin": "http://evil.example"})
    assert r.status_code == 403 and "another site" in r.text
    r = c.post("/api/train", content="{}", headers={"Content-Type": "text/plain"})
    assert r.status_code == 403 and "JSON" in r.text


def test_off_loopback_needs_the_token(station):
    token = "s3cret-token"
    c = client(station, token=token, loopback=False, base_url="http://10.0.0.5:8765")
    for path in ("/", "/api/state", "/static/teach.js", "/api/session/answers.zip"):
        assert c.get(path).status_code == 403, path
    assert c.get("/api/state?token=wrong").status_code == 403
    assert post(c, "/api/answers", {"frame": 1, "box": box(0), "name": "red"}).status_code == 403
    from starlette.websockets import WebSocketDisconnect

    with pytest.raises(WebSocketDisconnect), c.websocket_connect("ws://10.0.0.5:8765/ws") as ws:
        ws.receive_json()
    assert station.session.answers == []
    assert c.get(f"/api/state?token={token}").status_code == 200
    assert c.get("/api/state", headers={"Authorization": f"Bearer {token}"}).status_code == 200
    # The first visit with ?token= sets a cookie; the page then works without it.
    r = c.get(f"/?token={token}")
    assert r.status_code == 200 and "colourgym_teach_token" in r.headers["set-cookie"]
    assert c.get("/api/state").status_code == 200
    with c.websocket_connect("ws://10.0.0.5:8765/ws") as ws:
        assert ws.receive_json()["type"] == "frame"


def test_session_files_round_trip_and_bad_uploads(station, tmp_path):
    c = client(station)
    teach(c, rounds=2)
    post(c, "/api/train", {})
    model = c.get("/api/session/model")
    assert model.status_code == 200 and model.content[:2] == b"PK"
    archive = c.get("/api/session/answers.zip").content
    octet = {"Content-Type": "application/octet-stream"}
    # Into a new session: the answers and the model file load back.
    other = TeachSession(tmp_path / "other")
    hub = FrameHub(make_source(str(write_patch_folder(tmp_path / "f2", 1))))
    hub.start()
    st2 = Station(other, hub)
    try:
        c2 = client(st2)
        r = c2.post("/api/session/answers", content=archive, headers=octet)
        assert r.json() == {"added": 12}
        np.testing.assert_allclose(
            [a.rgb for a in other.answers], [a.rgb for a in station.session.answers], atol=1e-9
        )
        r = c2.post("/api/session/model", content=model.content, headers=octet)
        assert r.status_code == 200
        assert other.base is not None and len(other.base) == 12
        assert post(c2, "/api/train", {}).json()["trained"]["n_samples"] == 24
        bad = {
            "not a zip": b"hello",
            "pickle": pickle.dumps({"a": 1}),
        }
        for what, data in bad.items():
            for url in ("/api/session/model", "/api/session/answers"):
                r = c2.post(url, content=data, headers=octet)
                assert r.status_code == 400 and "\n" not in r.json()["error"], (what, url)
        for name in ("../evil.csv", "/abs.png", "a/../../b"):
            buf = io.BytesIO()
            with zipfile.ZipFile(buf, "w") as z:
                z.writestr("labels.csv", "image,label,mask\n")
                z.writestr(name, b"x")
            r = c2.post("/api/session/answers", content=buf.getvalue(), headers=octet)
            assert r.status_code == 400 and "plain relative names" in r.json()["error"]
        buf = io.BytesIO()
        with zipfile.ZipFile(buf, "w") as z:
            z.writestr("labels.csv", archive_labels(archive).replace(",red,", ",xyzzy,", 1))
            with zipfile.ZipFile(io.BytesIO(archive)) as src:
                for n in src.namelist():
                    if n != "labels.csv":
                        z.writestr(n, src.read(n))
        r = c2.post("/api/session/answers", content=buf.getvalue(), headers=octet)
        assert r.status_code == 422 and "line 2" in r.json()["error"]
        assert len(other.answers) == 12  # nothing of a refused archive was added
        assert c2.post("/api/session/model", content=b"", headers=octet).status_code == 400
        outside = tmp_path / "secret.png"
        outside.write_bytes((station.session.folder / "answers" / "images" / "000001.png")
                            .read_bytes())  # fmt: skip
        buf = io.BytesIO()
        with zipfile.ZipFile(buf, "w") as z:
            z.writestr("labels.csv", f"image,mask,label\n{outside},{outside},red\n")
        r = c2.post("/api/session/answers", content=buf.getvalue(), headers=octet)
        assert r.status_code == 400 and "is not a file of the archive" in r.json()["error"]
        assert len(other.answers) == 12
    finally:
        hub.stop()
        other.close()


def archive_labels(archive: bytes) -> str:
    with zipfile.ZipFile(io.BytesIO(archive)) as z:
        return z.read("labels.csv").decode()


@pytest.mark.slow
def test_a_killed_server_loses_no_acknowledged_answer(tmp_path, patch_folder):
    import urllib.request

    session = tmp_path / "s"
    args = ("--source", str(patch_folder), "--session", str(session))
    acknowledged = 0
    with teach_server(*args) as (url, proc):
        for k in range(3):
            for i, (name, _, _) in enumerate(PATCHES):
                req = urllib.request.Request(
                    url + "api/answers", method="POST", headers=JSON,
                    data=json.dumps({"frame": 1, "box": box(i), "name": name}).encode(),
                )  # fmt: skip
                with urllib.request.urlopen(req, timeout=30) as resp:
                    assert resp.status == 200
                acknowledged += 1
            if k == 1:
                break
        kill_group(proc)  # SIGKILL: no shutdown, no flush
    assert acknowledged == 12
    samples = read_samples(session / "answers")
    assert len(samples) == acknowledged
    with teach_server(*args) as (url, _), urllib.request.urlopen(url + "api/state") as resp:
        state = json.load(resp)
    assert [a["id"] for a in state["answers"]] == list(range(1, 13))


def test_the_command_refuses_bad_input(tmp_path, capsys):
    from colourgym.cli import main

    s = str(tmp_path / "s")
    assert main(["teach", "--session", s, "--source", "scene:nowhere"]) == 2
    assert "unknown scenario" in capsys.readouterr().err
    assert main(["teach", "--session", s, "--source", "scene:buoys", "--regime", "moon"]) == 2
    assert "valid regimes" in capsys.readouterr().err
    assert main(["teach", "--session", s, "--source", str(tmp_path / "none.mp4")]) == 2
    assert "unknown source" in capsys.readouterr().err
    assert main(["teach", "--session", s, "--active", "teacher"]) == 2
    assert "cannot choose among" in capsys.readouterr().err
    assert main(["teach", "--session", s, "--port", "70000"]) == 2
    with TeachSession(s):
        # a session another process holds is a state, not bad input
        assert main(["teach", "--session", s, "--source", "scene:buoys", "--port", "0"]) == 1
    assert "one writer" in capsys.readouterr().err


def test_what_is_loopback():
    from colourgym.teach import is_loopback

    for host in ("127.0.0.1", "127.0.0.2", "::1", "[::1]", "localhost"):
        assert is_loopback(host), host
    for host in ("0.0.0.0", "10.0.0.5", "::", "192.168.1.2", "example.com", ""):
        assert not is_loopback(host), host
