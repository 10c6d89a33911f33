"""Rectangles as the scene loader needs them: does one box overlap another?"""

from __future__ import annotations

import math

from tamp.motion import Box


def _axes_and_corners(b: Box) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    c, s = math.cos(b.angle), math.sin(b.angle)
    hx, hy = b.size[0] / 2, b.size[1] / 2
    corners = [(b.center[0] + c * dx - s * dy, b.center[1] + s * dx + c * dy)
               for dx, dy in ((hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]
    return [(c, s), (-s, c)], corners


def overlap(a: Box, b: Box, tol: float = 1e-9) -> bool:
    """True when the boxes share area deeper than ``tol`` (touching edges do not overlap)."""
    axes_a, ca = _axes_and_corners(a)
    axes_b, cb = _axes_and_corners(b)
    for ax, ay in axes_a + axes_b:
        pa = [ax * x + ay * y for x, y in ca]
        pb = [ax * x + ay * y for x, y in cb]
        if min(max(pa), max(pb)) - max(min(pa), min(pb)) <= tol:
            return False
    return True
