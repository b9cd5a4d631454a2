"""The ROS 1 node against a real rosmaster on 127.0.0.1, fed rendered frames.

Needs Debian's ROS 1 (python3-rospy, python3-rosmaster, python3-sensor-msgs, python3-std-srvs,
python3-genpy, ros-std-msgs, ros-sensor-msgs; .ci/run installs them and runs the suite in a
venv that sees them). Without them these tests skip with the reason, unless
COLOURGYM_REQUIRE_ROS=1 (as CI sets), where they fail instead.
"""

from __future__ import annotations

import importlib.util
import io
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import xmlrpc.client
from pathlib import Path

import numpy as np
import pytest
from _wait import wait_until

from colourgym.utils import ColourGymError

HAVE_ROS = (
    all(
        importlib.util.find_spec(m) is not None
        for m in ("rospy", "sensor_msgs", "std_srvs", "genpy")
    )
    and shutil.which("rosmaster") is not None
)
if not HAVE_ROS and os.environ.get("COLOURGYM_REQUIRE_ROS") != "1":
    pytest.skip(
        "ROS 1 not found (apt-get install python3-rospy python3-rosmaster python3-sensor-msgs "
        "python3-std-srvs python3-genpy ros-std-msgs ros-sensor-msgs ros-std-srvs, and a venv "
        "made with /usr/bin/python3 -m venv --system-site-packages)",
        allow_module_level=True,
    )

CLIENT = Path(__file__).with_name("ros_client.py")
CELLS = 64  # the nodes' and the reference namers' lookup tables


# -- processes ---------------------------------------------------------------------------------
def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _listening(pid: int) -> list[tuple[str, int]]:
    """The (address, port) of every TCP socket ``pid`` listens on (from /proc)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    out = []
    for table, size in (("tcp", 4), ("tcp6", 16)):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            cols = line.split()
            if cols[3] != "0A" or cols[9] not in inodes:  # 0A: LISTEN
                continue
            addr, port = cols[1].split(":")
            raw = bytes.fromhex(addr)
            if size == 4:
                host = socket.inet_ntop(socket.AF_INET, raw[::-1])
            else:
                words = b"".join(raw[i : i + 4][::-1] for i in range(0, 16, 4))
                host = socket.inet_ntop(socket.AF_INET6, words)
            out.append((host, int(port, 16)))
    return out


def _stop(proc: subprocess.Popen, sig: int = signal.SIGINT) -> None:
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@pytest.fixture(scope="module")
def ros_env(tmp_path_factory):
    """A rosmaster on a free port of 127.0.0.1; yields the environment that reaches it."""
    home = tmp_path_factory.mktemp("ros-home")
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env.update(
        ROS_MASTER_URI=f"http://127.0.0.1:{port}",
        ROS_IP="127.0.0.1",
        ROS_HOME=str(home),
        ROS_LOG_DIR=str(home / "log"),
        COLOURGYM_ROS_CACHE=str(home / "msgs"),
        PYTHONUNBUFFERED="1",
    )
    log = open(home / "rosmaster.log", "wb")
    master = subprocess.Popen(
        ["rosmaster", "--core", "-p", str(port)], env=env, stdout=log, stderr=subprocess.STDOUT
    )
    try:
        proxy = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])

        def master_log() -> str:
            return (home / "rosmaster.log").read_text()

        def answers() -> bool:
            try:
                code, _, _ = proxy.getSystemState("/colourgym_test")
                if code == 1:
                    return True
            except OSError:
                pass
            if master.poll() is not None:
                raise RuntimeError(f"rosmaster did not start: {master_log()}")
            return False

        wait_until(answers, timeout=30, interval=0.1,
                   what=lambda: f"rosmaster to start: {master_log()}")  # fmt: skip
        env["_MASTER_PID"] = str(master.pid)
        yield env
    finally:
        # rosmaster ignores SIGINT (the 10 s wait, then SIGKILL, on every run); SIGTERM ends
        # it at once. The nodes, whose shutdown is under test, still get SIGINT.
        _stop(master, signal.SIGTERM)
        log.close()


def _run_client(env, plan: dict, tmp_path: Path, timeout: float = 180) -> list[dict]:
    plan_path, out_path = tmp_path / "plan.json", tmp_path / "out.json"
    plan_path.write_text(json.dumps(plan))
    out = subprocess.run(
        [sys.executable, str(CLIENT), str(plan_path), str(out_path)],
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out_path.read_text())


# -- messages and images (no master needed) ----------------------------------------------------
def test_message_types_generate_once_and_round_trip(tmp_path, monkeypatch):
    from colourgym.deploy._ros import load_messages

    monkeypatch.setenv("COLOURGYM_ROS_CACHE", str(tmp_path))
    msgs = load_messages()
    assert msgs.root.parent == tmp_path
    generated = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*.py"))
    stamp = {p: (tmp_path / p).stat().st_mtime_ns for p in generated}
    assert msgs.NamedRegions._type == "colourgym_msgs/NamedRegions"
    assert msgs.AddAnswer._request_class is msgs.AddAnswerRequest

    out = msgs.NamedRegions()
    out.header.frame_id, out.header.stamp.secs = "camera", 42
    out.regions = [
        msgs.NamedRegion(name="blue", confidence=0.25, rgb=[1.0, 2.0, 3.0], label=7),
        msgs.NamedRegion(name="red", confidence=1.0, rgb=[0.0, 0.0, 255.0]),
    ]
    out.regions[0].roi.x_offset, out.regions[0].roi.width = 3, 9
    buf = io.BytesIO()
    out.serialize(buf)
    back = msgs.NamedRegions().deserialize(buf.getvalue())
    assert back.header.frame_id == "camera" and back.header.stamp.secs == 42
    assert [(r.name, r.confidence, tuple(r.rgb), r.label) for r in back.regions] == [
        ("blue", 0.25, (1.0, 2.0, 3.0), 7),
        ("red", 1.0, (0.0, 0.0, 255.0), 0),
    ]
    assert (back.regions[0].roi.x_offset, back.regions[0].roi.width) == (3, 9)

    # A second load (another process) reuses the cache: nothing is regenerated.
    code = "from colourgym.deploy._ros import load_messages; print(load_messages().root)"
    env = {**os.environ, "COLOURGYM_ROS_CACHE": str(tmp_path)}
    root = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.strip()
    assert root == str(msgs.root)
    assert {p: (tmp_path / p).stat().st_mtime_ns for p in generated} == stamp


def test_images_convert_for_every_encoding_and_refuse_others():
    from sensor_msgs.msg import Image

    from colourgym.deploy._ros._images import fill_image, image_to_rgb, mask_to_labels

    rng = np.random.default_rng(3)
    rgb = rng.integers(0, 256, (5, 7, 3), dtype=np.uint8)
    for enc in ("rgb8", "bgr8"):
        msg = fill_image(Image(), rgb, enc)
        assert msg.encoding == enc and msg.step == 21
        np.testing.assert_array_equal(image_to_rgb(msg), rgb)
    # Padded rows and an alpha channel, laid out by hand.
    bgra = np.concatenate([rgb[..., ::-1], np.full((5, 7, 1), 9, np.uint8)], axis=2)
    padded = np.zeros((5, 7 * 4 + 4), np.uint8)
    padded[:, :28] = bgra.reshape(5, 28)
    msg = Image(height=5, width=7, encoding="bgra8", step=32, data=padded.tobytes())
    np.testing.assert_array_equal(image_to_rgb(msg), rgb)
    assert not np.array_equal(image_to_rgb(fill_image(Image(), rgb, "bgr8")), rgb[..., ::-1])

    labels = rng.integers(0, 600, (5, 7)).astype(np.uint16)
    np.testing.assert_array_equal(mask_to_labels(fill_image(Image(), labels, "mono16")), labels)
    big = Image(height=5, width=7, encoding="mono16", is_bigendian=1, step=14)
    big.data = labels.astype(">u2").tobytes()
    np.testing.assert_array_equal(mask_to_labels(big), labels)

    with pytest.raises(ColourGymError, match="'mono8' carries no colour.*valid encodings: rgb8"):
        image_to_rgb(fill_image(Image(), labels.astype(np.uint8), "mono8"))
    with pytest.raises(ColourGymError, match="too short"):
        image_to_rgb(Image(height=5, width=7, encoding="rgb8", step=21, data=bytes(20)))
    with pytest.raises(ColourGymError, match="not a single-channel mask"):
        mask_to_labels(fill_image(Image(), rgb, "rgb8"))


def test_rosmaster_listens_on_loopback_only(ros_env):
    listening = _listening(int(ros_env["_MASTER_PID"]))
    port = int(ros_env["ROS_MASTER_URI"].rsplit(":", 1)[1])
    assert (("127.0.0.1", port) in listening) and all(h == "127.0.0.1" for h, _ in listening)


def test_cli_without_ros_prints_one_line(tmp_path):
    # The venv's own python without the system site: rospy is not importable there.
    env = {**os.environ, "PYTHONNOUSERSITE": "1"}
    code = (
        "import sys; sys.path = [p for p in sys.path if 'dist-packages' not in p];"
        "from colourgym.cli import main; sys.exit(main(['ros', '--model', 'x.cgm']))"
    )
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert out.returncode == 1
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("colourgym: error: 'rospy' could not be")
    assert "apt-get install python3-rospy" in lines[0]


# -- the node ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def namer(model_file):
    from colourgym.deploy import ColourNamer

    return ColourNamer.load(model_file, lut_cells=CELLS)


@pytest.fixture(scope="module")
def scenes(renderer, totems):
    """Rendered totem frames: (scene, frame) pairs, 160x120."""
    rng = np.random.default_rng(2024)
    out = []
    for _ in range(6):
        scene = totems.sample(rng)
        out.append((scene, renderer.render(scene, rng)))
    return out


class _Node:
    """``colourgym ros`` as a subprocess; stopped (SIGINT, then SIGKILL) on leaving."""

    def __init__(self, env, model, log_path: Path, name: str, *params: str):
        self.name = f"/{name}"
        self.log_path = log_path
        self._log = open(log_path, "wb")
        cmd = [sys.executable, "-m", "colourgym.cli", "ros", "--model", str(model)]
        # 64 cells a channel: the table builds about 15 times faster than the default 256.
        cmd += [f"__name:={name}", "_log_period:=0.5", f"_lut_cells:={CELLS}", *params]
        self.proc = subprocess.Popen(cmd, env=env, stdout=self._log, stderr=subprocess.STDOUT)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        _stop(self.proc)
        self._log.close()

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")


def _labels(frame, min_pixels: int = 30) -> np.ndarray:
    """A mono16 label image: object i's visible cover is i + 1 (covers under min_pixels: 0)."""
    labels = np.zeros(frame.image.shape[:2], np.uint16)
    for i, mask in enumerate(frame.named_masks):
        if mask.sum() >= min_pixels:
            labels[mask] = i + 1
    return labels


def _bbox(mask) -> list[int]:
    ys, xs = np.nonzero(mask)
    return [
        int(xs.min()),
        int(ys.min()),
        int(xs.max() - xs.min() + 1),
        int(ys.max() - ys.min() + 1),
    ]


def _assert_found_as_namer_finds(namer, images, found, suns=None) -> None:
    """The node's regions of each frame are ``namer.find_regions``'s, boxes and names; some.

    ``suns``: each frame's sun, for a model that sees it.
    """
    n_regions = 0
    suns = [None] * len(images) if suns is None else suns
    for image, got, sun in zip(images, found, suns, strict=True):
        want = namer.find_regions(image, sun=sun)
        assert [(r["roi"], r["name"]) for r in got["regions"]] == [
            (list(w.bbox), w.name) for w in want
        ]
        n_regions += len(want)
    assert n_regions >= 1


def _dropped(log: str) -> list[int]:
    """The frames each rate line of a node's log says ``max_rate`` dropped."""
    return [int(m) for m in re.findall(r"; (\d+) dropped by max_rate", log)]


def _plan(node, **topics):
    return {"node": node.name, "names_topic": f"{node.name}/names", **topics}


@pytest.mark.slow
def test_node_names_masked_regions_and_learns_from_an_answer(
    ros_env, model_file, namer, scenes, renderer, tmp_path
):
    vocab = namer.model.vocabulary
    images = np.stack([f.image for _, f in scenes])
    labels = np.stack([_labels(f) for _, f in scenes])
    np.savez(tmp_path / "frames.npz", images=images, labels=labels)

    # The answer: for the largest cover of the first scene, a person says the name the model
    # thinks next likeliest, in eleven frames of that scene (fresh sensor noise each); K is
    # at most 11, so the retrained model must follow them there.
    scene0, frame0 = scenes[0]
    target = int(np.argmax(frame0.visible_pixels()))
    proba = namer.proba(namer.name(frame0.image, frame0.named_masks[target]).rgb)[0]
    before, answer = (namer.names[i] for i in np.argsort(proba)[::-1][:2])
    rng = np.random.default_rng(99)
    again = [renderer.render(scene0, rng) for _ in range(12)]
    np.savez(
        tmp_path / "again.npz",
        images=np.stack([f.image for f in again[:11]]),
        labels=np.stack([_labels(f) for f in again[:11]]),
    )
    np.savez(tmp_path / "after.npz", images=again[11].image[None], labels=_labels(again[11])[None])
    masks = []
    for i, f in enumerate(again[:11]):
        path = tmp_path / f"answer{i}.npy"
        np.save(path, f.named_masks[target].astype(np.uint8))
        masks.append(path)

    topics = {"image_topic": "/test/camera/image", "mask_topic": "/test/camera/mask"}
    with _Node(
        ros_env, model_file, tmp_path / "node.log", "namer_masks",
        f"_image_topic:={topics['image_topic']}", f"_mask_topic:={topics['mask_topic']}",
        f"_save_path:={tmp_path / 'topped-up.cgm'}",
    ) as node:  # fmt: skip
        steps = [
            {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": 100},
            {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": 150,
             "encoding": "bgr8"},
            {"op": "refused", "encoding": "mono8", "stamp": 190},
            {"op": "add", "stamp": 100, "name": "no-such-colour", "mask": str(masks[0])},
            {"op": "add", "stamp": 99, "name": answer, "mask": str(masks[0])},
            {"op": "publish", "frames": str(tmp_path / "again.npz"), "stamp0": 200},
        ]  # fmt: skip
        steps += [
            {"op": "add", "stamp": 200 + i, "name": answer.upper(), "mask": str(m)}
            for i, m in enumerate(masks)
        ]
        steps += [
            {"op": "train"},
            {"op": "publish", "frames": str(tmp_path / "after.npz"), "stamp0": 300},
        ]
        records = _run_client(ros_env, _plan(node, steps=steps, **topics), tmp_path)
        listening = _listening(node.proc.pid)
        wait_until(lambda: "latency mean" in node.log(), timeout=10,
                   what="a rate line in the node's log")  # fmt: skip
    log = node.log()

    rgb8, bgr8, refused, unknown, stale, again_rec, *adds = records[:-2]
    train, after = records[-2:]

    # One message per frame, with the frame's header; names as the model gives them.
    right = total = 0
    for rec in (rgb8, bgr8):
        assert len(rec["frames"]) == len(scenes) and all(rec["frames"])
        for (scene, frame), got, lab in zip(scenes, rec["frames"], labels, strict=True):
            assert got["frame_id"] == "camera"
            present = sorted(int(v) for v in np.unique(lab) if v)
            assert [r["label"] for r in got["regions"]] == present
            for r in got["regions"]:
                mask = lab == r["label"]
                want = namer.name(frame.image, mask)
                assert r["name"] == want.name and r["roi"] == _bbox(mask)
                assert r["confidence"] == pytest.approx(want.confidence, abs=1e-6)
                np.testing.assert_allclose(r["rgb"], want.rgb, atol=1e-3)
                paint = scene.objects[r["label"] - 1].attributes["paint"]
                right += r["name"] == vocab.normalise(paint)
                total += 1
    assert rgb8["frames"] == [
        {**f, "stamp": f["stamp"] - 50, "latency_s": g["latency_s"]}
        for f, g in zip(bgr8["frames"], rgb8["frames"], strict=True)
    ]  # the same names whichever the channel order
    assert total >= 2 * 3 * len(scenes) // 2 and right / total >= 0.8, (right, total)

    # A frame with no colour is refused, once in the log, and nothing is published for it.
    assert refused["named"] is False
    assert log.count("refusing frames on /test/camera/image") == 1 and "'mono8'" in log

    # Bad answers are refused with what is valid; the good ones are counted.
    assert unknown["success"] is False and "no-such-colour" in unknown["message"]
    assert all(t in unknown["message"] for t in namer.names)
    assert stale["success"] is False and "no frame with stamp 99." in stale["message"]
    assert all(a["success"] for a in adds) and [a["n"] for a in adds] == list(range(1, 12))
    assert all(f is not None for f in again_rec["frames"])

    # The retrain reports what the same answers and retrain give in this process.
    from colourgym.deploy import ColourNamer

    reference = ColourNamer.load(model_file, lut_cells=CELLS)
    for f in again[:11]:
        reference.add(f.image, f.named_masks[target], answer)
    report = reference.retrain()
    assert train["success"], train["message"]
    assert f"retrained on {report.n_samples} samples" in train["message"]
    assert f"K={report.k}," in train["message"]
    assert f"validation accuracy {report.validation_accuracy:.4f}" in train["message"]

    # The topped-up model went to ~save_path, answers included.
    assert f"saved to {tmp_path / 'topped-up.cgm'}" in train["message"]
    saved = ColourNamer.load(tmp_path / "topped-up.cgm")
    assert len(saved.model) == report.n_samples and int(saved.model.real.sum()) == 11

    # After it, the node names that cover as the person did, and every cover as the
    # reference does.
    (got,) = after["frames"]
    names = {r["label"]: r["name"] for r in got["regions"]}
    assert before != answer and names[target + 1] == answer
    after_labels = _labels(again[11])
    for label, name in names.items():
        assert name == reference.name(again[11].image, after_labels == label).name

    # It said what it loaded and how fast it ran; it listened on 127.0.0.1 only.
    assert "colourgym: loaded" in log and str(model_file) in log
    assert f"lookup table of {CELLS} cells a channel ready in" in log
    assert "frames/s" in log and "latency mean" in log
    assert listening and all(host == "127.0.0.1" for host, _ in listening)


@pytest.mark.slow
def test_node_names_found_regions_and_rois(ros_env, model_file, namer, scenes, tmp_path):
    from colourgym.deploy import export_lut

    images = np.stack([f.image for _, f in scenes[:3]])
    np.savez(tmp_path / "frames.npz", images=images)
    table = tmp_path / "table.npz"
    export_lut(namer, table, cells=CELLS)  # the node takes it instead of building its own
    with _Node(
        ros_env, model_file, tmp_path / "found.log", "namer_found", f"_lut:={table}"
    ) as node:
        step = {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": 10}
        plan = _plan(node, image_topic="/image", steps=[step])
        found = _run_client(ros_env, plan, tmp_path)[0]["frames"]
    assert f"lookup table of {CELLS} cells a channel ready in" in node.log()
    _assert_found_as_namer_finds(namer, images, found)

    # ROIs: the latest RegionOfInterest names its box. At most 4 frames a second: frames
    # 0.3 s apart are all named, a burst mostly dropped.
    boxes = [_bbox(f.named_masks[int(np.argmax(f.visible_pixels()))]) for _, f in scenes[:3]]
    topics = {"image_topic": "/roi_test/image", "roi_topic": "/roi_test/roi"}
    burst = np.repeat(images[:1], 8, axis=0)
    np.savez(tmp_path / "burst.npz", images=burst)
    with _Node(
        ros_env, model_file, tmp_path / "roi.log", "namer_roi",
        f"_image_topic:={topics['image_topic']}", f"_roi_topic:={topics['roi_topic']}",
        "_max_rate:=4",
    ) as node:  # fmt: skip
        steps = [
            {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": 10,
             "rois": boxes, "gap": 0.3},
            {"op": "publish", "frames": str(tmp_path / "burst.npz"), "stamp0": 20,
             "gap": 0.0, "timeout": 0.02},
        ]  # fmt: skip
        spaced, fast = _run_client(ros_env, _plan(node, steps=steps, **topics), tmp_path)
        named = sum(f is not None for f in fast["frames"])
        # The last ones may fall after the last line.
        wait_until(lambda: sum(_dropped(node.log())) >= len(burst) - named - 1, timeout=10,
                   what="the burst's dropped frames in the node's rate lines")  # fmt: skip
    for image, box, frame in zip(images, boxes, spaced["frames"], strict=True):
        (region,) = frame["regions"]
        assert region["roi"] == box and region["name"] == namer.name(image, tuple(box)).name
    assert named <= 3, named
    assert "at most 4 frames/s" in node.log()
    assert sum(_dropped(node.log())) >= len(burst) - named - 1


@pytest.mark.slow
def test_node_names_frames_under_their_light_for_a_model_that_sees_it(ros_env, scenes, tmp_path):
    """A ``+light`` model: each frame's light estimated, its table filled as the frame asks."""
    from colourgym.deploy import ColourNamer, pretrain, save_model

    model = pretrain(["totems"], ["noon", "sunset"], learner="knn", n=200, people=3, seed=3,
                     features="grey-world+light", white_balance_cct=None)  # fmt: skip
    path = save_model(model, tmp_path / "light.cgm")
    namer = ColourNamer.load(path, lut_cells=CELLS)
    images = np.stack([f.image for _, f in scenes[:3]])
    np.savez(tmp_path / "frames.npz", images=images)
    with _Node(ros_env, path, tmp_path / "light.log", "namer_light") as node:
        step = {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": 10}
        found = _run_client(ros_env, _plan(node, image_topic="/image", steps=[step]),
                            tmp_path)[0]["frames"]  # fmt: skip
    assert "filled per frame (the model sees the frame's light)" in node.log()
    _assert_found_as_namer_finds(namer, images, found)


@pytest.mark.slow
def test_node_names_frames_under_the_sun_of_its_clock_place_and_heading(
    ros_env, renderer, tmp_path
):
    """A ``+sun`` model: each frame's sun from its stamp, the node's latitude, longitude and
    heading (the solar position algorithm); without them the node says what it needs."""
    import datetime as dt

    from colourgym.deploy import ColourNamer, camera_sun, pretrain, save_model
    from colourgym.scene import make_scenario

    model = pretrain(["buoys"], ["noon", "sunset"], learner="knn", n=200, people=3, seed=3,
                     features="lab+sun", white_balance_cct=None)  # fmt: skip
    path = save_model(model, tmp_path / "sun.cgm")
    namer = ColourNamer.load(path, lut_cells=CELLS)
    rng = np.random.default_rng(5)
    scenes = [make_scenario("buoys", regime="sunset").sample(rng) for _ in range(2)]
    images = np.stack([renderer.render(s, rng).image for s in scenes])
    np.savez(tmp_path / "frames.npz", images=images)
    # 17:00 and 17:00:01 in Singapore, the camera looking west-north-west
    stamp0 = dt.datetime(2026, 10, 15, 9, 0, tzinfo=dt.UTC).timestamp()
    place = ("_latitude:=1.35", "_longitude:=103.68", "_heading:=280", "_camera_yaw:=5")
    with _Node(ros_env, path, tmp_path / "sun.log", "namer_sun", *place) as node:
        step = {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": stamp0}
        found = _run_client(ros_env, _plan(node, image_topic="/image", steps=[step]),
                            tmp_path)[0]["frames"]  # fmt: skip
    assert "the sun's position at 1.35 N 103.68 E" in node.log()
    suns = [camera_sun(stamp0 + i, 1.35, 103.68, 285.0) for i in range(len(images))]
    _assert_found_as_namer_finds(namer, images, found, suns)
    # The sun from a topic: frames wait for it (not named), then go by the latest one.
    # The heading from an IMU: a boat turned to face north (yaw 90 in ENU). The place from
    # a GPS fix (in Sydney) with the heading fixed.
    frames = str(tmp_path / "frames.npz")
    wait = {"op": "publish", "frames": frames, "stamp0": 50, "timeout": 1.0}
    for name, params, topic, given, sun in (
        ("topic", ("_sun_topic:=/sun",), {"sun_topic": "/sun"},
         [{"op": "sun", "elevation": 3.0, "azimuth": -20.0},
          {"op": "sun", "elevation": 120.0, "azimuth": 0.0}], (3.0, -20.0)),  # refused
        ("imu", (*place[:2], "_imu_topic:=/imu"), {"imu_topic": "/imu"},
         [{"op": "imu", "quaternion": [0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)]}], 0.0),
        ("fix", ("_fix_topic:=/fix", "_heading:=200"), {"fix_topic": "/fix"},
         [{"op": "fix", "latitude": -33.9, "longitude": 151.2}], 200.0),
    ):  # fmt: skip
        name = f"namer_sun_{name}"
        with _Node(ros_env, path, tmp_path / f"{name}.log", name, *params) as node:
            steps = [wait, *given, {"op": "publish", "frames": frames, "stamp0": stamp0}]
            plan = _plan(node, image_topic="/image", steps=steps, **topic)
            waited, *_, named = _run_client(ros_env, plan, tmp_path)
        assert waited["frames"] == [None, None]
        assert ("refusing a sun position" in node.log()) == isinstance(sun, tuple)
        assert "not naming frames yet: no " in node.log()
        at = (-33.9, 151.2) if name.endswith("fix") else (1.35, 103.68)
        suns = [sun if isinstance(sun, tuple) else camera_sun(stamp0 + i, *at, sun)
                for i in range(len(images))]  # fmt: skip
        _assert_found_as_namer_finds(namer, images, named["frames"], suns)
    # no sun to be had: one line saying what to give, and the node ends
    out = subprocess.run(
        [sys.executable, "-m", "colourgym.cli", "ros", "--model", str(path),
         "__name:=namer_nosun", f"_lut_cells:={CELLS}"],
        env=ros_env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert out.returncode != 0
    assert "_latitude:=DEG" in out.stderr and "Traceback" not in out.stderr


@pytest.mark.slow
def test_node_names_frames_by_the_sun_table_exported_from_its_model(ros_env, renderer, tmp_path):
    """A ``+sun`` model's sun table (``_lut:=``): each frame named by the grid sun nearest its
    sun, as ColourNamer given the same file names it."""
    import datetime as dt

    from colourgym.deploy import ColourNamer, camera_sun, export_lut, pretrain, save_model
    from colourgym.scene import make_scenario

    model = pretrain(["buoys"], ["noon", "sunset"], learner="knn", n=200, people=3, seed=3,
                     features="lab+sun", white_balance_cct=None)  # fmt: skip
    path = save_model(model, tmp_path / "sun.cgm")
    table = tmp_path / "sun-lut.npz"
    export_lut(ColourNamer(model), table, cells=32, elevation=(-6, 30), step=(6, 45))
    namer = ColourNamer.load(path, lut=table)
    rng = np.random.default_rng(6)
    scenes = [make_scenario("buoys", regime="golden-hour").sample(rng) for _ in range(2)]
    images = np.stack([renderer.render(s, rng).image for s in scenes])
    np.savez(tmp_path / "frames.npz", images=images)
    stamp0 = dt.datetime(2026, 10, 15, 9, 0, tzinfo=dt.UTC).timestamp()
    place = ("_latitude:=1.35", "_longitude:=103.68", "_heading:=280", f"_lut:={table}")
    with _Node(ros_env, path, tmp_path / "sunlut.log", "namer_sunlut", *place) as node:
        step = {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": stamp0}
        found = _run_client(ros_env, _plan(node, image_topic="/image", steps=[step]),
                            tmp_path)[0]["frames"]  # fmt: skip
    assert f"the sun lookup table {table}, 32^3 cells at 7 x 8 suns" in node.log()
    suns = [camera_sun(stamp0 + i, 1.35, 103.68, 280.0) for i in range(len(images))]
    _assert_found_as_namer_finds(namer, images, found, suns)


@pytest.mark.slow
def test_node_corrects_frames_by_the_learned_estimator_a_model_holds(ros_env, scenes, tmp_path):
    """A ``learned+lab`` model: the node estimates each frame's light by the file's estimator."""
    from colourgym.deploy import ColourNamer, pretrain, save_model

    model = pretrain(["totems"], ["noon", "sunset"], learner="knn", n=120, people=3, seed=3,
                     features="learned+lab", white_balance_cct=None, obs_mode="image")  # fmt: skip
    path = save_model(model, tmp_path / "learned.cgm")
    namer = ColourNamer.load(path, lut_cells=CELLS)
    images = np.stack([f.image for _, f in scenes[:3]])
    np.savez(tmp_path / "frames.npz", images=images)
    with _Node(ros_env, path, tmp_path / "learned.log", "namer_learned") as node:
        step = {"op": "publish", "frames": str(tmp_path / "frames.npz"), "stamp0": 10}
        found = _run_client(ros_env, _plan(node, image_topic="/image", steps=[step]),
                            tmp_path)[0]["frames"]  # fmt: skip
    _assert_found_as_namer_finds(namer, images, found)
    # The namer's regions are those of the frames corrected by the estimator's light.
    light = namer.light(images[0])
    assert not np.allclose(light, namer.pipeline.estimate(images[1]))
    assert np.array_equal(light, model.pipeline.learned.predict([images[0]])[0])


def test_cli_refuses_a_bad_model_before_waiting_for_a_master(tmp_path):
    bad = tmp_path / "bad.cgm"
    bad.write_bytes(b"not a model")
    env = {**os.environ, "ROS_MASTER_URI": f"http://127.0.0.1:{_free_port()}"}  # no master
    out = subprocess.run(
        [sys.executable, "-m", "colourgym.cli", "ros", "--model", str(bad)],
        env=env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert out.returncode == 2
    (line,) = out.stderr.strip().splitlines()
    assert line.startswith("colourgym: error: ") and str(bad) in line
