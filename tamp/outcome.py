"""One vocabulary for outcomes, shared by task searches, motions and refinement.

An outcome a user expects (no plan, a budget ran out, geometry says no) is a
``Status`` on a result object, never an exception. Only ``SOLVED`` is truthy,
so ``if result:`` reads as "did it work". The values are what JSON output
and messages show.
"""

from __future__ import annotations

import enum

__all__ = ["Status"]


class Status(str, enum.Enum):
    """Why a stage stopped. Only SOLVED is a success."""

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"  # task level: no plan in the (remaining) graph
    ITERATION_BUDGET = "iteration budget exhausted"
    TIME_BUDGET = "time budget exhausted"
    INVALID_START = "start configuration invalid"
    INVALID_GOAL = "no valid goal configuration"
    INFEASIBLE = "infeasible"  # refinement: no task plan could be refined into motions
    INTERRUPTED = "interrupted"  # Ctrl-C: what was found so far

    def __bool__(self) -> bool:
        return self is Status.SOLVED

    def __str__(self) -> str:
        return f"Status.{self.name}"
