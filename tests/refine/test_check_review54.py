"""tamp check (review 54, items 15 and 17): a continuous joint 2 pi round is the same pose, and an error
found while checking names the solution file."""

from __future__ import annotations

import json
import math

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS

RIVER = (str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"))


@pytest.fixture(scope="module")
def solution(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("sol") / "sol.json"
    assert main(["run", *RIVER, "--rerun", "off", "--out", str(out)]) == 0
    return json.loads(out.read_text())


def check(capsys, tmp_path, data: dict) -> tuple[int, str, str]:
    f = tmp_path / "sol.json"
    f.write_text(json.dumps(data))
    code = main(["check", *RIVER, str(f)])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("turns", [1, -1, 3])
def test_a_motion_whole_turns_round_on_a_continuous_joint_is_the_same_trajectory(capsys, tmp_path, solution, turns):
    data = json.loads(json.dumps(solution))
    for q in data["motions"][1]["path"]:  # the river's arm has continuous joints
        q[0] += turns * 2 * math.pi
    code, out, err = check(capsys, tmp_path, data)
    assert code == 0, out + err
    assert out.startswith("valid:")


def test_a_motion_half_a_turn_round_still_breaks_continuity(capsys, tmp_path, solution):
    data = json.loads(json.dumps(solution))
    for q in data["motions"][1]["path"]:
        q[0] += math.pi
    code, out, err = check(capsys, tmp_path, data)
    assert code == 1 and "but motion 1 ended at" in out and "(joint 0 differs by 3.14)" in out, out + err


def test_a_motion_too_long_to_recheck_is_an_error_of_the_file(capsys, tmp_path, solution):
    data = json.loads(json.dumps(solution))
    data["resolution"] = 1e-12
    code, out, err = check(capsys, tmp_path, data)
    assert (code, out) == (2, "")
    assert err.startswith(f"tamp: error: {tmp_path / 'sol.json'}: a motion of the solution would need ")


@pytest.mark.parametrize("value", ["9" * 400, "9" * 2000])
def test_an_integer_beyond_any_float_in_a_scene_is_one_error(capsys, tmp_path, value):
    """review 57, A1: 309 to 4,300 digits in a scene were an OverflowError traceback (int to float)."""
    text = (PROBLEMS / "default.yaml").read_text()
    assert "seed: 0}" in text
    p = tmp_path / "p.yaml"
    p.write_text(text.replace("seed: 0}", f"seed: {value}}}"))
    code = main(["validate", RIVER[0], str(p)])
    err = capsys.readouterr().err
    assert code == 2 and err == (f"tamp: error: {p}:40:78: the planner's seed must be a whole number (got a number "
                                 f"of {len(value):,} digits, far too large; write a number such as 0)\n")


@pytest.mark.parametrize("command", ["check", "replay"])
def test_an_integer_beyond_any_float_or_a_resolution_of_1e_20_in_a_solution_is_one_error(capsys, tmp_path,
                                                                                          solution, command):
    """review 57, A2 and A3: an OverflowError and numpy's 'negative dimensions' tracebacks; C7: replay named
    '<solution>' instead of the file."""
    f = tmp_path / "sol.json"
    f.write_text(json.dumps(solution).replace('"resolution": 0.02', '"resolution": ' + "9" * 400, 1))
    argv = [command, *RIVER, str(f)] + (["--rerun", f"save={tmp_path / 'r.rrd'}"] if command == "replay" else [])
    assert main(argv) == 2
    assert capsys.readouterr().err == (f"tamp: error: {f}: the solution holds a number of 400 digits: no solution "
                                       "has one (a tamp-solution/1 file is what `tamp run --out FILE` writes)\n")
    data = json.loads(json.dumps(solution))
    data["resolution"] = 1e-20
    f.write_text(json.dumps(data))
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"tamp: error: {f}: a motion of the solution would need ") and err.count("\n") == 1, err
