"""Fixtures for the motion tests: the report's scene and an independent path re-check."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tamp.motion import World
from tamp.motion.scenes import report_world


def _fine_path_ok(world: World, path: np.ndarray, resolution: float) -> bool:
    """Every configuration at ``resolution`` along every segment is free and inside the limits.

    Uses ``World.contacts`` (bounding boxes + FCL), not the planners' motion
    validator, its batching or its certification. Continuous joints move the
    short way round; bounded ones never wrap.
    """
    continuous = np.array([lim is None for lim in world.arm.limits])
    for a, b in zip(path[:-1], path[1:]):
        d = b - a
        d = np.where(continuous, (d + math.pi) % (2 * math.pi) - math.pi, d)
        n = max(1, math.ceil(np.max(np.abs(d)) / resolution))
        for t in np.linspace(0.0, 1.0, n + 1):
            q = a + t * d
            for qi, lim in zip(q, world.arm.limits):
                if lim is not None and not lim[0] - 1e-9 <= qi <= lim[1] + 1e-9:
                    return False
            if world.contacts(q):
                return False
    return True


@pytest.fixture
def world() -> World:
    return report_world()


@pytest.fixture
def fine_path_ok():
    return _fine_path_ok
