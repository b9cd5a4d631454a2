"""A seeded population of simulated people, each with their own traits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colourgym.names._vocabulary import BASIC_TERMS
from colourgym.oracle._person import Persona
from colourgym.utils._errors import ColourGymError


@dataclass(frozen=True)
class PopulationConfig:
    """How the traits of a population's people are spread.

    Each person's trait is drawn uniformly from its range (``response_time`` log-uniformly),
    their category centres shifted by a normal offset per basic term and CIELAB axis.

    Attributes
    ----------
    centre_shift
        Standard deviation, CIELAB units per axis, of each person's shift of each term's
        centre.
    noise, lapse, modifier_rate, compound_rate, abstain_margin, fatigue, response_time
        Ranges ``(low, high)`` of the traits of :class:`~colourgym.oracle.Persona`.
    cvd_rate
        Fraction of people with a colour-vision deficiency (about 0.04 in a population of
        mixed sex of European descent: 8 % of men, 0.5 % of women), drawn as deutan, protan
        and tritan in the ratio 6 : 2 : 0.01.
    severity
        Range of a deficiency's severity.
    """

    centre_shift: float = 2.0
    noise: tuple[float, float] = (1.0, 4.0)
    lapse: tuple[float, float] = (0.005, 0.04)
    modifier_rate: tuple[float, float] = (0.0, 0.4)
    compound_rate: tuple[float, float] = (0.0, 0.2)
    abstain_margin: tuple[float, float] = (0.0, 0.15)
    fatigue: tuple[float, float] = (0.0, 1.0)
    response_time: tuple[float, float] = (1.2, 4.0)
    cvd_rate: float = 0.0
    severity: tuple[float, float] = (0.5, 1.0)

    def __post_init__(self) -> None:
        if self.centre_shift < 0:
            raise ColourGymError(f"centre_shift must be >= 0, got {self.centre_shift}")
        if not (0.0 <= self.cvd_rate <= 1.0):
            raise ColourGymError(f"cvd_rate must be within [0, 1], got {self.cvd_rate}")
        for name in (
            "noise", "lapse", "modifier_rate", "compound_rate", "abstain_margin", "fatigue",
            "response_time", "severity",
        ):  # fmt: skip
            lo, hi = getattr(self, name)
            if not (0 <= lo <= hi):
                raise ColourGymError(f"{name} must be a range 0 <= low <= high, got {(lo, hi)}")
        if self.lapse[1] >= 1 or self.severity[1] > 1 or self.response_time[0] <= 0:
            raise ColourGymError("lapse must stay below 1, severity within [0, 1], times > 0")


def sample_population(
    size: int, seed: int | np.random.SeedSequence = 0, config: PopulationConfig | None = None
) -> tuple[Persona, ...]:
    """Draw ``size`` personas from a seed.

    The same seed gives the same people, and person ``i`` is the same whatever ``size`` is
    (each is drawn from its own child of the seed).

    Parameters
    ----------
    size
        Number of people.
    seed
        Seed of the population.
    config
        Spread of the traits.
    """
    if not (isinstance(size, int | np.integer) and size >= 1):
        raise ColourGymError(f"population size must be an int >= 1, got {size!r}")
    config = config or PopulationConfig()
    ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(int(seed))
    people = []
    kinds = ("deutan", "protan", "tritan")  # the keys of DEFICIENCIES
    weights = np.array([6.0, 2.0, 0.01])
    for child in ss.spawn(int(size)):
        rng = np.random.default_rng(child)

        def draw(rng: np.random.Generator, r: tuple[float, float]) -> float:
            return float(rng.uniform(r[0], r[1]))

        shift = rng.normal(0.0, config.centre_shift, (len(BASIC_TERMS), 3))
        traits = {
            name: draw(rng, getattr(config, name))
            for name in (
                "noise", "lapse", "modifier_rate", "compound_rate", "abstain_margin", "fatigue",
            )
        }  # fmt: skip
        lo, hi = np.log(config.response_time)
        traits["response_time"] = float(np.exp(rng.uniform(lo, hi)))
        cvd = rng.random() < config.cvd_rate
        kind = kinds[int(rng.choice(3, p=weights / weights.sum()))]
        severity = draw(rng, config.severity)
        people.append(
            Persona(
                centre_shift=tuple(map(tuple, shift)),
                deficiency=kind if cvd else None,
                severity=severity if cvd else 1.0,
                **traits,
            )  # fmt: skip
        )
    return tuple(people)
