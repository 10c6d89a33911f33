"""Benchmark: the whole task-and-motion solve of every shipped scene problem, per planner.

    python benchmarks/end_to_end.py [--runs N] [--planners a,b] [--problems a,b] [--json FILE]
    python benchmarks/end_to_end.py --recording [--runs N] [--problems a,b]   # what the rerun recording costs

Each run is what `tamp run` does after reading the files: ground, build the
graph, search, refine every step into motions (backtracking where needed),
and check the trajectory with the independent checker; in-process, so the
interpreter's start-up is excluded. Run r uses seed r; planners are
interleaved within each seed so that drifting machine load hits them alike.
The table shows medians over the runs.

With ``--recording``, each seed is solved twice in a row, once without a
recorder and once writing the rerun recording (to a temporary .rrd file,
closed and flushed inside the timed region), alternating which goes first;
the table gives both medians and the median of the per-seed ratios.
"""

from __future__ import annotations

from benchcli import Stop, check_output, positive, refuse_twice, run_main, write_json  # first: signal handlers (sibling)

import argparse
import os
import platform
import statistics
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from rich.console import Console
from rich.table import Table


ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tamp.lang.load import load  # noqa: E402
from tamp.motion import PLANNERS  # noqa: E402
from tamp.outcome import Status  # noqa: E402
from tamp.record import open_recorder, start_writer  # noqa: E402
from tamp.refine.check import check_solution  # noqa: E402
from tamp.refine.loop import Refiner  # noqa: E402
from tamp.refine.scene import load_with_scene  # noqa: E402
from tamp.refine.solution import solution_json  # noqa: E402
from tamp.task.solve import TaskPlanner  # noqa: E402

PROBLEMS = {
    "default": ("river.yaml", "default.yaml"),
    "river-3link": ("river.yaml", "river-3link.yaml"),
    "sorting": ("sorting.yaml", "sorting.yaml"),
    "sorting-low-shelf": ("sorting.yaml", "sorting-low-shelf.yaml"),
}


def run_once(domain, problem, scene, planner: str, seed: int, record: str | None = None, writer=None) -> dict:
    """One solve; with ``record`` (an .rrd path) the rerun recorder writes it, and closing it is timed too.

    ``writer`` is the child process that writes recordings (``tamp.record.start_writer``), started once,
    as ``tamp run`` starts its own before loading the files; closing the recorder waits for the file.
    """
    settings = replace(scene.planner, name=planner, seed=seed,
                       params=scene.planner.params if planner == scene.planner.name else ())
    w0 = child_cpu(writer)
    c0 = time.process_time()  # CPU seconds of every thread (rerun writes from its own): steadier on a busy machine
    t0 = time.perf_counter()
    recorder = (open_recorder(f"save={record}", domain=domain, problem=problem, scene=scene, writer=writer)
                if record else None)
    task = TaskPlanner(domain, problem)
    t1 = time.perf_counter()
    ref = Refiner(task, scene, settings, recorder).run()
    t2 = time.perf_counter()
    if ref.status is Status.INTERRUPTED:  # the Refiner takes Ctrl-C as its answer; here it is no run at all
        if recorder is not None:
            recorder.close()
        raise KeyboardInterrupt
    verdict = check_solution(domain, problem, scene, solution_json(domain, problem, scene, ref)) if ref else None
    if recorder is not None:
        recorder.close()
    t3 = time.perf_counter()
    if ref and not verdict:
        raise SystemExit(f"{problem.name} {planner} seed {seed}: the checker refused: {verdict.violation.message}")
    cpu = time.process_time() - c0
    writer_cpu = child_cpu(writer) - w0
    return {"seed": seed, "solved": bool(ref), "status": ref.status.value, "total_s": t3 - t0, "cpu_s": cpu,
            "writer_cpu_s": writer_cpu,
            "task_s": t1 - t0,
            "refine_s": t2 - t1, "check_s": t3 - t2, "motions": len(ref.motions), "planned": ref.planned,
            "cached": ref.cached, "nodes": sum(m.nodes for m in ref.motions),
            "checks": sum(m.checks for m in ref.motions), "length": sum(m.length or 0.0 for m in ref.motions),
            "task_plans": len(ref.attempts)}


def child_cpu(writer) -> float:
    """CPU seconds the recording's writer process has used so far (Linux /proc; 0 without one)."""
    if writer is None:
        return 0.0
    try:
        fields = Path(f"/proc/{writer.pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 epilog="columns: total = task + refine + check seconds (medians); nodes and checks "
                                        "are summed over the trajectory's motions; length in rad (Euclidean on the "
                                        "torus)")
    ap.add_argument("--runs", type=positive(int), default=20, help="runs (seeds 0..N-1) per problem and planner (default 20)")
    ap.add_argument("--planners", default=",".join(PLANNERS), help="comma-separated (default: all)")
    ap.add_argument("--problems", default=",".join(PROBLEMS), help=f"comma-separated from {', '.join(PROBLEMS)}")
    ap.add_argument("--json", metavar="FILE", help="write every run and the medians as JSON")
    ap.add_argument("--recording", action="store_true",
                    help="measure the rerun recording's cost: each seed with and without it, interleaved "
                         "(default problem: default, planner: the scene's)")
    args = ap.parse_args(argv)
    check_output(ap, "--json", args.json)
    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    problems = [p.strip() for p in args.problems.split(",") if p.strip()]
    bad = [p for p in planners if p not in PLANNERS] + [p for p in problems if p not in PROBLEMS]
    if bad:
        ap.error(f"unknown planner or problem: {', '.join(bad)} (planners: {', '.join(PLANNERS)}; "
                 f"problems: {', '.join(PROBLEMS)})")
    for flag, names in (("--planners", planners), ("--problems", problems)):
        if not names:
            ap.error(f"nothing to run: {flag} {getattr(args, flag[2:])!r} names none (comma-separated names)")
        refuse_twice(ap, flag, names)  # ran and printed each row twice, as if two
    if args.recording:
        if args.planners != ",".join(PLANNERS):
            ap.error("--recording runs each problem with its scene's planner: no --planners with it")
        return recording_cost(args)
    console = Console(width=max(Console().width, 140))
    table = Table(title=f"tamp end to end: task search + every motion + independent check, medians of {args.runs} runs")
    for col in ("problem", "planner", "solved", "total s", "task s", "refine s", "check s", "motions", "nodes",
                "checks", "length", "task plans"):
        table.add_column(col, justify="left" if col in ("problem", "planner") else "right")
    records = []
    runs: dict[tuple[str, str], list[dict]] = {}  # (problem, planner) -> its finished runs, in seed order
    interrupted = False
    try:
        for pname in problems:
            dfile, pfile = PROBLEMS[pname]
            domain, problem = load(ROOT / "domains" / dfile, ROOT / "problems" / pfile)
            scene = load_with_scene(domain, problem)
            for seed in range(args.runs):
                for planner in planners:
                    r = run_once(domain, problem, scene, planner, seed)
                    runs.setdefault((pname, planner), []).append(r)
    except KeyboardInterrupt:  # report the runs that finished; the one cut short is no run, solved or not
        interrupted = True
    for (pname, planner), rs in runs.items():
        med = {k: statistics.median(r[k] for r in rs) for k in ("total_s", "task_s", "refine_s", "check_s",
                                                              "motions", "nodes", "checks", "length",
                                                              "task_plans")}
        solved = sum(r["solved"] for r in rs)
        records.append({"problem": pname, "planner": planner, "runs": rs, "median": med, "solved": solved})
        table.add_row(pname, planner, f"{solved}/{len(rs)}", f"{med['total_s']:.3f}", f"{med['task_s']:.3f}",
                      f"{med['refine_s']:.3f}", f"{med['check_s']:.3f}", f"{med['motions']:g}",
                      f"{med['nodes']:,.0f}", f"{med['checks']:,.0f}", f"{med['length']:.1f}",
                      f"{med['task_plans']:g}")
    if interrupted:
        how = "TERMINATED (SIGTERM)" if Stop.terminated else "INTERRUPTED (Ctrl-C)"
        table.title = (f"{how}: medians of the {sum(map(len, runs.values()))} runs that finished, "
                       f"of {args.runs} asked per problem and planner")
    console.print(table)
    console.print(f"{platform.python_implementation()} {platform.python_version()}; the report: 69.64 s and 1098 "
                  "nodes per solve (goal-bias RRT)")
    if args.json:
        write_json(args.json, {"benchmark": "end_to_end", "runs": args.runs, "interrupted": interrupted,
                               "python": platform.python_version(), "results": records})
        console.print(f"wrote {args.json}")
    if interrupted:
        print(Stop.line(f"; the table shows the {sum(map(len, runs.values()))} runs that finished (the run cut "
                        "short is not counted)"), file=sys.stderr)
        return Stop.code()
    return 0


def recording_cost(args) -> int:
    """Recording on and off, same seeds, alternating order; medians and the median per-seed ratio."""
    problems = [p.strip() for p in args.problems.split(",") if p.strip()]
    if args.problems == ",".join(PROBLEMS):
        problems = ["default"]
    console = Console(width=max(Console().width, 120))
    table = Table(title=f"what the rerun recording costs: medians of {args.runs} seeds, on and off interleaved")
    for col in ("problem", "planner", "off s", "on s", "on/off", "off CPU s", "on CPU s", "on/off CPU",
                "writer CPU s", ".rrd KiB"):
        table.add_column(col, justify="left" if col in ("problem", "planner") else "right")
    records = []
    with tempfile.TemporaryDirectory() as tmp, start_writer("save=x.rrd") as writer:
        for pname in problems:
            dfile, pfile = PROBLEMS[pname]
            domain, problem = load(ROOT / "domains" / dfile, ROOT / "problems" / pfile)
            scene = load_with_scene(domain, problem)
            planner = scene.planner.name
            run_once(domain, problem, scene, planner, 0, str(Path(tmp) / "warm.rrd"), writer)  # rerun imported
            off, on, off_cpu, on_cpu, sizes, writer_cpu = [], [], [], [], [], []
            for seed in range(args.runs):
                path = str(Path(tmp) / f"{pname}-{seed}.rrd")
                order = (None, path) if seed % 2 == 0 else (path, None)
                for rec in order:
                    r = run_once(domain, problem, scene, planner, seed, rec, writer)
                    (on if rec else off).append(r["total_s"])
                    (on_cpu if rec else off_cpu).append(r["cpu_s"])
                    if rec:
                        writer_cpu.append(r["writer_cpu_s"])
                sizes.append(Path(path).stat().st_size / 1024)
            med = {"off_s": statistics.median(off), "on_s": statistics.median(on),
                   "ratio": statistics.median(b / a for a, b in zip(off, on)),
                   "off_cpu_s": statistics.median(off_cpu), "on_cpu_s": statistics.median(on_cpu),
                   "cpu_ratio": statistics.median(b / a for a, b in zip(off_cpu, on_cpu)),
                   "writer_cpu_s": statistics.median(writer_cpu), "rrd_kib": statistics.median(sizes)}
            records.append({"problem": pname, "planner": planner, "off_s": off, "on_s": on, "off_cpu_s": off_cpu,
                            "on_cpu_s": on_cpu, "writer_cpu_s": writer_cpu, "median": med})
            table.add_row(pname, planner, f"{med['off_s']:.3f}", f"{med['on_s']:.3f}", f"{med['ratio']:.3f}",
                          f"{med['off_cpu_s']:.3f}", f"{med['on_cpu_s']:.3f}", f"{med['cpu_ratio']:.3f}",
                          f"{med['writer_cpu_s']:.3f}", f"{med['rrd_kib']:.0f}")
    console.print("on/off: the median of the per-seed ratios (each seed's two runs are neighbours in time); "
                  "CPU: of this process; writer CPU: of the child process that writes the file (rerun's encoding), "
                  "on the other core, which closing the recorder waits for")
    console.print(table)
    if args.json:
        write_json(args.json, {"benchmark": "recording_cost", "runs": args.runs,
                               "python": platform.python_version(), "results": records})
        console.print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    recording = "--recording" in sys.argv
    run_main(main, "; no table (the recording's cost compares whole pairs of runs)" if recording else "")
