"""Scene -> Frame with pyrender: neutral shading passes, segmentation and depth, then spectra.

pyrender draws geometry only. Every part is drawn white, once lit by the sun alone (with shadow
maps) and once by the sky alone, which gives each pixel the fraction of each light it receives;
a segmentation pass says which part each pixel shows. Each pixel's raw camera signal is then
composited in numpy from its surface's spectral response to each light, and the camera pipeline
turns it into sRGB. The segmentation pass's shader (``shaders/faces.*``) also writes each
pixel's world normal, at which the sky's dome gives the face its irradiance
(:meth:`~colourgym.scene._skydome.SkyDomes.irradiance`). Water and sky are not drawn: each
camera ray below the horizon meets the water plane z = 0 (lit by sun and sky, reflecting the
sky by Fresnel's law, and the sun's glint off its waves), the others see the sky and its
glow about the sun (:mod:`colourgym.render._background`, which the patch sampler shares).

At sea the water's surface also stands in front of whatever lies below it, and mirrors what
stands above it:

- The waterline. Each drawn pixel's height, from its depth along its camera ray, says
  whether the ray met the water first: a part's pixel below z = 0 shows the water instead,
  and the masks (the ground truth of which pixels show an object) cover only what is above
  it. What is under the water is not seen through it. The last :data:`~colourgym.render.
  _water.WET_BAND` above the line is paint under a film of water, darker
  (:mod:`colourgym.render._water`).
- Reflections. A second segmentation pass draws the parts from the camera's mirror image
  in z = 0 (:meth:`PyrenderRenderer._mirror_pass`); where a water pixel's mirror ray meets a part's
  image, the water reflects the part's radiance (lit by the sun at its cosine, the sky at
  its normal, the water's light, its emission; no cast shadows, no highlight) instead of
  the sky's, by the same Fresnel factor. The waves smear the reflection in elevation by
  ``sqrt(2 mss)`` (:func:`wave_blur`: a slope ``s`` tilts the reflected ray by ``2 s``, and
  one direction's slopes have variance ``mss / 2``), onto the water nearer than the part:
  a clear image on calm water, a streak on a rough sea.

In view, the sun's disc is drawn in its aureole, limb darkened, and the glint as glitter
(:func:`~colourgym.render._background.sea_frame`); the meter and white balance read the
frame without the disc and with the glint's mean (:meth:`PyrenderRenderer._metered`), as
a camera settling over frames sees it, which is what the patch sampler computes.
"""

from __future__ import annotations

import functools
import math
import os
import sys
import threading
from typing import Any, cast

import numpy as np

from colourgym.optics._camera import CameraModel, CameraPipeline
from colourgym.render._background import (
    WALL_LAMP_SHARE,
    SeaLight,
    Unmetered,
    facet_counts,
    sea_frame,
    sky_glow,
)
from colourgym.render._frame import Frame
from colourgym.render._geometry import camera_rays, look_at, scene_parts, unit_mesh
from colourgym.render._gl import egl_device_index, gl_open_error, select_platform
from colourgym.render._water import wet, wet_reflectance
from colourgym.scene._atmosphere import fresnel_water
from colourgym.scene._scene import CameraPose, Scene
from colourgym.scene._skydome import sh_basis
from colourgym.utils._channels import by_channel
from colourgym.utils._errors import ColourGymError, require

# pyrender outputs pow(radiance, 1/2.2) of a Lambertian white with albedo 0.96 / pi; lights
# of this intensity give a linear 0.5 on a white surface facing the light, which leaves
# headroom below clipping for the small specular term of a rough dielectric.
_HALF = 0.5
_INTENSITY = _HALF * math.pi / 0.96
_GAMMA = 2.2
_GLOSSY_ROUGHNESS = 0.25
#: Pixels from which a frame takes a second thread (:meth:`PyrenderRenderer._frame`): 320x240.
#: Below it a thread's hand-off costs about what it saves, and the envs' frames are smaller.
THREADED_PIXELS = 320 * 240
_SKY_HEIGHT = 1000.0


#: pyrender's 8-bit gamma-encoded shading back to linear, 1 for a white facing the light.
_LINEAR = (np.arange(256) / 255.0) ** _GAMMA / _HALF


def _linear(channel: np.ndarray) -> np.ndarray:
    """A gamma-encoded shading channel back to linear, by table."""
    return _LINEAR[channel]


#: The segmentation pass's shaders in place of pyrender's: the same code, and the normal.
_FACES_SHADERS = {
    name: os.path.join(os.path.dirname(__file__), "shaders", f"faces.{name.rsplit('.', 1)[1]}")
    for name in ("segmentation.vert", "segmentation.frag")
}


@functools.cache
def _normals_of_codes() -> np.ndarray:
    """``(65536, 3)`` the unit normal (:func:`_unit_normals`) of every 8-bit octahedral code.

    Indexed by ``blue << 8 | alpha`` of the segmentation pass (:func:`_code_index`): a
    lookup per pixel, the same numbers as the decoding.
    """
    codes = np.arange(65536)
    out = _unit_normals(np.stack([codes >> 8, codes & 255], axis=1).astype(np.uint8))
    out.setflags(write=False)
    return out


@functools.cache
def _sh_of_codes() -> np.ndarray:
    """``(65536, 9)`` the harmonics (:func:`sh_basis`) of every 8-bit octahedral normal.

    Indexed as :func:`_normals_of_codes`: a lookup per pixel.
    """
    out = sh_basis(_normals_of_codes())
    out.setflags(write=False)
    return out


def _code_index(octahedral: np.ndarray, at: np.ndarray) -> np.ndarray:
    """The index in :func:`_normals_of_codes` of the pixels ``at`` (flat) of a pass's codes.

    ``octahedral``: ``(h, w, 2)`` the segmentation pass's blue and alpha.
    """
    index = octahedral[..., 0].ravel()[at].astype(np.int64) << 8
    index |= octahedral[..., 1].ravel()[at]
    return index


def _rows(table: np.ndarray, at: np.ndarray) -> np.ndarray:
    """``table[at]``: the rows ``at`` of a 2-D table, by ``np.take``.

    The same rows, copied a row at a time: some four times faster than indexing for rows of
    a few numbers.
    """
    return np.take(table, at, axis=0)


def _codes(seg_img: np.ndarray) -> np.ndarray:
    """``(h, w)`` int64 the parts' codes of a segmentation pass: red + (green << 8).

    The red and green bytes side by side are that number as a little-endian ``uint16``.
    """
    if sys.byteorder == "little" and seg_img.flags.c_contiguous and seg_img.shape[-1] % 2 == 0:
        return seg_img.view(np.uint16)[..., 0].astype(np.int64)
    return seg_img[..., 0].astype(np.int64) + (seg_img[..., 1].astype(np.int64) << 8)


def _unit_normals(octahedral: np.ndarray) -> np.ndarray:
    """``(..., 3)`` unit vectors from their 8-bit octahedral codes ``(..., 2)``.

    The inverse of ``shaders/faces.frag``'s encoding: ``p = n_xy / |n|_1`` folded over the
    diagonals where ``n_z < 0``; 8 bits a coordinate keep the normal within about a degree.
    """
    p = octahedral.astype(np.float64) * (2.0 / 255.0) - 1.0
    u, v = p[..., 0], p[..., 1]
    z = 1.0 - np.abs(u) - np.abs(v)
    fold = z < 0.0
    x = np.where(fold, (1.0 - np.abs(v)) * np.where(u >= 0.0, 1.0, -1.0), u)
    y = np.where(fold, (1.0 - np.abs(u)) * np.where(v >= 0.0, 1.0, -1.0), v)
    n = np.stack([x, y, z], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _light_pose(direction) -> np.ndarray:
    """Pose whose -z axis points along ``direction`` (pyrender's directional light)."""
    d = np.asarray(direction, dtype=float)
    d /= np.linalg.norm(d)
    return look_at(np.zeros(3), d, up=(0.0, 1.0, 0.0) if abs(d[2]) > 0.99 else (0.0, 0.0, 1.0))


def _stable_program_cache(offscreen) -> None:
    """Key pyrender's shader cache without the GL context object; normals in segmentation.

    pyrender keys compiled shaders on ``OpenGL.contextdata.getContext()``, which on OSMesa is
    a new object at every call, so every draw recompiled every shader (a leak of about 34 MiB
    per frame and a 4-6x slowdown). Each renderer owns one cache and one context, so the key
    needs no context at all; the lookup runs with a constant context id.

    The segmentation pass compiles ``shaders/faces.*`` instead of pyrender's own: the same
    uniforms (it sets ``cam_pos`` too, which the shader lacks and pyrender then skips) and
    inputs, the code written as before and the world normal besides.
    """
    import OpenGL.contextdata
    from pyrender.shader_program import ShaderProgramCache

    class StableProgramCache(ShaderProgramCache):
        def get_program(self, vertex_shader, fragment_shader, *args, **kwargs):
            vertex_shader = _FACES_SHADERS.get(vertex_shader, vertex_shader)
            fragment_shader = _FACES_SHADERS.get(fragment_shader, fragment_shader)
            original = OpenGL.contextdata.getContext
            OpenGL.contextdata.getContext = lambda *a, **k: 0
            try:
                return super().get_program(vertex_shader, fragment_shader, *args, **kwargs)
            finally:
                OpenGL.contextdata.getContext = original

    renderer = offscreen._renderer
    renderer._program_cache.clear()
    renderer._program_cache = StableProgramCache()


def _shadow_map_of_far_faces(offscreen) -> None:
    """Draw only the faces turned away from the light into its shadow map.

    pyrender's shadow map holds the depth of the faces turned towards the light, the very faces
    it then shades, and its bias, ``max(0.001 (1 - n.l), 0.0001)`` of the map's depth range,
    falls short of how far a face's depth changes across the reach of its 3x3 filter (some two
    texels) once the light is more than about 65 degrees off the face's normal. Such faces
    shadow themselves: acne, stripes and patches of false shadow on faces in the sun, as on the
    upright side of a buoy under a noon sun 50-80 degrees up.

    Every part is a closed solid (:func:`~colourgym.render._geometry.unit_mesh`) with outward
    normals and a pose that does not mirror it, so the faces turned away from the light are
    the far side of the same body: a face in the sun is compared with its own body's back,
    behind it by the body's thickness, and never shadows itself, while whatever lies behind
    the body from the light lies behind that back too and keeps its shadow. Faces turned away
    get no direct light whatever the map says. pyrender culls back faces in its shadow pass;
    winding front faces clockwise for that pass makes it cull the faces towards the light
    instead, with pyrender's shaders unchanged.
    """
    # A subclass rather than a wrapper stored on the instance: that would hold the renderer in
    # a reference cycle, and its __del__, run later by the collector, would free GL names in
    # whichever context is current then, another renderer's.
    offscreen._renderer.__class__ = _far_faces_renderer()


@functools.cache
def _far_faces_renderer():
    """The class of pyrender renderer whose shadow pass draws the faces turned from the light.

    It also reads the alpha channel back where it was asked for (``RenderFlags.RGBA``) on a
    platform without framebuffer objects (OSMesa), where pyrender reads only RGB: the
    segmentation pass keeps half of each normal there.

    The frame's own passes (:meth:`PyrenderRenderer._gl_pass`) read back less than pyrender
    does: the shading passes no depth (the frame takes the segmentation pass's), the others
    the same depth linearised over the whole buffer at once instead of through boolean
    indices (a few milliseconds a pass at 640x480); a pass may keep the shadow map the
    previous one drew. Other renders (a plain pyrender pass) read back as pyrender does.

    The frame's passes (and the shadow map they draw) are also drawn lean
    (``_lean_draws``): what pyrender sets again before each primitive (the camera, every
    light's uniforms, the shadow map's texture, the GL state), the same for every part, is
    set once a pass, and each uniform's location asked of GL once. At 160x120 that was
    about a third of the passes' time; the pixels, codes and depths are the same.

    And only where the parts are (:func:`drawn_box`): each offscreen pass clears, draws,
    resolves and reads back the rectangle that holds every vertex's projection (the rest of
    its frame is the clear colour and depth, set in numpy), and the shadow pass clears the
    texels it or the last one drew, draws only about the parts (every texel outside is then
    as a whole clear leaves it: the shading reads it far from the parts too, at an edge
    whose fragment's position is extrapolated). A segmentation pass, drawn without
    multisampling, resolves its colour and depth in one blit; each of the frame's passes
    may draw into framebuffers of its own (``target``) and be read after the next is drawn
    (``defer``, :class:`Pending`), so GL draws one while the next is sent instead of
    waiting between them. At 640x480 the parts' rectangle is about a quarter of the frame;
    the clears, blits and reads were most of the segmentation passes' time.
    """
    import contextlib
    import ctypes
    import sys

    import numpy as np
    from OpenGL import GL
    from pyrender.constants import GLTF, ProgramFlags, RenderFlags
    from pyrender.light import DirectionalLight, PointLight, SpotLight
    from pyrender.renderer import Renderer
    from pyrender.shader_program import ShaderProgram

    #: Flags under which a pass of the frame's is drawn as pyrender draws it, not lean.
    not_lean = (RenderFlags.DEPTH_ONLY | RenderFlags.FLAT | RenderFlags.VERTEX_NORMALS
                | RenderFlags.FACE_NORMALS | RenderFlags.ALL_WIREFRAME
                | RenderFlags.FLIP_WIREFRAME | RenderFlags.SKIP_CULL_FACES)  # fmt: skip

    def linear_depth(buf, width, height, z_near, z_far):
        """The linear depth pyrender makes of a depth buffer: the same values, at once."""
        depth = np.flip(np.frombuffer(buf, dtype=np.float32).reshape(height, width), axis=0)
        far = depth == 1.0
        depth = 2.0 * depth - 1.0
        with np.errstate(divide="ignore"):
            if z_far is None:
                depth = 2 * z_near / (1.0 - depth)
            else:
                depth = (2.0 * z_near * z_far) / (z_far + z_near - depth * (z_far - z_near))
        depth[far] = 0.0
        return depth

    def drawn_box(points, view_projection, size, margin):
        """The rectangle of a render target outside which nothing of a pass is drawn.

        ``(x0, y0, x1, y1)`` in GL's window coordinates (pixels or texels, rows from the
        bottom) of a ``size`` ``(width, height)`` target seen through ``view_projection``:
        the bounds of the projections of ``points`` (``(n, 3)``, every vertex the pass
        draws, in the world), widened by ``margin`` and clipped to the target. A
        triangle's projection lies within its corners' while all of them are in front of
        the eye (clipping only takes parts of it away), so no fragment falls outside.
        ``None`` (the whole target) without ``points``, where one lies at or behind the
        eye's plane, or where the rectangle would take the whole target anyway;
        ``(0, 0, 0, 0)`` where nothing is drawn.
        """
        if points is None:
            return None
        if not len(points):
            return (0, 0, 0, 0)
        clip = view_projection[:, :3] @ points.T + view_projection[:, 3:]  # (4, n)
        w = clip[3]
        if not (w > 1e-6).all():
            return None
        x, y = clip[0] / w, clip[1] / w
        extent = np.asarray(size, dtype=float)
        start = np.floor((np.array([x.min(), y.min()]) + 1.0) / 2.0 * extent) - margin
        stop = np.ceil((np.array([x.max(), y.max()]) + 1.0) / 2.0 * extent) + margin
        if not (np.isfinite(start).all() and np.isfinite(stop).all()):
            return None
        x0, y0 = (int(v) for v in np.clip(start, 0, extent))
        x1, y1 = (int(v) for v in np.clip(stop, 0, extent))
        # Whole groups of 4 columns: rows of RGB bytes then need no padding when read.
        x0, x1 = x0 - x0 % 4, min(size[0], x1 + (-x1) % 4)
        if x1 % 4 and x1 - x0 < size[0]:
            return None
        if x1 <= x0 or y1 <= y0:
            return (0, 0, 0, 0)
        if (x0, y0, x1, y1) == (0, 0, size[0], size[1]):
            return None
        return (x0, y0, x1, y1)

    def resolve(fb_ms, fb, size, box, clear, read, rgba, seg, z_near, z_far):
        """A pass's colour (and depth, if ``read`` is ``"both"``) from its framebuffers.

        Only the rectangle ``box`` (:func:`drawn_box`; ``None``: the whole frame) is
        resolved and read; the rest of the frame holds the ``clear`` colour and depth 1
        (linear 0). A segmentation pass (``seg``: drawn without multisampling, every sample
        of a pixel the same) resolves colour and depth in one blit.
        """
        width, height = size
        form, channels = (GL.GL_RGBA, 4) if rgba else (GL.GL_RGB, 3)
        x0, y0, x1, y1 = (0, 0, width, height) if box is None else box
        w, h = x1 - x0, y1 - y0
        colour = np.empty((height, width, channels), dtype=np.uint8)
        colour[...] = np.asarray(clear[:channels]) * 255
        depth = np.zeros((height, width), dtype=np.float32) if read == "both" else None
        if not (w and h):
            return colour, depth
        # The rows of the box, top first (GL's rows are from the bottom).
        rows = slice(height - y1, height - y0)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, fb_ms)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, fb)
        if depth is not None and seg:
            GL.glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1,
                                 GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT,
                                 GL.GL_NEAREST)  # fmt: skip
        else:
            GL.glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1,
                                 GL.GL_COLOR_BUFFER_BIT, GL.GL_LINEAR)  # fmt: skip
            if depth is not None:
                GL.glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1,
                                     GL.GL_DEPTH_BUFFER_BIT, GL.GL_NEAREST)  # fmt: skip
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, fb)
        if depth is not None:
            buf = GL.glReadPixels(x0, y0, w, h, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
            depth[rows, x0:x1] = linear_depth(buf, w, h, z_near, z_far)
        buf = GL.glReadPixels(x0, y0, w, h, form, GL.GL_UNSIGNED_BYTE)
        colour[rows, x0:x1] = np.frombuffer(buf, dtype=np.uint8).reshape(h, w, channels)[::-1]
        return colour, depth

    def cover(a, b):
        """The least rectangle that holds rectangles ``a`` and ``b`` (:func:`drawn_box`)."""
        if a[2] <= a[0] or a[3] <= a[1]:
            return b
        if b[2] <= b[0] or b[3] <= b[1]:
            return a
        return (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))

    def plain(primitive) -> bool:
        """Whether a lean pass (``FarFacesRenderer._lean_draws``) may draw a primitive.

        An opaque, one-sided, filled mesh of triangles without textures (every part's): the
        GL state pyrender sets before each draw is then the same for all of them.
        """
        material = primitive.material
        return (primitive.mode != GLTF.POINTS and not material.tex_flags
                and material.alphaMode != "BLEND" and not material.doubleSided
                and not material.wireframe)  # fmt: skip

    class FarFacesRenderer(Renderer):
        _rgba = False
        #: Whether the camera's pose is a mirror image (:meth:`PyrenderRenderer._mirror_pass`).
        mirrored = False
        #: What the pass reads back: ``None`` as pyrender does, ``"colour"`` the colour
        #: alone (its depth ``None``), ``"both"`` the colour and the depth.
        read = None
        #: Whether the pass keeps the shadow map the previous pass drew (the same light and
        #: geometry).
        keep_shadow_map = False
        #: Which framebuffers the pass draws into (:meth:`_framebuffers`): 0 pyrender's.
        target = 0
        #: Whether the pass leaves its framebuffers to be read later: it returns a
        #: :class:`Pending` instead of its colour and depth.
        defer = False
        #: ``(n, 3)`` every vertex the pass draws, in the world (:func:`drawn_box`), if
        #: known: only the rectangle about them is then cleared, drawn and read back.
        points = None
        #: The rectangle (:func:`drawn_box`) the last lean forward pass cleared, drew and
        #: reads back; ``None``: the whole frame.
        _box: tuple[int, int, int, int] | None = None
        #: The colour that pass cleared its frame to.
        _clear: tuple = (0.0, 0.0, 0.0, 0.0)

        def _shadow_mapping_pass(self, scene, light_node, flags):
            if self.keep_shadow_map:
                return None
            GL.glFrontFace(GL.GL_CW)
            try:
                if not self._lean(scene, flags):
                    if light_node.light.shadow_texture is not None:  # drawn anywhere
                        light_node.light.shadow_texture._drawn_box = None
                    return super()._shadow_mapping_pass(scene, light_node, flags)
                # Only the texels the parts cover are drawn, and only those cleared that
                # this pass or the last one drew: every other texel is as a clear of the
                # whole map leaves it. The shading reads the map far from the parts too
                # (at a multisampled edge a fragment's position is extrapolated).
                texture = light_node.light.shadow_texture
                V, P = self._get_light_cam_matrices(scene, light_node, flags)
                box = drawn_box(self.points, P @ V, (texture.width, texture.height), 2)
                last = getattr(texture, "_drawn_box", None)
                with self._scissor(None if box is None or last is None else cover(box, last)):
                    self._configure_shadow_mapping_viewport(light_node.light, flags)
                    self._lean_draws(scene, flags, None, depth_only=True, light_node=light_node)
                texture._drawn_box = box
                return None
            finally:
                GL.glFrontFace(GL.GL_CCW)

        @staticmethod
        @contextlib.contextmanager
        def _scissor(box):
            """Clear and draw within ``box`` only (the whole target if ``None``)."""
            if box is None:
                yield
                return
            GL.glEnable(GL.GL_SCISSOR_TEST)
            GL.glScissor(box[0], box[1], box[2] - box[0], box[3] - box[1])
            try:
                yield
            finally:
                GL.glDisable(GL.GL_SCISSOR_TEST)

        def render(self, scene, flags, seg_node_map=None):
            self._rgba = bool(flags & RenderFlags.RGBA)
            if not self.mirrored:
                return super().render(scene, flags, seg_node_map)
            # A view through a mirror winds every face the other way.
            GL.glFrontFace(GL.GL_CW)
            try:
                return super().render(scene, flags, seg_node_map)
            finally:
                GL.glFrontFace(GL.GL_CCW)

        def _uniform(self, program, name, value):
            """``program.set_uniform(name, value)`` with the uniform's location kept.

            pyrender asks GL for the location at every call (a Python round trip through
            PyOpenGL each); the values go to GL through the same calls and conversions.
            """
            locations = self.__dict__.setdefault("_locations", {})
            loc = locations.get((program, name))
            if loc is None:
                loc = locations[program, name] = GL.glGetUniformLocation(program._program_id, name)
            if loc == -1:  # pyrender skips a name its shader lacks, as any value it cannot set
                return
            if isinstance(value, np.ndarray):
                if value.ndim == 1:
                    if np.issubdtype(value.dtype, np.unsignedinteger):
                        form, value = "u", value.astype(np.uint32)
                    elif np.issubdtype(value.dtype, np.integer):
                        form, value = "i", value.astype(np.int32)
                    else:
                        form, value = "f", value.astype(np.float32)
                    ShaderProgram._FUNC_MAP[(value.shape[0], form)](loc, 1, value)
                else:
                    ShaderProgram._FUNC_MAP[value.shape](loc, 1, GL.GL_TRUE, value)
            elif isinstance(value, float):
                GL.glUniform1f(loc, value)
            elif isinstance(value, int):
                GL.glUniform1i(loc, value)

        def _lean(self, scene, flags) -> bool:
            """Whether a pass of the frame's may be drawn by :meth:`_lean_draws`."""
            if self.read is None or flags & not_lean:
                return False
            if not all(plain(p) for node in scene.mesh_nodes for p in node.mesh.primitives):
                return False
            if any(node.mesh.is_transparent for node in scene.mesh_nodes):
                return False
            if flags & RenderFlags.SEG:
                return True
            n_lights = self._compute_max_n_lights(flags)
            kinds = (scene.directional_light_nodes, scene.spot_light_nodes,
                     scene.point_light_nodes)  # fmt: skip
            return all(len(k) <= m for k, m in zip(kinds, n_lights, strict=True))

        def _lean_draws(self, scene, flags, seg_node_map, *, depth_only=False, light_node=None):
            """Draw the scene's meshes as pyrender's pass does, its per-draw work done once.

            The same programs, uniforms, GL state, textures and draws in the same order as
            pyrender's forward pass (or, ``depth_only``, its shadow pass from ``light_node``):
            only what pyrender sets again before every primitive, to the same values (the
            camera, the lights, the shadow map in texture unit 0, the state of an opaque
            one-sided mesh: :func:`plain`), is set once per pass, and the uniforms'
            locations are kept. Each pixel and depth comes out the same.
            """
            seg = bool(flags & RenderFlags.SEG)
            if depth_only:
                V, P = self._get_light_cam_matrices(scene, light_node, flags)
                program_flags = ProgramFlags.NONE
            else:
                V, P = self._get_camera_matrices(scene)
                program_flags = ProgramFlags.USE_MATERIAL
            cam_pos = scene.get_pose(scene.main_camera_node)[:3, 3]
            GL.glEnable(GL.GL_CULL_FACE)
            GL.glEnable(GL.GL_BLEND)
            GL.glCullFace(GL.GL_BACK)
            GL.glBlendFunc(GL.GL_ONE, GL.GL_ZERO)
            GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
            GL.glDisable(GL.GL_PROGRAM_POINT_SIZE)
            uniform = self._uniform
            program, ready, programs = None, set(), {}
            for node in self._sorted_mesh_nodes(scene):
                mesh = node.mesh
                if not mesh.is_visible:
                    continue
                if seg:
                    if node not in seg_node_map:
                        continue
                    color = seg_node_map[node]
                    if not isinstance(color, (list, tuple, np.ndarray)):
                        color = np.repeat(color, 3)
                    else:
                        color = np.asanyarray(color)
                    color = color / 255.0
                pose = scene.get_pose(node)
                for primitive in mesh.primitives:
                    key = (primitive.buf_flags, type(primitive.material))
                    if key not in programs:
                        programs[key] = self._get_primitive_program(primitive, flags, program_flags)
                    if programs[key] is not program:
                        program = programs[key]
                        program._bind()
                    if program not in ready:
                        ready.add(program)
                        uniform(program, "V", V)
                        uniform(program, "P", P)
                        uniform(program, "cam_pos", cam_pos)
                        if not (seg or depth_only):
                            self._lean_lighting(scene, program, flags)
                    if seg:
                        uniform(program, "color", color)
                    uniform(program, "M", pose)
                    primitive._bind()
                    if not (seg or depth_only):
                        material = primitive.material
                        uniform(program, "material.emissive_factor", material.emissiveFactor)
                        uniform(program, "material.base_color_factor", material.baseColorFactor)
                        uniform(program, "material.metallic_factor", material.metallicFactor)
                        uniform(program, "material.roughness_factor", material.roughnessFactor)
                    n_instances = 1 if primitive.poses is None else len(primitive.poses)
                    if primitive.indices is not None:
                        GL.glDrawElementsInstanced(
                            primitive.mode, primitive.indices.size, GL.GL_UNSIGNED_INT,
                            ctypes.c_void_p(0), n_instances,
                        )  # fmt: skip
                    else:
                        GL.glDrawArraysInstanced(
                            primitive.mode, 0, len(primitive.positions), n_instances
                        )
                    primitive._unbind()
            if program is not None:
                program._unbind()
            GL.glFlush()

        def _lean_lighting(self, scene, program, flags):
            """The lights' uniforms as pyrender's ``_bind_lighting`` sets them, once a pass."""
            uniform = self._uniform
            uniform(program, "ambient_light", scene.ambient_light)
            uniform(program, "n_directional_lights", len(scene.directional_light_nodes))
            uniform(program, "n_spot_lights", len(scene.spot_light_nodes))
            uniform(program, "n_point_lights", len(scene.point_light_nodes))
            counts = {PointLight: 0, SpotLight: 0, DirectionalLight: 0}
            for n in scene.light_nodes:
                light = n.light
                pose = scene.get_pose(n)
                kind = next(k for k in counts if isinstance(light, k))
                if kind is PointLight:
                    b = f"point_lights[{counts[kind]}]."
                    shadow = bool(flags & RenderFlags.SHADOWS_POINT)
                    uniform(program, b + "position", pose[:3, 3])
                elif kind is SpotLight:
                    b = f"spot_lights[{counts[kind]}]."
                    shadow = bool(flags & RenderFlags.SHADOWS_SPOT)
                    las = 1.0 / max(0.001, np.cos(light.innerConeAngle)
                                    - np.cos(light.outerConeAngle))  # fmt: skip
                    lao = -np.cos(light.outerConeAngle) * las
                    uniform(program, b + "direction", -pose[:3, 2])
                    uniform(program, b + "position", pose[:3, 3])
                    uniform(program, b + "light_angle_scale", las)
                    uniform(program, b + "light_angle_offset", lao)
                else:
                    b = f"directional_lights[{counts[kind]}]."
                    shadow = bool(flags & RenderFlags.SHADOWS_DIRECTIONAL)
                    uniform(program, b + "direction", -pose[:3, 2])
                counts[kind] += 1
                uniform(program, b + "color", light.color)
                uniform(program, b + "intensity", light.intensity)
                if shadow:
                    if kind is PointLight:
                        raise NotImplementedError("Point light shadows not implemented")
                    # Texture unit 0, as pyrender's allocation starts again at every draw.
                    GL.glActiveTexture(GL.GL_TEXTURE0)
                    light.shadow_texture._bind()
                    uniform(program, b + "shadow_map", 0)
                    V, P = self._get_light_cam_matrices(scene, n, flags)
                    uniform(program, b + "light_matrix", P.dot(V))

        def _forward_pass(self, scene, flags, seg_node_map=None):
            if not self._lean(scene, flags):
                return super()._forward_pass(scene, flags, seg_node_map)
            self._configure_forward_pass_viewport(flags)
            offscreen = bool(flags & RenderFlags.OFFSCREEN)
            if offscreen and self.target:
                GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._framebuffers()[0])
            if flags & RenderFlags.SEG:
                self._clear = (0.0, 0.0, 0.0, 1.0)
                seg_node_map = {} if seg_node_map is None else seg_node_map
            else:
                self._clear = tuple(float(c) for c in scene.bg_color)
            GL.glClearColor(*self._clear)
            # Offscreen, only the rectangle about the parts is cleared, drawn and read back
            # (:meth:`_read_main_framebuffer`): no fragment falls outside it, where the
            # frame keeps its clear colour (0 or 1 in each channel, exactly 0 or 255 in
            # bytes) and depth.
            self._box = None
            if offscreen and all(c in (0.0, 1.0) for c in self._clear):
                V, P = self._get_camera_matrices(scene)
                size = (self.viewport_width, self.viewport_height)
                self._box = drawn_box(self.points, P @ V, size, 2)
            with self._scissor(self._box):
                GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
                if flags & RenderFlags.SEG:
                    GL.glDisable(GL.GL_MULTISAMPLE)
                else:
                    GL.glEnable(GL.GL_MULTISAMPLE)
                self._lean_draws(scene, flags, seg_node_map)
            if offscreen:
                return self._read_main_framebuffer(scene, flags)
            return None

        def _framebuffers(self):
            """The multisampled framebuffer the pass draws into and the one it resolves to.

            pyrender's for :attr:`target` 0, others of the same kind (made once, at the
            viewport's size) for the others.
            """
            if not self.target:
                return self._main_fb_ms, self._main_fb
            size = (self.viewport_width, self.viewport_height)
            made = self.__dict__.setdefault("_targets", {})
            if self.target in made and made[self.target][0] != size:
                self._delete_target(self.target)
            if self.target not in made:
                buffers = [int(b) for b in GL.glGenRenderbuffers(4)]
                for buffer, form, samples in zip(
                    buffers, (GL.GL_RGBA, GL.GL_DEPTH_COMPONENT24) * 2, (4, 4, 0, 0),
                    strict=True,
                ):  # fmt: skip
                    GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, buffer)
                    if samples:
                        GL.glRenderbufferStorageMultisample(GL.GL_RENDERBUFFER, samples, form,
                                                            *size)  # fmt: skip
                    else:
                        GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, form, *size)
                fbs = [int(GL.glGenFramebuffers(1)) for _ in range(2)]
                for fb, (colour, depth) in zip(fbs, (buffers[:2], buffers[2:]), strict=True):
                    GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, fb)
                    GL.glFramebufferRenderbuffer(GL.GL_DRAW_FRAMEBUFFER, GL.GL_COLOR_ATTACHMENT0,
                                                 GL.GL_RENDERBUFFER, colour)  # fmt: skip
                    GL.glFramebufferRenderbuffer(GL.GL_DRAW_FRAMEBUFFER, GL.GL_DEPTH_ATTACHMENT,
                                                 GL.GL_RENDERBUFFER, depth)  # fmt: skip
                made[self.target] = (size, fbs, buffers)
            return tuple(made[self.target][1])

        def _delete_target(self, target):
            _, fbs, buffers = self.__dict__.get("_targets", {}).pop(target)
            GL.glDeleteFramebuffers(len(fbs), fbs)
            GL.glDeleteRenderbuffers(len(buffers), buffers)

        def delete(self):
            for target in list(self.__dict__.get("_targets", {})):
                self._delete_target(target)
            super().delete()

        def _read_main_framebuffer(self, scene, flags):
            if self.read is None or sys.platform == "darwin" or flags & RenderFlags.DEPTH_ONLY:
                return super()._read_main_framebuffer(scene, flags)
            camera = scene.main_camera_node.camera
            pending = functools.partial(
                resolve, *self._framebuffers(), (self.viewport_width, self.viewport_height),
                self._box, self._clear, self.read, bool(flags & RenderFlags.RGBA),
                bool(flags & RenderFlags.SEG), camera.znear, camera.zfar,
            )  # fmt: skip
            return Pending(pending) if self.defer else pending()

        def read_depth_buf(self):
            if self.read is None:
                return super().read_depth_buf()
            if self.read == "colour":
                return None
            width, height = self.viewport_width, self.viewport_height
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
            GL.glReadBuffer(GL.GL_FRONT)
            buf = GL.glReadPixels(0, 0, width, height, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
            return linear_depth(buf, width, height, self._latest_znear, self._latest_zfar)

        def read_color_buf(self):
            if not self._rgba:
                return super().read_color_buf()
            width, height = self.viewport_width, self.viewport_height
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
            GL.glReadBuffer(GL.GL_FRONT)
            buf = GL.glReadPixels(0, 0, width, height, GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
            return np.flip(np.frombuffer(buf, dtype=np.uint8).reshape(height, width, 4), axis=0)

    return FarFacesRenderer


class Pending:
    """A pass drawn and not yet read back: ``read()`` gives its colour and depth.

    Reading a pass waits for GL to finish drawing it; the frame draws its passes into
    framebuffers of their own (:func:`_far_faces_renderer`) and reads them after the last,
    so GL draws one while the next is sent. It must be read in its renderer's context.
    """

    def __init__(self, read) -> None:
        self.read = read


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


#: The mirror in the water plane, ``z -> -z``.
_MIRROR = np.diag([1.0, 1.0, -1.0, 1.0])
#: Heights (m) within which a part's mirror image lies in the water plane itself.
_IN_PLANE = 0.005
#: Tables of the camera alone (rays, view terms, the water's, the smear) a renderer keeps
#: before it starts again: more means cameras that move every scene.
_CAMERA_TABLES = 64


def _world_points(mesh, poses: np.ndarray) -> np.ndarray:
    """``(k * n, 3)`` the ``n`` vertices of a pyrender ``mesh`` at each of ``poses``."""
    vertices = np.concatenate([p.positions for p in mesh.primitives]).astype(float)
    moved = vertices @ poses[:, :3, :3].transpose(0, 2, 1) + poses[:, None, :3, 3]
    return moved.reshape(-1, 3)


def _slope_kernel(elevation: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray] | None:
    """The share of each row's reflected light that comes from each band of rows.

    The waves tilt the ray each pixel reflects by a Gaussian angle of deviation ``sigma``
    in elevation; row ``r'`` covers the elevations between its edges (halfway to its
    neighbours) of the camera's rays ``elevation`` (radians, a row each, top first). The
    source rows are taken in bands of about a third of ``sigma`` (one row where that is
    less), whose light is spread as their mean row's: returns each band's first row and
    ``(h, bands)`` the shares, of the band's mean row, each row receives; ``None`` where
    ``sigma`` is under a third of a row, too little to smear.
    """
    from scipy.special import ndtr

    h = len(elevation)
    spacing = float(np.abs(np.diff(elevation)).mean()) if h > 1 else 1.0
    if sigma < spacing / 3.0 or h < 2:
        return None
    mid = 0.5 * (elevation[1:] + elevation[:-1])
    edges = np.concatenate([[2 * elevation[0] - mid[0]], mid, [2 * elevation[-1] - mid[-1]]])
    rows = max(1, int(sigma / spacing / 3.0))
    starts = np.arange(0, h, rows)
    bounds = edges[np.append(starts, h)]
    cdf = ndtr((bounds[None, :] - elevation[:, None]) / sigma)
    counts = np.diff(np.append(starts, h))
    return starts, np.abs(np.diff(cdf, axis=1)) / counts[None, :]


def _dome_on_faces(basis: np.ndarray, at: np.ndarray, dome, tables) -> np.ndarray:
    """The dome's light on faces: their normals' harmonics ``basis`` by the parts' ``tables``.

    Each spectrum's irradiance at the normal times the part's (code ``at``) response to it,
    summed (matrix-vector products: a (m, 9) @ (9, 3) product is many times slower in BLAS).
    """
    total = sum(by_channel((basis @ sh)[:, None], _rows(table, at))
                for sh, table in zip(dome.sh[0], tables, strict=True))  # fmt: skip
    return cast("np.ndarray", total)  # one term at least: never sum's start, 0


def wave_blur(mss: float) -> float:
    """Deviation (radians) of the elevation of a ray reflected by waves of slope ``mss``.

    A facet tilted by a slope ``s`` in the plane of incidence turns the reflected ray by
    ``2 atan(s)``, about ``2 s``; the slopes along one direction have variance ``mss / 2``
    (isotropic Gaussian slopes, Cox and Munk 1954), so the reflection is spread in elevation
    by ``2 sqrt(mss / 2) = sqrt(2 mss)``. Tilts across the plane turn it much less at the
    low views of a boat's camera and are not modelled.
    """
    return math.sqrt(2.0 * max(float(mss), 0.0))


def _sea_light(scene: Scene, pipe: CameraPipeline) -> SeaLight:
    """The background's terms of one scene (:func:`~colourgym.render._background.SeaLight`)."""
    from colourgym.scene._batch import SceneBatch

    return SeaLight.of_batch(SceneBatch.from_scenes([scene]), pipe.response)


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
    threads
        Threads a frame of :data:`THREADED_PIXELS` or more takes (``1`` or ``2``; the
        default ``None``: 2): the second computes what the first does not wait for (the
        noise's draws, the reflections, half the camera's bands), the same frame in 15-25 %
        less wall time from 480x360 up (a few per cent at 320x240) for about the same CPU
        time. ``1`` where other processes render beside it on every core. Smaller frames
        take one.
    """

    #: Whether the frame's passes are drawn each into framebuffers of its own and read
    #: after the last (:class:`Pending`); if not, each is read as soon as it is drawn.
    _pipelined = True

    def __init__(
        self,
        width: int = 160,
        height: int = 120,
        camera: CameraModel = CameraModel(),
        threads: int | None = None,
    ) -> None:
        self.width, self.height = int(width), int(height)
        if threads not in (None, 1, 2) or isinstance(threads, bool):
            raise ColourGymError(f"threads must be 1, 2 or None (2), got {threads!r}")
        self.threads = 2 if threads is None else int(threads)
        self.pipeline = CameraPipeline(camera)
        self.platform = select_platform()
        self._pyrender = require("pyrender", "pyrender-maintained")
        self._renderer: Any = None  # a pyrender.OffscreenRenderer once opened
        self._meshes: dict[tuple[str, bool], object] = {}
        self._rays: dict[tuple, Any] = {}
        self._tables_lock = threading.RLock()
        self._stage_nodes = None
        self._points: np.ndarray | None = None  # every vertex of the last scene built
        # The last passes' codes and depth at sea, the pixels left above the waterline and
        # their heights (:meth:`_drawn_of`).
        self._drawn: tuple[CameraPose, np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        # What the last frame at sea adds to its smooth background, which the meter does
        # not read (:meth:`_metered`), and the scene it belongs to.
        self._unmetered = Unmetered.none(self.width)
        self._unmetered_scene: Scene | None = None
        # The second thread of large frames and the noise's draws it makes (:meth:`_frame`).
        self._pool: Any = None
        self._normals: np.ndarray | None = None

    @property
    def backend(self) -> str:
        """``"pyrender/<platform>"``."""
        return f"pyrender/{self.platform}"

    def _mesh(self, shape: str, glossy: bool = False):
        key = (shape, glossy)
        if key not in self._meshes:
            pr = self._pyrender
            geom = unit_mesh(shape)
            material = pr.MetallicRoughnessMaterial(
                baseColorFactor=(1.0, 1.0, 1.0, 1.0),
                metallicFactor=0.0,
                roughnessFactor=_GLOSSY_ROUGHNESS if glossy else 1.0,
            )
            smooth = shape in ("sphere",)
            self._meshes[key] = pr.Mesh.from_trimesh(geom, material=material, smooth=smooth)
        return self._meshes[key]

    def _stage(self):
        """The persistent pyrender scene: the lights and the camera stay, meshes change.

        The lights are drawn in one pass, each in its own colour channel: the sun is a red
        directional light with a shadow map, the sky a green point light high overhead (its
        rays are vertical to within 1e-4 rad over the scene), the water a blue one as far
        below, plus green and blue ambient light. With white materials the red channel is
        then the sun's shading, the green ``(1 + max(n_z, 0)) / 2`` and the blue
        ``(1 + max(-n_z, 0)) / 2``; their difference gives each surface's view of the sky
        and of the water.
        """
        if self._stage_nodes is None:
            pr = self._pyrender
            prs = pr.Scene(
                bg_color=(0.0, 0.0, 0.0, 0.0), ambient_light=(0.0, _HALF * 0.5, _HALF * 0.5)
            )
            sun = prs.add(pr.DirectionalLight(color=(1.0, 0.0, 0.0), intensity=_INTENSITY))
            for z, channel in ((_SKY_HEIGHT, (0.0, 1.0, 0.0)), (-_SKY_HEIGHT, (0.0, 0.0, 1.0))):
                pose = np.eye(4)
                pose[2, 3] = z
                prs.add(
                    pr.PointLight(color=channel, intensity=_INTENSITY * 0.5 * _SKY_HEIGHT**2),
                    pose=pose,
                )
            cam = prs.add(pr.PerspectiveCamera(yfov=1.0, znear=0.05, zfar=500.0))
            self._stage_nodes = (prs, sun, cam)
        return self._stage_nodes

    def _build(self, scene: Scene):
        prs, light_node, cam_node = self._stage()
        for node in list(prs.mesh_nodes):
            prs.remove_node(node)
        seg_map, glossy = {}, []
        poses: dict[str, list[np.ndarray]] = {}
        for code, part, pose, _, _ in scene_parts(scene):
            node = prs.add(self._mesh(part.shape), pose=pose)
            seg_map[node] = (code & 255, code >> 8, 0)
            poses.setdefault(part.shape, []).append(pose)
            if part.gloss > 0:
                glossy.append((node, part, pose))
        # Every vertex drawn, in the world (the glossy meshes' are the matte ones'): what
        # bounds each pass's rectangle (:func:`_far_faces_renderer`).
        self._points = np.concatenate(
            [_world_points(self._mesh(shape), np.asarray(p)) for shape, p in poses.items()]
            or [np.zeros((0, 3))]
        )
        cam = scene.camera
        cam_node.camera.yfov = cam.yfov
        cam_node.camera.aspectRatio = cam.width / cam.height
        prs.set_pose(cam_node, look_at(cam.position, cam.target))
        return prs, seg_map, light_node, glossy

    def _passes(self, scene: Scene):
        """The GL passes of ``scene``: its shading, its parts' codes, normals and depth.

        Returns the sun's, the sky's and the water's shading and the glossy pass's sun
        (``None`` without one), each ``(h, w)`` as pyrender encodes it (8 bits, gamma; the
        compositing takes them to linear at the pixels it draws: :func:`_linear`), the codes,
        the depth, the normals and the mirror pass (:meth:`_mirror_pass`; ``None`` in a room).
        """
        pr = self._pyrender
        cam = scene.camera
        if (cam.width, cam.height) != (self.width, self.height):
            raise ColourGymError(
                f"scene camera is {cam.width}x{cam.height} but the renderer is "
                f"{self.width}x{self.height}; make the renderer at the scenario's size"
            )
        if self._renderer is None:
            self._open()
        prs, seg_map, light_node, glossy = self._build(scene)
        if not seg_map:  # nothing to draw: only water and sky (or the wall)
            zeros = np.zeros((self.height, self.width), dtype=np.uint8)
            return (zeros, zeros, zeros, None, zeros.astype(np.int64), zeros.astype(np.float32),
                    None, None)  # fmt: skip
        flags = pr.RenderFlags
        sun = next(light for light in scene.lights if light.kind == "sun")
        prs.set_pose(light_node, _light_pose(sun.direction))
        # Each pass into framebuffers of its own, read after the last is drawn (Pending).
        # Sky: (1 + max(n_z, 0)) / 2 of the zenith irradiance on a white surface, half from
        # straight above, half ambient: a Lambertian sky without occlusion.
        shade = self._gl_pass(prs, flags.SHADOWS_DIRECTIONAL, depth=False, target=0)
        # The parts' codes in red and green, their world normals in blue and alpha.
        seg = self._gl_pass(prs, flags.SEG | flags.RGBA, seg_map, target=1)
        at_sea = scene.environment != "room"
        mirror = self._mirror_pass(scene, prs, seg_map, self._stage()[2]) if at_sea else None
        shade_img = self._read(shade)[0]
        seg_img, depth = self._read(seg)
        if mirror is not None:
            mirror = self._mirror_codes(*self._read(mirror))
        code = _codes(seg_img)
        depth = depth.astype(np.float32, copy=False)  # (it is: read back as such)
        if at_sea:
            # The waterline: what lies below z = 0 is under the water's surface, which the
            # ray meets first; the pixel shows the water (the background's).
            drawn = np.flatnonzero(code)
            height = self._height_of(cam, depth, drawn)
            below = height < 0.0
            code.ravel()[drawn[below]] = 0
            depth.ravel()[drawn[below]] = 0.0
            # The pixels left and their heights, which the compositing takes again
            # (:meth:`_drawn_of`).
            self._drawn = (cam, code, depth, drawn[~below], height[~below])
        sun_shade, sky_shade, water_shade = shade_img[..., 0], shade_img[..., 1], shade_img[..., 2]
        gloss_sun = None
        if glossy and sun.irradiance > 0:
            # The sun's highlights: the same pass with glossy parts drawn glossy, minus the
            # matte pass, leaves the specular term (the light's colour, not the paint's).
            for node, part, pose in glossy:
                prs.remove_node(node)
                prs.add(self._mesh(part.shape, glossy=True), pose=pose)
            # The same light on the same shapes: the same shadow map as the matte pass's.
            gloss_img = self._gl_pass(prs, flags.SHADOWS_DIRECTIONAL, depth=False, shadows=False)
            gloss_sun = gloss_img[..., 0]
        normals = seg_img[..., 2:4]
        return sun_shade, sky_shade, water_shade, gloss_sun, code, depth, normals, mirror

    def _gl_pass(self, prs, flags, seg_map=None, *, depth=True, shadows=True, target=None):
        """One of the frame's GL passes: its colour and depth, or its colour (not ``depth``).

        Read back as the frame needs it (:func:`_far_faces_renderer`); without ``shadows``
        the pass keeps the shadow map the last one drew. With a ``target`` (which of the
        renderer's framebuffers it draws into) it is drawn only: it returns what
        :meth:`_read` reads, ``(colour, depth)`` (the depth ``None`` without ``depth``).
        """
        gl = self._renderer._renderer
        gl.read, gl.keep_shadow_map = ("both" if depth else "colour"), not shadows
        later = target is not None
        gl.points, gl.target, gl.defer = self._points, target or 0, later
        if not self._pipelined:
            gl.target, gl.defer = 0, False
        try:
            out = self._renderer.render(prs, flags=flags, seg_node_map=seg_map)
        finally:
            gl.read, gl.keep_shadow_map, gl.points = None, False, None
            gl.target, gl.defer = 0, False
        return out if depth or later else out[0]

    def _read(self, drawn):
        """The colour and depth of a pass :meth:`_gl_pass` drew (read now, if pending)."""
        if not isinstance(drawn, Pending):
            return drawn  # a platform without framebuffers reads at once
        platform = self._renderer._platform
        platform.make_current()
        try:
            return drawn.read()
        finally:
            platform.make_uncurrent()

    def _mirror_pass(self, scene: Scene, prs, seg_map, cam_node):
        """The parts' mirror images in the water plane: their codes, normals and depth.

        The parts are drawn once more, in a segmentation pass, from the camera's own mirror
        image in z = 0: its view of a point is the camera's view of the point's mirror
        image, so each camera ray that goes on through the water plane meets what its
        reflection off calm water would. The mirror turns the faces' winding, so the pass
        takes clockwise faces for the front ones, and the shader's normals are the parts'
        own, unmirrored. The images of parts' underwater pieces come
        out above the plane and are dropped in :meth:`_reflection` (their depth says where
        they lie). Returns the pass drawn, to :meth:`_read` (its framebuffers its own), and
        :meth:`_mirror_codes` then gives the codes, the octahedral normals and the depth.
        """
        flags = self._pyrender.RenderFlags
        pose = prs.get_pose(cam_node)
        prs.set_pose(cam_node, _MIRROR @ pose)
        self._renderer._renderer.mirrored = True
        try:
            return self._gl_pass(prs, flags.SEG | flags.RGBA, seg_map, target=2)
        finally:
            self._renderer._renderer.mirrored = False
            prs.set_pose(cam_node, pose)

    @staticmethod
    def _mirror_codes(seg_img, depth):
        """The mirror pass's codes, octahedral normals and depth from what it read back."""
        return _codes(seg_img), seg_img[..., 2:4], depth.astype(np.float32, copy=False)

    def _drawn_of(self, camera: CameraPose, code: np.ndarray, depth: np.ndarray, n_codes: int):
        """The pixels of ``code`` that a part covers (flat), and their heights if known.

        As ``np.flatnonzero(np.minimum(code, n_codes - 1))``; the passes' own (and the
        heights they found at them, :meth:`_height_of` of ``depth``) where ``code`` and
        ``depth`` are the last passes' of ``camera`` (the minimum keeps every code above 0
        so).
        """
        if self._drawn is not None and n_codes > 1:
            last_camera, last_code, last_depth, drawn, heights = self._drawn
            if code is last_code and depth is last_depth and camera == last_camera:
                return drawn, heights
        return np.flatnonzero(np.minimum(code, n_codes - 1)), None

    def _height_of(self, camera: CameraPose, depth: np.ndarray, at: np.ndarray) -> np.ndarray:
        """The height z of what pixels ``at`` (flat indices) show at ``depth`` along the view.

        Only at the pixels asked for (those a part covers, a small share of most frames).
        """
        rays = self._camera_rays(camera).reshape(-1, 3)
        along = self._view_terms(camera)[0].ravel()
        return camera.position[2] + rays[at, 2] * (depth.ravel()[at] / along[at])

    def render(self, scene: Scene, rng: np.random.Generator | None = None) -> Frame:
        """Render ``scene``; ``rng`` (the render stream) draws sensor noise, none if ``None``."""
        return self._frame(scene, self._passes(scene), rng)[0]

    def _frame(self, scene: Scene, passes, rng) -> tuple[Frame, np.ndarray, float]:
        """The frame of ``passes``: compositing, then the camera (:meth:`_finish`).

        From :data:`THREADED_PIXELS` up (unless :attr:`threads` is 1), a second thread
        makes the sensor noise's normal draws while the parts are composited (the same draws
        from ``rng``, in the same order, as the camera would make them: nothing else draws
        from it in between), then the parts' reflections while the background at sea is
        computed, and the camera's bands are shared between the two threads: the same
        frame, in less wall time where a second core is free. Below it, one thread does all.
        """
        pool, normals = self._beside(passes, rng)
        try:
            composed = self._compose(scene, passes, pool=pool)
            return self._finish(scene, composed, rng, normals=normals, pool=pool)
        finally:
            if normals is not None:
                normals.result()  # drawn, whatever happened: the stream is the caller's again

    def _beside(self, passes, rng):
        """The second thread of the frame of ``passes`` and the noise's draws it is making.

        ``(pool, normals)``: the thread pool (``None`` for a frame below
        :data:`THREADED_PIXELS` or with :attr:`threads` 1) and the future of the draws from
        ``rng`` (``None`` without a pool or without noise), to be awaited whatever happens.
        """
        h, w = passes[4].shape
        if h * w < THREADED_PIXELS or self.threads == 1:
            return None, None
        pool = self._threads()
        if rng is None:
            return pool, None
        if self._normals is None or self._normals.shape != (h, w, 3):
            self._normals = np.empty((h, w, 3))
        return pool, pool.submit(rng.standard_normal, out=self._normals)

    def _threads(self):
        """The renderer's second thread (:meth:`_frame`), started at its first large frame."""
        if self._pool is None:
            from concurrent.futures import ThreadPoolExecutor

            self._pool = ThreadPoolExecutor(1, thread_name_prefix="colourgym-frame")
        return self._pool

    def _finish(self, scene: Scene, composed, rng, normals=None,
                pool=None) -> tuple[Frame, np.ndarray, float]:  # fmt: skip
        """The camera on a raw image: the frame, its white-balance gains and exposure.

        ``normals``: the noise's draws from ``rng``, being made (a future, :meth:`_beside`),
        awaited once the camera has metered; ``pool``: the frame's second thread, which
        takes half the meter's highlight and of the camera's bands, if any.
        """
        raw, masks, named, depth = composed
        pipe = self.pipeline
        sun = next(light for light in scene.lights if light.kind == "sun")
        sky = next(light for light in scene.lights if light.kind == "sky")
        indoors = scene.environment == "room"
        mode = pipe.exposure_mode_for(indoors)
        if pipe.metered(indoors) or pipe.frame_white_balance:
            # Only what this camera reads: the statistics it does not take are whole passes
            # over the frame.
            metered = self._metered(scene, raw, depth)
            means = pipe.frame_means(metered, pipe.frame_statistics(indoors), pool)
        if pipe.metered(indoors):
            scale = float(pipe.frame_exposure(means, mode))
        else:
            scale = pipe.exposure_scale(sun, sky, indoors)
        if pipe.frame_white_balance:
            gains = pipe.frame_gains(means)
        else:
            gains = pipe.gains(illuminant=scene.illuminant())
        if normals is not None:
            rng, normals = None, normals.result()
        image = pipe.frame8(raw, scale, gains, rng, normals=normals, executor=pool)
        frame = Frame(
            image=image, masks=masks, named_masks=named, depth=depth, backend=self.backend
        )
        return frame, gains, scale

    def _metered(self, scene: Scene, raw: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """The raw frame as the meter and white balance read it.

        Without the sun's disc, and with the glint smooth instead of sparkling (what
        :func:`~colourgym.render._background.sea_frame` returned for ``scene``, through the
        fog as the frame is). The disc's few pixels saturate the sensor at any exposure a
        frame is metered to: a meter reading the sensor sees them at full scale, which
        weighs nothing beside the rest of the frame, where their raw signal (thousands of
        times the sky's) would rule it. The sparkle moves with the waves from one frame to
        the next (capillary waves live for tenths of a second), and a camera's exposure and
        white balance settle over many frames: they see the glint's mean.
        """
        if self._unmetered_scene is not scene or not self._unmetered.any():
            return raw
        transmission = None
        if scene.fog_density > 0:
            d = depth / self._view_terms(scene.camera)[0]
            transmission = np.exp(-scene.fog_density * np.where(d > 0, d, np.inf))
        return self._unmetered.removed_from(raw, transmission)

    def raw(
        self, scene: Scene, *, light: bool = False
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The camera's raw signal of ``scene`` before exposure, ``(h, w, 3)``, with the masks.

        Returns the raw image, the object masks, the named-part masks and the depth. With
        ``light`` the raw image is the light on each surface instead: what a matte white
        in the same place, turned the same way, would give (no highlight, no glow, no fog),
        and 0 where no object is drawn.
        """
        return self._compose(scene, self._passes(scene), white=light)

    def render_with_light(
        self, scene: Scene, rng: np.random.Generator | None = None
    ) -> tuple[Frame, np.ndarray]:
        """:meth:`render`, and the light on each pixel's surface as the frame shows it.

        The light is ``(h, w, 3)`` in the frame's linear RGB (through the same exposure,
        white balance and colour correction as the image, unclipped, unencoded): what a
        matte white in that pixel's place would be; ``nan`` where no object is drawn. It is
        the truth illuminant estimators are scored against.
        """
        passes = self._passes(scene)
        frame, gains, scale = self._frame(scene, passes, rng)
        white = self._compose(scene, passes, white=True)[0] * scale
        linear = self.pipeline.to_linear_srgb(white, gains)
        drawn = cast("np.ndarray", frame.masks.any(axis=0))
        return frame, np.where(drawn[..., None], linear, np.nan)

    def _compose(self, scene: Scene, passes, *, white: bool = False, pool=None):
        """The raw image from the shading passes (``white``: of a matte white everywhere).

        The parts' light is composited at the pixels they cover only (by flat index, a small
        share of most frames), the rest is the background's. With ``pool`` (a thread pool
        of one) the parts' reflections in the water are computed there, beside the
        background at sea.
        """
        sun_pass, sky_pass, water_pass, gloss_pass, code, depth, normals, mirror = passes
        sun = next(light for light in scene.lights if light.kind == "sun")
        sky = next(light for light in scene.lights if light.kind == "sky")
        water_light = next((light for light in scene.lights if light.kind == "water"), None)
        pipe = self.pipeline
        h, w = code.shape
        ones = np.ones_like(sun.spd)

        # Each part's spectral response to each light, and its emission, as tables indexed
        # by the segmentation code; each pixel then scales them by its shading.
        parts = scene_parts(scene)
        n = len(scene.objects)
        n_codes = 1 + max((c for c, *_ in parts), default=0)
        refl = np.zeros((n_codes, ones.shape[0]))
        emission = np.zeros((n_codes, ones.shape[0]))
        gloss = np.zeros(n_codes)
        owner = np.full(n_codes, -1)
        is_named = np.zeros(n_codes, dtype=bool)
        for c, part, _, k, part_named in parts:
            refl[c], gloss[c], owner[c], is_named[c] = (
                part.surface.reflectance,
                part.gloss,
                k,
                part_named,
            )
            if part.emission is not None:
                emission[c] = part.emission
        # The pixels the parts cover (flat indices), and their codes.
        drawn, heights = self._drawn_of(scene.camera, code, depth, n_codes)
        code = np.minimum(code, n_codes - 1)
        at = code.ravel()[drawn]
        wet_codes = not white and scene.environment != "room"
        if white:
            refl[1:], emission[:], gloss_pass = 1.0, 0.0, None
        elif wet_codes:
            # The wet band above the waterline: each part's code plus n_codes is its paint
            # under a film of water (:mod:`~colourgym.render._water`).
            refl = np.concatenate([refl, wet_reflectance(refl)])
            emission, gloss = np.tile(emission, (2, 1)), np.tile(gloss, 2)
            owner, is_named = np.tile(owner, 2), np.tile(is_named, 2)
            if heights is None:
                heights = self._height_of(scene.camera, depth, drawn)
            at = np.where(wet(heights), at + n_codes, at)
        sun_shade, sky_shade, water_shade = (_linear(p.ravel()[drawn])
                                             for p in (sun_pass, sky_pass, water_pass))  # fmt: skip
        if water_light is not None:
            # Each surface's view of the sky, (1 + n_z) / 2, and of the water, (1 - n_z) / 2:
            # the two channels share their ambient half.
            sky_shade, water_shade = sky_shade - water_shade + 0.5, water_shade - sky_shade + 0.5
        sun_table = sun.irradiance * pipe.raw(refl, sun.spd)
        emit_table = pipe.raw(ones, emission) if emission.any() else None
        part_raw = by_channel(sun_shade[:, None], _rows(sun_table, at))
        dome = scene.sky_dome
        domed = dome is not None and bool(dome.domed[0])
        # The parts' response to each of the dome's spectra, or to the isotropic sky: the
        # image's faces and their reflections both take them.
        dome_tables = (
            [pipe.raw(refl, b) for b in dome.spectra[0]] if domed and dome is not None else None
        )
        sky_table = None if domed else sky.irradiance * pipe.raw(refl, sky.spd)
        if domed and normals is not None:
            # Each face lit by the part of the dome it faces: the dome's irradiance at the
            # pixel's normal (its three spectra's harmonics), unshadowed as the isotropic
            # sky was; parts only, the rest is the background's.
            index = _code_index(normals, drawn)
            part_raw += _dome_on_faces(_rows(_sh_of_codes(), index), at, dome, dome_tables)
        else:
            # The isotropic sky, (1 + n_z) / 2 (or (1 + max(n_z, 0)) / 2 without water).
            if sky_table is None:
                sky_table = sky.irradiance * pipe.raw(refl, sky.spd)
            part_raw += by_channel(sky_shade[:, None], _rows(sky_table, at))
        water_table = None
        if water_light is not None and water_light.irradiance > 0:
            water_table = water_light.irradiance * pipe.raw(refl, water_light.spd)
            part_raw += by_channel(water_shade[:, None], _rows(water_table, at))
        if emit_table is not None:
            part_raw += _rows(emit_table, at)
        tables = (refl, sun_table, emit_table, water_table, owner, n_codes if wet_codes else 0,
                  dome_tables, sky_table)  # fmt: skip
        if gloss_pass is not None:
            # The sun's highlights: the glossy pass less the matte one leaves the specular
            # term (the light's colour, not the paint's).
            specular = np.clip(_linear(gloss_pass.ravel()[drawn]) - sun_shade, 0.0, None)
            white_sun = sun.irradiance * pipe.raw(ones, sun.spd)
            part_raw += by_channel((gloss[at] * specular)[:, None], white_sun)
        # The masks, set at the pixels of each object's parts (props belong to none).
        part_owner = owner[at]
        mine = part_owner >= 0
        masks = np.zeros((n, h, w), dtype=bool)
        masks.reshape(n, h * w)[part_owner[mine], drawn[mine]] = True
        named = np.zeros((n, h, w), dtype=bool)
        mine &= is_named[at]
        named.reshape(n, h * w)[part_owner[mine], drawn[mine]] = True

        # Where no part was drawn: water and sky at sea, the wall in a room.
        rays = self._camera_rays(scene.camera)
        empty = code == 0
        sky_raw = pipe.raw(ones, scene.sky_radiance)
        reflection = None  # what gives the parts' reflections in the water, when called
        if scene.environment != "room":
            along, down, water_depth = self._view_terms(scene.camera)
            below = empty & down
            if not white:
                sea = _sea_light(scene, pipe)
            if mirror is not None and not white:
                # On the pool's thread, if any, beside the background.
                job = functools.partial(self._reflection, scene, below, mirror, sea, tables)
                reflection = job if pool is None else pool.submit(job).result
        if white:
            raw = np.zeros((h, w, 3))
        elif scene.environment == "room":
            wall_light = sky.irradiance * sky.spd + WALL_LAMP_SHARE * sun.irradiance * sun.spd
            raw = np.empty((h, w, 3))
            raw[...] = pipe.raw(scene.water.reflectance, wall_light)
        else:
            raw, self._unmetered = sea_frame(scene.camera, rays, empty, sea,
                                             self._facets(scene.camera), down)  # fmt: skip
            self._unmetered_scene = scene
        raw.reshape(-1, 3)[drawn] = part_raw
        if scene.environment != "room":
            for rows, cols, light in reflection() if reflection is not None else ():
                raw[rows, cols] += light
            depth = np.where(below, water_depth, depth)

        if scene.fog_density > 0 and not white:
            # Fog: light from distance d is attenuated by exp(-density d) and replaced by
            # airlight, the sky's radiance scattered towards the camera.
            along = self._view_terms(scene.camera)[0]
            distance = np.where(depth > 0, depth / along, np.inf)
            transmission = np.exp(-scene.fog_density * distance)[..., None]
            raw = by_channel(raw, transmission) + by_channel(1.0 - transmission, sky_raw)

        return raw, masks, named, depth

    def _reflection(self, scene: Scene, water, mirror, sea: SeaLight, tables) -> list:
        """What the ``water`` pixels add to the raw frame for the parts their reflection meets.

        Returns ``(rows, cols, light)`` slices of the frame and the light each pixel of
        them adds (0 off the water), for the raw frame's ``raw[rows, cols] += light``. It
        reads the parts' mirror pass alone, not the frame, so it may be computed beside the
        background (:meth:`_compose`).

        The background (:func:`~colourgym.render._background.sea_background`) reflects the
        sky along each pixel's mirror ray; where that ray meets a part's mirror image
        (:meth:`_mirror_pass`) the water reflects the part instead, by the same Fresnel
        factor. The part's radiance is its own, lit as in the image by the sun (its
        cosine, without cast shadows), the sky (the dome at its normal, or the isotropic
        sky), the water's light and its emission; not its glossy highlight. The waves smear
        the reflection along the vertical (:func:`wave_blur`, :func:`_slope_kernel`), the
        parts' and the sky's alike, so only the difference between the two is smeared and
        added, onto the water nearer than the part (water beyond it never reflects it); the
        parallax between the water's points is otherwise neglected. Fog acts on the result
        along the water's distance.
        """
        code_m, normals_m, depth_m = mirror
        refl, sun_table, emit_table, water_table, owner, wet_offset, dome_tables, sky_table = tables
        cam = scene.camera
        # Hits of images of the parts above the water; those of underwater pieces come out
        # above the plane, on the near side of the mirror, and a face in the plane (a
        # part's flat bottom at the waterline) is no reflection: 5 mm keeps clear of the
        # depth's rounding.
        n_codes = len(refl) // 2 if wet_offset else len(refl)
        hit = np.flatnonzero((code_m > 0) & (code_m < n_codes))
        image_z = self._height_of(cam, depth_m, hit)
        keep = image_z < -_IN_PLANE
        hit, image_z = hit[keep], image_z[keep]
        if not len(hit) or not water.any():
            return []
        rows, cols = np.divmod(hit, code_m.shape[1])
        at = code_m.ravel()[hit]
        if wet_offset:  # the wet band's image, as wet as the band
            at = np.where(wet(-image_z), at + wet_offset, at)
        # The normals and their harmonics by table, as the image's faces take them.
        index = _code_index(normals_m, hit)
        normal = _rows(_normals_of_codes(), index)
        sun = next(light for light in scene.lights if light.kind == "sun")
        cos_sun = np.clip(normal @ -np.asarray(sun.direction, dtype=float), 0.0, None)
        part = by_channel(cos_sun[:, None], _rows(sun_table, at))
        if dome_tables is not None:
            part += _dome_on_faces(_rows(_sh_of_codes(), index), at, scene.sky_dome, dome_tables)
        else:
            up = normal[:, 2] if water_table is not None else np.clip(normal[:, 2], 0.0, None)
            part += by_channel((0.5 + 0.5 * up)[:, None], _rows(sky_table, at))
        if water_table is not None:
            part += by_channel((0.5 - 0.5 * normal[:, 2])[:, None], _rows(water_table, at))
        if emit_table is not None:
            part += _rows(emit_table, at)
        rays = _rows(self._camera_rays(cam).reshape(-1, 3), hit)
        mirrored = rays * (1.0, 1.0, -1.0)
        change = part - sky_glow(mirrored[None], sea)[0]
        sigma = wave_blur(scene.wave_slope_variance)
        # How far out each water pixel's point lies, and each image point: water beyond a
        # part (farther than the part, seen above it) does not reflect it, whatever the
        # waves' tilt; the smear reaches only the nearer water, each part's by its own
        # farthest point in the column.
        flat, reach, fresnel = self._water_terms(cam)
        seen = depth_m[rows, cols] / np.clip(rays @ self._forward(cam), 1e-6, None)
        seen *= flat[rows, cols]
        kernel = self._smear_kernel(cam, sigma)
        # One column of the smear per part's owner and image column (owners sorted within
        # each column), all in one product with the kernel.
        group = owner[at] + 1
        n_groups = int(group.max()) + 1
        pairs, pair = np.unique(cols * n_groups + group, return_inverse=True)
        pair_col = pairs // n_groups
        height = code_m.shape[0]
        image = np.zeros((height, len(pairs), 3))
        image[rows, pair] = change
        far = np.zeros(len(pairs))
        np.maximum.at(far, pair, seen)
        if kernel is not None:
            # Each band's light, then its spread; only the bands that hold any (a product
            # in numpy's own loops: BLAS threads cost more than such a small one).
            starts, shares = kernel
            bands = np.add.reduceat(image, starts, axis=0).reshape(len(starts), -1)
            full = np.flatnonzero(np.abs(bands).max(axis=1) > 0)
            image = np.einsum("rb,bk->rk", shares[:, full], bands[full], optimize=False)
            image = image.reshape(height, len(pairs), 3)
        nearer = reach[:, pair_col] < far[None, :]
        for c in range(image.shape[-1]):  # a channel at a time (by_channel)
            np.multiply(image[..., c], nearer, out=image[..., c])
        used, first = np.unique(pair_col, return_index=True)
        # (A column of one owner sums nothing: its pair as it is, as reduceat gives it.)
        total = image if len(used) == len(pairs) else np.add.reduceat(image, first, axis=1)
        # Onto the water pixels of those columns, each once: a run of neighbouring columns
        # at a time, as slices of the frame from its first row of water on, the rest of
        # each slice (the parts, the sky) taking 0 (numpy's indexed arithmetic over the many
        # water pixels below a part costs several times more).
        top = int(np.argmax(water.any(axis=1)))
        ends = np.flatnonzero(np.diff(used) > 1) + 1
        out = []
        for j0, j1 in zip(np.append(0, ends), np.append(ends, len(used)), strict=True):
            c0, c1 = used[j0], used[j1 - 1] + 1
            share = fresnel[top:, c0:c1] * water[top:, c0:c1]
            out.append((slice(top, None), slice(c0, c1),
                        by_channel(share[..., None], total[top:, j0:j1])))  # fmt: skip
        return out

    def _per_camera(self, kind: str, camera: CameraPose, make, *extra):
        """``make()`` for ``camera`` (and ``extra``), kept: what depends on the camera alone.

        One cache for every such table; cleared when it holds many (cameras that move
        every scene). Both of a large frame's threads (:meth:`_frame`) read it.
        """
        key = (kind, camera.position, camera.target, camera.yfov, camera.width, camera.height,
               *extra)  # fmt: skip
        with self._tables_lock:
            table = self._rays.get(key)
            if table is None:
                if len(self._rays) > _CAMERA_TABLES:
                    self._rays.clear()
                table = self._rays[key] = make()
            return table

    def _view_terms(self, camera: CameraPose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each ray's cosine to the view axis, whether it meets the water, and the depth there.

        ``(h, w)`` each: the cosine at least 1e-6 (a depth along the view over it is the
        distance along the ray); the depth (along the view, float32, as the passes' depth)
        of the point where the ray meets the water plane, meaningful where it does. The
        camera's alone; cached, as its rays are.
        """

        def make():
            rays = self._camera_rays(camera)
            cos = rays @ self._forward(camera)
            t = camera.position[2] / np.clip(-rays[..., 2], 1e-9, None)
            return np.clip(cos, 1e-6, None), rays[..., 2] < 0, (t * cos).astype(np.float32)

        return self._per_camera("view", camera, make)

    def _facets(self, camera: CameraPose) -> np.ndarray:
        """:func:`~colourgym.render._background.facet_counts` of every pixel, flat; cached."""
        return self._per_camera(
            "facets", camera,
            lambda: facet_counts(camera, self._camera_rays(camera).reshape(-1, 3)),
        )  # fmt: skip

    def _water_terms(self, camera: CameraPose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each ray's horizontal share, how far out it meets the water, and Fresnel's factor.

        ``inf`` and 0 for rays that never meet the water (above the horizon); cached.
        """

        def make():
            rays = self._camera_rays(camera)
            flat = np.hypot(rays[..., 0], rays[..., 1])
            down = rays[..., 2] < 0
            depth = -np.where(down, rays[..., 2], -1.0)
            reach = np.where(down, camera.position[2] * flat / depth, np.inf)
            return flat, reach, np.where(down, fresnel_water(depth), 0.0)

        return self._per_camera("water", camera, make)

    def _smear_kernel(self, camera: CameraPose, sigma: float):
        """:func:`_slope_kernel` of the camera's rows (its middle column's rays), cached."""

        def make():
            column = self._camera_rays(camera)[:, camera.width // 2]
            return _slope_kernel(np.arcsin(np.clip(column[:, 2], -1.0, 1.0)), sigma)

        return self._per_camera("smear", camera, make, sigma)

    def _camera_rays(self, camera: CameraPose) -> np.ndarray:
        return self._per_camera("rays", camera, lambda: camera_rays(camera))

    @staticmethod
    def _forward(camera: CameraPose) -> np.ndarray:
        f = np.asarray(camera.target, dtype=float) - np.asarray(camera.position, dtype=float)
        return f / np.linalg.norm(f)

    def _open(self) -> None:
        if self.platform == "egl":
            egl_device_index()  # a malformed EGL_DEVICE_ID fails here, saying what is valid
        try:
            self._renderer = self._pyrender.OffscreenRenderer(self.width, self.height)
        except Exception as exc:
            raise gl_open_error(self.platform, exc) from exc
        _stable_program_cache(self._renderer)
        _shadow_map_of_far_faces(self._renderer)

    def close(self) -> None:
        """Release this renderer's GL context (other renderers in the process keep theirs).

        Its second thread, if a large frame started one, ends too.
        """
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool, self._normals = None, None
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
            self._open()
        self._renderer._platform.make_current()
        from OpenGL import GL

        return {
            "renderer": GL.glGetString(GL.GL_RENDERER).decode(),
            "version": GL.glGetString(GL.GL_VERSION).decode(),
        }
