"""A refinement as the JSON a user saves (``--out``), scripts read (``--json``) and ``tamp check`` verifies."""

from __future__ import annotations

from typing import Any

from tamp.lang.model import Domain, Problem
from tamp.refine.loop import Refinement
from tamp.refine.model import Scene
from tamp.refine.records import FORMAT, json_number


def solution_json(domain: Domain, problem: Problem, scene: Scene, ref: Refinement,
                  with_paths: bool = True, with_time: bool = True) -> dict[str, Any]:
    """The whole refinement; without times it is the same, byte for byte, for the same seed."""
    sol = ref.solution
    s = ref.settings
    out: dict[str, Any] = {
        "format": FORMAT,
        "status": ref.status.value,
        "domain": domain.name,
        "problem": problem.name,
        "plan": [{"action": st.action, "args": list(st.args), "cost": json_number(st.cost)} for st in sol.steps]
        if sol else [],
        "cost": json_number(sol.cost) if sol else None,
        "planner": {"name": s.name, "params": dict(s.params), "iterations": s.iterations, "seconds": s.seconds,
                    "time_limit": s.time_limit, "seed": s.seed, "retries": s.retries},
        "resolution": s.resolution,
        "start": list(scene.start),
        "initial": [{"object": n, "location": p.location, "slot": p.slot, "pose": list(p.pose)}
                    for n, p in scene.initial.items()],
        "motions": [m.to_json(with_paths, with_time) for m in ref.motions],
        "attempts": [a.to_json() for a in ref.attempts],
        "totals": {"task_plans": len(ref.attempts), "motions": len(ref.motions), "planned": ref.planned,
                   "cached": ref.cached, "nodes": sum(m.nodes for m in ref.motions),
                   "checks": sum(m.checks for m in ref.motions),
                   "length": round(sum(m.length or 0.0 for m in ref.motions), 6)},
    }
    if with_time:
        out["totals"]["seconds"] = round(ref.seconds, 6)
    if not ref:
        out["reason"] = ref.reason
    return out
