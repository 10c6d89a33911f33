"""PDDL read directly: classic domains solved to their optimum (cross-checked with Fast Downward when
installed), the supported fragment's constructs, and located refusals of everything else."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tamp.cli import main
from tamp.errors import ErrorList, InputError
from tamp.lang.load import load
from tamp.task.solve import solve_task
from tamp.task.validate import validate

PDDL = Path(__file__).resolve().parent.parent / "pddl"

# (domain, problem, optimum): each optimum worked out by hand (see the files' comments) and equal to
# Fast Downward's astar(blind()) on the same files
CLASSICS = [
    ("gripper-domain", "gripper-4", 11),
    ("blocksworld-domain", "blocksworld-5", 10),
    ("logistics-domain", "logistics-2", 18),
    ("hanoi-domain", "hanoi-4", 15),
    ("roads-domain", "roads-1", 14),  # action costs: 3 + 4 + 2 + 5, not the direct road of 20
    ("briefcase-domain", "briefcase-1", 6),  # ADL: forall + when
    ("fuel-domain", "fuel-1", 5),  # integer numeric fluents
]
NUMERIC = {"fuel-domain"}  # Fast Downward reads no numeric fluents


def _fast_downward() -> Path | None:
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        return None
    path = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return path if path.exists() else None


def _solve(domain: Path, problem: Path):
    d, p = load(domain, problem)
    sol = solve_task(d, p)
    return d, p, sol


@pytest.mark.parametrize("domain,problem,optimum", CLASSICS)
def test_classic_pddl_solved_to_the_optimum(domain, problem, optimum):
    d, p, sol = _solve(PDDL / f"{domain}.pddl", PDDL / f"{problem}.pddl")
    assert sol.status == "solved"
    assert sol.cost == optimum
    assert validate(d, p, sol.plan, sol.cost).ok


@pytest.mark.parametrize("domain,problem,optimum", [c for c in CLASSICS if c[0] not in NUMERIC])
def test_fast_downward_finds_the_same_optimum(domain, problem, optimum, tmp_path):
    fd = _fast_downward()
    if fd is None:
        pytest.skip("up-fast-downward is not installed (the [bench] extra)")
    assert _fd_cost(fd, PDDL / f"{domain}.pddl", PDDL / f"{problem}.pddl", tmp_path) == optimum


def _fd_cost(fd: Path, domain: Path, problem: Path, cwd: Path) -> int:
    out = subprocess.run([sys.executable, str(fd), str(domain), str(problem), "--search", "astar(blind())"],
                         cwd=cwd, capture_output=True, text=True, timeout=120)
    m = re.search(r"Plan cost: (\d+)", out.stdout)
    assert m, out.stdout[-2000:]
    return int(m.group(1))


def test_without_a_metric_fast_downward_and_tamp_count_steps(tmp_path):
    fd = _fast_downward()
    if fd is None:
        pytest.skip("up-fast-downward is not installed (the [bench] extra)")
    pp = tmp_path / "p.pddl"
    pp.write_text((PDDL / "roads-1.pddl").read_text().replace("(:metric minimize (total-cost))", ""))
    assert _fd_cost(fd, PDDL / "roads-domain.pddl", pp, tmp_path) == 1
    assert _solve(PDDL / "roads-domain.pddl", pp)[2].cost == 1


def test_fast_downward_refuses_the_numeric_instance(tmp_path):
    """Why fuel-1 has no FD comparison (its optimum, 5, is checked by hand above): FD's translator refuses it."""
    fd = _fast_downward()
    if fd is None:
        pytest.skip("up-fast-downward is not installed (the [bench] extra)")
    for domain in NUMERIC:
        out = subprocess.run([sys.executable, str(fd), str(PDDL / f"{domain}.pddl"), str(PDDL / "fuel-1.pddl"),
                              "--search", "astar(blind())"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert "Plan cost" not in out.stdout and "translate exit code" in out.stdout


# ------------------------------------------------------------ constructs


def _write(tmp_path: Path, domain: str, problem: str, names=("d.pddl", "p.pddl")) -> tuple[Path, Path]:
    dp, pp = tmp_path / names[0], tmp_path / names[1]
    dp.write_text(domain)
    pp.write_text(problem)
    return dp, pp


IPC_STYLE = """; comments, upper case, constants, untyped parameters, '- object', (not (= ..)), exists/forall
(DEFINE (DOMAIN Tiles)
  (:REQUIREMENTS :adl)
  (:types tile - object cell)
  (:constants home - cell)
  (:predicates (at ?t - tile ?c - cell) (free ?c - cell) (adj ?a ?b - cell) (painted ?c))
  (:action Slide
    :parameters (?t - tile ?from ?to - cell)
    :precondition (and (at ?t ?from) (free ?to) (or (adj ?from ?to) (adj ?to ?from)) (not (= ?from ?to)))
    :effect (and (not (at ?t ?from)) (at ?t ?to) (free ?from) (not (free ?to))))
  (:action paint
    :parameters (?c - cell)
    :precondition (and (not (painted ?c)) (exists (?t - tile) (at ?t ?c)) (imply (free ?c) (painted ?c)))
    :effect (painted ?c)))
"""
IPC_PROBLEM = """(define (problem Tiles-1) (:domain TILES)
  (:objects T1 - tile c1 c2 - cell home - cell)
  (:init (AT t1 c1) (free c2) (free home) (adj c1 c2) (adj c2 home))
  (:goal (and (at t1 home) (forall (?c - cell) (imply (not (free ?c)) (painted ?c))))))
"""


def test_ipc_style_features_read_and_solve(tmp_path):
    d, p, sol = _solve(*_write(tmp_path, IPC_STYLE, IPC_PROBLEM))
    assert d.name == "tiles" and "slide" in d.actions and d.constants == {"home": "cell"}
    assert p.objects["t1"] == "tile" and ("at", "t1", "c1") in p.init_facts
    assert sol.status == "solved" and sol.cost == 3  # slide, slide, paint(home)
    assert [s.action for s in sol.steps] == ["slide", "slide", "paint"]


def test_detected_by_content_not_by_extension(tmp_path):
    d1, p1 = _write(tmp_path, IPC_STYLE, IPC_PROBLEM, ("d.yaml", "p.txt"))
    d, p, sol = _solve(d1, p1)
    assert sol.cost == 3


def test_pddl_domain_with_a_yaml_problem(tmp_path):
    dp = PDDL / "gripper-domain.pddl"
    pp = tmp_path / "p.yaml"
    pp.write_text("problem: two\ndomain: gripper-strips\nobjects:\n  object: [ra, rb, b1, b2, l, r]\n"
                  "init:\n" + "".join(f"  - {f}\n" for f in ["room(ra)", "room(rb)", "ball(b1)", "ball(b2)", "gripper(l)",
                  "gripper(r)", "at-robby(ra)", "free(l)", "free(r)", "at(b1, ra)", "at(b2, ra)"])
                  + "goal:\n  - at(b1, rb)\n  - at(b2, rb)\n")
    _d, _p, sol = _solve(dp, pp)
    assert sol.cost == 5  # pick, pick, move, drop, drop


def test_no_metric_means_fewest_steps(tmp_path):
    text = (PDDL / "roads-1.pddl").read_text().replace("(:metric minimize (total-cost))", "")
    pp = tmp_path / "p.pddl"
    pp.write_text(text)
    _d, _p, sol = _solve(PDDL / "roads-domain.pddl", pp)
    assert sol.cost == 1 and [s.args for s in sol.steps] == [("a", "e")]


def test_conditional_effects_change_the_optimum(tmp_path):
    """With 'when (in ?x)' only the contents travel (put-in, move: 2); unconditionally everything does (move: 1)."""
    problem = ("(define (problem b2) (:domain briefcase) (:objects home office - location paper - portable)"
               " (:init (is-at home) (at paper home)) (:goal (at paper office)))")
    domain = (PDDL / "briefcase-domain.pddl").read_text()
    d1, p1 = _write(tmp_path, domain, problem, ("d1.pddl", "p.pddl"))
    plain = domain.replace("(when (in ?x) (and (at ?x ?l) (not (at ?x ?m))))", "(and (at ?x ?l) (not (at ?x ?m)))")
    assert plain != domain
    d2 = tmp_path / "d2.pddl"
    d2.write_text(plain)
    assert _solve(d1, p1)[2].cost == 2
    assert _solve(d2, p1)[2].cost == 1


def test_validator_applies_conditional_effects_and_rejects_a_tampered_plan():
    d, p, sol = _solve(PDDL / "briefcase-domain.pddl", PDDL / "briefcase-1.pddl")
    plan = sol.plan
    assert validate(d, p, plan, sol.cost).ok
    without_laptop = [s for s in plan if s != ("put-in", ("laptop", "home"))]
    without_laptop = [s for s in without_laptop if s != ("take-out", ("laptop",))]
    assert len(without_laptop) == len(plan) - 2
    v = validate(d, p, without_laptop)  # the briefcase moves, the laptop stays home: the goal fails
    assert not v.ok and "goal" in v.errors[0]


def test_conditions_are_read_in_the_state_before_the_action(tmp_path):
    """PDDL semantics: 'toggle' flips a light whatever order the two conditional effects are listed in."""
    domain = """(define (domain light) (:requirements :conditional-effects :negative-preconditions)
      (:predicates (on) (flipped))
      (:action toggle :parameters () :precondition ()
        :effect (and (when (on) (not (on))) (when (not (on)) (on)) (flipped))))"""
    problem = "(define (problem l) (:domain light) (:init) (:goal (and (on) (flipped))))"
    d, p, sol = _solve(*_write(tmp_path, domain, problem))
    assert sol.cost == 1
    problem2 = "(define (problem l) (:domain light) (:init (on)) (:goal (and (not (on)) (flipped))))"
    _d, _p, sol2 = _solve(*_write(tmp_path, domain, problem2, ("d2.pddl", "p2.pddl")))
    assert sol2.cost == 1


# ------------------------------------------------------------ refusals


def _errors(tmp_path, domain: str, problem: str = "") -> list[str]:
    dp, pp = _write(tmp_path, domain, problem or "(define (problem p) (:domain d) (:goal (and)))")
    with pytest.raises((ErrorList, InputError)) as info:
        load(dp, pp)
    e = info.value
    return [x.render() for x in (e.errors if isinstance(e, ErrorList) else [e])]


D = "(define (domain d)\n  (:requirements :strips)\n  (:predicates (p ?x) (q))\n{}\n)"
A = "  (:action a :parameters (?x) :precondition (p ?x) :effect (q))"


@pytest.mark.parametrize("domain,problem,expected", [
    ("(define (domain d)\n  (:requirements :strips :durative-actions))", "",
     "d.pddl:2:26: the requirement ':durative-actions' (durative actions (temporal planning)) is not supported "
     "(tamp reads the PDDL fragment :strips, :typing"),
    ("(define (domain d)\n  (:requirements :derived-predicates))", "", "d.pddl:2:18: the requirement "
     "':derived-predicates' (derived predicates (axioms)) is not supported"),
    (D.format("  (:derived (q) (p a))"), "", "d.pddl:4:3: '(:derived ...)': derived predicates (axioms) (the "
     "requirement ':derived-predicates') is not supported"),
    (D.format("  (:durative-action a :parameters () :duration (= ?duration 1) :condition () :effect ())"), "",
     "d.pddl:4:3: '(:durative-action ...)': durative actions (temporal planning)"),
    ("(define (domain d) (:types a b - (either c e)))", "", "d.pddl:1:34: 'either' types is not supported "
     "(declare a common supertype"),
    ("(define (domain d) (:functions (f) - object))", "", "d.pddl:1:38: the object-valued function 'f' (the "
     "requirement ':object-fluents') is not supported"),
    ("(define (domain d) (:functions (f)))\n", "(define (problem p) (:domain d) (:init (= (f) 2.5)) (:goal (and)))",
     "p.pddl:1:47: the real value 2.5 (real-valued fluents) is not supported (tamp's numeric state is integer"),
    (D.format(A), "(define (problem p) (:domain d) (:goal (q)) (:metric maximize (total-cost)))",
     "p.pddl:1:54: 'maximize' in ':metric' is not supported"),
    (D.format(A), "(define (problem p) (:domain d) (:init (at 5 (q))) (:goal (q)))",
     "p.pddl:1:40: '(at TIME ...)': timed initial literals"),
    (D.format(A), "(define (problem p) (:domain d) (:goal (preference g (q))))",
     "p.pddl:1:41: 'preference' (the requirement ':preferences') is not supported"),
    (D.format("  (:action a :parameters (?x) :effect (scale-up (f) 2))"), "", "d.pddl:4:40: 'scale-up' is not "
     "supported"),
    (D.format("  (:action a :parameters (?x)\n    :precondition (and (p ?x)\n    :effect (q))"), "",
     "d.pddl:5:19: this '(' is never closed (add ')' before ':effect' at 6:5)"),
    (D.format(A + ")"), "", "d.pddl:5:1: ')' without a matching '('"),
    (D.format("  (:action a :parameters (?x) :precondition (r ?x) :effect (q))"), "",
     "d.pddl:4:45: unknown predicate or function 'r'"),
    (D.format("  (:action a :parameters (?x) :precondition (p ?y) :effect (q))"), "",
     "d.pddl:4:48: unbound variable '?y'"),
    (D.format(A), "(define (problem p) (:domain d) (:objects o) (:init (p o) (p z)) (:goal (q)))",
     "p.pddl:1:62: unknown object 'z'"),
    (D.format(A), "(define (problem p) (:domain other) (:goal (q)))", "p.pddl:1:30: this problem is for domain "
     "'other', not 'd'"),
    ("(define (domain d) (:constants q)\n  (:predicates (q)))", "", "d.pddl:1:32: the constant 'q' has the name of a "
     "predicate or function"),
])
def test_refusals_and_errors_are_located(tmp_path, domain, problem, expected):
    errors = _errors(tmp_path, domain, problem)
    assert any(e.startswith(str(tmp_path / expected.split(":")[0])) and
               e[len(str(tmp_path)) + 1:].startswith(expected) for e in errors), errors


def test_an_unclosed_paren_is_reported_where_it_opens(tmp_path):
    errors = _errors(tmp_path, "(define (domain d)\n  (:predicates (p ?x)\n  (:action a :effect (p ?x)))")
    assert errors == [f"{tmp_path}/d.pddl:2:3: this '(' is never closed (add ')' before it: the next section '(:action' starts at 3:3)"]


def test_cli_refusal_is_one_line_and_exit_2(tmp_path, capsys):
    dp, pp = _write(tmp_path, "(define (domain d) (:requirements :durative-actions))",
                    "(define (problem p) (:domain d) (:goal (and)))")
    assert main(["validate", str(dp), str(pp)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and ":durative-actions" in err


@pytest.mark.parametrize("command", [["validate"], ["graph", "--format", "json"], ["explain"]])
def test_other_commands_read_pddl(command, capsys):
    assert main([command[0], str(PDDL / "hanoi-domain.pddl"), str(PDDL / "hanoi-4.pddl"), *command[1:]]) == 0
    assert capsys.readouterr().out


def test_numeric_conditional_effects_and_state_dependent_costs(tmp_path):
    """A coin box: 'insert' counts coins, and only while the box is open; 'open' costs what is inside."""
    domain = """(define (domain box) (:requirements :numeric-fluents :conditional-effects :action-costs)
      (:predicates (open))
      (:functions (coins) (total-cost) - number)
      (:action insert :parameters () :precondition (< (coins) 3)
        :effect (and (when (open) (increase (coins) 1)) (increase (total-cost) 1)))
      (:action toggle :parameters () :precondition ()
        :effect (and (when (open) (not (open))) (when (not (open)) (open))
                     (increase (total-cost) (+ (coins) 1)))))"""
    problem = """(define (problem b) (:domain box) (:init (= (coins) 0) (= (total-cost) 0))
      (:goal (and (>= (coins) 2) (not (open)))) (:metric minimize (total-cost)))"""
    d, p, sol = _solve(*_write(tmp_path, domain, problem))
    # toggle (open, cost 1), insert, insert (2), toggle (closed, costs coins + 1 = 3): 6
    assert sol.status == "solved" and sol.cost == 6
    assert [s.action for s in sol.steps] == ["toggle", "insert", "insert", "toggle"]
    assert validate(d, p, sol.plan, sol.cost).ok
    assert not validate(d, p, [sol.plan[1], sol.plan[0], sol.plan[2], sol.plan[3]]).ok  # a coin into a closed box
