"""Oracle stage: people who answer colour names about what they see in the scene."""

from colourgym.oracle._person import SimulatedPerson, soft_naming
from colourgym.oracle._registry import list_oracles, make_oracle

__all__ = ["SimulatedPerson", "list_oracles", "make_oracle", "soft_naming"]
