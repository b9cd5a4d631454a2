"""The teaching station's web server: a plain HTML and JS page, frames over a WebSocket.

The page (``static/``) draws the live view on a canvas, lets the person draw a region or pick
one (a simulated scene's objects, or the regions the model finds), shows the robot's guess,
and posts answers, Train, Undo and Active mode's questions to the JSON API here. Every open
page holds a WebSocket that sends each new frame (a JSON header, then the JPEG) and the
session's state whenever it changes, so a second tab sees the first one's answers.

:func:`create_app` holds the routes: each parses its request, calls the
:class:`~colourgym.teach._station.Station` and encodes its answer (JSON, a JPEG, a file). The
app is served behind :class:`~colourgym.teach._guard.Guard`, which checks every request
first (the token, the host, the origin), and reads bodies and uploads within the guard's
caps.
"""

# Annotations are not postponed here: FastAPI reads the handlers' (``Request``,
# ``WebSocket``, imported inside create_app) at run time, as objects.

import asyncio
import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from colourgym.teach._guard import COOKIE, Guard, TeachError, json_body, receive_upload
from colourgym.teach._session import TeachSession, sun_json
from colourgym.teach._sources import FrameGone
from colourgym.teach._station import Station, load_answers_zip
from colourgym.utils._errors import ColourGymError, ColourGymException, require

STATIC = Path(__file__).with_name("static")


def _error(exc: ColourGymException):
    """The JSON answer to a refused request: its message, suggestions and status."""
    from starlette.responses import JSONResponse

    status = getattr(exc, "status", 409 if isinstance(exc, FrameGone) else 400)
    body: dict[str, Any] = {"error": str(exc)}
    suggestions = getattr(exc, "suggestions", None)
    if suggestions:
        body["suggestions"] = suggestions
    return JSONResponse(body, status_code=status)


def create_app(station: Station, *, token: str | None = None, loopback: bool = True):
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
        return {"frame": frame_id, "width": w, "height": h, "info": _public_info(frame),
                "regions": await run(station.describe_regions, frame_id)}  # fmt: skip

    @app.get("/api/frame/{frame_id}.jpg")
    async def frame_jpg(frame_id: int):
        return Response(await run(_jpeg, station.hub.get(frame_id).image), media_type="image/jpeg")

    @app.post("/api/next")
    async def next_frame(request: Request):
        await json_body(request)
        fid = await run(station.hub.next)
        return {"frame": fid}

    @app.post("/api/guess")
    async def guess(request: Request):
        return await run(station.guess, await json_body(request))

    @app.post("/api/find")
    async def find(request: Request):
        data = await json_body(request)
        return {"frame": data.get("frame"), "regions": await run(station.find, data.get("frame"))}

    @app.post("/api/answers")
    async def add(request: Request):
        return await run(station.add, await json_body(request))

    @app.post("/api/undo")
    async def undo(request: Request):
        data = await json_body(request)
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
        await json_body(request)
        return {"trained": (await run(station.session.train)).to_json()}

    @app.post("/api/ask")
    async def ask(request: Request):
        data = await json_body(request)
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
        path = await receive_upload(request)
        try:
            await run(station.replace_base, path)
        finally:
            path.unlink(missing_ok=True)
        return await run(station.state)

    @app.post("/api/session/answers")
    async def load_answers(request: Request):
        path = await receive_upload(request)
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
                        "regions": regions, "info": _public_info(frame),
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


def _public_info(frame) -> dict[str, Any]:
    """What the page is told of a frame: its source, scenario, regime, scene seed and sun."""
    out = {k: v for k, v in frame.info.items()
           if k in ("source", "scenario", "regime", "scene_seed")}  # fmt: skip
    if frame.sun is not None:  # elevation, azimuth from the camera's heading
        out["sun"] = sun_json(frame.sun)
    return out


def _jpeg(image: np.ndarray) -> bytes:
    """An RGB frame as JPEG bytes (quality 90)."""
    import cv2

    ok, buf = cv2.imencode(".jpg", np.ascontiguousarray(image[..., ::-1]),
                           [cv2.IMWRITE_JPEG_QUALITY, 90])  # fmt: skip
    if not ok:  # pragma: no cover
        raise ColourGymError("cannot encode a JPEG")
    return buf.tobytes()


def _zip_answers(session: TeachSession) -> bytes:
    """The session's answers as a ZIP archive: ``labels.csv``, each image and mask."""
    import io

    out = io.BytesIO()
    with session._lock, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(session.labels_csv, "labels.csv")
        for a in session.answers:
            for key in ("image", "mask"):
                z.write(session.folder / "answers" / a.row[key], a.row[key])
    return out.getvalue()
