"""Running out of memory in the search and in `tamp graph`'s export is one located line and exit 2 (review 59,
defect 2): only the graph's build turned a MemoryError into one; the search (networkx's, the array search,
a heuristic) and the dot/graphml/json text were tracebacks. MemoryError is raised by a stand-in, not by
exhausting memory."""

from __future__ import annotations

import json

import pytest

from tamp.cli import main
from tamp.task import export as export_module
from tamp.task import search as search_module
from tests.conftest import DOMAINS, PROBLEMS

RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]


def no_memory(*args, **kwargs):
    raise MemoryError("Unable to allocate 561. MiB")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line(err: str) -> str:
    assert "Traceback" not in err and "MemoryError" not in err
    (line,) = err.strip().splitlines()
    return line


def test_out_of_memory_in_the_networkx_search(capsys, monkeypatch):
    spec = search_module.SEARCHES["dijkstra"]
    monkeypatch.setitem(search_module.SEARCHES, "dijkstra",
                        search_module.SearchSpec(spec.name, spec.optimal, spec.uses_heuristic, spec.description,
                                                 no_memory, no_memory))
    code, out, err = run(capsys, "run", *RIVER, "--task-only")
    assert code == 2
    line = one_line(err)
    assert line.startswith("tamp: error: ") and "default.yaml" in line
    assert "out of memory while searching the state graph with dijkstra (10 states, 20 transitions)" in line
    assert "--max-states" in line and "--max-transitions" in line


def test_out_of_memory_in_the_array_search(capsys, monkeypatch):
    monkeypatch.setattr(search_module, "greedy_search", no_memory)
    code, out, err = run(capsys, "run", *RIVER, "--task-only", "--search", "greedy", "--json")
    assert code == 2 and "Traceback" not in err
    data = json.loads(out)
    assert data["status"] == "error"
    assert "out of memory while searching the state graph with greedy" in data["errors"][0]["message"]


def test_out_of_memory_while_building_a_heuristic(capsys, monkeypatch):
    monkeypatch.setattr(search_module, "_heuristic", no_memory)
    code, out, err = run(capsys, "run", *RIVER, "--task-only", "--search", "astar", "--heuristic", "hff")
    assert code == 2
    assert "out of memory while searching the state graph with astar" in one_line(err)


@pytest.mark.parametrize("fmt", ["dot", "graphml", "json"])
def test_out_of_memory_in_the_graph_export(capsys, monkeypatch, fmt):
    monkeypatch.setattr(export_module, "export_graph", no_memory)
    code, out, err = run(capsys, "graph", *RIVER, "--format", fmt)
    assert code == 2 and out == ""
    line = one_line(err)
    assert f"out of memory while writing the state graph as {fmt} (10 states, 20 transitions)" in line
    assert "--max-states" in line


def test_out_of_memory_while_the_text_is_written(capsys, monkeypatch, tmp_path):
    import tamp.outfiles

    monkeypatch.setattr(tamp.outfiles, "write_atomic", no_memory)
    code, out, err = run(capsys, "graph", *RIVER, "--format", "dot", "-o", str(tmp_path / "g.dot"))
    assert code == 2
    assert "out of memory while writing the state graph as dot" in one_line(err)
