"""The scene section: the shipped scene loads; each mistake a user makes gets its own located message."""

from __future__ import annotations

import pytest

from tamp.errors import ErrorList
from tamp.lang.load import read_domain, read_problem
from tamp.lang.yamlio import parse_yaml
from tamp.refine.scene import load_with_scene
from tests.conftest import DOMAINS, PROBLEMS

RIVER = (DOMAINS / "river.yaml").read_text()
DEFAULT = (PROBLEMS / "default.yaml").read_text()


def load_scene_text(problem: str, domain: str = RIVER):
    y, errors = parse_yaml(domain, "domain.yaml")
    d = read_domain(y, "domain.yaml", errors)
    y, errors = parse_yaml(problem, "problem.yaml")
    p = read_problem(y, "problem.yaml", d, errors)
    return load_with_scene(d, p)


def scene_errors(problem: str, domain: str = RIVER) -> list[str]:
    with pytest.raises(ErrorList) as info:
        load_scene_text(problem, domain)
    return [e.render() for e in info.value.errors]


def line_of(text: str, needle: str) -> int:
    return next(i for i, ln in enumerate(text.splitlines(), 1) if needle in ln)


def test_the_shipped_scene_loads():
    scene = load_scene_text(DEFAULT)
    assert scene.arm.dof == 2 and scene.placement == "at"
    assert {n: (p.location, p.slot) for n, p in scene.initial.items()} == \
        {"wolf": ("left", 0), "goat": ("left", 1), "cabbage": ("left", 2)}
    assert scene.planner.name == "rrt-connect" and scene.planner.iterations == 5000
    assert set(scene.obstacles) == {"top", "bottom"}


MUTATIONS = [
    # (what is replaced, by what, the line the error must point at (a text on it), fragments of the message)
    ("right: {slots: [[-1.9, 0.0]", "right: {slots: [[-2.9, 0.0]", "right: {slots",
     ["out of the arm's reach", "2.9", "reaches 0 to 2"]),
    ("rest: [-1.5, 0.0]", "rest: [-4, 0.0]", "right: {slots", ["rest pose", "out of the arm's reach"]),
    ("name: rrt-connect", "name: rrt-conect", "planner:", ["unknown motion planner 'rrt-conect'", "rrt-star"]),
    ("planner: {name: rrt-connect,", "planner: {name: rrt-connect, params: {rnage: 1},", "planner:",
     ["no parameter 'rnage'", "range"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [0.5, 0.5]}\n    woolf: {size: [0.5, 0.5]}", "woolf:",
     ["scene object 'woolf' is not an object of the problem", "did you mean 'wolf'?"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [0.5]}", "wolf: {size", ["must be a list of 2 numbers"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [0.5, -1]}", "wolf: {size", ["must be positive"]),
    ("top: {center: [0, 1.7], size: [1.2, 1.2]}", "top: {center: [1.6, 0.9], size: [0.2, 0.2]}", "goat: {size",
     ["'goat' overlaps obstacle 'top'", "slot 1 of 'left'"]),
    ("left:  {slots: [[1.9, 0.0], [1.6, 0.9], [1.6, -0.9]]", "left:  {slots: [[1.9, 0.0], [1.7, 0.2], [1.6, -0.9]]",
     "cabbage: {size", []),  # replaced below: overlapping objects
    ("left:  {slots: [[1.9, 0.0], [1.6, 0.9], [1.6, -0.9]]", "left:  {slots: [[1.9, 0.0], [1.6, 0.9]]",
     "left:  {slots", ["place 3 objects at 'left' but it has 2 slots", "'cabbage' has no free slot"]),
    ("start: [-0.72, 1.45]", "start: [0, 0]", "start:", ["start configuration [0.0, 0.0] is in collision",
                                                         "object 'wolf'"]),
    ("start: [-0.72, 1.45]", "start: [0]", "start:", ["one angle per joint, 2 joints"]),
    ("- {length: 1.0, width: 0.1}       # a continuous joint: angles wrap",
     "- {length: 1.0, width: 0.1, limits: [2, 1]}", "limits: [2, 1]", ["limits [2, 1] are empty"]),
    ("    start: [-0.72, 1.45]", "    start: [-0.72, 1.45]\n    elbow: up", "elbow:", ["unknown key 'elbow' in the arm"]),
    ("  obstacles:", "  obstacle:", "  obstacle:", ["unknown key 'obstacle' in the scene", "did you mean 'obstacles'?"]),
    ("budget: {iterations: 5000, seconds: 2}", "budget: {iterations: 0.5}", "planner:", ["must be a whole number"]),
    ("seed: 0}", "seed: -1}", "planner:", ["seed must be >= 0"]),
]


def _overlap_case(text: str) -> str:
    return text.replace("[1.6, 0.9], [1.6, -0.9]], rest: [1.5, 0.0]}",
                        "[1.65, 0.2], [1.6, -0.9]], rest: [1.5, 0.0]}")


@pytest.mark.parametrize("old,new,where,fragments", MUTATIONS, ids=[m[1][:30] for m in MUTATIONS])
def test_scene_mistakes_are_located(old, new, where, fragments):
    assert old in DEFAULT
    text = DEFAULT.replace(old, new, 1)
    if not fragments:  # two objects overlapping where they start
        text, fragments = _overlap_case(DEFAULT), ["'wolf' and 'goat' overlap where they start"]
        where = "goat: {size"
    errs = scene_errors(text)
    hit = [e for e in errs if all(f in e for f in fragments)]
    assert hit, errs
    assert hit[0].startswith(f"problem.yaml:{line_of(text, where)}:"), (hit[0], where)


def test_every_scene_error_is_reported_at_once():
    text = DEFAULT.replace("name: rrt-connect", "name: nope").replace("[-1.9, 0.0]", "[-9, 0]")
    text = text.replace("goat: {size: [0.5, 0.5]}", "goat: {size: [0.5, 0]}")
    errs = scene_errors(text)
    assert len(errs) == 3, errs


def test_a_scene_location_must_be_a_problem_object():
    text = DEFAULT.replace("right: {slots", "rigth: {slots")
    errs = scene_errors(text)
    assert any("location 'rigth' is not an object of the problem" in e and "did you mean 'right'?" in e
               for e in errs), errs


def test_init_facts_must_place_every_scene_object():
    text = DEFAULT.replace("  - at(cabbage, left)\n", "")
    errs = scene_errors(text)
    assert any("no init fact places 'cabbage'" in e and "at(cabbage, left)" in e for e in errs), errs


SKILL_CASES = [
    ("skill: transfer(?x, ?from, ?to)", "skill: transfer(?x, ?from)", ["takes 3 arguments", "got 2"]),
    ("skill: transfer(?x, ?from, ?to)", "skill: transfer(?from, ?x, ?to)",
     ["argument 1 of 'transfer' (object)", "not a scene object"]),
    ("skill: move-empty(?from, ?to)", "skill: move-emtpy(?from, ?to)",
     ["unknown skill 'move-emtpy'", "did you mean 'move-empty'?"]),
]


@pytest.mark.parametrize("old,new,fragments", SKILL_CASES, ids=[c[1] for c in SKILL_CASES])
def test_skill_calls_are_checked_against_the_scene(old, new, fragments):
    domain = RIVER.replace(old, new)
    errs = scene_errors(DEFAULT, domain)
    hit = [e for e in errs if all(f in e for f in fragments)]
    assert hit, errs
    assert hit[0].startswith(f"domain.yaml:{line_of(domain, new)}:")


def test_without_a_scene_only_the_skill_name_is_checked():
    task_only = DEFAULT.split("\nscene:\n")[0] + "\n"
    assert load_scene_text(task_only, RIVER.replace("transfer(?x, ?from, ?to)", "transfer(?x)")) is None
    errs = scene_errors(task_only, RIVER.replace("transfer(?x, ?from, ?to)", "teleport(?x)"))
    assert any("unknown skill 'teleport'" in e for e in errs), errs


def test_move_empty_needs_a_rest_pose():
    text = DEFAULT.replace(", rest: [-1.5, 0.0]}", "}")
    errs = scene_errors(text)
    assert any("rest pose" in e and "'right' has no rest pose" in e for e in errs), errs


REVIEW_CASES = [
    # found by a new user's review: each gets its own clear message, or is accepted
    ("seed: 0}", "seed: 0, resolution: 3.0}", ["resolution must be between 0.0001 and 0.02 rad"]),
    ("left:  {slots: [[1.9, 0.0]", "left:  {slots: [[1.9, 0.0, 0.5]", ["gives an orientation", "2-link arm"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [true, 0.5]}", ["got true"]),
    ("name: rrt-connect", "name: null", ["unknown motion planner", "choose one of"]),
    ("top: {center: [0, 1.7], size: [1.2, 1.2]}", "top: {center: [0, 1.7], size: [1.2]}",
     ["the size of obstacle 'top'", "[width, height]"]),
]


@pytest.mark.parametrize("old,new,fragments", REVIEW_CASES, ids=[c[1][:28] for c in REVIEW_CASES])
def test_review_messages(old, new, fragments):
    assert old in DEFAULT
    errs = scene_errors(DEFAULT.replace(old, new, 1))
    assert any(all(f in e for f in fragments) for e in errs), errs
    assert not any("no init fact places" in e for e in errs), errs  # no false second error


def test_numbers_written_with_an_exponent_are_numbers():
    scene = load_scene_text(DEFAULT.replace("iterations: 5000, seconds: 2", "iterations: 5e3, seconds: 2e0"))
    assert scene.planner.iterations == 5000 and scene.planner.seconds == 2.0
    errs = scene_errors(DEFAULT.replace("seconds: 2}", "seconds: 1e400}"))
    assert any("must be a finite number" in e for e in errs), errs


def test_a_bad_slot_does_not_add_a_false_placement_error():
    errs = scene_errors(DEFAULT.replace("[-1.9, 0.0], [-1.6, 0.9]", "[-1.9, 'x'], [-1.6, 0.9]"))
    assert len(errs) == 1 and "a slot of 'right' must be a finite number" in errs[0], errs


def test_an_empty_scene_is_an_error():
    text = DEFAULT.split("\nscene:\n")[0] + "\nscene:\n"
    with pytest.raises(ErrorList, match="the scene is empty"):
        load_scene_text(text)


def test_skill_arity_is_checked_even_when_the_scene_has_errors():
    domain = RIVER.replace("skill: transfer(?x, ?from, ?to)", "skill: transfer(?x)")
    errs = scene_errors(DEFAULT.replace("name: rrt-connect", "name: nope"), domain)
    assert any("unknown motion planner" in e for e in errs) and any("takes 3 arguments" in e for e in errs), errs


PARAM_CASES = [
    ("params: {range: far}", ["'range' must be a finite number", "got 'far'"]),
    ("params: {range: .nan}", ["'range' must be a finite number"]),
    ("params: {range: -1}", ["'range' must be at least 0"]),
    ("params: {shortcut_attempts: 1e6}", ["'shortcut_attempts' must be at least 0 and at most 100000"]),
    ("params: {rnage: 1}", ["has no parameter 'rnage'", "did you mean 'range'?"]),
    ("params: {shortcut: 1}", ["'shortcut' must be true or false"]),
    ("resolution: 1e-9", ["resolution must be between 0.0001 and 0.02"]),
    ("budget: {iterations: 1e12}", ["iterations must be at most 10,000,000"]),
]


@pytest.mark.parametrize("setting,fragments", PARAM_CASES, ids=[c[0] for c in PARAM_CASES])
def test_planner_settings_are_checked_one_by_one(setting, fragments):
    text = DEFAULT.replace("budget: {iterations: 5000, seconds: 2}, seed: 0}", f"seed: 0, {setting}}}")
    errs = scene_errors(text)
    assert any(all(f in e for f in fragments) for e in errs), errs
    assert not any("needs iterations or seconds" in e for e in errs)


def test_every_bad_planner_parameter_is_reported():
    text = DEFAULT.replace("seed: 0}", "seed: 0, params: {range: -1, shortcut_attempts: -1}}")
    errs = scene_errors(text)
    assert len(errs) == 2 and all("params:" in text.splitlines()[int(e.split(":")[1]) - 1] for e in errs)


def test_whole_numbers_with_a_point_are_whole():
    scene = load_scene_text(DEFAULT.replace("iterations: 5000", "iterations: 5.0e3"))
    assert scene.planner.iterations == 5000 and isinstance(scene.planner.iterations, int)


def test_a_location_listed_as_an_object_is_said_so():
    text = DEFAULT.replace("    wolf: {size: [0.5, 0.5]}", "    wolf: {size: [0.5, 0.5]}\n    left: {size: [0.5, 0.5]}")
    errs = scene_errors(text)
    assert any("'left' is a location of the scene, not an object" in e for e in errs), errs


# --- found by the second review -------------------------------------------------------------

SECOND_REVIEW = [
    # (replaced, by, the line the error points at, fragments)
    ("bottom: {center: [0, -1.7], size: [1.2, 1.2]}", "bottom: {center: [0.02, 0.01], size: [0.2, 0.2]}", "start:",
     ["no start angle can clear it", "obstacle 'bottom' covers the arm's base at (0, 0)", "move the base"]),
    ("bottom: {center: [0, -1.7], size: [1.2, 1.2]}", "bottom: {center: [0.3, 0.2], size: [0.62, 0.41]}", "start:",
     ["no start angle can clear it", "obstacle 'bottom'"]),  # its corner just over the base point
    ("right: {slots: [[-1.9, 0.0], [-1.6, 0.9], [-1.6, -0.9]]", "right: {slots: [-1.9, 0.0]", "right: {slots",
     ["the slots of 'right' must be a list of slots", "slots: [[-1.9, 0.0]]"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [.nan, 0.5]}", "wolf: {size",
     ["the size of 'wolf' must be a finite number", "got nan; write a number such as 0.3"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [0.5, .inf]}", "wolf: {size", ["got inf; write a number such as"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [0.5, 0.5]}\n    wofl: {size: [0.5, 0.5]}", "wofl:",
     ["scene object 'wofl' is not an object of the problem", "did you mean 'wolf'? (the locations are"]),
    ("wolf: {size: [0.5, 0.5]}", "wolf: {size: [0.5, 0.5]}\n    zebra: {size: [0.5, 0.5]}", "zebra:",
     ["objects: cabbage, goat, wolf; the locations are left, right"]),
]


@pytest.mark.parametrize("old,new,where,fragments", SECOND_REVIEW, ids=[m[1][:34] for m in SECOND_REVIEW])
def test_second_review_messages(old, new, where, fragments):
    assert old in DEFAULT
    text = DEFAULT.replace(old, new, 1)
    errs = scene_errors(text)
    hit = [e for e in errs if all(f in e for f in fragments)]
    assert hit, errs
    assert hit[0].startswith(f"problem.yaml:{line_of(text, where)}:"), (hit[0], where)


def test_a_start_in_collision_away_from_the_base_keeps_its_hint():
    errs = scene_errors(DEFAULT.replace("start: [-0.72, 1.45]", "start: [0, 0]"))
    assert any("choose other start angles" in e for e in errs) and not any("no start angle" in e for e in errs)


def test_a_base_without_theta_is_theta_zero():
    scene = load_scene_text(DEFAULT.replace("base: [0, 0, 0]", "base: [0, 0]"))
    assert scene.arm.base == (0.0, 0.0, 0.0)


def test_a_bad_start_angle_still_has_the_slots_reach_checked():
    text = DEFAULT.replace("start: [-0.72, 1.45]", "start: [-0.72, x]").replace("[-1.9, 0.0]", "[-9, 0]")
    text = text.replace("name: rrt-connect", "name: rrt-conect").replace("goat: {size: [0.5, 0.5]}",
                                                                         "goat: {size: [.nan, 0.5]}")
    errs = scene_errors(text)
    assert len(errs) == 4, errs
    assert any("out of the arm's reach" in e for e in errs), errs


@pytest.mark.parametrize("value,example", [("abc", "such as 0"), ("1.5", "such as 0")])
def test_a_bad_seed_gets_an_example_seed(value, example):
    (err,) = scene_errors(DEFAULT.replace("seed: 0}", f"seed: {value}}}"))
    assert "the planner's seed must be a whole number" in err and example in err and "5000" not in err


@pytest.mark.parametrize("slot,says", [("[1e5, 0.0]", "out of the arm's reach"),
                                       ("[1e308, 0.0]", "a slot of 'left' must be within +-1e+06")])
def test_a_refused_slot_is_the_one_error_not_a_slot_count_too(slot, says):
    errors = scene_errors(DEFAULT.replace("[1.9, 0.0]", slot, 1))
    assert len(errors) == 1 and says in errors[0], errors
