"""The naming node: camera frames in, one ``colourgym_msgs/NamedRegions`` out per frame.

Private parameters (``~name``), all optional:

``model``
    The model file (``colourgym ros --model`` sets it).
``image_topic`` (``image``), ``roi_topic`` (none), ``mask_topic`` (none)
    The ``sensor_msgs/Image`` to name, and where the regions come from: the latest
    ``sensor_msgs/RegionOfInterest``, or the latest mask image (``mono8``/``mono16``, each
    distinct non-zero value one region, same size as the frame; the one with the frame's stamp,
    else the latest). With neither, the node names
    the regions of one colour the model's lookup table finds.
``names_topic`` (``~names``)
    Where the ``NamedRegions`` go.
``max_rate`` (0: every frame)
    The most frames a second to name; frames arriving faster are dropped (and counted).
``min_area`` (30), ``min_confidence`` (0.5)
    For the regions found without a ROI or mask topic.
``lut_cells`` (256), ``lut`` (none)
    The lookup table: cells a channel (256 holds every 8-bit colour; 64 builds about 15 times
    faster), or a table exported from the model (``colourgym export --format lut``): for a
    model that sees the sun's position, its sun table, whose table of the grid sun nearest
    each frame's names it (until a retrain, after which tables are filled per frame).
``frame_buffer`` (30)
    How many recent frames an answer may refer to (by stamp).
``save_path`` (none)
    Where to write the model file after each retrain.
``sun_topic`` (none); ``latitude``, ``longitude``, ``fix_topic``, ``heading``, ``imu_topic``,
``camera_yaw`` (0)
    For a model that sees the sun's position (``+sun``), where it comes from: the latest
    ``colourgym_msgs/SunPosition`` on ``sun_topic``; or the frame's stamp (UTC) at
    ``latitude`` and ``longitude`` (degrees north and east), or at the latest fix of a
    ``sensor_msgs/NavSatFix`` on ``fix_topic``, through the solar position
    algorithm (:func:`~colourgym.deploy.solar_position`), with the camera's compass heading
    (degrees clockwise from true north) fixed by ``heading`` or from the orientation of the
    latest ``sensor_msgs/Imu`` on ``imu_topic`` (ENU, REP 103), plus ``camera_yaw`` (the
    camera's degrees clockwise from the bow). Frames that come before the sun is known are
    not named (and counted refused).
``log_period`` (10 s)
    How often the node logs its rate and latency.

Services: ``~add_answer`` (``colourgym_msgs/AddAnswer``, the paper's Add) and ``~train``
(``std_srvs/Trigger``, the paper's Train; its message reports K and validation accuracy).
"""

from __future__ import annotations

import collections
import json
import threading
import time
from typing import Any

import numpy as np
import rospy
from sensor_msgs.msg import Image, RegionOfInterest
from std_srvs.srv import Trigger, TriggerResponse

from colourgym.deploy._namer import ColourNamer, region_mean
from colourgym.deploy._ros._images import bbox, image_to_rgb, mask_to_labels, roi_mask
from colourgym.utils._errors import ColourGymError


def _param(name: str, default):
    value = rospy.get_param(f"~{name}", default)
    return type(default)(value) if default is not None and value is not None else value


def _number(name: str) -> float | None:
    """A private float parameter, ``None`` if unset; one line if it is not a number."""
    from colourgym.deploy._sun import finite_degrees

    value = rospy.get_param(f"~{name}", None)
    if value is None or value == "":
        return None
    return finite_degrees(value, f"parameter ~{name}")


class SunSource:
    """The sun's position for each frame of a ``+sun`` model, from a topic or the sky.

    See the module's ``sun_topic`` ... ``camera_yaw`` parameters. :meth:`at` gives a
    frame's ``(elevation, azimuth from the camera's heading)``, or ``None`` while unknown.
    """

    def __init__(self, msgs) -> None:
        from colourgym.deploy._sun import _check_place

        self.topic = _param("sun_topic", "")
        self.imu_topic = _param("imu_topic", "")
        self.fix_topic = _param("fix_topic", "")
        self.latitude, self.longitude = _number("latitude"), _number("longitude")
        self.heading, self.camera_yaw = _number("heading"), _number("camera_yaw") or 0.0
        # From the topic: (elevation, azimuth); from the IMU: heading.
        self._latest: tuple[float, float] | float | None = None
        self._place: tuple[float, float] | None = None  # from the GPS: (latitude, longitude)
        self._warned = False
        self._subs = []
        if self.topic:
            self._subs.append(rospy.Subscriber(self.topic, msgs.SunPosition, self._on_sun))
            return
        placed = self.fix_topic or (self.latitude is not None and self.longitude is not None)
        if not placed or (self.heading is None and not self.imu_topic):
            raise ColourGymError(
                "the model sees the sun's position (+sun): give _sun_topic:=TOPIC "
                "(colourgym_msgs/SunPosition), or the place (_latitude:=DEG and "
                "_longitude:=DEG, or _fix_topic:=TOPIC, sensor_msgs/NavSatFix) with the "
                "heading (_heading:=DEG, the camera's compass heading, or _imu_topic:=TOPIC, "
                "sensor_msgs/Imu), and _camera_yaw:=DEG for a camera not looking over the bow"
            )
        if not self.fix_topic:
            _check_place(self.latitude, self.longitude)
        if self.imu_topic:
            from sensor_msgs.msg import Imu

            self._subs.append(rospy.Subscriber(self.imu_topic, Imu, self._on_imu, queue_size=1))
        if self.fix_topic:
            from sensor_msgs.msg import NavSatFix

            self._subs.append(
                rospy.Subscriber(self.fix_topic, NavSatFix, self._on_fix, queue_size=1)
            )

    def _on_sun(self, msg) -> None:
        from colourgym.learners._pipeline import check_sun

        try:
            el, az = check_sun([msg.elevation, msg.azimuth])[0]
        except ColourGymError as exc:
            if not self._warned:  # once, not once per message; the last good one holds
                self._warned = True
                rospy.logwarn("colourgym: refusing a sun position on %s: %s",
                              rospy.resolve_name(self.topic), exc)  # fmt: skip
            return
        self._latest = (float(el), float(az))

    def _on_fix(self, msg) -> None:
        from colourgym.deploy._sun import _check_place

        if msg.status.status < 0:  # NavSatStatus.STATUS_NO_FIX: the last fix holds
            return
        try:
            _check_place(msg.latitude, msg.longitude)
        except ColourGymError:
            return  # NaN when the receiver has no fix to give
        self._place = (float(msg.latitude), float(msg.longitude))

    def _on_imu(self, msg) -> None:
        from colourgym.deploy._sun import heading_from_quaternion

        o = msg.orientation
        try:
            self._latest = heading_from_quaternion(o.x, o.y, o.z, o.w)
        except ColourGymError:
            pass  # a zero quaternion: no orientation; the last one holds

    @property
    def waiting_for(self) -> str:
        """What the next frame waits for, in words (while :meth:`at` gives ``None``)."""
        if self.topic:
            what, topic = "sun position", self.topic
        elif self.fix_topic and self._place is None:
            what, topic = "GPS fix", self.fix_topic
        else:
            what, topic = "orientation", self.imu_topic
        return f"no {what} on {rospy.resolve_name(topic)} yet"

    def describe(self) -> str:
        """Where the sun comes from, for the log."""
        if self.topic:
            return f"the sun's position from {rospy.resolve_name(self.topic)}"
        heading = (f"the heading of {rospy.resolve_name(self.imu_topic)}" if self.imu_topic
                   else f"heading {self.heading:g} deg")  # fmt: skip
        place = (f"the GPS fix of {rospy.resolve_name(self.fix_topic)}" if self.fix_topic
                 else f"{self.latitude:g} N {self.longitude:g} E")  # fmt: skip
        return (f"the sun's position at {place} from each frame's stamp, {heading}, camera "
                f"yaw {self.camera_yaw:g} deg")  # fmt: skip

    def at(self, stamp):
        """The sun's position for a frame stamped ``stamp``, or ``None`` while unknown."""
        from colourgym.deploy._sun import camera_sun

        if self.topic:
            return self._latest
        heading = self._latest if self.imu_topic else self.heading
        place = self._place if self.fix_topic else (self.latitude, self.longitude)
        if heading is None or place is None:
            return None
        when = stamp.to_sec() if not stamp.is_zero() else rospy.get_time()
        sun = camera_sun(when, *place, heading + self.camera_yaw)
        return float(sun[0]), float(sun[1])

    def shutdown(self) -> None:
        for sub in self._subs:
            sub.unregister()


class NamerNode:
    """Subscribers, publisher and services around one :class:`~colourgym.deploy.ColourNamer`.

    Parameters
    ----------
    namer
        The loaded namer.
    msgs
        The generated types (:func:`~colourgym.deploy._ros._msgs.load_messages`).
    model_path
        Where the namer was loaded from (for the log).
    """

    def __init__(self, namer, msgs, model_path: str = "") -> None:
        self.namer = namer
        self.msgs = msgs
        self.model_path = model_path
        self.image_topic = _param("image_topic", "image")
        self.roi_topic = _param("roi_topic", "")
        self.mask_topic = _param("mask_topic", "")
        self.names_topic = _param("names_topic", "~names")
        self.max_rate = _param("max_rate", 0.0)
        self.min_area = _param("min_area", 30)
        self.min_confidence = _param("min_confidence", 0.5)
        self.save_path = _param("save_path", "")
        self.log_period = _param("log_period", 10.0)
        if self.max_rate < 0 or self.min_area < 1 or self.log_period <= 0:
            raise ColourGymError(
                f"bad parameters: max_rate {self.max_rate} (>= 0), min_area {self.min_area} "
                f"(>= 1), log_period {self.log_period} (> 0)"
            )
        self._frames: collections.deque = collections.deque(
            maxlen=max(1, _param("frame_buffer", 30))
        )
        # Answers and retrains take turns; frames never wait: a retrain fits and builds its
        # tables on a new namer while the old one names frames, then swaps it in.
        self._train_lock = threading.Lock()
        self._roi: tuple[int, int, int, int] | None = None
        self._masks: collections.deque = collections.deque(maxlen=10)
        self._last_named = -np.inf
        self._n_added = 0
        self._refused: set[str] = set()
        self._stats: dict[str, Any] = {
            "named": 0, "dropped": 0, "refused": 0, "latency": [], "since": time.time()
        }  # fmt: skip

        self.sun = SunSource(msgs) if namer.pipeline.sun_feature else None
        started = time.perf_counter()
        if not namer.pipeline.contextual:  # a +light or +sun model's tables fill per light and sun
            _ = namer.lut  # the tables now, not on the first frame
            if not (self.roi_topic or self.mask_topic):
                _ = namer.coarse_lut
        tables_s = time.perf_counter() - started
        self.pub = rospy.Publisher(self.names_topic, msgs.NamedRegions, queue_size=10)
        self._subs = [
            rospy.Subscriber(self.image_topic, Image, self._on_image, queue_size=1, buff_size=2**26)
        ]
        if self.roi_topic:
            self._subs.append(rospy.Subscriber(self.roi_topic, RegionOfInterest, self._on_roi))
        if self.mask_topic:
            self._subs.append(
                rospy.Subscriber(
                    self.mask_topic, Image, self._on_mask, queue_size=1, buff_size=2**26
                )
            )
        self._services = [
            rospy.Service("~add_answer", msgs.AddAnswer, self._on_add),
            rospy.Service("~train", Trigger, self._on_train),
        ]
        self._timer = rospy.Timer(rospy.Duration(self.log_period), self._log_rate)
        info = namer.info()
        tables = (
            f"the sun lookup table {_param('lut', '')}, {namer.sun_lut.describe()}"
            if namer.sun_lut is not None
            else f"lookup tables of {namer.lut_cells} cells a channel filled per frame "
            f"(the model sees {namer.sees})"
            if namer.pipeline.contextual
            else f"lookup table of {namer.lut_cells} cells a channel ready in {tables_s:.1f} s"
        )
        if self.sun is not None:
            tables += f"; {self.sun.describe()}"
        rospy.loginfo(
            "colourgym: loaded %s: names %s; %s; %s",
            model_path or "(a model)",
            ", ".join(namer.names),
            tables,
            json.dumps(info, default=str, sort_keys=True),
        )
        source = (
            f"the ROIs of {rospy.resolve_name(self.roi_topic)}"
            if self.roi_topic
            else f"the masks of {rospy.resolve_name(self.mask_topic)}"
            if self.mask_topic
            else f"regions found by the lookup table (min_area {self.min_area}, "
            f"min_confidence {self.min_confidence})"
        )
        rate = f"at most {self.max_rate:g} frames/s" if self.max_rate > 0 else "every frame"
        rospy.loginfo(
            "colourgym: naming %s in the frames of %s (%s), %s; publishing on %s",
            source,
            rospy.resolve_name(self.image_topic),
            rate,
            "answers on ~add_answer, retrain on ~train",
            rospy.resolve_name(self.names_topic),
        )

    # -- inputs -------------------------------------------------------------------------------
    def _on_roi(self, msg) -> None:
        self._roi = (int(msg.x_offset), int(msg.y_offset), int(msg.width), int(msg.height))

    def _on_mask(self, msg) -> None:
        try:
            self._masks.append((msg.header.stamp, mask_to_labels(msg)))
        except ColourGymError as exc:
            self._refuse(f"mask:{msg.encoding}", f"refusing a mask image: {exc}")

    def _refuse(self, key: str, text: str) -> None:
        self._stats["refused"] += 1
        if key not in self._refused:  # once per reason, not once per frame
            self._refused.add(key)
            rospy.logwarn("colourgym: %s", text)

    def _on_image(self, msg) -> None:
        start = time.perf_counter()
        if self.max_rate > 0 and start - self._last_named < 1.0 / self.max_rate:
            self._stats["dropped"] += 1
            return
        try:
            rgb = image_to_rgb(msg)
        except ColourGymError as exc:
            self._refuse(f"image:{msg.encoding}", f"refusing frames on {self.image_topic}: {exc}")
            return
        sun = None
        if self.sun is not None:
            sun = self.sun.at(msg.header.stamp)
            if sun is None:
                self._refuse("sun", f"not naming frames yet: {self.sun.waiting_for}")
                return
        self._last_named = start
        regions = self._name(self.namer, rgb, msg.header.stamp, sun)
        out = self.msgs.NamedRegions(header=msg.header, regions=regions)
        self.pub.publish(out)
        self._frames.append((msg.header.stamp, rgb, sun))
        self._stats["named"] += 1
        self._stats["latency"].append(time.perf_counter() - start)

    def _named(self, namer, rgb, masks, labels=None, sun=None) -> list:
        """Name each mask (or box) from its mean colour, as :meth:`ColourNamer.name` does."""
        labels = [0] * len(masks) if labels is None else labels
        light = namer.light(rgb) if masks else None  # once a frame, for the model's pipeline
        out = []
        for mask, label in zip(masks, labels, strict=True):
            naming = namer.name(rgb, mask, light=light, sun=sun)
            box = mask if isinstance(mask, tuple) else bbox(mask)
            out.append(self._message(box, naming.name, naming.confidence, naming.rgb, label))
        return out

    def _message(self, box, name, confidence, mean, label=0):
        x, y, w, h = (int(v) for v in box)
        return self.msgs.NamedRegion(
            roi=RegionOfInterest(x_offset=x, y_offset=y, width=w, height=h, do_rectify=False),
            name=str(name),
            confidence=float(confidence),
            rgb=[float(v) for v in mean],
            label=int(label),
        )

    def _mask_for(self, stamp):
        masks = list(self._masks)
        if not masks:
            return None
        return next((labels for seen, labels in reversed(masks) if seen == stamp), masks[-1][1])

    def _name(self, namer, rgb: np.ndarray, stamp, sun=None) -> list:
        shape = rgb.shape[:2]
        if self.roi_topic:
            if self._roi is None:
                return []
            x, y, w, h = self._roi  # clipped to the frame
            x0, y0 = min(max(x, 0), shape[1]), min(max(y, 0), shape[0])
            w, h = min(x + w, shape[1]) - x0, min(y + h, shape[0]) - y0
            return self._named(namer, rgb, [(x0, y0, w, h)], sun=sun) if w > 0 and h > 0 else []
        if self.mask_topic:
            labels = self._mask_for(stamp)
            if labels is None:
                return []
            if labels.shape != shape:
                self._refuse(
                    f"mask-size:{labels.shape}:{shape}",
                    f"the mask is {labels.shape[1]}x{labels.shape[0]} but the frame is "
                    f"{shape[1]}x{shape[0]}; frames are named once they match",
                )
                return []
            values = [int(v) for v in np.unique(labels[labels > 0])]
            return self._named(namer, rgb, [labels == v for v in values], values, sun)
        light = namer.light(rgb)
        found = namer.find_regions(
            rgb, min_area=self.min_area, min_confidence=self.min_confidence, light=light,
            sun=sun,
        )  # fmt: skip
        return [
            self._message(r.bbox, r.name, r.confidence,
                          namer.correct(region_mean(rgb, r.mask), light))
            for r in found
        ]  # fmt: skip

    # -- services -----------------------------------------------------------------------------
    def _frame(self, stamp):
        if not self._frames:
            raise ColourGymError("no frame has been named yet; answers refer to a named frame")
        if stamp.is_zero():
            return self._frames[-1][1:]
        for seen, rgb, sun in reversed(self._frames):
            if seen == stamp:
                return rgb, sun
        raise ColourGymError(
            f"no frame with stamp {stamp.secs}.{stamp.nsecs:09d} among the last "
            f"{len(self._frames)} named; give one of theirs, or zero for the latest"
        )

    def _on_add(self, req):
        resp = self.msgs.AddAnswerResponse
        try:
            rgb, sun = self._frame(req.stamp)
            if req.mask.data:
                labels = mask_to_labels(req.mask)
                if labels.shape != rgb.shape[:2]:
                    raise ColourGymError(
                        f"the answer's mask is {labels.shape[1]}x{labels.shape[0]} but the frame "
                        f"is {rgb.shape[1]}x{rgb.shape[0]}"
                    )
                mask = labels > 0
            else:
                r = req.roi
                mask = roi_mask(rgb.shape[:2], r.x_offset, r.y_offset, r.width, r.height)
            if not mask.any():
                raise ColourGymError("the answer's region is empty; give a roi or a mask")
            with self._train_lock:
                stored = self.namer.add(rgb, mask, req.name, sun=sun)
                self._n_added += 1
            text = f"added {stored or req.name!r} for a region of {int(mask.sum())} pixels"
            rospy.loginfo("colourgym: %s (answers added: %d)", text, self._n_added)
            return resp(success=True, message=text, n_added=self._n_added)
        except ColourGymError as exc:
            rospy.logwarn("colourgym: answer refused: %s", exc)
            return resp(success=False, message=str(exc), n_added=self._n_added)

    def _on_train(self, _req):
        try:
            started = time.perf_counter()
            with self._train_lock:
                fresh = ColourNamer(self.namer.model, lut_cells=self.namer.lut_cells)
                report = fresh.retrain(tables=True)  # the tables now, not on a frame
                saved = ""
                if self.save_path:
                    saved = f"; saved to {fresh.save(self.save_path)}"
                self.namer = fresh
            k = "n/a" if report.k is None else str(report.k)
            acc = (
                "n/a" if report.validation_accuracy is None else f"{report.validation_accuracy:.4f}"
            )
            text = (
                f"retrained on {report.n_samples} samples in "
                f"{time.perf_counter() - started:.2f} s: K={k}, validation accuracy {acc}{saved}"
            )
            rospy.loginfo("colourgym: %s", text)
            return TriggerResponse(success=True, message=text)
        except ColourGymError as exc:
            rospy.logwarn("colourgym: retrain refused: %s", exc)
            return TriggerResponse(success=False, message=str(exc))

    # -- the log ------------------------------------------------------------------------------
    def _log_rate(self, _event=None) -> None:
        s = self._stats
        now = time.time()
        if not (s["named"] or s["dropped"] or s["refused"]):
            return  # idle: nothing to say, and the next line covers the whole quiet spell
        seconds = max(now - s["since"], 1e-9)
        lat = np.array(s["latency"], float) * 1e3
        rospy.loginfo(
            "colourgym: named %d frames in %.1f s (%.1f frames/s); latency mean %.1f ms, "
            "max %.1f ms; %d dropped by max_rate, %d refused",
            s["named"],
            seconds,
            s["named"] / seconds,
            lat.mean() if lat.size else 0.0,
            lat.max() if lat.size else 0.0,
            s["dropped"],
            s["refused"],
        )
        self._stats = {"named": 0, "dropped": 0, "refused": 0, "latency": [], "since": now}

    def shutdown(self) -> None:
        """Stop the timer, subscriptions and services."""
        self._timer.shutdown()
        if self.sun is not None:
            self.sun.shutdown()
        for sub in self._subs:
            sub.unregister()
        for srv in self._services:
            srv.shutdown()
        self.pub.unregister()
