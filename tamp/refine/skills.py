"""Motion skills by name: what a grounded action asks the arm to do.

A skill declares its parameters (objects the arm can carry, locations of the
scene) and what it does to the scene; its ``run`` turns a geometric state
and bound arguments into motions. It yields its geometric choices lazily,
best first (other IK branches of a grasp, other free slots); the loop takes
the first that works and, for a fresh seed, asks again. A skill never
mutates anything: states are values, and planning goes through the loop's
cached ``motion`` call.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from tamp.errors import InputError, Location
from tamp.lang import expr as E
from tamp.lang.check import suggest
from tamp.lang.model import Domain, Problem
from tamp.motion import World
from tamp.refine.geo import Geometry, GeoState
from tamp.refine.model import Placement, Scene
from tamp.refine.records import MotionRecord

OBJECT, LOCATION = "object", "location"
MAX_BRANCHES = 3  # other IK branches of a grasp tried after the planner's own choice


class Infeasible(Exception):
    """A skill cannot start from this state; ``static`` when no state could help (only the binding matters)."""

    def __init__(self, reason: str, static: bool = False) -> None:
        super().__init__(reason)
        self.reason, self.static = reason, static


class MotionContext(Protocol):
    """What a skill may ask of the refinement loop."""

    geometry: Geometry

    def motion(self, geo: GeoState, goals: np.ndarray, world: World, *, role: str, holding: str | None,
               attempt: int, goal: str, detail: str = "") -> MotionRecord: ...


@dataclass
class Choice:
    """One way a skill succeeded: its motions in order and the state they lead to."""

    motions: list[MotionRecord]
    geo: GeoState
    note: str = ""  # which choice this is, for the log (the IK branch of a grasp)


@dataclass(frozen=True)
class SkillParam:
    name: str
    kind: str  # OBJECT or LOCATION


@dataclass(frozen=True)
class SkillSpec:
    name: str
    params: tuple[SkillParam, ...]
    doc: str
    effect: str  # what it does to the scene, in words
    run: Callable[[MotionContext, GeoState, tuple, int], Iterator[Choice]]
    rest_needed: tuple[int, ...] = ()  # arguments (locations) that need a rest pose

    @property
    def signature(self) -> str:
        return f"{self.name}({', '.join(p.name for p in self.params)})"


# --- the pieces: reach for an object, put it down ---------------------------------


def _resting_at(geo: GeoState, obj: str, location: str) -> Placement:
    if geo.held is not None:
        raise Infeasible(f"the arm already holds '{geo.held[0]}'")
    p = geo.placement(obj)
    if p is None:
        raise Infeasible(f"'{obj}' is not resting anywhere")
    if p.location != location:
        raise Infeasible(f"'{obj}' rests at '{p.location}', not at '{location}'")
    return p


def _grasps(ctx: MotionContext, geo: GeoState, obj: str, p: Placement, attempt: int) -> Iterator[Choice]:
    """Move the empty arm to grasp ``obj``: to any IK branch first, then to each other branch on its own."""
    g = ctx.geometry
    goals = g.goals(_hand_pose(g, p))
    world = g.world(geo, allow=frozenset({obj}))
    what = f"grasp '{obj}' at {p.location} slot {p.slot}"

    n = len(goals)

    def grasp(idx: np.ndarray) -> tuple[Choice | None, int]:
        detail = (f"IK branch {int(idx[0]) + 1} of {n} on its own" if len(idx) == 1 and n > 1
                  else f"any of its {n} IK branches" if n > 1 else "")
        rec = ctx.motion(geo, goals[idx], world, role="approach", holding=None, attempt=attempt, goal=what,
                         detail=detail)
        if not rec:
            return None, -1
        end = tuple(float(v) for v in rec.path[-1])
        rec.edits = [{"pick": obj}]
        reached = int(idx[np.argmin(np.abs(goals[idx] - rec.path[-1]).max(axis=1))])
        note = f"grasped in IK branch {reached + 1} of {n}" if n > 1 else ""
        return Choice([rec], geo.picked(obj, end, g.grasp_of(end, p)), note), reached

    first, reached = grasp(np.arange(len(goals)))
    if first is None:  # the planner had every branch to aim at
        return
    yield first
    for i in [j for j in range(len(goals)) if j != reached][:MAX_BRANCHES]:
        other, _ = grasp(np.array([i]))
        if other is not None:
            yield other


def _hand_pose(g: Geometry, p: Placement) -> tuple[float, ...]:
    """Where the hand grasps an object: its center, turned as the slot says when the slot gives an angle."""
    slot = g.scene.locations[p.location].slots[p.slot]
    return p.pose if len(slot) == 3 else p.pose[:2]


def _free_slots(g: Geometry, geo: GeoState, obj: str, location: str) -> list[int]:
    """Slots of ``location`` nobody rests on and where ``obj`` could rest in some orientation."""
    place = g.scene.locations[location]
    taken = geo.occupied(location)
    size = g.scene.objects[obj].size
    inner = min(size) / 2  # the object covers this disc around its center in every orientation
    blocked = {i: next((name for name, box in g.scene.obstacles.items() if _disc_hits_box(s[0], s[1], inner, box)),
                       None) for i, s in enumerate(place.slots)}
    fits = [i for i in range(len(place.slots)) if blocked[i] is None]
    if not fits:
        raise Infeasible(f"'{obj}' does not fit on any slot of '{location}': in every orientation it would "
                         f"overlap an obstacle there", static=True)
    free = [i for i in fits if i not in taken]
    if not free:  # every slot named: the ones taken by whom, the ones an obstacle covers for this object by which
        who = ", ".join(f"slot {i}: '{taken[i]}'" if i in taken else f"slot {i}: blocked for it by obstacle "
                        f"'{blocked[i]}'" for i in sorted(set(taken) | {i for i, b in blocked.items() if b}))
        raise Infeasible(f"no free slot at '{location}' for '{obj}' ({who})")
    return free


def _disc_hits_box(x: float, y: float, r: float, box) -> bool:
    c, s = math.cos(box.angle), math.sin(box.angle)
    dx, dy = x - box.center[0], y - box.center[1]
    lx, ly = abs(c * dx + s * dy), abs(-s * dx + c * dy)
    ex, ey = max(lx - box.size[0] / 2, 0.0), max(ly - box.size[1] / 2, 0.0)
    return ex * ex + ey * ey < r * r - 1e-12


def _ordinal(k: int) -> str:
    """1st, 2nd, 3rd, 4th, ..., 11th, 12th, 13th, 21st."""
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def _placements(ctx: MotionContext, geo: GeoState, location: str, attempt: int, after: str = "") -> Iterator[Choice]:
    """Carry the held object to each free slot of ``location`` in turn, and release it there (``after``: which
    grasp it follows, for the log)."""
    g = ctx.geometry
    assert geo.held is not None
    obj, grasp = geo.held
    world = g.world(geo)
    free = _free_slots(g, geo, obj, location)
    for k, slot in enumerate(free, 1):
        pose = g.scene.locations[location].slots[slot]  # with an angle, the hand turns to it (3+ links)
        # slots are named by their index in 'slots:' (from 0), as everywhere; the choice is counted from 1, in
        # words that cannot be read as a slot's index ("slot 0 [free slot 1 of 3]" could)
        detail = ", ".join(x for x in (after, f"{_ordinal(k)} of {len(free)} free slots" if len(free) > 1 else "")
                           if x)
        rec = ctx.motion(geo, g.goals(pose), world, role="carry", holding=obj, attempt=attempt,
                         goal=f"put '{obj}' on {location} slot {slot}", detail=detail)
        if not rec:
            continue
        end = tuple(float(v) for v in rec.path[-1])
        placement = Placement(location, slot, g.released_pose(end, grasp))
        rec.edits = [{"release": obj, "location": location, "slot": slot, "pose": list(placement.pose)}]
        yield Choice([rec], geo.put(end, placement))


# --- the skills ------------------------------------------------------------------


def _transfer(ctx: MotionContext, geo: GeoState, args: tuple, attempt: int) -> Iterator[Choice]:
    obj, frm, to = args
    p = _resting_at(geo, obj, frm)
    _free_slots(ctx.geometry, geo, obj, to)  # fail before any planning when nothing could work
    for grasp in _grasps(ctx, geo, obj, p, attempt):
        for put in _placements(ctx, grasp.geo, to, attempt, grasp.note):
            yield Choice(grasp.motions + put.motions, put.geo)


def _pick(ctx: MotionContext, geo: GeoState, args: tuple, attempt: int) -> Iterator[Choice]:
    obj, frm = args
    yield from _grasps(ctx, geo, obj, _resting_at(geo, obj, frm), attempt)


def _place(ctx: MotionContext, geo: GeoState, args: tuple, attempt: int) -> Iterator[Choice]:
    obj, to = args
    if geo.held is None or geo.held[0] != obj:
        raise Infeasible(f"the arm does not hold '{obj}'" + (f" (it holds '{geo.held[0]}')" if geo.held else ""))
    yield from _placements(ctx, geo, to, attempt)


def _move_empty(ctx: MotionContext, geo: GeoState, args: tuple, attempt: int) -> Iterator[Choice]:
    _frm, to = args
    if geo.held is not None:
        raise Infeasible(f"the arm holds '{geo.held[0]}'; move-empty needs an empty hand")
    g = ctx.geometry
    rest = g.scene.locations[to].rest
    assert rest is not None  # checked at load time
    rec = ctx.motion(geo, g.goals(rest), g.world(geo), role="move", holding=None, attempt=attempt,
                     goal=f"rest at {to}")
    if rec:
        yield Choice([rec], geo.moved(tuple(float(v) for v in rec.path[-1])))


SKILLS: dict[str, SkillSpec] = {s.name: s for s in (
    SkillSpec("transfer", (SkillParam("object", OBJECT), SkillParam("from", LOCATION), SkillParam("to", LOCATION)),
              "move the empty arm to a grasp of the object in its slot at 'from', grasp it, carry it to a free "
              "slot at 'to' and release it", "the object moves from its slot at 'from' to a slot at 'to'",
              _transfer),
    SkillSpec("move-empty", (SkillParam("from", LOCATION), SkillParam("to", LOCATION)),
              "move the empty arm to the rest pose of 'to' (it starts wherever it is)", "none", _move_empty,
              rest_needed=(1,)),
    SkillSpec("pick", (SkillParam("object", OBJECT), SkillParam("from", LOCATION)),
              "move the empty arm to a grasp of the object at 'from' and grasp it",
              "the object leaves its slot and moves with the hand", _pick),
    SkillSpec("place", (SkillParam("object", OBJECT), SkillParam("to", LOCATION)),
              "carry the held object to a free slot at 'to' and release it",
              "the held object rests on a slot at 'to'", _place),
)}


# --- load-time checks of the domain's skill calls ---------------------------------------


def check_skill_names(domain: Domain) -> list[InputError]:
    """Without a scene only the names are checked: the skills exist."""
    errors = []
    for action in domain.actions.values():
        call = action.skill
        if call is not None and call.name not in SKILLS:
            errors.append(InputError(f"action '{action.name}' binds the unknown skill '{call.name}'",
                                     suggest(call.name, SKILLS), call.loc))
    return errors


def check_skill_calls(domain: Domain, problem: Problem, scene: Scene | None) -> list[InputError]:
    """With a scene: arity, and every object an argument can take is of the skill's kind.

    ``scene`` is None when the scene itself had errors: the arity is still checked.
    """
    errors = check_skill_names(domain)
    for action in domain.actions.values():
        call = action.skill
        if call is None or call.name not in SKILLS:
            continue
        spec = SKILLS[call.name]
        loc = call.loc

        def err(msg: str, hint: str, at: Location | None = loc) -> None:
            errors.append(InputError(f"action '{action.name}': {msg}", hint, at))

        if len(call.args) != len(spec.params):
            err(f"skill '{spec.name}' takes {len(spec.params)} argument{'s' if len(spec.params) != 1 else ''} "
                f"({', '.join(p.name for p in spec.params)}), got {len(call.args)}", f"write {spec.signature}")
            continue
        if scene is None:
            continue
        ptypes = {p.name: p.type for p in action.parameters}
        for i, (arg, param) in enumerate(zip(call.args, spec.params)):
            values, shown = _arg_values(arg, ptypes, domain, problem)
            if values is None:
                err(f"argument {i + 1} of '{spec.name}' ({param.name}) must be a {param.kind}, not {shown}",
                    "pass a parameter whose type holds scene objects or locations")
                continue
            known = scene.objects if param.kind == OBJECT else scene.locations
            section = "objects" if param.kind == OBJECT else "locations"
            missing = [v for v in values if v not in known]
            if missing:
                err(f"argument {i + 1} of '{spec.name}' ({param.name}) is {shown}, which can be "
                    f"{', '.join(repr(m) for m in missing[:4])}{', ...' if len(missing) > 4 else ''}: "
                    f"not a scene {param.kind}", f"add {'it' if len(missing) == 1 else 'them'} under the scene's "
                    f"'{section}:', or pass another parameter")
                continue
            if i in spec.rest_needed:
                no_rest = [v for v in values if scene.locations[v].rest is None]
                if no_rest:
                    err(f"skill '{spec.name}' moves the empty arm to the rest pose of {shown}, but "
                        f"{', '.join(repr(v) for v in no_rest)} has no rest pose",
                        f"add 'rest: [x, y]' to {', '.join(no_rest)} under the scene's 'locations:'")
    return errors


def _arg_values(arg: E.Expr, ptypes: dict, domain: Domain, problem: Problem) -> tuple[list[str] | None, str]:
    """The objects an argument can stand for, and how to name it in a message."""
    if isinstance(arg, E.Var):
        t = ptypes.get(arg.name)
        if not isinstance(t, str):
            return None, f"the integer parameter '?{arg.name}'"
        return problem.objects_of(domain, t), f"'?{arg.name}' (type {t})"
    if isinstance(arg, E.Obj):
        return [arg.name], f"'{arg.name}'"
    return None, f"'{E.unparse(arg)}'"
