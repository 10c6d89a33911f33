"""The reachable safe state graph, as a networkx MultiDiGraph.

States are packed rows: the fluent facts as uint64 bit words followed by the
numeric values. The builder expands states breadth-first in batches: one
batch tests every grounded action's literal precondition with a few numpy
bit operations, evaluates the remaining conditions, effects, costs and
safety constraints vectorised, and only the deduplication of successors is a
Python loop. Nodes are state ids (0 is the initial state, ids follow
discovery order); an edge is keyed by its grounded action's index.

Every goal state also has a zero-cost edge to the sink node ``GOAL``, so the
searches need a single target; exports leave the sink out.
"""

from __future__ import annotations

import logging
import time
from collections import Counter
from dataclasses import dataclass, field

import networkx as nx
import numpy as np

from tamp.errors import InputError, LimitExceeded, Location
from tamp.task import vec as V
from tamp.task.ground import GroundAction, Task, fmt_atom

log = logging.getLogger(__name__)

GOAL = -1  # the sink node every goal state points to
DEFAULT_MAX_STATES = 1_000_000


@dataclass
class StateGraph:
    """The graph plus what is needed to read its nodes back as states."""

    task: Task
    graph: nx.MultiDiGraph
    rows: np.ndarray  # (states, words + variables) uint64
    goals: list[int]
    init_violations: list[str] = field(default_factory=list)
    pruned: Counter = field(default_factory=Counter)  # unsafe transitions per constraint
    seconds: float = 0.0
    num_edges: int = 0  # transitions between states (the sink's edges not counted)

    @property
    def num_states(self) -> int:
        return self.rows.shape[0]

    def words(self, node: int) -> np.ndarray:
        return self.rows[node, : self.task.words]

    def values(self, node: int) -> np.ndarray:
        return self.rows[node, self.task.words:].view(np.int64)

    def describe(self, node: int) -> str:
        return self.task.describe(self.words(node), self.values(node))

    def true_facts(self, node: int) -> list[tuple]:
        w = self.words(node)
        return [f for i, f in enumerate(self.task.facts) if int(w[i // 64]) >> (i % 64) & 1]

    def action(self, key: int) -> GroundAction:
        return self.task.actions[key]

    def state_edges(self):
        """Edges between states (the sink's edges left out): (u, v, action index, cost)."""
        for u, v, k, d in self.graph.edges(keys=True, data=True):
            if v != GOAL:
                yield u, v, k, d["cost"]


class _ConditionGroup:
    """Grounded actions whose residual conditions share one shape."""

    def __init__(self, key: tuple, members: list[tuple[int, list]]):
        self.fn = V.compile_template(key)
        self.kinds = [kind for kind, _ in members[0][1]]
        self.params = np.array([[v for _, v in leaves] for _, leaves in members], np.int64).reshape(
            len(members), len(self.kinds))
        self.actions = np.array([a for a, _ in members], np.int64)

    def evaluate(self, W: np.ndarray, N: np.ndarray, s: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """The condition for state rows ``s`` under the members ``rows`` (pairwise)."""
        leaves = []
        for k, kind in enumerate(self.kinds):
            p = self.params[rows, k]
            if kind == "f":
                bits = W[s, p >> 6] >> (p & 63).astype(np.uint64)
                leaves.append((bits & np.uint64(1)).astype(bool))
            elif kind == "v":
                leaves.append(N[s, p])
            else:
                leaves.append(p)
        return np.broadcast_to(self.fn(leaves), s.shape)


class _Compiled:
    """The task's actions as arrays and closures, ready for batches."""

    def __init__(self, task: Task):
        w, nv, A = task.words, len(task.variables), len(task.actions)
        self.w, self.nv = w, nv
        self.pos = np.zeros((A, w), np.uint64)
        self.neg = np.zeros((A, w), np.uint64)
        self.add = np.zeros((A, w), np.uint64)
        self.keep = np.full((A, w), np.iinfo(np.uint64).max, np.uint64)
        self.delta = np.zeros((A, max(nv, 1)), np.int64)
        self.assign_mask = np.zeros((A, max(nv, 1)), bool)
        self.assign_val = np.zeros((A, max(nv, 1)), np.int64)
        self.cost = np.zeros(A, np.float64)
        self.labels = [a.label for a in task.actions]
        self.variables = [fmt_atom(v) for v in task.variables]
        self.location = Location(task.problem.file) if task.problem.file else None
        self.locations = [task.domain.actions[a.name].loc for a in task.actions]
        shapes: dict[tuple, list[tuple[int, list]]] = {}
        self.dynamic: list[tuple[int, list, list, V.Vec | None]] = []  # per action: assigns, changes, cost
        for a in task.actions:
            i = a.index
            self.pos[i] = V.fact_mask(a.pos, w)
            self.neg[i] = V.fact_mask(a.neg, w)
            self.add[i] = V.fact_mask(a.add, w)
            self.keep[i] = ~V.fact_mask(a.delete, w)
            if a.condition is not True:
                key, leaves = V.template(a.condition)
                shapes.setdefault(key, []).append((i, leaves))
            dyn_assign, dyn_change = [], []
            for j, val in a.assign:
                if V.is_const(val):
                    self.assign_mask[i, j] = True
                    self.assign_val[i, j] = val
                else:
                    dyn_assign.append((j, V.compile_vec(val)))
            for j, val in a.change:
                if V.is_const(val):
                    self.delta[i, j] = val
                else:
                    dyn_change.append((j, V.compile_vec(val)))
            dyn_cost = None
            if V.is_const(a.cost):
                self.cost[i] = a.cost
            else:
                dyn_cost = V.compile_vec(a.cost)
            if dyn_assign or dyn_change or dyn_cost is not None:
                self.dynamic.append((i, dyn_assign, dyn_change, dyn_cost))
        self.groups = [_ConditionGroup(key, members) for key, members in shapes.items()]
        self.group_of = np.full(max(A, 1), -1, np.int64)  # action -> (group, row in group)
        self.group_row = np.zeros(max(A, 1), np.int64)
        for gi, g in enumerate(self.groups):
            self.group_of[g.actions] = gi
            self.group_row[g.actions] = np.arange(len(g.actions))
        self.any_assign = bool(self.assign_mask.any())
        self.constraints = [(name, V.compile_vec(f)) for name, f in task.constraints]
        self.goal = V.compile_vec(task.goal)
        # batch size: keep the (batch x actions) boolean matrices around a few MB
        self.batch = int(max(16, min(4096, 4_000_000 // max(A, 1))))


class _Store:
    """Growing row storage with a dict from row bytes to state id."""

    def __init__(self, width: int, location=None):
        self.location = location  # the problem file, for the limit error
        self.rows = np.zeros((1024, width), np.uint64)
        self.n = 0
        self.index: dict[bytes, int] = {}
        self.width = width

    def add_rows(self, new: np.ndarray, max_states: int, expanded: int) -> np.ndarray:
        """Ids of ``new``'s rows, inserting unseen ones in order."""
        keys = np.ascontiguousarray(new).view(np.dtype((np.void, 8 * self.width))).ravel()
        ids = np.empty(len(keys), np.int64)
        index = self.index
        fresh = []
        for i, k in enumerate(keys.tolist()):
            sid = index.get(k)
            if sid is None:
                sid = self.n + len(fresh)
                index[k] = sid
                fresh.append(i)
            ids[i] = sid
        if fresh:
            m = self.n + len(fresh)
            if m > max_states:
                raise LimitExceeded(
                    f"the state graph has more than {max_states:,} states (after expanding {expanded:,})",
                    "raise --max-states, or add constraints that rule states out", self.location)
            if m > self.rows.shape[0]:
                grown = np.zeros((max(m, 2 * self.rows.shape[0]), self.width), np.uint64)
                grown[: self.n] = self.rows[: self.n]
                self.rows = grown
            self.rows[self.n: m] = new[fresh]
            self.n = m
        return ids


def build_graph(task: Task, max_states: int = DEFAULT_MAX_STATES) -> StateGraph:
    """Breadth-first reachable safe states from the initial state."""
    t0 = time.perf_counter()
    c = _Compiled(task)
    w, nv = c.w, c.nv
    width = w + nv
    init = np.zeros((1, width), np.uint64)
    init[0, :w] = V.fact_mask(task.init_facts, w)
    init[0, w:] = np.array(task.init_values, np.int64).view(np.uint64)
    pruned: Counter = Counter()
    violated = [name for name, f in c.constraints if bool(f(init[:, :w], init[:, w:].view(np.int64))[0])]
    store = _Store(width, Location(task.problem.file) if task.problem.file else None)
    graph = nx.MultiDiGraph()
    if violated:
        log.info("the initial state violates %s", ", ".join(violated))
        return StateGraph(task, graph, store.rows[:0], [], violated, pruned, time.perf_counter() - t0)
    store.add_rows(init, max_states, 0)
    us, vs, ks, costs = [], [], [], []
    head = 0
    while head < store.n:
        lo, hi = head, min(store.n, head + c.batch)
        head = hi
        S = store.rows[lo:hi]
        u, v, k, cost = _expand(c, S, pruned)
        if len(k):
            before = store.n
            ids = store.add_rows(v, max_states, hi)
            if store.n // 100_000 > before // 100_000:
                log.info("... %d states so far (%d expanded)", store.n, hi)
            us.append(u + lo)
            vs.append(ids)
            ks.append(k)
            costs.append(cost)
    n = store.n
    rows = store.rows[:n].copy()
    goal_mask = np.zeros(n, bool)
    for lo in range(0, n, 65536):
        blk = rows[lo: lo + 65536]
        goal_mask[lo: lo + len(blk)] = c.goal(blk[:, :w], blk[:, w:].view(np.int64))
    goals = np.flatnonzero(goal_mask).tolist()
    graph.add_nodes_from(range(n))
    if us:
        U, Vv, K, C = (np.concatenate(x) for x in (us, vs, ks, costs))
        add_edge = graph.add_edge  # a direct loop is about twice as fast as add_edges_from
        for a, b, key, x in zip(U.tolist(), Vv.tolist(), K.tolist(), C.tolist()):
            add_edge(a, b, key, cost=x)
    graph.add_node(GOAL)
    graph.add_edges_from((g, GOAL, -1, {"cost": 0.0}) for g in goals)
    sg = StateGraph(task, graph, rows, goals, [], pruned, time.perf_counter() - t0, sum(map(len, ks)))
    log.info("state graph: %d states, %d edges, %d goal states in %.3f s", n, sg.num_edges, len(goals), sg.seconds)
    return sg


def _expand(c: _Compiled, S: np.ndarray, pruned: Counter):
    """Successors of a batch: (source row, successor rows, action, cost) of the safe ones."""
    w = c.w
    W = S[:, :w]
    N = S[:, w:].view(np.int64)
    ok = np.ones((S.shape[0], c.pos.shape[0]), bool)
    for j in range(w):
        col = W[:, j: j + 1]
        ok &= (col & c.pos[:, j]) == c.pos[:, j]
        ok &= (col & c.neg[:, j]) == 0
    si, ai = np.nonzero(ok)
    if c.groups and len(si):
        keep = np.ones(len(si), bool)
        gid = c.group_of[ai]
        for gi, group in enumerate(c.groups):
            sel = np.flatnonzero(gid == gi)
            if len(sel):
                keep[sel] = group.evaluate(W, N, si[sel], c.group_row[ai[sel]])
        si, ai = si[keep], ai[keep]
    if not len(si):
        return si, S[:0], ai, np.zeros(0)
    newW = (W[si] & c.keep[ai]) | c.add[ai]
    newN = N[si] + c.delta[ai, : c.nv]
    if c.any_assign:
        newN = np.where(c.assign_mask[ai, : c.nv], c.assign_val[ai, : c.nv], newN)
    cost = c.cost[ai].copy()
    if len(c.dynamic):
        _apply_dynamic(c, W, N, si, ai, newN, cost)
    if c.nv:
        _check_range(c, newN)
    safe = np.ones(len(si), bool)
    for name, f in c.constraints:
        viol = f(newW, newN) & safe
        nviol = int(viol.sum())
        if nviol:
            pruned[name] += nviol
            safe &= ~viol
    new = np.concatenate([newW, newN.view(np.uint64)], axis=1) if c.nv else newW
    return si[safe], new[safe], ai[safe], cost[safe]


def _apply_dynamic(c: _Compiled, W, N, si, ai, newN, cost) -> None:
    """Effects and costs that depend on the state, per action (they are rare)."""
    for a, dyn_assign, dyn_change, dyn_cost in c.dynamic:
        sel = np.flatnonzero(ai == a)
        if not len(sel):
            continue
        Wp, Np = W[si[sel]], N[si[sel]]
        for j, f in dyn_assign:
            newN[sel, j] = f(Wp, Np)
        for j, f in dyn_change:
            newN[sel, j] += f(Wp, Np)
        if dyn_cost is not None:
            cv = np.asarray(dyn_cost(Wp, Np), dtype=np.float64)
            if (cv < 0).any():
                raise InputError(f"{c.labels[a]} has a negative cost in some state", "costs must be >= 0",
                                 c.locations[a])
            cost[sel] = cv


def _check_range(c: _Compiled, newN: np.ndarray) -> None:
    """Stop before numeric state leaves the range in which int64 arithmetic cannot wrap."""
    big = np.abs(newN) > V.VALUE_LIMIT
    if big.any():
        row, col = np.argwhere(big)[0]
        raise LimitExceeded(f"the numeric state variable {c.variables[col]} would reach {int(newN[row, col]):,}, "
                            f"beyond +-{V.VALUE_LIMIT:,}", "bound it with a precondition or a constraint",
                            c.location)
