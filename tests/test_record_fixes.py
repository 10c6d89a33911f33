"""Recordings where the review found them wrong: clashing paths, failures after the start, Ctrl-C at odd
moments, full disks, missing viewers, unwritable defaults, bad save= paths."""

from __future__ import annotations

import os
import re
import signal
import socket
import threading
from pathlib import Path

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS
from tests.test_record import RIVER, at_motion, events, interrupt, run, verify

DOMAIN_NO_SKILL = """\
domain: kitchen
types: [cup, spot]
predicates:
  on: [cup, spot]
  holding: [cup]
  hand-empty: []
actions:
  grab:
    parameters: {c: cup, s: spot}
    precondition:
      - on(?c, ?s)
      - hand-empty()
    effect:
      - not on(?c, ?s)
      - not hand-empty()
      - holding(?c)
    skill: pick(?c, ?s)
  drop:
    parameters: {c: cup, s: spot}
    precondition:
      - holding(?c)
    effect:
      - not holding(?c)
      - hand-empty()
      - on(?c, ?s)
"""
PROBLEM = """\
problem: {name}
domain: kitchen
objects:
  cup: [red]
  spot: [counter, rack]
init:
  - on(red, counter)
  - hand-empty()
goal:
  - on(red, rack)
scene:
  arm:
    links:
      - {{length: 1.0, width: 0.1}}
      - {{length: 0.8, width: 0.1}}
    start: [0, 0]
  locations:
    counter: {{slots: [[1.2, 0.8]]}}
    rack: {{slots: [[-1.2, 0.8]]}}
  objects:
    red: {{size: [0.3, 0.3]}}
"""


# --- 1: --out and --rerun save= the same file ----------------------------------------------


@pytest.mark.parametrize("spell", ["same", "relative", "symlink"])
def test_out_and_save_naming_one_file_are_refused_before_any_work(tmp_path, capsys, monkeypatch, spell):
    monkeypatch.chdir(tmp_path)
    target = tmp_path / "same.rrd"
    rrd = {"same": str(target), "relative": "./sub/../same.rrd", "symlink": str(tmp_path / "link.rrd")}[spell]
    (tmp_path / "sub").mkdir()
    if spell == "symlink":
        target.write_text("")
        (tmp_path / "link.rrd").symlink_to(target)
    code, out, err = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}", "--out", str(target))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and "--out and --rerun save= name the same file" in err
    assert not target.exists() or target.read_text() == ""  # nothing written


def test_out_and_plot_naming_one_file_are_refused_too(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    target = tmp_path / "same.png"
    code, out, err = run(capsys, "run", *RIVER, "--rerun", "off", "--plot", target, "--out", target)
    assert code == 2 and out == "" and "--out and --plot name the same file" in err and not target.exists()


# --- 2: two runs saving to one path at once ---------------------------------------------


def test_two_recordings_of_one_path_at_once_leave_one_whole_file(tmp_path):
    from tamp.record.calls import R
    from tamp.record.writer import ChildSink

    path = tmp_path / "shared.rrd"
    a, b = ChildSink(path, "frame"), ChildSink(path, "frame")
    for i in range(200):  # interleaved, as two runs would be
        for sink, who in ((a, "a"), (b, "b")):
            sink.op("log", "/log", (R.TextLog(f"{who} {i}", level="INFO"),), False)
            sink.commit()
    assert not path.exists()  # nothing at the target until a file is complete
    assert a.close() is None
    verify(path)
    assert {t.split()[0] for _, t in events(path)} == {"a"}
    assert b.close() is None  # the last one to finish wins, whole
    verify(path)
    assert {t.split()[0] for _, t in events(path)} == {"b"} and len(events(path)) == 200
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared.rrd"]  # no staging file left


def test_a_recording_replaces_an_older_file_only_once_complete(tmp_path, capsys):
    from tamp.record.calls import R
    from tamp.record.writer import ChildSink

    path = tmp_path / "old.rrd"
    path.write_bytes(b"an older recording")
    sink = ChildSink(path, "frame")
    sink.op("log", "/log", (R.TextLog("new", level="INFO"),), False)
    sink.commit()
    assert path.read_bytes() == b"an older recording"
    assert sink.close() is None
    verify(path)


# --- 3: the default file name --------------------------------------------------------


@pytest.mark.parametrize("name,stem", [("default", "default"), ("bw.5_x", "bw.5_x"), ("a.b.c", "a.b.c"),
                                       ("x y", "x-y")])
def test_the_default_name_is_problem_dash_timestamp_whatever_the_name(tmp_path, name, stem):
    from tamp.record import default_path

    first = default_path(name, tmp_path)
    assert re.fullmatch(re.escape(stem) + r"-\d{8}-\d{6}\.rrd", first.name), first
    first.write_text("")
    second = default_path(name, tmp_path)
    assert second.name == first.name[:-4] + "-2.rrd"


# --- 4, 5: the log ends with the status the command reports ---------------------------


def _no_skill(tmp_path: Path) -> list[str]:
    (tmp_path / "d.yaml").write_text(DOMAIN_NO_SKILL)
    (tmp_path / "p.yaml").write_text(PROBLEM.format(name="one-cup"))
    return [str(tmp_path / "d.yaml"), str(tmp_path / "p.yaml")]


@pytest.mark.parametrize("case", ["max-states", "no-skill"])
def test_an_error_after_the_recording_started_names_the_file_and_logs_the_error(tmp_path, capsys, case):
    rrd = tmp_path / "err.rrd"
    argv = [*RIVER, "--max-states", "3"] if case == "max-states" else _no_skill(tmp_path)
    code, _, err = run(capsys, "run", *argv, "--rerun", f"save={rrd}")
    assert code == 2
    lines = err.splitlines()
    assert lines[0] == f"Recording: {rrd} (open it with: rerun {rrd})" and lines[1].startswith("tamp: error: ")
    verify(rrd)
    level, text = events(rrd)[-1]
    assert level == "ERROR" and text.startswith("error: ")
    assert text.removeprefix("error: ") == lines[1].removeprefix("tamp: error: ")


def _interrupt_after(monkeypatch, where: str) -> None:
    """A Ctrl-C at a fixed point of the run, instead of a timed signal."""
    from tamp.record import recorder
    from tamp.refine import check

    def after(real):
        def wrapped(*a, **k):
            real(*a, **k)
            raise KeyboardInterrupt
        return wrapped

    if where == "graph built":
        monkeypatch.setattr(recorder.RerunRecorder, "graph", after(recorder.RerunRecorder.graph))
    elif where == "solved, before the check":
        def interrupted(*a, **k):
            raise KeyboardInterrupt
        monkeypatch.setattr(check, "check_solution", interrupted)
    elif where == "solved, while logging it":
        monkeypatch.setattr(recorder.RerunRecorder, "finished", after(recorder.RerunRecorder.finished))
    else:  # once the report is printed
        import tamp.cli

        monkeypatch.setattr(tamp.cli, "_report_run", after(tamp.cli._report_run))


@pytest.mark.parametrize("where", ["graph built", "solved, before the check", "solved, while logging it",
                                   "report printed"])
def test_a_ctrl_c_at_any_point_ends_the_log_with_interrupted(tmp_path, capsys, monkeypatch, where):
    _interrupt_after(monkeypatch, where)
    rrd = tmp_path / "int.rrd"
    code, _, err = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}")
    assert code == 130 and "tamp: interrupted" in err and f"Recording: {rrd}" in err
    verify(rrd)
    assert events(rrd)[-1] == ("WARN", "interrupted (Ctrl-C)")


def test_a_ctrl_c_during_a_motion_is_logged_once(tmp_path, capsys, monkeypatch):
    at_motion(monkeypatch, 3, interrupt)
    rrd = tmp_path / "once.rrd"
    code, _, _ = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}")
    assert code == 130
    assert [t for _, t in events(rrd)].count("interrupted (Ctrl-C)") == 1


# --- 25: a second Ctrl-C ------------------------------------------------------------------


def test_a_second_ctrl_c_while_the_first_is_handled_is_ignored():
    from tamp.cli import _SigintSeen

    _SigintSeen.seen = False
    handler = _SigintSeen()
    with pytest.raises(KeyboardInterrupt):
        handler(signal.SIGINT, None)
    handler(signal.SIGINT, None)  # no second KeyboardInterrupt: one "tamp: interrupted", exit 130
    assert _SigintSeen.seen
    _SigintSeen.seen = False


def test_two_ctrl_cs_in_a_row_say_interrupted_once(tmp_path, capsys, monkeypatch):
    def two_ctrl_cs() -> None:
        os.kill(os.getpid(), signal.SIGINT)
        os.kill(os.getpid(), signal.SIGINT)  # the second lands while the first is handled

    at_motion(monkeypatch, 3, two_ctrl_cs)
    code, _, err = run(capsys, "run", *RIVER, "--rerun", "off")
    assert code == 130 and err.count("tamp: interrupted") == 1


# --- 7: a full disk -------------------------------------------------------------------------


def test_a_full_disk_is_named_and_the_file_not_advertised(tmp_path, capsys):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    link = tmp_path / "full.rrd"
    link.symlink_to("/dev/full")
    code, _, err = run(capsys, "run", *RIVER, "--rerun", f"save={link}")
    assert code == 0  # the plan stands: a lost recording is a warning
    assert "the recording could not be written" in err and "no space left on the device" in err
    assert "Broken pipe" not in err and "Recording:" not in err


# --- 6: a viewer that is not there ------------------------------------------------------------


def _closed_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def test_connect_without_a_viewer_is_an_error_before_planning(capsys):
    import time

    t = time.monotonic()
    code, out, err = run(capsys, "run", *RIVER, "--rerun", f"connect=127.0.0.1:{_closed_port()}")
    assert code == 2 and out == "" and time.monotonic() - t < 5
    assert err.count("\n") == 1 and "no viewer is listening there" in err and "save=FILE.rrd" in err


def test_connect_to_a_listening_address_goes_ahead(capsys):
    from tamp.record import check_viewer_listening

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()
    try:
        check_viewer_listening(f"127.0.0.1:{srv.getsockname()[1]}")
        check_viewer_listening(f"rerun+http://127.0.0.1:{srv.getsockname()[1]}/proxy")
    finally:
        srv.close()


@pytest.mark.parametrize("env,message", [({"DISPLAY": "", "WAYLAND_DISPLAY": ""}, "no display"),
                                         ({"PATH": ""}, "no 'rerun' viewer executable")])
def test_spawn_without_a_viewer_or_a_display_is_refused_at_once(capsys, monkeypatch, env, message):
    import sys

    if not sys.platform.startswith("linux") and "DISPLAY" in env:
        pytest.skip("the display check is Linux's")
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    code, out, err = run(capsys, "run", *RIVER, "--rerun", "spawn")
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err and "save=" in err


# --- 8: the default recording where logs/ cannot be written --------------------------------


def test_a_default_recording_that_cannot_be_written_is_a_warning(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("TAMP_RERUN", raising=False)
    (tmp_path / "logs").write_text("a file, not a folder")
    code, _, err = run(capsys, "run", *RIVER)
    assert code == 0 and "Recording:" not in err
    assert "tamp: warning: no recording: logs: is not a directory" in err


def test_a_default_recording_in_a_read_only_folder_is_a_warning(tmp_path, capsys, monkeypatch):
    import tempfile

    def read_only(*a, **k):
        raise OSError(30, "Read-only file system")

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("TAMP_RERUN", raising=False)
    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    code, _, err = run(capsys, "run", *RIVER)
    assert code == 0 and "no recording:" in err and "Read-only file system" in err and "Recording:" not in err
    code, _, err = run(capsys, "run", *RIVER, "--rerun", "save=x.rrd")  # asked for: an error
    assert code == 2 and "cannot write the recording: Read-only file system" in err


# --- 9: why a save= path is refused ---------------------------------------------------------


@pytest.mark.parametrize("path,message", [
    ("{dir}/.rrd", "the recording needs a name before .rrd"),
    ("{dir}", "is a directory, not a recording file"),
    ("{dir}/x.txt", "a rerun recording must end in .rrd"),
    ("{dir}/file/x.rrd", "a part of the path is a file, not a directory"),
])
def test_a_bad_save_path_is_refused_with_its_real_reason(tmp_path, capsys, path, message):
    (tmp_path / "file").write_text("")
    code, out, err = run(capsys, "run", *RIVER, "--rerun", "save=" + path.format(dir=tmp_path))
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err, err


def test_the_rrd_suffix_is_case_insensitive(tmp_path, capsys):
    rrd = tmp_path / "X.RRD"
    code, _, err = run(capsys, "run", *RIVER, "--task-only", "--rerun", f"save={rrd}")
    assert code == 0
    verify(rrd)


# --- 10: the hint is a command that works ------------------------------------------------


def test_the_open_it_with_hint_is_shell_quoted(tmp_path, capsys):
    import shlex

    rrd = tmp_path / "a run's file.rrd"
    code, _, err = run(capsys, "run", *RIVER, "--task-only", "--rerun", f"save={rrd}")
    assert code == 0
    hint = re.search(r"open it with: (.*)\)$", err.strip()).group(1)
    assert shlex.split(hint) == ["rerun", str(rrd)]


# --- 11: what a replay's third argument is ---------------------------------------------------


@pytest.mark.parametrize("what,message,hint", [
    ("recording", "this is a rerun recording, not a solution", "expected the solution JSON that `tamp run --out"),
    ("binary", "the file is not UTF-8 text (byte 0xff), not a solution", "expected the solution JSON"),
    ("directory", "is a directory, not a file", "expected the solution JSON that `tamp run --out FILE` writes"),
])
@pytest.mark.parametrize("command", ["replay", "check"])
def test_a_solution_argument_that_is_no_solution_names_what_was_expected(tmp_path, capsys, what, message, hint,
                                                                         command):
    path = {"recording": tmp_path / "run.rrd", "binary": tmp_path / "x.json", "directory": tmp_path}[what]
    if what == "recording":
        path.write_bytes(b"RRF2\x00)\x00\x00\xff\xfe" + bytes(range(256)))
    elif what == "binary":
        path.write_bytes(b"\xff\xfe\x00")
    argv = [command, *RIVER, path] + (["--rerun", f"save={tmp_path / 'r.rrd'}"] if command == "replay" else [])
    code, out, err = run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and message in err and hint in err, err
    assert ".yaml or .pddl" not in err and "puzzle files" not in err
    if what == "recording":  # the file, not the position of a byte that is no UTF-8
        assert err.startswith(f"tamp: error: {path}: this is")


@pytest.mark.parametrize("how", ["--rerun off", "TAMP_RERUN=off"])
def test_a_replay_that_would_record_nothing_is_refused(tmp_path, capsys, monkeypatch, how):
    sol = tmp_path / "s.json"
    assert main(["run", *RIVER, "--rerun", "off", "--out", str(sol)]) == 0
    capsys.readouterr()
    monkeypatch.setenv("TAMP_RERUN", "off")
    argv = ["replay", *RIVER, sol] + (["--rerun", "off"] if how == "--rerun off" else [])
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"{how}: a replay only records the solution" in err and "save=FILE.rrd" in err


# --- 12: the log's words -------------------------------------------------------------------


def test_the_graph_event_counts_one_goal_state_in_the_singular(tmp_path, capsys):
    rrd = tmp_path / "words.rrd"
    code, _, _ = run(capsys, "run", *RIVER, "--task-only", "--rerun", f"save={rrd}")
    assert code == 0
    built = next(t for _, t in events(rrd) if t.startswith("state graph built"))
    assert "1 goal state;" in built and "1 goal states" not in built


# --- a Ctrl-C after the command finished ------------------------------------------------------

LATE = r"""
import os, signal, sys, time
sys.argv = ["tamp", *sys.argv[1:]]
from tamp.cli import main
code = main()
os.kill(os.getpid(), signal.SIGINT)  # after everything is printed and recorded
time.sleep(5)
sys.exit(99)
"""


def test_a_ctrl_c_after_the_command_finished_keeps_its_exit_status(tmp_path):
    import subprocess
    import sys

    from tests.conftest import ROOT

    rrd = tmp_path / "late.rrd"
    proc = subprocess.run([sys.executable, "-c", LATE, "run", *RIVER, "--rerun", f"save={rrd}"], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr  # solved, reported and recorded as solved: not 130
    assert "interrupted" not in proc.stderr
    assert events(rrd)[-1][1].startswith("solved:")


def test_a_viewer_that_goes_away_is_one_tamp_line_without_rerun_s_own_logs(tmp_path):
    """Something listens but is no viewer (it hangs up): one tamp warning, none of rerun's coloured log lines."""
    import subprocess
    import sys

    from tests.conftest import ROOT

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen()
    stop = threading.Event()

    def hang_up() -> None:
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                srv.accept()[0].close()
            except OSError:
                pass

    t = threading.Thread(target=hang_up, daemon=True)
    t.start()
    env = {k: v for k, v in os.environ.items() if k != "RUST_LOG"}
    try:
        proc = subprocess.run([sys.executable, "-m", "tamp.cli", "run", *RIVER, "--task-only", "--rerun",
                               f"connect=127.0.0.1:{srv.getsockname()[1]}"], cwd=ROOT, capture_output=True,
                              text=True, timeout=120, env=env)
    finally:
        stop.set()
        t.join()
        srv.close()
    assert proc.returncode == 0, proc.stderr
    assert "tamp: warning: the recording could not be sent" in proc.stderr, proc.stderr
    assert "\x1b[" not in proc.stderr and "re_grpc" not in proc.stderr and "re_sdk" not in proc.stderr, proc.stderr
    assert [ln for ln in proc.stderr.splitlines() if ln] == [ln for ln in proc.stderr.splitlines()
                                                            if ln.startswith("tamp: warning: the recording could "
                                                                             "not be sent")], proc.stderr
