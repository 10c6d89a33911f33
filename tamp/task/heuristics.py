"""Heuristics for A*, by name; each declares whether it is admissible.

All of them are computed on the grounded task for a graph node, lazily and
cached, because A* only asks for the nodes it reaches.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tamp.task import vec as V
from tamp.task.graph import GOAL, StateGraph

Heuristic = Callable[[int], float]


@dataclass(frozen=True)
class HeuristicSpec:
    name: str
    admissible: bool
    description: str
    make: Callable[[StateGraph], Heuristic]


def _goal_facts(graph: StateGraph) -> list[int]:
    pos, _neg, _rest = V.literals(graph.task.goal)
    return pos


def _blind(graph: StateGraph) -> Heuristic:
    goals = set(graph.goals)
    costs = [a.static_cost for a in graph.task.actions]
    cheapest = min((c for c in costs if c is not None), default=0.0)
    if any(c is None for c in costs):
        cheapest = 0.0
    return lambda n: 0.0 if n in goals or n == GOAL else cheapest


def _goal_count(graph: StateGraph) -> Heuristic:
    facts = _goal_facts(graph)

    def h(n: int) -> float:
        if n == GOAL:
            return 0.0
        w = graph.words(n)
        return float(sum(1 for i in facts if not int(w[i // 64]) >> (i % 64) & 1))

    return h


def _hmax(graph: StateGraph) -> Heuristic:
    """Max over goal facts of the cheapest relaxed cost to reach each (Bonet & Geffner)."""
    task = graph.task
    goal = _goal_facts(graph)
    acts = [(a.pos, a.add, a.static_cost if a.static_cost is not None else 0.0) for a in task.actions]
    by_pre: dict[int, list[int]] = {}
    for i, (pre, _add, _c) in enumerate(acts):
        for f in pre:
            by_pre.setdefault(f, []).append(i)
    no_pre = [i for i, (pre, _a, _c) in enumerate(acts) if not pre]
    cache: dict[int, float] = {}

    def h(n: int) -> float:
        if n == GOAL or not goal:
            return 0.0
        if n in cache:
            return cache[n]
        w = graph.words(n)
        cost = np.full(len(task.facts), np.inf)
        for i in range(len(task.facts)):
            if int(w[i // 64]) >> (i % 64) & 1:
                cost[i] = 0.0
        # generalised Dijkstra: an action fires when all its preconditions have a cost
        missing = [len(pre) for pre, _a, _c in acts]
        heap = [(0.0, f) for f in np.flatnonzero(cost == 0.0).tolist()]
        heapq.heapify(heap)
        ready = list(no_pre)
        done = np.zeros(len(task.facts), bool)
        while heap or ready:
            for ai in ready:
                pre, add, c = acts[ai]
                base = max((cost[f] for f in pre), default=0.0) + c
                for f in add:
                    if base < cost[f]:
                        cost[f] = base
                        heapq.heappush(heap, (base, f))
            ready = []
            if not heap:
                break
            d, f = heapq.heappop(heap)
            if done[f] or d > cost[f]:
                continue
            done[f] = True
            for ai in by_pre.get(f, ()):
                missing[ai] -= 1
                if missing[ai] == 0:
                    ready.append(ai)
        value = float(max(cost[f] for f in goal))
        cache[n] = value
        return value

    return h


HEURISTICS: dict[str, HeuristicSpec] = {
    "blind": HeuristicSpec("blind", True, "0 at goal states, else the cheapest action cost", _blind),
    "hmax": HeuristicSpec("hmax", True, "max over goal facts of the relaxed cost (delete relaxation)", _hmax),
    "goal-count": HeuristicSpec("goal-count", False, "number of goal facts not yet true", _goal_count),
}
