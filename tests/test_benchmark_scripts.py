"""benchmarks/*.py: bad input is one argparse line and exit 2, before any timing starts; never a traceback.

Each script is run as a user runs it (``python benchmarks/NAME.py ...``), with settings that fail in argument
checking, so every case costs a process start and no benchmark.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

import pytest

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "benchmarks"


def script(name: str, *argv: str, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(BENCH / name), *argv], cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout)


def refused(name: str, *argv: str) -> str:
    """The script's one error line for ``argv``, asserting exit 2, no traceback and nothing timed (no stdout)."""
    proc = script(name, *argv)
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert proc.stdout == "", proc.stdout
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith(f"{name}: error: "), proc.stderr
    return last


@pytest.mark.parametrize("argv, says", [
    (["--budget", "inf"], "argument --budget: must be a finite positive number of seconds, got inf"),
    (["--budget", "nan"], "argument --budget: must be a finite positive number of seconds, got nan"),
    (["--budget", "0"], "argument --budget: must be a finite positive number of seconds, got 0"),
    (["--range", "nan"], "argument --range: must be a finite positive number of radians, got nan"),
    (["--runs", "0"], "argument --runs: must be a positive whole number, got 0"),
    # OMPL's deadline overflowed: its solves "failed" at once, and the table gave tamp a ratio against them
    (["--budget", "1e10"], "argument --budget: must be a finite positive number of seconds at most 1e+06, got 1e10"),
    (["--range", "1e-9"], "argument --range: must be at least 0.001 radians"),  # was the planner's traceback
])
def test_motion_says_what_a_number_must_be(argv, says):
    assert says in refused("motion.py", "--scene", "narrow", "--runs", "1", *argv)


@pytest.mark.parametrize("argv, says", [
    (["--iterations", "0"], "argument --iterations: must be a positive whole number, got 0"),
    (["--iterations", "-5"], "argument --iterations: must be a positive whole number, got -5"),
    (["--iterations", "20000000"], "argument --iterations: must be a positive whole number at most 10000000, "
                                   "got 20000000"),
    (["--seeds", "0"], "argument --seeds: must be a positive whole number, got 0"),
    (["--seeds", "-1"], "argument --seeds: must be a positive whole number, got -1"),
])
def test_same_results_refuses_a_run_with_no_results(argv, says):
    assert refused("same_results.py", *argv).endswith(says)


def test_same_results_help_has_text_for_every_option():
    out = script("same_results.py", "--help").stdout
    for flag in ("--seeds SEEDS", "--iterations ITERATIONS"):
        line = next(line for line in out.splitlines() if line.strip().startswith(flag))
        text = line.strip()[len(flag):].strip() or out.split(line, 1)[1].splitlines()[1].strip()
        assert text and not text.startswith("-"), out


def test_startup_refuses_a_python_it_cannot_time(tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("not a program\n")
    no_tamp = tmp_path / "no-tamp-python"  # this interpreter without site-packages or PYTHONPATH: no tamp
    no_tamp.write_text(f'#!/bin/sh\nexec "{sys.executable}" -I -S "$@"\n')
    no_tamp.chmod(0o755)
    for python, says in ((tmp_path / "nonexistent" / "python", "no such file"),
                         (tmp_path, "is a directory, not an interpreter"),
                         (plain, "not an executable file"),
                         (no_tamp, "cannot import tamp and its stack (ModuleNotFoundError: No module named 'tamp'); "
                                   f"install tamp there: {no_tamp} -m pip install {ROOT}")):
        line = refused("startup.py", "--python", str(python), "--repeat", "1")
        assert line.startswith(f"startup.py: error: --python {python}: {says}"), line
        assert "pip install" in line, line  # the hint


def test_checker_refuses_a_revision_it_cannot_read():
    line = refused("checker.py", "--scene", "report", "--repeats", "1", "--against", "nosuchrev")
    assert line.startswith("checker.py: error: --against nosuchrev: cannot read tamp/motion/collide.py at that "
                           "revision (invalid object name 'nosuchrev'; give a commit"), line


@pytest.mark.parametrize("argv, says", [
    # nan: every run "timed out" at once, exit 0; inf: an OverflowError traceback from each run's timer
    (["--timeout", "nan"], "argument --timeout: must be a finite positive number of seconds"),
    (["--timeout", "inf"], "argument --timeout: must be a finite positive number of seconds"),
])
def test_classical_refuses_a_timeout_that_is_no_number_of_seconds(argv, says):
    assert says in refused("classical.py", "--quick", "--only", "hanoi-3", "--repeat", "1", "--planners", "tamp",
                           *argv)


@pytest.mark.parametrize("argv, says", [
    (["--planners", ","], "nothing to run: --planners ',' names none"),  # was an empty table, exit 0
    (["--recording", "--problems", "nosuch"], "unknown planner or problem: nosuch"),  # was a KeyError traceback
])
def test_end_to_end_refuses_names_it_cannot_run(argv, says):
    assert says in refused("end_to_end.py", "--runs", "1", *argv)


def test_nn_times_an_odd_size():
    # an odd n grew n//2 nodes and then asked one target more than it drew: an IndexError in the blocks' timing
    proc = script("nn.py", "--dims", "1", "--sizes", "3", "--repeats", "1")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[-1].startswith("1 | 3 | "), proc.stdout


def cpu_seconds(pid: int) -> float:
    """CPU seconds process ``pid`` has used (Linux /proc): a busy machine slows the wall clock, not this."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def interrupt(name: str, *argv: str, ready: Callable[[subprocess.Popen], bool] | None = None,
              env: dict[str, str] | None = None, sig: int = signal.SIGINT,
              poll: float = 0.1) -> subprocess.CompletedProcess:
    """Run a script with SIGINT at its default (as a terminal gives it), send ``sig`` once ``ready`` says it is
    surely at work (by default: 1.5 CPU seconds used, several times its imports), and return how it ended."""
    ready = ready or (lambda p: cpu_seconds(p.pid) >= 1.5)
    proc = subprocess.Popen([sys.executable, str(BENCH / name), *argv], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 600  # ten minutes of a very slow machine; not a timing assertion
        while time.monotonic() < deadline:
            if proc.poll() is not None or ready(proc):
                break
            time.sleep(poll)
        assert proc.poll() is None, ("finished before it could be interrupted", proc.communicate())
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def assert_one_line_130(proc: subprocess.CompletedProcess, name: str, code: int = 130,
                        says: str = "interrupted (Ctrl-C)") -> str:
    """Ctrl-C ended the script as it should: exit 130 and one line ``NAME: interrupted ...``, no traceback
    (a kill: 143 and ``NAME: terminated (SIGTERM)``)."""
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == code, (proc.returncode, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert lines and lines[-1].startswith(f"{name}: {says}"), proc.stderr
    assert sum(ln.startswith(f"{name}: ") for ln in lines) == 1, proc.stderr  # said once
    return lines[-1]


def assert_one_line_143(proc: subprocess.CompletedProcess, name: str) -> str:
    return assert_one_line_130(proc, name, 143, "terminated (SIGTERM)")


def has_child(proc: subprocess.Popen) -> bool:
    """Whether ``proc`` has started a process of its own (startup.py times commands in children)."""
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if int((d / "stat").read_text().rsplit(")", 1)[1].split()[1]) == proc.pid:
                    return True
            except (OSError, ValueError, IndexError):
                pass
    return False


def catches_sigterm(proc: subprocess.Popen) -> bool:
    """Whether ``proc`` has a handler of its own for SIGTERM (Linux /proc: SigCgt): benchcli's is installed."""
    try:
        for line in Path(f"/proc/{proc.pid}/status").read_text().splitlines():
            if line.startswith("SigCgt:"):
                return bool(int(line.split()[1], 16) >> (signal.SIGTERM - 1) & 1)
    except OSError:
        pass
    return False


# every script, run so that it works for a while (well beyond 1.5 CPU seconds), and how to tell it is at work
AT_WORK = {
    "end_to_end.py": (["--runs", "200", "--problems", "sorting", "--planners", "rrt-connect"], None),
    "nn.py": (["--repeats", "2"], None),
    "same_results.py": (["--seeds", "2"], None),
    "classical.py": (["--only", "hanoi-10", "--planners", "tamp dijkstra", "--repeat", "3"], "planner"),
    "task_graph.py": (["--repeat", "3"], None),
    "checker.py": (["--repeats", "9"], None),
    "pddl_import.py": (["--repeat", "50"], None),
    "startup.py": (["--repeat", "50"], "child"),
    "motion.py": (["--scene", "all", "--runs", "20", "--no-ompl"], None),
}


@pytest.mark.parametrize("name", sorted(AT_WORK))
def test_sigterm_is_one_line_and_exit_143(name, tmp_path):
    # each died by the signal (rc -15), silently, its finished runs lost
    argv, how = AT_WORK[name]
    env = dict(os.environ, TMPDIR=str(tmp_path))
    ready = {"planner": lambda p: bool(_cwd_under(tmp_path)), "child": has_child}.get(how)
    assert_one_line_143(interrupt(name, *argv, ready=ready, env=env, sig=signal.SIGTERM), name)


@pytest.mark.parametrize("sig, check", [(signal.SIGINT, assert_one_line_130), (signal.SIGTERM, assert_one_line_143)])
@pytest.mark.parametrize("name", ["nn.py", "end_to_end.py", "motion.py"])
def test_a_signal_while_importing_is_one_line(name, sig, check):
    # signalled as soon as the script's handlers are in (its heavy imports follow): was a KeyboardInterrupt
    # traceback (exit -2 or 1), once nn.py's SIGINT swallowed (exit 0, the whole run done); a kill: exit -15
    argv, _ = AT_WORK[name]
    # (or, where no handler ever comes, as the imports end: before the fix, where the test is to fail)
    ready = lambda p: catches_sigterm(p) or cpu_seconds(p.pid) >= 0.3  # noqa: E731
    check(interrupt(name, *argv, ready=ready, sig=sig, poll=0.001), name)


HEAVY = ("numpy", "scipy", "rich", "yaml", "networkx", "lark", "fcl")
PROBE = r"""
import runpy, signal, sys
heavy, script = set(sys.argv[1].split(",")), sys.argv[2]
found = []
class Probe:
    # at the first heavy import: whether the script's SIGINT and SIGTERM handlers are in
    def find_spec(self, fullname, path=None, target=None):
        top = fullname.split(".")[0]
        if not found and (top in heavy or top == "tamp" and fullname not in ("tamp", "tamp.errors", "tamp.outfiles", "tamp.interrupt")):
            found.append((fullname, signal.getsignal(signal.SIGINT) is not signal.default_int_handler,
                          signal.getsignal(signal.SIGTERM) != signal.SIG_DFL))
        return None
sys.meta_path.insert(0, Probe())
sys.argv = [script, "--help"]
sys.path.insert(0, script.rsplit("/", 1)[0])
try:
    runpy.run_path(script, run_name="__main__")
except SystemExit:
    pass
print(found[0] if found else None, file=sys.__stderr__)
"""


@pytest.mark.parametrize("name", sorted(AT_WORK))
def test_the_handlers_are_in_before_the_heavy_imports(name):
    # a Ctrl-C in the ~250 ms of a script's imports (numpy, rich, tamp.motion) was a KeyboardInterrupt traceback
    proc = subprocess.run([sys.executable, "-c", PROBE, ",".join(HEAVY), str(BENCH / name)], cwd=ROOT,
                          capture_output=True, text=True, timeout=120,
                          preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    first = proc.stderr.strip().splitlines()[-1]
    if name == "startup.py":  # it times the others' imports in children: none of its own at module level
        assert first == "None", (first, proc.stderr)
        return
    assert first.endswith("True, True)"), (first, proc.stderr)


@pytest.mark.parametrize("name, argv", [
    ("nn.py", ["--repeats", "2"]),
    ("same_results.py", ["--seeds", "2"]),
    ("task_graph.py", ["--repeat", "3"]),
    ("checker.py", ["--repeats", "9"]),
])
def test_ctrl_c_is_one_line_and_exit_130(name, argv):
    # each was a KeyboardInterrupt traceback
    assert_one_line_130(interrupt(name, *argv), name)


def _cwd_under(folder: Path) -> list[int]:
    """Processes whose working directory is inside ``folder`` (classical.py runs each planner in a temporary one)."""
    found = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if os.readlink(d / "cwd").startswith(str(folder)):
                    found.append(int(d.name))
            except OSError:
                pass
    return found


def test_classical_ctrl_c_kills_the_planner_and_says_one_line(tmp_path):
    # was a KeyboardInterrupt traceback in os.wait4; the planner's timer thread then held the exit
    env = dict(os.environ, TMPDIR=str(tmp_path))
    proc = interrupt("classical.py", "--only", "hanoi-10", "--planners", "tamp dijkstra", "--repeat", "3",
                     ready=lambda p: bool(_cwd_under(tmp_path)), env=env)
    assert_one_line_130(proc, "classical.py")
    assert _cwd_under(tmp_path) == []  # no orphan planner left running


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_end_to_end_ctrl_c_reports_the_finished_runs_and_exits_130(tmp_path, sig):
    # Ctrl-C stopped only the run in progress, recorded as an unsolved 'interrupted' run; every seed still ran.
    # A kill (SIGTERM) was death by the signal, rc -15, nothing reported: now the same report, exit 143
    out = tmp_path / "e2e.json"
    proc = interrupt("end_to_end.py", "--runs", "200", "--problems", "sorting", "--planners", "rrt-connect",
                     "--json", str(out), ready=lambda p: cpu_seconds(p.pid) >= 4, sig=sig)
    last = (assert_one_line_130 if sig == signal.SIGINT else assert_one_line_143)(proc, "end_to_end.py")
    assert "not counted" in last, last
    data = json.loads(out.read_text())
    assert data["interrupted"] is True
    runs = [r for rec in data["results"] for r in rec["runs"]]
    assert 0 < len(runs) < 200, len(runs)
    assert all(r["status"] != "interrupted" for r in runs), runs
    assert [r["seed"] for r in runs] == list(range(len(runs)))
    assert ("INTERRUPTED" if sig == signal.SIGINT else "TERMINATED") in proc.stdout and f"/{len(runs)}" in proc.stdout


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_motion_reports_the_finished_runs_when_stopped(tmp_path, sig):
    # a kill was death by the signal (rc -15), the finished runs lost; Ctrl-C's line went to stdout
    out = tmp_path / "motion.json"
    proc = interrupt("motion.py", *AT_WORK["motion.py"][0], "--json", str(out), sig=sig)
    last = (assert_one_line_130 if sig == signal.SIGINT else assert_one_line_143)(proc, "motion.py")
    data = json.loads(out.read_text())
    assert data["interrupted"] is True and 0 < data["runs_finished"] < data["runs_planned"], data["runs_finished"]
    assert f"{data['runs_finished']} of {data['runs_planned']} runs finished" in last, last
    assert "motion.py:" not in proc.stdout and "scene | library" in proc.stdout, proc.stdout


@pytest.mark.parametrize("facts, says", [
    ("1", "argument --facts: must be at least 3 init facts, got 1"),  # was the loader's ErrorList traceback
    ("2", "argument --facts: must be at least 3 init facts, got 2"),
    ("100000000000", "argument --facts: must be a positive whole number of init facts at most 1000000"),  # grew
])
def test_pddl_import_refuses_a_fact_count_it_cannot_make_or_hold(facts, says):
    assert says in refused("pddl_import.py", "--facts", facts, "--repeat", "1")


def test_pddl_import_times_the_smallest_problem():
    proc = script("pddl_import.py", "--facts", "3", "--repeat", "1")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["repeat"] == 1


@pytest.mark.parametrize("argv, says", [
    # each was numpy's MemoryError traceback
    (["--dims", "2", "--sizes", "100000000000"], "argument --sizes: must be a positive whole number at most 1000000"),
    (["--dims", "10000000000", "--sizes", "2"], "argument --dims: must be a positive whole number at most 32"),
])
def test_nn_refuses_a_size_it_cannot_hold(argv, says):
    assert says in refused("nn.py", *argv, "--repeats", "1")
    assert "at most 32" in script("nn.py", "--help").stdout  # the limits are documented


def test_classical_summarises_every_shipped_run(tmp_path):
    # the shipped file's 17 'river' and 17 'jealous-husbands-3' runs (the instances' old names) were dropped
    shipped = BENCH / "results" / "classical-runs.jsonl"
    out = tmp_path / "summary.json"
    proc = script("classical.py", "--from-runs", str(shipped), "--json", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "warning" not in proc.stderr, proc.stderr
    data = json.loads(out.read_text())
    assert len(data["runs"]) == sum(1 for line in shipped.read_text().splitlines() if line.strip())
    assert {"default", "jealous-husbands"} <= set(data["summary"])
    assert data["summary"]["jealous-husbands"]["planners"]["tamp dijkstra"]["length"] == 11


def test_classical_warns_of_runs_it_does_not_know(tmp_path):
    runs = tmp_path / "runs.jsonl"
    lines = (BENCH / "results" / "classical-runs.jsonl").read_text().splitlines()[:3]
    other = json.loads(lines[0]) | {"instance": "no-such-puzzle"}
    runs.write_text("\n".join(lines + [json.dumps(other)]) + "\n")
    proc = script("classical.py", "--from-runs", str(runs))
    assert proc.returncode == 0, proc.stderr
    assert "warning" in proc.stderr and "no-such-puzzle (1)" in proc.stderr, proc.stderr


@pytest.mark.parametrize("text, says", [
    ("", "no runs in it"),  # was a table of 'median of 0', exit 0
    ("\n\n", "no runs in it"),
    ("{}\n", "line 1: not a run: missing planner, instance, status"),  # was Run.__init__()'s TypeError
    ('{"planner": "tamp bfs", "instance": "hanoi-3", "status": "solved", "colour": 1}\n\n[]\n',
     "line 1: not a run: unknown field(s) colour"),
    # (a whole solved run first: one without its figures is refused on its own line now)
    ('{"planner": "tamp bfs", "instance": "hanoi-3", "status": "solved", "seconds": 1, "max_rss_mb": 40, '
     '"length": 7, "cost": 7}\n\n[]\n', "line 3: not a run, a JSON list"),
    ("{not json\n", "line 1: not JSON"),
])
def test_classical_refuses_a_file_of_no_runs(tmp_path, text, says):
    runs = tmp_path / "runs.jsonl"
    runs.write_text(text)
    line = refused("classical.py", "--from-runs", str(runs))
    assert f"--from-runs {runs}: {says}" in line, line


@pytest.mark.parametrize("name, argv, says", [
    # each ran as if the option were absent
    ("startup.py", ["--python", "", "--repeat", "1"], "argument --python: must not be empty: give an interpreter"),
    ("checker.py", ["--against", "", "--repeats", "1", "--scene", "report"],
     "argument --against: must not be empty: give a git revision"),
    ("checker.py", ["--against", " ", "--repeats", "1", "--scene", "report"],
     "argument --against: must not be empty: give a git revision"),
    ("nn.py", ["--json", "", "--dims", "1", "--sizes", "2", "--repeats", "1"],
     "argument --json: must not be empty: give a file name"),
    ("classical.py", ["--from-runs", ""], "argument --from-runs: must not be empty: give a file name"),
])
def test_an_empty_argument_is_refused_not_taken_for_the_default(name, argv, says):
    assert says in refused(name, *argv)


@pytest.mark.parametrize("name", ["startup.py", "nn.py", "end_to_end.py", "classical.py", "checker.py",
                                  "task_graph.py", "pddl_import.py"])
def test_an_output_under_a_file_says_it_is_a_file(tmp_path, name):
    # was "no such directory '.../afile'": there is one, a file
    afile = tmp_path / "afile"
    afile.write_text("")
    line = refused(name, "--json", str(afile / "x.json"))
    assert f"'{afile}' is a file, not a directory" in line, line
    assert afile.read_text() == ""


@pytest.mark.parametrize("argv, says", [
    (["--problems", "sorting,sorting", "--planners", "rrt-connect"], "--problems names sorting more than once"),
    (["--problems", "sorting", "--planners", "rrt,rrt-connect, rrt"], "--planners names rrt more than once"),
])
def test_end_to_end_refuses_a_name_given_twice(argv, says):
    # ran it twice and printed its row twice
    assert says in refused("end_to_end.py", "--runs", "1", *argv)


@pytest.mark.parametrize("name, argv, says", [
    ("nn.py", ["--dims", "2", "2", "--sizes", "10"], "--dims names 2 more than once"),  # ran and printed it twice
    ("nn.py", ["--dims", "2", "--sizes", "10", "10"], "--sizes names 10 more than once"),
    ("checker.py", ["--scene", "report", "report"], "--scene names report more than once"),  # dropped silently
    ("motion.py", ["--scene", "report", "report"], "--scene names report more than once"),
    ("motion.py", ["--planners", "rrt", "rrt", "--no-ompl"], "--planners names rrt more than once"),
    ("motion.py", ["--ompl-planners", "RRT", "RRT"], "--ompl-planners names RRT more than once"),
    ("classical.py", ["--only", "hanoi-6", "hanoi-6"], "--only names hanoi-6 more than once"),
    ("classical.py", ["--only", "hanoi-6", "--planners", "tamp", "tamp"], "--planners names tamp more than once"),
])
def test_a_list_naming_something_twice_is_refused(name, argv, says):
    assert says in refused(name, *argv)


@pytest.mark.parametrize("field, value, says", [
    ("seconds", "fast", "field 'seconds' must be a non-negative number, got 'fast'"),  # were tracebacks
    ("seconds", None, "field 'seconds' must be a non-negative number for a solved run, got null"),
    ("max_rss_mb", [1], "field 'max_rss_mb' must be a non-negative number, got [1]"),
    ("seconds", -1, "field 'seconds' must be a non-negative number, got -1"),  # these were taken as given
    ("seconds", float("nan"), "field 'seconds' must be a non-negative number, got nan"),
    ("seconds", True, "field 'seconds' must be a non-negative number, got True"),
    ("status", "weird", "field 'status' must be one of solved, unsolved, timeout, error, skipped, got 'weird'"),
    ("length", "x", "field 'length' must be a non-negative whole number, got 'x'"),
    ("planner", 3, "field 'planner' must be text, got 3"),
])
def test_classical_refuses_a_run_with_a_wrongly_typed_field(tmp_path, field, value, says):
    lines = (BENCH / "results" / "classical-runs.jsonl").read_text().splitlines()
    run = json.loads(lines[0])
    assert run["status"] == "solved", run
    run[field] = value
    runs = tmp_path / "runs.jsonl"
    runs.write_text("\n".join([lines[1], json.dumps(run), *lines[2:]]) + "\n")
    line = refused("classical.py", "--from-runs", str(runs))
    assert f"--from-runs {runs}: line 2: {says}" in line, line


def test_classical_refuses_quick_and_large_together():
    # was accepted, and the 'smoke test' ran hanoi-13
    line = refused("classical.py", "--quick", "--large", "--only", "hanoi-6", "--planners", "tamp")
    assert "argument --large: not allowed with argument --quick" in line, line


@pytest.mark.parametrize("name, flag", [("startup.py", "--json"), ("nn.py", "--json"), ("classical.py", "--runs")])
def test_an_output_that_is_no_json_file_is_not_overwritten(tmp_path, name, flag):
    # --json /etc/passwd overwrote it; a scratch stand-in here, never a real system file
    passwd = tmp_path / "passwd"
    passwd.write_text("root:x:0:0:root:/root:/bin/bash\n")
    line = refused(name, flag, str(passwd))
    assert "refusing to overwrite a file that is not JSON" in line, line
    assert passwd.read_text() == "root:x:0:0:root:/root:/bin/bash\n"


def test_an_earlier_json_output_is_overwritten(tmp_path):
    out = tmp_path / "nn.json"
    out.write_text('{"earlier": 1}\n')
    proc = script("nn.py", "--dims", "1", "--sizes", "2", "--repeats", "1", "--json", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "rows" in json.loads(out.read_text())


def test_every_seed_of_the_motion_benchmark_seeds_ompl():
    """OMPL ignores seed 0 (its generator stays where it was): seed 0's OMPL run came out as seed 1's, so the
    medians counted one run twice. Every benchmark seed is an OMPL seed of its own: runs 0, 1, 2 differ, and a
    seed repeated gives the same run."""
    code = ("import sys; sys.path.insert(0, 'benchmarks'); import motion\n"
            "from ompl import util as ou; ou.setLogLevel(ou.LogLevel.LOG_NONE)\n"
            "from tamp.motion.scenes import SCENES\n"
            "scene = SCENES['narrow']()\n"
            "step = motion.default_step(scene)\n"
            "for seed in (0, 1, 2, 1, 0):\n"
            "    r = motion.run_ompl(scene, 'RRTConnect', seed, step, 5.0, None)\n"
            "    print(r.solved, r.nodes, r.checks)\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    runs = proc.stdout.splitlines()
    assert len(runs) == 5 and all(r.startswith("True ") for r in runs), runs
    assert len(set(runs[:3])) == 3, runs  # three seeds, three runs
    assert runs[3] == runs[1] and runs[4] == runs[0], runs  # the same seed, the same run


def test_free_nn_replays_the_same_runs_and_puts_the_nn_back(tmp_path):
    """--free-nn: each tamp run again with its neighbour answers replayed builds the same tree (same nodes,
    iterations, checks and path lengths), in its own rows beside the timed ones; Tree's queries are put back."""
    out = tmp_path / "m.json"
    proc = script("motion.py", "--scene", "report", "--runs", "2", "--no-ompl", "--planners", "rrt-connect",
                  "goal-bias-rrt", "rrt-star", "--free-nn", "--json", str(out))
    assert proc.returncode == 0, proc.stderr
    recs = json.loads(out.read_text())["records"]
    for name in ("rrt-connect", "goal-bias-rrt", "rrt-star"):
        for seed in (0, 1):
            a, = [r for r in recs if r["planner"] == name and r["seed"] == seed]
            b, = [r for r in recs if r["planner"] == name + " (free NN)" and r["seed"] == seed]
            assert (a["solved"], a["nodes"], a["checks"], a["length_raw"]) == \
                (b["solved"], b["nodes"], b["checks"], b["length_raw"]), (a, b)
            assert b["extra"]["queries_replayed"] > 0 and b["extra"]["iterations"] == a["extra"]["iterations"]
    code = ("import sys; sys.path.insert(0, 'benchmarks'); import motion\n"
            "from tamp.motion.planners.tree import Tree\n"
            "before = {n: getattr(Tree, n) for n in motion.NN_CALLS}\n"
            "from tamp.motion.scenes import SCENES\n"
            "scene = SCENES['report']()\n"
            "motion.run_free_nn(scene, 'rrt-connect', 0, motion.default_step(scene), 'l1', 300)\n"
            "print(all(getattr(Tree, n) is f for n, f in before.items()))\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stdout.split() == ["True"], (proc.stdout, proc.stderr)
