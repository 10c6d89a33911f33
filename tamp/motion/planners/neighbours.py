"""Nearest neighbours on the joint space: a linear scan for small trees, a periodic KD-tree past a crossover.

Where the compiled exact KD-tree (``_nearest.c``) is built, trees of up to ``COMPILED_MAX_DIM`` joints ask
it for every nearest node instead (``Tree.compiled``), and this module answers their radius queries only;
without it (no C compiler at install, or ``TAMP_PURE_PYTHON=1``), and beyond that many joints, it answers
everything: the same nodes, more slowly on large trees.

A linear scan over a preallocated joints x nodes array costs one vectorised
pass per query and nothing per insertion; it wins up to about ten thousand
nodes (far more than most queries grow). Past
``kd_from_dim(dim)`` nodes (narrow passages, RRT*, long runs) a KD-tree over all but
the newest nodes answers in about log n: scipy's ``cKDTree`` with
``boxsize`` makes every continuous joint periodic (period 2 pi), so its
distances are exactly the space's wrapped ones (euclidean or L1); a bounded
joint gets a period longer than twice its span, so nothing wraps. The
newest nodes (at most an eighth of the indexed ones) are scanned linearly
and the KD-tree is rebuilt when they outgrow that, which keeps insertion
amortised O(log n). ``benchmarks/nn.py`` measures the crossover.

scipy.spatial (about 0.25 s to import) is imported only when a tree first
crosses that size, so the small trees of most queries (and ``tamp run``'s
start-up) never pay for it. The import then happens inside ``plan()`` and is
charged to its time budget; it is made only while at least
``IMPORT_HEADROOM`` seconds of that budget are left, so a small budget is
never overrun by it (the tree keeps scanning, which answers the same).
"""

from __future__ import annotations

import functools
import math
import os
import sys
from typing import Callable

import numpy as np

from tamp.motion.planners.ahead import AHEAD_DIMS, Ahead
from tamp.motion.space import JointSpace

__all__ = ["Neighbours", "kd_from_dim", "IMPORT_HEADROOM", "compiled_kdtree", "backend", "pure_python", "PURE_ENV",
           "COMPILED_MAX_DIM"]

IMPORT_HEADROOM = 1.0  # s of budget left for scipy.spatial's import (0.25 s idle, up to ~0.6 s on a loaded machine)


def kd_from_dim(dim: int, blocks: bool = False) -> int:
    """Tree size past which the KD-tree beats the scan (benchmarks/nn.py, uniform nodes, joints x nodes scan).

    One target at a time (rrt-connect, rrt-star): about 14,000 nodes at 2 joints, 11,000 at 6; at 10 joints
    the KD-tree was still 2.5x slower at 32,000 (KD-trees degrade with the dimension), so it is left to much
    larger trees there. Targets asked in blocks (``blocks``: rrt, goal-bias-rrt through ``nearest_of``) cost
    scipy's ~20 us per call once per block, which moves the crossover to about 2,000-4,000 nodes at 2-3 joints;
    at 6 and 10 joints the block figures cross where the single ones do, so those stay.
    """
    if blocks and dim <= 3:
        return 4000
    return 14000 if dim <= 3 else 11000 if dim <= 7 else 64000

TWO_PI = 2.0 * math.pi
TAIL_SHARE = 8  # the KD-tree is rebuilt when the unindexed newest nodes outgrow 1/TAIL_SHARE of the indexed ones

# Joints up to which trees use the compiled KD-tree (benchmarks/nn.py, uniform nodes, one query and one insertion
# a round): at 2-4 joints 0.06-0.66 of the scan's time at every size from 100 to 32,000 nodes; at 5 it lost at
# 250-1,000 nodes (1.04-1.19x), at 6 between 500 and 4,000 (up to 1.16x) and at 10 from 250 on (3.4x at
# 4,000-8,000: a KD-tree prunes little in many dimensions).
COMPILED_MAX_DIM = 4
PURE_ENV = "TAMP_PURE_PYTHON"  # set (1, yes, true, on): trees use numpy's neighbours even where the kernel is built
_UNSET = ("", "0", "no", "false", "off")  # values of TAMP_PURE_PYTHON that leave the compiled kernel on


def pure_python() -> bool:
    """Whether ``TAMP_PURE_PYTHON`` asks for numpy's neighbours (any value but empty, 0, no, false, off)."""
    return os.environ.get(PURE_ENV, "").strip().lower() not in _UNSET


def compiled_kdtree():
    """The compiled exact KD-tree (``_nearest.c``), or None: not built (no C compiler at install), or
    ``TAMP_PURE_PYTHON=1``. Its answers are this module's scan's; it only makes them cheap at any size."""
    if pure_python():
        return None
    return _compiled_kdtree()


@functools.lru_cache(maxsize=1)
def _compiled_kdtree():
    try:
        from tamp.motion.planners._nearest import KDTree
    except ImportError:  # not built: setup.py's extension is optional
        return None
    return KDTree


def backend() -> str:
    """Which nearest-neighbour code new trees use, and why: for benchmark headers and test messages."""
    if compiled_kdtree() is not None:
        return (f"compiled KD-tree (tamp/motion/planners/_nearest.c) up to {COMPILED_MAX_DIM} joints; "
                "numpy's scan and scipy's KD-tree beyond")
    why = f"{PURE_ENV}={os.environ.get(PURE_ENV)}" if pure_python() else \
        "the compiled KD-tree is not built: pip install compiles it, with a C compiler and Python's headers"
    return f"numpy scan and scipy's KD-tree ({why})"


def kd_tree_loaded() -> bool:
    """Whether scipy.spatial is imported already (by us or anyone): then the KD-tree costs no import."""
    return "scipy.spatial" in sys.modules


@functools.lru_cache(maxsize=1)
def kd_tree_class():
    """scipy's cKDTree, imported the first time a tree crosses ``kd_from_dim`` nodes (see the module doc)."""
    try:
        from scipy.spatial import cKDTree
    except ImportError:  # pragma: no cover  (scipy is a dependency; without it every query is a linear scan)
        return None
    return cKDTree


class Neighbours:
    """Nearest and radius queries over the first ``n`` rows of a growing array, skipping dead rows."""

    def __init__(self, space: JointSpace, kd_from: int | None = None,
                 seconds_left: Callable[[], float] | None = None, blocks: bool = False) -> None:
        self._cont = space.continuous
        self._all_cont = bool(space.continuous.all())
        self._any_cont = bool(space.continuous.any())
        self._l1 = space.l1
        self._ones = np.ones(space.dim)
        self._two = space.dim == 2
        self._three = space.dim == 3
        self._dim_pi = space.dim * math.pi
        self._p = 1 if space.l1 else 2
        self._low = space.low
        self._box = np.where(space.continuous, TWO_PI, 2.0 * (space.high - space.low) + 1.0)
        start = kd_from_dim(space.dim, blocks) if kd_from is None else kd_from
        self._kd_from = start
        self._seconds_left = seconds_left  # the budget's time left: gates scipy's import (None: no budget)
        self._kd = None
        self._kd_ids: np.ndarray | None = None  # KD row -> node index
        self._indexed = 0  # nodes 0..indexed-1 are in the KD-tree (unless dead)
        # The KD-tree's answers for a block of targets asked in order (``nearest_of``): the block, the
        # KD-tree they came from, the block index of the first, and (distance, KD row) per target.
        self._pre_block: np.ndarray | None = None
        self._pre_kd = None
        self._pre_lo = 0
        self._pre: list[tuple[float, int]] = []
        # The unindexed tail for a block's targets, a window of them per numpy pass where that is the scan exactly
        # (ahead.py): the tail scan's fixed cost (~7 us of calls) was most of a query past the crossover.
        self._tail = Ahead() if space.dim in AHEAD_DIMS and space.l1 and self._all_cont else None

    # --- keys for the linear scan -----------------------------------------

    def keys(self, cols: np.ndarray, q: np.ndarray) -> np.ndarray:
        """The L1 distance, or the squared euclidean one, from q to every column (one node per column).

        Nodes are columns (joints x nodes): every pass runs over long contiguous
        rows, 2-3x faster than over rows of a few joints. Continuous joints:
        |wrap(d)| = pi - ||d| - pi| for d in (-2 pi, 2 pi), no remainder needed;
        sums over joints as a product with ones.
        """
        d = cols - q[:, None]
        if self._all_cont:
            np.abs(d, out=d)
            d -= math.pi
            np.abs(d, out=d)
            if self._l1:
                return self._dim_pi - self._ones @ d
            np.subtract(math.pi, d, out=d)
        elif self._any_cont:
            c = self._cont
            d[c] = (d[c] + math.pi) % TWO_PI - math.pi
        if self._l1:
            np.abs(d, out=d)
            return self._ones @ d
        d *= d
        return self._ones @ d

    def _torus_l1_scores(self, cols: np.ndarray, q: np.ndarray) -> np.ndarray:
        """dim x pi minus the L1 distance from q to every column, on a torus: the nearest has the largest."""
        d = cols - q[:, None]
        np.abs(d, out=d)
        d -= math.pi
        np.abs(d, out=d)
        if self._two:  # two or three rows: adds beat the product by ~1 us, and planners/ahead.py adds the same way
            return d[0] + d[1]
        return d[0] + d[1] + d[2] if self._three else self._ones @ d

    def scan_index(self, cols: np.ndarray, q: np.ndarray) -> int:
        """Index of the nearest column, none dead (a tree's common case: its key is not needed)."""
        if self._all_cont and self._l1:
            return int(self._torus_l1_scores(cols, q).argmax())
        return int(self.keys(cols, q).argmin())

    def scan_nearest(self, cols: np.ndarray, dead: np.ndarray | None, q: np.ndarray) -> tuple[int, float]:
        """(index, key) of the nearest live column: for L1 on a torus, the largest sum of ||d| - pi|."""
        if self._all_cont and self._l1 and dead is None:
            s = self._torus_l1_scores(cols, q)
            j = int(s.argmax())
            return j, self._dim_pi - float(s[j])
        keys = self.keys(cols, q)
        if dead is not None:
            keys[dead] = np.inf
        j = int(keys.argmin())
        return j, float(keys[j])

    # --- the KD-tree over the older nodes -----------------------------------

    def _embed(self, q: np.ndarray) -> np.ndarray:
        x = q - self._low
        if self._any_cont:
            x = np.where(self._cont, np.mod(x, TWO_PI), x)
            x = np.where(x >= self._box, x - self._box, x)  # mod can round up to the period itself
        return x

    def _refresh(self, data: np.ndarray, n: int, dead: np.ndarray | None) -> None:
        """Index every node when the unindexed tail outgrows an eighth of the indexed ones."""
        if n < self._kd_from:
            return
        if self._kd is not None and n - self._indexed <= max(256, self._indexed // TAIL_SHARE):
            return
        if (self._kd is None and self._seconds_left is not None and not kd_tree_loaded()
                and self._seconds_left() < IMPORT_HEADROOM):
            self._kd_from = math.inf  # too little budget left to import scipy: scan to the end of this query
            return
        kd_tree = kd_tree_class()
        if kd_tree is None:
            self._kd_from = math.inf
            return
        ids = np.arange(n) if dead is None else np.flatnonzero(~dead[:n])
        self._kd = kd_tree(self._embed(data[ids]), boxsize=self._box, balanced_tree=False, compact_nodes=False)
        self._kd_ids, self._indexed = ids, n

    @property
    def kd_from(self) -> float:
        """Below this many nodes (and with no dead ones) a query is a plain scan."""
        return self._kd_from

    def invalidate(self) -> None:
        """Nodes died: rebuild from the live ones at the next query."""
        self._kd, self._indexed = None, 0

    def nearest(self, data: np.ndarray, cols: np.ndarray, n: int, dead: np.ndarray | None, q: np.ndarray) -> int:
        """``data``: the nodes as rows (for the KD-tree); ``cols``: the same as columns (for the scan)."""
        self._refresh(data, n, dead)
        if self._kd is None:
            return self.scan_nearest(cols[:, :n], None if dead is None else dead[:n], q)[0]
        dist, row = self._kd.query(self._embed(q), p=self._p)
        best, best_key = int(self._kd_ids[row]), (dist if self._l1 else dist * dist)
        lo = self._indexed
        if lo < n:
            j, key = self.scan_nearest(cols[:, lo:n], None if dead is None else dead[lo:n], q)
            if key < best_key:
                best = lo + j
        return best

    def nearest_of(self, data: np.ndarray, cols: np.ndarray, n: int, dead: np.ndarray | None,
                   block: np.ndarray, k: int, rows: list[list[float]] | None = None,
                   target: list[float] | None = None) -> int:
        """``nearest(..., block[k])`` for targets asked in order: the KD-tree answers the rest of the block at once.

        One scipy call costs ~20 us however few points it is given, ~1 us a point in a batch. The answers
        are the KD-tree's for the same points, kept while that KD-tree is (a rebuild, or dead nodes, ask
        again), and the unindexed tail is scanned as in ``nearest`` (given ``rows``, the nodes as lists, a
        window of targets at a time, ahead.py; ``target``: ``block[k]`` as a list): the same answer, ties too.
        """
        self._refresh(data, n, dead)
        kd = self._kd
        if kd is None:
            return self.scan_nearest(cols[:, :n], None if dead is None else dead[:n], block[k])[0]
        j = k - self._pre_lo
        if block is not self._pre_block or kd is not self._pre_kd or not 0 <= j < len(self._pre):
            dist, kd_rows = kd.query(self._embed(block[k:]), p=self._p)  # not ``rows``: the nodes, passed on below
            self._pre = list(zip(dist.tolist(), kd_rows.tolist()))
            self._pre_block, self._pre_kd, self._pre_lo, j = block, kd, k, 0
        dist, row = self._pre[j]
        best, best_key = int(self._kd_ids[row]), (dist if self._l1 else dist * dist)
        lo = self._indexed
        if lo < n:
            if self._tail is not None and dead is None and rows is not None:
                j, score = self._tail.nearest_from(cols, rows, lo, n, block, k, 1, target)
                if self._dim_pi - score < best_key:
                    best = j
                return best
            j, key = self.scan_nearest(cols[:, lo:n], None if dead is None else dead[lo:n], block[k])
            if key < best_key:
                best = lo + j
        return best

    def near(self, data: np.ndarray, cols: np.ndarray, n: int, dead: np.ndarray | None, q: np.ndarray,
             radius: float) -> np.ndarray:
        """Live nodes within radius of q, nearest first (ties by index)."""
        self._refresh(data, n, dead)
        bound = radius if self._l1 else radius * radius
        if self._kd is None:
            keys = self.keys(cols[:, :n], q)
            if dead is not None:
                keys[dead[:n]] = np.inf
            idx = np.flatnonzero(keys <= bound)
            return idx[np.argsort(keys[idx], kind="stable")]
        rows = self._kd.query_ball_point(self._embed(q), radius * (1 + 1e-12), p=self._p)
        idx = self._kd_ids[np.asarray(rows, dtype=np.int64)]
        lo = self._indexed
        if lo < n:
            tail = lo + np.arange(n - lo)
            if dead is not None:
                tail = tail[~dead[lo:n]]
            idx = np.concatenate((idx, tail))
        keys = self.keys(cols[:, idx], q)
        keep = keys <= bound
        idx, keys = idx[keep], keys[keep]
        order = np.lexsort((idx, keys))
        return idx[order]
