"""Review 60's smaller findings on the motion level, each pinned."""

from __future__ import annotations

import pytest

from tamp.errors import InputError
from tamp.motion import make_planner


@pytest.mark.parametrize("params", [{"range": "1"}, {"range": True}, {"shortcut_attempts": True},
                                    {"goal_bias": "0.5"}, {"max_iterations": "50"}])
def test_planner_numbers_are_numbers_not_strings_or_booleans(params):
    """float() took "1" and True; a scene's params refuse them, and so does make_planner."""
    name = "rrt-star" if "max_iterations" in params else "rrt"
    (key, value), = params.items()
    with pytest.raises(InputError, match=f"{key} must be a number, got {type(value).__name__}"):
        make_planner(name, **params)


@pytest.mark.parametrize("params", [{"range": 1}, {"range": 0.5}, {"goal_bias": 0}, {"shortcut_attempts": 3.0}])
def test_planner_numbers_of_either_kind_are_taken(params):
    make_planner("rrt", **params)


def test_no_free_slot_names_the_slot_an_obstacle_blocks(capsys, tmp_path):
    """All three slots of 'right' are accounted for: two taken, one under an obstacle (it was left out)."""
    from tamp.cli import main
    from tests.conftest import DOMAINS, PROBLEMS
    text = (PROBLEMS / "default.yaml").read_text()
    old = "top: {center: [0, 1.7], size: [1.2, 1.2]}"
    assert old in text
    problem = tmp_path / "p.yaml"
    problem.write_text(text.replace(old, "top: {center: [-1.6, 0.9], size: [0.3, 0.3]}"))
    assert main(["run", str(DOMAINS / "river.yaml"), str(problem), "--rerun", "off"]) == 1
    out, err = capsys.readouterr()
    err = out + err
    assert ("no free slot at 'right' for 'goat' (slot 0: 'cabbage', slot 1: blocked for it by obstacle 'top', "
            "slot 2: 'wolf')") in err, err


def test_a_start_outside_the_limits_names_the_joint_its_value_and_the_limits():
    import numpy as np
    from tamp.motion import ArmSpec, Budget, MotionQuery, World
    from tamp.motion.query import space_info
    si = space_info(World(ArmSpec((1.0, 1.0), (0.1, 0.1), limits=(None, (-0.5, 3.0))), {}))
    assert si.why(np.array([0.0, 3.0 + 1e-9])) == "joint 1 at 3.000000001 is outside its limits [-0.5, 3]"
    res = make_planner("rrt").plan(MotionQuery(si, np.array([0.0, -0.6]), np.array([0.0, 0.0])),
                                   Budget(max_iterations=10), np.random.default_rng(0))
    assert "joint 1 at -0.6 is outside its limits [-0.5, 3]" in res.reason, res.reason


def test_pick_refuses_an_object_the_hand_is_not_on_and_changes_nothing():
    """A grasp is a hand inside the object (docs/motion.md): 2.8 away it was stored as a rigid offset."""
    import numpy as np
    from tamp.motion import ArmSpec, Box, World
    world = World(ArmSpec((1.0, 1.0), (0.1, 0.1)))
    world.place("g", Box.square(0.5, (0.0, 2.0)))
    with pytest.raises(InputError, match=r"World.pick: the hand at \(2, 0\) is not on 'g'"):
        world.pick("g", np.zeros(2))
    assert world.held is None and "g" in world.resting
    world.pick("g", np.array([np.pi / 2, 0.0]))  # the hand at (0, 2): on it
    assert world.held[0] == "g"


BIG = 10**400  # an int beyond any float: float() raises OverflowError


def _big_cases():
    import numpy as np
    from tamp.motion import ArmSpec, Budget, JointSpace, MotionQuery, World
    from tamp.motion.query import space_info
    w = World(ArmSpec((1.0, 1.0), (0.1, 0.1)), {})
    si = space_info(w)
    a, b = np.zeros(2), np.ones(2)
    return {
        "range": lambda: make_planner("rrt", range=BIG),
        "shortcut_attempts": lambda: make_planner("rrt", shortcut_attempts=BIG),
        "Budget": lambda: Budget(max_seconds=BIG),
        "is_valid": lambda: w.is_valid([BIG, 0]),
        "steer": lambda: si.steer(a, b, BIG),
        "extend": lambda: si.extend(a, b, BIG),
        "space_info": lambda: space_info(w, resolution=BIG),
        "JointSpace": lambda: JointSpace([-BIG, 0], [BIG, 1], [False, False]),
        "torus": lambda: JointSpace.torus(BIG),
        "samples": lambda: si.space.samples(np.random.default_rng(0), BIG),
        "MotionQuery": lambda: MotionQuery(si, [BIG, 0], [0, 0]),
        "check_motion": lambda: si.check_motion([BIG, 0], [0, 0]),
        "check_motion_list": lambda: si.check_motion_list([BIG, 0], [0, 0]),
        "ArmSpec": lambda: ArmSpec((BIG,)),
    }


@pytest.mark.parametrize("case", sorted(_big_cases()))
def test_an_int_beyond_any_float_is_an_input_error_not_echoed_whole(case):
    """Review 61: OverflowError or numpy's ValueError tracebacks; where refused, all 401 digits were echoed."""
    with pytest.raises(InputError) as info:
        _big_cases()[case]()
    assert len(str(info.value)) < 300, str(info.value)


@pytest.mark.parametrize("argv,says", [
    (["--runs", "1000000000"], "--runs must be at most 100,000, got 1000000000"),
    (["--runs", "9" * 5000], "--runs must be at most 100,000, got 99999999999999999999... (5,000 characters)"),
    (["--jobs", "100000"], "--jobs must be at most 4,096"),
    (["--seed", str(2**64)], "--seed must be at most"),
])
def test_bench_counts_are_bounded_before_any_job_is_made(capsys, argv, says):
    """Review 61: --runs 1000000000 built a billion jobs first (a MemoryError traceback after 33 s)."""
    from tamp.cli import main
    from tests.conftest import DOMAINS, PROBLEMS
    assert main(["bench", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), *argv]) == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1 and len(err) < 200, err


def test_a_start_just_outside_its_limits_is_shown_as_written(capsys, tmp_path):
    from tamp.cli import main
    from tests.conftest import DOMAINS, PROBLEMS
    text = (PROBLEMS / "default.yaml").read_text()
    old_link, old_start = "- {length: 1.0, width: 0.1}       # a continuous joint", "start: [-0.72, 1.45]"
    assert old_link in text and old_start in text
    p = tmp_path / "p.yaml"
    p.write_text(text.replace(old_link, "- {length: 1.0, width: 0.1, limits: [-0.5, 3]}  #", 1)
                 .replace(old_start, "start: [3.0000000001, 1.45]"))
    assert main(["validate", str(DOMAINS / "river.yaml"), str(p)]) == 2
    err = capsys.readouterr().err
    assert "the start angle 3.0000000001 of joint 0 is outside its limits [-0.5, 3]" in err, err


def test_a_tiny_solution_resolution_does_not_print_a_300_digit_count(capsys, tmp_path):
    import json
    from tamp.cli import main
    from tests.conftest import DOMAINS, PROBLEMS
    out = tmp_path / "s.json"
    args = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
    assert main(["run", *args, "--rerun", "off", "--out", str(out)]) == 0
    data = json.loads(out.read_text())
    data["resolution"] = 1e-300
    out.write_text(json.dumps(data))
    capsys.readouterr()
    assert main(["check", *args, str(out)]) == 2
    err = capsys.readouterr().err
    assert "configurations checked at" in err and len(err) < 400, err
