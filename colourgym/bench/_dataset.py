"""Pools and held-out sets of objects, rendered and named, for one seeded run."""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from colourgym.envs._objects import ObjectSource
from colourgym.oracle._person import SimulatedPerson
from colourgym.utils._errors import ColourGymError
from colourgym.utils._seeding import SeedStreams, spawn_streams


@dataclass(frozen=True, eq=False)
class Dataset:
    """Features of rendered objects with what a person says about them.

    Attributes
    ----------
    X_pool
        Features of the objects the learner may ask about, ``(n_pool, n_features)``.
    answers_pool
        What the person answers when asked about each pool object (with their slips).
    X_test
        Features of the held-out objects, ``(n_test, n_features)``.
    y_test
        The person's names for them without slips: the target of "naming as people do".
    n_frames
        Frames rendered to collect the objects.
    names_pool, confidence_pool
        The person's slip-free name for each pool object and its probability: what a person
        who teaches (the ``teacher`` strategy) chooses by.
    answers_test
        What the person answers about each held-out object (with their slips).
    seconds_pool
        Seconds the person takes to answer about each pool object.
    conditions_pool
        The conditions (``Scene.conditions``: the light drawn) of each pool object's scene.
    lights_pool, lights_test
        The light of each object's frame, ``(n, 3)`` green = 1, by each illuminant estimator
        the source was asked for (:attr:`colourgym.envs.SceneView.lights`).
    sun_pool, sun_test
        The sun's position in each object's frame, ``(n, 2)``: elevation and azimuth from
        the camera's heading, degrees (:meth:`~colourgym.scene.Scene.sun_position`; NaN in
        a room).
    """

    X_pool: np.ndarray
    answers_pool: np.ndarray
    X_test: np.ndarray
    y_test: np.ndarray
    n_frames: int
    names_pool: np.ndarray | None = None
    confidence_pool: np.ndarray | None = None
    answers_test: np.ndarray | None = None
    seconds_pool: np.ndarray | None = None
    conditions_pool: tuple[dict, ...] | None = None
    lights_pool: dict | None = None
    lights_test: dict | None = None
    sun_pool: np.ndarray | None = None
    sun_test: np.ndarray | None = None

    def features(self, pipeline) -> tuple[np.ndarray, np.ndarray]:
        """``X_pool`` and ``X_test`` as a feature pipeline gives them to its learner.

        ``pipeline`` is a :class:`~colourgym.learners.FeaturePipeline`: the colours are
        corrected by the estimate of their frame's light, then put in its colour space.
        """
        if pipeline.plain:
            return self.X_pool, self.X_test
        out = []
        for X, lights, sun in ((self.X_pool, self.lights_pool, self.sun_pool),
                               (self.X_test, self.lights_test, self.sun_test)):  # fmt: skip
            light, sun = frame_context(pipeline, lights, sun)
            out.append(np.ascontiguousarray(pipeline.transform(X, light, sun), dtype=np.float64))
        return out[0], out[1]

    def conditions_of(self, index: int) -> dict | None:
        """The conditions of pool object ``index``'s scene; ``None`` if not kept."""
        if self.conditions_pool is None or not 0 <= index < len(self.conditions_pool):
            return None
        return self.conditions_pool[index]


def frame_context(pipeline, lights, sun) -> tuple:
    """What a feature pipeline needs of objects' frames beside their colours: ``(light, sun)``.

    ``lights``: the objects' light by estimator (``{name: (n, 3)}``); ``sun``: their sun
    positions ``(n, 2)`` (NaN where unknown). The light of the pipeline's estimator (``None``
    without constancy) and the sun positions (``None`` without ``+sun``), each checked.
    """
    light = None
    if pipeline.constancy is not None:
        if not lights or pipeline.constancy not in lights:
            raise ValueError(f"the objects were observed without {pipeline.constancy}'s "
                             "estimate of their frames' light")  # fmt: skip
        light = lights[pipeline.constancy]
    return light, (check_sun_known(sun) if pipeline.sun_feature else None)


def check_sun_known(sun) -> np.ndarray:
    """Objects' sun positions for a ``+sun`` pipeline: an error if unknown (a room's objects)."""
    if sun is None or np.isnan(sun).any():
        raise ColourGymError("a +sun feature pipeline needs the sun's position, and these "
                             "objects were seen without one (in a room)")  # fmt: skip
    return sun


def sun_of(scene) -> tuple[float, float]:
    """:meth:`~colourgym.scene.Scene.sun_position`, NaN for a scene without a sun."""
    position = scene.sun_position()
    return (np.nan, np.nan) if position is None else position


@dataclass(frozen=True, eq=False)
class Observed:
    """Objects shown by a run of frames, before anyone names them.

    Attributes
    ----------
    views
        The frames' scenes with the objects each shows, in order.
    X
        Features of the first ``n`` objects shown.
    n
        Objects kept (the last frame may show more; they are named, then dropped, so that
        the oracle stream moves on as it would had they been kept).
    frames
        Frames rendered.
    lights
        Each of the first ``n`` objects' frame's light by each estimator of the source,
        ``(n, 3)`` per estimator name.
    """

    views: list
    X: np.ndarray
    n: int
    frames: int
    lights: dict | None = None

    @functools.cached_property
    def sun(self) -> np.ndarray:
        """Each of the first ``n`` objects' frame's sun position, ``(n, 2)`` (:func:`sun_of`)."""
        out = [sun_of(scene) for scene, objects in self.views for _ in objects]
        return np.array(out[: self.n], dtype=np.float64).reshape(-1, 2)

    @property
    def conditions(self) -> tuple[dict, ...]:
        """Each of the first ``n`` objects' scene's conditions."""
        out = [scene.conditions for scene, objects in self.views for _ in objects]
        return tuple(out[: self.n])


@dataclass(frozen=True, eq=False)
class Named:
    """What one person says about observed objects (first ``n`` only)."""

    answers: np.ndarray
    names: np.ndarray
    confidence: np.ndarray
    seconds: np.ndarray | None


def observe(
    source: ObjectSource, streams: SeedStreams, n_objects: int, *, max_frames: int = 100_000
) -> Observed:
    """Sample and observe scenes until ``n_objects`` objects have been shown.

    Scenes are drawn in batches (:meth:`ObjectSource.views_showing`), as one at a time.
    """
    views, feats, count, frames = [], [], 0, 0
    lights: dict[str, list] = {m: [] for m in getattr(source, "estimators", ())}
    for view in source.views_showing(streams, n_objects):
        if frames >= max_frames:
            raise RuntimeError(
                f"only {count} of {n_objects} objects were visible in {frames} frames"
            )
        frames += 1
        if not len(view.visible):
            continue
        objects = [view.scene.objects[i] for i in view.visible]
        views.append((view.scene, objects))
        feats.append(view.features)
        for m, rows in lights.items():
            rows.append(np.repeat(view.lights[m][None], len(objects), axis=0))
        count += len(objects)
    kept = {m: np.vstack(rows)[:n_objects] for m, rows in lights.items()}
    return Observed(views, np.vstack(feats)[:n_objects], n_objects, frames, kept)


def name(
    observed: Observed,
    person: SimulatedPerson,
    rng: np.random.Generator,
    timing: np.random.Generator | None = None,
    *,
    people: list[SimulatedPerson] | None = None,
) -> Named:
    """The person's answers (from ``rng``), slip-free names, their probability and timing.

    With ``people``, the frames are named by each of them in turn (the first frame by
    ``people[0]``, the next by ``people[1]``...) and ``person`` is ignored.
    """
    answers, names, confidence, seconds = [], [], [], []
    askers = [person] if people is None else list(people)
    # Every frame's percepts at once, by who names it (the same numbers as frame by frame).
    labs: list = [None] * len(observed.views)
    for j, who in enumerate(askers):
        labs[j :: len(askers)] = who.percepts(observed.views[j :: len(askers)])
    for i, lab in enumerate(labs):
        who = askers[i % len(askers)]
        proba = who.name_probabilities(lab)
        said = [who.vocabulary.terms[j] for j in proba.argmax(axis=1)]  # names_of(lab)
        names.extend(said)
        confidence.extend(proba.max(axis=1).tolist())
        # who.answer(scene, objects, rng), from the percepts and names known already
        answers.extend(who.answer_percepts(lab, rng, names=said))
        if timing is not None:
            seconds.extend(who.response_times(lab, timing).tolist())
    k = observed.n
    return Named(
        np.array(answers[:k]), np.array(names[:k]), np.array(confidence[:k]),
        np.array(seconds[:k]) if timing is not None else None,
    )  # fmt: skip


def collect(
    source: ObjectSource,
    person: SimulatedPerson,
    streams: SeedStreams,
    n_objects: int,
    *,
    max_frames: int = 100_000,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Observe scenes until ``n_objects`` objects have been shown.

    Returns features (mean RGB of the named part), the person's answers (from the oracle
    stream), their slip-free names, the probability of those names, and the number of frames
    rendered.
    """
    seen = observe(source, streams, n_objects, max_frames=max_frames)
    said = name(seen, person, streams.oracle)
    return seen.X, said.answers, said.names, said.confidence, seen.frames


def make_dataset(
    source: ObjectSource,
    person: SimulatedPerson,
    streams: SeedStreams,
    *,
    n_pool: int,
    n_test: int,
    test_source: ObjectSource | None = None,
) -> Dataset:
    """Draw the pool, then the held-out set (from ``test_source`` if given), from the streams."""
    pool = observe(source, streams, n_pool)
    test = observe(test_source or source, streams, n_test)
    return _dataset(pool, test, person, streams.oracle, streams.timing)


def _dataset(pool, test, person, rng, timing) -> Dataset:
    p = name(pool, person, rng, timing)
    t = name(test, person, rng)
    return Dataset(
        pool.X, p.answers, test.X, t.names, pool.frames + test.frames, p.names, p.confidence,
        t.answers, p.seconds, pool.conditions, pool.lights, test.lights, pool.sun, test.sun,
    )  # fmt: skip


def make_datasets(
    source: ObjectSource,
    people: Mapping[str, SimulatedPerson],
    seed: int,
    *,
    n_pool: int,
    n_test: int,
    test_source: ObjectSource | None = None,
) -> dict[str, Dataset]:
    """One set of objects for ``seed``, named by each person: paired datasets.

    The objects come from the seed's scene and render streams; each person answers from a
    fresh copy of the seed's oracle (and timing) stream, as if they were the only one asked,
    so each dataset equals :func:`make_dataset` with that person alone.
    """
    streams = spawn_streams(seed)
    pool = observe(source, streams, n_pool)
    test = observe(test_source or source, streams, n_test)
    out = {}
    for key, person in people.items():
        fresh = spawn_streams(seed)
        out[key] = _dataset(pool, test, person, fresh.oracle, fresh.timing)
    return out
