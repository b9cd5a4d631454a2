"""Choosing the GL platform and the EGL device: bad settings fail saying what is valid."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from colourgym.render._gl import egl_device_index, is_software, select_platform
from colourgym.utils._errors import ColourGymError

ON_EGL = os.environ.get("PYOPENGL_PLATFORM", "egl").lower() == "egl"


def test_unknown_platform_is_refused_with_the_valid_ones(monkeypatch):
    monkeypatch.setenv("PYOPENGL_PLATFORM", "wayland")
    with pytest.raises(ColourGymError, match=r"'wayland'.*valid: egl, osmesa"):
        select_platform()


def test_platform_name_is_taken_in_any_case(monkeypatch):
    monkeypatch.setenv("PYOPENGL_PLATFORM", "OSMesa")
    assert select_platform() == "osmesa"
    assert os.environ["PYOPENGL_PLATFORM"] == "osmesa"  # as pyrender compares it


@pytest.mark.parametrize("text", ["x", "-1", "1.5", ""])
def test_malformed_egl_device_id_is_refused(monkeypatch, text):
    monkeypatch.setenv("EGL_DEVICE_ID", text)
    with pytest.raises(ColourGymError, match="EGL_DEVICE_ID=.*integer from 0"):
        egl_device_index()


def test_egl_device_id_defaults_to_the_first(monkeypatch):
    monkeypatch.delenv("EGL_DEVICE_ID", raising=False)
    assert egl_device_index() == 0
    monkeypatch.setenv("EGL_DEVICE_ID", "3")
    assert egl_device_index() == 3


@pytest.mark.parametrize(
    ("renderer", "software"),
    [
        ("llvmpipe (LLVM 15.0.6, 256 bits)", True),
        ("softpipe", True),
        ("NVIDIA H100 80GB HBM3/PCIe/SSE2", False),
        ("AMD Radeon Graphics (radeonsi, renoir, LLVM 15.0.6, DRM 3.49)", False),
    ],
)
def test_software_renderers_are_told_from_gpus(renderer, software):
    assert is_software(renderer) is software


@pytest.mark.skipif(not ON_EGL, reason="the EGL device is chosen only on the EGL platform")
def test_a_device_index_past_the_last_says_how_many_there_are(monkeypatch):
    from colourgym.render import PyrenderRenderer
    from colourgym.scene import make_scenario

    scene = make_scenario("totems").sample(np.random.default_rng(0))
    monkeypatch.setenv("EGL_DEVICE_ID", "99")
    renderer = PyrenderRenderer(160, 120)
    with pytest.raises(ColourGymError, match=r"EGL_DEVICE_ID=99 .* has \d+ EGL device.*valid: 0"):
        renderer.render(scene)
    renderer.close()


def _cli(*args, **env):
    return subprocess.run(
        [sys.executable, "-m", "colourgym.cli", *args],
        capture_output=True, text=True, env={**os.environ, **env}, timeout=300,
    )  # fmt: skip


def test_render_with_a_bad_platform_is_an_error_not_a_traceback(tmp_path):
    out = _cli("render", "totems", "--out", str(tmp_path), PYOPENGL_PLATFORM="x11")
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    assert "PYOPENGL_PLATFORM='x11'" in out.stderr and "valid: egl, osmesa" in out.stderr
    assert not list(tmp_path.iterdir())


@pytest.mark.slow  # end to end (subprocesses or a whole run): CI runs it
@pytest.mark.skipif(not ON_EGL, reason="lists EGL devices")
def test_info_lists_the_egl_devices_and_the_one_in_use():
    out = _cli("info", "--json", PYOPENGL_PLATFORM="egl")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    devices = data["egl_devices"]
    assert devices and data["egl_device"] == 0
    assert devices[0]["ok"] and devices[0]["renderer"] == data["gl_renderer"]
    if all(is_software(d["renderer"]) for d in devices if d.get("ok")):
        assert data["hint"] is None  # no GPU to point to


@pytest.mark.slow
@pytest.mark.skipif(not ON_EGL, reason="lists EGL devices")
def test_info_says_when_the_egl_device_id_names_no_device():
    out = _cli("info", "--require-gl", PYOPENGL_PLATFORM="egl", EGL_DEVICE_ID="99")
    assert out.returncode == 1
    assert "EGL_DEVICE_ID=99 is not a device here" in out.stdout
    assert "EGL devices (EGL_DEVICE_ID, in use: 99)" in out.stdout


def test_a_scene_that_cannot_be_rendered_says_why(renderer):
    import dataclasses

    from colourgym.scene import make_scenario

    scene = make_scenario("totems", width=80, height=60).sample(np.random.default_rng(0))
    with pytest.raises(ColourGymError, match="scene camera is 80x60 but the renderer is 160x120"):
        renderer.render(scene)
    scene = make_scenario("totems").sample(np.random.default_rng(0))
    part = scene.objects[0].parts[0]
    crowded = dataclasses.replace(scene.objects[0], parts=(part,) * 300)
    with pytest.raises(ColourGymError, match=r"at most \d+ parts, got 300"):
        renderer.render(dataclasses.replace(scene, objects=(crowded,)))


@pytest.mark.parametrize(
    ("change", "message"),
    [({"shape": "pyramid"}, "unknown part shape 'pyramid'; valid shapes"),
     ({"size": (1.0, 0.0, 1.0)}, "part sizes must be > 0"),
     ({"gloss": 2.0}, r"gloss must be within \[0, 1\]")],
)  # fmt: skip
def test_a_bad_part_is_refused_when_made(change, message):
    from colourgym.scene._scene import Part

    with pytest.raises(ColourGymError, match=message):
        Part(**{"shape": "box", "size": (1.0, 1.0, 1.0), "offset": (0.0, 0.0, 0.0),
                "surface": None, **change})  # fmt: skip
