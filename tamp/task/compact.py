"""Shortest paths on the graph's arrays, without networkx.

Large graphs are searched here, on the built edges minus the hidden ones in
CSR form (row pointers, targets). When every action costs the same, distances
are breadth-first levels computed a whole level at a time with array
operations. Otherwise ``scipy.sparse.csgraph.dijkstra`` (compiled code)
computes every distance from the initial state: about two orders of
magnitude faster than networkx's pure-Python Dijkstra on a million edges,
and its matrix costs 12 bytes an edge instead of networkx's few hundred.
csgraph keeps explicitly stored zeros as edges, so zero-cost actions are
fine; parallel edges are kept, and relaxation takes the cheapest.

Costs are integers and answers must be exact. csgraph computes in float64,
which is exact for integers below 2**53: it is used while the states times
the largest cost stay below that (every distance and every sum it forms
does). Beyond, the distances are computed in Python integers (a heap-based
Dijkstra, slower, exact), as an array of Python ints and ``inf``.
"""

from __future__ import annotations

from collections.abc import Collection

import numpy as np

from tamp.task.graph import StateGraph
from tamp.task.successors import ranges

Edge = tuple[int, int, int]


def hidden_edges(sg: StateGraph, excluded: Collection[Edge]) -> np.ndarray:
    """Positions in ``sg.edge_arrays()`` of the excluded edges that are built."""
    if not excluded:
        return np.zeros(0, np.int64)
    dst, act = sg.targets(), sg._act.view()
    out = []
    for u, v, k in excluded:
        if 0 <= u < sg.num_states and sg.expanded[u]:
            for e in sg.out_edges(u):
                if dst[e] == v and act[e] == k:
                    out.append(e)
    return np.array(sorted(out), np.int64)


FLOAT_EXACT = 2**53  # float64 holds every integer below it exactly


def exact_in_float(sg: StateGraph, unit: bool = False) -> bool:
    """Whether every distance (and every sum a Dijkstra forms) on the built graph is an integer below 2**53."""
    return unit or (sg.num_states + 1) * sg.max_cost < FLOAT_EXACT


def distances(sg: StateGraph, hidden: np.ndarray, unit: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Cost (or, if ``unit``, step count) from the initial state to every built state, and predecessors.

    When every step costs the same, this is a breadth-first search by array operations (no
    weights, no scipy); otherwise csgraph's Dijkstra. The distances are float64 (``inf``: not
    reached), exact integers; where float64 could not be exact (``exact_in_float``), an object
    array of Python integers and ``inf``.
    """
    indptr, indices, order = _csr(sg, hidden)
    if not exact_in_float(sg, unit):
        return _exact_dijkstra(sg, indptr, indices, order)
    step = 1 if unit else sg.uniform_cost
    if step is not None:
        levels, pred = _bfs(indptr, indices)
        dist = np.where(levels >= 0, levels * float(step), np.inf)
        return dist, pred
    import scipy.sparse as sp  # imported here: most puzzles never pay for it
    from scipy.sparse.csgraph import dijkstra

    n = sg.num_states
    cost = sg.edge_costs()
    data = (cost if order is None else cost[order]).astype(np.float64)
    m = sp.csr_matrix((data, indices, indptr), shape=(n, n))
    dist, pred = dijkstra(m, directed=True, indices=0, return_predecessors=True)
    return dist, pred


def _exact_dijkstra(sg: StateGraph, indptr, indices, order) -> tuple[np.ndarray, np.ndarray]:
    """Dijkstra in Python integers: distances as an object array (ints, ``inf`` if not reached), predecessors."""
    import heapq

    n = sg.num_states
    cost = sg.edge_costs()
    costs = (cost if order is None else cost[order]).tolist()
    starts, targets = indptr.tolist(), indices.tolist()
    dist: list = [None] * n
    pred = np.full(n, -9999, np.int32)
    heap = [(0, 0, -9999)] if n else []
    while heap:
        d, u, p = heapq.heappop(heap)
        if dist[u] is not None:
            continue
        dist[u] = d
        pred[u] = p
        for e in range(starts[u], starts[u + 1]):
            v = targets[e]
            if dist[v] is None:
                heapq.heappush(heap, (d + costs[e], v, u))
    out = np.empty(n, object)
    out[:] = [np.inf if d is None else d for d in dist]
    return out, pred


def _csr(sg: StateGraph, hidden: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Row pointers and targets with rows in state order, and the edge positions they came from
    (None when the blocks already are in state order, as after a breadth-first build)."""
    n = sg.num_states
    first, count = sg.edge_ranges()
    count = count.astype(np.int64)
    if len(hidden):
        count = count.copy()
        src = sg.sources()[hidden]
        np.subtract.at(count, src, 1)
    indptr = np.zeros(n + 1, np.int64)
    np.cumsum(sg.edge_ranges()[1], out=indptr[1:])
    has = sg.edge_ranges()[1] > 0
    in_order = bool((first[has] == indptr[:-1][has]).all())
    if in_order and not len(hidden):
        return indptr, sg.targets(), None
    order = ranges(first, sg.edge_ranges()[1].astype(np.int64))
    if len(hidden):
        keep = np.ones(sg.num_edges, bool)
        keep[hidden] = False
        order = order[keep[order]]
        indptr[1:] = np.cumsum(count)
    return indptr, sg.targets()[order], order


def _bfs(indptr: np.ndarray, indices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Breadth-first levels from state 0 (-1: unreached) and predecessors (-9999: none, as scipy)."""
    n = len(indptr) - 1
    level = np.full(n, -1, np.int64)
    pred = np.full(n, -9999, np.int32)
    if not n:
        return level, pred
    level[0] = 0
    frontier = np.array([0], np.int64)
    depth = 0
    while len(frontier):
        counts = indptr[frontier + 1] - indptr[frontier]
        targets = indices[ranges(indptr[frontier], counts)]
        sources = np.repeat(frontier, counts)
        new = level[targets] < 0
        targets, sources = targets[new], sources[new]
        fresh, first = np.unique(targets, return_index=True)  # the first edge to reach a state wins
        depth += 1
        level[fresh] = depth
        pred[fresh] = sources[first]
        frontier = fresh.astype(np.int64)
    return level, pred


def best_edge(sg: StateGraph, u: int, v: int, excluded: Collection[Edge]) -> tuple[int, int]:
    """The cheapest visible action from u to v (ties: the lowest action index), and its cost."""
    options = sorted((c, k) for t, k, c in sg.successors(u) if t == v and (u, v, k) not in excluded)
    return options[0][1], options[0][0]


def path_to(pred: np.ndarray, target: int) -> list[int]:
    """States from the initial state to ``target`` along the predecessor tree."""
    path = [target]
    while path[-1] != 0:
        path.append(int(pred[path[-1]]))
    return path[::-1]
