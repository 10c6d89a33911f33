"""Searches that build the graph as they go, on its arrays.

``frontier_search`` (Dijkstra, A*, BFS) grows the graph breadth-first in
doubling chunks until a goal state exists, then asks ``compact.distances``
for the best plan *within what is built*, treating unexpanded states as
dead ends. That plan is optimal once no unexpanded state could start a
cheaper one: every path leaving the built part passes an unexpanded state
``s`` and costs at least ``dist(s) + max(h(s), c_min)`` (``h`` admissible,
``c_min`` the cheapest action, a step for BFS). Otherwise exactly the
states below the bound are expanded and the check runs again; after a few
such rounds everything reachable is built instead, so the search always
ends. Hidden edges are hidden from the distances and the bound alike, so a
search again with more edges hidden extends the graph only as far as it
must: the answer is as complete as a search on the whole graph.

``greedy_search`` is greedy best-first: a heap ordered by the heuristic,
states expanded when popped (a few at a time), stopping at the first goal
state generated. Every state enters the heap once, so it ends.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Collection

import numpy as np

from tamp.task.compact import distances, hidden_edges, path_to
from tamp.task.graph import StateGraph
from tamp.task.heuristics import BatchHeuristic

Edge = tuple[int, int, int]
FIRST_CHUNK = 4096  # states expanded breadth-first before the first distance check
TARGETED_ROUNDS = 8  # bound-driven expansions always allowed before building everything reachable
TARGETED_GROWTH = 8  # and more while the graph stays within this many times its size at the first goal
GREEDY_WIDTH = 16  # states greedy search expands together


class NoPlan(Exception):
    """No plan exists in the (hidden-edge-reduced) graph; the message says why."""


def frontier_search(sg: StateGraph, excluded: Collection[Edge], unit: bool, h: BatchHeuristic | None,
                    c_min: int) -> list[int]:
    """States of an optimal plan (by cost, or by steps if ``unit``), the initial state first.

    Distances are exact integers (``compact.distances``); so are the bounds: in float64 while
    that is exact, else in Python integers, without the heuristic (the cheapest action still
    bounds every way out of the built part).
    """
    step = 1 if unit else c_min
    known = np.full(sg.num_states, np.nan)  # heuristic values computed so far
    chunk = max(FIRST_CHUNK, int(sg.expanded.sum()))
    rounds = 0
    at_first_goal = 0  # states when a goal was first reached: bound-driven rounds may grow the graph to a multiple
    while True:
        if sg.goal_mask.any():
            dist, pred = distances(sg, hidden_edges(sg, excluded), unit)
            exact = dist.dtype == object  # Python integers: costs too large for float64 to be exact
            reached = np.asarray(dist != np.inf, bool)
            goals = np.flatnonzero(sg.goal_mask & reached)
            best = dist[goals].min() if len(goals) else np.inf
            open_ = np.flatnonzero(~sg.expanded & reached & ~sg.goal_mask)
            if best < np.inf:
                lower = dist[open_] + step
                if h is not None and not exact:  # float estimates would make exact bounds approximate
                    below = open_[lower < best]
                    if len(known) < sg.num_states:
                        known = np.concatenate([known, np.full(sg.num_states - len(known), np.nan)])
                    todo = below[np.isnan(known[below])]
                    if len(todo):
                        known[todo] = h(todo)
                    lower = dist[open_] + np.maximum(np.nan_to_num(known[open_], nan=0.0), step)
                need = open_[np.asarray(lower < best, bool)]
                if not len(need):
                    target = int(goals[np.asarray(dist[goals] == best, bool)].min())
                    return path_to(pred, target)
                rounds += 1
                at_first_goal = at_first_goal or sg.num_states
                if rounds <= TARGETED_ROUNDS or sg.num_states <= TARGETED_GROWTH * at_first_goal:
                    sg.expand(need)  # each round costs a search over what is built: keep it small
                else:
                    sg.expand_all()
                continue
            if not len(open_):
                raise NoPlan("every path to a goal state uses an excluded edge")
        if sg.complete:
            raise NoPlan(f"no goal state is reachable (the graph has {sg.num_states:,} safe "
                         f"state{'' if sg.num_states == 1 else 's'})")
        sg.expand_next(chunk)
        chunk *= 2


def greedy_search(sg: StateGraph, excluded: Collection[Edge], h: BatchHeuristic, width: int = GREEDY_WIDTH) -> list[int]:
    """States of some plan, found by expanding the states that look closest to a goal first.

    The ``width`` best open states are popped and expanded together (k-best-first search), so the
    expansion and the heuristic run on batches, not one state at a time.
    """
    if sg.goal_mask[0]:
        return [0]
    excluded = frozenset(excluded)
    order = itertools.count()
    parent: dict[int, int] = {0: -1}
    heap = [(float(h(np.array([0]))[0]), next(order), 0)]
    while heap:
        popped = [heapq.heappop(heap)[2] for _ in range(min(width, len(heap)))]
        sg.expand(np.array(popped))
        new = []
        for s in popped:
            for v, k, _c in sg.successors(s):
                if v not in parent and (s, v, k) not in excluded:
                    parent[v] = s
                    new.append(v)
        goals = [v for v in new if sg.goal_mask[v]]
        if goals:
            path = [goals[0]]
            while path[-1] != 0:
                path.append(parent[path[-1]])
            return path[::-1]
        if new:
            for v, hv in zip(new, h(np.array(new)).tolist()):
                if hv < np.inf:  # a relaxed dead end is a real one
                    heapq.heappush(heap, (hv, next(order), v))
    if sg.complete and not sg.goal_mask.any():
        raise NoPlan(f"no goal state is reachable (the graph has {sg.num_states:,} safe "
                     f"state{'' if sg.num_states == 1 else 's'})")
    raise NoPlan("no goal state is reachable from the initial state without an excluded edge"
                 if excluded else "no goal state is reachable")
