"""Searches on the state graph, by name.

A graph that is complete and small (at most ``NETWORKX_UP_TO`` states) is
searched with networkx's algorithms, on the networkx view users see. Any
other graph is searched on its arrays (``onthefly.py``, ``compact.py``):
partial graphs are extended as far as the search needs, and the same
search gives a plan of the same cost either way (tests compare them).

Every search takes a set of excluded edges ``(u, v, action)``: refinement
excludes an edge whose motion failed and searches again, without copying the
graph (a weight function returning ``None`` hides an edge from networkx; the
compact searches leave the edge out of their matrix). Each search declares
what it is (what it minimises, whether it uses a heuristic), so no caller
needs special cases.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection
from dataclasses import dataclass, field

from tamp.errors import InputError, LimitExceeded
from tamp.outcome import Status
from tamp.task import vec as V
from tamp.task.compact import best_edge
from tamp.task.graph import GOAL, StateGraph, out_of_memory
from tamp.task.heuristics import HEURISTICS, BatchHeuristic
from tamp.task.onthefly import NoPlan, frontier_search, greedy_search
from tamp.words import plural

Edge = tuple[int, int, int]


@dataclass(frozen=True)
class Step:
    """One plan step: the edge taken, keyed by its grounded action's index."""

    source: int
    target: int
    index: int  # of the grounded action: ``StateGraph.action(index)``
    cost: int  # exact: costs are integers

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
    def cost(self) -> int:
        """The sum of the steps' costs, exact (integers; 0 without steps)."""
        return sum(s.cost for s in self.steps)


@dataclass
class SearchResult(Outcome):
    """What one search found: the steps of a plan (none when unsolvable), and what it cost to find."""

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
    """A search by name: what it minimises, whether it uses a heuristic, and its two implementations."""

    name: str
    optimal: str  # what it minimises: "cost", "steps", or "none"
    uses_heuristic: bool
    description: str
    run: Callable[..., list[int]] | None  # on the networkx view (small complete graphs); None: always compact
    compact: Callable[..., list[int]]  # on the arrays, extending the graph as needed


NETWORKX_UP_TO = 4096  # complete graphs up to this many states are searched with networkx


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
    import networkx as nx  # imported when used: large graphs are searched without it

    return nx.dijkstra_path(sg.graph, 0, GOAL, weight=_weight(excluded))


def _astar(sg: StateGraph, excluded, heuristic) -> list[int]:
    import networkx as nx  # imported when used: large graphs are searched without it

    return nx.astar_path(sg.graph, 0, GOAL, heuristic=lambda u, _v: heuristic(u), weight=_weight(excluded))


def _bfs(sg: StateGraph, excluded, heuristic) -> list[int]:
    import networkx as nx  # imported when used: large graphs are searched without it

    g = sg.graph
    if excluded:
        g = nx.subgraph_view(g, filter_edge=lambda u, v, k: (u, v, k) not in excluded)
    return nx.shortest_path(g, 0, GOAL)


def _cheapest(sg: StateGraph) -> int:
    costs = [a.static_cost for a in sg.task.actions]
    return 0 if not costs or any(c is None for c in costs) else min(costs)


def _dijkstra_compact(sg: StateGraph, excluded, heuristic: BatchHeuristic | None) -> list[int]:
    return frontier_search(sg, excluded, False, None, _cheapest(sg))


def _astar_compact(sg: StateGraph, excluded, heuristic: BatchHeuristic | None) -> list[int]:
    return frontier_search(sg, excluded, False, heuristic, _cheapest(sg))


def _bfs_compact(sg: StateGraph, excluded, heuristic: BatchHeuristic | None) -> list[int]:
    return frontier_search(sg, excluded, True, None, 1)


def _greedy_compact(sg: StateGraph, excluded, heuristic: BatchHeuristic | None) -> list[int]:
    return greedy_search(sg, excluded, heuristic)


SEARCHES: dict[str, SearchSpec] = {
    "dijkstra": SearchSpec("dijkstra", "cost", False, "uniform-cost search: a cheapest plan", _dijkstra,
                           _dijkstra_compact),
    "astar": SearchSpec("astar", "cost", True, "A*: a cheapest plan when the heuristic is admissible", _astar,
                        _astar_compact),
    "bfs": SearchSpec("bfs", "steps", False, "breadth-first: a plan with the fewest steps", _bfs, _bfs_compact),
    "greedy": SearchSpec("greedy", "none", True, "greedy best-first by the heuristic: a plan, quickly, not the "
                         "cheapest (try hff)", None, _greedy_compact),
}


def prepare(sg: StateGraph, name: str) -> None:
    """Import what ``search(sg, name)`` will need (networkx on small graphs), so that a caller's clock started
    after this measures searching, not the first import of networkx (~0.15 s)."""
    spec = SEARCHES.get(name)
    if spec is not None and uses_networkx(sg, spec):
        import networkx  # noqa: F401


def uses_networkx(sg: StateGraph, spec: SearchSpec) -> bool:
    """Whether ``search`` runs networkx on this graph (else the compact, on-the-fly form)."""
    return spec.run is not None and sg.complete and sg.num_states <= NETWORKX_UP_TO


def search(sg: StateGraph, name: str = "dijkstra", heuristic: str = "hmax",
           excluded: Collection[Edge] = frozenset(), heuristics: dict | None = None,
           compact: bool | None = None) -> SearchResult:
    """Find a plan from the initial state to a goal state.

    ``heuristics`` caches built heuristics by name across calls on the same
    graph (refinement searches again and again). ``compact`` forces the
    array search (True) or networkx (False, complete graphs only); by
    default the graph's size decides (``uses_networkx``).
    """
    if name not in SEARCHES:
        raise InputError(f"unknown search '{name}'", f"choose one of: {', '.join(SEARCHES)}")
    spec = SEARCHES[name]
    hname = heuristic if spec.uses_heuristic else None
    if hname is not None and hname not in HEURISTICS:
        raise InputError(f"unknown heuristic '{hname}'", f"choose one of: {', '.join(HEURISTICS)}")
    if sg.init_violations:
        return SearchResult(Status.UNSOLVABLE, [], name, hname, 0.0,
                            f"the initial state violates the constraint(s) {', '.join(sg.init_violations)}")
    networkx = uses_networkx(sg, spec) if compact is None else not compact
    if networkx:  # imported before the clock starts: its first import (~0.15 s) is not searching
        import networkx as nx  # noqa: F401
    t0 = time.perf_counter()
    if networkx and (spec.run is None or not sg.complete):
        raise ValueError(f"{name} cannot run on networkx here: it needs a complete graph and a networkx form")
    if networkx and not sg.goals:
        return SearchResult(Status.UNSOLVABLE, [], name, hname, time.perf_counter() - t0,
                            f"no goal state is reachable (the graph has {sg.num_states:,} safe "
                            f"state{'' if sg.num_states == 1 else 's'})")
    excluded = frozenset(excluded)
    no_memory = False
    try:
        h = _heuristic(sg, hname, "node" if networkx else "batch", heuristics)
        if networkx:
            import networkx as nx

            try:
                path = spec.run(sg, excluded, h)[:-1]  # the last edge goes to the sink
            except nx.NetworkXNoPath:
                raise NoPlan("every path to a goal state uses an excluded edge") from None
        else:
            path = spec.compact(sg, excluded, h)
    except NoPlan as e:
        return SearchResult(Status.UNSOLVABLE, [], name, hname, time.perf_counter() - t0, str(e))
    except MemoryError:  # the search's own arrays, heap or heuristic (the graph's growth says so itself)
        no_memory = True  # raised below, once the frames holding the memory are freed
    if no_memory:
        raise out_of_memory(sg, f"searching the state graph with {name}")
    steps = []
    for u, v in zip(path[:-1], path[1:]):
        k, cost = best_edge(sg, u, v, excluded)
        steps.append(Step(u, v, k, cost))
    _check_total(sg, steps)
    return SearchResult(Status.SOLVED, steps, name, hname, time.perf_counter() - t0)


def _check_total(sg: StateGraph, steps: list[Step]) -> None:
    """Refuse a plan whose total cost is beyond 2**62, the 64-bit bound every cost and value keeps."""
    total = sum(s.cost for s in steps)
    if total > V.SAFE_LIMIT:
        dearest = max(steps, key=lambda s: s.cost)
        a = sg.action(dearest.index)
        blamed, grounder = _blamed_total(sg, steps)
        if blamed:  # the problem's line: the domain's costs are fine with a smaller number
            raise LimitExceeded(f"the problem's {grounder.given(blamed)} make{'s' * (len(blamed) == 1)} the plan "
                                f"found cost {total:,} in total ({plural(len(steps), 'step')}; {a.label} costs "
                                f"{dearest.cost:,}), beyond the limit of 2**62 = {V.SAFE_LIMIT:,}",
                                "give a smaller value: costs and plan totals are integers kept exact in 64 bits",
                                grounder.blamed_loc(blamed[0]))
        raise LimitExceeded(f"the plan found costs {total:,} in total ({plural(len(steps), 'step')}; {a.label} costs "
                            f"{dearest.cost:,}), beyond the limit of 2**62 = {V.SAFE_LIMIT:,}",
                            "costs and plan totals are integers kept exact in 64 bits: scale the costs down",
                            sg.task.domain.actions[a.name].loc or sg.location)


def _blamed_total(sg: StateGraph, steps: list[Step]):
    """The problem's numbers or init values the plan's total is beyond 2**62 by (see ``blamed_total``), and
    the grounder that tells them; ([], None) when the domain's costs are past it whatever the problem gives."""
    from tamp.task.ground import _Grounder  # a refusal's message only: the grounder is not needed otherwise

    task = sg.task
    try:
        grounder = _Grounder(task.domain, task.problem)
        costs = []
        for s in steps:
            a = sg.action(s.index)
            schema = task.domain.actions[a.name]
            costs.append((schema.cost, dict(zip((p.name for p in schema.parameters), a.args))))
        return grounder.blamed_total(costs, lambda t: t <= V.SAFE_LIMIT), grounder
    except Exception:  # noqa: BLE001 - only a question asked for a message: no answer, the domain's line
        return [], None


def _heuristic(sg: StateGraph, hname: str | None, form: str, cache: dict | None):
    """The named heuristic, per node or per batch, built once per graph when a cache is given."""
    if hname is None:
        return None
    key = (hname, form)
    if cache is not None and key in cache:
        return cache[key]
    spec = HEURISTICS[hname]
    h = spec.make(sg) if form == "node" else spec.batch(sg)
    if cache is not None:
        cache[key] = h
    return h
