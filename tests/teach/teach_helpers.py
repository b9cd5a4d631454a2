"""Helpers of the teaching station's tests: frames of known colours, servers that die."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

#: Patches of the test frames: name (as paper9 has it), sRGB, box (x, y, width, height).
PATCHES = [
    ("red", (200, 30, 35), (10, 10, 40, 30)),
    ("green", (40, 160, 60), (60, 10, 40, 30)),
    ("blue", (30, 60, 190), (110, 10, 40, 30)),
    ("yellow", (230, 210, 40), (10, 60, 40, 30)),
    ("white", (235, 235, 235), (60, 60, 40, 30)),
    ("orange", (235, 130, 30), (110, 60, 40, 30)),
]


def patch_image(seed: int = 0) -> np.ndarray:
    """A 160x100 frame of the patches on grey, with a little noise."""
    rng = np.random.default_rng(seed)
    img = np.full((100, 160, 3), 90, np.uint8)
    for _, rgb, (x, y, w, h) in PATCHES:
        img[y : y + h, x : x + w] = rgb
    noise = rng.integers(-6, 7, img.shape)
    return np.clip(img.astype(int) + noise, 0, 255).astype(np.uint8)


def write_patch_folder(folder: Path, n: int = 3) -> Path:
    """``n`` patch frames as PNGs in ``folder``."""
    import cv2

    folder.mkdir(parents=True, exist_ok=True)
    for i in range(n):
        cv2.imwrite(str(folder / f"f{i}.png"), patch_image(i)[..., ::-1])
    return folder


@contextlib.contextmanager
def teach_server(*args: str, timeout: float = 90.0, cwd: Path | None = None):
    """``colourgym teach ARGS --port 0`` in its own process group; yields (url, process).

    Killed (the whole group) when the block ends, whatever happens in it.
    """
    cmd = [sys.executable, "-m", "colourgym", "teach", *args, "--port", "0"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True, cwd=cwd)  # fmt: skip
    try:
        url = None
        lines = []
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if "open http" in line:
                url = line.split("open ", 1)[1].strip()
                break
        if url is None:
            proc.kill()
            raise AssertionError("the server did not start:\n" + "".join(lines))
        yield url, proc
    finally:
        kill_group(proc)


def kill_group(proc: subprocess.Popen, sig=signal.SIGKILL) -> None:
    """Kill a server started by :func:`teach_server` and its children; wait for it."""
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, sig)
    proc.wait(30)
    if proc.stdout:
        proc.stdout.close()
