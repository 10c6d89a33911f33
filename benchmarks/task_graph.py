"""Benchmark: grounding, state-graph construction and search on large generated instances.

    python benchmarks/task_graph.py [--repeat N] [--json FILE] [--quick]

Instances are generated as YAML text and go through the real loader, so the
figures include everything `tamp run` does except printing. Each instance is
run --repeat times; the table shows medians.
"""

from __future__ import annotations

from benchcli import check_output, positive, run_main, write_json  # first: signal handlers (sibling)

import argparse
import platform
import statistics
import sys
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table


ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tamp.lang.load import load_domain, read_problem  # noqa: E402
from tamp.lang.yamlio import parse_yaml  # noqa: E402
from tamp.task.graph import build_graph  # noqa: E402
from tamp.task.ground import ground  # noqa: E402
from tamp.task.search import search  # noqa: E402
from tamp.task.validate import validate  # noqa: E402
from tamp.task.solve import plan_steps  # noqa: E402


def hanoi_problem(n: int) -> str:
    disks = [f"d{i}" for i in range(1, n + 1)]
    lines = ["problem: hanoi-%d" % n, "domain: hanoi", "objects:", f"  disk: [{', '.join(disks)}]",
             "  peg: [left, middle, right]", "init:"]
    lines += [f"  - size(d{i}) = {i}" for i in range(1, n + 1)]
    lines += [f"  - size({p}) = {n + 1}" for p in ("left", "middle", "right")]
    lines += [f"  - on(d{i}, d{i + 1})" for i in range(1, n)] + [f"  - on(d{n}, left)"]
    lines += ["  - clear(d1)", "  - clear(middle)", "  - clear(right)", "goal:"]
    lines += [f"  - on(d{i}, d{i + 1})" for i in range(1, n)] + [f"  - on(d{n}, right)"]
    return "\n".join(lines) + "\n"


def missionaries_problem(n: int, boat: int) -> str:
    return f"""problem: missionaries-{n}-{n}-boat-{boat}
domain: missionaries-and-cannibals
objects: {{bank: [left, right]}}
numbers: {{capacity: {boat}}}
init:
  - boat-at(left)
  - opposite(left, right)
  - opposite(right, left)
  - missionaries(left) = {n}
  - cannibals(left) = {n}
  - missionaries(right) = 0
  - cannibals(right) = 0
goal:
  - missionaries(right) = {n}
  - cannibals(right) = {n}
"""


def instances(quick: bool):
    hanoi = [8, 9, 10] if not quick else [8]
    mc = [(50, 4), (200, 6), (1000, 10)] if not quick else [(50, 4)]
    for n in hanoi:
        yield f"hanoi-{n}", "hanoi.yaml", hanoi_problem(n), 2 ** n - 1
    for n, b in mc:
        yield f"missionaries-{n}-boat-{b}", "missionaries.yaml", missionaries_problem(n, b), None


def run_once(domain_file: str, problem_text: str, name: str) -> dict:
    t0 = time.perf_counter()
    domain = load_domain(ROOT / "domains" / domain_file)
    y, errs = parse_yaml(problem_text, f"<{name}>")
    problem = read_problem(y, f"<{name}>", domain, errs)
    t1 = time.perf_counter()
    task = ground(domain, problem)
    t2 = time.perf_counter()
    sg = build_graph(task)
    t3 = time.perf_counter()
    result = search(sg, "dijkstra")
    t4 = time.perf_counter()
    steps = plan_steps(sg, result)
    v = validate(domain, problem, [(s.action, s.args) for s in steps], result.cost) if result else None
    if v is not None and not v.ok:
        raise SystemExit(f"{name}: plan failed validation: {v.errors}")
    return {"states": sg.num_states, "edges": sg.num_edges, "actions": len(task.actions),
            "cost": result.cost if result else None, "load_s": t1 - t0, "ground_s": t2 - t1,
            "graph_s": t3 - t2, "search_s": t4 - t3, "total_s": t4 - t1}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=positive(int), default=3, help="runs per instance; medians are reported (default 3)")
    ap.add_argument("--json", metavar="FILE", help="write all runs and medians as JSON")
    ap.add_argument("--quick", action="store_true", help="small instances only (a smoke test)")
    args = ap.parse_args(argv)
    check_output(ap, "--json", args.json)
    console = Console(width=max(Console().width, 130))
    table = Table(title="tamp task level: ground + graph + search (medians)")
    for col in ("instance", "actions", "states", "edges", "cost", "ground s", "graph s", "search s", "total s",
                "states/s"):
        table.add_column(col, justify="right" if col != "instance" else "left")
    records = []
    for name, dfile, ptext, optimum in instances(args.quick):
        runs = [run_once(dfile, ptext, name) for _ in range(args.repeat)]
        med = {k: statistics.median(r[k] for r in runs) for k in ("ground_s", "graph_s", "search_s", "total_s")}
        r0 = runs[0]
        if optimum is not None and r0["cost"] != optimum:
            raise SystemExit(f"{name}: cost {r0['cost']} is not the known optimum {optimum}")
        rate = r0["states"] / med["total_s"]
        records.append({"instance": name, "runs": runs, "median": med, "states": r0["states"],
                        "edges": r0["edges"], "actions": r0["actions"], "cost": r0["cost"],
                        "states_per_s": rate})
        table.add_row(name, f"{r0['actions']:,}", f"{r0['states']:,}", f"{r0['edges']:,}", f"{r0['cost']:g}",
                      f"{med['ground_s']:.3f}", f"{med['graph_s']:.3f}", f"{med['search_s']:.3f}",
                      f"{med['total_s']:.3f}", f"{rate:,.0f}")
    console.print(table)
    console.print("total = ground + graph + search (loading and validation excluded); "
                  f"{args.repeat} runs per instance, {platform.python_implementation()} {platform.python_version()}")
    if args.json:
        write_json(args.json, {"benchmark": "task_graph", "repeat": args.repeat,
                               "python": platform.python_version(), "results": records})
        console.print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    run_main(main, "; no table, no --json written")
