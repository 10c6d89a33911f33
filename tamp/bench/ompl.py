"""OMPL's planners on a tamp motion query, with tamp's own checker (the ``[bench]`` extra).

The state space is one OMPL subspace per joint: ``SO2StateSpace`` for a
continuous joint, a bounded ``RealVectorStateSpace(1)`` otherwise (weights
1, so OMPL's distance is the L1 sum of joint distances). The validity checker
is the query's ``World.is_valid`` (a Python function, so both libraries pay
the same crossing per check), at the query's resolution per joint. Every
goal configuration goes into one ``GoalStates``. Every OMPL object lives
and dies inside ``ompl_solve`` (nanobind warns of leaks at exit otherwise).
SO(2) states must lie in [-pi, pi) (a goal at +pi fails ``satisfiesBounds``
and RRTConnect then finds nothing). ``ou.RNG.setSeed`` reseeds although it
logs that it cannot, but it ignores 0: a run with seed s seeds OMPL with
s + 1, so that every run is reproducible whatever ran before it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from tamp.errors import TampError
from tamp.outcome import Status

from tamp.bench.model import OMPL, OMPL_PLANNERS, RunRecord
from tamp.bench.runs import MotionCase, joint_space


@dataclass
class OmplRun:
    """What one OMPL solve gave: paths as (k, N) arrays in tamp's angles."""

    planner: str
    seed: int
    solved: bool
    seconds: float  # solve() until its termination condition
    nodes: int  # vertices of the planner data
    checks: int  # validity-checker calls
    raw: np.ndarray | None  # the path solve() returned
    simplified: np.ndarray | None  # after simplifySolution (None when not asked for)
    smooth_seconds: float
    status: str


def available() -> bool:
    try:
        import ompl  # noqa: F401
    except ImportError:
        return False
    return True


def require() -> None:
    if not available():
        raise TampError("--compare-ompl needs OMPL, which is not installed", "pip install 'tamp[bench]'")


def ompl_solve(case: MotionCase, name: str, seed: int, seconds: float, *, first_only: bool = True,
               simplify: bool = True) -> OmplRun:
    """One OMPL solve of ``case``; for RRTstar with ``first_only``, stopped at its first finite cost."""
    from ompl import base as ob, geometric as og, util as ou

    if name not in OMPL_PLANNERS:
        raise TampError(f"unknown OMPL planner {name!r}", f"choose from {', '.join(OMPL_PLANNERS)}")
    ou.setLogLevel(ou.LogLevel.LOG_NONE)  # reseeding logs an error each time, though it does reseed
    ou.RNG.setSeed(seed + 1)  # OMPL ignores seed 0 (and goes on with whatever sequence it was in)
    world, _query = case.build()
    space = _space(ob, case)
    ss = og.SimpleSetup(space)
    count = [0]

    def valid(s) -> bool:
        count[0] += 1
        try:
            q = [s[i].value if i in so2 else s[i][0] for i in range(dof)]
        except AttributeError:  # seen in fresh worker processes, inside simplifySolution: a sub-state wrapped
            raise TampError("OMPL handed the validity checker a state its Python bindings could not read "
                            "(a sub-state wrapped as a bare CompoundState)",
                            "a known flake of OMPL's bindings in fresh worker processes: run the OMPL "
                            "comparison with --jobs 1") from None
        return world.is_valid(q)

    dof, so2 = case.arm.dof, {i for i, lim in enumerate(_limits(case)) if lim is None}
    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(case.resolution / _max_joint_extent(case))
    ss.setStartState(_state(space, case.start, so2))
    goal = ob.GoalStates(si)
    for g in case.goals:
        goal.addState(_state(space, g, so2))
    ss.setGoal(goal)
    planner = getattr(og, name)(si)
    ss.setPlanner(planner)
    if first_only and name == "RRTstar":
        # Stop at the first solution with OMPL's own check (the objective satisfied: any finite cost), not a
        # Python termination callback (~8 % slower). Set before setup(), which hands the planner its objective.
        objective = ob.PathLengthOptimizationObjective(si)
        objective.setCostThreshold(ob.Cost(math.inf))
        ss.setOptimizationObjective(objective)
    ss.setup()
    ptc = ob.timedPlannerTerminationCondition(seconds)
    t0 = time.perf_counter()
    status = ss.solve(ptc)
    elapsed = time.perf_counter() - t0
    solved = bool(ss.haveExactSolutionPath())
    data = ob.PlannerData(si)
    ss.getPlannerData(data)
    nodes, checks = data.numVertices(), count[0]
    raw = _states(ss.getSolutionPath(), dof, so2) if solved else None
    t1 = time.perf_counter()
    simple = None
    if solved and simplify:
        ss.simplifySolution()
        simple = _states(ss.getSolutionPath(), dof, so2)
    return OmplRun(name, seed, solved, elapsed, nodes, checks, raw, simple, time.perf_counter() - t1, str(status))


def ompl_record(case: MotionCase, name: str, seed: int, seconds: float) -> RunRecord:
    """OMPL's run as a benchmark record: time to the first solution, length after simplification."""
    run = ompl_solve(case, name, seed, seconds)
    length = None
    if run.solved:
        length = round(joint_space(case).path_length(run.simplified), 9)
    status = Status.SOLVED if run.solved else Status.TIME_BUDGET
    return RunRecord(OMPL, name, seed, status.value, run.solved, run.seconds, nodes=run.nodes, checks=run.checks,
                     length=length)


def _limits(case: MotionCase) -> list:
    lim = list(case.arm.limits) or []
    return lim + [None] * (case.arm.dof - len(lim))


def _max_joint_extent(case: MotionCase) -> float:
    """OMPL checks every fraction x (each joint's extent) per joint: this fraction makes that at most the
    query's resolution in rad for every joint (exactly it for SO(2) joints, whose extent is pi)."""
    return max(math.pi if lim is None else float(lim[1] - lim[0]) for lim in _limits(case))


def _space(ob, case: MotionCase):
    space = ob.CompoundStateSpace()
    for lim in _limits(case):
        if lim is None:
            space.addSubspace(ob.SO2StateSpace(), 1.0)
        else:
            sub = ob.RealVectorStateSpace(1)
            bounds = ob.RealVectorBounds(1)
            bounds.setLow(float(lim[0]))
            bounds.setHigh(float(lim[1]))
            sub.setBounds(bounds)
            space.addSubspace(sub, 1.0)
    space.setup()
    return space


def _state(space, q, so2: set[int]):
    st = space.allocState()
    for i, v in enumerate(q):
        if i in so2:
            a = math.remainder(float(v), 2 * math.pi)
            st[i].value = -math.pi if a >= math.pi else a  # SO(2) is [-pi, pi): +pi fails satisfiesBounds
        else:
            st[i][0] = float(v)
    return st


def _states(path, dof: int, so2: set[int]) -> np.ndarray:
    rows = []
    for k in range(path.getStateCount()):
        s = path.getState(k)
        rows.append([s[i].value if i in so2 else s[i][0] for i in range(dof)])
    return np.array(rows)
