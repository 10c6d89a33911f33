"""The state graph in exchange formats: Graphviz dot, GraphML, JSON (node-link).

Costs are integers in all three (GraphML ``attr.type="long"``, read back as ints), booleans are
GraphML's ``true`` and ``false``.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

from tamp.task.graph import StateGraph, out_of_memory

if TYPE_CHECKING:
    import networkx as nx


def export_graph(sg: StateGraph) -> nx.MultiDiGraph:
    """A plain copy without the search sink, with readable labels."""
    import networkx as nx  # imported when used: solving large graphs never needs it

    g = nx.MultiDiGraph(name=f"{sg.task.domain.name}/{sg.task.problem.name}")
    goals = set(sg.goals)
    for n in range(sg.num_states):
        g.add_node(n, label=sg.describe(n), init=(n == 0), goal=(n in goals))
    for u, v, k, cost in sg.state_edges():
        g.add_edge(u, v, key=k, action=sg.action(k).label, cost=int(cost))  # an int: GraphML "long", exact
    return g


def _dot_quote(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _split_top(text: str) -> list[str]:
    """Split a state description at the commas between facts, not inside them."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += ch == "("
        depth -= ch == ")"
        if ch == "," and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    parts.append(text[start:].strip())
    return [p for p in parts if p]


def to_dot(sg: StateGraph) -> str:
    g = export_graph(sg)
    lines = [f"digraph {_dot_quote(g.graph['name'])} {{", "  node [shape=box, fontsize=10];", "  edge [fontsize=9];"]
    for n, d in g.nodes(data=True):
        style = ", style=bold" if d["init"] else ""
        style += ", peripheries=2" if d["goal"] else ""
        label = '"' + "\\n".join(_dot_quote(part)[1:-1] for part in _split_top(d["label"])) + '"'
        lines.append(f"  {n} [label={label}{style}];")
    for u, v, d in g.edges(data=True):
        label = _dot_quote(f"{d['action']} [{d['cost']}]")
        lines.append(f"  {u} -> {v} [label={label}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def to_graphml(sg: StateGraph) -> str:
    import networkx as nx

    text = "\n".join(nx.generate_graphml(export_graph(sg))) + "\n"
    return text.replace(">True</data>", ">true</data>").replace(">False</data>", ">false</data>")  # GraphML's words


def to_json(sg: StateGraph) -> str:
    import networkx as nx

    data = nx.node_link_data(export_graph(sg), edges="edges")
    return json.dumps(data, indent=1) + "\n"


FORMATS = {"dot": to_dot, "graphml": to_graphml, "json": to_json}


def export_text(sg: StateGraph, fmt: str) -> str:
    """The graph in format ``fmt`` (a key of ``FORMATS``). Running out of memory on the way (networkx's copy
    of a large graph, the text itself) is a LimitExceeded, one line naming the limits, not a traceback."""
    try:
        return FORMATS[fmt](sg)
    except MemoryError:
        pass  # raised below, once the frames holding the memory are freed
    raise out_of_memory(sg, f"writing the state graph as {fmt}")
