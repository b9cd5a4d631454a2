import subprocess
import sys


def test_import_is_light_and_registers_the_env():
    code = (
        "import sys, colourgym, gymnasium as gym;"
        "heavy = [m for m in ('colour', 'pyrender', 'cv2', 'OpenGL') if m in sys.modules];"
        "print(heavy, 'colourgym/ColourQuery-v0' in gym.registry, colourgym.__version__)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    heavy, registered, version = out.stdout.split(maxsplit=2)
    assert heavy == "[]" and registered == "True" and version.strip() != ""
