"""A search tree over a preallocated, growing array, with wrap-aware neighbour queries.

A nearest-neighbour query goes to the compiled KD-tree (``_nearest.c``, the
same answers in about a microsecond at any size) where it is built and the
space has at most ``COMPILED_MAX_DIM`` joints, else to
``Neighbours`` (a linear scan for small trees, a periodic KD-tree past
``kd_from_dim`` nodes: 4,000 to 64,000, by the dimension and whether targets
are asked in blocks). Radius queries (RRT*) always go to ``Neighbours``.
Nodes can be marked dead (a lazily found bad edge): they stay in the arrays
but are never returned by a query again.

Each node is kept twice: in ``cols`` (joints x nodes, the scan's layout;
``q`` is the same memory seen as rows) and in ``rows`` as a list of Python
floats, which the planners step from without making small arrays.
"""

from __future__ import annotations


from typing import Callable

import numpy as np

from tamp.motion.planners.ahead import AHEAD_DIMS, Ahead
from tamp.motion.planners.neighbours import COMPILED_MAX_DIM, Neighbours, compiled_kdtree
from tamp.motion.space import JointSpace

__all__ = ["Tree"]



class Tree:
    """Nodes (configurations), parent links, and optional per-node cost."""

    def __init__(self, space: JointSpace, capacity: int = 256, kd_from: int | None = None,
                 seconds_left: Callable[[], float] | None = None, blocks: bool = False,
                 compiled: bool | None = None) -> None:
        """``blocks``: the caller asks its targets in blocks (``nearest_of``), so the KD-tree pays sooner.
        ``compiled``: nearest neighbours from the compiled KD-tree where it is built: None, with at most
        ``COMPILED_MAX_DIM`` joints (where it pays); True, with any number (benchmarks/nn.py); False, never."""
        self.space = space
        self.cols = np.empty((space.dim, capacity))  # nodes as columns: the neighbour scan's layout
        self.q = self.cols.T  # the same memory as rows (one write per node)
        self.rows: list[list[float]] = []  # the same nodes as lists of floats
        self.parent = np.full(capacity, -1, dtype=np.int64)
        self.cost = np.zeros(capacity)
        self.n = 0
        self._dead: np.ndarray | None = None
        self._ndead = 0  # dead nodes (kill_subtree)
        self._index = Neighbours(space, kd_from, seconds_left, blocks)
        # Targets known ahead, answered a window at a time, where that is exactly the scan (see ahead.py).
        self._ahead = Ahead() if space.dim in AHEAD_DIMS and space.l1 and bool(space.continuous.all()) else None
        self._exact = self._new_exact(space.dim <= COMPILED_MAX_DIM if compiled is None else compiled)

    def _new_exact(self, use: bool):
        """An empty compiled KD-tree for this space if ``use`` and it is built, else None."""
        kd = compiled_kdtree() if use else None
        return None if kd is None else kd(self.space.continuous.tolist(), self.space.l1)

    def _exact_kill(self, dead: np.ndarray) -> None:
        """The compiled KD-tree, synced, never answers the nodes of the mask ``dead`` (over the first n)."""
        self._exact.sync(self.rows, self.n)
        for j in np.flatnonzero(dead).tolist():
            self._exact.kill(j)

    def __getstate__(self) -> dict:
        """For copy and pickle: the compiled KD-tree is left out and built again from ``rows`` (and the dead)."""
        state = self.__dict__.copy()
        state["_exact"] = self._exact is not None
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._exact = self._new_exact(state["_exact"])
        if self._exact is not None and self._dead is not None:
            self._exact_kill(self._dead[: self.n])

    def __len__(self) -> int:
        return self.n

    @property
    def alive(self) -> int:
        return self.n - self._ndead

    def add(self, q: np.ndarray | list[float], parent: int = -1, cost: float = 0.0) -> int:
        """Append a node (an array, or a list of floats that the tree then keeps as its row) and return its index."""
        if self.n == len(self.q):
            grow = len(self.q)
            self.cols = np.concatenate((self.cols, np.empty_like(self.cols)), axis=1)
            self.q = self.cols.T
            self.parent = np.concatenate((self.parent, np.full(grow, -1, dtype=np.int64)))
            self.cost = np.concatenate((self.cost, np.zeros(grow)))
            if self._dead is not None:
                self._dead = np.concatenate((self._dead, np.zeros(grow, dtype=bool)))
        i = self.n
        row = q if type(q) is list else np.asarray(q, dtype=float).tolist()
        self.q[i] = row
        self.rows.append(row)
        self.parent[i] = parent
        self.cost[i] = cost
        self.n += 1
        return i

    @property
    def compiled(self) -> bool:
        """Whether nearest neighbours come from the compiled KD-tree."""
        return self._exact is not None

    def _exact_nearest(self, row: list[float]) -> int:
        exact = self._exact
        exact.sync(self.rows, self.n)
        i = exact.nearest(row)
        if i < 0:
            self._no_live_node()
        return i

    def _require_live(self) -> None:
        """numpy's paths: a query of a tree with no live node is an error, as the kernel's -1 is."""
        if not self.n or self._dead is not None and self._ndead >= self.n:
            self._no_live_node()

    def _no_live_node(self) -> None:
        raise ValueError(f"no nearest node: every one of the tree's {self.n} nodes is dead" if self.n else
                         "no nearest node: the tree is empty")

    def nearest(self, q: np.ndarray | list[float]) -> int:
        """The nearest live node to q (an array, a list or a tuple of joint values)."""
        if self._exact is not None:
            return self._exact_nearest(q if type(q) is list else np.asarray(q, dtype=float).tolist())
        if type(q) is not np.ndarray:
            q = np.asarray(q, dtype=float)
        self._require_live()
        index = self._index
        if self._dead is None and self.n < index.kd_from:  # the common case: a small tree, one scan
            return index.scan_index(self.cols[:, :self.n], q)
        return index.nearest(self.q, self.cols, self.n, self._dead, q)

    def nearest_of(self, block: np.ndarray, k: int, row: list[float] | None = None) -> int:
        """``nearest(block[k])``, for a caller that asks for the rows of ``block`` in order (a sampler's block):
        past the KD-tree's crossover the whole rest of the block is answered in one call. Same answer.
        ``row``: ``block[k]`` as a list, if at hand."""
        if self._exact is not None:
            return self._exact_nearest(block[k].tolist() if row is None else row)
        self._require_live()
        index = self._index
        if self.n < index.kd_from:
            if self._ahead is not None:  # dead nodes too, scored -inf: the nearest live node, the first of ties
                return self._ahead.nearest(self.cols, self.rows, self.n, block, k, 1, row, self._dead)
            if self._dead is None:
                return index.scan_index(self.cols[:, :self.n], block[k])
        return index.nearest_of(self.q, self.cols, self.n, self._dead, block, k, self.rows, row)

    def nearest_ahead(self, block: np.ndarray, k: int, stride: int, row: list[float] | None = None) -> int:
        """``nearest(block[k])`` for a caller that asks for every ``stride``-th row of ``block`` in order
        (rrt-connect's two trees take turns): a window of them answered at once where that is exact.
        ``row``: ``block[k]`` as a list, if at hand."""
        if self._exact is not None:
            return self._exact_nearest(block[k].tolist() if row is None else row)
        self._require_live()
        if self._ahead is not None and self._dead is None and self.n < self._index.kd_from:
            return self._ahead.nearest(self.cols, self.rows, self.n, block, k, stride, row)
        return self.nearest(block[k])

    def near(self, q: np.ndarray, radius: float) -> np.ndarray:
        """Indices of live nodes within radius of q, nearest first."""
        return self._index.near(self.q, self.cols, self.n, self._dead, q, radius)

    def path_to_root(self, i: int) -> list[int]:
        out = []
        while i >= 0:
            out.append(i)
            i = int(self.parent[i])
        return out[::-1]

    def is_dead(self, i: int) -> bool:
        return self._dead is not None and bool(self._dead[i])

    def subtree(self, i: int) -> np.ndarray:
        """Mask of node i and its descendants (parents may have higher indices after a rewire or a repair)."""
        mask = np.zeros(self.n, dtype=bool)
        mask[i] = True
        parents = self.parent[: self.n]
        while True:
            new = (parents >= 0) & mask[np.maximum(parents, 0)] & ~mask
            if not new.any():
                return mask
            mask |= new

    def repair_parent(self, i: int, radius: float, ok: Callable[[int, int], bool], cost: bool = False,
                      tries: int = 4) -> int:
        """A new parent for node i, whose edge from its parent was found bad (lazily, by certification), or -1.

        The live nodes within ``radius`` of i, outside i's subtree and other than its parent, nearest first
        (``cost``: cheapest cost-to-come through them first, RRT*'s order), up to ``tries`` of them, each
        asked ``ok(j, i)`` (the motion j -> i valid and certified). The subtree keeps its nodes instead of dying.
        """
        near = self.near(self.q[i], radius)
        if not near.size:
            return -1
        below = self.subtree(i)
        near = near[~below[near] & (near != self.parent[i])]
        if cost and near.size:
            near = near[np.argsort(self.cost[near] + self.space._distances(self.q[i], self.q[near]), kind="stable")]
        for j in near[:tries].tolist():
            if ok(j, i):
                return j
        return -1

    def kill_subtree(self, i: int) -> None:
        """Mark node i and every descendant dead (their edge to the tree was bad)."""
        if self._dead is None:
            self._dead = np.zeros(len(self.q), dtype=bool)
        dead = self._dead
        before = dead[: self.n].copy()
        dead[i] = True
        changed = True
        parents = self.parent[: self.n]
        while changed:  # parents may have higher indices after RRT* rewiring
            has_dead_parent = (parents >= 0) & dead[np.maximum(parents, 0)]
            new = has_dead_parent & ~dead[: self.n]
            changed = bool(new.any())
            dead[: self.n] |= new
        self._ndead = int(dead[: self.n].sum())
        if self._exact is not None:
            self._exact_kill(dead[: self.n] & ~before)
        self._index.invalidate()
        if self._ahead is not None:
            self._ahead.reset()
