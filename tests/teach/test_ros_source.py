"""A ROS 1 Image topic as the station's source, against a real rosmaster on 127.0.0.1.

Needs Debian's ROS 1 (see tests/deploy/test_ros.py; .ci/run installs it). Without it these
tests skip with the reason, unless COLOURGYM_REQUIRE_ROS=1 (as CI sets), where they fail.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import socket
import subprocess
import sys
import textwrap
import urllib.request
import xmlrpc.client

import numpy as np
import pytest
from _wait import wait_until
from teach_helpers import PATCHES, kill_group, teach_server

HAVE_ROS = (
    all(importlib.util.find_spec(m) is not None for m in ("rospy", "sensor_msgs"))
    and shutil.which("rosmaster") is not None
)
if not HAVE_ROS and os.environ.get("COLOURGYM_REQUIRE_ROS") != "1":
    pytest.skip("ROS 1 not found (see tests/deploy/test_ros.py)", allow_module_level=True)
pytest.importorskip("fastapi")

PUBLISHER = textwrap.dedent(
    """
    import sys, time
    import rospy
    from sensor_msgs.msg import Image
    sys.path.insert(0, sys.argv[1])
    from teach_helpers import patch_image

    rospy.init_node("patch_camera", disable_signals=True)
    pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
    img = patch_image(0)
    while not rospy.is_shutdown():
        msg = Image(height=img.shape[0], width=img.shape[1], encoding="bgr8",
                    step=img.shape[1] * 3, data=img[..., ::-1].tobytes())
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)
        time.sleep(0.1)
    """
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def ros_env(tmp_path):
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    home = tmp_path / "ros"
    env.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
               ROS_HOME=str(home), ROS_LOG_DIR=str(home / "log"))  # fmt: skip
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)  # fmt: skip
    try:
        proxy = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])

        def answers() -> bool:
            try:
                if proxy.getSystemState("/test")[0] == 1:
                    return True
            except OSError:
                pass
            assert master.poll() is None, "no rosmaster: it ended"
            return False

        wait_until(answers, timeout=30, interval=0.1, what="the rosmaster to answer")
        yield env
    finally:
        kill_group(master)


def test_answers_from_a_ros_image_topic(ros_env, tmp_path, monkeypatch):
    from colourgym.deploy import read_samples

    script = tmp_path / "publisher.py"
    script.write_text(PUBLISHER)
    for k, v in ros_env.items():
        monkeypatch.setenv(k, v)
    pub = subprocess.Popen([sys.executable, str(script), os.path.dirname(__file__)],
                           env=ros_env, start_new_session=True)  # fmt: skip
    try:
        args = ("--source", "ros:/camera/image_raw", "--session", str(tmp_path / "s"))
        with teach_server(*args) as (url, _):

            def read_state() -> dict:
                with urllib.request.urlopen(url + "api/state") as r:
                    return json.load(r)

            wait_until(lambda: read_state()["frame"] >= 2, timeout=60, interval=0.2,
                       what="the station's second frame from the topic")  # fmt: skip
            state = read_state()
            assert state["live"] and state["frame"] >= 2, state["frame"]
            assert state["source"] == "ROS topic /camera/image_raw"
            for i, (name, _, box) in enumerate(PATCHES[:3]):
                with urllib.request.urlopen(url + "api/state") as r:
                    frame = json.load(r)["frame"]
                req = urllib.request.Request(
                    url + "api/answers", method="POST",
                    headers={"Content-Type": "application/json"},
                    data=json.dumps({"frame": frame, "box": list(box), "name": name}).encode(),
                )  # fmt: skip
                with urllib.request.urlopen(req) as r:
                    assert json.load(r)["answer"]["id"] == i + 1
    finally:
        kill_group(pub)
    samples = read_samples(tmp_path / "s" / "answers")
    assert list(samples.labels) == [p[0] for p in PATCHES[:3]]
    np.testing.assert_allclose(samples.X, [p[1] for p in PATCHES[:3]], atol=3)  # noise +-6
    rows = (tmp_path / "s" / "answers" / "labels.csv").read_text().splitlines()[1:]
    assert all(",ros:/camera/image_raw@" in row for row in rows)
