"""Small shared pieces every stage may use: registries, errors, seeding, progress."""

from colourgym.utils._errors import (
    ColourGymError,
    ColourGymException,
    ColourGymRuntimeError,
    MissingExtraError,
)
from colourgym.utils._progress import Progress, progress
from colourgym.utils._registry import Registry
from colourgym.utils._seeding import SeedStreams, spawn_streams

__all__ = [
    "ColourGymError",
    "ColourGymException",
    "ColourGymRuntimeError",
    "MissingExtraError",
    "Progress",
    "Registry",
    "SeedStreams",
    "progress",
    "spawn_streams",
]
