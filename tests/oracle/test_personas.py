"""Personas: a seeded population, and people with colour-vision deficiencies."""

import dataclasses

import numpy as np
import pytest

from colourgym.oracle import (
    NOT_SURE,
    Persona,
    PopulationConfig,
    SimulatedPerson,
    make_oracle,
    sample_population,
)
from colourgym.scene import illuminant_d65, reflectance_from_srgb
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def surfaces():
    """600 plausible surfaces from random sRGB (seeded) and their percept under D65."""
    srgb = np.random.default_rng(0).random((600, 3))
    return reflectance_from_srgb(srgb)


def test_population_is_seeded_and_each_person_is_stable_across_sizes():
    a = sample_population(20, seed=3)
    assert a == sample_population(20, seed=3)
    assert a[:5] == sample_population(5, seed=3)
    assert a != sample_population(20, seed=4)
    assert len({p.noise for p in a}) == 20  # every person is their own
    cfg = PopulationConfig()
    for p in a:
        assert cfg.noise[0] <= p.noise <= cfg.noise[1] and p.deficiency is None
        assert len(p.centre_shift) == 11


def test_cvd_rate_gives_deficient_people_mostly_deutan():
    people = sample_population(400, seed=0, config=PopulationConfig(cvd_rate=0.5))
    kinds = [p.deficiency for p in people]
    share = sum(k is not None for k in kinds) / len(kinds)
    assert 0.4 < share < 0.6
    assert kinds.count("deutan") > 2 * kinds.count("protan") > 0


def _ask_many(person, lab, n, seed=0):
    rng = np.random.default_rng(seed)
    return [person.respond(lab, rng) for _ in range(n)]


def test_people_agree_near_prototypes_and_disagree_near_boundaries():
    people = [SimulatedPerson.from_persona(p, "basic11") for p in sample_population(40, seed=1)]
    prototype = np.array([41.0, 52.0, 26.0])  # ColorChecker red
    boundary = np.array([51.0, 46.0, 15.0])  # ColorChecker moderate red: red or pink
    rng = np.random.default_rng(0)
    at_proto = [p.respond(prototype, rng).term for p in people]
    at_boundary = [p.respond(boundary, rng).term for p in people]
    assert at_proto.count("red") >= 38  # all but a lapse or two
    # at the boundary they split between red and pink, and some are not sure
    assert at_boundary.count("pink") >= 10 and at_boundary.count("red") >= 2
    assert max(at_boundary.count(t) for t in set(at_boundary)) <= 0.9 * 40


def test_noise_flips_names_near_a_boundary_only():
    person = SimulatedPerson("basic11", lapse=0.0, noise=4.0)
    proto = [a.term for a in _ask_many(person, np.array([41.0, 52.0, 26.0]), 300)]
    edge = [a.term for a in _ask_many(person, np.array([51.0, 46.0, 15.0]), 300)]
    assert proto.count("red") / 300 > 0.97
    assert 0.2 < edge.count("red") / 300 < 0.8


def test_abstention_happens_near_boundaries_and_takes_longer():
    person = SimulatedPerson("basic11", lapse=0.0, abstain_margin=0.5)
    edge = _ask_many(person, np.array([51.0, 46.0, 15.0]), 50)
    proto = _ask_many(person, np.array([41.0, 52.0, 26.0]), 50)
    assert all(a.abstained and a.text == NOT_SURE and a.index is None for a in edge)
    assert not any(a.abstained for a in proto)
    assert np.median([a.response_time for a in edge]) > np.median([a.response_time for a in proto])


def test_habits_give_modified_and_compound_names_that_read_back_to_the_class():
    person = SimulatedPerson("paper9", lapse=0.0, modifier_rate=0.5, compound_rate=0.3)
    teal = np.array([60.0, -40.0, 10.0])  # green 0.7, blue 0.3
    answers = _ask_many(person, teal, 400)
    texts = {a.text for a in answers}
    assert any("-" in t for t in texts) and any(t.endswith("ish") for t in texts)
    assert {a.term for a in answers} == {person.names_of(teal[None])[0]}
    plain = SimulatedPerson("paper9", lapse=0.0)
    assert {a.text for a in _ask_many(plain, teal, 50)} == {"green"}


def test_fatigue_raises_the_noise_with_answers_given():
    lab = np.array([51.0, 46.0, 15.0])

    def flips(fatigue):
        person = SimulatedPerson("basic11", lapse=0.0, noise=1.0, fatigue=fatigue)
        terms = [a.term for a in _ask_many(person, lab, 1500)]
        late = terms[1000:]
        return 1 - max(late.count(t) for t in set(late)) / len(late)

    assert flips(5.0) > flips(0.0) + 0.1


def test_lapses_happen_at_their_rate(surfaces):
    person = SimulatedPerson("paper9", lapse=0.3)
    lab = np.array([41.0, 52.0, 26.0])
    wrong = np.mean([a.term != "red" for a in _ask_many(person, lab, 2000)])
    assert wrong == pytest.approx(0.3 * 8 / 9, abs=0.03)


def test_a_persons_centres_move_their_boundaries():
    boundary = np.array([51.0, 46.0, 15.0])
    base = SimulatedPerson("basic11")
    shift = [(0.0, 0.0, 0.0)] * 11
    shift[8] = (0.0, 8.0, 8.0)  # pink moves towards this colour
    moved = SimulatedPerson("basic11", centre_shift=tuple(shift))
    assert (
        base.basic_probabilities(boundary[None])[0, 8]
        < moved.basic_probabilities(boundary[None])[0, 8]
    )


@pytest.mark.parametrize(
    "field, value", [("lapse", 1.0), ("noise", -1.0), ("modifier_rate", 2.0),
                     ("centre_shift", ((1.0, 2.0, 3.0),)), ("deficiency", "x")],
)  # fmt: skip
def test_persona_refuses_bad_traits(field, value):
    with pytest.raises(ColourGymError, match=field if field != "deficiency" else "valid"):
        dataclasses.replace(Persona(), **{field: value})


# -- colour-vision deficiencies ---------------------------------------------------------------


def _confusion(kind, surfaces, a, b, severity=1.0):
    """Share of (a, b) surface pairs, named a and b by normal vision, that ``kind`` names alike."""
    normal = make_oracle("noiseless", vocabulary="basic11")
    base = np.array(normal.names_of(normal.perceive(surfaces, illuminant_d65())))
    person = make_oracle(kind, vocabulary="basic11", severity=severity)
    seen = np.array(person.names_of(person.perceive(surfaces, illuminant_d65())))
    return float(np.mean(seen[base == a][:, None] == seen[base == b][None, :]))


@pytest.mark.parametrize("kind", ["protan", "deutan"])
def test_red_green_deficiency_confuses_red_with_green_not_blue_with_green(kind, surfaces):
    assert _confusion(kind, surfaces, "red", "green") > 0.15
    assert _confusion(kind, surfaces, "orange", "green") > 0.25
    assert _confusion(kind, surfaces, "blue", "green") < 0.05
    assert _confusion(kind, surfaces, "yellow", "pink") < 0.02


def test_tritan_confuses_blue_with_green_and_yellow_with_pink_not_red_with_green(surfaces):
    assert _confusion("tritan", surfaces, "blue", "green") > 0.4
    assert _confusion("tritan", surfaces, "yellow", "pink") > 0.25
    assert _confusion("tritan", surfaces, "red", "green") < 0.02


def test_normal_vision_confuses_none_of_the_pairs(surfaces):
    for a, b in [("red", "green"), ("blue", "green"), ("yellow", "pink")]:
        assert _confusion("deutan", surfaces, a, b, severity=0.0) == 0.0


def test_milder_deficiency_changes_fewer_names(surfaces):
    normal = make_oracle("noiseless", vocabulary="basic11")
    base = np.array(normal.names_of(normal.perceive(surfaces, illuminant_d65())))
    changed = []
    for severity in (0.3, 0.6, 1.0):
        person = make_oracle("deutan", vocabulary="basic11", severity=severity)
        seen = np.array(person.names_of(person.perceive(surfaces, illuminant_d65())))
        changed.append(np.mean(seen != base))
    assert changed[0] < changed[1] < changed[2]
