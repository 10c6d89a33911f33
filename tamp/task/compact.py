"""Shortest paths on the graph's arrays, without networkx.

Large graphs are searched here: the built edges, minus the hidden ones, go
into a ``scipy.sparse`` CSR matrix and ``scipy.sparse.csgraph.dijkstra``
(compiled code) computes every distance from the initial state. That is
about two orders of magnitude faster than networkx's pure-Python Dijkstra on a
million edges, and the matrix costs 12 bytes an edge instead of networkx's
few hundred. csgraph keeps explicitly stored zeros as edges, so zero-cost
actions are fine; parallel edges are kept, and relaxation takes the cheapest.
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
    src, dst, act, _cost = sg.edge_arrays()
    out = []
    for u, v, k in excluded:
        if 0 <= u < sg.num_states and sg.expanded[u]:
            for e in sg.out_edges(u):
                if dst[e] == v and act[e] == k:
                    out.append(e)
    return np.array(sorted(out), np.int64)


def distances(sg: StateGraph, hidden: np.ndarray, unit: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Cost (or, if ``unit``, step count) from the initial state to every built state, and predecessors."""
    import scipy.sparse as sp  # imported here: small puzzles never pay for it
    from scipy.sparse.csgraph import dijkstra

    n = sg.num_states
    first, count = sg.edge_ranges()
    src, dst, _act, cost = sg.edge_arrays()
    perm = ranges(first, count.astype(np.int64))  # edges grouped by source, in state order
    count = count.astype(np.int64)
    if len(hidden):
        keep = np.ones(len(src), bool)
        keep[hidden] = False
        perm = perm[keep[perm]]
        np.subtract.at(count, src[hidden], 1)
    indptr = np.zeros(n + 1, np.int64)
    np.cumsum(count, out=indptr[1:])
    data = np.ones(len(perm)) if unit else cost[perm].astype(np.float64)
    m = sp.csr_matrix((data, dst[perm], indptr), shape=(n, n))
    dist, pred = dijkstra(m, directed=True, indices=0, return_predecessors=True)
    return dist, pred


def best_edge(sg: StateGraph, u: int, v: int, excluded: Collection[Edge]) -> tuple[int, float]:
    """The cheapest visible action from u to v (ties: the lowest action index), and its cost."""
    options = sorted((c, k) for t, k, c in sg.successors(u) if t == v and (u, v, k) not in excluded)
    return options[0][1], options[0][0]


def path_to(pred: np.ndarray, target: int) -> list[int]:
    """States from the initial state to ``target`` along the predecessor tree."""
    path = [target]
    while path[-1] != 0:
        path.append(int(pred[path[-1]]))
    return path[::-1]
