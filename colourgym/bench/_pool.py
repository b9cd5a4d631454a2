"""A pool and a held-out set as plain arrays, for any active-learning library."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from colourgym.bench._dataset import make_dataset
from colourgym.bench._suites import INDOOR_LAMPS, INDOOR_SCENARIOS
from colourgym.envs._objects import ObjectSource, ObsMode, check_scene_oracle
from colourgym.learners._base import labelled_mask
from colourgym.oracle._person import SimulatedPerson
from colourgym.oracle._registry import make_oracle
from colourgym.scene._scenarios import make_scenario
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import spawn_streams


@dataclass(frozen=True, eq=False)
class Pool:
    """Objects to ask about, a held-out set to score on, and the names a person uses.

    Attributes
    ----------
    X_pool
        Features of the pool objects, ``(n_pool, 3)`` mean RGB in 0-255.
    y_pool
        What the person answers when asked about each pool object (slips included): reveal
        ``y_pool[i]`` when a strategy asks about object ``i``.
    X_test
        Features of the held-out objects, ``(n_test, 3)``.
    y_test
        The person's slip-free names of the held-out objects: the target.
    names
        The vocabulary's terms, every name ``y_pool`` and ``y_test`` may hold.
    metadata
        How the pool was drawn: ``scenario``, ``regime``, ``test_regime``, ``oracle``,
        ``oracle_options``, ``seed``, ``n_pool``, ``n_test``, ``obs_mode``, ``n_frames`` and the
        ``colourgym`` version.
    names_pool
        The person's slip-free name of each pool object.
    """

    X_pool: np.ndarray
    y_pool: np.ndarray
    X_test: np.ndarray
    y_test: np.ndarray
    names: tuple[str, ...]
    metadata: dict[str, Any] = field(default_factory=dict)
    names_pool: np.ndarray | None = None

    def unanswered(self) -> np.ndarray:
        """A label vector for the pool with nothing answered: ``None`` everywhere (object).

        ``None`` (or ``np.nan``) marks an unanswered object for colourgym's strategies;
        scikit-activeml takes it with ``missing_label=None``, its missing label for names.

        Returns
        -------
        numpy.ndarray
            ``(n_pool,)`` object array of ``None``.
        """
        return np.full(len(self.X_pool), None, dtype=object)

    def encode(self, labels) -> np.ndarray:
        """Names as float indices into :attr:`names`; ``nan`` where unanswered.

        scikit-activeml accepts ``missing_label=np.nan`` with numeric labels only, so this is
        the form to give it with ``classes=range(len(pool.names))``.

        Parameters
        ----------
        labels : array-like of shape (n,)
            Names, with ``None`` or ``np.nan`` for each unanswered object.

        Returns
        -------
        numpy.ndarray
            ``(n,)`` float.
        """
        labels = np.asarray(labels, dtype=object)
        index = {name: i for i, name in enumerate(self.names)}
        out = np.full(len(labels), np.nan)
        known = labelled_mask(labels)
        unknown = sorted({str(v) for v in labels[known]} - set(index))
        if unknown:
            raise ColourGymError(
                f"labels not in the vocabulary: {', '.join(unknown)}; "
                f"valid: {', '.join(self.names)}"
            )
        out[known] = [index[str(v)] for v in labels[known]]
        return out

    def decode(self, codes) -> np.ndarray:
        """Float indices (from :meth:`encode` or a model fitted on them) back to names.

        Parameters
        ----------
        codes : array-like of shape (n,)
            Indices into :attr:`names`; ``nan`` becomes ``None``.

        Returns
        -------
        numpy.ndarray
            ``(n,)`` object array of names.
        """
        codes = np.asarray(codes, dtype=float)
        out = np.full(len(codes), None, dtype=object)
        known = ~np.isnan(codes)
        out[known] = np.asarray(self.names, dtype=object)[codes[known].astype(int)]
        return out


def _scenario_options(scenario: str, regime: str | None, options: dict | None) -> dict:
    options = dict(options or {})
    if regime is not None:
        if scenario in INDOOR_SCENARIOS:
            regime = INDOOR_LAMPS.get(regime, regime)
        options["regime"] = regime
    return options


def make_pool(
    scenario: str = "totems",
    regime: str | None = None,
    oracle: str = "person",
    *,
    n_pool: int = 100,
    n_test: int = 100,
    seed: int = 0,
    test_regime: str | None = None,
    scenario_options: dict | None = None,
    oracle_options: dict | None = None,
    obs_mode: ObsMode = "features",
) -> Pool:
    """Draw a pool and a held-out set, named by a simulated person, as the bench does.

    The objects and answers are those a bench suite's unit of the same scenario, regime,
    oracle and seed uses, so a loop written with another library sees the same data.

    Parameters
    ----------
    scenario
        A registered scenario (:func:`colourgym.scene.list_scenarios`).
    regime
        Lighting regime of the pool (a scenario option; ``None``: the scenario's default).
        Indoor scenarios map the daylight names as the suites do (``noon`` -> ``window``).
    oracle
        A registered oracle that answers about scene objects (``person``, ``noiseless``...).
    n_pool, n_test
        Objects in the pool and in the held-out set.
    seed
        Seed of the scenes, the render noise and the person's answers.
    test_regime
        Regime of the held-out set (default: the pool's).
    scenario_options, oracle_options
        Further options of the scenario and the oracle.
    obs_mode
        ``"features"`` (the patch sampler, no GL) or ``"image"`` (rendered with pyrender).

    Returns
    -------
    Pool
        The arrays and how they were drawn.
    """
    if obs_mode not in ("features", "image"):
        raise ColourGymError(f"unknown obs_mode {obs_mode!r}; valid: features, image")
    for name, v in (("n_pool", n_pool), ("n_test", n_test), ("seed", seed)):
        low = 0 if name == "seed" else 1
        if not (isinstance(v, int | np.integer) and not isinstance(v, bool) and v >= low):
            raise ColourGymError(f"{name} must be an int >= {low}, got {v!r}")
    # make_dataset names objects from their percepts, with SimulatedPerson's methods.
    person = cast(SimulatedPerson, make_oracle(oracle, **(oracle_options or {})))
    check_scene_oracle(person, oracle)
    source = ObjectSource(
        make_scenario(scenario, **_scenario_options(scenario, regime, scenario_options)), obs_mode
    )
    test_source = None
    if test_regime is not None and test_regime != regime:
        test_source = ObjectSource(
            make_scenario(scenario, **_scenario_options(scenario, test_regime, scenario_options)),
            obs_mode,
        )
    try:
        data = make_dataset(
            source, person, spawn_streams(int(seed)), n_pool=n_pool, n_test=n_test,
            test_source=test_source,
        )  # fmt: skip
    finally:
        source.close()
        if test_source is not None:
            test_source.close()
    from colourgym import __version__

    metadata = {
        "scenario": scenario,
        "regime": getattr(source.scenario.config, "regime", regime),
        "test_regime": getattr((test_source or source).scenario.config, "regime", test_regime),
        "oracle": oracle,
        "oracle_options": dict(oracle_options or {}),
        "seed": int(seed),
        "n_pool": n_pool,
        "n_test": n_test,
        "obs_mode": obs_mode,
        "n_frames": data.n_frames,
        "colourgym": __version__,
    }  # fmt: skip
    return Pool(
        X_pool=data.X_pool,
        y_pool=np.asarray(data.answers_pool).astype(str),
        X_test=data.X_test,
        y_test=np.asarray(data.y_test).astype(str),
        names=tuple(person.vocabulary.terms),
        metadata=metadata,
        names_pool=None if data.names_pool is None else np.asarray(data.names_pool).astype(str),
    )
