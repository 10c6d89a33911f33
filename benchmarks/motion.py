"""Motion benchmark: tamp's planners beside OMPL's on named scenes, interleaved per seed.

    python benchmarks/motion.py [--scene NAME ... | --scene all] [--runs N] [--budget S] [--json FILE]

Scenes (``tamp.motion.scenes.SCENES``): report (2 links holding a block),
narrow (2 links through a 0.15 gap), clutter-3, clutter-6, clutter-6-dense,
clutter-10 (3/6/6/10 links among 8/8/16/8 random boxes, fixed seeds; start
straight along +x, goal straight along -x).

Fairness: the same checker (``World.is_valid``, called from Python) is
OMPL's state validity checker; both libraries check motions every 0.02 rad
per joint (OMPL: resolution 0.02 / pi of each SO(2)'s extent) and step at
most ``range`` in the SAME metric: by default L1, the sum of joint
distances (OMPL's compound-space metric), 0.2 x the sum of the joints'
extents (OMPL's default range), set explicitly on both. tamp additionally
batches motion checks (``World.first_invalid``) and certifies returned
paths whole (``SpaceInfo.certify_path``); OMPL does neither. And tamp's
single checks from its float hot path go through ``World.trusted_is_valid``,
the same collision code without ``is_valid``'s NaN/inf input check (its
configurations are finite by construction): 0.65 us of 2.55 per check at 2
links that OMPL's calls still pay. Seeds are
outermost, so the machine's load drifts over both libraries alike.

Goal bias: OMPL's RRT and RRTstar default to 0.05, tamp's ``rrt`` to 0.0
(vanilla) and ``goal-bias-rrt`` / ``rrt-star`` to 0.05. So OMPL's RRT and
RRTstar are run with ``setGoalBias`` set to each compared tamp planner's
bias, once per bias (``RRT(bias 0)`` beside ``rrt``, ``RRT(bias 0.05)``
beside ``goal-bias-rrt``); without a tamp counterpart, at OMPL's 0.05.

``time`` is the time to the first solution (tamp: including certification,
except rrt-star, timed when found, as OMPL's RRTstar, stopped at its first
solution by its own cost-threshold condition). Unsolved runs count with the
time they used.
"""

from __future__ import annotations

from benchcli import Stop, check_output, positive, refuse_twice, run_main, write_json  # first: signal handlers (sibling)

import argparse
import logging
import math
import statistics
import sys
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field

import numpy as np

from tamp.motion import PLANNERS, Budget, JointSpace, MotionQuery, SpaceInfo, make_planner
from tamp.motion.audit import path_touches
from tamp.motion.planners.base import MIN_RANGE
from tamp.motion.planners.neighbours import backend, kd_tree_class
from tamp.motion.planners.tree import Tree
from tamp.motion.scenes import SCENES, Scene
from tamp.motion.space import METRICS
from tamp.words import plural

RESOLUTION = 0.02
OURS_VS_OMPL = {"rrt-connect": "RRTConnect", "rrt": "RRT", "goal-bias-rrt": "RRT", "rrt-star": "RRTstar"}
OMPL_PLANNERS = ("RRT", "RRTConnect", "RRTstar")
OMPL_GOAL_BIAS = {"RRT": 0.05, "RRTstar": 0.05}  # OMPL's defaults; RRTConnect has none


def goal_bias(tamp_planner: str) -> float | None:
    """A tamp planner's goal bias (None: it has none)."""
    return make_planner(tamp_planner).params.get("goal_bias")


def ompl_label(name: str, bias: float | None) -> str:
    """How an OMPL planner run at a goal bias is named in the report: ``RRT(bias 0.05)``."""
    return name if bias is None else f"{name}(bias {bias:g})"


def ompl_runs(ompl_planners: list[str], tamp_planners: list[str]) -> list[tuple[str, float | None]]:
    """(OMPL planner, goal bias) to run: once per bias of the tamp planners compared with it.

    An OMPL planner with no tamp counterpart in the run keeps OMPL's own default bias.
    """
    out: list[tuple[str, float | None]] = []
    for name in ompl_planners:
        if name not in OMPL_GOAL_BIAS:
            out.append((name, None))
            continue
        biases = [goal_bias(p) for p in tamp_planners if OURS_VS_OMPL.get(p) == name]
        for bias in dict.fromkeys(biases or [OMPL_GOAL_BIAS[name]]):
            out.append((name, bias))
    return out


@dataclass
class Record:
    scene: str
    library: str
    planner: str
    seed: int
    solved: bool
    time_s: float  # to the first solution (or the time used, unsolved)
    nodes: int
    checks: int
    length: float | None  # in the run's metric, after shortcutting / simplification
    length_raw: float | None  # before
    touches: bool | None = None  # the returned path touches something in the audit (None: not audited)
    extra: dict = field(default_factory=dict)


def torus_length(path: np.ndarray, metric: str) -> float:
    d = np.diff(path, axis=0)
    d = (d + math.pi) % (2 * math.pi) - math.pi
    return float(np.abs(d).sum()) if metric == "l1" else float(np.sqrt((d * d).sum(axis=1)).sum())


def default_step(scene: Scene) -> float:
    """0.2 x the sum of the joints' extents (pi each): OMPL's default range for the same joints."""
    return 0.2 * math.pi * scene.links


# --- the checker itself ------------------------------------------------------

def check_costs(scene: Scene, step: float, metric: str, rng: np.random.Generator, repeats: int = 3) -> dict:
    """Microseconds per configuration: ``is_valid`` on free / uniform samples, and inside ``check_motion``."""
    world = scene.world
    uniform = rng.uniform(-math.pi, math.pi, (4000, scene.links))
    free = [q.tolist() for q in uniform if world.is_valid(q)]

    def per_call(rows) -> float:
        out = []
        for _ in range(repeats):
            t = time.perf_counter()
            for q in rows:
                world.is_valid(q)
            out.append((time.perf_counter() - t) / max(1, len(rows)) * 1e6)
        return statistics.median(out)

    si = SpaceInfo(JointSpace.for_arm(world.arm, metric), world, RESOLUTION)
    motions = []
    for q in free[:300]:
        b = si.space.steer(np.array(q), rng.uniform(-math.pi, math.pi, scene.links), step)[0]
        motions.append((np.array(q), b))
    batched = []
    for _ in range(repeats):
        si.checks = 0
        t = time.perf_counter()
        for a, b in motions:
            si.check_motion(a, b)
        batched.append((time.perf_counter() - t) / max(1, si.checks) * 1e6)
    free_motion = []  # configurations of motions that are entirely free: the cost the targets are about
    fm = [(a, b) for a, b in motions if si.check_motion(a, b)]
    for _ in range(repeats):
        si.checks = 0
        t = time.perf_counter()
        for a, b in fm:
            si.check_motion(a, b)
        free_motion.append((time.perf_counter() - t) / max(1, si.checks) * 1e6)
    return {"free_fraction": len(free) / len(uniform), "is_valid_free_us": per_call(free),
            "is_valid_uniform_us": per_call([q.tolist() for q in uniform]),
            "check_motion_us": statistics.median(batched),
            "check_motion_free_us": statistics.median(free_motion) if fm else None,
            "free_motions": len(fm), "motions": len(motions)}


def bias_note(runs: list[tuple[str, float | None]], tamp_planners: list[str]) -> str:
    """The header's words for the goal bias set on each OMPL run, and whose it is."""
    out = []
    for name, bias in runs:
        if bias is None:
            continue
        same = [p for p in tamp_planners if OURS_VS_OMPL.get(p) == name and goal_bias(p) == bias]
        out.append(f"; OMPL {name} goal bias set to {bias:g} " + (f"(tamp {', '.join(same)}'s)" if same
                                                                   else "(OMPL's default)"))
    return "".join(out)


# --- tamp ----------------------------------------------------------------------

def _plan(scene: Scene, name: str, seed: int, step: float, metric: str, budget: Budget):
    si = SpaceInfo(JointSpace.for_arm(scene.world.arm, metric), scene.world, RESOLUTION)
    params = {"range": step}
    if name == "rrt-star":
        params.update(max_iterations=10_000_000, stop_at_first=True)
    return si, make_planner(name, **params).plan(MotionQuery(si, scene.start, scene.goal), budget,
                                                 np.random.default_rng(seed))


def run_ours(scene: Scene, name: str, seed: int, step: float, metric: str, budget_s: float,
             audit: float | None) -> Record:
    world = scene.world
    si, res = _plan(scene, name, seed, step, metric, Budget(max_seconds=budget_s))
    t = res.first_seconds if res else res.seconds
    rec = Record(scene.name, "tamp", name, seed, bool(res), t, res.nodes, res.checks,
                 res.length, res.length_raw,
                 extra={"plan_s": res.seconds, "certify_s": res.verify_seconds, "smooth_s": res.smooth_seconds,
                        "smooth_checks": res.smooth_checks, "iterations": res.iterations})
    if res:
        rec.extra.update(certify_vs_fine(si, res.path))
        if audit:
            rec.touches = path_touches(world, res.path, audit)
    return rec


FREE_NN = " (free NN)"  # the label's suffix of a run whose nearest-neighbour answers were replayed
NN_CALLS = ("nearest", "nearest_of", "nearest_ahead", "near")  # a Tree's neighbour queries


@contextmanager
def _tree_queries(wrap):
    """Tree's neighbour queries replaced by ``wrap(name, method)`` for the block, then put back."""
    saved = {n: getattr(Tree, n) for n in NN_CALLS}
    try:
        for n, f in saved.items():
            setattr(Tree, n, wrap(n, f))
        yield
    finally:
        for n, f in saved.items():
            setattr(Tree, n, f)


def run_free_nn(scene: Scene, name: str, seed: int, step: float, metric: str, iterations: int) -> Record:
    """The same solve with every nearest-neighbour answer replayed from a first run of it: what it would cost
    with a neighbour structure that costs nothing, a bound on what any faster one could give (--free-nn).

    Both runs are held to ``iterations``, the timed run's (``run_ours``), so they are that run: the first
    records the answers of the outermost queries (one query may make another), untimed; the timed replay
    must build the same tree (else this raises)."""
    log: list = []
    depth = [0]

    def record(_name, f):
        def query(self, *a, **k):
            depth[0] += 1
            try:
                answer = f(self, *a, **k)
            finally:
                depth[0] -= 1
            if not depth[0]:
                log.append(answer)
            return answer
        return query

    with _tree_queries(record):
        _, first = _plan(scene, name, seed, step, metric, Budget(max_iterations=iterations, max_seconds=math.inf))
    answers = iter(log)

    def replay(_name, _f):
        return lambda self, *a, **k: next(answers)

    with _tree_queries(replay):
        _, res = _plan(scene, name, seed, step, metric, Budget(max_iterations=first.iterations,
                                                              max_seconds=math.inf))
    if (res.iterations, res.nodes, bool(res)) != (first.iterations, first.nodes, bool(first)):
        raise RuntimeError(f"{scene.name} {name} seed {seed}: the replayed run built another tree")
    t = res.first_seconds if res else res.seconds
    return Record(scene.name, "tamp", name + FREE_NN, seed, bool(res), t, res.nodes, res.checks, res.length,
                  res.length_raw, extra={"plan_s": res.seconds, "iterations": res.iterations,
                                         "queries_replayed": len(log)})


def certify_vs_fine(si: SpaceInfo, path: np.ndarray, repeats: int = 5) -> dict:
    """Seconds to certify a path whole vs to check it at resolution / 4 (the former guarantee).

    The minimum of interleaved repeats: a sub-millisecond call that is preempted on a shared
    machine comes out a whole time slice (~8 ms) slower, and only ever slower.
    """
    cert, fine = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        si.certify_path(path)
        cert.append(time.perf_counter() - t)
        t = time.perf_counter()
        si.check_path(path, si.resolution / 4)
        fine.append(time.perf_counter() - t)
    return {"certify_path_s": min(cert), "fine_check_path_s": min(fine)}


# --- OMPL ----------------------------------------------------------------------

def ompl_seed(seed: int) -> int:
    """OMPL's seed for the benchmark's seed: OMPL ignores 0 (the generator stays where it was, and seed 0's
    run came out as seed 1's), so seeds 0..N-1 go to OMPL as 1..N, all distinct and all taken."""
    return seed + 1


def run_ompl(scene: Scene, name: str, seed: int, step: float, budget_s: float, audit: float | None,
             bias: float | None = None) -> Record:
    """One OMPL solve (``bias``: the goal bias set on RRT / RRTstar); every OMPL object lives and dies here."""
    from ompl import base as ob, geometric as og, util as ou

    ou.RNG.setSeed(ompl_seed(seed))
    world = scene.world
    n = scene.links
    space = ob.CompoundStateSpace()
    for _ in range(n):
        space.addSubspace(ob.SO2StateSpace(), 1.0)
    ss = og.SimpleSetup(space)
    count = [0]
    is_valid = world.is_valid

    def valid(s) -> bool:
        count[0] += 1
        return is_valid([s[i].value for i in range(n)])

    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(RESOLUTION / math.pi)  # of each SO(2)'s extent: 0.02 rad per joint
    start, goal = space.allocState(), space.allocState()
    for st, q in ((start, scene.start), (goal, scene.goal)):
        for i in range(n):
            st[i].value = float(q[i])
    ss.setStartAndGoalStates(start, goal)
    planner = getattr(og, name)(si)
    planner.setRange(step)
    if bias is not None:
        planner.setGoalBias(bias)
    ss.setPlanner(planner)
    if name == "RRTstar":  # stop at the first solution with OMPL's own cost threshold, not a Python callback
        objective = ob.PathLengthOptimizationObjective(si)
        objective.setCostThreshold(ob.Cost(math.inf))
        ss.setOptimizationObjective(objective)
    ss.setup()
    t0 = time.perf_counter()
    status = ss.solve(ob.timedPlannerTerminationCondition(budget_s))
    elapsed = time.perf_counter() - t0
    solved = bool(ss.haveExactSolutionPath())
    data = ob.PlannerData(si)
    ss.getPlannerData(data)

    def states(path) -> np.ndarray:
        return np.array([[path.getState(k)[i].value for i in range(n)] for k in range(path.getStateCount())])

    raw = states(ss.getSolutionPath()) if solved else None
    rec = Record(scene.name, "ompl", ompl_label(name, bias), seed, solved, elapsed, data.numVertices(), count[0], None,
                 torus_length(raw, "l1") if solved else None, extra={"status": str(status)})
    if solved:
        t1 = time.perf_counter()
        ss.simplifySolution()
        rec.extra["smooth_s"] = time.perf_counter() - t1
        simple = states(ss.getSolutionPath())
        rec.length = torus_length(simple, "l1")
        if audit:
            rec.touches = path_touches(world, simple, audit)
            rec.extra["raw_touches"] = path_touches(world, raw, audit)
    return rec


# --- summary -------------------------------------------------------------------

def summarize(records: list[Record]) -> list[dict]:
    groups: dict[tuple[str, str, str], list[Record]] = {}
    for r in records:
        groups.setdefault((r.scene, r.library, r.planner), []).append(r)
    rows = []
    for (scene, lib, name), rs in groups.items():
        ok = [r for r in rs if r.solved]

        def med(values):
            values = [v for v in values if v is not None]
            return statistics.median(values) if values else None

        audited = [r for r in ok if r.touches is not None]
        rows.append({
            "scene": scene, "library": lib, "planner": name, "runs": len(rs), "solved": len(ok),
            "median_time_s": med([r.time_s for r in rs]), "median_nodes": med([r.nodes for r in rs]),
            "median_checks": med([r.checks for r in rs]),
            "median_us_per_check": med([r.time_s / r.checks * 1e6 for r in rs if r.checks]),
            "median_length_raw": med([r.length_raw for r in ok]), "median_length": med([r.length for r in ok]),
            "touching_paths": sum(bool(r.touches) for r in audited) if audited else None, "audited": len(audited),
            "median_certify_s": med([r.extra.get("certify_path_s") for r in ok]),
            "median_fine_check_s": med([r.extra.get("fine_check_path_s") for r in ok]),
        })
    return rows


def mostly_solved(row: dict) -> bool:
    """More than half the runs solved: only then is the median a solved run's time (with half, an even
    count's median averages in a run stopped at the budget)."""
    return 2 * row["solved"] > row["runs"]


def ratios(rows: list[dict]) -> dict[str, dict[str, dict]]:
    """Per scene: tamp planner's median time / its OMPL counterpart's, both from this run.

    A ratio only means something when more than half the runs of one side
    solved (else both medians are the budget): ``meaningful`` says so. When
    only one side mostly solved, the other's median is the budget and the
    ratio a bound: ``bound`` says so (OMPL's RRT at goal bias 0 stops only at
    a state within its goal's threshold, machine epsilon, so it hardly ever
    solves; tamp's ``rrt`` joins a goal within ``range`` by a checked motion).
    """
    by = {(r["scene"], r["library"], r["planner"]): r for r in rows}
    out: dict[str, dict[str, dict]] = {}
    for scene in dict.fromkeys(r["scene"] for r in rows):
        for ours, name, label in ((o, n, o + tail) for o, n in OURS_VS_OMPL.items() for tail in ("", FREE_NN)):
            theirs = ompl_label(name, goal_bias(ours) if name in OMPL_GOAL_BIAS else None)
            a, b = by.get((scene, "tamp", label)), by.get((scene, "ompl", theirs))
            if a and b and b["median_time_s"]:
                out.setdefault(scene, {})[f"{label}/{theirs}"] = {
                    "ratio": a["median_time_s"] / b["median_time_s"],
                    "solved": f"{a['solved']}/{a['runs']} vs {b['solved']}/{b['runs']}",
                    "meaningful": mostly_solved(a) or mostly_solved(b),
                    "bound": mostly_solved(a) != mostly_solved(b),
                    "tamp_mostly_solved": mostly_solved(a)}
    return out


def print_report(rows: list[dict], ratio: dict, costs: dict, metric: str) -> None:
    def f(v, scale=1.0, digits=2):
        return "-" if v is None else f"{v * scale:.{digits}f}"

    head = ("scene", "library", "planner", "solved", "ms", "nodes", "checks", "us/check", "len raw", "len",
            "touching", "certify ms", "fine ms")
    print(" | ".join(head))
    for r in rows:
        touching = "-" if r["touching_paths"] is None else f"{r['touching_paths']}/{r['audited']}"
        print(" | ".join((r["scene"], r["library"], r["planner"], f"{r['solved']}/{r['runs']}",
                          f(r["median_time_s"], 1e3), f(r["median_nodes"], digits=0), f(r["median_checks"], digits=0),
                          f(r["median_us_per_check"]), f(r["median_length_raw"]), f(r["median_length"]), touching,
                          f(r["median_certify_s"], 1e3), f(r["median_fine_check_s"], 1e3))))
    print(f"(lengths: {metric} on the torus, rad; ms: median time to the first solution)")
    for scene, c in costs.items():
        print(f"{scene}: free fraction {c['free_fraction']:.3f}; us per configuration: is_valid free "
              f"{c['is_valid_free_us']:.2f}, uniform {c['is_valid_uniform_us']:.2f}, in check_motion "
              f"{c['check_motion_us']:.2f}, in free check_motion {f(c['check_motion_free_us'])}")
    for scene, rs in ratio.items():
        print(f"{scene}: tamp / OMPL median time " + ", ".join(f"{k} {ratio_text(v)}" for k, v in rs.items()))


def ratio_text(v: dict) -> str:
    """A ratio as a reader should take it: a number, a bound (and which way), or none when both sides mostly failed.

    The mostly unsolved side's median is the budget, below its true time: when
    that is OMPL's, tamp / OMPL can only be smaller than printed (at most); when
    it is tamp's, only larger (at least).
    """
    if not v["meaningful"]:
        return f"- (both mostly unsolved, {v['solved']}: not a ratio)"
    r = v["ratio"]
    number = f"{r:.2f}" if r >= 0.1 else f"{r:.2g}"
    if not v["bound"]:
        return f"{number} (solved {v['solved']})"
    tamp_solved = v["tamp_mostly_solved"]
    return (f"{'at most' if tamp_solved else 'at least'} {number} (solved {v['solved']}: "
            f"{'OMPL' if tamp_solved else 'tamp'} mostly unsolved, its median is the budget)")


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 epilog="Columns: ms = median time to the first solution (unsolved runs count "
                                        "with the time used); us/check = that time / checks; len raw / len = "
                                        "path length before / after shortcutting (OMPL: simplifySolution) in "
                                        "the run's metric; touching = returned paths that touch something in "
                                        "the independent audit (--audit); certify ms / fine ms = tamp's time to "
                                        "certify its returned path vs to check it at resolution / 4 (each the "
                                        "minimum of 5 interleaved repeats, median over the solved runs).")
    ap.add_argument("--scene", nargs="+", default=["report"], metavar="NAME",
                    help=f"scenes to run: {', '.join(SCENES)}, or all (default: report)")
    ap.add_argument("--runs", type=positive(int), default=20, help="seeds 0..RUNS-1 (default %(default)s)")
    # OMPL's deadline overflows past ~1e6 s (its solves then "fail" at once); a step below 1e-3 rad takes the
    # planner's own refusal (MIN_RANGE; a traceback mid-run)
    ap.add_argument("--budget", type=positive(float, "seconds", at_most=1e6), default=2.0,
                    help="seconds per solve, at most 1e6 (default %(default)s)")
    ap.add_argument("--metric", choices=METRICS, default="l1",
                    help="metric of the step (range) and of lengths, for both libraries (default %(default)s; "
                         "OMPL only steps in l1, so euclidean is for tamp alone and needs --no-ompl)")
    ap.add_argument("--range", type=positive(float, "radians", at_least=MIN_RANGE), default=None,
                    help="step for both libraries, in --metric (default 0.2 x the sum of the joints' extents)")
    ap.add_argument("--planners", nargs="*", default=sorted(PLANNERS), metavar="NAME",
                    help=f"tamp planners (default: all of {', '.join(sorted(PLANNERS))})")
    ap.add_argument("--ompl-planners", nargs="*", default=None, metavar="NAME",
                    help=f"OMPL planners (default: {' '.join(OMPL_PLANNERS)})")
    ap.add_argument("--no-ompl", action="store_true", help="run tamp's planners only")
    ap.add_argument("--audit", type=positive(float, "radians"), default=None, metavar="RES",
                    help="re-check every returned path at RES rad with the independent geometry (e.g. 0.001)")
    ap.add_argument("--free-nn", action="store_true",
                    help="also run each tamp planner again per seed with its nearest-neighbour answers replayed "
                         "from a first run (rows 'NAME (free NN)'): the time with a neighbour structure that "
                         "costs nothing, a bound on what a faster one could give")
    ap.add_argument("--json", metavar="FILE", help="write every run's record and the summary to FILE")
    args = ap.parse_args(argv)
    check_output(ap, "--json", args.json)
    if args.no_ompl and args.ompl_planners:
        ap.error("--no-ompl runs tamp's planners only: drop --ompl-planners, or --no-ompl")
    if args.ompl_planners is None:
        args.ompl_planners = [] if args.no_ompl else list(OMPL_PLANNERS)
    for flag, names in (("--scene", args.scene), ("--planners", args.planners),
                        ("--ompl-planners", args.ompl_planners)):
        refuse_twice(ap, flag, names)
    scenes = list(SCENES) if "all" in args.scene else args.scene
    unknown = [s for s in scenes if s not in SCENES]
    if unknown:
        ap.error(f"unknown scene {', '.join(unknown)} (choose from {', '.join(SCENES)}, or all)")
    args.scene = scenes
    bad = [p for p in args.planners if p not in PLANNERS]
    if bad:
        ap.error(f"unknown tamp planner {', '.join(bad)} (choose from {', '.join(sorted(PLANNERS))})")
    bad = [p for p in args.ompl_planners if p not in OMPL_PLANNERS]
    if bad:
        ap.error(f"unsupported OMPL planner {', '.join(bad)} (choose from {', '.join(OMPL_PLANNERS)})")
    if not args.planners and (args.no_ompl or not args.ompl_planners):
        ap.error("nothing to run: give --planners and/or --ompl-planners")
    if args.metric != "l1" and not args.no_ompl and args.ompl_planners:
        ap.error("OMPL steps and measures in l1 only: use --metric l1, or --no-ompl")
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    nn_backend = backend()
    have_ompl = not args.no_ompl and bool(args.ompl_planners)
    note = ""
    if have_ompl:
        try:
            from ompl import util as ou
        except ImportError:
            have_ompl, note = False, "ompl is not installed: running tamp's planners only (pip install 'tamp[bench]')"
            print(note, file=sys.stderr)
        else:
            ou.setLogLevel(ou.LogLevel.LOG_NONE)  # reseeding logs an error each time, though it does reseed (a seed > 0)
    kd_tree_class()  # scipy.spatial's one-time import (~0.25 s) outside the timed solves, as OMPL's own import is
    runs = ompl_runs(args.ompl_planners, args.planners) if have_ompl else []
    records: list[Record] = []
    costs: dict[str, dict] = {}
    steps: dict[str, float] = {}
    interrupted = False
    try:
        for scene_name in args.scene:
            scene = SCENES[scene_name]()
            step = args.range if args.range is not None else default_step(scene)
            steps[scene_name] = step
            costs[scene_name] = check_costs(scene, step, args.metric, np.random.default_rng(0))
            for seed in range(args.runs):  # seeds outermost: load drifts over both libraries alike
                for name in args.planners:
                    records.append(run_ours(scene, name, seed, step, args.metric, args.budget, args.audit))
                    if args.free_nn:
                        records.append(run_free_nn(scene, name, seed, step, args.metric,
                                                   records[-1].extra["iterations"]))
                for name, bias in runs:
                    records.append(run_ompl(scene, name, seed, step, args.budget, args.audit, bias))
    except KeyboardInterrupt:  # report what has run (a half-run scene's seeds are fewer: said below)
        interrupted = True
        costs = {k: v for k, v in costs.items() if k in steps}
    rows = summarize(records)
    ratio = ratios(rows)
    seeds = plural(args.runs, "seed")
    if runs:
        fairness = (f"same checker for both: World.is_valid (OMPL's state validity checker; tamp also batches with "
                    f"World.first_invalid, certifies with World.uncertified and makes its single checks through "
                    f"World.trusted_is_valid, the same code without the input check); motions checked every {RESOLUTION} "
                    f"rad per joint by both; step (range) in {args.metric}, set on both: "
                    + ", ".join(f"{s} {v:.4f}" for s, v in steps.items()) + f"; {seeds}, each run by every planner of both libraries in turn"
                    + bias_note(runs, args.planners))
    else:
        fairness = (f"tamp's planners only (no OMPL run); motions checked every {RESOLUTION} rad per joint; step "
                    f"(range) in {args.metric}: " + ", ".join(f"{s} {v:.4f}" for s, v in steps.items())
                    + f"; {seeds}")
    planned = len(args.scene) * args.runs * (len(args.planners) * (2 if args.free_nn else 1) + len(runs))
    if interrupted:
        reached = {(r.scene, r.library, r.planner) for r in records}
        missing = [f"{s} {lib} {p}" for s in args.scene for lib, p in
                   [("tamp", p + tail) for p in args.planners for tail in ("", FREE_NN)[:1 + args.free_nn]]
                   + [("ompl", ompl_label(n, b)) for n, b in runs]
                   if (s, lib, p) not in reached]
        stopped = Stop.line(f": {len(records)} of {plural(planned, 'run')} finished; the figures printed cover "
                            "those (each row's 'solved' says of how many)"
                            + (f"; never reached: {', '.join(missing)}" if missing else ""))
    print(fairness)
    print(f"tamp's nearest neighbours: {nn_backend}")
    print_report(rows, ratio, costs, args.metric)
    if args.json:
        write_json(args.json, {"scenes": {s: SCENES[s]().about for s in args.scene}, "resolution": RESOLUTION,
                               "metric": args.metric, "steps": steps, "budget_s": args.budget, "runs": args.runs,
                               "ompl": have_ompl, "note": note, "fairness": fairness, "check_costs": costs,
                               "nearest_neighbours": nn_backend,
                               "summary": rows, "ratios_tamp_over_ompl": ratio, "interrupted": interrupted,
                               "runs_planned": planned, "runs_finished": len(records),
                               "records": [asdict(r) for r in records]})
    if interrupted:  # last, on stderr as every script's: the figures above are what finished
        print(stopped, file=sys.stderr)
        return Stop.code()
    return 0


if __name__ == "__main__":
    run_main(main)
