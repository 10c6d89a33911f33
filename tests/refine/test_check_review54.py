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
