"""RRT (LaValle 1998), vanilla and with goal bias (the seed report's planner).

One tree from the start; each iteration steers the nearest node towards a
sample by at most ``range``. A new node within ``range`` of a goal
configuration is joined to it if that motion is valid.
"""

from __future__ import annotations

import math

import numpy as np

from tamp.motion.planners.base import (
    Budget, Capabilities, Param, Planner, Solution, Status, Verifier,
)
from tamp.motion.planners.sampling import BlockSampler
from tamp.motion.planners.tree import Tree
from tamp.motion.spaceinfo import SpaceInfo

__all__ = ["RRT", "GoalBiasRRT"]


class RRT(Planner):
    NAME = "rrt"
    PARAMS = (Param("goal_bias", 0.0, 0.0, 1.0, "probability of steering towards a goal instead of a sample"),)
    CAPABILITIES = Capabilities()

    def _solve(self, si: SpaceInfo, start: np.ndarray, goals: np.ndarray, budget: Budget,
               rng: np.random.Generator) -> Solution:
        step = self.step_size(si)
        bias = self.params["goal_bias"]
        verify = Verifier(si)
        tree = Tree(si.space, seconds_left=budget.seconds_left, blocks=True)
        tree.add(start)
        goal_rows = goals.tolist()
        near_goal = NearGoal(si, goal_rows, step)

        def certified(j: int, c: int) -> bool:
            """The motion from node j to node c is valid and certified (a repair's new edge)."""
            return si._check_motion_list(tree.rows[j], tree.rows[c], end_valid=True) and \
                verify.first_bad([tree.q[j], tree.q[c]]) < 0
        # Targets come in blocks (the same ones, in the same order, as one draw per iteration: see sampling.py),
        # so past the KD-tree's crossover the tree answers a block's nearest neighbours in one call.
        with BlockSampler(si.space, rng, goals=goals, bias=bias) as samples:
            while (stop := budget.exhausted()) is None:
                budget.iterations += 1
                row, target = samples.next()
                k = samples.k
                near = tree.nearest_of(samples.block, k, row) if k >= 0 else tree.nearest(target)
                row_new, _, ok = si._extend_list(tree.rows[near], row, step)
                if not ok:
                    continue
                i = tree.add(row_new, near)
                if not near_goal(row_new):
                    continue
                q_new = tree.q[i]
                dg = si.space._distances(q_new, goals)
                # the goals are valid (plan() keeps only those) and so is the new node: neither end is checked again
                killed = False
                for g in np.flatnonzero(dg <= step)[np.argsort(dg[dg <= step], kind="stable")]:
                    if dg[g] > 0.0 and not si._check_motion_list(row_new, goal_rows[g], end_valid=True):
                        continue
                    while True:
                        idx = tree.path_to_root(i)
                        points = [tree.q[j] for j in idx] + ([goals[g]] if dg[g] > 0.0 else [])
                        bad = verify.first_bad(points)
                        if bad < 0:
                            return Solution(Status.SOLVED, np.array(points), int(g), nodes=tree.n,
                                            verify_seconds=verify.seconds,
                                            trees=((tree.q[:tree.n], tree.parent[:tree.n]),))
                        if bad == len(idx) - 1:  # the join to the goal clips: the next goal
                            break
                        # A tree edge clips at the fine resolution: its child takes a certified edge from a
                        # nearby node (and the path is certified again), or it dies with its subtree.
                        child = idx[bad + 1]
                        j = tree.repair_parent(child, step, certified)
                        if j < 0:
                            j = detour(si, tree, verify, child)
                        if j < 0:
                            tree.kill_subtree(child)
                            killed = True
                            break
                        tree.parent[child] = j
                    if killed:
                        break
        return Solution(stop, nodes=tree.n, verify_seconds=verify.seconds,
                        trees=((tree.q[:tree.n], tree.parent[:tree.n]),))


DETOUR_PIECES = 8  # the bad edge is certified in this many pieces to find where it clips
DETOUR_OFFSETS = (0.03, 0.1, 0.25)  # rad: how far off the edge a detour's new node is tried, per joint and sign


def detour(si: SpaceInfo, tree: Tree, verify: Verifier, c: int, cost: bool = False) -> int:
    """A new node beside the bad edge parent(c) -> c through which both halves are valid and certified, or -1.

    The edge was checked at the resolution but clips something between the checked configurations
    (certification found it). The piece of it that is not certified is found (the edge certified in
    ``DETOUR_PIECES`` pieces), and a node is tried off that piece's middle, ``DETOUR_OFFSETS`` along each
    joint both ways: the first whose two motions are valid and certified becomes c's new parent (a child of
    the old one; ``cost``: with its cost-to-come, for RRT*). Deterministic: no random draw.
    """
    u = int(tree.parent[c])
    a, b = tree.q[u], tree.q[c]
    d = si.space.difference(a, b)
    fractions = np.linspace(0.0, 1.0, DETOUR_PIECES + 1)
    k = verify.first_bad(list(si.space.wrap(a + fractions[:, None] * d)))
    if k < 0:  # cannot happen for a rejected edge (the same segment, certified in parts); the middle then
        k = DETOUR_PIECES // 2
    center = a + ((k + 0.5) / DETOUR_PIECES) * d
    for offset in DETOUR_OFFSETS:
        for joint in range(si.dim):
            for sign in (1.0, -1.0):
                m = center.copy()
                m[joint] += sign * offset
                m = si.space.wrap(m)
                row = m.tolist()
                if (si._check_motion_list(tree.rows[u], row) and si._check_motion_list(row, tree.rows[c], end_valid=True)
                        and verify.first_bad([a, m, b]) < 0):
                    return tree.add(row, u, float(tree.cost[u]) + si.distance(a, m) if cost else 0.0)
    return -1


class NearGoal:
    """Whether a new node may be within ``step`` of some goal: its distance in plain floats, with a margin.

    The planner computes the exact distances (numpy's, which decide) only for a node that passes; a node far
    from every goal costs a few float operations, and a joint farther than ``step`` from a goal's ends that
    goal's sum early (a distance, L1 or euclidean, is at least its largest joint difference). The margin only
    ever lets more nodes through: the float sums differ from numpy's by a few ulps at most.
    """

    def __init__(self, si: SpaceInfo, goal_rows: list[list[float]], step: float) -> None:
        self._goals = goal_rows
        self._step = step * (1.0 + 1e-9)
        self._wraps = si.space.continuous.tolist()
        self._l1 = si.space.l1
        self._bound = self._step if self._l1 else self._step * self._step  # the sum's bound: L1, or squared

    def __call__(self, row: list[float]) -> bool:
        pi, two_pi, step, l1, bound = math.pi, 2.0 * math.pi, self._step, self._l1, self._bound
        for goal in self._goals:
            total = 0.0
            for x, y, wraps in zip(row, goal, self._wraps):
                d = (y - x + pi) % two_pi - pi if wraps else y - x
                if d > step or -d > step:
                    break
                total += abs(d) if l1 else d * d
            else:
                if total <= bound:
                    return True
        return False


class GoalBiasRRT(RRT):
    NAME = "goal-bias-rrt"
    PARAMS = (Param("goal_bias", 0.05, 0.0, 1.0, "probability of steering towards a goal instead of a sample"),)
