"""Render stage: Scene -> Frame (image, per-object masks, depth). Only here is pyrender used."""

from colourgym.render._export import contact_sheet, label_image, write_frame, write_png
from colourgym.render._frame import Frame
from colourgym.render._geometry import camera_rays, look_at, part_pose, scene_parts
from colourgym.render._gl import GL_PLATFORMS, probe_backends, probe_platform, select_platform
from colourgym.render._patch import PatchObservation, PatchSampler, unit_samples
from colourgym.render._pyrender import PyrenderRenderer

__all__ = [
    "GL_PLATFORMS",
    "Frame",
    "PatchObservation",
    "PatchSampler",
    "PyrenderRenderer",
    "unit_samples",
    "camera_rays",
    "contact_sheet",
    "label_image",
    "write_frame",
    "write_png",
    "look_at",
    "part_pose",
    "scene_parts",
    "probe_backends",
    "probe_platform",
    "select_platform",
]
