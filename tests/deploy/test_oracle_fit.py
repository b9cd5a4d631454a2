"""``colourgym oracle-fit``: a known simulated person's recorded answers, fitted back."""

import contextlib
import csv
import io
import json

import numpy as np
import pytest

from colourgym.cli import main
from colourgym.names import BASIC_TERMS
from colourgym.oracle import (
    Persona,
    SimulatedPerson,
    load_persona,
    make_oracle,
    perceive_colours,
    save_persona,
)

N_ANSWERS = 900
#: Every category centre moved by one (L, a, b) offset, as if the person saw through a cast.
SHIFT = np.tile([1.0, 4.0, -3.0], (len(BASIC_TERMS), 1))
TRUE = Persona(lapse=0.03, noise=3.0, abstain_margin=0.1, modifier_rate=0.2,
               centre_shift=tuple(map(tuple, SHIFT)))  # fmt: skip
#: How close the fit must come (errors measured over five answer sets are in docs/guide/person.md).
TOLERANCE = {"lapse": 0.025, "noise": 1.0, "abstain_margin": 0.06, "mean_shift": 1.6}


def write_answers(path, persona, n, seed):
    """The answers of ``persona`` about random colours, as the teaching station records them."""
    rng = np.random.default_rng(seed)
    rgb = np.round(rng.random((n, 3)) * 255.0, 2)
    person = SimulatedPerson.from_persona(persona)
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["R", "G", "B", "label"])
        for row, lab in zip(rgb, perceive_colours(rgb / 255.0), strict=True):
            answer = person.respond(lab, rng)
            out.writerow([*row, "?" if answer.abstained else answer.text])
    return rgb


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fit")
    write_answers(folder / "answers.csv", TRUE, N_ANSWERS, seed=3)
    persona = folder / "persona.json"
    argv = ["oracle-fit", "--answers", str(folder / "answers.csv"), "--out", str(persona)]
    return folder, persona, argv


@pytest.fixture(scope="module")
def report(fitted):
    folder, persona, argv = fitted
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main([*argv, "--json"]) == 0
    return json.loads(buf.getvalue())


def test_the_fit_recovers_the_persona_within_tolerances(report, fitted):
    got, vocabulary, fit = load_persona(fitted[1])
    assert vocabulary == "paper9" and fit["n"] == N_ANSWERS and report["abstentions"] > 0
    assert abs(got.lapse - TRUE.lapse) < TOLERANCE["lapse"]
    assert abs(got.noise - TRUE.noise) < TOLERANCE["noise"]
    assert abs(got.abstain_margin - TRUE.abstain_margin) < TOLERANCE["abstain_margin"]
    mean_shift = np.mean(got.centre_shift, axis=0)
    assert np.all(np.abs(mean_shift - SHIFT.mean(axis=0)) < TOLERANCE["mean_shift"])
    # The shifts as a whole: the fitted person names fresh colours as the true one does more
    # often than the survey's average namer does (all three without noise or slips).
    rng = np.random.default_rng(11)
    lab = perceive_colours(rng.random((4000, 3)))
    truth = SimulatedPerson.from_persona(TRUE).names_of(lab)
    fitted_names = SimulatedPerson.from_persona(got).names_of(lab)
    plain = SimulatedPerson().names_of(lab)
    miss = np.mean([a != b for a, b in zip(fitted_names, truth, strict=True)])
    miss_plain = np.mean([a != b for a, b in zip(plain, truth, strict=True)])
    assert miss < 0.75 * miss_plain


def test_the_report_scores_the_fitted_persona_first_on_held_out_answers(report):
    scores = {r["oracle"]: r for r in report["scores"]}
    assert report["held_out"] == round(0.25 * N_ANSWERS) and "terminal" not in scores
    assert report["scores"][0]["oracle"] == "fitted"
    # The true person sees normally: every normal-vision persona beats the colour-blind ones.
    normal = min(scores[n]["log_likelihood"] for n in ("person", "population", "noiseless"))
    assert normal > max(scores[n]["log_likelihood"] for n in ("protan", "deutan", "tritan"))
    assert all(0.0 <= r["agreement"] <= 1.0 for r in report["scores"])


def test_a_fitted_persona_answers_a_suite_and_an_env(fitted, report, capsys):
    path = fitted[1]
    person = make_oracle(f"fitted:{path}")
    assert person.persona == load_persona(path)[0]
    suite = path.parent / "tiny.toml"
    suite.write_text(
        f'[suite]\nname = "tiny"\noracles = ["person", "fitted:{path}"]\nlearners = ["spheres"]\n'
        'strategies = ["random"]\nn_seeds = 1\nbudget = 4\nn_pool = 12\nn_test = 12\n'
        'checkpoints = [1, 4]\nobs_mode = "features"\n'
    )
    assert main(["bench", "--suite", str(suite), "--workers", "1", "--quiet", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)["summary"]
    assert {row["oracle"] for row in summary} == {"person", f"fitted:{path}"}
    import gymnasium as gym

    import colourgym  # noqa: F401  (registers the environments)

    env = gym.make("colourgym/ColourPool-v1", oracle=f"fitted:{path}", n_pool=12, n_test=20)
    assert env.unwrapped.person.persona == person.persona
    env.close()


@pytest.mark.parametrize(
    "text, match",
    [
        ("not json", "is not valid JSON"),
        ('{"format": "colourgym-model"}', "is not a persona file"),
        ('{"format": "colourgym-persona", "version": 1, "code": "import os"}', "unknown field"),
        ('{"format": "colourgym-persona", "version": 1, "persona": {"lapse": 2}}', "lapse must"),
        ('{"format": "colourgym-persona", "version": 1, "persona": {"nosie": 1}}', "valid: lapse"),
        ('{"format": "colourgym-persona", "version": 1, "persona": {"noise": "1"}}', "a finite"),
        ('{"format": "colourgym-persona", "version": 9}', "version 9"),
    ],
)
def test_a_bad_persona_file_is_one_line(tmp_path, capsys, text, match):
    bad = tmp_path / "bad.json"
    bad.write_text(text)
    argv = ["bench", "--seeds", "1", "--budget", "4", "--learners", "spheres",
            "--strategies", "random", "--oracles", f"fitted:{bad}"]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("colourgym: error: ") and match in err


def test_bad_answers_are_one_line(tmp_path, capsys):
    answers = tmp_path / "a.csv"
    answers.write_text("R,G,B,label\n10,20,30,blue\n200,10,10,frobnicate\n")
    assert main(["oracle-fit", "--answers", str(answers), "--out", str(tmp_path / "p")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "answer 2 'frobnicate'" in err and "'?' for not sure" in err
    for argv, match in [
        (["--held-out", "1.5"], "--held-out: expected a number within (0, 1)"),
        (["--vocabulary", "nope"], "unknown vocabulary 'nope'"),
    ]:
        assert main(["oracle-fit", "--answers", str(answers), *argv]) == 2
        assert match in capsys.readouterr().err


def test_a_persona_file_round_trips(tmp_path):
    path = save_persona(tmp_path / "p.json", TRUE, fit={"n": 3})
    assert load_persona(path) == (TRUE, "paper9", {"n": 3})


def test_answers_from_a_teaching_folder_keep_their_abstentions(tmp_path):
    import cv2

    from colourgym.deploy._oracle_fit import read_answers

    image = np.zeros((8, 8, 3), np.uint8)
    image[:, :4] = (0, 0, 200)  # BGR: red on the left
    image[:, 4:] = (200, 0, 0)  # blue on the right
    assert cv2.imwrite(str(tmp_path / "f.png"), image)
    (tmp_path / "labels.csv").write_text(
        "image,label,x,y,width,height,time,answer_seconds,guess,confidence\n"
        "f.png,red,0,0,4,8,2026-01-01T00:00:00,1.5,red,0.9\n"
        "f.png,?,4,0,4,8,2026-01-01T00:00:05,3.0,blue,0.4\n"
    )
    srgb, outcomes = read_answers(tmp_path)
    assert outcomes.tolist() == [5, 9]  # paper9: red, then "not sure"
    assert np.allclose(srgb, [[200 / 255, 0, 0], [0, 0, 200 / 255]])


def test_a_teaching_session_is_read_back_as_answers(tmp_path):
    from colourgym.deploy._oracle_fit import read_answers
    from colourgym.teach import TeachSession

    rng = np.random.default_rng(0)
    person = SimulatedPerson.from_persona(TRUE)
    session = TeachSession(tmp_path / "session", vocabulary="paper9")
    colours, classes = [], []
    try:
        for _ in range(12):
            colour = rng.integers(0, 256, 3).astype(np.uint8)
            mask = np.zeros((16, 16), bool)
            mask[4:12, 4:12] = True
            answer = person.respond(perceive_colours(colour[None] / 255.0)[0], rng)
            if answer.abstained:
                continue  # the station records names
            session.add(np.tile(colour, (16, 16, 1)), mask, answer.text)
            colours.append(colour)
            classes.append(answer.index)
    finally:
        session.close()
    srgb, outcomes = read_answers(tmp_path / "session" / "answers")
    assert outcomes.tolist() == classes and np.allclose(srgb * 255.0, colours)
