"""The solution checker's own geometry: forward kinematics, rectangles, separating axes.

Written apart from ``tamp.motion`` on purpose (it shares no code with the
planner's collider): rectangles are four corners, and two of them overlap
when their projections overlap on each of the four edge normals. Everything
is vectorised over rows of configurations, so a whole motion's samples are a
handful of array operations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # annotations only: the recording's child draws with this module without importing tamp.motion
    from tamp.motion import ArmSpec, Box

TWO_PI = 2.0 * math.pi
DEPTH = 1e-9  # overlap (along every axis) beyond which two boxes collide: touching is not a collision

Pose3 = tuple[float, float, float]


def wrap(a: np.ndarray | float) -> np.ndarray:
    """Angles to [-pi, pi)."""
    return (np.asarray(a, dtype=float) + math.pi) % TWO_PI - math.pi


def angle_close(a: float, b: float, tol: float) -> bool:
    """Two angles equal modulo 2 pi (within tol)."""
    return abs(float(wrap(a - b))) <= tol


def compose(frame: Pose3, local: Pose3) -> Pose3:
    """The pose ``local`` (given in ``frame``) in the world."""
    x, y, th = frame
    lx, ly, lth = local
    c, s = math.cos(th), math.sin(th)
    return x + c * lx - s * ly, y + s * lx + c * ly, th + lth


def relative(frame: Pose3, pose: Pose3) -> Pose3:
    """The world pose ``pose`` seen from ``frame`` (the inverse of compose)."""
    x, y, th = frame
    c, s = math.cos(th), math.sin(th)
    dx, dy = pose[0] - x, pose[1] - y
    return c * dx + s * dy, -s * dx + c * dy, pose[2] - th


@dataclass(frozen=True)
class ArmPoses:
    """Where every link is, and the end effector, for rows of configurations.

    ``link_xy[k, i]`` is link i's box center, ``link_th[k, i]`` its angle;
    ``ee[k]`` is (x, y, theta) of the tip of the last link.
    """

    link_xy: np.ndarray  # (K, N, 2)
    link_th: np.ndarray  # (K, N)
    ee: np.ndarray  # (K, 3)


def arm_poses(arm: ArmSpec, qs: np.ndarray) -> ArmPoses:
    """Forward kinematics: joint i sits at the tip of link i-1, turned by the cumulative angle."""
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    bx, by, bth = arm.base
    lengths = np.asarray(arm.lengths, dtype=float)
    th = bth + np.cumsum(qs, axis=1)  # (K, N) absolute link angles
    dx, dy = lengths * np.cos(th), lengths * np.sin(th)  # each link's vector
    tx, ty = np.cumsum(dx, axis=1), np.cumsum(dy, axis=1)  # tips, relative to the base
    link_xy = np.stack((bx + tx - 0.5 * dx, by + ty - 0.5 * dy), axis=-1)
    ee = np.stack((bx + tx[:, -1], by + ty[:, -1], th[:, -1]), axis=-1)
    return ArmPoses(link_xy, th, ee)


def end_effector(arm: ArmSpec, q: np.ndarray) -> Pose3:
    """End-effector pose (x, y, theta unwrapped) of one configuration."""
    x, y, th = arm_poses(arm, q).ee[0]
    return float(x), float(y), float(th)


def corners(center: np.ndarray, angle: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The four corners (..., 4, 2) of rectangles given center (..., 2), angle (...), half size (..., 2)."""
    c, s = np.cos(angle), np.sin(angle)
    u = np.stack((c, s), axis=-1)[..., None, :]  # (..., 1, 2) the box's x axis
    v = np.stack((-s, c), axis=-1)[..., None, :]
    signs = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
    hx = half[..., 0, None, None] * signs[:, :1]
    hy = half[..., 1, None, None] * signs[:, 1:]
    return center[..., None, :] + hx * u + hy * v


def edge_normals(quad: np.ndarray) -> np.ndarray:
    """The two unit edge normals (..., 2, 2) of rectangles given by their corners."""
    e1 = quad[..., 1, :] - quad[..., 0, :]
    e2 = quad[..., 3, :] - quad[..., 0, :]
    axes = np.stack((e1, e2), axis=-2)
    return axes / np.linalg.norm(axes, axis=-1, keepdims=True)


def overlap_depth(a: np.ndarray, b: np.ndarray, b_axes: np.ndarray | None = None,
                  b_lohi: np.ndarray | None = None) -> np.ndarray:
    """Separating-axis test of broadcast rectangles a, b (..., 4, 2): the smallest overlap of their projections.

    Negative or zero means a separating axis exists (or they only touch).
    ``b_axes`` (``edge_normals(b)``) and ``b_lohi`` (b's extent on them, from
    ``extent``) may be given when b is fixed: the same values, computed once.
    """
    na = edge_normals(a)
    nb = edge_normals(b) if b_axes is None else b_axes
    na_, nb_ = np.broadcast_arrays(na, nb)
    axes = np.concatenate((na_, nb_), axis=-2)[..., :, None, :]
    pa = axes[..., 0] * a[..., None, :, 0] + axes[..., 1] * a[..., None, :, 1]  # (..., axis, corner)
    if b_lohi is None:
        pb = axes[..., 0] * b[..., None, :, 0] + axes[..., 1] * b[..., None, :, 1]
        lo = np.maximum(_min4(pa), _min4(pb))
        hi = np.minimum(_max4(pa), _max4(pb))
    else:  # b's extent on its own two axes is given; on a's two it is projected here
        ab = na_[..., :, None, :]
        pb = ab[..., 0] * b[..., None, :, 0] + ab[..., 1] * b[..., None, :, 1]  # (..., 2 axes, corner)
        lo_b, hi_b = np.broadcast_arrays(b_lohi[..., 0, :], b_lohi[..., 1, :])
        lo = np.maximum(_min4(pa), np.concatenate((_min4(pb), lo_b), axis=-1))
        hi = np.minimum(_max4(pa), np.concatenate((_max4(pb), hi_b), axis=-1))
    gap = hi - lo  # (..., 4 axes)
    return np.minimum(np.minimum(gap[..., 0], gap[..., 1]), np.minimum(gap[..., 2], gap[..., 3]))


def extent(quad: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Rectangles' (..., 4, 2) lowest and highest projections (..., 2, 2 axes) on their axes (..., 2, 2)."""
    ax = axes[..., :, None, :]
    p = ax[..., 0] * quad[..., None, :, 0] + ax[..., 1] * quad[..., None, :, 1]
    return np.stack((_min4(p), _max4(p)), axis=-2)


def _min4(p: np.ndarray) -> np.ndarray:
    """Minimum over a last axis of 4 (written out: numpy's reductions over tiny axes are slow)."""
    return np.minimum(np.minimum(p[..., 0], p[..., 1]), np.minimum(p[..., 2], p[..., 3]))


def _max4(p: np.ndarray) -> np.ndarray:
    return np.maximum(np.maximum(p[..., 0], p[..., 1]), np.maximum(p[..., 2], p[..., 3]))


def box_quad(box: Box) -> np.ndarray:
    """Corners (4, 2) of a scene box."""
    return corners(np.asarray(box.center, dtype=float), np.asarray(box.angle, dtype=float),
                   np.asarray(box.size, dtype=float) / 2.0)


def _box_geometry(box: Box) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A fixed box's corners, edge normals and extent on them: what ``overlap_depth`` needs of it."""
    quad = box_quad(box)
    axes = edge_normals(quad)
    return quad, axes, extent(quad, axes)


def boxes_overlap(a: Box, b: Box) -> bool:
    """Two boxes overlap by more than touching."""
    return bool(overlap_depth(box_quad(a), box_quad(b)) > DEPTH)


@dataclass(frozen=True)
class Fixed:
    """A labelled box that does not move during a motion (an obstacle or a resting object)."""

    label: str
    box: Box


@dataclass(frozen=True)
class Held:
    """The object moving with the end effector: its grasp pose in the end-effector frame."""

    name: str
    size: tuple[float, float]
    grasp: Pose3


@dataclass(frozen=True)
class Hit:
    """The first colliding sample of a batch and which two parts overlap there."""

    row: int
    part: str
    other: str
    depth: float


class SceneGeometry:
    """One state of the scene for a motion: fixed boxes, what is held, allowed contacts.

    ``allowed`` holds labels of fixed boxes the last link may touch (an
    object about to be grasped, or one just released).
    """

    def __init__(self, arm: ArmSpec, fixed: list[Fixed], held: Held | None, allowed: frozenset[str],
                 boxes: dict[Box, tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None) -> None:
        """``boxes``: a cache of each box's corners, edge normals and extent on them, kept by the caller
        across the motions of one solution (the obstacles are the same in every one)."""
        self.arm = arm
        self.fixed = fixed
        self.held = held
        n = arm.dof
        self.labels = [f"link {i}" for i in range(n)] + ([f"held {held.name!r}"] if held else [])
        self._half = np.array([(length / 2.0, width / 2.0) for length, width in zip(arm.lengths, arm.widths)]
                              + ([(held.size[0] / 2.0, held.size[1] / 2.0)] if held else []))
        boxes = {} if boxes is None else boxes
        geo = [boxes[f.box] if f.box in boxes else boxes.setdefault(f.box, _box_geometry(f.box)) for f in fixed]
        self._fixed_quads = np.stack([g[0] for g in geo]) if fixed else np.zeros((0, 4, 2))
        self._fixed_axes = np.stack([g[1] for g in geo]) if fixed else np.zeros((0, 2, 2))
        self._fixed_lohi = np.stack([g[2] for g in geo]) if fixed else np.zeros((0, 2, 2))
        self._fixed_xy = np.array([f.box.center for f in fixed], dtype=float).reshape(-1, 2)
        self._fixed_r = np.array([math.hypot(*f.box.size) / 2.0 for f in fixed])
        self._part_r = np.hypot(self._half[:, 0], self._half[:, 1])
        keep = np.ones((len(self.labels), len(fixed)), dtype=bool)
        for j, f in enumerate(fixed):
            if f.label in allowed:
                keep[n - 1, j] = False
        self._keep = keep
        # Self-collision: links two or more joints apart; the held object against every link but the last.
        pairs = [(i, j) for i in range(n) for j in range(i + 2, n)]
        if held:
            pairs += [(i, n) for i in range(n - 1)]
        self._pairs = pairs
        self._pa = np.array([p[0] for p in pairs], dtype=int)
        self._pb = np.array([p[1] for p in pairs], dtype=int)
        self._parts = len(self.labels)

    def part_poses(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Centers (K, parts, 2) and angles (K, parts) of every moving part at every row of qs."""
        poses = arm_poses(self.arm, qs)
        centers, angles = poses.link_xy, poses.link_th
        if self.held is not None:
            gx, gy, gth = self.held.grasp
            ex, ey, eth = poses.ee[:, 0], poses.ee[:, 1], poses.ee[:, 2]
            c, s = np.cos(eth), np.sin(eth)
            hxy = np.stack((ex + c * gx - s * gy, ey + s * gx + c * gy), axis=-1)
            centers = np.concatenate((centers, hxy[:, None, :]), axis=1)
            angles = np.concatenate((angles, (eth + gth)[:, None]), axis=1)
        return centers, angles

    def depths(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Overlap depths: (K, parts, fixed) against fixed boxes and (K, pairs) among parts.

        Pairs whose bounding circles are apart, and allowed contacts, get
        -inf; the separating-axis test runs on the rest only.
        """
        centers, angles = self.part_poses(qs)
        k = len(centers)
        fixed = np.full((k, self._parts, len(self.fixed)), -np.inf)
        if self.fixed:
            dist = np.linalg.norm(centers[:, :, None] - self._fixed_xy[None, None], axis=-1)
            near = dist <= self._part_r[:, None] + self._fixed_r[None, :] + 1e-6
            r, p, f = np.nonzero(near & self._keep[None])
            if r.size:
                quads = corners(centers[r, p], angles[r, p], self._half[p])
                fixed[r, p, f] = overlap_depth(quads, self._fixed_quads[f], self._fixed_axes[f], self._fixed_lohi[f])
        selfd = np.full((k, len(self._pairs)), -np.inf)
        if self._pairs:
            pa, pb = self._pa, self._pb
            dist = np.linalg.norm(centers[:, pa] - centers[:, pb], axis=-1)
            r, j = np.nonzero(dist <= self._part_r[pa] + self._part_r[pb] + 1e-6)
            if r.size:
                a = corners(centers[r, pa[j]], angles[r, pa[j]], self._half[pa[j]])
                b = corners(centers[r, pb[j]], angles[r, pb[j]], self._half[pb[j]])
                selfd[r, j] = overlap_depth(a, b)
        return fixed, selfd

    def first_hit(self, qs: np.ndarray, chunk: int = 2048) -> Hit | None:
        """The first row of qs where two parts overlap, in row order; None when all rows are free."""
        qs = np.atleast_2d(np.asarray(qs, dtype=float))
        for start in range(0, len(qs), chunk):
            fixed, selfd = self.depths(qs[start:start + chunk])
            bad = (fixed > DEPTH).reshape(len(fixed), -1).any(axis=1) | (selfd > DEPTH).any(axis=1)
            if bad.any():
                row = int(np.argmax(bad))
                return self._name_hit(start + row, fixed[row], selfd[row])
        return None

    def _name_hit(self, row: int, fixed: np.ndarray, selfd: np.ndarray) -> Hit:
        """Which pair collides at one row: fixed boxes first (parts in order), then self-collisions."""
        for p in range(self._parts):
            for j in range(len(self.fixed)):
                if fixed[p, j] > DEPTH:
                    return Hit(row, self.labels[p], self.fixed[j].label, float(fixed[p, j]))
        for (a, b), d in zip(self._pairs, selfd):
            if d > DEPTH:
                return Hit(row, self.labels[a], self.labels[b], float(d))
        raise AssertionError("a row flagged as colliding has no colliding pair")


def segment_samples(a: np.ndarray, b: np.ndarray, continuous: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Configurations from a to b at most ``step`` apart (max-norm), ends included, and their fractions t.

    Continuous joints go the shorter way round (the wrapped difference, in
    [-pi, pi)); bounded joints go straight.
    """
    d = b - a
    d = np.where(continuous, wrap(d), d)
    n = max(1, math.ceil(float(np.max(np.abs(d), initial=0.0)) / step - 1e-12))
    t = np.arange(n + 1, dtype=float) / n
    return a + t[:, None] * d, t
