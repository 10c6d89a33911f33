"""Uniform and goal-biased targets drawn from the generator in blocks, for the planners' loops.

One ``rng.random`` call costs about a microsecond however few numbers it
draws, and a planner draws one target per iteration. Drawing a block at
once gives the same targets in the same order as one draw per iteration
(the generator fills arrays in order), and lets a tree answer the nearest
neighbours of a whole block in one call (``Tree.nearest_of``).

Uniform samples (``bias`` 0) are rows of one ``JointSpace.samples`` call.
With goal bias, each target was one ``rng.random()`` (below ``bias``: a
goal, chosen by ``rng.integers`` when there are several) and otherwise one
``sample`` (``dim`` more doubles): so a block is one call of doubles, read
in that order (what ``base.biased_sample`` draws per iteration); the doubles
after the block's last whole target are given back at once, and a goal
among several ends its block (``rng.integers`` is called when that target
is taken, where the per-iteration draw made it).

``close()`` (or leaving a ``with`` block) gives the unused rest of the last
block back: PCG64's state is a position modulo 2**128, so advancing it by
2**128 - unused steps it back, and the generator is left exactly where one
draw per iteration would have left it (what the planner draws next, e.g.
for shortcutting, is unchanged; ``advance`` clears the generator's buffered
32-bit half, which is put back for goal-biased blocks; uniform blocks leave
it cleared, as they did before goal-biased blocks existed). That holds only
if nothing else drew from the generator since the last block; if something
did, the generator keeps its lead (the same seed still gives the same result, only other numbers
than one draw per target). With another bit generator, goal-biased targets
are drawn one at a time (exact), uniform ones in blocks (keeping the lead).
"""

from __future__ import annotations

import numpy as np

from tamp.motion.space import JointSpace

__all__ = ["BlockSampler", "BLOCK"]

_PCG_PERIOD = 2 ** 128  # PCG64's state space: advancing by this is no change
BLOCK = 128  # targets per draw: the call's cost shared by 128 iterations, at most 127 drawn and not used


def _exact(rng: np.random.Generator) -> bool:
    """Whether the generator can be stepped back exactly (PCG64's advance)."""
    return isinstance(rng.bit_generator, (np.random.PCG64, np.random.PCG64DXSM))


def _step_back(rng: np.random.Generator, doubles: int, keep_half: bool = True) -> dict:
    """Step a PCG64 generator back over ``doubles`` 64-bit draws; its new state.

    ``advance`` clears the generator's buffered 32-bit half (left by an
    earlier ``integers`` or ``choice``); ``keep_half`` puts it back, as one
    draw per target would have kept it.
    """
    bits = rng.bit_generator
    kept = bits.state
    bits.advance(_PCG_PERIOD - doubles)
    if keep_half:
        state = bits.state
        state["has_uint32"], state["uinteger"] = kept["has_uint32"], kept["uinteger"]
        bits.state = state
    return bits.state


class BlockSampler:
    """``next()`` gives the next target, as a list of floats and as an array row.

    ``goals`` and ``bias``: a goal configuration with probability ``bias``
    (as ``base.biased_sample``), else a uniform sample. After ``next()``,
    ``block`` holds the current block's targets as rows and ``k`` the last
    one's index in it (-1: a target outside the block, a goal drawn by
    ``rng.integers``).
    """

    def __init__(self, space: JointSpace, rng: np.random.Generator, block: int = BLOCK,
                 goals: np.ndarray | None = None, bias: float = 0.0) -> None:
        self._space = space
        self._rng = rng
        self._block = block
        self._bias = float(bias) if goals is not None else 0.0
        self._goals = goals
        self._goal_rows = [] if goals is None else goals.tolist()
        self._dim = space.dim
        self._span = space.high - space.low  # as JointSpace.sample scales its doubles (the same numbers)
        self.block = np.empty((0, space.dim))
        self.k = -1
        self._rows: list[list[float]] = []
        self._ends: list[int] = []  # doubles drawn up to and including each target of the block (biased)
        self._drawn = 0  # doubles the block kept (after the give-back of a partial target)
        self._pending = False  # the block ends with a goal among several, its index not drawn yet
        self._i = 0
        self._state_after: dict | None = None  # the generator's state right after the last block
        self._one_at_a_time = self._bias > 0.0 and not _exact(rng)

    def __enter__(self) -> "BlockSampler":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Step the generator back over the unused rest of the last block, when that is exact (see the module)."""
        i = self._i
        if self._bias > 0.0:
            unused = self._drawn - (self._ends[i - 1] if i else 0) if i < len(self._ends) else 0
        else:
            unused = (len(self._rows) - i) * self._dim
        if unused and _exact(self._rng) and self._rng.bit_generator.state == self._state_after:
            # Uniform blocks step back as they always have (clearing a buffered half, see _step_back):
            # keeping it would change what a pipeline's later shortcuts draw (tamp run's figures).
            _step_back(self._rng, unused, keep_half=self._bias > 0.0)
        self._rows, self._ends, self._i, self._state_after, self._pending = [], [], 0, None, False
        self._drawn = 0

    def next(self) -> tuple[list[float], np.ndarray]:
        if self._one_at_a_time:
            return self._next_single()
        i = self._i
        if i == len(self._rows):
            if not self._pending:
                self._refill()
                i = 0
            if self._pending and i == len(self._rows):  # a goal among several: its index drawn now, as per iteration
                self._pending = False
                self._rows, self._ends, self._i, self._state_after = [], [], 0, None
                self.k = -1
                goal = self._goals[int(self._rng.integers(len(self._goals)))]
                return goal.tolist(), goal
        self._i = i + 1
        self.k = i
        return self._rows[i], self.block[i]

    def _next_single(self) -> tuple[list[float], np.ndarray]:
        """One target from its own draws (``base.biased_sample``): a generator that cannot be stepped back."""
        rng = self._rng
        self.k = -1
        if rng.random() < self._bias:
            goal = self._goals[int(rng.integers(len(self._goals)))]
            return goal.tolist(), goal
        q = self._space.sample(rng)
        return q.tolist(), q

    def _refill(self) -> None:
        rng, dim = self._rng, self._dim
        if self._bias <= 0.0:
            self.block = self._space.samples(rng, self._block)
            self._rows = self.block.tolist()
            self._state_after = rng.bit_generator.state
            return
        bias, n_goals = self._bias, len(self._goal_rows)
        raw = rng.random(self._block * (dim + 1))
        xs = raw.tolist()
        picks: list[int] = []  # per target: the index of its first sample double, or -1 for goal 0
        ends: list[int] = []
        p, total = 0, len(xs)
        while len(picks) < self._block and p < total:
            if xs[p] < bias:
                p += 1
                if n_goals > 1:  # its index is another kind of draw: the block ends here
                    self._pending = True
                    break
                picks.append(-1)
            elif p + 1 + dim <= total:
                picks.append(p + 1)
                p += 1 + dim
            else:
                break
            ends.append(p)
        self._state_after = _step_back(rng, total - p) if p < total else rng.bit_generator.state
        self._drawn = p
        sample_at = [s for s in picks if s >= 0]
        samples = (self._space.low + self._span * raw[np.add.outer(sample_at, np.arange(dim))]
                   if sample_at else np.empty((0, dim)))
        block = np.empty((len(picks), dim))
        mask = np.array(picks) >= 0
        block[mask] = samples
        block[~mask] = self._goals[0] if n_goals else 0.0
        self.block = block
        self._rows = block.tolist()
        self._ends = ends
        if self._pending:  # the goal's own double belongs to the block (used when that target is taken)
            self._ends.append(p)
