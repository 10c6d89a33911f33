"""The compiled KD-tree (planners/_nearest.c) answers the numpy scan's nearest node, index for index."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tamp.motion import Budget, JointSpace, MotionQuery, make_planner, space_info
from tamp.motion.planners import neighbours
from tamp.motion.planners.neighbours import Neighbours, compiled_kdtree
from tamp.motion.planners.tree import Tree
from tamp.motion.scenes import REPORT_GOAL, REPORT_START, report_world

KDTree = compiled_kdtree()


def test_the_compiled_kd_tree_is_built():
    """pip install compiles it (setup.py); without it large trees are several times slower, silently."""
    assert KDTree is not None, ("tamp/motion/planners/_nearest.c is not built: `pip install -e .` compiles it "
                                "(it needs a C compiler and Python's headers)")


def _space(dim: int, kinds: list[bool], metric: str) -> JointSpace:
    low = np.where(kinds, -math.pi, -1.5)
    high = np.where(kinds, math.pi, 2.0)
    return JointSpace(low, high, np.array(kinds), metric)


def _scan(space: JointSpace, pts: np.ndarray, q: np.ndarray, dead: np.ndarray | None = None) -> int:
    """The numpy scan's answer over the rows of pts (ties: the lowest index)."""
    return Neighbours(space).scan_nearest(np.ascontiguousarray(pts.T), dead, q)[0]


def _exact(space: JointSpace) -> bool:
    """Where the scan's sums are plainly joint by joint (as the kernel's): up to two joints, or L1 on a torus
    of three. Elsewhere the scan sums through a matrix product, in BLAS's order."""
    return space.dim <= 2 or (space.dim == 3 and space.l1 and bool(space.continuous.all()))


@st.composite
def cases(draw):
    dim = draw(st.integers(1, 6))
    kinds = draw(st.lists(st.booleans(), min_size=dim, max_size=dim))
    metric = draw(st.sampled_from(["euclidean", "l1"]))
    n = draw(st.integers(1, 400))
    seed = draw(st.integers(0, 2**32 - 1))
    grid = draw(st.booleans())  # coordinates on a coarse grid: many exact ties
    return dim, kinds, metric, n, seed, grid


@settings(max_examples=60, deadline=None)
@given(cases())
def test_the_kernel_answers_the_scan(case):
    dim, kinds, metric, n, seed, grid = case
    space = _space(dim, kinds, metric)
    rng = np.random.default_rng(seed)
    if grid:
        pts = np.clip(rng.integers(-6, 7, (n, dim)) * (math.pi / 6), space.low, space.high)
        targets = np.clip(rng.integers(-6, 7, (50, dim)) * (math.pi / 6), space.low, space.high)
    else:
        pts, targets = space.samples(rng, n), space.samples(rng, 50)
    targets[0] = pts[n // 2]  # a node itself
    kd = KDTree(kinds, metric == "l1")
    kd.sync(pts.tolist(), n)
    keys = Neighbours(space).keys
    for q in targets:
        got, want = kd.nearest(q.tolist()), _scan(space, pts, q)
        if _exact(space):
            assert got == want
        else:  # the same distance to well inside rounding, and the lowest index of the ties the kernel sees
            k = keys(np.ascontiguousarray(pts[[got, want]].T), q)
            assert k[0] == pytest.approx(k[1], rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("metric", ["euclidean", "l1"])
def test_dead_nodes_are_never_answered(metric):
    space = JointSpace.torus(2, metric)
    rng = np.random.default_rng(4)
    pts = space.samples(rng, 500)
    kd = KDTree([True, True], metric == "l1")
    kd.sync(pts.tolist(), 500)
    dead = np.zeros(500, dtype=bool)
    dead[rng.choice(500, 350, replace=False)] = True
    for j in np.flatnonzero(dead).tolist():
        kd.kill(j)
    for q in space.samples(rng, 200):
        got = kd.nearest(q.tolist())
        assert not dead[got] and got == _scan(space, pts, q, dead)
    for j in np.flatnonzero(~dead).tolist():
        kd.kill(j)
    assert kd.nearest([0.0, 0.0]) == -1  # every node dead


def test_a_tree_grown_in_order_is_rebuilt_balanced_and_still_exact():
    """Nodes inserted sorted along a joint (a tree growing down a corridor) would make a path as long as the
    tree; the kernel rebuilds itself balanced, so its search stays shallow, and its answers do not change."""
    space = JointSpace.torus(2, "l1")
    rng = np.random.default_rng(8)
    pts = space.samples(rng, 6000)
    pts = pts[np.argsort(pts[:, 0], kind="stable")]
    kd = KDTree([True, True], True)
    rows = pts.tolist()
    for i in range(1, len(rows) + 1, 7):
        kd.sync(rows, i)
    kd.sync(rows, len(rows))
    assert kd.rebuilds >= 1 and kd.depth <= 3 * math.ceil(math.log2(len(rows) + 1)) + 8
    for q in space.samples(rng, 300):
        assert kd.nearest(q.tolist()) == _scan(space, pts, q)


def test_it_wraps_and_takes_the_lowest_of_equal_nodes():
    kd = KDTree([True, True], False)
    kd.sync([[0.0, 0.0], [3.1, 0.0], [3.1, 0.0], [-3.0, 1.0]], 4)
    assert kd.nearest([-3.1, 0.0]) == 1  # 0.08 away the short way round; node 2 is the same point
    assert len(kd) == 4 and KDTree([True], True).nearest([0.0]) == -1


@pytest.mark.parametrize("bad, error", [([0.0], ValueError), ([0.0, math.nan], ValueError),
                                        ([0.0, "x"], TypeError), (3.0, TypeError)])
def test_a_bad_point_is_an_error_not_an_answer(bad, error):
    kd = KDTree([True, False], True)
    kd.sync([[0.0, 0.0]], 1)
    with pytest.raises(error):
        kd.nearest(bad)
    with pytest.raises(error):
        KDTree([True, False], True).sync([bad], 1)


def test_a_kd_tree_is_made_once():
    kd = KDTree([True], True)
    with pytest.raises(TypeError):
        kd.__init__([True, True], True)


@pytest.mark.parametrize("metric", ["euclidean", "l1"])
@pytest.mark.parametrize("kinds", [[True, True], [True, True, True], [True, False, False], [True] * 6])
def test_a_tree_answers_alike_with_and_without_the_kernel(kinds, metric):
    """Tree's nearest, nearest_of and nearest_ahead through growth and a dead subtree: the same index from
    the kernel as from numpy's scan, KD-tree and windows."""
    space = _space(len(kinds), kinds, metric)
    rng = np.random.default_rng(2)
    fast, slow = Tree(space, blocks=True), Tree(space, blocks=True, compiled=False, kd_from=300)
    assert fast.compiled and not slow.compiled
    for tree in (fast, slow):
        tree.add(space.sample(np.random.default_rng(0)))
    for round_no in range(30):
        block = space.samples(rng, 32)
        for k in range(len(block)):
            how = (round_no + k) % 3
            ask = ((lambda t: t.nearest(block[k])) if how == 0 else (lambda t: t.nearest_of(block, k))
                   if how == 1 else (lambda t: t.nearest_ahead(block, k, 1)))
            a, b = ask(fast), ask(slow)
            if _exact(space):
                assert a == b
            else:
                assert space.distance(block[k], fast.q[a]) == pytest.approx(
                    space.distance(block[k], slow.q[b]), rel=1e-12, abs=1e-15)
            new = space.wrap(fast.q[a] + 0.05 * (block[k] - fast.q[a]))
            fast.add(new, a), slow.add(new, a)  # the same node in both (a == b where exact)
        if round_no == 12:
            fast.kill_subtree(40), slow.kill_subtree(40)
            assert all(not fast.is_dead(fast.nearest(q)) for q in space.samples(rng, 20))


@pytest.mark.parametrize("name", ["rrt", "goal-bias-rrt", "rrt-connect", "rrt-star"])
def test_a_planner_plans_the_same_without_the_kernel(name, monkeypatch):
    """Same seed, same path, with the compiled kernel or with TAMP_PURE_PYTHON=1 (numpy's neighbours)."""
    world = report_world()

    def plan():
        q = MotionQuery(space_info(world), REPORT_START, REPORT_GOAL)
        return make_planner(name).plan(q, Budget(max_iterations=1500), np.random.default_rng(7))

    fast = plan()
    monkeypatch.setenv(neighbours.PURE_ENV, "1")
    assert compiled_kdtree() is None
    slow = plan()
    assert fast.status == slow.status and fast.nodes == slow.nodes
    assert np.array_equal(fast.path, slow.path)
