"""Shortcutting: make a planner's path shorter without ever clipping an obstacle.

Every new segment is checked at the planner's resolution (cheap, rejects
most bad shortcuts) and then certified whole (``SpaceInfo.certify_motion``);
only segments that pass both enter the path. The planners certify the
segments they hand in, and the pieces of a segment cut by a shortcut are
certified again, so every segment of the output is certified.
"""

from __future__ import annotations

import math
import time

import numpy as np

from tamp.errors import InputError
from tamp.motion.finite import describe, require_count, require_finite
from tamp.motion.spaceinfo import SpaceInfo

__all__ = ["shortcut"]


def shortcut(
    si: SpaceInfo,
    path: np.ndarray,
    rng: np.random.Generator,
    *,
    attempts: int = 40,
    deadline: float | None = None,
) -> np.ndarray:
    """Greedy vertex shortcuts, then ``attempts`` random point-to-point shortcuts.

    The greedy pass jumps from each kept vertex to the farthest vertex it
    finds by bisection (visibility along a path is not monotone, so this is
    a heuristic: a few checks per kept vertex instead of one per vertex).
    At ``deadline`` (a ``time.perf_counter()`` value) it stops and keeps the
    rest of the path as it was.
    """
    if not isinstance(si, SpaceInfo):
        raise InputError(f"shortcut: si must be a SpaceInfo, got {describe(si)}", "e.g. space_info(world)")
    require_finite("shortcut", path=path)
    require_count("shortcut", attempts=attempts)
    if deadline is not None and (isinstance(deadline, bool) or not isinstance(deadline, (int, float))
                                 or math.isnan(deadline)):
        raise InputError(f"shortcut: deadline must be a time.perf_counter() value or None, got {deadline!r}",
                         "e.g. time.perf_counter() + 0.05; None (or inf) for no deadline")
    late = (lambda: False) if deadline is None else (lambda: time.perf_counter() >= deadline)
    space = si.space

    def ok(a: np.ndarray, b: np.ndarray) -> bool:
        return si.check_motion(a, b) and si.certify_motion(a, b)  # the first rejects cheaply

    pts = [np.asarray(p, dtype=float) for p in path]
    # Greedy: from each kept vertex jump to the farthest vertex it sees.
    out = [pts[0]]
    i = 0
    last = len(pts) - 1
    while i < last:
        if late():
            out.extend(pts[i + 1:])
            break
        lo, hi = i + 1, last
        if ok(pts[i], pts[hi]):
            lo = hi
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if ok(pts[i], pts[mid]):
                lo = mid
            else:
                hi = mid
        out.append(pts[lo])
        i = lo
    # Random: join two points inside segments, which cuts corners at vertices.
    for _ in range(attempts):
        nseg = len(out) - 1
        if nseg < 2 or late():
            break
        s1, s2 = sorted(rng.choice(nseg, size=2, replace=False).tolist())
        t1, t2 = rng.random(2)
        a = space.interpolate(out[s1], out[s1 + 1], t1)
        b = space.interpolate(out[s2], out[s2 + 1], t2)
        old = (space.distance(a, out[s1 + 1]) + space.path_length(np.array(out[s1 + 1:s2 + 1]))
               + space.distance(out[s2], b))
        if space.distance(a, b) >= old - 1e-9:
            continue
        if ok(a, b) and si.certify_motion(out[s1], a) and si.certify_motion(b, out[s2 + 1]):
            out = out[:s1 + 1] + [a, b] + out[s2 + 1:]
    return np.array(out)
