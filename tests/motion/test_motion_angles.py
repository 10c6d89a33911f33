"""Angles and coordinates far out of range (review 60): refused where a motion would round to its ends.

A continuous joint at 1e17 rad: a + t d rounds to a for every t, so a motion of
it was checked and certified at its start only, and a path sweeping through an
obstacle came back certified. Every entry that makes motions refuses joint
values past MAX_ANGLE (1e6 rad, where the ulp is 1e-10 rad); so do the scene
reader and the solution reader, with their file's location.
"""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from tamp.cli import main
from tamp.errors import InputError
from tamp.motion import ArmSpec, Box, Budget, MotionQuery, World, make_planner
MAX_ANGLE = 1e6  # tamp.motion.finite.MAX_ANGLE, as documented
from tamp.motion.query import space_info
from tests.conftest import DOMAINS, PROBLEMS

HUGE = round(1e17 / (2 * math.pi)) * 2 * math.pi  # the arm is really at remainder(HUGE, 2 pi), about 1.24 rad


def walls() -> World:
    return World(ArmSpec((1.0, 1.0), (0.1, 0.1)),
                 {"top": Box((0.0, 1.7), (1.2, 1.2)), "bottom": Box((0.0, -1.7), (1.2, 1.2))})


def test_the_motion_that_rounds_to_its_start_really_collides():
    """The premise: from the true pose of HUGE to pi - 0.2 the first link sweeps through 'top' (pi / 2)."""
    w = walls()
    true_start = math.remainder(HUGE, 2 * math.pi)
    qs = [[true_start + t * (math.pi - 0.2 - true_start), 0.0] for t in np.linspace(0.0, 1.0, 201)]
    assert not all(w.is_valid(q) for q in qs)


@pytest.mark.parametrize("call", ["certify_motion", "check_motion", "interpolate", "check_motion_list",
                                  "certify_path", "query", "steer", "extend_list", "extend_list target",
                                  "check_motion_list b"])
def test_a_huge_joint_value_is_refused_by_every_motion_entry(call):
    si = space_info(walls())
    a, b = np.array([HUGE, 0.0]), np.array([math.pi - 0.2, 0.0])
    calls = {
        "certify_motion": lambda: si.certify_motion(a, b),
        "check_motion": lambda: si.check_motion(a, b),
        "interpolate": lambda: si.interpolate(a, b, 0.5),
        "check_motion_list": lambda: si.check_motion_list(a.tolist(), b.tolist()),
        "certify_path": lambda: si.certify_path(np.array([a, b])),
        "query": lambda: MotionQuery(si, a, b),
        "steer": lambda: si.steer(a, b, 0.1),
        "extend_list": lambda: si.extend_list(a.tolist(), b.tolist(), 10.0),
        "extend_list target": lambda: si.extend_list(b.tolist(), a.tolist(), 10.0),
        "check_motion_list b": lambda: si.check_motion_list(b.tolist(), a.tolist()),
    }
    with pytest.raises(InputError, match=r"holds an angle of 1e\+17 rad; angles must be within \+-1e\+06"):
        calls[call]()


def test_the_list_entries_refuse_a_huge_end_too():
    """Review 61: extend_list had no bound, and check_motion_list bounded a only, though b - a loses b's
    low digits past ~1e15: a motion through the post came back valid from both."""
    si = space_info(World(ArmSpec((1.0, 1.0), (0.1, 0.1)), {"post": Box((1.5, 0.0), (0.4, 0.4))}))
    big = 1.0000000000000078e16
    start, end = math.remainder(big, 2 * math.pi), big + 2.0
    assert not si.check_motion(np.array([start, 0.0]), np.array([math.remainder(end, 2 * math.pi), 0.0]))
    for call in (lambda: si.extend_list([big, 0.0], [end, 0.0], 10.0), lambda: si.extend_list([start, 0.0], [end, 0.0], 10.0),
                 lambda: si.check_motion_list([start, 0.0], [end, 0.0])):
        with pytest.raises(InputError, match="holds an angle of 1e\\+16 rad"):
            call()


def test_joint_values_up_to_the_bound_still_plan_and_certify():
    """1e5 rad (about 16,000 turns) is fine: the motion is swept, and a path round the walls is found."""
    si = space_info(walls())
    turns = round(1e5 / (2 * math.pi)) * 2 * math.pi
    start = np.array([turns + math.remainder(-0.72, 2 * math.pi), 1.45])
    res = make_planner("rrt-connect").plan(MotionQuery(si, start, np.array([math.pi - 0.2, 0.0])),
                                           Budget(max_iterations=5000), np.random.default_rng(0))
    assert res and si.certify_path(res.path) < 0
    assert not si.certify_motion(np.array([turns + 1.24, 0.0]), np.array([math.pi - 0.2, 0.0]))  # through 'top'


@pytest.mark.parametrize("make,says", [
    (lambda: ArmSpec((1.0,), base=(0.0, 0.0, 1e300)), "the base's angle theta must be within"),
    (lambda: ArmSpec((1.0,), limits=((-1e17, 1e17),)), "limits must be within +-1e+06 rad"),
    (lambda: Box((1e300, 0.0), (1.0, 1.0)), "center and size must be within"),
    (lambda: Box((0.0, 0.0), (1.0, 1e7)), "center and size must be within"),
    (lambda: Box((0.0, 0.0), (1.0, 1.0), 1e10), "angle must be within +-1e+06 rad"),
])
def test_arm_and_box_angles_and_coordinates_are_bounded(make, says):
    with pytest.raises(InputError) as info:
        make()
    assert says in str(info.value)


def test_the_bound_itself_is_accepted():
    ArmSpec((1.0,), base=(0.0, 0.0, MAX_ANGLE), limits=((-MAX_ANGLE, MAX_ANGLE),))
    Box((0.0, 0.0), (1.0, 1.0), -MAX_ANGLE)


def test_a_world_for_the_space_info_and_no_query_are_input_errors():
    w = walls()
    with pytest.raises(InputError, match="MotionQuery: si must be a SpaceInfo, got World"):
        MotionQuery(w, np.zeros(2), np.ones(2))
    with pytest.raises(InputError, match="plan\\(\\) needs a MotionQuery, got None"):
        make_planner("rrt").plan(None, Budget(max_iterations=3), np.random.default_rng(0))


def test_a_budget_says_its_default_seconds_without_the_start_time():
    budget = Budget(max_iterations=0)
    res = make_planner("rrt").plan(MotionQuery(space_info(walls()), np.array([-0.72, 1.45]),
                                               np.array([math.pi - 0.2, 0.0])), budget, np.random.default_rng(0))
    assert "max_seconds=10.0," in res.reason, res.reason


@pytest.fixture
def tamp(capsys):
    """The command in-process: its exit code and stderr."""
    def run(*argv: str) -> SimpleNamespace:
        code = main(list(argv))
        return SimpleNamespace(returncode=code, stderr=capsys.readouterr().err)
    return run


@pytest.mark.parametrize("old,new,where,says", [
    ("start: [-0.72, 1.45]", "start: [1e16, 1.45]", "start:", "the arm's start (one angle per joint, 2 joints) "
                                                               "must be within +-1e+06"),
    ("base: [0, 0, 0]", "base: [0, 0, 1e10]", "base:", "the arm's base must be within +-1e+06"),
    ("base: [0, 0, 0]", "base: [1e7, 0, 0]", "base:", "the arm's base must be within +-1e+06"),
    ("top: {center: [0, 1.7]", "top: {center: [1e300, 1.7]", "top:", "the center of obstacle 'top' must be within"),
])
def test_scene_numbers_out_of_range_are_located_errors(tamp, tmp_path, old, new, where, says):
    text = (PROBLEMS / "default.yaml").read_text()
    assert old in text
    bad = tmp_path / "p.yaml"
    bad.write_text(text.replace(old, new, 1))
    line = next(i for i, ln in enumerate(bad.read_text().splitlines(), 1) if where in ln and new.split()[-1] in ln)
    r = tamp("validate", str(DOMAINS / "river.yaml"), str(bad))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert f"p.yaml:{line}:" in r.stderr and says in r.stderr and "ArmSpec" not in r.stderr, r.stderr


def test_links_longer_than_any_reach_are_one_located_error(tamp, tmp_path):
    text = (PROBLEMS / "default.yaml").read_text().replace("{length: 1.0, width: 0.1}", "{length: 6e5, width: 0.1}")
    bad = tmp_path / "p.yaml"
    bad.write_text(text)
    r = tamp("validate", str(DOMAINS / "river.yaml"), str(bad))
    assert r.returncode == 2 and "Traceback" not in r.stderr and "ArmSpec" not in r.stderr, r.stderr
    assert "the arm's links add up to 1.2e+06, more than the 1e+06 an arm may reach" in r.stderr, r.stderr
    assert "p.yaml:" in r.stderr


def test_a_solution_with_a_huge_joint_value_is_refused_not_checked_valid(tamp, tmp_path):
    out = tmp_path / "sol.json"
    r = tamp("run", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), "--rerun", "off", "--out", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    data["motions"][0]["path"][1][0] = 1e16
    out.write_text(json.dumps(data))
    r = tamp("check", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "path configuration 2[0] is 1e+16, beyond +-1e+06" in r.stderr, r.stderr
