"""A file given in the wrong place: the hint names the command the files were given to."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.cli import main
from tamp.errors import ErrorList, InputError
from tamp.lang.load import load
from tests.conftest import DOMAINS, PROBLEMS

RIVER, DEFAULT = str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")


@pytest.mark.parametrize("files, hint", [
    ((RIVER, RIVER), "give the problem second: tamp convert DOMAIN PROBLEM"),
    ((DEFAULT, RIVER), "give the domain first: tamp convert DOMAIN PROBLEM"),
])
def test_convert_names_convert_in_the_order_hint(tmp_path: Path, capsys, files, hint):
    # it said 'tamp run DOMAIN PROBLEM' to a user who ran 'tamp convert'
    capsys.readouterr()
    assert main(["convert", *files, "-o", str(tmp_path / "q")]) == 2
    err = capsys.readouterr().err
    assert hint in err and "tamp run" not in err, err


@pytest.mark.parametrize("pddl", [False, True])
@pytest.mark.parametrize("command", ["validate", "explain", "graph", "check"])
def test_the_loader_names_the_command_it_is_told(tmp_path: Path, capsys, command: str, pddl: bool):
    domain = RIVER
    if pddl:
        assert main(["convert", RIVER, DEFAULT, "-o", str(tmp_path)]) == 0
        domain = str(tmp_path / "default-domain.pddl")
    with pytest.raises((ErrorList, InputError)) as e:
        load(domain, domain, command=command)
    errors = e.value.errors if isinstance(e.value, ErrorList) else [e.value]
    assert len(errors) == 1 and f"give the problem second: tamp {command} DOMAIN PROBLEM" in errors[0].hint
