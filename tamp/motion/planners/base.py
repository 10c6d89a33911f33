"""The one interface every motion planner implements, and what it returns.

``Planner.plan(query, budget, rng) -> MotionResult`` is a template: it checks
the start and goals, runs the planner's ``_solve``, shortcuts the path and
fills in the statistics, so planners only grow trees.
"""

from __future__ import annotations

import abc
import logging
import math
import time
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from tamp.errors import InputError
from tamp.outcome import Status
from tamp.motion.finite import describe, require_angles, require_finite
from tamp.motion.smooth import shortcut
from tamp.motion.spaceinfo import FINE_FACTOR, SpaceInfo
from tamp.words import plural

__all__ = [
    "Budget", "Capabilities", "MotionQuery", "MotionResult", "Param", "Planner", "Solution", "Status",
    "FINE_FACTOR", "Verifier", "biased_sample",
]

log = logging.getLogger(__name__)

MIN_RANGE = 1e-3  # rad: the smallest step a planner may take (0 means the default step)
DEFAULT_MAX_SECONDS = 10.0  # a budget without max_seconds gets this from its first plan(); math.inf: no limit


def _seconds_ok(v: object) -> bool:
    """A number of seconds >= 0 (inf: no limit; an int beyond any float is refused: float() would overflow)."""
    return (not isinstance(v, bool) and isinstance(v, (int, float, np.integer, np.floating)) and v >= 0
            and (not isinstance(v, int) or v < 10**300))


class Budget:
    """Iterations and/or seconds, whichever runs out first; shared across calls.

    A caller hands what is left of its budget to the next motion with
    ``remaining()``. Iteration budgets are deterministic, time budgets not;
    a budget without ``max_seconds`` gets ``DEFAULT_MAX_SECONDS`` at its
    first ``plan()`` (every query ends), so an iteration budget that must be
    reproducible on any machine says ``max_seconds=math.inf``.
    """

    def __init__(self, max_iterations: int | None = None, max_seconds: float | None = None) -> None:
        if max_iterations is None and max_seconds is None:
            raise InputError("a budget needs max_iterations or max_seconds", hint="e.g. Budget(max_iterations=5000)")
        if max_iterations is not None and (isinstance(max_iterations, bool) or not isinstance(max_iterations, int)
                                           or max_iterations < 0):
            raise InputError(f"max_iterations must be a whole number >= 0, got {describe(max_iterations)}")
        if max_seconds is not None and not _seconds_ok(max_seconds):  # NaN compares false; inf: no limit
            raise InputError(f"Budget: max_seconds must be a number of seconds >= 0, got {describe(max_seconds)}",
                             "math.inf for no time limit")
        self.max_iterations = max_iterations
        self.max_seconds = max_seconds
        self.iterations = 0
        self._t0: float | None = None

    def start(self) -> None:
        if self._t0 is None:
            self._t0 = time.perf_counter()

    @property
    def elapsed(self) -> float:
        return 0.0 if self._t0 is None else time.perf_counter() - self._t0

    def exhausted(self) -> Status | None:
        """The status to stop with, or None while budget is left."""
        if self.max_iterations is not None and self.iterations >= self.max_iterations:
            return Status.ITERATION_BUDGET
        if self.max_seconds is not None and self.elapsed >= self.max_seconds:
            return Status.TIME_BUDGET
        return None

    def seconds_left(self) -> float:
        """Seconds to the time limit (inf without one)."""
        return math.inf if self.max_seconds is None else self.max_seconds - self.elapsed

    def remaining(self) -> "Budget":
        its = None if self.max_iterations is None else max(0, self.max_iterations - self.iterations)
        secs = None if self.max_seconds is None else max(0.0, self.max_seconds - self.elapsed)
        return Budget(its, secs)

    def __repr__(self) -> str:
        # seconds to 6 digits: a default limit is set at the first plan() as its start time plus 10 s
        secs = self.max_seconds if self.max_seconds is None else float(f"{self.max_seconds:.6g}")
        return f"Budget(max_iterations={self.max_iterations}, max_seconds={secs}, used={self.iterations})"


@dataclass
class MotionQuery:
    """Start, a goal set (e.g. every IK solution of a pose) and the space to plan in."""

    si: SpaceInfo
    start: np.ndarray
    goals: np.ndarray

    def __post_init__(self) -> None:
        if not isinstance(self.si, SpaceInfo):  # a World passed for it ended in "no attribute 'dim'"
            raise InputError(f"MotionQuery: si must be a SpaceInfo, got {describe(self.si)}",
                             "space_info(world) makes one: MotionQuery(space_info(world), start, goals)")
        require_finite("MotionQuery", start=self.start, goals=self.goals)
        require_angles("MotionQuery", start=self.start, goals=self.goals)
        self.start = np.asarray(self.start, dtype=float)
        goals = np.asarray(self.goals, dtype=float)
        if goals.ndim == 1:
            goals = goals[None, :]
        self.goals = goals
        d = self.si.dim
        if self.start.shape != (d,):
            raise InputError(f"start has {self.start.size} joints, the space has {d}")
        if goals.ndim != 2 or goals.shape[1] != d or len(goals) == 0:
            raise InputError(f"goals must be one or more configurations of {d} joints, got shape {goals.shape}")


@dataclass
class MotionResult:
    """A planner's answer; truthy only when solved. Lengths use the space's metric."""

    status: Status
    planner: str
    path: np.ndarray
    nodes: int = 0
    iterations: int = 0
    checks: int = 0  # configurations checked while planning (incl. verifying the path)
    smooth_checks: int = 0  # and while shortcutting
    seconds: float = 0.0  # planning, until the planner stopped
    first_seconds: float | None = None  # until the first solution
    verify_seconds: float = 0.0  # of seconds: certifying candidate paths (SpaceInfo.certify_path)
    smooth_seconds: float = 0.0
    length_raw: float | None = None  # before shortcutting
    length: float | None = None  # after shortcutting
    first_cost: float | None = None  # length of the first solution found
    final_cost: float | None = None  # length of the best solution when the planner stopped
    goal_index: int | None = None  # which configuration of the goal set the path ends in
    reason: str = ""  # why it failed, in words (which link hit what)
    metric: str = "euclidean on the torus (rad)"
    trees: tuple[np.ndarray, ...] = ()  # each tree grown, as (edges, 2, dim) parent-child segments
    raw_path: np.ndarray | None = None  # the path before shortcutting

    def __bool__(self) -> bool:
        return self.status is Status.SOLVED


@dataclass(frozen=True)
class Param:
    """A declared planner parameter: tools list these instead of special-casing planners."""

    name: str
    default: float | int | bool
    low: float | None = None
    high: float | None = None
    doc: str = ""


@dataclass(frozen=True)
class Capabilities:
    optimal: bool = False  # converges to the shortest path with more budget
    anytime: bool = False  # keeps improving after the first solution
    bidirectional: bool = False


@dataclass
class Solution:
    """What ``_solve`` hands back to the template."""

    status: Status
    path: np.ndarray | None = None
    goal_index: int | None = None
    nodes: int = 0
    first_cost: float | None = None
    first_seconds: float | None = None
    verify_seconds: float = 0.0
    reason: str = ""  # why it stopped, when the budget's own words would mislead
    trees: tuple[tuple[np.ndarray, np.ndarray], ...] = ()  # each tree: (points, parent index or -1)


COMMON_PARAMS = (
    Param("range", 0.0, 0.0, None,
          "step size (rad); 0 means 0.2 x the sum of the joints' extents (pi per continuous joint), OMPL's default"),
    Param("shortcut", True, doc="shortcut the path after planning"),
    Param("shortcut_attempts", 10, 0, 100000, "random shortcut attempts after the greedy pass"),
)


class Planner(abc.ABC):
    """Base of every planner. Subclasses set NAME, PARAMS, CAPABILITIES and ``_solve``."""

    NAME: ClassVar[str] = ""
    PARAMS: ClassVar[tuple[Param, ...]] = ()
    CAPABILITIES: ClassVar[Capabilities] = Capabilities()

    def __init__(self, **params: Any) -> None:
        declared = {p.name: p for p in (*COMMON_PARAMS, *self.PARAMS)}
        unknown = sorted(set(params) - set(declared))
        if unknown:
            raise InputError(
                f"planner {self.NAME!r} has no parameter {', '.join(unknown)}",
                hint=f"its parameters: {', '.join(sorted(declared))}",
            )
        values: dict[str, Any] = {}
        for name, p in declared.items():
            v = params.get(name, p.default)
            if isinstance(p.default, bool):
                if not isinstance(v, (bool, np.bool_)):
                    raise InputError(f"planner {self.NAME!r}: {name} must be true or false, got {v!r}")
                v = bool(v)
            else:
                # float() would take "1" and True; a scene's params refuse them, and so does the API
                if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
                    raise InputError(f"planner {self.NAME!r}: {name} must be a number, got {describe(v)}",
                                     f"e.g. {name}={p.default!r}")
                try:
                    f = float(v)
                except OverflowError:  # an int beyond any float
                    f = math.inf
                if not math.isfinite(f):
                    raise InputError(f"planner {self.NAME!r}: {name} must be a finite number, got {describe(v)}")
                if isinstance(p.default, int):
                    if f != int(f):
                        raise InputError(f"planner {self.NAME!r}: {name} must be an integer, got {v}")
                    v = int(f)
                else:
                    v = f
            if not isinstance(v, bool) and ((p.low is not None and v < p.low) or (p.high is not None and v > p.high)):
                bounds = " and ".join(b for b in (f"at least {p.low:g}" if p.low is not None else "",
                                                  f"at most {p.high:g}" if p.high is not None else "") if b)
                raise InputError(f"planner {self.NAME!r}: {name} must be {bounds}, got {v}")
            if name == "range" and 0 < v < MIN_RANGE:
                raise InputError(f"planner {self.NAME!r}: range {v:g} is below {MIN_RANGE} rad",
                                 "a step far below the collision-check resolution only grows huge trees; "
                                 "0 picks the default")
            values[name] = v
        self.params = values

    @classmethod
    def declared_params(cls) -> tuple[Param, ...]:
        return (*COMMON_PARAMS, *cls.PARAMS)

    def step_size(self, si: SpaceInfo) -> float:
        r = self.params["range"]
        return r if r > 0 else 0.2 * si.space.extent_sum

    def plan(self, query: MotionQuery, budget: Budget, rng: np.random.Generator) -> MotionResult:
        """Plan from query.start to any configuration of query.goals within budget."""
        if not isinstance(rng, np.random.Generator):  # a bare AttributeError deep in a planner otherwise
            raise InputError(f"{self.NAME}: plan() needs a numpy random Generator, got {type(rng).__name__}",
                             "pass np.random.default_rng(seed): every random choice takes an explicit generator")
        if not isinstance(budget, Budget):
            raise InputError(f"{self.NAME}: plan() needs a Budget, got {type(budget).__name__}",
                             "e.g. Budget(max_iterations=5000) or Budget(max_seconds=2.0)")
        if not isinstance(query, MotionQuery):
            raise InputError(f"{self.NAME}: plan() needs a MotionQuery, got {describe(query)}",
                             "MotionQuery(space_info(world), start, goals)")
        si = query.si
        checks0 = si.checks
        t0 = time.perf_counter()
        budget.start()
        if budget.max_seconds is None:  # every query ends: an iteration budget alone once ran for 88 s
            budget.max_seconds = budget.elapsed + DEFAULT_MAX_SECONDS

        def result(status: Status, **kw: Any) -> MotionResult:
            r = MotionResult(status, self.NAME, kw.pop("path", np.empty((0, si.dim))),
                             checks=si.checks - checks0, metric=si.space.metric_name, **kw)
            if log.isEnabledFor(logging.DEBUG):  # the refinement names the step at INFO; this is the planner's own
                log.debug("%s: %s after %s, %s, %s, %.4f s", self.NAME, status.value, plural(r.iterations, "iteration"),
                         plural(r.nodes, "node"), plural(r.checks, "check"), r.seconds)
            return r

        if not si.is_valid(query.start):
            why = si.why(query.start)
            return result(Status.INVALID_START, reason=f"start {np.round(query.start, 4).tolist()} is invalid: {why}",
                          seconds=time.perf_counter() - t0)
        valid = [i for i, g in enumerate(query.goals) if si.is_valid(g)]
        if not valid:
            whys = "; ".join(f"{np.round(g, 4).tolist()}: {si.why(g)}" for g in query.goals)
            return result(Status.INVALID_GOAL, reason=f"every goal configuration is invalid ({whys})",
                          seconds=time.perf_counter() - t0)
        at_goal = [i for i in valid if si.distance(query.start, query.goals[i]) == 0.0]
        if at_goal:  # nothing to plan: the one-configuration path
            return result(Status.SOLVED, path=query.start[None, :].copy(), nodes=1, seconds=time.perf_counter() - t0,
                          first_seconds=time.perf_counter() - t0, length_raw=0.0, length=0.0, first_cost=0.0,
                          final_cost=0.0, goal_index=at_goal[0])
        its0 = budget.iterations
        asked = query.goals[valid]
        start, goals = _in_turn(si, query.start), _in_turn(si, asked)
        sol = self._solve(si, start, goals, budget, rng)
        if sol.path is not None and len(sol.path) and (start is not query.start or goals is not asked):
            # the path ends where it was asked to: the query's own start and goal (the same configurations)
            sol.path = np.array(sol.path, dtype=float)
            sol.path[0] = query.start
            if sol.goal_index is not None:
                sol.path[-1] = asked[sol.goal_index]
        seconds = time.perf_counter() - t0
        iterations = budget.iterations - its0
        if sol.status is not Status.SOLVED or sol.path is None:
            return result(sol.status, nodes=sol.nodes, iterations=iterations, seconds=seconds,
                          reason=sol.reason or f"{sol.status.value} ({budget!r})", trees=tree_segments(sol.trees))
        raw = np.asarray(sol.path, dtype=float)
        length_raw = si.space.path_length(raw)
        planning_checks = si.checks - checks0
        t1 = time.perf_counter()
        path = raw
        if self.params["shortcut"] and budget.exhausted() is not Status.TIME_BUDGET:  # the budget bounds it too
            deadline = time.perf_counter() + budget.max_seconds - budget.elapsed
            path = shortcut(si, raw, rng, attempts=self.params["shortcut_attempts"], deadline=deadline)
        smooth_seconds = time.perf_counter() - t1
        smooth_checks = si.checks - checks0 - planning_checks
        first_cost = sol.first_cost if sol.first_cost is not None else length_raw
        first_seconds = sol.first_seconds if sol.first_seconds is not None else seconds
        res = result(
            Status.SOLVED, path=path, nodes=sol.nodes, iterations=iterations, seconds=seconds,
            first_seconds=first_seconds, verify_seconds=sol.verify_seconds, smooth_seconds=smooth_seconds,
            length_raw=length_raw,
            length=si.space.path_length(path), first_cost=first_cost, final_cost=length_raw,
            goal_index=valid[sol.goal_index] if sol.goal_index is not None else None,
            trees=tree_segments(sol.trees), raw_path=raw,
        )
        res.checks, res.smooth_checks = planning_checks, smooth_checks
        return res

    @abc.abstractmethod
    def _solve(self, si: SpaceInfo, start: np.ndarray, goals: np.ndarray, budget: Budget,
               rng: np.random.Generator) -> Solution:
        """Grow trees until a path is found or the budget runs out."""


def _in_turn(si: SpaceInfo, q: np.ndarray) -> np.ndarray:
    """``q`` (a configuration or rows of them) with continuous joints past +-pi wrapped into [-pi, pi); ``q``
    itself when none is. A query may start at 4 pi + 0.1 (MotionQuery allows up to MAX_ANGLE), but the trees'
    numpy neighbour scan measures a wrapped difference as pi - ||d| - pi|, true only for |d| <= 2 pi (review 64:
    its nearest node was the start itself, for ever); the same configuration within a turn plans alike."""
    cont = si.space.continuous
    if not cont.any():
        return q
    out = np.abs(q) > math.pi
    out &= cont
    if not out.any():
        return q
    return np.where(out, si.space._wrap(q), q)


def tree_segments(trees: tuple[tuple[np.ndarray, np.ndarray], ...]) -> tuple[np.ndarray, ...]:
    """Each tree's edges as (edges, 2, dim) segments from parent to child."""
    out = []
    for points, parents in trees:
        child = np.flatnonzero(parents >= 0)
        out.append(np.stack((points[parents[child]], points[child]), axis=1))
    return tuple(out)


def biased_sample(si: SpaceInfo, goals: np.ndarray, bias: float, rng: np.random.Generator) -> np.ndarray:
    """A goal configuration with probability ``bias``, else a uniform sample (the report's goal bias)."""
    if bias > 0.0 and rng.random() < bias:
        return goals[int(rng.integers(len(goals)))]
    return si.sample(rng)


class Verifier:
    """Certifies candidate paths segment by segment (``SpaceInfo.certify_path``), and keeps the time that took."""

    def __init__(self, si: SpaceInfo) -> None:
        self.si = si
        self.seconds = 0.0

    def first_bad(self, points: list[np.ndarray]) -> int:
        """Index of the first segment not proven collision-free, or -1."""
        t = time.perf_counter()
        bad = self.si.certify_path(np.array(points))
        self.seconds += time.perf_counter() - t
        return bad


def rewire_gamma(si: SpaceInfo, factor: float = 1.1) -> float:
    """Karaman & Frazzoli's (2011) RRT* constant (2 (1 + 1/d))^(1/d) (mu / zeta_d)^(1/d), times ``factor``.

    As OMPL's RRTstar: mu is the whole space's measure (free space unknown), ``factor`` its rewire factor.
    """
    d = si.dim
    unit_ball = math.pi ** (d / 2) / math.gamma(d / 2 + 1)
    return factor * (2.0 * (1.0 + 1.0 / d)) ** (1.0 / d) * (si.space.measure / unit_ball) ** (1.0 / d)
