"""Headless OpenGL platform selection and probing (EGL, OSMesa)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from colourgym.utils._errors import ColourGymError

#: Platforms PyOpenGL can render offscreen with, in order of preference.
GL_PLATFORMS = ("egl", "osmesa")

#: Words in a GL renderer string that mean it draws on the CPU.
SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "software")

_PROBE = """
import json, os, sys
os.environ["PYOPENGL_PLATFORM"] = sys.argv[1]
def first_line(exc):
    return f"{type(exc).__name__}: {exc}".splitlines()[0]
try:
    import pyrender
    r = pyrender.OffscreenRenderer(8, 8)
    from OpenGL import GL
    info = {"renderer": GL.glGetString(GL.GL_RENDERER).decode(),
            "version": GL.glGetString(GL.GL_VERSION).decode()}
    r.delete()
except Exception as exc:
    info = {"ok": False, "error": first_line(exc)}
else:
    info["ok"] = True
if sys.argv[1] == "egl":
    # Every EGL device, in EGL_DEVICE_ID order, with the renderer a context on it reports.
    devices = []
    try:
        from pyrender.platforms import egl
        found = egl.query_devices()
    except Exception as exc:
        found, info["devices_error"] = [], first_line(exc)
    for device in found:
        try:
            platform = egl.EGLPlatform(8, 8, device=device)
            platform.init_context()
            platform.make_current()
            from OpenGL import GL
            devices.append({"ok": True, "renderer": GL.glGetString(GL.GL_RENDERER).decode()})
        except Exception as exc:
            devices.append({"ok": False, "error": first_line(exc)})
    info["devices"] = devices
print(json.dumps(info))
"""


def select_platform() -> str:
    """Make sure PyOpenGL renders headless: default ``PYOPENGL_PLATFORM`` to EGL.

    Must run before OpenGL is first imported. A platform the user set is kept, if it is one of
    :data:`GL_PLATFORMS`; any other fails with the valid ones.
    """
    platform = os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    if platform.lower() not in GL_PLATFORMS:
        raise ColourGymError(
            f"PYOPENGL_PLATFORM={platform!r} is not a headless GL platform colourgym renders "
            f"with; valid: {', '.join(GL_PLATFORMS)} (unset: egl)"
        )
    # pyrender compares the name as written, in lower case.
    os.environ["PYOPENGL_PLATFORM"] = platform.lower()
    return platform.lower()


def egl_device_index() -> int:
    """The EGL device pyrender opens: ``EGL_DEVICE_ID`` (an index into the EGL devices), or 0."""
    text = os.environ.get("EGL_DEVICE_ID", "0")
    try:
        index = int(text)
    except ValueError:
        index = -1
    if index < 0:
        raise ColourGymError(
            f"EGL_DEVICE_ID={text!r} is not a device index; it must be an integer from 0 "
            "(`colourgym info` lists this machine's EGL devices)"
        )
    return index


def gl_open_error(platform: str, exc: BaseException) -> ColourGymError:
    """The error to raise when no GL context opens on ``platform``: why, and what to try."""
    if platform == "egl" and "Invalid device ID" in str(exc):
        n = _egl_device_count()
        valid = "" if n == 0 else " (valid: 0)" if n == 1 else f" (valid: 0-{n - 1})"
        have = f"{n} EGL device{'s' * (n != 1)}{valid}"
        return ColourGymError(
            f"EGL_DEVICE_ID={egl_device_index()} is not a device of this machine, which has "
            f"{have}; `colourgym info` lists them"
        )
    other = [p for p in GL_PLATFORMS if p != platform]
    return ColourGymError(
        f"cannot open a GL context on {platform} ({type(exc).__name__}: "
        f"{str(exc).splitlines()[0] if str(exc) else 'no reason given'}); try "
        f"PYOPENGL_PLATFORM={other[0]}, or run `colourgym info` to see which backends work here"
    )


def _egl_device_count() -> int:
    try:
        from pyrender.platforms import egl

        return len(egl.query_devices())
    except Exception:
        return 0


def is_software(renderer: str) -> bool:
    """Whether a GL renderer string names a CPU rasteriser (Mesa's llvmpipe and kin)."""
    return any(word in renderer.lower() for word in SOFTWARE_RENDERERS)


def probe_platform(platform: str, timeout: float = 60.0) -> dict:
    """Try to open an offscreen GL context on ``platform`` in a fresh process.

    A fresh process is needed because PyOpenGL binds its platform once per process.

    Returns
    -------
    dict
        ``{"ok": True, "renderer": ..., "version": ...}`` or ``{"ok": False, "error": ...}``.
    """
    try:
        out = subprocess.run(
            [sys.executable, "-c", _PROBE, platform],
            capture_output=True, text=True, timeout=timeout, check=False,
        )  # fmt: skip
    except subprocess.TimeoutExpired:
        return {"ok": False, "error": f"timed out after {timeout:.0f} s"}
    for line in reversed(out.stdout.strip().splitlines()):
        try:
            return json.loads(line)
        except json.JSONDecodeError:
            continue
    tail = (out.stderr.strip().splitlines() or ["no output"])[-1]
    return {"ok": False, "error": tail}


def probe_backends() -> dict[str, dict]:
    """Probe every platform of :data:`GL_PLATFORMS`."""
    return {p: probe_platform(p) for p in GL_PLATFORMS}
