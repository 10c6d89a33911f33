"""Nearest neighbours of targets known ahead (a sampler's block), answered a window at a time.

A tree scan for one target is about seven numpy calls whose fixed cost is
most of the time below a few thousand nodes. Targets drawn in blocks are
known before they are used, so a window of them is scanned against the
nodes present then in one set of calls, and each target's answer is
completed when it is used by scanning, in plain floats, only the nodes
added since. The arithmetic is the scan's own (``|(|c - q| - pi)|`` summed
over two joints, the same IEEE operations) and ties go to the lowest index
as ``argmax`` gives them, so the answer is the one-target scan's, exactly.

Only the cases where that identity is plain to see are taken: two or three
continuous joints under L1 (the scan adds its rows left to right; with more
joints it sums through a matrix product, whose order of additions is BLAS's).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["Ahead", "WINDOW", "AHEAD_DIMS"]

AHEAD_DIMS = (2, 3)  # joints for which the window's sums are the scan's (Neighbours._torus_l1_scores adds rows)

WINDOW = 16  # targets scanned together: the calls' cost shared, while the tail scanned per target stays short


class Ahead:
    """Window answers for ``block[k::stride]``: (index, score) among the first ``base`` nodes of a tree."""

    def __init__(self, window: int = WINDOW) -> None:
        self._window = window
        self._block: np.ndarray | None = None
        self._k0 = 0
        self._stride = 1
        self._lo = 0  # nodes lo..base-1 were scanned for the window (lo > 0: a KD-tree holds the ones before)
        self._base = 0
        self._best: list[int] = []
        self._score: list[float] = []

    def nearest(self, cols: np.ndarray, rows: list[list[float]], n: int, block: np.ndarray, k: int,
                stride: int, row: list[float] | None = None, dead: np.ndarray | None = None) -> int:
        """Index of the node of ``cols[:, :n]`` nearest to ``block[k]`` (L1 on a 2- or 3-torus), the scan's answer.

        ``stride``: the caller asks for every stride-th target of the block (two trees take turns);
        ``row``: ``block[k]`` as a list, if the caller has it; ``dead``: as ``nearest_from``'s.
        """
        j, r = divmod(k - self._k0, stride)
        if (block is not self._block or stride != self._stride or r or not 0 <= j < len(self._best)
                or n < self._base or self._lo):
            self._scan(cols, 0, n, block, k, stride, dead)
            j = 0
        if self._base < n:  # the nodes added since the window was scanned, in ascending order: a tie keeps best
            return _tail(rows, self._base, n, block[k].tolist() if row is None else row, self._best[j],
                         self._score[j])[0]
        return self._best[j]

    def nearest_from(self, cols: np.ndarray, rows: list[list[float]], lo: int, n: int, block: np.ndarray, k: int,
                     stride: int, row: list[float] | None = None, dead: np.ndarray | None = None) -> tuple[int, float]:
        """(index, score) of the node of ``cols[:, lo:n]`` (lo < n) nearest to ``block[k]``: the scan's
        ``argmax`` of ``dim pi - distance`` and its value, the first of ties. ``lo``: the nodes before it are
        answered elsewhere (a KD-tree's), so a window of targets shares the tail's numpy calls. ``dead``: a
        mask over the nodes (not all of ``lo:n`` dead) never to answer; the caller ``reset``s when it changes."""
        j, r = divmod(k - self._k0, stride)
        if (block is not self._block or stride != self._stride or r or not 0 <= j < len(self._best)
                or n < self._base or lo != self._lo):
            self._scan(cols, lo, n, block, k, stride, dead)
            j = 0
        best, score = self._best[j], self._score[j]
        if self._base < n:  # the nodes added since the window was scanned, in ascending order: a tie keeps best
            return _tail(rows, self._base, n, block[k].tolist() if row is None else row, best, score)
        return best, score

    def reset(self) -> None:
        """Forget the window (nodes died: its answers may be dead nodes)."""
        self._block = None

    def _scan(self, cols: np.ndarray, lo: int, n: int, block: np.ndarray, k: int, stride: int,
              dead: np.ndarray | None = None) -> None:
        targets = block[k:k + stride * self._window:stride]
        d = cols[:, None, lo:n] - targets.T[:, :, None]  # joints x targets x nodes: c - q, as the one-target scan
        np.abs(d, out=d)
        d -= math.pi
        np.abs(d, out=d)
        s = d[0] + d[1] if len(d) == 2 else d[0] + d[1] + d[2]
        if dead is not None:
            s[:, dead[lo:n]] = -math.inf
        best = s.argmax(axis=1)
        self._score = s[np.arange(len(best)), best].tolist()
        self._best = (best + lo).tolist() if lo else best.tolist()
        self._block, self._k0, self._stride, self._lo, self._base = block, k, stride, lo, n


def _tail(rows: list[list[float]], lo: int, n: int, q: list[float], best: int, score: float) -> tuple[int, float]:
    """The best of ``best`` (with ``score``) and nodes lo..n-1, in plain floats with the scan's operations."""
    pi = math.pi
    if len(q) == 2:
        q0, q1 = q
        for i in range(lo, n):
            c0, c1 = rows[i]
            s = abs(abs(c0 - q0) - pi) + abs(abs(c1 - q1) - pi)
            if s > score:
                best, score = i, s
        return best, score
    q0, q1, q2 = q
    for i in range(lo, n):
        c0, c1, c2 = rows[i]
        s = abs(abs(c0 - q0) - pi) + abs(abs(c1 - q1) - pi) + abs(abs(c2 - q2) - pi)
        if s > score:
            best, score = i, s
    return best, score
