"""Latency of the ROS 1 naming node: a sensor_msgs/Image in, its NamedRegions back.

Starts a rosmaster on a free port of 127.0.0.1, then, one at a time, a bare rospy echo node
(the baseline: it subscribes to the same Image topic with the same settings and publishes an
empty NamedRegions with the frame's header) and ``colourgym ros`` in its two main modes
(regions from a mask topic; regions found by the lookup table). This process publishes
rendered 640x480 totem frames, one at a time, and times each until its reply arrives. Run
with Debian's ROS 1 visible (a venv made with ``--system-site-packages``):

    python benchmarks/ros_latency.py [--frames 200] [--size 640x480] [--model MODEL]

Without ``--model`` a model is pre-trained first (totems, 2000 simulated answers, seed 0).
For a model that sees the sun's position (``pretrain --features lab+sun``), ``--sun LAT,LON,
HEADING`` gives the naming nodes ``_latitude``, ``_longitude`` and ``_heading``: each frame's
sun from its stamp (the clock's time), as on a boat holding its heading.
Everything started is stopped at the end; nothing listens beyond 127.0.0.1.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import xmlrpc.client
from pathlib import Path

import numpy as np


def echo_node() -> int:
    """The baseline: Image in, an empty NamedRegions with its header out; no naming."""
    import rospy
    from sensor_msgs.msg import Image

    from colourgym.deploy._ros import load_messages

    msgs = load_messages()
    rospy.init_node("echo")
    pub = rospy.Publisher("~names", msgs.NamedRegions, queue_size=10)

    def on_image(msg):
        pub.publish(msgs.NamedRegions(header=msg.header, regions=[]))

    rospy.Subscriber(rospy.get_param("~image_topic"), Image, on_image, queue_size=1,
                     buff_size=2**26)  # fmt: skip
    rospy.spin()
    return 0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _frames(n: int, width: int, height: int, seed: int):
    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario

    scenario = make_scenario("totems", width=width, height=height)
    renderer = PyrenderRenderer(width, height)
    rng = np.random.default_rng(seed)
    images, labels = [], []
    for _ in range(n):
        scene = scenario.sample(rng)
        frame = renderer.render(scene, rng)
        lab = np.zeros((height, width), np.uint16)
        for i, mask in enumerate(frame.named_masks):
            lab[mask] = i + 1
        images.append(frame.image)
        labels.append(lab)
    renderer.close()
    return images, labels


def _measure(env, node_cmd, node_name, topics, images, labels, warmup, log_path):
    import rospy
    from sensor_msgs.msg import Image

    from colourgym.deploy._ros import load_messages
    from colourgym.deploy._ros._images import fill_image

    msgs = load_messages()
    log = open(log_path, "wb")
    proc = subprocess.Popen(node_cmd, env=env, stdout=log, stderr=subprocess.STDOUT)
    got: dict[float, float] = {}
    cond = threading.Condition()

    def on_names(msg):
        with cond:
            got[msg.header.stamp.to_sec()] = time.perf_counter()
            cond.notify_all()

    try:
        sub = rospy.Subscriber(f"/{node_name}/names", msgs.NamedRegions, on_names, queue_size=10)
        pub = rospy.Publisher(topics["image"], Image, queue_size=1)
        mask_pub = (
            rospy.Publisher(topics["mask"], Image, queue_size=1) if "mask" in topics else None
        )
        deadline = time.time() + 60
        while time.time() < deadline and (
            pub.get_num_connections() < 1
            or sub.get_num_connections() < 1
            or (mask_pub is not None and mask_pub.get_num_connections() < 1)
        ):
            time.sleep(0.05)
        # Messages built up front: what is timed is the node, not this process's encoding.
        out = []
        for i, image in enumerate(images):
            m = fill_image(Image(), image, "rgb8")
            m.header.stamp = rospy.Time(1000 + i)
            k = None
            if mask_pub is not None:
                k = fill_image(Image(), labels[i], "mono16")
                k.header.stamp = m.header.stamp
            out.append((m, k))
        cpu0 = _proc_cpu(proc.pid)
        lat = []
        for i, (m, k) in enumerate(out):
            if k is not None:
                mask_pub.publish(k)
                time.sleep(0.005)
            stamp = m.header.stamp.to_sec()
            sent = time.perf_counter()
            pub.publish(m)
            with cond:
                cond.wait_for(lambda s=stamp: s in got, timeout=10)
            if stamp in got and i >= warmup:
                lat.append(got[stamp] - sent)
        node_cpu = _proc_cpu(proc.pid) - cpu0
        sub.unregister()
        pub.unregister()
        if mask_pub is not None:
            mask_pub.unregister()
        return np.array(lat) * 1e3, node_cpu
    finally:
        _stop(proc)
        log.close()


def _proc_cpu(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=200, help="frames timed per node (default 200)")
    ap.add_argument("--warmup", type=int, default=10, help="frames not timed first (default 10)")
    ap.add_argument("--size", default="640x480", help="frame size WxH (default 640x480)")
    ap.add_argument(
        "--distinct", type=int, default=20, help="distinct rendered frames (default 20)"
    )
    ap.add_argument("--model", help="a model file (default: pre-train one)")
    ap.add_argument("--sun", help="LAT,LON,HEADING for a model that sees the sun (degrees)")
    ap.add_argument("--json", help="write the figures here too")
    ap.add_argument("--echo-node", action="store_true", help=argparse.SUPPRESS)
    args, ros_args = ap.parse_known_args()
    if args.echo_node:
        return echo_node()
    if ros_args:
        ap.error(f"unrecognised arguments: {' '.join(ros_args)}")
    width, height = (int(v) for v in args.size.lower().split("x"))
    t_wall, t_cpu = time.perf_counter(), time.process_time()

    tmp = Path(tempfile.mkdtemp(prefix="ros-latency-"))
    model = args.model
    if model is None:
        from colourgym.deploy import pretrain, save_model

        model = str(save_model(pretrain(["totems"], n=2000, seed=0), tmp / "totems.cgm"))
    images, labels = _frames(args.distinct, width, height, seed=1)
    n = args.frames + args.warmup
    images = [images[i % len(images)] for i in range(n)]
    labels = [labels[i % len(labels)] for i in range(n)]

    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("ROS_")}
    env.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
               ROS_HOME=str(tmp / "ros"), COLOURGYM_ROS_CACHE=str(tmp / "msgs"))  # fmt: skip
    os.environ.update({k: v for k, v in env.items() if k.startswith(("ROS_", "COLOURGYM_"))})
    master_log = open(tmp / "rosmaster.log", "wb")
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env,
                              stdout=master_log, stderr=subprocess.STDOUT)  # fmt: skip
    results = {}
    try:
        proxy = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
        for _ in range(300):
            try:
                proxy.getSystemState("/bench")
                break
            except OSError:
                time.sleep(0.1)
        import rospy

        from colourgym.deploy._ros import load_messages

        load_messages()  # generate once, before the nodes start
        rospy.init_node("ros_latency_bench", anonymous=True, disable_signals=True)
        py = sys.executable
        sun = []
        if args.sun:
            lat, lon, heading = (float(v) for v in args.sun.split(","))
            sun = [f"_latitude:={lat}", f"_longitude:={lon}", f"_heading:={heading}"]
        runs = {
            "echo (baseline)": (
                [py, __file__, "--echo-node", "_image_topic:=/bench/image0"],
                "echo", {"image": "/bench/image0"},
            ),
            "colourgym ros, mask topic": (
                [py, "-m", "colourgym.cli", "ros", "--model", model, "__name:=namer_masks",
                 "_image_topic:=/bench/image1", "_mask_topic:=/bench/mask1", *sun],
                "namer_masks", {"image": "/bench/image1", "mask": "/bench/mask1"},
            ),
            "colourgym ros, found regions": (
                [py, "-m", "colourgym.cli", "ros", "--model", model, "__name:=namer_found",
                 "_image_topic:=/bench/image2", *sun],
                "namer_found", {"image": "/bench/image2"},
            ),
        }  # fmt: skip
        for label, (cmd, name, topics) in runs.items():
            lat, cpu = _measure(env, cmd, name, topics, images, labels, args.warmup,
                                tmp / f"{name}.log")  # fmt: skip
            results[label] = {
                "frames": int(lat.size),
                "median_ms": float(np.median(lat)),
                "p95_ms": float(np.percentile(lat, 95)),
                "mean_ms": float(lat.mean()),
                "node_cpu_s": round(cpu, 2),
            }
        rospy.signal_shutdown("done")
    finally:
        _stop(master)
        master_log.close()
    base = results["echo (baseline)"]["median_ms"]
    load = os.getloadavg()
    print(f"machine: {platform.node()} {platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; frames {width}x{height}, {args.frames} timed "
          f"each after {args.warmup} untimed")  # fmt: skip
    print("| node | frames | median ms | p95 ms | mean ms | node CPU s | median / baseline |")
    print("|---|---|---|---|---|---|---|")
    for label, r in results.items():
        ratio = r["median_ms"] / base
        print(
            f"| {label} | {r['frames']} | {r['median_ms']:.2f} | {r['p95_ms']:.2f} | "
            f"{r['mean_ms']:.2f} | {r['node_cpu_s']:.2f} | {ratio:.2f} |"
        )
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    print(
        f"wall {time.perf_counter() - t_wall:.1f} s; CPU this process "
        f"{time.process_time() - t_cpu:.1f} s, children {kids.ru_utime + kids.ru_stime:.1f} s; "
        f"load {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}"
    )
    if args.json:
        Path(args.json).write_text(
            json.dumps({"size": [width, height], "results": results}, indent=1)
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
