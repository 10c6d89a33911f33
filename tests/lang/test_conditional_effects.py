"""Conditional and quantified effects in YAML: PDDL's semantics (conditions read before the action),
the grounding that compiles them into action variants, the validator, and the errors."""

from __future__ import annotations

import pytest

from tamp.errors import ErrorList
from tamp.task.ground import ground
from tamp.task.solve import solve_task
from tamp.task.validate import validate
from tests.conftest import load_text

# Two switches wired to one lamp: 'flip(?s)' toggles the lamp only while the other switch is up.
LAMP = """domain: lamp
types: [switch]
predicates:
  up: [switch]
  lit: []
  wired: [switch, switch]
actions:
  flip:
    parameters: {s: switch}
    effect:
      - forall: ?o - switch
        when: wired(?s, ?o) and up(?o)
        then: [lit]
      - when: up(?s)
        then:
          - not up(?s)
      - when: not up(?s)
        then:
          - up(?s)
"""
PROBLEM = """problem: light
domain: lamp
objects:
  switch: [a, b]
init:
  - wired(a, b)
  - wired(b, a)
goal: lit and not up(a) and not up(b)
"""


def test_optimum_depends_on_the_condition():
    d, p = load_text(LAMP, PROBLEM)
    sol = solve_task(d, p)
    # flip a (a up), flip b (lit: a is up), flip a, flip b (both down again): 4
    assert sol.status == "solved" and sol.cost == 4
    assert validate(d, p, sol.plan, sol.cost).ok
    # without 'and up(?o)' any flip lights the lamp: flip a, flip a: 2
    d2, p2 = load_text(LAMP.replace("when: wired(?s, ?o) and up(?o)", "when: wired(?s, ?o)"), PROBLEM)
    assert solve_task(d2, p2).cost == 2


def test_conditions_are_read_in_the_pre_state():
    """'when: up(?s)' deletes and 'when: not up(?s)' adds: both read the state before, so one flip toggles."""
    d, p = load_text(LAMP, PROBLEM.replace("goal: lit and not up(a) and not up(b)", "goal: up(a)"))
    sol = solve_task(d, p)
    assert sol.cost == 1 and sol.steps[0].args == ("a",)


def test_validator_rejects_a_tampered_plan():
    d, p = load_text(LAMP, PROBLEM)
    sol = solve_task(d, p)
    assert [s.action for s in sol.steps] == ["flip"] * 4
    first, second = sol.plan[0], sol.plan[1]
    assert first != second
    tampered = [first, first, second, second]  # each switch up and down again: the other is never up, no light
    v = validate(d, p, tampered)
    assert not v.ok and "goal" in v.errors[0]


def test_grounding_makes_one_variant_per_condition_combination():
    d, p = load_text(LAMP, PROBLEM)
    task = ground(d, p)
    flips = [a for a in task.actions if a.args == ("a",)]
    # conditions for flip(a): wired(a,b) and up(b) (wired is static: up(b)), up(a): 2 x 2 combinations
    assert len(flips) == 4 and len({a.label for a in flips}) == 1


@pytest.mark.parametrize("effect,expected", [
    ("      - when: up(?s)\n        then:\n          - when: lit\n            then: [lit]\n",
     "a conditional effect inside 'then' is not supported"),
    ("      - forall: ?o - lamp\n        then: [lit]\n", "unknown type 'lamp'"),
    ("      - when: up(?z)\n        then: [lit]\n", "unbound variable '?z'"),
    ("      - when: up(?s)\n        then: [dark]\n", "unknown predicate 'dark' in effect"),
    ("      - 'when up(?s): lit'\n", "a conditional effect is written as a block"),
])
def test_block_errors_are_located(effect, expected):
    text = LAMP.split("    effect:\n")[0] + "    effect:\n" + effect
    with pytest.raises(ErrorList) as info:
        load_text(text)
    assert any(expected in e.render() and e.render().startswith("domain.yaml:") for e in info.value.errors), \
        info.value


FORGET = """domain: forget
types: [thing]
predicates:
  mark: [thing]
  done: []
actions:
  mark:
    parameters: {x: thing}
    precondition: not done
    effect: mark(?x)
  reset:
    precondition: not done
    effect:
      - done
      - forall: ?o - thing
        when: mark(?o)
        then:
          - not mark(?o)
"""


def test_the_forget_idiom_needs_no_variants():
    """'when mark(?o): not mark(?o)' over 20 things is 20 conditions, but each is needless: one variant."""
    things = [f"t{i}" for i in range(20)]
    problem = (f"problem p\ndomain: forget\nobjects:\n  thing: [{', '.join(things)}]\ninit:\n  - mark(t3)\n  - mark(t7)\n"
               "goal: done and not mark(t3) and mark(t5)")
    d, p = load_text(FORGET, problem.replace("problem p", "problem: p"))
    task = ground(d, p)
    assert len([a for a in task.actions if a.name == "reset"]) == 1
    sol = solve_task(d, p)
    assert sol.status == "unsolvable"  # reset forgets t5's mark too, and nothing marks after it
    d, p = load_text(FORGET, problem.replace("problem p", "problem: p").replace(" and mark(t5)", ""))
    sol = solve_task(d, p)
    assert sol.cost == 1 and validate(d, p, sol.plan, sol.cost).ok


def test_an_empty_then_is_a_located_warning(caplog):
    import logging

    domain = """\
domain: ce
predicates: {p: [], q: []}
actions:
  a:
    precondition: p
    effect:
      - not p
      - when: q
        then: []
"""
    with caplog.at_level(logging.WARNING, logger="tamp.lang"):
        d, p = load_text(domain, "problem: cep\ndomain: ce\ninit: [p]\ngoal: not p\n")
    warned = [r.getMessage() for r in caplog.records if "empty 'then:'" in r.getMessage()]
    assert len(warned) == 1 and "domain.yaml:9:" in warned[0]
    assert solve_task(d, p).cost == 1  # still a legal domain: the block adds nothing
