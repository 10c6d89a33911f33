"""Motion level: a planar N-link arm among boxes, its joint space, and the RRT family.

Typical use::

    arm = ArmSpec(lengths=(1.0, 1.0), widths=(0.1, 0.1))
    world = World(arm, {"wall": Box(center=(0, 1.7), size=(0.8, 1.0))})
    world.attach("goat", size=(0.5, 0.5))
    query = motion_query(world, start=np.zeros(2), pose=(-2.0, 0.0))
    result = make_planner("rrt-connect").plan(query, Budget(max_iterations=5000), np.random.default_rng(0))
    if result: result.path
"""

from tamp.motion.arm import ArmSpec, end_effector, fk, ik, reach
from tamp.motion.planners import PLANNERS, Budget, MotionQuery, MotionResult, Status, make_planner
from tamp.motion.query import build_world, goal_configurations, motion_query, space_info
from tamp.motion.smooth import shortcut
from tamp.motion.space import JointSpace
from tamp.motion.spaceinfo import DEFAULT_RESOLUTION, SpaceInfo
from tamp.motion.world import Box, Contact, World

__all__ = [
    "ArmSpec", "Box", "Budget", "Contact", "DEFAULT_RESOLUTION", "JointSpace", "MotionQuery", "MotionResult",
    "PLANNERS", "SpaceInfo", "Status", "World", "build_world", "end_effector", "fk", "goal_configurations", "ik",
    "make_planner", "motion_query", "reach", "shortcut", "space_info",
]
