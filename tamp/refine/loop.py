"""The refinement loop: task plans -> skills -> motions, with backtracking.

Search a task plan; refine its steps in order, each from the geometric state
the previous one left. A step that fails tries its other geometric choices
(IK branches, free slots), then fresh seeds; then its edge is hidden and the
task graph searched again. Refined prefixes and every motion are cached, and
each motion's generator is derived from the run's seed and that motion's
identity, so what was tried before never changes what a motion does.
"""

from __future__ import annotations

import hashlib
import logging
import time
from collections import defaultdict
from dataclasses import dataclass, field, replace

import numpy as np

from tamp.errors import InputError
from tamp.motion import Budget, MotionQuery, World, make_planner, space_info
from tamp.outcome import Status
from tamp.refine.check import CheckReport
from tamp.record import Recorder
from tamp.refine.geo import Geometry, GeoState
from tamp.refine.model import PlannerSettings, Scene
from tamp.refine.records import Attempt, MotionRecord, StepFailure
from tamp.refine.skills import SKILLS, Infeasible
from tamp.task.search import Edge
from tamp.task.solve import PlanStep, TaskPlanner, TaskSolution
from tamp.words import plural

log = logging.getLogger(__name__)

MAX_ATTEMPTS = 10_000  # task plans; the graph's edges run out long before on any sane problem


@dataclass
class Refinement:
    """What refinement found: a refined plan and its motions, or why none refined."""

    status: Status
    solution: TaskSolution | None  # the plan that refined (None when none did)
    motions: list[MotionRecord]
    attempts: list[Attempt]
    settings: PlannerSettings
    planned: int = 0  # motions planned
    cached: int = 0  # motion requests answered from the cache
    seconds: float = 0.0
    reason: str = ""
    trajectory_checked: "CheckReport | None" = None  # the independent checker's report, set by the caller

    def __bool__(self) -> bool:
        return bool(self.status)


@dataclass
class _StepDone:
    """A refined plan prefix: the state it ends in and its motions, for reuse by later task plans."""

    geo: GeoState
    motions: list[MotionRecord]


@dataclass
class _Context:
    """The current step, for the records the skills' motions produce."""

    step: int = 0
    action: str = ""
    args: tuple = ()
    skill: str = ""
    tried: list[MotionRecord] = field(default_factory=list)


class _TimeUp(Exception):
    """The total time limit ran out: stop, and hide no edge for it."""


SEED_FREE = (Status.INVALID_GOAL, Status.INVALID_START)  # failures decided before any sampling


def _seed_matters(tried: list[MotionRecord]) -> bool:
    """Whether a retry with a fresh seed could end otherwise than this round: some motion ran out of budget.

    A round whose failures are all decided by the geometry alone (every IK solution of a goal, or the start,
    in collision) fails the same way again: the other choices of the round are the same IK branches and
    slots, tried in full.
    """
    return any(not r and r.status not in SEED_FREE for r in tried)


class Refiner:
    """Refines the task plans of one problem with one scene; implements the skills' ``MotionContext``."""

    def __init__(self, task: TaskPlanner, scene: Scene, settings: PlannerSettings | None = None,
                 recorder: Recorder | None = None) -> None:
        self.task = task
        self.recorder = recorder or Recorder()  # the base Recorder records nothing
        self.scene = scene
        self.settings = settings or scene.planner
        self.geometry = Geometry(scene)
        self.planner = make_planner(self.settings.name, **dict(self.settings.params))
        self._motions: dict[bytes, MotionRecord] = {}
        self._prefixes: dict[tuple[Edge, ...], _StepDone] = {}
        self._failures: dict[tuple, StepFailure] = {}
        self._edges_by_call: dict[tuple, list[Edge]] | None = None
        self._ctx = _Context()
        self._deadline = float("inf")
        self.planned = self.cached = 0

    # --- MotionContext ---------------------------------------------------------------

    def motion(self, geo: GeoState, goals: np.ndarray, world: World, *, role: str, holding: str | None,
               attempt: int, goal: str, detail: str = "") -> MotionRecord:
        """Plan one motion, or answer it from the cache: a query is never planned twice.

        ``detail`` (which IK branch, which free slot) and the retry go into the log line only: the motion's
        identity, and so its seed, are the same as without them.
        """
        c = self._ctx
        which = [x for x in (detail, f"retry {attempt} of {self.settings.retries} (new seed)" if attempt else "")
                 if x]
        which_text = f" [{'; '.join(which)}]" if which else ""
        ident = self._identity(geo, goals, role, goal, attempt)
        hit = self._motions.get(ident)
        if hit is not None:
            self.cached += 1
            rec = replace(hit, step=c.step, action=c.action, args=c.args, skill=c.skill, cached=True, edits=[])
            log.info("step %d %s: %s motion to %s%s answered from the cache: %s", c.step, rec.label, role, goal,
                     which_text, rec.status.value)
            c.tried.append(rec)
            self.recorder.motion(rec)
            return rec
        s = self.settings
        seconds = s.seconds
        left = self._deadline - time.perf_counter()
        if seconds is None or left < seconds:
            seconds = max(left, 0.0)
        budget = Budget(s.iterations, seconds)
        rng = np.random.default_rng(np.random.SeedSequence([s.seed, *np.frombuffer(ident[:16], dtype=np.uint32)]))
        query = MotionQuery(space_info(world, s.resolution), np.array(geo.q), goals)
        res = self.planner.plan(query, budget, rng)
        self.planned += 1
        timed = budget.exhausted() is Status.TIME_BUDGET  # solved or not, the clock decided where it stopped
        reason = res.reason
        if res.status is Status.INVALID_GOAL:
            hits = sorted({str(c) for g in goals for c in world.contacts(g)}) or ["outside the joint limits"]
            branches = "the IK solution is" if len(goals) == 1 else f"every IK solution ({len(goals)}) is"
            reason = f"{branches} in collision: {', '.join(hits)}"
        elif res.status is Status.ITERATION_BUDGET:  # no clock in reasons: they go into solution files
            reason = f"{res.status.value} ({plural(res.iterations, 'iteration')})"
        elif res.status is Status.TIME_BUDGET:
            reason = f"{res.status.value} ({seconds:g} s)"
        rec = MotionRecord(c.step, c.action, c.args, c.skill, role, self.planner.NAME, res.status, res.path,
                           res.nodes, res.checks + res.smooth_checks, res.seconds + res.smooth_seconds, res.length,
                           holding, [], False, reason, goal, timed)
        if not timed or seconds == s.seconds:  # one cut short by the total time limit is not the answer
            self._motions[ident] = rec
        log.info("step %d %s: %s motion to %s%s with %s (budget %s iterations, %.3g s; %s): %s, %s, %s, "
                 "%.1f ms planning and shortcutting%s",
                  c.step, rec.label, role, goal, which_text, self.planner.NAME, f"{s.iterations:,}" if s.iterations else "no",
                  seconds, plural(len(goals), "goal configuration"), rec.status.value, plural(rec.nodes, "node"),
                  plural(rec.checks, "collision check"), rec.seconds * 1e3,
                  f", {rec.length:.2f} rad" if rec.length is not None else f" ({reason})" if reason else "")
        c.tried.append(rec)
        self.recorder.motion(rec, world, query, res)
        return rec

    def _identity(self, geo: GeoState, goals: np.ndarray, role: str, goal: str, attempt: int) -> bytes:
        """A motion's identity: what it depends on, never the order things were tried in."""
        s = self.settings
        text = repr((role, goal, geo.key(), np.asarray(goals, dtype=float).tobytes().hex(), attempt, s.name,
                     s.params, s.iterations, s.seconds, s.resolution))
        return hashlib.sha256(text.encode()).digest()

    # --- the loop ---------------------------------------------------------------------------

    def run(self) -> Refinement:
        prepare = getattr(self.task, "prepare", None)
        if prepare is not None:  # networkx's first import (~0.1 s) before the clock: the totals time the work
            prepare()
        t0 = time.perf_counter()
        limit = self.settings.time_limit
        self._deadline = t0 + limit if limit is not None else float("inf")
        excluded: set[Edge] = set()
        attempts: list[Attempt] = []

        def done(status: Status, sol: TaskSolution | None, motions: list, reason: str = "") -> Refinement:
            ref = Refinement(status, sol, motions, attempts, self.settings, self.planned, self.cached,
                             time.perf_counter() - t0, reason)
            log.debug("refinement %s after %.3f s: %s tried, %s planned, %d answered from the cache%s",
                      status.value, ref.seconds, plural(len(attempts), "task plan"), plural(self.planned, "motion"),
                      self.cached, f", {plural(len(motions), 'motion')} in the trajectory" if sol else "")
            self.recorder.finished(ref)
            return ref

        s = self.settings
        log.debug("refining with %s (seed %d): per motion %s iterations and %s s, %d retr%s; total time limit %s",
                  s.name, s.seed, f"{s.iterations:,}" if s.iterations else "no", "no limit" if s.seconds is None
                  else f"{s.seconds:g}", s.retries, "y" if s.retries == 1 else "ies",
                  "none" if limit is None else f"{limit:g} s")
        self.recorder.graph(self.task.graph)
        try:
            while len(attempts) < MAX_ATTEMPTS:
                sol = self.task.plan(frozenset(excluded))
                if not sol:
                    if not attempts:
                        return done(Status.UNSOLVABLE, None, [], sol.result.reason)
                    return done(Status.INFEASIBLE, None, [],
                                f"no task plan could be refined into motions ({len(attempts)} tried; every "
                                f"remaining path to the goal uses a step that failed)")
                attempt = Attempt(len(attempts) + 1, [s.label for s in sol.steps], sol.cost)
                attempts.append(attempt)
                log.info("task plan %d (cost %g): %s", attempt.index, sol.cost, ", ".join(attempt.plan))
                self.recorder.plan_found(attempt, sol.steps)
                t = time.perf_counter()
                try:
                    motions, failure = self._refine_plan(sol, attempt)
                except _TimeUp:
                    self._stopped(attempt, sol, "the total time limit ran out")
                    return done(Status.TIME_BUDGET, None, [], f"the total time limit of {limit:g} s ran out while "
                                f"refining task plan {attempt.index}")
                attempt.motions, attempt.nodes = len(motions), sum(m.nodes for m in motions)
                attempt.seconds = time.perf_counter() - t
                log.debug("task plan %d: %s after %.0f ms, %s (%s reused from earlier plans)", attempt.index,
                          "refined" if failure is None else f"step {failure.step} failed", attempt.seconds * 1e3,
                          plural(attempt.motions, "motion"), plural(attempt.reused_steps, "step"))
                if failure is None:
                    return done(Status.SOLVED, sol, motions)
                excluded |= self._hide(sol, failure)
            return done(Status.INFEASIBLE, None, [], f"gave up after {MAX_ATTEMPTS} task plans")
        except KeyboardInterrupt as e:  # its text says what it was when not a Ctrl-C (the CLI's SIGTERM)
            why = str(e) or "interrupted (Ctrl-C)"
            if attempts and attempts[-1].failure is None and self._ctx.step:
                self._stopped(attempts[-1], None, why)
            return done(Status.INTERRUPTED, None, [], why)

    def _stopped(self, attempt: Attempt, sol: TaskSolution | None, why: str) -> None:
        """Mark the step in progress of an attempt that was cut short (nothing is hidden for it)."""
        c = self._ctx
        state = sol.graph.describe(sol.steps[c.step - 1].source) if sol is not None and c.step else ""
        attempt.failure = StepFailure(c.step, f"{c.action}({', '.join(map(str, c.args))})", state, c.skill, why)

    def _refine_plan(self, sol: TaskSolution, attempt: Attempt) -> tuple[list[MotionRecord], StepFailure | None]:
        geo = GeoState.initial(self.scene)
        motions: list[MotionRecord] = []
        for i, step in enumerate(sol.steps):
            prefix = tuple(s.edge for s in sol.steps[: i + 1])
            done = self._prefixes.get(prefix)
            if done is not None:
                attempt.reused_steps += 1
            else:
                result = self._refine_step(sol, i, step, geo)
                if isinstance(result, StepFailure):
                    attempt.failure = result
                    return motions, result
                done = self._prefixes[prefix] = result
            geo = done.geo
            motions.extend(done.motions)
        return motions, None

    def _refine_step(self, sol: TaskSolution, i: int, step: PlanStep, geo: GeoState) -> _StepDone | StepFailure:
        call = sol.graph.action(step.index).skill
        if call is None:  # a purely symbolic action: the arm does nothing
            self._agree(sol, step, geo)
            return _StepDone(geo, [])
        name, args = call[0], tuple(call[1])
        spec = SKILLS[name]
        key = (name, args, geo.key())
        if key in self._failures:  # the same skill from the same geometric state, on another edge
            f = self._failures[key]
            return StepFailure(i + 1, step.label, sol.graph.describe(step.source), name, f.reason, static=f.static)
        self._ctx = _Context(i + 1, step.action, step.args, name)
        log.debug("step %d %s: skill %s(%s)", i + 1, step.label, name, ", ".join(map(str, args)))
        reason, static = "", False
        try:
            for attempt in range(self.settings.retries + 1):
                start = len(self._ctx.tried)
                for choice in spec.run(self, geo, args, attempt):
                    self._agree(sol, step, choice.geo)
                    log.debug("step %d %s: refined into %s%s", i + 1, step.label, plural(len(choice.motions), "motion"),
                              f" (retry {attempt})" if attempt else "")
                    return _StepDone(choice.geo, choice.motions)
                if time.perf_counter() > self._deadline:
                    break
                if attempt < self.settings.retries and not _seed_matters(self._ctx.tried[start:]):
                    log.info("step %d %s: no retry with a new seed: every motion that failed did so for a reason "
                             "no seed changes (goal or start configurations in collision)", i + 1, step.label)
                    break
            if time.perf_counter() > self._deadline:
                raise _TimeUp
            reason = self._summary(self._ctx.tried)
        except Infeasible as e:
            reason, static = e.reason, e.static
        failure = StepFailure(i + 1, step.label, sol.graph.describe(step.source), name, reason, static=static)
        self._failures[key] = failure
        log.info("step %d %s: %s failed: %s", i + 1, step.label, name, reason)
        return failure

    def _agree(self, sol: TaskSolution, step: PlanStep, geo: GeoState) -> None:
        """The step's effects and its skill must put every object in the same place, or the domain is wrong."""
        scene, sg = self.scene, sol.graph
        fluent = {f[0] for f in sg.task.facts}
        facts = set(sg.true_facts(step.target)) | {f for f in self.task.problem.init_facts if f[0] not in fluent}
        for obj in scene.objects:
            places = sorted(f[2] for f in facts if len(f) == 3 and f[0] == scene.placement and f[1] == obj)
            p = geo.placement(obj)
            held = geo.held is not None and geo.held[0] == obj
            if places and (p is None or p.location not in places):
                where = f"rests at '{p.location}'" if p is not None else "is in the hand"
            elif not places and not held:
                where = f"rests at '{p.location}'" if p is not None else "is nowhere"
            else:
                continue
            action = self.task.domain.actions[step.action]
            claim = f"{scene.placement}({obj}, {places[0]})" if places else f"no {scene.placement}({obj}, ...) fact"
            skill = f"its skill is '{action.skill.name}'" if action.skill else "it binds no skill"
            raise InputError(
                f"action '{step.action}' and the geometry disagree: after {step.label} the plan has {claim}, "
                f"but '{obj}' {where} ({skill})",
                "an action that changes where an object rests must bind a skill that moves it there (transfer, "
                "or pick then place); one that binds such a skill must change the placement facts to match",
                action.loc)

    @staticmethod
    def _summary(tried: list[MotionRecord]) -> str:
        """The distinct reasons motions failed, each with the things the motions went for."""
        goals: dict[tuple[str, str], list[str]] = defaultdict(list)
        for r in tried:
            if not r and r.goal not in goals[(r.role, r.reason)]:
                goals[(r.role, r.reason)].append(r.goal)
        if not goals:
            return "no geometric choice worked"
        parts = [f"{role} ({', '.join(g)}): {reason}" for (role, reason), g in goals.items()]
        more = len(parts) - 4
        return "; ".join(parts[:4]) + (f"; and {more} more" if more > 0 else "")

    def _hide(self, sol: TaskSolution, failure: StepFailure) -> set[Edge]:
        """The failed edge, or for a failure that depends only on the binding, every edge with that call."""
        step = sol.steps[failure.step - 1]
        edges = {step.edge}
        if failure.static:
            call = sol.graph.action(step.index).skill
            edges |= set(self._edges_with(call))
        failure.hidden = sorted({sol.graph.action(k).label for _, _, k in edges})
        log.info("hiding %s of %s; searching again", plural(len(edges), "edge"), ", ".join(failure.hidden))
        self.recorder.step_failed(failure, edges)
        return edges

    def _edges_with(self, call: tuple) -> list[Edge]:
        if self._edges_by_call is None:
            index: dict[tuple, list[Edge]] = defaultdict(list)
            sg = self.task.graph
            for u, v, k, _cost in sg.state_edges():
                skill = sg.action(k).skill
                if skill is not None:
                    index[(skill[0], tuple(skill[1]))].append((u, v, k))
            self._edges_by_call = index
        return self._edges_by_call.get((call[0], tuple(call[1])), [])
