"""The teaching station's web server: a plain HTML and JS page, frames over a WebSocket.

The page (``static/``) draws the live view on a canvas, lets the person draw a region or pick
one (a simulated scene's objects, or the regions the model finds), shows the robot's guess,
and posts answers, Train, Undo and Active mode's questions to the JSON API here. Every open
page holds a WebSocket that sends each new frame (a JSON header, then the JPEG) and the
session's state whenever it changes, so a second tab sees the first one's answers.

Security: the server listens on 127.0.0.1 unless told otherwise. On any other address it
requires a token (printed at start, as Jupyter does) on every request: ``?token=`` (which
sets a cookie), the cookie, ``Authorization: Bearer``; a request without it is refused with
403. On loopback, requests must name a loopback host (a page of another site cannot reach it
by DNS rebinding), and every POST must come from the page's own origin with a JSON (or, for
uploads, binary) body.
"""

import asyncio
import ipaddress
import json
import secrets
import tempfile
import threading
import time
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.teach._session import TeachSession
from colourgym.teach._sources import FrameGone, FrameHub
from colourgym.utils._errors import ColourGymError, ColourGymException, require

STATIC = Path(__file__).with_name("static")
#: The largest upload (model file or answers archive) and the most members of an archive.
MAX_UPLOAD = 64 * 2**20
MAX_MEMBERS = 20_000
#: The cookie that carries the token after a first ``?token=`` visit.
COOKIE = "colourgym_teach_token"
#: Strategies that need nothing but the answers and the candidates.
ASK_STRATEGIES = ("margin", "least-confident", "entropy", "random", "qbc", "density",
                  "diversity", "eer")  # fmt: skip


def is_loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address (``localhost`` included)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


class TeachError(ColourGymError):
    """A refused request: its HTTP status and, for names, suggestions."""

    def __init__(self, message: str, status: int = 400, suggestions=None) -> None:
        super().__init__(message)
        self.status = status
        self.suggestions = list(suggestions or [])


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
    """

    def __init__(self, session: TeachSession, hub: FrameHub, *, strategy: str | None = None,
                 seed: int = 0) -> None:  # fmt: skip
        if strategy is not None:
            self.check_strategy(strategy)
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
        found = [r.mask for r in namer.find_regions(frame.image)][:32]
        with self._lock:
            self._found = {frame_id: found}
        return self.describe_regions(frame_id)

    def describe_regions(self, frame_id: int) -> list[dict[str, Any]]:
        """The regions of a frame as the page draws them, with the model's guess for each."""
        frame = self.hub.get(frame_id)
        out = []
        for r in self.regions(frame_id):
            rgb = frame.image[r["mask"]].mean(axis=0)
            name, conf = self.session.guess(rgb)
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
        name, conf = self.session.guess(rgb)
        return {"guess": name, "confidence": conf, "rgb": [round(float(v), 2) for v in rgb]}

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
            if asked:
                seconds = time.monotonic() - ask["since"]
                info.update(asked=True, strategy=ask["strategy"])
            else:
                info["asked"] = False
            answer = self.session.add(frame.image, mask, name, seconds=seconds, info=info)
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
            X = np.vstack([model.X, cand])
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
                   ask=self.public_ask(), strategy=self.strategy,
                   strategies=list(ASK_STRATEGIES), frame=self.hub.frame_id,
                   version=self.version())  # fmt: skip
        return out

    def version(self) -> int:
        """Changes whenever anything a page shows changes (answers, model, question)."""
        return self.session.version * 100_003 + self.ask_version


def _error(exc: ColourGymError):
    from starlette.responses import JSONResponse

    status = getattr(exc, "status", 409 if isinstance(exc, FrameGone) else 400)
    body = {"error": str(exc)}
    if getattr(exc, "suggestions", None):
        body["suggestions"] = exc.suggestions
    return JSONResponse(body, status_code=status)


class Guard:
    """ASGI middleware: the token off loopback, loopback hosts on loopback, same-origin POSTs."""

    def __init__(self, app, *, token: str | None, loopback: bool) -> None:
        self.app = app
        self.token = token
        self.loopback = loopback

    async def __call__(self, scope, receive, send) -> None:
        if scope["type"] not in ("http", "websocket"):
            return await self.app(scope, receive, send)
        from starlette.requests import HTTPConnection

        conn = HTTPConnection(scope)
        why = self.refuse(conn, scope)
        if why is None:
            return await self.app(scope, receive, send)
        if scope["type"] == "websocket":
            # Refused before the handshake: the client sees 403.
            await receive()
            await send({"type": "websocket.close", "code": 1008})
            return
        from starlette.responses import PlainTextResponse

        await PlainTextResponse(why + "\n", status_code=403)(scope, receive, send)

    def refuse(self, conn, scope) -> str | None:
        """Why a request is refused, or ``None``."""
        host = (conn.headers.get("host") or "").rsplit(":", 1)[0]
        if self.loopback and not is_loopback(host):
            return f"refused: host {host!r} is not this loopback server"
        if self.token is not None:
            given = (
                conn.query_params.get("token")
                or conn.cookies.get(COOKIE)
                or conn.headers.get("authorization", "").removeprefix("Bearer ").strip()
            )
            if not given or not secrets.compare_digest(given, self.token):
                return "refused: this server needs its token (printed when it started): ?token=..."
        if scope["type"] == "http" and scope["method"] not in ("GET", "HEAD"):
            origin = conn.headers.get("origin")
            if origin is not None and origin.split("://", 1)[-1] != conn.headers.get("host"):
                return f"refused: a request from another site ({origin})"
            kind = conn.headers.get("content-type", "").split(";")[0].strip()
            if kind not in ("application/json", "application/octet-stream"):
                return "refused: POST a JSON body (application/json) or a file"
        return None


def create_app(station: "Station", *, token: str | None = None, loopback: bool = True):
    """The ASGI app of the teaching station."""
    require("fastapi", "colourgym[teach]")
    from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
    from fastapi.responses import FileResponse, JSONResponse, Response
    from fastapi.staticfiles import StaticFiles

    app = FastAPI(title="colourgym teach", docs_url=None, redoc_url=None, openapi_url=None)
    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.exception_handler(ColourGymException)
    async def on_error(request, exc):  # noqa: ANN001
        return _error(exc)

    async def body(request: Request) -> dict[str, Any]:
        raw = await request.body()
        if len(raw) > 2**20:
            raise TeachError("the request is too large", 413)
        try:
            data = json.loads(raw or b"{}")
        except (UnicodeDecodeError, json.JSONDecodeError):
            raise TeachError("the request body is not JSON") from None
        if not isinstance(data, dict):
            raise TeachError("the request body must be a JSON object")
        return data

    async def upload(request: Request) -> Path:
        size = 0
        tmp = tempfile.NamedTemporaryFile(prefix="colourgym-upload-", delete=False)  # noqa: SIM115
        try:
            async for chunk in request.stream():
                size += len(chunk)
                if size > MAX_UPLOAD:
                    raise TeachError(f"the upload is over {MAX_UPLOAD // 2**20} MiB", 413)
                tmp.write(chunk)
        except BaseException:
            tmp.close()
            Path(tmp.name).unlink(missing_ok=True)
            raise
        tmp.close()
        if size == 0:
            Path(tmp.name).unlink(missing_ok=True)
            raise TeachError("the upload is empty")
        return Path(tmp.name)

    def run(fn, *args):
        return asyncio.get_running_loop().run_in_executor(None, fn, *args)

    @app.get("/")
    async def index(request: Request):
        resp = FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-store"})
        given = request.query_params.get("token")
        if token is not None and given:
            resp.set_cookie(COOKIE, given, httponly=True, samesite="strict")
        return resp

    @app.get("/api/state")
    async def state():
        return await run(station.state)

    @app.get("/api/regions/{frame_id}")
    async def regions(frame_id: int):
        frame = station.hub.get(frame_id)
        h, w = frame.image.shape[:2]
        return {"frame": frame_id, "width": w, "height": h, "info": _public_info(frame.info),
                "regions": await run(station.describe_regions, frame_id)}  # fmt: skip

    @app.get("/api/frame/{frame_id}.jpg")
    async def frame_jpg(frame_id: int):
        return Response(await run(_jpeg, station.hub.get(frame_id).image), media_type="image/jpeg")

    @app.post("/api/next")
    async def next_frame(request: Request):
        await body(request)
        fid = await run(station.hub.next)
        return {"frame": fid}

    @app.post("/api/guess")
    async def guess(request: Request):
        return await run(station.guess, await body(request))

    @app.post("/api/find")
    async def find(request: Request):
        data = await body(request)
        return {"frame": data.get("frame"), "regions": await run(station.find, data.get("frame"))}

    @app.post("/api/answers")
    async def add(request: Request):
        return await run(station.add, await body(request))

    @app.post("/api/undo")
    async def undo(request: Request):
        data = await body(request)
        last = data.get("last")
        if last is not None and (not isinstance(last, int) or isinstance(last, bool)):
            raise TeachError("last must be the id of the answer to undo")
        try:
            gone = await run(station.session.undo, last)
        except ColourGymError as exc:
            raise TeachError(str(exc), 409) from None
        return {"undone": gone.to_json()}

    @app.post("/api/train")
    async def train(request: Request):
        await body(request)
        return {"trained": (await run(station.session.train)).to_json()}

    @app.post("/api/ask")
    async def ask(request: Request):
        data = await body(request)
        if data.get("stop") is True:
            station.stop_asking()
            return {"ask": None}
        strategy = data.get("strategy")
        if strategy is not None and not isinstance(strategy, str):
            raise TeachError("strategy must be a name")
        return {"ask": await run(station.ask_next, strategy)}

    @app.get("/api/session/model")
    async def model_file():
        path = station.session.folder / "model.cgm"
        if not path.is_file():
            raise TeachError("no model yet: Train first", 404)
        return FileResponse(path, media_type="application/octet-stream", filename="model.cgm")

    @app.get("/api/session/answers.zip")
    async def answers_zip():
        data = await run(_zip_answers, station.session)
        return Response(data, media_type="application/zip", headers={
            "Content-Disposition": 'attachment; filename="answers.zip"'})  # fmt: skip

    @app.post("/api/session/model")
    async def load_model_file(request: Request):
        path = await upload(request)
        try:
            await run(station.session.replace_base, path)
        finally:
            path.unlink(missing_ok=True)
        return await run(station.state)

    @app.post("/api/session/answers")
    async def load_answers(request: Request):
        path = await upload(request)
        try:
            n = await run(load_answers_zip, station, path)
        finally:
            path.unlink(missing_ok=True)
        return {"added": n}

    @app.websocket("/ws")
    async def ws(websocket: WebSocket):
        await websocket.accept()
        sent_frame, sent_version = -1, -1
        try:
            while True:
                fid, frame = station.hub.latest()
                if frame is not None and fid != sent_frame:
                    sent_frame = fid
                    regions = await run(station.describe_regions, fid)
                    data = await run(_jpeg, frame.image)
                    h, w = frame.image.shape[:2]
                    await websocket.send_text(json.dumps({
                        "type": "frame", "frame": fid, "width": w, "height": h,
                        "regions": regions, "info": _public_info(frame.info),
                    }))  # fmt: skip
                    await websocket.send_bytes(data)
                    sent_version = -1  # guesses may be new: the page refreshes the state too
                version = station.version()
                if version != sent_version:
                    sent_version = version
                    await websocket.send_text(
                        json.dumps({"type": "state", **(await run(station.state))})
                    )
                await asyncio.sleep(0.05)
        except (WebSocketDisconnect, RuntimeError):
            return

    @app.get("/favicon.ico")
    async def favicon():
        return JSONResponse({}, status_code=404)

    return Guard(app, token=token, loopback=loopback)


def _public_info(info: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in info.items() if k in ("source", "scenario", "regime", "scene_seed")}


def _jpeg(image: np.ndarray) -> bytes:
    import cv2

    ok, buf = cv2.imencode(".jpg", np.ascontiguousarray(image[..., ::-1]),
                           [cv2.IMWRITE_JPEG_QUALITY, 90])  # fmt: skip
    if not ok:  # pragma: no cover
        raise ColourGymError("cannot encode a JPEG")
    return buf.tobytes()


def _zip_answers(session: TeachSession) -> bytes:
    import io

    out = io.BytesIO()
    with session._lock, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(session.labels_csv, "labels.csv")
        for a in session.answers:
            for key in ("image", "mask"):
                z.write(session.folder / "answers" / a.row[key], a.row[key])
    return out.getvalue()


def load_answers_zip(station: Station, path: Path) -> int:
    """Append the answers of an archive (``labels.csv`` with images and masks, as saved).

    The archive is checked before any answer is added: a ZIP of at most
    :data:`MAX_MEMBERS` members, plain relative names, the whole under :data:`MAX_UPLOAD`
    unpacked, a ``labels.csv`` that :func:`~colourgym.deploy.read_samples` reads and names
    of the session's vocabulary. Returns how many answers were added.
    """
    import csv
    import io

    from colourgym.deploy._data import _read_image, _read_mask, read_samples

    if not zipfile.is_zipfile(path):
        raise TeachError("the answers upload is not a ZIP archive (save one with Save answers)")
    with tempfile.TemporaryDirectory(prefix="colourgym-answers-") as tmp:
        root = Path(tmp)
        try:
            with zipfile.ZipFile(path) as z:
                infos = z.infolist()
                if len(infos) > MAX_MEMBERS:
                    raise TeachError(f"the archive holds over {MAX_MEMBERS} files")
                if sum(i.file_size for i in infos) > MAX_UPLOAD:
                    raise TeachError(f"the archive unpacks to over {MAX_UPLOAD // 2**20} MiB")
                for info in infos:
                    name = info.filename
                    parts = Path(name).parts
                    if (
                        name.startswith(("/", "\\"))
                        or ".." in parts
                        or ":" in name
                        or "\\" in name
                        or not parts
                    ):
                        raise TeachError(f"the archive holds a file named {name!r}; only plain "
                                         "relative names are read")  # fmt: skip
                    if not info.is_dir():
                        z.extract(info, root)
        except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
            raise TeachError(f"the answers archive is damaged ({exc})") from None
        if not (root / "labels.csv").is_file():
            raise TeachError("the archive has no labels.csv at its top")
        try:
            rows = list(csv.DictReader(io.StringIO((root / "labels.csv").read_text("utf-8"))))
        except (UnicodeDecodeError, csv.Error) as exc:
            raise TeachError(f"the archive's labels.csv is not UTF-8 CSV ({exc})") from None
        inside = root.resolve()
        for lineno, row in enumerate(rows, 2):
            for key in ("image", "mask"):
                name = row.get(key) or ""
                target = (root / name).resolve()
                if not name or inside not in target.parents:
                    raise TeachError(f"labels.csv line {lineno}: {key} {name!r} is not a file "
                                     "of the archive")  # fmt: skip
        read_samples(root)  # the dataset format, checked whole before anything is added
        session = station.session
        for lineno, row in enumerate(rows, 2):
            try:
                session.check_name(row["label"])
            except ColourGymError as exc:
                raise TeachError(f"labels.csv line {lineno}: {exc}", 422) from None
        n = 0
        for row in rows:
            image = _read_image(root / row["image"])
            mask = _read_mask(root / row["mask"], image.shape[:2]) if row.get("mask") else None
            if mask is None:
                raise TeachError("each answer of an archive needs its mask")
            info = {k: row.get(k) or None for k in ("scenario", "regime", "scene_seed", "light",
                                                    "strategy")}  # fmt: skip
            info["source"] = f"upload:{row.get('source') or ''}"
            info = {k: v for k, v in info.items() if v is not None}
            seconds = row.get("seconds")
            session.add(image, mask, row["label"], info=info,
                        seconds=float(seconds) if seconds else None)  # fmt: skip
            n += 1
        return n
