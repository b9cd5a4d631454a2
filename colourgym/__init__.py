"""colourgym: robots learn colour names from people, in simulation.

Importing the package registers its Gymnasium environments (``colourgym/ColourQuery-v0``).
It loads neither colour-science, pyrender nor OpenCV; the stages that need them import them
when first used.
"""

from colourgym import envs as _envs  # noqa: F401  (registers the environments)
from colourgym._version import __version__

__all__ = ["__version__"]
