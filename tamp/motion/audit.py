"""An independent re-check of paths: its own kinematics and its own geometry.

Nothing here is shared with the checker planners use (``collide``,
``geometry``): every part is a polygon of four corners computed by walking
the chain, and two polygons touch when an edge of one crosses or touches an
edge of the other, or a corner of one lies inside the other (orientation
tests, not separating axes). Used by the tests and the benchmark to audit
returned paths at a resolution far finer than any planner's.
"""

from __future__ import annotations

import math

import numpy as np

from tamp.motion.world import World

__all__ = ["touching_rows", "path_touches", "densify"]

_TOL = 1e-12


def _corners(cx, cy, angle, hx, hy) -> np.ndarray:
    """Corners (..., 4, 2), counter-clockwise, of rectangles with the given centers and angles."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.empty(np.broadcast(cx, angle).shape + (4, 2))
    for k, (u, v) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1))):
        lx, ly = u * hx, v * hy
        out[..., k, 0] = cx + c * lx - s * ly
        out[..., k, 1] = cy + s * lx + c * ly
    return out


def _arm_polygons(world: World, qs: np.ndarray) -> tuple[np.ndarray, list[int]]:
    """Corners (rows, parts, 4, 2) of every link and the held object, and each part's frame index."""
    arm = world.arm
    x = np.full(len(qs), arm.base[0])
    y = np.full(len(qs), arm.base[1])
    th = np.full(len(qs), arm.base[2])
    polys, frames = [], []
    for j, (length, width) in enumerate(zip(arm.lengths, arm.widths)):
        th = th + qs[:, j]
        polys.append(_corners(x + 0.5 * length * np.cos(th), y + 0.5 * length * np.sin(th), th,
                              0.5 * length, 0.5 * width))
        frames.append(j)
        x = x + length * np.cos(th)
        y = y + length * np.sin(th)
    if world.held is not None:
        _, size, (gx, gy, gth) = world.held
        c, s = np.cos(th), np.sin(th)
        polys.append(_corners(x + c * gx - s * gy, y + s * gx + c * gy, th + gth, 0.5 * size[0], 0.5 * size[1]))
        frames.append(arm.dof)
    return np.stack(polys, axis=1), frames


def _orient(a, b, c) -> np.ndarray:
    return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])


def _inside(p, poly) -> np.ndarray:
    """Point p (..., 2) inside or on the counter-clockwise polygon (..., 4, 2)."""
    ok = np.ones(p.shape[:-1], dtype=bool)
    for k in range(4):
        ok &= _orient(poly[..., k, :], poly[..., (k + 1) % 4, :], p) >= -_TOL
    return ok


def polygons_touch(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Elementwise: do the quadrilaterals a and b (..., 4, 2) intersect or touch."""
    hit = _inside(a[..., 0, :], b) | _inside(b[..., 0, :], a)
    for i in range(4):
        p1, p2 = a[..., i, :], a[..., (i + 1) % 4, :]
        for j in range(4):
            p3, p4 = b[..., j, :], b[..., (j + 1) % 4, :]
            d1, d2 = _orient(p3, p4, p1), _orient(p3, p4, p2)
            d3, d4 = _orient(p1, p2, p3), _orient(p1, p2, p4)
            hit |= (d1 * d2 <= _TOL) & (d3 * d4 <= _TOL)
    return hit


def _fixed_polygons(world: World) -> tuple[np.ndarray, list[str]]:
    boxes = list(world.obstacles.items()) + list(world.resting.items())
    if not boxes:
        return np.empty((0, 4, 2)), []
    return (np.stack([_corners(b.center[0], b.center[1], b.angle, b.size[0] / 2, b.size[1] / 2) for _, b in boxes]),
            [name for name, _ in boxes])


def touching_rows(world: World, qs: np.ndarray) -> np.ndarray:
    """Mask of the configurations where some part touches a fixed box or a non-adjacent part."""
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    arm_polys, frames = _arm_polygons(world, qs)
    fixed, names = _fixed_polygons(world)
    last = world.arm.dof - 1
    hit = np.zeros(len(qs), dtype=bool)
    pairs = []
    for p, fp in enumerate(frames):
        for f, name in enumerate(names):
            if not (p == last and name in world.allowed):
                pairs.append((arm_polys[:, p], np.broadcast_to(fixed[f], arm_polys[:, p].shape)))
    if world.self_collision:
        for a in range(len(frames)):
            for b in range(a + 1, len(frames)):
                if frames[b] - frames[a] >= 2:
                    pairs.append((arm_polys[:, a], arm_polys[:, b]))
    for pa, pb in pairs:
        lo_a, hi_a, lo_b, hi_b = pa.min(axis=1), pa.max(axis=1), pb.min(axis=1), pb.max(axis=1)
        near = np.all((lo_a <= hi_b + _TOL) & (lo_b <= hi_a + _TOL), axis=1) & ~hit
        if near.any():
            hit[near] |= polygons_touch(pa[near], pb[near])
    return hit


def densify(path: np.ndarray, resolution: float, continuous: np.ndarray) -> np.ndarray:
    """Every segment's configurations at most ``resolution`` apart per joint, the short way on continuous joints."""
    rows = [path[:1]]
    for a, b in zip(path[:-1], path[1:]):
        d = b - a
        d = np.where(continuous, (d + math.pi) % (2 * math.pi) - math.pi, d)
        n = max(1, math.ceil(float(np.max(np.abs(d))) / resolution))
        rows.append(a + (np.arange(1, n + 1) / n)[:, None] * d)
    return np.concatenate(rows)


def path_touches(world: World, path: np.ndarray, resolution: float = 0.001) -> bool:
    """Does any configuration along the path, at ``resolution`` rad per joint, touch anything."""
    path = np.asarray(path, dtype=float)
    continuous = np.array([lim is None for lim in world.arm.limits])
    rows = densify(path, resolution, continuous)
    for lo in range(0, len(rows), 20_000):
        if touching_rows(world, rows[lo:lo + 20_000]).any():
            return True
    return False
