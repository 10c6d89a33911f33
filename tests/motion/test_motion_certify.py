"""Certified motions: whole segments proven free, audited by an independent geometry at 0.001 rad."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tamp.motion import PLANNERS, ArmSpec, Box, Budget, MotionQuery, World, make_planner, space_info
from tamp.motion.audit import path_touches, touching_rows
from tamp.motion.scenes import SCENES
from tamp.motion.spaceinfo import _CERT_SPLIT

ALL = sorted(PLANNERS)
QUICK = {"rrt-star": {"max_iterations": 200}}  # the first solution is what matters here


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_audit_geometry_agrees_with_the_checker(scene):
    """The audit is only worth something if it sees the same scene: compare on random configurations."""
    sc = SCENES[scene]()
    qs = np.random.default_rng(7).uniform(-math.pi, math.pi, (400, sc.links))
    audit = touching_rows(sc.world, qs)
    assert audit.tolist() == [not sc.world.is_valid(q) for q in qs]
    assert 0 < audit.sum() < len(qs)  # both kinds of configuration were compared


@pytest.mark.parametrize("name", ALL)
def test_200_returned_paths_per_planner_never_touch_at_0001_rad(name):
    """100 seeds, raw and shortcut: 200 paths per planner, none touching at 0.001 rad (independent geometry).

    One plan per seed gives both: ``raw_path`` is the path a plan without shortcutting returns (the shortcut
    draws only after it), checked here for the first seeds."""
    sc = SCENES["report"]()
    touching, solved = [], 0

    def plan(seed: int, shortcut: bool):
        query = MotionQuery(space_info(sc.world), sc.start, sc.goal)
        return make_planner(name, shortcut=shortcut, **QUICK.get(name, {})).plan(
            query, Budget(max_iterations=20_000), np.random.default_rng(seed))

    for seed in range(100):
        res = plan(seed, True)
        if seed < 5:
            plain = plan(seed, False)
            assert bool(plain) == bool(res) and (not res or np.array_equal(plain.path, res.raw_path))
        if res:
            solved += 2
            for shortcut, path in ((False, res.raw_path), (True, res.path)):
                if path_touches(sc.world, path, 0.001):
                    touching.append((seed, shortcut))
    assert solved >= 190
    assert touching == []


@pytest.mark.parametrize("name", ALL)
def test_certified_paths_among_clutter_with_self_collision(name):
    sc = SCENES["clutter-3"]()
    for seed in range(4):
        res = make_planner(name, **QUICK.get(name, {})).plan(
            MotionQuery(space_info(sc.world), sc.start, sc.goal), Budget(max_iterations=20_000),
            np.random.default_rng(seed))
        if res:
            assert not path_touches(sc.world, res.path, 0.001)


def _one_link(obstacle: Box) -> World:
    return World(ArmSpec((1.0,), (0.1,)), {"o": obstacle})


def test_a_graze_between_sample_points_is_refused():
    """A tiny post that the link's corner clips only between configurations 0.02 rad apart.

    At radius 1.001 the post is inside the link (far edge at 1, half width
    0.05) only while the link is 0.045 to 0.050 rad below it: q in about
    [0.007, 0.013], between the samples 0.00 and 0.02.
    """
    post = Box((1.001 * math.cos(0.0573), 1.001 * math.sin(0.0573)), (0.0004, 0.0004))
    world = _one_link(post)
    si = space_info(world)
    a, b = np.array([-0.06]), np.array([0.06])
    assert all(world.is_valid(q) for q in np.linspace(a, b, 7))  # every 0.02 rad: free
    assert si.check_motion(a, b)  # sampled at the resolution, it slips through
    assert touching_rows(world, np.linspace(a, b, 12_001)).any()  # yet it really touches
    assert not si.certify_motion(a, b)  # certified, it is refused
    assert si.certify_motion(np.array([0.02]), b)  # the part beyond the graze is proven free


def test_clear_motions_are_proven_and_tangent_ones_refused():
    assert space_info(_one_link(Box((0.0, 1.5), (0.4, 0.4)))).certify_motion(np.array([-0.3]), np.array([0.3]))
    top = math.hypot(1.0, 0.05)  # the highest the link's far corners reach
    world = _one_link(Box((0.0, top + 1e-8 + 0.2), (2.0, 0.4)))  # a ceiling 1e-8 above that
    qs = np.concatenate((np.linspace(1.2, 1.9, 20_001), [math.pi / 2 - math.atan2(0.05, 1.0)]))
    assert not touching_rows(world, qs[:, None]).any()  # it never touches...
    assert not space_info(world).certify_motion(np.array([1.2]), np.array([1.9]))  # ...but cannot be proven free


def test_certify_path_names_the_first_bad_segment():
    sc = SCENES["report"]()
    si = space_info(sc.world)
    path = np.array([[0.0, 0.0], [0.0, 0.5], [1.6, 0.5], [1.6, 0.0]])  # the second segment swings into 'top'
    assert si.certify_path(path[:2]) == -1
    assert si.certify_path(path) == 1
    assert si.checks > 0


@pytest.mark.parametrize("scene, path", [
    ("report", [[0.0, 0.5], [1.6, 0.5]]),  # swings the block through 'top'
    ("narrow", [[0.0, 0.0], [math.pi, 0.6]]),  # the forearm across the wall, away from the gap
])
def test_a_segment_through_an_obstacle_is_refused_after_few_checks(scene, path):
    """The exact check at the centers is skipped while the unproven set shrinks; over a collision it
    stops shrinking, so the collision is found within a round or two, not at the 1e-7 floor (each round
    after the first checks _CERT_SPLIT pieces of each unproven interval, hence the bound)."""
    si = space_info(SCENES[scene]().world)
    path = np.array(path)
    n0 = si.steps(path[0], path[1])  # intervals of the first round
    assert si.certify_path(path) == 0
    assert si.checks <= (2 + _CERT_SPLIT) * n0


def test_certification_without_a_certifying_checker_falls_back_to_fine_checks():
    from tamp.motion import JointSpace, SpaceInfo

    class Disc:
        def is_valid(self, q):
            return math.hypot(q[0], q[1]) > 1.0

    si = SpaceInfo(JointSpace.torus(2), Disc())
    assert not si.certifies
    assert si.certify_path(np.array([[-2.0, 0.0], [-2.0, 2.0]])) == -1
    assert si.certify_path(np.array([[-1.5, 0.0], [1.5, 0.0]])) == 0  # straight through the disc


@pytest.mark.parametrize("scene", ["clutter-6-dense", "clutter-10"])
def test_batched_rows_agree_with_single_checks_in_clutter(scene):
    sc = SCENES[scene]()
    qs = np.random.default_rng(11).uniform(-math.pi, math.pi, (300, sc.links))
    single = np.array([sc.world.is_valid(q) for q in qs])
    assert sc.world._collider.invalid_rows(qs).tolist() == (~single).tolist()
    for lo in range(0, 300, 30):
        block = single[lo:lo + 30]
        assert sc.world.first_invalid(qs[lo:lo + 30]) == (int(np.argmin(block)) if not block.all() else -1)


def test_per_joint_certificates_are_free():
    """uncertified(qs, rows x joints): an unmasked row's box of per-joint half-widths is free (audit geometry)."""
    sc = SCENES["clutter-3"]()
    rng = np.random.default_rng(5)
    rows = rng.uniform(-math.pi, math.pi, (400, 3))
    spacing = rng.uniform(0.0, 0.3, (400, 3))
    mask = sc.world.uncertified(rows, spacing)
    assert (~mask).sum() > 20
    for q, sp in zip(rows[~mask], spacing[~mask]):
        probes = q + rng.uniform(-0.5, 0.5, (50, 3)) * sp
        probes[0] = q + 0.5 * sp  # a corner of the box
        assert not touching_rows(sc.world, probes).any()


def test_levers_bound_how_far_parts_move():
    sc = SCENES["clutter-6"]()
    col = sc.world._collider
    rng = np.random.default_rng(2)
    for _ in range(50):
        q = rng.uniform(-math.pi, math.pi, 6)
        dq = rng.uniform(-0.2, 0.2, 6)
        x0, y0, _, _ = col.part_poses(q[None])
        x1, y1, _, _ = col.part_poses((q + dq)[None])
        moved = np.hypot(x1 - x0, y1 - y0)[0]  # centers move no more than any point bound allows
        assert np.all(moved <= col.sweep(dq[None])[0] + 1e-12)


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**31), scene=st.sampled_from(["narrow", "clutter-3", "report", "clutter-6"]),
       scale=st.sampled_from([0.05, 0.3, 1.0]), past=st.booleans())
def test_a_certified_segment_is_free_everywhere_and_a_touching_one_is_refused(seed, scene, scale, past):
    """Coarse-to-fine certification (pieces of _CERT_SPLIT, exact checks only while the unproven set stops
    shrinking) against the independent audit at 0.001 rad, on random short and long segments from
    free configurations; a segment that runs into something is cut just before or just after its
    first contact (at 1/4000 of its length), so that it grazes or ends touching."""
    world = SCENES[scene]().world
    si = space_info(world)
    rng = np.random.default_rng(seed)
    for _ in range(20):
        a = rng.uniform(-math.pi, math.pi, world.arm.dof)
        if world.is_valid(a):
            break
    else:
        return
    b = a + rng.normal(0.0, scale, world.arm.dof)
    if not world.is_valid(b):  # end just short of the first contact, or just past it (a touching end)
        t = np.linspace(0.0, 1.0, 4001)[1:]
        hit = np.flatnonzero(touching_rows(world, a + t[:, None] * (b - a)))[0]
        b = a + t[hit if past else max(0, hit - 1)] * (b - a)
    certified = si.certify_motion(a, b)
    assert si.certify_path(np.array([a, b])) == (-1 if certified else 0)  # the same answer, path form
    if certified:
        assert not path_touches(world, np.array([a, b]), 0.001)
