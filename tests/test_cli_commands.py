"""The command table: every subcommand parsed has a handler, and the shared argument types."""

import argparse

import pytest

from colourgym.cli import _types as types
from colourgym.cli import build_parser, main
from colourgym.cli._main import COMMANDS


def _subparsers(parser):
    return next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))


def test_every_subcommand_has_a_handler_and_every_handler_a_subcommand():
    names = [c.name for c in COMMANDS]
    assert len(names) == len(set(names))
    assert set(_subparsers(build_parser()).choices) == set(names)
    assert all(callable(c.run) and callable(c.add) for c in COMMANDS)


@pytest.mark.parametrize("argv", [["model"], ["dataset"]], ids=["model", "dataset"])
def test_a_command_of_actions_without_one_says_which(argv, capsys):
    assert main(argv) == 2
    assert f"give an action: colourgym {argv[0]}" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [
        ["-q", "list"],
        ["list", "-q"],
        ["--quiet", "bench", "--budget", "3"],
        ["bench", "--budget", "3", "--quiet"],
        ["model", "-q", "info", "m.cgm"],
        ["model", "info", "m.cgm", "-q"],
        ["dataset", "export", "--scenario", "dock", "--out", "d", "-q"],
    ],
)
def test_the_output_flags_work_before_and_after_every_command(argv):
    args = build_parser().parse_args(argv)
    assert args.quiet is True and not hasattr(args, "verbose")


def test_every_command_takes_the_output_flags():
    sub = _subparsers(build_parser())
    for name, parser in sub.choices.items():
        flags = parser._option_string_actions
        assert {"-q", "--quiet", "-v", "--verbose"} <= set(flags), name


@pytest.mark.parametrize(
    "text, message",
    [
        ("0", "expected an integer within 1-100, got 0"),
        ("101", "expected an integer within 1-100, got 101"),
        ("-5", "expected an integer within 1-100, got -5"),
        ("x", "expected an integer within 1-100, got 'x'"),
        ("2.5", "expected an integer within 1-100, got '2.5'"),
        ("1e2", "expected an integer within 1-100, got '1e2'"),
        ("", "expected an integer within 1-100, got ''"),
    ],
)
def test_the_integer_type_refuses_what_is_out_of_range_or_no_integer(text, message):
    parse = types.integer(1, 100)
    with pytest.raises(argparse.ArgumentTypeError) as info:
        parse(text)
    assert str(info.value) == message
    assert parse("1") == 1 and parse("100") == 100 and parse(" 42 ") == 42


@pytest.mark.parametrize(
    "parse, text, message",
    [
        (types.integer(0), "-1", "expected a non-negative integer, got -1"),
        (types.integer(1), "0", "expected a positive integer, got 0"),
        (types.integer(), "many", "expected an integer, got 'many'"),
        (types.integer(16, 2048), "15", "expected an integer within 16-2048, got 15"),
        (types.seed(), str(2**64), f"expected a seed within 0-{2**63 - 1}, got {2**64}"),
        (types.seed(2**32 - 1), "-1", "expected a seed within 0-4294967295, got -1"),
        (types.port, "70000", "expected a port within 0-65535, got 70000"),
        (types.port, "http", "expected a port within 0-65535, got 'http'"),
        (types.number(above=0, below=1), "1.5", "expected a number within (0, 1), got '1.5'"),
        (types.number(above=0, below=1), "nan", "expected a number within (0, 1), got 'nan'"),
        (types.number(above=0), "inf", "expected a number > 0, got 'inf'"),
        (types.number(above=0), "0", "expected a number > 0, got '0'"),
        (types.names, " , ", "expected a comma-separated list of names"),
        (types.options, "k=1,oops", "expected key=value pairs, got 'oops'"),
        (
            types.kelvin_range,
            "6500",
            "expected LOW-HIGH kelvin (e.g. 4500-6500) or 'default', got '6500'",
        ),
    ],
)
def test_each_type_says_what_it_expected(parse, text, message):
    with pytest.raises(argparse.ArgumentTypeError) as info:
        parse(text)
    assert str(info.value) == message


def test_the_types_read_what_is_valid():
    assert types.port("0") == 0 and types.seed()(str(2**63 - 1)) == 2**63 - 1
    assert types.number(above=0, below=1)("0.25") == 0.25
    assert types.names("totems, dock,,") == ("totems", "dock")
    assert types.options("n_neighbors=5,weights=distance,on=true") == {
        "n_neighbors": 5, "weights": "distance", "on": True
    }  # fmt: skip
    assert types.kelvin_range("4500-6500") == (4500.0, 6500.0)
    assert types.kelvin_range(" default ") == "default"


@pytest.mark.parametrize(
    "argv, message",
    [
        (["render", "totems", "--rows", "0"], "--rows: expected an integer within 1-100, got 0"),
        (["teach", "--session", "s", "--width", "8"], "--width: expected an integer within 16-"),
        (["oracle-fit", "--answers", "a.csv", "--seed", "-1"], "--seed: expected a seed within 0-"),
        (
            ["pretrain", "--scenario", "totems", "--out", "m", "--seed", "x"],
            "argument --seed: expected a seed within 0-4294967295, got 'x'",
        ),
    ],
)
def test_a_refused_value_is_one_line_naming_the_option(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("colourgym: error: ") and message in err
