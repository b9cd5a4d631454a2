"""Scene -> Frame with pyrender: neutral shading passes, segmentation and depth, then spectra.

pyrender draws geometry only. Every part is drawn white, once lit by the sun alone (with shadow
maps) and once by the sky alone, which gives each pixel the fraction of each light it receives;
a segmentation pass says which part each pixel shows. Each pixel's raw camera signal is then
composited in numpy from its surface's spectral response to each light, and the camera pipeline
turns it into sRGB. Water and sky are not drawn: each camera ray below the horizon meets the
water plane z = 0 (lit by sun and sky, reflecting the sky by Fresnel's law), the others see sky.
"""

from __future__ import annotations

import math

import numpy as np

from colourgym.optics._camera import CameraModel, CameraPipeline
from colourgym.render._frame import Frame
from colourgym.render._gl import select_platform
from colourgym.scene._scene import CameraPose, Scene
from colourgym.utils._errors import require

# pyrender outputs pow(radiance, 1/2.2) of a Lambertian white with albedo 0.96 / pi; lights
# of this intensity give a linear 0.5 on a white surface facing the light, which leaves
# headroom below clipping for the small specular term of a rough dielectric.
_HALF = 0.5
_INTENSITY = _HALF * math.pi / 0.96
_GAMMA = 2.2
_MAX_PARTS = 8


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


def _light_pose(direction) -> np.ndarray:
    """Pose whose -z axis points along ``direction`` (pyrender's directional light)."""
    d = np.asarray(direction, dtype=float)
    d /= np.linalg.norm(d)
    return look_at(np.zeros(3), d, up=(0.0, 1.0, 0.0) if abs(d[2]) > 0.99 else (0.0, 0.0, 1.0))


def _release_offscreen(offscreen) -> None:
    """Free an OffscreenRenderer's GL objects and context without ``eglTerminate``.

    pyrender's ``delete()`` terminates the EGL display, which is shared by every context of the
    process, so closing one renderer would break all others; this destroys only its own.
    """
    platform = offscreen._platform
    if hasattr(platform, "_egl_display") and platform._egl_display is not None:
        from OpenGL.EGL import eglDestroyContext

        platform.make_current()
        offscreen._renderer.delete()
        if platform._egl_context is not None:
            eglDestroyContext(platform._egl_display, platform._egl_context)
        platform._egl_context = None
        platform._egl_display = None
    else:
        offscreen.delete()


class PyrenderRenderer:
    """Render scenes with pyrender on a headless GL context (EGL by default).

    One renderer holds one GL context and reuses its meshes across scenes; create one per
    process (or per worker) and call :meth:`render` for each scene.

    Parameters
    ----------
    width, height
        Image size in pixels.
    camera
        The camera's colour pipeline.
    shadow_map_size
        Resolution of the sun's shadow map.
    """

    def __init__(
        self,
        width: int = 160,
        height: int = 120,
        camera: CameraModel = CameraModel(),
    ) -> None:
        self.width, self.height = int(width), int(height)
        self.pipeline = CameraPipeline(camera)
        self.platform = select_platform()
        self._pyrender = require("pyrender", "pyrender-maintained")
        self._renderer = None
        self._meshes: dict[str, object] = {}
        self._rays: dict[tuple, np.ndarray] = {}
        self._stage_nodes = None

    @property
    def backend(self) -> str:
        """``"pyrender/<platform>"``."""
        return f"pyrender/{self.platform}"

    def _mesh(self, shape: str):
        if shape not in self._meshes:
            trimesh = require("trimesh", "trimesh")
            pr = self._pyrender
            if shape == "cylinder":
                geom = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=32)
                geom.apply_translation((0.0, 0.0, 0.5))
            elif shape == "box":
                geom = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
            else:
                raise ValueError(f"unknown part shape {shape!r}; valid: cylinder, box")
            material = pr.MetallicRoughnessMaterial(
                baseColorFactor=(1.0, 1.0, 1.0, 1.0), metallicFactor=0.0, roughnessFactor=1.0
            )
            self._meshes[shape] = pr.Mesh.from_trimesh(geom, material=material, smooth=False)
        return self._meshes[shape]

    def _stage(self):
        """The persistent pyrender scene: one light and the camera stay, meshes change.

        The one directional light serves as the sun (with shadows) in the first pass and
        as the sky's zenith term in the second: pyrender draws a shadow map for every
        directional light in the scene, so a second light would double the shadow cost.
        """
        if self._stage_nodes is None:
            pr = self._pyrender
            prs = pr.Scene(bg_color=(0.0, 0.0, 0.0, 0.0), ambient_light=(0.0, 0.0, 0.0))
            light = prs.add(pr.DirectionalLight(color=(1.0, 1.0, 1.0), intensity=_INTENSITY))
            cam = prs.add(pr.PerspectiveCamera(yfov=1.0, znear=0.05, zfar=500.0))
            self._stage_nodes = (prs, light, cam)
        return self._stage_nodes

    def _build(self, scene: Scene):
        prs, light_node, cam_node = self._stage()
        for node in list(prs.mesh_nodes):
            prs.remove_node(node)
        seg_map = {}
        for k, obj in enumerate(scene.objects):
            c, s = math.cos(obj.yaw), math.sin(obj.yaw)
            base = np.eye(4)
            base[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
            base[:3, 3] = obj.position
            for p_index, part in enumerate(obj.parts):
                local = np.diag([part.size[0], part.size[1], part.size[2], 1.0])
                local[:3, 3] = part.offset
                node = prs.add(self._mesh(part.shape), pose=base @ local)
                code = 1 + k * _MAX_PARTS + p_index
                seg_map[node] = (code & 255, code >> 8, 0)
        cam = scene.camera
        cam_node.camera.yfov = cam.yfov
        cam_node.camera.aspectRatio = cam.width / cam.height
        prs.set_pose(cam_node, look_at(cam.position, cam.target))
        return prs, seg_map, light_node

    def _passes(self, scene: Scene):
        pr = self._pyrender
        cam = scene.camera
        if (cam.width, cam.height) != (self.width, self.height):
            raise ValueError(
                f"scene camera is {cam.width}x{cam.height} but the renderer is "
                f"{self.width}x{self.height}"
            )
        if self._renderer is None:
            self._renderer = pr.OffscreenRenderer(self.width, self.height)
        prs, seg_map, light_node = self._build(scene)
        flags = pr.RenderFlags
        sun = next(light for light in scene.lights if light.kind == "sun")
        prs.set_pose(light_node, _light_pose(sun.direction))
        light_node.light.intensity = _INTENSITY
        prs.ambient_light = np.zeros(3)
        sun_img, _ = self._renderer.render(prs, flags=flags.SHADOWS_DIRECTIONAL)
        # Sky: half from straight above, half ambient, i.e. (1 + max(n_z, 0)) / 2 of the
        # zenith irradiance on a white surface, a Lambertian sky without occlusion.
        prs.set_pose(light_node, _light_pose((0.0, 0.0, -1.0)))
        light_node.light.intensity = _INTENSITY * 0.5
        prs.ambient_light = np.full(3, _HALF * 0.5)
        sky_img, _ = self._renderer.render(prs)
        seg_img, depth = self._renderer.render(prs, flags=flags.SEG, seg_node_map=seg_map)
        lin = lambda img: (img[..., 0].astype(np.float64) / 255.0) ** _GAMMA / _HALF  # noqa: E731
        code = seg_img[..., 0].astype(np.int64) + (seg_img[..., 1].astype(np.int64) << 8)
        return lin(sun_img), lin(sky_img), code, depth.astype(np.float32)

    def render(self, scene: Scene, rng: np.random.Generator | None = None) -> Frame:
        """Render ``scene``; ``rng`` (the render stream) draws sensor noise, none if ``None``."""
        sun_shade, sky_shade, code, depth = self._passes(scene)
        sun = next(light for light in scene.lights if light.kind == "sun")
        sky = next(light for light in scene.lights if light.kind == "sky")
        pipe = self.pipeline
        h, w = code.shape

        # Objects: each part's spectral response to each light (a table indexed by the
        # segmentation code), scaled per pixel by the light's shading.
        n = len(scene.objects)
        n_codes = 1 + n * _MAX_PARTS
        refl = np.zeros((n_codes, sun.spd.shape[0]))
        owner = np.full(n_codes, -1)
        is_named = np.zeros(n_codes, dtype=bool)
        for k, obj in enumerate(scene.objects):
            for p_index, part in enumerate(obj.parts):
                c = 1 + k * _MAX_PARTS + p_index
                refl[c], owner[c], is_named[c] = part.surface.reflectance, k, part.named
        sun_table = sun.irradiance * pipe.raw(refl, sun.spd)
        sky_table = sky.irradiance * pipe.raw(refl, sky.spd)
        code = np.minimum(code, n_codes - 1)
        raw = sun_shade[..., None] * sun_table[code] + sky_shade[..., None] * sky_table[code]
        pixel_owner = owner[code]
        masks = pixel_owner[None] == np.arange(n)[:, None, None]
        named = masks & is_named[code][None]

        # Water and sky, where no object was drawn.
        rays = self._camera_rays(scene.camera)
        empty = code == 0
        below = empty & (rays[..., 2] < 0)
        above = empty & ~below
        sun_cos = max(0.0, -float(sun.direction[2]))
        water = scene.water.reflectance
        diffuse = sun.irradiance * sun_cos * pipe.raw(water, sun.spd) + sky.irradiance * pipe.raw(
            water, sky.spd
        )
        cos_view = np.clip(-rays[below][:, 2], 0.0, 1.0)
        fresnel = 0.02 + 0.98 * (1.0 - cos_view) ** 5
        sky_raw = pipe.raw(np.ones_like(scene.sky_radiance), scene.sky_radiance)
        raw[below] = diffuse + fresnel[:, None] * sky_raw
        raw[above] = sky_raw
        cz = scene.camera.position[2]
        t = cz / np.clip(-rays[..., 2], 1e-9, None)
        forward = self._forward(scene.camera)
        depth = np.where(below, (t * (rays @ forward)).astype(np.float32), depth)

        # Exposure: a perfect white facing the sun, under the open sky, reaches the set level.
        white = pipe.raw(np.ones_like(sun.spd), sun.irradiance * sun.spd + sky.irradiance * sky.spd)
        raw *= self.pipeline.model.exposure / float(white[1])
        if rng is not None:
            raw = pipe.add_noise(raw, rng)
        srgb = pipe.to_srgb(raw)
        image = np.round(np.clip(srgb, 0.0, 1.0) * 255.0).astype(np.uint8)
        return Frame(image=image, masks=masks, named_masks=named, depth=depth, backend=self.backend)

    def _camera_rays(self, camera: CameraPose) -> np.ndarray:
        key = (camera.position, camera.target, camera.yfov, camera.width, camera.height)
        if key not in self._rays:
            self._rays[key] = camera_rays(camera)
        return self._rays[key]

    @staticmethod
    def _forward(camera: CameraPose) -> np.ndarray:
        f = np.asarray(camera.target, dtype=float) - np.asarray(camera.position, dtype=float)
        return f / np.linalg.norm(f)

    def close(self) -> None:
        """Release this renderer's GL context (other renderers in the process keep theirs)."""
        if self._renderer is not None:
            _release_offscreen(self._renderer)
            self._renderer = None
            self._meshes.clear()
            self._stage_nodes = None

    def __enter__(self) -> PyrenderRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def gl_info(self) -> dict[str, str]:
        """The GL renderer and version strings of this renderer's context."""
        if self._renderer is None:
            self._renderer = self._pyrender.OffscreenRenderer(self.width, self.height)
        self._renderer._platform.make_current()
        from OpenGL import GL

        return {
            "renderer": GL.glGetString(GL.GL_RENDERER).decode(),
            "version": GL.glGetString(GL.GL_VERSION).decode(),
        }
