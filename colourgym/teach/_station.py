"""The teaching station: the session, the frames and Active mode's question, behind the API.

:class:`Station` is what the server serves: each of the page's actions (a guess for a
region, an answer, Active mode's next question, the regions of a frame, those the model
finds) is one of its methods, on the session (:class:`~colourgym.teach.TeachSession`) and
the frames (:class:`~colourgym.teach.FrameHub`); :func:`load_answers_zip` appends the answers
of an archive to its session. A request it refuses raises
:class:`~colourgym.teach._guard.TeachError`, with the status the page is answered with.
"""

from __future__ import annotations

import csv
import io
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.teach._guard import TeachError, check_inside, unpack_archive
from colourgym.teach._session import TeachSession, sun_json
from colourgym.teach._sources import FrameHub
from colourgym.utils._errors import ColourGymError

#: Strategies that need nothing but the answers and the candidates.
ASK_STRATEGIES = ("margin", "least-confident", "entropy", "random", "qbc", "density",
                  "diversity", "eer")  # fmt: skip


def _outline(mask: np.ndarray) -> list[list[int]]:
    import cv2

    contours, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL,
                                   cv2.CHAIN_APPROX_SIMPLE)  # fmt: skip
    if not contours:
        return []
    c = max(contours, key=cv2.contourArea)
    c = cv2.approxPolyDP(c, 1.0, True)
    return [[int(p[0][0]), int(p[0][1])] for p in c[:400]]


def _point(mask: np.ndarray) -> list[int]:
    """A pixel of the region, deep inside it (where a person would click)."""
    import cv2

    dist = cv2.distanceTransform(np.pad(mask, 1).astype(np.uint8), cv2.DIST_L2, 3)[1:-1, 1:-1]
    y, x = np.unravel_index(int(np.argmax(dist)), dist.shape)
    return [int(x), int(y)]


def _bbox(mask: np.ndarray) -> list[int]:
    ys, xs = np.nonzero(mask)
    return [int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1),
            int(ys.max() - ys.min() + 1)]  # fmt: skip


class Station:
    """The session, the frames and Active mode's question, behind the API.

    Parameters
    ----------
    session
        The session (answers and model).
    hub
        The frames (started by :meth:`start`).
    strategy
        Active mode's strategy; ``None`` starts with Active mode off.
    seed
        Seed of the strategies' tie-breaks.

    A session whose model sees the sun's position (``+sun``) needs frames that come with
    their sun (:attr:`FrameHub.knows_sun`): each guess, answer and question goes by its
    frame's sun, and each answer is kept with it.
    """

    def __init__(self, session: TeachSession, hub: FrameHub, *, strategy: str | None = None,
                 seed: int = 0) -> None:  # fmt: skip
        if strategy is not None:
            self.check_strategy(strategy)
        if session.sees_sun and not hub.knows_sun:
            raise ColourGymError(self.no_sun(hub))
        self.session = session
        self.hub = hub
        self.strategy = strategy
        self.seed = seed
        self.ask: dict[str, Any] | None = None
        self.ask_version = 0
        self._found: dict[int, list[np.ndarray]] = {}
        self._lock = threading.RLock()
        self._asks = 0

    @staticmethod
    def no_sun(hub: FrameHub) -> str:
        """The line refusing a ``+sun`` model for frames without their sun."""
        from colourgym.teach._sources import SUN_OPTIONS

        return (f"the model sees the sun's position (+sun), and {hub.source.describe()} does "
                f"not know it: {SUN_OPTIONS}")  # fmt: skip

    @staticmethod
    def check_strategy(name: str) -> str:
        """A strategy Active mode can use, or one line listing them."""
        from colourgym.strategies._strategies import STRATEGIES

        STRATEGIES.check_name(name)
        if name not in ASK_STRATEGIES:
            raise ColourGymError(
                f"strategy {name!r} cannot choose among a frame's regions; valid: "
                + ", ".join(ASK_STRATEGIES)
            )
        return name

    # -- regions ------------------------------------------------------------------------------

    def regions(self, frame_id: int) -> list[dict[str, Any]]:
        """The regions known in a frame: its objects (``o<i>``) and those found (``f<i>``)."""
        frame = self.hub.get(frame_id)
        out = [{"id": f"o{r['object']}", "mask": r["mask"], "kind": r.get("kind")}
               for r in frame.regions]  # fmt: skip
        with self._lock:
            found = self._found.get(frame_id, [])
        out += [{"id": f"f{i}", "mask": m, "kind": "found"} for i, m in enumerate(found)]
        return out

    def find(self, frame_id: int) -> list[dict[str, Any]]:
        """Regions of one colour the current model finds in a frame (kept for answers)."""
        frame = self.hub.get(frame_id)
        namer = self.session.namer
        if namer is None:
            raise TeachError("train first: regions are found by the model", 409)
        found = [r.mask for r in namer.find_regions(frame.image, sun=frame.sun)][:32]
        with self._lock:
            self._found = {frame_id: found}
        return self.describe_regions(frame_id)

    def describe_regions(self, frame_id: int) -> list[dict[str, Any]]:
        """The regions of a frame as the page draws them, with the model's guess for each."""
        frame = self.hub.get(frame_id)
        out = []
        for r in self.regions(frame_id):
            rgb = frame.image[r["mask"]].mean(axis=0)
            name, conf = self.session.guess(rgb, frame.sun)
            out.append({"id": r["id"], "bbox": _bbox(r["mask"]), "outline": _outline(r["mask"]),
                        "point": _point(r["mask"]), "kind": r["kind"], "guess": name,
                        "confidence": conf})  # fmt: skip
        return out

    def region_mask(self, body: dict[str, Any]) -> tuple[int, Any, np.ndarray, str]:
        """The frame id, the frame, the mask and the region's id a request names."""
        frame_id = body.get("frame")
        if not isinstance(frame_id, int) or isinstance(frame_id, bool):
            raise TeachError("frame must be a frame id (an integer)")
        frame = self.hub.get(frame_id)
        H, W = frame.image.shape[:2]
        if "box" in body:
            box = body["box"]
            if not (
                isinstance(box, list)
                and len(box) == 4
                and all(isinstance(v, int | float) and not isinstance(v, bool) for v in box)
            ):
                raise TeachError("box must be [x, y, width, height] in pixels")
            x, y, w, h = (int(round(v)) for v in box)
            x0, y0, x1, y1 = max(0, x), max(0, y), min(W, x + w), min(H, y + h)
            if x1 - x0 < 1 or y1 - y0 < 1:
                raise TeachError(f"box {box} holds no pixel of the {W}x{H} frame")
            mask = np.zeros((H, W), bool)
            mask[y0:y1, x0:x1] = True
            return frame_id, frame, mask, "box"
        rid = body.get("region")
        for r in self.regions(frame_id):
            if r["id"] == rid:
                return frame_id, frame, r["mask"], rid
        raise TeachError(f"frame {frame_id} has no region {rid!r}; select one again", 409)

    # -- the API's actions --------------------------------------------------------------------

    def guess(self, body: dict[str, Any]) -> dict[str, Any]:
        """The robot's name for a region before any answer (its frame is kept for the answer)."""
        frame_id, frame, mask, _ = self.region_mask(body)
        self.hub.pin(frame_id)
        rgb = frame.image[mask].mean(axis=0)
        name, conf = self.session.guess(rgb, frame.sun)
        return {"guess": name, "confidence": conf, "rgb": [round(float(v), 2) for v in rgb],
                "sun": sun_json(frame.sun)}  # fmt: skip

    def add(self, body: dict[str, Any]) -> dict[str, Any]:
        """Record an answer (synced to disk before this returns)."""
        frame_id, frame, mask, rid = self.region_mask(body)
        name = body.get("name")
        if not isinstance(name, str):
            raise TeachError("name must be text")
        try:
            self.session.check_name(name)
        except ColourGymError as exc:
            raise TeachError(str(exc), 422, self.session.suggestions(name)) from None
        seconds = body.get("seconds")
        if seconds is not None and (
            not isinstance(seconds, int | float) or isinstance(seconds, bool)
        ):
            raise TeachError("seconds must be a number")
        info = dict(frame.info)
        with self._lock:
            ask = self.ask
            asked = ask is not None and ask["frame"] == frame_id and ask["region"] == rid
            if asked and ask is not None:
                seconds = time.monotonic() - ask["since"]
                info.update(asked=True, strategy=ask["strategy"])
            else:
                info["asked"] = False
            answer = self.session.add(frame.image, mask, name, seconds=seconds, info=info,
                                      sun=frame.sun)  # fmt: skip
            if asked:
                self.ask = None
                self.ask_version += 1
        return {"answer": answer.to_json(), "asked": asked}

    def ask_next(self, strategy: str | None = None) -> dict[str, Any] | None:
        """Active mode: the region of the newest frame the robot is least sure of."""
        from colourgym.learners._registry import make_learner
        from colourgym.strategies._strategies import make_strategy

        name = self.check_strategy(strategy or self.strategy or "margin")
        frame_id, frame = self.hub.latest()
        if frame is None:
            raise TeachError("no frame yet", 409)
        self.hub.pin(frame_id)
        regions = self.regions(frame_id)
        if not regions and self.session.namer is not None:
            self.find(frame_id)
            regions = self.regions(frame_id)
        if not regions:
            raise TeachError(
                "no region to ask about in this frame (draw one, or Train so the model finds "
                "regions)", 409,
            )  # fmt: skip
        cand = np.array([frame.image[r["mask"]].mean(axis=0) for r in regions])
        model = self.session.model()
        if model is not None:
            if model.pipeline.sun_feature:  # the candidates under their frame's sun
                if frame.sun is None:
                    raise TeachError("this frame has no sun's position for the model", 409)
                cand = np.hstack([cand, np.tile(frame.sun, (len(cand), 1))])
            X = np.vstack([model.X, cand])
            space = model.pipeline.input_transformer()  # as the model's learner sees them
            if space is not None:
                X = space.fit_transform(X)
            y = np.array([*model.labels, *([None] * len(cand))], dtype=object)
            learner = make_learner(model.learner, **dict(model.params))
        else:
            X, y, learner = cand, np.array([None] * len(cand), dtype=object), None
        with self._lock:
            self._asks += 1
            rng = np.random.default_rng([self.seed, self._asks])
        picked, util = make_strategy(name, random_state=rng).query(
            X, y, learner if learner is not None else make_learner("paper-knn"),
            candidates=np.arange(len(X) - len(cand), len(X)), return_utilities=True,
        )  # fmt: skip
        i = int(picked[0]) - (len(X) - len(cand))
        r = regions[i]
        with self._lock:
            self.strategy = name
            self.ask = {
                "frame": frame_id, "region": r["id"], "bbox": _bbox(r["mask"]),
                "outline": _outline(r["mask"]), "strategy": name, "since": time.monotonic(),
                "utility": float(util[picked[0]]) if np.isfinite(util[picked[0]]) else None,
            }  # fmt: skip
            self.ask_version += 1
            return self.public_ask()

    def stop_asking(self) -> None:
        """Active mode off: no question stands."""
        with self._lock:
            if self.ask is not None:
                self.ask = None
                self.ask_version += 1
            self.strategy = None

    def public_ask(self) -> dict[str, Any] | None:
        """Active mode's question as the page shows it."""
        with self._lock:
            if self.ask is None:
                return None
            return {k: v for k, v in self.ask.items() if k != "since"}

    def state(self) -> dict[str, Any]:
        """The session's state, the source, Active mode and its question."""
        out = self.session.state()
        out.update(source=self.hub.source.describe(), live=self.hub.source.live,
                   sun=self.hub.describe_sun(),
                   ask=self.public_ask(), strategy=self.strategy,
                   strategies=list(ASK_STRATEGIES), frame=self.hub.frame_id,
                   version=self.version())  # fmt: skip
        return out

    def replace_base(self, path: Path) -> None:
        """Top up the model file at ``path`` from now on (:meth:`TeachSession.replace_base`).

        A model that sees the sun's position is refused where the frames do not come with it.
        """
        from colourgym.deploy._model import read_header

        try:
            sees_sun = bool(read_header(path).get("features", {}).get("sun_feature"))
        except ColourGymError:
            sees_sun = False  # replace_base says what is wrong with the file
        if sees_sun and not self.hub.knows_sun:
            raise ColourGymError(self.no_sun(self.hub))
        self.session.replace_base(path)

    def version(self) -> int:
        """Changes whenever anything a page shows changes (answers, model, question)."""
        return self.session.version * 100_003 + self.ask_version


def _row_sun(row: dict[str, Any], lineno: int) -> tuple[float, float] | None:
    """An archive row's sun (``sun_elevation``, ``sun_azimuth``), checked; ``None`` if blank."""
    from colourgym.deploy._data import read_sun

    try:
        el, az = read_sun(row.get("sun_elevation"), row.get("sun_azimuth"),
                          f"labels.csv line {lineno}")  # fmt: skip
    except ColourGymError as exc:
        raise TeachError(str(exc), 422) from None
    return None if np.isnan(el) else (el, az)


def load_answers_zip(station: Station, path: Path) -> int:
    """Append the answers of an archive (``labels.csv`` with images and masks, as saved).

    The archive is checked before any answer is added: a ZIP of at most
    :data:`~colourgym.teach._guard.MAX_MEMBERS` members, plain relative names, the whole
    under :data:`~colourgym.teach._guard.MAX_UPLOAD` unpacked
    (:func:`~colourgym.teach._guard.unpack_archive`), a ``labels.csv`` that
    :func:`~colourgym.deploy.read_samples` reads, of files inside the archive, and names of
    the session's vocabulary. Returns how many answers were added.
    """
    from colourgym.deploy._data import _read_image, _read_mask, read_samples

    with tempfile.TemporaryDirectory(prefix="colourgym-answers-") as tmp:
        root = Path(tmp)
        unpack_archive(path, root)
        if not (root / "labels.csv").is_file():
            raise TeachError("the archive has no labels.csv at its top")
        try:
            rows = list(csv.DictReader(io.StringIO((root / "labels.csv").read_text("utf-8"))))
        except (UnicodeDecodeError, csv.Error) as exc:
            raise TeachError(f"the archive's labels.csv is not UTF-8 CSV ({exc})") from None
        check_inside(root, rows)
        session = station.session
        suns = []
        # Each row's name and sun first, by its line (what the person must mend), then the
        # dataset format, checked whole, before anything is added.
        for lineno, row in enumerate(rows, 2):
            try:
                session.check_name(row["label"])
            except ColourGymError as exc:
                raise TeachError(f"labels.csv line {lineno}: {exc}", 422) from None
            suns.append(_row_sun(row, lineno))
            if suns[-1] is None and session.sees_sun:
                raise TeachError(
                    f"labels.csv line {lineno}: no sun_elevation and sun_azimuth, and the "
                    "session's model sees the sun's position", 422,
                )  # fmt: skip
        read_samples(root)
        n = 0
        for row, sun in zip(rows, suns, strict=True):
            image = _read_image(root / row["image"])
            mask = _read_mask(root / row["mask"], image.shape[:2]) if row.get("mask") else None
            if mask is None:
                raise TeachError("each answer of an archive needs its mask")
            info = {k: row.get(k) or None for k in ("scenario", "regime", "scene_seed", "light",
                                                    "strategy")}  # fmt: skip
            info["source"] = f"upload:{row.get('source') or ''}"
            info = {k: v for k, v in info.items() if v is not None}
            seconds = row.get("seconds")
            session.add(image, mask, row["label"], info=info, sun=sun,
                        seconds=float(seconds) if seconds else None)  # fmt: skip
            n += 1
        return n
