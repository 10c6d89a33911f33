"""A saved solution given where a puzzle file belongs is said to be one, in one line (review 51, item 9)."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS

RIVER, DEFAULT = str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")


@pytest.fixture(scope="module")
def solution(tmp_path_factory):
    out = tmp_path_factory.mktemp("sol") / "river.json"
    assert main(["run", RIVER, DEFAULT, "--rerun", "off", "--out", str(out)]) == 0
    return str(out)


@pytest.mark.parametrize("argv,where", [
    (["validate", RIVER, "{s}"], "problem"),
    (["validate", "{s}", DEFAULT], "domain"),
    (["check", RIVER, "{s}", DEFAULT], "problem"),
])
def test_a_solution_file_as_a_puzzle_is_one_error(solution, capsys, argv, where):
    capsys.readouterr()
    assert main([a.format(s=solution) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # 15 'unknown key' lines before
    assert f"this is a tamp solution file (tamp-solution/1), given where the {where} belongs" in err[0]
    assert "tamp check DOMAIN PROBLEM SOLUTION" in err[0]
