"""A search tree over a preallocated, growing array, with wrap-aware neighbour queries.

Nearest-neighbour search is one vectorised pass over the array (differences
wrapped on continuous joints), which for the trees these planners grow (up
to tens of thousands of nodes) beats maintaining a kd-tree from Python.
Nodes can be marked dead (a lazily found bad edge): they stay in the
arrays but are never returned by a query again.
"""

from __future__ import annotations

import math

import numpy as np

from tamp.motion.space import JointSpace

__all__ = ["Tree"]

TWO_PI = 2.0 * math.pi


class Tree:
    """Nodes (configurations), parent links, and optional per-node cost."""

    def __init__(self, space: JointSpace, capacity: int = 256) -> None:
        self.space = space
        self.q = np.empty((capacity, space.dim))
        self.parent = np.full(capacity, -1, dtype=np.int64)
        self.cost = np.zeros(capacity)
        self.n = 0
        self._dead: np.ndarray | None = None
        self._cont = space.continuous
        self._all_cont = bool(space.continuous.all())
        self._any_cont = bool(space.continuous.any())

    def __len__(self) -> int:
        return self.n

    @property
    def alive(self) -> int:
        return self.n if self._dead is None else int(self.n - self._dead[: self.n].sum())

    def add(self, q: np.ndarray, parent: int = -1, cost: float = 0.0) -> int:
        if self.n == len(self.q):
            grow = len(self.q)
            self.q = np.concatenate((self.q, np.empty_like(self.q)))
            self.parent = np.concatenate((self.parent, np.full(grow, -1, dtype=np.int64)))
            self.cost = np.concatenate((self.cost, np.zeros(grow)))
            if self._dead is not None:
                self._dead = np.concatenate((self._dead, np.zeros(grow, dtype=bool)))
        i = self.n
        self.q[i] = q
        self.parent[i] = parent
        self.cost[i] = cost
        self.n += 1
        return i

    def _sq_dists(self, q: np.ndarray) -> np.ndarray:
        d = self.q[: self.n] - q
        if self._all_cont:
            d += math.pi
            np.remainder(d, TWO_PI, out=d)
            d -= math.pi
        elif self._any_cont:
            c = self._cont
            d[:, c] = (d[:, c] + math.pi) % TWO_PI - math.pi
        sq = np.einsum("ij,ij->i", d, d)
        if self._dead is not None:
            sq[self._dead[: self.n]] = np.inf
        return sq

    def nearest(self, q: np.ndarray) -> int:
        return int(self._sq_dists(q).argmin())

    def near(self, q: np.ndarray, radius: float) -> np.ndarray:
        """Indices of live nodes within radius of q, nearest first."""
        sq = self._sq_dists(q)
        idx = np.flatnonzero(sq <= radius * radius)
        return idx[np.argsort(sq[idx], kind="stable")]

    def path_to_root(self, i: int) -> list[int]:
        out = []
        while i >= 0:
            out.append(i)
            i = int(self.parent[i])
        return out[::-1]

    def is_dead(self, i: int) -> bool:
        return self._dead is not None and bool(self._dead[i])

    def kill_subtree(self, i: int) -> None:
        """Mark node i and every descendant dead (their edge to the tree was bad)."""
        if self._dead is None:
            self._dead = np.zeros(len(self.q), dtype=bool)
        dead = self._dead
        dead[i] = True
        changed = True
        parents = self.parent[: self.n]
        while changed:  # parents may have higher indices after RRT* rewiring
            has_dead_parent = (parents >= 0) & dead[np.maximum(parents, 0)]
            new = has_dead_parent & ~dead[: self.n]
            changed = bool(new.any())
            dead[: self.n] |= new
