"""The problem's ``scene:`` section -> a checked ``Scene``.

Every mistake is reported with its file:line:col and a hint, all of a scene
at once, like the rest of the language. Where each object starts is not
written in the scene: it follows from the init facts of the placement
predicate (``at(wolf, left)``), which the loader infers or is told.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import numpy as np

from tamp.errors import ErrorList, InputError, Location
from tamp.lang.check import closest, suggest
from tamp.lang.model import Domain, Problem
from tamp.lang.yamlio import Y
from tamp.motion import PLANNERS, ArmSpec, Box, World, reach
from tamp.motion.planners.base import MIN_RANGE
from tamp.motion.arm import MAX_EXTENT, ik
from tamp.motion.finite import MAX_ANGLE
from tamp.refine.model import MAX_ITERATIONS, MAX_RESOLUTION, MIN_RESOLUTION, Place, Placement, PlannerSettings, Pose, Scene, SceneObject
from tamp.refine.shapes import overlap

SCENE_KEYS = {"arm", "locations", "objects", "obstacles", "planner", "placement", "description"}
def _exact(v: float) -> str:
    """A number as written when short (3.0000000001 is not 3, 1000000.5 not 1e+06), else to 6 digits."""
    text = repr(float(v))
    return text if len(text) <= 20 else f"{v:.6g}"


GEOMETRY_BOUND = min(MAX_EXTENT, MAX_ANGLE)  # every coordinate, size and angle of a scene is at most this in size
ARM_KEYS = {"base", "links", "start"}
LINK_KEYS = {"length", "width", "limits"}
PLACE_KEYS = {"slots", "rest"}
OBJECT_KEYS = {"size"}
OBSTACLE_KEYS = {"center", "size", "angle"}
PLANNER_KEYS = {"name", "params", "budget", "time-limit", "seed", "resolution", "retries"}
BUDGET_KEYS = {"iterations", "seconds"}
DOC = "see docs/language.md, 'The scene'"


def _describe(y: Y) -> str:
    """A value as the YAML file shows it."""
    v = y.value
    if y.is_map:
        return "a mapping"
    if y.is_list:
        return f"a list of {len(v)}" if v else "an empty list"
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "nothing (null)"
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, int) and abs(v) >= 10 ** 30:  # said in a line, not echoed whole
        return f"a number of {len(str(abs(v))):,} digits, far too large"
    return repr(v) if isinstance(v, str) else f"{v}"


_NUMBER_TEXT = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)")


def _as_number(v):
    """Ints and floats; also what PyYAML leaves a string but is a number (``1e3``, ``2e-9``)."""
    if isinstance(v, str) and _NUMBER_TEXT.fullmatch(v.strip()):
        f = float(v)
        return int(f) if f.is_integer() and "." not in v and abs(f) < 2 ** 53 else f
    return v


def _is_number(v) -> bool:
    v = _as_number(v)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:  # an integer beyond any float (309 digits or more): no scene's number
        return False


class _SceneReader:
    def __init__(self, domain: Domain, problem: Problem, y: Y):
        self.domain, self.problem, self.y = domain, problem, y
        self.file = problem.file
        self.errors: list[InputError] = []
        self.refused_slots: set[str] = set()  # locations with a slot reported bad: their slot count is not a cause
        self.not_mappings: set[int] = set()  # the sections reported as not a mapping (by id): said once

    def err(self, msg: str, hint: str, loc: Location) -> None:
        self.errors.append(InputError(msg, hint, loc))

    # --- typed access ---------------------------------------------------------

    def keys(self, y: Y, allowed: set[str], required: tuple[str, ...], what: str) -> bool:
        """Report unknown and missing keys; read a misspelt key as the one it is closest to, when that one is
        absent (as the domain and problem loader does): 'lenght: 1.0' is one error, not also 'missing length'."""
        if not y.is_map:
            self.err(f"{what} must be a mapping", f"got {_describe(y)}; {DOC}", y.loc)
            return False
        for k, kloc in list(y.keys.items()):
            if k not in allowed:
                close = closest(k, allowed)
                if close is not None and close not in y.value:
                    y.value[close] = y.value[k]  # error recovery: the value is checked as what was meant
                self.err(f"unknown key '{k}' in {what}", suggest(k, allowed), kloc)
        for k in required:
            if k not in y.value:
                self.err(f"missing field '{k}' in {what}", f"add '{k}: ...'; {DOC}", y.loc)
        return all(k in y.value for k in required)

    def number(self, y: Y, what: str, positive: bool = False, integer: bool = False,
               example: str | None = None, bound: float | None = None) -> float | None:
        """``bound``: a geometric number (a length, a coordinate, an angle) is at most this in size."""
        v = _as_number(y.value)
        if integer and isinstance(v, float) and math.isfinite(v) and v.is_integer() and abs(v) <= 2 ** 62:
            v = int(v)  # 5.0e3 is a whole number too
        if not _is_number(v) or (integer and not isinstance(v, int)):
            kind = "a whole number" if integer else "a finite number"
            example = example or ("5000" if integer else "0.3" if positive else "0.5")
            self.err(f"{what} must be {kind}", f"got {_describe(y)}; write a number such as {example}", y.loc)
            return None
        if positive and v <= 0:
            self.err(f"{what} must be positive", f"got {v}", y.loc)
            return None
        if bound is not None and not abs(v) <= bound:
            self.err(f"{what} must be within +-{bound:g}", f"got {_exact(v)}; lengths are in units in which the arm is "
                     "a few units long, angles in radians", y.loc)
            return None
        return v

    def numbers(self, y: Y, counts: Sequence[int], what: str, positive: bool = False,
                shape: str = "", bound: float = GEOMETRY_BOUND) -> tuple[float, ...] | None:
        """A list of geometric numbers (coordinates, sizes, angles), each at most ``bound`` in size."""
        shape = shape or " or ".join(f"[{', '.join('x y theta'.split()[:n])}]" for n in counts)
        if not y.is_list or len(y.value) not in counts:
            self.err(f"{what} must be a list of {' or '.join(map(str, counts))} numbers",
                     f"got {_describe(y)}; write it as {shape}", y.loc)
            return None
        out = [self.number(v, what, positive, bound=bound) for v in y.value]
        return None if any(v is None for v in out) else tuple(float(v) for v in out)

    def mapping(self, y: Y | None, what: str) -> dict[str, Y]:
        """The entries of a 'name: ...' section; a section that is no mapping is reported once, however many
        checks look into it (the locations are read for themselves, for the placement and for each object)."""
        if y is None or y.value is None:
            return {}
        if not y.is_map:
            if id(y) not in self.not_mappings:
                self.not_mappings.add(id(y))
                self.err(f"{what} must be a mapping", f"got {_describe(y)}; write 'name: ...' lines; {DOC}", y.loc)
            return {}
        return y.value

    # --- sections ---------------------------------------------------------------

    def read(self) -> Scene:
        y = self.y
        self.keys(y, SCENE_KEYS, ("arm", "locations", "objects"), "the scene")
        arm, start = self.arm(y.get("arm"))
        obstacles = self.obstacles(y.get("obstacles"))
        locations = self.locations(y.get("locations"), arm)
        objects = self.objects(y.get("objects"), obstacles)
        planner = self.planner(y.get("planner"))
        named = {n for n in self.mapping(y.get("locations"), "the scene's locations") if n in self.problem.objects}
        placement = self.placement(y.get("placement"), objects, named)
        initial = self.initial(placement, objects, locations, named) if placement else {}
        if arm is not None and not self.errors:
            self.check_start(arm, start, obstacles, objects, initial)
            self.check_overlaps(obstacles, objects, initial)
        if self.errors:
            raise ErrorList(self.errors)
        return Scene(arm, start, locations, objects, obstacles, planner, placement, initial, self.file)

    def arm(self, y: Y | None) -> tuple[ArmSpec | None, tuple[float, ...]]:
        if y is None or not self.keys(y, ARM_KEYS, ("links",), "the arm"):
            return None, ()
        base, base_ok = (0.0, 0.0, 0.0), True
        if y.get("base") is not None:
            b = self.numbers(y.get("base"), (2, 3), "the arm's base")
            base, base_ok = ((b + (0.0,))[:3], True) if b else (base, False)
        lengths, widths, limits = [], [], []
        links = y.get("links")
        if not links.is_list or not links.value:
            self.err("the arm's links must be a list with one entry per link",
                     "e.g. '- {length: 1.0, width: 0.1}'", links.loc)
            return None, ()
        ok = True
        for i, ly in enumerate(links.value):
            if not self.keys(ly, LINK_KEYS, ("length",), f"link {i}"):
                ok = False
                continue
            length = self.number(ly.get("length"), f"link {i}'s length", positive=True, bound=GEOMETRY_BOUND)
            width = (self.number(ly.get("width"), f"link {i}'s width", positive=True, bound=GEOMETRY_BOUND)
                     if ly.get("width") else 0.1)
            lim = None
            ly_lim = ly.get("limits")
            if ly_lim is not None and ly_lim.value is not None:
                lim = self.numbers(ly_lim, (2,), f"link {i}'s joint limits", shape="[low, high] in radians")
                if lim is not None and not lim[0] < lim[1]:
                    self.err(f"link {i}'s joint limits [{lim[0]:g}, {lim[1]:g}] are empty", "write [low, high] with "
                             "low < high (radians), or leave 'limits' out for a continuous joint", ly_lim.loc)
                    lim = None
                if lim is None:
                    ok = False
            if length is None or width is None:
                ok = False
            lengths.append(length)
            widths.append(width)
            limits.append(lim)
        if not ok:
            return None, ()
        if not base_ok:  # reported: without a base no reach is known, so no slot is said to be out of it
            return None, ()
        if not sum(lengths) <= MAX_EXTENT:
            self.err(f"the arm's links add up to {sum(lengths):.4g}, more than the {MAX_EXTENT:g} an arm may reach",
                     "use units in which the arm is a few units long", links.loc)
            return None, ()
        arm = ArmSpec(tuple(lengths), tuple(widths), base, tuple(limits))
        start = tuple(0.0 for _ in lengths)
        sy = y.get("start")
        if sy is not None:
            s = self.numbers(sy, (arm.dof,), f"the arm's start (one angle per joint, {arm.dof} joints)",
                             shape="[" + ", ".join(f"q{i}" for i in range(arm.dof)) + "] in radians")
            if s is None:  # reported; the arm itself is good, so the slots' reach is still checked
                return arm, start
            for i, (q, lim) in enumerate(zip(s, arm.limits)):
                if lim is not None and not lim[0] <= q <= lim[1]:
                    self.err(f"the start angle {_exact(q)} of joint {i} is outside its limits [{lim[0]:g}, {lim[1]:g}]",
                             "change the start or the limits", sy.value[i].loc)
                    return arm, start
            start = s
        return arm, start

    def obstacles(self, y: Y | None) -> dict[str, Box]:
        out = {}
        for name, oy in self.mapping(y, "the scene's obstacles").items():
            if not self.keys(oy, OBSTACLE_KEYS, ("center", "size"), f"obstacle '{name}'"):
                continue
            center = self.numbers(oy.get("center"), (2,), f"the center of obstacle '{name}'")
            size = self.numbers(oy.get("size"), (2,), f"the size of obstacle '{name}'", positive=True,
                                shape="[width, height]")
            angle = (self.number(oy.get("angle"), f"the angle of obstacle '{name}'", bound=GEOMETRY_BOUND)
                     if oy.get("angle") else 0.0)
            if center and size and angle is not None:
                out[name] = Box(center, size, angle)
        return out

    def locations(self, y: Y | None, arm: ArmSpec | None) -> dict[str, Place]:
        out = {}
        for name, py in self.mapping(y, "the scene's locations").items():
            kloc = y.keys[name]
            if name not in self.problem.objects:
                self.err(f"location '{name}' is not an object of the problem",
                         "scene locations are objects (e.g. banks); " + suggest(name, self.problem.objects), kloc)
                continue
            if not self.keys(py, PLACE_KEYS, ("slots",), f"location '{name}'"):
                continue
            slots_y = py.get("slots")
            items = slots_y.value if slots_y.is_list else []
            if items and all(not v.is_list for v in items):  # one slot written without the outer list
                flat = ", ".join(str(v.value) for v in items)
                one = f"[[{flat}]]" if len(items) in (2, 3) else "[[x, y]]"  # [[2.2]] would be wrong again
                self.err(f"the slots of '{name}' must be a list of slots, each a list [x, y] or [x, y, theta]",
                         f"got a flat list; for one slot write 'slots: {one}'", slots_y.loc)
                continue
            if not items:
                self.err(f"location '{name}' needs a list of slots", "e.g. 'slots: [[1.9, 0.0], [1.6, 0.9]]'",
                         slots_y.loc)
                continue
            slots = []
            for sy in items:
                pose = self.numbers(sy, (2, 3), f"a slot of '{name}'")
                if pose is not None and self.reachable(arm, pose, f"slot {list(pose)} of '{name}'", sy.loc):
                    slots.append(pose)
                else:
                    self.refused_slots.add(name)
            rest = None
            if py.get("rest") is not None:
                rest = self.numbers(py.get("rest"), (2, 3), f"the rest pose of '{name}'")
                if rest is not None and not self.reachable(arm, rest, f"the rest pose {list(rest)} of '{name}'",
                                                           py.get("rest").loc):
                    rest = None
            if slots:  # a bad slot is reported; the location stays, so the init facts can still be checked
                out[name] = Place(name, tuple(slots), rest, kloc)
        return out

    def reachable(self, arm: ArmSpec | None, pose: Pose, what: str, loc: Location) -> bool:
        if arm is None:
            return True
        rmin, rmax = reach(arm)
        d = math.hypot(pose[0] - arm.base[0], pose[1] - arm.base[1])
        if not rmin - 1e-9 <= d <= rmax + 1e-9:
            self.err(f"{what} is out of the arm's reach: it is {d:.4g} from the base at "
                     f"({arm.base[0]:g}, {arm.base[1]:g}) and the arm reaches {rmin:.4g} to {rmax:.4g}",
                     "move it closer or lengthen the links", loc)
            return False
        if len(pose) == 3 and arm.dof < 3:
            self.err(f"{what} gives an orientation, which a {arm.dof}-link arm cannot choose",
                     "write the slot as [x, y]; an orientation needs an arm of 3 or more links", loc)
            return False
        try:
            ik(arm, pose[0], pose[1], pose[2] if len(pose) == 3 else None, seeds=32)
        except InputError:
            how = f" with the hand turned to {pose[2]:g} rad" if len(pose) == 3 else ""
            self.err(f"{what} cannot be reached{how}: no joint configuration within the joint limits puts the "
                     f"hand there", "move it, or widen the joint limits" + (", or change the orientation"
                                                                          if how else ""), loc)
            return False
        return True

    def objects(self, y: Y | None, obstacles: dict[str, Box]) -> dict[str, SceneObject]:
        out = {}
        for name, oy in self.mapping(y, "the scene's objects").items():
            kloc = y.keys[name]
            if name not in self.problem.objects:
                places = set(self.mapping(self.y.get("locations"), "the scene's locations"))
                carried = [o for o in self.problem.objects if o not in places]
                known = suggest(name, carried).replace("known:", "objects:")
                where = f"the locations are {', '.join(sorted(places))}"
                also = "" if not places else f" ({where})" if known.endswith("?") else f"; {where}"  # no "?;"
                self.err(f"scene object '{name}' is not an object of the problem",
                         "declare it under 'objects:' first; " + known + also, kloc)
                continue
            if name in obstacles:
                self.err(f"'{name}' is both an object and an obstacle", "rename the obstacle", kloc)
                continue
            if name in self.mapping(self.y.get("locations"), "the scene's locations"):
                self.err(f"'{name}' is a location of the scene, not an object the arm carries",
                         "remove it from the scene's 'objects:'", kloc)
                continue
            if not self.keys(oy, OBJECT_KEYS, ("size",), f"object '{name}'"):
                continue
            size = self.numbers(oy.get("size"), (2,), f"the size of '{name}'", positive=True, shape="[width, height]")
            if size is not None:
                out[name] = SceneObject(name, size, kloc)
        return out

    def planner(self, y: Y | None) -> PlannerSettings:
        default = PlannerSettings()
        if y is None or y.value is None:
            return default
        if not self.keys(y, PLANNER_KEYS, (), "the planner settings"):
            return default
        kw = {}
        ny = y.get("name")
        if ny is not None:
            if not isinstance(ny.value, str) or ny.value not in PLANNERS:
                self.err(f"unknown motion planner {ny.value!r}",
                         f"choose one of: {', '.join(PLANNERS)}", ny.loc)
                return default
            kw["name"] = ny.value
        params = self.planner_params(y.get("params"), kw.get("name", default.name))
        if params:
            kw["params"] = tuple(sorted(params.items()))
        by = y.get("budget")
        if by is not None and self.keys(by, BUDGET_KEYS, (), "the motion budget"):
            kw["iterations"] = kw["seconds"] = None
            if by.get("iterations") is not None:
                v = self.number(by.get("iterations"), "the budget's iterations", positive=True, integer=True)
                if v is not None and v > MAX_ITERATIONS:
                    self.err(f"the budget's iterations must be at most {MAX_ITERATIONS:,}", f"got {v:,}",
                             by.get("iterations").loc)
                    v = None
                kw["iterations"] = v
            if by.get("seconds") is not None:
                kw["seconds"] = self.number(by.get("seconds"), "the budget's seconds", positive=True)
            if "iterations" not in by.value and "seconds" not in by.value:
                self.err("a motion budget needs iterations or seconds", "e.g. 'budget: {iterations: 5000, "
                         "seconds: 2}'", by.loc)
        for key, field_, integer, positive in (("time-limit", "time_limit", False, True), ("seed", "seed", True, False),
                                               ("resolution", "resolution", False, True),
                                               ("retries", "retries", True, False)):
            vy = y.get(key)
            if vy is None:
                continue
            v = self.number(vy, f"the planner's {key}", positive=positive, integer=integer,
                            example={"seed": "0", "retries": "2"}.get(key))
            if v is not None and not positive and v < 0:
                self.err(f"the planner's {key} must be >= 0", f"got {v}", vy.loc)
                continue
            if v is not None and key == "resolution" and not MIN_RESOLUTION <= v <= MAX_RESOLUTION:
                self.err(f"the planner's resolution must be between {MIN_RESOLUTION} and {MAX_RESOLUTION} rad, "
                         f"got {v:g}", "coarser checks let motions clip obstacles between the checked points; finer "
                         "ones make every motion check take millions of configurations", vy.loc)
                continue
            if v is not None:
                kw[field_] = v
        try:
            return PlannerSettings(**kw)
        except TypeError:  # a value rejected above
            return default

    def planner_params(self, py: Y | None, name: str) -> dict:
        """Each parameter checked against what the planner declares: name, kind, range; every mistake reported."""
        declared = {p.name: p for p in PLANNERS[name].declared_params()}
        out = {}
        for k, vy in self.mapping(py, "the planner's params").items():
            p = declared.get(k)
            if p is None:
                close = suggest(k, declared)
                listed = f"its parameters: {', '.join(sorted(declared))}"
                self.err(f"planner '{name}' has no parameter '{k}'",
                         f"{close} ({listed})" if close.startswith("did you mean") else listed, py.keys[k])
                continue
            if isinstance(p.default, bool):
                if not isinstance(vy.value, bool):
                    self.err(f"'{k}' must be true or false", f"got {_describe(vy)}", vy.loc)
                    continue
                out[k] = vy.value
                continue
            v = self.number(vy, f"'{k}'", integer=isinstance(p.default, int))
            if v is None:
                continue
            if k == "range" and 0 < v < MIN_RANGE:
                self.err(f"'range' must be 0 (the default step) or at least {MIN_RANGE} rad", f"got {v:g}", vy.loc)
                continue
            if (p.low is not None and v < p.low) or (p.high is not None and v > p.high):
                bounds = " and ".join(b for b in (f"at least {p.low:g}" if p.low is not None else "",
                                                  f"at most {p.high:g}" if p.high is not None else "") if b)
                self.err(f"'{k}' must be {bounds}", f"got {v:g}; {p.doc}", vy.loc)
                continue
            out[k] = v
        return out

    def placement(self, y: Y | None, objects: dict, locations: set[str]) -> str | None:
        facts = self.problem.init_facts
        if y is not None:
            name = y.value
            sig = self.domain.predicates.get(name) if isinstance(name, str) else None
            if sig is None or sig.arity != 2:
                self.err(f"'placement' must name a predicate of two arguments (object, location), got {name!r}",
                         suggest(str(name), [p for p, s in self.domain.predicates.items() if s.arity == 2]), y.loc)
                return None
            return name
        found = sorted({f[0] for f in facts if len(f) == 3 and f[1] in objects and f[2] in locations})
        if len(found) == 1:
            return found[0]
        where = self.y.keys.get("objects", self.y.loc)
        if not found and objects and locations:
            o, l = next(iter(objects)), sorted(locations)[0]
            self.err("no init fact places a scene object at a scene location",
                     f"the init facts must say where each object starts, e.g. 'at({o}, {l})'", where)
        elif found:
            self.err(f"both {' and '.join(repr(f) for f in found)} relate scene objects to locations: "
                     "which one says where an object rests?", f"add 'placement: {found[0]}' to the scene", where)
        return None

    def initial(self, placement: str, objects: dict, locations: dict, named: set[str]) -> dict[str, Placement]:
        at: dict[str, list[str]] = {}
        for f in sorted(self.problem.init_facts, key=str):
            if len(f) == 3 and f[0] == placement and f[1] in objects:
                at.setdefault(f[1], []).append(f[2])
        out: dict[str, Placement] = {}
        used: dict[str, int] = {}
        for name, obj in objects.items():
            places = at.get(name, [])
            if not places:
                self.err(f"no init fact places '{name}': where does it start?",
                         f"add e.g. '{placement}({name}, {next(iter(locations), 'LOCATION')})' to init", obj.loc)
                continue
            if len(places) > 1:
                self.err(f"the init facts place '{name}' at {len(places)} locations ({', '.join(places)})",
                         "an object starts at one location", obj.loc)
                continue
            lname = places[0]
            if lname in named and lname not in locations:  # its entry has errors, reported already
                continue
            if lname not in locations:
                self.err(f"'{name}' starts at '{lname}', which is not a scene location",
                         f"add '{lname}' with its slots under 'locations:'", obj.loc)
                continue
            place = locations[lname]
            i = used.get(lname, 0)
            if i >= len(place.slots):
                if lname in self.refused_slots:  # too few only because a slot was refused: that error says it
                    continue
                self.err(f"the init facts place {i + 1} objects at '{lname}' but it has {len(place.slots)} "
                         f"slot{'' if len(place.slots) == 1 else 's'}: '{name}' has no free slot",
                         f"add a slot to '{lname}' or start '{name}' elsewhere", place.loc or obj.loc)
                continue
            used[lname] = i + 1
            slot = place.slots[i]
            out[name] = Placement(lname, i, (slot[0], slot[1], slot[2] if len(slot) == 3 else 0.0))
        return out

    def check_overlaps(self, obstacles: dict[str, Box], objects: dict, initial: dict[str, Placement]) -> None:
        boxes = {name: p.box(objects[name].size) for name, p in initial.items()}
        names = list(boxes)
        for i, a in enumerate(names):
            for ob, box in obstacles.items():
                if overlap(boxes[a], box):
                    self.err(f"'{a}' overlaps obstacle '{ob}' where it starts (slot {initial[a].slot} of "
                             f"'{initial[a].location}')", "move the slot or the obstacle", objects[a].loc)
            for b in names[i + 1:]:
                if overlap(boxes[a], boxes[b]):
                    self.err(f"'{a}' and '{b}' overlap where they start ({initial[a].location} slot "
                             f"{initial[a].slot}, {initial[b].location} slot {initial[b].slot})",
                             "space the slots further apart or make the objects smaller", objects[b].loc)

    def check_start(self, arm: ArmSpec, start: tuple, obstacles: dict, objects: dict, initial: dict) -> None:
        world = World(arm, obstacles)
        for name, p in initial.items():
            world.place(name, p.box(objects[name].size))
        q = np.array(start)
        if not world.is_valid(q):
            ay = self.y.get("arm")
            where = ay.get("start").loc if ay.get("start") is not None else ay.loc
            covering = self.covering_base(world, arm, start)
            if covering:
                self.err(f"the arm's start configuration {list(start)} is in collision: {world.why(q)}; no start "
                         f"angle can clear it: {', '.join(covering)} covers the arm's base at "
                         f"({arm.base[0]:g}, {arm.base[1]:g}), where link 0 hits it at every angle",
                         f"move {' and '.join(covering)} off the base, or move the base ('base: [x, y]')", where)
                return
            self.err(f"the arm's start configuration {list(start)} is in collision: {world.why(q)}",
                     "choose other start angles (radians, one per joint)", where)

    @staticmethod
    def covering_base(world: World, arm: ArmSpec, start: tuple, samples: int = 360) -> list[str]:
        """What link 0 hits at every angle of joint 0 (within its limits): what sits on the base, that no start
        angle can clear."""
        lim = arm.limits[0]
        lo, hi = lim if lim is not None else (-math.pi, math.pi)
        common: set[str] | None = None
        for a in np.linspace(lo, hi, samples, endpoint=lim is not None):
            q = np.array([a, *start[1:]], dtype=float)
            hit = {c.other for c in world.contacts(q) if c.part == "link 0"}
            common = hit if common is None else common & hit
            if not common:
                return []
        return sorted(common or ())


def load_scene(domain: Domain, problem: Problem) -> Scene | None:
    """The problem's scene, checked; None when the problem has none."""
    if problem.scene is None:
        return None
    return _SceneReader(domain, problem, problem.scene).read()


def load_with_scene(domain: Domain, problem: Problem) -> Scene | None:
    """The scene and the domain's skill calls checked against it, every error at once.

    Without a scene only the skill names are checked (the task level needs no geometry).
    """
    from tamp.refine.skills import check_skill_calls, check_skill_names

    if problem.scene is None:
        errors = check_skill_names(domain)
        if errors:
            raise ErrorList(errors)
        return None
    errors: list[InputError] = []
    scene = None
    try:
        scene = load_scene(domain, problem)
    except ErrorList as e:
        errors.extend(e.errors)
    errors.extend(check_skill_calls(domain, problem, scene))
    if errors:
        raise ErrorList(errors)
    return scene
