"""Scene stage: surfaces (reflectance spectra), lights (spectra), camera, layouts and samplers."""

from colourgym.scene._atmosphere import REFERENCE_560, VENUES, clear_sky, spectrum_cct, sun_position
from colourgym.scene._batch import SceneBatch
from colourgym.scene._describe import scene_to_dict
from colourgym.scene._lighting import LAMPS, REGIME_ALIASES, REGIMES, Regime, lamp_spd
from colourgym.scene._robotx import (
    BUOY_PAINTS,
    DOCK_SHAPES,
    LIGHT_CYCLE_S,
    LIGHT_LIT_S,
    SIGNAL_COLOURS,
    BuoysConfig,
    DeliverConfig,
    DockConfig,
    LightBuoyConfig,
    light_buoy_at,
    light_sequences,
    light_state,
)
from colourgym.scene._scenarios import (
    Scenario,
    list_scenarios,
    make_scenario,
    register_scenario,
    scenario_regimes,
)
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
from colourgym.scene._webcam import PROTOTYPE_PAINTS, WebcamConfig

__all__ = [
    "WAVELENGTHS",
    "TOTEM_PAINTS",
    "CameraPose",
    "Light",
    "Part",
    "Scenario",
    "Scene",
    "SceneBatch",
    "SceneObject",
    "Surface",
    "TotemsConfig",
    "camera_sensitivities",
    "daylight_spd",
    "illuminant_d65",
    "list_scenarios",
    "register_scenario",
    "make_scenario",
    "observer_cmfs",
    "reflectance_from_srgb",
    "scenario_regimes",
    "scene_to_dict",
    "lamp_spd",
    "LAMPS",
    "REGIMES",
    "REGIME_ALIASES",
    "REFERENCE_560",
    "VENUES",
    "clear_sky",
    "spectrum_cct",
    "sun_position",
    "Regime",
    "BUOY_PAINTS",
    "DOCK_SHAPES",
    "SIGNAL_COLOURS",
    "PROTOTYPE_PAINTS",
    "BuoysConfig",
    "DeliverConfig",
    "DockConfig",
    "LightBuoyConfig",
    "LIGHT_CYCLE_S",
    "LIGHT_LIT_S",
    "WebcamConfig",
    "light_buoy_at",
    "light_sequences",
    "light_state",
    "sample_totems",
]
