"""Render stage: Scene -> Frame (image, per-object masks, depth). Only here is pyrender used."""

from colourgym.render._export import contact_sheet, label_image, write_frame, write_png
from colourgym.render._frame import Frame
from colourgym.render._gl import GL_PLATFORMS, probe_backends, probe_platform, select_platform
from colourgym.render._pyrender import PyrenderRenderer, camera_rays, look_at

__all__ = [
    "GL_PLATFORMS",
    "Frame",
    "PyrenderRenderer",
    "camera_rays",
    "contact_sheet",
    "label_image",
    "write_frame",
    "write_png",
    "look_at",
    "probe_backends",
    "probe_platform",
    "select_platform",
]
