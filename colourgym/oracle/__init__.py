"""Oracle stage: people who answer colour names about what they see in the scene."""

from colourgym.names._model import soft_naming
from colourgym.oracle._answer import Answer, BudgetExhausted, Oracle
from colourgym.oracle._constancy import (
    categorical_constancy,
    names_as_under_d65,
    neutral_constancy,
    robotx_paints,
    sunlit_faces,
)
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
from colourgym.oracle._registry import (
    FITTED_PREFIX,
    ORACLES,
    list_oracles,
    make_oracle,
    register_oracle,
)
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
    "categorical_constancy",
    "cvd_matrix",
    "fit_persona",
    "list_oracles",
    "load_persona",
    "make_oracle",
    "register_oracle",
    "names_as_under_d65",
    "neutral_constancy",
    "noise_draws",
    "perceive_colours",
    "perceive_pixels",
    "perceive_surfaces",
    "read_outcomes",
    "robotx_paints",
    "sample_population",
    "save_persona",
    "score_persona",
    "split_answers",
    "sunlit_faces",
    "soft_naming",
]
