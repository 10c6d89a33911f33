import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tamp.errors import InputError, UnreachablePose
from tamp.motion import ArmSpec, end_effector, fk, ik, reach
from tamp.motion.arm import wrap_angles


def test_fk_straight_arm_reaches_sum_of_lengths():
    arm = ArmSpec((1.0, 0.5, 0.25), base=(1.0, 2.0, math.pi / 2))
    frames = fk(arm, np.zeros(3))
    assert frames.shape == (4, 3)
    np.testing.assert_allclose(frames[-1][:2], [1.0, 3.75], atol=1e-12)
    np.testing.assert_allclose(frames[1][:2], [1.0, 3.0], atol=1e-12)


def test_report_poses():
    arm = ArmSpec((1.0, 1.0))
    np.testing.assert_allclose(end_effector(arm, [0.0, 0.0])[:2], [2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(end_effector(arm, [math.pi, 0.0])[:2], [-2.0, 0.0], atol=1e-12)
    sols = ik(arm, -2.0, 0.0)
    assert len(sols) == 1 and abs(abs(sols[0][0]) - math.pi) < 1e-9 and abs(sols[0][1]) < 1e-9


@settings(max_examples=60, deadline=None)
@given(st.floats(0.35, 1.95), st.floats(-math.pi, math.pi), st.floats(0.3, 1.5), st.floats(0.3, 1.5))
def test_two_link_ik_both_branches_round_trip(frac, angle, l1, l2):
    arm = ArmSpec((l1, l2), base=(0.3, -0.2, 0.4))
    rmin, rmax = reach(arm)
    r = rmin + (rmax - rmin) * (frac - 0.35) / 1.6 * 0.98 + 0.01 * (rmax - rmin)
    x, y = 0.3 + r * math.cos(angle), -0.2 + r * math.sin(angle)
    sols = ik(arm, x, y)
    assert len(sols) == 2
    assert np.sign(sols[0][1]) != np.sign(sols[1][1])  # elbow up and elbow down
    for q in sols:
        np.testing.assert_allclose(end_effector(arm, q)[:2], [x, y], atol=1e-9)


@pytest.mark.parametrize("lengths", [(1.0, 0.8, 0.6), (0.7, 0.7, 0.5, 0.4)])
@settings(max_examples=15, deadline=None)
@given(frac=st.floats(0.1, 0.95), angle=st.floats(-math.pi, math.pi))
def test_numeric_ik_round_trips_with_several_distinct_solutions(lengths, frac, angle):
    arm = ArmSpec(lengths)
    rmin, rmax = reach(arm)
    r = rmin + frac * (rmax - rmin)
    x, y = r * math.cos(angle), r * math.sin(angle)
    sols = ik(arm, x, y)
    assert len(sols) >= 2
    for q in sols:
        np.testing.assert_allclose(end_effector(arm, q)[:2], [x, y], atol=1e-7)
    for i in range(len(sols)):
        for j in range(i):
            assert np.max(np.abs(wrap_angles(sols[i] - sols[j]))) > 1e-5


def test_numeric_ik_with_orientation():
    arm = ArmSpec((1.0, 1.0, 0.5))
    sols = ik(arm, 1.2, 0.7, 0.3)
    assert len(sols) == 2  # elbow up and down of the wrist point
    for q in sols:
        pose = end_effector(arm, q)
        np.testing.assert_allclose(pose[:2], [1.2, 0.7], atol=1e-7)
        assert abs(float(wrap_angles(pose[2] - 0.3))) < 1e-7


def test_ik_seeds_from_rng_are_reproducible():
    arm = ArmSpec((1.0, 0.8, 0.6))
    a = ik(arm, 0.5, 1.0, rng=np.random.default_rng(4))
    b = ik(arm, 0.5, 1.0, rng=np.random.default_rng(4))
    assert len(a) == len(b) and all(np.array_equal(p, q) for p, q in zip(a, b))


def test_unreachable_pose_names_pose_and_reach():
    arm = ArmSpec((1.0, 0.5))
    with pytest.raises(UnreachablePose) as err:
        ik(arm, 3.0, 0.0)
    msg = str(err.value)
    assert "(3, 0)" in msg and "0.5" in msg and "1.5" in msg
    with pytest.raises(UnreachablePose):
        ik(arm, 0.1, 0.1)  # inside the hole the shorter link leaves


def test_ik_respects_joint_limits():
    arm = ArmSpec((1.0, 1.0), limits=((-math.pi, math.pi), (0.0, math.pi)))
    sols = ik(arm, 1.0, 1.0)
    assert len(sols) == 1 and sols[0][1] >= 0.0
    with pytest.raises(UnreachablePose):
        ik(ArmSpec((1.0, 1.0), limits=(None, (0.1, 0.2))), 1.0, 1.0)


def test_bad_arm_specs_are_input_errors():
    with pytest.raises(InputError):
        ArmSpec(())
    with pytest.raises(InputError):
        ArmSpec((1.0, -1.0))
    with pytest.raises(InputError):
        ArmSpec((1.0, 1.0), widths=(0.1,))
    with pytest.raises(InputError):
        ik(ArmSpec((1.0, 1.0)), 1.0, 1.0, 0.5)  # orientation needs 3 links


@pytest.mark.parametrize("lengths,q", [((1.0, 0.8, 0.6), (0.4, 0.0, 0.0)),      # fully stretched
                                       ((2.0, 0.5, 0.5), (0.3, math.pi, 0.0)),  # folded: the smallest reach
                                       ((1.0, 1.0, 1.0, 1.0), (-1.0, 0.0, 0.0, 0.0))])
def test_numeric_ik_at_the_edges_of_the_reach(lengths, q):
    arm = ArmSpec(lengths)
    x, y, _ = end_effector(arm, np.array(q))
    sols = ik(arm, x, y)
    assert sols
    for s in sols:
        np.testing.assert_allclose(end_effector(arm, s)[:2], (x, y), atol=1e-7)
    r = math.hypot(x, y)
    if abs(r - sum(lengths)) < 1e-9:  # just inside the outer edge too
        assert ik(arm, x * (1 - 1e-6), y * (1 - 1e-6))
