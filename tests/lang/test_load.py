"""Loading: every kind of mistake gives a located error, all of them at once."""

from __future__ import annotations

import pytest

from tamp.errors import ErrorList, InputError
from tests.conftest import DOMAINS, load_text

RIVER = (DOMAINS / "river.yaml").read_text()

PROBLEM = """\
problem: p
domain: river-crossing
objects:
  item: [wolf, goat, cabbage]
  bank: [left, right]
init:
  - farmer-at(left)
  - opposite(left, right)
goal: at(wolf, right)
"""


def errors_of(domain: str, problem: str | None = None) -> list[InputError]:
    with pytest.raises((ErrorList, InputError)) as info:
        load_text(domain, problem)
    e = info.value
    return e.errors if isinstance(e, ErrorList) else [e]


def one(domain: str, problem: str | None = None) -> InputError:
    errs = errors_of(domain, problem)
    assert len(errs) == 1, [x.render() for x in errs]
    return errs[0]


def test_shipped_river_loads():
    d, p = load_text(RIVER, PROBLEM)
    assert set(d.actions) == {"carry", "cross"}
    assert "unattended-meal" in d.constraints
    assert p.objects["wolf"] == "item"


@pytest.mark.parametrize("old,new,message,line", [
    ("at(?x, ?from)\n", "att(?x, ?from)\n", "unknown predicate or function 'att'", 15),
    ("at(?x, ?from)\n", "at(?x)\n", "wrong arity: predicate 'at' takes 2", 15),
    ("at(?x, ?from)\n", "at(?x, ?bank)\n", "unbound variable '?bank'", 15),
    ("at(?x, ?from)\n", "at(?y, ?from)\n", "unbound variable '?y'", 15),
    ("at(?x, ?from)\n", "at(?x, ?from\n", "unexpected end of expression", 15),
    ("at(?x, ?from)\n", "at(?x, ?from) and or\n", "'or' is a keyword", 15),
    ("at(?x, ?from)\n", "at(?x, ?from) ?x\n", "unexpected '?x'", 15),
    ("{x: item, from: bank, to: bank}", "{x: itm, from: bank, to: bank}", "unknown type 'itm'", 12),
    ("types: [item, bank]", "types: [item, bank, item]", "duplicate type 'item'", 4),
    ("  farmer-at: [bank]\n", "  farmer-at: [bank]\n  at: [bank]\n", "duplicate key 'at'", 8),
    ("    skill: transfer(?x, ?from, ?to)\n", "    skill: transfer(?x, ?from, ?too)\n", "unbound variable '?too'", 22),
    ("domain: river-crossing\n", "domain: river-crossing\ndomian: x\n", "unknown key 'domian'", 4),
    ("  carry:\n", "  carry:\n    cots: 3\n", "unknown key 'cots'", 12),
    ("precondition: farmer-at(?from) and opposite(?from, ?to)", "precondition: 3", "expected formula text", 25),
    ("precondition: farmer-at(?from) and opposite(?from, ?to)", "precondition: {a: b}",
     "a precondition must be a list", 25),
    ("at(?x, ?from)\n", "at(?x, ?from) and ?x < 3\n", "cannot compare", 15),
    ("forbid exists", "forbids exists", "unexpected", 32),  # inside a folded block
])
def test_domain_mistakes_are_located(old, new, message, line):
    assert old in RIVER
    err = one(RIVER.replace(old, new, 1))
    assert message in err.message, err.render()
    assert err.location.file == "domain.yaml"
    assert err.location.line == line, err.render()
    assert err.location.col >= 1


def test_swapped_arguments_report_both_mismatches():
    errs = errors_of(RIVER.replace("- at(?x, ?from)\n", "- at(?from, ?x)\n", 1))
    assert [e.message.split(" is ")[0] for e in errs] == ["type mismatch: argument 1 of 'at'",
                                                          "type mismatch: argument 2 of 'at'"]
    assert "expected an object of type item" in errs[0].hint


def test_missing_field():
    text = RIVER.replace("    effect:\n      - not farmer-at(?from)\n      - farmer-at(?to)\n      - not at",
                         "    effct:\n      - not farmer-at(?from)\n      - farmer-at(?to)\n      - not at", 1)
    errs = errors_of(text)  # the misspelling is the cause: it alone is reported
    assert [e.message for e in errs] == ["unknown key 'effct' in action 'carry'"]
    assert "did you mean 'effect'" in errs[0].hint
    block = "    effect:\n      - not farmer-at(?from)\n      - farmer-at(?to)\n    skill: move-empty"
    assert block in RIVER
    err = one(RIVER.replace(block, "    skill: move-empty"))  # no near name: the field is missing
    assert err.message == "missing field 'effect' in action 'cross'"


def test_all_errors_of_a_file_are_reported():
    text = RIVER.replace("at(?x, ?from)\n", "att(?x, ?from)\n", 1).replace("farmer-at(?to)\n", "farmer-at(?t)\n", 1)
    errs = errors_of(text)
    assert len(errs) == 2
    assert errs[0].location.line < errs[1].location.line


def test_column_points_into_the_expression():
    err = one(RIVER.replace("- at(?x, ?from)\n", "- at(?x, ?frm)\n", 1))
    line = RIVER.splitlines()[err.location.line - 1]
    assert line.startswith("      - at(")
    assert err.location.col == line.index("?x") + 1 + len("?x, ")


def test_yaml_syntax_error():
    err = one("domain: x\ntypes: [a, b\n")
    assert "YAML syntax error" in err.message
    assert err.location.line >= 2


def test_object_tags_are_refused_not_run(tmp_path):
    marker = tmp_path / "pwned"
    errs = errors_of(f"domain: !!python/object/apply:os.system ['touch {marker}']\n")
    assert "not allowed" in errs[0].message
    assert not marker.exists()


def test_wrong_value_type():
    err = one(RIVER.replace("types: [item, bank]", "types: 42"))
    assert "types must be a list of names or a mapping" in err.message


def test_flow_list_comma_pitfall_gets_a_hint():
    text = RIVER.replace("    precondition: farmer-at(?from) and opposite(?from, ?to)",
                         "    precondition: [farmer-at(?from), opposite(?from, ?to)]")
    err = one(text)
    assert "YAML syntax error" in err.message
    assert "'- item' line" in err.hint
    text = RIVER.replace("    precondition: farmer-at(?from) and opposite(?from, ?to)",
                         "    precondition: [farmer-at(?from), opposite(?from,to)]")
    err = one(text)
    assert "'- item' line" in err.hint


@pytest.mark.parametrize("old,new,message", [
    ("  item: [wolf, goat, cabbage]", "  item: [wolf, goat, wolf]", "duplicate object 'wolf'"),
    ("  item: [wolf, goat, cabbage]", "  itme: [wolf, goat, cabbage]", "unknown type 'itme'"),
    ("goal: at(wolf, right)", "goal: at(wolf, rigth)", "unknown name 'rigth'"),
    ("  - farmer-at(left)", "  - farmer-at(left, right)", "wrong arity"),
    ("  - farmer-at(left)", "  - farmer-at(?b)", "init entries are ground"),
    ("domain: river-crossing", "domain: rivers", "this problem is for domain 'rivers'"),
    ("goal: at(wolf, right)", "goals: at(wolf, right)", "unknown key 'goals'"),
])
def test_problem_mistakes(old, new, message):
    assert old in PROBLEM
    errs = errors_of(RIVER, PROBLEM.replace(old, new))
    assert any(message in e.message for e in errs), [e.render() for e in errs]
    assert all(e.location.file == "problem.yaml" for e in errs)


NUMERIC = """\
domain: counters
types: [box]
functions:
  n: [box]
numbers:
  cap: null
actions:
  inc:
    parameters: {b: box, k: 1..cap}
    precondition: n(?b) + ?k <= cap
    effect: n(?b) += ?k
"""


def test_numbers_must_be_set_by_the_problem():
    problem = "problem: p\nobjects: {box: [a]}\ninit: [n(a) = 0]\ngoal: n(a) = 2\n"
    errs = errors_of(NUMERIC, problem)
    assert any("number 'cap' is not set" in e.message for e in errs)
    d, p = load_text(NUMERIC, problem + "numbers: {cap: 2}\n")
    assert p.numbers == {"cap": 2}


def test_init_value_must_be_constant():
    problem = "problem: p\nobjects: {box: [a]}\nnumbers: {cap: 2}\ninit: [n(a) = n(a)]\ngoal: n(a) = 2\n"
    errs = errors_of(NUMERIC, problem)
    assert any("must be a constant integer" in e.message for e in errs)


def test_formula_where_number_expected_and_back():
    errs = errors_of(NUMERIC.replace("n(?b) + ?k <= cap", "n(?b) + ?k"))
    assert any("expected a formula" in e.message for e in errs)
    errs = errors_of(NUMERIC.replace("effect: n(?b) += ?k", "effect: n(?b) += n(?b) > 1"))
    assert any("expected a number" in e.message for e in errs)


def test_objects_compare_only_for_equality():
    errs = errors_of(RIVER.replace("farmer-at(?from) and opposite", "?from < ?to and opposite"))
    assert any("only be compared with = and !=" in e.message for e in errs)


def test_type_cycles_name_the_types_on_the_cycle():
    errs = errors_of("domain: d\ntypes: {a: b, b: c, c: b}\n")
    assert len(errs) == 1
    assert "b -> c -> b" in errs[0].message or "c -> b -> c" in errs[0].message
    err = one("domain: d\ntypes: {a: zz}\n")
    assert "unknown parent type 'zz'" in err.message and "'a'" not in err.hint.split("known:")[-1]


@pytest.mark.parametrize("text,what", [
    ('domain: d\ntypes: {"a b": object}\n', "type name"),
    ('domain: d\npredicates: {"p q": []}\n', "predicate name"),
    ('domain: d\nactions: {"a b": {effect: []}}\n', "action name"),
    ("domain: d\nactions: {and: {effect: []}}\n", "action name"),
])
def test_declared_names_are_checked(text, what):
    err = one(text)
    assert what in err.message


def test_an_object_may_not_shadow_a_predicate():
    errs = errors_of("domain: d\ntypes: [t]\npredicates: {at: [t]}\n",
                     "problem: p\nobjects: {t: [at]}\ngoal: at(at)\n")
    assert any("has the name of a predicate" in e.message for e in errs)


def test_wrong_domain_stops_at_the_mismatch():
    errs = errors_of(RIVER, PROBLEM.replace("domain: river-crossing", "domain: hanoi").replace("wolf", "d1"))
    assert len(errs) == 1 and "this problem is for domain 'hanoi'" in errs[0].message


def test_errors_inside_a_folded_block_point_at_the_token():
    text = RIVER.replace("eats(?a, ?b) and at(?a, ?s)", "eats(?a, ?b) and at(?s, ?a)")
    errs = errors_of(text)
    lines = text.splitlines()
    line = lines[errs[0].location.line - 1]
    assert line[errs[0].location.col - 1:].startswith("?s, ?a)")


def test_int_parameter_gets_a_range_hint():
    err = one("domain: d\npredicates: {p: [int]}\nactions:\n  a:\n    parameters: {n: int}\n    effect: p(?n)\n")
    assert "needs a range" in err.message and "0..capacity" in err.hint


def test_deeply_nested_expressions_are_refused_cleanly():
    err = one(RIVER.replace("precondition: farmer-at(?from) and opposite(?from, ?to)",
                            "precondition: " + "not " * 300 + "farmer-at(?from)"))
    assert "nested more than" in err.message


@pytest.mark.parametrize("old,new,hint", [
    ("      - at(?x, ?from)\n", "      - forall ?k - item: at(?k, ?from)\n", "because of the ': '"),
    ("precondition: farmer-at(?from) and opposite(?from, ?to)", "precondition: (and (farmer-at ?from))",
     "infix"),
])
def test_common_authoring_mistakes_get_specific_hints(old, new, hint):
    errs = errors_of(RIVER.replace(old, new, 1))
    assert any(hint in e.hint for e in errs), [e.render() for e in errs]


def test_init_mistakes_get_init_hints():
    errs = errors_of(NUMERIC, "problem: p\nobjects: {box: [a]}\nnumbers: {cap: 2}\ninit:\n  - n(a)\n"
                              "  - n(?b) = 0\ngoal: n(a) = 2\n")
    msgs = [e.message for e in errs]
    assert any("is a numeric function: give it a value" in m for m in msgs)
    assert any("init entries are ground" in m for m in msgs)


def test_a_type_used_as_an_object_says_so():
    errs = errors_of(RIVER, PROBLEM.replace("goal: at(wolf, right)", "goal: at(wolf, bank)"))
    assert any("'bank' is a type, not an object" in e.message for e in errs)


def test_multiline_plain_strings_are_located_on_the_right_line():
    errs = errors_of(RIVER, PROBLEM.replace("goal: at(wolf, right)", "goal: at(wolf, right)\n  and att(goat, right)"))
    assert len(errs) == 1
    assert (errs[0].location.line, errs[0].location.col) == (10, 7)


def test_objects_written_object_first_get_the_order_and_no_cascade():
    problem = PROBLEM.replace("  item: [wolf, goat, cabbage]\n  bank: [left, right]\n",
                              "  wolf: item\n  goat: item\n  cabbage: item\n  bank: [left, right]\n")
    errs = errors_of(RIVER, problem)
    assert [e.location.line for e in errs] == [4, 5, 6], [e.render() for e in errs]
    assert "'wolf: item'" in errs[0].message and "'item: [wolf]'" in errs[0].hint


def test_a_misspelt_section_is_one_error_and_read_as_meant():
    # 'predicate:' for 'predicates:' was followed by a "none is declared" error for every use
    text = RIVER.replace("predicates:", "predicate:", 1)
    assert text != RIVER
    e = one(text, PROBLEM)
    assert "unknown key 'predicate'" in e.message and "predicates" in e.hint


def test_a_misspelt_effect_is_still_checked():
    text = RIVER.replace("effect:", "efect:", 1)
    assert text != RIVER
    e = one(text, PROBLEM)  # not also "missing field 'effect'"
    assert "unknown key 'efect'" in e.message
    bad = text.replace("efect:\n", "efect:\n      - nosuch(?from)\n", 1)
    assert bad != text
    msgs = [x.message for x in errors_of(bad, PROBLEM)]
    assert any("nosuch" in m for m in msgs), msgs  # what was written under the misspelt key is read


FULL_PROBLEM = """\
problem: p
domain: river-crossing
objects:
  item: [wolf, goat, cabbage]
  bank: [left, right]
init:
  - farmer-at(left)
  - at(wolf, left)
  - at(goat, left)
  - eats(wolf, goat)
  - opposite(left, right)
goal:
  - at(wolf, right)
  - at(goat, right)
"""


@pytest.mark.parametrize("name, says", [
    ("and", "'and' is a keyword and cannot be used as object name"),
    ("not", "'not' is a keyword and cannot be used as object name"),
    ("-wolf", "'-wolf' is not a valid object name"),
    ("at", "the object 'at' has the name of a predicate or function"),
])
def test_a_refused_object_name_is_one_error_not_one_per_use(name, says):
    # its uses were reported again: "'and' is a keyword and cannot stand here" per fact, or '-wolf' read as a
    # negated number and 'wolf' as unknown (7 errors for -wolf), or at(at, right) as a wrong arity
    text = FULL_PROBLEM.replace("[wolf,", f"[{name},").replace("(wolf,", f"({name},")
    e = one(RIVER, text)
    assert says in e.message and e.location.line == 4


def test_the_uses_of_a_refused_name_hide_no_other_entry():
    text = FULL_PROBLEM.replace("[wolf,", "[and,").replace("(wolf,", "(and,").replace("at(goat, right)",
                                                                                       "at(goat, nowhere)")
    msgs = [x.message for x in errors_of(RIVER, text)]
    assert len(msgs) == 2 and "unknown name 'nowhere'" in msgs[1], msgs


PRED_DOMAIN = """\
domain: d
types: [item]
predicates: {at: [item], lit: []}
functions: {level: []}
actions:
  move:
    parameters: {x: item, y: item}
    precondition: at(?x)
    effect:
      - not at(?x)
      - at(?y)
"""


@pytest.mark.parametrize("init, goal, expected", [
    # the facts and goals that call the predicate are still checked: only the object's uses are skipped
    ("[at(a), at(q)]", "[at(zz)]", ["unknown name 'q'", "unknown name 'zz'"]),
    ("[at(a)]", "[\"at(a, a)\"]", ["wrong arity"]),
    ("[at(a), level = 2]", "[at(nowhere)]", ["unknown name 'nowhere'"]),
    # the object in an argument's place: that entry is the declaration's error, and only it
    ("[at(a), at(at)]", "[at(at)]", []),
    ("[at(a)]", "[lit, at( at )]", []),
    # an entry that also names the object as an argument is still checked for the rest (was skipped whole)
    ("[at(a)]", "[\"at(at) and at(zz)\"]", ["unknown name 'zz'"]),
    ("[at(at), at(q)]", "[at(a)]", ["unknown name 'q'"]),
])
def test_an_object_named_like_a_predicate_hides_no_other_error(init, goal, expected):
    problem = f"problem: p\ndomain: d\nobjects: {{item: [a, at]}}\ninit: {init}\ngoal: {goal}\n"
    msgs = [x.message for x in errors_of(PRED_DOMAIN, problem)]
    assert msgs[0] == "the object 'at' has the name of a predicate or function", msgs
    assert len(msgs) == 1 + len(expected), msgs
    for m, want in zip(msgs[1:], expected):
        assert want in m, msgs


@pytest.mark.parametrize("name", ["lit", "level"])
def test_an_object_named_like_a_nullary_predicate_or_function_keeps_their_bare_uses(name):
    # 'lit' or 'level = 2' written bare is the predicate or function, not the object: their errors are reported
    problem = (f"problem: p\ndomain: d\nobjects: {{item: [a, {name}]}}\ninit: [at(a), level = 2]\n"
               "goal: [lit and at(a) and level > nope]\n")
    msgs = [x.message for x in errors_of(PRED_DOMAIN, problem)]
    assert len(msgs) == 2 and "unknown name 'nope'" in msgs[1], msgs


@pytest.mark.parametrize("old, new, where", [
    ("precondition: farmer-at(?from) and opposite(?from, ?to)", "precondition: true", "expected formula text"),
    ("item: [wolf, goat, cabbage]", "item: [wolf, goat, cabbage, on]", "object name must be a name"),
])
def test_a_yaml_boolean_where_a_word_belongs_says_to_quote_it(old, new, where):
    if old.startswith("precondition"):
        domain, problem = RIVER.replace(old, new, 1), FULL_PROBLEM
        assert domain != RIVER
    else:
        domain, problem = RIVER, FULL_PROBLEM.replace(old, new, 1)
        assert problem != FULL_PROBLEM
    msgs = [e.message + " " + e.hint for e in errors_of(domain, problem)]
    assert any(where in m and "quote the word" in m for m in msgs), msgs


def test_objects_written_as_a_list_are_one_error_and_their_uses_raise_nothing_more():
    problem = FULL_PROBLEM.replace("objects:\n  item: [wolf, goat, cabbage]\n  bank: [left, right]\n",
                                   "objects: [wolf, goat, cabbage, left, right]\n")
    assert problem != FULL_PROBLEM
    msgs = [x.message for x in errors_of(RIVER, problem)]  # was also 'unknown name' for each use in init and goal
    assert msgs == ["objects must be a mapping"], msgs
