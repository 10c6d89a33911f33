"""Searches by name, heuristics, excluded edges, and the validator."""

import pytest

from tamp.errors import InputError
from tamp.task.graph import build_graph
from tamp.task.ground import ground
from tamp.task.heuristics import HEURISTICS
from tamp.task.search import SEARCHES, search
from tamp.task.solve import plan_steps
from tamp.task.validate import validate
from tests.conftest import DOMAINS, PROBLEMS
from tamp.lang.load import load


@pytest.fixture(scope="module")
def bridge():
    d, p = load(DOMAINS / "bridge.yaml", PROBLEMS / "bridge-4.yaml")
    return d, p, build_graph(ground(d, p))


def test_every_search_returns_a_valid_plan(bridge):
    d, p, sg = bridge
    for name in SEARCHES:
        r = search(sg, name, "hmax")
        steps = plan_steps(sg, r)
        v = validate(d, p, [(s.action, s.args) for s in steps], r.cost)
        assert v.ok, (name, v.errors)


def valid(d, p, sg, r) -> bool:
    steps = plan_steps(sg, r)
    return validate(d, p, [(s.action, s.args) for s in steps], r.cost).ok


def test_excluding_an_edge_forces_another_plan(bridge):
    d, p, sg = bridge
    first = search(sg, "dijkstra")
    e = first.steps[0]
    second = search(sg, "dijkstra", excluded={e.edge})
    assert second and second.cost >= first.cost
    assert valid(d, p, sg, first) and valid(d, p, sg, second)
    assert second.steps[0].edge != e.edge
    for name in SEARCHES:  # every search honours exclusions
        r = search(sg, name, "hmax", excluded={e.edge})
        assert valid(d, p, sg, r)
        assert all(s.edge != e.edge for s in r.steps)


def test_excluding_every_first_step_makes_it_unsolvable(bridge):
    _d, _p, sg = bridge
    out = {(0, v, k) for _, v, k in sg.graph.out_edges(0, keys=True)}
    r = search(sg, "astar", "hmax", excluded=out)
    assert r.status == "unsolvable" and not r
    assert "excluded" in r.reason


@pytest.mark.parametrize("name", [h for h, spec in HEURISTICS.items() if spec.admissible])
def test_admissible_heuristics_never_overestimate(bridge, name):
    import networkx as nx
    _d, _p, sg = bridge
    h = HEURISTICS[name].make(sg)
    # true cost-to-go from every state, on the reversed graph
    dist = nx.single_source_dijkstra_path_length(sg.graph.reverse(copy=False), -1,
                                                 weight=lambda u, v, d: min(a["cost"] for a in d.values()))
    for n in range(sg.num_states):
        if n in dist:
            assert h(n) <= dist[n] + 1e-9, (n, h(n), dist[n])


def test_hmax_is_informative(bridge):
    _d, _p, sg = bridge
    assert HEURISTICS["hmax"].make(sg)(0) > 0


def test_unknown_names_are_input_errors(bridge):
    _d, _p, sg = bridge
    with pytest.raises(InputError, match="unknown search"):
        search(sg, "dfs")
    with pytest.raises(InputError, match="unknown heuristic"):
        search(sg, "astar", "h-unknown")


def test_search_specs_declare_what_they_optimise():
    assert SEARCHES["dijkstra"].optimal == "cost" and not SEARCHES["dijkstra"].uses_heuristic
    assert SEARCHES["astar"].uses_heuristic
    assert SEARCHES["bfs"].optimal == "steps"


# ----------------------------------------------------------- validator


def test_validator_rejects_broken_plans(river):
    d, p = river
    good = [("carry", ("goat", "left", "right")), ("cross", ("right", "left")),
            ("carry", ("wolf", "left", "right")), ("carry", ("goat", "right", "left")),
            ("carry", ("cabbage", "left", "right")), ("cross", ("right", "left")),
            ("carry", ("goat", "left", "right"))]
    assert validate(d, p, good, 7).ok
    assert "claimed" in validate(d, p, good, 6).errors[0]
    assert "goal does not hold" in validate(d, p, good[:-1]).errors[0]
    unsafe = [("carry", ("wolf", "left", "right"))]  # leaves the goat with the cabbage
    assert "violates unattended-meal" in validate(d, p, unsafe).errors[0]
    wrong_pre = [("carry", ("goat", "right", "left"))]
    assert "precondition" in validate(d, p, wrong_pre).errors[0]
    assert "no such action" in validate(d, p, [("swim", ())]).errors[0]
    assert "not a valid value" in validate(d, p, [("carry", ("farmer", "left", "right"))]).errors[0]
    assert "takes 3 arguments" in validate(d, p, [("carry", ("goat",))]).errors[0]


def test_validator_checks_numeric_ranges():
    d, p = load(DOMAINS / "missionaries.yaml", PROBLEMS / "missionaries-3-3.yaml")
    assert "not a valid value" in validate(d, p, [("cross", (3, 0, "left", "right"))]).errors[0]  # boat holds 2
    v = validate(d, p, [("cross", (2, 0, "left", "right"))])
    assert "violates outnumbered" in v.errors[0]
