"""A ROS client for the node's tests and benchmark: publishes frames, calls the services.

Run as ``python ros_client.py PLAN.json OUT.json`` with ROS_MASTER_URI set; rospy allows one
node a process, so it runs apart from pytest. PLAN holds the topics and a list of steps:

- ``{"op": "publish", "frames": NPZ, "encoding": "rgb8", "stamp0": 100}``: each of NPZ's
  ``images`` (and ``labels``, published first on the mask topic, if NPZ has them) with stamp
  ``stamp0 + i`` seconds, waiting for the node's names of each before the next;
  ``rois`` (a list of ``[x, y, w, h]``), if given, go first on the ROI topic;
- ``{"op": "refused", "encoding": "mono8", "stamp": 7}``: a frame the node must not name;
- ``{"op": "add", "stamp": S, "mask": NPY | null, "roi": [x, y, w, h] | null, "name": N}``;
- ``{"op": "train"}``;
- ``{"op": "sun", "elevation": E, "azimuth": A}`` (``colourgym_msgs/SunPosition`` on the
  plan's ``sun_topic``) and ``{"op": "imu", "quaternion": [x, y, z, w]}`` (``sensor_msgs/Imu``
  on its ``imu_topic``) and ``{"op": "fix", "latitude": L, "longitude": M}``
  (``sensor_msgs/NavSatFix`` on its ``fix_topic``), latched.

OUT gets one record per step.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from pathlib import Path

import numpy as np
import rospy
from sensor_msgs.msg import Image, Imu, NavSatFix, RegionOfInterest
from std_srvs.srv import Trigger

from colourgym.deploy._ros import load_messages
from colourgym.deploy._ros._images import fill_image


def _regions(msg) -> list[dict]:
    return [
        {
            "roi": [r.roi.x_offset, r.roi.y_offset, r.roi.width, r.roi.height],
            "name": r.name,
            "confidence": r.confidence,
            "rgb": list(r.rgb),
            "label": r.label,
        }
        for r in msg.regions
    ]


def main(plan_path: str, out_path: str) -> int:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/, for the wait helper
    from _wait import wait_until

    plan = json.loads(open(plan_path).read())
    msgs = load_messages()
    rospy.init_node("colourgym_test_client", anonymous=True, disable_signals=True)
    node = plan["node"]
    got: dict[float, tuple] = {}
    arrived = threading.Condition()

    def on_names(msg):
        with arrived:
            got[msg.header.stamp.to_sec()] = (time.perf_counter(), msg)
            arrived.notify_all()

    sub = rospy.Subscriber(plan["names_topic"], msgs.NamedRegions, on_names, queue_size=100)
    pub = rospy.Publisher(plan["image_topic"], Image, queue_size=1)
    roi_pub = (
        rospy.Publisher(plan["roi_topic"], RegionOfInterest, queue_size=1, latch=True)
        if plan.get("roi_topic")
        else None
    )
    mask_pub = (
        rospy.Publisher(plan["mask_topic"], Image, queue_size=1) if plan.get("mask_topic") else None
    )
    sun_pub, imu_pub, fix_pub = (
        rospy.Publisher(plan[topic], kind, queue_size=1, latch=True) if plan.get(topic) else None
        for topic, kind in (
            ("sun_topic", msgs.SunPosition), ("imu_topic", Imu), ("fix_topic", NavSatFix)
        )
    )  # fmt: skip
    rospy.wait_for_service(f"{node}/add_answer", timeout=60)
    rospy.wait_for_service(f"{node}/train", timeout=60)
    add = rospy.ServiceProxy(f"{node}/add_answer", msgs.AddAnswer)
    train = rospy.ServiceProxy(f"{node}/train", Trigger)
    ends = {"image": pub, "names": sub, "mask": mask_pub, "roi": roi_pub, "sun": sun_pub,
            "imu": imu_pub, "fix": fix_pub}  # fmt: skip

    def unconnected() -> list[str]:
        return [k for k, end in ends.items() if end is not None and end.get_num_connections() < 1]

    wait_until(lambda: not unconnected(), timeout=30, interval=0.05,
               what=lambda: f"the node on the {', '.join(unconnected())} topics")  # fmt: skip

    def wait_for(stamp: float, timeout: float):
        with arrived:
            arrived.wait_for(lambda: stamp in got, timeout=timeout)
            return got.get(stamp)

    records = []
    for step in plan["steps"]:
        op = step["op"]
        if op == "publish":
            data = np.load(step["frames"])
            images = data["images"]
            labels = data["labels"] if "labels" in data.files else None
            frames = []
            for i, image in enumerate(images):
                stamp = rospy.Time.from_sec(float(step["stamp0"] + i))
                if step.get("rois"):
                    x, y, w, h = step["rois"][i]
                    roi_pub.publish(RegionOfInterest(x_offset=x, y_offset=y, width=w, height=h))
                if labels is not None:
                    mask = fill_image(Image(), labels[i], "mono16")
                    mask.header.stamp = stamp
                    mask_pub.publish(mask)
                msg = fill_image(Image(), image, step.get("encoding", "rgb8"))
                msg.header.stamp, msg.header.frame_id = stamp, "camera"
                time.sleep(step.get("gap", 0.02))
                sent = time.perf_counter()
                pub.publish(msg)
                reply = wait_for(stamp.to_sec(), step.get("timeout", 20.0))
                frames.append(
                    None
                    if reply is None
                    else {
                        "stamp": stamp.to_sec(),
                        "frame_id": reply[1].header.frame_id,
                        "latency_s": reply[0] - sent,
                        "regions": _regions(reply[1]),
                    }
                )
            records.append({"op": op, "frames": frames, "received": len(got)})
        elif op == "refused":
            msg = Image(height=4, width=4, encoding=step["encoding"], step=4, data=bytes(16))
            msg.header.stamp = rospy.Time.from_sec(float(step["stamp"]))
            pub.publish(msg)
            reply = wait_for(msg.header.stamp.to_sec(), 2.0)
            records.append({"op": op, "named": reply is not None})
        elif op == "add":
            req = msgs.AddAnswerRequest(name=step["name"])
            req.stamp = rospy.Time.from_sec(float(step["stamp"]))
            if step.get("mask"):
                fill_image(req.mask, np.load(step["mask"]).astype(np.uint8), "mono8")
            if step.get("roi"):
                x, y, w, h = step["roi"]
                req.roi = RegionOfInterest(x_offset=x, y_offset=y, width=w, height=h)
            resp = add(req)
            records.append(
                {"op": op, "success": resp.success, "message": resp.message, "n": resp.n_added}
            )
        elif op in ("sun", "imu", "fix"):
            if op == "fix":
                fix_pub.publish(NavSatFix(latitude=step["latitude"], longitude=step["longitude"]))
            elif op == "sun":
                sun_pub.publish(msgs.SunPosition(elevation=step["elevation"],
                                                 azimuth=step["azimuth"]))  # fmt: skip
            else:
                x, y, z, w = step["quaternion"]
                msg = Imu()
                msg.orientation.x, msg.orientation.y = x, y
                msg.orientation.z, msg.orientation.w = z, w
                imu_pub.publish(msg)
            time.sleep(0.3)  # for the node to take it before the next frame
            records.append({"op": op})
        elif op == "train":
            resp = train()
            records.append({"op": op, "success": resp.success, "message": resp.message})
        else:
            raise ValueError(f"unknown step {op!r}")
    with open(out_path, "w") as f:
        json.dump(records, f)
    rospy.signal_shutdown("done")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
