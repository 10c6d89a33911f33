"""What a problem's ``scene:`` section says, as immutable values.

The loader (``tamp.refine.scene``) fills these in with every check done;
skills, the refinement loop and the independent checker read them and
trust them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from tamp.errors import Location as FileLocation
from tamp.motion import ArmSpec, Box

Pose = tuple[float, ...]  # (x, y) or (x, y, theta): where the end effector goes
MAX_RESOLUTION = 0.02  # rad: the coarsest collision-check resolution a scene may ask for
MIN_RESOLUTION = 1e-4  # rad: finer, and one motion check would step through millions of configurations
MAX_ITERATIONS = 10_000_000  # per motion


@dataclass(frozen=True)
class Place:
    """A symbolic location bound to the workspace: placement slots and an optional rest pose."""

    name: str
    slots: tuple[Pose, ...]  # an object rests with its center on a slot's (x, y)
    rest: Pose | None = None  # where the empty arm waits at this location
    loc: FileLocation | None = field(default=None, compare=False)


@dataclass(frozen=True)
class SceneObject:
    """A problem object the arm can carry: a box of this size."""

    name: str
    size: tuple[float, float]
    loc: FileLocation | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Placement:
    """Where an object rests: a location, one of its slots, and the object's pose there."""

    location: str
    slot: int
    pose: tuple[float, float, float]  # center x, y and rotation

    def box(self, size: tuple[float, float]) -> Box:
        return Box(self.pose[:2], size, self.pose[2])


@dataclass(frozen=True)
class PlannerSettings:
    """How motions are planned: which planner, its parameters, budgets and the seed."""

    name: str = "rrt-connect"
    params: tuple[tuple[str, Any], ...] = ()
    iterations: int | None = 5000  # per motion
    seconds: float | None = 2.0  # per motion
    time_limit: float | None = 120.0  # the whole refinement
    seed: int = 0
    resolution: float = 0.02  # rad, max-norm between checked configurations
    retries: int = 1  # fresh-seed retries of a failed motion before the step fails


@dataclass(frozen=True)
class Scene:
    """A checked scene: the arm, locations and their slots, objects, obstacles and planner settings."""

    arm: ArmSpec
    start: tuple[float, ...]  # the arm's configuration before the first motion
    locations: dict[str, Place]
    objects: dict[str, SceneObject]
    obstacles: dict[str, Box]
    planner: PlannerSettings
    placement: str  # the predicate whose facts say which location an object rests at
    initial: dict[str, Placement]  # object -> where it starts (from the init facts)
    file: str = ""

    def location_of(self, pose: tuple[float, ...], tol: float = 1e-6) -> tuple[str, int] | None:
        """The (location, slot) whose slot position is at ``pose``'s (x, y), if any."""
        for place in self.locations.values():
            for i, slot in enumerate(place.slots):
                if abs(slot[0] - pose[0]) <= tol and abs(slot[1] - pose[1]) <= tol:
                    return place.name, i
        return None
