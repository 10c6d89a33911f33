"""Refinement end to end: every shipped scene problem, every planner, several seeds, checked independently."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from tamp.cli import main
from tamp.lang.load import load
from tamp.motion import PLANNERS
from tamp.outcome import Status
from tamp.refine.check import check_solution
from tamp.refine.geo import GeoState
from tamp.refine.loop import Refiner
from tamp.refine.scene import load_with_scene
from tamp.refine.solution import solution_json
from tamp.task.solve import TaskPlanner
from tests.conftest import DOMAINS, PROBLEMS, ROOT

SCENE_PROBLEMS = [("river.yaml", "default.yaml"), ("river.yaml", "river-3link.yaml"),
                  ("sorting.yaml", "sorting.yaml"), ("sorting.yaml", "sorting-low-shelf.yaml")]


def setup(domain: str, problem: str, **overrides):
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    scene = load_with_scene(d, p)
    settings = replace(scene.planner, **overrides)
    if settings.name == "rrt-star" and "params" not in overrides:
        settings = replace(settings, params=(("max_iterations", 300),))  # its anytime cap: keep the suite quick
    return d, p, scene, settings


def refine(domain: str, problem: str, **overrides):
    d, p, scene, settings = setup(domain, problem, **overrides)
    ref = Refiner(TaskPlanner(d, p), scene, settings).run()
    return d, p, scene, ref


@pytest.mark.parametrize("planner", list(PLANNERS))
@pytest.mark.parametrize("files", SCENE_PROBLEMS, ids=[p for _, p in SCENE_PROBLEMS])
def test_every_planner_solves_every_shipped_scene_and_the_checker_agrees(files, planner):
    seeds = (0, 1) if planner == "rrt-star" else (0, 1, 2)
    for seed in seeds:
        d, p, scene, ref = refine(*files, name=planner, seed=seed)
        assert ref.status is Status.SOLVED, (seed, ref.reason, [a.to_json() for a in ref.attempts])
        data = solution_json(d, p, scene, ref)
        verdict = check_solution(d, p, scene, data)
        assert verdict, (seed, verdict.violation)
        assert all(m.planner == planner for m in ref.motions)
        # the trajectory is one continuous curve from the scene's start
        assert np.array_equal(ref.motions[0].path[0], np.array(scene.start))
        for a, b in zip(ref.motions, ref.motions[1:]):
            assert np.array_equal(a.path[-1], b.path[0])


def test_the_river_moves_every_item_and_each_carry_holds_it():
    d, p, scene, ref = refine("river.yaml", "default.yaml")
    assert ref and len(ref.solution.steps) == 7
    carries = [m for m in ref.motions if m.role == "carry"]
    assert [m.holding for m in carries] == ["goat", "wolf", "goat", "cabbage", "goat"]
    assert all(m.edits[0]["release"] == m.holding for m in carries)
    assert {m.skill for m in ref.motions} == {"transfer", "move-empty"}


def test_backtracking_finds_another_task_plan_and_reuses_the_prefix():
    d, p, scene, ref = refine("sorting.yaml", "sorting-low-shelf.yaml")
    assert ref and len(ref.attempts) == 2
    first, second = ref.attempts
    assert first.failure is not None and first.failure.static
    assert "does not fit on any slot of 'shelf'" in first.failure.reason
    assert first.plan != second.plan and second.failure is None and second.reused_steps == 1
    assert second.cost > first.cost  # the cheapest plan was the one that could not be refined
    assert [s.label for s in ref.solution.steps] == second.plan


def test_the_same_seed_gives_the_same_solution_whatever_was_tried_before():
    """Plan 2 of the low shelf, tried after a failure, equals the same plan asked for directly."""
    _, _, _, backtracked = refine("sorting.yaml", "sorting-low-shelf.yaml")
    text = (PROBLEMS / "sorting-low-shelf.yaml").read_text()
    direct_text = text.replace('  - "exists ?x - place: bin(?x) and in(brick, ?x)"\n  - "exists ?x - place: bin(?x) '
                               'and in(crate, ?x)"', "  - in(brick, shelf)\n  - in(crate, crate-bin)")
    assert direct_text != text
    direct_file = PROBLEMS.parent / "tests" / "refine" / "_direct.yaml"
    try:
        direct_file.write_text(direct_text)
        d, p = load(DOMAINS / "sorting.yaml", direct_file)
        scene = load_with_scene(d, p)
        direct = Refiner(TaskPlanner(d, p), scene).run()
    finally:
        direct_file.unlink()
    assert len(direct.attempts) == 1
    assert [s.label for s in direct.solution.steps] == [s.label for s in backtracked.solution.steps]
    for a, b in zip(direct.motions, backtracked.motions):
        assert np.array_equal(a.path, b.path)


def test_a_geometrically_infeasible_problem_says_why():
    d, p, scene, ref = refine("river.yaml", "river-fenced.yaml")
    assert ref.status is Status.INFEASIBLE and not ref
    assert ref.attempts and all(a.failure for a in ref.attempts)
    f = ref.attempts[0].failure
    assert f.step == 1 and f.action == "carry(goat, left, right)"
    assert "obstacle 'fence'" in f.reason and "every IK solution" in f.reason


def test_motions_are_cached_never_planned_twice():
    d, p, scene, settings = setup("river.yaml", "default.yaml")
    r = Refiner(TaskPlanner(d, p), scene, settings)
    geo = GeoState.initial(scene)
    world = r.geometry.world(geo)
    goals = r.geometry.goals(scene.locations["right"].rest)
    first = r.motion(geo, goals, world, role="move", holding=None, attempt=0, goal="rest at right")
    again = r.motion(geo, goals, world, role="move", holding=None, attempt=0, goal="rest at right")
    assert first and again.cached and not first.cached and r.planned == 1 and r.cached == 1
    assert np.array_equal(first.path, again.path)
    other = r.motion(geo, goals, world, role="move", holding=None, attempt=1, goal="rest at right")
    assert r.planned == 2 and not np.array_equal(other.path, first.path)  # a retry draws a fresh seed


def test_a_failed_motion_leaves_the_geometric_state_as_it_was():
    d, p, scene, settings = setup("river.yaml", "river-fenced.yaml")
    r = Refiner(TaskPlanner(d, p), scene, settings)
    before = GeoState.initial(scene)
    ref = r.run()
    assert not ref and GeoState.initial(scene) == before
    world = r.geometry.world(before)
    assert world.held is None and set(world.resting) == {"wolf", "goat", "cabbage"}


def test_ctrl_c_stops_cleanly_with_what_was_tried(monkeypatch):
    d, p, scene, settings = setup("river.yaml", "default.yaml")
    r = Refiner(TaskPlanner(d, p), scene, settings)
    calls = {"n": 0}
    real = r.planner.plan

    def interrupted(*a, **k):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return real(*a, **k)

    monkeypatch.setattr(r.planner, "plan", interrupted)
    ref = r.run()
    assert ref.status is Status.INTERRUPTED and len(ref.attempts) == 1 and r.planned == 2


# ------------------------------------------------------------------ the command


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]


def test_run_prints_plan_motions_and_totals(capsys):
    code, out, err = run(capsys, "run", *RIVER)
    assert code == 0 and err == ""
    lines = out.splitlines()
    header = next(i for i, ln in enumerate(lines) if ln.startswith("  step  action"))
    motion_rows = lines[header + 1: header + 13]
    assert len(motion_rows) == 12 and all("rrt-connect  solved" in ln for ln in motion_rows)
    assert any(ln.startswith("Totals: 1 task plan tried, 12 motions planned") for ln in lines)
    assert lines[-1].startswith("Checked independently: valid: 12 motions")


def test_run_json_has_motions_and_attempts(capsys):
    code, out, _ = run(capsys, "run", *RIVER, "--json", "--planner", "rrt", "--seed", "5")
    data = json.loads(out)
    assert code == 0 and data["status"] == "solved" and data["cost"] == 7 and data["states"] == 10
    assert len(data["motions"]) == 12
    for m in data["motions"]:
        assert {"step", "action", "args", "skill", "planner", "status", "nodes", "checks", "time_s", "length",
                "path"} <= set(m)
        assert m["planner"] == "rrt" and m["status"] == "solved"
        assert all(len(q) == 2 for q in m["path"])
    assert data["attempts"] == [{"attempt": 1, "plan": [f"{s['action']}({', '.join(s['args'])})" for s in data["plan"]],
                                 "cost": 7, "reused_steps": 0, "refined": True, "motions": 12,
                                 "nodes": sum(m["nodes"] for m in data["motions"])}]
    assert data["planner"]["seed"] == 5


def test_same_seed_same_solution_file_byte_for_byte(capsys, tmp_path):
    outs = []
    for name in ("a.json", "b.json"):
        code, _, _ = run(capsys, "run", *RIVER, "--seed", "3", "--out", str(tmp_path / name))
        assert code == 0
        outs.append((tmp_path / name).read_bytes())
    assert outs[0] == outs[1]
    code, _, _ = run(capsys, "run", *RIVER, "--seed", "4", "--out", str(tmp_path / "c.json"))
    assert (tmp_path / "c.json").read_bytes() != outs[0]


def test_same_seed_same_solution_across_processes_and_hash_seeds(tmp_path):
    files = []
    for i, hashseed in enumerate(("1", "999")):
        out = tmp_path / f"s{i}.json"
        env = {**os.environ, "PYTHONHASHSEED": hashseed}
        proc = subprocess.run([sys.executable, "-m", "tamp.cli", "run", *RIVER, "--out", str(out)],
                              capture_output=True, text=True, env=env, cwd=ROOT, check=False)
        assert proc.returncode == 0, proc.stderr
        files.append(out.read_bytes())
    assert files[0] == files[1]


def test_check_command_exit_codes(capsys, tmp_path):
    sol = tmp_path / "river.json"
    assert run(capsys, "run", *RIVER, "--out", str(sol))[0] == 0
    code, out, _ = run(capsys, "check", *RIVER, str(sol))
    assert code == 0 and out.startswith("valid: 12 motions")
    data = json.loads(sol.read_text())
    data["motions"][1]["path"][2] = [1.5707963, 0.0]  # straight up, through the top obstacle
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    code, out, _ = run(capsys, "check", *RIVER, str(bad))
    assert code == 1 and out.startswith("invalid: ") and "obstacle 'top'" in out
    (tmp_path / "broken.json").write_text("{not json")
    code, _, err = run(capsys, "check", *RIVER, str(tmp_path / "broken.json"))
    assert code == 2 and "broken.json:1:" in err


def test_infeasible_run_reports_and_exits_1(capsys):
    code, out, _ = run(capsys, "run", str(DOMAINS / "river.yaml"), str(PROBLEMS / "river-fenced.yaml"))
    assert code == 1
    assert "No solution: no task plan could be refined into motions" in out
    assert "plan 1 (cost 7), step 1 carry(goat, left, right) [transfer]" in out and "fence" in out
    code, out, _ = run(capsys, "run", str(DOMAINS / "river.yaml"), str(PROBLEMS / "river-fenced.yaml"), "--json")
    data = json.loads(out)
    assert code == 1 and data["status"] == "infeasible" and data["attempts"][0]["failed_step"]["step"] == 1


def test_backtracking_output_shows_the_failed_plan_why_and_the_plan_that_worked(capsys):
    code, out, _ = run(capsys, "run", str(DOMAINS / "sorting.yaml"), str(PROBLEMS / "sorting-low-shelf.yaml"))
    assert code == 0
    assert "Task plan 1 (dijkstra, cost 2): put(brick, table, shelf), put(crate, table, shelf)" in out
    assert "step 2 put(crate, table, shelf): transfer failed — 'crate' does not fit" in out
    assert "Task plan 2 (dijkstra, cost 3): put(brick, table, shelf), put(crate, table, crate-bin)" in out
    assert "Totals: 2 task plans tried" in out


def test_task_only_skips_refinement(capsys):
    code, out, _ = run(capsys, "run", *RIVER, "--task-only")
    assert code == 0 and "Motions" not in out and out.rstrip().endswith("Total cost: 7")


def test_out_refuses_to_overwrite_an_input(capsys):
    code, _, err = run(capsys, "run", *RIVER, "--out", RIVER[1])
    assert code == 2 and "refusing to overwrite" in err


def test_an_action_that_moves_an_object_without_a_skill_is_a_located_error(capsys, tmp_path):
    domain = (DOMAINS / "river.yaml").read_text().replace("constraints:", """  swim:
    parameters: {x: item, from: bank, to: bank}
    precondition:
      - farmer-at(?from)
      - at(?x, ?from)
      - opposite(?from, ?to)
    cost: 0
    effect:
      - not at(?x, ?from)
      - at(?x, ?to)
constraints:""")
    path = tmp_path / "swim.yaml"
    path.write_text(domain)
    code, out, err = run(capsys, "run", str(path), RIVER[1])
    line = next(i for i, ln in enumerate(domain.splitlines(), 1) if ln.strip() == "swim:")
    assert code == 2 and err.startswith(f"tamp: error: {path}:{line}:")
    assert "action 'swim' and the geometry disagree" in err and "it binds no skill" in err


def test_the_total_time_limit_is_a_limit_not_an_infeasibility(capsys, tmp_path):
    problem = tmp_path / "p.yaml"
    problem.write_text(RIVER_TEXT.replace("seed: 0}", "seed: 0, time-limit: 0.001}"))
    code, out, _ = run(capsys, "run", RIVER[0], str(problem))
    assert code == 2
    assert "carry(goat, left, right): transfer stopped — the total time limit ran out" in out
    assert "hiding" not in out and "raise 'time-limit'" in out


RIVER_TEXT = (PROBLEMS / "default.yaml").read_text()


def test_a_slot_orientation_is_the_hands_and_the_objects_there(tmp_path):
    """3 links: a slot [x, y, theta] is grasped and released with the hand turned to theta."""
    text = (PROBLEMS / "river-3link.yaml").read_text()
    text = text.replace("right: {slots: [[-1.9, 0.0], [-1.6, 0.9], [-1.6, -0.9]]",
                        "right: {slots: [[-1.8, 0.0, 3.1416], [-1.5, 0.9, 2.6], [-1.5, -0.9, -2.6]]")
    text = text.replace("left:  {slots: [[1.9, 0.0], [1.6, 0.9], [1.6, -0.9]]",
                        "left:  {slots: [[1.8, 0.0, 0.0], [1.5, 0.9, 0.5], [1.5, -0.9, -0.5]]")
    path = tmp_path / "theta.yaml"
    path.write_text(text)
    d, p = load(DOMAINS / "river.yaml", path)
    scene = load_with_scene(d, p)
    ref = Refiner(TaskPlanner(d, p), scene).run()
    assert ref, ref.reason
    assert check_solution(d, p, scene, solution_json(d, p, scene, ref))
    releases = [e for m in ref.motions for e in m.edits if "release" in e]
    assert len(releases) == 5
    for e in releases:
        theta = scene.locations[e["location"]].slots[e["slot"]][2]
        assert abs(math.remainder(e["pose"][2] - theta, 2 * math.pi)) < 1e-6  # it lands turned as the slot says


def test_check_of_a_solution_for_another_problem_says_so(capsys, tmp_path):
    sol = tmp_path / "river.json"
    assert run(capsys, "run", *RIVER, "--out", str(sol))[0] == 0
    code, out, err = run(capsys, "check", RIVER[0], str(PROBLEMS / "river-3link.yaml"), str(sol))
    assert code == 2 and "the solution is for problem 'default', not 'three-links'" in err  # the inputs: exit 2
