"""A persona fitted to a real person's recorded answers (``colourgym oracle-fit``).

The answers are anything :func:`~colourgym.deploy.read_samples` reads (a CSV of
``R,G,B,label``, a folder of images with ``labels.csv``, COCO, a ROS bag), in the order they
were given; an abstention is the label ``?`` (or any answer the vocabulary reads as one, such
as ``not sure``). Each answer's stimulus is the region's mean colour from the camera, sRGB
under the camera's white balance, seen as :func:`~colourgym.oracle.perceive_colours` sees it.
A seeded share of the answers is held out; the persona is fitted on the rest
(:func:`~colourgym.oracle.fit_persona`) and saved as a persona file, and every registered
simulated person and the fitted one are scored on the held-out answers.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypedDict

import numpy as np

from colourgym.utils._errors import ColourGymError


class _Score(TypedDict):
    """One oracle's score on the held-out answers, as the report lists it."""

    oracle: str
    log_likelihood: float
    agreement: float


def read_answers(path: str | Path, vocabulary: str = "paper9") -> tuple[np.ndarray, np.ndarray]:
    """Recorded answers: each one's colour (encoded sRGB in [0, 1]) and outcome class.

    Outcomes are :func:`~colourgym.oracle.read_outcomes` of the labels (an abstention is the
    vocabulary's size).
    """
    from colourgym.deploy._data import read_samples
    from colourgym.oracle._fit import read_outcomes

    samples = read_samples(path)
    try:
        outcomes = read_outcomes(list(samples.labels), vocabulary)
    except ColourGymError as exc:
        raise ColourGymError(f"{path}: {exc}") from None
    return np.clip(samples.X / 255.0, 0.0, 1.0), outcomes


def registered_personas(vocabulary: str = "paper9") -> dict[str, Any]:
    """Each registered simulated person, built with its defaults (not ``terminal``, ``fitted``)."""
    from colourgym.oracle._person import SimulatedPerson
    from colourgym.oracle._registry import ORACLES

    out = {}
    for name in ORACLES.names():
        if name in ("terminal", "fitted"):
            continue
        person = ORACLES.make(name, vocabulary=vocabulary)
        if isinstance(person, SimulatedPerson):
            out[name] = person
    return out


def oracle_fit(
    answers: str | Path, *, out: str | Path | None = None, vocabulary: str = "paper9",
    held_out: float = 0.25, seed: int = 0, shift_prior: float | None = None,
) -> dict[str, Any]:  # fmt: skip
    """Fit a persona to the answers in ``answers``, save it in ``out``, and score everyone.

    Returns
    -------
    dict
        The answers' counts, the fitted persona, and ``scores``: for the fitted persona and
        each registered one, its held-out log-likelihood per answer and agreement, best first.
    """
    from colourgym.oracle._fit import fit_persona, score_persona, split_answers
    from colourgym.oracle._fitted import persona_to_dict, save_persona
    from colourgym.utils._progress import Progress

    srgb, outcomes = read_answers(answers, vocabulary)
    questions = np.arange(1, len(outcomes) + 1)
    train, test = split_answers(len(outcomes), held_out, seed)
    registered = registered_personas(vocabulary)
    progress = Progress(1 + 1 + len(registered), "oracle-fit", unit="step")
    fit = fit_persona(srgb[train], outcomes[train], vocabulary, seed=seed,
                      shift_prior=shift_prior)  # fmt: skip
    progress.update(what=f"fitted on {len(train)} answers")
    people = {"fitted": fit.persona}
    kinds = {"fitted": (12, 6.0)}
    for name, person in registered.items():
        people[name] = person.persona
        kinds[name] = (person.k, person.kernel)
    scores: list[_Score] = []
    for name, persona in people.items():
        k, kernel = kinds[name]
        s = score_persona(persona, srgb[test], outcomes[test], questions[test], vocabulary,
                          k=k, kernel=kernel, seed=seed)  # fmt: skip
        scores.append({"oracle": name, "log_likelihood": s.log_likelihood,
                       "agreement": s.agreement})  # fmt: skip
        progress.update(what=f"scored {name}")
    progress.close()
    scores.sort(key=lambda r: (-r["log_likelihood"], -r["agreement"], r["oracle"]))
    from colourgym.names._vocabulary import make_vocabulary

    n_classes = len(make_vocabulary(vocabulary))
    report: dict[str, Any] = {
        "answers": str(answers), "n": int(len(outcomes)), "fitted_on": int(len(train)),
        "held_out": int(len(test)), "abstentions": int((outcomes == n_classes).sum()),
        "seed": int(seed), "vocabulary": vocabulary, "shift_prior": fit.shift_prior,
        "fit_log_likelihood": fit.log_likelihood, "persona": persona_to_dict(fit.persona),
        "scores": scores,
    }  # fmt: skip
    if out is not None:
        path = save_persona(out, fit.persona, vocabulary=vocabulary, fit={
            k: report[k] for k in ("answers", "n", "fitted_on", "held_out", "seed",
                                   "shift_prior", "scores")
        })  # fmt: skip
        report["persona_file"] = str(path)
    return report


def format_oracle_fit(report: dict[str, Any]) -> str:
    """The report as text: the fitted traits, then the held-out scores, best first."""
    from colourgym.names._vocabulary import BASIC_TERMS

    p = report["persona"]
    lines = [
        f"{report['n']} answers ({report['abstentions']} abstentions) from {report['answers']}: "
        f"fitted on {report['fitted_on']}, scored on {report['held_out']} held out "
        f"(seed {report['seed']})",
        f"fitted persona: lapse {p['lapse']:.3f}, noise {p['noise']:.2f} CIELAB, "
        f"abstain_margin {p['abstain_margin']:.3f}",
        f"centre shifts (L, a, b), prior sd {report['shift_prior']:g}:",
    ]
    shift = p["centre_shift"] or [[0.0, 0.0, 0.0]] * len(BASIC_TERMS)
    for term, row in zip(BASIC_TERMS, shift, strict=True):
        lines.append(f"  {term:7s} {row[0]:+6.2f} {row[1]:+6.2f} {row[2]:+6.2f}")
    lines.append("")
    lines.append("oracle        log-lik/answer  agreement   (held out)")
    for r in report["scores"]:
        lines.append(f"{r['oracle']:13s} {r['log_likelihood']:14.3f}  {r['agreement']:9.3f}")
    if "persona_file" in report:
        lines.append("")
        lines.append(f"wrote {report['persona_file']}: use it as --oracle fitted:"
                     f"{report['persona_file']}")  # fmt: skip
    return "\n".join(lines)
