"""Fitting a persona to answers, and scoring personas on them (arrays in, numbers out)."""

import numpy as np
import pytest

from colourgym.oracle import (
    Persona,
    SimulatedPerson,
    fit_persona,
    make_oracle,
    noise_draws,
    perceive_colours,
    read_outcomes,
    score_persona,
    split_answers,
)
from colourgym.utils import ColourGymError


def answers_of(persona, n, seed):
    rng = np.random.default_rng(seed)
    srgb = rng.random((n, 3))
    lab = perceive_colours(srgb, deficiency=persona.deficiency, severity=persona.severity)
    person = SimulatedPerson.from_persona(persona)
    return srgb, read_outcomes([person.respond(one, rng).text for one in lab])


def test_outcomes_read_names_and_abstentions_and_refuse_other_words():
    got = read_outcomes(["blue", "light blue", "?", "not sure", "Pink"])
    assert got.tolist() == [1, 1, 9, 9, 5]  # paper9: pink is in the red class
    with pytest.raises(ColourGymError, match="answer 2 'wibble'.*'\\?' for not sure"):
        read_outcomes(["red", "wibble"])


def test_the_split_is_seeded_and_disjoint():
    a, b = split_answers(40, 0.25, seed=3)
    assert len(b) == 10 and not set(a) & set(b) and sorted([*a, *b]) == list(range(40))
    assert all(
        np.array_equal(x, y) for x, y in zip((a, b), split_answers(40, 0.25, 3), strict=True)
    )
    assert not np.array_equal(b, split_answers(40, 0.25, 4)[1])
    with pytest.raises(ColourGymError, match="within \\(0, 1\\)"):
        split_answers(40, 1.0, 0)


def test_the_same_seed_gives_the_same_fit():
    srgb, y = answers_of(Persona(lapse=0.05, noise=2.0), 80, seed=0)
    one, two = (fit_persona(srgb, y, seed=5, rounds=1) for _ in range(2))
    assert one.persona == two.persona and one.log_likelihood == two.log_likelihood
    assert one.persona.noise > 0 and one.persona != Persona()
    # Another seed draws other noise; the same seed the same.
    assert np.array_equal(noise_draws(80, 8, 5, 1), noise_draws(80, 8, 5, 1))
    assert not np.allclose(noise_draws(80, 8, 5, 1), noise_draws(80, 8, 6, 1))
    with pytest.raises(ColourGymError, match="power of two"):
        fit_persona(srgb, y, draws=6)


def test_a_colour_blind_persons_answers_rank_their_own_kind_first():
    true = Persona(lapse=0.02, noise=1.5, deficiency="deutan", severity=1.0)
    srgb, y = answers_of(true, 500, seed=1)
    scores = {
        name: score_persona(make_oracle(name).persona, srgb, y).log_likelihood
        for name in ("person", "population", "protan", "deutan", "tritan")
    }
    assert max(scores, key=scores.get) == "deutan"
    assert score_persona(true, srgb, y).log_likelihood >= scores["deutan"]


def test_a_persona_is_scored_finite_on_answers_it_never_gives():
    srgb, _ = answers_of(Persona(), 20, seed=2)
    abstained = np.full(20, 9)  # all "not sure": the plain person never says it
    score = score_persona(make_oracle("noiseless").persona, srgb, abstained)
    assert np.isfinite(score.log_likelihood) and score.agreement == 0.0
