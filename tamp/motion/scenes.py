"""Ready-made scenes: the seed report's problem, used by the benchmark and the tests."""

from __future__ import annotations

import math

import numpy as np

from tamp.motion.arm import ArmSpec
from tamp.motion.world import Box, World

__all__ = ["report_world", "REPORT_START", "REPORT_GOAL"]

REPORT_START = np.array([0.0, 0.0])  # end effector at (2, 0)
REPORT_GOAL = np.array([-math.pi, 0.0])  # end effector at (-2, 0); -pi is OMPL's representative of pi


def report_world() -> World:
    """Two links of 1.0 (width 0.1) holding a 0.5 square at the end effector.

    A 1.2 x 1.2 box above and one below the base block both straight swings of the
    extended arm, so the elbow must fold to carry the block across.
    """
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = World(arm, {"top": Box((0.0, 1.7), (1.2, 1.2)), "bottom": Box((0.0, -1.7), (1.2, 1.2))})
    world.attach("block", (0.5, 0.5))
    return world
