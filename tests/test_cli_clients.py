"""The command line as its users reach it: python -m, the user guide's error example."""

import re
import subprocess
import sys

import pytest

from colourgym.cli import main


def test_python_dash_m_runs_the_command_line():
    import colourgym

    done = subprocess.run([sys.executable, "-m", "colourgym", "--version"],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0 and done.stdout.strip() == f"colourgym {colourgym.__version__}"
    bad = subprocess.run([sys.executable, "-m", "colourgym", "bench", "--learners", "kn"],
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert bad.returncode == 2 and bad.stderr.startswith("colourgym: error: unknown learner")


def test_the_guides_error_example_is_what_the_command_prints(capsys, docs):
    guide = docs.page("guide/bench.md")
    block = re.search(r"```console\n\$ colourgym (.+)\n(colourgym: error: .+)\n```", guide)
    assert block is not None
    argv, expected = block.group(1).split(), block.group(2)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.strip() == expected
    # The example's name really is unknown, and what it lists really is registered.
    from colourgym.learners import list_learners

    assert argv[-1] not in list_learners()
    assert expected.endswith(", ".join(list_learners()))


def test_a_person_at_the_terminal_is_refused_by_bench_with_the_reason(capsys):
    assert main(["bench", "--oracles", "terminal", "--seeds", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "oracle 'terminal' cannot answer a suite" in err
    assert "simulated person" in err


@pytest.mark.parametrize("suite", ["quick"])
def test_the_guides_count_of_answers_a_suite_needs(suite, docs):
    from colourgym.bench import make_suite

    s = make_suite(suite)
    answers = (s.n_pool + s.n_test) * s.n_seeds * len(s.cells()) * len(s.oracles)
    assert f"({answers:,} answers for `{suite}`)" in docs.page("guide/bench.md").replace("\n", " ")
