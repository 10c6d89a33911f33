"""NaN and infinity refused, by argument name, at every public entry point of ``tamp.motion``.

The table below is checked against the package itself: a public function, class or method that
takes numbers and is not in ``CALLS`` (or in ``NO_NUMBERS`` with the reason) fails the first test,
so a new entry point cannot be added without its check.
"""

from __future__ import annotations

import inspect
import math
import time

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import tamp.motion as motion
from tamp.errors import InputError
from tamp.motion import (ArmSpec, Box, Budget, JointSpace, MotionQuery, SpaceInfo, World, build_world, end_effector,
                         fk, goal_configurations, ik, make_planner, motion_query, shortcut, space_info)

ARM = ArmSpec((1.0, 1.0))
Z = np.zeros(2)


def _world() -> World:
    w = build_world(ARM, {"box": Box((0.0, 1.8), (0.4, 0.4))}, {"b": Box((1.2, -1.2), (0.2, 0.2))})
    return w


def _js() -> JointSpace:
    return JointSpace.for_arm(ARM)


def _si() -> SpaceInfo:
    return space_info(_world())


def _pair(v: float, other: float = 0.25) -> np.ndarray:
    return np.array([v, other])


# name -> (call with the bad number, the argument the message must name, the words after "must be")
FINITE = "finite numbers"
CALLS: dict[str, tuple] = {
    "ArmSpec lengths": (lambda v: ArmSpec((1.0, v)), "lengths", FINITE),
    "ArmSpec widths": (lambda v: ArmSpec((1.0, 1.0), widths=(0.1, v)), "widths", FINITE),
    "ArmSpec base": (lambda v: ArmSpec((1.0, 1.0), base=(0.0, v, 0.0)), "base", FINITE),
    "ArmSpec limits": (lambda v: ArmSpec((1.0, 1.0), limits=(None, (0.0, v))), "limits", FINITE),
    "Box center": (lambda v: Box((v, 0.0), (1.0, 1.0)), "center", FINITE),
    "Box size": (lambda v: Box((0.0, 0.0), (1.0, v)), "size", FINITE),
    "Box angle": (lambda v: Box((0.0, 0.0), (1.0, 1.0), v), "angle", FINITE),
    "Box.square": (lambda v: Box.square(v), "size", FINITE),
    "Budget": (lambda v: Budget(max_seconds=-v if v == math.inf else v), "max_seconds", "a number of seconds"),
    "JointSpace low": (lambda v: JointSpace(np.array([v, 0.0]), np.ones(2), np.zeros(2, bool)), "low", FINITE),
    "JointSpace high": (lambda v: JointSpace(np.zeros(2), np.array([1.0, v]), np.zeros(2, bool)), "high", FINITE),
    "JointSpace.torus": (lambda v: JointSpace.torus(v), "dim", "a whole number"),
    "JointSpace.for_arm": (lambda v: JointSpace.for_arm(ArmSpec((1.0, 1.0), limits=(None, (0.0, v)))), "limits",
                           FINITE),
    "JointSpace.norm": (lambda v: _js().norm(_pair(v)), "d", FINITE),
    "JointSpace.norms": (lambda v: _js().norms(np.array([_pair(v)])), "d", FINITE),
    "JointSpace.wrap": (lambda v: _js().wrap(_pair(v)), "q", FINITE),
    "JointSpace.difference": (lambda v: _js().difference(Z, _pair(v)), "b", FINITE),
    "JointSpace.distance": (lambda v: _js().distance(_pair(v), Z), "a", FINITE),
    "JointSpace.distances": (lambda v: _js().distances(Z, np.array([Z, _pair(v)])), "qs", FINITE),
    "JointSpace.interpolate": (lambda v: _js().interpolate(Z, np.ones(2), v), "t", FINITE),
    "JointSpace.steer": (lambda v: _js().steer(Z, _pair(v), 0.1), "b", FINITE),
    "JointSpace.steer step": (lambda v: _js().steer(Z, np.ones(2), -v if v == math.inf else v), "step",
                              "a number >= 0"),
    "JointSpace.samples": (lambda v: _js().samples(np.random.default_rng(0), v), "k", "a whole number"),
    "JointSpace.contains": (lambda v: _js().contains(_pair(v)), "q", FINITE),
    "JointSpace.path_length": (lambda v: _js().path_length(np.array([Z, _pair(v)])), "path", FINITE),
    "MotionQuery": (lambda v: MotionQuery(_si(), _pair(v), np.array([[0.5, 0.5]])), "start", FINITE),
    "MotionQuery goals": (lambda v: MotionQuery(_si(), Z, np.array([_pair(v)])), "goals", FINITE),
    "SpaceInfo": (lambda v: SpaceInfo(_js(), _world(), v), "resolution", None),
    "SpaceInfo.distance": (lambda v: _si().distance(Z, _pair(v)), "b", FINITE),
    "SpaceInfo.interpolate": (lambda v: _si().interpolate(_pair(v), Z, 0.5), "a", FINITE),
    "SpaceInfo.steer": (lambda v: _si().steer(Z, _pair(v), 0.1), "b", FINITE),
    "SpaceInfo.is_valid": (lambda v: _si().is_valid(_pair(v)), "q", FINITE),
    "SpaceInfo.why": (lambda v: _si().why(_pair(v)), "q", FINITE),
    "SpaceInfo.steps": (lambda v: _si().steps(Z, _pair(v)), "b", FINITE),
    "SpaceInfo.check_motion": (lambda v: _si().check_motion(_pair(v), Z), "a", FINITE),
    "SpaceInfo.extend": (lambda v: _si().extend(Z, _pair(v), 0.5), "target", FINITE),
    "SpaceInfo.extend step": (lambda v: _si().extend(Z, np.ones(2), -v if v == math.inf else v), "step",
                              "a number >= 0"),
    "SpaceInfo.extend_list": (lambda v: _si().extend_list([0.0, 0.0], [v, 0.0], 0.5), "target", FINITE),
    "SpaceInfo.check_motion_list": (lambda v: _si().check_motion_list([0.0, 0.0], [0.1, v]), "b", FINITE),
    "SpaceInfo.certify_motion": (lambda v: _si().certify_motion(Z, _pair(v)), "b", FINITE),
    "SpaceInfo.certify_path": (lambda v: _si().certify_path(np.array([Z, _pair(v)])), "path", FINITE),
    "SpaceInfo.check_path": (lambda v: _si().check_path(np.array([Z, _pair(v)])), "path", FINITE),
    "World": (lambda v: World(ARM, {"w": Box((v, 0.0), (1.0, 1.0))}), "center", FINITE),
    "World.add_obstacle": (lambda v: _world().add_obstacle("x", Box((0.0, v), (1.0, 1.0))), "center", FINITE),
    "World.place": (lambda v: _world().place("x", Box((0.0, v), (1.0, 1.0))), "center", FINITE),
    "World.attach": (lambda v: _world().attach("g", (0.5, 0.5), (0.0, v, 0.0)), "grasp", FINITE),
    "World.pick": (lambda v: _world().pick("b", _pair(v)), "q", FINITE),
    "World.release": (lambda v: _held().release(_pair(v)), "q", FINITE),
    "World.end_effector": (lambda v: _world().end_effector(_pair(v)), "q", FINITE),
    "World.held_box": (lambda v: _world().held_box(_pair(v)), "q", FINITE),
    "World.is_valid": (lambda v: _world().is_valid(_pair(v)), "q", FINITE),
    "World.first_invalid": (lambda v: _world().first_invalid(np.array([Z, _pair(v)])), "qs", FINITE),
    "World.uncertified": (lambda v: _world().uncertified(np.array([_pair(v)]), 0.1), "qs", FINITE),
    "World.uncertified spacing": (lambda v: _world().uncertified(np.array([Z]), v), "spacing", FINITE),
    "World.contacts": (lambda v: _world().contacts(_pair(v)), "q", FINITE),
    "World.first_contact": (lambda v: _world().first_contact(_pair(v)), "q", FINITE),
    "World.why": (lambda v: _world().why(_pair(v)), "q", FINITE),
    "build_world": (lambda v: build_world(ARM, {"w": Box((v, 0.0), (1.0, 1.0))}), "center", FINITE),
    "end_effector": (lambda v: end_effector(ARM, _pair(v)), "q", FINITE),
    "fk": (lambda v: fk(ARM, _pair(v)), "q", FINITE),
    "goal_configurations": (lambda v: goal_configurations(ARM, (1.0, v)), "pose", FINITE),
    "goal_configurations seeds": (lambda v: goal_configurations(ARM, (1.0, 0.5), seeds=v), "seeds",
                                  "a whole number"),
    "ik": (lambda v: ik(ARM, 1.0, v), "y", FINITE),
    "ik seeds": (lambda v: ik(ARM, 1.0, 0.5, seeds=v), "seeds", "a whole number"),
    "make_planner": (lambda v: make_planner("rrt", range=v), "range", "a finite number"),
    "motion_query": (lambda v: motion_query(_world(), _pair(v), (1.0, 0.5)), "start", FINITE),
    "motion_query resolution": (lambda v: motion_query(_world(), Z, (1.0, 0.5), resolution=v), "resolution",
                                None),
    "shortcut": (lambda v: shortcut(_si(), np.array([Z, [0.1, 0.0], _pair(v)]), np.random.default_rng(0)), "path",
                 FINITE),
    "shortcut attempts": (lambda v: shortcut(_si(), np.array([Z, [0.1, 0.0]]), np.random.default_rng(0),
                                             attempts=v), "attempts", "a whole number"),
    "shortcut deadline": (lambda v: shortcut(_si(), np.array([Z, [0.1, 0.0]]), np.random.default_rng(0),
                                             deadline=math.nan), "deadline", None),  # +-inf: never, already
    "space_info": (lambda v: space_info(_world(), v), "resolution", None),
}

# Public names that take no numbers a caller could get wrong, each with the reason.
NO_NUMBERS = {
    "ArmSpec.dof": "a property", "Budget.start": "no arguments", "Budget.elapsed": "a property",
    "Budget.exhausted": "no arguments", "Budget.seconds_left": "no arguments", "Budget.remaining": "no arguments",
    "Contact": "labels only", "MotionResult": "a result, made by the planners", "Status": "an enum",
    "JointSpace.l1": "a property", "JointSpace.metric_name": "a property", "JointSpace.dim": "a property",
    "JointSpace.max_extent": "a property", "JointSpace.extent_sum": "a property", "JointSpace.measure": "a property",
    "JointSpace.sample": "draws from the generator", "SpaceInfo.dim": "a property",
    "SpaceInfo.sample": "draws from the generator", "SpaceInfo.certifies": "a property",
    "World.snapshot": "no arguments", "World.restore": "a snapshot, whose boxes were checked when made",
    "World.from_state": "a snapshot, whose boxes were checked when made", "World.allow_contact": "a name",
    "World.forbid_contact": "a name", "World.remove": "a name", "World.detach": "no arguments",
    "World.scalar_rows": "a property",
    "World.trusted_is_valid": "the documented trusted entry for SpaceInfo's own configurations (no input check "
                              "by design; World.is_valid is the checked one)",
    "World.trusted_uncertified": "the trusted entry of uncertified, for SpaceInfo's own rows (as trusted_is_valid)",
    "reach": "an ArmSpec, checked when made", "DEFAULT_RESOLUTION": "a constant", "PLANNERS": "a table",
}


def _held() -> World:
    w = _world()
    w.attach("g", (0.3, 0.3))
    return w


def _public() -> set[str]:
    names = set()
    for name in motion.__all__:
        obj = getattr(motion, name)
        names.add(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for attr, value in vars(obj).items():
                if not attr.startswith("_") and (callable(value) or isinstance(value, (property, classmethod,
                                                                                    staticmethod))):
                    names.add(f"{name}.{attr}")
    return names


def test_every_public_entry_point_is_listed():
    listed = {key.split(" ")[0] for key in CALLS} | set(NO_NUMBERS)
    enums = {f"Status.{m}" for m in dir(motion.Status) if not m.startswith("_")}
    public = _public() - enums
    assert public - listed == set(), "public entry points without a NaN/inf check in CALLS (or NO_NUMBERS)"
    assert listed - public == set(), "stale names in the tables"


@pytest.mark.parametrize("key", sorted(CALLS))
def test_finite_numbers_pass(key):
    call, _, _ = CALLS[key]
    good = 2 if any(w in key for w in ("seeds", "attempts", "torus", "samples")) else 0.5
    if key in ("shortcut deadline",):
        good = time.perf_counter() + 10.0
    try:
        call(good)
    except InputError as e:  # e.g. an unreachable pose or a collision, never about the number itself
        assert "must be" not in e.message or "finite" not in e.message, e.message


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize("key", sorted(CALLS))
@settings(max_examples=6, deadline=None)
@given(bad=st.sampled_from([math.nan, math.inf, -math.inf]))
def test_nan_and_inf_are_refused_by_name(key, bad):
    call, arg, words = CALLS[key]
    if words == "a whole number":
        bad = -1 if bad == -math.inf else bad  # counts: a negative one too
    with pytest.raises(InputError) as e:
        call(bad)
    assert f"{arg} must be" in e.value.message or (words is None and arg in e.value.message), e.value.message
    if words is not None:
        assert f"{arg} must be {words}" in e.value.message, e.value.message


def test_a_refused_pick_keeps_the_object_where_it_was():
    w = _world()
    with pytest.raises(InputError):
        w.pick("b", np.array([math.nan, 0.0]))
    assert "b" in w.resting and w.held is None


@pytest.mark.parametrize("bad", [("1", 1.0), (True, 1.0), 1.0])
def test_arm_lengths_must_be_numbers_not_strings(bad):
    with pytest.raises(InputError, match="lengths must be"):
        ArmSpec(bad)


@pytest.mark.parametrize("bad", [(None, 3), (None, (1.0, 2.0, 3.0)), 3])
def test_arm_limits_must_be_pairs(bad):
    with pytest.raises(InputError, match="limit"):
        ArmSpec((1.0, 1.0), limits=bad)


@pytest.mark.parametrize("call", [
    lambda: _js().distance([0.0, 0.0, 3.0], [0.0, 0.0, 0.0]),
    lambda: _js().interpolate(np.zeros(3), np.ones(3), 0.5),
    lambda: _js().wrap([0.0, 0.0, 7.0]),
    lambda: _js().contains([0.0, 0.0, 99.0]),
    lambda: _js().distances(Z, np.zeros((4, 3))),
    lambda: _si().distance(np.zeros(3), np.zeros(3)),
    lambda: _si().steer(np.zeros(3), np.ones(3), 0.1),
])
def test_a_configuration_of_another_dimension_is_refused(call):
    """numpy broadcasts a 3-vector against a 2-joint space; the space refuses it (as World.is_valid does)."""
    with pytest.raises(InputError, match="must have 2 joint values"):
        call()


@pytest.mark.parametrize("resolution", [math.nan, 0.0, -0.01, math.inf, "1", True])
@pytest.mark.parametrize("call", [
    lambda si, r: si.steps(Z, np.ones(2), r),
    lambda si, r: si.check_motion(np.array([1.0, 0.0]), np.array([2.2, 0.0]), r),
    lambda si, r: si.check_path(np.array([[1.0, 0.0], [2.2, 0.0]]), r),
])
def test_a_resolution_argument_is_a_positive_finite_number(call, resolution):
    """inf checked only the ends (a motion through a box came out valid); NaN, 0 and '1' were bare numpy errors."""
    with pytest.raises(InputError, match="resolution must be a positive finite number"):
        call(_si(), resolution)


# --- wrong types ------------------------------------------------------------------------------------------------
# Every public name that takes numbers, a Box, an ArmSpec (or a World, a JointSpace, a SpaceInfo), called with a
# string, None and objects of the wrong type there: an InputError naming the argument, never a bare numpy or
# Python error (ValueError "could not convert string to float", AttributeError "'tuple' has no attribute
# 'center'"), and never a NaN the caller did not write ([None, 0] was "got [nan, 0.0]").
NUMBERS = ["ab", None, {"x": 1.0}, object(), 1j, [None, 0.0], ["a", 0.0], [1j, 0.0], np.array([1j, 0.0])]
OBJECTS = ["ab", None, {"x": 1.0}, object(), (1.0, 2.0), 3.0]


def _rng():
    return np.random.default_rng(0)


# name -> (call with the bad value, the argument the message must name, the bad values)
TYPES: dict[str, tuple] = {
    "ArmSpec lengths": (lambda v: ArmSpec(v), "lengths", NUMBERS),
    "ArmSpec widths": (lambda v: ArmSpec((1.0, 1.0), widths=v), "widths", NUMBERS),
    "ArmSpec base": (lambda v: ArmSpec((1.0, 1.0), base=v), "base", NUMBERS),
    "ArmSpec limits": (lambda v: ArmSpec((1.0, 1.0), limits=(None, v)), "limit", NUMBERS[:1] + NUMBERS[2:]),
    "Box center": (lambda v: Box(v, (1.0, 1.0)), "center", NUMBERS),
    "Box size": (lambda v: Box((0.0, 0.0), v), "size", NUMBERS),
    "Box angle": (lambda v: Box((0.0, 0.0), (1.0, 1.0), v), "angle", NUMBERS),
    "Box.square": (lambda v: Box.square(v), "size", NUMBERS),
    "JointSpace low": (lambda v: JointSpace(v, np.ones(2), np.zeros(2, bool)), "low", NUMBERS),
    "JointSpace high": (lambda v: JointSpace(np.zeros(2), v, np.zeros(2, bool)), "high", NUMBERS),
    "JointSpace.for_arm": (lambda v: JointSpace.for_arm(v), "spec", OBJECTS),
    "JointSpace.torus": (lambda v: JointSpace.torus(v), "dim", NUMBERS),
    "JointSpace.norm": (lambda v: _js().norm(v), "d", NUMBERS),
    "JointSpace.norms": (lambda v: _js().norms(v), "d", NUMBERS),
    "JointSpace.wrap": (lambda v: _js().wrap(v), "q", NUMBERS),
    "JointSpace.difference": (lambda v: _js().difference(Z, v), "b", NUMBERS),
    "JointSpace.distance": (lambda v: _js().distance(v, Z), "a", NUMBERS),
    "JointSpace.distances": (lambda v: _js().distances(Z, v), "qs", NUMBERS),
    "JointSpace.interpolate": (lambda v: _js().interpolate(Z, np.ones(2), v), "t", NUMBERS),
    "JointSpace.steer": (lambda v: _js().steer(Z, v, 0.1), "b", NUMBERS),
    "JointSpace.steer step": (lambda v: _js().steer(Z, np.ones(2), v), "step", NUMBERS),
    "JointSpace.samples": (lambda v: _js().samples(_rng(), v), "k", NUMBERS),
    "JointSpace.contains": (lambda v: _js().contains(v), "q", NUMBERS),
    "JointSpace.path_length": (lambda v: _js().path_length(v), "path", NUMBERS),
    "MotionQuery": (lambda v: MotionQuery(_si(), v, np.array([[0.5, 0.5]])), "start", NUMBERS),
    "MotionQuery goals": (lambda v: MotionQuery(_si(), Z, v), "goals", NUMBERS),
    "SpaceInfo": (lambda v: SpaceInfo(v, _world()), "space", OBJECTS),
    "SpaceInfo checker": (lambda v: SpaceInfo(_js(), v), "checker", OBJECTS),
    "SpaceInfo resolution": (lambda v: SpaceInfo(_js(), _world(), v), "resolution", NUMBERS),
    "SpaceInfo.distance": (lambda v: _si().distance(Z, v), "b", NUMBERS),
    "SpaceInfo.interpolate": (lambda v: _si().interpolate(v, Z, 0.5), "a", NUMBERS),
    "SpaceInfo.steer": (lambda v: _si().steer(Z, v, 0.1), "b", NUMBERS),
    "SpaceInfo.is_valid": (lambda v: _si().is_valid(v), "q", NUMBERS),
    "SpaceInfo.why": (lambda v: _si().why(v), "q", NUMBERS),
    "SpaceInfo.steps": (lambda v: _si().steps(Z, v), "b", NUMBERS),
    "SpaceInfo.check_motion": (lambda v: _si().check_motion(v, Z), "a", NUMBERS),
    "SpaceInfo.check_motion b": (lambda v: _si().check_motion(Z, v), "b", NUMBERS),
    "SpaceInfo.extend": (lambda v: _si().extend(Z, v, 0.5), "target", NUMBERS),
    "SpaceInfo.extend a": (lambda v: _si().extend(v, Z, 0.5), "a", NUMBERS),
    "SpaceInfo.extend step": (lambda v: _si().extend(Z, np.ones(2), v), "step", NUMBERS),
    "SpaceInfo.extend_list": (lambda v: _si().extend_list([0.0, 0.0], v, 0.5), "target", NUMBERS),
    "SpaceInfo.extend_list a": (lambda v: _si().extend_list(v, [0.0, 0.0], 0.5), "a", NUMBERS),
    "SpaceInfo.check_motion_list": (lambda v: _si().check_motion_list([0.0, 0.0], v), "b", NUMBERS),
    "SpaceInfo.certify_motion": (lambda v: _si().certify_motion(Z, v), "b", NUMBERS),
    "SpaceInfo.certify_path": (lambda v: _si().certify_path(v), "path", NUMBERS),
    "SpaceInfo.check_path": (lambda v: _si().check_path(v), "path", NUMBERS),
    "World": (lambda v: World(ARM, {"w": v}), "obstacle 'w'", OBJECTS),
    "World arm": (lambda v: World(v, {}), "arm", OBJECTS),
    "World obstacles": (lambda v: World(ARM, v), "obstacle", OBJECTS),
    "World.add_obstacle": (lambda v: _world().add_obstacle("x", v), "box", OBJECTS),
    "World.place": (lambda v: _world().place("x", v), "box", OBJECTS),
    "World.attach": (lambda v: _world().attach("g", (0.5, 0.5), v), "grasp", NUMBERS),
    "World.attach size": (lambda v: _world().attach("g", v), "size", NUMBERS),
    "World.pick": (lambda v: _world().pick("b", v), "q", NUMBERS),
    "World.release": (lambda v: _held().release(v), "q", NUMBERS),
    "World.end_effector": (lambda v: _world().end_effector(v), "q", NUMBERS),
    "World.held_box": (lambda v: _world().held_box(v), "q", NUMBERS),
    "World.is_valid": (lambda v: _world().is_valid(v), "q", NUMBERS),
    "World.first_invalid": (lambda v: _world().first_invalid(v), "qs", NUMBERS),
    "World.uncertified": (lambda v: _world().uncertified(v, 0.1), "qs", NUMBERS),
    "World.uncertified spacing": (lambda v: _world().uncertified(np.array([Z]), v), "spacing", NUMBERS),
    "World.contacts": (lambda v: _world().contacts(v), "q", NUMBERS),
    "World.first_contact": (lambda v: _world().first_contact(v), "q", NUMBERS),
    "World.why": (lambda v: _world().why(v), "q", NUMBERS),
    "World.restore": (lambda v: _world().restore(v), "state", OBJECTS),
    "World.from_state": (lambda v: World.from_state(ARM, v), "state", OBJECTS),
    "build_world": (lambda v: build_world(ARM, {"w": v}), "obstacle 'w'", OBJECTS),
    "build_world arm": (lambda v: build_world(v, {}), "arm", OBJECTS),
    "end_effector": (lambda v: end_effector(ARM, v), "q", NUMBERS),
    "end_effector spec": (lambda v: end_effector(v, Z), "spec", OBJECTS),
    "fk": (lambda v: fk(ARM, v), "q", NUMBERS),
    "fk spec": (lambda v: fk(v, Z), "spec", OBJECTS),
    "goal_configurations": (lambda v: goal_configurations(ARM, v), "pose", NUMBERS + [0.5, [[1.0, 0.5]]]),
    "goal_configurations arm": (lambda v: goal_configurations(v, (1.0, 0.5)), "arm", OBJECTS),
    "ik": (lambda v: ik(ARM, 1.0, v), "y", NUMBERS + [[0.5]]),
    "ik x": (lambda v: ik(ARM, v, 0.5), "x", NUMBERS + [[1.0]]),
    "ik spec": (lambda v: ik(v, 1.0, 0.5), "spec", OBJECTS),
    "motion_query": (lambda v: motion_query(_world(), v, (1.0, 0.5)), "start", NUMBERS),
    "motion_query pose": (lambda v: motion_query(_world(), Z, v), "pose", NUMBERS + [0.5]),
    "motion_query world": (lambda v: motion_query(v, Z, (1.0, 0.5)), "world", OBJECTS),
    "reach": (lambda v: motion.reach(v), "spec", OBJECTS),
    "shortcut": (lambda v: shortcut(_si(), v, _rng()), "path", NUMBERS),
    "shortcut si": (lambda v: shortcut(v, np.array([Z, [0.1, 0.0]]), _rng()), "si", OBJECTS),
    "space_info": (lambda v: space_info(v), "world", OBJECTS),
    "space_info resolution": (lambda v: space_info(_world(), v), "resolution", NUMBERS),
}

# Public names with no argument of these kinds (beyond those in NO_NUMBERS), each with the reason.
NO_TYPES = {
    "Budget": "tamp/motion/planners (its arguments are checked there: see the NaN table)",
    "make_planner": "tamp/motion/planners (a name and declared parameters, checked there)",
    "World.allow_contact": "a name", "World.forbid_contact": "a name", "World.remove": "a name",
}


def test_every_public_entry_point_is_called_with_wrong_types():
    listed = {key.split(" ")[0] for key in TYPES} | set(NO_TYPES) | (set(NO_NUMBERS) - {"reach", "World.restore",
                                                                                         "World.from_state"})
    enums = {f"Status.{m}" for m in dir(motion.Status) if not m.startswith("_")}
    assert _public() - enums - listed == set(), "public entry points without a wrong-type call in TYPES"
    assert {key.split(" ")[0] for key in TYPES} <= _public(), "stale names in TYPES"


@pytest.mark.filterwarnings("error::numpy.exceptions.ComplexWarning")  # an imaginary part is never dropped
@pytest.mark.parametrize("key", sorted(TYPES))
def test_wrong_types_are_refused_by_name(key):
    call, arg, bad_values = TYPES[key]
    for bad in bad_values:
        with pytest.raises(InputError) as e:
            call(bad)
        message = e.value.message
        assert arg in message and "must" in message, (bad, message)
        assert "nan" not in message.lower() or "nan" in repr(bad).lower(), (bad, message)  # no NaN made up


def test_none_in_a_configuration_is_named_not_a_nan():
    with pytest.raises(InputError, match=r"start must be finite numbers, got None \(not a number\) in \[None, 0\]"):
        motion_query(_world(), [None, 0], (1.0, 0.5))


def test_a_box_where_one_is_wanted_says_how_to_make_one():
    with pytest.raises(InputError) as e:
        World(ARM, {"x": (1, 2)})
    assert e.value.message == "World: obstacle 'x' must be a Box, got tuple (1, 2)"
    assert "Box(center=(x, y), size=(w, h))" in e.value.hint


@pytest.mark.parametrize("kwargs, arg", [
    ({"lengths": (1e308, 1e308)}, r"lengths must add up to at most 1e\+06"),
    ({"lengths": (6e5, 6e5)}, r"lengths must add up to at most 1e\+06"),
    ({"lengths": (1.0, 1.0), "widths": (0.1, 1e308)}, r"widths must be at most 1e\+06"),
    ({"lengths": (1.0, 1.0), "base": (1e308, 0.0, 0.0)}, "base x and y must be within"),
])
def test_an_arm_whose_sums_would_overflow_is_refused(kwargs, arg):
    """(1e308, 1e308) had reach (0, inf), an end effector at [inf, 0, 0] and a wrong folded IK answer."""
    with pytest.raises(InputError, match=arg):
        ArmSpec(**kwargs)
    ArmSpec((5e5, 5e5))  # the bound itself is fine


def test_a_negative_spacing_is_refused():
    with pytest.raises(InputError, match="World.uncertified: spacing must be finite numbers >= 0"):
        _world().uncertified(np.array([Z]), -1.0)
    with pytest.raises(InputError, match="spacing must be finite numbers >= 0"):
        _world().uncertified(np.array([Z]), np.array([[0.1, -0.1]]))
    assert _world().uncertified(np.array([Z]), 0.0).shape == (1,)
