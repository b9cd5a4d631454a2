"""Scene stage: surfaces (reflectance spectra), lights (spectra), camera, layouts and samplers."""

from colourgym.scene._scenarios import Scenario, list_scenarios, make_scenario
from colourgym.scene._scene import CameraPose, Light, Part, Scene, SceneObject, Surface
from colourgym.scene._spectral import (
    WAVELENGTHS,
    camera_sensitivities,
    daylight_spd,
    illuminant_d65,
    observer_cmfs,
    reflectance_from_srgb,
)
from colourgym.scene._totems import TOTEM_PAINTS, TotemsConfig, sample_totems

__all__ = [
    "WAVELENGTHS",
    "TOTEM_PAINTS",
    "CameraPose",
    "Light",
    "Part",
    "Scenario",
    "Scene",
    "SceneObject",
    "Surface",
    "TotemsConfig",
    "camera_sensitivities",
    "daylight_spd",
    "illuminant_d65",
    "list_scenarios",
    "make_scenario",
    "observer_cmfs",
    "reflectance_from_srgb",
    "sample_totems",
]
