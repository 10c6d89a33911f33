"""From a scene to a motion query: "go from A to the IK solutions of pose P holding O".

This is the seam the task level uses: it maps problem YAML to an
``ArmSpec``, a ``World`` and poses, and calls these.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from tamp.errors import InputError
from tamp.motion.arm import ArmSpec, ik, require_arm
from tamp.motion.planners.base import MotionQuery
from tamp.motion.space import JointSpace
from tamp.motion.spaceinfo import DEFAULT_RESOLUTION, SpaceInfo
from tamp.motion.world import Box, World
from tamp.motion.finite import describe, require_count, require_finite

__all__ = ["build_world", "space_info", "goal_configurations", "motion_query"]


def build_world(
    arm: ArmSpec,
    obstacles: Mapping[str, Box] | None = None,
    resting: Mapping[str, Box] | None = None,
    *,
    self_collision: bool = True,
) -> World:
    """A world with named obstacles and resting objects."""
    require_arm("build_world", arm, "arm")
    for what, table in (("obstacles", obstacles), ("resting", resting)):
        if table is not None and not isinstance(table, Mapping):
            raise InputError(f"build_world: {what} must be {{name: Box}} or None, got {describe(table)}",
                             "e.g. {'wall': Box(center=(0, 1.7), size=(0.8, 1.0))}")
    world = World(arm, obstacles or {}, self_collision=self_collision)
    for name, box in (resting or {}).items():
        world.place(name, box)
    return world


def space_info(world: World, resolution: float = DEFAULT_RESOLUTION) -> SpaceInfo:
    """The arm's joint space with the world as its validity checker."""
    _require_world("space_info", world)
    return SpaceInfo(JointSpace.for_arm(world.arm), world, resolution)


def goal_configurations(arm: ArmSpec, pose: tuple[float, ...], *, seeds: int = 32,
                        rng: np.random.Generator | None = None) -> np.ndarray:
    """Every IK solution of an end-effector pose (x, y) or (x, y, theta), as rows."""
    return _goals(arm, pose, seeds, rng, "goal_configurations")


def _require_world(where: str, world: object) -> None:
    if not isinstance(world, World):
        raise InputError(f"{where}: world must be a World, got {describe(world)}", "e.g. World(arm, {name: Box})")


def _goals(arm: ArmSpec, pose: tuple[float, ...], seeds: int, rng: np.random.Generator | None,
           where: str) -> np.ndarray:
    require_arm(where, arm, "arm")
    require_finite(where, pose=pose)
    require_count(where, seeds=seeds)
    if np.ndim(pose) != 1 or len(pose) not in (2, 3):
        raise InputError(f"{where}: pose must be (x, y) or (x, y, theta), got {describe(pose)}", "e.g. (1.0, 0.5)")
    if len(pose) not in (2, 3):
        raise InputError(f"a pose is (x, y) or (x, y, theta), got {list(pose)}")
    theta = pose[2] if len(pose) == 3 else None
    return np.array(ik(arm, pose[0], pose[1], theta, rng=rng, seeds=seeds))


def motion_query(
    world: World,
    start: np.ndarray,
    pose: tuple[float, ...],
    *,
    holding: str | None = None,
    approach: str | None = None,
    resolution: float = DEFAULT_RESOLUTION,
    seeds: int = 32,
    rng: np.random.Generator | None = None,
) -> MotionQuery:
    """Query from ``start`` to every IK solution of ``pose``.

    With ``holding``, that object must be held already or resting in the
    world; a resting one is picked up at ``start`` (it then moves with the
    end effector). With ``approach``, the last link may touch that resting
    object (the goal grasps it; see ``World.allow_contact``). The world is
    changed in place, which is what the following motions expect, and only
    once the pose is known to be reachable.
    """
    _require_world("motion_query", world)
    require_finite("motion_query", start=start, pose=pose)
    for what, name in (("holding", holding), ("approach", approach)):
        if name is not None and not isinstance(name, str):
            raise InputError(f"motion_query: {what} must be an object's name or None, got {describe(name)}")
    goals = _goals(world.arm, pose, seeds, rng, "motion_query")
    if holding is not None and (world.held is None or world.held[0] != holding):
        world.pick(holding, start)
    if approach is not None:
        world.allow_contact(approach)
    return MotionQuery(space_info(world, resolution), np.asarray(start, dtype=float), goals)
