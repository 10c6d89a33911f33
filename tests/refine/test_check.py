"""The independent solution checker: valid solutions pass, tampered ones fail for the right reason.

Solutions are planned here the way the refinement loop plans them (a
``tamp.motion.World`` edited by pick and release, one planner query per
motion) but with none of the loop's code, so the checker is tested against
solutions it did not make. Hand-made paths in the same scene pin down exact
violations (which segment, which part hits what).
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tamp.errors import InputError
from tamp.lang.load import load
from tamp.motion import ArmSpec, Box, Budget, MotionQuery, World, goal_configurations, make_planner, space_info
from tamp.refine.check import KINDS, check_solution, load_solution
from tamp.refine.checkgeom import DEPTH, Fixed, Held, SceneGeometry
from tamp.refine.model import Place, Placement, PlannerSettings, Scene, SceneObject
from tamp.task.solve import solve_task

ROOT = Path(__file__).resolve().parents[2]

SHELF_DOMAIN = """\
domain: shelf
types: [block, place]
predicates:
  at: [block, place]
actions:
  move:
    parameters: {x: block, from: place, to: place}
    precondition:
      - at(?x, ?from)
      - ?from != ?to
    effect:
      - not at(?x, ?from)
      - at(?x, ?to)
    skill: transfer(?x, ?from, ?to)
  go:
    parameters: {from: place, to: place}
    precondition: ?from != ?to
    effect: []
    skill: move-empty(?from, ?to)
  teleport:
    parameters: {x: block, from: place, to: place}
    precondition:
      - at(?x, ?from)
      - ?from != ?to
    effect:
      - not at(?x, ?from)
      - at(?x, ?to)
"""

SHELF_PROBLEM = """\
problem: one-box
domain: shelf
objects:
  block: [box, cup]
  place: [left, right, middle]
init:
  - at(box, left)
  - at(cup, right)
goal: at(box, right)
"""


def shelf_scene() -> Scene:
    """A 2-link arm (joint 0 continuous, joint 1 bounded) between two shelves, a box above the base."""
    arm = ArmSpec(lengths=(1.0, 1.0), widths=(0.1, 0.1), base=(0.0, 0.0, 0.0), limits=(None, (-3.0, 3.0)))
    locations = {
        "left": Place("left", ((1.6, 0.0),), rest=(1.2, 0.4)),
        "right": Place("right", ((-1.6, 0.0), (-1.1, 1.1)), rest=(-1.2, -0.4)),
        "middle": Place("middle", ((0.0, -1.6),), rest=(0.4, -1.2)),
    }
    objects = {"box": SceneObject("box", (0.4, 0.4)), "cup": SceneObject("cup", (0.3, 0.3))}
    initial = {"box": Placement("left", 0, (1.6, 0.0, 0.0)), "cup": Placement("right", 1, (-1.1, 1.1, 0.3))}
    obstacles = {"top": Box((0.0, 1.5), (0.8, 0.6))}
    start = (0.0, 2.0)  # folded, clear of the box
    return Scene(arm, start, locations, objects, obstacles, PlannerSettings(resolution=0.02), "at", initial)


@dataclass
class Builder:
    """Plans a solution step by step with tamp.motion, keeping the scene edits as the format says."""

    scene: Scene
    seed: int = 0

    def __post_init__(self) -> None:
        s = self.scene
        self.world = World(s.arm, dict(s.obstacles))
        for name, p in s.initial.items():
            self.world.place(name, Box(p.pose[:2], s.objects[name].size, p.pose[2]))
        self.q = np.asarray(s.start, dtype=float)
        self.motions: list[dict] = []
        self.plan: list[dict] = []
        self.released: str | None = None
        self.rng = np.random.default_rng(self.seed)

    def _plan(self, goal_xy: tuple[float, float]) -> np.ndarray:
        goals = goal_configurations(self.scene.arm, goal_xy)
        query = MotionQuery(space_info(self.world, self.scene.planner.resolution), self.q, goals)
        result = make_planner("rrt-connect").plan(query, Budget(max_iterations=5000), self.rng)
        assert result, f"test scene: no path to {goal_xy}: {result.status}"
        if self.released is not None:  # the allowance after a release lasts one motion
            self.world.forbid_contact(self.released)
            self.released = None
        return np.asarray(result.path, dtype=float)

    def _motion(self, role: str, path: np.ndarray, holding: str | None, edits: list[dict]) -> None:
        step = len(self.plan)
        entry = self.plan[-1]
        self.motions.append({
            "step": step, "action": entry["action"], "args": list(entry["args"]),
            "skill": "move-empty" if role == "move" else "transfer", "role": role,
            "planner": "rrt-connect", "status": "solved", "holding": holding,
            "path": [[float(v) for v in row] for row in path], "edits": edits})
        self.q = path[-1]

    def free_slot(self, location: str) -> int:
        """The first slot of a location that no resting object sits on."""
        for i, (x, y) in enumerate(self.scene.locations[location].slots):
            if all(math.hypot(b.center[0] - x, b.center[1] - y) > 1e-6 for b in self.world.resting.values()):
                return i
        raise AssertionError(f"test scene: no free slot at {location!r}")

    def transfer(self, obj: str, frm: str, to: str, slot: int | None = None, *, action: str = "move",
                 at: tuple[float, float] | None = None, claim: str | None = None) -> None:
        """Approach obj, pick it, carry it to a slot of ``to`` (or to ``at``, claimed as ``claim``), release it."""
        self.plan.append({"action": action, "args": [obj, frm, to], "cost": 1})
        center = self.world.resting[obj].center
        self.world.allow_contact(obj)
        path = self._plan(center)
        self.world.pick(obj, path[-1])
        self._motion("approach", path, None, [{"pick": obj}])
        claim = claim or to
        slot = self.free_slot(claim) if slot is None else slot
        target = at if at is not None else self.scene.locations[claim].slots[slot]
        path = self._plan(target)
        self.world.release(path[-1])
        box = self.world.resting[obj]
        self.released = obj
        self._motion("carry", path, obj, [{"release": obj, "location": claim, "slot": slot,
                                           "pose": [box.center[0], box.center[1], box.angle]}])

    def go(self, frm: str, to: str, *, action: str = "go") -> None:
        self.plan.append({"action": action, "args": [frm, to], "cost": 1})
        self._motion("move", self._plan(self.scene.locations[to].rest), None, [])

    def step_without_skill(self, action: str, args: list) -> None:
        self.plan.append({"action": action, "args": list(args), "cost": 1})

    def solution(self, domain: str = "shelf", problem: str = "one-box") -> dict:
        s = self.scene
        return {
            "format": "tamp-solution/1", "status": "solved", "domain": domain, "problem": problem,
            "plan": self.plan, "cost": sum(p["cost"] for p in self.plan),
            "resolution": s.planner.resolution, "start": list(s.start),
            "initial": [{"object": n, "location": p.location, "slot": p.slot, "pose": list(p.pose)}
                        for n, p in s.initial.items()],
            "motions": self.motions,
            "totals": {"ignored": True},
        }


def river_scene() -> Scene:
    """problems/default.yaml's scene, built by hand (the scene loader is not used here)."""
    arm = ArmSpec(lengths=(1.0, 1.0), widths=(0.1, 0.1))
    locations = {
        "left": Place("left", ((1.9, 0.0), (1.6, 0.9), (1.6, -0.9)), rest=(1.5, 0.0)),
        "right": Place("right", ((-1.9, 0.0), (-1.6, 0.9), (-1.6, -0.9)), rest=(-1.5, 0.0)),
    }
    objects = {n: SceneObject(n, (0.5, 0.5)) for n in ("wolf", "goat", "cabbage")}
    initial = {n: Placement("left", i, (*locations["left"].slots[i], 0.0)) for i, n in
               enumerate(("wolf", "goat", "cabbage"))}
    obstacles = {"top": Box((0.0, 1.7), (1.2, 1.2)), "bottom": Box((0.0, -1.7), (1.2, 1.2))}
    return Scene(arm, (-0.72, 1.45), locations, objects, obstacles, PlannerSettings(), "at", initial)



STAY_PROBLEM = SHELF_PROBLEM.replace("problem: one-box", "problem: stay").replace("goal: at(box, right)",
                                                                                 "goal: at(cup, right)")

# Hand-made paths in the shelf scene without the cup: the straight arm points at angle q0.
# 'top' blocks the straight arm around q0 = pi/2 and the box blocks it around 0; folded
# (q1 = 2.6) the arm is short enough to pass under 'top'. AROUND goes from 0.3 (clear of
# the box) to 2.0 (clear of 'top') that way: fold, turn, unfold.
AROUND = [[0.3, 0.0], [0.3, 2.6], [2.0, 2.6], [2.0, 0.0]]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("shelf")
    (tmp / "shelf.yaml").write_text(SHELF_DOMAIN)
    (tmp / "one-box.yaml").write_text(SHELF_PROBLEM)
    (tmp / "stay.yaml").write_text(STAY_PROBLEM)
    return tmp


@pytest.fixture(scope="module")
def shelf(files):
    domain, problem = load(files / "shelf.yaml", files / "one-box.yaml")
    return domain, problem, shelf_scene()


@pytest.fixture(scope="module")
def stay(files):
    """Nothing to carry (the goal holds), only the box in the scene, the arm starting at AROUND[0]."""
    domain, problem = load(files / "shelf.yaml", files / "stay.yaml")
    scene = shelf_scene()
    scene = dataclasses.replace(scene, start=tuple(AROUND[0]), objects={"box": scene.objects["box"]},
                                initial={"box": scene.initial["box"]})
    return domain, problem, scene


@pytest.fixture(scope="module")
def planned(shelf) -> dict:
    """A valid planned solution: carry the box from left to right, then go back to the left empty."""
    b = Builder(shelf[2])
    b.transfer("box", "left", "right")
    b.go("right", "left")
    return b.solution()


def one_motion(scene: Scene, path: list[list[float]], problem: str = "stay") -> dict:
    """A solution of one go(left, right) step whose only motion follows ``path``."""
    return {
        "format": "tamp-solution/1", "status": "solved", "domain": "shelf", "problem": problem,
        "plan": [{"action": "go", "args": ["left", "right"], "cost": 1}], "cost": 1,
        "resolution": scene.planner.resolution, "start": list(scene.start),
        "initial": [{"object": n, "location": p.location, "slot": p.slot, "pose": list(p.pose)}
                    for n, p in scene.initial.items()],
        "motions": [{"step": 1, "action": "go", "args": ["left", "right"], "skill": "move-empty", "role": "move",
                     "holding": None, "path": path, "edits": []}],
    }


def check(setup, solution: dict):
    domain, problem, scene = setup
    return check_solution(domain, problem, scene, solution)


def failing(setup, solution: dict, kind: str):
    """Check, expect a violation of this kind, and return it."""
    report = check(setup, solution)
    assert not report.ok and not report, "the tampered solution passed"
    assert report.violation.kind == kind, report.violation.message
    assert report.violation.kind in KINDS
    return report.violation


def motion_index(solution: dict, role: str) -> int:
    """1-based index of the first motion with this role."""
    return next(i for i, m in enumerate(solution["motions"], 1) if m["role"] == role)


# --- valid solutions pass ----------------------------------------------------


def test_planned_solution_passes(shelf, planned):
    report = check(shelf, planned)
    assert report.ok, report.message
    assert report.violation is None
    assert report.motions == 3
    assert report.spacing == pytest.approx(shelf[2].planner.resolution / 4)
    assert report.configurations > report.waypoints


def test_hand_made_detour_passes_and_samples_at_a_quarter_of_the_resolution(stay):
    report = check(stay, one_motion(stay[2], AROUND))
    assert report.ok, report.message
    spacing = stay[2].planner.resolution / 4
    # Each segment moves one joint (by 2.6, 1.7, 2.6 rad); its samples include both ends.
    expected = sum(math.ceil(d / spacing - 1e-9) + 1 for d in (2.6, 1.7, 2.6))
    assert report.configurations == 1 + expected  # the start configuration is checked too


def test_continuous_joint_goes_the_short_way(stay):
    """From 2.9 to -2.9 the short way crosses pi (free); decreasing through pi/2 it would hit 'top'."""
    scene = dataclasses.replace(stay[2], start=(2.9, 0.0))
    setup = (stay[0], stay[1], scene)
    report = check(setup, one_motion(scene, [[2.9, 0.0], [-2.9, 0.0]]))
    assert report.ok, report.message
    assert report.configurations == 1 + math.ceil((2 * math.pi - 5.8) / report.spacing - 1e-9) + 1
    v = failing(setup, one_motion(scene, [[2.9, 0.0], [0.5, 0.0], [-2.9, 0.0]]), "collision")
    assert (v.part, v.other, v.segment) == ("link 1", "obstacle 'top'", 1)


@pytest.fixture(scope="module")
def river():
    """The river domain and problem, and a solution planned for problems/default.yaml's scene."""
    domain, problem = load(ROOT / "domains" / "river.yaml", ROOT / "problems" / "default.yaml")
    task = solve_task(domain, problem, "dijkstra", "hmax")
    b = Builder(river_scene())
    for name, args in task.plan:
        if name == "carry":
            b.transfer(*args, action="carry")
        else:
            b.go(*args, action="cross")
    return domain, problem, json.loads(json.dumps(b.solution(domain="river-crossing", problem="default")))


def test_river_solution_passes_quickly(river):
    domain, problem, solution = river
    t0 = time.perf_counter()
    report = check_solution(domain, problem, river_scene(), solution)
    seconds = time.perf_counter() - t0
    assert report.ok, report.message
    assert report.motions == 12 and report.configurations > 1000
    assert seconds < 1.0, f"checking the river took {seconds:.2f} s"

    # Step 7 repeats step 1's carry(goat, left, right): its motions relabelled as step 1's go backwards.
    backwards = copy.deepcopy(solution)
    for m in backwards["motions"][-2:]:
        assert m["step"] == 7
        m["step"] = 1
    v = failing((domain, problem, river_scene()), backwards, "step")
    assert v.motion == 11 and "comes after a motion of step 6" in v.message

    # A step dropped from the task plan: carry(wolf) no longer has the farmer on its bank.
    dropped = copy.deepcopy(solution)
    del dropped["plan"][1]
    dropped["cost"] -= 1
    v = failing((domain, problem, river_scene()), dropped, "plan")
    assert v.step == 2 and "precondition" in v.message


# --- tampered solutions fail for the right reason ------------------------------


def test_configuration_moved_into_an_obstacle(stay):
    path = copy.deepcopy(AROUND)
    path[2] = [1.4, 0.0]  # the straight arm at 80 degrees: link 1 inside 'top'
    v = failing(stay, one_motion(stay[2], path), "collision")
    assert (v.step, v.motion, v.part, v.other, v.segment) == (1, 1, "link 1", "obstacle 'top'", 2)
    assert 0.0 < v.t <= 1.0
    world = World(stay[2].arm, dict(stay[2].obstacles))
    assert not world.is_valid(np.array(v.configuration))
    assert "motion 1 (move)" in v.message and "link 1 hits obstacle 'top'" in v.message


def test_configuration_moved_into_an_obstacle_in_a_planned_solution(shelf, planned):
    bad = copy.deepcopy(planned)
    path = bad["motions"][2]["path"]
    path.insert(len(path) // 2 + 1, [math.pi / 2, 0.0])  # straight up, through 'top'
    v = failing(shelf, bad, "collision")
    assert (v.step, v.motion) == (2, 3)
    assert v.other == "obstacle 'top'" or v.other.startswith("object ")


def test_waypoint_removed_so_a_segment_cuts_through_an_obstacle(stay):
    path = [AROUND[0], AROUND[3]]  # 0.3 -> 2.0 straight: through pi/2, into 'top'
    v = failing(stay, one_motion(stay[2], path), "collision")
    assert (v.part, v.other, v.segment) == ("link 1", "obstacle 'top'", 1)
    assert 0.3 < v.configuration[0] < math.pi / 2


def test_motion_not_starting_where_the_previous_ended(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["motions"][1]["path"][0][0] += 0.01
    v = failing(shelf, bad, "continuity")
    assert (v.motion, v.step) == (2, 1)
    assert "motion 1 ended at" in v.message


def test_first_motion_not_starting_at_start(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["motions"][0]["path"][0][1] += 1e-6
    v = failing(shelf, bad, "continuity")
    assert v.motion == 1 and "start configuration" in v.message


def test_start_other_than_the_problems(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["start"][0] += 0.1
    v = failing(shelf, bad, "continuity")
    assert v.motion is None and "problem's arm starts at" in v.message


def test_configuration_outside_a_bounded_joint(shelf, planned):
    bad = copy.deepcopy(planned)
    path = bad["motions"][0]["path"]
    k = len(path) // 2
    path[k][1] = 3.2  # joint 1 is bounded to [-3, 3]
    v = failing(shelf, bad, "limits")
    assert (v.motion, v.waypoint, v.part) == (1, k + 1, "joint 1")
    assert v.configuration[1] == 3.2


def test_continuous_joint_has_no_limits(stay):
    path = [AROUND[0], [0.3 - 4 * math.pi, 2.6], [2.0 + 6 * math.pi, 2.6], [2.0 - 2 * math.pi, 0.0]]
    assert check(stay, one_motion(stay[2], path)).ok


def test_object_left_where_it_was_picked_up(shelf, planned):
    """Without the pick, the gripper closing on the box is the last link inside a resting object."""
    bad = copy.deepcopy(planned)
    for m in bad["motions"]:
        m["edits"] = []
        m["holding"] = None
    v = failing(shelf, bad, "collision")
    assert (v.motion, v.part, v.other) == (1, "link 1", "object 'box'")


def test_object_never_released(shelf, planned):
    """Without the release, the box is still in the hand when the plan has put it on the right."""
    bad = copy.deepcopy(planned)
    bad["motions"][1]["edits"] = []
    v = failing(shelf, bad, "agreement")
    assert (v.step, v.motion, v.part, v.other) == (1, 2, "object 'box'", "location 'right'")
    assert "'box' is held" in v.message


def test_object_not_where_the_plan_says_after_a_step_without_motions(stay):
    """teleport binds no skill: the plan moves the box, the scene cannot, so they disagree."""
    domain, problem, scene = stay
    solution = one_motion(scene, AROUND)
    solution["plan"].append({"action": "teleport", "args": ["box", "left", "middle"], "cost": 1})
    solution["cost"] = 2
    v = failing(stay, solution, "agreement")
    assert (v.step, v.part, v.other) == (2, "object 'box'", "location 'middle'")
    assert "on slot 0 of 'left'" in v.message


def test_release_onto_a_slot_of_the_wrong_location(shelf):
    b = Builder(shelf[2])
    b.transfer("box", "left", "right", claim="middle")  # the plan says right, the arm puts it in the middle
    v = failing(shelf, b.solution(), "agreement")
    assert (v.step, v.motion, v.part, v.other) == (1, 2, "object 'box'", "location 'right'")
    assert "on slot 0 of 'middle'" in v.message


def test_release_claiming_a_slot_it_is_not_on(shelf):
    b = Builder(shelf[2])
    b.transfer("box", "left", "right", slot=0, at=shelf[2].locations["middle"].slots[0])
    v = failing(shelf, b.solution(), "edit")
    assert (v.motion, v.part, v.other) == (2, "object 'box'", "location 'right'")
    assert "not on slot 0 of 'right'" in v.message


def test_release_pose_that_is_not_where_the_arm_holds_it(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["motions"][1]["edits"][0]["pose"][0] += 0.01
    v = failing(shelf, bad, "edit")
    assert v.motion == 2 and "but the edit says" in v.message


def test_release_angle_compared_modulo_two_pi(shelf, planned):
    ok = copy.deepcopy(planned)
    ok["motions"][1]["edits"][0]["pose"][2] += 2 * math.pi
    assert check(shelf, ok).ok


def test_holding_that_the_edits_do_not_imply(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["motions"][1]["holding"] = None
    v = failing(shelf, bad, "holding")
    assert v.motion == 2 and "holds 'box'" in v.message
    bad = copy.deepcopy(planned)
    bad["motions"][0]["holding"] = "box"
    assert failing(shelf, bad, "holding").motion == 1


def test_step_dropped_from_the_task_plan(shelf, planned):
    bad = copy.deepcopy(planned)
    del bad["plan"][0]
    bad["cost"] = 1
    v = failing(shelf, bad, "plan")
    assert "goal" in v.message


def test_claimed_cost_checked(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["cost"] = 5
    assert "cost" in failing(shelf, bad, "plan").message


def test_motion_of_another_step(shelf, planned):
    bad = copy.deepcopy(planned)
    bad["motions"][2]["step"] = 1  # the move-empty motion claims step 1, move(box, left, right)
    v = failing(shelf, bad, "step")
    assert v.motion == 3 and "which is move(box, left, right)" in v.message
    bad["motions"][2]["step"] = 3
    assert "not a step" in failing(shelf, bad, "step").message


def test_motion_for_a_step_without_a_skill(stay):
    solution = one_motion(stay[2], AROUND)
    solution["plan"] = [{"action": "teleport", "args": ["cup", "right", "middle"], "cost": 1},
                        {"action": "teleport", "args": ["cup", "middle", "right"], "cost": 1}]
    solution["cost"] = 2
    solution["motions"][0].update(action="teleport", args=["cup", "right", "middle"])
    assert "binds no skill" in failing(stay, solution, "step").message


def test_initial_scene_against_the_init_facts(shelf, planned):
    bad = copy.deepcopy(planned)
    entry = next(e for e in bad["initial"] if e["object"] == "box")
    entry.update(location="middle", slot=0, pose=[0.0, -1.6, 0.0])
    v = failing(shelf, bad, "initial")
    assert v.part == "object 'box'" and "at(box, left)" in v.message
    bad = copy.deepcopy(planned)
    bad["initial"] = [e for e in bad["initial"] if e["object"] != "cup"]
    assert "no initial entry for 'cup'" in failing(shelf, bad, "initial").message


def test_initial_entries_duplicated_or_overlapping(shelf, planned):
    domain, problem, scene = shelf
    bad = copy.deepcopy(planned)
    bad["initial"].append(dict(bad["initial"][0]))
    assert "two initial entries" in failing(shelf, bad, "initial").message
    cluttered = dataclasses.replace(scene, initial={}, obstacles={**scene.obstacles,
                                                                   "post": Box((1.6, 0.25), (0.2, 0.2))})
    v = failing((domain, problem, cluttered), planned, "initial")
    assert (v.part, v.other) == ("object 'box'", "obstacle 'post'")


def test_touching_is_not_overlapping(stay):
    domain, problem, scene = stay
    touching = dataclasses.replace(scene, obstacles={**scene.obstacles, "post": Box((1.6, -0.3), (0.2, 0.2))})
    assert check((domain, problem, touching), one_motion(scene, AROUND)).ok  # on the box's bottom edge


def test_initial_slots_in_the_river(river):
    domain, problem, solution = river
    scene = river_scene()
    swapped = copy.deepcopy(solution)  # goat and cabbage swap slots: a valid scene, not the problem's
    for e in swapped["initial"]:
        k = {"goat": 2, "cabbage": 1}.get(e["object"])
        if k is not None:
            e.update(slot=k, pose=[*scene.locations["left"].slots[k], 0.0])
    v = failing((domain, problem, scene), swapped, "initial")
    assert "the problem's scene puts it on slot 1 of 'left'" in v.message
    shared = copy.deepcopy(solution)
    shared["initial"][2].update(slot=1, pose=[*scene.locations["left"].slots[1], 0.0])  # cabbage on goat's slot
    v = failing((domain, problem, dataclasses.replace(scene, initial={})), shared, "initial")
    assert (v.part, v.other) == ("object 'cabbage'", "object 'goat'") and "both start on slot 1" in v.message


def test_wrong_domain_or_status(shelf, planned):
    bad = dict(planned, domain="river-crossing")
    assert "domain 'river-crossing'" in failing(shelf, bad, "header").message
    failed_run = dict(planned, status="infeasible", plan=[], cost=None, motions=[])  # what a failed run writes
    assert "status is 'infeasible'" in failing(shelf, failed_run, "header").message


def test_first_violation_in_trajectory_order(shelf, planned):
    """A limit violation in motion 3 and a continuity break in motion 2: motion 2's is reported."""
    bad = copy.deepcopy(planned)
    bad["motions"][2]["path"][1][1] = 3.5
    bad["motions"][1]["path"][0][0] += 0.1
    assert failing(shelf, bad, "continuity").motion == 2


# --- malformed files: located input errors -------------------------------------


def write(tmp_path, solution) -> str:
    path = tmp_path / "solution.json"
    path.write_text(solution if isinstance(solution, str) else json.dumps(solution, indent=1))
    return str(path)


def test_load_solution_round_trip(tmp_path, shelf, planned):
    assert check(shelf, load_solution(write(tmp_path, planned))).ok


def test_bad_json_is_located(tmp_path, planned):
    text = json.dumps(planned, indent=1).splitlines()
    text[2] = text[2].rstrip(",")  # a missing comma at the end of line 3
    path = write(tmp_path, "\n".join(text))
    with pytest.raises(InputError) as err:
        load_solution(path)
    assert err.value.location.line in (3, 4)
    assert err.value.render().startswith(f"{path}:{err.value.location.line}:")


def test_missing_key_names_the_key_and_the_motion(tmp_path, planned):
    bad = copy.deepcopy(planned)
    del bad["motions"][1]["path"]
    with pytest.raises(InputError) as err:
        load_solution(write(tmp_path, bad))
    assert "motion 2 (carry)" in err.value.message and "'path'" in err.value.message


def test_wrong_types_and_joint_counts(tmp_path, shelf, planned):
    bad = copy.deepcopy(planned)
    path = bad["motions"][0]["path"]
    path[-1] = [0.1, 0.2, 0.3]
    with pytest.raises(InputError) as err:
        load_solution(write(tmp_path, bad))
    assert f"motion 1 (approach): path configuration {len(path)} has 3 joints" in err.value.message
    bad = copy.deepcopy(planned)
    bad["start"] = [0.0, 0.0, 0.0]
    for m in bad["motions"]:
        m["path"] = [[0.0, 0.0, 0.0]]
    load_solution(write(tmp_path, bad))  # consistent in itself; the arm decides
    report = check(shelf, bad)
    assert not report and report.violation.kind == "header"
    assert "have 3 joints, the scene's arm has 2" in report.violation.message
    for key, value in (("resolution", "fine"), ("resolution", float("nan")), ("plan", {}),
                       ("format", "tamp-solution/0")):
        with pytest.raises(InputError, match=key):
            load_solution(write(tmp_path, dict(planned, **{key: value})))
    with pytest.raises(InputError, match="no such file"):
        load_solution(tmp_path / "missing.json")


# --- the checker's geometry agrees with tamp.motion's -------------------------


def test_separating_axes_agree_with_the_planners_collider():
    """Thousands of random configurations of a cluttered scene, a held object and an allowed contact."""
    arm = ArmSpec(lengths=(1.0, 0.8, 0.6), widths=(0.12, 0.1, 0.08), base=(0.2, -0.1, 0.3))
    obstacles = {"a": Box((0.5, 1.2), (0.6, 0.4), 0.3), "b": Box((-1.0, -0.5), (0.5, 0.9), -0.7),
                 "c": Box((1.5, 0.2), (0.3, 0.3)), "d": Box((-0.2, -1.6), (1.4, 0.2), 1.1)}
    resting = {"o1": Box((-0.3, 1.4), (0.4, 0.4), 0.2), "o2": Box((1.2, -1.0), (0.3, 0.5), -0.4)}
    held = Held("h", (0.3, 0.2), (0.1, 0.05, 0.4))
    world = World(arm, obstacles)
    for name, box in resting.items():
        world.place(name, box)
    world.allow_contact("o2")
    world.attach(held.name, held.size, held.grasp)
    fixed = ([Fixed(f"obstacle {n!r}", b) for n, b in obstacles.items()]
             + [Fixed(f"object {n!r}", b) for n, b in resting.items()])
    geom = SceneGeometry(arm, fixed, held, frozenset({"object 'o2'"}))
    qs = np.random.default_rng(7).uniform(-math.pi, math.pi, size=(4000, 3))
    to_fixed, to_self = geom.depths(qs)
    depth = np.concatenate((to_fixed.reshape(len(qs), -1), to_self), axis=1)
    mine = (depth > DEPTH).any(axis=1)
    theirs = np.array([not world.is_valid(q) for q in qs])
    clear = ~(np.abs(depth) < 1e-6).any(axis=1)  # not within 1e-6 of contact
    assert 0.2 < mine.mean() < 0.9  # the scene is cluttered, not solid
    assert np.array_equal(mine[clear], theirs[clear])
    # And one by one, the first hit is what the collider names among its contacts.
    for q in qs[mine & clear][:50]:
        hit = geom.first_hit(q[None])
        assert any((c.part, c.other) in ((hit.part, hit.other), (hit.other, hit.part)) for c in world.contacts(q))


def test_held_object_and_self_collisions_are_named():
    """The held box overhangs the tip; folded back, it meets link 0; the allowance is for the last link only."""
    arm = ArmSpec(lengths=(1.0, 1.0), widths=(0.1, 0.1))
    held = Held("h", (0.4, 0.4), (0.0, 0.0, 0.0))
    lip = [Fixed("obstacle 'lip'", Box((2.25, 0.0), (0.2, 0.2)))]
    hit = SceneGeometry(arm, lip, held, frozenset()).first_hit(np.array([[0.0, 0.0]]))
    assert (hit.part, hit.other) == ("held 'h'", "obstacle 'lip'")
    assert hit.depth == pytest.approx(0.05)
    touching = [Fixed("obstacle 'lip'", Box((2.3, 0.0), (0.2, 0.2)))]
    assert SceneGeometry(arm, touching, held, frozenset()).first_hit(np.array([[0.0, 0.0]])) is None
    folded = SceneGeometry(arm, [], held, frozenset()).first_hit(np.array([[0.0, 0.0], [0.0, math.pi]]))
    assert (folded.row, folded.part, folded.other) == (1, "link 0", "held 'h'")
    post = [Fixed("object 'post'", Box((0.5, 0.0), (0.2, 0.2)))]  # on link 0
    hit = SceneGeometry(arm, post, None, frozenset({"object 'post'"})).first_hit(np.array([[0.0, 0.0]]))
    assert (hit.part, hit.other) == ("link 0", "object 'post'")
    post = [Fixed("object 'post'", Box((1.5, 0.0), (0.2, 0.2)))]  # on the last link, allowed
    assert SceneGeometry(arm, post, None, frozenset({"object 'post'"})).first_hit(np.array([[0.0, 0.0]])) is None
