import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tamp.errors import InputError
from tamp.motion import ArmSpec, JointSpace, SpaceInfo

angles = st.floats(-math.pi, math.pi, exclude_max=True)


def test_continuous_difference_goes_the_short_way():
    sp = JointSpace.torus(1)
    assert sp.distance(np.array([3.1]), np.array([-3.1])) == pytest.approx(2 * math.pi - 6.2)
    mid = sp.interpolate(np.array([3.1]), np.array([-3.1]), 0.5)
    assert abs(abs(mid[0]) - math.pi) < 1e-9


def test_two_link_torus_has_four_ways_and_takes_the_shortest():
    sp = JointSpace.torus(2)
    a, b = np.array([3.0, -3.0]), np.array([-3.0, 3.0])
    assert sp.distance(a, b) == pytest.approx(math.hypot(2 * math.pi - 6.0, 2 * math.pi - 6.0))


@settings(max_examples=100, deadline=None)
@given(st.lists(angles, min_size=3, max_size=3), st.lists(angles, min_size=3, max_size=3), st.floats(0, 1))
def test_metric_properties(a, b, t):
    sp = JointSpace.torus(3)
    a, b = np.array(a), np.array(b)
    d = sp.distance(a, b)
    assert d == pytest.approx(sp.distance(b, a), abs=1e-9)
    assert d <= sp.max_extent + 1e-9
    m = sp.interpolate(a, b, t)
    assert sp.distance(a, m) + sp.distance(m, b) == pytest.approx(d, abs=1e-7)


def test_bounded_joint_interpolates_inside_limits():
    sp = JointSpace.for_arm(ArmSpec((1.0,), limits=((-3.1, 3.1),)))
    a, b = np.array([3.0]), np.array([-3.0])
    assert sp.distance(a, b) == pytest.approx(6.0)  # no wrap on a bounded joint
    pts = sp.interpolate(a, b, np.linspace(0, 1, 50))
    assert np.all(np.abs(pts) <= 3.0 + 1e-12)
    assert not sp.contains(np.array([3.2]))


def test_sampling_is_reproducible_and_in_bounds():
    sp = JointSpace(np.array([-1.0, -math.pi]), np.array([2.0, math.pi]), np.array([False, True]))
    xs = np.array([sp.sample(np.random.default_rng(1)) for _ in range(3)])
    assert np.array_equal(xs[0], xs[1])
    rng = np.random.default_rng(2)
    s = np.array([sp.sample(rng) for _ in range(500)])
    assert s[:, 0].min() >= -1.0 and s[:, 0].max() <= 2.0


def test_motion_validator_resolution_and_counting():
    seen = []

    class Recorder:
        def is_valid(self, q):
            seen.append(np.array(q))
            return True

    si = SpaceInfo(JointSpace.torus(2), Recorder(), resolution=0.02)
    assert si.check_motion(np.array([3.1, 0.0]), np.array([-3.1, 0.05]))
    pts = np.array(seen)
    assert si.checks == len(pts)
    # every checked configuration lies on the short way and consecutive ones are within 0.02
    order = np.argsort((pts[:, 1]))
    steps = np.abs(np.diff(pts[order], axis=0))
    steps = np.minimum(steps, 2 * math.pi - steps)
    assert np.max(steps) <= 0.02 + 1e-12
    assert np.all((np.abs(pts[:, 0]) >= 3.1 - 1e-12))


def test_invalid_resolution_is_an_input_error():
    with pytest.raises(InputError):
        SpaceInfo(JointSpace.torus(1), None, resolution=0.0)


def test_batched_path_check_finds_the_same_first_bad_segment():
    from tamp.motion import space_info
    from tamp.motion.scenes import report_world

    world = report_world()
    si = space_info(world)
    rng = np.random.default_rng(0)
    for _ in range(30):
        pts = [np.zeros(2)]
        while len(pts) < 6:
            q = si.space.steer(pts[-1], rng.uniform(-math.pi, math.pi, 2), 0.6)[0]
            if world.is_valid(q):
                pts.append(q)
        path = np.array(pts)
        one_by_one = next((i for i in range(len(path) - 1) if not si.check_motion(path[i], path[i + 1], 0.005)), -1)
        assert si.check_path(path, 0.005) == one_by_one


def test_block_sampling_gives_the_per_call_samples_in_order():
    """Blocks from the generator are the same configurations as one ``sample`` per iteration, only cheaper."""
    from tamp.motion.planners.sampling import BlockSampler
    space = JointSpace(np.array([-1.0, -math.pi, 0.5]), np.array([2.0, math.pi, 0.75]), np.array([False, True, False]))
    rng = np.random.default_rng(7)
    one_by_one = [space.sample(rng) for _ in range(300)]
    sampler = BlockSampler(space, np.random.default_rng(7), block=64)
    for want in one_by_one:  # across several block refills
        row, arr = sampler.next()
        assert row == want.tolist() and np.array_equal(arr, want) and all(type(v) is float for v in row)
    again = BlockSampler(space, np.random.default_rng(7), block=64)
    assert [again.next()[0] for _ in range(300)] == [w.tolist() for w in one_by_one]


def test_extend_from_lists_agrees_with_the_array_path():
    """The planners' list path (periodic checker, plain floats) steps and decides as the generic numpy path."""
    from tamp.motion.scenes import SCENES
    world = SCENES["clutter-3"]().world

    class Plain:  # the same checks, without ``periodic``: SpaceInfo takes its numpy path
        def is_valid(self, q):
            return world.is_valid(q)

        def first_invalid(self, qs):
            return world.first_invalid(qs)

    space = JointSpace.for_arm(world.arm, "l1")
    fast, plain = SpaceInfo(space, world), SpaceInfo(space, Plain())
    rng = np.random.default_rng(3)
    outcomes = set()
    for _ in range(400):
        a, target = space.sample(rng), space.sample(rng)
        step = float(rng.uniform(0.05, 3.0))
        b, reached, ok = fast.extend_list(a.tolist(), target.tolist(), step)
        b2, reached2, ok2 = plain.extend(a, target, step)
        assert type(b) is list and all(type(v) is float for v in b)
        assert np.allclose(space.difference(b2, np.array(b)), 0.0, atol=1e-12)
        assert (reached, ok) == (reached2, ok2)
        outcomes.add((reached, ok))
        b3, reached3, ok3 = plain.extend_list(a.tolist(), target.tolist(), step)  # the fallback, lists in and out
        assert type(b3) is list and (reached3, ok3) == (reached, ok)
    assert outcomes == {(True, True), (True, False), (False, True), (False, False)}  # every branch was taken


def test_check_motion_from_lists_agrees_with_check_motion():
    """``check_motion_list`` (the single-tree planners' joins, RRT*'s parents and rewires) decides as ``check_motion``."""
    from tamp.motion.scenes import SCENES
    for name in ("narrow", "clutter-3", "clutter-6"):
        world = SCENES[name]().world
        space = JointSpace.for_arm(world.arm, "l1")
        si = SpaceInfo(space, world)
        rng = np.random.default_rng(5)
        answers = []
        for _ in range(300):
            a = space.sample(rng)
            b = space.steer(a, space.sample(rng), float(rng.uniform(0.01, 2.0)))[0]
            ok = si.check_motion_list(a.tolist(), b.tolist())
            assert ok == si.check_motion(a, b)
            answers.append(ok)
        assert any(answers) and not all(answers)  # both outcomes were exercised
        a, b = space.sample(rng), space.sample(rng)
        while not (si.check_motion_list(a.tolist(), b.tolist())):  # a valid motion: a known-valid end skips one check
            a, b = space.sample(rng), space.steer(a, space.sample(rng), 0.5)[0]
        before = si.checks
        assert si.check_motion_list(a.tolist(), b.tolist())
        full, before = si.checks - before, si.checks
        assert si.check_motion_list(a.tolist(), b.tolist(), end_valid=True) and si.checks - before == full - 1
    plain = SpaceInfo(JointSpace.torus(2), type("Plain", (), {"is_valid": lambda self, q: bool(q[0] < 1.0)})())
    assert plain.check_motion_list([0.0, 0.0], [0.5, 0.0]) and not plain.check_motion_list([0.0, 0.0], [1.5, 0.0])


def test_closing_a_block_sampler_steps_the_generator_back_over_the_unused_rows():
    """After close() the generator is where one ``sample`` per draw leaves it; after a foreign draw it keeps its lead."""
    from tamp.motion.planners.sampling import BlockSampler
    space = JointSpace.torus(3)
    for k in (0, 1, 63, 64, 65, 200):
        rng, ref = np.random.default_rng(9), np.random.default_rng(9)
        with BlockSampler(space, rng, block=64) as sampler:
            for _ in range(k):
                sampler.next()
        for _ in range(k):
            space.sample(ref)
        assert rng.bit_generator.state == ref.bit_generator.state and rng.random() == ref.random()
    rng = np.random.default_rng(9)
    with BlockSampler(space, rng, block=64) as sampler:
        sampler.next()
        rng.random()  # someone else draws: stepping back would undo their draw, so it is not done
    again = np.random.default_rng(9)
    with BlockSampler(space, again, block=64) as sampler:
        sampler.next()
        again.random()
    assert rng.bit_generator.state == again.bit_generator.state  # still the same for the same seed


@pytest.mark.parametrize("name", ["rrt", "rrt-connect"])
def test_blocks_change_nothing_a_planner_returns(name, monkeypatch):
    """Sampling in blocks of 128 gives the same trees, paths (shortcut included) and generator state afterwards
    as one draw per sample (a block of 1)."""
    from tamp.motion import make_planner, MotionQuery, Budget
    from tamp.motion.planners import rrt, rrt_connect, sampling
    from tamp.motion.scenes import SCENES
    scene = SCENES["clutter-3"]()
    space = JointSpace.for_arm(scene.world.arm, "l1")

    def plan(seed: int):
        rng = np.random.default_rng(seed)
        res = make_planner(name).plan(MotionQuery(SpaceInfo(space, scene.world), scene.start, scene.goal),
                                      Budget(max_iterations=3000), rng)
        return res, rng.random()

    blocks = [plan(seed) for seed in range(3)]
    one = lambda space, rng, **kw: sampling.BlockSampler(space, rng, block=1, **kw)  # noqa: E731
    monkeypatch.setattr(rrt, "BlockSampler", one)
    monkeypatch.setattr(rrt_connect, "BlockSampler", one)
    singles = [plan(seed) for seed in range(3)]
    for (a, after_a), (b, after_b) in zip(blocks, singles):
        assert a.status == b.status and a.nodes == b.nodes and a.checks == b.checks and after_a == after_b
        assert np.array_equal(a.path, b.path) and np.array_equal(a.raw_path, b.raw_path)
    assert any(r for r, _ in blocks)


@pytest.mark.parametrize("goals_n", [1, 3])
@pytest.mark.parametrize("bias", [0.05, 0.5, 1.0])
def test_goal_biased_blocks_give_the_per_iteration_targets_and_generator(goals_n, bias):
    """Goal-biased targets in blocks are ``biased_sample``'s, one per iteration, in order, and closing the
    sampler leaves the generator (its buffered 32-bit half too) where those draws leave it."""
    from tamp.motion.planners.base import biased_sample
    from tamp.motion.planners.sampling import BlockSampler
    space = JointSpace(np.array([-1.0, -math.pi, 0.5]), np.array([2.0, math.pi, 0.75]), np.array([False, True, False]))
    si = SpaceInfo(space, type("Free", (), {"is_valid": lambda self, q: True})())
    goals = space.samples(np.random.default_rng(1), goals_n)
    for k in (0, 1, 5, 63, 64, 65, 300):
        rng, ref = np.random.default_rng(9), np.random.default_rng(9)
        rng.integers(5), ref.integers(5)  # leaves a buffered 32-bit half in both
        with BlockSampler(space, rng, block=64, goals=goals, bias=bias) as sampler:
            got = []
            for _ in range(k):
                row, arr = sampler.next()
                got.append((row, arr))
                if sampler.k >= 0:
                    assert np.array_equal(sampler.block[sampler.k], arr)
        want = [biased_sample(si, goals, bias, ref) for _ in range(k)]
        for (row, arr), w in zip(got, want):
            assert row == w.tolist() and np.array_equal(arr, w) and all(type(v) is float for v in row)
        assert rng.bit_generator.state == ref.bit_generator.state
        assert rng.integers(1000) == ref.integers(1000) and rng.random() == ref.random()


@pytest.mark.parametrize("metric", ["l1", "euclidean"])
def test_two_joint_extend_is_the_general_one_bit_for_bit(metric):
    """The unrolled 2-joint ``extend_list`` gives the general float path's floats, answers and counts exactly."""
    from tamp.motion.scenes import SCENES
    world = SCENES["narrow"]().world
    space = JointSpace.for_arm(world.arm, metric)
    unrolled, general = SpaceInfo(space, world), SpaceInfo(space, world)
    assert unrolled._extend_list == unrolled._extend_floats2  # the 2-joint path is the one planners get
    rng = np.random.default_rng(11)
    outcomes = set()
    for _ in range(2000):
        a, target = space.sample(rng).tolist(), space.sample(rng).tolist()
        if rng.uniform() < 0.1:
            target = [a[0] + float(rng.uniform(-0.01, 0.01)), a[1]]  # short: reached at once
        step = float(rng.choice([rng.uniform(0.01, 2.0), math.inf]))
        known = bool(rng.uniform() < 0.5)
        got = unrolled.extend_list(a, target, step, known)
        want = general._extend_floats(a, target, step, known)
        assert got == want and unrolled.checks == general.checks
        outcomes.add(got[1:])
    assert outcomes == {(True, True), (True, False), (False, True), (False, False)}
