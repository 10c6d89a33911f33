"""C-space occupancy images: which configurations of the first two joints collide.

A grid of G x G configurations over the unrolled torus [-pi, pi)^2 of joints
0 and 1 (the other joints fixed at the motion's start: a 2-D slice). Each
moving part (a link, the held object) is tested against each fixed box (an
obstacle, a resting object) once and the boolean grid cached: obstacles
never move and resting objects come back to the same slots, so a motion's
image is mostly an OR of cached grids. The geometry is the independent
checker's numpy one (``tamp.refine.checkgeom``), vectorised over the grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from tamp.refine.checkgeom import DEPTH, arm_poses

if TYPE_CHECKING:
    from tamp.motion import ArmSpec, Box

__all__ = ["ArmShape", "BoxShape", "CSpaceGrid", "DEFAULT_SIZE", "to_pixels"]

DEFAULT_SIZE = 64
TWO_PI = 2.0 * math.pi


class ArmShape(NamedTuple):
    """What the images need of an arm (an ``ArmSpec``), as plain data.

    The recorder sends the recording's child this, not the ``ArmSpec``:
    unpickling one imports ``tamp.motion``, whose package imports every
    planner and python-fcl (~45 ms of the child's CPU for nothing: the
    images use the checker's geometry).
    """

    lengths: tuple[float, ...]
    widths: tuple[float, ...]
    base: tuple[float, float, float]
    limits: tuple

    @property
    def dof(self) -> int:
        return len(self.lengths)

    @classmethod
    def of(cls, arm: Any) -> "ArmShape":
        return cls(tuple(arm.lengths), tuple(arm.widths), tuple(arm.base), tuple(arm.limits))


class BoxShape(NamedTuple):
    """A fixed box (a ``Box``) as plain data, for the same reason."""

    center: tuple[float, float]
    size: tuple[float, float]
    angle: float

    @classmethod
    def of(cls, box: Any) -> "BoxShape":
        return cls(box.center, box.size, box.angle)


def fixed_joints(dof: int) -> str:
    """The joints a 2-D slice keeps fixed, in words."""
    return "joint 2" if dof == 3 else f"joints 2-{dof - 1}"


def to_pixels(q: np.ndarray, size: int) -> np.ndarray:
    """Joint angles (..., 2) of joints 0 and 1 -> pixel coordinates of the image (x: joint 0, y: joint 1)."""
    return (np.asarray(q, dtype=float) + math.pi) * (size / TWO_PI)


class CSpaceGrid:
    """Occupancy images of one arm, with per (part, box) grids cached across motions."""

    def __init__(self, arm: "ArmSpec | ArmShape", size: int = DEFAULT_SIZE) -> None:
        self.arm = arm
        self.size = size
        a = -math.pi + (np.arange(size) + 0.5) * (TWO_PI / size)
        q1, q0 = np.meshgrid(a, a, indexing="ij")  # row = joint 1, column = joint 0
        self._q01 = np.stack((q0.ravel(), q1.ravel()), axis=-1)
        self._poses: dict[tuple, _Part] = {}
        self._fk: dict[tuple, tuple] = {}  # slice -> (ArmPoses, cos and sin of the end effector's angle)
        self._hits: dict[tuple, np.ndarray] = {}
        self.computed = 0  # (part, box) grids computed, for the cost report
        self.reused = 0

    def label(self) -> str:
        what = "joints 0 (x) and 1 (y, downwards) over [-pi, pi)^2"
        if self.arm.dof > 2:
            what = (f"a 2-D slice through the start over joints 0 (x) and 1 (y, downwards), "
                    f"{fixed_joints(self.arm.dof)} fixed (the path leaves the slice where those move)")
        return f"C-space: {what}; {self.size}x{self.size} px, dark = in collision"

    def occupancy(self, q_start, fixed: "list[tuple[str, Box | BoxShape]]", held: tuple | None = None,
                  allowed: frozenset[str] = frozenset(), self_collision: bool = True) -> np.ndarray:
        """A (size, size) bool image, True where the configuration collides.

        ``held`` is (name, size, grasp in the end-effector frame); the last
        link may touch the ``allowed`` fixed boxes.
        """
        n = self.arm.dof
        if n < 2:
            return np.zeros((self.size, self.size), dtype=bool)
        rest = tuple(float(v) for v in np.asarray(q_start, dtype=float)[2:])
        parts = [self._link_key(i, rest) for i in range(n)]
        if held is not None:
            parts.append(("held", tuple(held[1]), tuple(float(v) for v in held[2]), rest))
        occ = np.zeros(len(self._q01), dtype=bool)
        for p, key in enumerate(parts):
            for label, box in fixed:
                if p == n - 1 and label in allowed:
                    continue
                occ |= self._hit(key, rest, box)
        if self_collision:
            pairs = [(i, j) for i in range(n) for j in range(i + 2, n)]
            if held is not None:
                pairs += [(i, n) for i in range(n - 1)]
            for i, j in pairs:
                occ |= self._self_hit(parts[i], parts[j], rest)
        return occ.reshape(self.size, self.size)

    # --- cached pieces ------------------------------------------------------------

    def _link_key(self, i: int, rest: tuple[float, ...]) -> tuple:
        """Link i depends on joints 0..i only: links 0 and 1 are the same in every slice."""
        return ("link", i, rest[: max(0, i - 1)])

    def _pose(self, key: tuple, rest: tuple[float, ...]) -> "_Part":
        """One part over the grid: its centres, the cosine and sine of its angle (float32), its half size."""
        got = self._poses.get(key)
        if got is not None:
            return got
        poses, ee_cos, ee_sin = self._arm(rest)
        if key[0] == "link":
            i = key[1]
            half = np.array([self.arm.lengths[i] / 2.0, self.arm.widths[i] / 2.0])
            centers, angles = poses.link_xy[:, i], poses.link_th[:, i]
        else:  # the held object: its grasp composed with the end effector's pose
            _, size, (gx, gy, gth), _ = key
            half = np.asarray(size, dtype=float) / 2.0
            ex, ey, eth = poses.ee[:, 0], poses.ee[:, 1], poses.ee[:, 2]
            c, s = ee_cos, ee_sin
            centers = np.stack((ex + c * gx - s * gy, ey + s * gx + c * gy), axis=-1)
            angles = eth + gth
        got = _Part(centers[:, 0].astype(np.float32), centers[:, 1].astype(np.float32),
                    np.cos(angles).astype(np.float32), np.sin(angles).astype(np.float32),
                    float(np.hypot(*half)), float(half[0]), float(half[1]))
        self._poses[key] = got
        return got

    def _arm(self, rest: tuple[float, ...]) -> tuple:
        """Forward kinematics over the grid for one slice (one for every motion of a 2-link arm)."""
        got = self._fk.get(rest)
        if got is None:
            qs = np.concatenate((self._q01, np.broadcast_to(np.asarray(rest, dtype=float),
                                                            (len(self._q01), len(rest)))), axis=1)
            poses = arm_poses(self.arm, qs)
            got = (poses, np.cos(poses.ee[:, 2]), np.sin(poses.ee[:, 2]))  # what every grasp composes with
            if len(self._fk) > 64:
                self._fk.clear()
            self._fk[rest] = got
        return got

    def _hit(self, key: tuple, rest: tuple[float, ...], box: "Box | BoxShape") -> np.ndarray:
        bkey = (key, box.center, box.size, box.angle)
        hit = self._hits.get(bkey)
        if hit is None:
            self.computed += 1
            part = self._pose(key, rest)
            c, s = math.cos(box.angle), math.sin(box.angle)
            fixed = _Part(np.float32(box.center[0]), np.float32(box.center[1]), np.float32(c), np.float32(s),
                          math.hypot(*box.size) / 2.0, box.size[0] / 2.0, box.size[1] / 2.0)
            hit = _overlap(part, fixed)
            self._hits[bkey] = hit
        else:
            self.reused += 1
        return hit

    def _self_hit(self, ka: tuple, kb: tuple, rest: tuple[float, ...]) -> np.ndarray:
        skey = ("self", ka, kb)
        hit = self._hits.get(skey)
        if hit is None:
            self.computed += 1
            hit = _overlap(self._pose(ka, rest), self._pose(kb, rest))
            self._hits[skey] = hit
        else:
            self.reused += 1
        return hit


@dataclass(frozen=True)
class _Part:
    """A rectangle over the grid's rows (or one fixed box): centre, cos and sin of its angle, half size."""

    x: np.ndarray
    y: np.ndarray
    c: np.ndarray
    s: np.ndarray
    radius: float  # of its bounding circle
    hx: float
    hy: float


def _overlap(a: _Part, b: _Part) -> np.ndarray:
    """Rectangles a and b overlap deeper than DEPTH, row by row: the separating-axis test in closed form.

    On each of the four edge normals the projections of two centred
    rectangles are intervals of half-widths ra and rb around their centres;
    the axis separates them when the centres are further apart than
    ra + rb (the checker's corner projections, with no corners built). Only
    rows whose bounding circles meet are tested.
    """
    dx, dy = b.x - a.x, b.y - a.y
    reach = a.radius + b.radius + 1e-6
    hit = np.zeros(np.broadcast(dx, dy).shape, dtype=bool)
    near = np.flatnonzero(dx * dx + dy * dy <= reach * reach)
    if not near.size:
        return hit
    dx, dy = dx[near], dy[near]
    ac, as_ = (a.c[near], a.s[near]) if np.ndim(a.c) else (a.c, a.s)
    bc, bs = (b.c[near], b.s[near]) if np.ndim(b.c) else (b.c, b.s)
    cd = np.abs(ac * bc + as_ * bs)  # |cos(tha - thb)|
    sd = np.abs(as_ * bc - ac * bs)  # |sin(tha - thb)|
    depth = a.hx + b.hx * cd + b.hy * sd - np.abs(dx * ac + dy * as_)  # a's x axis
    depth = np.minimum(depth, a.hy + b.hx * sd + b.hy * cd - np.abs(dy * ac - dx * as_))  # a's y axis
    depth = np.minimum(depth, b.hx + a.hx * cd + a.hy * sd - np.abs(dx * bc + dy * bs))  # b's x axis
    depth = np.minimum(depth, b.hy + a.hx * sd + a.hy * cd - np.abs(dy * bc - dx * bs))  # b's y axis
    hit[near] = depth > DEPTH
    return hit
