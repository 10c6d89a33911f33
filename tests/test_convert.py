"""'tamp convert': PDDL -> YAML that loads and gives the same state graph (states, edges, costs)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from tamp.cli import main
from tamp.lang.load import load
from tamp.task.graph import build_graph
from tamp.task.ground import ground

PDDL = Path(__file__).resolve().parent / "pddl"
PAIRS = [("gripper-domain", "gripper-4"), ("blocksworld-domain", "blocksworld-5"),
         ("logistics-domain", "logistics-2"), ("hanoi-domain", "hanoi-4"), ("roads-domain", "roads-1"),
         ("briefcase-domain", "briefcase-1"), ("fuel-domain", "fuel-1")]


def graph_of(domain: Path, problem: Path) -> tuple[frozenset, frozenset]:
    """The reachable safe states and the labelled, costed edges, by their readable text (order-free)."""
    d, p = load(domain, problem)
    sg = build_graph(ground(d, p))
    states = frozenset(sg.describe(n) for n in range(sg.num_states))
    edges = frozenset((sg.describe(u), sg.action(k).label, sg.describe(v), cost) for u, v, k, cost in sg.state_edges())
    return states, edges


@pytest.mark.parametrize("domain,problem", PAIRS)
def test_converted_yaml_has_the_same_state_graph(domain, problem, tmp_path, capsys):
    dp, pp = PDDL / f"{domain}.pddl", PDDL / f"{problem}.pddl"
    assert main(["convert", str(dp), str(pp), "-o", str(tmp_path / "out")]) == 0
    written = capsys.readouterr().out.split()
    assert written == [str(tmp_path / "out" / f"{domain}.yaml"), str(tmp_path / "out" / f"{problem}.yaml")]
    for path in written:
        text = Path(path).read_text()
        assert text.startswith("# ") and str(dp) in text.splitlines()[0]  # says where it came from
        assert isinstance(yaml.safe_load(text), dict)
    states, edges = graph_of(dp, pp)
    assert len(states) > 1 and edges
    assert graph_of(Path(written[0]), Path(written[1])) == (states, edges)


def test_the_header_maps_the_requirements(tmp_path, capsys):
    assert main(["convert", str(PDDL / "roads-domain.pddl"), str(PDDL / "roads-1.pddl"), "-o", str(tmp_path)]) == 0
    text = (tmp_path / "roads-domain.yaml").read_text()
    assert "#   :action-costs: 'cost:' of each action" in text
    assert "cost: length(?from, ?to)" in text


def test_convert_refuses_to_overwrite_an_input(tmp_path, capsys):
    dp = tmp_path / "g.pddl"
    dp.write_text((PDDL / "gripper-domain.pddl").read_text())
    pp = tmp_path / "p.yaml"  # a YAML problem for a PDDL domain: its converted copy would be DIR/p.yaml
    pp.write_text("keep me")
    assert main(["convert", str(dp), str(pp), "-o", str(tmp_path)]) == 2
    assert "p.yaml: refusing to overwrite an input file" in capsys.readouterr().err
    assert pp.read_text() == "keep me"


def test_yaml_to_yaml_normalises_like_pddl_to_pddl(tmp_path, capsys):
    """'--to' the input's own syntax is accepted both ways: YAML -> YAML rewrites it, and it still solves."""
    from tamp.lang.load import load
    from tamp.task.solve import solve_task

    root = Path(__file__).resolve().parent.parent
    code = main(["convert", str(root / "domains" / "hanoi.yaml"), str(root / "problems" / "hanoi-3.yaml"),
                 "--to", "yaml", "-o", str(tmp_path)])
    assert code == 0
    d, p = load(tmp_path / "hanoi.yaml", tmp_path / "hanoi-3.yaml")
    text = (tmp_path / "hanoi.yaml").read_text()
    assert "converted from PDDL" not in text and "PDDL files" not in text and "'#' comments" in text
    assert solve_task(d, p).cost == 7


def _fake_writer(monkeypatch, names):
    """A stand-in for tamp.pddl.writer (the other half of issue 12) that writes files of the given names."""
    import sys
    import types

    def write_pddl(domain, problem, out_dir):
        paths = [out_dir / n for n in names]
        for p in paths:
            p.write_text(f"; {domain.name} / {problem.name}\n")
        return paths

    monkeypatch.setitem(sys.modules, "tamp.pddl.writer", types.SimpleNamespace(write_pddl=write_pddl))


def test_to_pddl_moves_the_writers_files_into_dir(tmp_path, monkeypatch, capsys):
    _fake_writer(monkeypatch, ["domain.pddl", "problem.pddl"])
    root = Path(__file__).resolve().parent.parent
    out = tmp_path / "out"
    assert main(["convert", str(root / "domains" / "hanoi.yaml"), str(root / "problems" / "hanoi-3.yaml"),
                 "-o", str(out)]) == 0
    assert capsys.readouterr().out.split() == [str(out / "domain.pddl"), str(out / "problem.pddl")]
    assert sorted(p.name for p in out.iterdir()) == ["domain.pddl", "problem.pddl"]  # no scratch left behind


def test_to_pddl_never_replaces_an_input(tmp_path, monkeypatch, capsys):
    _fake_writer(monkeypatch, ["d.pddl", "p.pddl"])
    dp, pp = tmp_path / "d.pddl", tmp_path / "p.pddl"
    dp.write_text((PDDL / "hanoi-domain.pddl").read_text())
    pp.write_text((PDDL / "hanoi-4.pddl").read_text())
    assert main(["convert", str(dp), str(pp), "--to", "pddl", "-o", str(tmp_path)]) == 2
    assert "refusing to overwrite an input file" in capsys.readouterr().err
    assert dp.read_text() == (PDDL / "hanoi-domain.pddl").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.pddl", "p.pddl"]


def test_convert_reads_the_problem_from_stdin(tmp_path, monkeypatch, capsys):
    import io
    import sys

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO((PDDL / "hanoi-4.pddl").read_bytes())))
    assert main(["convert", str(PDDL / "hanoi-domain.pddl"), "-", "-o", str(tmp_path)]) == 0
    assert (tmp_path / "problem.yaml").read_text().count("smaller(") == 18


def test_names_yaml_would_convert_are_quoted(tmp_path, capsys):
    """'yes', 'no', 'off', 'null' (and the predicate 'on') are booleans or nothing to YAML: the files quote them."""
    dp, pp = tmp_path / "d.pddl", tmp_path / "p.pddl"
    dp.write_text("(define (domain yn) (:requirements :typing) (:types no - object)\n"
                  "  (:predicates (on ?x - no) (down ?x - no))\n"
                  "  (:action flip :parameters (?x - no) :precondition (down ?x) :effect (and (on ?x) (not (down ?x)))))")
    pp.write_text("(define (problem y) (:domain yn) (:objects yes no off null - no)\n"
                  "  (:init (down yes) (down null)) (:goal (and (on yes) (on null))))")
    assert main(["convert", str(dp), str(pp), "-o", str(tmp_path / "out")]) == 0
    assert '"yes", "no", "off", "null"' in (tmp_path / "out" / "p.yaml").read_text()
    assert graph_of(tmp_path / "out" / "d.yaml", tmp_path / "out" / "p.yaml") == graph_of(dp, pp)


CV_DOMAIN = ("(define (domain cv) (:requirements :strips :action-costs)\n  (:predicates (p ?x)) (:functions (total-cost))\n"
             "  (:action a :parameters (?x) :precondition (p ?x) :effect (and (not (p ?x)) (increase (total-cost) 5))))\n")


@pytest.mark.parametrize("obj,expected", [
    ("b--1", "p.pddl:2:15: the object 'b--1' cannot be written in tamp's YAML syntax: it has '--' (tamp's names "
     "start with a letter or '_', then letters, digits and '_', with single '-' between them, and are not a "
     "keyword: rename it in the PDDL file)"),
    ("1a", "p.pddl:2:15: the object '1a' cannot be written in tamp's YAML syntax: it starts with '1'"),
])
def test_a_name_yaml_cannot_hold_is_located_with_the_rule_it_breaks(tmp_path, capsys, obj, expected):
    (tmp_path / "d.pddl").write_text(CV_DOMAIN)
    (tmp_path / "p.pddl").write_text(f"(define (problem cvp) (:domain cv)\n  (:objects c {obj})\n"
                                     f"  (:init (p {obj})) (:goal (not (p {obj}))))\n")
    assert main(["convert", str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl"), "-o", str(tmp_path / "o")]) == 2
    assert expected in capsys.readouterr().err.replace(f"{tmp_path}/", "")


@pytest.mark.parametrize("metric", [True, False])
def test_the_header_says_why_costs_are_gone_without_a_metric(tmp_path, capsys, metric):
    (tmp_path / "d.pddl").write_text(CV_DOMAIN)
    m = " (:metric minimize (total-cost))" if metric else ""
    (tmp_path / "p.pddl").write_text(f"(define (problem cvp) (:domain cv) (:objects c) (:init (p c)) "
                                     f"(:goal (not (p c))){m})")
    assert main(["convert", str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl"), "-o", str(tmp_path / "o")]) == 0
    text = (tmp_path / "o" / "d.yaml").read_text()
    assert "# The PDDL files' ';' comments are not carried over" in text
    assert ("cost: \"5\"" in text) == metric
    assert ("has no '(:metric minimize (total-cost))'" in text) == (not metric)
    # and the pair asks what the PDDL pair asks: the same state graph, with the same costs
    assert graph_of(tmp_path / "o" / "d.yaml", tmp_path / "o" / "p.yaml") == \
        graph_of(tmp_path / "d.pddl", tmp_path / "p.pddl")


def test_an_empty_goal_converts_to_yaml_tamp_reads(tmp_path, capsys):
    (tmp_path / "d.pddl").write_text("(define (domain e) (:predicates (p))\n"
                                     "  (:action a :parameters () :precondition (p) :effect (not (p))))\n")
    (tmp_path / "p.pddl").write_text("(define (problem e1) (:domain e) (:init (p)) (:goal (and)))\n")
    assert main(["convert", str(tmp_path / "d.pddl"), str(tmp_path / "p.pddl"), "-o", str(tmp_path / "out")]) == 0
    dy, py = capsys.readouterr().out.split()
    assert graph_of(Path(dy), Path(py)) == graph_of(tmp_path / "d.pddl", tmp_path / "p.pddl")
    assert main(["run", dy, py, "--rerun", "off"]) == 0
    assert "0 steps, cost 0" in capsys.readouterr().out
