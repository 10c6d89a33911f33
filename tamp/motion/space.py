"""Joint space of the arm: continuous joints live on a circle, bounded ones on an interval.

Metric: Euclidean (default) or L1 (OMPL's compound-space metric, the sum of
joint distances) over per-joint differences, where a continuous joint's
difference is taken the short way round (wrapped to [-pi, pi)). The same
metric gives nearest neighbours, steering and every reported path length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tamp.errors import InputError
from tamp.motion.arm import ArmSpec

TWO_PI = 2.0 * math.pi

__all__ = ["JointSpace", "METRICS"]

METRICS = ("euclidean", "l1")


@dataclass(frozen=True, eq=False)
class JointSpace:
    """Per-joint mixed space: ``continuous[i]`` wraps, else ``[low[i], high[i]]``; ``metric`` one of METRICS."""

    low: np.ndarray
    high: np.ndarray
    continuous: np.ndarray
    metric: str = "euclidean"

    def __post_init__(self) -> None:
        if self.metric not in METRICS:
            raise InputError(f"unknown joint-space metric {self.metric!r}", hint=f"choose one of {', '.join(METRICS)}")
        low = np.asarray(self.low, dtype=float).copy()
        high = np.asarray(self.high, dtype=float).copy()
        cont = np.asarray(self.continuous, dtype=bool).copy()
        if not (low.shape == high.shape == cont.shape and low.ndim == 1):
            raise InputError("joint space bounds must be 1-D arrays of equal length")
        low[cont], high[cont] = -math.pi, math.pi
        if np.any(low >= high):
            raise InputError(f"empty joint interval: low {low.tolist()} high {high.tolist()}")
        for name, arr in (("low", low), ("high", high), ("continuous", cont)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "_span", high - low)
        object.__setattr__(self, "_all_continuous", bool(cont.all()))
        object.__setattr__(self, "_any_continuous", bool(cont.any()))

    @classmethod
    def for_arm(cls, spec: ArmSpec, metric: str = "euclidean") -> "JointSpace":
        lows = [(-math.pi if lim is None else lim[0]) for lim in spec.limits]
        highs = [(math.pi if lim is None else lim[1]) for lim in spec.limits]
        return cls(np.array(lows), np.array(highs), np.array([lim is None for lim in spec.limits]), metric)

    @classmethod
    def torus(cls, dim: int, metric: str = "euclidean") -> "JointSpace":
        return cls(np.full(dim, -math.pi), np.full(dim, math.pi), np.ones(dim, dtype=bool), metric)

    @property
    def l1(self) -> bool:
        return self.metric == "l1"

    @property
    def metric_name(self) -> str:
        """How lengths are measured, in words (for results and reports)."""
        return "sum of joint distances on the torus (rad, L1)" if self.l1 else "euclidean on the torus (rad)"

    def norm(self, d: np.ndarray) -> float:
        """Length of one difference vector in the space's metric."""
        return float(np.abs(d).sum()) if self.l1 else math.sqrt(float(np.dot(d, d)))

    def norms(self, d: np.ndarray) -> np.ndarray:
        """Length of every row of differences."""
        return np.abs(d).sum(axis=1) if self.l1 else np.sqrt(np.einsum("ij,ij->i", d, d))

    @property
    def dim(self) -> int:
        return int(self.low.size)

    @property
    def max_extent(self) -> float:
        """Largest possible distance between two configurations."""
        span = np.where(self.continuous, math.pi, self.high - self.low)
        return self.norm(span)

    @property
    def extent_sum(self) -> float:
        """Sum of the joints' extents (pi for a continuous joint): OMPL's maximum extent of the same joints."""
        return float(np.sum(np.where(self.continuous, math.pi, self.high - self.low)))

    @property
    def measure(self) -> float:
        """Volume of the space (used by RRT*'s rewiring radius)."""
        return float(np.prod(self.high - self.low))

    def wrap(self, q: np.ndarray) -> np.ndarray:
        """Continuous joints to [-pi, pi); bounded joints untouched."""
        q = np.asarray(q, dtype=float)
        if not self._any_continuous:
            return q
        wrapped = (q + math.pi) % TWO_PI - math.pi
        if self._all_continuous:
            return wrapped
        return np.where(self.continuous, wrapped, q)

    def difference(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """b - a, the short way round on continuous joints (broadcasts)."""
        d = np.subtract(b, a)
        if not self._any_continuous:
            return d
        wrapped = (d + math.pi) % TWO_PI - math.pi
        if self._all_continuous:
            return wrapped
        return np.where(self.continuous, wrapped, d)

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        return self.norm(self.difference(a, b))

    def distances(self, a: np.ndarray, qs: np.ndarray) -> np.ndarray:
        """Distance from a to every row of qs."""
        return self.norms(self.difference(a, qs))

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: float | np.ndarray) -> np.ndarray:
        """Point(s) a fraction t of the way from a to b along the short way."""
        t = np.asarray(t, dtype=float)
        d = self.difference(a, b)
        if t.ndim == 0:
            return self.wrap(a + t * d)
        return self.wrap(a + t[:, None] * d)

    def steer(self, a: np.ndarray, b: np.ndarray, step: float) -> tuple[np.ndarray, bool]:
        """Move from a towards b by at most ``step``; also say whether b was reached."""
        d = self.difference(a, b)
        n = self.norm(d)
        if n <= step:
            return np.array(b, dtype=float), True
        return self.wrap(a + d * (step / n)), False

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """Uniform in the box of limits (one draw per joint from ``rng``)."""
        return self.low + self._span * rng.random(self.low.size)

    def samples(self, rng: np.random.Generator, k: int) -> np.ndarray:
        """k uniform samples as rows: the same numbers as k calls of ``sample`` (the generator fills in order)."""
        return self.low + self._span * rng.random((k, self.low.size))

    def contains(self, q: np.ndarray) -> bool:
        """Within the limits of every bounded joint (continuous joints always are)."""
        q = np.asarray(q, dtype=float)
        if q.shape != self.low.shape:
            return False
        inside = (q >= self.low - 1e-12) & (q <= self.high + 1e-12)
        return bool(np.all(inside | self.continuous))

    def path_length(self, path: np.ndarray) -> float:
        path = np.asarray(path, dtype=float)
        if len(path) < 2:
            return 0.0
        return float(np.sum(self.norms(self.difference(path[:-1], path[1:]))))
