"""One conformance suite over every registered planner, plus the interface's promises."""

import math

import numpy as np
import pytest

from tamp.errors import InputError
from tamp.motion import (
    PLANNERS, ArmSpec, Box, Budget, JointSpace, MotionQuery, SpaceInfo, Status, World, build_world, make_planner,
    motion_query, space_info,
)
from tamp.motion.planners.base import FINE_FACTOR
from tamp.motion.scenes import REPORT_GOAL, REPORT_START, report_world

ALL = sorted(PLANNERS)
FAST = {"rrt-star": {"max_iterations": 1000}}  # keep the anytime planner's test runs short


def planner(name, **kw):
    return make_planner(name, **{**FAST.get(name, {}), **kw})


def report_query(world=None):
    world = world or report_world()
    return world, MotionQuery(space_info(world), REPORT_START, REPORT_GOAL)


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_paths_start_end_and_stay_free_at_quarter_resolution(name, seed, fine_path_ok):
    world, query = report_query()
    res = planner(name).plan(query, Budget(max_iterations=20_000), np.random.default_rng(seed))
    assert res and res.status is Status.SOLVED
    path = res.path
    np.testing.assert_array_equal(path[0], REPORT_START)
    assert any(np.array_equal(path[-1], g) for g in query.goals)
    assert fine_path_ok(world, path, query.si.resolution / FINE_FACTOR)
    # shortcutting never lengthens, and lengths use the space's metric
    assert res.length <= res.length_raw + 1e-9
    assert res.length == pytest.approx(query.si.space.path_length(path))
    assert res.nodes > 0 and res.checks > 0 and res.iterations > 0 and res.seconds > 0


@pytest.mark.parametrize("name", ALL)
def test_goal_set_reaches_one_of_the_ik_solutions(name, fine_path_ok):
    world = report_world()
    world.detach()
    world.place("goat", Box.square(0.5, (2.0, 0.0)))  # where the end effector is at the start
    query = motion_query(world, REPORT_START, (-1.4, 0.0), holding="goat")
    assert world.held[0] == "goat" and len(query.goals) == 2  # elbow up and elbow down
    assert all(world.is_valid(g) for g in query.goals)
    res = planner(name).plan(query, Budget(max_iterations=20_000), np.random.default_rng(5))
    assert res
    assert res.goal_index in (0, 1) and np.array_equal(res.path[-1], query.goals[res.goal_index])
    assert fine_path_ok(world, res.path, query.si.resolution / FINE_FACTOR)


@pytest.mark.parametrize("name", ALL)
def test_same_seed_same_path_bit_for_bit(name):
    runs = []
    for _ in range(2):
        _, query = report_query()
        runs.append(planner(name).plan(query, Budget(max_iterations=20_000), np.random.default_rng(11)))
    a, b = runs
    assert a and b
    assert np.array_equal(a.path, b.path) and a.path.tobytes() == b.path.tobytes()
    assert (a.nodes, a.checks, a.iterations) == (b.nodes, b.checks, b.iterations)


def walled_in_world() -> World:
    """Posts beside the base stop link 0 at +-pi/2: the goal (pi, 0) is free but unreachable."""
    world = report_world()
    world.add_obstacle("post-up", Box((0.0, 0.6), (0.1, 0.3)))
    world.add_obstacle("post-down", Box((0.0, -0.6), (0.1, 0.3)))
    return world


@pytest.mark.parametrize("name", ALL)
def test_walled_in_goal_fails_within_its_iteration_budget(name):
    world = walled_in_world()
    query = MotionQuery(space_info(world), REPORT_START, REPORT_GOAL)
    budget = Budget(max_iterations=300)
    res = make_planner(name).plan(query, budget, np.random.default_rng(0))
    assert not res
    assert res.status is Status.ITERATION_BUDGET
    assert res.iterations == 300 and budget.remaining().max_iterations == 0
    assert len(res.path) == 0 and "iteration budget" in res.reason


@pytest.mark.parametrize("name", ALL)
def test_walled_in_goal_fails_within_its_time_budget(name):
    world = walled_in_world()
    query = MotionQuery(space_info(world), REPORT_START, REPORT_GOAL)
    params = {"max_iterations": 10_000_000} if name == "rrt-star" else {}  # not its own cap first
    res = make_planner(name, **params).plan(query, Budget(max_seconds=0.05), np.random.default_rng(0))
    assert res.status is Status.TIME_BUDGET
    assert res.seconds < 0.5


@pytest.mark.parametrize("name", ALL)
def test_start_in_collision_is_invalid_start(name):
    world, _ = report_query()
    query = MotionQuery(space_info(world), np.array([math.pi / 2, 0.0]), REPORT_GOAL)
    res = make_planner(name).plan(query, Budget(max_iterations=100), np.random.default_rng(0))
    assert res.status is Status.INVALID_START and not res
    assert "obstacle 'top'" in res.reason


@pytest.mark.parametrize("name", ALL)
def test_goal_in_collision_is_invalid_goal(name):
    world, _ = report_query()
    query = MotionQuery(space_info(world), REPORT_START, np.array([[-math.pi / 2, 0.0], [math.pi / 2, 0.1]]))
    res = make_planner(name).plan(query, Budget(max_iterations=100), np.random.default_rng(0))
    assert res.status is Status.INVALID_GOAL and not res
    assert "obstacle 'bottom'" in res.reason and "obstacle 'top'" in res.reason


@pytest.mark.parametrize("name", ALL)
def test_continuous_joint_takes_the_short_way(name):
    world = World(ArmSpec((1.0,), (0.1,)))
    query = MotionQuery(space_info(world), np.array([3.1]), np.array([-3.1]))
    res = planner(name).plan(query, Budget(max_iterations=2000), np.random.default_rng(0))
    assert res
    assert res.length == pytest.approx(2 * math.pi - 6.2, abs=1e-9)  # 0.0832 rad, not 6.2


@pytest.mark.parametrize("name", ALL)
def test_bounded_joint_never_leaves_its_limits(name):
    arm = ArmSpec((1.0, 0.5), (0.1, 0.1), limits=((-3.12, 3.12), None))
    world = World(arm)
    si = space_info(world)
    query = MotionQuery(si, np.array([3.1, 0.0]), np.array([-3.1, 0.0]))
    res = planner(name).plan(query, Budget(max_iterations=20_000), np.random.default_rng(0))
    assert res
    assert res.length >= 6.2 - 1e-9  # the long way round: the short one leaves the limits
    n = 0
    for a, b in zip(res.path[:-1], res.path[1:]):
        for t in np.linspace(0, 1, 200):
            assert si.space.contains(si.space.interpolate(a, b, t))
            n += 1
    assert n > 0


def test_rrt_star_reports_first_and_final_cost():
    _, query = report_query()
    res = make_planner("rrt-star", max_iterations=800).plan(query, Budget(max_iterations=10_000),
                                                          np.random.default_rng(3))
    assert res and res.iterations == 800  # anytime: it used its whole budget
    assert res.first_cost is not None and res.final_cost <= res.first_cost + 1e-9
    assert res.first_seconds <= res.seconds


def test_budget_is_shared_and_handed_on():
    budget = Budget(max_iterations=50, max_seconds=100.0)
    world = walled_in_world()
    query = MotionQuery(space_info(world), REPORT_START, REPORT_GOAL)
    make_planner("rrt-connect").plan(query, budget, np.random.default_rng(0))
    rest = budget.remaining()
    assert rest.max_iterations == 0 and 0 < rest.max_seconds < 100.0
    with pytest.raises(InputError):
        Budget()


def test_registry_declares_parameters_and_capabilities():
    assert {"rrt", "goal-bias-rrt", "rrt-connect", "rrt-star"} <= set(PLANNERS)
    assert PLANNERS["rrt-star"].CAPABILITIES.optimal and PLANNERS["rrt-star"].CAPABILITIES.anytime
    assert PLANNERS["rrt-connect"].CAPABILITIES.bidirectional
    params = {p.name: p for p in PLANNERS["goal-bias-rrt"].declared_params()}
    assert params["goal_bias"].default == 0.05 and params["range"].default == 0.0
    assert make_planner("goal-bias-rrt").params["goal_bias"] == 0.05
    with pytest.raises(InputError, match="no parameter"):
        make_planner("rrt", gaol_bias=0.1)
    with pytest.raises(InputError, match="at most 1"):
        make_planner("rrt", goal_bias=2.0)
    with pytest.raises(InputError, match="rrt-connect"):
        make_planner("rrt-konnect")


def test_toy_checker_without_batch_interface():
    """Planners only need is_valid: a disc obstacle in a plain 2-D torus."""

    class Disc:
        def is_valid(self, q):
            return math.hypot(q[0], q[1]) > 1.0

    si = SpaceInfo(JointSpace.torus(2), Disc())
    query = MotionQuery(si, np.array([-2.0, 0.0]), np.array([2.0, 0.0]))
    for name in ALL:
        res = planner(name).plan(query, Budget(max_iterations=5000), np.random.default_rng(1))
        assert res
        pts = np.concatenate([si.space.interpolate(a, b, np.linspace(0, 1, 100))
                              for a, b in zip(res.path[:-1], res.path[1:])])
        assert np.all(np.hypot(pts[:, 0], pts[:, 1]) > 1.0)


@pytest.mark.parametrize("name", ALL)
def test_three_link_arm_with_self_collision_and_ik_goals(name, fine_path_ok):
    arm = ArmSpec((0.8, 0.7, 0.5), (0.1, 0.1, 0.1), base=(0.0, 0.0, 0.3))
    world = World(arm, {"wall": Box((0.0, 1.3), (0.5, 0.8), 0.2), "post": Box((-1.3, -0.6), (0.3, 0.3))})
    world.attach("tool", (0.3, 0.2), grasp=(0.1, 0.0, 0.0))
    query = motion_query(world, np.array([0.0, 0.3, -0.3]), (-1.2, 0.6))
    assert len(query.goals) >= 2
    res = planner(name).plan(query, Budget(max_iterations=20_000), np.random.default_rng(2))
    assert res
    assert any(np.array_equal(res.path[-1], g) for g in query.goals)
    assert fine_path_ok(world, res.path, query.si.resolution / FINE_FACTOR)


def test_build_world_and_query_helpers():
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = build_world(arm, {"wall": Box((0.0, 1.7), (1.2, 1.2))}, {"goat": Box.square(0.5, (2.0, 0.0))})
    assert set(world.obstacles) == {"wall"} and set(world.resting) == {"goat"}
    query = motion_query(world, np.zeros(2), (0.0, -1.5), holding="goat")
    assert world.held[0] == "goat" and len(query.goals) == 2
    again = motion_query(world, np.zeros(2), (0.0, -1.5), holding="goat")  # already held: no second pick
    assert world.held[0] == "goat" and np.array_equal(again.goals, query.goals)
    with pytest.raises(InputError):
        motion_query(world, np.zeros(2), (5.0, 0.0))  # UnreachablePose is an InputError


def test_unreachable_query_leaves_the_world_unchanged():
    world = build_world(ArmSpec((1.0, 1.0)), {}, {"goat": Box.square(0.5, (2.0, 0.0))})
    with pytest.raises(InputError):
        motion_query(world, np.zeros(2), (5.0, 0.0), holding="goat")
    assert world.held is None and "goat" in world.resting


@pytest.mark.parametrize("name", ALL)
def test_pick_carry_release_and_go_fetch_the_next(name, fine_path_ok):
    """The report's cycle: carry one block across, release it, go back for another."""
    rng = np.random.default_rng(3)
    world = report_world()  # holds the goat at (2, 0)
    world.detach()
    world.place("goat", Box.square(0.5, (2.0, 0.0)))
    world.place("wolf", Box.square(0.5, (-1.2, -1.2)))
    world.allow_contact("goat")
    carry = motion_query(world, REPORT_START, (-2.0, 0.0), holding="goat")
    res = planner(name).plan(carry, Budget(max_iterations=20000), rng)
    assert res, res.reason
    assert fine_path_ok(world, res.path, carry.si.resolution / FINE_FACTOR)
    world.release(res.path[-1])
    assert "goat" in world.resting and world.allowed == {"goat"}
    fetch = motion_query(world, res.path[-1], (-1.2, -1.2), approach="wolf")
    back = planner(name).plan(fetch, Budget(max_iterations=20000), rng)
    assert back, back.reason
    assert fine_path_ok(world, back.path, fetch.si.resolution / FINE_FACTOR)


@pytest.mark.parametrize("name", ALL)
def test_different_seeds_give_different_paths(name):
    _world, query = report_query()
    paths = [planner(name, shortcut=False).plan(query, Budget(max_iterations=20000), np.random.default_rng(s)).path
             for s in (0, 1)]
    assert not np.array_equal(paths[0], paths[1])


@pytest.mark.parametrize("name", ALL)
def test_start_in_the_goal_set_is_solved_at_once(name):
    _world, query = report_query()
    q = MotionQuery(query.si, REPORT_START, np.array([REPORT_GOAL, REPORT_START]))
    res = planner(name).plan(q, Budget(max_iterations=0), np.random.default_rng(0))
    assert res and res.goal_index == 1 and res.length == 0.0
    np.testing.assert_array_equal(res.path, REPORT_START[None, :])


def test_misused_parameters_are_input_errors():
    with pytest.raises(InputError, match="true or false"):
        make_planner("rrt", shortcut="no")
    with pytest.raises(InputError, match="whole number"):
        Budget(max_iterations=2.5)
    with pytest.raises(InputError):
        ArmSpec((float("nan"), 1.0))
    with pytest.raises(InputError, match="q must be 2 finite numbers"):
        report_world().is_valid(np.zeros(3))


def test_rrt_star_says_when_its_own_cap_stopped_it():
    query = MotionQuery(space_info(walled_in_world()), REPORT_START, REPORT_GOAL)
    budget = Budget(max_iterations=10_000)
    res = make_planner("rrt-star", max_iterations=50).plan(query, budget, np.random.default_rng(0))
    assert res.status is Status.ITERATION_BUDGET and res.iterations == 50
    assert "own max_iterations (50)" in res.reason


@pytest.mark.parametrize("metric", ["l1", "euclidean"])
def test_near_goal_prefilter_never_drops_a_node_within_reach(metric):
    """RRT's per-joint float test only skips nodes whose exact distance to every goal exceeds the step."""
    from tamp.motion.planners.rrt import NearGoal
    space = JointSpace(np.array([-3.0, -math.pi, -1.0]), np.array([3.0, math.pi, 2.0]), np.array([False, True, False]),
                       metric)
    si = SpaceInfo(space, type("Free", (), {"is_valid": lambda self, q: True})())
    rng = np.random.default_rng(11)
    goals = space.samples(rng, 3)
    kept = dropped = 0
    for step in (0.3, 1.0, 2.5):
        test = NearGoal(si, goals.tolist(), step)
        for q in space.samples(rng, 2000):
            within = bool((space.distances(q, goals) <= step).any())
            if test(q.tolist()):
                kept += 1
            else:
                assert not within
                dropped += 1
    assert kept and dropped  # both answers occur


@pytest.mark.parametrize("metric", ["l1", "euclidean"])
def test_near_goal_prefilter_drops_a_node_within_the_box_but_beyond_the_step(metric):
    """Each joint within the step of the goal is not enough: the distance itself decides (with a margin of
    rounding), so most nodes near a goal across a wall skip the exact distances and the join attempt."""
    from tamp.motion.planners.rrt import NearGoal
    space = JointSpace(np.array([-math.pi, -math.pi]), np.array([math.pi, math.pi]), np.array([True, True]), metric)
    si = SpaceInfo(space, type("Free", (), {"is_valid": lambda self, q: True})())
    goal = [3.0, -3.0]  # near the wrap: the differences go the short way round
    test = NearGoal(si, [goal], 1.0)
    far = [goal[0] + 0.8, goal[1] - 0.8]  # each joint 0.8 away: L1 1.6, euclidean 1.13
    assert float(space.distances(np.array(far), np.array([goal]))[0]) > 1.0 and not test(far)
    edge = [goal[0] + 0.5, goal[1] - 0.5] if metric == "l1" else [goal[0] + 0.6, goal[1] - 0.8]  # at the step
    assert test(edge)
