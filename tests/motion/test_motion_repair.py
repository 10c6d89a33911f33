"""A tree edge found bad by certification: its child takes a certified edge from a nearby node, or dies."""

import math

import numpy as np
import pytest

from tamp.motion import Budget, JointSpace, MotionQuery, SpaceInfo, make_planner
from tamp.motion.planners.tree import Tree
from tamp.motion.scenes import SCENES


def _chain_tree():
    """0 -> 1 -> 2 -> 3 on a line, 4 hanging off 0, and 5 a child of 3 whose index is lower than a rewired parent's."""
    space = JointSpace.torus(2, "l1")
    tree = Tree(space)
    for i, x in enumerate([0.0, 0.3, 0.6, 0.9, 0.0, 1.2]):
        tree.add(np.array([x, 0.1 * (i == 4)]), [-1, 0, 1, 2, 0, 3][i])
    tree.parent[1] = 4  # a rewire: node 1's parent is now a node with a higher index
    return tree


def _clutter3_plan(name: str, seed: int):
    """``name`` on clutter-3 from ``seed`` (no shortcutting, 6,000 iterations): the result and its SpaceInfo."""
    scene = SCENES["clutter-3"]()
    params = {"range": 0.2 * math.pi * scene.links, "shortcut": False}
    if name == "rrt-star":
        params.update(stop_at_first=True, max_iterations=6000)
    si = SpaceInfo(JointSpace.for_arm(scene.world.arm, "l1"), scene.world)
    res = make_planner(name, **params).plan(MotionQuery(si, scene.start, scene.goal),
                                            Budget(max_iterations=6000, max_seconds=math.inf),
                                            np.random.default_rng(seed))
    return res, si


def test_subtree_follows_parents_in_any_order():
    tree = _chain_tree()
    assert np.flatnonzero(tree.subtree(1)).tolist() == [1, 2, 3, 5]
    assert np.flatnonzero(tree.subtree(4)).tolist() == [1, 2, 3, 4, 5]
    assert np.flatnonzero(tree.subtree(5)).tolist() == [5]


def test_repair_parent_skips_the_subtree_the_old_parent_and_refused_motions():
    tree = _chain_tree()
    asked = []

    def ok(j, c):
        asked.append(j)
        return j != 0  # the motion from node 0 is refused

    # node 2's edge from 1 is bad: 1 (its parent) and 3, 5 (its subtree) are never asked; 0 is refused; 4 answers
    assert tree.repair_parent(2, 2.0, ok) == 4 and 1 not in asked and 3 not in asked and 5 not in asked
    assert asked == [0, 4]  # nearest first
    assert tree.repair_parent(2, 2.0, lambda j, c: False) == -1
    assert tree.repair_parent(2, 0.01, ok) == -1  # nothing within the radius
    tree.cost[:tree.n] = [0.0, 5.0, 5.0, 5.0, 9.0, 5.0]
    seen = []
    tree.repair_parent(2, 2.0, lambda j, c: seen.append(j) or False, cost=True)
    assert seen == [0, 4]  # cheapest cost-to-come through them first


@pytest.mark.parametrize("name", ["rrt", "goal-bias-rrt", "rrt-star"])
def test_planners_repair_bad_edges_and_return_certified_paths(name, monkeypatch):
    """Over clutter-3 seeds where certification rejects tree edges, some are repaired, and every path is certified."""
    repaired = []
    original = Tree.repair_parent

    def spy(self, i, radius, ok, cost=False, tries=4):
        j = original(self, i, radius, ok, cost, tries)
        repaired.append(j)
        return j

    monkeypatch.setattr(Tree, "repair_parent", spy)
    for seed in range(12):
        res, si = _clutter3_plan(name, seed)
        assert res, (name, seed)
        assert si.certify_path(res.path) == -1
        again, _ = _clutter3_plan(name, seed)
        assert np.array_equal(again.path, res.path) and again.nodes == res.nodes  # the same seed, the same result
    assert any(j >= 0 for j in repaired)  # repairs were made (and possibly refused: then the subtree died)


def test_a_detour_around_a_wall_is_refused_and_adds_no_node():
    """An edge through the middle of a box has no detour 0.1 rad off it: -1, and the tree is unchanged."""
    from tamp.motion.planners.base import Verifier
    from tamp.motion.planners.rrt import detour
    scene = SCENES["report"]()
    si = SpaceInfo(JointSpace.for_arm(scene.world.arm, "l1"), scene.world)
    u, c = np.array([math.pi / 2 - 1.0, 0.0]), np.array([math.pi / 2 + 1.0, 0.0])  # the swing through 'top'
    assert si.is_valid(u) and si.is_valid(c) and not si.check_motion(u, c)
    tree = Tree(si.space)
    tree.add(u)
    tree.add(c, 0)
    assert detour(si, tree, Verifier(si), 1) == -1 and tree.n == 2 and tree.parent[1] == 0


@pytest.mark.parametrize("name", ["goal-bias-rrt", "rrt-star"])
def test_bad_edges_get_detours_whose_two_motions_are_certified(name, monkeypatch):
    """On clutter-3 seeds whose first candidate path has an edge that clips a box between the checked
    configurations (and no nearby node to take it over), a new node beside it carries the subtree: both of its
    motions are valid and certified, every returned path is certified, and the same seed gives the same path."""
    from tamp.motion.planners import rrt, rrt_star
    scene = SCENES["clutter-3"]()
    space = JointSpace.for_arm(scene.world.arm, "l1")
    made = []
    original = rrt.detour

    def spy(si, tree, verify, c, cost=False):
        j = original(si, tree, verify, c, cost)
        if j >= 0:
            assert tree.parent[c] != j and int(tree.parent[j]) == int(tree.parent[c])  # the old parent's child
            made.append((tree.q[int(tree.parent[j])].copy(), tree.q[j].copy(), tree.q[c].copy(), cost,
                         float(tree.cost[j]), float(tree.cost[int(tree.parent[j])])))
        return j

    monkeypatch.setattr(rrt, "detour", spy)
    monkeypatch.setattr(rrt_star, "detour", spy)
    for seed in (0, 4, 10):  # seeds whose first candidate's rejected edge no nearby node could replace
        paths = []
        for _ in range(2):
            res, si = _clutter3_plan(name, seed)
            assert res, (name, seed)
            assert si.certify_path(res.path) == -1
            paths.append(res.path)
        assert np.array_equal(paths[0], paths[1])
    assert made, "no detour was made"
    si = SpaceInfo(space, scene.world)
    for a, m, b, cost, cost_m, cost_a in made:
        assert si.check_motion(a, m) and si.check_motion(m, b) and si.certify_path(np.array([a, m, b])) == -1
        if cost:
            assert cost_m == pytest.approx(cost_a + si.distance(a, m))
