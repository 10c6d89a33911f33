"""Motion benchmark on the seed report's problem, tamp's planners beside OMPL's.

    python benchmarks/motion.py [--runs N] [--json FILE]

Problem: 2 links of 1.0 (width 0.1), base at the origin, a 0.5 square held
at the end effector, from (0, 0) to (pi, 0) (given as -pi, OMPL's
representative); a box above and one below the base block both straight
swings, so the elbow must fold. Every planner runs seeds 0..N-1.

The same checker (``World.is_valid``, python-fcl behind a bounding-box and
separating-axis pre-filter) is OMPL's state validity checker, at the same
resolution (0.02 rad per joint between checked states). Both libraries are
run through ``tamp.bench`` (``plan_case``, ``ompl_solve``), as ``tamp bench
--motion-only --compare-ompl`` runs them on a problem's own query; OMPL is
seeded with seed + 1 (it ignores a seed of 0). tamp's motion
validator additionally batches configurations through ``World.first_invalid``
and verifies returned paths at a quarter of the resolution; OMPL does not.

Lengths: ``length`` is Euclidean over wrapped joint differences (rad), the
metric tamp plans in, computed the same way for OMPL's paths; ``length_l1``
is OMPL's own (sum of joint distances). ``time_s`` is the time to the first
solution; for RRT* (both libraries) the final cost comes from a separate
budget (tamp: its 1500 iterations; OMPL: ``--ompl-rrtstar-time`` seconds).
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import statistics
import sys
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from tamp.bench.ompl import ompl_solve
from tamp.bench.runs import MotionCase, plan_case
from tamp.motion import PLANNERS, space_info
from tamp.motion.planners.base import FINE_FACTOR
from tamp.motion.scenes import REPORT_GOAL, REPORT_START, report_world
from tamp.motion.world import World

RESOLUTION = 0.02
OURS_VS_OMPL = {"rrt-connect": "RRTConnect", "goal-bias-rrt": "RRT", "rrt-star": "RRTstar"}


@dataclass
class Record:
    library: str
    planner: str
    seed: int
    solved: bool
    time_s: float  # to the first solution
    nodes: int
    checks: int
    length: float | None  # euclidean on the torus (rad), after shortcutting / simplification
    length_raw: float | None  # before
    length_l1: float | None = None  # sum of joint distances (OMPL's metric), after
    smooth_s: float = 0.0
    clips: bool = False  # the returned path collides when re-checked at resolution / 4
    final_cost: float | None = None  # RRT*: euclidean length at the end of its budget (before shortcutting)
    extra: dict = field(default_factory=dict)


def torus_length(path: np.ndarray, l1: bool = False) -> float:
    d = np.diff(path, axis=0)
    d = (d + math.pi) % (2 * math.pi) - math.pi
    return float(np.abs(d).sum()) if l1 else float(np.sqrt((d * d).sum(axis=1)).sum())


def clips(world: World, path: np.ndarray, resolution: float) -> bool:
    """Independent re-check (bounding boxes + FCL) of every segment at ``resolution``."""
    for a, b in zip(path[:-1], path[1:]):
        d = (b - a + math.pi) % (2 * math.pi) - math.pi
        n = max(1, math.ceil(float(np.max(np.abs(d))) / resolution))
        for t in np.linspace(0.0, 1.0, n + 1):
            if world.contacts(a + t * d):
                return True
    return False


# --- the checker itself ------------------------------------------------------

def free_fraction(world: World, n: int = 200) -> float:
    g = np.linspace(-math.pi, math.pi, n, endpoint=False) + math.pi / n
    return float(np.mean([world.is_valid([a, b]) for a in g for b in g]))


def time_checks(world: World, configs: np.ndarray, repeats: int = 5) -> float:
    """Median over repeats of the mean microseconds per ``is_valid`` call."""
    rows = [q.tolist() for q in configs]
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        for q in rows:
            world.is_valid(q)
        out.append((time.perf_counter() - t) / len(rows) * 1e6)
    return statistics.median(out)


def time_motion_checks(world: World, rng: np.random.Generator, motions: int = 400, repeats: int = 5) -> float:
    """Median microseconds per configuration inside ``check_motion`` (batched) on random short motions."""
    si = space_info(world)
    pairs = []
    while len(pairs) < motions:
        a = rng.uniform(-math.pi, math.pi, 2)
        if world.is_valid(a):
            pairs.append((a, si.space.steer(a, rng.uniform(-math.pi, math.pi, 2), 0.9)[0]))
    out = []
    for _ in range(repeats):
        si.checks = 0
        t = time.perf_counter()
        for a, b in pairs:
            si.check_motion(a, b)
        out.append((time.perf_counter() - t) / si.checks * 1e6)
    return statistics.median(out)


# --- both libraries, through tamp.bench (what `tamp bench --motion-only --compare-ompl` runs) ---------

def report_case() -> MotionCase:
    """The report's query as a value: tamp.bench plans it with either library."""
    world = report_world()
    return MotionCase("report: 2 links, held 0.5 square, (0,0) -> (pi,0)", world.arm, world.snapshot(),
                      tuple(REPORT_START), (tuple(REPORT_GOAL),), RESOLUTION, 200_000, None)


def run_ours(name: str, seed: int, params: dict | None = None) -> Record:
    world, res = plan_case(report_case(), name, params or {}, seed)
    path = res.path
    return Record(
        "tamp", name, seed, bool(res), res.first_seconds if res else res.seconds, res.nodes, res.checks,
        res.length, res.length_raw, torus_length(path, l1=True) if res else None, res.smooth_seconds,
        clips(world, path, RESOLUTION / FINE_FACTOR) if res else False,
        res.final_cost if name == "rrt-star" else None,
        {"plan_s": res.seconds, "iterations": res.iterations, "first_cost": res.first_cost,
         "smooth_checks": res.smooth_checks, "verify_s": res.verify_seconds},
    )


def run_ompl(name: str, seed: int, seconds: float, first_only: bool = True) -> Record:
    """One OMPL solve (seeded with seed + 1: OMPL ignores 0); every OMPL object lives inside ``ompl_solve``."""
    world = report_world()
    run = ompl_solve(report_case(), name, seed, seconds, first_only=first_only)
    solved, raw, simple = run.solved, run.raw, run.simplified
    return Record(
        "ompl", name, seed, solved, run.seconds, run.nodes, run.checks,
        torus_length(simple) if solved else None, torus_length(raw) if solved else None,
        torus_length(simple, l1=True) if solved else None, run.smooth_seconds,
        clips(world, simple, RESOLUTION / FINE_FACTOR) if solved else False,
        torus_length(raw) if solved and not first_only else None,
        {"status": run.status, "raw_clips": clips(world, raw, RESOLUTION / FINE_FACTOR) if solved else False},
    )


# --- summary -------------------------------------------------------------------

def summarize(records: list[Record]) -> list[dict]:
    groups: dict[tuple[str, str], list[Record]] = {}
    for r in records:
        groups.setdefault((r.library, r.planner), []).append(r)
    rows = []
    for (lib, name), rs in groups.items():
        ok = [r for r in rs if r.solved]

        def med(attr, src=ok):
            vals = [getattr(r, attr) for r in src if getattr(r, attr) is not None]
            return statistics.median(vals) if vals else None

        rows.append({
            "library": lib, "planner": name, "runs": len(rs), "solved": len(ok),
            "median_time_s": med("time_s", rs), "mean_time_s": statistics.fmean(r.time_s for r in rs),
            "median_nodes": med("nodes", rs), "median_checks": med("checks", rs),
            "median_length_raw": med("length_raw"), "median_length": med("length"),
            "median_smooth_s": med("smooth_s"), "clipping_paths": sum(r.clips for r in ok),
            "median_final_cost": med("final_cost"),
            "median_verify_s": statistics.median(r.extra.get("verify_s", 0.0) for r in rs),
            "median_time_without_verify_s": statistics.median(r.time_s - r.extra.get("verify_s", 0.0) for r in rs),
        })
    return rows


def print_table(rows: list[dict], ratios: dict[str, float], check_us: dict[str, float], free: float,
                ratios_wo: dict[str, float]) -> None:
    try:
        from rich.console import Console
        from rich.table import Table
    except ImportError:  # pragma: no cover - rich is a runtime dependency
        print(json.dumps({"rows": rows, "ratios": ratios}, indent=2))
        return
    console = Console(width=170)
    console.print(f"free fraction of C-space: {free:.3f}   check cost (us): "
                  + ", ".join(f"{k} {v:.2f}" for k, v in check_us.items()))
    t = Table(title="motion benchmark (medians; lengths euclidean on the torus, rad)")
    for col in ("library", "planner", "solved", "time ms", "mean ms", "verify ms", "nodes", "checks", "len raw",
                "len", "smooth ms", "clips", "final cost"):
        t.add_column(col, justify="right")

    def f(v, scale=1.0, digits=2):
        return "-" if v is None else f"{v * scale:.{digits}f}"

    for r in rows:
        t.add_row(r["library"], r["planner"], f"{r['solved']}/{r['runs']}", f(r["median_time_s"], 1e3),
                  f(r["mean_time_s"], 1e3), f(r["median_verify_s"], 1e3),
                  f(r["median_nodes"], digits=0), f(r["median_checks"], digits=0),
                  f(r["median_length_raw"]), f(r["median_length"]), f(r["median_smooth_s"], 1e3),
                  str(r["clipping_paths"]), f(r["median_final_cost"]))
    console.print(t)
    for k, v in ratios.items():
        extra = (f"   (tamp without its resolution/4 path verification: {ratios_wo[k]:.2f})" if k in ratios_wo
                 else "   (its first solution is timed before any verification)")
        console.print(f"median time to first solution, tamp {k} / OMPL {OURS_VS_OMPL[k]}: {v:.2f}{extra}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=50, help="seeds 0..RUNS-1 per planner (default %(default)s)")
    ap.add_argument("--json", metavar="FILE", help="write every run's record and the summary to FILE")
    ap.add_argument("--planners", nargs="*", default=sorted(PLANNERS), metavar="NAME",
                    help=f"tamp planners to run (default: all of {', '.join(sorted(PLANNERS))})")
    ap.add_argument("--ompl-planners", nargs="*", default=["RRT", "RRTConnect", "RRTstar"], metavar="NAME",
                    help="OMPL planners to run beside them (default: %(default)s)")
    ap.add_argument("--ompl-timeout", type=float, default=10.0,
                    help="seconds per OMPL solve to first solution (default %(default)s)")
    ap.add_argument("--ompl-rrtstar-time", type=float, default=0.5,
                    help="fixed budget for OMPL RRTstar's final cost (default %(default)s)")
    ap.add_argument("--no-ompl", action="store_true", help="run tamp's planners only")
    ap.add_argument("--range", type=float, default=0.0, help="tamp planners' step (rad); 0 = their default")
    ap.epilog = ("columns: time ms = median seconds to the first solution (our time includes re-checking the path "
                 "at resolution/4); verify ms = that re-check; len raw / len = path length before / after "
                 "shortcutting (Euclidean on the torus, rad); clips = paths that collide when re-checked at "
                 "0.005 rad; final cost = RRT*'s cost at the end of its budget.")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)

    world = report_world()
    free = free_fraction(world)
    rng = np.random.default_rng(0)
    uniform = rng.uniform(-math.pi, math.pi, (20_000, 2))
    check_us = {"is_valid uniform": time_checks(world, uniform),
                "is_valid free": time_checks(world, np.array([q for q in uniform if world.is_valid(q)])),
                "per config in check_motion": time_motion_checks(world, rng)}

    ompl_note = ""
    try:
        import ompl  # noqa: F401
        have_ompl = not args.no_ompl
    except ImportError:
        have_ompl = False
        ompl_note = "ompl is not installed: running tamp's planners only (pip install 'tamp[bench]')"
    if ompl_note:
        print(ompl_note, file=sys.stderr)
    if have_ompl:
        from ompl import util as ou
        ou.setLogLevel(ou.LogLevel.LOG_NONE)  # reseeding logs an error each time, though it does reseed

    # Seeds outermost, so that the machine's load drifts over both libraries alike.
    records: list[Record] = []
    for seed in range(args.runs):
        for name in args.planners:
            records.append(run_ours(name, seed, {"range": args.range}))
        for name in args.ompl_planners if have_ompl else ():
            rec = run_ompl(name, seed, args.ompl_timeout, first_only=True)
            if name == "RRTstar":
                rec.final_cost = run_ompl(name, seed, args.ompl_rrtstar_time, first_only=False).final_cost
            records.append(rec)
    if have_ompl:  # the planner-queried configurations: those OMPL's RRTConnect asked about
        check_us["is_valid on RRTConnect queries"] = queried_check_cost(world)

    rows = summarize(records)
    by = {(r["library"], r["planner"]): r for r in rows}
    ratios = {ours: by[("tamp", ours)]["median_time_s"] / by[("ompl", theirs)]["median_time_s"]
              for ours, theirs in OURS_VS_OMPL.items() if ("tamp", ours) in by and ("ompl", theirs) in by}
    # An anytime planner's first-solution time is taken before any path verification (that happens
    # when it stops), so there is nothing to take away for it.
    ratios_wo = {ours: by[("tamp", ours)]["median_time_without_verify_s"] / by[("ompl", theirs)]["median_time_s"]
                 for ours, theirs in OURS_VS_OMPL.items() if ("tamp", ours) in by and ("ompl", theirs) in by
                 and not PLANNERS[ours].CAPABILITIES.anytime}
    print_table(rows, ratios, check_us, free, ratios_wo)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"problem": "report: 2 links, held 0.5 square, (0,0) -> (pi,0)", "resolution": RESOLUTION,
                       "free_fraction": free, "check_us": check_us, "ompl": have_ompl, "note": ompl_note,
                       "length_metric": "euclidean over wrapped joint differences (rad); length_l1 = OMPL's",
                       "summary": rows, "ratios_tamp_over_ompl": ratios,
                       "ratios_without_verification": ratios_wo,
                       "records": [asdict(r) for r in records]}, fh, indent=1)
    return 0


def queried_check_cost(world: World, seeds: int = 10) -> float:
    """Cost of ``is_valid`` on the configurations OMPL's RRTConnect queried (recorded, then re-timed)."""
    from ompl import base as ob, geometric as og, util as ou

    seen: list[list[float]] = []
    for seed in range(seeds):
        ou.RNG.setSeed(seed)
        space = ob.CompoundStateSpace()
        space.addSubspace(ob.SO2StateSpace(), 1.0)
        space.addSubspace(ob.SO2StateSpace(), 1.0)
        ss = og.SimpleSetup(space)

        def valid(s) -> bool:
            q = [s[0].value, s[1].value]
            seen.append(q)
            return world.is_valid(q)

        ss.setStateValidityChecker(valid)
        ss.getSpaceInformation().setStateValidityCheckingResolution(RESOLUTION / math.pi)
        start, goal = space.allocState(), space.allocState()
        for st, q in ((start, REPORT_START), (goal, REPORT_GOAL)):
            st[0].value, st[1].value = float(q[0]), float(q[1])
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        ss.setup()
        ss.solve(ob.timedPlannerTerminationCondition(10.0))
    return time_checks(world, np.array(seen))


if __name__ == "__main__":
    sys.exit(main())
