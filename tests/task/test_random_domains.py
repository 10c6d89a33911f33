"""Random small domains: the array graph and every search against a plain set-of-facts reference.

The reference below is deliberately naive: states are frozensets of fact
indices, every grounded action is tested against every state, and networkx
finds the optimal costs. It shares only the grounding with tamp's builder.
"""

import networkx as nx
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tamp.task import vec as V
from tamp.task.graph import StateGraph, build_graph
from tamp.task.ground import ground
from tamp.task.search import search
from tests.conftest import load_text

OBJECTS = ["o1", "o2", "o3"]
UNARY = ["p", "q", "r"]
NULLARY = ["u", "w"]


@st.composite
def literal(draw, var: bool):
    if draw(st.booleans()):
        atom = draw(st.sampled_from(NULLARY))
    else:
        arg = "?x" if var and draw(st.booleans()) else draw(st.sampled_from(OBJECTS))
        atom = f"{draw(st.sampled_from(UNARY))}({arg})"
    return ("not " if draw(st.booleans()) else "") + atom


@st.composite
def domains(draw):
    lines = ["domain: random", "types: [thing]", f"constants: {{thing: [{', '.join(OBJECTS)}]}}", "predicates:"]
    lines += [f"  {p}: [thing]" for p in UNARY] + [f"  {p}: []" for p in NULLARY]
    lines.append("actions:")
    for i in range(draw(st.integers(1, 4))):
        var = draw(st.booleans())
        lines.append(f"  a{i}:")
        if var:
            lines.append("    parameters: {x: thing}")
        pre = draw(st.lists(literal(var), max_size=3))
        eff = draw(st.lists(literal(var), min_size=1, max_size=3))
        lines.append("    precondition:" + ("" if pre else " []"))
        lines += [f"      - {x}" for x in pre]
        lines.append("    effect:")
        lines += [f"      - {x}" for x in eff]
        lines.append(f"    cost: {draw(st.integers(0, 3))}")
    if draw(st.booleans()):
        a, b = draw(literal(False)), draw(literal(False))
        lines += ["constraints:", f"  c: forbid {a} and {b}"]
    init = draw(st.lists(st.sampled_from([f"{p}({o})" for p in UNARY for o in OBJECTS] + NULLARY),
                         unique=True, max_size=5))
    goal = draw(st.lists(literal(False), min_size=1, max_size=2))
    problem = ["problem: r", "init:" + ("" if init else " []")]
    problem += [f"  - {x}" for x in init] + ["goal:"] + [f"  - {x}" for x in goal]
    return "\n".join(lines) + "\n", "\n".join(problem) + "\n"


def holds(g, facts: frozenset) -> bool:
    if isinstance(g, bool):
        return g
    if isinstance(g, V.Fact):
        return g.index in facts
    if isinstance(g, V.GNot):
        return not holds(g.operand, facts)
    if isinstance(g, V.GAnd):
        return all(holds(o, facts) for o in g.operands)
    if isinstance(g, V.GOr):
        return any(holds(o, facts) for o in g.operands)
    raise TypeError(g)


def reference(task):
    """(states, edges as (source, action, target), goal states) over frozensets of facts."""
    init = frozenset(task.init_facts)
    if any(holds(f, init) for _n, f in task.constraints):
        return set(), set(), set()
    seen, queue, edges = {init}, [init], set()
    while queue:
        s = queue.pop()
        for a in task.actions:
            if set(a.pos) <= s and not set(a.neg) & s and holds(a.condition, s):
                t = (s - set(a.delete)) | set(a.add)
                if any(holds(f, t) for _n, f in task.constraints):
                    continue
                edges.add((s, a.index, t, float(a.cost)))
                if t not in seen:
                    seen.add(t)
                    queue.append(t)
    return seen, edges, {s for s in seen if holds(task.goal, s)}


def facts_of(sg, i: int) -> frozenset:
    w = sg.words(i)
    return frozenset(f for f in range(len(sg.task.facts)) if int(w[f // 64]) >> (f % 64) & 1)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(domains(), st.integers(0, 2**32 - 1))
def test_graph_and_searches_match_the_reference(texts, seed):
    d, p = load_text(*texts)
    task = ground(d, p)
    states, edges, goals = reference(task)
    for sg in (build_graph(task), _randomly_expanded(task, seed)):
        got_states = {facts_of(sg, i) for i in range(sg.num_states)}
        assert got_states == states
        got_edges = {(facts_of(sg, u), k, facts_of(sg, v), c) for u, v, k, c in sg.state_edges()}
        assert got_edges == edges
        assert {facts_of(sg, i) for i in sg.goals} == goals
    if not states:
        return
    init = frozenset(task.init_facts)
    for name, unit in (("dijkstra", False), ("astar", False), ("bfs", True)):
        g = nx.DiGraph()
        g.add_nodes_from(states)
        for s, _k, t, c in edges:
            c = 1.0 if unit else c
            if not g.has_edge(s, t) or g[s][t]["w"] > c:
                g.add_edge(s, t, w=c)
        lengths = nx.single_source_dijkstra_path_length(g, init, weight="w")
        want = min((lengths[s] for s in goals if s in lengths), default=None)
        for compact in (False, True):
            r = search(build_graph(task), name, "hmax", compact=compact)
            assert (r.cost if not unit else len(r.steps)) == want if r else want is None
        r = search(StateGraph(task), name, "hmax", compact=True)  # on the fly from the initial state
        assert (r.cost if not unit else len(r.steps)) == want if r else want is None


def _randomly_expanded(task, seed: int) -> StateGraph:
    sg = StateGraph(task)
    rng = np.random.default_rng(seed)
    while not sg.complete:
        rest = np.flatnonzero(~sg.expanded)
        sg.expand(rng.choice(rest, size=min(2, len(rest)), replace=False))
    return sg
