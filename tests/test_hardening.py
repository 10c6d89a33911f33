"""Issue 9: bad numbers refused by the motion level, budgets kept, messages that point the right way,
the CLI as scripts expect it (JSON errors, stdin, Ctrl-C, -vv) and commands that import only what they need.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tamp.cli import DEFAULT_MAX_BINDINGS, DEFAULT_MAX_STATES, error_json, main
from tamp.errors import ErrorList, InputError, Location, TampError
from tamp.motion import ArmSpec, Box, Budget, MotionQuery, World, fk, goal_configurations, ik, make_planner
from tamp.motion import PLANNERS, motion_query, shortcut, space_info
from tamp.motion.planners import base as planner_base
from tests.conftest import DOMAINS, PROBLEMS, ROOT, load_text

RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
ARM = ArmSpec(lengths=(1.0, 1.0), widths=(0.1, 0.1))


# ------------------------------------------------------------- 2. bad numbers

BAD = st.sampled_from([math.nan, math.inf, -math.inf])


def _world() -> World:
    return World(ARM, {"top": Box(center=(0, 1.7), size=(1.2, 1.2))})


def _query_args(q):
    return MotionQuery(space_info(_world()), q, np.array([[math.pi, 0.0]]))


# entry point -> (call with a 2-vector of numbers, the argument name the error must give)
ENTRY_POINTS = {
    "World.is_valid": (lambda v: _world().is_valid(np.array(v)), "q"),
    "World.first_invalid": (lambda v: _world().first_invalid(np.array([[0.0, 0.0], v])), "qs"),
    "World.contacts": (lambda v: _world().contacts(np.array(v)), "q"),
    "World.why": (lambda v: _world().why(np.array(v)), "q"),
    "World.place": (lambda v: _world().place("box", Box(center=tuple(v), size=(0.5, 0.5))), "center"),
    "World.attach": (lambda v: _world().attach("goat", size=(0.5, 0.5), grasp=(v[0], v[1], 0.0)), "grasp"),
    "World.attach size": (lambda v: _world().attach("goat", size=(abs(v[0]) + 0.1, abs(v[1]) + 0.1)), "size"),
    "Box center": (lambda v: Box(center=tuple(v), size=(1.0, 1.0)), "center"),
    "Box size": (lambda v: Box(center=(0.0, 0.0), size=(abs(v[0]) + 1, abs(v[1]) + 1)), "size"),
    "Box angle": (lambda v: Box(center=(0.0, 0.0), size=(1.0, 1.0), angle=v[0] + v[1]), "angle"),
    "ArmSpec lengths": (lambda v: ArmSpec(lengths=(abs(v[0]) + 1, abs(v[1]) + 1)), "lengths"),
    "ArmSpec base": (lambda v: ArmSpec(lengths=(1.0, 1.0), base=(v[0], v[1], 0.0)), "base"),
    "ArmSpec limits": (lambda v: ArmSpec(lengths=(1.0, 1.0), limits=(None, (v[0] - 5, v[1] + 5))), "limits"),
    "fk": (lambda v: fk(ARM, np.array(v)), "q"),
    "ik": (lambda v: ik(ARM, v[0], v[1]), None),
    "goal_configurations": (lambda v: goal_configurations(ARM, (v[0], v[1])), "pose"),
    "motion_query start": (lambda v: motion_query(_world(), np.array(v), (1.0, 1.0)), "start"),
    "motion_query pose": (lambda v: motion_query(_world(), np.zeros(2), tuple(v)), "pose"),
    "MotionQuery start": (lambda v: _query_args(np.array(v)), "start"),
    "SpaceInfo.check_motion": (lambda v: space_info(_world()).check_motion(np.zeros(2), np.array(v)), "b"),
    "SpaceInfo.extend": (lambda v: space_info(_world()).extend(np.zeros(2), np.array(v), 0.5), "target"),
    "SpaceInfo.certify_path": (lambda v: space_info(_world()).certify_path(np.array([[0.0, 0.0], v])), "path"),
    "World.uncertified": (lambda v: _world().uncertified(np.array([v]), 0.1), "qs"),
    "shortcut": (lambda v: shortcut(space_info(_world()), np.array([[0.0, 0.0], [0.1, 0.0], v]),
                                    np.random.default_rng(0)), "path"),
    "Budget": (lambda v: Budget(max_iterations=10, max_seconds=v[0] + v[1] if not math.isinf(v[0] + v[1])
                                else math.nan), "max_seconds"),
}


@pytest.mark.parametrize("name", sorted(ENTRY_POINTS))
def test_finite_numbers_pass_every_entry_point(name):
    call, _ = ENTRY_POINTS[name]
    try:
        call([0.5, 0.25])
    except InputError as e:  # e.g. an unreachable pose or a collision: never about finiteness
        assert "finite" not in e.message


@pytest.mark.filterwarnings("ignore:invalid value encountered in remainder:RuntimeWarning")  # NaN differenced before the check refuses it
@pytest.mark.parametrize("name", sorted(ENTRY_POINTS))
@settings(max_examples=12, deadline=None)
@given(bad=BAD, where=st.integers(0, 1), other=st.floats(-3, 3))
def test_nan_and_inf_are_refused_at_every_entry_point(name, bad, where, other):
    call, arg = ENTRY_POINTS[name]
    v = [other, other]
    v[where] = bad
    with pytest.raises(InputError) as e:
        call(v)
    if name == "Budget":  # a time, not a coordinate: said in its own words
        assert "max_seconds must be a number of seconds >= 0" in e.value.message
        return
    assert "must be finite numbers" in e.value.message
    if arg is not None:
        assert f": {arg} must be" in e.value.message
    else:  # ik names x or y, whichever is bad
        assert f": {'xy'[where]} must be" in e.value.message


def test_an_infinite_time_budget_means_no_limit():
    assert Budget(max_iterations=5, max_seconds=math.inf).exhausted() is None


# ------------------------------------------------------------- 3. budgets

MARGIN = 0.05  # seconds: one iteration of the slowest planner here plus a shared machine's jitter


def _within(call, limit: float, tries: int = 3):
    """``call()``'s result, from the first of ``tries`` runs that ended within ``limit`` seconds of wall time.

    The same seed makes every run the same work, so a planner that overruns its budget overruns
    every time and fails; a run descheduled past the margin on a loaded shared machine (seen: 0.57 s
    for a 0.2 s budget, under load 5, once) is run again instead of failing the suite.
    """
    times = []
    for _ in range(tries):
        t = time.perf_counter()
        r = call()
        times.append(time.perf_counter() - t)
        if times[-1] <= limit:
            return r
    pytest.fail(f"over {limit:.3f} s in all {tries} runs: {', '.join(f'{x:.3f}' for x in times)} s")


def _impossible() -> MotionQuery:
    """Two walls beside the base block the first link both ways: start and goal free, no path."""
    walls = {"up": Box(center=(0, 0.6), size=(0.3, 0.6)), "down": Box(center=(0, -0.6), size=(0.3, 0.6))}
    return motion_query(World(ARM, walls), np.zeros(2), (-2.0, 0.0))


@pytest.fixture(scope="module", autouse=True)
def _warm():
    make_planner("rrt").plan(_impossible(), Budget(max_iterations=5), np.random.default_rng(0))


@pytest.mark.parametrize("name", sorted(PLANNERS))
@pytest.mark.parametrize("seconds", [0.01, 0.05])
def test_plan_returns_within_its_time_budget(name, seconds):
    r = _within(lambda: make_planner(name).plan(_impossible(), Budget(max_seconds=seconds), np.random.default_rng(1)),
                seconds + MARGIN)
    assert r.status.value == "time budget exhausted"


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_an_iteration_budget_alone_still_ends_at_the_default_time_limit(name, monkeypatch):
    monkeypatch.setattr(planner_base, "DEFAULT_MAX_SECONDS", 0.1)
    planner = make_planner(name, max_iterations=10_000_000) if name == "rrt-star" else make_planner(name)
    r = _within(lambda: planner.plan(_impossible(), Budget(max_iterations=10_000_000), np.random.default_rng(2)),
                0.1 + MARGIN)
    assert r.status.value == "time budget exhausted"


def test_the_default_time_limit_is_documented_and_overridable():
    assert planner_base.DEFAULT_MAX_SECONDS == 10.0
    b = Budget(max_iterations=1)
    make_planner("rrt").plan(_impossible(), b, np.random.default_rng(0))
    assert b.max_seconds == pytest.approx(10.0, abs=0.1)


def test_the_budget_bounds_shortcutting_too():
    """A solvable query, a planner told to shortcut 100,000 times: the budget still ends it."""
    world = World(ARM, {"top": Box(center=(0, 1.7), size=(1.2, 1.2)), "bottom": Box(center=(0, -1.7), size=(1.2, 1.2))})
    query = motion_query(world, np.zeros(2), (-2.0, 0.0))
    planner = make_planner("rrt", shortcut_attempts=100000, range=0.05)
    for seconds in (0.05, 0.2):
        r = _within(lambda: planner.plan(query, Budget(max_seconds=seconds), np.random.default_rng(3)), seconds + MARGIN)
        if r:  # solved in time: the path is still valid
            assert world.first_invalid(r.path) == -1


@pytest.mark.parametrize("gap", [1e-12, 1e-6, 0.3])
def test_rrt_star_stops_when_the_straight_segment_is_free(gap):
    query = motion_query(World(ARM, {}), np.zeros(2), (2.0, 0.0))
    query = MotionQuery(query.si, np.array([0.0, gap]), query.goals)
    r = make_planner("rrt-star").plan(query, Budget(max_iterations=100_000), np.random.default_rng(0))
    assert r and r.iterations == 0 and len(r.path) == 2
    assert r.length == pytest.approx(gap, rel=1e-6)


def test_rrt_star_still_plans_around_an_obstacle():
    world = World(ARM, {"top": Box(center=(0, 1.7), size=(1.2, 1.2)), "bottom": Box(center=(0, -1.7), size=(1.2, 1.2))})
    r = make_planner("rrt-star").plan(motion_query(world, np.zeros(2), (-2.0, 0.0)), Budget(max_iterations=3000),
                                      np.random.default_rng(0))
    assert r and r.iterations > 0 and world.first_invalid(r.path) == -1


# ------------------------------------------------------------- 4. messages

RIVER_DOMAIN = (DOMAINS / "river.yaml").read_text()
RIVER_PROBLEM = """problem: p
domain: river-crossing
objects: {item: [wolf, goat, cabbage], bank: [left, right]}
init:
  - farmer-at(left)
  - at(wolf, left)
  - at(goat, left)
  - at(cabbage, left)
  - opposite(left, right)
  - opposite(right, left)
  - eats(wolf, goat)
goal: at(wolf, right)
"""
BOAT = """domain: boat
types: [bank]
numbers: [capacity]
functions:
  load: [bank]
actions:
  row:
    parameters:
      from: bank
      nm: 0..2
    precondition: load(?from) >= ?nm
    effect:
      - load(?from) -= ?nm
"""


def _errors(domain: str, problem: str | None = None) -> list[str]:
    with pytest.raises((ErrorList, InputError)) as info:
        load_text(domain, problem)
    e = info.value
    return [x.render() for x in (e.errors if isinstance(e, ErrorList) else [e])]


@pytest.mark.parametrize("domain,problem,expected", [
    (BOAT.replace("      nm: 0..2\n", "      nm: 0..2\n      k: 0..capacity - ?nm\n"), None,
     "domain.yaml:11:24: the range of 'k' uses the parameter '?nm': a range may use only integers and problem "
     "numbers (give a fixed range and bound it in the precondition, e.g. '?k <= capacity - ?nm')"),
    (BOAT.replace("      nm: 0..2\n", "      nm: 0..load(?from)\n"), None,
     "the range of 'nm' uses the function 'load': a range may use only integers and problem numbers"),
    (BOAT.replace("load(?from) >= ?nm", "?nm <= capacity-1"), None,
     "unknown name 'capacity-1' (a '-' inside a name is part of it: write 'capacity - 1' with spaces"),
    (BOAT.replace("      - load(?from) -= ?nm\n", "      - 'when load(?from) > 0: load(?from) -= 1'\n"), None,
     "domain.yaml:13:9: a conditional effect is written as a block, not as 'when ...' text (write the block "
     "'- when: load(?from) > 0', then 'then:' on the next line and below it one '- load(?from) -= 1' line per effect"),
    (BOAT.replace("      - load(?from) -= ?nm\n", "      - forall ?b - bank: load(?b) += 1\n"), None,
     "an effect-level 'forall' is written as a block, not as 'forall ...' text (write the block '- forall: ?b - bank', "
     "then 'then:' on the next line and below it one '- load(?b) += 1' line per effect"),
    ("domain: d\ntypes: {a: p(?x)}\n", None,
     "inside {...} YAML splits at every comma and '?' starts a key: write one 'key: value' line per entry"),
    ("domain: d\ntypes: {a: object, b\n", None,
     "domain.yaml:2:8: YAML syntax error: the '{' of this mapping is never closed: the '}' is missing"),
    ("domain: d\ntypes:\n\t- a\n", None,
     "domain.yaml:3:1: YAML syntax error: a tab character where YAML expects indentation or a value "
     "(indent with spaces"),
    (RIVER_PROBLEM, None,
     "domain.yaml:1:1: this is a problem file (it has 'problem:'), given where the domain belongs"),
    (RIVER_DOMAIN, RIVER_DOMAIN, "problem.yaml:10:1: this is a domain file (it has 'actions:'), given where the "
                                 "problem belongs (give the problem second: tamp run DOMAIN PROBLEM)"),
    (RIVER_DOMAIN, RIVER_PROBLEM.replace("  - at(goat, left)\n", "  - not at(goat, left)\n"),
     "problem.yaml:7:5: init lists only the facts that are true: leave out 'not ...'"),
])
def test_messages_point_the_right_way(domain, problem, expected):
    errors = _errors(domain, problem)
    assert len(errors) == 1 and expected in errors[0], errors


def test_a_misspelt_type_in_objects_is_reported_once():
    errors = _errors(RIVER_DOMAIN, RIVER_PROBLEM.replace("objects: {item:", "objects: {itme:"))
    assert errors == ["problem.yaml:3:11: unknown type 'itme' in objects (did you mean 'item'?)"]


def test_equality_of_disjoint_types_is_warned(caplog):
    domain = RIVER_DOMAIN.replace("      - opposite(?from, ?to)\n", "      - opposite(?from, ?to)\n      - ?x = ?to\n", 1)
    assert domain != RIVER_DOMAIN
    load_text(domain)
    warnings = [r.getMessage() for r in caplog.records if r.levelname == "WARNING"]
    assert any("'?x = ?to' compares an object of type item with one of type bank: always false" in w
               for w in warnings), warnings
    caplog.clear()
    load_text(RIVER_DOMAIN)
    assert not [r for r in caplog.records if r.levelname == "WARNING"]


# ------------------------------------------------------------- 5. the CLI


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_errors_are_an_object_on_stdout(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(RIVER_DOMAIN.replace("at(?x, ?from)", "att(?x, ?from)"))
    code, out, err = run(capsys, "run", str(bad), RIVER[1], "--json")
    data = json.loads(out)
    assert code == 2 and data["status"] == "error"
    assert set(data) == {"status", "errors"} and len(data["errors"]) == len(err.strip().splitlines()) >= 1
    for e in data["errors"]:
        assert set(e) == {"file", "line", "column", "message", "hint"}
        assert e["file"] == str(bad) and isinstance(e["line"], int) and isinstance(e["column"], int)
    assert data["errors"][0]["message"] == "unknown predicate or function 'att'"
    code, out, _ = run(capsys, "run", str(tmp_path / "missing.yaml"), RIVER[1], "--json")
    missing = json.loads(out)["errors"][0]
    assert code == 2 and missing["line"] is None and missing["column"] is None and missing["message"] == "no such file"


def test_a_usage_error_with_json_is_an_object_too(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", *RIVER, "--json", "--search", "sideways"])
    out, err = capsys.readouterr()
    data = json.loads(out)
    assert e.value.code == 2 and data["status"] == "error" and "invalid choice: 'sideways'" in data["errors"][0]["message"]
    assert "invalid choice" in err
    with pytest.raises(SystemExit):
        main(["run", *RIVER, "--search", "sideways"])
    assert capsys.readouterr().out == ""


@pytest.mark.parametrize("argv, prog", [
    (["validate", *RIVER, "--json", "--nosuch"], "tamp validate"),  # validate has no --json: still asked for JSON
    (["run", *RIVER, "--bogus"], "tamp run"),
    (["--bogus"], "tamp"),
])
def test_an_unknown_option_names_the_sub_command_it_was_given_to(capsys, argv, prog):
    # argparse finds extras at the top: it said 'usage: tamp ...' and "see 'tamp --help'" for 'tamp validate'
    with pytest.raises(SystemExit) as e:
        main(argv)
    out, err = capsys.readouterr()
    assert e.value.code == 2 and "tamp: error: unrecognized arguments: " in err and f"(see '{prog} --help')" in err
    assert err.startswith(f"usage: {prog} ")
    if "--json" in argv:
        assert json.loads(out)["errors"][0]["hint"] == f"see '{prog} --help'"


@pytest.mark.parametrize("argv, option, prog", [
    (["--json", "run", *RIVER], "--json", "tamp run"),  # was 'unrecognized arguments: --json'
    (["--seed", "3", "run", *RIVER], "--seed", "tamp run"),  # was "invalid choice: '3'"
    (["-v", "--max-states=5", "validate", *RIVER], "--max-states", "tamp validate"),
])
def test_an_option_before_its_sub_command_says_where_it_goes(capsys, argv, option, prog):
    with pytest.raises(SystemExit) as e:
        main(argv)
    out, err = capsys.readouterr()
    assert e.value.code == 2 and err.startswith(f"usage: {prog} ")
    assert f"tamp: error: {option} goes after the sub-command: {prog} {option} ... (see '{prog} --help')" in err
    if "--json" in argv:
        assert json.loads(out)["errors"][0]["hint"] == f"see '{prog} --help'"


@pytest.mark.parametrize("json_flag", [True, False])
def test_an_interruption_before_the_result_is_a_json_object_with_json(capsys, monkeypatch, json_flag):
    import tamp.cli

    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(tamp.cli, "_load", interrupted)  # a Ctrl-C while loading (was: nothing on stdout)
    code, out, err = run(capsys, "run", *RIVER, *(["--json"] if json_flag else []))
    assert code == 130 and err.strip() == "tamp: interrupted"
    if json_flag:
        assert json.loads(out) == {"status": "interrupted", "reason": "interrupted (Ctrl-C)"}
    else:
        assert out == ""


@pytest.mark.parametrize("argv, option", [
    (["convert", *RIVER, "-o", ""], "-o/--output"),  # wrote into the current folder
    (["bench", *RIVER, "--cluster", ""], "--cluster"),  # ran locally
    (["bench", *RIVER, "--json", " "], "--json"),
    (["run", *RIVER, "--out", ""], "--out"),
    (["graph", *RIVER, "-o", ""], "-o/--output"),
    (["plot", *RIVER, "", "-o", "x.png"], "SOLUTION"),  # solved from scratch, as if none was given
])
def test_an_empty_path_or_address_is_refused(capsys, argv, option):
    with pytest.raises(SystemExit) as e:
        main(argv)
    err = capsys.readouterr().err
    assert e.value.code == 2 and f"argument {option}: got an empty string" in err, err


@pytest.mark.parametrize("command, rest", [("validate", ""), ("run", ""), ("graph", ""), ("bench", ""),
                                           ("check", " SOLUTION"), ("replay", " SOLUTION")])
def test_swapped_files_are_told_the_command_used(capsys, tmp_path, command, rest):
    solution = [str(tmp_path / "s.json")] if rest else []
    solution += ["--rerun", f"save={tmp_path / 'r.rrd'}"] if command == "replay" else []  # the tests' TAMP_RERUN=off
    code, _, err = run(capsys, command, RIVER[1], RIVER[0], *solution)  # the hint said 'tamp run' whatever was typed
    assert code == 2 and f"give the domain first: tamp {command} DOMAIN PROBLEM{rest})" in err, err


def test_tamps_own_options_may_come_before_the_sub_command(capsys):
    code, _, err = run(capsys, "-v", "validate", *RIVER)
    assert code == 0 and "goes after" not in err


def test_error_json_of_an_error_without_a_place():
    assert error_json([TampError("boom", "do this")]) == {
        "status": "error", "errors": [{"file": None, "line": None, "column": None, "message": "boom", "hint": "do this"}]}
    assert error_json([InputError("x", "", Location("f.yaml", 3, 0))])["errors"][0]["column"] == 1


def test_the_json_trace_is_structured(capsys):
    code, out, _ = run(capsys, "run", *RIVER, "--json", "--task-only")
    trace = json.loads(out)["trace"]
    assert code == 0 and len(trace) == 8
    assert {"predicate": "farmer-at", "args": ["left"]} in trace[0]["facts"] and trace[0]["values"] == []
    code, out, _ = run(capsys, "run", str(DOMAINS / "missionaries.yaml"), str(PROBLEMS / "missionaries-3-3.yaml"),
                       "--json")
    values = json.loads(out)["trace"][0]["values"]
    assert {"function": "missionaries", "args": ["left"], "value": 3} in values


def _tamp(*argv: str, stdin: bytes | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "tamp.cli", *argv], cwd=ROOT, input=stdin, capture_output=True,
                          timeout=120)


def test_a_dash_reads_standard_input():
    proc = _tamp("validate", "domains/river.yaml", "-", stdin=(PROBLEMS / "default.yaml").read_bytes())
    assert proc.returncode == 0 and proc.stdout.decode().startswith("ok: domain 'river-crossing'")
    proc = _tamp("validate", "-", stdin=b"domain: d\ntypes: [a, a]\n")
    assert proc.returncode == 2 and proc.stderr.decode() == "tamp: error: <stdin>:2:12: duplicate type 'a'\n"
    proc = _tamp("run", "-", "-", stdin=b"")
    assert proc.returncode == 2 and "only one of the files can be '-'" in proc.stderr.decode()


def test_bare_tamp_prints_usage_on_stderr():
    proc = _tamp()
    assert proc.returncode == 2 and proc.stdout == b"" and b"usage: tamp" in proc.stderr


def test_graph_refuses_to_overwrite_an_input_before_any_work(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("domain: [")  # loading it would fail: the refusal must come first
    code, _, err = run(capsys, "graph", str(bad), RIVER[1], "-o", str(bad))
    assert code == 2 and "refusing to overwrite an input file" in err and "YAML" not in err
    assert bad.read_text() == "domain: ["


def test_debug_log_says_what_each_stage_did(capsys):
    code, _, err = run(capsys, "-vv", "validate", *RIVER)
    assert code == 0
    assert "tamp: debug: tamp.lang: domain 'river-crossing': 2 types, 0 constants, 4 predicates" in err
    assert "1 constraint" in err and "1 constraints" not in err
    assert "problem 'default': 5 objects, 0 numbers, 8 init facts, 0 init values, a scene" in err


INTERRUPT_AT_IMPORT = """
import sys
TARGET = sys.argv[1]
class Interrupt:
    def find_spec(self, name, path=None, target=None):
        if name == TARGET:
            raise KeyboardInterrupt
sys.meta_path.insert(0, Interrupt())
sys.argv = ["tamp", *sys.argv[2:]]
from tamp.cli import main
sys.exit(main())
"""


@pytest.mark.parametrize("module,argv", [
    ("tamp.errors", ["--version"]),  # while tamp.cli itself imports
    ("argparse", ["--version"]),
    ("networkx", ["run", *RIVER]),  # while a command imports what it needs
    ("fcl", ["validate", *RIVER]),
])
def test_ctrl_c_during_an_import_is_one_line_and_130(module, argv):
    proc = subprocess.run([sys.executable, "-c", INTERRUPT_AT_IMPORT, module, *argv], cwd=ROOT, capture_output=True,
                          timeout=60)
    assert (proc.returncode, proc.stderr.decode()) == (130, "tamp: interrupted\n")


def test_sigint_at_any_moment_of_start_up_is_one_line_and_130():
    """Ctrl-C sent early (while Python and tamp import) and later; never a traceback from tamp.

    A signal that arrives while the interpreter itself starts (before any of
    tamp runs) ends the process as Python decides: killed silently, or
    Python's own 'init_import_site' report. Neither is tamp's to change.
    """
    seen = set()
    for delay in (0.05, 0.1, 0.15, 0.2, 0.3, 0.5):
        proc = subprocess.Popen([sys.executable, "-m", "tamp.cli", "run", *RIVER], cwd=ROOT, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE)
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
        if proc.returncode == -signal.SIGINT or err.startswith(b"Fatal Python error: init_import_site"):
            continue  # the interpreter was still starting: before any of tamp ran
        if b"Traceback" in err and not re.search(rb'File "[^"]*/tamp/[^"]*\.py"', err):
            continue  # Python's start-up or runpy before tamp.cli's first line (a slow machine's 0.05 s): not tamp's
        assert b"Traceback" not in err, err.decode()
        if proc.returncode in (0, 1):
            continue  # finished before the signal came
        assert proc.returncode == 130 and err.decode().endswith("tamp: interrupted\n"), (proc.returncode, err)
        seen.add(delay)
    assert seen, "no run was interrupted while tamp was starting"


def test_cli_defaults_are_the_task_levels():
    from tamp.task.graph import DEFAULT_MAX_STATES as STATES
    from tamp.task.ground import DEFAULT_MAX_BINDINGS as BINDINGS

    assert (DEFAULT_MAX_STATES, DEFAULT_MAX_BINDINGS) == (STATES, BINDINGS)


# ------------------------------------------------------------- 6. start-up: only what a command needs


@pytest.mark.parametrize("argv,absent", [
    (["--version"], ["numpy", "networkx", "lark", "yaml", "fcl", "tamp.lang.load"]),
    (["--help"], ["numpy", "networkx", "lark", "yaml", "fcl"]),
    (["validate", "domains/river.yaml"], ["networkx", "tamp.task.search", "tamp.refine.loop", "difflib"]),
    # difflib makes "did you mean" hints: only a file with a mistake needs it
    (["run", "domains/river.yaml", "problems/default.yaml", "--rerun", "off"], ["difflib"]),
])
def test_a_command_imports_only_what_it_needs(argv, absent):
    code = ("import sys, contextlib, io\nfrom tamp.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n        main(sys.argv[1:])\n    except SystemExit:\n        pass\n"
            "print(' '.join(m for m in %r if m in sys.modules))" % (absent,))
    proc = subprocess.run([sys.executable, "-c", code, *argv], cwd=ROOT, capture_output=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.decode().strip() == "", f"imported: {proc.stdout.decode()}"


# --- '-' is stdout for the files a command writes ---------------------------------------------


def test_run_out_dash_writes_the_solution_on_stdout_and_the_report_on_stderr(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "run", *RIVER, "--rerun", "off", "--out", "-")
    assert code == 0
    assert not (tmp_path / "-").exists()
    data = json.loads(out)  # stdout is the solution alone
    assert data["status"] == "solved" and len(data["motions"]) >= 7
    assert "Checked independently: valid" in err and "Plan (" in err
    sol = tmp_path / "sol.json"
    sol.write_text(out)
    code, out, _ = run(capsys, "check", *RIVER, str(sol))
    assert code == 0 and out.startswith("valid")


def test_check_of_another_puzzles_solution_is_bad_input(capsys, tmp_path):
    sol = tmp_path / "sol.json"
    code, out, _ = run(capsys, "run", *RIVER, "--rerun", "off", "--out", str(sol))
    data = json.loads(sol.read_text())
    data["domain"] = "sorting"
    sol.write_text(json.dumps(data))
    code, out, err = run(capsys, "check", *RIVER, str(sol))  # was 'invalid: ...', exit 1: a broken plan
    assert code == 2 and "the solution is for domain 'sorting'" in err and "invalid" not in out


def test_run_out_dash_with_json_is_refused(capsys):
    code, out, err = run(capsys, "run", *RIVER, "--rerun", "off", "--out", "-", "--json")
    assert code == 2 and "both write to stdout" in err
    assert json.loads(out)["status"] == "error"


def test_graph_o_dash_is_stdout(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(capsys, "graph", *RIVER, "-o", "-")
    assert code == 0 and out.startswith("digraph") and not (tmp_path / "-").exists()
    code, same, _ = run(capsys, "graph", *RIVER)
    assert same == out


def test_help_says_dash_is_stdout(capsys):
    for cmd in ("run", "graph"):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        assert "'-': " in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("rng", [None, 0, "seed"])
def test_plan_refuses_a_missing_generator_by_name(rng):
    with pytest.raises(InputError) as e:
        make_planner("rrt-connect").plan(_impossible(), Budget(max_iterations=5), rng)
    assert "needs a numpy random Generator" in e.value.message and "default_rng" in e.value.hint


@pytest.mark.parametrize("budget", [None, 5, {"max_iterations": 5}])
def test_plan_refuses_what_is_not_a_budget(budget):
    with pytest.raises(InputError) as e:
        make_planner("rrt").plan(_impossible(), budget, np.random.default_rng(0))
    assert "needs a Budget" in e.value.message


@pytest.mark.parametrize("seconds", ["2", True, -1.0, math.nan])
def test_budget_seconds_are_a_number_of_seconds(seconds):
    with pytest.raises(InputError) as e:
        Budget(max_seconds=seconds)
    assert "max_seconds must be a number of seconds >= 0" in e.value.message


def test_an_iteration_budget_gets_the_documented_time_limit():
    from tamp.motion.planners.base import DEFAULT_MAX_SECONDS

    b = Budget(max_iterations=1)
    make_planner("rrt").plan(_impossible(), b, np.random.default_rng(0))
    assert b.max_seconds is not None and abs(b.max_seconds - DEFAULT_MAX_SECONDS) < 1.0
    b = Budget(max_iterations=1, max_seconds=math.inf)
    make_planner("rrt").plan(_impossible(), b, np.random.default_rng(0))
    assert b.max_seconds == math.inf


def test_a_ctrl_c_lost_in_a_callback_is_delivered_again():
    """A KeyboardInterrupt raised where Python cannot raise it (importlib's module-lock weakref callback, a
    __del__) was printed as 'Exception ignored ... Traceback' and lost, the command running on (seen once in
    the test above); tamp's unraisable hook says nothing and delivers the Ctrl-C again."""
    code = ("import tamp.cli\n"
            "class Lost:\n"
            "    def __del__(self):\n"
            "        raise KeyboardInterrupt\n"
            "try:\n"
            "    Lost()\n"
            "    import time\n"
            "    start = time.monotonic()\n"
            "    while time.monotonic() - start < 5:\n"
            "        pass\n"
            "    print('lost')\n"
            "except KeyboardInterrupt:\n"
            "    print('delivered')\n"
            "class Other:\n"
            "    def __del__(self):\n"
            "        raise ValueError('not ours')\n"
            "Other()\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert proc.stdout == "delivered\n", (proc.stdout, proc.stderr)
    assert "KeyboardInterrupt" not in proc.stderr
    assert "ValueError: not ours" in proc.stderr  # any other exception is still Python's to report
