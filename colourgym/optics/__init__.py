"""Optics stage: spectral colour formation for the camera and for the human eye."""

from colourgym.optics._camera import CameraModel, CameraPipeline
from colourgym.optics._human import ADAPTATION_TRANSFORMS, adapt, adapted_lab, surface_xyz

__all__ = [
    "ADAPTATION_TRANSFORMS",
    "CameraModel",
    "CameraPipeline",
    "adapt",
    "adapted_lab",
    "surface_xyz",
]
