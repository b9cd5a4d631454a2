"""Geometry shared by the renderers: part poses, segmentation codes, camera rays."""

from __future__ import annotations

import math

import numpy as np

from colourgym.scene._scene import CameraPose, Part, Scene
from colourgym.utils._errors import ColourGymError, require

#: Parts per object that segmentation codes leave room for.
_MAX_PARTS = 8


def _rotation(angles) -> np.ndarray:
    """4x4 rotation about x, then y, then z, by ``angles`` (radians)."""
    ax, ay, az = angles
    cx, sx, cy, sy, cz, sz = (math.cos(ax), math.sin(ax), math.cos(ay), math.sin(ay),
                              math.cos(az), math.sin(az))  # fmt: skip
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    out = np.eye(4)
    out[:3, :3] = rz @ ry @ rx
    return out


def part_pose(part, base: np.ndarray | None = None) -> np.ndarray:
    """World pose of a unit primitive: base @ translate(offset) @ rotate @ scale(size)."""
    local = np.diag([part.size[0], part.size[1], part.size[2], 1.0])
    pose = _rotation(part.rotation) @ local
    pose[:3, 3] = part.offset
    return pose if base is None else base @ pose


def scene_parts(scene: Scene) -> list[tuple[int, Part, np.ndarray, int, bool]]:
    """Every drawn part as (segmentation code, part, world pose, object index or -1, named)."""
    out: list[tuple[int, Part, np.ndarray, int, bool]] = []
    for k, obj in enumerate(scene.objects):
        if len(obj.parts) > _MAX_PARTS:
            raise ColourGymError(
                f"an object may have at most {_MAX_PARTS} parts, got {len(obj.parts)}"
            )
        c, s = math.cos(obj.yaw), math.sin(obj.yaw)
        base = np.eye(4)
        base[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        base[:3, 3] = obj.position
        for p_index, part in enumerate(obj.parts):
            out.append((1 + k * _MAX_PARTS + p_index, part, part_pose(part, base), k, part.named))
    first_prop = 1 + len(scene.objects) * _MAX_PARTS
    for j, part in enumerate(scene.props):
        out.append((first_prop + j, part, part_pose(part), -1, False))
    if out and out[-1][0] >= 1 << 16:
        raise ColourGymError(
            f"a scene of {out[-1][0]} segmentation codes cannot be rendered: at most 65535 "
            "parts can be told apart in one frame"
        )
    return out


def look_at(position, target, up=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Camera-to-world pose (OpenGL convention: the camera looks along its -z)."""
    position = np.asarray(position, dtype=float)
    forward = np.asarray(target, dtype=float) - position
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, true_up, -forward, position
    return pose


def camera_rays(camera: CameraPose) -> np.ndarray:
    """World-space unit ray directions through each pixel centre, ``(height, width, 3)``."""
    pose = look_at(camera.position, camera.target)
    aspect = camera.width / camera.height
    t = math.tan(camera.yfov / 2)
    xs = ((np.arange(camera.width) + 0.5) / camera.width * 2 - 1) * t * aspect
    ys = (1 - (np.arange(camera.height) + 0.5) / camera.height * 2) * t
    gx, gy = np.meshgrid(xs, ys)
    d = np.stack([gx, gy, -np.ones_like(gx)], axis=-1) @ pose[:3, :3].T
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def unit_mesh(shape: str):
    """The unit primitive of a part shape as a trimesh mesh (the size scales it).

    Cylinder, cone and triangle (an equilateral prism, one corner along +y): radius 1, axis
    +z from 0 to 1. Box: unit cube centred on the origin. Sphere: radius 1.
    """
    trimesh = require("trimesh", "trimesh")
    if shape == "cylinder":
        mesh = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=32)
        mesh.apply_translation((0.0, 0.0, 0.5))
    elif shape == "triangle":
        mesh = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=3)
        mesh.apply_transform(_rotation((0.0, 0.0, math.pi / 2)))
        mesh.apply_translation((0.0, 0.0, 0.5))
    elif shape == "cone":
        mesh = trimesh.creation.cone(radius=1.0, height=1.0, sections=32)
    elif shape == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    elif shape == "box":
        mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    else:
        raise ValueError(f"unknown part shape {shape!r}")
    return mesh
