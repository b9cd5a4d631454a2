"""Small shared pieces every stage may use: registries, errors, seeding."""

from colourgym.utils._errors import ColourGymError, MissingExtraError
from colourgym.utils._registry import Registry
from colourgym.utils._seeding import SeedStreams, spawn_streams

__all__ = ["ColourGymError", "MissingExtraError", "Registry", "SeedStreams", "spawn_streams"]
