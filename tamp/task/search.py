"""Searches on the state graph, by name, on top of networkx's algorithms.

Every search takes a set of excluded edges ``(u, v, action)``: refinement
excludes an edge whose motion failed and searches again, without copying the
graph (a weight function returning ``None`` hides an edge from networkx).
Each search declares what it is (cost-optimal, uses a heuristic), so no
caller needs special cases.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection
from dataclasses import dataclass, field

import networkx as nx

from tamp.errors import InputError
from tamp.outcome import Status
from tamp.task.graph import GOAL, StateGraph
from tamp.task.heuristics import HEURISTICS

Edge = tuple[int, int, int]


@dataclass(frozen=True)
class Step:
    """One plan step: the edge taken, keyed by its grounded action's index."""

    source: int
    target: int
    index: int  # of the grounded action: ``StateGraph.action(index)``
    cost: float

    @property
    def edge(self) -> Edge:
        """What to exclude to hide this step from later searches."""
        return (self.source, self.target, self.index)


class Outcome:
    """What search results and task solutions share: a status and costed steps."""

    status: Status
    steps: list

    def __bool__(self) -> bool:
        return bool(self.status)

    @property
    def cost(self) -> float:
        return float(sum(s.cost for s in self.steps))


@dataclass
class SearchResult(Outcome):
    status: Status  # SOLVED or UNSOLVABLE
    steps: list[Step] = field(default_factory=list)
    search: str = ""
    heuristic: str | None = None
    seconds: float = 0.0
    reason: str = ""

    @property
    def states(self) -> list[int]:
        """The states the plan visits, the initial one (state 0) first; none without a plan."""
        if not self.steps:
            return [0] if self else []
        return [self.steps[0].source] + [s.target for s in self.steps]


@dataclass(frozen=True)
class SearchSpec:
    name: str
    optimal: str  # what it minimises: "cost" or "steps"
    uses_heuristic: bool
    description: str
    run: Callable[..., list[int]]


def _weight(excluded: Collection[Edge]) -> Callable:
    """Cheapest parallel edge not excluded; None hides the pair."""
    if not excluded:
        return lambda u, v, d: min(attr["cost"] for attr in d.values())

    def w(u, v, d):
        best = None
        for k, attr in d.items():
            if (u, v, k) not in excluded and (best is None or attr["cost"] < best):
                best = attr["cost"]
        return best

    return w


def _dijkstra(sg: StateGraph, excluded, heuristic) -> list[int]:
    return nx.dijkstra_path(sg.graph, 0, GOAL, weight=_weight(excluded))


def _astar(sg: StateGraph, excluded, heuristic) -> list[int]:
    return nx.astar_path(sg.graph, 0, GOAL, heuristic=lambda u, _v: heuristic(u), weight=_weight(excluded))


def _bfs(sg: StateGraph, excluded, heuristic) -> list[int]:
    g = sg.graph
    if excluded:
        g = nx.subgraph_view(g, filter_edge=lambda u, v, k: (u, v, k) not in excluded)
    return nx.shortest_path(g, 0, GOAL)


SEARCHES: dict[str, SearchSpec] = {
    "dijkstra": SearchSpec("dijkstra", "cost", False, "uniform-cost search: a cheapest plan", _dijkstra),
    "astar": SearchSpec("astar", "cost", True, "A*: a cheapest plan when the heuristic is admissible", _astar),
    "bfs": SearchSpec("bfs", "steps", False, "breadth-first: a plan with the fewest steps", _bfs),
}


def search(sg: StateGraph, name: str = "dijkstra", heuristic: str = "hmax",
           excluded: Collection[Edge] = frozenset(), heuristics: dict | None = None) -> SearchResult:
    """Find a plan from the initial state to a goal state.

    ``heuristics`` caches built heuristics by name across calls on the same
    graph (refinement searches again and again).
    """
    if name not in SEARCHES:
        raise InputError(f"unknown search '{name}'", f"choose one of: {', '.join(SEARCHES)}")
    spec = SEARCHES[name]
    hname = heuristic if spec.uses_heuristic else None
    if hname is not None and hname not in HEURISTICS:
        raise InputError(f"unknown heuristic '{hname}'", f"choose one of: {', '.join(HEURISTICS)}")
    t0 = time.perf_counter()
    if sg.init_violations:
        return SearchResult(Status.UNSOLVABLE, [], name, hname, 0.0,
                            f"the initial state violates the constraint(s) {', '.join(sg.init_violations)}")
    if not sg.goals:
        return SearchResult(Status.UNSOLVABLE, [], name, hname, time.perf_counter() - t0,
                            f"no goal state is reachable (the graph has {sg.num_states:,} safe "
                            f"state{'' if sg.num_states == 1 else 's'})")
    h = None
    if hname:
        if heuristics is None or hname not in heuristics:
            h = HEURISTICS[hname].make(sg)
            if heuristics is not None:
                heuristics[hname] = h
        else:
            h = heuristics[hname]
    excluded = frozenset(excluded)
    try:
        path = spec.run(sg, excluded, h)
    except nx.NetworkXNoPath:
        return SearchResult(Status.UNSOLVABLE, [], name, hname, time.perf_counter() - t0,
                            "every path to a goal state uses an excluded edge")
    steps = []
    for u, v in zip(path[:-2], path[1:-1]):  # the last edge goes to the sink
        keys = sorted((attr["cost"], k) for k, attr in sg.graph[u][v].items() if (u, v, k) not in excluded)
        cost, k = keys[0]
        steps.append(Step(u, v, k, cost))
    return SearchResult(Status.SOLVED, steps, name, hname, time.perf_counter() - t0)
