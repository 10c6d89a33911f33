"""tamp explain names the limit that stopped a relaxed problem (review 59, defect 1): a relaxation stopped by
--max-transitions was said to 'exceed --max-states'; and explain honours --max-bindings, which it accepted
and ignored."""

from __future__ import annotations

import json

import pytest

import tamp.explain as explain_module
from tamp.cli import main
from tamp.explain import explain, explanation_lines
from tamp.task.graph import out_of_memory
from tests.conftest import load_text
from tests.test_explain import LONELY, TASK_ONLY


@pytest.fixture
def lonely(tmp_path):
    (tmp_path / "d.yaml").write_text(LONELY)
    (tmp_path / "p.yaml").write_text(TASK_ONLY)
    return [str(tmp_path / "d.yaml"), str(tmp_path / "p.yaml")]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def not_tried_lines(out: str) -> list[str]:
    return [line for line in out.splitlines() if line.startswith("Not tried")]


def test_the_transitions_limit_is_named_when_it_stopped_the_relaxations(capsys, lonely):
    # the problem's own graph (2 states, 2 transitions) fits; without 'lonely' the graph does not
    code, out, err = run(capsys, "explain", *lonely, "--max-transitions", "8")
    assert code == 0, err
    (line,) = not_tried_lines(out)
    assert "--max-states" not in line
    assert line.startswith("Not tried, their graphs exceed --max-transitions (raise --max-transitions to try them):")
    assert "without lonely" in line


def test_the_states_limit_is_still_named_when_it_is_the_one(capsys, lonely):
    code, out, err = run(capsys, "explain", *lonely, "--max-states", "3")
    assert code == 0, err
    (line,) = not_tried_lines(out)
    assert line.startswith("Not tried, their graphs exceed --max-states (raise --max-states to try them):")
    assert "--max-transitions" not in line


def test_json_says_which_limit_stopped_each_relaxation(capsys, lonely):
    code, out, err = run(capsys, "explain", *lonely, "--max-transitions", "8", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert "without lonely" in data["not_tried"]
    assert data["not_tried_why"]["without lonely"] == {"why": "its graph exceeds --max-transitions",
                                                       "option": "--max-transitions"}
    assert set(data["not_tried_why"]) == set(data["not_tried"])


def test_explain_honours_max_bindings(capsys, lonely):
    code, out, err = run(capsys, "explain", *lonely, "--max-bindings", "1")
    assert code == 2 and out == "" and "Traceback" not in err
    (line,) = err.strip().splitlines()
    assert "d.yaml:11:3: grounding 'carry' would try more than 1 parameter binding" in line


def test_relaxations_out_of_memory_are_said_so(monkeypatch):
    made = []

    class Planner(explain_module.TaskPlanner):
        def plan(self, excluded=frozenset()):
            made.append(self)
            if len(made) > 1:  # the problem itself is solved; every relaxed one runs out of memory
                raise out_of_memory(self.graph, "building the state graph")
            return super().plan(excluded)

    monkeypatch.setattr(explain_module, "TaskPlanner", Planner)
    d, p = load_text(LONELY, TASK_ONLY)
    ex = explain(d, p)
    assert ex.not_tried and all(why.kind == "memory" for why in ex.not_tried_why.values())
    lines = explanation_lines(ex, d.name, p.name)
    (line,) = [x for x in lines if x.startswith("Not tried")]
    assert line.startswith("Not tried, memory ran out: without lonely")
    assert "--max-states" not in line
    assert all(g.why == "not known: memory ran out" for g in ex.goal_facts if not g.reachable)


def test_a_relaxation_that_was_not_tried_is_not_said_not_to_help(capsys, tmp_path):
    """Review 61: with missionaries at capacity 1 and --max-states 2, explain said 'Taking away the one
    constraint does not help.' and also 'Not tried ...: without outnumbered'."""
    from tests.conftest import DOMAINS, PROBLEMS
    text = (PROBLEMS / "missionaries-3-3.yaml").read_text()
    assert "capacity: 2" in text
    p = tmp_path / "m1.yaml"
    p.write_text(text.replace("capacity: 2", "capacity: 1"))
    code, out, err = run(capsys, "explain", str(DOMAINS / "missionaries.yaml"), str(p), "--max-states", "2")
    assert "does not help" not in out.split("Dropping")[0], out
    assert "could not be tried" in out or "where it could be tried" in out, out
    assert not_tried_lines(out), out
