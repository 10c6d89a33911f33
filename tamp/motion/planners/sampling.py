"""Uniform samples drawn from the generator in blocks, for the planners' loops.

One ``rng.random`` call costs about a microsecond however few numbers it
draws, and a planner draws one configuration per iteration. Drawing a block
of rows at once gives the same configurations in the same order as one
``JointSpace.sample`` per iteration (the generator fills arrays in order);
only the generator's state afterwards differs, by the unused rest of the
last block, so the same seed still gives the same result.
"""

from __future__ import annotations

import numpy as np

from tamp.motion.space import JointSpace

__all__ = ["BlockSampler", "BLOCK"]

BLOCK = 128  # rows per draw: the call's cost shared by 128 iterations, at most 127 rows drawn and not used


class BlockSampler:
    """``next()`` gives the next uniform configuration, as a list of floats and as an array row."""

    def __init__(self, space: JointSpace, rng: np.random.Generator, block: int = BLOCK) -> None:
        self._space = space
        self._rng = rng
        self._block = block
        self._array = np.empty((0, space.dim))
        self._rows: list[list[float]] = []
        self._i = 0

    def next(self) -> tuple[list[float], np.ndarray]:
        i = self._i
        if i == len(self._rows):
            self._array = self._space.samples(self._rng, self._block)
            self._rows = self._array.tolist()
            i = 0
        self._i = i + 1
        return self._rows[i], self._array[i]
