"""The error classes: bad input apart from states met at run time, with their exit statuses."""

import numpy as np
import pytest

import colourgym.utils as utils
from colourgym.cli import main
from colourgym.oracle import BudgetExhausted, make_oracle
from colourgym.scene import make_scenario
from colourgym.teach._session import SessionLocked
from colourgym.teach._sources import FrameGone
from colourgym.utils import (
    ColourGymError,
    ColourGymException,
    ColourGymRuntimeError,
    MissingExtraError,
)
from colourgym.utils._errors import exit_status


def test_input_and_runtime_errors_are_apart_under_one_base():
    assert issubclass(ColourGymError, ValueError) and issubclass(ColourGymError, ColourGymException)
    assert issubclass(ColourGymRuntimeError, RuntimeError)
    assert issubclass(ColourGymRuntimeError, ColourGymException)
    assert not issubclass(ColourGymRuntimeError, ValueError)
    assert not issubclass(ColourGymError, RuntimeError)
    assert issubclass(MissingExtraError, ImportError) and issubclass(
        MissingExtraError, ColourGymException
    )
    # the states a run meets are not bad input
    for state in (BudgetExhausted, SessionLocked, FrameGone):
        assert issubclass(state, ColourGymRuntimeError) and not issubclass(state, ValueError)
    assert {n for n in utils.__all__ if "Error" in n or "Exception" in n} >= {
        "ColourGymError",
        "ColourGymException",
        "ColourGymRuntimeError",
        "MissingExtraError",
    }


def test_exit_status_by_kind():
    assert exit_status(ColourGymError("bad")) == 2
    assert exit_status(BudgetExhausted("spent")) == 1
    assert exit_status(MissingExtraError("pip install x")) == 1


def test_a_spent_budget_is_a_runtime_state_caught_by_the_base():
    rng = np.random.default_rng(0)
    scene = make_scenario("totems").sample(rng)
    person = make_oracle("person", budget=1)
    person.ask(scene, 0, rng)
    with pytest.raises(ColourGymException, match="spent") as info:
        person.ask(scene, 0, rng)
    assert isinstance(info.value, ColourGymRuntimeError) and not isinstance(info.value, ValueError)


def test_the_command_line_exits_2_for_bad_input(capsys):
    assert main(["bench", "--learners", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("colourgym: error: ") and err.count("\n") == 1
