"""Teach stage: a person teaches the robot in a browser (``colourgym teach``).

A session (:class:`TeachSession`) keeps every answer crash-safe in the image-folder dataset
format and trains a model file on them; sources (:func:`make_source`) give frames from
simulated scenes, video files, image folders, a webcam or a ROS topic; :func:`create_app`
serves the page (FastAPI and uvicorn, the ``teach`` extra, imported only when used).
"""

from colourgym.teach._guard import is_loopback
from colourgym.teach._routes import create_app
from colourgym.teach._session import COLUMNS, Answer, TeachSession, TrainResult, srgb_to_lab
from colourgym.teach._sources import (
    CaptureSource,
    FolderSource,
    FrameHub,
    FrameSun,
    RosSource,
    SceneSource,
    Source,
    SourceFrame,
    make_source,
)
from colourgym.teach._station import Station, load_answers_zip

__all__ = [
    "COLUMNS",
    "Answer",
    "CaptureSource",
    "FolderSource",
    "FrameHub",
    "FrameSun",
    "RosSource",
    "SceneSource",
    "Source",
    "SourceFrame",
    "Station",
    "TeachSession",
    "TrainResult",
    "create_app",
    "is_loopback",
    "load_answers_zip",
    "make_source",
    "srgb_to_lab",
]
