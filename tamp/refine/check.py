"""The independent solution checker: does a saved solution satisfy every invariant?

It re-derives everything from the problem: the task plan with the task
validator, and the trajectory with its own geometry (``checkgeom``: its own
forward kinematics and separating-axis test, nothing from the planner's
collider), re-sampled at a quarter of the planner's resolution. The scene
edits (pick, release) are replayed, so resting and held objects are where the
solution's own motions put them, and that is compared with the symbolic
state after every step. The first violation in trajectory order is reported.

Order of the checks: the header (domain, problem, status), the task plan,
the initial scene and start configuration, then motion by motion (its step,
continuity, what it holds, limits and collisions sample by sample, its
edits), with the symbolic/geometric agreement checked after each step.
"""

from __future__ import annotations

import json
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tamp.errors import InputError, Location
from tamp.lang.model import Domain, Problem
from tamp.motion import Box
from tamp.motion.finite import MAX_ANGLE
from tamp.refine.checkgeom import (
    Fixed, Held, Hit, SceneGeometry, angle_close, boxes_overlap, compose, end_effector, relative, wrap,
)
from tamp.refine.model import MAX_RESOLUTION, Scene
from tamp.task.validate import validate

__all__ = ["FORMAT", "KINDS", "CheckReport", "Violation", "check_solution", "load_solution", "parse_solution"]

FORMAT = "tamp-solution/1"
CONTINUITY_TOL = 1e-9  # rad, per joint, on the raw numbers
LIMIT_TOL = 1e-9  # rad
POSE_TOL = 1e-6  # workspace units (and rad for angles)
SAMPLES_PER_RESOLUTION = 4  # re-sample at a quarter of the planner's resolution
MAX_SAMPLES_PER_MOTION = 2_000_000  # a hostile file must not exhaust memory (a real motion needs a few thousand)

KINDS = (
    "header",  # the solution is for another domain/problem, or not a solved one
    "plan",  # the task plan fails the task validator, or its step costs do not add up
    "step",  # a motion's step is out of range, goes backwards, or does not match the plan step
    "initial",  # the initial scene: placements vs init facts and slots, overlaps
    "continuity",  # a motion does not start where the previous one ended (or the arm starts elsewhere)
    "limits",  # a configuration outside a bounded joint's limits
    "collision",  # a re-sampled configuration where two parts overlap
    "holding",  # a motion's 'holding' differs from what the edits imply
    "edit",  # an impossible pick or release, or a release pose/slot that does not hold
    "agreement",  # after a step, an object is not where the symbolic state says
)


# --- results ---------------------------------------------------------------


@dataclass(frozen=True)
class Violation:
    """The first broken invariant: where (step, motion, configuration) and what touches what."""

    kind: str
    message: str
    step: int | None = None  # 1-based task step
    motion: int | None = None  # 1-based motion index, as shown to users
    configuration: list[float] | None = None
    part: str = ""  # "link 1", "held 'wolf'", "object 'goat'", "joint 0"
    other: str = ""  # "obstacle 'top'", "object 'goat'", "location 'right'"
    segment: int | None = None  # 1-based: the segment from waypoint k to k + 1 is segment k
    t: float | None = None  # the fraction of that segment
    waypoint: int | None = None  # 1-based waypoint of the motion's path

    def __str__(self) -> str:
        return self.message


@dataclass
class CheckReport:
    """The verdict, the first violation if any, and how much was checked."""

    ok: bool
    violation: Violation | None = None
    motions: int = 0  # motions checked
    waypoints: int = 0  # path configurations as written
    configurations: int = 0  # configurations checked for collision (the re-sampled ones)
    resolution: float = 0.0  # the planner's resolution taken (rad, max-norm)
    spacing: float = 0.0  # the re-sampling step actually used: resolution / 4
    seconds: float = 0.0

    def __bool__(self) -> bool:
        return self.ok

    @property
    def message(self) -> str:
        if self.violation is not None:
            return self.violation.message
        return (f"valid: {self.motions} motion{'' if self.motions == 1 else 's'}, {self.configurations:,} "
                f"configuration{'' if self.configurations == 1 else 's'} checked "
                f"at {self.spacing:.4g} rad")


class _Stop(Exception):
    """Carries the first violation out of the nested checks."""

    def __init__(self, violation: Violation) -> None:
        super().__init__(violation.message)
        self.violation = violation


# --- the solution, typed ---------------------------------------------------


@dataclass(frozen=True)
class Edit:
    """A scene edit at a motion's last configuration."""

    kind: str  # "pick" or "release"
    obj: str
    location: str = ""
    slot: int = -1
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class MotionData:
    """One motion of a solution file, as the check reads it (not the planner's record)."""

    index: int  # 1-based
    step: int
    action: str
    args: list
    skill: str
    role: str
    holding: str | None
    path: np.ndarray  # (waypoints, joints)
    edits: tuple[Edit, ...]


@dataclass(frozen=True)
class InitialEntry:
    """Where one object rests before the first motion, as the solution file says."""

    obj: str
    location: str
    slot: int
    pose: tuple[float, float, float]


@dataclass(frozen=True)
class SolutionData:
    """A solution file's content after its shape has been checked."""

    status: str
    domain: str
    problem: str
    plan: list[tuple[str, list, int | None]]
    cost: int
    resolution: float
    start: np.ndarray
    initial: list[InitialEntry]
    motions: list[MotionData] = field(default_factory=list)


class _Shape:
    """Shape checks of the parsed JSON; every error names the key and, where it is in one, the motion."""

    def __init__(self, file: str) -> None:
        self.where = Location(file) if file else None

    def fail(self, message: str, hint: str = "") -> InputError:
        return InputError(message, hint=hint or f"a {FORMAT} file is what `tamp run --out FILE` writes",
                          location=self.where)

    def get(self, obj: dict, key: str, ctx: str) -> Any:
        if key not in obj:
            raise self.fail(f"{ctx}: the key {key!r} is missing")
        return obj[key]

    def mapping(self, v: Any, ctx: str) -> dict:
        if not isinstance(v, dict):
            raise self.fail(f"{ctx} must be an object, got {_kind(v)}")
        return v

    def seq(self, v: Any, ctx: str) -> list:
        if not isinstance(v, (list, tuple)):  # tuples: a solution built in memory, not read from JSON
            raise self.fail(f"{ctx} must be a list, got {_kind(v)}")
        return list(v)

    def text(self, v: Any, ctx: str) -> str:
        if not isinstance(v, str):
            raise self.fail(f"{ctx} must be a string, got {_kind(v)}")
        return v

    def number(self, v: Any, ctx: str) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(f"{ctx} must be a finite number, got {_kind(v)}")
        return float(v)

    def cost(self, v: Any, ctx: str) -> int:
        """A cost: a whole number >= 0, kept as an int (a float above 2**53 is not exact: costs are compared exactly)."""
        if isinstance(v, float) and math.isfinite(v) and v.is_integer() and abs(v) <= 2 ** 53:
            v = int(v)
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise self.fail(f"{ctx} must be a whole number >= 0, got {_kind(v)}")
        return v

    def integer(self, v: Any, ctx: str) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(f"{ctx} must be an integer, got {_kind(v)}")
        return v

    def vector(self, v: Any, ctx: str, size: int | None = None, what: str = "numbers") -> np.ndarray:
        items = self.seq(v, ctx)
        out = np.array([self.number(x, f"{ctx}[{i}]") for i, x in enumerate(items)], dtype=float)
        big = np.flatnonzero(~(np.abs(out) <= MAX_ANGLE))
        if big.size:  # no configuration or pose tamp writes is; far past it a motion would be checked at its ends only
            raise self.fail(f"{ctx}[{int(big[0])}] is {out[big[0]]:.4g}, beyond +-{MAX_ANGLE:g}: no configuration "
                            "or pose of a solution is")
        if size is not None and out.size != size:
            raise self.fail(f"{ctx} has {out.size} {what}, expected {size}")
        return out

    def args(self, v: Any, ctx: str) -> list:
        items = self.seq(v, ctx)
        for i, a in enumerate(items):
            if isinstance(a, bool) or not isinstance(a, (str, int)):
                raise self.fail(f"{ctx}[{i}] must be an object name or an integer, got {_kind(a)}")
        return list(items)


def _kind(v: Any) -> str:
    """A JSON type name for error messages."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, (int, float)):
        return f"the number {v}"
    if isinstance(v, str):
        return f"the string {v!r}"
    return "a list" if isinstance(v, (list, tuple)) else "an object"


def parse_solution(data: Any, file: str = "", dof: int | None = None) -> SolutionData:
    """Check a parsed solution's shape and type it; raises InputError naming the key (and the motion).

    ``dof`` is the arm's joint count when known; otherwise every
    configuration must have as many joints as ``start``.
    """
    sh = _Shape(file)
    top = sh.mapping(data, "the solution")
    fmt = sh.get(top, "format", "the solution")
    if fmt != FORMAT:
        raise sh.fail(f"the solution's format is {fmt!r}, not {FORMAT!r}")
    status = sh.text(sh.get(top, "status", "the solution"), "'status'")
    domain = sh.text(sh.get(top, "domain", "the solution"), "'domain'")
    problem = sh.text(sh.get(top, "problem", "the solution"), "'problem'")
    if status != "solved":  # a failed run's file: well formed, but nothing to check (cost null, no motions)
        return SolutionData(status, domain, problem, [], 0.0, 1.0, np.zeros(0), [])
    start = sh.vector(sh.get(top, "start", "the solution"), "'start'", dof, "joints")
    joints = start.size
    if joints == 0:
        raise sh.fail("'start' has no joints")
    plan = []
    for i, entry in enumerate(sh.seq(sh.get(top, "plan", "the solution"), "'plan'"), 1):
        ctx = f"plan step {i}"
        entry = sh.mapping(entry, ctx)
        cost = sh.cost(entry["cost"], f"{ctx}: 'cost'") if "cost" in entry else None
        plan.append((sh.text(sh.get(entry, "action", ctx), f"{ctx}: 'action'"),
                     sh.args(sh.get(entry, "args", ctx), f"{ctx}: 'args'"), cost))
    resolution = sh.number(sh.get(top, "resolution", "the solution"), "'resolution'")
    if resolution <= 0:
        raise sh.fail(f"'resolution' must be positive, got {resolution}")
    initial = [_initial_entry(sh, e, i) for i, e in enumerate(sh.seq(sh.get(top, "initial", "the solution"),
                                                                     "'initial'"), 1)]
    motions = [_motion(sh, m, i, joints) for i, m in enumerate(sh.seq(sh.get(top, "motions", "the solution"),
                                                                       "'motions'"), 1)]
    return SolutionData(
        status=status, domain=domain, problem=problem, plan=plan, cost=sh.cost(sh.get(top, "cost", "the solution"), "'cost'"), resolution=resolution,
        start=start, initial=initial, motions=motions)


def _initial_entry(sh: _Shape, e: Any, i: int) -> InitialEntry:
    ctx = f"initial entry {i}"
    e = sh.mapping(e, ctx)
    pose = sh.vector(sh.get(e, "pose", ctx), f"{ctx}: 'pose'", 3)
    return InitialEntry(sh.text(sh.get(e, "object", ctx), f"{ctx}: 'object'"),
                        sh.text(sh.get(e, "location", ctx), f"{ctx}: 'location'"),
                        sh.integer(sh.get(e, "slot", ctx), f"{ctx}: 'slot'"), tuple(pose.tolist()))


def _motion(sh: _Shape, m: Any, i: int, joints: int) -> MotionData:
    ctx = f"motion {i}"
    m = sh.mapping(m, ctx)
    role = m.get("role", m.get("skill", ""))
    if isinstance(role, str) and role:
        ctx = f"motion {i} ({role})"
    holding = sh.get(m, "holding", ctx)
    if holding is not None:
        sh.text(holding, f"{ctx}: 'holding'")
    rows = sh.seq(sh.get(m, "path", ctx), f"{ctx}: 'path'")
    if not rows:
        raise sh.fail(f"{ctx}: 'path' is empty", hint="a motion's path holds at least one configuration")
    path = np.stack([sh.vector(r, f"{ctx}: path configuration {k}", joints, "joints")
                     for k, r in enumerate(rows, 1)])
    edits = tuple(_edit(sh, e, f"{ctx}: edit {k}") for k, e in enumerate(sh.seq(sh.get(m, "edits", ctx),
                                                                             f"{ctx}: 'edits'"), 1))
    return MotionData(
        index=i, step=sh.integer(sh.get(m, "step", ctx), f"{ctx}: 'step'"),
        action=sh.text(sh.get(m, "action", ctx), f"{ctx}: 'action'"),
        args=sh.args(sh.get(m, "args", ctx), f"{ctx}: 'args'"),
        skill=sh.text(m.get("skill", ""), f"{ctx}: 'skill'"), role=sh.text(m.get("role", ""), f"{ctx}: 'role'"),
        holding=holding, path=path, edits=edits)


def _edit(sh: _Shape, e: Any, ctx: str) -> Edit:
    e = sh.mapping(e, ctx)
    kinds = [k for k in ("pick", "release") if k in e]
    if len(kinds) != 1:
        raise sh.fail(f"{ctx} must have exactly one of 'pick' or 'release'",
                      hint='{"pick": OBJECT} or {"release": OBJECT, "location": L, "slot": K, "pose": [x, y, theta]}')
    obj = sh.text(e[kinds[0]], f"{ctx}: {kinds[0]!r}")
    if kinds[0] == "pick":
        return Edit("pick", obj)
    pose = sh.vector(sh.get(e, "pose", ctx), f"{ctx}: 'pose'", 3)
    return Edit("release", obj, sh.text(sh.get(e, "location", ctx), f"{ctx}: 'location'"),
                sh.integer(sh.get(e, "slot", ctx), f"{ctx}: 'slot'"), tuple(pose.tolist()))



class _LongNumber(ValueError):
    """An integer in a solution file too long to read (int() refuses past 4,300 digits)."""

    def __init__(self, digits: int):
        super().__init__(digits)
        self.digits = digits


def _json_int(text: str) -> int:
    """A solution's integers are counts, steps and costs (at most 2**62): one beyond any float is no solution's."""
    if len(text.lstrip("-")) > 300:
        raise _LongNumber(len(text.lstrip("-")))
    return int(text)

def load_solution(path: str | Path) -> dict:
    """Read a solution file; raises InputError (file:line:col for bad JSON) on unreadable or ill-shaped input.

    The same checked reading as every input file (a size limit, regular files only, OS errors in words).
    """
    from tamp.lang.yamlio import read_text

    try:
        name, text = read_text(path)
    except InputError as e:  # read_text's hints name puzzle files: this one is a solution
        raise _solution_read_error(e, path) from None
    try:
        data = json.loads(text, parse_int=_json_int)
    except _LongNumber as e:
        raise InputError(f"the solution holds a number of {e.digits:,} digits: no solution has one",
                         hint=f"a {FORMAT} file is what `tamp run --out FILE` writes", location=Location(name)) from None
    except json.JSONDecodeError as e:
        raise InputError(f"the solution is not valid JSON: {e.msg}",
                         hint=f"a {FORMAT} file is what `tamp run --out FILE` writes",
                         location=Location(name, e.lineno, e.colno)) from e
    except RecursionError:
        raise InputError("the solution is nested too deeply to be a solution",
                         hint=f"a {FORMAT} file is what `tamp run --out FILE` writes", location=Location(name)) from None
    parse_solution(data, name)
    return data


RRD_MAGIC = (b"RRF0", b"RRF1", b"RRF2", b"RRIS")  # the first bytes of a rerun recording


def _solution_read_error(e: InputError, path: str | Path) -> InputError:
    """``read_text``'s error, saying that a solution JSON was expected (and when it is a recording, that)."""
    want = "expected the solution JSON that `tamp run --out FILE` writes"
    if e.message.startswith("the file is not UTF-8"):
        try:
            with open(path, "rb") as f:
                head = f.read(4)
        except OSError:
            head = b""
        if head in RRD_MAGIC:
            where = Location(e.location.file) if e.location else None  # not the byte that is no UTF-8
            return InputError("this is a rerun recording, not a solution",
                              f"{want}; open a recording with 'rerun FILE.rrd'", where)
        return InputError(f"{e.message}, not a solution", want, e.location)
    if e.hint.startswith("give the path of a .yaml or .pddl file"):
        return InputError(e.message, want + (" (or '-' for standard input)" if "'-'" in e.hint else ""),
                          e.location)
    return e


# --- the checks ------------------------------------------------------------


def _num(v: float, digits: int = 4) -> str:
    """A number for messages: rounding noise (1e-16) shown as 0."""
    return f"{round(float(v), 9) + 0.0:.{digits}g}"


def _fmt_q(q: np.ndarray | list[float], digits: int = 4) -> str:
    return "[" + ", ".join(_num(v, digits) for v in q) + "]"


def _fmt_xy(p: tuple[float, ...] | np.ndarray) -> str:
    return f"({_num(p[0])}, {_num(p[1])})"


def _label(action: str, args: list) -> str:
    return f"{action}({', '.join(map(str, args))})"


class _Checker:
    """Replays a typed solution against the problem, raising _Stop at the first violation."""

    def __init__(self, domain: Domain, problem: Problem, scene: Scene, sol: SolutionData) -> None:
        self.domain, self.problem, self.scene, self.sol = domain, problem, scene, sol
        self.arm = scene.arm
        self.continuous = np.array([lim is None for lim in self.arm.limits], dtype=bool)
        self.resolution = min(sol.resolution, scene.planner.resolution, MAX_RESOLUTION)  # no file makes it coarser
        self.spacing = self.resolution / SAMPLES_PER_RESOLUTION
        self.obstacles = [Fixed(f"obstacle {n!r}", b) for n, b in scene.obstacles.items()]
        self.resting: dict[str, Box] = {}
        self.held: Held | None = None
        self.released: set[str] = set()  # objects the next motion's last link may touch
        self._boxes: dict = {}  # each fixed box's geometry, made once for every motion (see SceneGeometry)
        self.q = np.asarray(sol.start, dtype=float)
        self.states: list = []
        self.report = CheckReport(ok=True, resolution=self.resolution, spacing=self.spacing)

    def stop(self, kind: str, message: str, **where: Any) -> _Stop:
        return _Stop(Violation(kind, message, **where))

    # --- task level --------------------------------------------------------

    def header(self) -> None:
        sol = self.sol
        if sol.domain != self.domain.name:
            raise self.stop("header", f"the solution is for domain {sol.domain!r}, not {self.domain.name!r}")
        if sol.problem != self.problem.name:
            raise self.stop("header", f"the solution is for problem {sol.problem!r}, not {self.problem.name!r}")
        if sol.status != "solved":
            raise self.stop("header", f"the solution's status is {sol.status!r}: there is no solution to check")

    def plan(self) -> None:
        steps = [(a, tuple(args)) for a, args, _ in self.sol.plan]
        v = validate(self.domain, self.problem, steps, self.sol.cost)
        if not v.ok:
            msg = v.errors[0] if v.errors else "the task plan is not valid"
            m = re.match(r"step (\d+) ", msg)
            raise self.stop("plan", f"task plan: {msg}", step=int(m.group(1)) if m else None)
        costs = [c for _, _, c in self.sol.plan]
        if all(c is not None for c in costs) and sum(costs) != self.sol.cost:  # integers: exact, also past 2**53
            raise self.stop("plan", f"task plan: the step costs add up to {sum(costs)}, "
                                    f"not the claimed {self.sol.cost}")
        self.states = v.states

    # --- the initial scene -------------------------------------------------

    def initial(self) -> None:
        entries = self._initial_entries()
        slots: dict[tuple[str, int], str] = {}
        for name in self.scene.objects:
            e = entries[name]
            self._initial_place(e)
            taken = slots.setdefault((e.location, e.slot), name)
            if taken != name:
                raise self.stop("initial", f"initial scene: {taken!r} and {name!r} both start on slot {e.slot} "
                                           f"of {e.location!r}", part=f"object {name!r}", other=f"object {taken!r}")
            self.resting[name] = Box(e.pose[:2], self.scene.objects[name].size, e.pose[2])
        self._initial_overlaps()
        self._start()

    def _initial_entries(self) -> dict[str, InitialEntry]:
        entries: dict[str, InitialEntry] = {}
        for e in self.sol.initial:
            if e.obj not in self.scene.objects:
                raise self.stop("initial", f"initial scene: {e.obj!r} is not an object of the scene",
                                part=f"object {e.obj!r}")
            if e.obj in entries:
                raise self.stop("initial", f"initial scene: {e.obj!r} has two initial entries",
                                part=f"object {e.obj!r}")
            entries[e.obj] = e
        for name in self.scene.objects:
            if name not in entries:
                raise self.stop("initial", f"initial scene: no initial entry for {name!r}", part=f"object {name!r}")
        return entries

    def _initial_place(self, e: InitialEntry) -> None:
        """One object's initial entry against the init facts, the location's slots and the scene."""
        part = f"object {e.obj!r}"
        pred = self.scene.placement
        facts = sorted(f[2] for f in self.problem.init_facts if len(f) == 3 and f[0] == pred and f[1] == e.obj)
        if e.location not in facts:
            has = ", ".join(f"{pred}({e.obj}, {loc})" for loc in facts) or f"no {pred}({e.obj}, ...) fact"
            raise self.stop("initial", f"initial scene: {e.obj!r} starts at {e.location!r}, but the problem's "
                                       f"init has {has}", part=part, other=f"location {e.location!r}")
        place = self.scene.locations.get(e.location)
        if place is None or not 0 <= e.slot < len(place.slots):
            raise self.stop("initial", f"initial scene: {e.obj!r} starts on slot {e.slot} of {e.location!r}, "
                                       "which has no such slot", part=part, other=f"location {e.location!r}")
        slot = place.slots[e.slot]
        if not _near_xy(e.pose, slot):
            raise self.stop("initial", f"initial scene: {e.obj!r} starts at {_fmt_xy(e.pose)}, not on slot "
                                       f"{e.slot} of {e.location!r} at {_fmt_xy(slot)}", part=part,
                            other=f"location {e.location!r}")
        known = self.scene.initial.get(e.obj)
        if known is not None and (known.location != e.location or known.slot != e.slot
                                  or not _near_pose(e.pose, known.pose)):
            raise self.stop("initial", f"initial scene: {e.obj!r} starts on slot {e.slot} of {e.location!r} "
                                       f"at {_fmt_xy(e.pose)}, but the problem's scene puts it on slot "
                                       f"{known.slot} of {known.location!r}", part=part,
                            other=f"location {known.location!r}")

    def _initial_overlaps(self) -> None:
        names = list(self.resting)
        for i, a in enumerate(names):
            for f in self.obstacles:
                if boxes_overlap(self.resting[a], f.box):
                    raise self.stop("initial", f"initial scene: object {a!r} overlaps {f.label}",
                                    part=f"object {a!r}", other=f.label)
            for b in names[i + 1:]:
                if boxes_overlap(self.resting[a], self.resting[b]):
                    raise self.stop("initial", f"initial scene: object {a!r} overlaps object {b!r}",
                                    part=f"object {a!r}", other=f"object {b!r}")

    def _start(self) -> None:
        q = self.q
        given = np.asarray(self.scene.start, dtype=float)
        if given.shape == q.shape and np.any(np.where(self.continuous, np.abs(wrap(q - given)), np.abs(q - given))
                                             > CONTINUITY_TOL):
            raise self.stop("continuity", f"the solution starts at {_fmt_q(q, 10)}, but the problem's arm starts "
                                          f"at {_fmt_q(given, 10)}", configuration=q.tolist())
        bad = self._out_of_limits(q[None])
        if bad is not None:
            raise self.stop("limits", f"start configuration {_fmt_q(q)}: {self._limit_text(q, bad[1])}",
                            configuration=q.tolist(), part=f"joint {bad[1]}")
        hit = SceneGeometry(self.arm, self._fixed(), None, frozenset(), self._boxes).first_hit(q[None])
        self.report.configurations += 1
        if hit is not None:
            raise self.stop("collision", f"start configuration {_fmt_q(q)}: {hit.part} hits {hit.other}",
                            configuration=q.tolist(), part=hit.part, other=hit.other)

    # --- motions -----------------------------------------------------------

    def motions(self) -> None:
        done = 0  # steps whose agreement has been checked
        last_step = 0
        for m in self.sol.motions:
            if last_step <= m.step <= len(self.sol.plan):  # the steps before this motion's are complete
                for k in range(done + 1, m.step):
                    self.agreement(k, m.index - 1)
                done = max(done, m.step - 1)
            self._step_of(m, last_step)
            last_step = m.step
            self.motion(m)
        for k in range(done + 1, len(self.sol.plan) + 1):
            self.agreement(k, len(self.sol.motions))

    def _prefix(self, m: MotionData) -> str:
        role = m.role or m.skill
        return (f"step {m.step} {_label(m.action, m.args)}, motion {m.index}" + (f" ({role})" if role else "")
                + ": ")

    def _step_of(self, m: MotionData, last_step: int) -> None:
        """The motion belongs to a plan step, in order, with that step's action and a skill."""
        n = len(self.sol.plan)
        where = dict(step=m.step, motion=m.index, configuration=m.path[0].tolist())
        if not 1 <= m.step <= n:
            raise self.stop("step", f"motion {m.index}: step {m.step} is not a step of the {n}-step plan", **where)
        if m.step < last_step:
            raise self.stop("step", f"{self._prefix(m)}comes after a motion of step {last_step}", **where)
        action, args, _ = self.sol.plan[m.step - 1]
        if m.action != action or list(m.args) != list(args):
            raise self.stop("step", f"{self._prefix(m)}is not plan step {m.step}, which is {_label(action, args)}",
                            **where)
        act = self.domain.actions.get(action)
        if act is not None and act.skill is None:
            raise self.stop("step", f"{self._prefix(m)}action {action!r} binds no skill, so it has no motions",
                            **where)
        if act is not None and m.skill and m.skill != act.skill.name:
            raise self.stop("step", f"{self._prefix(m)}the motion says it is of skill {m.skill!r}, but action "
                                    f"{action!r} binds the skill {act.skill.name!r}", **where)

    def motion(self, m: MotionData) -> None:
        prefix = self._prefix(m)
        where = dict(step=m.step, motion=m.index)
        first = m.path[0]
        diff = np.abs(first - self.q)
        diff = np.where(self.continuous, np.abs(wrap(diff)), diff)  # a continuous joint 2 pi round is where it was
        if np.any(diff > CONTINUITY_TOL):
            before = f"motion {m.index - 1} ended at" if m.index > 1 else "the start configuration is"
            j = int(np.argmax(diff))
            raise self.stop("continuity", f"{prefix}starts at {_fmt_q(first, 10)}, but {before} {_fmt_q(self.q, 10)} "
                                          f"(joint {j} differs by {diff[j]:.3g})", configuration=first.tolist(),
                            **where)
        held = self.held.name if self.held else None
        if m.holding != held:
            says = f"holding {m.holding!r}" if m.holding else "holding nothing"
            is_ = f"holds {held!r}" if held else "holds nothing"
            raise self.stop("holding", f"{prefix}says it is {says}, but after the edits so far the arm {is_}",
                            configuration=first.tolist(), part=f"held {held!r}" if held else "",
                            other=f"object {m.holding!r}" if m.holding else "", **where)
        self._path(m, prefix, where)
        self.report.motions += 1
        self.report.waypoints += len(m.path)
        self.q = m.path[-1]
        self.released = set()
        for edit in m.edits:
            self._edit(edit, prefix, where)

    def _geometry_for(self, m: MotionData) -> SceneGeometry:
        """This motion's scene: what rests, what is held, which contacts the last link may make."""
        picked = {e.obj for e in m.edits if e.kind == "pick"}
        allowed = frozenset(f"object {n!r}" for n in (picked | self.released) if n in self.resting)
        return SceneGeometry(self.arm, self._fixed(), self.held, allowed, self._boxes)

    def _fixed(self) -> list[Fixed]:
        return self.obstacles + [Fixed(f"object {n!r}", b) for n, b in self.resting.items()]

    def _path(self, m: MotionData, prefix: str, where: dict) -> None:
        """Limits on every waypoint, then collisions on the samples up to the first waypoint out of limits."""
        path = m.path
        bad = self._out_of_limits(path)
        upto = len(path) if bad is None else bad[0]  # waypoints before the bad one are sampled
        if upto >= 1:
            qs, seg, t = self._samples(path[:upto])
            hit = self._geometry_for(m).first_hit(qs)
            self.report.configurations += len(qs) if hit is None else hit.row + 1
            if hit is not None:
                self._collision(m, prefix, where, qs, seg, t, hit)
        if bad is not None:
            w, j = bad
            q = path[w]
            raise self.stop("limits", f"{prefix}configuration {_fmt_q(q)} (waypoint {w + 1}): "
                                      f"{self._limit_text(q, j)}", configuration=q.tolist(), part=f"joint {j}",
                            waypoint=w + 1, **where)

    def _collision(self, m: MotionData, prefix: str, where: dict, qs: np.ndarray, seg: np.ndarray,
                   t: np.ndarray, hit: Hit) -> None:
        q = qs[hit.row]
        if len(m.path) == 1:
            at, extra = "waypoint 1", dict(waypoint=1)
        else:
            s, tt = int(seg[hit.row]) + 1, float(t[hit.row])
            at, extra = f"segment {s}, t={tt:.2f}", dict(segment=s, t=tt)
        raise self.stop("collision", f"{prefix}configuration {_fmt_q(q)} ({at}): {hit.part} hits {hit.other}",
                        configuration=q.tolist(), part=hit.part, other=hit.other, **extra, **where)

    def _samples(self, path: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every segment re-sampled at ``spacing`` (max-norm), ends included: rows, segment index, fraction."""
        if len(path) == 1:
            return path.copy(), np.zeros(1, dtype=int), np.zeros(1)
        a = path[:-1]
        d = path[1:] - a
        d = np.where(self.continuous, wrap(d), d)  # the shorter way round on continuous joints
        n = np.maximum(1, np.ceil(np.max(np.abs(d), axis=1) / self.spacing - 1e-12))  # floats: no int overflow
        if float((n + 1).sum()) > MAX_SAMPLES_PER_MOTION:
            need = float((n + 1).sum())
            count = f"{need:,.0f}" if need < 1e15 else f"{need:.3g}"  # not 300 digits for a resolution of 1e-300
            raise InputError(f"a motion of the solution would need {count} configurations checked at "
                             f"{self.spacing:g} rad, more than {MAX_SAMPLES_PER_MOTION:,}",
                             "this is no trajectory tamp wrote; check the file")
        n = n.astype(int)
        counts = n + 1
        seg = np.repeat(np.arange(len(a)), counts)
        k = np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)
        t = k / np.repeat(n, counts)
        return a[seg] + t[:, None] * d[seg], seg, t

    def _out_of_limits(self, qs: np.ndarray) -> tuple[int, int] | None:
        """(row, joint) of the first value outside a bounded joint's limits, or None."""
        for row, q in enumerate(qs):
            for j, lim in enumerate(self.arm.limits):
                if lim is not None and not lim[0] - LIMIT_TOL <= q[j] <= lim[1] + LIMIT_TOL:
                    return row, j
        return None

    def _limit_text(self, q: np.ndarray, j: int) -> str:
        lo, hi = self.arm.limits[j]
        return f"joint {j} = {q[j]:.6g} is outside its limits [{lo:.6g}, {hi:.6g}]"

    # --- scene edits -------------------------------------------------------

    def _edit(self, e: Edit, prefix: str, where: dict) -> None:
        q = self.q
        ee = end_effector(self.arm, q)
        at = dict(configuration=q.tolist(), **where)
        if e.kind == "pick":
            self._pick(e, ee, prefix, at)
        else:
            self._release(e, ee, prefix, at)

    def _pick(self, e: Edit, ee: tuple[float, float, float], prefix: str, at: dict) -> None:
        part = f"object {e.obj!r}"
        if self.held is not None:
            raise self.stop("edit", f"{prefix}picks {e.obj!r} while holding {self.held.name!r}", part=part, **at)
        box = self.resting.get(e.obj)
        if box is None:
            raise self.stop("edit", f"{prefix}picks {e.obj!r}, which is not resting in the scene", part=part, **at)
        dist = math.hypot(ee[0] - box.center[0], ee[1] - box.center[1])
        if dist > POSE_TOL:
            raise self.stop("edit", f"{prefix}picks {e.obj!r} with the end effector at {_fmt_xy(ee)}, "
                                    f"{dist:.3g} from its center {_fmt_xy(box.center)}", part=part, **at)
        grasp = relative(ee, (box.center[0], box.center[1], box.angle))
        self.held = Held(e.obj, box.size, grasp)
        del self.resting[e.obj]

    def _release(self, e: Edit, ee: tuple[float, float, float], prefix: str, at: dict) -> None:
        part = f"object {e.obj!r}"
        if self.held is None or self.held.name != e.obj:
            holds = f"holds {self.held.name!r}" if self.held else "holds nothing"
            raise self.stop("edit", f"{prefix}releases {e.obj!r}, but the arm {holds}", part=part, **at)
        pose = compose(ee, self.held.grasp)
        if not _near_pose(pose, e.pose):
            raise self.stop("edit", f"{prefix}releases {e.obj!r} at {_fmt_pose(pose)}, but the edit says "
                                    f"{_fmt_pose(e.pose)}", part=part, **at)
        place = self.scene.locations.get(e.location)
        if place is None or not 0 <= e.slot < len(place.slots):
            raise self.stop("edit", f"{prefix}releases {e.obj!r} on slot {e.slot} of {e.location!r}, "
                                    "which has no such slot", part=part, other=f"location {e.location!r}", **at)
        slot = place.slots[e.slot]
        if not _near_xy(pose, slot):
            raise self.stop("edit", f"{prefix}releases {e.obj!r} at {_fmt_xy(pose)}, not on slot {e.slot} of "
                                    f"{e.location!r} at {_fmt_xy(slot)}", part=part,
                            other=f"location {e.location!r}", **at)
        for other, box in self.resting.items():
            if _near_xy(box.center, slot):
                raise self.stop("edit", f"{prefix}releases {e.obj!r} on slot {e.slot} of {e.location!r}, "
                                        f"where {other!r} rests", part=part, other=f"object {other!r}", **at)
        self.resting[e.obj] = Box(pose[:2], self.held.size, float(wrap(pose[2])))
        self.held = None
        self.released.add(e.obj)

    # --- symbolic and geometric agree ---------------------------------------

    def agreement(self, k: int, motion: int) -> None:
        """After step k, every object rests where the symbolic state places it, or is held if it places it nowhere."""
        facts = self.states[k][0]
        pred = self.scene.placement
        action, args, _ = self.sol.plan[k - 1]
        prefix = f"after step {k} {_label(action, args)}: "
        where = dict(step=k, motion=motion or None, configuration=self.q.tolist())
        for name in self.scene.objects:
            wanted = sorted(f[2] for f in facts if len(f) == 3 and f[0] == pred and f[1] == name)
            says = ", ".join(f"{pred}({name}, {loc})" for loc in wanted)
            part = f"object {name!r}"
            if self.held is not None and self.held.name == name:
                if wanted:
                    raise self.stop("agreement", f"{prefix}{name!r} is held, but the plan has {says}",
                                    part=part, other=f"location {wanted[0]!r}", **where)
                continue
            box = self.resting[name]
            found = self._slot_at(box.center)
            if not wanted:
                raise self.stop("agreement", f"{prefix}{name!r} rests {self._where_text(box, found)}, but the plan "
                                             f"has no {pred}({name}, ...): it should be held", part=part, **where)
            for loc in wanted:
                if found is None or found[0] != loc:
                    raise self.stop("agreement", f"{prefix}{name!r} rests {self._where_text(box, found)}, but "
                                                 f"the plan has {pred}({name}, {loc})", part=part,
                                    other=f"location {loc!r}", **where)

    def _slot_at(self, xy: tuple[float, ...]) -> tuple[str, int] | None:
        for place in self.scene.locations.values():
            for i, slot in enumerate(place.slots):
                if _near_xy(xy, slot):
                    return place.name, i
        return None

    @staticmethod
    def _where_text(box: Box, found: tuple[str, int] | None) -> str:
        if found is None:
            return f"at {_fmt_xy(box.center)}, on no slot"
        return f"on slot {found[1]} of {found[0]!r}"


def _near_xy(a: tuple[float, ...] | np.ndarray, b: tuple[float, ...]) -> bool:
    return abs(float(a[0]) - float(b[0])) <= POSE_TOL and abs(float(a[1]) - float(b[1])) <= POSE_TOL


def _near_pose(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return _near_xy(a, b) and angle_close(float(a[2]), float(b[2]), POSE_TOL)


def _fmt_pose(p: tuple[float, ...]) -> str:
    """x, y and the angle wrapped to [-pi, pi), the way poses are compared."""
    return f"({_num(p[0])}, {_num(p[1])}, {_num(wrap(p[2]))})"


def check_solution(domain: Domain, problem: Problem, scene: Scene, solution: dict, file: str = "") -> CheckReport:
    """Check a parsed solution against every invariant; the report names the first violation.

    Raises InputError when the solution is ill-shaped (a missing key, a
    wrong type, a configuration with the wrong number of joints).
    """
    t0 = time.perf_counter()
    sol = parse_solution(solution, file)
    checker = _Checker(domain, problem, scene, sol)
    try:
        checker.header()
        if sol.start.size and sol.start.size != scene.arm.dof:
            raise checker.stop("header", f"the solution's configurations have {sol.start.size} joints, the "
                                         f"scene's arm has {scene.arm.dof}: it was made for another scene")
        checker.plan()
        checker.initial()
        checker.motions()
    except InputError as e:  # found while checking (a motion too long to re-check): the file's, said so
        if e.location is None or not e.location.file:
            raise InputError(e.message, e.hint, Location(file or "<solution>")) from None
        raise
    except _Stop as stop:
        checker.report.ok = False
        checker.report.violation = stop.violation
    checker.report.seconds = time.perf_counter() - t0
    return checker.report
