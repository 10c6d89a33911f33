"""From a scene to a motion query: "go from A to the IK solutions of pose P holding O".

This is the seam the task level uses: it maps problem YAML to an
``ArmSpec``, a ``World`` and poses, and calls these.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from tamp.errors import InputError
from tamp.motion.arm import ArmSpec, ik
from tamp.motion.planners.base import MotionQuery
from tamp.motion.space import JointSpace
from tamp.motion.spaceinfo import DEFAULT_RESOLUTION, SpaceInfo
from tamp.motion.world import Box, World
from tamp.motion.finite import require_count, require_finite

__all__ = ["build_world", "space_info", "goal_configurations", "motion_query"]


def build_world(
    arm: ArmSpec,
    obstacles: Mapping[str, Box] | None = None,
    resting: Mapping[str, Box] | None = None,
    *,
    self_collision: bool = True,
) -> World:
    """A world with named obstacles and resting objects."""
    world = World(arm, obstacles or {}, self_collision=self_collision)
    for name, box in (resting or {}).items():
        world.place(name, box)
    return world


def space_info(world: World, resolution: float = DEFAULT_RESOLUTION) -> SpaceInfo:
    """The arm's joint space with the world as its validity checker."""
    return SpaceInfo(JointSpace.for_arm(world.arm), world, resolution)


def goal_configurations(arm: ArmSpec, pose: tuple[float, ...], *, seeds: int = 32,
                        rng: np.random.Generator | None = None) -> np.ndarray:
    """Every IK solution of an end-effector pose (x, y) or (x, y, theta), as rows."""
    require_finite("goal_configurations", pose=pose)
    require_count("goal_configurations", seeds=seeds)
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
    require_finite("motion_query", start=start, pose=pose)
    goals = goal_configurations(world.arm, pose, seeds=seeds, rng=rng)
    if holding is not None and (world.held is None or world.held[0] != holding):
        world.pick(holding, start)
    if approach is not None:
        world.allow_contact(approach)
    return MotionQuery(space_info(world, resolution), np.asarray(start, dtype=float), goals)
