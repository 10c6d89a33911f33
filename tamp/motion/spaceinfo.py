"""What a planner may know about the problem: a space, a validity checker, a resolution.

Like OMPL's SpaceInformation: planners call ``sample``, ``distance``,
``steer``, ``is_valid`` and ``check_motion`` and never see the geometry.
Every configuration handed to the checker is counted in ``checks``.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

import numpy as np

from tamp.errors import InputError
from tamp.motion.finite import MAX_ANGLE, describe, require_angles, require_finite, require_finite_q, require_real
from tamp.motion.space import JointSpace, require_step

__all__ = ["Checker", "BatchChecker", "CertifyingChecker", "Pieces", "SpaceInfo", "DEFAULT_RESOLUTION", "FINE_FACTOR"]

DEFAULT_RESOLUTION = 0.02  # rad, max-norm over joints between checked configurations
_CHUNK = 64  # batched checks stop at the first chunk holding a collision
_PROBES, _PROBE_DEN = (4, 2, 6), 8  # the middle, then the quarters (OMPL's bisection order): cheap single checks
# that catch most motions through a thin obstacle before a batch is built (narrow: 0.74x the time of the middle alone)


FINE_FACTOR = 4  # without a certifying checker, "certified" means checked at resolution / FINE_FACTOR
_TWO_PI = 2.0 * math.pi
_CERT_FIRST = 1.5  # certification's first intervals: at most this many resolutions per joint (most are proven)
_CERT_SPLIT = 9  # an unproven interval is cut into at least this many: fewer rounds of batched calls than halving
_CERT_ROWS = 64  # ... or into more, up to about this many pieces in all: a batched call costs about 300 rows,
_CERT_SPLIT_MAX = 32  # ... so a few intervals left are cut finer, in one call, but into no more than this many
_CERT_FLOOR = 1e-7  # rad: an interval this short (per joint) that still cannot be proven free is refused


class Checker(Protocol):
    """All a planner needs: is one configuration collision-free."""

    def is_valid(self, q: np.ndarray) -> bool: ...


@runtime_checkable
class BatchChecker(Checker, Protocol):
    """A checker that checks rows of configurations at once."""

    def first_invalid(self, qs: np.ndarray) -> int: ...


@runtime_checkable
class CertifyingChecker(BatchChecker, Protocol):
    """A checker that proves boxes of configurations free (``spacing``: one number, per row, or rows x joints)."""

    def uncertified(self, qs: np.ndarray, spacing: float | np.ndarray) -> np.ndarray: ...


class Pieces(np.ndarray):
    """A spacing for ``uncertified`` that asks only for straight pieces of motion, not boxes.

    Its values are box widths, |changes| per row and joint, so a checker that proves boxes
    proves each row's box, which contains its piece; ``changes`` (rows x joints, signed) are
    the joint changes across each piece, which runs from row - changes / 2 to row + changes / 2,
    for a checker that can prove just the piece (``Collider.uncertified``: less room, where
    joints turn opposite ways). Make one with ``Pieces.of``; its ``changes`` must be finite.
    """

    changes: np.ndarray

    @classmethod
    def of(cls, changes: np.ndarray) -> "Pieces":
        out = np.abs(changes).view(cls)
        out.changes = changes
        return out


def _require_small(where: str, **values: list[float]) -> None:
    """Joint values past MAX_ANGLE refused (``require_angles``); what is not finite numbers is left to the
    caller's own checks, which word it."""
    for name, value in values.items():
        try:
            top = max(map(abs, value))
            if not math.isfinite(top):
                continue
        except (TypeError, ValueError, OverflowError):  # an int past any float: worded by the checks after
            continue
        if not top <= MAX_ANGLE:
            require_angles(where, **{name: float(top)})


class SpaceInfo:
    """Space + checker + motion validator. ``first_invalid`` on the checker is optional."""

    def __init__(self, space: JointSpace, checker: Checker, resolution: float = DEFAULT_RESOLUTION) -> None:
        require_resolution("SpaceInfo", resolution)
        if not isinstance(space, JointSpace):
            raise InputError(f"SpaceInfo: space must be a JointSpace, got {describe(space)}",
                             "e.g. JointSpace.for_arm(arm), or space_info(world)")
        if not callable(getattr(checker, "is_valid", None)):
            raise InputError(f"SpaceInfo: checker must have is_valid(q) (e.g. a World), got {describe(checker)}")
        self.space = space
        self.checker = checker
        self.resolution = float(resolution)
        self.checks = 0
        self._first_invalid = checker.first_invalid if isinstance(checker, BatchChecker) else self._first_invalid_loop
        self._uncertified = ((getattr(checker, "trusted_uncertified", None) or checker.uncertified)
                             if isinstance(checker, CertifyingChecker) else None)  # the trusted entry: see below
        # The float hot path's checker: configurations it makes are finite by construction (start and goals
        # are checked where they come in), so a checker may offer an entry without its input check.
        self._valid_floats = getattr(checker, "trusted_is_valid", None) or checker.is_valid
        # A checker that only uses angles through cos/sin needs no wrapping of interpolated rows.
        self._periodic = bool(getattr(checker, "periodic", False)) and not bool(np.any(~space.continuous))
        self._l1 = space.l1
        self._plans: dict[int, tuple[tuple[float, ...], tuple[float, ...]]] = {}  # see ``_plan``
        # The planners' hot path (their rows are bounded by construction): straight to its float version on a
        # torus (one call less per step); ``extend_list`` is the same with its inputs checked.
        self._extend_list = ((self._extend_floats2 if space.dim == 2 else self._extend_floats) if self._periodic
                             else self._extend_arrays)

    def _scalar_rows(self) -> int:
        """Rows below which a motion's configurations are checked one at a time (the checker's, if it says)."""
        return int(getattr(self.checker, "scalar_rows", 0))

    # --- space pass-throughs ------------------------------------------------

    @property
    def dim(self) -> int:
        return self.space.dim

    def distance(self, a: np.ndarray, b: np.ndarray) -> float:
        self.space._require("SpaceInfo.distance", a=a, b=b)
        return self.space._norm(self.space._difference(a, b))

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
        self.space._require("SpaceInfo.interpolate", a=a, b=b, t=t)
        return self.space._interpolate(a, b, t)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        return self.space.sample(rng)

    def steer(self, a: np.ndarray, b: np.ndarray, step: float) -> tuple[np.ndarray, bool]:
        self.space._require("SpaceInfo.steer", a=a, b=b)
        require_step("SpaceInfo.steer", step)
        return self.space._steer(a, b, step)

    # --- validity -----------------------------------------------------------

    def _first_invalid_loop(self, qs: np.ndarray) -> int:
        for i, q in enumerate(qs):
            if not self.checker.is_valid(q):
                return i
        return -1

    def is_valid(self, q: np.ndarray) -> bool:
        """Inside the joint limits and collision-free."""
        require_finite_q("SpaceInfo.is_valid", q)
        self.checks += 1
        return self.space._contains(q) and bool(self.checker.is_valid(np.asarray(q, dtype=float)))

    def why(self, q: np.ndarray) -> str:
        """Why q is invalid, for failure messages ('' when the checker cannot say)."""
        require_finite_q("SpaceInfo.why", q)
        if not self.space._contains(q):
            return self._outside(np.asarray(q, dtype=float))
        explain = getattr(self.checker, "why", None)
        return explain(q) if explain is not None else ""

    def _outside(self, q: np.ndarray) -> str:
        """Which joints are outside their limits, with the limits (repr: 3.000000001 is not shown as 3.0)."""
        sp = self.space
        if q.shape != sp.low.shape:
            return f"configuration {q.tolist()} has {q.size} joint values, the space {sp.dim}"
        return "; ".join(f"joint {i} at {float(q[i])!r} is outside its limits [{sp.low[i]:g}, {sp.high[i]:g}]"
                         for i in range(sp.dim)
                         if not sp.continuous[i] and not sp.low[i] - 1e-12 <= q[i] <= sp.high[i] + 1e-12)

    def steps(self, a: np.ndarray, b: np.ndarray, resolution: float | None = None) -> int:
        """Number of segments so consecutive checked configurations are within resolution."""
        if resolution is not None:
            require_resolution("SpaceInfo.steps", resolution)
        self.space._require("SpaceInfo.steps", a=a, b=b)
        return self._steps(self.space._difference(a, b), resolution, "SpaceInfo.steps", a=a, b=b)

    def _steps(self, d: np.ndarray, resolution: float | None = None, where: str = "SpaceInfo", **args) -> int:
        """The segment count; a non-finite difference is a NaN or infinite argument, refused by name."""
        res = self.resolution if resolution is None else resolution
        span = float(np.abs(d).max())
        if not math.isfinite(span):
            _refuse(where, **args)
        return max(1, math.ceil(span / res - 1e-9))

    def _rows(self, a: np.ndarray, d: np.ndarray, n: int, lo: int, hi: int) -> np.ndarray:
        """Configurations a + (i/n) d for i in [lo, hi) (wrapped unless the checker is periodic)."""
        rows = a + (np.arange(lo, hi, dtype=float) * (1.0 / n))[:, None] * d
        return rows if self._periodic else self.space._wrap(rows)

    def check_motion(self, a: np.ndarray, b: np.ndarray, resolution: float | None = None) -> bool:
        """OMPL's checkMotion: every configuration along a -> b at the resolution is valid.

        The end is checked first (a motion towards an invalid configuration
        fails with one check, as in OMPL), then the middle, then the rest in
        batches. For a
        resolution finer than the planner's, both resolutions are checked; a
        checker that offers ``uncertified`` first proves stretches of the
        motion free, and only the configurations outside them are checked.
        """
        if resolution is not None:
            require_resolution("SpaceInfo.check_motion", resolution)
        given = a  # as the caller wrote it: None became a NaN below, which the error must not name
        if type(a) is not np.ndarray or a.dtype.kind != "f":  # complex would be cast with only a warning
            require_real("SpaceInfo.check_motion", a=a)
        try:
            a = np.asarray(a, dtype=float)
            d = self.space._difference(a, b)
        except (TypeError, ValueError, OverflowError):  # not numbers (or an int past any float): worded by name
            self.space._require("SpaceInfo.check_motion", a=given, b=b)
            raise
        n = self._steps(d, resolution, "SpaceInfo.check_motion", a=given, b=b)
        require_angles("SpaceInfo.check_motion", a=a, b=b)
        if resolution is not None and resolution < self.resolution:
            if self._uncertified is not None:
                return self._check_fine(a, d, n)
            if not self.check_motion(a, b):
                return False
        return self._motion_ok(a, d, np.asarray(b, dtype=float), n)

    def extend(self, a: np.ndarray, target: np.ndarray, step: float,
               target_valid: bool = False) -> tuple[np.ndarray, bool, bool]:
        """Steer from a towards target by at most step and check that motion, sharing the work.

        Returns (new configuration, target reached, motion valid). ``target_valid``: the caller
        knows target is valid (a tree node), so a motion that reaches it skips that one check.
        """
        require_step("SpaceInfo.extend", step)
        self.space._require("SpaceInfo.extend", a=a, target=target)
        a, target = np.asarray(a, dtype=float), np.asarray(target, dtype=float)
        if self._periodic:
            b, reached, ok = self._extend_list(a.tolist(), target.tolist(), step, target_valid)
            return np.array(b), reached, ok
        a = np.asarray(a, dtype=float)
        d = self.space._difference(a, target)
        norm = self.space._norm(d)
        if norm <= step:
            b, reached = np.array(target, dtype=float), True
        else:
            d = d * (step / norm)
            b, reached = self.space._wrap(a + d), False
        return b, reached, self._motion_ok(a, d, b, self._steps(d, None, "SpaceInfo.extend", a=a, target=target))

    def extend_list(self, a: list[float], target: list[float], step: float,
                    target_valid: bool = False) -> tuple[list[float], bool, bool]:
        """``extend`` from and to plain lists of floats (a tree's ``rows``), giving a list.

        The planners' hot path (``_extend_list``, the same without the angles' bound): on a torus with a
        periodic checker no array is made unless a motion is long enough for a batch.
        """
        _require_small("SpaceInfo.extend", a=a, target=target)
        return self._extend_list(a, target, step, target_valid)

    def _extend_arrays(self, a: list[float], target: list[float], step: float,
                       target_valid: bool = False) -> tuple[list[float], bool, bool]:
        b, reached, ok = self.extend(np.array(a, dtype=float), np.array(target, dtype=float), step, target_valid)
        return b.tolist(), reached, ok

    def _extend_floats(self, a: list[float], target: list[float], step: float,
                       target_valid: bool = False) -> tuple[list[float], bool, bool]:
        """``extend`` on a torus with a periodic checker, in plain floats up to the batched check.

        A planner calls this once per tree step, so its numpy calls on
        vectors of a few joints (each a microsecond or more) were most of
        an iteration's cost.
        """
        pi, two_pi = math.pi, _TWO_PI
        try:  # not numbers: worded by name below (a try costs nothing while nothing is raised)
            d = [(y - x + pi) % two_pi - pi for x, y in zip(a, target)]
            norm = sum(map(abs, d)) if self._l1 else math.sqrt(sum(v * v for v in d))
            bad = not math.isfinite(norm) or not step >= 0.0
        except (TypeError, ValueError, OverflowError):  # not numbers, or an int past any float
            bad = True
        if bad:  # a NaN step makes a NaN configuration: the trusted entry
            # would pass it (an infinite step is a whole step to the target); a negative one steps away
            require_step("SpaceInfo.extend", step)
            self.space._require("SpaceInfo.extend", a=a, target=target)
            _refuse("SpaceInfo.extend", a=a, target=target, step=step)
        if norm <= step:
            b, reached = list(target), True
        else:
            f = step / norm
            d = [v * f for v in d]
            b, reached = [(x + v + pi) % two_pi - pi for x, v in zip(a, d)], False
        if not (reached and target_valid):  # the end first: most blocked motions fail here, before any set-up
            self.checks += 1
            if not self._valid_floats(b):
                return b, reached, False
        n = math.ceil(max(map(abs, d)) / self.resolution - 1e-9)
        return b, reached, n <= 1 or self._between_ok(a, d, n)

    def _extend_floats2(self, a: list[float], target: list[float], step: float,
                        target_valid: bool = False) -> tuple[list[float], bool, bool]:
        """``_extend_floats`` for two joints (the 2-link scenes), unrolled: the same operations in the
        same order, so the same floats, without the comprehensions, whose set-up was a fifth of a step."""
        pi, two_pi = math.pi, _TWO_PI
        try:  # not numbers (or not two): worded by name below (a try costs nothing while nothing is raised)
            x0, x1 = a
            t0, t1 = target
            d0 = (t0 - x0 + pi) % two_pi - pi
            d1 = (t1 - x1 + pi) % two_pi - pi
            norm = abs(d0) + abs(d1) if self._l1 else math.sqrt(d0 * d0 + d1 * d1)
            bad = not math.isfinite(norm) or not step >= 0.0
        except (TypeError, ValueError, OverflowError):  # not numbers, or an int past any float
            bad = True
        if bad:
            require_step("SpaceInfo.extend", step)
            self.space._require("SpaceInfo.extend", a=a, target=target)
            _refuse("SpaceInfo.extend", a=a, target=target, step=step)
        if norm <= step:
            b, reached = [t0, t1], True
        else:
            f = step / norm
            d0 *= f
            d1 *= f
            b, reached = [(x0 + d0 + pi) % two_pi - pi, (x1 + d1 + pi) % two_pi - pi], False
        if not (reached and target_valid):
            self.checks += 1
            if not self._valid_floats(b):
                return b, reached, False
        n = math.ceil(max(abs(d0), abs(d1)) / self.resolution - 1e-9)
        return b, reached, n <= 1 or self._between_ok2(x0, x1, d0, d1, n)

    def check_motion_list(self, a: list[float], b: list[float], end_valid: bool = False) -> bool:
        """``check_motion(a, b)`` at the resolution from and to plain lists of floats (a tree's ``rows``).

        ``end_valid``: the caller knows b is valid (a tree node, a goal the planner was given), so that
        one check is not made again, as ``extend``'s ``target_valid``.

        The single-tree planners' joins and RRT*'s parent and rewiring motions: on a torus with a
        periodic checker it is ``_extend_floats``'s check (the end, the probes, then the rest one at a
        time when short, else in batches) with no array made for a short motion. The same
        configurations as ``check_motion`` except a short motion's rest (``x + v (i / n)`` against the
        batch's ``x + v (i (1 / n))``), and fewer of them counted: the batch re-checks the probes.
        """
        _require_small("SpaceInfo.check_motion", a=a, b=b)
        return self._check_motion_list(a, b, end_valid)

    def _check_motion_list(self, a: list[float], b: list[float], end_valid: bool = False) -> bool:
        """``check_motion_list`` without the angles' bound: the planners' joins, from their bounded rows."""
        if not self._periodic:
            return self.check_motion(np.array(a, dtype=float), np.array(b, dtype=float))
        pi, two_pi = math.pi, _TWO_PI
        try:  # not numbers: worded by name below (a try costs nothing while nothing is raised)
            d = [(y - x + pi) % two_pi - pi for x, y in zip(a, b)]
            span = max(map(abs, d))
            bad = not math.isfinite(span + sum(d))  # max() passes over a NaN that is not first; the sum does not
        except (TypeError, ValueError, OverflowError):  # not numbers, or an int past any float
            bad = True
        if bad:
            self.space._require("SpaceInfo.check_motion", a=a, b=b)
            _refuse("SpaceInfo.check_motion", a=a, b=b)
        if not end_valid:
            self.checks += 1
            if not self._valid_floats(b):
                return False
        n = max(1, math.ceil(span / self.resolution - 1e-9))
        return n <= 1 or self._between_ok(a, d, n)

    def _plan(self, n: int) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """For a motion of n segments: the probes' fractions in bisection order, then the others' in order."""
        plan = self._plans.get(n)
        if plan is None:
            probes = tuple(dict.fromkeys(i for i in ((num * n) // _PROBE_DEN for num in _PROBES) if 0 < i < n))
            rest = tuple(i / n for i in range(1, n) if i not in probes)
            plan = self._plans[n] = (tuple(i / n for i in probes), rest)
        return plan

    def _between_ok(self, a: list[float], d: list[float], n: int) -> bool:
        """The configurations strictly between a and a + d (n segments): probes from plain floats, then batches."""
        if len(a) == 2:
            return self._between_ok2(a[0], a[1], d[0], d[1], n)
        probes, rest = self._plans.get(n) or self._plan(n)
        pairs = list(zip(a, d))
        if not self._scalar_ok(pairs, probes):
            return False
        if not rest:
            return True
        if len(rest) <= self._scalar_rows():  # a short motion: the rest one at a time, no arrays
            return self._scalar_ok(pairs, rest)
        return self._batches_ok(a, d, n)

    def _between_ok2(self, x0: float, x1: float, d0: float, d1: float, n: int) -> bool:
        """``_between_ok`` for two joints (the 2-link scenes): the same checks, no pairs built."""
        probes, rest = self._plans.get(n) or self._plan(n)
        if not self._scalar_ok2(x0, d0, x1, d1, probes):
            return False
        if not rest:
            return True
        if len(rest) <= self._scalar_rows():
            return self._scalar_ok2(x0, d0, x1, d1, rest)
        return self._batches_ok([x0, x1], [d0, d1], n)

    def _batches_ok(self, a: list[float], d: list[float], n: int) -> bool:
        """Configurations a + (i / n) d for 0 < i < n in batches of ``_CHUNK``, stopping at the first bad one."""
        a_, d_ = np.array(a), np.array(d)
        for lo in range(1, n, _CHUNK):
            hi = min(n, lo + _CHUNK)
            bad = self._first_invalid(a_ + (np.arange(lo, hi, dtype=float) * (1.0 / n))[:, None] * d_)
            if bad >= 0:
                self.checks += bad + 1
                return False
            self.checks += hi - lo
        return True

    def _scalar_ok(self, pairs: list[tuple[float, float]], fractions: tuple[float, ...]) -> bool:
        """Check x + v f per joint ((x, v) in ``pairs``) for each f in order, one at a time; count what was checked."""
        if len(pairs) == 2:
            (x0, v0), (x1, v1) = pairs
            return self._scalar_ok2(x0, v0, x1, v1, fractions)
        is_valid = self._valid_floats
        done = 0
        for f in fractions:
            done += 1
            if not is_valid([x + v * f for x, v in pairs]):
                self.checks += done
                return False
        self.checks += done
        return True

    def _scalar_ok2(self, x0: float, v0: float, x1: float, v1: float, fractions: tuple[float, ...]) -> bool:
        """``_scalar_ok`` for two joints: the same sums without a comprehension per check."""
        is_valid = self._valid_floats
        done = 0
        for f in fractions:
            done += 1
            if not is_valid([x0 + v0 * f, x1 + v1 * f]):
                self.checks += done
                return False
        self.checks += done
        return True

    def _motion_ok(self, a: np.ndarray, d: np.ndarray, b: np.ndarray, n: int) -> bool:
        """The coarse check of a -> b = a + d in n segments: end, probes, then batches."""
        self.checks += 1
        if not self.checker.is_valid(b):
            return False
        # Probe in bisection order, as OMPL's DiscreteMotionValidator does: a motion through an
        # obstacle usually fails at one of these, before any batch is computed.
        for num in _PROBES:
            i = (num * n) // _PROBE_DEN
            if 0 < i < n:
                self.checks += 1
                q = a + d * (i / n)
                if not self.checker.is_valid(q if self._periodic else self.space._wrap(q)):
                    return False
        for lo in range(1, n, _CHUNK):
            hi = min(n, lo + _CHUNK)
            bad = self._first_invalid(self._rows(a, d, n, lo, hi))
            if bad >= 0:
                self.checks += bad + 1
                return False
            self.checks += hi - lo
        return True

    def _check_fine(self, a: np.ndarray, d: np.ndarray, n: int) -> bool:
        """Check a -> a + d at both resolutions (n fine segments), skipping what is proven free."""
        return self._fine_segments(a[None, :], d[None, :], n / max(float(np.abs(d).max()), 1e-300)) < 0

    def _fine_segments(self, starts: np.ndarray, diffs: np.ndarray, fine_per_rad: float) -> int:
        """First of the motions starts[i] -> starts[i] + diffs[i] that fails at both resolutions, or -1.

        The planner-resolution configurations double as certificates: around
        each the checker proves a box of joint changes free, or not. The
        uncertified ones and the fine configurations nearest to them are
        checked exactly, in order along the motions; all in two batched calls.
        """
        span = np.abs(diffs).max(axis=1)
        nc = np.maximum(1, np.ceil(span / self.resolution - 1e-9)).astype(np.int64)
        nf = np.maximum(1, np.ceil(span * fine_per_rad - 1e-9)).astype(np.int64)
        seg_c = np.repeat(np.arange(len(starts)), nc + 1)
        off_c = np.concatenate(([0], np.cumsum(nc + 1)[:-1]))
        j = np.arange(seg_c.size) - off_c[seg_c]
        t_c = j / nc[seg_c]
        coarse = self._along(starts, diffs, seg_c, t_c)
        self.checks += seg_c.size
        unproven = self._uncertified(coarse, (span / nc)[seg_c])
        if not unproven.any():
            return -1
        seg_f = np.repeat(np.arange(len(starts)), nf)
        i = np.arange(seg_f.size) - np.concatenate(([0], np.cumsum(nf)[:-1]))[seg_f] + 1
        near = np.rint(i * (nc[seg_f] / nf[seg_f])).astype(np.int64)
        need_f = unproven[off_c[seg_f] + near]
        need_c = unproven & (j > 0)
        seg = np.concatenate((seg_c[need_c], seg_f[need_f]))
        t = np.concatenate((t_c[need_c], (i / nf[seg_f])[need_f]))
        order = np.lexsort((t, seg))
        seg, t = seg[order], t[order]
        self.checks += seg.size
        bad = self._first_invalid(self._along(starts, diffs, seg, t))
        return -1 if bad < 0 else int(seg[bad])

    def _along(self, starts: np.ndarray, diffs: np.ndarray, seg: np.ndarray, t: np.ndarray) -> np.ndarray:
        rows = starts[seg] + t[:, None] * diffs[seg]
        return rows if self._periodic else self.space._wrap(rows)

    # --- certification: whole segments, not sample points ---------------------

    @property
    def certifies(self) -> bool:
        """Whether ``certify_*`` prove whole segments free (else they check at resolution / 4)."""
        return self._uncertified is not None

    def certify_motion(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Every configuration of the straight motion a -> b is collision-free (proven, see ``certify_path``)."""
        require_finite("SpaceInfo.certify_motion", a=a, b=b)
        require_angles("SpaceInfo.certify_motion", a=a, b=b)
        a = np.asarray(a, dtype=float)
        return self._certified(a[None, :], self.space._difference(a, b)[None, :]) < 0

    def certify_path(self, path: np.ndarray) -> int:
        """Index of the first segment of path not proven collision-free, or -1.

        Each segment is cut into intervals of at most ``_CERT_FIRST`` x
        ``resolution`` per joint. An interval is proven free when every
        part, grown by how far it can move along that piece of the straight
        motion (the checker's levers on the changes of the links' absolute
        angles: ``Pieces``), overlaps nothing. Intervals that are not are cut
        into at least ``_CERT_SPLIT`` pieces (more when few are left, about
        ``_CERT_ROWS`` in all: a batched call costs more than its rows), and
        their centers are checked exactly in the same batched call as the
        pieces (a collision fails the segment), down to ``_CERT_FLOOR`` rad,
        below which the segment is refused. A checker that cannot certify
        gets a sampled check at resolution / 4 instead.
        """
        require_finite("SpaceInfo.certify_path", path=path)
        require_angles("SpaceInfo.certify_path", path=path)
        path = np.asarray(path, dtype=float)
        if len(path) < 2:
            return -1
        if not self.certifies:
            return self.check_path(path, self.resolution / FINE_FACTOR)
        return self._certified(path[:-1], self.space._difference(path[:-1], path[1:]))

    def _certified(self, starts: np.ndarray, diffs: np.ndarray) -> int:
        """First of the motions starts[i] -> starts[i] + diffs[i] not proven free, or -1."""
        if not self.certifies:
            for i, (a, d) in enumerate(zip(starts, diffs)):
                if not self.check_motion(a, a + d, self.resolution / FINE_FACTOR):
                    return i
            return -1
        span = np.abs(diffs).max(axis=1)
        n0 = np.maximum(1, np.ceil(span / (self.resolution * _CERT_FIRST) - 1e-9)).astype(np.int64)
        seg = np.repeat(np.arange(len(starts)), n0)
        k = np.arange(seg.size) - np.repeat(np.cumsum(n0) - n0, n0)
        half = 0.5 / n0[seg]
        tc = (2 * k + 1) * half  # interval centers; [tc - half, tc + half] tile [0, 1]
        low = float((span * (0.5 / n0)).min())  # no interval is shorter (per joint, rad): the floor is far
        first_bad = len(starts)
        e_seg = e_rows = None  # the previous round's unproven centers, checked exactly in this round's call
        while seg.size:  # (seg, tc) stay sorted along the path: filtering and splitting keep the order
            n = seg.size
            m = 0 if e_seg is None else e_seg.size
            d = diffs[seg]
            rows = np.empty((n + m, d.shape[1]))
            np.multiply(tc[:, None], d, out=rows[:n])
            rows[:n] += starts[seg]
            if not self._periodic:
                rows[:n] = self.space._wrap(rows[:n])
            changes = np.zeros_like(rows)  # across each interval: only that piece of the motion is to be proven
            np.multiply((2.0 * half)[:, None], d, out=changes[:n])
            if m:  # a piece of length 0 is its center, proven free when it is free: one batched call, not two
                rows[n:] = e_rows
            self.checks += n + m
            unproven = self._uncertified(rows, Pieces.of(changes))
            if m:
                hit = unproven[n:]
                if hit.any():  # a collision, confirmed by the exact check (in order along the path)
                    bad = self._first_invalid(e_rows[hit])
                    if bad >= 0:
                        first_bad = min(first_bad, int(e_seg[hit][bad]))
                unproven = unproven[:n]
            if low <= _CERT_FLOOR:
                floor = unproven & (half * span[seg] <= _CERT_FLOOR)
                if floor.any():
                    first_bad = min(first_bad, int(seg[floor].min()))
            if first_bad < len(starts):
                unproven &= seg < first_bad
            seg, tc, half = seg[unproven], tc[unproven], half[unproven]
            if not seg.size:
                break
            # The exact check at the unproven centers only rejects early (it never proves anything): it
            # rides in the next round's batched call, a row per unproven interval, so that a collision
            # is found a round after it is first suspected, at no batched call of its own.
            e_seg, e_rows = seg, rows[:n][unproven]
            k = min(_CERT_SPLIT_MAX, max(_CERT_SPLIT, -(-_CERT_ROWS // seg.size)))
            half = half * (1.0 / k)
            low *= 1.0 / k
            # k pieces [tc - k h + 2 i h, tc - k h + 2 (i + 1) h] with centers tc + (2 i + 1 - k) h
            tc = (tc[:, None] + half[:, None] * (2.0 * np.arange(k) + 1.0 - k)).ravel()
            seg, half = np.repeat(seg, k), np.repeat(half, k)
        return -1 if first_bad == len(starts) else first_bad

    def check_path(self, path: np.ndarray, resolution: float | None = None) -> int:
        """Index of the first segment of path that fails at resolution, or -1.

        At a resolution finer than the planner's, with a certifying checker,
        the whole path goes through two batched calls.
        """
        require_finite("SpaceInfo.check_path", path=path)
        if resolution is not None:
            require_resolution("SpaceInfo.check_path", resolution)
        path = np.asarray(path, dtype=float)
        if len(path) < 2:
            return -1
        fine = resolution is not None and resolution < self.resolution and self._uncertified is not None
        if not fine:
            for i in range(len(path) - 1):
                if not self.check_motion(path[i], path[i + 1], resolution):
                    return i
            return -1
        return self._fine_segments(path[:-1], self.space._difference(path[:-1], path[1:]), 1.0 / resolution)


def require_resolution(where: str, resolution: float) -> None:
    """A resolution is a positive finite number of radians: NaN, 0, inf or a string would check nothing or fail late."""
    ok = isinstance(resolution, (int, float, np.floating)) and not isinstance(resolution, bool)
    if not (ok and 0 < resolution < math.inf and resolution < 1e300):  # an int past any float: float() overflows
        raise InputError(f"{where}: resolution must be a positive finite number (rad), got {describe(resolution)}",
                         f"the default is {DEFAULT_RESOLUTION}")


def _refuse(where: str, **args) -> None:
    """Raise the error naming the bad argument (called once a NaN, an infinity or a non-number has shown up)."""
    require_finite(where, **args)
    for name, value in args.items():
        if name != "step" and np.ndim(value) != 1:
            raise InputError(f"{where}: {name} must be a configuration (one angle per joint), got {describe(value)}")
    raise InputError(f"{where}: the motion's joint differences are not finite numbers",  # pragma: no cover
                     "NaN and infinity are not coordinates: check where the numbers come from")
