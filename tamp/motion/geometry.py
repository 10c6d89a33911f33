"""Rectangles in the plane: the one separating-axis test, for floats and numpy arrays alike.

Two rectangles (center, rotation (cos, sin), half extents) are disjoint
exactly when one of the four edge normals separates them; this is the whole
narrow phase for boxes, with no FCL call. The same expression serves the
scalar hot path and the vectorised batches, so it is written once.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np

__all__ = ["EPS", "rects_overlap"]

EPS = 1e-9  # touching counts as a collision; the slack leans towards overlap

T = TypeVar("T", float, np.ndarray)


def rects_overlap(dx: T, dy: T, c: T, s: T, hx: T, hy: T, cb: T, sb: T, hxb: T, hyb: T) -> T:
    """True (elementwise) where rectangle a and rectangle b overlap or touch.

    (dx, dy) is b's center minus a's; (c, s) and (cb, sb) are the cos and
    sin of their rotations; (hx, hy), (hxb, hyb) their half extents.
    """
    rc = abs(c * cb + s * sb)  # |cos| of the relative angle
    rs = abs(c * sb - s * cb)  # |sin|
    return ((abs(dx * c + dy * s) <= hx + hxb * rc + hyb * rs + EPS)
            & (abs(dy * c - dx * s) <= hy + hxb * rs + hyb * rc + EPS)
            & (abs(dx * cb + dy * sb) <= hxb + hx * rc + hy * rs + EPS)
            & (abs(dy * cb - dx * sb) <= hyb + hx * rs + hy * rc + EPS))
