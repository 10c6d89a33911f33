"""What refinement produces: motions, attempts, the solution, and its JSON form.

The JSON (``"format": "tamp-solution/1"``) is what ``tamp run --json`` and
``--out FILE`` write and what ``tamp check`` reads back.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tamp.outcome import Status

FORMAT = "tamp-solution/1"


@dataclass
class MotionRecord:
    """One planned motion of a skill, with the planner's statistics and what it did to the scene."""

    step: int  # 1-based task step
    action: str
    args: tuple
    skill: str
    role: str  # "approach", "carry", "move"
    planner: str
    status: Status
    path: np.ndarray
    nodes: int = 0
    checks: int = 0
    seconds: float = 0.0
    length: float | None = None
    holding: str | None = None
    edits: list[dict] = field(default_factory=list)
    cached: bool = False
    reason: str = ""
    goal: str = ""  # what the motion was going to, in words ("grasp 'goat' at left slot 1")
    timed: bool = False  # the time budget, not iterations or success, ended it: another run may differ

    def __bool__(self) -> bool:
        return bool(self.status)

    @property
    def label(self) -> str:
        return f"{self.action}({', '.join(map(str, self.args))})"

    def to_json(self, with_path: bool = True, with_time: bool = True) -> dict[str, Any]:
        out = {"step": self.step, "action": self.action, "args": list(self.args), "skill": self.skill,
               "role": self.role, "planner": self.planner, "status": self.status.value, "nodes": self.nodes,
               "checks": self.checks, "length": None if self.length is None else round(self.length, 6),
               "cached": self.cached, "holding": self.holding, "goal": self.goal}
        if with_time:
            out["time_s"] = round(self.seconds, 6)
        if self.timed:
            out["time_budget_reached"] = True
        if not self:
            out["reason"] = self.reason
        if with_path:
            out["path"] = [[float(v) for v in row] for row in self.path]
            out["edits"] = self.edits
        return out


@dataclass
class StepFailure:
    """Why one task step could not be refined, and which edges that hid."""

    step: int
    action: str
    state: str  # the symbolic state it was tried from
    skill: str
    reason: str
    hidden: list[str] = field(default_factory=list)  # labels of the hidden edges
    static: bool = False  # the failure depends only on the binding, not on where things are


@dataclass
class Attempt:
    """One task plan tried: its steps, and the step where refinement failed (None: it refined)."""

    index: int
    plan: list[str]
    cost: float
    failure: StepFailure | None = None
    reused_steps: int = 0  # refined steps taken over from an earlier plan with the same prefix
    motions: int = 0  # in the refined trajectory (or up to the failed step)
    nodes: int = 0
    seconds: float = 0.0  # refining this plan (not in the JSON: solution files carry no timings)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"attempt": self.index, "plan": self.plan, "cost": json_number(self.cost),
                               "reused_steps": self.reused_steps, "refined": self.failure is None,
                               "motions": self.motions, "nodes": self.nodes}
        if self.failure is not None:
            f = self.failure
            out["failed_step"] = {"step": f.step, "action": f.action, "state": f.state, "skill": f.skill,
                                  "reason": f.reason, "static": f.static, "hidden": f.hidden}
        return out


def json_number(x: float) -> int | float:
    """Whole numbers as ints, so that costs read as they were written."""
    return int(x) if float(x).is_integer() else float(x)
