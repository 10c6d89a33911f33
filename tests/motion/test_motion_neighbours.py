"""The KD-tree index answers exactly what the linear scan answers, on the torus and with bounded joints."""

import math
import subprocess
import sys
import time

import numpy as np
import pytest

from tamp.motion import ArmSpec, Box, Budget, JointSpace, World, make_planner, motion_query
from tamp.motion.planners import neighbours
from tamp.motion.planners.tree import Tree

SPACES = {
    "torus-2": lambda m: JointSpace.torus(2, m),
    "torus-3": lambda m: JointSpace.torus(3, m),
    "torus-6": lambda m: JointSpace.torus(6, m),
    "mixed-3": lambda m: JointSpace(np.array([-math.pi, -1.0, -2.5]), np.array([math.pi, 2.0, 0.5]),
                                    np.array([True, False, False]), m),
}


@pytest.mark.parametrize("metric", ["euclidean", "l1"])
@pytest.mark.parametrize("space_name", sorted(SPACES))
def test_kd_index_agrees_with_the_linear_scan(space_name, metric):
    space = SPACES[space_name](metric)
    rng = np.random.default_rng(3)
    linear, kd = Tree(space, compiled=False, kd_from=10**9), Tree(space, compiled=False, kd_from=50)
    for i in range(700):
        q = space.sample(rng)
        linear.add(q, max(0, i - 1))
        kd.add(q, max(0, i - 1))
        if i == 400:  # a bad edge found lazily: the index must forget the subtree
            linear.kill_subtree(350)
            kd.kill_subtree(350)
        if i % 7 == 0:
            target = space.sample(rng)
            a, b = linear.nearest(target), kd.nearest(target)
            assert not kd.is_dead(b)
            assert space.distance(target, kd.q[b]) == pytest.approx(space.distance(target, linear.q[a]), abs=1e-12)
            radius = 0.3 * space.max_extent
            assert linear.near(target, radius).tolist() == kd.near(target, radius).tolist()


def test_nearest_wraps_around():
    tree = Tree(JointSpace.torus(2), compiled=False, kd_from=1)
    tree.add(np.array([0.0, 0.0]))
    tree.add(np.array([3.1, 0.0]))
    assert tree.nearest(np.array([-3.1, 0.0])) == 1  # 0.08 away the short way round


# --- scipy.spatial only for trees that cross the size (start-up, issue 9) ---------------------------------


def test_a_small_tree_never_imports_scipy_spatial():
    """A fresh interpreter solves the report query with every planner: scipy.spatial stays unimported."""
    code = (
        "import sys, numpy as np\n"
        "from tamp.motion import Budget, PLANNERS, make_planner, MotionQuery, space_info\n"
        "from tamp.motion.scenes import report_world, REPORT_START, REPORT_GOAL\n"
        "world = report_world()\n"
        "for name in sorted(PLANNERS):\n"
        "    q = MotionQuery(space_info(world), REPORT_START, REPORT_GOAL)\n"
        "    assert make_planner(name).plan(q, Budget(max_iterations=3000), np.random.default_rng(0)), name\n"
        "print('scipy.spatial' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def _grow(tree: Tree, n: int, rng: np.random.Generator) -> None:
    for i in range(n):
        tree.add(tree.space.sample(rng), max(0, i - 1))


def test_a_crossing_tree_imports_scipy_only_with_budget_to_spare(monkeypatch):
    """The import is made at the crossing when the budget can afford it, never when little time is left."""
    imports = []
    monkeypatch.setattr(neighbours, "kd_tree_loaded", lambda: False)
    real = neighbours.kd_tree_class
    monkeypatch.setattr(neighbours, "kd_tree_class", lambda: imports.append(1) or real())
    space = JointSpace.torus(2, "l1")
    rng = np.random.default_rng(0)
    poor = Tree(space, compiled=False, kd_from=50, seconds_left=lambda: neighbours.IMPORT_HEADROOM / 2)
    rich = Tree(space, compiled=False, kd_from=50, seconds_left=lambda: 10 * neighbours.IMPORT_HEADROOM)
    linear = Tree(space, compiled=False, kd_from=10**9)
    for t in (poor, rich, linear):
        _grow(t, 300, np.random.default_rng(1))
    targets = [space.sample(rng) for _ in range(20)]
    assert [poor.nearest(q) for q in targets] == [linear.nearest(q) for q in targets]
    assert not imports  # the poor tree kept scanning
    assert [rich.nearest(q) for q in targets] == [linear.nearest(q) for q in targets]
    assert imports and rich._index._kd is not None


def test_a_budgeted_plan_charges_the_import_and_still_ends_in_time(monkeypatch):
    """A tree crossing the size near the end of a small budget does not import: the budget holds."""
    calls = []
    monkeypatch.setattr(neighbours, "kd_tree_loaded", lambda: False)
    monkeypatch.setattr(neighbours, "kd_tree_class", lambda: calls.append(1) or time.sleep(0.3))
    monkeypatch.setattr(neighbours, "kd_from_dim", lambda dim, blocks=False: 20)
    world = World(ArmSpec(lengths=(1.0, 1.0)), {"up": Box(center=(0, 0.6), size=(0.3, 0.6)),
                                                "down": Box(center=(0, -0.6), size=(0.3, 0.6))})
    query = motion_query(world, np.zeros(2), (-2.0, 0.0))  # walled in: no path, the trees grow to the end
    t = time.perf_counter()
    res = make_planner("rrt").plan(query, Budget(max_seconds=0.2), np.random.default_rng(0))
    assert time.perf_counter() - t < 0.2 + 0.1
    assert res.status.value == "time budget exhausted" and res.nodes > 20 and not calls


def test_tree_rows_mirror_the_arrays_through_growth():
    """``rows`` (lists the planners step from), ``q`` and ``cols`` hold the same nodes, past several doublings."""
    space = JointSpace.torus(3)
    tree = Tree(space, compiled=False, capacity=4)
    rng = np.random.default_rng(5)
    for k in range(40):
        q = space.sample(rng)
        assert tree.add(q if k % 2 else q.tolist(), k - 1) == k
    assert len(tree.rows) == tree.n == 40
    assert np.array_equal(np.array(tree.rows), tree.q[:40]) and np.array_equal(tree.q[:40], tree.cols[:, :40].T)
    assert all(type(v) is float for row in tree.rows for v in row)
    assert tree.nearest(np.array(tree.rows[17])) == 17


@pytest.mark.parametrize("metric", ["euclidean", "l1"])
@pytest.mark.parametrize("space_name", sorted(SPACES))
def test_block_queries_answer_what_single_queries_answer(space_name, metric):
    """``nearest_of`` (the KD-tree asked for a block at once) gives the very index ``nearest`` gives, through
    insertions, KD rebuilds, dead subtrees and duplicate nodes (exact ties)."""
    space = SPACES[space_name](metric)
    rng = np.random.default_rng(5)
    single, batched = Tree(space, compiled=False, kd_from=64), Tree(space, compiled=False, kd_from=64)
    root = space.sample(rng)
    single.add(root), batched.add(root)
    asked = 0
    for block_no in range(40):
        block = space.samples(rng, 32)
        for k in range(len(block)):
            a, b = single.nearest(block[k]), batched.nearest_of(block, k)
            assert a == b
            asked += 1
            q = space.sample(rng) if k % 5 else batched.q[b].copy()  # every fifth node a duplicate of another
            for tree in (single, batched):
                tree.add(q, a)
            if block_no in (10, 25) and k == 3:  # a bad edge found lazily, mid-block
                for tree in (single, batched):
                    tree.kill_subtree(single.n // 2)
    assert batched._index._kd is not None and batched.n > 1000 and asked == 40 * 32


@pytest.mark.parametrize("name", ["rrt", "goal-bias-rrt", "rrt-star"])
@pytest.mark.parametrize("scene_name", ["narrow", "clutter-3", "clutter-6"])
def test_block_nearest_changes_nothing_a_planner_returns(name, scene_name, monkeypatch):
    """The single-tree planners with the KD-tree from 64 nodes on: answering a block of targets at once gives
    the same trees, paths and generator state as one query per target."""
    from tamp.motion import MotionQuery, SpaceInfo
    from tamp.motion.scenes import SCENES
    monkeypatch.setattr(neighbours, "kd_from_dim", lambda dim, blocks=False: 64)
    scene = SCENES[scene_name]()
    space = JointSpace.for_arm(scene.world.arm, "l1")

    def plan(seed: int):
        rng = np.random.default_rng(seed)
        res = make_planner(name, range=0.2 * math.pi * scene.links).plan(
            MotionQuery(SpaceInfo(space, scene.world), scene.start, scene.goal), Budget(max_iterations=1500), rng)
        return res, rng.random()

    batched = [plan(seed) for seed in range(4)]
    monkeypatch.setattr(Tree, "nearest_of", lambda self, block, k, row=None: self.nearest(block[k]))
    single = [plan(seed) for seed in range(4)]
    for (a, after_a), (b, after_b) in zip(batched, single):
        assert a.status == b.status and a.nodes == b.nodes and a.checks == b.checks and after_a == after_b
        assert np.array_equal(a.path, b.path) and len(a.trees) == len(b.trees)
        assert all(np.array_equal(x, y) for x, y in zip(a.trees, b.trees))
    assert max(r.nodes for r, _ in batched) > 128  # the KD-tree answered most of some run's queries
