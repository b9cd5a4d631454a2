"""``colourgym teach``: the teaching station's command."""

from __future__ import annotations

import argparse
import secrets
import socket
import sys
from pathlib import Path

from colourgym.utils._errors import ColourGymError, require


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a port number, got {text!r}") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"expected a port within 0-65535, got {value}")
    return value


def _size(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 16 <= value <= 2048:
        raise argparse.ArgumentTypeError(f"expected an integer within 16-2048, got {value}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 0 <= value <= 2**32 - 1:
        raise argparse.ArgumentTypeError(f"expected a seed within 0-{2**32 - 1}, got {value}")
    return value


def add_teach_parser(sub) -> None:
    """Add ``teach`` to ``colourgym``'s subparsers."""
    p = sub.add_parser(
        "teach", help="the teaching station: a person teaches the robot in a browser",
        description="Serve a page where a person shows the robot a colour, names it, and "
        "trains it (Add, Train, Undo, Active mode). Every answer is kept in --session DIR in "
        "the image-folder dataset format. Listens on 127.0.0.1 unless --host is given; on any "
        "other address a token printed at start is required.",
    )  # fmt: skip
    p.add_argument("--source", default="scene:buoys",
                   help="scene:SCENARIO (simulated, default scene:buoys), a video file, a folder "
                   "of images, webcam[:N] or ros:TOPIC")  # fmt: skip
    p.add_argument("--regime", help="lighting regime of a simulated source")
    p.add_argument("--seed", type=_seed, default=0, help="first scene's seed (default 0)")
    p.add_argument("--width", type=_size, default=480, help="simulated frame width (480)")
    p.add_argument("--height", type=_size, default=360, help="simulated frame height (360)")
    p.add_argument("--session", type=Path, required=True,
                   help="session folder: made if absent, resumed if present")  # fmt: skip
    p.add_argument("--model", type=Path, help="a model file to top up (default: teach from none)")
    p.add_argument("--vocabulary", help="names, without --model (default paper9)")
    p.add_argument("--learner", help="learner, without --model (default paper-knn)")
    p.add_argument(
        "--active",
        metavar="STRATEGY",
        help="start in Active mode: the robot asks, choosing by STRATEGY (e.g. margin)",
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--port", type=_port, default=8765, help="port (default 8765; 0: any free)")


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


def run_teach(args) -> int:
    """Run the station until Ctrl-C or SIGTERM."""
    require("fastapi", "colourgym[teach]")
    uvicorn = require("uvicorn", "colourgym[teach]")
    from colourgym.teach._server import Station, create_app, is_loopback
    from colourgym.teach._session import TeachSession, srgb_to_lab
    from colourgym.teach._sources import FrameHub, make_source

    if args.active is not None:
        Station.check_strategy(args.active)
    if args.model is not None and (args.vocabulary or args.learner):
        raise ColourGymError("--vocabulary and --learner come from the --model file; give either")
    loopback = is_loopback(args.host)
    sock = _bind(args.host, args.port)
    session = TeachSession(args.session, model=args.model, vocabulary=args.vocabulary,
                           learner=args.learner, seed=args.seed)  # fmt: skip
    hub = None
    try:
        source = make_source(args.source, regime=args.regime, seed=args.seed,
                             width=args.width, height=args.height)  # fmt: skip
        hub = FrameHub(source)
        hub.start()
        station = Station(session, hub, strategy=args.active, seed=args.seed)
        srgb_to_lab([0, 0, 0])  # colour-science loads now, not while the first page waits
        token = None if loopback else secrets.token_urlsafe(24)
        app = create_app(station, token=token, loopback=loopback)
        port = sock.getsockname()[1]
        shown = f"[{args.host}]" if ":" in args.host else args.host
        url = f"http://{shown}:{port}/" + (f"?token={token}" if token else "")
        print(f"colourgym teach: {source.describe()}; session {args.session} "
              f"({len(session.answers)} answers)", flush=True)  # fmt: skip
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
        session.close()
        sock.close()
    return 0


def _has_sansio() -> bool:
    try:
        import uvicorn.protocols.websockets.websockets_sansio_impl  # noqa: F401
    except ImportError:
        return False
    return True


COMMANDS = {"teach": run_teach}
