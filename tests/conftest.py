"""Shared fixtures: paths to the shipped puzzles and a solve-and-validate helper."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from tamp.lang.load import load, read_domain, read_problem
from tamp.lang.yamlio import parse_yaml
from tamp.task.solve import solve_task
from tamp.task.validate import validate

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("TAMP_RERUN", "off")  # tests write a rerun recording only where they ask for one
if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
    # run as a background job of a non-interactive shell, pytest inherits SIGINT ignored, and so would every
    # tamp the tests start (an ignored signal stays ignored across exec): the Ctrl-C tests could never
    # interrupt it. A handler of our own is reset to the default in each child.
    signal.signal(signal.SIGINT, signal.default_int_handler)
DOMAINS = ROOT / "domains"
PROBLEMS = ROOT / "problems"

# a river problem with one item, for the scene tests to add a scene: to
ONE_GOAT = """problem: bad
domain: river-crossing
objects: {item: [goat], bank: [left, right]}
init:
  - farmer-at(left)
  - at(goat, left)
  - opposite(left, right)
  - opposite(right, left)
goal: at(goat, right)
"""


def solve_files(domain: str, problem: str, search: str = "dijkstra", heuristic: str = "hmax"):
    """Solve shipped files and re-check the plan with the independent validator."""
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    sol = solve_task(d, p, search, heuristic)
    if sol:
        v = validate(d, p, sol.plan, sol.cost)
        assert v.ok, v.errors
    return d, p, sol


def load_text(domain_text: str, problem_text: str | None = None):
    """Load a domain (and problem) from strings, for tiny hand-written fixtures."""
    y, errors = parse_yaml(domain_text, "domain.yaml")
    d = read_domain(y, "domain.yaml", errors)
    if problem_text is None:
        return d
    y, errors = parse_yaml(problem_text, "problem.yaml")
    return d, read_problem(y, "problem.yaml", d, errors)


def solve_text(domain_text: str, problem_text: str, search: str = "dijkstra", heuristic: str = "hmax"):
    d, p = load_text(domain_text, problem_text)
    sol = solve_task(d, p, search, heuristic)
    if sol:
        v = validate(d, p, sol.plan, sol.cost)
        assert v.ok, v.errors
    return sol


@pytest.fixture
def river():
    return load(DOMAINS / "river.yaml", PROBLEMS / "default.yaml")


def text_errors(domain: str, problem: str | None = None, syntax: str = "yaml") -> list[str]:
    """The rendered errors of a domain (and problem) text, files named domain.yaml and problem.yaml
    (``syntax="pddl"``: domain.pddl and problem.pddl, read as PDDL)."""
    from tamp.errors import ErrorList, InputError
    from tamp.lang.load import domain_from_text, load_texts

    with pytest.raises((ErrorList, InputError)) as info:
        if problem is None:
            domain_from_text(domain, f"domain.{syntax}")
        else:
            load_texts(domain, f"domain.{syntax}", problem, f"problem.{syntax}")
    e = info.value
    return [x.render() for x in (e.errors if isinstance(e, ErrorList) else [e])]
