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
the farthest any point of the part can be from joint j. The separating-axis
test on parts grown by discs of that radius (each edge-normal projection
widened by it) proves a whole box of configurations free. Along a straight
piece of motion the links' absolute angles change together, so the bound
can use their changes instead (``sweep_straight``): less where joints turn
opposite ways.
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
_BATCH_COST = 240.0  # a batched call costs about as much as this many single pair tests (measured)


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


def _grown_rects_overlap(dx, dy, c, s, hx, hy, cb, sb, hxb, hyb, grow):
    """``rects_overlap`` for rectangles a and b grown by discs of radii summing to ``grow`` (arrays).

    A rectangle grown by a disc of radius g projects onto any axis as the
    rectangle does, widened by g on each side, so each of the four
    edge-normal tests gains ``grow`` on its right-hand side. A separation on
    any of them proves the grown shapes disjoint; these four axes need not
    find every separation of rounded shapes, which only errs towards overlap.
    Growing each rectangle's half extents by g instead (a square) contains
    the disc and widens the projections by up to g (|cos| + |sin|) >= g.
    """
    rc = abs(c * cb + s * sb)
    rs = abs(c * sb - s * cb)
    return ((abs(dx * c + dy * s) <= hx + hxb * rc + hyb * rs + EPS + grow)
            & (abs(dy * c - dx * s) <= hy + hxb * rs + hyb * rc + EPS + grow)
            & (abs(dx * cb + dy * sb) <= hxb + hx * rc + hy * rs + EPS + grow)
            & (abs(dy * cb - dx * sb) <= hyb + hx * rs + hy * rc + EPS + grow))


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
        self.turn_levers = self._turn_levers()
        self._half_turn = 0.5 * self.turn_levers  # ``sweep_straight`` of half a piece's changes, in one product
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
        # Below this many rows, one at a time is cheaper than a batch (benchmarks: about 12 rows at
        # 2 links and 7 pairs, 2-3 rows at 6-10 links and ~100 pairs).
        self._scalar_rows = int(min(12, max(2, _BATCH_COST / max(1, self._q))))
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

    def _turn_levers(self) -> np.ndarray:
        """(cumulative angles x parts): ``levers`` per turn of each link's absolute angle.

        Part p on frame f is base + sum_{i<f} L_i (cos, sin)(theta_i) + R(theta_r) x with
        theta_i the cumulative angles and r = min(f, N-1): turning theta_i by a moves
        each term's end at most |a| times its length, so changes a of the cumulative
        angles move any point of the part at most |a| @ turn_levers (L_i for i < f, and the
        part's radius at r). ``levers`` is this summed over the joints each angle adds up,
        ``cumulate @ turn_levers``: per joint, it cannot use that joints turning opposite
        ways cancel.
        """
        lengths = self.arm.lengths
        out = np.zeros((self._n, len(self.parts)))
        for p, part in enumerate(self.parts):
            for i in range(min(part.frame, self._n)):
                out[i, p] += lengths[i]
            out[min(part.frame, self._n - 1), p] += part.radius
        return out

    def _compile_scalar(self) -> None:
        """Plain tuples for ``is_valid``: attribute look-ups cost more than the arithmetic."""
        self._links = [(float(length), p.hx, p.hy) for length, p in zip(self.arm.lengths, self.parts)]
        held = self.parts[self._n] if len(self.parts) > self._n else None
        self._held = None if held is None else (held.x, held.y, math.cos(held.angle), math.sin(held.angle),
                                                held.hx, held.hy)
        self._against = [[] for _ in self.parts]
        self._base = (float(self.arm.base[0]), float(self.arm.base[1]), float(self.arm.base[2]))
        self._keep_poses = bool(self.self_pairs)  # the self pairs need every pose; else none is kept
        for p, f in self.fixed_pairs:
            fx = self.fixed[f]
            self._against[p].append((fx.x, fx.y, fx.c, fx.s, fx.hx, fx.hy, fx.ex, fx.ey))

    def _compile_batch(self) -> None:
        """Every box's pose and every pair's bounds test as linear maps of (cos, sin, 1).

        Part p on frame f (turning with link r = min(f, N-1)) has center
        base + sum_{j<f} L_j (C_j, S_j) + R(theta_r) (x, y) and rotation
        theta_r + angle: linear in the C_j, S_j of the cumulative angles. A
        fixed box is the constant column. So with cs = (C, S, 1) per row,
        cs @ kin is (x, y, cos, sin) of every box, cs @ gap the center offsets
        (dx, dy) of every pair, and |cos, sin| @ room their bounds' reach.
        """
        n, m, nf = self._n, len(self.parts), len(self.fixed)
        b = m + nf  # boxes: parts first, then fixed
        kin = np.zeros((2 * n + 1, 4 * b))
        one = 2 * n
        bx, by, _ = self.arm.base  # the base angle enters through the cumulative angles (``_cs``)
        for p, part in enumerate(self.parts):
            r = min(part.frame, n - 1)
            cl, sl = math.cos(part.angle), math.sin(part.angle)
            for j in range(part.frame):
                kin[j, p] += self.arm.lengths[j]
                kin[n + j, b + p] += self.arm.lengths[j]
            kin[r, p] += part.x
            kin[n + r, p] -= part.y
            kin[n + r, b + p] += part.x
            kin[r, b + p] += part.y
            kin[one, p], kin[one, b + p] = bx, by
            kin[r, 2 * b + p], kin[n + r, 2 * b + p] = cl, -sl
            kin[n + r, 3 * b + p], kin[r, 3 * b + p] = cl, sl
        for f, fx in enumerate(self.fixed):
            k = m + f
            kin[one, k], kin[one, b + k], kin[one, 2 * b + k], kin[one, 3 * b + k] = fx.x, fx.y, fx.c, fx.s
        pairs = [(p, m + f) for p, f in self.fixed_pairs] + list(self.self_pairs)
        q = len(pairs)
        pa = np.array([p for p, _ in pairs], dtype=np.int64).reshape(-1)
        pb = np.array([o for _, o in pairs], dtype=np.int64).reshape(-1)
        # center offsets (dx, dy) of pair k in columns k and q + k
        self._gap = np.concatenate((kin[:, pb] - kin[:, pa], kin[:, b + pb] - kin[:, b + pa]), axis=1)
        half_x = np.array([p.hx for p in self.parts] + [fx.hx for fx in self.fixed])
        half_y = np.array([p.hy for p in self.parts] + [fx.hy for fx in self.fixed])
        # bounds: ex = |c| hx + |s| hy, ey = |s| hx + |c| hy, summed over the pair, from |cos|, |sin| of every box
        room = np.zeros((2 * b, 2 * q))
        grow = np.zeros((m, 2 * q))  # a part grown by g widens its bounds by g on each axis
        for k, (i, o) in enumerate(pairs):
            for box in (i, o):
                room[box, k] += half_x[box]
                room[b + box, k] += half_y[box]
                room[b + box, q + k] += half_x[box]
                room[box, q + k] += half_y[box]
                if box < m:
                    grow[box, k] += 1.0
                    grow[box, q + k] += 1.0
        self._room, self._room_grow, self._q, self._b = room, grow, q, b
        self._kin, self._rot, self._pa, self._pb = kin, np.ascontiguousarray(kin[:, 2 * b:]), pa, pb
        self._gap_rot = np.concatenate((self._gap, self._rot), axis=1)  # both products in one
        self._cumulate = np.triu(np.ones((n, n)))
        self._half_x, self._half_y = half_x, half_y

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
        """The hot path: per link as its pose is known, bounds then the exact test, in plain floats.

        A link is tested before the next one's pose is computed, so a configuration that collides
        near the base costs less than a whole chain; the answer is the same (every pair is tested
        the same way, only the order differs). The held object and self pairs come last.
        """
        x, y, th = self._base
        cos, sin = math.cos, math.sin
        keep = self._keep_poses
        poses = []
        c = s = 0.0
        for qi, (length, hl, hw), against in zip(q, self._links, self._against):
            th += qi
            c = cos(th)
            s = sin(th)
            ac = c if c >= 0.0 else -c
            as_ = s if s >= 0.0 else -s
            px = x + hl * c
            py = y + hl * s
            ex = ac * hl + as_ * hw
            ey = as_ * hl + ac * hw
            for fx, fy, fc, fs, fhx, fhy, fex, fey in against:
                dx = fx - px
                if dx > ex + fex or -dx > ex + fex:
                    continue
                dy = fy - py
                if dy > ey + fey or -dy > ey + fey:
                    continue
                if rects_overlap(dx, dy, c, s, hl, hw, fc, fs, fhx, fhy):
                    return False
            if keep:
                poses.append((px, py, c, s, ex, ey, hl, hw))
            x += length * c
            y += length * s
        if self._held is not None:
            lx, ly, lc, ls, hx, hy = self._held
            cc = c * lc - s * ls
            ss = s * lc + c * ls
            ac = cc if cc >= 0.0 else -cc
            as_ = ss if ss >= 0.0 else -ss
            px = x + c * lx - s * ly
            py = y + s * lx + c * ly
            ex = ac * hx + as_ * hy
            ey = as_ * hx + ac * hy
            for fx, fy, fc, fs, fhx, fhy, fex, fey in self._against[self._n]:
                dx = fx - px
                if dx > ex + fex or -dx > ex + fex:
                    continue
                dy = fy - py
                if dy > ey + fey or -dy > ey + fey:
                    continue
                if rects_overlap(dx, dy, cc, ss, hx, hy, fc, fs, fhx, fhy):
                    return False
            if keep:
                poses.append((px, py, cc, ss, ex, ey, hx, hy))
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

    free = _free  # ``is_valid`` for a sequence of plain floats (``World.trusted_is_valid``): no conversion, no call more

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

    def _cs(self, qs: np.ndarray) -> np.ndarray:
        """(cos, sin) of the cumulative joint angles, and a 1, per row."""
        k, n = qs.shape
        cs = np.ones((k, 2 * n + 1))
        th = qs @ self._cumulate  # a product is cheaper than cumsum along a short axis
        if self.arm.base[2]:
            th += self.arm.base[2]
        np.cos(th, out=cs[:, :n])
        np.sin(th, out=cs[:, n:2 * n])
        return cs

    def part_poses(self, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """x, y, cos, sin of every part (rows x parts), for rows of configurations."""
        m, b = len(self.parts), self._b
        out = self._cs(np.asarray(qs, dtype=float)) @ self._kin
        return out[:, :m], out[:, b:b + m], out[:, 2 * b:2 * b + m], out[:, 3 * b:3 * b + m]

    def _hit_rows(self, qs: np.ndarray, grow: np.ndarray | None = None) -> np.ndarray:
        """Rows where some pair of boxes (parts grown by ``grow``, rows x parts) overlaps.

        Broad phase for every row x pair at once (two matrix products);
        the exact test only for the entries whose bounds overlap.
        """
        k = qs.shape[0]
        hit = np.zeros(k, dtype=bool)
        q, b = self._q, self._b
        if not q:
            return hit
        both = self._cs(qs) @ self._gap_rot
        gap, rot = both[:, :2 * q], both[:, 2 * q:]  # center offsets of every pair; cos, sin of every box
        room = np.abs(rot) @ self._room
        room += EPS
        if grow is not None:
            pair_grow = grow @ self._room_grow  # g_i + g_o of every pair (twice: the x and y bounds)
            room += pair_grow
        over = np.abs(gap) <= room
        over = over[:, :q] & over[:, q:]
        if not over.any():
            return hit
        r, e = np.nonzero(over)
        i, o = self._pa[e], self._pb[e]
        args = (gap[r, e], gap[r, q + e], rot[r, i], rot[r, b + i], self._half_x[i], self._half_y[i],
                rot[r, o], rot[r, b + o], self._half_x[o], self._half_y[o])
        over = rects_overlap(*args) if grow is None else _grown_rects_overlap(*args, pair_grow[r, e])
        hit[r[over]] = True
        return hit

    def first_invalid(self, qs: np.ndarray) -> int:
        """Index of the first colliding row of qs, or -1 if all are free."""
        qs = np.asarray(qs, dtype=float)
        if len(qs) <= self._scalar_rows:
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

    def sweep_straight(self, delta: np.ndarray) -> np.ndarray:
        """How far each part can move (rows x parts) along the straight motions t delta, |t| <= 1 (rows x joints).

        The cumulative angles change by t (delta @ cumulate), so this is at most ``sweep(delta)``
        and less where joints turn opposite ways (the outer links turn less than their joints).
        """
        return np.abs(delta @ self._cumulate) @ self.turn_levers

    def uncertified(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray:
        """Mask of the rows around which freedom could not be proven.

        An unmasked row's whole box of configurations, each joint j within
        spacing[j] / 2 of the row, is collision-free: every part, grown by a
        disc of how far it can move there (``sweep``), is separated from
        everything on one of the pair's four edge normals. A spacing of 0 is
        the exact check of the row. ``spacing`` is one number, one per row,
        or rows x joints.

        A spacing that carries ``changes`` (rows x joints, signed: ``tamp.motion.spaceinfo.Pieces``,
        whose values are their absolute values) asks for less: only each row's straight piece of
        motion, from row - changes / 2 to row + changes / 2, is proven free (``sweep_straight``),
        not the whole box around it.
        """
        qs = np.asarray(qs, dtype=float)
        changes = getattr(spacing, "changes", None)
        if changes is not None:
            return self._hit_rows(qs, np.abs(np.asarray(changes, dtype=float) @ self._cumulate) @ self._half_turn)
        half = np.asarray(spacing, dtype=float) * 0.5
        if half.ndim < 2:
            half = np.broadcast_to(half.reshape(-1, 1) if half.ndim == 1 else half, qs.shape)
        return self._hit_rows(qs, self.sweep(half))
