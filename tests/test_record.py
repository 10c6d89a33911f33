"""Recordings read back: what a run, a failed run, a replay and a plot leave behind."""

from __future__ import annotations

import json
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS, ROOT

RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
FENCED = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "river-fenced.yaml")]
SHELF = [str(DOMAINS / "sorting.yaml"), str(PROBLEMS / "sorting-low-shelf.yaml")]
RERUN = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def chunks(path: Path) -> dict[str, list]:
    """The recording's chunks by entity path, with the SDK's own reader."""
    from rerun.chunk import RrdReader

    out: dict[str, list] = {}
    for c in RrdReader(path).stream():
        out.setdefault(c.entity_path, []).append(c)
    return out


def column(chs: list, name: str) -> list:
    """A column's values over the chunks that have it (static chunks may hold other components only)."""
    vals = []
    for c in chs:
        rb = c.to_record_batch()
        if name in rb.schema.names:
            vals += rb.column(rb.schema.names.index(name)).to_pylist()
    return vals


def events(path: Path) -> list[tuple[str, str]]:
    """(level, text) of the event log in the order logged (the DEBUG ones, sent as a column at the end, first)."""
    rows = []
    for c in chunks(path)["/log"]:
        rb = c.to_record_batch()
        names = rb.schema.names
        times = (rb.column(names.index("log_time")).cast("int64").to_pylist() if "log_time" in names
                 else [None] * rb.num_rows)
        for t, lv, text in zip(times, rb.column(names.index("TextLog:level")).to_pylist(),
                               rb.column(names.index("TextLog:text")).to_pylist()):
            rows.append((t is not None, t or 0, lv[0], text[0]))
    return [(lv, text) for _, _, lv, text in sorted(rows, key=lambda r: r[:2])]


def printed(path: Path) -> dict[str, set[str]]:
    """``rerun rrd print``: entity path -> the archetype:component columns of its chunks."""
    text = subprocess.run([RERUN, "rrd", "print", str(path)], capture_output=True, text=True, check=True).stdout
    out: dict[str, set[str]] = {}
    for m in re.finditer(r"- (/\S*) - data columns: \[([^\]]*)\]", text):
        out.setdefault(m.group(1), set()).update(m.group(2).split())
    return out


def verify(path: Path) -> None:
    r = subprocess.run([RERUN, "rrd", "verify", str(path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@pytest.fixture(scope="module")
def river(tmp_path_factory):
    """One recorded run of the default problem, with its saved solution (shared: it is the slow part)."""
    tmp = tmp_path_factory.mktemp("river")
    rrd, sol = tmp / "river.rrd", tmp / "river.json"
    code = main(["run", *RIVER, "--rerun", f"save={rrd}", "--out", str(sol)])
    assert code == 0
    return rrd, sol


# --- what a run records -----------------------------------------------------------


def test_a_run_records_both_levels_with_their_archetypes(river):
    rrd, _ = river
    verify(rrd)
    cols = printed(rrd)
    want = {
        "/task/graph": {"GraphNodes:node_ids", "GraphNodes:labels", "GraphNodes:colors", "GraphEdges:edges"},
        "/task/plan": {"TextDocument:text"}, "/task/state": {"TextDocument:text"}, "/log": {"TextLog:text",
                                                                                             "TextLog:level"},
        "/workspace/obstacles": {"LineStrips2D:strips"}, "/workspace/arm": {"LineStrips2D:strips"},
        "/workspace/held": {"LineStrips2D:strips"}, "/workspace/objects": {"LineStrips2D:labels"},
        "/cspace/occupancy": {"Image:buffer", "Image:format"},
        "/cspace/trees": {"LineStrips2D:strips", "LineStrips2D:class_ids"},
        "/cspace/paths": {"LineStrips2D:strips", "LineStrips2D:class_ids"}, "/cspace/ends": {"Points2D:positions"},
        "/cspace": {"AnnotationContext:context"}, "/cspace/current": {"Points2D:positions"},
        "/cspace/frame": {"LineStrips2D:labels"}, "/stats/nodes": {"Scalars:scalars"},
        "/stats/ms": {"Scalars:scalars"}, "/stats/checks": {"Scalars:scalars"}, "/stats/length": {"Scalars:scalars"},
    }
    for entity, components in want.items():
        assert entity in cols, entity
        assert components <= cols[entity], (entity, cols[entity])
    assert any("ViewBlueprint" in " ".join(v) for v in cols.values())  # a default blueprint is in the file


def test_one_workspace_frame_per_configuration_of_the_trajectory(river):
    rrd, sol = river
    data = json.loads(sol.read_text())
    configurations = sum(len(m["path"]) for m in data["motions"])
    ch = chunks(rrd)
    arm = ch["/workspace/arm"]
    assert sum(c.num_rows for c in arm) == configurations
    assert all({"frame", "step"} <= set(c.timeline_names) for c in arm)
    assert sum(c.num_rows for c in ch["/workspace/held"]) == configurations
    graph = ch["/task/graph"]
    ids = column(graph, "GraphNodes:node_ids")[-1]
    assert sum(i.startswith("s") for i in ids) == 10 and sum(i.startswith("a") for i in ids) == 20
    labels = column(graph, "GraphNodes:labels")[-1]
    assert labels[0].startswith("0 (initial): at(cabbage, left)") and sum("(goal)" in lb for lb in labels) == 1
    assert "carry(goat, left, right)" in labels
    # the planners' trees: one C-space per motion planned (12), each with tree segments
    trees = column(ch["/cspace/trees"], "LineStrips2D:strips")
    assert len(trees) == 12 and all(len(t) > 0 for t in trees)
    # one row per motion, at its place in the planning order (motion) and in the trajectory (frame)
    rows = [c for c in ch["/cspace/trees"] if not c.is_static]
    assert all({"motion", "attempt", "frame", "step"} <= set(c.timeline_names) for c in rows)
    starts = [0] + list(np.cumsum([len(m["path"]) for m in data["motions"]])[:-1])
    assert sorted(column(rows, "frame")) == starts
    paths = [ids for ids in column(ch["/cspace/paths"], "LineStrips2D:class_ids") if ids is not None]
    assert len(paths) == 12 and all({5, 6} <= set(ids) for ids in paths)  # before and after shortcutting
    assert len(column(ch["/stats/nodes"], "Scalars:scalars")) == 12


def test_logged_live_as_for_a_viewer_the_cspace_views_are_the_same(river, tmp_path, capsys, monkeypatch):
    from tamp.record import recorder

    monkeypatch.setattr(recorder, "LIVE", ("save",))
    rrd, _ = river
    live = tmp_path / "live.rrd"
    assert run(capsys, "run", *RIVER, "--rerun", f"save={live}")[0] == 0
    for entity in ("/cspace/trees", "/cspace/paths", "/cspace/ends", "/cspace/occupancy"):
        a, b = chunks(rrd)[entity], chunks(live)[entity]
        name = {"/cspace/ends": "Points2D:positions", "/cspace/occupancy": "Image:buffer"}.get(entity,
                                                                                          "LineStrips2D:strips")
        assert set(map(repr, column(a, name))) == set(map(repr, column(b, name))), entity  # live: twice each


def test_replay_of_a_saved_solution_gives_the_same_workspace_frames(river, tmp_path, capsys):
    rrd, sol = river
    again = tmp_path / "replay.rrd"
    code, out, err = run(capsys, "replay", *RIVER, sol, "--rerun", f"save={again}")
    assert code == 0, err
    assert "12 motions" in out and f"Recording: {again}" in err
    verify(again)
    for entity in ("/workspace/arm", "/workspace/held"):
        a, b = chunks(rrd)[entity], chunks(again)[entity]
        assert column(a, "frame") == column(b, "frame")
        assert column(a, "step") == column(b, "step")
        assert column(a, "LineStrips2D:strips") == column(b, "LineStrips2D:strips")
    assert "/cspace/occupancy" in chunks(again) and "/task/graph" in chunks(again)


def test_replay_refuses_a_solution_that_fails_the_check(river, tmp_path, capsys):
    _, sol = river
    data = json.loads(sol.read_text())
    data["motions"][3]["path"][1][0] += 0.5  # a jump: no longer continuous, or through an obstacle
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    code, out, err = run(capsys, "replay", *RIVER, bad, "--rerun", f"save={tmp_path / 'x.rrd'}")
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tamp: error:") and "refusing to replay" in lines[0]
    assert not (tmp_path / "x.rrd").exists()


# --- failures are recorded --------------------------------------------------------


def test_an_infeasible_run_records_the_failure_and_the_backtracking(tmp_path, capsys):
    rrd = tmp_path / "fenced.rrd"
    code, _, _ = run(capsys, "run", *FENCED, "--rerun", f"save={rrd}")
    assert code == 1
    verify(rrd)
    ev = events(rrd)
    assert any(lv == "WARN" and "motion" in t and "failed" in t and "fence" in t for lv, t in ev)
    assert any(lv == "ERROR" and t.startswith("step 1 carry(goat, left, right): transfer failed from state")
               for lv, t in ev)
    assert any(lv == "WARN" and t.startswith("backtracking: hiding 1 edge") for lv, t in ev)
    assert ev[-1][0] == "ERROR" and ev[-1][1].startswith("infeasible: no task plan could be refined")
    colors = column(chunks(rrd)["/task/graph"], "GraphNodes:colors")  # a row per change (chunks in any order)
    assert any(c >> 8 == 0xDC2828 for row in colors for c in row)  # the hidden edge, in red
    assert "/workspace/arm" not in chunks(rrd)  # no trajectory: the workspace shows the scene as it started


def test_backtracking_to_a_second_task_plan_is_recorded_per_attempt(tmp_path, capsys):
    rrd = tmp_path / "shelf.rrd"
    code, _, _ = run(capsys, "run", *SHELF, "--rerun", f"save={rrd}")
    assert code == 0
    ch = chunks(rrd)
    assert column(ch["/task/plan"], "attempt") == [1, 2]
    text = [t for _, t in events(rrd)]
    assert any(t.startswith("backtracking: hiding 3 edges (put(crate, table, shelf)) from every state") for t in text)
    assert text[-1].startswith("solved: task plan 2 (cost 3)")


def at_motion(monkeypatch, n: int, act) -> None:
    """Call ``act`` as the n-th motion query starts (a Ctrl-C at a known point of a run, without timing)."""
    from tamp.motion.planners.base import Planner

    real, calls = Planner.plan, []

    def plan(self, *a, **k):
        calls.append(1)
        if len(calls) == n:
            act()
        return real(self, *a, **k)

    monkeypatch.setattr(Planner, "plan", plan)


def interrupt() -> None:
    raise KeyboardInterrupt


def test_an_interrupted_run_still_leaves_a_complete_recording(tmp_path, capsys, monkeypatch):
    at_motion(monkeypatch, 3, interrupt)
    rrd = tmp_path / "stopped.rrd"
    code, _, err = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}")
    assert code == 130
    assert f"Recording: {rrd}" in err  # the user is told which file holds what was tried
    verify(rrd)
    assert events(rrd)[-1] == ("WARN", "interrupted (Ctrl-C)")


def test_a_ctrl_c_while_the_recorder_opens_leaves_no_empty_file(tmp_path, capsys, monkeypatch):
    from tamp.record import recorder

    def interrupted(self, *a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(recorder.RerunRecorder, "__init__", interrupted)
    rrd = tmp_path / "early.rrd"
    code, _, err = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}")
    assert code == 130 and "tamp: interrupted" in err
    assert not rrd.exists()  # the writability check made it; nothing was sent, so it is gone again


# --- where recordings go, and when there is none ------------------------------------


def test_by_default_a_run_writes_logs_problem_timestamp_rrd(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("TAMP_RERUN", raising=False)
    code, _, err = run(capsys, "run", *RIVER, "--task-only")
    assert code == 0
    files = list((tmp_path / "logs").glob("default-*.rrd"))
    assert len(files) == 1 and re.fullmatch(r"default-\d{8}-\d{6}\.rrd", files[0].name)
    assert err.strip() == f"Recording: logs/{files[0].name} (open it with: rerun logs/{files[0].name})"
    ch = chunks(files[0])  # the task-only path records the graph and the plan too
    assert {"/task/graph", "/task/plan", "/task/state", "/log"} <= set(ch) and "/workspace/arm" not in ch


def test_rerun_off_writes_nothing_and_neither_off_nor_validate_imports_rerun(tmp_path):
    code = ("import sys; from tamp.cli import main; "
            f"a = main(['run', {RIVER[0]!r}, {RIVER[1]!r}, '--rerun', 'off']); "
            f"b = main(['validate', {RIVER[0]!r}, {RIVER[1]!r}]); "
            "print(a, b, 'rerun' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True,
                       env={"PYTHONPATH": str(ROOT), "PATH": "", "TAMP_RERUN": ""})
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "0 0 False"
    assert list(tmp_path.iterdir()) == [] and "Recording" not in r.stderr


@pytest.mark.parametrize("mode,message", [
    ("save={dir}/no/such/dir/x.rrd", "cannot write the recording: No such file or directory"),
    ("save={dir}/x.txt", "a rerun recording must end in .rrd"),
])
def test_an_unwritable_recording_is_one_error_line_and_exit_2(tmp_path, capsys, mode, message):
    code, out, err = run(capsys, "run", *RIVER, "--rerun", mode.format(dir=tmp_path))
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("tamp: error:") and message in err


def test_a_picture_that_cannot_be_written_is_refused_before_planning(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    for argv in (["run", *RIVER, "--rerun", "off", "--plot", tmp_path / "no" / "x.png"],
                 ["plot", *RIVER, "-o", tmp_path / "no" / "x.png"], ["plot", *RIVER, "-o", tmp_path / "x.jpg"]):
        code, out, err = run(capsys, *argv)
        assert code == 2 and out == "" and err.count("\n") == 1 and err.startswith("tamp: error:"), err
    code, out, err = run(capsys, "run", *RIVER, "--task-only", "--rerun", "off", "--plot", tmp_path / "t.png")
    assert code == 0 and "--plot is ignored: --task-only plans no motion" in err and not (tmp_path / "t.png").exists()


def test_a_bad_rerun_mode_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", *RIVER, "--rerun", "saev=x.rrd"])
    assert e.value.code == 2
    assert "expected spawn, connect[=ADDR], save=PATH or off" in capsys.readouterr().err


def test_a_large_graph_records_the_plans_neighbourhood_only(tmp_path, capsys, monkeypatch):
    from tamp.record import recorder

    monkeypatch.setattr(recorder, "MAX_GRAPH_STATES", 30)
    rrd = tmp_path / "hanoi.rrd"
    code, _, _ = run(capsys, "run", DOMAINS / "hanoi.yaml", PROBLEMS / "hanoi-4.yaml", "--rerun", f"save={rrd}")
    assert code == 0
    ids = max(column(chunks(rrd)["/task/graph"], "GraphNodes:node_ids"), key=len)  # the neighbourhood only grows
    states = [i for i in ids if i.startswith("s")]
    assert 16 <= len(states) <= 30  # the 16 states of the plan, then neighbours up to the threshold
    assert any(lv == "WARN" and "only the neighbourhood of each task plan is recorded" in t for lv, t in events(rrd))


# --- the pieces -------------------------------------------------------------------


@pytest.mark.parametrize("problem", ["default.yaml", "river-3link.yaml"])
def test_the_cspace_image_agrees_with_the_collider(problem):
    from tamp.lang.load import load
    from tamp.record.cspace import CSpaceGrid
    from tamp.refine.geo import Geometry, GeoState
    from tamp.refine.scene import load_with_scene

    d, p = load(DOMAINS / "river.yaml", PROBLEMS / problem)
    scene = load_with_scene(d, p)
    g, geo = Geometry(scene), GeoState.initial(scene)
    grid = CSpaceGrid(scene.arm, 32)
    for state, allow in ((geo, frozenset({"goat"})), (geo.picked("goat", geo.q, (0.0, 0.05, 0.4)), frozenset())):
        world = g.world(state, allow=allow)
        fixed = ([(f"obstacle {n!r}", b) for n, b in world.obstacles.items()]
                 + [(f"object {n!r}", b) for n, b in world.resting.items()])
        occ = grid.occupancy(state.q, fixed, world.held, frozenset(f"object {n!r}" for n in world.allowed))
        qs = np.concatenate((grid._q01, np.tile(np.asarray(state.q[2:]), (len(grid._q01), 1))), axis=1)
        truth = np.array([not world.is_valid(q) for q in qs]).reshape(occ.shape)
        assert (occ == truth).all() and 0.05 < occ.mean() < 0.95
    assert grid.reused > 0  # the second image reuses the links' grids against the obstacles


@pytest.mark.parametrize("name", ["rrt", "goal-bias-rrt", "rrt-connect", "rrt-star"])
def test_every_planner_exposes_its_trees_and_raw_path(name):
    from tamp.motion import Box, Budget, World, make_planner, motion_query
    from tamp.motion.arm import ArmSpec

    arm = ArmSpec(lengths=(1.0, 1.0), widths=(0.1, 0.1))
    world = World(arm, {"top": Box(center=(0, 1.7), size=(1.2, 1.2))})
    query = motion_query(world, np.array([0.0, 0.3]), (-1.2, 0.9))
    res = make_planner(name).plan(query, Budget(max_iterations=3000), np.random.default_rng(1))
    assert res
    assert len(res.trees) == (2 if name == "rrt-connect" else 1)
    assert all(t.ndim == 3 and t.shape[1:] == (2, 2) for t in res.trees)
    roots = len(res.trees) + (len(query.goals) - 1) * (name == "rrt-connect")  # the goal tree has a root per goal
    assert sum(len(t) for t in res.trees) == res.nodes - roots
    assert res.raw_path is not None and np.allclose(res.raw_path[0], query.start)


# --- pictures ---------------------------------------------------------------------


def png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_plot_writes_a_png_of_the_expected_size(river, tmp_path, capsys):
    pytest.importorskip("matplotlib")
    from tamp.plot import figure_size

    _, sol = river
    png = tmp_path / "river.png"
    code, out, _ = run(capsys, "plot", *RIVER, sol, "-o", png)
    assert code == 0 and out.startswith(f"wrote {png}")
    assert png_size(png) == figure_size(7) == (1280, 640)
    fresh = tmp_path / "fresh.png"  # without a solution: solved first, with the planner's tree
    code, _, _ = run(capsys, "plot", *SHELF, "-o", fresh)
    assert code == 0 and png_size(fresh) == figure_size(2)


def test_plot_without_matplotlib_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    for argv in (["plot", *RIVER, "-o", tmp_path / "x.png"], ["run", *RIVER, "--plot", tmp_path / "x.png"]):
        code, out, err = run(capsys, *argv)
        assert code == 2 and out == ""
        assert err.count("\n") == 1 and err.startswith("tamp: error:") and "pip install 'tamp[plot]'" in err
    assert list(tmp_path.iterdir()) == []


# --- the child process that writes a file ----------------------------------------------


def _script(body: str, rrd: Path) -> str:
    """A tamp run whose Planner.plan does ``body`` at its third call (the 3rd motion query)."""
    return ("import os, signal, sys\n"
            "from tamp.motion.planners.base import Planner\n"
            "real, n = Planner.plan, [0]\n"
            "def plan(self, *a, **k):\n"
            "    n[0] += 1\n"
            "    if n[0] == 3:\n"
            f"        {body}\n"
            "    return real(self, *a, **k)\n"
            "Planner.plan = plan\n"
            "from tamp.cli import main\n"
            f"sys.exit(main(['run', {RIVER[0]!r}, {RIVER[1]!r}, '--rerun', 'save={rrd}']))\n")


def test_a_real_ctrl_c_to_the_process_group_still_leaves_a_complete_recording(tmp_path):
    rrd = tmp_path / "sigint.rrd"
    # as a terminal's Ctrl-C: SIGINT to the whole foreground group (a session of its own here)
    r = subprocess.run([sys.executable, "-c", _script("os.killpg(0, signal.SIGINT)", rrd)], cwd=ROOT,
                       capture_output=True, text=True, start_new_session=True, timeout=120)
    assert r.returncode == 130, r.stderr
    assert "tamp: interrupted" in r.stderr and "Traceback" not in r.stderr
    verify(rrd)  # complete when the command has returned
    assert events(rrd)[-1] == ("WARN", "interrupted (Ctrl-C)")


def test_a_parent_that_dies_abruptly_leaves_the_child_to_finish_the_file(tmp_path):
    import time

    rrd = tmp_path / "crash.rrd"
    r = subprocess.run([sys.executable, "-c", _script("os._exit(9)", rrd)], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 9
    deadline = time.monotonic() + 30  # the child finishes on its own: wait for it, not for a fixed time
    while True:
        ok = subprocess.run([RERUN, "rrd", "verify", str(rrd)], capture_output=True).returncode == 0
        try:
            if ok and any(t.startswith("task plan 1 found") for _, t in events(rrd)):
                break
        except (RuntimeError, KeyError):  # read while the child was still writing it (no /log chunk yet)
            pass
        assert time.monotonic() < deadline, "the recording of a crashed run was never finished"
        time.sleep(0.1)
    assert events(rrd)[0][1].startswith("state graph built: 10 safe states")


def test_a_writer_that_fails_is_a_reason_not_an_exception(tmp_path):
    from tamp.record.calls import R
    from tamp.record.writer import ChildSink

    sink = ChildSink(tmp_path / "bad.rrd", "frame")
    sink.op("log", "/log", (R.TextLog("before", level="INFO"),), False)
    sink.op("log", "/log", (R.NoSuchArchetype(1),), False)
    why = sink.close()
    assert why is not None and "NoSuchArchetype" in why
    verify(tmp_path / "bad.rrd")  # what came before the bad call is there, and the file is whole
    assert events(tmp_path / "bad.rrd") == [("INFO", "before")]


def test_a_writer_started_for_nothing_is_stopped_at_once(tmp_path):
    from tamp.record.writer import RecordingWriter

    w = RecordingWriter()
    w.close()
    assert w._proc.returncode is not None and w._proc.returncode < 0  # killed, not left importing rerun


def test_a_run_with_bad_input_writes_no_recording(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("TAMP_RERUN", raising=False)
    bad = tmp_path / "bad.yaml"
    bad.write_text("problem: [\n")
    code, _, err = run(capsys, "run", RIVER[0], bad)
    assert code == 2 and err.startswith("tamp: error:")
    assert not (tmp_path / "logs").exists()


def test_without_a_child_process_the_file_is_written_from_this_one(tmp_path, capsys, monkeypatch):
    import subprocess as sp

    def refuse(*a, **k):
        raise OSError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(sp, "Popen", refuse)
    rrd = tmp_path / "inproc.rrd"
    code, _, _ = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}")
    monkeypatch.undo()  # the checks below start processes of their own
    assert code == 0
    verify(rrd)
    assert events(rrd)[-1][1].startswith("solved: task plan 1 (cost 7)")
    assert len(column(chunks(rrd)["/cspace/trees"], "LineStrips2D:strips")) == 12  # the same views


def test_a_ctrl_c_while_waiting_for_the_file_still_names_it(tmp_path, capsys, monkeypatch):
    from tamp.record import recorder

    real = recorder.RerunRecorder.close

    def close(self):
        real(self)  # the child has the whole file; the Ctrl-C lands while tamp waits for its answer
        raise KeyboardInterrupt

    monkeypatch.setattr(recorder.RerunRecorder, "close", close)
    rrd = tmp_path / "late.rrd"
    code, _, err = run(capsys, "run", *RIVER, "--rerun", f"save={rrd}")
    assert code == 130 and f"Recording: {rrd}" in err and "tamp: interrupted" in err
    verify(rrd)
