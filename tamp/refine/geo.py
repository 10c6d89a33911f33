"""The geometric state carried from motion to motion, as a value.

Where the arm is, what it holds and where every object rests: a failed
motion cannot change it, so backtracking just keeps the state it had. The
``Geometry`` of a scene turns a state into the ``World`` a planner checks
against, built once per distinct state and cached.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from tamp.motion import World, end_effector, goal_configurations
from tamp.motion.shapes import compose, relative
from tamp.motion.world import WorldState
from tamp.refine.model import Placement, Pose, Scene

Grasp = tuple[float, float, float]  # the held object's pose in the end-effector frame


@dataclass(frozen=True)
class GeoState:
    """The geometric state between motions: a value (hashable, never mutated) so states can key caches."""

    q: tuple[float, ...]  # the arm's configuration
    placed: tuple[tuple[str, Placement], ...]  # resting objects, sorted by name
    held: tuple[str, Grasp] | None = None
    released: str | None = None  # just put down: the hand is still inside it

    @classmethod
    def initial(cls, scene: Scene) -> "GeoState":
        return cls(tuple(float(v) for v in scene.start), tuple(sorted(scene.initial.items())))

    def placement(self, name: str) -> Placement | None:
        return dict(self.placed).get(name)

    def occupied(self, location: str) -> dict[int, str]:
        """Slot index -> the object resting on it, at one location."""
        return {p.slot: n for n, p in self.placed if p.location == location}

    def picked(self, name: str, q: tuple[float, ...], grasp: Grasp) -> "GeoState":
        return GeoState(q, tuple((n, p) for n, p in self.placed if n != name), (name, grasp), None)

    def put(self, q: tuple[float, ...], placement: Placement) -> "GeoState":
        assert self.held is not None
        name = self.held[0]
        placed = tuple(sorted((*self.placed, (name, placement))))
        return GeoState(q, placed, None, name)

    def moved(self, q: tuple[float, ...]) -> "GeoState":
        return replace(self, q=q, released=None)

    def key(self) -> tuple:
        """What a motion from this state depends on (exact floats: seeds derive from it)."""
        return (self.q, self.placed, self.held, self.released)


class Geometry:
    """A scene's arm and obstacles, worlds per state and IK per pose, cached."""

    def __init__(self, scene: Scene, max_worlds: int = 512) -> None:
        self.scene = scene
        self.arm = scene.arm
        self._worlds: dict[tuple, World] = {}
        self._ik: dict[Pose, np.ndarray] = {}
        self._max = max_worlds
        self._obstacles = tuple(scene.obstacles.items())

    def world(self, geo: GeoState, allow: frozenset[str] = frozenset()) -> World:
        """The world a motion from ``geo`` plans in; the last link may touch ``allow`` objects."""
        held = None
        if geo.held is not None:
            name, grasp = geo.held
            held = (name, self.scene.objects[name].size, grasp)
        allowed = frozenset(a for a in allow | ({geo.released} if geo.released else set()) if a is not None)
        key = (geo.placed, held, allowed)
        world = self._worlds.get(key)
        if world is None:
            resting = tuple((n, p.box(self.scene.objects[n].size)) for n, p in geo.placed)
            world = World.from_state(self.arm, WorldState(self._obstacles, resting, held, allowed))
            if len(self._worlds) >= self._max:
                self._worlds.pop(next(iter(self._worlds)))
            self._worlds[key] = world
        return world

    def obstacles_only(self, held: tuple | None) -> World:
        """Just the fixed obstacles (and the held object): to tell static failures from state-dependent ones."""
        key = ("obstacles-only", held)
        world = self._worlds.get(key)
        if world is None:
            world = World.from_state(self.arm, WorldState(self._obstacles, (), held, frozenset()))
            self._worlds[key] = world
        return world

    def goals(self, pose: Pose) -> np.ndarray:
        """Every IK solution of a pose, as rows (deterministic: a fixed seed lattice)."""
        g = self._ik.get(pose)
        if g is None:
            g = goal_configurations(self.arm, pose)
            self._ik[pose] = g
        return g

    def end_effector(self, q) -> tuple[float, float, float]:
        x, y, th = end_effector(self.arm, np.asarray(q, dtype=float))
        return float(x), float(y), float(th)

    def grasp_of(self, q, placement: Placement) -> Grasp:
        return relative(self.end_effector(q), placement.pose)

    def released_pose(self, q, grasp: Grasp) -> tuple[float, float, float]:
        x, y, th = compose(self.end_effector(q), grasp)
        return x, y, math.remainder(th, 2 * math.pi)
