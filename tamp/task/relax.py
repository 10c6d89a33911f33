"""Delete-relaxation costs (hmax, hadd, hFF) for a whole batch of states at once.

The relaxed cost of a fact is the least fixpoint of
``cost(f) = min over actions adding f of (c(a) + combine over pre(a) of cost(p))``
with ``combine`` max (hmax) or sum (hadd). Instead of a generalised Dijkstra
per state in Python, the equations are iterated Bellman-Ford style on a
(states x facts) cost matrix: one iteration is two gathers and two
reductions over padded index tables, so a batch of states costs a few numpy
calls per iteration. hFF then extracts a relaxed plan from hadd's cheapest
supporters, also for the whole batch. Only positive preconditions and goal
facts count, and state-dependent costs count as 0 (the relaxation stays a
lower bound for hmax).

Costs are integers. The matrices are float64, exact while every value
hmax can take (at most the facts plus one times the largest cost) is below
2**53; for larger costs they hold Python integers (object arrays: slower,
exact), so hmax stays admissible and consistent however large the costs.
A float64 value below 2**53 is always exact (a sum that rounds is already
above it, and so is everything built on it), so the float form's hadd and
hFF are exact wherever they are below 2**53 too.
"""

from __future__ import annotations

import numpy as np

from tamp.task import vec as V
from tamp.task.ground import Task

FLOAT_EXACT = 2**53  # float64 holds every integer below it exactly
from tamp.task.successors import bits_of


def _padded(lists: list[list[int]], fill: int) -> np.ndarray:
    width = max((len(x) for x in lists), default=0)
    out = np.full((len(lists), max(width, 1)), fill, np.int64)
    for i, x in enumerate(lists):
        out[i, : len(x)] = x
    return out


class Relaxation:
    """The grounded task's delete relaxation as index tables."""

    def __init__(self, task: Task):
        self.F, self.A = F, A = len(task.facts), len(task.actions)
        self.pre = _padded([list(a.pos) for a in task.actions], F)  # column F is a free dummy fact
        costs = [a.static_cost if a.static_cost is not None else 0 for a in task.actions]
        self.exact = (F + 2) * max(costs, default=0) >= FLOAT_EXACT  # float64 could round: Python integers
        self.dtype = object if self.exact else np.float64
        self.cost = np.empty(A, self.dtype)
        self.cost[:] = costs
        achievers: list[list[int]] = [[] for _ in range(F)]
        for a in task.actions:
            for f in a.add:
                achievers[f].append(a.index)
        self.ach = _padded(achievers, A)  # column A of the action costs is +inf: no achiever
        pos, _neg, _rest = V.literals(task.goal) if not isinstance(task.goal, bool) else ([], [], True)
        self.goal = np.array(sorted(set(pos)), np.int64)
        per_state = A * self.pre.shape[1] + F * self.ach.shape[1] + F
        self.chunk = max(1, 4_000_000 // max(per_state, 1))

    def fixpoint(self, W: np.ndarray, combine: str) -> tuple[np.ndarray, np.ndarray]:
        """Fact costs (states x F+1, the dummy last) and action costs (states x A+1, the dummy last)."""
        b = W.shape[0]
        C = np.full((b, self.F + 1), np.inf, self.dtype)
        C[:, : self.F][bits_of(W, self.F).astype(bool)] = 0
        C[:, self.F] = 0
        pc = np.full((b, self.A + 1), np.inf, self.dtype)
        for _ in range(self.F + 1):
            gathered = C[:, self.pre]
            pc[:, : self.A] = (gathered.max(axis=2) if combine == "max" else gathered.sum(axis=2)) + self.cost
            new = np.minimum(C[:, : self.F], pc[:, self.ach].min(axis=2))
            if np.array_equal(new, C[:, : self.F]):
                break
            C[:, : self.F] = new
        return C, pc

    def hmax(self, W: np.ndarray) -> np.ndarray:
        return self._chunked(W, lambda w: self._goal_cost(self.fixpoint(w, "max")[0], "max"))

    def hadd(self, W: np.ndarray) -> np.ndarray:
        return self._chunked(W, lambda w: self._goal_cost(self.fixpoint(w, "sum")[0], "sum"))

    def hff(self, W: np.ndarray) -> np.ndarray:
        return self._chunked(W, self._ff)

    def _chunked(self, W: np.ndarray, fn) -> np.ndarray:
        if not len(self.goal):
            return np.zeros(W.shape[0], self.dtype)
        return np.concatenate([fn(W[lo: lo + self.chunk]) for lo in range(0, W.shape[0], self.chunk)] or
                              [np.zeros(0, self.dtype)])

    def _goal_cost(self, C: np.ndarray, combine: str) -> np.ndarray:
        g = C[:, self.goal]
        return g.max(axis=1) if combine == "max" else g.sum(axis=1)

    def _ff(self, W: np.ndarray) -> np.ndarray:
        """The cost of a relaxed plan made of hadd's cheapest supporters (Hoffmann and Nebel)."""
        b = W.shape[0]
        C, pc = self.fixpoint(W, "sum")
        true = np.zeros((b, self.F + 1), bool)
        true[:, : self.F] = bits_of(W, self.F).astype(bool)
        true[:, self.F] = True
        best = np.argmin(pc[:, self.ach], axis=2)  # ties: the lowest action index
        support = self.ach[np.arange(self.F)[None, :], best]  # (states x F); A where none
        h = np.zeros(b, self.dtype)
        h[~np.asarray(C[:, self.goal] != np.inf, bool).all(axis=1)] = np.inf
        need = np.zeros((b, self.F + 1), bool)
        need[:, self.goal] = True
        need &= ~true
        done = np.zeros_like(need)
        in_plan = np.zeros((b, self.A + 1), bool)
        while need.any():
            rows, facts = np.nonzero(need)
            done[rows, facts] = True
            acts = support[rows, facts]
            in_plan[rows, acts] = True
            need[:] = False
            pre = self.pre[np.minimum(acts, self.A - 1)] if self.A else np.zeros((0, 1), np.int64)
            pre[acts == self.A] = self.F  # an unreachable fact needs nothing more (h is inf anyway)
            need[np.repeat(rows, pre.shape[1]), pre.ravel()] = True
            need &= ~true & ~done
        finite = np.asarray(h != np.inf, bool)
        h[finite] = (in_plan[finite, : self.A] * self.cost).sum(axis=1)
        return h
