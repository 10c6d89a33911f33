"""Collision checking for a planar arm among boxes, made as cheap as FCL allows.

A configuration check computes every moving box's pose with plain floats,
tests axis-aligned bounding boxes, then the exact separating-axis test, and
calls FCL only for the pairs that pass both, stopping at the first
collision. Batches of configurations (the points of a motion) run the bounds
as a few matrix products first. Everything is built once per scene state;
FCL transforms are updated in place.
"""

from __future__ import annotations

import math
from typing import Iterable

import fcl
import numpy as np

from tamp.motion.arm import ArmSpec
from tamp.motion.shapes import Box, Contact

__all__ = ["Collider"]

_SAT_BATCH = 4  # above this many flagged rows, a vectorised separating-axis pass pays off
_Z = 1.0  # thickness of every box; all sit at z = 0, so z always overlaps


def _fcl_box(box_size: tuple[float, float]) -> fcl.CollisionObject:
    return fcl.CollisionObject(fcl.Box(box_size[0], box_size[1], _Z), fcl.Transform())


def _place(obj: fcl.CollisionObject, x: float, y: float, c: float, s: float) -> None:
    obj.setRotation(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))
    obj.setTranslation(np.array([x, y, 0.0]))


class Collider:
    """The validity checker planners use, for one state of a ``World``.

    ``is_valid(q)`` checks one configuration; ``first_invalid(qs)`` a batch
    in order; ``uncertified(qs, spacing)`` proves neighbourhoods free.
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
        """Per-part constants, FCL objects and bound matrices for one state of the scene.

        ``fixed`` are labelled boxes that do not move (obstacles, resting
        objects); ``held`` is (name, size, grasp pose in the end-effector frame);
        ``ignore`` lists (moving part index, fixed box index) pairs never checked
        (links are parts 0..N-1, the held object part N).
        """
        self.arm = arm
        self._ignore = frozenset(ignore)
        self.held = held
        self.self_collision = self_collision
        n = arm.dof
        # Moving parts: (label, frame index, local x, local y, cos, sin of local angle, half w, half h, fcl object)
        moving = [(f"link {i}", i, length / 2, 0.0, 1.0, 0.0, length / 2, width / 2, _fcl_box((length, width)))
                  for i, (length, width) in enumerate(zip(arm.lengths, arm.widths))]
        if self.held is not None:
            name, size, (gx, gy, gth) = self.held
            moving.append((f"held {name!r}", n, gx, gy, math.cos(gth), math.sin(gth),
                           size[0] / 2, size[1] / 2, _fcl_box(size)))
        # Fixed parts: (label, x, y, cos, sin, half w, half h, AABB half x, AABB half y, fcl object)
        fixed_parts = []
        for label, box in fixed:
            c, s = math.cos(box.angle), math.sin(box.angle)
            hx, hy = box.size[0] / 2, box.size[1] / 2
            obj = _fcl_box(box.size)
            _place(obj, box.center[0], box.center[1], c, s)
            fixed_parts.append((label, box.center[0], box.center[1], c, s, hx, hy,
                                abs(c) * hx + abs(s) * hy, abs(s) * hx + abs(c) * hy, obj))
        fixed = fixed_parts
        pairs = []
        if self.self_collision:
            for a in range(len(moving)):
                for b in range(a + 1, len(moving)):
                    if moving[b][1] - moving[a][1] >= 2:  # skip parts on adjacent frames
                        pairs.append((a, b))
        self._moving, self._fixed, self._pairs = moving, fixed, pairs
        self._fixed_for = [[f[1:] for j, f in enumerate(fixed) if (i, j) not in self._ignore]
                           for i in range(len(moving))]  # per moving part, without the label
        self._sat_keep = np.array([[(i, j) not in self._ignore for j in range(len(fixed))]
                                   for i in range(len(moving))], dtype=bool).reshape(len(moving), len(fixed))
        self._request = fcl.CollisionRequest()
        self._buffers = [(np.eye(3), np.zeros(3)) for _ in moving]
        self._base = tuple(arm.base)
        self._lengths = [float(v) for v in arm.lengths]
        self._link_consts = [(float(length), m[6], m[7]) for length, m in zip(arm.lengths, moving)]
        self._held_consts = tuple(moving[n][2:8]) if self.held is not None else None
        self._half = [(m[6], m[7]) for m in moving]
        # Arrays for the batched check.
        mv = np.array([m[1:8] for m in moving], dtype=float)
        self._m_frame = mv[:, 0].astype(int)
        self._m_rot_frame = np.minimum(self._m_frame, n - 1)  # the end effector turns with the last link
        self._m_lpos = mv[:, 1] + 1j * mv[:, 2]
        self._m_lrot = mv[:, 3] + 1j * mv[:, 4]
        self._m_hx, self._m_hy = mv[:, 5].copy(), mv[:, 6].copy()
        self._m_lever = np.array([self._lever(m) for m in moving])
        self._linear_forms(n)
        fx = np.array([f[1:7] for f in fixed], dtype=float).reshape(-1, 6)  # x, y, cos, sin, half w, half h
        self._f_z = fx[:, 0] + 1j * fx[:, 1]
        self._f_rot = fx[:, 2] + 1j * fx[:, 3]
        self._f_hx, self._f_hy = fx[:, 4].copy(), fx[:, 5].copy()
        self._pa = np.array([p[0] for p in pairs], dtype=int)
        self._pb = np.array([p[1] for p in pairs], dtype=int)

    def _linear_forms(self, n: int) -> None:
        """Matrices taking the links' rotations e^{i theta_j} to every part's center and rotation."""
        m = len(self._moving)
        base_rot = complex(math.cos(self.arm.base[2]), math.sin(self.arm.base[2]))
        center = np.zeros((n, m), dtype=complex)
        rot = np.zeros((n, m), dtype=complex)
        for p, (frame, rf, lpos, lrot) in enumerate(zip(self._m_frame, self._m_rot_frame, self._m_lpos, self._m_lrot)):
            center[:frame, p] += np.asarray(self._lengths[:frame]) * base_rot
            center[rf, p] += lpos * base_rot
            rot[rf, p] = lrot * base_rot
        self._mat_center, self._mat_rot = center, rot
        self._base_z = complex(self.arm.base[0], self.arm.base[1])
        self._pair_forms(m)

    def _pair_forms(self, m: int) -> None:
        """One linear map for every bounds test: (part, fixed box) and (part, part) pairs alike.

        With P the parts' centers as reals (x0, y0, x1, y1, ...) and X their
        |cos|, |sin| pairs, a pair q overlaps when |P @ A - c| <= X @ L + e in
        both of its columns 2q (x) and 2q + 1 (y).
        """
        pairs = [(p, f) for p in range(m) for f in range(len(self._fixed)) if (p, f) not in self._ignore]
        q = len(pairs) + len(self._pairs)
        a = np.zeros((2 * m, 2 * q))
        c = np.zeros(2 * q)
        s = np.zeros((2 * m, 2 * q))  # which parts' half extents add up, per column
        e = np.zeros(2 * q)
        for j, (p, f) in enumerate(pairs):
            _, fx, fy, _, _, _, _, fex, fey, _ = self._fixed[f]
            for axis, (centre, half) in enumerate(((fx, fex), (fy, fey))):
                a[2 * p + axis, 2 * j + axis] = 1.0
                s[2 * p + axis, 2 * j + axis] = 1.0
                c[2 * j + axis] = centre
                e[2 * j + axis] = half + 1e-9  # slack: the scalar check decides borderline rows
        for j, (pa, pb) in enumerate(self._pairs, start=len(pairs)):
            for axis in (0, 1):
                a[2 * pa + axis, 2 * j + axis], a[2 * pb + axis, 2 * j + axis] = 1.0, -1.0
                s[2 * pa + axis, 2 * j + axis] = s[2 * pb + axis, 2 * j + axis] = 1.0
                e[2 * j + axis] = 1e-9
        ext = np.zeros((2 * m, 2 * m))  # |cos|, |sin| -> AABB half extents ex, ey
        for p in range(m):
            hx, hy = self._m_hx[p], self._m_hy[p]
            ext[2 * p, 2 * p], ext[2 * p + 1, 2 * p] = hx, hy
            ext[2 * p, 2 * p + 1], ext[2 * p + 1, 2 * p + 1] = hy, hx
        self._q_l, self._q_e = ext @ s, e
        # The same in terms of (cos, sin) of the cumulative joint angles.
        # Re(cs_c + i cs_s)(Mr + i Mi) = cos Mr - sin Mi, Im = cos Mi + sin Mr.
        to_real = np.concatenate((self._mat_center.real, -self._mat_center.imag), axis=0), \
            np.concatenate((self._mat_center.imag, self._mat_center.real), axis=0)
        cen = np.empty((2 * self.arm.dof, 2 * m))  # cs -> (x0, y0, x1, y1, ...)
        cen[:, 0::2], cen[:, 1::2] = to_real
        rot = np.empty((2 * self.arm.dof, 2 * m))  # cs -> (cos0, sin0, cos1, sin1, ...)
        rot[:, 0::2] = np.concatenate((self._mat_rot.real, -self._mat_rot.imag), axis=0)
        rot[:, 1::2] = np.concatenate((self._mat_rot.imag, self._mat_rot.real), axis=0)
        base = np.tile([self._base_z.real, self._base_z.imag], m)
        self._r_gap, self._r_gap0, self._r_rot = cen @ a, c - base @ a, rot
        self._q_grow = s[0::2] + s[1::2]  # parts -> columns, for grown boxes
        self._q_n = q

    def _lever(self, part) -> float:
        """Sum over the joints that move a part of the farthest any point of it can be from that joint.

        Turning joint j by a moves a point at most a x its distance from
        joint j, so a part moves at most (max joint change) x this sum.
        """
        _, frame, lcx, lcy, _, _, hx, hy, _ = part
        local = math.hypot(lcx, lcy) + math.hypot(hx, hy)
        joints = min(frame, self.arm.dof - 1)
        return sum(sum(self._lengths[j:frame]) + local for j in range(joints + 1))

    def _frames(self, q) -> list[tuple[float, float, float, float]]:
        """Origin and (cos, sin) of every link frame and the end effector."""
        x, y, th = self._base
        frames = []
        c = s = 0.0
        for qi, length in zip(q, self._lengths):
            th += qi
            c, s = math.cos(th), math.sin(th)
            frames.append((x, y, c, s))
            x += length * c
            y += length * s
        frames.append((x, y, c, s))
        return frames

    def _poses(self, q) -> list[tuple[float, float, float, float, float, float]]:
        """Per moving part: center x, y, cos, sin, AABB half extents."""
        frames = self._frames(q)
        out = []
        for _, k, lcx, lcy, lca, lsa, hx, hy, _obj in self._moving:
            fx, fy, c, s = frames[k]
            cc = c * lca - s * lsa
            ss = s * lca + c * lsa
            out.append((fx + c * lcx - s * lcy, fy + s * lcx + c * lcy, cc, ss,
                        abs(cc) * hx + abs(ss) * hy, abs(ss) * hx + abs(cc) * hy))
        return out

    def _put(self, i: int, pose) -> fcl.CollisionObject:
        """Move part i's FCL object to pose, reusing its rotation/translation buffers."""
        rot, trans = self._buffers[i]
        x, y, c, s = pose[:4]
        rot[0, 0] = c
        rot[0, 1] = -s
        rot[1, 0] = s
        rot[1, 1] = c
        trans[0] = x
        trans[1] = y
        obj = self._moving[i][8]
        obj.setRotation(rot)
        obj.setTranslation(trans)
        return obj

    def _collide(self, a: fcl.CollisionObject, b: fcl.CollisionObject) -> bool:
        return fcl.collide(a, b, self._request, fcl.CollisionResult()) > 0

    def _hits(self, poses, stop_at_first: bool) -> list[Contact]:
        """FCL contacts among the pairs whose bounding boxes overlap."""
        moving = self._moving
        found: list[Contact] = []
        for i, pose in enumerate(poses):
            x, y, _c, _s, ex, ey = pose
            for j, (label, fx, fy, _fc, _fs, _fhx, _fhy, fex, fey, fobj) in enumerate(self._fixed):
                if (i, j) in self._ignore:
                    continue
                if abs(x - fx) <= ex + fex and abs(y - fy) <= ey + fey and self._collide(self._put(i, pose), fobj):
                    found.append(Contact(moving[i][0], label))
                    if stop_at_first:
                        return found
        for a, b in self._pairs:
            if _aabb(poses[a], poses[b]) and self._collide(self._put(a, poses[a]), self._put(b, poses[b])):
                found.append(Contact(moving[a][0], moving[b][0]))
                if stop_at_first:
                    return found
        return found

    def _free(self, q) -> bool:
        """The hot path: one configuration in plain floats, with early exit.

        Per moving part and fixed box: axis-aligned bounds, then the exact
        separating-axis test (written out), then FCL for the pairs that
        survive both, which decides.
        """
        x, y, th = self._base
        cos, sin = math.cos, math.sin
        poses = []
        c = s = 0.0
        for qi, (length, hl, hw) in zip(q, self._link_consts):
            th += qi
            c = cos(th)
            s = sin(th)
            ac = c if c >= 0.0 else -c
            as_ = s if s >= 0.0 else -s
            poses.append((x + hl * c, y + hl * s, c, s, ac * hl + as_ * hw, as_ * hl + ac * hw, hl, hw))
            x += length * c
            y += length * s
        if self._held_consts is not None:
            lcx, lcy, lca, lsa, hx, hy = self._held_consts
            cc = c * lca - s * lsa
            ss = s * lca + c * lsa
            ac = cc if cc >= 0.0 else -cc
            as_ = ss if ss >= 0.0 else -ss
            poses.append((x + c * lcx - s * lcy, y + s * lcx + c * lcy, cc, ss,
                          ac * hx + as_ * hy, as_ * hx + ac * hy, hx, hy))
        eps = 1e-9  # lean towards overlap; FCL decides
        for i, pose in enumerate(poses):
            px, py, pc, ps, ex, ey, hx, hy = pose
            for fx, fy, fc, fs, fhx, fhy, fex, fey, fobj in self._fixed_for[i]:
                dx = fx - px
                if dx > ex + fex or -dx > ex + fex:
                    continue
                dy = fy - py
                if dy > ey + fey or -dy > ey + fey:
                    continue
                rc = abs(pc * fc + ps * fs)
                rs = abs(pc * fs - ps * fc)
                if (abs(dx * pc + dy * ps) > hx + fhx * rc + fhy * rs + eps
                        or abs(dy * pc - dx * ps) > hy + fhx * rs + fhy * rc + eps
                        or abs(dx * fc + dy * fs) > fhx + hx * rc + hy * rs + eps
                        or abs(dy * fc - dx * fs) > fhy + hx * rs + hy * rc + eps):
                    continue
                if self._collide(self._put(i, pose), fobj):
                    return False
        for a, b in self._pairs:
            pa, pb = poses[a], poses[b]
            if (_aabb(pa, pb) and _sat(pa, self._half[a], pb, self._half[b])
                    and self._collide(self._put(a, pa), self._put(b, pb))):
                return False
        return True

    # --- checker interface -------------------------------------------------

    def is_valid(self, q: np.ndarray) -> bool:
        """True when no part of the arm or its load touches anything."""
        return self._free(q.tolist() if isinstance(q, np.ndarray) else q)

    def contacts(self, q: np.ndarray) -> list[Contact]:
        return self._hits(self._poses([float(v) for v in q]), False)

    def first_contact(self, q: np.ndarray) -> Contact | None:
        hits = self._hits(self._poses([float(v) for v in q]), True)
        return hits[0] if hits else None

    def why(self, q: np.ndarray) -> str:
        """A sentence for failure messages: what collides at q, or '' if nothing."""
        return "; ".join(str(h) for h in self.contacts(q))

    def _geometry(self, qs: np.ndarray):
        """Every part's center and rotation as complex numbers, per row.

        Poses are complex numbers (position x + iy, rotation e^{i theta});
        every part's center and rotation is a fixed linear combination of the
        links' rotations, so this is a few matrix products.
        """
        rot = np.exp(1j * np.cumsum(qs, axis=1))
        center = rot @ self._mat_center
        center += self._base_z
        part_rot = rot @ self._mat_rot
        return center, part_rot

    def _flag_rows(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray:
        """Rows of qs where some bounding box, inflated for ``spacing``, overlaps another.

        In reals: with cs = (cos, sin) of the cumulative joint angles, every
        pair's center offsets are cs @ G - g and every part's |cos|, |sin| is
        |cs @ R|, so the whole test is three matrix products. With spacing > 0
        each part's box grows by spacing/2 x its lever arm, the farthest a
        part can move while every joint moves at most spacing/2.
        """
        k, n = qs.shape
        if not self._q_n:
            return np.zeros(k, dtype=bool)
        th = np.cumsum(qs, axis=1)
        cs = np.empty((k, 2 * n))
        np.cos(th, out=cs[:, :n])
        np.sin(th, out=cs[:, n:])
        gap = cs @ self._r_gap
        gap -= self._r_gap0
        np.abs(gap, out=gap)
        room = np.abs(cs @ self._r_rot) @ self._q_l
        room += self._q_e
        if spacing if isinstance(spacing, float) else np.any(spacing):
            room += self._grow(spacing) @ self._q_grow
        apart = gap > room  # separated along x (even columns) or y (odd columns)
        return ~np.logical_or(apart[:, 0::2], apart[:, 1::2]).all(axis=1)

    def _grow(self, spacing: float | np.ndarray) -> np.ndarray:
        """How far each part can move (rows x parts, or parts) while each joint moves spacing/2."""
        spacing = np.asarray(spacing, dtype=float)
        return (spacing[..., None] if spacing.ndim else spacing) * (0.5 * self._m_lever)

    def _sat_rows(self, center: np.ndarray, part_rot: np.ndarray, grow: np.ndarray | None = None) -> np.ndarray:
        """Rows where some pair of boxes (moving ones grown by ``grow``) overlaps by the separating-axis test."""
        k = center.shape[0]
        hit = np.zeros(k, dtype=bool)
        hx, hy = self._m_hx, self._m_hy
        if grow is not None:
            hx, hy = hx + grow, hy + grow
        if self._f_z.size:
            over = _sat_many(center[:, :, None], part_rot[:, :, None], hx[..., None], hy[..., None],
                             self._f_z, self._f_rot, self._f_hx, self._f_hy)
            hit |= (over & self._sat_keep).reshape(k, -1).any(axis=1)
        if self._pa.size:
            pa, pb = self._pa, self._pb
            hit |= _sat_many(center[:, pa], part_rot[:, pa], hx[..., pa], hy[..., pa],
                             center[:, pb], part_rot[:, pb], hx[..., pb], hy[..., pb]).any(axis=1)
        return hit

    def first_invalid(self, qs: np.ndarray) -> int:
        """Index of the first colliding row of qs, or -1 if all are free.

        Vectorised bounding boxes; if they flag more than a few rows, the
        first few are checked alone and the rest pass a vectorised
        separating-axis test. Rows still flagged go through the scalar
        check, where FCL decides.
        """
        qs = np.asarray(qs, dtype=float)
        rows = np.flatnonzero(self._flag_rows(qs, 0.0))
        if rows.size > _SAT_BATCH:
            # A motion into an obstacle usually fails at one of its first flagged rows: check those
            # alone, and pass the rest through the separating-axis test first.
            for row in rows[:_SAT_BATCH].tolist():
                if not self._free(qs[row].tolist()):
                    return row
            rows = rows[_SAT_BATCH:]
            rows = rows[self._sat_rows(*self._geometry(qs[rows]))]
        for row in rows.tolist():
            if not self._free(qs[row].tolist()):
                return row
        return -1

    def uncertified(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray:
        """Mask of the rows around which freedom could not be proven.

        For an unmasked row, every configuration within spacing/2 of it (in
        each joint) is collision-free: each moving box, grown by how far it
        can move (spacing/2 x its lever arm) on every side, which contains
        all its positions nearby, overlaps nothing, by bounding boxes or else
        by the separating-axis test. Rows of a straight motion spaced at most
        ``spacing`` apart (max-norm) thus prove the stretches between
        unmasked rows free at any resolution.
        """
        qs = np.asarray(qs, dtype=float)
        mask = self._flag_rows(qs, spacing)
        rows = np.flatnonzero(mask)
        if rows.size:
            grow = self._grow(spacing)
            mask[rows] = self._sat_rows(*self._geometry(qs[rows]), grow[rows] if grow.ndim == 2 else grow)
        return mask


def _aabb(pa, pb) -> bool:
    return abs(pa[0] - pb[0]) <= pa[4] + pb[4] and abs(pa[1] - pb[1]) <= pa[5] + pb[5]


def _sat(pa, ha, pb, hb) -> bool:
    """Separating-axis test of two rectangles: True when they overlap (touching counts)."""
    x, y, c, s = pa[:4]
    X, Y, C, S = pb[:4]
    hx, hy = ha
    HX, HY = hb
    tx, ty = X - x, Y - y
    rc = abs(c * C + s * S)  # |cos| of the relative angle
    rs = abs(c * S - s * C)  # |sin|
    eps = 1e-9  # lean towards overlap; FCL decides
    return (abs(tx * c + ty * s) <= hx + HX * rc + HY * rs + eps
            and abs(ty * c - tx * s) <= hy + HX * rs + HY * rc + eps
            and abs(tx * C + ty * S) <= HX + hx * rc + hy * rs + eps
            and abs(ty * C - tx * S) <= HY + hx * rs + hy * rc + eps)


def _sat_many(za, ra, hxa, hya, zb, rb, hxb, hyb) -> np.ndarray:
    """``_sat`` over broadcast arrays of boxes given as complex center and rotation."""
    t = zb - za
    rac = np.conj(ra)
    ta = t * rac  # b's center in a's frame
    tb = t * np.conj(rb)  # and in b's frame
    rel = rb * rac
    cr = np.abs(rel.real)
    sr = np.abs(rel.imag)
    eps = 1e-9
    out = np.abs(ta.real) <= hxa + hxb * cr + hyb * sr + eps
    out &= np.abs(ta.imag) <= hya + hxb * sr + hyb * cr + eps
    out &= np.abs(tb.real) <= hxb + hxa * cr + hya * sr + eps
    out &= np.abs(tb.imag) <= hyb + hxa * sr + hya * cr + eps
    return out
