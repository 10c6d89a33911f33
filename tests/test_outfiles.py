"""Output paths and writes where the review found them wrong: names the OS refuses, default recordings
colliding, failed writes truncating the old file, two outputs naming one file through a symlink."""

from __future__ import annotations

import errno
import io
import os
from pathlib import Path

import pytest

from tamp import outfiles
from tamp.record import default_path, release
from tests.conftest import DOMAINS, PROBLEMS
from tests.test_record import RIVER, run

HANOI = [str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-3.yaml")]


def _bad_path(tmp_path: Path, kind: str, suffix: str) -> str:
    """A path the OS cannot use: a name over 255 bytes, or a symlink pointing at itself."""
    if kind == "long":
        return str(tmp_path / ("q" * 300 + suffix))
    loop = tmp_path / f"loop{suffix}"
    loop.symlink_to(loop)
    return str(loop)


COMMANDS = {
    "run --out": lambda p: ["run", *RIVER, "--rerun", "off", "--out", p(".json")],
    "run --plot": lambda p: ["run", *RIVER, "--rerun", "off", "--plot", p(".png")],
    "run --rerun save=": lambda p: ["run", *RIVER, "--rerun", f"save={p('.rrd')}"],
    "plot -o": lambda p: ["plot", *RIVER, "-o", p(".png")],
    "graph -o": lambda p: ["graph", *HANOI, "--format", "dot", "-o", p(".dot")],
    "bench --json": lambda p: ["bench", *RIVER, "--runs", "1", "--json", p(".json")],
    "replay --rerun save=": lambda p: ["replay", *RIVER, "sol.json", "--rerun", f"save={p('.rrd')}"],
    "convert -o": lambda p: ["convert", *HANOI, "-o", p("")],
}


@pytest.mark.parametrize("kind, words", [("long", "file name too long"),
                                         ("loop", "too many levels of symbolic links")])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_an_unusable_output_path_is_one_error_line_not_a_traceback(tmp_path, capsys, monkeypatch, command, kind,
                                                                    words):
    monkeypatch.chdir(tmp_path)
    argv = COMMANDS[command](lambda suffix: _bad_path(tmp_path, kind, suffix))
    code, out, err = run(capsys, *argv)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("tamp: error: ") and words in err


def test_a_long_problem_name_still_gives_a_default_recording_name(tmp_path):
    path = default_path("p" * 245, tmp_path, reserve=True)
    assert path.exists() and len(path.name) < 255 and path.name.startswith("ppp")


@pytest.mark.parametrize("times", [2, 5])
def test_default_names_reserved_in_the_same_second_never_collide(tmp_path, times):
    paths = [default_path("default", tmp_path, reserve=True) for _ in range(times)]
    assert len(set(paths)) == times and all(p.exists() and p.stat().st_size == 0 for p in paths)
    release(paths[0])  # an empty placeholder (no recording came) is removed; a written one is kept
    paths[1].write_bytes(b"rrd")
    release(paths[1])
    assert not paths[0].exists() and paths[1].read_bytes() == b"rrd"


def test_concurrent_default_recordings_get_distinct_files(tmp_path):
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "TAMP_RERUN"}  # the default recording, under logs/
    procs = [subprocess.Popen([sys.executable, "-m", "tamp.cli", "run", *HANOI], cwd=tmp_path, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True) for _ in range(3)]
    errs = [p.communicate()[1] for p in procs]
    said = [line.split()[1] for e in errs for line in e.splitlines() if line.startswith("Recording: ")]
    assert len(said) == 3 and len(set(said)) == 3, errs
    assert sorted(p.name for p in (tmp_path / "logs").iterdir()) == sorted(Path(s).name for s in said)


class _FullDisk(io.BytesIO):
    """A file whose write stores half of the data, then fails as a full disk does."""

    def __init__(self, path, mode="wb") -> None:
        super().__init__()
        self.file = open(path, mode)

    def write(self, data) -> int:
        self.file.write(data[: len(data) // 2])
        self.file.flush()
        raise OSError(errno.ENOSPC, "No space left on device")

    def close(self) -> None:
        self.file.close()
        super().close()


@pytest.mark.parametrize("existed", [True, False])
@pytest.mark.parametrize("command", ["run --out", "graph -o", "convert -o"])
def test_a_failed_write_keeps_the_old_file_and_leaves_no_partial_one(tmp_path, capsys, monkeypatch, command,
                                                                      existed):
    monkeypatch.setattr(outfiles, "open", _FullDisk, raising=False)
    target = {"run --out": tmp_path / "sol.json", "graph -o": tmp_path / "g.dot",
              "convert -o": tmp_path / "out" / "hanoi.yaml"}[command]
    target.parent.mkdir(exist_ok=True)
    if existed:
        target.write_text("the old file\n")
    argv = {"run --out": ["run", *RIVER, "--rerun", "off", "--out", target],
            "graph -o": ["graph", *HANOI, "--format", "dot", "-o", target],
            "convert -o": ["convert", *HANOI, "-o", target.parent, "--to", "yaml", "--force"]}[command]
    code, out, err = run(capsys, *argv)
    assert code == 2 and "No space left on device" in err, err
    if existed:
        assert target.read_text() == "the old file\n"
    else:
        assert not target.exists()
    assert [p.name for p in target.parent.iterdir() if ".tmp" in p.name] == []


@pytest.mark.parametrize("link, flags", [
    ("rrd->png", lambda d: ["--plot", d / "pl.png", "--rerun", f"save={d / 'pl.rrd'}"]),
    ("json->png", lambda d: ["--plot", d / "pl.png", "--out", d / "pl.json", "--rerun", "off"]),
    ("rrd->json", lambda d: ["--out", d / "pl.json", "--rerun", f"save={d / 'pl.rrd'}"]),
])
def test_two_outputs_naming_one_file_through_a_symlink_are_refused(tmp_path, capsys, link, flags):
    src, dst = link.split("->")
    (tmp_path / f"pl.{src}").symlink_to(tmp_path / f"pl.{dst}")
    code, out, err = run(capsys, "run", *RIVER, *flags(tmp_path))
    assert code == 2 and out == "" and "name the same file" in err, err
    assert not (tmp_path / f"pl.{dst}").exists()


def test_an_output_that_is_an_input_through_a_symlink_is_refused(tmp_path, capsys):
    (tmp_path / "x.rrd").symlink_to(Path(RIVER[1]).resolve())
    code, out, err = run(capsys, "run", *RIVER, "--rerun", f"save={tmp_path / 'x.rrd'}")
    assert code == 2 and "refusing to overwrite an input file" in err


@pytest.mark.parametrize("to, names", [("yaml", ["hanoi.yaml", "hanoi-3.yaml"]),
                                       ("pddl", ["hanoi-3-domain.pddl", "hanoi-3.pddl"])])
def test_convert_refuses_to_overwrite_files_in_dir_without_force(tmp_path, capsys, to, names):
    (tmp_path / names[1]).write_text("hand-edited\n")
    code, out, err = run(capsys, "convert", *HANOI, "--to", to, "-o", tmp_path)
    assert code == 2 and names[1] in err and "--force" in err and err.count("\n") == 1, err
    assert (tmp_path / names[1]).read_text() == "hand-edited\n" and not (tmp_path / names[0]).exists()
    code, out, err = run(capsys, "convert", *HANOI, "--to", to, "-o", tmp_path, "--force")
    assert code == 0 and (tmp_path / names[1]).read_text() != "hand-edited\n"


@pytest.mark.parametrize("avail, said", [(0, "no space left on the device"),
                                         (10**6, "File-writer thread shut down prematurely")])
def test_a_full_disk_is_named_when_rerun_hides_the_errno(tmp_path, monkeypatch, avail, said):
    from tamp.record import rerun_sink

    sink = rerun_sink.FileSink(tmp_path / "x.rrd", "frame")
    real_statvfs = os.statvfs

    class Full:
        def __init__(self, st) -> None:
            self.f_frsize, self.f_files, self.f_favail, self.f_bavail = st.f_frsize, st.f_files, st.f_favail, avail

    monkeypatch.setattr(rerun_sink.os, "statvfs", lambda p: Full(real_statvfs(p)))
    real_close = rerun_sink._close
    monkeypatch.setattr(rerun_sink, "_close", lambda rec: real_close(rec) or
                        "File-writer thread shut down prematurely")
    assert sink.close() == said
    assert not (tmp_path / "x.rrd").exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("when, code_said", [("while the recording is finished", (0, False)),
                                             ("swallowed during the work", (130, True))])
def test_a_ctrl_c_after_the_work_is_not_an_interruption(tmp_path, capsys, monkeypatch, when, code_said):
    import signal
    import time

    from tamp import cli

    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        pytest.skip("SIGINT is not Python's here")
    if when == "while the recording is finished":
        say = cli._say_where

        def late(recorder) -> None:  # the output printed, the recording being closed: a Ctrl-C lands
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
            say(recorder)

        monkeypatch.setattr(cli, "_say_where", late)
        argv = ["run", *HANOI, "--rerun", f"save={tmp_path / 'x.rrd'}"]
    else:
        real = cli.COMMANDS["validate"]

        def swallowing(args) -> int:  # a library turning the KeyboardInterrupt into nothing
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.05)
            except KeyboardInterrupt:
                pass
            return real(args)

        monkeypatch.setitem(cli.COMMANDS, "validate", swallowing)
        argv = ["validate", *HANOI]
    code, out, err = run(capsys, *argv)
    assert (code, "tamp: interrupted" in err) == code_said, err


@pytest.mark.parametrize("env, up", [({"DISPLAY": ":4242"}, False), ({"DISPLAY": "127.0.0.1:4242.0"}, False),
                                     ({"WAYLAND_DISPLAY": "wayland-tamp-test"}, False),
                                     ({"DISPLAY": ":4243"}, True)])
def test_spawn_without_a_display_server_is_refused_at_once(tmp_path, capsys, monkeypatch, env, up):
    import socket
    import sys

    if not sys.platform.startswith("linux"):
        pytest.skip("the display probe is Linux's")
    from tamp.errors import TampError
    from tamp.record import check_viewer_binary

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    monkeypatch.setattr("shutil.which", lambda name, *a, **k: "/usr/bin/rerun")
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind("\0/tmp/.X11-unix/X4243")  # an abstract X socket, as X servers on Linux also listen on
    server.listen(1)
    try:
        if up:
            check_viewer_binary()
        else:
            with pytest.raises(TampError) as e:
                check_viewer_binary()
            assert "no display server answers" in e.value.message and "--rerun save=" in e.value.hint
    finally:
        server.close()


@pytest.mark.parametrize("search", ["dijkstra", "astar"])
def test_the_refinements_clock_starts_after_the_searchs_imports(monkeypatch, search):
    import time

    from tamp.lang.load import load
    from tamp.refine.loop import Refiner
    from tamp.refine.scene import load_with_scene
    from tamp.task.solve import TaskPlanner

    d, p = load(DOMAINS / "river.yaml", PROBLEMS / "default.yaml")
    scene = load_with_scene(d, p)
    slow = 1.5  # an import far slower than the whole river refinement

    def prepare(self) -> None:
        time.sleep(slow)

    monkeypatch.setattr(TaskPlanner, "prepare", prepare)
    ref = Refiner(TaskPlanner(d, p, search), scene).run()
    assert ref and sum(a.seconds for a in ref.attempts) <= ref.seconds < slow


@pytest.mark.parametrize("link, words", [("gone", "a symbolic link to gone, which does not exist"),
                                         ("logs", "a symbolic link loop")])
def test_a_logs_that_is_a_broken_symlink_says_what_it_is(tmp_path, capsys, monkeypatch, link, words):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("TAMP_RERUN", raising=False)
    (tmp_path / "logs").symlink_to(link)
    code, out, err = run(capsys, "run", *HANOI)
    assert code == 0 and "no recording: logs: is " + words in err and "File exists" not in err, err


@pytest.mark.parametrize("argv, said, unsaid", [
    (["run", *HANOI, "--max-states", "1"], "more than 1 state (", "1 states"),
    (["run", *HANOI, "--max-bindings", "1"], "more than 1 parameter binding", "1 parameter bindings"),
    (["run", *HANOI, "--rerun", "connect=127.0.0.1:abc"], "whole number from 1 to 65535", "cast"),
    (["run", *HANOI, "--rerun", "connect=127.0.0.1:1"], "rerun --port 1", "127.0.0.1:9876)"),
    (["run", *HANOI, "--rerun", "save=sub/x.rrd/"], "a trailing '/' names a directory", "Recording:"),
    (["run", *HANOI, "--rerun", "save= "], "save needs a file, e.g. save=run.rrd", ": a rerun recording"),
    (["run", *HANOI, "--rerun", "save=-.rrd"], "open it with: rerun ./-.rrd", "rerun -.rrd"),
])
def test_small_messages_say_the_right_thing(tmp_path, capsys, monkeypatch, argv, said, unsaid):
    monkeypatch.chdir(tmp_path)
    try:
        code, out, err = run(capsys, *argv)
    except SystemExit as e:  # argparse's usage error: exit 2
        code, (out, err) = e.code, capsys.readouterr()
    assert code in (0, 2) and said in err and unsaid not in err, err


@pytest.mark.parametrize("status, text, shown", [("interrupted", "interrupted (Ctrl-C)", "interrupted (Ctrl-C)"),
                                                 ("error", "x.yaml:1:1: bad", "error: x.yaml:1:1: bad")])
def test_a_status_is_not_said_twice_in_the_log(status, text, shown):
    from tamp.record.recorder import _status_text

    assert _status_text(status, text) == shown


RIVER_PROBLEM = (PROBLEMS / "default.yaml").read_text()


@pytest.mark.parametrize("base", ["[0.5]", "0.5", "{x: 1}", "[0, 0, 0, 0]"])
def test_a_bad_base_is_reported_without_bogus_reach_errors(tmp_path, capsys, base):
    # the slot is in reach of the base meant (x = 5), not of the (0, 0) a bad base would fall back to
    text = RIVER_PROBLEM.replace("base: [0, 0, 0]", f"base: {base}", 1).replace("[[1.9, 0.0],", "[[6.9, 0.0],")
    assert text != RIVER_PROBLEM
    (tmp_path / "p.yaml").write_text(text)
    code, out, err = run(capsys, "validate", RIVER[0], tmp_path / "p.yaml")
    assert code == 2 and "the arm's base must be" in err and "reach" not in err, err


@pytest.mark.parametrize("slots, hint", [("[2.2]", "slots: [[x, y]]"), ("[2.2, 0.5]", "slots: [[2.2, 0.5]]")])
def test_a_flat_slot_list_gets_a_hint_that_is_valid(tmp_path, capsys, slots, hint):
    import re

    text = re.sub(r"slots: \[\[[^\n]*\]\]", f"slots: {slots}", RIVER_PROBLEM, count=1)
    assert text != RIVER_PROBLEM
    (tmp_path / "p.yaml").write_text(text)
    code, out, err = run(capsys, "validate", RIVER[0], tmp_path / "p.yaml")
    assert code == 2 and f"write '{hint}'" in err, err


@pytest.mark.parametrize("order", [(1, 2), (2, 1)])
def test_errors_of_a_file_are_listed_in_line_order(capsys, order):
    from tamp import cli
    from tamp.errors import Location, TampError

    errs = {n: TampError(f"e{n}", "h", Location("f.yaml", 10 * n, 3)) for n in (1, 2)}
    cli._report_errors([errs[n] for n in order], None)
    err = capsys.readouterr().err
    assert err.index("f.yaml:10:") < err.index("f.yaml:20:")


@pytest.mark.parametrize("k, word", [(1, "1st"), (2, "2nd"), (3, "3rd"), (4, "4th"), (11, "11th"), (22, "22nd")])
def test_free_slot_choices_are_ordinals_not_slot_numbers(k, word):
    from tamp.refine.skills import _ordinal

    assert _ordinal(k) == word


@pytest.mark.parametrize("hide_all, said", [(True, "search: no plan;"), (False, "search: 7 steps;")])
def test_an_unsolvable_search_is_logged_as_no_plan(caplog, hide_all, said):
    import logging

    from tamp.lang.load import load
    from tamp.task.solve import TaskPlanner

    tp = TaskPlanner(*load(*HANOI))
    tp.plan()
    edges = frozenset((u, v, k) for u, v, k in tp.graph.graph.edges(keys=True)) if hide_all else frozenset()
    caplog.set_level(logging.DEBUG, logger="tamp")
    tp.plan(edges)
    assert said in caplog.text and "0 steps" not in caplog.text, caplog.text


@pytest.mark.parametrize("argv", [["run", *HANOI], ["run", *RIVER, "--task-only"]])
def test_out_without_motions_writes_nothing_and_says_where_the_task_solution_is(tmp_path, capsys, argv):
    code, out, err = run(capsys, *argv, "--out", tmp_path / "s.json")
    assert code == 0 and "--out is ignored" in err and "--json" in err and not (tmp_path / "s.json").exists()


@pytest.mark.parametrize("sig, code, said, sigint_ignored", [
    ("SIGTERM", 143, "tamp: terminated (SIGTERM)", False),
    ("SIGTERM", 143, "tamp: terminated (SIGTERM)", True),  # 'tamp run ... &' in a script, nohup: a kill stops it
    ("SIGINT", 130, "tamp: interrupted", False)])
def test_a_killed_run_ends_its_recording_with_a_status(tmp_path, sig, code, said, sigint_ignored):
    import signal
    import subprocess
    import sys
    import time

    from tests.test_record import events

    rrd = tmp_path / "x.rrd"
    ignore = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if sigint_ignored else (
        lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    p = subprocess.Popen([sys.executable, "-m", "tamp.cli", "-v", "run", *RIVER, "--planner", "rrt-star", "--rerun",
                          f"save={rrd}"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                         env={**os.environ, "TAMP_RERUN": ""}, preexec_fn=ignore)
    first = ""
    deadline = time.monotonic() + 60
    while "step 1 " not in first and time.monotonic() < deadline:  # the first motion is planned: 11 more to go
        first = p.stderr.readline()
    p.send_signal(getattr(signal, sig))  # mid-planning (the river's rrt-star run plans ~1 s; this was a 2 s
    err = first + p.communicate(timeout=60)[1]  # sleep, after which the run had finished: the test skipped)
    assert p.returncode == code and err.count(said) == 1, err  # said once (a SIGTERM's line was said twice)
    level, text = events(rrd)[-1]
    assert level == "WARN" and text.startswith("interrupted") and (sig == "SIGINT") != ("SIGTERM" in text), text


@pytest.mark.parametrize("flag, name", [("--json", "b.json"), ("--csv", "b.csv")])
def test_bench_names_the_file_it_could_not_write(tmp_path, capsys, monkeypatch, flag, name):
    monkeypatch.setattr(outfiles, "open", _FullDisk, raising=False)
    (tmp_path / name).write_text("old\n")
    code, out, err = run(capsys, "bench", *RIVER, "--runs", "1", "--motion-only", "--jobs", "1", flag,
                         tmp_path / name)
    assert code == 2 and f"{flag} {tmp_path / name}: cannot write: No space left on device" in err, err
    assert (tmp_path / name).read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == [name]
