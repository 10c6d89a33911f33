"""Nearest neighbours of targets known ahead (a sampler's block), answered a window at a time.

A tree scan for one target is about seven numpy calls whose fixed cost is
most of the time below a few thousand nodes. Targets drawn in blocks are
known before they are used, so a window of them is scanned against the
nodes present then in one set of calls, and each target's answer is
completed when it is used by scanning, in plain floats, only the nodes
added since. The arithmetic is the scan's own (``|(|c - q| - pi)|`` summed
over two joints, the same IEEE operations) and ties go to the lowest index
as ``argmax`` gives them, so the answer is the one-target scan's, exactly.

Only the case where that identity is plain to see is taken: two continuous
joints under L1 (the scan adds its two rows; with more joints it sums
through a matrix product, whose order of additions is BLAS's).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["Ahead", "WINDOW"]

WINDOW = 16  # targets scanned together: the calls' cost shared, while the tail scanned per target stays short


class Ahead:
    """Window answers for ``block[k::stride]``: (index, score) among the first ``base`` nodes of a tree."""

    def __init__(self, window: int = WINDOW) -> None:
        self._window = window
        self._block: np.ndarray | None = None
        self._k0 = 0
        self._stride = 1
        self._base = 0  # nodes 0..base-1 were scanned for the window
        self._best: list[int] = []
        self._score: list[float] = []

    def nearest(self, cols: np.ndarray, rows: list[list[float]], n: int, block: np.ndarray, k: int,
                stride: int, row: list[float] | None = None) -> int:
        """Index of the node of ``cols[:, :n]`` nearest to ``block[k]`` (L1 on a 2-torus), the scan's answer.

        ``stride``: the caller asks for every stride-th target of the block (two trees take turns);
        ``row``: ``block[k]`` as a list, if the caller has it.
        """
        j, r = divmod(k - self._k0, stride)
        if block is not self._block or stride != self._stride or r or not 0 <= j < len(self._best) or n < self._base:
            self._scan(cols, n, block, k, stride)
            j = 0
        best, score = self._best[j], self._score[j]
        if self._base < n:  # the nodes added since the window was scanned, in ascending order: a tie keeps best
            pi = math.pi
            q0, q1 = block[k].tolist() if row is None else row
            for i in range(self._base, n):
                c0, c1 = rows[i]
                s = abs(abs(c0 - q0) - pi) + abs(abs(c1 - q1) - pi)
                if s > score:
                    best, score = i, s
        return best

    def _scan(self, cols: np.ndarray, n: int, block: np.ndarray, k: int, stride: int) -> None:
        targets = block[k:k + stride * self._window:stride]
        d = cols[:, None, :n] - targets.T[:, :, None]  # joints x targets x nodes: c - q, as the one-target scan
        np.abs(d, out=d)
        d -= math.pi
        np.abs(d, out=d)
        s = d[0] + d[1]
        best = s.argmax(axis=1)
        self._best = best.tolist()
        self._score = s[np.arange(len(best)), best].tolist()
        self._block, self._k0, self._stride, self._base = block, k, stride, n
