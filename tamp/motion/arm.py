"""Planar N-link arm: forward and inverse kinematics.

Angles are relative: joint i rotates link i about the tip of link i-1. The
base pose (x, y, theta) places joint 0 in the world.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp.errors import InputError, UnreachablePose
from tamp.motion.finite import (MAX_ANGLE, describe, require_count, require_finite, require_finite_q, require_numbers,
                                require_scalar)

TWO_PI = 2.0 * math.pi
MAX_EXTENT = 1e6  # the arm's reach (the sum of its lengths), a link's width and the base's |x|, |y| are at most this:
# sums of larger finite numbers overflow to infinity (reach (0, inf), an end effector at inf, IK folded wrongly)

__all__ = ["ArmSpec", "fk", "end_effector", "ik", "reach", "wrap_angles"]


def wrap_angles(q: np.ndarray) -> np.ndarray:
    """Map angles to [-pi, pi), the representative used everywhere in tamp."""
    return (np.asarray(q, dtype=float) + math.pi) % TWO_PI - math.pi


def _pair(lim: object) -> tuple:
    """A joint limit's entries, or the limit itself when it is not a pair (worded by the checks below)."""
    return tuple(lim) if isinstance(lim, (tuple, list)) else (lim,)


@dataclass(frozen=True)
class ArmSpec:
    """What the scene file says about the arm.

    ``limits[i]`` is ``None`` for a continuous joint (angles wrap) or a
    ``(low, high)`` pair for a bounded one.
    """

    lengths: tuple[float, ...]
    widths: tuple[float, ...] = ()
    base: tuple[float, float, float] = (0.0, 0.0, 0.0)
    limits: tuple[tuple[float, float] | None, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.limits, (tuple, list)):
            raise InputError(f"ArmSpec: limits must be one entry per joint, got {self.limits!r}",
                             "give null for a continuous joint or [low, high], e.g. (None, (-1.5, 1.5))")
        require_numbers("ArmSpec", lengths=self.lengths, widths=self.widths, base=self.base,
                        limits=[v for lim in self.limits if lim is not None for v in _pair(lim)])
        require_finite("ArmSpec", lengths=self.lengths, widths=self.widths, base=self.base,
                       limits=[lim for lim in self.limits if lim is not None])
        lengths = tuple(float(v) for v in self.lengths)
        if not lengths:
            raise InputError("an arm needs at least one link", hint="give lengths: [1.0, 1.0]")
        if not all(math.isfinite(v) and v > 0 for v in lengths):
            raise InputError(f"link lengths must be positive numbers, got {list(lengths)}")
        widths = tuple(float(v) for v in self.widths) or tuple(0.1 for _ in lengths)
        if len(widths) != len(lengths):
            raise InputError(
                f"{len(widths)} widths for {len(lengths)} links",
                hint="give one width per link, or none for 0.1 each",
            )
        if not all(math.isfinite(v) and v > 0 for v in widths):
            raise InputError(f"link widths must be positive numbers, got {list(widths)}")
        limits = tuple(self.limits) or tuple(None for _ in lengths)
        if len(limits) != len(lengths):
            raise InputError(
                f"{len(limits)} joint limits for {len(lengths)} joints",
                hint="give one entry per joint: null for continuous or [low, high]",
            )
        clean: list[tuple[float, float] | None] = []
        for i, lim in enumerate(limits):
            if lim is None:
                clean.append(None)
                continue
            if not (isinstance(lim, (tuple, list, np.ndarray)) and len(lim) == 2):
                raise InputError(f"joint {i}: a limit is None (continuous) or (low, high), got {lim!r}",
                                 "e.g. (-1.5, 1.5)")
            lo, hi = (float(v) for v in lim)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise InputError(f"joint {i}: limits [{lo}, {hi}] are empty")
            if not max(abs(lo), abs(hi)) <= MAX_ANGLE:
                raise InputError(f"joint {i}: limits must be within +-{MAX_ANGLE:g} rad, got [{lo:.4g}, {hi:.4g}]",
                                 "a joint that turns without end is continuous: None")
            clean.append((lo, hi))
        base = tuple(float(v) for v in self.base)
        if len(base) != 3 or not all(math.isfinite(v) for v in base):
            raise InputError(f"the arm base is (x, y, theta), got {list(self.base)}")
        if not sum(lengths) <= MAX_EXTENT:
            raise InputError(f"ArmSpec: lengths must add up to at most {MAX_EXTENT:g} (the arm's reach), "
                             f"got {sum(lengths):.4g}", "use units in which the arm is a few units long")
        if not max(widths) <= MAX_EXTENT:
            raise InputError(f"ArmSpec: widths must be at most {MAX_EXTENT:g}, got {max(widths):.4g}")
        if not max(abs(base[0]), abs(base[1])) <= MAX_EXTENT:
            raise InputError(f"ArmSpec: base x and y must be within +-{MAX_EXTENT:g}, got {list(base[:2])}")
        if not abs(base[2]) <= MAX_ANGLE:
            raise InputError(f"ArmSpec: the base's angle theta must be within +-{MAX_ANGLE:g} rad, got {base[2]:.4g}",
                             "the same base 2 pi round: wrap it into [-pi, pi)")
        object.__setattr__(self, "lengths", lengths)
        object.__setattr__(self, "widths", widths)
        object.__setattr__(self, "limits", tuple(clean))
        object.__setattr__(self, "base", base)

    @property
    def dof(self) -> int:
        return len(self.lengths)


def require_arm(where: str, spec: object, name: str = "spec") -> None:
    """InputError unless spec is an ArmSpec."""
    if not isinstance(spec, ArmSpec):
        raise InputError(f"{where}: {name} must be an ArmSpec, got {describe(spec)}",
                         "e.g. ArmSpec(lengths=(1.0, 1.0))")


def reach(spec: ArmSpec) -> tuple[float, float]:
    """Min and max distance from the base that the end effector can reach."""
    require_arm("reach", spec)
    total = sum(spec.lengths)
    longest = max(spec.lengths)
    return max(0.0, 2.0 * longest - total), total


def fk(spec: ArmSpec, q: np.ndarray) -> np.ndarray:
    """Frames of every link and the end effector as rows (x, y, theta).

    Row i < N is the frame of link i (at its joint, x axis along the link);
    row N is the end-effector frame at the tip of the last link.
    """
    return _fk(spec, q, "fk")


def _fk(spec: ArmSpec, q: np.ndarray, where: str) -> np.ndarray:
    require_arm(where, spec)
    require_finite_q(where, q)
    q = np.asarray(q, dtype=float)
    if q.shape != (spec.dof,):
        raise InputError(f"{where}: q must be {spec.dof} numbers (one angle per joint), got shape {q.shape}: "
                         f"configuration has {q.size} joints, the arm has {spec.dof}")
    bx, by, bth = spec.base
    th = bth + np.cumsum(q)
    lengths = np.asarray(spec.lengths)
    xs = bx + np.concatenate(([0.0], np.cumsum(lengths * np.cos(th))))
    ys = by + np.concatenate(([0.0], np.cumsum(lengths * np.sin(th))))
    ths = np.concatenate((th, th[-1:]))
    return np.stack((xs, ys, ths), axis=1)


def end_effector(spec: ArmSpec, q: np.ndarray) -> np.ndarray:
    """End-effector pose (x, y, theta), theta wrapped to [-pi, pi)."""
    pose = _fk(spec, q, "end_effector")[-1].copy()
    pose[2] = float(wrap_angles(pose[2]))
    return pose


def _unreachable(spec: ArmSpec, x: float, y: float, why: str) -> UnreachablePose:
    rmin, rmax = reach(spec)
    bx, by, _ = spec.base
    return UnreachablePose(
        f"pose ({x:.4g}, {y:.4g}) is unreachable: {why}; it is "
        f"{math.hypot(x - bx, y - by):.4g} from the base at ({bx:.4g}, {by:.4g}) "
        f"and the arm reaches radii {rmin:.4g} to {rmax:.4g}",
        hint="move the location within the arm's reach or change the link lengths",
    )


def _in_limits(spec: ArmSpec, q: np.ndarray) -> np.ndarray | None:
    """The representative of q (mod 2 pi per joint) inside the limits, if any."""
    out = wrap_angles(q)
    for i, lim in enumerate(spec.limits):
        if lim is None:
            continue
        lo, hi = lim
        k = math.ceil((lo - out[i]) / TWO_PI)
        cand = out[i] + k * TWO_PI
        if cand > hi + 1e-12:
            return None
        out[i] = min(max(cand, lo), hi)
    return out


def _dedupe(spec: ArmSpec, sols: list[np.ndarray], tol: float = 1e-5) -> list[np.ndarray]:
    """Drop solutions equal on the torus (continuous joints wrap)."""
    kept: list[np.ndarray] = []
    for s in sols:
        if all(np.max(np.abs(wrap_angles(s - k))) > tol for k in kept):
            kept.append(s)
    return kept


def _ik_two_link(spec: ArmSpec, x: float, y: float) -> list[np.ndarray]:
    l1, l2 = spec.lengths
    c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if abs(c2) > 1.0 + 1e-9:
        raise _unreachable(spec, x, y, "outside the annulus the arm sweeps")
    c2 = min(1.0, max(-1.0, c2))
    sols = []
    for q2 in (math.acos(c2), -math.acos(c2)):  # elbow down (+), elbow up (-)
        q1 = math.atan2(y, x) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
        sols.append(np.array([q1, q2]))
    return sols


def _seeds(spec: ArmSpec, n: int, rng: np.random.Generator | None) -> np.ndarray:
    """Start points for numeric IK: random if an rng is given, else a fixed lattice.

    The lattice is a Kronecker sequence (fractional parts of multiples of
    irrational steps), which covers the torus evenly and needs no rng.
    """
    if rng is not None:
        return rng.uniform(-math.pi, math.pi, size=(n, spec.dof))
    steps = np.sqrt(np.array([2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0, 23.0, 29.0]))
    steps = np.resize(steps, spec.dof)
    k = np.arange(1, n + 1)[:, None]
    return (k * steps % 1.0) * TWO_PI - math.pi


def _split_seeds(spec: ArmSpec, x: float, y: float) -> list[np.ndarray]:
    """Exact solutions with two straight sub-chains (links :k and k:), where they exist.

    They cover the edges of the reach (all straight, or folded once), where
    the Jacobian is singular and damped least squares cannot move.
    """
    r = math.hypot(x, y)
    out = []
    for k in range(1, spec.dof):
        l1, l2 = sum(spec.lengths[:k]), sum(spec.lengths[k:])
        if not abs(l1 - l2) - 1e-12 <= r <= l1 + l2 + 1e-12:
            continue
        c2 = min(1.0, max(-1.0, (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)))
        for q2 in dict.fromkeys((math.acos(c2), -math.acos(c2))):
            q = np.zeros(spec.dof)
            q[0] = math.atan2(y, x) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))
            q[k] = q2
            out.append(q)
    return out


def _task(spec: ArmSpec, q: np.ndarray, with_angle: bool) -> tuple[np.ndarray, np.ndarray]:
    """Task-space value (x, y[, theta]) and its Jacobian at q, in the base frame."""
    lengths = np.asarray(spec.lengths)
    th = np.cumsum(q)
    dx = lengths * np.cos(th)
    dy = lengths * np.sin(th)
    # d(tip)/d(q_i) sums the links from i outwards.
    jx = -np.cumsum(dy[::-1])[::-1]
    jy = np.cumsum(dx[::-1])[::-1]
    if with_angle:
        value = np.array([dx.sum(), dy.sum(), th[-1]])
        jac = np.stack((jx, jy, np.ones_like(jx)))
    else:
        value = np.array([dx.sum(), dy.sum()])
        jac = np.stack((jx, jy))
    return value, jac


def _dls(spec: ArmSpec, target: np.ndarray, q: np.ndarray, iters: int = 200) -> np.ndarray | None:
    """Damped least squares from one seed; None if it does not converge."""
    with_angle = target.size == 3
    damping = 1e-2
    for _ in range(iters):
        value, jac = _task(spec, q, with_angle)
        err = target - value
        if with_angle:
            err[2] = float(wrap_angles(err[2]))
        if np.max(np.abs(err)) < 1e-10:
            return q
        jjt = jac @ jac.T + damping**2 * np.eye(jac.shape[0])
        q = q + jac.T @ np.linalg.solve(jjt, err)
    value, _ = _task(spec, q, with_angle)
    err = target - value
    if with_angle:
        err[2] = float(wrap_angles(err[2]))
    return q if np.max(np.abs(err)) < 1e-8 else None


def ik(
    spec: ArmSpec,
    x: float,
    y: float,
    theta: float | None = None,
    *,
    rng: np.random.Generator | None = None,
    seeds: int = 32,
) -> list[np.ndarray]:
    """All distinct joint solutions (within limits) putting the end effector at (x, y).

    Two links: both elbow branches, analytically. More links: damped least
    squares from ``seeds`` starts (a fixed lattice, or drawn from ``rng``),
    deduplicated on the torus. ``theta`` fixes the end-effector orientation
    (three or more links only). Raises ``UnreachablePose`` when no solution
    exists, naming the pose and the arm's reach.
    """
    require_arm("ik", spec)
    require_finite("ik", x=x, y=y)
    require_scalar("ik", x=x, y=y)
    if theta is not None:
        require_finite("ik", theta=theta)
        require_scalar("ik", theta=theta)
    require_count("ik", seeds=seeds)
    if rng is not None and not hasattr(rng, "uniform"):
        raise InputError(f"ik: rng must be a numpy Generator or None, got {describe(rng)}",
                         "e.g. np.random.default_rng(0)")
    bx, by, bth = spec.base
    c, s = math.cos(bth), math.sin(bth)
    lx, ly = c * (x - bx) + s * (y - by), -s * (x - bx) + c * (y - by)
    r = math.hypot(lx, ly)
    rmin, rmax = reach(spec)
    if r > rmax + 1e-9 or r < rmin - 1e-9:
        raise _unreachable(spec, x, y, "outside the annulus the arm sweeps")
    if theta is not None and spec.dof < 3:
        raise InputError(
            f"an end-effector orientation needs at least 3 links, the arm has {spec.dof}",
            hint="give the pose as (x, y) only",
        )
    if spec.dof == 1:
        sols = [np.array([math.atan2(ly, lx)])]
    elif spec.dof == 2:
        sols = _ik_two_link(spec, lx, ly)
    else:
        target = np.array([lx, ly] if theta is None else [lx, ly, theta - bth])
        starts = list(_split_seeds(spec, lx, ly)) + list(_seeds(spec, seeds, rng))
        found = (_dls(spec, target, q0) for q0 in starts)
        sols = [q for q in found if q is not None]
    limited = [q for q in (_in_limits(spec, q) for q in sols) if q is not None]
    if not limited:
        why = "no solution within the joint limits" if sols else "no solution found"
        if theta is not None and sols == []:
            why = f"no solution with orientation {theta:.4g}"
        raise _unreachable(spec, x, y, why)
    return _dedupe(spec, limited)
