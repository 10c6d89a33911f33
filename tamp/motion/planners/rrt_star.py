"""RRT* (Karaman & Frazzoli 2011): RRT that chooses the cheapest parent and rewires.

The rewiring radius is gamma (log n / n)^(1/d), capped by ``range``, with
gamma = rewire_factor x gamma* computed from the space's volume. It keeps
improving until its budget ends; its own ``max_iterations`` (default 1500)
bounds it when the caller's budget is larger, so a pipeline always moves on.
"""

from __future__ import annotations

import math
import time

import numpy as np

from tamp.motion.planners.base import (
    Budget, Capabilities, Param, Planner, Solution, Status, Verifier, rewire_gamma,
)
from tamp.motion.planners.rrt import detour
from tamp.motion.planners.sampling import BlockSampler
from tamp.motion.planners.tree import Tree
from tamp.motion.spaceinfo import SpaceInfo

__all__ = ["RRTStar"]


class RRTStar(Planner):
    NAME = "rrt-star"
    PARAMS = (
        Param("goal_bias", 0.05, 0.0, 1.0, "probability of steering towards a goal"),
        Param("rewire_factor", 1.1, 1.0, 10.0, "gamma = rewire_factor x gamma* (as OMPL)"),
        Param("max_iterations", 1500, 1, 10_000_000, "own iteration cap, on top of the caller's budget"),
        Param("stop_at_first", False, doc="stop at the first certified solution (as OMPL's RRTstar with a cost threshold)"),
    )
    CAPABILITIES = Capabilities(optimal=True, anytime=True)

    def _solve(self, si: SpaceInfo, start: np.ndarray, goals: np.ndarray, budget: Budget,
               rng: np.random.Generator) -> Solution:
        t0 = time.perf_counter()
        step = self.step_size(si)
        bias = self.params["goal_bias"]
        gamma = rewire_gamma(si, self.params["rewire_factor"])
        d = si.dim
        verify = Verifier(si)
        space = si.space
        straight = self._straight(si, start, goals, verify)
        if straight is not None:  # the straight segment is free: no path can be shorter
            return straight
        tree = Tree(space, seconds_left=budget.seconds_left)
        tree.add(start)
        goal_rows = goals.tolist()
        children: list[list[int]] = [[]]
        links: list[tuple[int, int, float]] = []  # (node, goal, edge length): node joins goal g
        first_cost = first_seconds = None
        own = 0
        stop: Status | None = None
        own_cap = ""
        # Targets in blocks (the same ones, in the same order, as biased_sample per iteration: sampling.py), so
        # past the KD-tree's crossover a block's nearest neighbours come from one call.
        with BlockSampler(space, rng, goals=goals, bias=bias) as samples:
            while True:
                stop = budget.exhausted()
                if stop is None and own >= self.params["max_iterations"]:
                    stop = Status.ITERATION_BUDGET
                    own_cap = f"rrt-star's own max_iterations ({self.params['max_iterations']}) reached without a solution"
                if stop is not None:
                    break
                budget.iterations += 1
                own += 1
                row, target = samples.next()
                k = samples.k
                nearest = tree.nearest_of(samples.block, k, row) if k >= 0 else tree.nearest(target)
                row_new, _, ok = si._extend_list(tree.rows[nearest], row, step)
                if not ok:
                    continue
                q_new = np.array(row_new)
                n = tree.alive + 1
                radius = min(step, gamma * (math.log(n) / n) ** (1.0 / d)) if n > 1 else step
                near = tree.near(q_new, radius)
                if nearest not in near:
                    near = np.append(near, nearest)
                dists = space._distances(q_new, tree.q[near])
                through = tree.cost[near] + dists
                order = np.argsort(through, kind="stable")
                parent, parent_cost, checked_ok = nearest, 0.0, {}
                # Motions between tree nodes, the new one and the goals (plan() keeps only valid ones) have valid
                # ends, which are not checked again (end_valid).
                for o in order:  # cheapest valid parent; the nearest node's motion is known valid
                    j = int(near[o])
                    ok = True if j == nearest else si._check_motion_list(tree.rows[j], row_new, end_valid=True)
                    checked_ok[j] = ok
                    if ok:
                        parent, parent_cost = j, float(through[o])
                        break
                i = tree.add(row_new, parent, parent_cost)
                children.append([])
                children[parent].append(i)
                self._rewire(si, tree, children, i, near, dists, checked_ok)
                dg = space._distances(q_new, goals)
                for g in np.flatnonzero(dg <= step):
                    if dg[g] == 0.0 or si._check_motion_list(row_new, goal_rows[g], end_valid=True):
                        links.append((i, int(g), float(dg[g])))
                if first_cost is None and links:
                    if self.params["stop_at_first"]:
                        sol = self._certified_best(si, tree, children, links, goals, verify, step)
                        if sol is not None:
                            sol.first_seconds = time.perf_counter() - t0
                            sol.first_cost = self._best(tree, links)[0]
                            return sol
                        continue
                    best = self._best(tree, links)
                    if best is not None:
                        first_cost, first_seconds = best[0], time.perf_counter() - t0
        sol = self._certified_best(si, tree, children, links, goals, verify, step)
        if sol is None:
            return Solution(stop, nodes=tree.n, verify_seconds=verify.seconds, reason=own_cap, trees=((tree.q[:tree.n], tree.parent[:tree.n]),))
        sol.first_cost, sol.first_seconds = first_cost, first_seconds
        return sol

    def _certified_best(self, si: SpaceInfo, tree: Tree, children: list[list[int]], links: list[tuple[int, int, float]],
                        goals: np.ndarray, verify: Verifier, radius: float) -> Solution | None:
        """The cheapest path to a goal whose every segment is certified; bad edges are replaced or dropped on the way.

        A tree edge that is not certified gives its child the cheapest certified edge from a node within
        ``radius`` (its subtree's costs updated), or the child dies with its subtree.
        """
        def certified(j: int, c: int) -> bool:
            return si._check_motion_list(tree.rows[j], tree.rows[c], end_valid=True) and \
                verify.first_bad([tree.q[j], tree.q[c]]) < 0

        while True:
            best = self._best(tree, links)
            if best is None:
                return None
            _, node, g, edge = best
            idx = tree.path_to_root(node)
            points = [tree.q[j] for j in idx] + ([goals[g]] if edge > 0.0 else [])
            bad = verify.first_bad(points)
            if bad < 0:
                return Solution(Status.SOLVED, np.array(points), g, nodes=tree.n, verify_seconds=verify.seconds,
                                trees=((tree.q[:tree.n], tree.parent[:tree.n]),))
            if bad < len(idx) - 1:  # a tree edge is not certified
                child = idx[bad + 1]
                j = tree.repair_parent(child, radius, certified, cost=True)
                if j < 0:
                    j = detour(si, tree, verify, child, cost=True)  # a new node beside the bad edge
                    if j >= 0:
                        children.append([])
                        children[int(tree.parent[j])].append(j)
                if j < 0:
                    tree.kill_subtree(child)
                else:
                    self._move(tree, children, child, j, si.distance(tree.q[j], tree.q[child]))
            else:  # the edge into the goal is not
                links.remove((node, g, edge))

    @staticmethod
    def _move(tree: Tree, children: list[list[int]], c: int, j: int, edge: float) -> None:
        """Make j the parent of c (edge: their distance) and shift the costs of c's subtree."""
        children[int(tree.parent[c])].remove(c)
        children[j].append(c)
        tree.parent[c] = j
        delta = tree.cost[j] + edge - tree.cost[c]
        stack = [c]
        while stack:
            k = stack.pop()
            tree.cost[k] += delta
            stack.extend(children[k])

    @staticmethod
    def _straight(si: SpaceInfo, start: np.ndarray, goals: np.ndarray, verify: Verifier) -> Solution | None:
        """The segment to the nearest goal, when it is free: optimal, so there is nothing to improve."""
        g = int(np.argmin(si.space.distances(start, goals)))
        if not si.check_motion(start, goals[g]) or verify.first_bad([start, goals[g]]) >= 0:
            return None
        path = np.array([start, goals[g]])
        return Solution(Status.SOLVED, path, g, nodes=1, first_cost=si.distance(start, goals[g]),
                        verify_seconds=verify.seconds)

    @staticmethod
    def _best(tree: Tree, links: list[tuple[int, int, float]]) -> tuple[float, int, int, float] | None:
        live = [(float(tree.cost[i] + e), i, g, e) for i, g, e in links if not tree.is_dead(i)]
        return min(live) if live else None

    @staticmethod
    def _rewire(si: SpaceInfo, tree: Tree, children: list[list[int]], i: int, near: np.ndarray,
                dists: np.ndarray, checked_ok: dict[int, bool]) -> None:
        """Give near nodes the new node as parent where that is cheaper, and update subtree costs."""
        ci = tree.cost[i]
        for j, dj in zip(near.tolist(), dists.tolist()):
            if j == tree.parent[i] or ci + dj >= tree.cost[j] - 1e-12:
                continue
            ok = checked_ok.get(j)
            if ok is None:
                ok = si._check_motion_list(tree.rows[i], tree.rows[j], end_valid=True)
            if not ok:
                continue
            old = int(tree.parent[j])
            children[old].remove(j)
            children[i].append(j)
            tree.parent[j] = i
            delta = ci + dj - tree.cost[j]
            stack = [j]
            while stack:
                k = stack.pop()
                tree.cost[k] += delta
                stack.extend(children[k])
