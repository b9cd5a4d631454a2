"""OSMesa, the bit-exact backend: identical pixels in separate processes, masks as on EGL.

Needs Debian's libosmesa6 (installed by .ci/run). Without it these tests skip with the reason,
unless COLOURGYM_REQUIRE_OSMESA=1 (as CI sets), where they fail instead.
"""

import ctypes.util
import json
import os
import subprocess
import sys

import numpy as np
import pytest

HAVE_OSMESA = ctypes.util.find_library("OSMesa") is not None
if not HAVE_OSMESA and os.environ.get("COLOURGYM_REQUIRE_OSMESA") != "1":
    pytest.skip("libOSMesa not installed (apt-get install libosmesa6)", allow_module_level=True)

_RENDER = """
import hashlib, json, sys
import numpy as np
from colourgym.scene import make_scenario
from colourgym.render import PyrenderRenderer
r = PyrenderRenderer()
out = []
for name in ("totems", "dock", "light-buoy"):
    sc = make_scenario(name)
    rng = np.random.default_rng(7)
    for i in range(3):
        f = r.render(sc.sample(rng), np.random.default_rng(i))
        out.append({"image": hashlib.sha256(f.image.tobytes()).hexdigest(),
                    "masks": hashlib.sha256(np.packbits(f.masks).tobytes()).hexdigest()})
print(json.dumps({"platform": r.platform, "frames": out}))
"""


def _run(platform: str) -> dict:
    env = {**os.environ, "PYOPENGL_PLATFORM": platform, "OMP_NUM_THREADS": "1"}
    out = subprocess.run([sys.executable, "-c", _RENDER], capture_output=True, text=True,
                         env=env, check=True, timeout=300)  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def osmesa_runs():
    return _run("osmesa"), _run("osmesa")


@pytest.mark.slow  # end to end (subprocesses or a whole run): CI runs it
def test_osmesa_is_bit_identical_across_processes(osmesa_runs):
    a, b = osmesa_runs
    assert a["platform"] == "osmesa"
    assert a["frames"] == b["frames"]


@pytest.mark.slow  # end to end (subprocesses or a whole run): CI runs it
def test_osmesa_masks_match_egl(osmesa_runs):
    egl = _run("egl")
    assert [f["masks"] for f in egl["frames"]] == [f["masks"] for f in osmesa_runs[0]["frames"]]


@pytest.mark.slow
def test_osmesa_memory_stays_flat():
    code = """
import resource, numpy as np
from colourgym.scene import make_scenario
from colourgym.render import PyrenderRenderer
r = PyrenderRenderer(); sc = make_scenario("totems"); rng = np.random.default_rng(0)
rss = []
for i in range(120):
    r.render(sc.sample(rng))
    if i in (20, 119):
        rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
print(rss[0], rss[1])
"""
    env = {**os.environ, "PYOPENGL_PLATFORM": "osmesa"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         check=True, timeout=300)  # fmt: skip
    first, last = (int(v) for v in out.stdout.split()[-2:])
    # Without the shader-cache fix each frame leaked ~34 MiB; allow 20 MiB over 100 frames.
    assert last - first < 20 * 1024
    assert np.isfinite(first)
