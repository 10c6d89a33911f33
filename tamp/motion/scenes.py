"""Ready-made scenes: the seed report's problem and the benchmark's scaling scenes.

Every scene is fixed (obstacles from a fixed seed), so the benchmark and the
tests plan the same problems. ``SCENES[name]()`` gives a ``Scene``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from tamp.motion.arm import ArmSpec
from tamp.motion.world import Box, World

__all__ = ["report_world", "REPORT_START", "REPORT_GOAL", "Scene", "SCENES", "clutter_world", "narrow_world"]

REPORT_START = np.array([0.0, 0.0])  # end effector at (2, 0)
REPORT_GOAL = np.array([-math.pi, 0.0])  # end effector at (-2, 0); -pi is OMPL's representative of pi


@dataclass(frozen=True)
class Scene:
    """A world, a start and a goal configuration, and what they are in words."""

    name: str
    world: World
    start: np.ndarray
    goal: np.ndarray
    about: str

    @property
    def links(self) -> int:
        return self.world.arm.dof

    @property
    def boxes(self) -> int:
        return len(self.world.obstacles)


def report_world() -> World:
    """Two links of 1.0 (width 0.1) holding a 0.5 square at the end effector.

    A 1.2 x 1.2 box above and one below the base block both straight swings of the
    extended arm, so the elbow must fold to carry the block across.
    """
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = World(arm, {"top": Box((0.0, 1.7), (1.2, 1.2)), "bottom": Box((0.0, -1.7), (1.2, 1.2))})
    world.attach("block", (0.5, 0.5))
    return world


def narrow_world(gap: float = 0.15, x: float = -1.8, thickness: float = 0.05) -> World:
    """Two links of 1.0 (width 0.1); a wall at ``x`` with a ``gap`` around y = 0.

    The goal (pi, 0) puts the forearm through the gap (1.5 x the link width by
    default), 0.2 beyond the wall: the arm must thread the forearm in at up to
    about 26 degrees off the wall's normal, a narrow passage of C-space.
    """
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    half = gap / 2
    return World(arm, {"wall-up": Box((x, (half + 2.5) / 2), (thickness, 2.5 - half)),
                       "wall-down": Box((x, -(half + 2.5) / 2), (thickness, 2.5 - half))})


def clutter_world(links: int, boxes: int, seed: int) -> World:
    """``links`` links of 2 / links each (total reach 2) among ``boxes`` random boxes.

    Widths are 0.1, at most a quarter of the link length (0.05 for 10 links).

    Boxes: sides uniform in [0.2, 0.5], angle uniform, centers uniform in the
    annulus 0.5 <= r <= 2.1 around the base, drawn from ``seed``; a box that
    touches the arm at the start (straight along +x) or the goal (straight
    along -x) is drawn again.
    """
    arm = ArmSpec(tuple(2.0 / links for _ in range(links)), tuple(min(0.1, 0.5 / links) for _ in range(links)))
    rng = np.random.default_rng(seed)
    start, goal = _straight(links, 0.0), _straight(links, -math.pi)
    probe = World(arm)
    kept: dict[str, Box] = {}
    while len(kept) < boxes:
        r, phi = rng.uniform(0.5, 2.1), rng.uniform(-math.pi, math.pi)
        box = Box((r * math.cos(phi), r * math.sin(phi)), tuple(rng.uniform(0.2, 0.5, 2)), rng.uniform(-math.pi, math.pi))
        name = f"box{len(kept)}"
        probe.add_obstacle(name, box)
        if probe.is_valid(start) and probe.is_valid(goal):
            kept[name] = box
        else:
            probe.remove(name)
    return World(arm, kept)


def _straight(links: int, angle: float) -> np.ndarray:
    q = np.zeros(links)
    q[0] = angle
    return q


def _report() -> Scene:
    return Scene("report", report_world(), REPORT_START.copy(), REPORT_GOAL.copy(),
                 "2 links holding a 0.5 block, boxes above and below: (0, 0) -> (pi, 0)")


def _narrow() -> Scene:
    return Scene("narrow", narrow_world(), REPORT_START.copy(), REPORT_GOAL.copy(),
                 "2 links, forearm through a 0.15 gap in a wall at x = -1.8: (0, 0) -> (pi, 0)")


def _clutter(links: int, boxes: int, seed: int) -> Callable[[], Scene]:
    def build() -> Scene:
        return Scene(f"clutter-{links}" + ("-dense" if boxes > 8 else ""), clutter_world(links, boxes, seed),
                     _straight(links, 0.0), _straight(links, -math.pi),
                     f"{links} links among {boxes} random boxes (seed {seed}): straight +x -> straight -x")
    return build


SCENES: dict[str, Callable[[], Scene]] = {
    "report": _report,
    "narrow": _narrow,
    "clutter-3": _clutter(3, 8, 3),
    "clutter-6": _clutter(6, 8, 6),
    "clutter-6-dense": _clutter(6, 16, 16),
    "clutter-10": _clutter(10, 8, 10),
}
