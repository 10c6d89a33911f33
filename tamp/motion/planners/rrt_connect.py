"""RRT-Connect (Kuffner & LaValle 2000): two trees, EXTEND one, CONNECT the other.

The goal tree is rooted at every valid goal configuration. As in OMPL,
CONNECT is repeated EXTEND steps of at most ``range`` from the last node
added, and the path is verified at a quarter of the resolution before it is
returned.
"""

from __future__ import annotations

import enum

import numpy as np

from tamp.motion.planners.base import Budget, Capabilities, Planner, Solution, Status, Verifier
from tamp.motion.planners.sampling import BlockSampler
from tamp.motion.planners.tree import Tree
from tamp.motion.spaceinfo import SpaceInfo

__all__ = ["RRTConnect", "Growth"]


class Growth(enum.Enum):
    TRAPPED = 0
    ADVANCED = 1
    REACHED = 2


def connect(si: SpaceInfo, tree: Tree, target: np.ndarray, step: float,
            row: list[float] | None = None) -> tuple[Growth, int]:
    """Repeated EXTEND towards target until it is reached or a step is blocked.

    The target is a node of the other tree, so it is valid: the step that reaches it does
    not check it again.
    """
    last = tree.nearest(target)
    row = target.tolist() if row is None else row
    status = Growth.TRAPPED
    while True:
        q_new, reached, ok = si._extend_list(tree.rows[last], row, step, target_valid=True)
        if not ok:
            return status, last
        last = tree.add(q_new, last)
        if reached:
            return Growth.REACHED, last
        status = Growth.ADVANCED


class RRTConnect(Planner):
    NAME = "rrt-connect"
    PARAMS = ()
    CAPABILITIES = Capabilities(bidirectional=True)

    def _solve(self, si: SpaceInfo, start: np.ndarray, goals: np.ndarray, budget: Budget,
               rng: np.random.Generator) -> Solution:
        step = self.step_size(si)
        verify = Verifier(si)
        start_tree, goal_tree = (Tree(si.space, seconds_left=budget.seconds_left) for _ in range(2))
        start_tree.add(start)
        for g in goals:
            goal_tree.add(g)
        a, b = start_tree, goal_tree
        step_to = si._extend_list
        with BlockSampler(si.space, rng) as samples:
            while (stop := budget.exhausted()) is None:
                budget.iterations += 1
                row, target = samples.next()
                k = samples.k  # the trees take turns, so a tree's next target is two rows on
                near = a.nearest_ahead(samples.block, k, 2, row) if k >= 0 else a.nearest(target)
                row_new, _, ok = step_to(a.rows[near], row, step)  # EXTEND: one step towards the target
                if ok:
                    ia = a.add(row_new, near)
                    status, ib = connect(si, b, a.q[ia], step, a.rows[ia])
                    if status is Growth.REACHED:
                        i_start, i_goal = (ia, ib) if a is start_tree else (ib, ia)
                        sol = self._joined(start_tree, i_start, goal_tree, i_goal, verify)
                        if sol is not None:
                            sol.nodes, sol.verify_seconds = start_tree.n + goal_tree.n, verify.seconds
                            sol.trees = tuple((t.q[:t.n], t.parent[:t.n]) for t in (start_tree, goal_tree))
                            return sol
                a, b = b, a
        return Solution(stop, nodes=start_tree.n + goal_tree.n, verify_seconds=verify.seconds,
                        trees=tuple((t.q[:t.n], t.parent[:t.n]) for t in (start_tree, goal_tree)))

    @staticmethod
    def _joined(st: Tree, i_start: int, gt: Tree, i_goal: int, verify: Verifier) -> Solution | None:
        """The path through both trees, verified at the fine resolution.

        A clipping edge is dropped with the subtree below it, and None says
        to keep growing.
        """
        up = st.path_to_root(i_start)
        down = gt.path_to_root(i_goal)[::-1]  # from the meeting node to a goal root
        segments = [(st, j) for j in up[1:]] + [(gt, j) for j in down[:-1]]  # (tree, child) per edge
        points = [st.q[j] for j in up] + [gt.q[j] for j in down[1:]]
        bad = verify.first_bad(points)
        if bad < 0:
            return Solution(Status.SOLVED, np.array(points), int(down[-1]))
        tree, child = segments[bad]
        tree.kill_subtree(child)
        return None
