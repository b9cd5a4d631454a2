"""Headless OpenGL platform selection and probing (EGL, OSMesa)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

#: Platforms PyOpenGL can render offscreen with, in order of preference.
GL_PLATFORMS = ("egl", "osmesa")

_PROBE = """
import json, os, sys
os.environ["PYOPENGL_PLATFORM"] = sys.argv[1]
try:
    import pyrender
    r = pyrender.OffscreenRenderer(8, 8)
    from OpenGL import GL
    info = {"renderer": GL.glGetString(GL.GL_RENDERER).decode(),
            "version": GL.glGetString(GL.GL_VERSION).decode()}
    r.delete()
    print(json.dumps({"ok": True, **info}))
except Exception as exc:
    print(json.dumps({"ok": False, "error": f"{type(exc).__name__}: {exc}".splitlines()[0]}))
"""


def select_platform() -> str:
    """Make sure PyOpenGL renders headless: default ``PYOPENGL_PLATFORM`` to EGL.

    Must run before OpenGL is first imported. A platform the user set is kept.
    """
    return os.environ.setdefault("PYOPENGL_PLATFORM", "egl")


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
