"""CLI messages from review 54 (items 14 and 16): a file in the wrong place names the command it was given
to, and a number far too long for an option or a limit is said in a line, not echoed whole."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS

HUGE = "9" * 5000


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("command", ["validate", "explain", "graph", "run"])
def test_a_problem_given_as_the_domain_names_the_command_it_was_given_to(capsys, command):
    code, out, err = run(capsys, command, str(PROBLEMS / "default.yaml"), str(DOMAINS / "river.yaml"))
    assert code == 2
    assert f"(give the domain first: tamp {command} DOMAIN PROBLEM)" in err, err


@pytest.mark.parametrize("option", ["--max-states", "--max-bindings", "--seed"])
def test_a_number_of_5000_digits_for_an_option_is_one_short_line(capsys, option):
    with pytest.raises(SystemExit) as stop:  # argparse's usage error (the console script makes it exit 2)
        main(["run", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), option, HUGE])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err) < 800, err
    assert f"argument {option}: expected a whole number of at most 40 characters, got a number of 5,000 digits " \
           "(999999999999...)" in err


def test_a_limit_of_5000_digits_in_the_environment_is_one_short_line(capsys, monkeypatch):
    monkeypatch.setenv("TAMP_MAX_ALIAS_NODES", HUGE)
    code, out, err = run(capsys, "validate", str(DOMAINS / "river.yaml"))
    assert code == 2 and len(err) < 300, err
    assert "TAMP_MAX_ALIAS_NODES='999999999999'... (5,000 characters) is not a whole number" in err
