"""A review of the loader's messages: errors that hid another, blamed the wrong place or cascaded.

Each test names the defect it pins down (items 1-8 of the review).
"""

from __future__ import annotations

import pytest

from tamp.errors import ErrorList, InputError
from tamp.lang.load import load_texts
from tests.conftest import DOMAINS, PROBLEMS, text_errors

RIVER = (DOMAINS / "river.yaml").read_text()
DEFAULT = (PROBLEMS / "default.yaml").read_text()


_errors = text_errors


# ------------------------------------------------------------------ 1. an object declared under two types


TWO_TYPES = """problem: p
domain: river-crossing
objects: {item: [wolf, goat], bank: [left, right, goat]}
init:
  - farmer-at(goat)
  - at(wolf, goat)
  - at(goat, left)
  - opposite(left, goat)
goal:
  - at(wolf, goat)
  - farmer-at(goat)
"""


def test_an_object_under_two_types_is_one_error_not_one_per_use():
    # each use of 'goat' as a bank was a type mismatch against its first type, item
    assert _errors(RIVER, TWO_TYPES) == [
        "problem.yaml:3:51: duplicate object 'goat' (first declared at problem.yaml:3:24)"]


def test_an_object_twice_under_one_type_keeps_its_type():
    problem = TWO_TYPES.replace("bank: [left, right, goat]", "bank: [left, right, left]")
    errors = _errors(RIVER, problem)
    assert errors[0] == "problem.yaml:3:51: duplicate object 'left' (first declared at problem.yaml:3:38)"
    # 'goat' is an item still: its uses as a bank are mistakes of their own
    assert len(errors) == 6 and all("type mismatch" in e and "'goat'" in e for e in errors[1:]), errors


# ------------------------------------------------------------------ 2. an initial value beyond 32 bits


MISSIONARIES = (DOMAINS / "missionaries.yaml").read_text()
M33 = (PROBLEMS / "missionaries-3-3.yaml").read_text()


@pytest.mark.parametrize("value, shown", [("1180591620717411303424", "1,180,591,620,717,411,303,424"),
                                          ("capacity * 2000000000", "4,000,000,000"),
                                          ("-2147483648", "-2,147,483,648")])
def test_an_initial_value_beyond_32_bits_is_located_at_its_entry(value, shown):
    problem = M33.replace("missionaries(left) = 3", f"missionaries(left) = {value}")
    assert problem != M33
    # it was located at the 'init:' key (8:1), however long the init list
    assert _errors(MISSIONARIES, problem) == [
        f"problem.yaml:12:26: the initial value of 'missionaries(left)' is {shown}, beyond +-2,147,483,647 "
        "(numeric state variables are limited to 32-bit integers: give a smaller value)"]


def test_the_largest_initial_value_loads_and_the_limits_agree():
    from tamp.lang.load import VALUE_LIMIT
    from tamp.task.vec import VALUE_LIMIT as BUILDER_LIMIT

    assert VALUE_LIMIT == BUILDER_LIMIT
    load_texts(MISSIONARIES, "d.yaml", M33.replace("missionaries(left) = 3", "missionaries(left) = 2147483647"),
               "p.yaml")


def test_a_pddl_initial_value_beyond_32_bits_is_located_at_its_number():
    from tests.conftest import ROOT

    pddl = ROOT / "tests" / "pddl"
    problem = (pddl / "fuel-1.pddl").read_text().replace("(= (fuel) 3)", "(= (fuel) 3000000000)")
    with pytest.raises(ErrorList) as e:
        load_texts((pddl / "fuel-domain.pddl").read_text(), "fuel-domain.pddl", problem, "fuel-1.pddl")
    assert [x.render() for x in e.value.errors] == [
        "fuel-1.pddl:6:47: the initial value of 'fuel' is 3,000,000,000, beyond +-2,147,483,647 "
        "(numeric state variables are limited to 32-bit integers: give a smaller value)"]


# ------------------------------------------------------------------ 3. the tail of a cut value, twice


def test_the_tails_of_two_cut_values_in_a_flow_mapping_are_no_duplicate_key():
    domain = """domain: d
types: [item, place]
predicates:
  at: [item, place]
actions:
  go: {effect: at(w, l), precondition: at(w,
       l)}
"""
    # YAML cut both values at their comma: two keys 'l)', and the second was a 'duplicate key' line too
    assert _errors(domain) == [
        "domain.yaml:6:20: unexpected end of expression in effect (YAML splits a '{a: b, c: d}' mapping at every "
        "comma: write one 'key: value' line per entry, or quote the value)",
        "domain.yaml:6:44: unexpected end of expression in formula (YAML splits a '{a: b, c: d}' mapping at every "
        "comma: write one 'key: value' line per entry, or quote the value)"]


def test_a_key_given_twice_in_a_flow_mapping_is_still_reported():
    domain = "domain: d\npredicates: {p: [], p: []}\nactions:\n  go: {effect: p}\n"
    assert _errors(domain) == ["domain.yaml:2:21: duplicate key 'p' (first given at line 2)"]


# ------------------------------------------------------------------ 4. a tag on a mapping key


def test_a_tag_on_a_mapping_key_is_refused_as_on_a_value():
    domain = ("domain: d\npredicates:\n  !!python/object:os.system p: []\nactions:\n  !foo go: {effect: p}\n"
              "  !!str ok: {effect: p}\n")
    # both keys were read silently, their tags dropped
    assert _errors(domain) == [
        "domain.yaml:3:3: YAML tag 'tag:yaml.org,2002:python/object:os.system' is not allowed "
        "(puzzle files are plain data: remove the tag)",
        "domain.yaml:5:3: YAML tag '!foo' is not allowed (puzzle files are plain data: remove the tag)"]


# ------------------------------------------------------------------ 5. init and goal errors with the scene's


def _validate(tmp_path, capsys, domain: str, problem: str) -> list[str]:
    """The error lines of 'tamp validate' on the two texts, written as d.yaml and p.yaml."""
    from tamp.cli import main

    (tmp_path / "d.yaml").write_text(domain)
    (tmp_path / "p.yaml").write_text(problem)
    code = main(["validate", str(tmp_path / "d.yaml"), str(tmp_path / "p.yaml")])
    err = capsys.readouterr().err.replace(str(tmp_path) + "/", "")
    assert code == 2 and "Traceback" not in err, err
    return [line.removeprefix("tamp: error: ") for line in err.strip().splitlines()]


BAD_SIZE = ("cabbage: {size: [0.5, 0.5]}", "cabbage: {size: [0.5, -0.5]}")
SIZE_ERROR = "p.yaml:36:27: the size of 'cabbage' must be positive (got -0.5)"


def test_an_init_error_and_a_scene_error_are_both_reported(tmp_path, capsys):
    problem = DEFAULT.replace(*BAD_SIZE).replace("  - at(wolf, left)\n", "  - at(wolf, lft)\n")
    # only the init's error was reported; and wolf's missing place is no second error ('no init fact places')
    assert _validate(tmp_path, capsys, RIVER, problem) == [
        "p.yaml:9:14: unknown name 'lft' (did you mean 'left'?)", SIZE_ERROR]


def test_a_goal_error_the_scene_s_and_the_skill_arity_error_are_all_reported(tmp_path, capsys):
    domain = RIVER.replace("skill: transfer(?x, ?from, ?to)", "skill: transfer(?x, ?from)")
    problem = DEFAULT.replace(*BAD_SIZE).replace("  - at(cabbage, right)\n", "  - at(cabbage, rigth)\n")
    assert _validate(tmp_path, capsys, domain, problem) == [
        "p.yaml:19:17: unknown name 'rigth' (did you mean 'right'?)", SIZE_ERROR,
        "d.yaml:22:12: action 'carry': skill 'transfer' takes 3 arguments (object, from, to), got 2 "
        "(write transfer(object, from, to))"]


def test_an_init_error_elsewhere_leaves_an_unplaced_object_reported(tmp_path, capsys):
    problem = DEFAULT.replace("  - opposite(left, right)\n", "  - opposite(left, rght)\n") \
        .replace("  - at(goat, left)\n", "")
    assert _validate(tmp_path, capsys, RIVER, problem) == [
        "p.yaml:11:20: unknown name 'rght' (did you mean 'right'?)",
        "p.yaml:34:5: no init fact places 'goat': where does it start? (add e.g. 'at(goat, left)' to init)"]


def test_convert_reports_the_scene_errors_with_the_init_errors():
    from tamp.lang.load import load_texts_costs

    problem = DEFAULT.replace(*BAD_SIZE).replace("  - at(wolf, left)\n", "  - at(wolf, lft)\n")
    with pytest.raises(ErrorList) as e:
        load_texts_costs(RIVER, "d.yaml", problem, "p.yaml")
    assert [x.render() for x in e.value.errors] == [
        "p.yaml:9:14: unknown name 'lft' (did you mean 'left'?)", SIZE_ERROR]


# ------------------------------------------------------------------ 6. a 'distinct' error beside another


GO = """domain: d
types: [item, place]
predicates:
  at: [item, place]
actions:
  go:
    parameters:
      x: item
      y: place
      k: 0..3
    distinct: [x, y]
    precondition: at(?x, ?z)
    effect: at(?x, ?y)
"""


def test_a_distinct_type_error_is_reported_beside_the_actions_other_errors():
    # the unbound '?z' hid it
    assert _errors(GO) == [
        "domain.yaml:11:15: the parameters in 'distinct' of 'go' have different types (?x: item, ?y: place)",
        "domain.yaml:12:26: unbound variable '?z' (declare it as an action parameter or with exists/forall)"]


@pytest.mark.parametrize("old, new, first", [
    ("y: place", "y: plce", "domain.yaml:9:10: unknown type 'plce' for parameter 'y' (did you mean 'place'?)"),
    ("[x, y]", "[x, k]\n    unordered: [x, k]", None),
    ("k: 0..3\n    distinct: [x, y]", "k: 0..?y\n    distinct: [y, k]",
     "domain.yaml:10:13: the range of 'k' uses the parameter '?y': a range may use only integers and problem "
     "numbers (give a fixed range and bound it in the precondition, e.g. '?k <= ?y')"),
])
def test_a_group_with_a_parameter_refused_where_declared_is_no_second_error(old, new, first):
    domain = GO.replace(old, new)
    assert domain != GO
    errors = _errors(domain)
    if first is None:  # an integer and an object in one group, twice: two errors of their own
        assert len(errors) == 3 and "'distinct' of 'go' have different types" in errors[0] \
            and "'unordered' of 'go' have different types" in errors[1], errors
    else:
        assert errors == [first, "domain.yaml:12:26: unbound variable '?z' (declare it as an action parameter or "
                                 "with exists/forall)"]


# ------------------------------------------------------------------ 7. an overflow only a problem number causes


TRUCK = """domain: d
types: [truck]
numbers: [capacity]
functions:
  load: [truck]
predicates:
  done: []
actions:
  fill:
    parameters: {t: truck}
    precondition: load(?t) < 3
    effect: load(?t) += 1
  finish:
    effect: done
constraints:
  heavy: "forbid exists ?t - truck: load(?t) * capacity > 100"
"""
TRUCK_PROBLEM = "problem: p\nobjects: {truck: [t1]}\nnumbers:\n  capacity: 4000000000\ninit: [load(t1) = 0]\ngoal: done\n"


def _grounding_error(domain: str, problem: str) -> str:
    from tamp.task.ground import ground

    d, p = load_texts(domain, "domain.yaml", problem, "problem.yaml")
    with pytest.raises(InputError) as e:
        ground(d, p)
    return e.value.render()


def test_an_overflow_that_only_the_problems_number_causes_is_located_at_the_number():
    # it was 'domain.yaml:16:3: the constraint 'heavy' may exceed 64-bit integers', at the domain's constraint
    assert _grounding_error(TRUCK, TRUCK_PROBLEM) == (
        "problem.yaml:4:13: the problem's number 'capacity' = 4,000,000,000 may make the constraint 'heavy' exceed "
        "64-bit integers (give a smaller value: state values are limited to +-2,147,483,647 and constants must keep "
        "products below 2**62)")


def test_an_effect_value_that_only_the_problems_number_makes_too_large_is_located_at_the_number():
    domain = TRUCK.replace("load(?t) += 1", "load(?t) := capacity + 1")
    assert _grounding_error(domain, TRUCK_PROBLEM).startswith(
        "problem.yaml:4:13: the problem's number 'capacity' = 4,000,000,000 makes an effect of fill(t1) use "
        "4,000,000,001, beyond +-2,147,483,647 (give a smaller value")


def test_an_overflow_of_the_domains_own_is_still_the_domains():
    domain = TRUCK.replace("load(?t) * capacity", "load(?t) * load(?t) * load(?t) * capacity")
    assert _grounding_error(domain, TRUCK_PROBLEM.replace("4000000000", "4")).startswith(
        "domain.yaml:16:3: the constraint 'heavy' may exceed 64-bit integers")
    # a number that makes it worse, but without which it overflows anyway, is not blamed either
    assert _grounding_error(domain, TRUCK_PROBLEM).startswith(
        "domain.yaml:16:3: the constraint 'heavy' may exceed 64-bit integers")


# ------------------------------------------------------------------ 8. nested 'forall ... when ...' effect text


MOVE = """domain: d
types: [item, place]
predicates:
  at: [item, place]
  here: [place]
actions:
  go:
    parameters: {from: place, to: place}
    precondition: here(?from)
    effect:
      - EFFECT
"""
THEN = ("then 'then:' on the next line and below it one '- {}' line per effect; 'then:' takes a block list, not "
        "'then: [...]', which '?' and commas break; see docs/language.md, 'Conditional effects')")


@pytest.mark.parametrize("effect, message, hint", [
    # the hint was: write '- forall: ?y - item' with one '- when at(?y, ?from): at(?y, ?to)' line below 'then:'
    ('"forall ?y - item: when at(?y, ?from): at(?y, ?to)"',
     "a conditional effect-level 'forall' is written as one block, not as nested 'forall ... when ...' text",
     "write the block '- forall: ?y - item' with 'when: at(?y, ?from)' below it, " + THEN.format("at(?y, ?to)")),
    ('"when here(?from): forall ?y - item: at(?y, ?to)"',
     "a conditional effect-level 'forall' is written as one block, not as nested 'when ... forall ...' text",
     "write the block '- forall: ?y - item' with 'when: here(?from)' below it, " + THEN.format("at(?y, ?to)")),
    ("forall ?y - item: when at(?y, ?from)",
     "a conditional effect-level 'forall' is written as one block, not as nested 'forall ... when ...' text",
     "write the block '- forall: ?y - item' with 'when: at(?y, ?from)' below it, " + THEN.format("EFFECT")),
    ('"forall ?y - item: forall ?z - place: at(?y, ?z)"',
     "an effect-level 'forall' over several variables is written as one block, not as nested 'forall ... forall "
     "...' text", "write the block '- forall: ?y - item, ?z - place', " + THEN.format("at(?y, ?z)")),
    ('"when here(?from): when here(?to): not here(?from)"',
     "a conditional effect of several conditions is written as one block, not as nested 'when ... when ...' text",
     "write the block '- when: here(?from) and here(?to)', " + THEN.format("not here(?from)")),
])
def test_nested_block_words_in_effect_text_get_the_one_block_as_hint(effect, message, hint):
    assert _errors(MOVE.replace("EFFECT", effect)) == [f"domain.yaml:11:9: {message} ({hint}"]


# ------------------------------------------------------------------ found on the way: huge numbers


def test_a_huge_exponent_in_an_expression_is_refused_at_once():
    import subprocess
    import sys

    from tamp.lang import expr as E
    from tests.conftest import ROOT

    # the hint computed 10**99999999 first: minutes of CPU (in a child, so that a regression fails, not hangs)
    code = "from tamp.lang import expr as E\ntry:\n    E.parse('x > 1e99999999', 'formula')\n" \
           "except E.ExprSyntaxError as e:\n    print(e.message, '|', e.hint)\n"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=30).stdout
    assert out.strip() == "'1e99999999' is not a number here: numbers are integers written out, no exponent | " \
                          "write the integer out"
    with pytest.raises(E.ExprSyntaxError) as e:
        E.parse("x > 1e3", "formula")
    assert e.value.hint == "write 1000"


@pytest.mark.parametrize("old, new, where", [
    ("missionaries(left) = 3", "missionaries(left) = " + "1" * 5000, "12:26"),  # the fast init path
    ("missionaries(left) = 3", "missionaries(left) = 3 + " + "1" * 5000, "12:30"),  # the expression parser
])
def test_a_number_of_thousands_of_digits_in_an_expression_is_an_error_not_a_traceback(old, new, where):
    # Python refuses int() of more than 4,300 digits: a ValueError's traceback
    assert _errors(MISSIONARIES, M33.replace(old, new)) == [
        f"problem.yaml:{where}: the number 11111111... has 5,000 digits, more than 1,000 (tamp computes with "
        "64-bit integers: give a smaller number)"]


def test_a_yaml_number_of_thousands_of_digits_is_one_error_not_a_traceback():
    assert _errors(MISSIONARIES, M33.replace("capacity: 2", "capacity: " + "1" * 5000)) == [
        "problem.yaml:7:13: the number 11111111... has 5,000 digits, more than Python reads (4,300) (tamp computes "
        "with 64-bit integers: give a smaller number)"]
