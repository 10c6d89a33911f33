"""Bad configurations at the motion API: one clear InputError naming the argument, never a numpy traceback."""

import math

import numpy as np
import pytest

from tamp.errors import InputError
from tamp.motion import shortcut, space_info
from tamp.motion.scenes import report_world

NAN = [math.nan, 0.0]


@pytest.fixture
def si():
    return space_info(report_world())


@pytest.mark.parametrize("call, where, arg", [
    (lambda si: si.check_motion(np.zeros(2), np.array(NAN)), "SpaceInfo.check_motion", "b"),
    (lambda si: si.check_motion(np.array([0.0, math.inf]), np.zeros(2)), "SpaceInfo.check_motion", "a"),
    (lambda si: si.check_motion(np.array(NAN), np.zeros(2), 0.001), "SpaceInfo.check_motion", "a"),
    (lambda si: si.extend(np.zeros(2), np.array(NAN), 0.5), "SpaceInfo.extend", "target"),
    (lambda si: si.extend_list([0.0, 0.0], [1.0, 0.0], math.nan), "SpaceInfo.extend", "step"),
    (lambda si: si.check_motion_list([0.0, 0.0], NAN), "SpaceInfo.check_motion", "b"),
    (lambda si: si.steps(np.zeros(2), np.array(NAN)), "SpaceInfo.steps", "b"),
    (lambda si: si.certify_motion(np.zeros(2), np.array(NAN)), "SpaceInfo.certify_motion", "b"),
    (lambda si: si.certify_path(np.array([[0.0, 0.0], NAN])), "SpaceInfo.certify_path", "path"),
    (lambda si: si.check_path(np.array([[0.0, 0.0], [-math.inf, 0.0]])), "SpaceInfo.check_path", "path"),
    (lambda si: si.is_valid(np.array(NAN)), "SpaceInfo.is_valid", "q"),
    (lambda si: shortcut(si, np.array([[0.0, 0.0], [1.0, 0.0], NAN]), np.random.default_rng(0)), "shortcut", "path"),
])
@pytest.mark.filterwarnings("ignore:invalid value encountered in remainder:RuntimeWarning")  # NaN differenced before the check refuses it
def test_nan_and_inf_motions_are_refused_by_name(si, call, where, arg):
    with pytest.raises(InputError) as e:
        call(si)
    wanted = "must be a number >= 0" if arg == "step" else "must be finite numbers"  # a step may be infinite
    assert e.value.message.startswith(f"{where}: {arg} {wanted}")


def test_a_nan_row_is_never_certified_free():
    """NaN fails every overlap test, so without the check it would 'prove' its box free."""
    world = report_world()
    with pytest.raises(InputError, match="World.uncertified: qs must be finite"):
        world.uncertified(np.array([NAN]), 0.1)
    with pytest.raises(InputError, match="World.uncertified: spacing must be finite"):
        world.uncertified(np.zeros((1, 2)), math.nan)


@pytest.mark.parametrize("q", [["a", 0], [0.0], [0.0, 0.0, 0.0], [[0.0, 0.0]], None, 0.5, "00"])
@pytest.mark.parametrize("method", ["is_valid", "contacts", "first_contact", "why"])
def test_a_configuration_that_is_not_n_numbers_is_one_clear_error(q, method):
    with pytest.raises(InputError) as e:
        getattr(report_world(), method)(q)
    assert e.value.message.startswith(f"World.{method}: q must be 2 finite numbers (a configuration")


@pytest.mark.parametrize("qs", [[["a", 0]], [[0.0, 0.0, 0.0]], [0.0, 0.0], "ab"])
@pytest.mark.parametrize("method", ["first_invalid", "uncertified"])
def test_rows_that_are_not_configurations_are_one_clear_error(qs, method):
    world = report_world()
    call = world.first_invalid if method == "first_invalid" else (lambda v: world.uncertified(v, 0.1))
    with pytest.raises(InputError) as e:
        call(qs)
    assert e.value.message.startswith(f"World.{method}: qs must be rows of 2 finite numbers")


def test_plain_numbers_of_any_kind_still_pass():
    world = report_world()
    assert world.is_valid([0, 0]) and world.is_valid((0.0, np.float32(0.0))) and world.is_valid(np.zeros(2))
    assert world.first_invalid([[0, 0], [0.0, 0.0]]) == -1


def test_an_infinite_step_goes_the_whole_way(si):
    b, reached, ok = si.extend_list([0.0, 0.0], [0.1, 0.0], math.inf)
    assert b == [0.1, 0.0] and reached and ok
