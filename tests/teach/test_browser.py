"""End to end in a real browser: Debian's chromium driven by pytest-playwright.

A simulated person teaches five colours of simulated totems through the page, trains, sees
the robot name new objects right, reloads and finds the session intact, and a second tab
sees the first one's answers. Off loopback (a server in a network namespace of its own,
bound to an address that is not loopback and reaches nothing) a request without the token
is refused.

The browser is Debian's ``chromium`` (``apt-get install chromium``; .ci/run installs it),
launched by its path; none is downloaded. Without it these tests skip with the reason,
unless COLOURGYM_REQUIRE_BROWSER=1 (as CI sets), where they fail instead. With
COLOURGYM_TEACH_SCREENSHOT=PATH the page's screenshot is written there (the teaching
station guide's docs/teach.png is made so).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from teach_helpers import teach_server

CHROMIUM = os.environ.get("COLOURGYM_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
HAVE = Path(CHROMIUM).is_file() and all(shutil.which(t) for t in ("unshare", "ip"))
if not HAVE and os.environ.get("COLOURGYM_REQUIRE_BROWSER") != "1":
    pytest.skip(
        f"Debian's chromium not found at {CHROMIUM} (apt-get install chromium)",
        allow_module_level=True,
    )
pytest.importorskip("playwright")

SCENARIO = "totems"


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    return {**browser_type_launch_args, "executable_path": CHROMIUM, "headless": True}


@pytest.fixture(scope="module")
def person():
    from colourgym.deploy._pretrain import make_crowd
    from colourgym.names import make_vocabulary

    return make_crowd("person", {}, 1, make_vocabulary("paper9"))[0]


def truth(person, seed: int, objects: list[int]) -> list[str]:
    """What the simulated person (slips aside) calls these objects of scene ``seed``."""
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    scene = make_scenario(SCENARIO, width=480, height=360).sample(spawn_streams(seed).scene)
    objs = [scene.objects[i] for i in objects]
    return list(person.names_of(person.percept(scene, objs)))


def wait_frame(page, n: int) -> dict:
    page.wait_for_function(f"window.teach.frame && window.teach.frame.frame === {n}")
    return page.evaluate("window.teach.frame")


def click_region(page, frame: dict, region: dict) -> None:
    box = page.locator("#view").bounding_box()
    s = box["width"] / frame["width"]
    x, y = region["point"]
    page.mouse.click(box["x"] + (x + 0.5) * s, box["y"] + (y + 0.5) * s)
    # The page picked this region, and shows the robot's guess for it.
    page.wait_for_selector(f"#guess[data-for='{frame['frame']}:{region['id']}']")


def answer(page, name: str, n_before: int) -> None:
    page.fill("#name", name)
    with page.expect_response("**/api/answers") as resp:
        page.click("#add")
    assert resp.value.status == 200, resp.value.text()
    page.wait_for_function(f"document.getElementById('count').dataset.n === '{n_before + 1}'")


@pytest.mark.slow
def test_teach_train_name_reload(page, person, tmp_path):
    session = tmp_path / "session"
    with teach_server("--source", f"scene:{SCENARIO}", "--session", str(session)) as (url, _):
        page.goto(url)
        frame = wait_frame(page, 1)
        assert page.inner_text("#source").startswith(f"simulated {SCENARIO} scenes")
        # Teach: every object of the first scenes, named as the simulated person names them.
        taught, n = [], 0
        for k in range(1, 8):
            frame = wait_frame(page, k)
            seed = frame["info"]["scene_seed"]
            names = truth(person, seed, [int(r["id"][1:]) for r in frame["regions"]])
            for region, name in zip(frame["regions"], names, strict=True):
                click_region(page, frame, region)
                answer(page, name, n)
                n += 1
                taught.append(name)
            page.click("#next")
        assert len(set(taught)) >= 5, taught
        with page.expect_response("**/api/train"):
            page.click("#train")
        page.wait_for_function("document.getElementById('trained').dataset.k !== ''")
        report = page.inner_text("#trained")
        assert "K = " in report and "validation accuracy" in report and f"({n} answers)" in report
        # New objects, in scenes never shown: the robot names them as the person does.
        right, asked = 0, 0
        for k in range(8, 11):
            frame = wait_frame(page, k)
            regions = frame["regions"]
            names = truth(person, frame["info"]["scene_seed"], [int(r["id"][1:]) for r in regions])
            for region, name in zip(regions, names, strict=True):
                if name not in taught:
                    continue
                click_region(page, frame, region)
                said = page.get_attribute("#guess", "data-name")
                right += said == name
                asked += 1
            if k < 10:
                page.click("#next")
        print(f"new objects named as the person names them: {right} of {asked}")
        assert asked >= 5 and right >= 1 and right / asked >= 0.6, (right, asked)
        # Active mode: the robot asks about a region of this frame, highlighted; the answer
        # is recorded as asked, with its time.
        page.check("#active")
        page.wait_for_selector("#ask:not([hidden])")
        ask = page.evaluate("window.teach.state.ask")
        assert ask["frame"] == frame["frame"]
        assert page.evaluate("window.teach.selection.region") == ask["region"]
        name = truth(person, frame["info"]["scene_seed"], [int(ask["region"][1:])])[0]
        answer(page, name, n)
        n += 1
        page.wait_for_selector("#ask:not([hidden])")  # the next question, highlighted
        page.wait_for_function("document.getElementById('guess').dataset.name !== ''")
        page.wait_for_timeout(300)  # the plots redraw with the last answer
        shot = tmp_path / "teach.png"
        page.screenshot(path=str(shot), full_page=True)
        if os.environ.get("COLOURGYM_TEACH_SCREENSHOT"):
            shutil.copy(shot, os.environ["COLOURGYM_TEACH_SCREENSHOT"])
        page.uncheck("#active")
        page.wait_for_selector("#ask", state="hidden")
        row = page.locator("#answers tbody tr").first
        assert row.get_attribute("data-id") == str(n) and "?" in row.inner_text()
        state = page.evaluate("window.teach.state")
        # Reload: the session is intact.
        page.reload()
        page.wait_for_function(f"document.getElementById('count').dataset.n === '{n}'")
        after = page.evaluate("window.teach.state")
        assert after["answers"] == state["answers"] and after["trained"] == state["trained"]
        assert page.get_attribute("#trained", "data-k") == str(state["trained"]["k"])
        # A second tab sees the first one's answers.
        other = page.context.new_page()
        other.goto(url)
        other.wait_for_function(f"document.getElementById('count').dataset.n === '{n}'")
        frame = wait_frame(page, page.evaluate("window.teach.frame.frame"))
        click_region(page, frame, frame["regions"][0])
        answer(page, "red", n)
        other.wait_for_function(f"document.getElementById('count').dataset.n === '{n + 1}'")
        other.close()
    from colourgym.deploy import read_samples

    assert len(read_samples(session / "answers")) == n + 1
    assert np.isfinite(read_samples(session / "answers").X).all()


OFF_LOOPBACK = textwrap.dedent(
    """
    import json, subprocess, sys, urllib.error, urllib.request
    sys.path.insert(0, sys.argv[1])
    from teach_helpers import teach_server

    def status(url, headers=None):
        try:
            with urllib.request.urlopen(urllib.request.Request(url, headers=headers or {}),
                                        timeout=30) as r:
                return r.status
        except urllib.error.HTTPError as e:
            return e.code

    def ws_status(base, query=""):
        import socket
        host, port = base.split("//")[1].rstrip("/").split(":")
        with socket.create_connection((host, int(port)), timeout=30) as s:
            s.sendall((f"GET /ws{query} HTTP/1.1\\r\\nHost: {host}:{port}\\r\\n"
                       "Upgrade: websocket\\r\\nConnection: Upgrade\\r\\n"
                       "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\\r\\n"
                       "Sec-WebSocket-Version: 13\\r\\n\\r\\n").encode())
            return int(s.recv(1024).split()[1])

    out = {}
    with teach_server("--source", sys.argv[2], "--session", sys.argv[3],
                      "--host", "10.254.0.1") as (url, proc):
        base, token = url.split("?token=")
        out["url"] = base
        out["no token"] = status(base)
        out["no token api"] = status(base + "api/state")
        out["wrong token"] = status(base + "api/state?token=x" + token)
        out["token"] = status(url)
        out["bearer"] = status(base + "api/state", {"Authorization": "Bearer " + token})
        out["ws no token"] = ws_status(base)
        out["ws token"] = ws_status(base, "?token=" + token)
    print(json.dumps(out))
    """
)


def test_off_loopback_a_request_without_the_token_is_refused(tmp_path, patch_folder):
    # A network namespace of its own, whose one interface also carries 10.254.0.1: an address
    # that is not loopback, in a namespace with no route anywhere.
    setup = 'ip link set lo up && ip addr add 10.254.0.1/32 dev lo && exec "$@"'
    script = tmp_path / "off_loopback.py"
    script.write_text(OFF_LOOPBACK)
    # As root the namespace needs nothing more; otherwise a user namespace maps us to root in it.
    unshare = ["unshare", "--net"] if os.geteuid() == 0 else ["unshare", "--map-root-user", "--net"]
    cmd = [*unshare, "sh", "-c", setup, "sh", sys.executable, str(script),
           str(Path(__file__).parent), str(patch_folder), str(tmp_path / "s")]  # fmt: skip
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["url"] == f"http://10.254.0.1:{out['url'].rsplit(':', 1)[1]}"
    assert out["no token"] == out["no token api"] == out["wrong token"] == 403
    assert out["token"] == out["bearer"] == 200
    assert out["ws no token"] == 403 and out["ws token"] == 101


@pytest.mark.slow
def test_live_video_drawn_boxes_and_active_mode(page, tmp_path):
    import cv2
    from teach_helpers import PATCHES, patch_image

    video = tmp_path / "dock.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 10, (160, 100))
    for i in range(20):
        writer.write(patch_image(i)[..., ::-1].copy())
    writer.release()
    with teach_server("--source", str(video), "--session", str(tmp_path / "s")) as (url, _):
        page.goto(url)
        page.wait_for_function("window.teach.frame && window.teach.frame.frame >= 3")  # live
        assert page.is_disabled("#next")
        n = 0
        for name, _, (x, y, w, h) in PATCHES:
            frame = page.evaluate("window.teach.frame")
            box = page.locator("#view").bounding_box()
            s = box["width"] / frame["width"]
            page.mouse.move(box["x"] + (x + 4) * s, box["y"] + (y + 4) * s)
            page.mouse.down()
            page.mouse.move(box["x"] + (x + w - 4) * s, box["y"] + (y + h - 4) * s, steps=4)
            page.mouse.up()
            # The view stays on the frame the box was drawn on while the person names it.
            page.wait_for_selector("#guess[data-for*=',']")
            drawn = page.evaluate("window.teach.selection.frame")
            page.wait_for_timeout(2500 if n == 0 else 200)  # a person's pause: 25 frames
            assert page.evaluate("window.teach.frame.frame") == drawn
            answer(page, name, n)
            n += 1
        with page.expect_response("**/api/train"):
            page.click("#train")
        page.wait_for_function("document.getElementById('trained').dataset.k !== ''")
        # Active mode on a live source: the robot asks about a region the model finds in a
        # frame, and the page shows that frame with the region highlighted.
        page.check("#active")
        page.wait_for_selector("#ask:not([hidden])")
        ask = page.evaluate("window.teach.state.ask")
        assert ask["region"].startswith("f")
        page.wait_for_function(f"window.teach.frame.frame === {ask['frame']}")
        page.wait_for_selector(f"#guess[data-for='{ask['frame']}:{ask['region']}']")
        guess = page.get_attribute("#guess", "data-name")
        assert guess in [p[0] for p in PATCHES]
        answer(page, guess, n)
        rows = (tmp_path / "s" / "answers" / "labels.csv").read_text().splitlines()
        assert len(rows) == n + 2 and ",1,margin" in rows[-1]
        assert f"video {video}" == page.inner_text("#source")
