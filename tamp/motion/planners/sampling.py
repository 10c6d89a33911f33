"""Uniform samples drawn from the generator in blocks, for the planners' loops.

One ``rng.random`` call costs about a microsecond however few numbers it
draws, and a planner draws one configuration per iteration. Drawing a block
of rows at once gives the same configurations in the same order as one
``JointSpace.sample`` per iteration (the generator fills arrays in order).

``close()`` (or leaving a ``with`` block) gives the unused rest of the last
block back: PCG64's state is a position modulo 2**128, so advancing it by
2**128 - unused steps it back, and the generator is left exactly where one
``sample`` per iteration would have left it (what the planner draws next,
e.g. for shortcutting, is unchanged). That holds only if nothing else drew
from the generator since the last block; if something did, or the bit
generator cannot step back, the generator keeps its lead (the same seed
still gives the same result, only other numbers than one draw per sample).
"""

from __future__ import annotations

import numpy as np

from tamp.motion.space import JointSpace

__all__ = ["BlockSampler", "BLOCK"]

_PCG_PERIOD = 2 ** 128  # PCG64's state space: advancing by this is no change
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
        self._state_after: dict | None = None  # the generator's state right after the last block

    def __enter__(self) -> "BlockSampler":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Step the generator back over the unused rest of the last block, when that is exact (see the module)."""
        unused = (len(self._rows) - self._i) * self._space.dim
        bits = self._rng.bit_generator
        if (unused and isinstance(bits, (np.random.PCG64, np.random.PCG64DXSM))
                and bits.state == self._state_after):
            bits.advance(_PCG_PERIOD - unused)
        self._rows, self._i, self._state_after = [], 0, None

    def next(self) -> tuple[list[float], np.ndarray]:
        i = self._i
        if i == len(self._rows):
            self._array = self._space.samples(self._rng, self._block)
            self._rows = self._array.tolist()
            self._state_after = self._rng.bit_generator.state
            i = 0
        self._i = i + 1
        return self._rows[i], self._array[i]
