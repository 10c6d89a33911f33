"""Collision checking for a planar arm among boxes, exact and without FCL on the hot path.

Every part (link, held object) and every fixed box is a rectangle, so the
separating-axis test (``tamp.motion.geometry``) decides every pair exactly.
A single configuration is checked in plain floats with early exit; a batch
of configurations (the points of a motion) as a few numpy passes: forward
kinematics as one matrix product, bounding boxes over every row x pair, the
exact test only on the (row, pair) entries whose bounds overlap. FCL is kept
for ``contacts``, the labelled, independent answer used by failure messages
and tests.

Certificates: a part moved by joint changes of at most ``delta[j]`` moves
by at most ``sum_j delta[j] x lever[j, part]``, where ``lever[j, part]`` is
the farthest any point of the part can be from joint j. The same exact test
on boxes grown by that amount proves a whole box of configurations free.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

import fcl
import numpy as np

from tamp.motion.arm import ArmSpec
from tamp.motion.geometry import EPS, rects_overlap
from tamp.motion.shapes import Box, Contact

__all__ = ["Collider", "Part", "Fixed"]

_Z = 1.0  # thickness of every FCL box; all sit at z = 0, so z always overlaps
_SCALAR_ROWS = 2  # batches this small are cheaper one row at a time


@dataclass(frozen=True)
class Part:
    """A moving box: it rides on ``frame`` (link i on frame i, a held object on the end effector, N)."""

    label: str
    frame: int
    x: float  # center in the frame
    y: float
    angle: float
    hx: float  # half extents
    hy: float

    @property
    def radius(self) -> float:
        """Farthest any point of the box is from its frame's origin."""
        return math.hypot(self.x, self.y) + math.hypot(self.hx, self.hy)


@dataclass(frozen=True)
class Fixed:
    """A box that does not move: an obstacle or a resting object."""

    label: str
    x: float
    y: float
    c: float  # cos, sin of its angle
    s: float
    hx: float
    hy: float

    @classmethod
    def of(cls, label: str, box: Box) -> "Fixed":
        return cls(label, box.center[0], box.center[1], math.cos(box.angle), math.sin(box.angle),
                   box.size[0] / 2, box.size[1] / 2)

    @property
    def ex(self) -> float:  # half extents of its axis-aligned bounds
        return abs(self.c) * self.hx + abs(self.s) * self.hy

    @property
    def ey(self) -> float:
        return abs(self.s) * self.hx + abs(self.c) * self.hy


def _fcl_box(hx: float, hy: float) -> fcl.CollisionObject:
    return fcl.CollisionObject(fcl.Box(2 * hx, 2 * hy, _Z), fcl.Transform())


def _place(obj: fcl.CollisionObject, x: float, y: float, c: float, s: float) -> None:
    obj.setRotation(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))
    obj.setTranslation(np.array([x, y, 0.0]))


class Collider:
    """The validity checker planners use, for one state of a ``World``.

    ``is_valid(q)`` checks one configuration; ``first_invalid(qs)`` a batch
    in order; ``uncertified(qs, spacing)`` proves boxes of configurations free.
    """

    periodic = True  # angles enter only through cos/sin: configurations need no wrapping

    def __init__(
        self,
        arm: ArmSpec,
        fixed: Iterable[tuple[str, Box]],
        held: tuple[str, tuple[float, float], tuple[float, float, float]] | None = None,
        self_collision: bool = True,
        ignore: Iterable[tuple[int, int]] = (),
    ) -> None:
        """Parts, pairs and matrices for one state of the scene.

        ``fixed`` are labelled boxes that do not move (obstacles, resting
        objects); ``held`` is (name, size, grasp pose in the end-effector frame);
        ``ignore`` lists (moving part index, fixed box index) pairs never checked
        (links are parts 0..N-1, the held object part N).
        """
        self.arm = arm
        self.held = held
        self.self_collision = self_collision
        n = arm.dof
        self._n = n
        parts = [Part(f"link {i}", i, length / 2, 0.0, 0.0, length / 2, width / 2)
                 for i, (length, width) in enumerate(zip(arm.lengths, arm.widths))]
        if held is not None:
            name, size, (gx, gy, gth) = held
            parts.append(Part(f"held {name!r}", n, gx, gy, gth, size[0] / 2, size[1] / 2))
        self.parts: tuple[Part, ...] = tuple(parts)
        self.fixed: tuple[Fixed, ...] = tuple(Fixed.of(label, box) for label, box in fixed)
        self.levers = self._levers()
        skip = frozenset(ignore)
        reach = self.levers[0]  # farthest each part can get from joint 0
        bx, by = arm.base[0], arm.base[1]
        self.fixed_pairs = [(p, f) for p in range(len(parts)) for f, fx in enumerate(self.fixed)
                            if (p, f) not in skip
                            and math.hypot(fx.x - bx, fx.y - by) - math.hypot(fx.hx, fx.hy) <= reach[p] + EPS]
        self.self_pairs = [(a, b) for a in range(len(parts)) for b in range(a + 1, len(parts))
                           if self_collision and parts[b].frame - parts[a].frame >= 2]
        self._compile_scalar()
        self._compile_batch()
        self._fcl_parts = [_fcl_box(p.hx, p.hy) for p in parts]
        self._fcl_fixed = []
        for fx in self.fixed:
            obj = _fcl_box(fx.hx, fx.hy)
            _place(obj, fx.x, fx.y, fx.c, fx.s)
            self._fcl_fixed.append(obj)
        self._request = fcl.CollisionRequest()

    def _levers(self) -> np.ndarray:
        """(joints x parts): the farthest any point of a part can be from a joint that moves it.

        Turning joint j by a moves a point at most a x its distance from joint
        j, so joint changes delta move a part at most delta @ levers.
        """
        lengths = self.arm.lengths
        out = np.zeros((self._n, len(self.parts)))
        for p, part in enumerate(self.parts):
            for j in range(min(part.frame, self._n - 1) + 1):
                out[j, p] = sum(lengths[j:part.frame]) + part.radius
        return out

    def _compile_scalar(self) -> None:
        """Plain tuples for ``is_valid``: attribute look-ups cost more than the arithmetic."""
        self._links = [(float(length), p.hx, p.hy) for length, p in zip(self.arm.lengths, self.parts)]
        held = self.parts[self._n] if len(self.parts) > self._n else None
        self._held = None if held is None else (held.x, held.y, math.cos(held.angle), math.sin(held.angle),
                                                held.hx, held.hy)
        self._against = [[] for _ in self.parts]
        for p, f in self.fixed_pairs:
            fx = self.fixed[f]
            self._against[p].append((fx.x, fx.y, fx.c, fx.s, fx.hx, fx.hy, fx.ex, fx.ey))

    def _compile_batch(self) -> None:
        """Forward kinematics as one matrix: (cos, sin) of the cumulative angles -> every part's pose.

        Part p on frame f (turning with link r = min(f, N-1)) has center
        base + sum_{j<f} L_j (C_j, S_j) + R(theta_r) (x, y) and rotation
        theta_r + angle: linear in C and S, so rows x (2N) @ (2N x 4P) gives
        x, y, cos, sin of every part.
        """
        n, m = self._n, len(self.parts)
        mat = np.zeros((2 * n, 4 * m))
        for p, part in enumerate(self.parts):
            r = min(part.frame, n - 1)
            cl, sl = math.cos(part.angle), math.sin(part.angle)
            for j in range(part.frame):
                mat[j, p] += self.arm.lengths[j]
                mat[n + j, m + p] += self.arm.lengths[j]
            mat[r, p] += part.x
            mat[n + r, p] -= part.y
            mat[n + r, m + p] += part.x
            mat[r, m + p] += part.y
            mat[r, 2 * m + p], mat[n + r, 2 * m + p] = cl, -sl
            mat[n + r, 3 * m + p], mat[r, 3 * m + p] = cl, sl
        self._kin = mat
        self._hx = np.array([p.hx for p in self.parts])
        self._hy = np.array([p.hy for p in self.parts])
        fa = np.array([[p, f] for p, f in self.fixed_pairs], dtype=np.int64).reshape(-1, 2)
        self._fa, self._fb = fa[:, 0], fa[:, 1]
        fx = self.fixed
        cols = [np.array([getattr(f, k) for f in fx], dtype=float) for k in ("x", "y", "c", "s", "hx", "hy", "ex", "ey")]
        self._fx = tuple(col[self._fb] for col in cols)  # per fixed pair
        sp = np.array(self.self_pairs, dtype=np.int64).reshape(-1, 2)
        self._sa, self._sb = sp[:, 0], sp[:, 1]

    # --- one configuration -----------------------------------------------

    def _poses(self, q) -> list[tuple[float, float, float, float, float, float, float, float]]:
        """Per part: center x, y, cos, sin, bounds half extents ex, ey, half sizes hx, hy."""
        x, y, th = self.arm.base
        cos, sin = math.cos, math.sin
        poses = []
        c = s = 0.0
        for qi, (length, hl, hw) in zip(q, self._links):
            th += qi
            c = cos(th)
            s = sin(th)
            ac = c if c >= 0.0 else -c
            as_ = s if s >= 0.0 else -s
            poses.append((x + hl * c, y + hl * s, c, s, ac * hl + as_ * hw, as_ * hl + ac * hw, hl, hw))
            x += length * c
            y += length * s
        if self._held is not None:
            lx, ly, lc, ls, hx, hy = self._held
            cc = c * lc - s * ls
            ss = s * lc + c * ls
            ac = cc if cc >= 0.0 else -cc
            as_ = ss if ss >= 0.0 else -ss
            poses.append((x + c * lx - s * ly, y + s * lx + c * ly, cc, ss,
                          ac * hx + as_ * hy, as_ * hx + ac * hy, hx, hy))
        return poses

    def _free(self, q) -> bool:
        """The hot path: bounds, then the exact test, per pair in plain floats, with early exit."""
        poses = self._poses(q)
        for pose, against in zip(poses, self._against):
            px, py, pc, ps, ex, ey, hx, hy = pose
            for fx, fy, fc, fs, fhx, fhy, fex, fey in against:
                dx = fx - px
                if dx > ex + fex or -dx > ex + fex:
                    continue
                dy = fy - py
                if dy > ey + fey or -dy > ey + fey:
                    continue
                if rects_overlap(dx, dy, pc, ps, hx, hy, fc, fs, fhx, fhy):
                    return False
        for a, b in self.self_pairs:
            pa, pb = poses[a], poses[b]
            dx, dy = pb[0] - pa[0], pb[1] - pa[1]
            if (abs(dx) <= pa[4] + pb[4] and abs(dy) <= pa[5] + pb[5]
                    and rects_overlap(dx, dy, pa[2], pa[3], pa[6], pa[7], pb[2], pb[3], pb[6], pb[7])):
                return False
        return True

    def is_valid(self, q: np.ndarray) -> bool:
        """True when no part of the arm or its load touches anything."""
        return self._free(q.tolist() if isinstance(q, np.ndarray) else q)

    # --- labelled contacts, through FCL (independent of the checks above) -----

    def _hits(self, q, stop_at_first: bool) -> list[Contact]:
        poses = self._poses([float(v) for v in q])
        found: list[Contact] = []

        def put(i: int):
            x, y, c, s = poses[i][:4]
            obj = self._fcl_parts[i]
            _place(obj, x, y, c, s)
            return obj

        def touch(a, b) -> bool:
            return fcl.collide(a, b, self._request, fcl.CollisionResult()) > 0

        for p, f in self.fixed_pairs:
            if touch(put(p), self._fcl_fixed[f]):
                found.append(Contact(self.parts[p].label, self.fixed[f].label))
                if stop_at_first:
                    return found
        for a, b in self.self_pairs:
            if touch(put(a), put(b)):
                found.append(Contact(self.parts[a].label, self.parts[b].label))
                if stop_at_first:
                    return found
        return found

    def contacts(self, q: np.ndarray) -> list[Contact]:
        return self._hits(q, False)

    def first_contact(self, q: np.ndarray) -> Contact | None:
        hits = self._hits(q, True)
        return hits[0] if hits else None

    def why(self, q: np.ndarray) -> str:
        """A sentence for failure messages: what collides at q, or '' if nothing."""
        return "; ".join(str(h) for h in self.contacts(q))

    # --- batches ------------------------------------------------------------

    def part_poses(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """x, y, cos, sin of every part (rows x parts), for rows of configurations."""
        m = len(self.parts)
        th = np.cumsum(qs, axis=1)
        th += self.arm.base[2]
        out = np.concatenate((np.cos(th), np.sin(th)), axis=1) @ self._kin
        return out[:, :m] + self.arm.base[0], out[:, m:2 * m] + self.arm.base[1], out[:, 2 * m:3 * m], out[:, 3 * m:]

    def _hit_rows(self, qs: np.ndarray, grow: np.ndarray | None = None) -> np.ndarray:
        """Rows where some pair of boxes (parts grown by ``grow``, rows x parts) overlaps."""
        k = qs.shape[0]
        x, y, c, s = self.part_poses(qs)
        hx, hy = self._hx, self._hy
        if grow is not None:
            hx, hy = hx + grow, hy + grow
        hx, hy = np.broadcast_to(hx, x.shape), np.broadcast_to(hy, x.shape)
        ac, as_ = np.abs(c), np.abs(s)
        ex, ey = ac * hx + as_ * hy, as_ * hx + ac * hy
        hit = np.zeros(k, dtype=bool)
        if self._fa.size:
            pa = self._fa
            fx, fy, fc, fs, fhx, fhy, fex, fey = self._fx
            dx, dy = fx - x[:, pa], fy - y[:, pa]
            r, q = np.nonzero((np.abs(dx) <= ex[:, pa] + fex) & (np.abs(dy) <= ey[:, pa] + fey))
            if r.size:
                p = pa[q]
                over = rects_overlap(dx[r, q], dy[r, q], c[r, p], s[r, p], hx[r, p], hy[r, p],
                                     fc[q], fs[q], fhx[q], fhy[q])
                hit[r[over]] = True
        if self._sa.size:
            sa, sb = self._sa, self._sb
            dx, dy = x[:, sb] - x[:, sa], y[:, sb] - y[:, sa]
            r, q = np.nonzero((np.abs(dx) <= ex[:, sa] + ex[:, sb]) & (np.abs(dy) <= ey[:, sa] + ey[:, sb]))
            if r.size:
                a, b = sa[q], sb[q]
                over = rects_overlap(dx[r, q], dy[r, q], c[r, a], s[r, a], hx[r, a], hy[r, a],
                                     c[r, b], s[r, b], hx[r, b], hy[r, b])
                hit[r[over]] = True
        return hit

    def first_invalid(self, qs: np.ndarray) -> int:
        """Index of the first colliding row of qs, or -1 if all are free."""
        qs = np.asarray(qs, dtype=float)
        if len(qs) <= _SCALAR_ROWS:
            for i, q in enumerate(qs.tolist()):
                if not self._free(q):
                    return i
            return -1
        bad = np.flatnonzero(self._hit_rows(qs))
        return int(bad[0]) if bad.size else -1

    def invalid_rows(self, qs: np.ndarray) -> np.ndarray:
        """Mask of the colliding rows of qs."""
        return self._hit_rows(np.asarray(qs, dtype=float))

    def sweep(self, delta: np.ndarray) -> np.ndarray:
        """How far each part can move (rows x parts) for joint changes of at most ``delta`` (rows x joints)."""
        return np.abs(delta) @ self.levers

    def uncertified(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray:
        """Mask of the rows around which freedom could not be proven.

        An unmasked row's whole box of configurations, each joint j within
        spacing[j] / 2 of the row, is collision-free: every part grown by how
        far it can move there (``sweep``) overlaps nothing, exactly tested.
        ``spacing`` is one number, one per row, or rows x joints.
        """
        qs = np.asarray(qs, dtype=float)
        half = np.asarray(spacing, dtype=float) * 0.5
        if half.ndim < 2:
            half = np.broadcast_to(half.reshape(-1, 1) if half.ndim == 1 else half, qs.shape)
        return self._hit_rows(qs, self.sweep(half))
