"""tamp bench: same seeds, same records wherever they run; the files; Ctrl-C; bad input; the statistics."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from tamp.bench.model import MOTION, OMPL_PLANNERS, TIMING_FIELDS, BenchSpec, Job, ProblemFiles, RunRecord
from tamp.bench.runs import prepare
from tamp.bench.stats import p90, summarize
from tamp.cli import main
from tamp.motion import World
from tests.conftest import DOMAINS, PROBLEMS, ROOT

RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
SMALL = ["--runs", "3", "--planners", "rrt-connect,goal-bias-rrt"]
TABLE_FIELDS = {"seconds", "solved", "nodes", "checks", "length", "task_plans"}


def bench(capsys, *argv) -> tuple[int, str, str]:
    code = main(["bench", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def records(path) -> list[dict]:
    return json.loads(path.read_text())["records"]


def without_timings(recs: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMING_FIELDS} for r in recs]


# --- same seeds, same records -------------------------------------------------------------


def test_two_worker_processes_give_the_records_of_one(capsys, tmp_path):
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    assert bench(capsys, *RIVER, *SMALL, "--jobs", "1", "--json", str(one))[0] == 0
    code, out, _ = bench(capsys, *RIVER, *SMALL, "--jobs", "2", "--json", str(two))
    assert code == 0
    a, b = records(one), records(two)
    assert len(a) == 6 and [(r["planner"], r["seed"]) for r in a] == [(r["planner"], r["seed"]) for r in b]
    assert without_timings(a) == without_timings(b)
    assert all(r["solved"] and r["task_plans"] == 1 and r["motions"] == 12 for r in a)
    assert len({r["nodes"] for r in a}) > 1  # the seeds matter
    assert "2 worker processes" in out and "rrt-connect" in out


def test_dask_local_cluster_gives_the_records_of_one_process(capsys, tmp_path):
    from distributed import LocalCluster

    # tamp's runs only: OMPL's Python bindings sometimes hand its checker an unreadable state in a fresh
    # worker process (inside simplifySolution); the OMPL comparison is tested in one process below
    argv = [*RIVER, "--runs", "3", "--planners", "rrt,rrt-connect", "--motion-only"]
    serial, remote = tmp_path / "serial.json", tmp_path / "dask.json"
    assert bench(capsys, *argv, "--jobs", "1", "--json", str(serial))[0] == 0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        code, out, _ = bench(capsys, *argv, "--cluster", cluster.scheduler_address, "--json", str(remote))
    assert code == 0
    a, b = records(serial), records(remote)
    assert len(a) == 3 * 2
    assert without_timings(a) == without_timings(b)
    assert {r["library"] for r in a} == {"tamp"} and all(r["solved"] for r in a)
    assert "Dask scheduler" in out


def test_an_unreachable_scheduler_is_an_error():
    from tamp.bench.engine import cluster
    from tamp.errors import TampError

    spec = BenchSpec(ProblemFiles.read(*RIVER), MOTION)
    with pytest.raises(TampError, match="cannot reach a Dask scheduler at tcp://127.0.0.1:1"):
        list(cluster(spec, [Job("tamp", "rrt", 0)], 1.0, "tcp://127.0.0.1:1", timeout=1.0))


def test_ompl_runs_do_not_depend_on_what_ran_before_in_the_process():
    from tamp.bench.runs import run_job

    spec = BenchSpec(ProblemFiles.read(*RIVER), MOTION)
    first = [run_job(spec, Job("ompl", "RRT", s)) for s in (0, 1, 0)]
    assert first[0].key() == first[2].key() != first[1].key()


# --- the files ----------------------------------------------------------------------------------


def test_json_has_a_record_per_run_with_the_tables_fields_the_version_and_the_machine(capsys, tmp_path):
    out = tmp_path / "b.json"
    code, text, _ = bench(capsys, *RIVER, "--runs", "2", "--planners", "rrt", "--seed", "5", "--jobs", "1",
                          "--json", str(out))
    data = json.loads(out.read_text())
    assert code == 0 and data["complete"] is True and data["tamp_version"] == "0.1.0"
    assert {"python", "platform", "cpu", "cores"} <= set(data["machine"])
    assert [r["seed"] for r in data["records"]] == [5, 6]
    for r in data["records"]:
        assert TABLE_FIELDS <= set(r) and r["planner"] == "rrt" and r["seconds"] > 0
    row = data["summary"][0]
    assert row["runs"] == 2 and row["median_nodes"] == np.median([r["nodes"] for r in data["records"]])
    assert f"{row['median_nodes']:,.0f}" in text


def test_csv_parses_with_one_row_per_run(capsys, tmp_path):
    out = tmp_path / "b.csv"
    code, _, err = bench(capsys, *RIVER, "--runs", "2", "--planners", "rrt-connect", "--jobs", "1",
                         "--motion-only", "--csv", str(out))
    assert code == 0 and f"wrote {out}" in err
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 2 and set(rows[0]) == set(RunRecord.field_names())
    assert all(int(r["nodes"]) > 0 and float(r["seconds"]) > 0 and r["task_plans"] == "" for r in rows)


def test_plot_writes_a_png(capsys, tmp_path):
    out = tmp_path / "b.png"
    assert bench(capsys, *RIVER, "--runs", "2", "--jobs", "1", "--motion-only", "--plot", str(out))[0] == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_backtracking_shows_in_the_task_plans_column(capsys, tmp_path):
    out = tmp_path / "b.json"
    low_shelf = [str(DOMAINS / "sorting.yaml"), str(PROBLEMS / "sorting-low-shelf.yaml")]
    assert bench(capsys, *low_shelf, "--runs", "1", "--planners", "rrt-connect", "--json", str(out))[0] == 0
    assert records(out)[0]["task_plans"] == 2


def test_a_run_that_refines_nothing_has_no_trajectory_but_counts_its_planning(capsys, tmp_path):
    out = tmp_path / "b.json"
    fenced = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "river-fenced.yaml")]
    code, text, _ = bench(capsys, *fenced, "--runs", "1", "--planners", "rrt-connect", "--json", str(out))
    (r,) = records(out)
    assert code == 0 and "0/1" in text
    assert (r["solved"], r["status"], r["nodes"], r["length"]) == (False, "infeasible", 0, None)
    assert r["planned"] > 0 and r["planned_nodes"] > 0 and r["planned_checks"] > 0


# --- Ctrl-C ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("sig, code, said", [("SIGINT", 130, "tamp: interrupted:"),
                                             ("SIGTERM", 143, "tamp: terminated (SIGTERM):")])
@pytest.mark.parametrize("jobs", ["1", "2"])
def test_sigint_keeps_the_finished_runs_in_the_files(tmp_path, jobs, sig, code, said):
    js, cs = tmp_path / "b.json", tmp_path / "b.csv"
    cmd = [sys.executable, "-m", "tamp.cli", "-v", "bench", *RIVER, "--runs", "200", "--jobs", jobs,
           "--planners", "rrt-connect", "--json", str(js), "--csv", str(cs)]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "COLUMNS": "200"})
    deadline = time.monotonic() + 60
    done = 0
    while done < 2 and time.monotonic() < deadline:  # wait for two finished runs
        line = proc.stderr.readline()
        done += " done: " in line
    assert done == 2
    proc.send_signal(getattr(signal, sig))
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err  # a SIGTERM was 'interrupted' and 130
    assert "Traceback" not in err and err.count(said) == 1, err
    data = json.loads(js.read_text())
    assert data["complete"] is False and 2 <= len(data["records"]) < 200
    assert len(list(csv.DictReader(cs.open()))) == len(data["records"])
    assert "interrupted" in out and "rrt-connect" in out


def test_workers_start_with_ctrl_c_ignored(monkeypatch):
    """A Ctrl-C reaches the process group: a worker still starting (before its initializer) printed a
    traceback. The pool is made while SIGINT is ignored (inherited across exec), the handler restored."""
    import multiprocessing

    from tamp.bench import engine

    seen = []

    class Context:
        def Pool(self, workers, initializer=None):
            seen.append(signal.getsignal(signal.SIGINT))
            return "pool"

    monkeypatch.setattr(multiprocessing, "get_context", lambda method: Context())
    before = signal.getsignal(signal.SIGINT)
    assert engine._pool(2) == "pool"
    assert seen == [signal.SIG_IGN] and signal.getsignal(signal.SIGINT) is before


# --- bad input ----------------------------------------------------------------------------------


@pytest.mark.parametrize("argv, says", [
    (["--planners", "rrt,rrtconect"], "unknown planner 'rrtconect'"),
    (["--planners", "rrt,rrt"], "twice"),
    (["--runs", "0"], "--runs must be at least 1"),
    (["--runs", "many"], "--runs expects a whole number"),
    (["--jobs", "0"], "--jobs must be at least 1"),
    (["--seed", "-1"], "--seed must be at least 0"),
    (["--json", "/nonexistent/dir/b.json"], "no such directory"),
    (["--csv", "."], "is a directory"),
    (["--json", str(PROBLEMS / "default.yaml")], "refusing to overwrite an input file"),
    (["--plot", "b.svg"], "PNG"),
    (["--compare-ompl"], "add --motion-only"),
])
def test_bad_input_is_one_error_line_and_exit_2(capsys, argv, says):
    code, out, err = bench(capsys, *RIVER, "--runs", "1", *argv) if "--runs" not in argv \
        else bench(capsys, *RIVER, *argv)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tamp: error: ") and says in lines[0], err
    assert out == ""


def test_unwritable_file_is_refused_before_any_run(capsys, tmp_path):
    code, out, err = bench(capsys, *RIVER, "--csv", "/proc/tamp-bench.csv")  # not even root may create it
    assert code == 2 and "cannot write here" in err and out == ""
    assert not (tmp_path / "b.json").exists()
    hanoi = [str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-3.yaml")]  # refused after the files are checked
    code, out, err = bench(capsys, *hanoi, "--json", str(tmp_path / "b.json"))
    assert code == 2 and "no scene" in err and not (tmp_path / "b.json").exists()  # the check leaves no trace


def test_problem_without_a_scene_and_missing_files_are_errors(capsys, tmp_path):
    code, _, err = bench(capsys, str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-3.yaml"))
    assert code == 2 and "has no scene" in err
    code, _, err = bench(capsys, str(DOMAINS / "river.yaml"), str(tmp_path / "nope.yaml"))
    assert code == 2 and err.startswith("tamp: error: ") and "no such file" in err


# --- the motion query and the statistics --------------------------------------------------


def test_motion_query_is_the_first_carry_in_its_real_world():
    case = prepare(BenchSpec(ProblemFiles.read(*RIVER), MOTION)).case
    assert case.label.startswith("step 1 carry(goat, left, right): the carry motion, holding 'goat'")
    assert case.world.held[0] == "goat" and {n for n, _ in case.world.resting} == {"wolf", "cabbage"}
    world = World.from_state(case.arm, case.world)
    assert world.is_valid(np.array(case.start)) and len(case.goals) == 2
    assert case.iterations == 5000 and case.seconds == 2.0  # the scene's per-motion budget


def _rec(planner: str, seed: int, seconds: float, nodes: int, library: str = "tamp") -> RunRecord:
    return RunRecord(library, planner, seed, "solved", True, seconds, nodes, 10 * nodes, 1.0 + seed)


def test_summary_statistics_and_ratio():
    recs = [_rec("rrt-connect", s, t, n) for s, (t, n) in enumerate([(1.0, 10), (2.0, 30), (4.0, 20), (9.0, 40)])]
    recs += [_rec("RRTConnect", s, 2.0, 5, "ompl") for s in range(4)]
    recs.append(RunRecord("tamp", "rrt-connect", 4, "iteration budget exhausted", False, 5.0, 50, 500, None))
    tamp, ompl = summarize(recs)
    assert (tamp.runs, tamp.solved, tamp.median_s, tamp.mean_s) == (5, 4, 4.0, 4.2)
    assert tamp.p90_s == pytest.approx(7.4) and tamp.median_nodes == 30 and tamp.mean_nodes == 30
    assert tamp.median_length == 2.5  # the solved runs only
    assert tamp.vs_ompl == pytest.approx(2.0) and ompl.vs_ompl is None
    assert p90([3.0]) == 3.0


def test_plot_without_matplotlib_is_refused_before_any_run(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now raises ImportError
    code, out, err = bench(capsys, *RIVER, "--runs", "2", "--jobs", "1", "--planners", "rrt",
                           "--plot", str(tmp_path / "b.png"), "--json", str(tmp_path / "b.json"))
    assert code == 2 and out == ""  # no table: nothing ran
    assert err.count("\n") == 1 and "needs matplotlib" in err and "pip install 'tamp[plot]'" in err
    assert list(tmp_path.iterdir()) == []


def test_a_long_output_path_is_said_on_one_line(capsys, tmp_path):
    """rich wrapped 'wrote PATH' at 80 columns: a path past that came out as 'wrote' and the path on the next
    line (seen when pytest-xdist's longer temporary paths passed 80)."""
    out = tmp_path / ("a-directory-with-a-long-name-" * 3) / "b.csv"
    out.parent.mkdir()
    code, _, err = bench(capsys, *RIVER, "--runs", "1", "--planners", "rrt-connect", "--jobs", "1",
                         "--motion-only", "--csv", str(out))
    assert code == 0 and len(f"wrote {out}") > 100
    assert f"wrote {out}\n" in err
