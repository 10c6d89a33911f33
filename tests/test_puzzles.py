"""Every shipped puzzle reaches its known optimum, validated independently."""

import pytest

from tamp.task.search import SEARCHES
from tests.conftest import solve_files

OPTIMA = [
    ("river.yaml", "default.yaml", 7),
    ("missionaries.yaml", "missionaries-3-3.yaml", 11),
    ("missionaries.yaml", "missionaries-5-5.yaml", 11),
    ("hanoi.yaml", "hanoi-3.yaml", 7),
    ("hanoi.yaml", "hanoi-4.yaml", 15),
    ("bridge.yaml", "bridge-4.yaml", 17),
]


@pytest.mark.parametrize("domain,problem,optimum", OPTIMA)
@pytest.mark.parametrize("search,heuristic", [("dijkstra", None), ("astar", "blind"), ("astar", "hmax")])
def test_cost_optimal_searches_reach_the_optimum(domain, problem, optimum, search, heuristic):
    _d, _p, sol = solve_files(domain, problem, search, heuristic or "hmax")
    assert sol.status == "solved"
    assert sol.cost == optimum
    assert SEARCHES[search].optimal == "cost"


def test_river_graph_is_the_pruned_cube():
    _d, _p, sol = solve_files("river.yaml", "default.yaml")
    sg = sol.graph
    # item placements: 8 corners; the farmer's side doubles them; unsafe ones removed
    placements = {frozenset(f for f in sg.true_facts(n) if f[0] == "at") for n in range(sg.num_states)}
    for n in range(sg.num_states):
        facts = set(sg.true_facts(n))
        farmer = next(f[1] for f in facts if f[0] == "farmer-at")
        for a, b in (("wolf", "goat"), ("goat", "cabbage")):
            for side in ("left", "right"):
                if ("at", a, side) in facts and ("at", b, side) in facts:
                    assert farmer == side, sg.describe(n)
    assert len(placements) == 8  # every corner of the cube is visited by some safe state
    assert sg.num_states == 10


def test_bfs_minimises_steps_and_dijkstra_cost_on_bridge_and_torch():
    _d, _p, dij = solve_files("bridge.yaml", "bridge-4.yaml", "dijkstra")
    _d, _p, bfs = solve_files("bridge.yaml", "bridge-4.yaml", "bfs")
    assert len(bfs.steps) <= len(dij.steps)
    assert dij.cost == 17
    assert bfs.cost > dij.cost  # the first fewest-step plan found is not the cheapest
    assert len(bfs.steps) == 5


def test_bfs_finds_fewest_steps_everywhere():
    for domain, problem, optimum in OPTIMA:
        _d, _p, sol = solve_files(domain, problem, "bfs")
        if domain != "bridge.yaml":  # unit costs: fewest steps is cheapest
            assert len(sol.steps) == optimum


def test_same_input_same_plan():
    plans = [solve_files("bridge.yaml", "bridge-4.yaml", s)[2].plan for s in ("dijkstra", "dijkstra")]
    assert plans[0] == plans[1]
