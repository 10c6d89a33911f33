"""The compiled KD-tree (planners/_nearest.c) answers the numpy scan's nearest node, index for index."""

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tamp.motion import Budget, JointSpace, MotionQuery, make_planner, space_info
from tamp.motion.planners import neighbours
from tamp.motion.planners.neighbours import Neighbours, backend, compiled_kdtree
from tamp.motion.planners.tree import Tree
from tamp.motion.scenes import REPORT_GOAL, REPORT_START, SCENES, report_world

KDTree = compiled_kdtree()
NOT_BUILT = (f"these tests need the compiled KD-tree; trees use the {backend()}"
             + (f" (unset {neighbours.PURE_ENV} to test it)" if neighbours.pure_python() else ""))


@pytest.fixture(scope="module", autouse=True)
def kernel():
    """Every test here fails with the reason when the kernel is not in use (not built, or TAMP_PURE_PYTHON)."""
    assert KDTree is not None, NOT_BUILT


def test_the_compiled_kd_tree_is_built():
    """pip install compiles it (setup.py); without it large trees are several times slower, silently."""
    assert KDTree is not None, NOT_BUILT
    assert backend().startswith("compiled KD-tree")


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
    fast, slow = Tree(space, blocks=True, compiled=True), Tree(space, blocks=True, compiled=False, kd_from=300)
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


def test_trees_use_the_kernel_up_to_four_joints():
    """Where it pays (benchmarks/nn.py): from 5 joints on a KD-tree prunes little, and numpy's scan won."""
    assert neighbours.COMPILED_MAX_DIM == 4
    for dim in range(1, 8):
        space = JointSpace.torus(dim)
        assert Tree(space).compiled is (dim <= 4)
        assert Tree(space, compiled=True).compiled and not Tree(space, compiled=False).compiled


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


def _run(code: str) -> subprocess.CompletedProcess:
    """In a child: the bugs these pin were a hang that Ctrl-C could not stop, and segfaults."""
    return subprocess.run([sys.executable, "-c", "from tamp.motion.planners._nearest import KDTree\n" + code],
                          capture_output=True, text=True, timeout=60)


def test_a_huge_angle_is_answered_at_once():
    """Review 62, finding 1: a joint of 1e17 rad looped in the bound's reduction, for ever (1e10: 20 s)."""
    proc = _run("k = KDTree([True], False); k.sync([[0.0], [1.0]], 2)\n"
                "print(k.nearest([1e17]), k.nearest([-1e300]), k.nearest([1e10]))")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == [str(i) for i in _wrapped_nearest([[0.0], [1.0]], [[1e17], [-1e300], [1e10]])]


def _wrapped_nearest(pts: list[list[float]], queries: list[list[float]]) -> list[int]:
    """A brute force of its own on one continuous joint: the angle difference taken modulo 2 pi."""
    def dist(a, b):
        d = math.fmod(abs(a - b), 2 * math.pi)
        return min(d, 2 * math.pi - d)
    return [min(range(len(pts)), key=lambda i: (dist(pts[i][0], q[0]), i)) for q in queries]


@pytest.mark.parametrize("call", ["nearest([0.0])", "sync([[0.0]], 1)", "kill(0)", "depth"])
def test_a_kd_tree_never_initialised_refuses_every_call(call):
    """Review 62, finding 2: nearest() before __init__ was a segfault, sync() a SIGFPE."""
    proc = _run(f"k = KDTree.__new__(KDTree)\ntry:\n    print(k.{call})\nexcept TypeError as e:\n    print(e)")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() in ("KDTree.__init__ was not called", "0")


def test_unwrapped_queries_beside_bounded_joints_get_the_nearest():
    """Review 62, finding 3: in a mixed space a query of 12.6 rad (4 pi + 0.03) had a cell pruned that
    held the nearest node: 2 instead of 3."""
    kd = KDTree([True, False], False)
    pts = [[3.1, 0.8], [-2.2, 0.2], [1.2, -0.7], [-1.2, 0.4]]
    kd.sync(pts, 4)
    space = JointSpace(np.array([-math.pi, -1.0]), np.array([math.pi, 1.0]), np.array([True, False]))
    rng = np.random.default_rng(0)
    for q in [[12.6, 0.0], [12.6 - 4 * math.pi, 0.0]] + rng.uniform(-40, 40, (300, 2)).tolist():
        want = _scan(space, np.array(pts), space.wrap(np.array(q)))
        assert kd.nearest(q) == want


def test_a_row_that_changes_the_rows_while_read_does_no_harm():
    """Review 62, finding 4: a __float__ that shortened the list being read, or synced the same tree again,
    crashed the interpreter."""
    proc = _run(
        "k = KDTree([True], False)\n"
        "class Shrink:\n"
        "    def __float__(self):\n"
        "        del rows[1:]\n"
        "        return 0.3\n"
        "rows = [[Shrink()]] + [[float(i % 6)] for i in range(1000)]\n"
        "k.sync(rows, 1001)\n"
        "print(len(k), k.nearest([5.0]))\n"
        "k2 = KDTree([True], False)\n"
        "class Again:\n"
        "    def __float__(self):\n"
        "        k2.sync(rows2, 2002)\n"
        "        return 0.3\n"
        "rows2 = [[0.0]] + [[Again()]] + [[float(i % 6)] for i in range(2000)]\n"
        "k2.sync(rows2, 1)\n"
        "try:\n"
        "    k2.sync(rows2, 2002)\n"
        "except RuntimeError as e:\n"
        "    print(e)\n"
        "print(len(k2), k2.nearest([0.2]))\n")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0] == "1001 6" and "inside its own sync" in lines[1] and lines[2] == "1 0"


def test_many_sorted_rows_at_once_make_a_shallow_tree():
    """Review 62, finding 9: one sync of many sorted rows built one long chain first (40,000 rows: 2.5 s);
    now they are read and built balanced at once, and later single rows keep every path short."""
    rng = np.random.default_rng(3)
    pts = np.sort(rng.uniform(-math.pi, math.pi, (40000, 1)), axis=0)
    kd = KDTree([True], True)
    kd.sync(pts.tolist(), 30000)
    assert kd.depth <= math.ceil(math.log2(30001)) + 1
    rows = pts.tolist()
    for i in range(30001, 40001):
        kd.sync(rows, i)
    assert kd.depth <= math.log(40001) / math.log(1 / 0.7) + 3
    space = JointSpace.torus(1, "l1")
    for q in space.samples(rng, 200):
        assert kd.nearest(q.tolist()) == _scan(space, pts, q)


def test_the_kernel_checks_its_arguments():
    """Review 62, finding 10."""
    for bad in (([True], "no"), (["yes", ""], True), ([1, 0], True)):
        with pytest.raises(TypeError):
            KDTree(*bad)
    kd = KDTree([True], True)
    with pytest.raises(ValueError, match="n must be 0 to len"):
        kd.sync([[0.0]], -5)


@pytest.mark.parametrize("compiled", [True, False])
def test_a_tree_takes_any_sequence_and_says_when_no_node_is_left(compiled):
    """Review 62, findings 6 and 10: with every node dead the kernel said -1, numpy's scan a dead node, its
    KD-tree an IndexError; a tuple was an AttributeError with the kernel, a list a TypeError without it."""
    space = JointSpace.torus(2, "l1")
    for kd_from in (10**9, 10):
        tree = Tree(space, compiled=compiled, kd_from=kd_from)
        with pytest.raises(ValueError, match="the tree is empty"):
            tree.nearest([0.0, 0.0])
        for i in range(50):
            tree.add(np.array([0.01 * i, 0.0]), i - 1)
        assert tree.nearest((0.1, 0.0)) == tree.nearest([0.1, 0.0]) == tree.nearest(np.array([0.1, 0.0])) == 10
        tree.kill_subtree(0)
        assert tree.alive == 0
        for ask in (lambda: tree.nearest([0.0, 0.0]), lambda: tree.nearest_of(np.zeros((4, 2)), 1)):
            with pytest.raises(ValueError, match="every one of the tree's 50 nodes is dead"):
                ask()


@pytest.mark.parametrize("value, pure", [("1", True), ("yes", True), ("TRUE", True), ("", False), ("0", False),
                                         ("off", False), ("false", False), ("No", False)])
def test_tamp_pure_python_reads_as_a_switch(value, pure, monkeypatch):
    monkeypatch.setenv(neighbours.PURE_ENV, value)
    assert neighbours.pure_python() is pure
    assert (compiled_kdtree() is None) is pure
    assert backend().startswith("numpy" if pure else "compiled")
    if pure:
        assert f"TAMP_PURE_PYTHON={value}" in backend()


@pytest.mark.parametrize("metric", ["euclidean", "l1"])
def test_long_bounded_joints_get_the_scans_answer(metric):
    """Bounded joints up to 1e6 rad long: keys of 1e12, whose rounding a fixed margin alone would not cover."""
    space = JointSpace(np.array([-1e6, -3.0]), np.array([1e6, 3.0]), np.array([False, True]), metric)
    rng = np.random.default_rng(11)
    pts = space.samples(rng, 3000)
    pts[::7, 0] = np.round(pts[::7, 0], -5)  # many equal first joints: ties and near-ties of large keys
    kd = KDTree([False, True], metric == "l1")
    kd.sync(pts.tolist(), len(pts))
    for q in space.samples(rng, 300):
        assert kd.nearest(q.tolist()) == _scan(space, pts, q)


def test_init_called_again_from_its_own_sequence_is_refused():
    """Review 64, finding 2: a 'continuous' generator that called __init__ meanwhile left a tree of 64 joints
    on buffers sized for 1: a heap overflow at the next sync."""
    proc = _run("k = KDTree.__new__(KDTree)\n"
                "def kinds():\n"
                "    k.__init__([True], True)\n"
                "    k.sync([[0.0]], 1)\n"
                "    yield from [True] * 64\n"
                "try:\n"
                "    k.__init__(kinds(), True)\n"
                "except TypeError as e:\n"
                "    print(e)\n"
                "k.sync([[0.5] for _ in range(256)], 256)\n"
                "print(len(k), k.nearest([0.4]))\n")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["a KDTree is made once", "256 1"]


@pytest.mark.parametrize("name", ["rrt", "goal-bias-rrt", "rrt-connect", "rrt-star"])
@pytest.mark.parametrize("turns", [2, -3, 100000])
def test_a_start_turns_away_plans_as_the_same_start(name, turns, monkeypatch):
    """Review 64, finding 1: a start of 4 pi + q (MotionQuery allows up to 1e6 rad) was the nearest node of
    every target for the numpy scan (pi - ||d| - pi| holds for |d| <= 2 pi only): rrt grew 1,304 nodes from it
    and failed, where the same start within a turn solves in 59. Now plan() wraps it for the trees, and the
    path still begins at the start as given."""
    sc = SCENES["report"]()

    def plan(start):
        q = MotionQuery(space_info(sc.world), start, sc.goal)
        return make_planner(name).plan(q, Budget(max_iterations=1500), np.random.default_rng(3))

    far = sc.start + 2 * math.pi * turns
    near = plan(sc.start)
    results = []
    for pure in ("", "1"):
        monkeypatch.setenv(neighbours.PURE_ENV, pure)
        results.append(plan(far))
    kernel, numpy_only = results
    for res in results:
        assert res.status == near.status and abs(res.nodes - near.nodes) <= near.nodes // 2
        assert np.array_equal(res.path[0], far) and np.array_equal(res.path[-1], near.path[-1])
    assert kernel.nodes == numpy_only.nodes and np.array_equal(kernel.path, numpy_only.path)


def test_a_tree_with_the_kernel_copies_and_pickles():
    """Review 64, finding 3: copy.deepcopy and pickle refused the compiled KD-tree inside a Tree."""
    import copy
    import pickle
    space = JointSpace.torus(2, "l1")
    rng = np.random.default_rng(6)
    tree = Tree(space)
    for i, q in enumerate(space.samples(rng, 300)):
        tree.add(q, i - 1)
    tree.kill_subtree(200)
    targets = space.samples(rng, 50)
    want = [tree.nearest(q) for q in targets]
    for other in (copy.deepcopy(tree), pickle.loads(pickle.dumps(tree))):
        assert other.compiled and [other.nearest(q) for q in targets] == want
        assert not any(other.is_dead(i) for i in want)
