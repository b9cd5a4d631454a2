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
    """
    require("fastapi", "colourgym[teach]")
    uvicorn = require("uvicorn", "colourgym[teach]")
    from colourgym.teach._guard import is_loopback
    from colourgym.teach._routes import create_app
    from colourgym.teach._session import TeachSession, srgb_to_lab
    from colourgym.teach._sources import FrameHub, make_source
    from colourgym.teach._station import Station

    if active is not None:
        Station.check_strategy(active)
    if model is not None and (vocabulary or learner):
        raise ColourGymError("--vocabulary and --learner come from the --model file; give either")
    loopback = is_loopback(host)
    sock = _bind(host, port)
    teaching = TeachSession(session, model=model, vocabulary=vocabulary, learner=learner,
                            seed=seed)  # fmt: skip
    hub = None
    try:
        frames = make_source(source, regime=regime, seed=seed, width=width, height=height)
        hub = FrameHub(frames)
        hub.start()
        station = Station(teaching, hub, strategy=active, seed=seed)
        srgb_to_lab([0, 0, 0])  # colour-science loads now, not while the first page waits
        token = None if loopback else secrets.token_urlsafe(24)
        app = create_app(station, token=token, loopback=loopback)
        bound = sock.getsockname()[1]
        shown = f"[{host}]" if ":" in host else host
        url = f"http://{shown}:{bound}/" + (f"?token={token}" if token else "")
        print(f"colourgym teach: {frames.describe()}; session {session} "
              f"({len(teaching.answers)} answers)", flush=True)  # fmt: skip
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
