"""The reachable safe state graph, kept in packed numpy arrays.

States are packed rows: the fluent facts as uint64 bit words followed by the
numeric values (``store.py`` deduplicates them). An expanded state's edges
are one contiguous block of two int32 arrays (target, grounded action), plus
a cost array when costs depend on the state; a state records where its block
starts and how long it is, so edges need no source column. The graph grows by *expanding* batches of states: the
successor generator (``successors.py``) finds the applicable actions, the
remaining conditions, effects, costs and safety constraints are evaluated
vectorised, and the new states are appended. ``build_graph`` expands
everything breadth-first; the searches may expand only what they need
(``onthefly.py``). Nodes are state ids (0 is the initial state, ids follow
discovery order); an edge is keyed by its grounded action's index.

``StateGraph.graph`` is the networkx view a user sees (and the searches use
on small graphs), built from the arrays on first use: a MultiDiGraph where
every goal state also has a zero-cost edge to the sink node ``GOAL``, so
searches need a single target; exports leave the sink out.
"""

from __future__ import annotations

import contextlib
import contextvars
import logging
import time
from collections import Counter
from typing import TYPE_CHECKING

import numpy as np

from tamp.errors import InputError, LimitExceeded, Location
from tamp.task import vec as V
from tamp.task.ground import GroundAction, Task, fmt_atom
from tamp.task.store import StateStore
from tamp.task.successors import SuccessorGenerator, ranges
from tamp.words import plural

if TYPE_CHECKING:
    import networkx as nx

log = logging.getLogger(__name__)

GOAL = -1  # the sink node every goal state points to
DEFAULT_MAX_STATES = 1_000_000
# Transitions cost 8 bytes each in the graph (target and action, int32; 16 when costs depend on the state),
# up to 1.5x that with the arrays' growth room and 2.5x while one grows; a search adds its CSR arrays and
# weights (about 20-30 bytes a transition). 10 million: about 120 MB built, well under 1 GB at the peak of a
# search, the same order as the states' limit (about 120 bytes a state).
DEFAULT_MAX_TRANSITIONS = 10_000_000
_transitions_default: contextvars.ContextVar[int] = contextvars.ContextVar("max_transitions",
                                                                            default=DEFAULT_MAX_TRANSITIONS)


@contextlib.contextmanager
def transition_limit(n: int | None):
    """Graphs made inside (that are given no limit of their own) refuse more than ``n`` transitions:
    ``--max-transitions`` for callers that build graphs where it cannot be passed down (``tamp explain``)."""
    token = _transitions_default.set(DEFAULT_MAX_TRANSITIONS if n is None else n)
    try:
        yield
    finally:
        _transitions_default.reset(token)


class GraphLimit(LimitExceeded):
    """A limit of the state graph was hit: ``option`` names it (``--max-states``, ``--max-transitions``), or
    memory ran out (``option`` is None). For callers that report which (``tamp explain``'s relaxations)."""

    def __init__(self, message: str, hint: str, location: Location | None, option: str | None = None):
        super().__init__(message, hint, location)
        self.option = option


class _Column:
    """A growable 1-D array (amortised appends, 1.5x growth)."""

    def __init__(self, dtype, fill=0):
        self.dtype, self.fill = dtype, fill
        self.data = np.full(256, fill, dtype)
        self.n = 0

    def view(self) -> np.ndarray:
        return self.data[: self.n]

    def extend(self, values) -> None:
        self.resize(self.n + len(values))
        self.data[self.n - len(values): self.n] = values

    def resize(self, n: int) -> None:
        if n > len(self.data):
            grown = np.full(max(n, len(self.data) * 3 // 2), self.fill, self.dtype)
            grown[: self.n] = self.data[: self.n]
            self.data = grown
        self.n = n


class StateGraph:
    """The states and transitions found so far, and how to read them back.

    ``complete`` says whether every state has been expanded; until then the
    graph holds every edge *out of an expanded state*, and the unexpanded
    states are its frontier.
    """

    def __init__(self, task: Task, max_states: int = DEFAULT_MAX_STATES, max_transitions: int | None = None):
        t0 = time.perf_counter()
        self.task = task
        self.max_states = max_states
        self.max_transitions = _transitions_default.get() if max_transitions is None else max_transitions
        self.pruned: Counter = Counter()  # unsafe transitions per constraint
        self._c = c = _Compiled(task)
        self.location = c.location
        width = c.w + c.nv
        self._store = StateStore(width)
        self._expanded = _Column(bool, False)
        self._goal = _Column(bool, False)
        self._first = _Column(np.int64, 0)  # where a state's edges start (once expanded)
        self._count = _Column(np.int32, 0)
        self._dst, self._act = _Column(np.int32), _Column(np.int32)
        self._cost = _Column(np.int64) if c.dynamic else None  # else the action's constant cost (integers, exact)
        self._head = 0  # states below it are expanded
        self._nx: tuple | None = None
        init = np.zeros((1, width), np.uint64)
        init[0, : c.w] = V.fact_mask(task.init_facts, c.w)
        init[0, c.w:] = np.array(task.init_values, np.int64).view(np.uint64)
        self.init_violations = [name for name, f in c.constraints
                                if bool(f(init[:, : c.w], init[:, c.w:].view(np.int64))[0])]
        if self.init_violations:
            log.info("the initial state violates %s", ", ".join(self.init_violations))
        else:
            self._add_states(init)
        self.seconds = time.perf_counter() - t0  # spent building

    # ----------------------------------------------------------- reading
    @property
    def num_states(self) -> int:
        return self._store.n

    @property
    def num_edges(self) -> int:
        """Transitions between states (the sink's edges not counted)."""
        return self._dst.n

    @property
    def rows(self) -> np.ndarray:
        """(states, words + variables) uint64."""
        return self._store.rows

    @property
    def goals(self) -> list[int]:
        return np.flatnonzero(self._goal.view()).tolist()

    @property
    def goal_mask(self) -> np.ndarray:
        return self._goal.view()

    @property
    def expanded(self) -> np.ndarray:
        return self._expanded.view()

    @property
    def complete(self) -> bool:
        return self._head >= self.num_states and bool(self._expanded.view().all())

    @property
    def nbytes(self) -> int:
        """Memory held by the arrays that make up the graph."""
        cols = [self._expanded, self._goal, self._first, self._count, self._dst, self._act]
        cols += [self._cost] if self._cost is not None else []
        return self._store.nbytes + sum(col.n * col.data.itemsize for col in cols)

    def words(self, node: int) -> np.ndarray:
        return self.rows[node, : self.task.words]

    def values(self, node: int) -> np.ndarray:
        return self.rows[node, self.task.words:].view(np.int64)

    def describe(self, node: int) -> str:
        return self.task.describe(self.words(node), self.values(node))

    def true_facts(self, node: int) -> list[tuple]:
        return [self.task.facts[i] for i in self.task.true_indices(self.words(node))]

    def action(self, key: int) -> GroundAction:
        return self.task.actions[key]

    def edge_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(source, target, action, cost) of every transition, in the order they were found."""
        return self.sources(), self._dst.view(), self._act.view(), self.edge_costs()

    def sources(self) -> np.ndarray:
        """The source state of every transition (rebuilt from the per-state blocks)."""
        first, count = self.edge_ranges()
        ids = np.flatnonzero(count)
        src = np.empty(self.num_edges, np.int32)
        src[ranges(first[ids], count[ids].astype(np.int64))] = np.repeat(ids, count[ids]).astype(np.int32)
        return src

    def edge_costs(self) -> np.ndarray:
        act = self._act.view()
        return self._cost.view() if self._cost is not None else self._c.cost[act]

    @property
    def uniform_cost(self) -> int | None:
        """The one cost every action has, if they all have the same constant cost."""
        if self._cost is not None or not len(self._c.cost):
            return None
        c = self._c.cost
        return int(c[0]) if bool((c == c[0]).all()) else None

    @property
    def max_cost(self) -> int:
        """The largest cost of a built transition (0 if there is none)."""
        cost = self._cost.view() if self._cost is not None else self._c.cost
        return int(cost.max()) if len(cost) else 0

    def targets(self) -> np.ndarray:
        return self._dst.view()

    def out_edges(self, node: int) -> range:
        """Positions in ``edge_arrays`` of an expanded state's transitions."""
        lo = int(self._first.data[node])
        return range(lo, lo + int(self._count.data[node]))

    def successors(self, node: int) -> list[tuple[int, int, int]]:
        """(target, action, cost) of an expanded state's transitions."""
        r = self.out_edges(node)
        act = self._act.data[r.start: r.stop]
        cost = self._cost.data[r.start: r.stop] if self._cost is not None else self._c.cost[act]
        return list(zip(self._dst.data[r.start: r.stop].tolist(), act.tolist(), cost.tolist()))

    def edge_ranges(self) -> tuple[np.ndarray, np.ndarray]:
        """Per state: where its transitions start in ``edge_arrays`` and how many (0 until expanded)."""
        return self._first.view(), self._count.view()

    def state_edges(self):
        """Edges between states (the sink's edges left out): (u, v, action index, cost)."""
        src, dst, act, cost = self.edge_arrays()
        yield from zip(src.tolist(), dst.tolist(), act.tolist(), cost.tolist())

    @property
    def graph(self) -> nx.MultiDiGraph:
        """The networkx view of what is built, with the goal sink; rebuilt only after the graph grew."""
        stamp = (self.num_states, self.num_edges)
        if self._nx is None or self._nx[0] != stamp:
            import networkx as nx  # imported when used: solving large graphs never needs it

            g = nx.MultiDiGraph()
            g.add_nodes_from(range(self.num_states))
            add_edge = g.add_edge  # a direct loop is about twice as fast as add_edges_from
            for u, v, k, x in self.state_edges():
                add_edge(u, v, k, cost=x)
            g.add_node(GOAL)
            g.add_edges_from((s, GOAL, -1, {"cost": 0}) for s in self.goals)
            self._nx = (stamp, g)
        return self._nx[1]

    # ----------------------------------------------------------- growing
    def expand(self, ids: np.ndarray) -> int:
        """Expand the given unexpanded states (any order, in batches); the number of new states."""
        t0 = time.perf_counter()
        ids = np.unique(np.asarray(ids, np.int64))
        ids = ids[~self._expanded.data[ids]]
        before = self.num_states
        b = self._c.batch
        for lo in range(0, len(ids), b):
            self._expand_batch(ids[lo: lo + b])
        while self._head < self.num_states and self._expanded.data[self._head]:
            self._head += 1
        self.seconds += time.perf_counter() - t0
        return self.num_states - before

    def expand_next(self, limit: int, batches: int | None = None, edges: int | None = None) -> int:
        """Expand up to ``limit`` states in discovery (breadth-first) order, in at most ``batches`` batches,
        stopping after the batch that takes the graph to ``edges`` transitions or more."""
        t0 = time.perf_counter()
        done = 0
        while done < limit and self._head < self.num_states and (batches is None or batches > 0) and (
                edges is None or self.num_edges < edges):
            batches = None if batches is None else batches - 1
            hi = min(self.num_states, self._head + min(self._c.batch, limit - done))
            ids = np.arange(self._head, hi)
            ids = ids[~self._expanded.data[self._head: hi]]
            self._head = hi
            if len(ids):
                before = self.num_states
                self._expand_batch(ids)
                done += len(ids)
                if self.num_states // 100_000 > before // 100_000:
                    log.info("... %d states so far (%d expanded)", self.num_states, self._head)
        self.seconds += time.perf_counter() - t0
        return done

    def expand_all(self) -> "StateGraph":
        while not self.complete:
            self.expand_next(1 << 62)
            rest = np.flatnonzero(~self._expanded.view())
            if len(rest):
                self.expand(rest)
        return self

    def _expand_batch(self, ids: np.ndarray) -> None:
        try:
            self._grow(ids)
        except MemoryError:  # numpy's _ArrayMemoryError too: one line, not a traceback
            raise out_of_memory(self, "building the state graph", " so far") from None

    def _grow(self, ids: np.ndarray) -> None:
        S = self._store.rows[ids]
        u, v, k, cost = _expand(self._c, S, self.pruned)
        total = self.num_edges + len(u)
        if total > self.max_transitions:  # before the edge arrays (and the states) grow
            done = int(self._expanded.view().sum())
            raise GraphLimit(
                f"the state graph has more than {plural(self.max_transitions, 'transition')} ({total:,} after "
                f"expanding {done + len(ids):,} of {plural(self.num_states, 'state')} found so far)",
                "raise --max-transitions, or add preconditions or constraints that rule transitions out",
                self.location, "--max-transitions")
        self._expanded.data[ids] = True
        counts = np.bincount(u, minlength=len(ids))
        first = self.num_edges + np.cumsum(counts) - counts
        self._first.data[ids] = first
        self._count.data[ids] = counts
        targets = self._add_states(v, self._head)
        self._dst.extend(targets.astype(np.int32))
        self._act.extend(k.astype(np.int32))
        if self._cost is not None:
            self._cost.extend(cost)

    def _add_states(self, rows: np.ndarray, expanded: int = 0) -> np.ndarray:
        before = self._store.n
        ids = self._store.insert(rows)
        n = self._store.n
        if n > self.max_states:
            raise GraphLimit(
                f"the state graph has more than {plural(self.max_states, 'state')} (after expanding {expanded:,})",
                "raise --max-states, or add constraints that rule states out", self.location, "--max-states")
        if n > before:
            for col in (self._expanded, self._goal, self._first, self._count):
                col.resize(n)
            fresh = self._store.rows[before:n]
            w = self._c.w
            self._goal.data[before:n] = self._c.goal(fresh[:, :w], fresh[:, w:].view(np.int64))
        return ids


def out_of_memory(sg: StateGraph, doing: str, so_far: str = "") -> LimitExceeded:
    """The error for a MemoryError (numpy's _ArrayMemoryError too) while ``doing`` something with ``sg``
    (building it, searching it, exporting it): one line naming the graph's size and the limits that make
    it smaller, not a traceback. Raise it outside the ``except`` block where the memory can be: the
    MemoryError's frames (and the arrays they hold) are freed only once that block is left."""
    return GraphLimit(
        f"out of memory while {doing} ({plural(sg.num_states, 'state')}, {plural(sg.num_edges, 'transition')}"
        f"{so_far})", "lower --max-states or --max-transitions so that it stops sooner, or add constraints or "
        "preconditions that rule states and transitions out", sg.location)


EAGER_STATES, EAGER_BATCHES, EAGER_TRANSITIONS = 4096, 256, 1_000_000


def start_graph(task: Task, max_states: int = DEFAULT_MAX_STATES, max_transitions: int | None = None) -> StateGraph:
    """The graph as a search starts from it: expanded breadth-first up to ``EAGER_STATES`` states
    (in at most ``EAGER_BATCHES`` breadth-first batches, stopping once it has ``EAGER_TRANSITIONS``
    transitions), so small puzzles are complete and larger ones grow only as far as their search needs."""
    sg = StateGraph(task, max_states, max_transitions)
    sg.expand_next(EAGER_STATES, EAGER_BATCHES, EAGER_TRANSITIONS)
    log.info("state graph, first part: %s, %s%s", plural(sg.num_states, "state"), plural(sg.num_edges, "edge"),
             "" if sg.complete else " (more on demand)")
    return sg


def build_graph(task: Task, max_states: int = DEFAULT_MAX_STATES, max_transitions: int | None = None) -> StateGraph:
    """Every reachable safe state, breadth-first from the initial state."""
    sg = StateGraph(task, max_states, max_transitions).expand_all()
    log.info("state graph: %s, %s, %s in %.3f s", plural(sg.num_states, "state"), plural(sg.num_edges, "edge"),
             plural(len(sg.goals), "goal state"), sg.seconds)
    return sg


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
        self.cost = np.zeros(A, np.int64)  # exact: grounding keeps every cost within 2**62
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
        self.goal = _literal_first(task.goal, w)
        self.successors = SuccessorGenerator([a.pos for a in task.actions], self.pos, self.neg, len(task.facts))
        # batch size: keep the (state, candidate action) arrays of a batch around a few MB
        per_state = max(1, len(self.successors.always) + int(self.successors.count.max(initial=0)) * 4)
        self.batch = int(max(1, min(8192, 2_000_000 // per_state)))


def _expand(c: _Compiled, S: np.ndarray, pruned: Counter):
    """Successors of a batch: (source row, successor rows, action, cost) of the safe ones."""
    w = c.w
    W = S[:, :w]
    N = S[:, w:].view(np.int64)
    si, ai = c.successors.applicable(W)
    if c.groups and len(si):
        keep = np.ones(len(si), bool)
        gid = c.group_of[ai]
        for gi, group in enumerate(c.groups):
            sel = np.flatnonzero(gid == gi)
            if len(sel):
                keep[sel] = group.evaluate(W, N, si[sel], c.group_row[ai[sel]])
        si, ai = si[keep], ai[keep]
    if not len(si):
        return si, S[:0], ai, np.zeros(0, np.int64)
    newW = (W[si] & c.keep[ai]) | c.add[ai]
    newN = N[si] + c.delta[ai, : c.nv] if c.nv else N[:0]
    if c.any_assign:
        newN = np.where(c.assign_mask[ai, : c.nv], c.assign_val[ai, : c.nv], newN)
    cost = c.cost[ai].copy()
    if len(c.dynamic):
        _apply_dynamic(c, W, N, si, ai, newN, cost)
    if c.nv:
        _check_range(c, newN, ai)
    new = np.concatenate([newW, newN.view(np.uint64)], axis=1) if c.nv else newW
    if not c.constraints:
        return si, new, ai, cost
    safe = np.ones(len(si), bool)
    for name, f in c.constraints:
        viol = f(newW, newN) & safe
        nviol = int(viol.sum())
        if nviol:
            pruned[name] += nviol
            safe &= ~viol
    return si[safe], new[safe], ai[safe], cost[safe]


def _literal_first(g: V.GExpr, words: int) -> V.Vec:
    """A formula's literal conjuncts as word masks (a few operations), the rest compiled."""
    pos, neg, rest = V.literals(g)
    if isinstance(g, bool) or (not pos and not neg):
        return V.compile_vec(g)
    pm, nm = V.fact_mask(pos, words), V.fact_mask(neg, words)
    tail = None if rest is True else V.compile_vec(rest)

    def f(W, N):
        ok = np.ones(W.shape[0], bool)
        for j in range(words):
            if pm[j] or nm[j]:
                col = W[:, j]
                ok &= ((col & pm[j]) == pm[j]) & ((col & nm[j]) == 0)
        return ok if tail is None else ok & tail(W, N)

    return f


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
            cv = np.asarray(dyn_cost(Wp, Np), dtype=np.int64)
            if (cv < 0).any():
                raise InputError(f"{c.labels[a]} has a negative cost in some state", "costs must be >= 0",
                                 c.locations[a])
            cost[sel] = cv


def _check_range(c: _Compiled, newN: np.ndarray, ai: np.ndarray) -> None:
    """Stop before numeric state leaves the range in which int64 arithmetic cannot wrap.

    The message names the grounded action whose effect goes out of range, at its line.
    """
    big = np.abs(newN) > V.VALUE_LIMIT
    if big.any():
        row, col = np.argwhere(big)[0]
        a = int(ai[row])
        raise LimitExceeded(f"{c.labels[a]} would take the numeric state variable {c.variables[col]} to "
                            f"{int(newN[row, col]):,}, beyond +-{V.VALUE_LIMIT:,}",
                            "bound it with a precondition or a constraint", c.locations[a] or c.location)
