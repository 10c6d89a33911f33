"""Exports keep integer costs integers (review47 #17: GraphML wrote attr.type="double", read back as 1.0)."""

import io
import json

import networkx as nx

from tamp.lang.load import load, load_texts
from tamp.task.export import to_dot, to_graphml, to_json
from tamp.task.graph import build_graph
from tamp.task.ground import ground
from tests.conftest import DOMAINS, PROBLEMS
from tests.task.test_exact_costs import BIG, FL, FLP


def _graphs():
    d, p = load(DOMAINS / "bridge.yaml", PROBLEMS / "bridge-4.yaml")  # costs 1, 2, 5, 10
    yield build_graph(ground(d, p))
    d, p = load_texts(FL, "fl.yaml", FLP, "flp.yaml")  # costs 2**53 + 1 and 2**53
    yield build_graph(ground(d, p))


def test_graphml_costs_are_integers_and_booleans_are_words():
    for sg in _graphs():
        text = to_graphml(sg)
        assert 'attr.name="cost" attr.type="long"' in text, text[:800]
        assert 'attr.type="double"' not in text
        assert ">True<" not in text and ">False<" not in text and ">true<" in text and ">false<" in text
        g = nx.read_graphml(io.StringIO(text))
        want = {(str(u), str(v), sg.action(k).label): c for u, v, k, c in sg.state_edges()}
        got = {(u, v, d["action"]): d["cost"] for u, v, d in g.edges(data=True)}
        assert got == want and all(type(c) is int for c in got.values())
        assert g.nodes["0"]["init"] is True and all(type(d["goal"]) is bool for _, d in g.nodes(data=True))


def test_json_and_dot_costs_are_integers():
    for sg in _graphs():
        data = json.loads(to_json(sg))
        costs = [e["cost"] for e in data["edges"]]
        assert costs and all(type(c) is int for c in costs)
        assert sorted(costs) == sorted(c for *_, c in sg.state_edges())
        dot = to_dot(sg)
        assert ".0]" not in dot and "e+" not in dot
    assert f"a-pricier() [{BIG + 1}]" in dot and f"b-cheaper() [{BIG}]" in dot
