import numpy as np
import pytest

from colourgym.names import BASIC_TERMS, held_out_agreement, soft_naming
from colourgym.utils import ColourGymError

#: The documented agreement of the naming model (k = 12, kernel 6) with held-out XKCD names.
DOCUMENTED = 0.873


def test_naming_model_agrees_with_held_out_survey_names():
    result = held_out_agreement()
    assert result.n == 695
    assert abs(result.accuracy - DOCUMENTED) < 0.005
    assert result.accuracy > 0.85
    assert set(result.per_term) == set(BASIC_TERMS)
    # the commonest errors are between neighbouring hues, never opposites
    assert result.confusions[0][:2] == ("purple", "blue")
    assert all(
        (a, b) not in {("red", "green"), ("blue", "yellow")} for a, b, _ in result.confusions
    )


def test_one_neighbour_is_worse_than_a_soft_vote():
    assert held_out_agreement(k=1).accuracy < held_out_agreement().accuracy


def test_agreement_refuses_bad_parameters():
    with pytest.raises(ColourGymError, match="k must be"):
        held_out_agreement(k=0)


def test_soft_naming_rows_sum_to_one_and_pick_the_near_term():
    samples = np.array([[50.0, 60.0, 40.0], [50.0, -50.0, 40.0]])
    labels = np.array([0, 1])
    p = soft_naming(np.array([[52.0, 55.0, 38.0], [200.0, 0.0, 0.0]]), samples, labels, 2, k=2)
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    assert p[0, 0] > 0.99


def test_neighbours_from_the_tree_vote_as_those_found_by_comparing_all():
    from colourgym.names._model import naming_tree
    from colourgym.names._xkcd import xkcd_naming_data

    data = xkcd_naming_data()
    labels = np.array([BASIC_TERMS.index(t) for t in data.terms])
    lab = np.random.default_rng(0).uniform([0, -90, -90], [100, 90, 90], (500, 3))
    tree = naming_tree(data.lab)
    for k in (1, 12):
        brute = soft_naming(lab, data.lab, labels, len(BASIC_TERMS), k=k)
        fast = soft_naming(lab, data.lab, labels, len(BASIC_TERMS), k=k, tree=tree)
        np.testing.assert_allclose(fast, brute, rtol=0, atol=1e-9)
        assert (fast.argmax(axis=1) == brute.argmax(axis=1)).all()
