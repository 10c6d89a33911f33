"""Benchmark: the whole task-and-motion solve of every shipped scene problem, per planner.

    python benchmarks/end_to_end.py [--runs N] [--planners a,b] [--problems a,b] [--json FILE]

A thin loop over ``tamp.bench`` (what ``tamp bench`` runs for one problem):
each run is what `tamp run` does after reading the files (ground, build the
graph, search, refine every step into motions, backtracking where needed,
and check the trajectory independently), in-process, so the interpreter's
start-up is excluded. Run r uses seed r; planners are interleaved within
each seed so that drifting machine load hits them alike. Medians.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

from rich.console import Console
from rich.table import Table

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tamp.bench.engine import serial  # noqa: E402
from tamp.bench.model import SOLVE, BenchSpec, ProblemFiles, machine  # noqa: E402
from tamp.bench.stats import summarize  # noqa: E402
from tamp.motion import PLANNERS  # noqa: E402

PROBLEMS = {
    "default": ("river.yaml", "default.yaml"),
    "river-3link": ("river.yaml", "river-3link.yaml"),
    "sorting": ("sorting.yaml", "sorting.yaml"),
    "sorting-low-shelf": ("sorting.yaml", "sorting-low-shelf.yaml"),
}
PHASES = ("task_s", "refine_s", "check_s")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 epilog="columns: total = task + refine + check seconds (medians); nodes and checks "
                                        "are summed over the trajectory's motions; length in rad (Euclidean on the "
                                        "torus)")
    ap.add_argument("--runs", type=int, default=20, help="runs (seeds 0..N-1) per problem and planner (default 20)")
    ap.add_argument("--planners", default=",".join(PLANNERS), help="comma-separated (default: all)")
    ap.add_argument("--problems", default=",".join(PROBLEMS), help=f"comma-separated from {', '.join(PROBLEMS)}")
    ap.add_argument("--json", metavar="FILE", help="write every run and the medians as JSON")
    args = ap.parse_args(argv)
    planners = tuple(p.strip() for p in args.planners.split(",") if p.strip())
    problems = [p.strip() for p in args.problems.split(",") if p.strip()]
    bad = [p for p in planners if p not in PLANNERS] + [p for p in problems if p not in PROBLEMS]
    if bad or args.runs < 1:
        ap.error(f"unknown planner or problem: {', '.join(bad)}" if bad else "--runs must be at least 1")
    console = Console(width=max(Console().width, 140))
    table = Table(title=f"tamp end to end: task search + every motion + independent check, medians of {args.runs} runs")
    for col in ("problem", "planner", "solved", "total s", "task s", "refine s", "check s", "motions", "nodes",
                "checks", "length", "task plans"):
        table.add_column(col, justify="left" if col in ("problem", "planner") else "right")
    results = []
    for pname in problems:
        dfile, pfile = PROBLEMS[pname]
        spec = BenchSpec(ProblemFiles.read(ROOT / "domains" / dfile, ROOT / "problems" / pfile), SOLVE)
        records = list(serial(spec, spec.jobs(planners, range(args.runs)), ompl_seconds=0.0))
        for row in summarize(records, [("tamp", p) for p in planners]):
            rs = [r for r in records if r.planner == row.planner]
            med = {k: statistics.median(getattr(r, k) for r in rs) for k in (*PHASES, "motions", "task_plans")}
            results.append({"problem": pname, "planner": row.planner, "summary": row.to_json(), "median": med,
                            "runs": [r.to_json() for r in rs]})
            table.add_row(pname, row.planner, f"{row.solved}/{row.runs}", f"{row.median_s:.3f}",
                          *(f"{med[k]:.3f}" for k in PHASES), f"{med['motions']:g}", f"{row.median_nodes:,.0f}",
                          f"{row.median_checks:,.0f}", "-" if row.median_length is None else
                          f"{row.median_length:.1f}", f"{med['task_plans']:g}")
    console.print(table)
    console.print("the report: 69.64 s and 1098 nodes per solve (goal-bias RRT); one problem with every column: "
                  "tamp bench DOMAIN PROBLEM")
    if args.json:
        Path(args.json).write_text(json.dumps({"benchmark": "end_to_end", "runs": args.runs, "machine": machine(),
                                               "results": results}, indent=1))
        console.print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
