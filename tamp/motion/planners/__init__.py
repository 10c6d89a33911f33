"""Motion planners by name: ``PLANNERS[name](**params).plan(query, budget, rng)``."""

from __future__ import annotations

from typing import Any

from tamp.errors import InputError
from tamp.motion.planners.base import (
    Budget, Capabilities, MotionQuery, MotionResult, Param, Planner, Status,
)
from tamp.motion.planners.rrt import RRT, GoalBiasRRT
from tamp.motion.planners.rrt_connect import RRTConnect
from tamp.motion.planners.rrt_star import RRTStar

__all__ = [
    "PLANNERS", "make_planner", "Budget", "Capabilities", "MotionQuery", "MotionResult", "Param",
    "Planner", "Status",
]

PLANNERS: dict[str, type[Planner]] = {
    cls.NAME: cls for cls in (RRT, GoalBiasRRT, RRTConnect, RRTStar)
}


def make_planner(name: str, **params: Any) -> Planner:
    """The planner registered under name, with its declared parameters checked."""
    try:
        factory = PLANNERS[name]
    except KeyError:
        raise InputError(f"unknown motion planner {name!r}", hint=f"choose one of {', '.join(PLANNERS)}") from None
    return factory(**params)
