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
from tamp.motion.arm import ArmSpec, require_arm
from tamp.motion.finite import describe, require_angles, require_count, require_finite, require_real

TWO_PI = 2.0 * math.pi

__all__ = ["JointSpace", "METRICS", "require_step"]

METRICS = ("euclidean", "l1")
_UNSET = object()  # JointSpace._require: no t given


@dataclass(frozen=True, eq=False)
class JointSpace:
    """Per-joint mixed space: ``continuous[i]`` wraps, else ``[low[i], high[i]]``; ``metric`` one of METRICS."""

    low: np.ndarray
    high: np.ndarray
    continuous: np.ndarray
    metric: str = "euclidean"

    def __post_init__(self) -> None:
        if not isinstance(self.metric, str) or self.metric not in METRICS:
            raise InputError(f"unknown joint-space metric {self.metric!r}", hint=f"choose one of {', '.join(METRICS)}")
        require_real("JointSpace", low=self.low, high=self.high)
        if np.asarray(self.continuous).dtype.kind not in "biu":
            raise InputError(f"JointSpace: continuous must be booleans (one per joint), got {describe(self.continuous)}",
                             "e.g. np.array([True, False])")
        try:
            low = np.asarray(self.low, dtype=float).copy()
            high = np.asarray(self.high, dtype=float).copy()
        except OverflowError:  # an int beyond any float
            raise InputError(f"JointSpace: low and high must be finite numbers, got {describe(self.low)} and "
                             f"{describe(self.high)}", "joint limits in radians, e.g. [-1.5, 1.5]") from None
        cont = np.asarray(self.continuous, dtype=bool).copy()
        if not (low.shape == high.shape == cont.shape and low.ndim == 1):
            raise InputError("joint space bounds must be 1-D arrays of equal length")
        bounded = ~cont
        require_finite("JointSpace", low=low[bounded], high=high[bounded])  # a continuous joint's are ignored
        require_angles("JointSpace", low=low[bounded], high=high[bounded])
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
        require_arm("JointSpace.for_arm", spec)
        lows = [(-math.pi if lim is None else lim[0]) for lim in spec.limits]
        highs = [(math.pi if lim is None else lim[1]) for lim in spec.limits]
        return cls(np.array(lows), np.array(highs), np.array([lim is None for lim in spec.limits]), metric)

    @classmethod
    def torus(cls, dim: int, metric: str = "euclidean") -> "JointSpace":
        require_count("JointSpace.torus", dim=dim)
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
        self._require("JointSpace.norm", d=d)
        return self._norm(d)

    def _norm(self, d: np.ndarray) -> float:
        return float(np.abs(d).sum()) if self.l1 else math.sqrt(float(np.dot(d, d)))

    def norms(self, d: np.ndarray) -> np.ndarray:
        """Length of every row of differences."""
        self._require("JointSpace.norms", d=d)
        return self._norms(d)

    def _norms(self, d: np.ndarray) -> np.ndarray:
        return np.abs(d).sum(axis=1) if self.l1 else np.sqrt(np.einsum("ij,ij->i", d, d))

    def _require(self, where: str, t: object = _UNSET, **values: object) -> None:
        """Finite numbers (``require_finite``), and configurations with one value per joint: numpy would
        broadcast a 3-vector against a 2-joint space and answer for a space that is not this one."""
        require_finite(where, **values) if t is _UNSET else require_finite(where, t=t, **values)
        require_angles(where, **values)
        n = self.low.size
        for name, value in values.items():
            shape = np.shape(value)
            if not shape or shape[-1] != n:
                raise InputError(f"{where}: {name} must have {n} joint values (one per joint), got shape {shape}",
                                 f"this space has {n} joints")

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

    # The public methods refuse NaN and infinity by name (a NaN angle wraps to NaN, which every
    # comparison then passes); the underscored ones are the same arithmetic for SpaceInfo and the
    # planners, whose numbers are finite by construction (their start and goals were checked).

    def wrap(self, q: np.ndarray) -> np.ndarray:
        """Continuous joints to [-pi, pi); bounded joints untouched."""
        self._require("JointSpace.wrap", q=q)
        return self._wrap(q)

    def _wrap(self, q: np.ndarray) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if not self._any_continuous:
            return q
        wrapped = (q + math.pi) % TWO_PI - math.pi
        if self._all_continuous:
            return wrapped
        return np.where(self.continuous, wrapped, q)

    def difference(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """b - a, the short way round on continuous joints (broadcasts)."""
        self._require("JointSpace.difference", a=a, b=b)
        return self._difference(a, b)

    def _difference(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        d = np.subtract(b, a)
        if not self._any_continuous:
            return d
        wrapped = (d + math.pi) % TWO_PI - math.pi
        if self._all_continuous:
            return wrapped
        return np.where(self.continuous, wrapped, d)

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        self._require("JointSpace.distance", a=a, b=b)
        return self._norm(self._difference(a, b))

    def distances(self, a: np.ndarray, qs: np.ndarray) -> np.ndarray:
        """Distance from a to every row of qs."""
        self._require("JointSpace.distances", a=a, qs=qs)
        return self._distances(a, qs)

    def _distances(self, a: np.ndarray, qs: np.ndarray) -> np.ndarray:
        return self._norms(self._difference(a, qs))

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: float | np.ndarray) -> np.ndarray:
        """Point(s) a fraction t of the way from a to b along the short way."""
        self._require("JointSpace.interpolate", a=a, b=b, t=t)
        return self._interpolate(a, b, t)

    def _interpolate(self, a: np.ndarray, b: np.ndarray, t: float | np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        d = self._difference(a, b)
        if t.ndim == 0:
            return self._wrap(a + t * d)
        return self._wrap(a + t[:, None] * d)

    def steer(self, a: np.ndarray, b: np.ndarray, step: float) -> tuple[np.ndarray, bool]:
        """Move from a towards b by at most ``step`` (>= 0; infinite: all the way); also say whether b was reached."""
        self._require("JointSpace.steer", a=a, b=b)
        require_step("JointSpace.steer", step)
        return self._steer(a, b, step)

    def _steer(self, a: np.ndarray, b: np.ndarray, step: float) -> tuple[np.ndarray, bool]:
        d = self._difference(a, b)
        n = self._norm(d)
        if n <= step:
            return np.array(b, dtype=float), True
        return self._wrap(a + d * (step / n)), False

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """Uniform in the box of limits (one draw per joint from ``rng``)."""
        return self.low + self._span * rng.random(self.low.size)

    def samples(self, rng: np.random.Generator, k: int) -> np.ndarray:
        """k uniform samples as rows: the same numbers as k calls of ``sample`` (the generator fills in order)."""
        require_count("JointSpace.samples", k=k)
        return self.low + self._span * rng.random((k, self.low.size))

    def contains(self, q: np.ndarray) -> bool:
        """Within the limits of every bounded joint (continuous joints always are)."""
        self._require("JointSpace.contains", q=q)
        return self._contains(q)

    def _contains(self, q: np.ndarray) -> bool:
        q = np.asarray(q, dtype=float)
        if q.shape != self.low.shape:
            return False
        inside = (q >= self.low - 1e-12) & (q <= self.high + 1e-12)
        return bool(np.all(inside | self.continuous))

    def path_length(self, path: np.ndarray) -> float:
        self._require("JointSpace.path_length", path=path)
        return self._path_length(path)

    def _path_length(self, path: np.ndarray) -> float:
        path = np.asarray(path, dtype=float)
        if len(path) < 2:
            return 0.0
        return float(np.sum(self._norms(self._difference(path[:-1], path[1:]))))


def require_step(where: str, step: float) -> None:
    """A step is a number >= 0 (infinity: the whole way); NaN or a negative one is refused by name."""
    try:
        ok = float(step) >= 0.0
    except (TypeError, ValueError, OverflowError):  # an int beyond any float too
        ok = False
    if not ok or isinstance(step, bool):
        raise InputError(f"{where}: step must be a number >= 0, got {describe(step)}",
                         "a step is how far to move towards the target (inf: all the way)")
