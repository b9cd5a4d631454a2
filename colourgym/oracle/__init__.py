"""Oracle stage: people who answer colour names about what they see in the scene."""

from colourgym.names._model import soft_naming
from colourgym.oracle._answer import Answer, BudgetExhausted, Oracle
from colourgym.oracle._perception import (
    DEFICIENCIES,
    ViewingConditions,
    cvd_matrix,
    perceive_pixels,
    perceive_surfaces,
)
from colourgym.oracle._person import NOT_SURE, Persona, ScreenPerson, SimulatedPerson
from colourgym.oracle._population import PopulationConfig, sample_population
from colourgym.oracle._registry import ORACLES, list_oracles, make_oracle
from colourgym.oracle._terminal import TerminalPerson

__all__ = [
    "DEFICIENCIES",
    "NOT_SURE",
    "ORACLES",
    "Answer",
    "BudgetExhausted",
    "Oracle",
    "Persona",
    "PopulationConfig",
    "ScreenPerson",
    "SimulatedPerson",
    "TerminalPerson",
    "ViewingConditions",
    "cvd_matrix",
    "list_oracles",
    "make_oracle",
    "perceive_pixels",
    "perceive_surfaces",
    "sample_population",
    "soft_naming",
]
