"""Pre-training in simulation: objects of many scenes and lights, named by simulated people."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from colourgym.deploy._model import DEFAULT_FEATURES, ColourModel, provenance
from colourgym.utils._errors import ColourGymError

if TYPE_CHECKING:  # the envs stage is imported when first used
    from colourgym.envs._objects import ObsMode

#: Most simulated samples one pre-training may ask for (a few seconds per 10,000).
MAX_PRETRAIN_SAMPLES = 1_000_000
#: Seed-stream roots: pre-training and evaluation of one seed never share an object.
PRETRAIN_STREAM, EVALUATE_STREAM = 0, 1
#: Range of the fixed camera's white-balance preset pre-training draws each cell's camera
#: from, kelvin, uniform in mired: a camera's daylight presets (5500 K is the default one).
PRETRAIN_WHITE_BALANCE_CCT = (4500.0, 6500.0)
#: The key, after the stream and the cell, of the stream the cell's camera is drawn from.
_CAMERA_KEY = 7


@dataclass(frozen=True, eq=False)
class Simulated:
    """Objects of simulated scenes with what simulated people said about them.

    Attributes
    ----------
    X
        Mean sRGB (0-255) of each object, ``(n, 3)``.
    answers
        What the person answered (slips included).
    names
        The person's slip-free names: what "naming as people do" is scored against.
    group, groups
        Each object's cell (scenario, regime, oracle).
    camera
        The camera model's settings.
    """

    X: np.ndarray
    answers: np.ndarray
    names: np.ndarray
    group: np.ndarray
    groups: tuple[dict, ...]
    camera: dict


def make_crowd(oracle: str, options: Mapping[str, Any], people: int, vocabulary) -> list:
    """Who names: ``people`` members of the population, or one person of another oracle."""
    from colourgym.envs._objects import check_scene_oracle
    from colourgym.oracle._registry import ORACLES, make_oracle

    ORACLES.check_name(oracle)
    options = dict(options)
    if oracle == "population":
        taken = sorted({"member", "size"} & set(options))
        if taken:
            raise ColourGymError(
                f"oracle options {', '.join(taken)} are set by people; remove them"
            )
        crowd = [
            make_oracle(
                oracle, **{**options, "vocabulary": vocabulary, "member": i, "size": people}
            )  # fmt: skip
            for i in range(people)
        ]
    else:
        crowd = [make_oracle(oracle, **{**options, "vocabulary": vocabulary})]
    for person in crowd:
        check_scene_oracle(person, oracle)
    return crowd


def simulate(
    cells: Sequence[tuple[str, str]], crowd: Sequence, n: int, seed: int, *, stream: int,
    obs_mode: ObsMode = "features", scenario_options: Mapping[str, Mapping[str, Any]] | None = None,
    progress: Callable[[int, int, str], None] | None = None, oracle: str | None = None,
    cameras: Sequence[Any] | None = None, pipeline=None,
) -> Simulated:  # fmt: skip
    """``n`` objects shared evenly over ``cells``, each cell from streams of its own.

    Each frame is named by the next person of ``crowd``. The streams are spawned from
    ``seed`` with the key ``(stream, cell)``. ``cameras``: a
    :class:`~colourgym.optics.CameraModel` per cell (the default camera if ``None``).
    ``pipeline``: a :class:`~colourgym.learners.FeaturePipeline` whose constancy corrects
    each object's colour by its frame's light (``X`` is then the corrected colours, and
    the light's colour beside each where the pipeline gives the learner the light).
    """
    from colourgym.bench._dataset import frame_context, name, observe
    from colourgym.envs._objects import ObjectSource
    from colourgym.scene._scenarios import make_scenario
    from colourgym.utils._seeding import spawn_streams

    scenario_options = {k: dict(v) for k, v in (scenario_options or {}).items()}
    shares = np.full(len(cells), n // len(cells))
    shares[: n % len(cells)] += 1
    X: list[np.ndarray] = []
    answers: list[str] = []
    names: list[str] = []
    group: list[np.ndarray] = []
    groups: list[dict[str, Any]] = []
    camera = None
    who = oracle or getattr(crowd[0], "name", None) or "person"
    for i, ((s, r), k) in enumerate(zip(cells, shares, strict=True)):
        if k == 0:
            continue
        scen = make_scenario(s, **_cell_options(s, r, scenario_options.get(s, {})))
        estimators = () if pipeline is None or pipeline.constancy is None else (
            pipeline.constancy,
        )  # fmt: skip
        source = (ObjectSource(scen, obs_mode, estimators=estimators) if cameras is None
                  else ObjectSource(scen, obs_mode, camera=cameras[i],
                                    estimators=estimators))  # fmt: skip
        camera = dataclasses.asdict(source.camera)
        streams = spawn_streams(np.random.SeedSequence(seed, spawn_key=(stream, i)))
        try:
            seen = observe(source, streams, int(k))
        finally:
            source.close()
        said = name(seen, crowd[0], streams.oracle, people=list(crowd))
        if pipeline is not None and (estimators or pipeline.sun_feature):
            sun = seen.sun if pipeline.sun_feature else None  # computed only if needed
            X.append(pipeline.inputs(seen.X, *frame_context(pipeline, seen.lights, sun)))
        else:
            X.append(seen.X)
        answers.extend(str(a) for a in said.answers)
        names.extend(str(a) for a in said.names)
        group.append(np.full(len(seen.X), len(groups)))
        groups.append({"source": "simulation", "scenario": s, "regime": r, "oracle": who})
        if cameras is not None:
            groups[-1]["white_balance_cct"] = round(float(cameras[i].white_balance_cct), 1)
        if progress is not None:
            progress(i + 1, len(cells), f"{s} {r}")
    group_ = np.concatenate(group).astype(np.int16)
    return Simulated(
        np.vstack(X), np.array(answers), np.array(names), group_, tuple(groups), camera or {}
    )


def _cell_options(scenario: str, regime: str | None, options: Mapping[str, Any]) -> dict:
    from colourgym.bench._suites import INDOOR_LAMPS, INDOOR_SCENARIOS

    out = dict(options)
    if regime is not None:
        out["regime"] = INDOOR_LAMPS.get(regime, regime) if scenario in INDOOR_SCENARIOS else (
            regime
        )  # fmt: skip
    return out


def check_cells(
    scenarios: Sequence[str], regimes: Sequence[str] | None, *, day: bool = False
) -> list[tuple[str, str]]:
    """The scenario x regime cells to pre-train on; unknown names refused before any work.

    ``regimes`` empty or ``None``: each scenario's default regime, or with ``day`` every
    regime of :data:`~colourgym.scene.DAY_REGIMES` an outdoor scenario has (an indoor one
    keeps its default). A suite's ``noon`` and ``dusk`` name the webcam's ``window`` and
    ``A`` lamps, as in the bench.
    """
    from colourgym.bench._suites import INDOOR_LAMPS, INDOOR_SCENARIOS
    from colourgym.scene._lighting import DAY_REGIMES, REGIME_ALIASES
    from colourgym.scene._scenarios import SCENARIOS, make_scenario, scenario_regimes

    if not scenarios:
        raise ColourGymError("give at least one scenario")
    cells: list[tuple[str, str]] = []
    for s in scenarios:
        SCENARIOS.check_name(s)
        wanted: Sequence[str | None] = regimes or [None]
        if not regimes and day and s not in INDOOR_SCENARIOS:
            wanted = [r for r in DAY_REGIMES if r in scenario_regimes(s)] or [None]
        for r in wanted:
            if r is not None:
                valid = scenario_regimes(s)
                lamp = INDOOR_LAMPS.get(r, r) if s in INDOOR_SCENARIOS else r
                if lamp not in valid and REGIME_ALIASES.get(lamp) not in valid:
                    raise ColourGymError(
                        f"unknown regime {r!r} for {s}; valid regimes: {', '.join(valid)}"
                    )
            else:
                r = make_scenario(s).config.regime
            cells.append((s, r))
    return cells


def cell_cameras(n_cells: int, seed: int, white_balance_cct) -> list | None:
    """A camera per cell, its white-balance preset drawn from ``white_balance_cct``.

    Kelvin, uniform in mired, on a stream of the cell's own; ``None`` for the default camera.
    """
    from colourgym.optics import CameraModel

    if white_balance_cct is None:
        return None
    lo, hi = (float(v) for v in white_balance_cct)
    if not 2500.0 <= lo <= hi <= 25000.0:
        raise ColourGymError(
            f"white_balance_cct must be a range within 2500-25000 K, low first, got "
            f"{tuple(white_balance_cct)!r}"
        )
    cameras = []
    for i in range(n_cells):
        u = np.random.default_rng(
            np.random.SeedSequence(seed, spawn_key=(PRETRAIN_STREAM, i, _CAMERA_KEY))
        ).random()
        mired = 1e6 / hi + u * (1e6 / lo - 1e6 / hi)
        cameras.append(CameraModel(white_balance_cct=1e6 / mired))
    return cameras


def drawn(cells: Sequence[tuple[str, str]], white_balance_cct) -> dict[str, Any]:
    """What pre-training draws from: each regime's ranges, and the cameras' presets."""
    from colourgym.scene._lighting import REGIMES
    from colourgym.scene._scenarios import make_scenario

    regimes = {}
    for _, r in cells:
        reg = REGIMES.get(r)
        if reg is not None and r not in regimes:
            regimes[r] = {
                "sun_elevation_deg": list(reg.elevation_deg),
                "sun_azimuth": (
                    "behind the camera, within 50 deg"
                    if reg.sun_behind
                    else "all around the camera"
                ),  # fmt: skip
                "aerosol_optical_depth": list(reg.turbidity),
                "precipitable_water_cm": list(reg.water),
                "cloud_oktas": list(reg.cloud_oktas),
                "fog_per_m": list(reg.fog_density),
                "gloss": list(reg.gloss),
            }
    wear = {}
    for sc, _ in cells:
        jitter = getattr(make_scenario(sc).config, "paint_jitter", None)
        if jitter is not None:
            wear[sc] = float(jitter)
    return {
        "regimes": regimes,
        "paint_jitter": wear,
        "white_balance_cct": None if white_balance_cct is None else list(white_balance_cct),
    }


def describe_drawn(model: ColourModel) -> list[str]:
    """Lines saying what a pre-trained model was drawn from, for a person to read."""
    info = model.provenance.get("drawn") or {}
    lines = []
    for r, ranges in info.get("regimes", {}).items():
        sun = ranges["sun_elevation_deg"]
        aod = ranges["aerosol_optical_depth"]
        extra = ""
        if ranges["cloud_oktas"][1] > 0:
            extra += f", cloud {ranges['cloud_oktas'][0]:g}-{ranges['cloud_oktas'][1]:g} oktas"
        if ranges["fog_per_m"][1] > 0:
            extra += f", fog {ranges['fog_per_m'][0]:g}-{ranges['fog_per_m'][1]:g}/m"
        around = f", {ranges['sun_azimuth']}" if "sun_azimuth" in ranges else ""
        lines.append(f"{r}: sun {sun[0]:g} to {sun[1]:g} deg up{around}, aerosol optical depth "
                     f"{aod[0]:g}-{aod[1]:g}{extra}")  # fmt: skip
    for sc, jitter in info.get("paint_jitter", {}).items():
        lines.append(f"{sc}: paints worn by up to +-{jitter:g} per channel, scene by scene")
    cct = [g["white_balance_cct"] for g in model.groups if "white_balance_cct" in g]
    if cct:
        rng = cast("Sequence[float]", info.get("white_balance_cct"))
        lines.append(f"camera: fixed white balance drawn per cell from {rng[0]:g}-{rng[1]:g} K "
                     f"(drew {min(cct):.0f}-{max(cct):.0f} K over {len(cct)} cells)")  # fmt: skip
    return lines


def pretrain(
    scenarios: Sequence[str],
    regimes: Sequence[str] | None = None,
    *,
    learner: str = "paper-knn",
    learner_options: Mapping[str, Any] | None = None,
    oracle: str = "population",
    oracle_options: Mapping[str, Any] | None = None,
    people: int = 20,
    n: int = 2000,
    seed: int = 0,
    obs_mode: ObsMode = "features",
    scenario_options: Mapping[str, Mapping[str, Any]] | None = None,
    vocabulary: str = "paper9",
    data=None,
    progress: Callable[[int, int, str], None] | None = None,
    white_balance_cct: tuple[float, float] | None = PRETRAIN_WHITE_BALANCE_CCT,
    features: str | None = None,
) -> ColourModel:
    """Simulated objects under many lights, named by simulated people: a model to export.

    The ``n`` objects are shared out evenly over the scenario x regime cells (domain
    randomisation): by default every regime of a day at sea for an outdoor scenario
    (:data:`~colourgym.scene.DAY_REGIMES`: each draws its sun's height, turbidity, water
    vapour, cloud and fog within its ranges, scene by scene, and the paints' wear), and for
    each cell a camera whose white-balance preset is drawn from ``white_balance_cct``. Each
    cell draws its scenes, noise and answers from streams of its own, spawned from ``seed``
    and the cell's place, so a cell's samples do not depend on the others. What was drawn is
    recorded in the model (:func:`drawn`). With ``oracle="population"`` each frame is named
    by the next of ``people`` members of the seeded population (as the bench's prior is), so
    the model learns how people in general name colours, not one person.

    Parameters
    ----------
    scenarios, regimes
        The cells; see :func:`check_cells` (``regimes`` ``None``: the day's).
    learner, learner_options
        A registered learner and its hyperparameters (JSON scalars).
    oracle, oracle_options, people
        Who names the objects.
    n
        Simulated samples in all.
    seed
        Seed of the scenes, the answers and the learner.
    obs_mode
        ``"features"`` (the patch sampler, the default) or ``"image"`` (pyrender frames).
    scenario_options
        Options per scenario (``{"webcam": {"paints": "prototypes"}}``).
    vocabulary
        The names.
    data
        Real samples to add (:func:`colourgym.deploy.read_samples`), as answers of real
        people; for the ``prior`` learner, what it adapts to. With ``+sun`` every sample
        needs its sun's position (:attr:`~colourgym.deploy.Samples.sun`: a teaching
        session's answers have it), which goes after its colour; refused
        (:func:`check_data_pipeline`) before any scene is drawn otherwise.
    progress
        Called with (cells done, cells, what) after each cell.
    white_balance_cct
        Range of each cell's fixed white-balance preset, kelvin, uniform in mired
        (:data:`PRETRAIN_WHITE_BALANCE_CCT`); ``None``: every cell the default camera.
    features
        The feature pipeline (:class:`~colourgym.learners.FeaturePipeline`, by name:
        ``"grey-world+lab"``); ``None``: the seed paper's mean sRGB. Its estimator corrects
        every sample by its frame's light, and the model file records it, so that
        :class:`~colourgym.deploy.ColourNamer` corrects each frame the same way; with
        ``+light`` (``"grey-world+lab+light"``) each sample holds its frame's light's colour
        too, and the namer gives the learner each frame's; with ``+sun`` (``"lab+sun"``)
        the sun's position in each sample's frame, and the namer takes each frame's
        (``sun=``; the ROS node from a topic, or from its clock, position and heading).

    Returns
    -------
    ColourModel
        Samples and recipe; :func:`colourgym.deploy.save_model` writes it.
    """
    from colourgym.bench._suites import learner_check
    from colourgym.envs._objects import OBS_MODES
    from colourgym.names._vocabulary import make_vocabulary

    if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= MAX_PRETRAIN_SAMPLES:
        raise ColourGymError(f"n must be an integer within 1-{MAX_PRETRAIN_SAMPLES}, got {n!r}")
    if not isinstance(people, int) or isinstance(people, bool) or not 1 <= people <= 10_000:
        raise ColourGymError(f"people must be an integer within 1-10000, got {people!r}")
    if obs_mode not in OBS_MODES[:2]:
        raise ColourGymError(f"unknown obs mode {obs_mode!r}; valid: image, features")
    from colourgym.envs._objects import check_estimators
    from colourgym.learners._pipeline import FeaturePipeline

    pipeline = FeaturePipeline.parse(features)
    if pipeline.constancy is not None:
        check_estimators((pipeline.constancy,), obs_mode)
    cells = check_cells(scenarios, regimes, day=True)
    check_sun_cells(pipeline, cells)  # before any scene is drawn
    if data is not None:
        check_data_pipeline(pipeline, data)
    cameras = cell_cameras(len(cells), seed, white_balance_cct)
    voc = make_vocabulary(vocabulary)
    learner_options = dict(learner_options or {})
    # Build (and with options, fit) the learner once now, as a suite does, so that bad
    # options fail before any scene is drawn.
    if learner == "prior" and {"prior_X", "prior_y"} & set(learner_options):
        raise ColourGymError(
            "the prior learner's prior is the model's simulated samples; "
            "do not pass prior_X or prior_y"
        )
    learner_check(learner, learner_options)
    oracle_options = dict(oracle_options or {})
    crowd = make_crowd(oracle, oracle_options, people, voc)
    sim = simulate(cells, crowd, n, seed, stream=PRETRAIN_STREAM, obs_mode=obs_mode,
                   scenario_options=scenario_options, progress=progress,
                   oracle=oracle, cameras=cameras, pipeline=pipeline)  # fmt: skip
    y = np.array([voc.index(a) for a in sim.answers], dtype=np.int16)
    model_features = {
        **DEFAULT_FEATURES,
        # Drawn per cell: the range, not the last cell's preset (each group has its own).
        "camera": sim.camera
        if white_balance_cct is None
        else {**sim.camera, "white_balance_cct": [float(v) for v in white_balance_cct]},
        "observed_with": "patch sampler" if obs_mode == "features" else "pyrender images",
        **pipeline.describe(),
    }
    model = ColourModel(
        learner=learner, params=learner_options, vocabulary=voc, X=sim.X, y=y,
        real=np.zeros(len(y), bool), group=sim.group, groups=sim.groups, seed=seed,
        features=model_features,
        provenance=provenance(
            made_by="colourgym pretrain", scenarios=list(scenarios),
            regimes=[r for _, r in cells], oracle=oracle, oracle_options=oracle_options,
            people=len(crowd), seed=seed, n=len(y), obs_mode=obs_mode,
            drawn=drawn(cells, white_balance_cct),
        ),
    )  # fmt: skip
    if data is not None:
        model = data.to_model(model)
    return model


def check_sun_cells(pipeline, cells: Sequence[tuple[str, str]]) -> None:
    """Refuse a ``+sun`` pipeline on a scenario without a sun (the webcam's room)."""
    from colourgym.bench._suites import INDOOR_SCENARIOS

    indoor = sorted({s for s, _ in cells if s in INDOOR_SCENARIOS})
    if pipeline.sun_feature and indoor:
        raise ColourGymError(
            f"the feature pipeline {pipeline.name!r} sees the sun's position, and "
            f"{', '.join(indoor)} is indoors, under lamps: leave it out, or leave out +sun"
        )


def check_data_pipeline(pipeline, samples) -> None:
    """Refuse samples read from files for a pipeline that needs what their frames said.

    A pipeline that divides out the frame's light is refused whatever the samples: a file
    holds mean colours, not their frames. One that sees the sun's position (``+sun``) takes
    ``samples`` (:class:`~colourgym.deploy.Samples`) only where their files gave every
    one's sun (a teaching session's answers, a CSV or ``labels.csv`` with ``sun_elevation``
    and ``sun_azimuth``).
    """
    if pipeline.constancy is not None:
        raise ColourGymError(
            f"the feature pipeline {pipeline.name!r} divides each frame's light out, and "
            "samples read from files are mean colours without their frames; add real answers "
            "with ColourNamer.add (it corrects each by its frame), or use a pipeline without "
            "an estimator (the plain one, lab, or lab+sun for samples with their sun)"
        )
    if not pipeline.sun_feature:
        return
    lacking = samples.without_sun()
    if lacking.any():
        where = samples.sources(lacking)
        shown = ", ".join(where[:3]) + (f" and {len(where) - 3} more" if len(where) > 3 else "")
        k = int(lacking.sum())
        raise ColourGymError(
            f"the feature pipeline {pipeline.name!r} sees the sun's position, and {k} of the "
            f"{len(lacking)} samples read from files {'has' if k == 1 else 'have'} none "
            f"(from {shown}); give each its sun_elevation and sun_azimuth (a teaching "
            "session's answers, a CSV of R,G,B,label,sun_elevation,sun_azimuth), add real "
            "answers with ColourNamer.add (give it the frame's sun=), or leave out +sun"
        )
