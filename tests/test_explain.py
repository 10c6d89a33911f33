"""tamp explain: on small puzzles whose answers are known."""

from __future__ import annotations

import json

from tamp.cli import main
from tamp.explain import explain
from tamp.lang.load import load
from tamp.refine.scene import load_with_scene
from tests.conftest import DOMAINS, PROBLEMS, load_text

RIVER = (DOMAINS / "river.yaml").read_text()
TASK_ONLY = (PROBLEMS / "default.yaml").read_text().split("\nscene:\n")[0] + "\n"

LONELY = RIVER.replace("constraints:\n", """constraints:
  lonely: >
    forbid exists ?x - item, ?s - bank:
      at(?x, ?s) and not farmer-at(?s) and (forall ?y - item: ?y = ?x or not at(?y, ?s))
""")


def test_an_unsolvable_river_names_the_constraint_and_where_the_plan_breaks_it():
    ex = explain(*load_text(LONELY, TASK_ONLY))
    assert not ex.solvable
    assert [r.removed for r in ex.constraint_sets] == [("lonely",)]
    r = ex.constraint_sets[0]
    assert r.cost == 7 and r.steps == 7
    assert r.violation.startswith("at step 2, after cross(right, left)") and "(?x = goat, ?s = right)" in r.violation
    reachable = {g.text: g.reachable for g in ex.goal_facts}
    assert reachable == {"at(wolf, right)": False, "at(goat, right)": True, "at(cabbage, right)": False}
    wolf = next(g for g in ex.goal_facts if g.text == "at(wolf, right)")
    assert "carry(wolf, left, right) applies in" in wolf.why and "violates unattended-meal" in wolf.why
    assert ex.never_applicable == [] and ex.always_forbidden == {"cross": ["lonely", "unattended-meal"]}


def test_a_goal_fact_no_action_can_add():
    problem = TASK_ONLY.replace("  - at(cabbage, right)\n", "  - at(cabbage, right)\n  - eats(goat, wolf)\n")
    ex = explain(*load_text(RIVER, problem))
    assert not ex.solvable
    [g] = [g for g in ex.goal_facts if not g.reachable]
    assert g.text == "eats(goat, wolf)" and "no action adds it" in g.why
    assert not ex.constraint_sets  # no constraint is to blame
    assert [r.removed for r in ex.goal_sets] == [("eats(goat, wolf)",)] and ex.goal_sets[0].cost == 7


def test_relaxations_over_the_state_limit_are_said_not_tried():
    ex = explain(*load_text(LONELY, TASK_ONLY), max_states=3)
    assert not ex.solvable and ex.constraint_sets == []
    assert "without lonely" in ex.not_tried


CORRIDOR = """
domain: corridor
types: [room]
predicates:
  at: [room]
  door: [room, room]
  visited: [room]
actions:
  go:
    parameters: {a: room, b: room}
    precondition:
      - at(?a)
      - door(?a, ?b)
    effect:
      - not at(?a)
      - at(?b)
      - visited(?b)
constraints:
  no-hall: forbid at(hall)
  no-hall-after-lobby: forbid at(hall) and visited(lobby)
"""

CORRIDOR_PROBLEM = """
problem: through
domain: corridor
objects: {room: [lobby, hall, office]}
init:
  - at(lobby)
  - visited(lobby)
  - door(lobby, hall)
  - door(hall, office)
goal: at(office)
"""


def test_a_goal_that_needs_two_constraints_lifted_together():
    text = CORRIDOR.replace("constraints:", "constants: {room: [hall, lobby]}\nconstraints:")
    ex = explain(*load_text(text, CORRIDOR_PROBLEM.replace("room: [lobby, hall, office]", "room: [office]")))
    assert not ex.solvable
    assert [r.removed for r in ex.constraint_sets] == [("no-hall", "no-hall-after-lobby")]
    assert ex.constraint_sets[0].steps == 2 and "violates no-hall" in ex.constraint_sets[0].violation
    assert not ex.bound_hit
    one = explain(*load_text(text, CORRIDOR_PROBLEM.replace("room: [lobby, hall, office]", "room: [office]")),
                  bound=1)
    assert one.constraint_sets == [] and one.bound_hit


def test_an_unsolvable_missionaries_instance():
    text = (PROBLEMS / "missionaries-3-3.yaml").read_text().replace("= 3", "= 4")
    d, p = load_text((DOMAINS / "missionaries.yaml").read_text(), text)
    ex = explain(d, p)
    assert not ex.solvable
    assert [r.removed for r in ex.constraint_sets] == [("outnumbered",)]
    assert "violates outnumbered (?b = " in ex.constraint_sets[0].violation
    assert {g.text: g.reachable for g in ex.goal_facts}["missionaries(right) = 4"] is False


def test_a_solvable_puzzle_with_an_action_that_never_applies():
    domain = RIVER.replace("constraints:", """  fly:
    parameters: {x: item, from: bank}
    precondition:
      - at(?x, ?from)
      - opposite(?from, ?from)
    effect: not at(?x, ?from)
constraints:""")
    ex = explain(*load_text(domain, TASK_ONLY))
    assert ex.solvable and ex.cost == 7
    assert ex.never_applicable == ["fly"]
    assert ex.pruned == {"unattended-meal": 10}


def test_geometry_is_summarised_by_cause():
    d, p = load(DOMAINS / "river.yaml", PROBLEMS / "river-fenced.yaml")
    ex = explain(d, p, load_with_scene(d, p))
    assert ex.solvable and ex.refined_cost is None  # symbolically only
    assert ex.geometry[0].startswith("no task plan could be refined")
    assert any("hits obstacle 'fence'" in g and "scene.obstacles.fence" in g for g in ex.geometry)


def test_the_command_json_and_the_run_hint(capsys, tmp_path):
    dom = tmp_path / "lonely.yaml"
    dom.write_text(LONELY)
    prob = tmp_path / "p.yaml"
    prob.write_text(TASK_ONLY)
    assert main(["explain", str(dom), str(prob)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("No plan exists.") and "without lonely: a plan of cost 7 in 7 steps" in out
    assert main(["explain", str(dom), str(prob), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solvable"] is False and data["constraint_sets"][0]["removed"] == ["lonely"]
    assert main(["run", str(dom), str(prob)]) == 1
    assert f"tamp explain {dom} {prob}" in capsys.readouterr().out


def test_backtracking_scene_names_the_plan_that_refines():
    d, p = load(DOMAINS / "sorting.yaml", PROBLEMS / "sorting-low-shelf.yaml")
    ex = explain(d, p, load_with_scene(d, p))
    assert ex.cost == 2 and ex.refined_cost == 3
    assert "does not fit on any slot of 'shelf'" in ex.geometry[1]


def test_a_motion_budget_failure_is_not_called_infeasible(tmp_path):
    text = (PROBLEMS / "default.yaml").read_text().replace("iterations: 5000", "iterations: 2")
    path = tmp_path / "tight.yaml"
    path.write_text(text)
    d, p = load(DOMAINS / "river.yaml", path)
    ex = explain(d, p, load_with_scene(d, p))
    assert len(ex.geometry) == 1 and "ran out of its motion budget" in ex.geometry[0]
    assert "scene.planner.budget" in ex.geometry[0]


def test_one_constraint_that_does_not_help_is_said_in_the_singular():
    """review 54: 'Taking away up to 1 of the 1 constraint does not help.'"""
    from tamp.explain import explanation_lines

    problem = TASK_ONLY.replace("  - at(cabbage, right)\n", "  - at(cabbage, right)\n  - eats(goat, wolf)\n")
    ex = explain(*load_text(RIVER, problem))
    assert not ex.solvable and ex.constraints == 1 and not ex.init_violations
    lines = explanation_lines(ex, "river-crossing", "default")
    assert "Taking away the one constraint does not help." in lines, lines
    assert not any("1 of the 1" in ln for ln in lines)
