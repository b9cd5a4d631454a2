"""``colourgym info``: the version, the learners' speed paths and the GL backend found."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from colourgym._version import __version__
from colourgym.cli._command import Command


def add(parser: argparse.ArgumentParser) -> None:
    """``--json`` and ``--require-gl``."""
    parser.add_argument("--json", action="store_true", help="print as JSON")
    parser.add_argument(
        "--require-gl", action="store_true", help="exit with status 1 if no GL backend works"
    )


def run(args: argparse.Namespace) -> int:
    """Print the version, the speed paths and what each GL platform gives."""
    import os
    import platform as _platform

    from colourgym.render._gl import egl_device_index, is_software, probe_backends

    probes = probe_backends()
    # The platform rendering will use: PYOPENGL_PLATFORM if set, else EGL (see render._gl).
    selected = os.environ.get("PYOPENGL_PLATFORM", "egl").lower()
    if selected not in probes:
        from colourgym.render._gl import probe_platform

        probes[selected] = probe_platform(selected)
    found = selected if probes[selected].get("ok") else None
    data: dict[str, Any] = {
        "colourgym": __version__,
        "python": _platform.python_version(),
        "gl_backend": {"egl": "EGL", "osmesa": "OSMesa"}.get(found, found) if found else "none",
        "gl_platform_selected": selected,
        "gl_renderer": probes[found]["renderer"] if found else None,
        "gl_version": probes[found]["version"] if found else None,
        "probes": probes,
    }
    devices = probes.get("egl", {}).get("devices", [])
    if selected == "egl":
        data["egl_device"] = egl_device_index()
        data["egl_devices"] = devices
        if "Invalid device ID" in probes["egl"].get("error", ""):
            probes["egl"]["error"] = (
                f"EGL_DEVICE_ID={data['egl_device']} is not a device here; "
                f"EGL lists {len(devices)}, below"
            )
    # A CPU rasteriser in use while this machine has a GPU that EGL can open.
    hint = None
    if found == "egl" and is_software(data["gl_renderer"] or ""):
        gpus = [i for i, d in enumerate(devices) if d.get("ok") and not is_software(d["renderer"])]
        if gpus:
            hint = (
                f"EGL device {data['egl_device']} draws on the CPU, but device {gpus[0]} is "
                f"{devices[gpus[0]]['renderer']}: set EGL_DEVICE_ID={gpus[0]} to render on it"
            )
    data["hint"] = hint
    from colourgym.learners._fastpaths import fast_paths_status

    data["fast_paths"] = fast_paths_status()
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print(f"colourgym {data['colourgym']} (Python {data['python']})")
        fast = data["fast_paths"]
        print(f"learners' speed paths through scikit-learn's private code: "
              f"{'on' if fast['enabled'] else 'off'} ({fast['reason']})")  # fmt: skip
        print(f"GL backend in use: {data['gl_backend']} (PYOPENGL_PLATFORM={selected})")
        if found:
            print(f"GL renderer: {data['gl_renderer']} ({data['gl_version']})")
        for name, p in probes.items():
            state = p["renderer"] if p.get("ok") else f"unavailable: {p.get('error')}"
            print(f"  {name}: {state}")
        if "egl_devices" in data:
            print(f"EGL devices (EGL_DEVICE_ID, in use: {data['egl_device']}):")
            for i, d in enumerate(devices):
                state = d["renderer"] if d.get("ok") else f"unusable: {d.get('error')}"
                print(f"  {i}: {state}")
            if not devices:
                print(f"  none listed ({probes['egl'].get('devices_error', 'EGL lists none')})")
        if hint:
            print(f"note: {hint}")
    if args.require_gl and not found:
        works = [n for n, p in probes.items() if p.get("ok")]
        hint = f"; working: {', '.join(works)}" if works else " (tried EGL and OSMesa)"
        print(f"colourgym: error: the GL platform {selected!r} does not work{hint}",
              file=sys.stderr)  # fmt: skip
        return 1
    return 0


COMMAND = Command("info", help="version and the headless GL backend found", add=add, run=run)
