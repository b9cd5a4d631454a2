"""``colourgym list``: the names of scenarios, learners, strategies, oracles, suites."""

from __future__ import annotations

import argparse

from colourgym.cli._command import Command


def run(args: argparse.Namespace) -> int:
    """Print each registry's names with their one-line descriptions."""
    from colourgym.bench._suites import SUITES
    from colourgym.learners._registry import LEARNERS
    from colourgym.names._vocabulary import VOCABULARIES
    from colourgym.oracle._registry import ORACLES
    from colourgym.scene._scenarios import SCENARIOS
    from colourgym.strategies._strategies import STRATEGIES

    for reg in (SCENARIOS, LEARNERS, STRATEGIES, ORACLES, VOCABULARIES, SUITES):
        print(f"{reg.kind_plural}:")
        for name, doc in reg.describe().items():
            print(f"  {name:12s} {doc}")
    return 0


COMMAND = Command(
    "list", help="the names of scenarios, learners, strategies, oracles, suites", run=run
)
