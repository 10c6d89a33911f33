"""The array searches (on the fly, compact) against networkx's, and their completeness."""

import networkx as nx
import numpy as np
import pytest

from tamp.lang.load import load
from tamp.outcome import Status
from tamp.task.graph import StateGraph, build_graph, start_graph
from tamp.task.ground import ground
from tamp.task.search import SEARCHES, search
from tamp.task.solve import TaskPlanner, plan_steps
from tamp.task.validate import validate
from tests.conftest import DOMAINS, PROBLEMS, load_text
from tests.task.test_compact_graph import SHIPPED
from tests.task.test_graph import COUNTER, PROBLEM

OPTIMAL = [name for name, spec in SEARCHES.items() if spec.optimal != "none"]


def valid(d, p, sg, r) -> bool:
    steps = plan_steps(sg, r)
    return validate(d, p, [(s.action, s.args) for s in steps], r.cost).ok


@pytest.mark.parametrize("domain,problem", SHIPPED + [("hanoi.yaml", "hanoi-3.yaml"),
                                                      ("missionaries.yaml", "missionaries-3-3.yaml")])
@pytest.mark.parametrize("name", OPTIMAL)
def test_compact_search_equals_networkx_with_and_without_hidden_edges(domain, problem, name):
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    task = ground(d, p)
    full = build_graph(task)
    ref = search(full, name, "hmax", compact=False)
    got = search(full, name, "hmax", compact=True)
    fly = search(StateGraph(task), name, "hmax", compact=True)  # built on the fly from the initial state
    assert ref.status == got.status == fly.status
    if not ref:
        return
    assert ref.cost == got.cost == fly.cost and len(ref.steps) == len(got.steps) == len(fly.steps) or name == "bfs"
    if name == "bfs":
        assert len(ref.steps) == len(got.steps) == len(fly.steps)
    assert valid(d, p, full, got)
    # hide each step of the plan in turn: the answers still agree
    for step in ref.steps[:4]:
        hidden = {step.edge}
        a = search(full, name, "hmax", hidden, compact=False)
        b = search(full, name, "hmax", hidden, compact=True)
        assert a.status == b.status and (not a or (a.cost == b.cost and len(a.steps) == len(b.steps)
                                                    if name != "bfs" else len(a.steps) == len(b.steps)))
        assert all(s.edge not in hidden for s in b.steps)


def _true_cost(sg, excluded=frozenset()):
    g = nx.MultiDiGraph(sg.graph)
    g.remove_edges_from(excluded)
    try:
        return nx.dijkstra_path_length(g, 0, -1, weight=lambda u, v, dd: min(a["cost"] for a in dd.values()))
    except nx.NetworkXNoPath:
        return None


def test_planner_extends_a_partial_graph_when_more_edges_are_hidden():
    d, p = load(DOMAINS / "hanoi.yaml", PROBLEMS / "hanoi-4.yaml")
    task = ground(d, p)
    full = build_graph(task)
    ids = {full.rows[i].tobytes(): i for i in range(full.num_states)}
    sg = StateGraph(task)
    hidden: set = set()
    rng = np.random.default_rng(3)
    for _ in range(8):
        r = search(sg, "dijkstra", excluded=hidden, compact=True)
        # the same edges, named by the complete graph's ids
        same = {(ids[sg.rows[u].tobytes()], ids[sg.rows[v].tobytes()], k) for u, v, k in hidden}
        assert (r.cost if r else None) == _true_cost(full, same)
        if not r:
            break
        assert all(s.edge not in hidden for s in r.steps) and valid(d, p, sg, r)
        hidden.add(r.steps[int(rng.integers(len(r.steps)))].edge)


def test_hidden_edges_mean_the_same_in_partial_and_full_graphs():
    d, p = load(DOMAINS / "hanoi.yaml", PROBLEMS / "hanoi-4.yaml")
    task = ground(d, p)
    full = build_graph(task)
    hidden: set = set()
    for _ in range(5):
        r_full = search(full, "dijkstra", excluded=hidden, compact=True)
        part = StateGraph(task)
        r_part = search(part, "dijkstra", excluded=hidden, compact=True)
        assert r_full.cost == r_part.cost
        hidden.add(r_full.steps[len(r_full.steps) // 2].edge)


def test_an_unbounded_counter_with_a_near_goal_is_answered_without_building_it():
    domain = COUNTER.replace("precondition: not locked(?b) and n(?b) + ?k <= cap", "precondition: not locked(?b)")
    domain = domain.replace("precondition: n(?b) = cap", "precondition: n(?b) >= 0")
    d, p = load_text(domain, PROBLEM)
    sol = TaskPlanner(d, p, "dijkstra", max_states=1_000_000).plan()
    assert sol.status == Status.SOLVED and sol.cost == 1 and [s.action for s in sol.steps] == ["lock"]
    assert not sol.graph.complete and sol.graph.num_states < 5000
    # hiding the one-step plan makes the search go on, as far as it needs
    planner = TaskPlanner(d, p, "bfs", max_states=1_000_000)
    first = planner.plan()
    second = planner.plan(excluded={first.steps[0].edge})
    assert second and len(second.steps) == 2 and second.steps[-1].action == "lock"


@pytest.mark.parametrize("heuristic", ["hff", "hadd", "goal-count", "hmax", "blind"])
def test_greedy_finds_valid_plans_and_honours_hidden_edges(heuristic):
    d, p = load(DOMAINS / "jealous-husbands.yaml", PROBLEMS / "jealous-husbands.yaml")
    sg = start_graph(ground(d, p))
    r = search(sg, "greedy", heuristic)
    assert r and valid(d, p, sg, r)
    r2 = search(sg, "greedy", heuristic, excluded={r.steps[0].edge})
    assert r2 and valid(d, p, sg, r2) and r2.steps[0].edge != r.steps[0].edge


def test_greedy_reports_no_plan():
    d, p = load_text(COUNTER, PROBLEM.replace("goal: locked(a)", "goal: n(a) = 9"))
    r = search(start_graph(ground(d, p)), "greedy", "hff")
    assert r.status == Status.UNSOLVABLE and r.reason
