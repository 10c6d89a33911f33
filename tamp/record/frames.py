"""A trajectory as workspace frames: where the links, the held and the resting objects are.

Built from a solution's motions (the dicts of ``MotionRecord.to_json``, the
same as a file written by ``tamp run --out``), so that a run and a replay of
its saved solution give the same frames. The scene edits (pick, release)
are replayed as the checker does: a pick takes the grasp the hand has at the
motion's last configuration, a release puts the object where the edit says.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp.motion import ArmSpec, Box
from tamp.refine.checkgeom import corners, end_effector, relative
from tamp.refine.model import Scene

__all__ = ["MotionScene", "motion_scenes", "joint_points", "held_corners", "box_strip"]


@dataclass(frozen=True)
class MotionScene:
    """One motion of a trajectory and the world it moves in."""

    index: int  # 1-based, in trajectory order
    step: int
    label: str  # "carry(goat, left, right)"
    role: str
    path: np.ndarray  # (waypoints, joints)
    resting: dict[str, Box]  # objects resting during the motion
    held: tuple[str, tuple[float, float], tuple[float, float, float]] | None  # name, size, grasp
    allowed: frozenset[str]  # fixed-box labels the last link may touch ("object 'goat'")
    obstacles: dict[str, Box]

    def fixed(self) -> list[tuple[str, Box]]:
        """Obstacles and resting objects, labelled as the collider and the checker label them."""
        return ([(f"obstacle {n!r}", b) for n, b in self.obstacles.items()]
                + [(f"object {n!r}", b) for n, b in self.resting.items()])


def motion_scenes(scene: Scene, motions: list[dict]) -> list[MotionScene]:
    """Each motion with the resting objects, the held object and the allowed contacts it plans with."""
    resting = {n: p.box(scene.objects[n].size) for n, p in scene.initial.items()}
    held = None
    released: set[str] = set()
    out = []
    for i, m in enumerate(motions, 1):
        path = np.asarray(m["path"], dtype=float)
        edits = m.get("edits") or []
        picked = {e["pick"] for e in edits if "pick" in e}
        allowed = frozenset(f"object {n!r}" for n in (picked | released) if n in resting)
        label = f"{m['action']}({', '.join(map(str, m['args']))})"
        out.append(MotionScene(i, int(m["step"]), label, m.get("role", ""), path, dict(resting), held, allowed,
                               dict(scene.obstacles)))
        released = set()
        ee = end_effector(scene.arm, path[-1])
        for e in edits:
            if "pick" in e and e["pick"] in resting:
                box = resting.pop(e["pick"])
                held = (e["pick"], box.size, relative(ee, (box.center[0], box.center[1], box.angle)))
            elif "release" in e and held is not None:
                x, y, th = e["pose"]
                resting[e["release"]] = Box((x, y), held[1], th)
                held = None
                released.add(e["release"])
    return out


def joint_points(arm: ArmSpec, qs: np.ndarray) -> np.ndarray:
    """(K, N + 1, 2): the base, every joint and the tip, for rows of configurations."""
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    bx, by, bth = arm.base
    th = bth + np.cumsum(qs, axis=1)
    lengths = np.asarray(arm.lengths, dtype=float)
    x = np.concatenate((np.full((len(qs), 1), bx), bx + np.cumsum(lengths * np.cos(th), axis=1)), axis=1)
    y = np.concatenate((np.full((len(qs), 1), by), by + np.cumsum(lengths * np.sin(th), axis=1)), axis=1)
    return np.stack((x, y), axis=-1)


def held_corners(arm: ArmSpec, qs: np.ndarray, size: tuple[float, float],
                 grasp: tuple[float, float, float]) -> np.ndarray:
    """(K, 5, 2): the held object's outline (closed) at each configuration."""
    pts = joint_points(arm, qs)
    tip = pts[:, -1]
    eth = arm.base[2] + np.cumsum(np.atleast_2d(qs), axis=1)[:, -1]
    gx, gy, gth = grasp
    c, s = np.cos(eth), np.sin(eth)
    center = np.stack((tip[:, 0] + c * gx - s * gy, tip[:, 1] + s * gx + c * gy), axis=-1)
    quad = corners(center, eth + gth, np.broadcast_to(np.asarray(size, dtype=float) / 2.0, (len(tip), 2)))
    return np.concatenate((quad, quad[:, :1]), axis=1)


def box_strip(box: Box) -> np.ndarray:
    """(5, 2): a box's outline, closed."""
    quad = corners(np.asarray(box.center, dtype=float), np.asarray(box.angle, dtype=float),
                   np.asarray(box.size, dtype=float) / 2.0)
    return np.concatenate((quad, quad[:1]), axis=0)


def torus_strips(path01: np.ndarray, continuous: tuple[bool, bool]) -> list[np.ndarray]:
    """A path over joints 0 and 1 as polylines on the unrolled torus: split where it wraps.

    A segment that goes the short way round across the seam is drawn as two
    pieces, one leaving each side of the square (as the planner moves).
    """
    p = np.asarray(path01, dtype=float)
    if len(p) < 2:
        return [p]
    d = np.diff(p, axis=0)
    w = np.where(np.asarray(continuous, dtype=bool), (d + math.pi) % (2 * math.pi) - math.pi, d)
    cross = np.flatnonzero(np.abs(w - d).max(axis=1) > 1e-9)
    if not len(cross):
        return [p]
    strips, head, lo = [], p[:1], 1  # the current piece starts with head, then p[lo:]
    for k in cross:  # segment k, from p[k] to p[k + 1], goes round: leave one side, enter the other
        strips.append(np.concatenate((head, p[lo:k + 1], (p[k] + w[k])[None])))
        head, lo = np.stack((p[k + 1] - w[k], p[k + 1])), k + 2
    strips.append(np.concatenate((head, p[lo:])))
    return strips


def tree_segments(segments: np.ndarray, continuous: tuple[bool, bool]) -> np.ndarray:
    """(E', 2, 2) segments over joints 0 and 1; a segment across the seam becomes its two pieces."""
    seg = np.asarray(segments, dtype=float)[:, :, :2]
    if not len(seg):
        return seg.reshape(0, 2, 2)
    a, b = seg[:, 0], seg[:, 1]
    d = b - a
    cont = np.asarray(continuous, dtype=bool)
    w = np.where(cont, (d + math.pi) % (2 * math.pi) - math.pi, d)
    cross = np.abs(w - d).max(axis=1) > 1e-9
    first = np.stack((a, a + w), axis=1)
    second = np.stack((b[cross] - w[cross], b[cross]), axis=1)
    return np.concatenate((first, second), axis=0)
