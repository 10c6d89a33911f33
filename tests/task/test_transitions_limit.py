"""The bound on the state graph's transitions (--max-transitions), out-of-memory as one line, and
--max-bindings refused before the bindings are made.

The repro of the review: one action over 0..100000 that assigns its parameter, so every state has
100,001 transitions (10^10 in all). Without the bound it filled memory (an ArrayMemoryError traceback
under a ulimit, exit 1); the subprocess tests run it under an address-space limit so that a regression
fails instead of taking the machine down.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time

import pytest
import yaml

from tamp.cli import DEFAULT_MAX_STATES, DEFAULT_MAX_TRANSITIONS, build_parser, main
from tamp.errors import LimitExceeded
from tamp.task import graph as graph_module
from tamp.task.graph import StateGraph, build_graph, transition_limit
from tamp.task.ground import ground
from tests.conftest import DOMAINS, PROBLEMS, ROOT, load_text

WIDE = """domain: num1
functions:
  x: []
actions:
  b:
    parameters: {n: 0..100000}
    effect: x() := ?n
"""
GOAL_NEAR = """problem: num1p
domain: num1
init:
  - x() = 0
goal: x() = 99999
"""
GOAL_NEVER = GOAL_NEAR.replace("99999", "-1")  # no plan: the whole graph would be needed
ADDRESS_SPACE = 1_500_000_000  # bytes: the children are stopped by MemoryError well before the machine is


def _limited() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))


def _tamp(tmp_path, *argv: str, timeout: float = 180) -> tuple[subprocess.CompletedProcess, float]:
    (tmp_path / "num1.yaml").write_text(WIDE)
    (tmp_path / "near.yaml").write_text(GOAL_NEAR)
    (tmp_path / "never.yaml").write_text(GOAL_NEVER)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "tamp.cli", *argv], cwd=tmp_path, capture_output=True, text=True,
                          timeout=timeout, preexec_fn=_limited,
                          env={**os.environ, "PYTHONPATH": str(ROOT), "TAMP_RERUN": "off"})
    return proc, time.perf_counter() - t0


def test_defaults_agree_with_the_graph_module():
    assert DEFAULT_MAX_TRANSITIONS == graph_module.DEFAULT_MAX_TRANSITIONS
    assert DEFAULT_MAX_STATES == graph_module.DEFAULT_MAX_STATES


@pytest.mark.parametrize("json_flag", [False, True])
def test_huge_branching_is_refused_within_seconds_not_gigabytes(tmp_path, json_flag):
    argv = ["run", "num1.yaml", "never.yaml", "--rerun", "off"] + (["--json"] if json_flag else [])
    proc, seconds = _tamp(tmp_path, *argv)
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr and "MemoryError" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert f"more than {DEFAULT_MAX_TRANSITIONS:,} transitions" in lines[0] and "--max-transitions" in lines[0]
    assert seconds < 60  # grounding the 100,001 actions is ~3 s of it; it used to run until memory ran out
    if json_flag:
        data = json.loads(proc.stdout)
        assert data["status"] == "error" and "--max-transitions" in json.dumps(data)
    else:
        assert proc.stdout == ""


def test_the_reported_repro_is_solved_within_the_bounds(tmp_path):
    """Its goal is one step away: the first part of the graph stops growing at 1,000,000 transitions (not at
    4,096 states of 100,001 transitions each), and the search finds the plan with little more."""
    proc, seconds = _tamp(tmp_path, "run", "num1.yaml", "near.yaml", "--rerun", "off", "--json")
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = json.loads(proc.stdout)
    assert data["status"] == "solved" and data["cost"] == 1 and data["plan"][0]["args"] == [99999]
    assert data["edges"] <= DEFAULT_MAX_TRANSITIONS
    assert seconds < 60


def test_a_lower_max_transitions_is_obeyed_and_said(tmp_path):
    proc, _ = _tamp(tmp_path, "run", "num1.yaml", "near.yaml", "--rerun", "off", "--max-transitions", "50000")
    assert proc.returncode == 2
    assert "more than 50,000 transitions (100,001 after expanding 1 of 1 state" in proc.stderr
    assert "raise --max-transitions" in proc.stderr and "Traceback" not in proc.stderr


def test_convert_is_refused_quickly_for_the_range_not_built_out(tmp_path):
    """convert explores the reachable states only to bound the numeric variables' values (PDDL needs a number
    object for each): it stops at the first part of the graph, whose values already exceed the export's range."""
    proc, seconds = _tamp(tmp_path, "convert", "num1.yaml", "near.yaml", "-o", "cv")
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert "number objects" in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert seconds < 60
    assert not (tmp_path / "cv").exists() or not any((tmp_path / "cv").iterdir())


HANOI = [str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-4.yaml")]


def test_the_limit_is_checked_before_the_arrays_grow():
    d, p = load_text((DOMAINS / "hanoi.yaml").read_text(), (PROBLEMS / "hanoi-4.yaml").read_text())
    sg = StateGraph(ground(d, p), max_transitions=40)
    with pytest.raises(LimitExceeded) as info:
        sg.expand_all()
    assert "more than 40 transitions" in info.value.message and "--max-transitions" in info.value.hint
    assert sg.num_edges <= 40  # the batch that would pass the bound added nothing


def test_exactly_the_limit_is_allowed():
    d, p = load_text((DOMAINS / "hanoi.yaml").read_text(), (PROBLEMS / "hanoi-4.yaml").read_text())
    n = build_graph(ground(d, p)).num_edges
    assert build_graph(ground(d, p), max_transitions=n).num_edges == n
    with pytest.raises(LimitExceeded):
        build_graph(ground(d, p), max_transitions=n - 1)


def test_transition_limit_sets_the_default_of_graphs_made_inside():
    d, p = load_text((DOMAINS / "hanoi.yaml").read_text(), (PROBLEMS / "hanoi-4.yaml").read_text())
    with transition_limit(5):
        assert StateGraph(ground(d, p)).max_transitions == 5
    assert StateGraph(ground(d, p)).max_transitions == DEFAULT_MAX_TRANSITIONS


def run(capsys, *argv):
    try:
        code = main(list(argv))
    except SystemExit as e:  # argparse's usage errors, in-process
        code = e.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("command", [["run", *HANOI], ["graph", *HANOI], ["explain", *HANOI]])
def test_the_flag_reaches_every_command(capsys, command):
    code, out, err = run(capsys, *command, "--max-transitions", "7")
    assert code == 2 and "more than 7 transitions" in err and "--max-transitions" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_every_command_with_max_states_has_max_transitions():
    parser = build_parser()
    sub = next(a for a in parser._subparsers._group_actions if hasattr(a, "choices"))
    with_states = [name for name, p in sub.choices.items()
                   if any("--max-states" in a.option_strings for a in p._actions)]
    assert set(with_states) >= {"run", "graph", "explain", "replay", "plot"}
    for name in with_states:
        (flag,) = [a for a in sub.choices[name]._actions if "--max-transitions" in a.option_strings]
        assert flag.default == DEFAULT_MAX_TRANSITIONS


@pytest.mark.parametrize("value,message", [("0", "must be at least 1"), ("-3", "must be at least 1"),
                                           ("ten", "expected a whole number"), ("1.5", "expected a whole number")])
def test_max_transitions_is_validated_as_max_states(capsys, value, message):
    code, out, err = run(capsys, "run", *HANOI, "--max-transitions", value)
    assert code == 2 and message in err and "--max-transitions" in err and "Traceback" not in err
    code2, _out, err2 = run(capsys, "run", *HANOI, "--max-states", value)
    assert code2 == 2 and message in err2


def test_max_transitions_accepts_separators(capsys):
    code, out, err = run(capsys, "run", *HANOI, "--max-transitions", "1_000,000", "--json")
    assert code == 0, err
    assert json.loads(out)["status"] == "solved"


def test_max_transitions_json_error_object(capsys):
    code, out, err = run(capsys, "run", *HANOI, "--max-transitions", "3", "--json")
    assert code == 2
    data = json.loads(out)
    assert data["status"] == "error" and "more than 3 transitions" in json.dumps(data)


def test_out_of_memory_while_building_is_one_line(capsys, monkeypatch):
    def no_memory(*args, **kwargs):
        raise MemoryError("Unable to allocate 561. MiB")

    monkeypatch.setattr(graph_module, "_expand", no_memory)
    code, out, err = run(capsys, "run", *HANOI, "--rerun", "off")
    assert code == 2 and "Traceback" not in err
    (line,) = err.strip().splitlines()
    assert "out of memory while building the state graph" in line and "--max-transitions" in line
    code, out, err = run(capsys, "graph", *HANOI, "--format", "json")
    assert code == 2 and "out of memory" in err


def _shipped_pairs() -> list[tuple[str, str]]:
    names = {}
    for d in sorted(DOMAINS.glob("*.yaml")):
        names.setdefault(yaml.safe_load(d.read_text())["domain"], []).append(d)
    pairs = []
    for p in sorted(PROBLEMS.glob("*.yaml")):
        for d in names.get(yaml.safe_load(p.read_text()).get("domain"), []):
            pairs.append((str(d), str(p)))
    return pairs


@pytest.mark.parametrize("domain,problem", _shipped_pairs(), ids=lambda x: x.rsplit("/", 1)[-1])
def test_shipped_puzzles_stay_far_below_the_default(domain, problem):
    d, p = load_text(open(domain).read(), open(problem).read())
    sg = build_graph(ground(d, p))
    assert sg.num_edges * 100 < DEFAULT_MAX_TRANSITIONS


WIDE_BINDINGS = """domain: mb
functions:
  x: []
actions:
  b:
    parameters: {n: 0..1000, m: 0..1000}
    effect: x() := ?n + ?m
"""
MB_PROBLEM = GOAL_NEAR.replace("domain: num1", "domain: mb")


def test_max_bindings_is_refused_before_the_bindings_are_made():
    d, p = load_text(WIDE_BINDINGS, MB_PROBLEM)
    t0 = time.perf_counter()
    with pytest.raises(LimitExceeded) as info:
        ground(d, p)
    assert time.perf_counter() - t0 < 1.0  # it took seconds and 600 MB of grounded actions
    assert "more than 1,000,000 parameter bindings (1,003,002)" in info.value.message
    with pytest.raises(LimitExceeded):
        ground(d, p, max_bindings=1_003_001)  # the count is the one the grounding makes: 1,001 + 1,001^2


def test_max_bindings_still_counts_what_pruning_leaves():
    """A precondition on the first parameter prunes: the bindings are not multiplied out past it."""
    pruned = WIDE_BINDINGS.replace("    effect:", "    precondition: ?n <= 2\n    effect:")
    d, p = load_text(pruned, MB_PROBLEM)
    assert len(ground(d, p).actions) == 3 * 1001
