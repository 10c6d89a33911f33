"""Grounding and the state graph on tiny hand-written tasks."""

import dataclasses

import pytest

from tamp.errors import ErrorList, InputError, LimitExceeded
from tamp.task.graph import GOAL, build_graph
from tamp.task.ground import ground
from tests.conftest import load_text, solve_text

COUNTER = """\
domain: counter
types: [box]
predicates:
  locked: [box]
functions:
  n: [box]
numbers:
  cap: 5
actions:
  add:
    parameters: {b: box, k: 1..2}
    precondition: not locked(?b) and n(?b) + ?k <= cap
    effect: n(?b) += ?k
  lock:
    parameters: {b: box}
    precondition: n(?b) = cap
    effect: locked(?b)
  reset:
    parameters: {b: box}
    precondition: locked(?b)
    effect:
      - n(?b) := 0
      - not locked(?b)
    cost: 10
"""

PROBLEM = "problem: p\nobjects: {box: [a]}\ninit: [n(a) = 0]\ngoal: locked(a)\n"


def test_already_at_the_goal_is_an_empty_plan():
    sol = solve_text(COUNTER, PROBLEM.replace("goal: locked(a)", "goal: n(a) = 0"))
    assert sol.status == "solved" and sol.steps == [] and sol.cost == 0


def test_numeric_state_and_integer_ranges():
    sol = solve_text(COUNTER, PROBLEM)
    assert sol.status == "solved"
    assert [s.action for s in sol.steps][-1] == "lock"
    assert sol.cost == 4  # 2 + 2 + 1, then lock
    # states: n = 0..5 unlocked, plus n = 5 locked
    assert sol.graph.num_states == 7


def test_assignment_effect_and_expression_cost():
    d, p = load_text(COUNTER, PROBLEM)
    sg = build_graph(ground(d, p))
    resets = [(u, v, c) for u, v, k, c in sg.state_edges() if sg.action(k).name == "reset"]
    assert len(resets) == 1
    u, v, c = resets[0]
    assert v == 0 and c == 10  # back to the initial state


def test_unreachable_goal_is_unsolvable():
    sol = solve_text(COUNTER, PROBLEM.replace("goal: locked(a)", "goal: n(a) = 9"))
    assert sol.status == "unsolvable"
    assert "no goal state is reachable" in sol.result.reason


def test_unsafe_initial_state_is_reported():
    domain = COUNTER + "constraints:\n  small: always n(a) < 0\n"
    sol = solve_text(domain.replace("types: [box]", "types: [box]\nconstants: {box: [a]}"),
                     PROBLEM.replace("objects: {box: [a]}", "objects: {}"))
    assert sol.status == "unsolvable"
    assert "initial state violates" in sol.result.reason and "small" in sol.result.reason
    assert sol.graph.num_states == 0


def test_constraint_prunes_states_and_counts_transitions():
    domain = COUNTER.replace("types: [box]", "types: [box]\nconstants: {box: [a]}") + \
        "constraints:\n  no-three: forbid n(a) = 3\n"
    sol = solve_text(domain, PROBLEM.replace("objects: {box: [a]}", "objects: {}"))
    sg = sol.graph
    assert all("n(a)=3" not in sg.describe(n) for n in range(sg.num_states))
    assert sg.pruned["no-three"] == 2  # from 1 (+2) and from 2 (+1)
    assert sol.cost == 4  # 0 -> 2 -> 4 -> 5 -> lock


def test_max_states_stops_with_a_clear_error():
    d, p = load_text(COUNTER, PROBLEM)
    with pytest.raises(LimitExceeded) as info:
        build_graph(ground(d, p), max_states=3)
    assert "more than 3 states" in str(info.value)
    assert "--max-states" in info.value.hint


def test_unbounded_growth_is_caught_by_max_states():
    domain = COUNTER.replace("precondition: not locked(?b) and n(?b) + ?k <= cap", "precondition: not locked(?b)")
    d, p = load_text(domain, PROBLEM.replace("goal: locked(a)", "goal: n(a) < 0"))
    with pytest.raises(LimitExceeded):
        build_graph(ground(d, p), max_states=500)


def test_static_facts_prune_grounding(river):
    d, p = river
    task = ground(d, p)
    labels = {a.label for a in task.actions}
    assert "carry(goat, left, right)" in labels
    assert "carry(goat, left, left)" not in labels  # opposite(left, left) is false: pruned
    assert len(task.actions) == 8
    # static predicates never become state facts
    assert all(f[0] in ("at", "farmer-at") for f in task.facts)


def test_graph_is_a_multigraph_with_action_keys_and_a_goal_sink(river):
    d, p = river
    sg = build_graph(ground(d, p))
    assert sg.graph.is_multigraph() and sg.graph.is_directed()
    assert set(sg.graph.predecessors(GOAL)) == set(sg.goals)
    for u, v, k, cost in sg.state_edges():
        assert sg.action(k).index == k and cost == 1


def test_parallel_edges_when_two_actions_join_the_same_states():
    domain = """\
domain: two-ways
predicates: {here: [], there: []}
actions:
  walk: {effect: [not here, there], precondition: here, cost: 3}
  run: {effect: [not here, there], precondition: here, cost: 1}
  # (flow lists are fine without '?' and without commas inside an item)
"""
    sol = solve_text(domain, "problem: p\ninit: [here]\ngoal: there\n")
    assert sol.graph.graph.number_of_edges(0, 1) == 2
    assert [s.action for s in sol.steps] == ["run"] and sol.cost == 1


def test_missing_initial_value_is_an_error_at_grounding():
    d, p = load_text(COUNTER, "problem: p\nobjects: {box: [a, b]}\ninit: [n(a) = 0]\ngoal: locked(a)\n")
    with pytest.raises(InputError) as info:
        ground(d, p)
    assert "n(b)" in info.value.message and "has no initial value" in info.value.message
    assert info.value.location is not None


def test_assign_and_increase_of_one_variable_is_rejected():
    domain = COUNTER.replace("      - not locked(?b)", "      - n(?b) += 1")
    d, p = load_text(domain, PROBLEM)
    with pytest.raises(InputError, match="both assigns and changes|changes"):
        ground(d, p)


def test_exists_forall_implies_or_in_conditions():
    domain = """\
domain: lights
types: [lamp]
predicates: {on: [lamp], broken: [lamp]}
actions:
  switch:
    parameters: {l: lamp}
    precondition: "not on(?l) and (not broken(?l) or forall ?m - lamp: ?m = ?l or on(?m))"
    effect: on(?l)
constraints:
  never-all-broken-on: >
    forbid exists ?l - lamp: on(?l) and broken(?l) and not (forall ?m - lamp: on(?m))
"""
    problem = "problem: p\nobjects: {lamp: [a, b, c]}\ninit: [broken(b)]\ngoal: 'forall ?l - lamp: on(?l)'\n"
    sol = solve_text(domain, problem)
    assert sol.status == "solved" and sol.cost == 3
    assert [s.args[0] for s in sol.steps][-1] == "b"  # the broken lamp may only go on last


DYNAMIC = """\
domain: transfer
types: [jar]
functions:
  water: [jar]
  size: [jar]      # static
actions:
  pour:
    parameters: {a: jar, b: jar}
    precondition: ?a != ?b and water(?a) > 0 and water(?b) < size(?b)
    effect:
      - water(?a) -= min(water(?a), size(?b) - water(?b))
      - water(?b) += min(water(?a), size(?b) - water(?b))
    cost: min(water(?a), size(?b) - water(?b))   # litres moved: depends on the state
  fill:
    parameters: {a: jar}
    precondition: water(?a) < size(?a)
    effect: water(?a) := size(?a)
    cost: 5
  empty:
    parameters: {a: jar}
    precondition: water(?a) > 0
    effect: water(?a) := 0
"""

JARS = """\
problem: four-litres
objects: {jar: [small, big]}
init: [size(small) = 3, size(big) = 5, water(small) = 0, water(big) = 0]
goal: water(big) = 4
"""


def test_state_dependent_effects_and_costs():
    sol = solve_text(DYNAMIC, JARS)
    assert sol.status == "solved"
    # every edge's cost is what the validator recomputes from the state: checked in solve_text
    pours = [s for s in sol.steps if s.action == "pour"]
    assert pours and all(s.cost >= 1 for s in pours)
    # water is conserved by pouring: every state stays within the jar sizes
    sg = sol.graph
    vi = sg.task.var_index
    for n in range(sg.num_states):
        values = sg.values(n)
        assert 0 <= values[vi[("water", "small")]] <= 3 and 0 <= values[vi[("water", "big")]] <= 5
    # fill big (5), pour 3 (3), empty small (1), pour 2 (2), fill big (5), pour 1 (1)
    assert sol.cost == 17


def test_negative_state_dependent_cost_is_an_error():
    d, p = load_text(DYNAMIC.replace("cost: 5", "cost: 0 - water(?a) - 1"), JARS)
    with pytest.raises(InputError, match="negative cost"):
        build_graph(ground(d, p))


def test_assigning_one_variable_twice_names_the_ground_term():
    domain = COUNTER.replace("    parameters: {b: box}\n    precondition: locked(?b)",
                             "    parameters: {b: box, c: box}\n    precondition: locked(?b)")
    domain = domain.replace("      - not locked(?b)", "      - n(?c) := 1")
    d, p = load_text(domain, PROBLEM)
    with pytest.raises(InputError) as info:
        ground(d, p)
    assert "assigns 'n(a)' twice" in info.value.message
    assert info.value.location is not None


def test_empty_range_warns(caplog):
    d, p = load_text(COUNTER.replace("k: 1..2", "k: 2..1"), PROBLEM)
    with caplog.at_level("WARNING"):
        ground(d, p)
    assert "is empty" in caplog.text


def test_limit_errors_name_the_problem_file():
    d, p = load_text(COUNTER, PROBLEM)
    with pytest.raises(LimitExceeded) as info:
        build_graph(ground(d, p), max_states=2)
    assert info.value.location.file == "problem.yaml"


SQUARE = """\
domain: sq
predicates: {done: []}
functions: {x: []}
actions:
  finish:
    precondition: x * x > 0
    effect: done
  grow:
    effect: x := x * 46341
"""


def test_numeric_state_never_wraps_around():
    # 46341 ** 2 > 2**31: the grower must stop with a clear error, not wrap to a negative number
    d, p = load_text(SQUARE.replace("precondition: x * x > 0", "precondition: x < 0"),
                     "problem: p\ninit: [x = 2]\ngoal: done\n")
    with pytest.raises(LimitExceeded, match=r"grow\(\) would take the numeric state variable x to") as e:
        build_graph(ground(d, p))
    assert e.value.location is not None and e.value.location.line == 8  # the action 'grow', not the file


def test_large_initial_values_and_overflowing_expressions_are_refused():
    with pytest.raises(ErrorList, match="beyond") as e:  # by the loader, at its entry
        load_text(SQUARE, "problem: p\ninit: [x = 4294967296]\ngoal: done\n")
    assert [str(x.location) for x in e.value.errors] == ["problem.yaml:2:12"]
    d, p = load_text(SQUARE, "problem: p\ninit: [x = 4]\ngoal: done\n")
    with pytest.raises(InputError, match="beyond"):  # a problem made without the loader: grounding refuses it
        ground(d, dataclasses.replace(p, init_values={("x",): 4294967296}))
    d, p = load_text(SQUARE.replace("x * 46341", "x * 4611686018427387904"), "problem: p\ninit: [x = 2]\ngoal: done\n")
    with pytest.raises(InputError, match="may exceed 64-bit"):
        ground(d, p)
    d, p = load_text(SQUARE.replace("x * x > 0", "x * x * x > 0"), "problem: p\ninit: [x = 2]\ngoal: done\n")
    with pytest.raises(InputError, match="may exceed 64-bit"):
        ground(d, p)


def test_products_of_two_state_values_are_exact():
    sol = solve_text(SQUARE.replace("x := x * 46341", "x := x * 2").replace("x * x > 0", "x * x > 2000000000")
                     .replace("  grow:\n", "  grow:\n    precondition: x < 1000000\n"),
                     "problem: p\ninit: [x = 1]\ngoal: done\n")
    assert sol.status == "solved"
    assert [s.action for s in sol.steps].count("grow") == 16  # 2**16 squared > 2e9 > (2**15)**2


# ----------------------------------------------------------- distinct / unordered parameters

BOAT = """\
domain: boat
types: [person, bank]
predicates:
  at: [person, bank]
  boat-at: [bank]
  opposite: [bank, bank]
actions:
  row-two:
    parameters: {a: person, b: person, from: bank, to: bank}
    GROUPS
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?a, ?from)
      - at(?b, ?from)
      - ?a != ?b
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?a, ?from)
      - not at(?b, ?from)
      - at(?a, ?to)
      - at(?b, ?to)
  row-one:
    parameters: {a: person, from: bank, to: bank}
    precondition:
      - boat-at(?from)
      - opposite(?from, ?to)
      - at(?a, ?from)
    effect:
      - not boat-at(?from)
      - boat-at(?to)
      - not at(?a, ?from)
      - at(?a, ?to)
"""

BOAT_PROBLEM = """\
problem: four
objects: {person: [p1, p2, p3, p4], bank: [l, r]}
init:
  - boat-at(l)
  - opposite(l, r)
  - opposite(r, l)
  - at(p1, l)
  - at(p2, l)
  - at(p3, l)
  - at(p4, l)
goal: "forall ?p - person: at(?p, r)"
"""


def test_unordered_parameters_ground_once_per_set_with_the_same_states_and_costs():
    plain = solve_text(BOAT.replace("    GROUPS\n", ""), BOAT_PROBLEM)
    sets = solve_text(BOAT.replace("GROUPS", "distinct: [a, b]\n    unordered: [a, b]"), BOAT_PROBLEM)
    multi = solve_text(BOAT.replace("GROUPS", "unordered: [a, b]"), BOAT_PROBLEM)
    n = lambda sol: len([a for a in sol.graph.task.actions if a.name == "row-two"])  # noqa: E731
    assert n(plain) == 4 * 3 * 2 and n(sets) == n(multi) == 6 * 2
    assert plain.cost == sets.cost == multi.cost
    assert plain.graph.num_states == sets.graph.num_states
    assert sorted(plain.graph.describe(i) for i in range(plain.graph.num_states)) == \
        sorted(sets.graph.describe(i) for i in range(sets.graph.num_states))
    assert sets.graph.num_edges < plain.graph.num_edges
    # every kept order follows the objects' declaration order
    assert all(a.args[0] < a.args[1] for a in sets.graph.task.actions if a.name == "row-two")


def test_distinct_alone_skips_equal_values():
    d, p = load_text(BOAT.replace("GROUPS", "distinct: [a, b]").replace("      - ?a != ?b\n", ""), BOAT_PROBLEM)
    rows = [a for a in ground(d, p).actions if a.name == "row-two"]
    assert len(rows) == 4 * 3 * 2 and all(a.args[0] != a.args[1] for a in rows)


@pytest.mark.parametrize("groups,message", [
    ("unordered: [a, from]", "different types"),
    ("unordered: [a, x]", "not one of its parameters"),
    ("unordered: [a]", "at least two"),
    ("distinct: [a, a]", "twice"),
    ("unordered: [from, to]", "do not commute"),
])
def test_bad_parameter_groups_are_located_errors(groups, message):
    from tamp.errors import ErrorList
    with pytest.raises((InputError, ErrorList)) as info:
        load_text(BOAT.replace("GROUPS", groups), BOAT_PROBLEM)
    assert message in str(info.value)


def test_unordered_is_refused_when_the_order_matters():
    tow = BOAT.replace("GROUPS", "unordered: [a, b]").replace("      - at(?b, ?to)\n", "")
    from tamp.errors import ErrorList
    with pytest.raises((InputError, ErrorList)) as info:
        load_text(tow, BOAT_PROBLEM)
    assert "exchanging them changes the effect" in str(info.value)


def test_static_quantified_preconditions_are_decided_once_per_binding(monkeypatch):
    from tamp.task import ground as G
    d, p = load_text(BOAT.replace("    GROUPS\n", "").replace(
        "      - ?a != ?b\n", '      - ?a != ?b\n      - "forall ?x - person: ?x = ?b or ?x != ?b"\n'), BOAT_PROBLEM)
    calls = {"n": 0}
    real = G._Grounder.simp

    def counting(self, e, env):
        if isinstance(e, G.E.Quantified):
            calls["n"] += 1
        return real(self, e, env)

    monkeypatch.setattr(G._Grounder, "simp", counting)
    task = ground(d, p)
    assert len([a for a in task.actions if a.name == "row-two"]) == 24  # 12 pairs, both ways across
    assert calls["n"] == 12 + 1  # once per pair (?b is bound before ?from and ?to), and once for the goal
