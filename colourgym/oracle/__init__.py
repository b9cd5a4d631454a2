"""Oracle stage: people who answer colour names about what they see in the scene."""

from colourgym.names._model import soft_naming
from colourgym.oracle._answer import Answer, BudgetExhausted, Oracle
from colourgym.oracle._fit import (
    LAPSE_FLOOR,
    PersonaFit,
    PersonaScore,
    fit_persona,
    noise_draws,
    read_outcomes,
    score_persona,
    split_answers,
)
from colourgym.oracle._fitted import load_persona, save_persona
from colourgym.oracle._perception import (
    DEFICIENCIES,
    ViewingConditions,
    cvd_matrix,
    perceive_colours,
    perceive_pixels,
    perceive_surfaces,
)
from colourgym.oracle._person import NOT_SURE, Persona, ScreenPerson, SimulatedPerson
from colourgym.oracle._population import PopulationConfig, sample_population
from colourgym.oracle._registry import FITTED_PREFIX, ORACLES, list_oracles, make_oracle
from colourgym.oracle._terminal import TerminalPerson

__all__ = [
    "DEFICIENCIES",
    "FITTED_PREFIX",
    "LAPSE_FLOOR",
    "NOT_SURE",
    "ORACLES",
    "Answer",
    "BudgetExhausted",
    "Oracle",
    "Persona",
    "PersonaFit",
    "PersonaScore",
    "PopulationConfig",
    "ScreenPerson",
    "SimulatedPerson",
    "TerminalPerson",
    "ViewingConditions",
    "cvd_matrix",
    "fit_persona",
    "list_oracles",
    "load_persona",
    "make_oracle",
    "noise_draws",
    "perceive_colours",
    "perceive_pixels",
    "perceive_surfaces",
    "read_outcomes",
    "sample_population",
    "save_persona",
    "score_persona",
    "split_answers",
    "soft_naming",
]
