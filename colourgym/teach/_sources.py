"""Where the teaching station's frames come from: simulated scenes, files, a webcam, ROS.

Every source gives RGB uint8 frames with what is known about them (:class:`SourceFrame`):
a simulated scene knows its light (scenario, regime, seed, the sun and sky), the sun's
position relative to its camera and its objects' regions; a file, a webcam or a ROS topic
knows only where the frame came from and when (a ROS frame's stamp, else the clock when it
was grabbed), and the station gives it the sun's position from the person's settings
(:class:`FrameSun`). A source is
``live`` (a camera, a video, a topic: frames keep coming) or stepped (scenes, an image
folder: the next frame when the person asks). Sources are used from one thread only (the
renderer's GL context belongs to the thread that made it).
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.utils._errors import (
    ColourGymError,
    ColourGymException,
    ColourGymRuntimeError,
    require,
)

#: File endings read as videos and as images.
VIDEO_SUFFIXES = (".mp4", ".avi", ".mkv", ".mov", ".webm", ".m4v", ".mpg", ".mpeg")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")
#: Most images an image-folder source lists, and the largest frame side (pixels).
MAX_IMAGES = 100_000
MAX_SIDE = 1920
#: Smallest object region offered in a simulated scene (pixels).
MIN_REGION = 30


@dataclass
class SourceFrame:
    """One frame and what is known about it.

    Attributes
    ----------
    image
        ``(height, width, 3)`` uint8 RGB.
    info
        Answer columns known for it: ``source`` and, for simulated scenes, ``scenario``,
        ``regime``, ``scene_seed`` and ``light`` (the scene's conditions).
    regions
        Object regions the source knows (simulated scenes): dicts with ``mask`` and ``object``.
    grabbed
        When the hub received it (``time.monotonic()``).
    sun
        The sun's elevation and its azimuth from the camera's heading, degrees, where known
        (a simulated scene's :meth:`~colourgym.scene.Scene.sun_position`, or the station's
        :class:`FrameSun`); ``None`` otherwise.
    time
        When it was taken, POSIX seconds (UTC): a ROS frame's stamp, else the clock when it
        was grabbed; ``None`` for a simulated scene.
    """

    image: np.ndarray
    info: dict[str, Any]
    regions: list[dict[str, Any]] = field(default_factory=list)
    grabbed: float = 0.0
    sun: tuple[float, float] | None = None
    time: float | None = None


def _check_frame(image: np.ndarray, what: str) -> np.ndarray:
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ColourGymError(f"{what}: expected an RGB image, got {image.dtype} {image.shape}")
    if max(image.shape[:2]) > MAX_SIDE:
        step = int(np.ceil(max(image.shape[:2]) / MAX_SIDE))
        image = np.ascontiguousarray(image[::step, ::step])
    return image


class Source:
    """A source of frames (see the module's description)."""

    #: Frames keep coming (``True``) or come when asked (``False``).
    live = False
    #: Seconds between frames of a live source, at most.
    period = 0.1
    #: Whether each frame comes with its sun's position (a simulated scene outdoors).
    knows_sun = False

    def describe(self) -> str:
        """What the page shows as the source."""
        raise NotImplementedError

    def grab(self) -> SourceFrame | None:
        """The next frame (``None``: none yet, for a live source)."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the camera, file or renderer."""


class SceneSource(Source):
    """Rendered scenes of a scenario under one regime: scene ``seed``, ``seed + 1``, ...

    Parameters
    ----------
    scenario, regime
        A registered scenario and one of its regimes (default: its default).
    seed
        The first scene's seed.
    width, height
        Frame size (default 480 x 360).
    """

    def __init__(
        self, scenario: str, regime: str | None = None, *, seed: int = 0, width: int = 480,
        height: int = 360,
    ) -> None:  # fmt: skip
        from colourgym.scene._lighting import REGIME_ALIASES
        from colourgym.scene._scenarios import SCENARIOS, make_scenario, scenario_regimes

        SCENARIOS.check_name(scenario)
        options: dict[str, Any] = {"width": int(width), "height": int(height)}
        if regime is not None:
            valid = scenario_regimes(scenario)
            if regime not in valid and REGIME_ALIASES.get(regime) not in valid:
                raise ColourGymError(
                    f"unknown regime {regime!r} for {scenario}; valid regimes: {', '.join(valid)}"
                )
            options["regime"] = regime
        from colourgym.bench._suites import INDOOR_SCENARIOS

        self.scenario_name = scenario
        self.knows_sun = scenario not in INDOOR_SCENARIOS
        self.scenario = make_scenario(scenario, **options)
        self.regime = regime
        self.seed = int(seed)
        self._next = self.seed
        self._renderer: Any = None

    def describe(self) -> str:  # noqa: D102
        return f"simulated {self.scenario_name} scenes, {self.regime or 'default'} light"

    def grab(self) -> SourceFrame:  # noqa: D102
        from colourgym.render._pyrender import PyrenderRenderer
        from colourgym.scene._describe import scene_to_dict
        from colourgym.utils._seeding import spawn_streams

        if self._renderer is None:
            self._renderer = PyrenderRenderer(self.scenario.width, self.scenario.height)
        seed, self._next = self._next, self._next + 1
        streams = spawn_streams(seed)
        scene = self.scenario.sample(streams.scene)
        frame = self._renderer.render(scene, streams.render)
        truth = scene_to_dict(scene)
        conditions = dict(truth.get("conditions") or {})
        regions = []
        for i, mask in enumerate(frame.named_masks):
            if int(mask.sum()) >= MIN_REGION:
                regions.append({"mask": mask, "object": i, "kind": scene.objects[i].kind})
        info = {
            "source": f"scene:{self.scenario_name}", "scenario": self.scenario_name,
            "regime": conditions.get("regime", self.regime or ""), "scene_seed": seed,
            "light": {k: v for k, v in conditions.items() if k != "regime"},
        }  # fmt: skip
        sun = scene.sun_position()
        return SourceFrame(np.ascontiguousarray(frame.image), info, regions,
                           sun=None if sun is None else (float(sun[0]), float(sun[1])))  # fmt: skip

    def close(self) -> None:  # noqa: D102
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class FolderSource(Source):
    """The images of a folder, in name order; after the last, the first again."""

    def __init__(self, folder: Path, files: list[Path] | None = None) -> None:
        self.folder = Path(folder)
        if files is None:
            files = sorted(p for p in self.folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
        if not files:
            raise ColourGymError(
                f"{self.folder} holds no image ({', '.join(IMAGE_SUFFIXES)}); give a folder of "
                "images, a video file, webcam[:N], ros:TOPIC or scene:SCENARIO"
            )
        self.files = files[:MAX_IMAGES]
        self._i = 0

    def describe(self) -> str:  # noqa: D102
        return f"{len(self.files)} images in {self.folder}"

    def grab(self) -> SourceFrame:  # noqa: D102
        cv2 = require("cv2", "opencv-python-headless")
        for _ in range(len(self.files)):
            path = self.files[self._i % len(self.files)]
            self._i += 1
            img = cv2.imread(str(path), cv2.IMREAD_COLOR)
            if img is not None:
                return SourceFrame(_check_frame(img[..., ::-1].copy(), str(path)),
                                   {"source": str(path)}, time=time.time())  # fmt: skip
        raise ColourGymError(f"no image in {self.folder} is one OpenCV can read")


class CaptureSource(Source):
    """Frames of OpenCV's ``VideoCapture``: a video file (played on a loop) or a webcam."""

    live = True

    def __init__(self, target: str | int) -> None:
        cv2 = require("cv2", "opencv-python-headless")
        self.target = target
        self._cap = cv2.VideoCapture(target)
        if not self._cap.isOpened():
            what = f"webcam {target}" if isinstance(target, int) else f"video {target}"
            raise ColourGymError(f"cannot open {what} with OpenCV")
        fps = float(self._cap.get(cv2.CAP_PROP_FPS) or 0)
        self.is_file = not isinstance(target, int)
        self.period = 1.0 / min(fps, 15.0) if fps > 0 else 0.1

    def describe(self) -> str:  # noqa: D102
        return f"webcam {self.target}" if not self.is_file else f"video {self.target}"

    def grab(self) -> SourceFrame | None:  # noqa: D102
        cv2 = require("cv2", "opencv-python-headless")
        ok, img = self._cap.read()
        if not ok and self.is_file:
            self._cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
            ok, img = self._cap.read()
        if not ok or img is None:
            return None
        name = str(self.target) if self.is_file else f"webcam:{self.target}"
        return SourceFrame(_check_frame(img[..., ::-1].copy(), name), {"source": name},
                           time=time.time())  # fmt: skip

    def close(self) -> None:  # noqa: D102
        self._cap.release()


class RosSource(Source):
    """The latest ``sensor_msgs/Image`` of a ROS 1 topic (Debian's rospy)."""

    live = True

    def __init__(self, topic: str) -> None:
        from colourgym.deploy._ros._msgs import require_ros

        rospy = require_ros("rospy")
        sensor_msgs = require_ros("sensor_msgs.msg")
        self.topic = topic
        self._latest = None
        self._seen = None
        self._lock = threading.Lock()
        if not rospy.core.is_initialized():
            rospy.init_node("colourgym_teach", anonymous=True, disable_signals=True)
        self._sub = rospy.Subscriber(topic, sensor_msgs.Image, self._on_image, queue_size=1)

    def _on_image(self, msg) -> None:
        with self._lock:
            self._latest = msg

    def describe(self) -> str:  # noqa: D102
        return f"ROS topic {self.topic}"

    def grab(self) -> SourceFrame | None:  # noqa: D102
        from colourgym.deploy._ros._images import image_to_rgb

        with self._lock:
            msg = self._latest
        if msg is None or msg is self._seen:
            return None
        self._seen = msg
        image = _check_frame(image_to_rgb(msg), f"ROS topic {self.topic}")
        stamp = getattr(msg.header, "stamp", None)
        info = {"source": f"ros:{self.topic}" + (f"@{stamp.to_sec():.3f}" if stamp else "")}
        taken = stamp.to_sec() if stamp and not stamp.is_zero() else time.time()
        return SourceFrame(image, info, time=taken)

    def close(self) -> None:  # noqa: D102
        self._sub.unregister()


#: What the station says when a ``+sun`` model meets frames whose sun it cannot know.
SUN_OPTIONS = (
    "give --sun ELEVATION,AZIMUTH (degrees, the azimuth from the camera's heading, "
    "counter-clockwise), or the place and the heading: --latitude DEG --longitude DEG "
    "--heading DEG (the camera's compass heading; --camera-yaw DEG from the bow, --time "
    "ISO-8601 for frames not taken now)"
)


def _time(value) -> float:
    """POSIX seconds from an ISO-8601 time with its zone, or from seconds."""
    import datetime as dt

    if isinstance(value, int | float) and not isinstance(value, bool):
        if not np.isfinite(value):
            raise ColourGymError(f"--time must be finite, got {value!r}")
        return float(value)
    text = str(value).strip()
    try:
        when = dt.datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        raise ColourGymError(
            f"--time must be an ISO-8601 time with its zone (2026-10-15T17:00+08:00), got {text!r}"
        ) from None
    if when.tzinfo is None or when.utcoffset() is None:
        raise ColourGymError(
            f"--time {text} has no time zone; give one (2026-10-15T17:00+08:00, or Z for UTC)"
        )
    return when.timestamp()


class FrameSun:
    """The sun's position of frames whose source does not know it, from the person's settings.

    Either ``sun`` (elevation and azimuth from the camera's heading, degrees: fixed), or
    the place and the heading: the sun at ``latitude`` and ``longitude`` (degrees north and
    east) at each frame's time (:attr:`SourceFrame.time`, or ``time`` for every frame: an
    ISO-8601 time with its zone, or POSIX seconds), seen along ``heading`` (the camera's
    compass heading, degrees clockwise from true north) plus ``camera_yaw`` (the camera's
    degrees clockwise from the bow), through :func:`~colourgym.deploy.camera_sun`, as the
    ROS node's parameters of the same names give it.
    """

    def __init__(
        self, *, sun=None, time=None, latitude=None, longitude=None, heading=None,
        camera_yaw=None,
    ) -> None:  # fmt: skip
        from colourgym.deploy._sun import _check_place, finite_degrees
        from colourgym.learners._pipeline import check_sun

        place = {"--latitude": latitude, "--longitude": longitude, "--heading": heading}
        others = {**place, "--time": time, "--camera-yaw": camera_yaw}
        self.sun: tuple[float, float] | None = None
        self.place: tuple[float, float] | None = None
        self.heading = self.camera_yaw = 0.0
        self.time = None if time is None else _time(time)
        if sun is not None:
            given = [k for k, v in others.items() if v is not None]
            if given:
                raise ColourGymError(
                    f"give the sun's position (--sun) or the place and heading to compute it "
                    f"from, not both ({', '.join(given)} given with --sun)"
                )
            if isinstance(sun, str):
                try:
                    sun = [float(v) for v in sun.split(",")]
                except ValueError:
                    sun = [np.nan]
            el, az = check_sun(sun)[0]
            az = (float(az) + 180.0) % 360.0 - 180.0  # in (-180, 180], as scenes give it
            self.sun = (float(el), 180.0 if az == -180.0 else az)
            return
        if all(v is None for v in others.values()):
            return
        missing = [k for k, v in place.items() if v is None]
        if missing:
            raise ColourGymError(
                f"the sun from the place and heading needs --latitude, --longitude and "
                f"--heading; {', '.join(missing)} missing (or give --sun ELEVATION,AZIMUTH)"
            )
        lat, lon = _check_place(latitude, longitude)
        self.place = (float(lat), float(lon))
        self.heading = finite_degrees(heading, "--heading")
        self.camera_yaw = finite_degrees(0.0 if camera_yaw is None else camera_yaw, "--camera-yaw")

    @property
    def given(self) -> bool:
        """Whether the person gave the sun, or a place and heading to compute it from."""
        return self.sun is not None or self.place is not None

    def at(self, frame: SourceFrame) -> tuple[float, float] | None:
        """The sun's position for ``frame`` (``None`` if nothing was given)."""
        from colourgym.deploy._sun import camera_sun

        if self.sun is not None or self.place is None:
            return self.sun
        when = self.time if self.time is not None else frame.time
        if when is None:
            when = time.time()
        el, az = camera_sun(when, *self.place, self.heading + self.camera_yaw)
        return float(el), float(az)

    def describe(self) -> str | None:
        """Where the sun comes from, in words (``None`` if nothing was given)."""
        if self.sun is not None:
            return f"sun {self.sun[0]:g} deg up, {self.sun[1]:g} deg from the heading (fixed)"
        if self.place is None:
            return None
        import datetime as dt

        lat, lon = self.place
        when = "each frame's time"
        if self.time is not None:
            when = dt.datetime.fromtimestamp(self.time, dt.UTC).isoformat(timespec="seconds")
        yaw = f", camera yaw {self.camera_yaw:g} deg" if self.camera_yaw else ""
        return (f"the sun at {lat:g} N {lon:g} E at {when}, heading {self.heading:g} deg"
                f"{yaw}")  # fmt: skip


def sun_refusal(spec: str, frame_sun: FrameSun | None) -> str | None:
    """Why a ``+sun`` model cannot be taught from ``spec`` and ``frame_sun`` (``None``: it can)."""
    from colourgym.bench._suites import INDOOR_SCENARIOS

    spec = str(spec)
    if spec.startswith("scene:"):
        if spec[6:] in INDOOR_SCENARIOS:
            return (f"the model sees the sun's position (+sun), and {spec} is indoors, under "
                    "lamps, with no sun; give an outdoor scenario")  # fmt: skip
        return None
    if frame_sun is not None and frame_sun.given:
        return None
    return f"the model sees the sun's position (+sun), and {spec} does not know it: {SUN_OPTIONS}"


def make_source(
    spec: str, *, regime: str | None = None, seed: int = 0, width: int = 480, height: int = 360
) -> Source:
    """A source from its spec.

    Parameters
    ----------
    spec
        ``scene:SCENARIO`` (simulated scenes; ``regime`` and ``seed`` apply), a video file, a
        folder of images, ``webcam`` or ``webcam:N`` (OpenCV camera N), or ``ros:TOPIC``.
    """
    spec = str(spec)
    if spec.startswith("scene:"):
        return SceneSource(spec[6:], regime, seed=seed, width=width, height=height)
    if spec == "webcam" or spec.startswith("webcam:"):
        index = spec[7:] or "0"
        if not index.isdigit():
            raise ColourGymError(f"webcam:N needs a camera number, got {spec!r}")
        return CaptureSource(int(index))
    if spec.startswith("ros:"):
        if not spec[4:].strip():
            raise ColourGymError("ros:TOPIC needs a topic, e.g. ros:/camera/image_raw")
        return RosSource(spec[4:])
    path = Path(spec)
    if path.is_dir():
        return FolderSource(path)
    if path.is_file():
        if path.suffix.lower() in VIDEO_SUFFIXES:
            return CaptureSource(str(path))
        if path.suffix.lower() in IMAGE_SUFFIXES:
            return FolderSource(path.parent, [path])
    raise ColourGymError(
        f"unknown source {spec!r}; valid: scene:SCENARIO, a video file "
        f"({', '.join(VIDEO_SUFFIXES)}), a folder of images, webcam[:N], ros:TOPIC"
    )


class FrameHub:
    """One thread owns the source; frames get ids; the last ones are kept for answers.

    Parameters
    ----------
    source
        The source (used from the hub's thread only).
    keep, seconds, max_bytes
        The frames an answer may refer to: the last ``keep``, and those grabbed in the last
        ``seconds`` while they fit in ``max_bytes``; besides, those pinned (:meth:`pin`).
    sun
        The sun's position of frames the source gives without one (:class:`FrameSun`).
    """

    def __init__(
        self, source: Source, *, keep: int = 24, seconds: float = 20.0,
        max_bytes: int = 256 * 2**20, sun: FrameSun | None = None,
    ) -> None:  # fmt: skip
        self.source = source
        self.sun = sun
        self.keep = keep
        self.seconds = seconds
        self.max_bytes = max_bytes
        self._frames: dict[int, SourceFrame] = {}
        # Frames a page has selected a region in, or the robot asked about: kept until
        # answered, however many frames a live source gives meanwhile (the last few only).
        self._pinned: dict[int, SourceFrame] = {}
        self.frame_id = 0
        self.error: str | None = None
        self._cond = threading.Condition()
        self._want_next = 0
        self._stop = False
        self._thread = threading.Thread(target=self._run, name="colourgym-frames", daemon=True)

    def start(self, timeout: float = 60.0) -> None:
        """Start the thread; wait for the first frame of a stepped source."""
        self._thread.start()
        if not self.source.live:
            self.next(timeout)

    def _run(self) -> None:
        try:
            while True:
                with self._cond:
                    if self._stop:
                        return
                    if not self.source.live and self._want_next == 0:
                        self._cond.wait(0.5)
                        continue
                    stepping = self._want_next > 0
                t0 = time.monotonic()
                try:
                    frame = self.source.grab()
                    if frame is not None and frame.sun is None and self.sun is not None:
                        frame.sun = self.sun.at(frame)
                except ColourGymException as exc:
                    self.error, frame = str(exc), None
                with self._cond:
                    if stepping:
                        self._want_next = 0
                    if frame is not None:
                        self.frame_id += 1
                        frame.grabbed = time.monotonic()
                        self._frames[self.frame_id] = frame
                        self._forget()
                    self._cond.notify_all()
                if self.source.live:
                    time.sleep(max(0.0, self.source.period - (time.monotonic() - t0)))
        finally:
            self.source.close()

    @property
    def knows_sun(self) -> bool:
        """Whether every frame comes with its sun's position (the source's, or :attr:`sun`'s)."""
        return self.source.knows_sun or (self.sun is not None and self.sun.given)

    def describe_sun(self) -> str | None:
        """Where the frames' sun comes from, in words; ``None`` where it is not known."""
        if self.source.knows_sun:
            return "each scene's own sun"
        return None if self.sun is None else self.sun.describe()

    def next(self, timeout: float = 60.0) -> int:
        """Ask a stepped source for its next frame and wait for it; returns its id."""
        with self._cond:
            if self.source.live:
                return self.frame_id
            before = self.frame_id
            self._want_next = 1
            self._cond.notify_all()
            self._cond.wait_for(lambda: self.frame_id != before or self._want_next == 0, timeout)
            if self.frame_id == before:
                raise ColourGymError(self.error or "the source gave no frame")
            return self.frame_id

    def _forget(self) -> None:
        # The last `keep` frames, and those of the last `seconds` (a page shows a frame a
        # moment after it was grabbed), within `max_bytes`.
        now = time.monotonic()
        total = sum(f.image.nbytes for f in self._frames.values())
        while len(self._frames) > self.keep:
            oldest = next(iter(self._frames))
            frame = self._frames[oldest]
            if now - frame.grabbed < self.seconds and total <= self.max_bytes:
                break
            total -= frame.image.nbytes
            del self._frames[oldest]

    def pin(self, frame_id: int) -> SourceFrame:
        """Keep a frame for an answer to come (at most :attr:`keep` pinned, oldest dropped)."""
        frame = self.get(frame_id)
        with self._cond:
            self._pinned.pop(int(frame_id), None)
            self._pinned[int(frame_id)] = frame
            while len(self._pinned) > self.keep:
                self._pinned.pop(next(iter(self._pinned)))
        return frame

    def get(self, frame_id: int) -> SourceFrame:
        """A recent or pinned frame by id, or one line saying it is gone."""
        with self._cond:
            frame = self._frames.get(int(frame_id)) or self._pinned.get(int(frame_id))
        if frame is None:
            raise FrameGone(
                f"frame {frame_id} is no longer kept (those of the last {self.seconds:g} s "
                "are, and those with a region selected); select the region again"
            )
        return frame

    def latest(self) -> tuple[int, SourceFrame | None]:
        """The newest frame and its id."""
        with self._cond:
            return self.frame_id, self._frames.get(self.frame_id)

    def stop(self) -> None:
        """Stop the thread and release the source."""
        with self._cond:
            self._stop = True
            self._cond.notify_all()
        if self._thread.is_alive():
            self._thread.join(10)
        elif not self._thread.ident:
            self.source.close()


class FrameGone(ColourGymRuntimeError):
    """The frame an answer refers to is no longer kept."""
