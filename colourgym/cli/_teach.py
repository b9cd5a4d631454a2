"""``colourgym teach``: the teaching station, a person teaching the robot in a browser."""

from __future__ import annotations

import argparse
from pathlib import Path

from colourgym.cli import _types as types
from colourgym.cli._command import Command


def add(parser: argparse.ArgumentParser) -> None:
    """The source, the session and model, the Active mode and the address."""
    parser.add_argument("--source", default="scene:buoys",
                        help="scene:SCENARIO (simulated, default scene:buoys), a video file, a "
                        "folder of images, webcam[:N] or ros:TOPIC")  # fmt: skip
    parser.add_argument("--regime", help="lighting regime of a simulated source")
    parser.add_argument("--seed", type=types.seed(types.MAX_SEED_32), default=0,
                        help="first scene's seed (default 0)")  # fmt: skip
    parser.add_argument("--width", type=types.integer(16, 2048), default=480,
                        help="simulated frame width (480)")  # fmt: skip
    parser.add_argument("--height", type=types.integer(16, 2048), default=360,
                        help="simulated frame height (360)")  # fmt: skip
    parser.add_argument("--session", type=Path, required=True,
                        help="session folder: made if absent, resumed if present")  # fmt: skip
    parser.add_argument("--model", type=Path,
                        help="a model file to top up (default: teach from none)")  # fmt: skip
    parser.add_argument("--vocabulary", help="names, without --model (default paper9)")
    parser.add_argument("--learner", help="learner, without --model (default paper-knn)")
    parser.add_argument(
        "--active",
        metavar="STRATEGY",
        help="start in Active mode: the robot asks, choosing by STRATEGY (e.g. margin)",
    )
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to listen on (default 127.0.0.1)")  # fmt: skip
    parser.add_argument("--port", type=types.port, default=8765,
                        help="port (default 8765; 0: any free)")  # fmt: skip
    sun = parser.add_argument_group(
        "the sun's position",
        "for a model that sees it (+sun), of frames other than a simulated scene's (which "
        "knows its own): fixed, or from the place and heading at each frame's time",
    )
    sun.add_argument("--sun", metavar="ELEVATION,AZIMUTH",
                     help="the sun's elevation and its azimuth from the camera's heading "
                     "(counter-clockwise, 0 ahead), degrees (a sun below the horizon as "
                     "--sun=-3,120)")  # fmt: skip
    degrees = types.number()
    sun.add_argument("--latitude", type=degrees, help="degrees north")
    sun.add_argument("--longitude", type=degrees, help="degrees east")
    sun.add_argument("--heading", type=degrees,
                     help="the camera's compass heading, degrees clockwise from north")  # fmt: skip
    sun.add_argument("--camera-yaw", type=degrees,
                     help="the camera's degrees clockwise from the bow (default 0)")  # fmt: skip
    sun.add_argument("--time",
                     help="when every frame was taken, ISO-8601 with its zone "
                     "(2026-10-15T17:00+08:00); default each frame's own time (a ROS stamp, "
                     "else the clock)")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Serve the station until Ctrl-C or SIGTERM."""
    from colourgym.teach._serve import serve

    serve(
        args.session, source=args.source, regime=args.regime, seed=args.seed,
        width=args.width, height=args.height, model=args.model, vocabulary=args.vocabulary,
        learner=args.learner, active=args.active, host=args.host, port=args.port,
        sun=args.sun, time=args.time, latitude=args.latitude, longitude=args.longitude,
        heading=args.heading, camera_yaw=args.camera_yaw,
    )  # fmt: skip
    return 0


COMMAND = Command(
    "teach",
    help="the teaching station: a person teaches the robot in a browser",
    description="Serve a page where a person shows the robot a colour, names it, and trains "
    "it (Add, Train, Undo, Active mode). Every answer is kept in --session DIR in the "
    "image-folder dataset format. Listens on 127.0.0.1 unless --host is given; on any other "
    "address a token printed at start is required.",
    add=add,
    run=run,
)
