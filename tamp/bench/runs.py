"""One run of a benchmark: the whole solve, or one motion query, with one planner and one seed.

``run_job(spec, job)`` is what a worker process or a Dask worker executes.
It loads the problem from the texts in ``spec`` once per process (cached),
and builds everything a run mutates afresh, so runs are independent of
each other and of the order (and the thread) they run in.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any

import numpy as np

from tamp.errors import TampError
from tamp.lang.load import load_texts
from tamp.lang.model import Domain, Problem
from tamp.motion import ArmSpec, Budget, JointSpace, MotionQuery, MotionResult, World, make_planner, space_info
from tamp.motion.world import WorldState
from tamp.outcome import Status
from tamp.refine.check import check_solution
from tamp.refine.loop import Refinement, Refiner
from tamp.refine.model import PlannerSettings, Scene
from tamp.refine.records import MotionRecord
from tamp.refine.scene import load_with_scene
from tamp.refine.solution import solution_json
from tamp.task.solve import TaskPlanner

from tamp.bench.model import MOTION, OMPL, SOLVE, TAMP, BenchSpec, Job, ProblemFiles, RunRecord


class CheckRefused(RuntimeError):
    """A refined solution failed the independent checker: a bug in tamp, never a benchmark result."""


@dataclass(frozen=True)
class MotionCase:
    """One motion query as values: the arm, the world it plans in, start, goals and budget."""

    label: str  # what the motion is, in words
    arm: ArmSpec
    world: WorldState
    start: tuple[float, ...]
    goals: tuple[tuple[float, ...], ...]
    resolution: float = 0.02
    iterations: int | None = 5000
    seconds: float | None = None

    def build(self) -> tuple[World, MotionQuery]:
        """A fresh world and query (a world is mutable and not thread-safe: one per run)."""
        world = World.from_state(self.arm, self.world)
        return world, MotionQuery(space_info(world, self.resolution), np.array(self.start), np.array(self.goals))

    def budget(self) -> Budget:
        return Budget(self.iterations, self.seconds)


@dataclass(frozen=True)
class Prepared:
    """A benchmark's problem, loaded and checked; for a motion benchmark, its motion query too."""

    domain: Domain
    problem: Problem
    scene: Scene
    case: MotionCase | None = None


def load_files(files: ProblemFiles) -> tuple[Domain, Problem, Scene | None]:
    """Domain, problem and scene from the files' texts; every error of the files at once (``TampError``)."""
    domain, problem = load_texts(files.domain_text, files.domain_file, files.problem_text, files.problem_file)
    return domain, problem, load_with_scene(domain, problem)


@lru_cache(maxsize=8)
def prepare(spec: BenchSpec) -> Prepared:
    """Load once per process; raises ``TampError`` for a problem there is nothing to benchmark in."""
    domain, problem, scene = load_files(spec.files)
    if scene is None:
        raise TampError(f"{spec.files.problem_file}: the problem has no scene, so there is no motion to benchmark",
                        "benchmark a problem with a 'scene:' section (tamp run times the task level alone)")
    case = first_carry(domain, problem, scene) if spec.mode == MOTION else None
    prep = Prepared(domain, problem, scene, case)
    if spec.mode == SOLVE:  # one untimed solve: the first in a process pays for lazy imports and caches
        solve_once(prep, scene.planner.name, 0)
    return prep


def settings_for(scene: Scene, planner: str, seed: int) -> PlannerSettings:
    """The scene's settings with another planner and seed (the scene's parameters belong to its own planner)."""
    params = scene.planner.params if planner == scene.planner.name else ()
    return replace(scene.planner, name=planner, seed=seed, params=params)


def run_job(spec: BenchSpec, job: Job, ompl_seconds: float = 10.0) -> RunRecord:
    """One run; the entry point of workers. A Ctrl-C in the middle raises ``KeyboardInterrupt``."""
    prep = prepare(spec)
    if spec.mode == SOLVE:
        return solve_once(prep, job.planner, job.seed)
    assert prep.case is not None
    if job.library == OMPL:
        from tamp.bench.ompl import ompl_record

        return ompl_record(prep.case, job.planner, job.seed, ompl_seconds)
    return motion_record(prep.case, job.planner, settings_for(prep.scene, job.planner, job.seed))


# --- the whole solve ---------------------------------------------------------------


def solve_once(prep: Prepared, planner: str, seed: int) -> RunRecord:
    """What ``tamp run`` does after reading the files: task graph, refinement, independent check."""
    domain, problem, scene = prep.domain, prep.problem, prep.scene
    t0 = time.perf_counter()
    task = TaskPlanner(domain, problem)
    t1 = time.perf_counter()
    refiner = _Recorder(task, scene, settings_for(scene, planner, seed))
    ref = refiner.run()
    t2 = time.perf_counter()
    if ref.status is Status.INTERRUPTED:  # the loop keeps a Ctrl-C's partial result; a benchmark drops the run
        raise KeyboardInterrupt
    verdict = check_solution(domain, problem, scene, solution_json(domain, problem, scene, ref)) if ref else None
    t3 = time.perf_counter()
    if ref and not verdict:
        raise CheckRefused(f"{problem.name}, {planner}, seed {seed}: the refined solution failed the independent "
                           f"check: {verdict.violation.message}")
    return RunRecord(TAMP, planner, seed, ref.status.value, bool(ref), t3 - t0,
                     nodes=sum(m.nodes for m in ref.motions), checks=sum(m.checks for m in ref.motions),
                     length=round(sum(m.length or 0.0 for m in ref.motions), 9) if ref else None,
                     task_plans=len(ref.attempts), motions=len(ref.motions), planned=ref.planned,
                     planned_nodes=refiner.nodes, planned_checks=refiner.checks,
                     task_s=t1 - t0, refine_s=t2 - t1, check_s=t3 - t2)


# --- one motion query ------------------------------------------------------------------


class _Recorder(Refiner):
    """A refiner that remembers the query behind every motion record and sums what it planned."""

    def __init__(self, *args: Any) -> None:
        super().__init__(*args)
        self.queries: dict[int, tuple[tuple[float, ...], np.ndarray, WorldState]] = {}
        self.nodes = self.checks = 0  # every motion planned (failed ones too), cache answers not twice

    def motion(self, geo, goals, world, **kw) -> MotionRecord:  # type: ignore[override]
        rec = super().motion(geo, goals, world, **kw)
        self.queries[id(rec)] = (geo.q, np.array(goals, dtype=float), world.snapshot())
        if not rec.cached:
            self.nodes += rec.nodes
            self.checks += rec.checks
        return rec


def first_carry(domain: Domain, problem: Problem, scene: Scene) -> MotionCase:
    """The problem's motion query: the first carry in the plan the scene's planner and seed refine.

    That is the report's measurement (one motion holding a block, from where
    it was grasped to every IK branch of where it goes), in the world that
    motion really plans in (obstacles, the other objects resting), with the
    scene's per-motion budget. A plan without a carry gives its first motion.
    """
    refiner = _Recorder(TaskPlanner(domain, problem), scene, scene.planner)
    ref: Refinement = refiner.run()
    if not ref or not ref.motions:
        raise TampError(f"{scene.file or problem.name}: the scene's own planner refines no plan "
                        f"({ref.reason or ref.status.value}): there is no motion query to benchmark",
                        "drop --motion-only to benchmark the whole solve")
    rec = next((m for m in ref.motions if m.holding is not None), ref.motions[0])
    q, goals, world = refiner.queries[id(rec)]
    s = scene.planner
    what = f"holding '{rec.holding}'" if rec.holding else "empty"
    label = f"step {rec.step} {rec.label}: the {rec.role} motion, {what}, to {rec.goal or 'its goal'}"
    return MotionCase(label, scene.arm, world, tuple(q), tuple(tuple(float(v) for v in g) for g in goals),
                      s.resolution, s.iterations, s.seconds)


def plan_case(case: MotionCase, planner: str, params: dict[str, Any], seed: int) -> tuple[World, MotionResult]:
    """tamp's planner on the query, with the generator ``default_rng(seed)``."""
    world, query = case.build()
    result = make_planner(planner, **params).plan(query, case.budget(), np.random.default_rng(seed))
    return world, result


def motion_record(case: MotionCase, planner: str, settings: PlannerSettings) -> RunRecord:
    _world, res = plan_case(case, planner, dict(settings.params), settings.seed)
    return RunRecord(TAMP, planner, settings.seed, res.status.value, bool(res),
                     res.first_seconds if res and res.first_seconds is not None else res.seconds,
                     nodes=res.nodes, checks=res.checks, length=round(res.length, 9) if res else None)


def joint_space(case: MotionCase) -> JointSpace:
    return JointSpace.for_arm(case.arm)
