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
    assert err.startswith("tamp: error: d.pddl:3:30: this ')' closes 'define' early ('(:action' at 4:4")


# -- 14
def test_a_nameless_action(tmp_path, capsys):
    err = _refused(tmp_path, capsys, "(define (domain an) (:predicates (p)) (:action :parameters () :effect (p)))")
    assert "d.pddl:1:48: the action has no name (write '(:action NAME :parameters ...)')" in err
