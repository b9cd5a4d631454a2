"""Scenes as plain data, for ground-truth files."""

from __future__ import annotations

from typing import Any

import numpy as np

from colourgym.scene._scene import Part, Scene
from colourgym.scene._spectral import WAVELENGTHS


def _num(x):
    if isinstance(x, dict):
        return {k: _num(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_num(v) for v in x]
    if isinstance(x, np.ndarray):
        return [_num(v) for v in x.tolist()]
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float):
        return round(x, 6)
    return x


def _part(part: Part, spectra: bool) -> dict:
    out: dict[str, Any] = {
        "shape": part.shape,
        "size": part.size,
        "offset": part.offset,
        "rotation": part.rotation,
        "named": part.named,
        "gloss": part.gloss,
        "surface": {"name": part.surface.name, "srgb": part.surface.srgb},
        "emits": part.emission is not None,
    }
    if spectra:
        out["surface"]["reflectance"] = part.surface.reflectance
        if part.emission is not None:
            out["emission"] = part.emission
    return out


def scene_to_dict(scene: Scene, *, spectra: bool = False) -> dict:
    """Everything in ``scene`` as JSON-ready data: objects, surfaces, lights, camera.

    Parameters
    ----------
    scene
        The scene.
    spectra
        Include reflectance and light spectra (81 values each, on ``wavelengths_nm``).
    """
    out: dict[str, Any] = {
        "environment": scene.environment,
        "conditions": scene.conditions,
        "fog_density": scene.fog_density,
        "camera": {
            "position": scene.camera.position,
            "target": scene.camera.target,
            "yfov_deg": float(np.degrees(scene.camera.yfov)),
            "width": scene.camera.width,
            "height": scene.camera.height,
        },
        "lights": [
            {"kind": light.kind, "irradiance": light.irradiance, "direction": light.direction}
            | ({"spd": light.spd} if spectra else {})
            for light in scene.lights
        ],
        "objects": [
            {
                "index": o.index,
                "kind": o.kind,
                "position": o.position,
                "yaw": o.yaw,
                "attributes": o.attributes,
                "parts": [_part(p, spectra) for p in o.parts],
            }
            for o in scene.objects
        ],
        "props": [_part(p, spectra) for p in scene.props],
        "background": {"name": scene.water.name, "srgb": scene.water.srgb},
    }
    if spectra:
        out["wavelengths_nm"] = WAVELENGTHS
        out["sky_radiance"] = scene.sky_radiance
    return _num(out)
