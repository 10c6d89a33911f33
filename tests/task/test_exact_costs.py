"""Costs are integers and stay exact: above 2**53 (where float64 rounds) and up to the 2**62 limit.

review47 #1: two actions costing 9007199254740993 and 9007199254740992 tied in float64, every search
picked the dearer one, the plan said it cost the other's price and the validator agreed.
"""

import os
import subprocess
import sys
import json
from pathlib import Path

import numpy as np
import pytest

from tamp.errors import LimitExceeded
from tamp.lang.load import load, load_texts
from tamp.task.compact import distances
from tamp.task.graph import build_graph, start_graph
from tamp.task.ground import ground
from tamp.task.heuristics import HEURISTICS
from tamp.task.relax import Relaxation
from tamp.task.search import SEARCHES, search
from tamp.task.solve import plan_steps, solve_task
from tamp.task.validate import validate
from tests.conftest import DOMAINS, PROBLEMS

BIG = 2**53  # the first integer float64 cannot tell from its successor

FL = f"""domain: fl
predicates:
  done: []
actions:
  a-pricier:
    effect: done
    cost: {BIG + 1}
  b-cheaper:
    effect: done
    cost: {BIG}
"""
FLP = "problem: p\ndomain: fl\ngoal: done\n"

# two routes to the goal: one step of 2**54 + 7, or two steps of 2**53 + 1 and 2**53 + 2 (2**54 + 3: cheaper
# by 4, though float64 makes both 2**54 + 4 and 2**54 + 8 ... and 2**53 + 1 becomes 2**53)
ROUTES = f"""domain: routes
predicates:
  start: []
  mid: []
  done: []
actions:
  direct:
    precondition: start
    effect:
      - not start
      - done
    cost: {2**54 + 5}
  first-half:
    precondition: start
    effect:
      - not start
      - mid
    cost: {BIG + 1}
  second-half:
    precondition: mid
    effect:
      - not mid
      - done
    cost: {BIG + 3}
"""
ROUTESP = "problem: r\ndomain: routes\ninit:\n  - start\ngoal: done\n"


def _forms(name):
    """The two implementations of a search: networkx (small complete graphs) and the compact arrays."""
    return [True] if SEARCHES[name].run is None else [False, True]


@pytest.mark.parametrize("name", list(SEARCHES))
@pytest.mark.parametrize("heuristic", ["hmax", "blind", "hadd", "hff", "goal-count"])
def test_the_cheaper_action_wins_by_one_above_2_53(name, heuristic):
    d, p = load_texts(FL, "fl.yaml", FLP, "flp.yaml")
    sg = build_graph(ground(d, p))
    for compact in _forms(name):
        r = search(sg, name, heuristic, compact=compact)
        steps = plan_steps(sg, r)
        assert [s.action for s in steps] == ["b-cheaper"], (name, heuristic, compact)
        assert r.cost == BIG and type(r.cost) is int and type(steps[0].cost) is int
        v = validate(d, p, [(s.action, s.args) for s in steps], r.cost, [s.cost for s in steps])
        assert v.ok and v.cost == BIG and type(v.cost) is int


@pytest.mark.parametrize("name", ["dijkstra", "astar"])
@pytest.mark.parametrize("heuristic", ["hmax", "blind"])
def test_a_two_step_route_cheaper_by_less_than_float_spacing(name, heuristic):
    d, p = load_texts(ROUTES, "routes.yaml", ROUTESP, "routesp.yaml")
    sg = build_graph(ground(d, p))
    exact = {"direct": 2**54 + 5, "two halves": BIG + 1 + BIG + 3}
    assert exact["two halves"] < exact["direct"]
    assert float(exact["two halves"]) == float(exact["direct"])  # float64 cannot tell them apart
    for compact in _forms(name):
        r = search(sg, name, heuristic, compact=compact)
        assert [s.action for s in plan_steps(sg, r)] == ["first-half", "second-half"], compact
        assert r.cost == exact["two halves"]


def test_compact_distances_are_exact_integers_beyond_2_53():
    d, p = load_texts(ROUTES, "routes.yaml", ROUTESP, "routesp.yaml")
    sg = build_graph(ground(d, p))
    dist, _pred = distances(sg, np.zeros(0, np.int64))
    goal = sg.goals[0]
    assert dist[goal] == BIG + 1 + BIG + 3 and type(dist[goal]) is int


def _scaled_bridge(K: int):
    """bridge-4 with every crossing time multiplied by K: its domain, problem and graph, and the plain graph."""
    text = (PROBLEMS / "bridge-4.yaml").read_text()
    for t in (1, 2, 5, 10):
        text = text.replace(f"= {t}\n", f"= {t * K}\n")
    d, p = load_texts((DOMAINS / "bridge.yaml").read_text(), "bridge.yaml", text, "bridge-big.yaml")
    d0, p0 = load(DOMAINS / "bridge.yaml", PROBLEMS / "bridge-4.yaml")
    return d, p, build_graph(ground(d, p)), build_graph(ground(d0, p0))


def test_scaled_costs_give_the_same_plans_exactly():
    """bridge-and-torch with every time multiplied by K = 2**50 + 1 (costs to ~2**53.3): the optimum is
    17 K, exactly, for every optimal search, both forms, and every admissible heuristic."""
    K = 2**50 + 1
    d, p, sg, sg0 = _scaled_bridge(K)
    for name in ("dijkstra", "astar"):
        for h in ("hmax", "blind"):
            for compact in _forms(name):
                r = search(sg, name, h, compact=compact)
                assert r.cost == 17 * K, (name, h, compact)
                steps = plan_steps(sg, r)
                assert validate(d, p, [(s.action, s.args) for s in steps], 17 * K).ok
    assert Relaxation(sg.task).exact and not Relaxation(sg0.task).exact  # Python integers only where needed


@pytest.mark.parametrize("heuristic", ["hmax", "hadd", "hff", "blind"])
def test_heuristics_scale_exactly_with_the_costs(heuristic):
    """Multiplying every cost by K multiplies hmax, hadd, hFF and blind by K, exactly (integers), also
    where the values are beyond 2**53; hmax and blind stay below the true cost to go (admissible)."""
    K = 2**52 + 3
    d, p, sg, sg0 = _scaled_bridge(K)
    assert sg.num_states == sg0.num_states
    ids = np.arange(sg.num_states)
    big = HEURISTICS[heuristic].batch(sg)(ids)
    small = HEURISTICS[heuristic].batch(sg0)(ids)
    for b, s in zip(big.tolist(), small.tolist()):
        assert (b == np.inf) == (s == np.inf)
        if s != np.inf:
            assert int(s) == s and type(b) is int and b == int(s) * K, (b, s)
    node = HEURISTICS[heuristic].make(sg)
    values = [node(int(i)) for i in ids]
    assert all(v == np.inf or type(v) is int for v in values)
    if HEURISTICS[heuristic].admissible:
        import networkx as nx

        to_go = nx.single_source_dijkstra_path_length(sg.graph.reverse(copy=True), -1,
                                                      weight=lambda u, v, e: min(a["cost"] for a in e.values()))
        for i, v in enumerate(values):
            if i in to_go:
                assert v <= to_go[i], (i, v, to_go[i])
        for u, v, _k, c in sg.state_edges():  # consistent: no edge drops the estimate by more than it costs
            assert values[u] <= c + values[v], (u, v, c, values[u], values[v])


def test_the_validator_catches_a_cost_off_by_one_above_2_53():
    d, p = load_texts(FL, "fl.yaml", FLP, "flp.yaml")
    plan = [("a-pricier", ())]
    assert validate(d, p, plan).cost == BIG + 1
    assert validate(d, p, plan, BIG + 1).ok
    for claimed in (BIG, float(BIG), float(BIG + 1)):  # float(BIG + 1) == BIG: not the cost either
        v = validate(d, p, plan, claimed)
        assert not v.ok and f"the plan costs {BIG + 1}, not the claimed" in v.errors[0]
    v = validate(d, p, plan, BIG + 1, [BIG])
    assert not v.ok and f"costs {BIG + 1}, not the claimed {BIG}" in v.errors[0]


def test_a_plan_total_beyond_2_62_is_refused():
    """8 steps of 2e18 are 1.6e19 > 2**62: refused, located at the action, naming the limit."""
    dom = """domain: big8
types: [n]
predicates:
  at: [n]
  next: [n, n]
actions:
  step:
    parameters: {a: n, b: n}
    precondition:
      - at(?a)
      - next(?a, ?b)
    effect:
      - not at(?a)
      - at(?b)
    cost: 2000000000000000000
"""

    def prob(k):
        lines = ["problem: p", "domain: big8", "objects:", f"  n: [{', '.join(f'n{i}' for i in range(9))}]",
                 "init:", "  - at(n0)", *(f"  - next(n{i}, n{i + 1})" for i in range(8)), f"goal: at(n{k})"]
        return "\n".join(lines) + "\n"

    d, p = load_texts(dom, "big8.yaml", prob(2), "p.yaml")
    assert solve_task(d, p).cost == 4 * 10**18
    d, p = load_texts(dom, "big8.yaml", prob(8), "p.yaml")
    for name in SEARCHES:
        with pytest.raises(LimitExceeded) as e:
            solve_task(d, p, name)
        msg = str(e.value)
        assert "16,000,000,000,000,000,000" in msg and "2**62" in msg and msg.startswith("big8.yaml:7:3:"), msg


def test_the_command_prints_integer_costs(tmp_path):
    (tmp_path / "fl.yaml").write_text(FL)
    (tmp_path / "flp.yaml").write_text(FLP)
    cmd = [sys.executable, "-m", "tamp.cli", "run", "fl.yaml", "flp.yaml", "--rerun", "off"]
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert f"Plan (dijkstra): 1 step, cost {BIG}\n" in out.stdout
    assert f"b-cheaper()   [cost {BIG}]" in out.stdout and f"Total cost: {BIG}\n" in out.stdout
    out = subprocess.run(cmd + ["--json"], cwd=tmp_path, capture_output=True, text=True, env=env)
    data = json.loads(out.stdout)
    assert data["plan"] == [{"action": "b-cheaper", "args": [], "cost": BIG}] and data["cost"] == BIG


DYN = """domain: dyn
predicates:
  done: []
functions:
  level: []
actions:
  a-pricier:
    precondition: not done
    effect:
      - done
      - level() += 1
    cost: level() * 2147483648 + 1
  b-cheaper:
    precondition: not done
    effect:
      - done
      - level() += 1
    cost: level() * 2147483648
"""
DYNP = "problem: q\ndomain: dyn\ninit:\n  - level() = 4194304\ngoal: done\n"


@pytest.mark.parametrize("name", list(SEARCHES))
def test_state_dependent_costs_are_exact_too(name):
    """Costs computed in the state (2**22 * 2**31 = 2**53, and one more) are int64, exact."""
    d, p = load_texts(DYN, "dyn.yaml", DYNP, "dynp.yaml")
    sg = build_graph(ground(d, p))
    assert sorted(c for *_, c in sg.state_edges()) == [BIG, BIG + 1]
    for compact in _forms(name):
        r = search(sg, name, "hmax", compact=compact)
        assert [s.action for s in plan_steps(sg, r)] == ["b-cheaper"] and r.cost == BIG, compact
