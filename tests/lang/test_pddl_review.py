"""What a new user's review of the PDDL import found (their inputs, inline): every case is a located
message on stderr and exit 2 (or a located warning and exit 0), never a silent change of meaning."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.cli import main


def _run(tmp_path: Path, capsys, domain: str, problem: str | None = None, command: str = "validate") -> tuple[int, str]:
    """Run ``tamp COMMAND d.pddl [p.pddl]``; stderr with the directory cut off the file names."""
    dp = tmp_path / "d.pddl"
    dp.write_text(domain)
    args = [command, str(dp)]
    if problem is not None:
        pp = tmp_path / "p.pddl"
        pp.write_text(problem)
        args.append(str(pp))
    capsys.readouterr()
    rc = main(args)
    err = capsys.readouterr().err.replace(f"{tmp_path}/", "")
    assert "Traceback" not in err
    return rc, err


def _refused(tmp_path, capsys, domain, problem=None, command="validate") -> str:
    rc, err = _run(tmp_path, capsys, domain, problem, command)
    assert rc == 2, err
    return err


DUP_EFFECT = ("(define (domain de) (:requirements :strips) (:predicates (p) (q))\n"
              " (:action a :parameters () :precondition (p) :effect (q) :effect (not (p))))")
DUP_PRE = ("(define (domain dk) (:requirements :strips) (:predicates (p) (q))\n"
           " (:action a :parameters () :precondition (p) :precondition (q) :effect (not (p))))")
GRIPPER = """(define (domain gripper-strips)
  (:predicates (room ?r) (ball ?b) (gripper ?g) (at-robby ?r) (at ?b ?r) (free ?g) (carry ?o ?g))
  (:action move :parameters (?from ?to)
    :precondition (and (room ?from) (room ?to) (at-robby ?from))
    :effect (and (at-robby ?to) (not (at-robby ?from)))))"""
BW = """(define (domain blocksworld) (:requirements :strips :typing) (:types block)
  (:predicates (clear ?x - block) (ontable ?x - block) (handempty) (on ?x - block ?y - block))
  (:action pick :parameters (?x - block) :precondition (clear ?x) :effect (not (clear ?x))))"""


# -- 1: a repeated key or section never silently replaces the first
@pytest.mark.parametrize("domain,expected", [
    (DUP_EFFECT, "d.pddl:2:58: a second ':effect' in action 'a' (the first is at 2:46; join the two with '(and ...)')"),
    (DUP_PRE, "d.pddl:2:46: a second ':precondition' in action 'a' (the first is at 2:28"),
    ("(define (domain d) (:predicates (p)) (:action a :parameters () :parameters () :effect (p)))",
     "d.pddl:1:64: a second ':parameters' in action 'a' (the first is at 1:49; give one parameter list)"),
])
def test_a_repeated_action_key_is_refused(tmp_path, capsys, domain, expected):
    assert expected in _refused(tmp_path, capsys, domain)


def test_a_repeated_declaring_section_is_merged_with_a_warning(tmp_path, capsys):
    rc, err = _run(tmp_path, capsys, "(define (domain ds) (:requirements :strips) (:predicates (p)) (:predicates (q))\n"
                   " (:action a :parameters () :precondition (p) :effect (q)))",
                   "(define (problem p) (:domain ds) (:init (p)) (:init) (:goal (q)))", "run")
    assert rc == 0
    assert "tamp: warning: d.pddl:1:63: a second '(:predicates ...)' section: read as part of the first" in err
    assert "tamp: warning: p.pddl:1:46: a second '(:init ...)' section" in err


@pytest.mark.parametrize("problem,expected", [
    ("(define (problem dg) (:domain d) (:init) (:goal (q)) (:goal (p)))",
     "p.pddl:1:54: a second '(:goal ...)' section (the first is at 1:42; join the two formulas with '(and ...)')"),
    ("(define (problem dg) (:domain d) (:domain d) (:goal (q)))", "p.pddl:1:34: a second '(:domain ...)' section"),
    ("(define (problem dg) (:domain d) (:goal (q)) (:metric minimize (total-cost)) (:metric minimize (total-cost)))",
     "p.pddl:1:78: a second '(:metric ...)' section"),
])
def test_a_repeated_problem_section_that_cannot_merge_is_refused(tmp_path, capsys, problem, expected):
    assert expected in _refused(tmp_path, capsys, "(define (domain d) (:predicates (p) (q)))", problem)


# -- 2
def test_a_type_declared_twice_with_different_parents_is_refused(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain tt2) (:requirements :typing) (:types a - thing b - thing a - other)\n"
                   " (:predicates (p ?x - a)))")
    assert "d.pddl:1:74: the type 'a' is declared twice, below thing and below other (the first is at 1:54" in err


# -- 3
@pytest.mark.parametrize("domain,init", [
    (GRIPPER, "(room rooma) (room roomb) (at-robby rooma) (at 10 (room roomb))"),
    (BW, "(clear rooma) (handempty) (at 10 (clear roomb))"),
])
def test_a_timed_initial_literal_is_named_even_with_an_at_predicate(tmp_path, capsys, domain, init):
    name = domain.split("(domain ")[1].split(")")[0]
    typed = " - block" if "block" in domain else ""
    err = _refused(tmp_path, capsys, domain, f"(define (problem tl) (:domain {name}) (:objects rooma roomb{typed})\n"
                   f"  (:init {init})\n  (:goal (and)))")
    assert "'(at TIME ...)': timed initial literals (the requirement ':timed-initial-literals') is not supported" \
        in err
    assert "unknown object" not in err and err.count("\n") == 1


# -- 4
def test_a_paren_too_many_is_reported_where_the_action_closes(tmp_path, capsys):
    err = _refused(tmp_path, capsys, """(define (domain ecm)
  (:requirements :strips)
  (:predicates (p ?x) (q ?x))
  (:action a :parameters (?x)
    :precondition (p ?x))
    :effect (q ?x))
  (:action b :parameters (?x)
    :precondition (q ?x)
    :effect (p ?x)))""")
    assert err == ("tamp: error: d.pddl:5:25: this ')' closes the action 'a' early (':effect' at 6:5 still belongs "
                   "to it: remove one ')' here or before)\n")


def test_a_paren_too_many_is_reported_where_define_closes(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain ub2)\n  (:requirements :strips)\n  (:predicates (p ?x) (q ?x)))\n"
                   "  (:action a :parameters (?x)\n    :precondition (p ?x)\n    :effect (q ?x)))")
    assert err.startswith("tamp: error: d.pddl:3:30: this ')' closes 'define' early ('(:action' at 4:3")


# -- 14
def test_a_nameless_action(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain an) (:predicates (p)) (:action :parameters () :effect (p)))")
    assert "d.pddl:1:48: the action has no name (write '(:action NAME :parameters ...)')" in err


# -- 8: PDDL gone wrong gets PDDL's message, not YAML's
@pytest.mark.parametrize("text,expected", [
    ("(domain nd\n  (:predicates (p)))\n", "d.pddl:1:1: expected '(define (domain NAME) ...)'"),
    ("()\n", "d.pddl:1:1: expected '(define (domain NAME) ...)'"),
    (":requirements\n", "d.pddl:1:1: expected '(define (domain NAME) ...)'"),
    ("; only a comment\n", "d.pddl:1:1: the file is empty: expected '(define (domain NAME) ...)'"),
    ("", "d.pddl:1:1: the file is empty: expected '(define (domain NAME) ...)'"),
])
def test_pddl_shaped_files_get_the_pddl_message(tmp_path, capsys, text, expected):
    err = _refused(tmp_path, capsys, text)
    assert expected in err and "mapping" not in err


# -- 9
@pytest.mark.parametrize("effect,word", [("(exists (?y) (p ?y))", "exists"), ("(or (p ?x) (q ?x))", "or")])
def test_a_formula_connective_in_an_effect(tmp_path, capsys, effect, word):
    err = _refused(tmp_path, capsys, "(define (domain d) (:predicates (p ?x) (q ?x))\n"
                   f" (:action a :parameters (?x) :effect {effect}))")
    assert f"d.pddl:2:39: '{word}' is not allowed in an effect (effects are and, not, forall, when, " \
           "increase/decrease/assign and atoms)" in err


# -- 10: the cause once, no follow-on errors
BW_SIG = ("(define (domain blocksworld) (:requirements :strips :typing) (:types block)\n"
          " (:predicates (clear ?x - block) (ontable ?x - block) (handempty) (on ?x - block ?y - block)){}\n)")


@pytest.mark.parametrize("domain,problem,expected", [
    (BW_SIG.format(""), "(define (problem pt) (:domain blocksworld)\n  (:objects a b - blok)\n"
     "  (:init (clear a) (ontable a) (clear b) (ontable b) (handempty))\n  (:goal (on a b)))",
     "tamp: error: p.pddl:2:13: unknown type 'blok' of object 'a' (did you mean 'block'?)\n"),
    ("(define (domain ms) (:requirements :strips)\n  (:predicate (p ?x))\n"
     "  (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))", None,
     "tamp: error: d.pddl:2:3: unknown section ':predicate' (did you mean ':predicates'?)\n"),
    ("(define (domain pq) (:predicates (p ?x))\n  (:action a :parameters (x) :precondition (p x) :effect (not (p x))))",
     None, "tamp: error: d.pddl:2:27: expected a variable such as '?x', got 'x' (variables start with '?')\n"),
    (BW_SIG.format("\n (:action a :parameters (?x - blok) :precondition (clear ?x) :effect (not (clear ?x)))"), None,
     "tamp: error: d.pddl:3:26: unknown type 'blok' of parameter '?x' (did you mean 'block'?)\n"),
])
def test_one_mistake_is_one_error(tmp_path, capsys, domain, problem, expected):
    assert _refused(tmp_path, capsys, domain, problem) == expected


def test_built_ins_are_never_listed_as_known_predicates(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain d) (:predicates (q))\n"
                   " (:action a :parameters () :precondition (zzz) :effect (q)))")
    assert "unknown predicate or function 'zzz' (known: q)" in err and "abs" not in err


# -- 11
def test_a_misspelt_requirement_is_suggested(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain d)\n  (:requirements :strips :typng))")
    assert "d.pddl:2:26: unknown requirement ':typng' (did you mean ':typing'?)" in err


# -- 6: in argument position only objects are suggested
def test_an_unknown_goal_object_suggests_an_object_not_a_predicate(tmp_path, capsys):
    err = _refused(tmp_path, capsys, GRIPPER, "(define (problem pg) (:domain gripper-strips)\n"
                   "  (:objects rooma roomb ball1 left)\n  (:init (room rooma) (at ball1 rooma))\n"
                   "  (:goal (at ball9 roomb)))")
    assert "p.pddl:4:14: unknown name 'ball9' (did you mean 'ball1'?)" in err


def test_a_yaml_goal_suggests_the_object_whatever_its_case(tmp_path, capsys):
    dp = tmp_path / "d.pddl"
    dp.write_text(GRIPPER)
    pp = tmp_path / "p.yaml"
    pp.write_text("problem: g\ndomain: gripper-strips\nobjects:\n  object: [rooma, roomb, ball1]\n"
                  "init:\n  - room(rooma)\ngoal:\n  - at(Ball1, RoomB)\n")
    assert main(["validate", str(dp), str(pp)]) == 2
    err = capsys.readouterr().err
    assert "unknown name 'Ball1' (did you mean 'ball1'?)" in err and "did you mean 'roomb'?" in err
    assert "'room'?" not in err and "'ball'?" not in err


# -- 7: tamp's keywords cannot name objects
def test_an_object_named_after_a_keyword_is_refused_where_declared(tmp_path, capsys):
    err = _refused(tmp_path, capsys, BW_SIG.format(""), "(define (problem kw) (:domain blocksworld)\n"
                   "  (:objects and forbid b - block)\n  (:init (clear and) (clear forbid) (handempty))\n"
                   "  (:goal (on b forbid)))")
    lines = err.splitlines()
    assert lines[0].startswith("tamp: error: p.pddl:2:13: 'and' is reserved in tamp and cannot name an object "
                               "(rename the object: tamp's formulas reserve always, and, exists")
    assert lines[1].startswith("tamp: error: p.pddl:2:17: 'forbid' is reserved") and len(lines) == 2


# -- 17: non-standard PDDL: refused or warned, never silent
@pytest.mark.parametrize("problem,expected", [
    ("(define (problem nd) (:objects a - block) (:init (clear a)) (:goal (clear a)))",
     "tamp: warning: p.pddl:1:18: the problem has no '(:domain NAME)' (it is read against the domain given, "
     "'blocksworld'; standard PDDL requires the section)"),
    ("(define (problem pd) (:domain blocksworld) (:objects a b - block a - block) (:init) (:goal (clear a)))",
     "tamp: warning: p.pddl:1:66: the object 'a' is declared twice (declare it once)"),
    ("(define (problem dots) (:domain blocksworld) (:objects b.1 b#2 blöck1 - block) (:init) (:goal (clear b.1)))",
     "tamp: warning: p.pddl:1:56: 'b.1' is not a standard PDDL name (PDDL names are a letter, then letters, "
     "digits, '-' and '_'; other planners may refuse it)"),
])
def test_non_standard_problems_are_warned_of(tmp_path, capsys, problem, expected):
    rc, err = _run(tmp_path, capsys, BW_SIG.format(""), problem)
    assert rc == 0 and expected in err


def test_a_quoted_domain_name_is_refused(tmp_path, capsys):
    assert "d.pddl:1:17: the domain name \"str\" holds '\"' (PDDL names are words" in \
        _refused(tmp_path, capsys, '(define (domain "str") (:requirements :strips))')


def test_an_int_function_type_is_warned_of(tmp_path, capsys):
    rc, err = _run(tmp_path, capsys, "(define (domain fi) (:requirements :numeric-fluents) (:functions (f) - int))")
    assert rc == 0 and "tamp: warning: d.pddl:1:72: '- int' is not standard PDDL (write '- number'" in err


# -- 12: YAML conditional effects: a misspelt key is named, an unknown type hides nothing
NESTED = """domain: nested
types: [light]
predicates:
  lit: [light]
actions:
  press:
    parameters: {l: light}
    effect:
      - forall: ?m - lihgt
        when: lit(?n)
        then:
          - lit(?m)
          - not lti(?m)
      - when: lit(?l)
        than:
          - lit(?l)
"""


def test_yaml_conditional_effect_mistakes_are_all_reported(tmp_path, capsys):
    dp = tmp_path / "d.yaml"
    dp.write_text(NESTED)
    assert main(["validate", str(dp)]) == 2
    err = capsys.readouterr().err.replace(f"{tmp_path}/", "")
    assert err == ("tamp: error: d.yaml:9:24: unknown type 'lihgt' (did you mean 'light'?)\n"
                   "tamp: error: d.yaml:10:19: unbound variable '?n' (declare it as an action parameter or with "
                   "exists/forall)\n"
                   "tamp: error: d.yaml:13:17: unknown predicate 'lti' in effect (did you mean 'lit'?)\n"
                   "tamp: error: d.yaml:15:9: unknown key 'than' in a conditional effect (did you mean 'then'?)\n")


def test_a_conditional_effect_without_then(tmp_path, capsys):
    dp = tmp_path / "d.yaml"
    dp.write_text(NESTED.replace("than:\n          - lit(?l)\n", "").replace("lihgt", "light").replace("?n", "?m")
                  .replace("lti", "lit"))
    assert main(["validate", str(dp)]) == 2
    assert "d.yaml:14:9: a conditional effect needs 'then:' with its effects below" in capsys.readouterr().err


# -- 13: what grounding refuses in every problem, 'validate DOMAIN' refuses too
NUM = "(define (domain n) (:requirements :numeric-fluents :adl :action-costs) (:predicates (p) (q)) (:functions (f))\n" \
      " (:action a :parameters () :precondition (p) :effect (and {})))"


@pytest.mark.parametrize("effect,expected", [
    ("(increase (total-cost) -3)", "d.pddl:2:82: action 'a' has a negative cost (-3) (costs must be >= 0)"),
    ("(assign (f) 1) (assign (f) 2)", "d.pddl:2:74: action 'a' assigns '(f)' twice (the first is at 2:59"),
    ("(when (q) (assign (f) 1)) (assign (f) 2)",
     "d.pddl:2:85: action 'a' assigns '(f)' twice when its 'when' conditions hold (the first is at 2:69"),
    ("(increase (f) 1) (assign (f) 5)", "d.pddl:2:76: action 'a' both assigns and changes '(f)' (the first is at 2:59"),
])
def test_validate_domain_refuses_what_run_would(tmp_path, capsys, effect, expected):
    assert expected in _refused(tmp_path, capsys, NUM.format(effect))


def test_two_increases_of_one_term_are_fine(tmp_path, capsys):
    assert _run(tmp_path, capsys, NUM.format("(increase (f) 1) (increase (f) 2)"))[0] == 0


# -- 18
def test_a_type_mismatch_in_init_says_an_object(tmp_path, capsys):
    err = _refused(tmp_path, capsys, BW_SIG.format(""), "(define (problem p) (:domain blocksworld) (:objects t)\n"
                   "  (:init (clear t)) (:goal (and)))")
    assert "p.pddl:2:17: type mismatch: 't' is an object, 'clear' wants a block" in err


def test_a_directory_given_as_a_file_names_both_syntaxes(tmp_path, capsys):
    assert main(["run", str(tmp_path), str(tmp_path)]) == 2
    assert "give the path of a .yaml or .pddl file" in capsys.readouterr().err


def test_a_constant_listed_again_among_the_objects_is_one_object_without_a_warning(tmp_path, capsys):
    rc, err = _run(tmp_path, capsys, "(define (domain c) (:types place) (:constants home - place)\n"
                   " (:predicates (at ?p - place)))",
                   "(define (problem c1) (:domain c) (:objects work home - place) (:init (at home)) (:goal (at work)))")
    assert rc == 0 and err == ""


def test_a_problem_closed_early_is_located(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain d) (:predicates (q)))",
                   "(define (problem p) (:domain d)\n  (:objects a))\n  (:init (q))\n  (:goal (q)))")
    assert err == ("tamp: error: p.pddl:2:15: this ')' closes 'define' early ('(:init' at 3:3 still belongs to it: "
                   "remove one ')' here or before)\n")


@pytest.mark.parametrize("domain,problem,expected", [
    ("(define (domain d) (:predicates (q)))", "(define (problem p) (:domain d) (:goals (q)))",
     "tamp: error: p.pddl:1:33: unknown section ':goals' (did you mean ':goal'?)\n"),
    ("(define (domain d) (:predicates (q)) (:acton a :parameters () :effect (zz)))", None,
     "tamp: error: d.pddl:1:38: unknown section ':acton' (did you mean ':action'?)\n"
     "tamp: error: d.pddl:1:72: unknown predicate 'zz' in effect (known: q)\n"),
])
def test_a_misspelt_section_is_read_as_meant(tmp_path, capsys, domain, problem, expected):
    assert _refused(tmp_path, capsys, domain, problem) == expected


NULLARY_DOMAIN = """(define (domain d) (:requirements :strips :typing) (:types null)
  (:predicates (no) (off ?x - null) (on ?x - null))
  (:action a :parameters (?x - null) :precondition (off ?x) :effect (on ?x)))
"""


@pytest.mark.parametrize("init, goal, more", [
    ("(off no) (off b)", "(on no)", []),
    ("(off no) (off b) (off q)", "(and (on no) (on zz) (on b))", ["unknown object 'q'", "unknown name 'zz'"]),
])
def test_an_object_named_like_a_predicate_is_one_error_in_pddl(tmp_path, capsys, init, goal, more):
    # its uses were reported again: 'unknown object' in init, 'a formula' as the goal's argument
    problem = f"(define (problem p) (:domain d) (:objects no b - null) (:init {init}) (:goal {goal}))\n"
    code, err = _run(tmp_path, capsys, NULLARY_DOMAIN, problem)
    lines = err.splitlines()
    assert code == 2 and len(lines) == 1 + len(more), lines
    assert "the object 'no' has the name of a predicate or function" in lines[0]
    for line, want in zip(lines[1:], more):
        assert want in line, lines
