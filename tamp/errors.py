"""One error hierarchy for everything a user can get wrong.

User-facing errors carry a location and a hint so the CLI can print
``tamp: error: FILE:LINE:COL: what is wrong (hint)`` without a traceback.
Outcomes a user expects (unsolvable, infeasible, timeout) are statuses on
result objects, not exceptions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple


class Location(NamedTuple):
    """A place in a user's file; line and column are 1-based.

    A named tuple, not a frozen dataclass: a large problem makes millions of
    these, and a tuple is built several times faster.
    """

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{max(self.col, 1)}"


class TampError(Exception):
    """Base of every error tamp raises on purpose."""

    def __init__(self, message: str, hint: str = "", location: Location | None = None):
        super().__init__(message)
        self.message = message
        self.hint = hint
        self.location = location

    def render(self) -> str:
        """The one line the CLI prints (without the ``tamp: error:`` prefix)."""
        where = f"{self.location}: " if self.location else ""
        hint = f" ({self.hint})" if self.hint else ""
        return " ".join(f"{where}{self.message}{hint}".split())  # always one line

    def __str__(self) -> str:
        return self.render()


class InputError(TampError):
    """Bad user input: a puzzle file, a command-line value, a scene."""


@dataclass
class ErrorList(Exception):
    """Several input errors found in one pass, reported together."""

    errors: list[InputError] = field(default_factory=list)

    def __str__(self) -> str:
        return "\n".join(e.render() for e in self.errors)


class UnreachablePose(InputError):
    """An inverse-kinematics query outside the arm's reach."""


class LimitExceeded(TampError):
    """A resource bound set by the user (e.g. ``--max-states``) was hit."""
