"""Binding parameters through static facts (the join) grounds exactly what enumerating every binding does:
the same ground actions, in the same order, on every shipped puzzle and every tests/pddl domain."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tamp.lang.load import load
from tamp.task.ground import ground

ROOT = Path(__file__).resolve().parent.parent.parent
PDDL = ROOT / "tests" / "pddl"


def _yaml_pairs() -> list[tuple[Path, Path]]:
    """Every shipped problem with the domain of its 'domain:' name."""
    by_name = {yaml.safe_load(d.read_text())["domain"]: d for d in sorted((ROOT / "domains").glob("*.yaml"))}
    return [(by_name[yaml.safe_load(p.read_text())["domain"]], p) for p in sorted((ROOT / "problems").glob("*.yaml"))]


def _pddl_pairs() -> list[tuple[Path, Path]]:
    out = []
    for d in sorted(PDDL.glob("*-domain.pddl")):
        stem = d.name[:-len("-domain.pddl")]
        out += [(d, p) for p in sorted(PDDL.glob(f"{stem}-*.pddl")) if p != d]
    return out


PAIRS = _yaml_pairs() + _pddl_pairs()


def _actions(task) -> list[tuple]:
    return [(a.index, a.label, a.pos, a.neg, repr(a.condition), a.add, a.delete, repr(a.assign), repr(a.change),
             repr(a.cost), a.skill) for a in task.actions]


def test_every_puzzle_is_covered():
    assert len(_yaml_pairs()) == len(list((ROOT / "problems").glob("*.yaml"))) >= 10
    assert len(_pddl_pairs()) >= 7


@pytest.mark.parametrize("domain,problem", PAIRS, ids=[p.name for _, p in PAIRS])
def test_the_join_grounds_the_same_actions(domain, problem):
    d, p = load(domain, problem)
    joined, plain = ground(d, p), ground(d, p, join=False)
    assert _actions(joined) == _actions(plain)
    assert joined.facts == plain.facts and joined.init_facts == plain.init_facts


def test_the_join_binds_a_grid_without_trying_every_pair(tmp_path):
    """visitall's move(?cur ?next) with static connected: 40x40 places, 4 neighbours each. Enumerating every
    pair tries 2.56 million bindings (over the default limit of a million); the join tries ~8,000."""
    n = 40
    places = [f"p{x}-{y}" for x in range(n) for y in range(n)]
    conn = [f"(connected p{x}-{y} p{x + dx}-{y + dy})" for x in range(n) for y in range(n)
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)) if 0 <= x + dx < n and 0 <= y + dy < n]
    (tmp_path / "d.pddl").write_text(
        "(define (domain grid) (:requirements :typing) (:types place)\n"
        "  (:predicates (at-robot ?x - place) (visited ?x - place) (connected ?x ?y - place))\n"
        "  (:action move :parameters (?cur ?next - place)\n"
        "    :precondition (and (at-robot ?cur) (connected ?cur ?next))\n"
        "    :effect (and (at-robot ?next) (not (at-robot ?cur)) (visited ?next))))")
    (tmp_path / "p.pddl").write_text(
        f"(define (problem g) (:domain grid) (:objects {' '.join(places)} - place)\n"
        f"  (:init (at-robot p0-0) (visited p0-0) {' '.join(conn)})\n  (:goal (visited p1-1)))")
    d, p = load(tmp_path / "d.pddl", tmp_path / "p.pddl")
    task = ground(d, p)
    assert len(task.actions) == len(conn) == 6240
    with pytest.raises(Exception, match="more than 1,000,000 parameter bindings"):
        ground(d, p, join=False)
