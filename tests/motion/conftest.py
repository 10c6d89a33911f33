"""Fixtures for the motion tests: the report's scene and an independent path re-check."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tamp.motion import World
from tamp.motion.scenes import report_world


def _fine_path_ok(world: World, path: np.ndarray, resolution: float, wrap: bool = True) -> bool:
    """Every configuration at ``resolution`` along every segment is free.

    Uses ``World.contacts`` (bounding boxes + FCL), not the planners' motion
    validator, its batching or its certification.
    """
    for a, b in zip(path[:-1], path[1:]):
        d = b - a
        if wrap:
            d = (d + math.pi) % (2 * math.pi) - math.pi
        n = max(1, math.ceil(np.max(np.abs(d)) / resolution))
        for t in np.linspace(0.0, 1.0, n + 1):
            if world.contacts(a + t * d):
                return False
    return True


@pytest.fixture
def world() -> World:
    return report_world()


@pytest.fixture
def fine_path_ok():
    return _fine_path_ok
