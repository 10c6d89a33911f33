"""'tamp convert --to yaml' on YAML input: the whole puzzle is written back, and the rewrite is a fixed point.

For every shipped domain/problem pair: the rewritten pair loads into the same model (constraints, numbers,
skills, scene and all), ``tamp run --json`` gives the same result (states, transitions, goal states, plan,
cost and, with a scene, the same motions with the same seed), and rewriting the rewrite gives the same bytes.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
import yaml

from tamp.cli import main
from tamp.lang.load import load, load_texts
from tests.conftest import DOMAINS, PROBLEMS


def _pairs() -> list[tuple[str, str]]:
    names = {yaml.safe_load(f.read_text())["domain"]: f.name for f in sorted(DOMAINS.glob("*.yaml"))}
    return [(names[yaml.safe_load(p.read_text())["domain"]], p.name) for p in sorted(PROBLEMS.glob("*.yaml"))]


PAIRS = _pairs()


def model(domain, problem) -> tuple:
    """The loaded pair without what names the file it came from; the scene as plain data (it keeps its lines)."""
    d, p = load(domain, problem)
    scene = p.scene.plain() if p.scene is not None else None
    return dataclasses.replace(d, file=""), dataclasses.replace(p, file="", scene=None), scene


_TIMES = {"seconds", "time_s", "ms"}


def _untimed(x):
    if isinstance(x, dict):
        return {k: _untimed(v) for k, v in x.items() if k not in _TIMES}
    if isinstance(x, list):
        return [_untimed(v) for v in x]
    return x


def run_json(capsys, domain, problem) -> tuple[int, dict]:
    capsys.readouterr()
    code = main(["run", str(domain), str(problem), "--json", "--rerun", "off"])
    return code, _untimed(json.loads(capsys.readouterr().out))


def convert(capsys, domain, problem, out: Path) -> tuple[list[Path], str]:
    capsys.readouterr()
    assert main(["convert", str(domain), str(problem), "--to", "yaml", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    return [Path(p) for p in captured.out.split()], captured.err


def test_every_shipped_puzzle_is_paired():
    assert len(PAIRS) == len(list(PROBLEMS.glob("*.yaml"))) >= 12
    assert {d for d, _ in PAIRS} == {f.name for f in DOMAINS.glob("*.yaml")}


@pytest.mark.parametrize("domain,problem", PAIRS)
def test_yaml_to_yaml_keeps_the_whole_puzzle(domain, problem, tmp_path, capsys):
    dp, pp = DOMAINS / domain, PROBLEMS / problem
    (d1, p1), err = convert(capsys, dp, pp, tmp_path / "once")
    assert err == ""  # YAML holds every part: nothing to warn about
    assert model(d1, p1) == model(dp, pp)
    original = run_json(capsys, dp, pp)
    assert original[1]["states"] > 1
    assert run_json(capsys, d1, p1) == original
    # and the rewrite is the normal form: rewriting it again changes no byte
    (d2, p2), _ = convert(capsys, d1, p1, tmp_path / "twice")
    assert d2.read_bytes() == d1.read_bytes()
    assert p2.read_bytes() == p1.read_bytes()


EVERYTHING_DOMAIN = """\
domain: all-keys
description: every key of the language, for the round trip
types:
  place:
  room: place
  station: place
  thing: object
constants:
  station: [dock]
predicates:
  at: [place]
  visited: [place]
  road: [place, place]
  holds: [thing]
  on: [thing, place]
  seen: [int]
  lit: []
functions:
  battery: []
  length: [place, place]
numbers:
  capacity: 3
  spare:
actions:
  drive:
    description: drive along a road
    parameters: {from: place, to: place}
    precondition: at(?from) and road(?from, ?to)
    effect:
      - not at(?from)
      - at(?to)
      - visited(?to)
      - battery() -= length(?from, ?to)
    cost: length(?from, ?to)
    skill: move-empty(?from, ?to)
  charge:
    parameters:
      s: station
      amount: 1..capacity
    precondition:
      - at(?s)
      - battery() + ?amount <= capacity + spare
    effect:
      - battery() += ?amount
      - forall: ?t - thing
        when: holds(?t)
        then:
          - not holds(?t)
      - when: not lit
        then: [lit]
  swap:
    parameters: {a: thing, b: thing, c: thing}
    distinct: [[a, b], [b, c]]
    unordered: [a, c]
    precondition: holds(?b)
    effect: []
    cost: 0
  look:
    parameters: {k: 0..2}
    precondition: not seen(?k)
    effect: seen(?k)
    cost: 2 * ?k
constraints:
  no-flat-battery: always battery() >= 0
  not-both: >
    forbid exists ?t - thing: holds(?t) and at(dock) and lit
"""

EVERYTHING_PROBLEM = """\
problem: all-keys-1
domain: all-keys
description: a problem with numbers and a scene
objects:
  room: [lab]
  station: [depot]
  thing: [pen, cup, "yes"]
numbers: {spare: 1}
init:
  - at(dock)
  - road(dock, lab)
  - road(lab, dock)
  - road(lab, depot)
  - length(dock, lab) = 1
  - length(lab, dock) = 1
  - length(lab, depot) = 2
  - battery = capacity - 2
  - holds(pen)
  - on(cup, dock)
  - seen(1)
goal:
  - at(depot)
  - "forall ?p - room: visited(?p)"
scene:
  arm:
    base: [0, 0, 0]
    links: [{length: 1.0, width: 0.1}, {length: 1.0, width: 0.1}]
    start: [1.5, 0.0]
  locations:
    dock: {slots: [[1.5, 0.0]], rest: [1.2, 1e-05]}
    lab: {slots: [[-1.5, 0.0]], rest: [-1.2, 0.0]}
    depot: {slots: [[0.0, 1.5]], rest: [0.0, 1.2]}
  objects:
    cup: {size: [0.2, 0.2]}
  description: ["1.5", 1.5, 1e-05, .inf, null, true, "yes", "a: b", 'it''s']
"""


def test_every_key_of_the_language_is_written_back(tmp_path, capsys):
    """A domain and problem using every key (descriptions too, which the model does not hold)."""
    (tmp_path / "d.yaml").write_text(EVERYTHING_DOMAIN)
    (tmp_path / "p.yaml").write_text(EVERYTHING_PROBLEM)
    before = load_texts(EVERYTHING_DOMAIN, "d.yaml", EVERYTHING_PROBLEM, "p.yaml")
    (d1, p1), err = convert(capsys, tmp_path / "d.yaml", tmp_path / "p.yaml", tmp_path / "once")
    assert err == ""
    after = load_texts(d1.read_text(), "d.yaml", p1.read_text(), "p.yaml")
    assert dataclasses.replace(after[0], file="") == dataclasses.replace(before[0], file="")
    assert dataclasses.replace(after[1], scene=None) == dataclasses.replace(before[1], scene=None)
    assert after[1].scene.plain() == before[1].scene.plain()
    dy, py = yaml.safe_load(d1.read_text()), yaml.safe_load(p1.read_text())
    assert dy["description"] == "every key of the language, for the round trip"
    assert dy["actions"]["drive"]["description"] == "drive along a road"
    assert py["description"] == "a problem with numbers and a scene"
    (d2, p2), _ = convert(capsys, d1, p1, tmp_path / "twice")
    assert (d2.read_bytes(), p2.read_bytes()) == (d1.read_bytes(), p1.read_bytes())


def test_yaml_to_pddl_names_what_pddl_leaves_out(tmp_path, capsys):
    """Skills and the scene have no PDDL: the export says so on stderr, naming them (the constraints are
    compiled into the actions, so they are kept)."""
    assert main(["convert", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), "-o", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert err.startswith("tamp: warning: ") and len(err.splitlines()) == 1
    assert "skill" in err and "carry: transfer(?x, ?from, ?to)" in err and "cross: move-empty(?from, ?to)" in err
    assert "scene" in err and "constraint" not in err
    # a puzzle without skills or a scene converts without a word
    assert main(["convert", str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-3.yaml"), "-o",
                 str(tmp_path / "h")]) == 0
    assert capsys.readouterr().err == ""


def test_a_pddl_domain_with_a_yaml_scene_keeps_the_scene_in_yaml(tmp_path, capsys):
    """PDDL -> YAML with a YAML problem: the problem's scene is YAML's, and is written back."""
    assert main(["convert", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), "-o",
                 str(tmp_path / "pddl")]) == 0
    dpddl = tmp_path / "pddl" / "default-domain.pddl"
    capsys.readouterr()
    (d1, p1), err = convert(capsys, dpddl, PROBLEMS / "default.yaml", tmp_path / "yaml")
    assert err == ""
    assert load(d1, p1)[1].scene.plain() == load(DOMAINS / "river.yaml", PROBLEMS / "default.yaml")[1].scene.plain()


SMALL_DOMAIN = """\
domain: d
description: DESC
types: [item]
predicates: {at: [item]}
actions:
  move:
    description: DESC
    parameters: {x: item}
    precondition: at(?x)
    effect: not at(?x)
"""
SMALL_PROBLEM = "problem: p\ndomain: d\ndescription: DESC\nobjects: {item: [a]}\ninit: [at(a)]\ngoal: not at(a)\n"


@pytest.mark.parametrize("desc", [r'"\u2028sep"', r'"a\u2029b"', r'"a\x85b"', r'"a\rb"', r'"two\nlines"',
                                  r'"\u2028"', "plain text"])
def test_descriptions_with_any_line_break_are_written_so_they_read_back(tmp_path, capsys, desc):
    # U+2028 was written raw in a '...' scalar and cut there (str.splitlines): convert refused its own output
    (tmp_path / "d.yaml").write_text(SMALL_DOMAIN.replace("DESC", desc))
    (tmp_path / "p.yaml").write_text(SMALL_PROBLEM.replace("DESC", desc))
    want = yaml.safe_load(f"k: {desc}")["k"]
    (d1, p1), err = convert(capsys, tmp_path / "d.yaml", tmp_path / "p.yaml", tmp_path / "once")
    assert err == ""
    dy, py = yaml.safe_load(d1.read_text()), yaml.safe_load(p1.read_text())
    assert dy["description"] == dy["actions"]["move"]["description"] == py["description"] == want
    (d2, p2), _ = convert(capsys, d1, p1, tmp_path / "twice")
    assert (d2.read_bytes(), p2.read_bytes()) == (d1.read_bytes(), p1.read_bytes())
