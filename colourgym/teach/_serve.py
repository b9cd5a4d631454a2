"""The teaching station served: a session, a frame source and the page, until stopped."""

from __future__ import annotations

import secrets
import socket
import sys
from pathlib import Path

from colourgym.utils._errors import ColourGymError, require


def _bind(host: str, port: int) -> socket.socket:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host.strip("[]"), port))
    except OSError as exc:
        sock.close()
        raise ColourGymError(f"cannot listen on {host}:{port} ({exc.strerror or exc})") from None
    sock.listen(64)
    return sock


def serve(
    session: str | Path,
    *,
    source: str = "scene:buoys",
    regime: str | None = None,
    seed: int = 0,
    width: int = 480,
    height: int = 360,
    model: str | Path | None = None,
    vocabulary: str | None = None,
    learner: str | None = None,
    active: str | None = None,
    host: str = "127.0.0.1",
    port: int = 8765,
    sun=None,
    time=None,
    latitude: float | None = None,
    longitude: float | None = None,
    heading: float | None = None,
    camera_yaw: float | None = None,
) -> None:
    """Serve the teaching station until Ctrl-C or SIGTERM.

    The address is bound first (a port in use is refused before anything is opened), then the
    session and the source are opened; on its way out the station stops the source and
    closes the session. Two lines on standard output say what is taught and where the page
    is; an address that is not loopback gets a token every request must carry, printed in
    the page's address.

    Parameters
    ----------
    session
        The session folder: made if absent, resumed if present (:class:`TeachSession`).
    source
        Where frames come from (:func:`make_source`): ``scene:SCENARIO``, a video file, a
        folder of images, ``webcam[:N]`` or ``ros:TOPIC``.
    regime, seed, width, height
        A simulated source's lighting regime, first scene's seed and frame size; ``seed``
        also seeds the session and the station's Active mode.
    model
        A model file to top up; without it, the session starts from no answers with
        ``vocabulary`` and ``learner`` (which a model file gives otherwise).
    active
        Start in Active mode, the robot choosing what to ask by this strategy.
    host, port
        The address to listen on (``port`` 0: any free one).
    sun, time, latitude, longitude, heading, camera_yaw
        The sun's position of a source's frames other than a simulated scene's (which knows
        its own): fixed (``sun``: elevation and azimuth from the camera's heading, degrees,
        or ``"ELEVATION,AZIMUTH"``), or from the place and the heading at each frame's time
        (:class:`~colourgym.teach._sources.FrameSun`). A model that sees the sun's position
        (``+sun``) is refused, in one line saying what to give, for frames without it.
    """
    require("fastapi", "colourgym[teach]")
    uvicorn = require("uvicorn", "colourgym[teach]")
    from colourgym.teach._guard import is_loopback
    from colourgym.teach._routes import create_app
    from colourgym.teach._session import TeachSession, srgb_to_lab
    from colourgym.teach._sources import FrameHub, FrameSun, make_source, sun_refusal
    from colourgym.teach._station import Station

    if active is not None:
        Station.check_strategy(active)
    if model is not None and (vocabulary or learner):
        raise ColourGymError("--vocabulary and --learner come from the --model file; give either")
    frame_sun = FrameSun(sun=sun, time=time, latitude=latitude, longitude=longitude,
                         heading=heading, camera_yaw=camera_yaw)  # fmt: skip
    if frame_sun.given and str(source).startswith("scene:"):
        raise ColourGymError(
            "a simulated source knows each frame's sun: leave out --sun, --latitude, "
            "--longitude, --heading, --camera-yaw and --time"
        )
    loopback = is_loopback(host)
    sock = _bind(host, port)
    try:
        if model is not None:  # before the session folder is made with the model in it
            from colourgym.deploy._model import read_header

            if read_header(model).get("features", {}).get("sun_feature"):
                refusal = sun_refusal(source, frame_sun)
                if refusal:
                    raise ColourGymError(refusal)
        teaching = TeachSession(session, model=model, vocabulary=vocabulary, learner=learner,
                                seed=seed)  # fmt: skip
    except BaseException:
        sock.close()
        raise
    hub = None
    try:
        frames = make_source(source, regime=regime, seed=seed, width=width, height=height)
        hub = FrameHub(frames, sun=frame_sun)
        hub.start()
        station = Station(teaching, hub, strategy=active, seed=seed)
        srgb_to_lab([0, 0, 0])  # colour-science loads now, not while the first page waits
        token = None if loopback else secrets.token_urlsafe(24)
        app = create_app(station, token=token, loopback=loopback)
        bound = sock.getsockname()[1]
        shown = f"[{host}]" if ":" in host else host
        url = f"http://{shown}:{bound}/" + (f"?token={token}" if token else "")
        told = hub.describe_sun()
        print(f"colourgym teach: {frames.describe()}" + (f", {told}" if told else "")
              + f"; session {session} ({len(teaching.answers)} answers)", flush=True)  # fmt: skip
        print(f"colourgym teach: open {url}", flush=True)
        if token:
            print("colourgym teach: not loopback: every request needs the token above",
                  file=sys.stderr, flush=True)  # fmt: skip
        config = uvicorn.Config(app, log_level="warning", access_log=False, ws="websockets-sansio"
                                if _has_sansio() else "auto")  # fmt: skip
        server = uvicorn.Server(config)
        server.run(sockets=[sock])
    finally:
        if hub is not None:
            hub.stop()
        teaching.close()
        sock.close()


def _has_sansio() -> bool:
    try:
        import uvicorn.protocols.websockets.websockets_sansio_impl  # noqa: F401
    except ImportError:
        return False
    return True
