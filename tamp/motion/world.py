"""The scene: an arm, obstacles, resting objects and the object it holds.

A ``World`` is what a problem file describes, edited as a plan runs (pick,
release). After every edit it builds a fresh ``Collider`` (tamp.motion.collide),
the checker planners see through its ``is_valid`` / ``first_invalid`` /
``uncertified`` methods. ``snapshot()`` gives its contents as an immutable,
hashable ``WorldState`` and ``World.from_state`` builds a world from one: a
caller that backtracks keeps states, never a world a failed motion changed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping

import numpy as np

from tamp.errors import InputError
from tamp.motion.arm import ArmSpec, end_effector, require_arm, wrap_angles
from tamp.motion.collide import Collider
from tamp.motion.shapes import Box, Contact, compose, relative, require_box
from tamp.motion.finite import describe, require_configuration, require_configurations, require_finite

__all__ = ["Box", "Contact", "HeldObject", "World", "WorldState"]

HeldObject = tuple[str, tuple[float, float], tuple[float, float, float]]  # name, size, grasp in the end-effector frame


@dataclass(frozen=True)
class WorldState:
    """Everything a ``World`` holds besides its arm, as a value (hashable, comparable)."""

    obstacles: tuple[tuple[str, Box], ...] = ()
    resting: tuple[tuple[str, Box], ...] = ()
    held: HeldObject | None = None
    allowed: frozenset[str] = frozenset()
    self_collision: bool = True


class World:
    """A planar arm among named boxes; the validity checker planners use.

    Obstacles and resting objects are fixed boxes; a held object moves
    rigidly with the end effector (its pose given in the end-effector frame).
    """

    periodic = True  # angles enter only through cos/sin: configurations need no wrapping

    def __init__(
        self,
        arm: ArmSpec,
        obstacles: Mapping[str, Box] | Iterable[Box] = (),
        *,
        self_collision: bool = True,
    ) -> None:
        require_arm("World", arm, "arm")
        if isinstance(obstacles, (str, bytes)) or not isinstance(obstacles, (Mapping, Iterable)):
            raise InputError(f"World: obstacles must be {{name: Box}} or a list of Boxes, got {describe(obstacles)}",
                             "e.g. {'wall': Box(center=(0, 1.7), size=(0.8, 1.0))}")
        self.arm = arm
        self.self_collision = self_collision
        self.obstacles: dict[str, Box] = {}
        self.resting: dict[str, Box] = {}
        self.held: HeldObject | None = None
        self.allowed: set[str] = set()  # resting objects the last link may touch (grasp or release)
        self._dof = arm.dof
        items = obstacles.items() if isinstance(obstacles, Mapping) else (
            (f"obstacle{i}", b) for i, b in enumerate(obstacles)
        )
        for name, box in items:
            require_box("World", f"obstacle {name!r}", box)
            self._check_free_name(name)
            self.obstacles[name] = box
        self._compile()

    # --- the scene as a value ------------------------------------------------

    def snapshot(self) -> WorldState:
        """The world's contents now; ``restore`` or ``from_state`` bring them back."""
        return WorldState(tuple(self.obstacles.items()), tuple(self.resting.items()), self.held,
                          frozenset(self.allowed), self.self_collision)

    def restore(self, state: WorldState) -> None:
        """Undo every edit since ``state`` was taken (one rebuild of the checker)."""
        if not isinstance(state, WorldState):
            raise InputError(f"World.restore: state must be a WorldState, got {describe(state)}",
                             "take one with world.snapshot()")
        for name, box in (*state.obstacles, *state.resting):
            require_box("World.restore", f"{name!r}", box)
        names = [n for n, _ in state.obstacles] + [n for n, _ in state.resting] + ([state.held[0]] if state.held else [])
        if len(set(names)) != len(names):
            raise InputError("a world state names one thing twice", hint=f"names: {sorted(names)}")
        unknown = sorted(set(state.allowed) - {n for n, _ in state.resting})
        if unknown:
            raise InputError(f"contact allowed with {unknown}, which are not resting objects")
        self.obstacles = dict(state.obstacles)
        self.resting = dict(state.resting)
        self.held = state.held
        self.allowed = set(state.allowed)
        self.self_collision = state.self_collision
        self._compile()

    @classmethod
    def from_state(cls, arm: ArmSpec, state: WorldState) -> "World":
        if not isinstance(state, WorldState):
            raise InputError(f"World.from_state: state must be a WorldState, got {describe(state)}",
                             "take one with world.snapshot()")
        world = cls(arm, dict(state.obstacles), self_collision=state.self_collision)
        world.restore(state)
        return world

    # --- scene edits -------------------------------------------------------

    def _check_free_name(self, name: str) -> None:
        taken = set(self.obstacles) | set(self.resting) | ({self.held[0]} if self.held else set())
        if name in taken:
            raise InputError(f"the scene already has something named {name!r}")

    def add_obstacle(self, name: str, box: Box) -> None:
        require_box("World.add_obstacle", "box", box)
        self._check_free_name(name)
        self.obstacles[name] = box
        self._compile()

    def place(self, name: str, box: Box) -> None:
        """Put an object at rest: an obstacle for the arm and what it holds."""
        require_box("World.place", "box", box)
        require_finite("World.place", box=(*box.center, *box.size, box.angle))
        self._check_free_name(name)
        self.resting[name] = box
        self._compile()

    def allow_contact(self, name: str) -> None:
        """Let the last link touch a resting object: the one about to be grasped or just released.

        Grasping puts the end effector inside the object, so without this the
        goal of an approach (and the start after a release) is in collision.
        The allowance holds for whole motions: choosing approach and retreat
        motions that do not sweep through the object is the caller's part.
        """
        if name not in self.resting:
            raise InputError(f"no resting object named {name!r}", hint=f"resting: {sorted(self.resting)}")
        self.allowed.add(name)
        self._compile()

    def forbid_contact(self, name: str) -> None:
        """Undo ``allow_contact``."""
        if name in self.allowed:
            self.allowed.discard(name)
            self._compile()

    def remove(self, name: str) -> Box:
        self.allowed.discard(name)
        for table in (self.resting, self.obstacles):
            if name in table:
                box = table.pop(name)
                self._compile()
                return box
        raise InputError(f"nothing named {name!r} in the scene", hint=f"known: {sorted(self.resting) + sorted(self.obstacles)}")

    def attach(self, name: str, size: tuple[float, float], grasp: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        """Hold an object rigidly; ``grasp`` is its pose (x, y, theta) in the end-effector frame."""
        require_finite("World.attach", size=size, grasp=grasp)
        if self.held is not None:
            raise InputError(f"the arm already holds {self.held[0]!r}", hint="detach it first")
        self._check_free_name(name)
        if np.shape(grasp) != (3,):
            raise InputError(f"World.attach: grasp must be 3 numbers (x, y, theta), got {describe(grasp)}",
                             "the held object's pose in the end-effector frame, e.g. (0.0, 0.0, 0.0)")
        if np.shape(size) != (2,):
            raise InputError(f"World.attach: size must be 2 numbers (w, h), got {describe(size)}", "e.g. (0.5, 0.5)")
        size = tuple(float(v) for v in size)
        if len(size) != 2 or min(size) <= 0:
            raise InputError(f"held object {name!r}: size must be two positive numbers, got {list(size)}")
        self.held = (name, size, tuple(float(v) for v in grasp))
        self._compile()

    def detach(self) -> str | None:
        name = self.held[0] if self.held else None
        self.held = None
        self._compile()
        return name

    def pick(self, name: str, q: np.ndarray) -> None:
        """Grasp a resting object where it is, with the arm at q."""
        require_configuration("World.pick", q, self._dof)  # before anything changes
        if name not in self.resting:
            raise InputError(f"no resting object named {name!r}", hint=f"resting: {sorted(self.resting)}")
        if self.held is not None:
            raise InputError(f"the arm already holds {self.held[0]!r}", hint="release it first")
        box = self.resting[name]
        ee = self.end_effector(q)
        x, y, _ = relative((box.center[0], box.center[1], box.angle), ee)  # the hand in the object's frame
        w, h = box.size
        if abs(x) > w / 2 + 1e-6 or abs(y) > h / 2 + 1e-6:  # a grasp is a hand inside the object (docs/motion.md)
            raise InputError(f"World.pick: the hand at ({ee[0]:.4g}, {ee[1]:.4g}) is not on {name!r} (a "
                             f"{w:g} x {h:g} box centered at ({box.center[0]:g}, {box.center[1]:g}))",
                             "move the arm to the object first (ik), or attach(name, size, grasp) to hold it at "
                             "an offset")
        self.resting.pop(name)
        self.allowed.discard(name)
        grasp = relative(ee, (box.center[0], box.center[1], box.angle))
        try:
            self.attach(name, box.size, grasp)
        except InputError:
            self.resting[name] = box
            self._compile()
            raise

    def release(self, q: np.ndarray) -> str:
        """Put the held object down where the arm at q holds it."""
        require_configuration("World.release", q, self._dof)
        if self.held is None:
            raise InputError("the arm holds nothing to release")
        name, size, grasp = self.held
        x, y, th = compose(self.end_effector(q), grasp)
        self.held = None
        self.resting[name] = Box((x, y), size, float(wrap_angles(th)))
        self.allowed.add(name)  # the arm is still inside it; see allow_contact
        self._compile()
        return name

    def end_effector(self, q: np.ndarray) -> tuple[float, float, float]:
        require_configuration("World.end_effector", q, self._dof)
        x, y, th = end_effector(self.arm, np.asarray(q, dtype=float))
        return float(x), float(y), float(th)

    def held_box(self, q: np.ndarray) -> Box | None:
        """Where the held object is with the arm at q."""
        require_configuration("World.held_box", q, self._dof)
        if self.held is None:
            return None
        name, size, grasp = self.held
        x, y, th = compose(self.end_effector(q), grasp)
        return Box((x, y), size, float(wrap_angles(th)))

    # --- the checker: rebuilt on every scene change ------------------------

    def _compile(self) -> None:
        fixed = [(f"obstacle {name!r}", box) for name, box in self.obstacles.items()]
        fixed += [(f"object {name!r}", box) for name, box in self.resting.items()]
        last = self.arm.dof - 1
        ignore = [(last, len(self.obstacles) + j) for j, name in enumerate(self.resting) if name in self.allowed]
        self._collider = Collider(self.arm, fixed, self.held, self.self_collision, ignore)

    def is_valid(self, q: np.ndarray) -> bool:
        """True when no part of the arm or its load touches anything."""
        require_configuration("World.is_valid", q, self._dof)
        return self._collider.is_valid(q)

    def trusted_is_valid(self, q: list[float]) -> bool:
        """``is_valid`` without the input check, for SpaceInfo's own configurations.

        A planner's configurations are made from a start and goals that were
        checked (``MotionQuery``, ``SpaceInfo.is_valid``) by finite arithmetic, so
        they are ``dof`` finite floats by construction: checking each again cost
        a quarter of a check (0.65 of 2.55 us at 2 links). Callers outside
        ``SpaceInfo`` use ``is_valid``, which refuses NaN and infinity.
        """
        return self._collider.free(q)

    @property
    def scalar_rows(self) -> int:
        """Up to this many rows, one-at-a-time checks beat a batch (the scene's measured crossover)."""
        return self._collider._scalar_rows

    def first_invalid(self, qs: np.ndarray) -> int:
        """Index of the first colliding row of qs, or -1 if all are free."""
        return self._collider.first_invalid(require_configurations("World.first_invalid", qs, self._dof))

    def uncertified(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray:
        """Rows around which freedom (within spacing/2 per joint) could not be proven.

        NaN would pass every overlap test and so "prove" anything free: refused here.
        """
        qs = require_configurations("World.uncertified", qs, self._dof)
        require_finite("World.uncertified", spacing=spacing)
        if not np.all(np.asarray(spacing) >= 0):
            raise InputError(f"World.uncertified: spacing must be finite numbers >= 0, got {describe(spacing)}",
                             "a spacing is the width of the box around each row (per joint)")
        return self._collider.uncertified(qs, spacing)

    def trusted_uncertified(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray:
        """``uncertified`` without the input checks, for SpaceInfo's own rows (see ``trusted_is_valid``):
        the checks cost 10-25 us of a 20-100 us call, made one to three times per certified path."""
        return self._collider.uncertified(qs, spacing)

    def contacts(self, q: np.ndarray) -> list[Contact]:
        require_configuration("World.contacts", q, self._dof)
        return self._collider.contacts(q)

    def first_contact(self, q: np.ndarray) -> Contact | None:
        require_configuration("World.first_contact", q, self._dof)
        return self._collider.first_contact(q)

    def why(self, q: np.ndarray) -> str:
        """A sentence for failure messages: what collides at q, or '' if nothing."""
        require_configuration("World.why", q, self._dof)
        return self._collider.why(q)
