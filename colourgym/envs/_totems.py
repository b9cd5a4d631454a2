"""``colourgym/Totems-v0``: name the colour of every totem in view."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from colourgym.envs._checks import check_number
from colourgym.envs._objects import ObsMode
from colourgym.envs._task_base import TaskEnv, check_multi_action, fresh, image_fields
from colourgym.names._vocabulary import make_vocabulary
from colourgym.scene._robotx import BUOY_PAINTS
from colourgym.utils._deprecation import UNSET
from colourgym.utils._errors import ColourGymError


def _paints(scenario) -> tuple[str, ...]:
    cfg = scenario.config
    if scenario.name == "buoys":
        return tuple(dict.fromkeys(c for k in cfg.kinds for c in BUOY_PAINTS[k]))
    return tuple(cfg.colours)


def _most_objects(scenario) -> int:
    cfg = scenario.config
    return cfg.n_buoys[1] if scenario.name == "buoys" else cfg.n_totems[1]


class TotemsEnv(TaskEnv):
    """Totems: say the colour name of every totem the camera sees.

    ## Description
    Each episode is one scene of the ``totems`` scenario (or ``buoys``: marker, round and can
    buoys). The agent names every object in view at once; as in VRX's perception task, each
    object is scored against what it is, here its paint, as the vocabulary names that colour
    (``paper9`` has no "black": a black totem is "grey").

    ## Action Space
    ``MultiDiscrete([len(names)] * max_objects)``: one vocabulary index
    (``env.unwrapped.names``) per slot; names in slots without an object are ignored.

    ## Observation Space
    ``Dict`` of ``mean_rgb`` (``(max_objects, 3)`` float32, 0-255: the mean colour of each
    object's named surface, the cover of a totem, from the image's pixels or the analytic
    patch sampler in ``features`` mode), ``visible`` (``MultiBinary(max_objects)``: which
    slots hold an object in view; they come first, in the scene's order, and the rest are
    padding with ``mean_rgb`` 0), and in ``image`` and ``both`` modes ``image``
    (``(height, width, 3)`` uint8 sRGB) and ``masks`` (``(max_objects, height, width)``
    uint8, each slot's named surface).

    ## Rewards
    ``reward_per_name`` (+1) for each object in view named right, so an episode scores the
    number of right names (``info["n_right"]`` of ``info["n_objects"]``).

    ## Starting State
    ``reset(seed=...)`` fixes the scene, its light and the sensor noise.
    ``reset(options={"regime": "fog"})`` lights that episode by another regime.

    ## Episode End
    Terminates after the one report (``info["truth"]``: the right names, slot by slot;
    ``info["correct"]``: which slots were named right). Never truncates.

    ## Arguments
    scenario, scenario_options
        ``"totems"`` or ``"buoys"``, and its options (``{"regime": "dusk",
        "n_totems": (2, 4)}``).
    vocabulary
        Registered vocabulary name whose terms the agent says.
    obs_mode
        ``"image"`` (pyrender), ``"features"`` (patch sampler, no GL) or ``"both"``.
        Unset, ``"image"`` with a :class:`FutureWarning`: the default is ``"features"``
        from the next release, as everywhere else in colourgym.
    max_objects
        Slots; by default the scenario's most objects per scene (``n_totems[1]``); objects
        beyond them are left out.
    reward_per_name
        Reward of each right name.
    min_pixels
        An object whose named surface covers fewer pixels counts as not in view.
    render_mode
        ``None`` or ``"rgb_array"``.

    ## Version History
    * v0: Initial version.
    """

    scenarios = ("totems", "buoys")

    def __init__(
        self,
        scenario: str = "totems",
        vocabulary: str = "paper9",
        *,
        scenario_options: dict | None = None,
        obs_mode: ObsMode = UNSET,
        max_objects: int | None = None,
        reward_per_name: float = 1.0,
        min_pixels: int = 20,
        render_mode: str | None = None,
    ) -> None:
        super().__init__(scenario, scenario_options=scenario_options, obs_mode=obs_mode,
                         min_pixels=min_pixels, render_mode=render_mode)  # fmt: skip
        if max_objects is None:
            max_objects = _most_objects(self.scenario)
        if not (isinstance(max_objects, int) and 1 <= max_objects <= 64):
            raise ColourGymError(f"max_objects must be an int within 1-64, got {max_objects!r}")
        self.vocabulary = make_vocabulary(vocabulary)
        self.names = self.vocabulary.terms
        self.truth_of: dict[str, str] = {}
        for paint in _paints(self.scenario):
            term = self.vocabulary.read(paint).term
            if term is None:
                raise ColourGymError(
                    f"vocabulary {self.vocabulary.name!r} has no name for the paint {paint!r}; "
                    "use a vocabulary that names every paint of the scenario"
                )
            self.truth_of[paint] = term
        self.max_objects = max_objects
        self.reward_per_name = check_number("reward_per_name", reward_per_name)
        self.action_space = spaces.MultiDiscrete([len(self.names)] * max_objects)
        cfg = self.scenario.config
        fields: dict[str, spaces.Space] = {
            "mean_rgb": spaces.Box(0.0, 255.0, (max_objects, 3), np.float32),
            "visible": spaces.MultiBinary(max_objects),
        }
        if self._images:
            fields.update(image_fields(cfg.height, cfg.width, max_objects))
        self.observation_space = spaces.Dict(fields)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Sample a scene with at least one object in view."""
        self._begin(seed, options)
        self._view = view = self._draw_view(lambda v: len(v.visible) > 0, "an object")
        shown = [int(k) for k in view.visible[: self.max_objects]]
        objects = view.scene.objects
        self._truth = [self.truth_of[objects[k].attributes["paint"]] for k in shown]
        slots = shown + [-1] * (self.max_objects - len(shown))
        self._last = self._slots(view, slots, self.max_objects)
        return fresh(self._last), {"regime": self._feed.config.regime, "n_objects": len(shown)}

    def step(self, action):
        """Name every slot: ``action[i]`` is the vocabulary index said for slot ``i``."""
        self._check_running()
        action = check_multi_action(
            self.action_space,
            action,
            f"use {self.max_objects} ints, each 0-{len(self.names) - 1} "
            f"({', '.join(f'{i}={n}' for i, n in enumerate(self.names))}), one per slot",
        )
        said = [self.names[int(a)] for a in action[: len(self._truth)]]
        correct = [s == t for s, t in zip(said, self._truth, strict=True)]
        self._done = True
        info = {"truth": list(self._truth), "correct": correct, "n_right": sum(correct),
                "n_objects": len(self._truth)}  # fmt: skip
        return fresh(self._last), self.reward_per_name * sum(correct), True, False, info
