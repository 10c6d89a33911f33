"""Heuristics by name; each declares whether it is admissible.

Every heuristic is a function of a batch of state ids (numpy in, numpy out),
so the searches on large graphs evaluate a whole frontier in a few array
operations (``relax.py``). ``make`` wraps one as a cached function of a
single node for networkx's A* on small graphs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tamp.task import vec as V
from tamp.task.graph import GOAL, StateGraph
from tamp.task.relax import Relaxation
from tamp.task.successors import bits_of

Heuristic = Callable[[int], float]
BatchHeuristic = Callable[[np.ndarray], np.ndarray]  # state ids -> estimates


@dataclass(frozen=True)
class HeuristicSpec:
    """A heuristic by name: what it promises (admissible or not) and how to build it for a graph."""

    name: str
    admissible: bool
    description: str
    batch: Callable[[StateGraph], BatchHeuristic]

    def make(self, graph: StateGraph) -> Heuristic:
        """A cached estimate for one node (0 at the goal sink): a Python int, or inf for a dead end.

        Integers, never floats: networkx adds the estimate to the exact integer cost so far, and a
        float there would round costs above 2**53 (two plans 1 apart would tie).
        """
        fn = self.batch(graph)
        cache: dict[int, int | float] = {}

        def h(n: int) -> int | float:
            if n == GOAL:
                return 0
            if n not in cache:
                v = fn(np.array([n]))[0]
                cache[n] = v if v == np.inf else int(v)
            return cache[n]

        return h


def _words(graph: StateGraph, ids: np.ndarray) -> np.ndarray:
    return graph.rows[ids, : graph.task.words]


def _blind(graph: StateGraph) -> BatchHeuristic:
    costs = [a.static_cost for a in graph.task.actions]
    cheapest = min((c for c in costs if c is not None), default=0)
    if any(c is None for c in costs):
        cheapest = 0
    return lambda ids: np.where(graph.goal_mask[ids], 0, cheapest).astype(np.int64)  # exact: costs < 2**62


def _goal_count(graph: StateGraph) -> BatchHeuristic:
    pos, _neg, _rest = V.literals(graph.task.goal)
    facts = np.array(sorted(set(pos)), np.int64)
    F = len(graph.task.facts)
    return lambda ids: (1 - bits_of(_words(graph, ids), F)[:, facts]).sum(axis=1).astype(np.int64)


def _relaxed(which: str) -> Callable[[StateGraph], BatchHeuristic]:
    def make(graph: StateGraph) -> BatchHeuristic:
        relax = Relaxation(graph.task)
        fn = getattr(relax, which)
        return lambda ids: fn(_words(graph, np.asarray(ids, np.int64)))

    return make


HEURISTICS: dict[str, HeuristicSpec] = {
    "blind": HeuristicSpec("blind", True, "0 at goal states, else the cheapest action cost", _blind),
    "hmax": HeuristicSpec("hmax", True, "max over goal facts of the relaxed cost (delete relaxation)",
                          _relaxed("hmax")),
    "hadd": HeuristicSpec("hadd", False, "sum over goal facts of the relaxed cost (for greedy search)",
                          _relaxed("hadd")),
    "hff": HeuristicSpec("hff", False, "cost of a relaxed plan, FF's heuristic (for greedy search)",
                         _relaxed("hff")),
    "goal-count": HeuristicSpec("goal-count", False, "number of goal facts not yet true", _goal_count),
}
