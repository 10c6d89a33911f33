"""RRT (LaValle 1998), vanilla and with goal bias (the seed report's planner).

One tree from the start; each iteration steers the nearest node towards a
sample by at most ``range``. A new node within ``range`` of a goal
configuration is joined to it if that motion is valid.
"""

from __future__ import annotations

import numpy as np

from tamp.motion.planners.base import (
    Budget, Capabilities, Param, Planner, Solution, Status, Verifier, biased_sample,
)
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
        tree = Tree(si.space, seconds_left=budget.seconds_left)
        tree.add(start)
        while (stop := budget.exhausted()) is None:
            budget.iterations += 1
            target = biased_sample(si, goals, bias, rng)
            near = tree.nearest(target)
            q_new, _, ok = si.extend(tree.q[near], target, step)
            if not ok:
                continue
            i = tree.add(q_new, near)
            dg = si.space.distances(q_new, goals)
            for g in np.flatnonzero(dg <= step)[np.argsort(dg[dg <= step], kind="stable")]:
                if dg[g] > 0.0 and not si.check_motion(q_new, goals[g]):
                    continue
                idx = tree.path_to_root(i)
                points = [tree.q[j] for j in idx] + ([goals[g]] if dg[g] > 0.0 else [])
                bad = verify.first_bad(points)
                if bad < 0:
                    return Solution(Status.SOLVED, np.array(points), int(g), nodes=tree.n,
                                    verify_seconds=verify.seconds, trees=((tree.q[:tree.n], tree.parent[:tree.n]),))
                if bad < len(idx) - 1:  # a tree edge clips at the fine resolution: drop it
                    tree.kill_subtree(idx[bad + 1])
                    break
        return Solution(stop, nodes=tree.n, verify_seconds=verify.seconds,
                        trees=((tree.q[:tree.n], tree.parent[:tree.n]),))


class GoalBiasRRT(RRT):
    NAME = "goal-bias-rrt"
    PARAMS = (Param("goal_bias", 0.05, 0.0, 1.0, "probability of steering towards a goal instead of a sample"),)
