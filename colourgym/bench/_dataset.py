"""Pools and held-out sets of objects, rendered and named, for one seeded run."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.envs._objects import ObjectSource
from colourgym.oracle._person import SimulatedPerson
from colourgym.utils._seeding import SeedStreams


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
    """

    X_pool: np.ndarray
    answers_pool: np.ndarray
    X_test: np.ndarray
    y_test: np.ndarray
    n_frames: int
    names_pool: np.ndarray | None = None
    confidence_pool: np.ndarray | None = None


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
    feats, answers, truth, confidence = [], [], [], []
    frames = 0
    while len(truth) < n_objects:
        if frames >= max_frames:
            raise RuntimeError(
                f"only {len(truth)} of {n_objects} objects were visible in {frames} frames"
            )
        view = source.view(streams)
        frames += 1
        if not len(view.visible):
            continue
        objects = [view.scene.objects[i] for i in view.visible]
        feats.append(view.features)
        truth.extend(person.true_names(view.scene, objects))
        proba = person.name_probabilities(person.percept(view.scene, objects))
        confidence.extend(proba.max(axis=1).tolist())
        answers.extend(person.answer(view.scene, objects, streams.oracle))
    X = np.vstack(feats)[:n_objects]
    k = n_objects
    return X, np.array(answers[:k]), np.array(truth[:k]), np.array(confidence[:k]), frames


def make_dataset(
    source: ObjectSource,
    person: SimulatedPerson,
    streams: SeedStreams,
    *,
    n_pool: int,
    n_test: int,
) -> Dataset:
    """Draw the pool, then the held-out set, from the run's streams."""
    X_pool, answers, names, confidence, f1 = collect(source, person, streams, n_pool)
    X_test, _, y_test, _, f2 = collect(source, person, streams, n_test)
    return Dataset(X_pool, answers, X_test, y_test, f1 + f2, names, confidence)
