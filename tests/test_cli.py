"""The tamp command end to end: output, JSON, exit codes, error lines, determinism."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS, ROOT

RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
ERROR_LINE = re.compile(r"^tamp: error: [^:]+(:\d+:\d+)?: .+$")


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_run_prints_numbered_plan_states_and_cost(capsys):
    code, out, err = run(capsys, "run", *RIVER, "--task-only")
    assert code == 0
    assert "  1. carry(goat, left, right)" in out
    assert "   7. " in out or "  7. " in out
    assert "farmer-at(right)" in out
    assert out.rstrip().endswith("Total cost: 7")
    assert err == ""


def test_run_json_schema(capsys):
    code, out, _ = run(capsys, "run", *RIVER, "--json")
    data = json.loads(out)
    assert code == 0
    assert data["status"] == "solved"
    assert data["cost"] == 7 and data["states"] == 10
    assert len(data["plan"]) == 7
    for step in data["plan"]:
        assert set(step) == {"action", "args", "cost"}
        assert isinstance(step["action"], str) and all(isinstance(a, (str, int)) for a in step["args"])
    assert data["plan"][0] == {"action": "carry", "args": ["goat", "left", "right"], "cost": 1}
    assert len(data["trace"]) == 8


def test_json_args_keep_integers(capsys):
    _code, out, _ = run(capsys, "run", str(DOMAINS / "missionaries.yaml"),
                        str(PROBLEMS / "missionaries-3-3.yaml"), "--json")
    data = json.loads(out)
    assert data["cost"] == 11
    assert all(isinstance(s["args"][0], int) for s in data["plan"])


def test_unsolvable_says_so_with_exit_1(capsys, tmp_path):
    problem = (PROBLEMS / "default.yaml").read_text().split("\nscene:\n")[0] + "\n"  # the task level only
    problem = problem.replace("  - at(cabbage, left)\n", "")
    problem = problem.replace("  - eats(goat, cabbage)\n", "")
    problem += "  - at(cabbage, left)\n"  # a goal that nothing can make true
    path = tmp_path / "p.yaml"
    path.write_text(problem)
    code, out, _ = run(capsys, "run", RIVER[0], str(path))
    assert code == 1
    assert "No plan:" in out
    code, out, _ = run(capsys, "run", RIVER[0], str(path), "--json")
    assert code == 1 and json.loads(out)["status"] == "unsolvable"


def test_search_and_heuristic_options(capsys):
    bridge = [str(DOMAINS / "bridge.yaml"), str(PROBLEMS / "bridge-4.yaml")]
    costs = {}
    for args in (["--search", "dijkstra"], ["--search", "astar", "--heuristic", "hmax"],
                 ["--search", "astar", "--heuristic", "blind"], ["--search", "bfs"]):
        code, out, _ = run(capsys, "run", *bridge, *args, "--json")
        assert code == 0
        costs[" ".join(args)] = json.loads(out)["cost"]
    assert costs["--search dijkstra"] == costs["--search astar --heuristic hmax"] == 17
    assert costs["--search bfs"] > 17


def test_validate_command(capsys):
    code, out, _ = run(capsys, "validate", RIVER[0])
    assert code == 0 and out.startswith("ok:")
    code, out, _ = run(capsys, "validate", *RIVER)
    assert code == 0 and "8 grounded actions" in out


def test_errors_are_one_line_each_with_location_and_exit_2(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text((DOMAINS / "river.yaml").read_text().replace("- at(?x, ?from)", "- att(?x, ?frm)"))
    code, out, err = run(capsys, "validate", str(bad))
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 2
    for line in lines:
        assert ERROR_LINE.match(line), line
        assert line.startswith(f"tamp: error: {bad}:15:")
    assert "did you mean 'at'?" in lines[0]


@pytest.mark.parametrize("argv", [["run", "nothere.yaml", "nothere.yaml"], ["graph", "nothere.yaml", "x.yaml"]])
def test_missing_file(capsys, argv):
    code, _out, err = run(capsys, *argv)
    assert code == 2 and "no such file" in err and "Traceback" not in err


def test_max_states_limit(capsys):
    code, _out, err = run(capsys, "run", str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-4.yaml"),
                          "--max-states", "20")
    assert code == 2
    assert "more than 20 states" in err and "--max-states" in err


@pytest.mark.parametrize("fmt,marker", [("dot", "digraph"), ("graphml", "<graphml"), ("json", '"nodes"')])
def test_graph_formats(capsys, tmp_path, fmt, marker):
    out_file = tmp_path / f"g.{fmt}"
    code, _out, _err = run(capsys, "graph", *RIVER, "--format", fmt, "-o", str(out_file))
    assert code == 0
    text = out_file.read_text()
    assert marker in text
    if fmt == "json":
        data = json.loads(text)
        assert len(data["nodes"]) == 10 and len(data["edges"]) == 20
        assert sum(n["goal"] for n in data["nodes"]) == 1
    if fmt == "graphml":
        import networkx as nx
        g = nx.read_graphml(out_file)
        assert g.number_of_nodes() == 10 and g.number_of_edges() == 20


def test_help_texts_name_the_choices(capsys):
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    out = capsys.readouterr().out
    for word in ("dijkstra", "astar", "bfs", "hmax", "blind", "--json", "--max-states", "not admissible"):
        assert word in out


def test_console_script_and_hash_seed_independence():
    """Same input, same plan, whatever Python's hash seed (pyperplan's pitfall)."""
    outs = []
    for seed in ("0", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        proc = subprocess.run([sys.executable, "-m", "tamp.cli", "run", str(DOMAINS / "bridge.yaml"),
                               str(PROBLEMS / "bridge-4.yaml"), "--search", "bfs", "--json"],
                              capture_output=True, text=True, env=env, cwd=ROOT, check=False)
        assert proc.returncode == 0, proc.stderr
        data = json.loads(proc.stdout)
        outs.append((data["plan"], data["trace"]))
    assert outs[0] == outs[1]


def test_bare_command_prints_help(capsys):
    code, out, err = run(capsys)
    assert code == 2 and out == "" and "COMMAND" in err and "run" in err  # usage on stderr (issue 9)


def test_ignored_heuristic_is_said(capsys):
    code, _out, err = run(capsys, "run", *RIVER, "--heuristic", "blind")
    assert code == 0 and "ignored" in err


def test_graph_refuses_to_overwrite_an_input(capsys, tmp_path):
    import shutil
    d, p = tmp_path / "d.yaml", tmp_path / "p.yaml"
    shutil.copy(RIVER[0], d)
    shutil.copy(RIVER[1], p)
    before = p.read_text()
    code, _out, err = run(capsys, "graph", str(d), str(p), "-o", str(p))
    assert code == 2 and "refusing to overwrite" in err
    assert p.read_text() == before


# --- -v and -vv ------------------------------------------------------------------------------

WRONG_PLURAL = re.compile(r"(?<![\d.,])1 (motions|nodes|edges|steps|task plans|states|goal states|collision checks|"
                          r"goal configurations|retries|batches|operations|transitions|objects|actions)\b")


def test_vv_shows_debug_messages_of_every_stage_with_counts(capsys, tmp_path):
    code, _, err = run(capsys, "-vv", "run", *RIVER, "--rerun", f"save={tmp_path / 'v.rrd'}")
    assert code == 0
    debug = [ln for ln in err.splitlines() if ln.startswith("tamp: debug: ")]
    want = [r"tamp\.lang: read .*river\.yaml: [\d,]+ bytes",  # load
            r"tamp\.lang: problem 'default': 5 objects",
            r"tamp\.refine\.loop: refining with rrt-connect \(seed 0\): per motion [\d,]+ iterations",
            r"tamp\.refine\.loop: step 1 carry\(goat, left, right\): skill transfer\(goat, left, right\)",
            r"tamp\.motion\.planners\.base: rrt-connect: solved after [\d,]+ iterations?, \d+ nodes?",  # the planner's
            r"tamp\.refine\.loop: step 2 cross\(right, left\): refined into 1 motion$",
            r"tamp\.refine\.loop: task plan 1: refined after \d+ ms, 12 motions",
            r"tamp\.refine\.loop: refinement solved after [\d.]+ s: 1 task plan tried, 12 motions planned",
            r"tamp: independent check: valid: 12 motions",
            r"tamp\.record\.writer: recording .*v\.rrd: written by a child process \(pid \d+\)",
            r"tamp\.record\.writer: recording .*v\.rrd: \d+ operations in \d+ batch(es)? \([\d,]+ KiB\) sent"]
    for pattern in want:
        assert any(re.search(pattern, ln) for ln in debug), pattern
    # the task level's stages at info (shown with -vv too): grounding, the graph, the search
    for pattern in (r"debug: tamp\.task\.ground: grounding: 19 candidate bindings enumerated, 8 bindings tried, "
                    r"8 grounded actions kept",
                    r"debug: tamp\.task\.solve: search: 7 steps; [\d.]+ s searching",
                    r"tamp\.task\.ground: grounded 8 actions", r"tamp\.task\.graph: state graph", r"tamp\.task\.solve: "
                    r"dijkstra: solved, cost 7"):
        assert re.search(pattern, err), pattern
    ours = [ln for ln in err.splitlines() if "tamp.motion" not in ln]  # the planners' own lines: tamp.motion's
    assert not any(WRONG_PLURAL.search(ln) for ln in ours), [ln for ln in ours if WRONG_PLURAL.search(ln)]


def test_v_shows_no_debug_messages(capsys):
    code, _, err = run(capsys, "-v", "run", *RIVER, "--rerun", "off")
    assert code == 0 and "tamp: info: task plan 1 (cost 7)" in err and "debug" not in err


def test_v_names_the_step_of_every_motion(capsys):
    code, _, err = run(capsys, "-v", "run", *RIVER, "--rerun", "off")
    motions = [ln for ln in err.splitlines() if " motion to " in ln]
    assert code == 0 and len(motions) == 12, motions  # one line per motion planned, none from the planner alone
    assert re.fullmatch(r"tamp: info: step 1 carry\(goat, left, right\): approach motion to .* with rrt-connect "
                        r"\(budget [\d,]+ iterations, [\d.]+ s; \d+ goal configurations?\): solved, \d+ nodes?, "
                        r"[\d,]+ collision checks?, [\d.]+ ms planning and shortcutting, [\d.]+ rad", motions[0]), motions[0]
    assert all(re.match(r"tamp: info: step [1-7] ", ln) for ln in motions)
    assert "rrt-connect: solved after" not in err  # the planner's own line is for -vv


def test_the_run_report_gets_its_plurals_right(capsys):
    code, out, _ = run(capsys, "run", *RIVER, "--rerun", "off")
    assert code == 0
    assert "Totals: 1 task plan tried, 12 motions planned" in out and "1 goal state;" in out
    assert not WRONG_PLURAL.search(out), WRONG_PLURAL.search(out)


def test_a_ctrl_c_a_library_swallowed_is_still_an_interruption(monkeypatch, capsys):
    """A SIGINT raised inside an import's weakref callback is 'ignored' by Python; the run must not end 0."""
    from tamp import cli

    def validate(args):
        cli._SigintSeen.seen = True  # what the handler records before raising into the swallowing callback
        return 0

    monkeypatch.setitem(cli.COMMANDS, "validate", validate)
    assert cli.main(["validate", "domains/river.yaml"]) == 130
    assert "tamp: interrupted" in capsys.readouterr().err


def test_as_the_process_tamp_ends_with_its_output_logs_and_exit_code_complete(tmp_path):
    """The process ends without the interpreter's teardown (start-up time): stdout, the -v log on stderr,
    the --out file and the exit code are all still there, for a success and for bad input."""
    out = tmp_path / "river.json"
    proc = subprocess.run([sys.executable, "-m", "tamp.cli", "run", *RIVER, "--rerun", "off", "--json", "-v",
                           "--out", str(out)], capture_output=True, text=True, cwd=ROOT, check=False)
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)  # the whole object, flushed
    assert data["status"] == "solved" and len(data["motions"]) == 12
    assert "tamp: info: grounded" in proc.stderr and "wrote the solution" in proc.stderr  # -v's lines, to the last
    assert json.loads(out.read_text())["status"] == "solved"
    bad = subprocess.run([sys.executable, "-m", "tamp.cli", "validate", str(tmp_path / "missing.yaml")],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert bad.returncode == 2 and bad.stderr.startswith("tamp: error:") and "no such file" in bad.stderr


@pytest.mark.parametrize("enabled", [True, False])
def test_called_in_process_main_leaves_the_callers_garbage_collection_as_it_was(enabled, capsys):
    """tamp turns cyclic GC off for a command (start-up time); a caller's setting is restored after it."""
    import gc

    was = gc.isenabled()
    try:
        (gc.enable if enabled else gc.disable)()
        assert main(["validate", *RIVER]) == 0
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()


def test_openblas_gets_one_thread_unless_the_user_chose_a_number(monkeypatch):
    from tamp.cli import BLAS_THREADS, _one_blas_thread

    for name in BLAS_THREADS:
        monkeypatch.delenv(name, raising=False)
    _one_blas_thread()
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
    monkeypatch.delenv("OPENBLAS_NUM_THREADS")
    monkeypatch.setenv("OMP_NUM_THREADS", "4")  # OpenBLAS reads this one too: the user's choice stands
    _one_blas_thread()
    assert "OPENBLAS_NUM_THREADS" not in os.environ


@pytest.mark.parametrize("argv", [["-v", "validate", *RIVER, "-v"], ["-vv", "validate", *RIVER],
                                  ["validate", "-v", *RIVER, "-v"], ["-v", "-v", "validate", *RIVER],
                                  ["validate", *RIVER, "-vv"]])
def test_v_before_and_after_the_sub_command_count_together(capsys, argv):
    """'tamp -v run ... -v' is -vv: debug (argparse let the sub-command's count replace the top's)."""
    code, _, err = run(capsys, *argv)
    assert code == 0 and "tamp: debug: tamp.lang: read " in err


def test_one_v_either_side_is_info_only(capsys):
    for argv in (["-v", "validate", *RIVER], ["validate", *RIVER, "-v"]):
        code, _, err = run(capsys, *argv)
        assert code == 0 and "tamp: info: " in err and "tamp: debug" not in err


@pytest.mark.parametrize("argv,says,prog", [
    (["run", *RIVER, "--bogus"], "unrecognized arguments: --bogus", "tamp run"),
    (["run", *RIVER, "--search", "sideways"], "argument --search: invalid choice: 'sideways'", "tamp run"),
    (["validate"], "the following arguments are required: DOMAIN", "tamp validate"),
    (["--bogus"], "unrecognized arguments: --bogus", "tamp"),
    (["nosuch"], "argument COMMAND: invalid choice: 'nosuch'", "tamp"),
])
def test_usage_errors_say_tamp_error_as_every_other_error(capsys, argv, says, prog):
    """argparse said 'tamp run: error: ...'; now the one prefix, the sub-command's usage and help named, exit 2."""
    with pytest.raises(SystemExit) as e:
        main(argv)
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.startswith(f"usage: {prog} ")
    last = err.splitlines()[-1]
    assert last.startswith(f"tamp: error: {says}") and last.endswith(f"(see '{prog} --help')"), last
    assert ": error:" not in err.replace("tamp: error:", "")


def _documented_json() -> tuple[set[str], str]:
    """The fields of docs/language.md §9's --json table, and the text of its status row."""
    text = (ROOT / "docs/language.md").read_text(encoding="utf-8")
    table = text.split("<!-- json-fields -->", 1)[1].split("\n\n", 1)[0]
    rows = {m.group(1): m.group(0) for m in re.finditer(r"^\| `(\w+)` \|.*$", table, re.M)}
    return set(rows), rows["status"]


TIME_LIMITED = (PROBLEMS / "default.yaml").read_text().replace("seed: 0}", "seed: 0, time-limit: 0.000001}")


@pytest.mark.parametrize("problem,code,status", [("default.yaml", 0, "solved"), ("river-fenced.yaml", 1, "infeasible"),
                                                 ("time-limited", 2, "time budget exhausted")])
def test_run_json_with_a_scene_has_every_documented_field(capsys, tmp_path, problem, code, status):
    """Review 47 item 13: a scene run that did not refine lacked search, heuristic, goal_states,
    pruned_transitions, trace and seconds; its status was documented nowhere."""
    path = PROBLEMS / problem
    if problem == "time-limited":
        path = tmp_path / "time-limited.yaml"
        path.write_text(TIME_LIMITED)
    got, out, _ = run(capsys, "run", RIVER[0], str(path), "--json", "--rerun", "off")
    data = json.loads(out)
    fields, status_row = _documented_json()
    assert (got, data["status"]) == (code, status)
    assert f'`"{status}"`' in status_row and f"exit {code}" in status_row
    assert fields - {"reason"} <= set(data) and ("reason" in data) == (status != "solved")
    assert (data["search"], data["heuristic"]) == ("dijkstra", None)
    assert data["goal_states"] == 1 and data["pruned_transitions"] == {"unattended-meal": 10}
    assert set(data["seconds"]) == {"ground", "graph", "search", "validate"}
    assert len(data["trace"]) == (8 if status == "solved" else 0)


def test_the_documented_statuses_are_every_one_run_json_can_give():
    from tamp.outcome import Status

    _, status_row = _documented_json()
    documented = set(re.findall(r'`"([a-z ]+)"`', status_row))
    top_level = {Status.SOLVED, Status.UNSOLVABLE, Status.INFEASIBLE, Status.TIME_BUDGET, Status.INTERRUPTED}
    assert documented == {s.value for s in top_level}
    text = (ROOT / "docs/language.md").read_text(encoding="utf-8")
    section = text.split("### `--json`", 1)[1].split("## 10.", 1)[0]
    assert '{"status": "error", "errors": [...]}' in section and '{"status": "interrupted", "reason"' in section


@pytest.mark.parametrize("search,heuristic,shown", [("dijkstra", None, None), ("bfs", None, None),
                                                    ("astar", None, "hmax"), ("greedy", "hff", "hff"),
                                                    ("greedy", None, "hmax")])
@pytest.mark.parametrize("task_only", [True, False])
def test_json_heuristic_is_the_one_a_search_used(capsys, search, heuristic, shown, task_only):
    argv = ["run", *RIVER, "--json", "--rerun", "off", "--search", search]
    argv += ["--heuristic", heuristic] if heuristic else []
    argv += ["--task-only"] if task_only else []
    code, out, _ = run(capsys, *argv)
    assert code == 0 and json.loads(out)["heuristic"] == shown


def test_an_ignored_heuristic_names_every_search_that_uses_one(capsys):
    from tamp.task.search import SEARCHES

    users = [name for name, spec in SEARCHES.items() if spec.uses_heuristic]
    assert set(users) == {"astar", "greedy"}
    code, _, err = run(capsys, "run", *RIVER, "--task-only", "--heuristic", "hff", "--search", "bfs")
    assert code == 0 and "(use --search astar or greedy)" in err
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    assert "for the searches that use one (astar, greedy)" in " ".join(capsys.readouterr().out.split())


def test_an_internal_error_with_json_is_an_error_object_too(monkeypatch, capsys):
    """Exit 3 printed nothing on stdout: a script asking for JSON got no object (docs §9 lists each one)."""
    from tamp import cli

    def broken(args):
        raise cli.CheckFailed("the refined solution failed the independent check: boom")

    monkeypatch.setitem(cli.COMMANDS, "run", broken)
    code, out, err = run(capsys, "run", *RIVER, "--json")
    error = json.loads(out)["errors"][0]
    assert code == 3 and json.loads(out)["status"] == "error" and "tamp: internal error: " in err
    assert error["message"] == "internal error: the refined solution failed the independent check: boom"
