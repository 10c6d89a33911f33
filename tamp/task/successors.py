"""Which grounded actions' literal preconditions hold in a batch of states.

Testing every state against every action costs ``states x actions``. Here
each action is filed under one of its positive precondition facts, its
*key*: the one the fewest other actions need, so the lists stay short. A
state then only looks at the actions filed under its true facts (plus the
few with no positive precondition) and checks their full literal
precondition; the cost follows the candidates, not the grounded task.
This is a one-level version of Fast Downward's successor generator, done
with array operations over a whole batch.
"""

from __future__ import annotations

import numpy as np


def bits_of(W: np.ndarray, num_facts: int) -> np.ndarray:
    """The (states x facts) truth table of packed fact words."""
    W = np.ascontiguousarray(W, dtype="<u8")
    return np.unpackbits(W.view(np.uint8).reshape(W.shape[0], -1), axis=1, bitorder="little")[:, :num_facts]


def ranges(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Concatenated ``arange(s, s + c)`` for each pair, without a Python loop."""
    total = int(counts.sum())
    if not total:
        return np.zeros(0, np.int64)
    ends = np.cumsum(counts)
    offsets = np.repeat(starts - (ends - counts), counts)
    return offsets + np.arange(total)


class SuccessorGenerator:
    """An index of the grounded actions by one positive precondition fact each."""

    def __init__(self, pos: list[tuple[int, ...]], pos_mask: np.ndarray, neg_mask: np.ndarray, num_facts: int):
        self.pos_mask, self.neg_mask = pos_mask, neg_mask
        self.pos_t, self.neg_t = np.ascontiguousarray(pos_mask.T), np.ascontiguousarray(neg_mask.T)
        self.num_facts = num_facts
        A = len(pos)
        need = np.zeros(max(num_facts, 1), np.int64)
        for p in pos:
            for f in p:
                need[f] += 1
        key = np.array([min(p, key=lambda f: (need[f], f)) if p else -1 for p in pos], np.int64).reshape(A)
        self.always = np.flatnonzero(key < 0)
        filed = np.flatnonzero(key >= 0)
        filed = filed[np.argsort(key[filed], kind="stable")]  # by key, then by action index
        counts = np.bincount(key[filed], minlength=num_facts) if len(filed) else np.zeros(num_facts, np.int64)
        self.keys = np.flatnonzero(counts)  # facts that are somebody's key
        self.count = counts[self.keys]
        self.key_word = self.keys >> 6
        self.key_mask = np.left_shift(np.uint64(1), (self.keys & 63).astype(np.uint64))
        self.dense_table = bool(len(self.count)) and bool((self.count == self.count.max()).all())
        # the actions filed under each key, padded with -1 to the longest list
        self.table = np.full((len(self.keys), int(self.count.max(initial=0))), -1, np.int64)
        start = np.cumsum(self.count) - self.count
        for i, (lo, c) in enumerate(zip(start.tolist(), self.count.tolist())):
            self.table[i, :c] = filed[lo: lo + c]

    def candidates(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(state row, action) pairs filed under a true fact of the state, or under none."""
        b = W.shape[0]
        si, col = np.nonzero(W[:, self.key_word] & self.key_mask)
        ai = self.table[col].ravel()
        si = np.repeat(si, self.table.shape[1])
        if not self.dense_table:
            filled = ai >= 0
            si, ai = si[filled], ai[filled]
        if len(self.always):
            si = np.concatenate([si, np.repeat(np.arange(b), len(self.always))])
            ai = np.concatenate([ai, np.tile(self.always, b)])
        return si, ai

    def applicable(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(state row, action) pairs whose literal precondition holds, sorted by state then action."""
        si, ai = self.candidates(W)
        wrong = None  # per pair: the bits that make the literal precondition false
        for j in range(W.shape[1]):  # word by word: 1-D gathers are much faster than a 2-D one
            col = np.ascontiguousarray(W[:, j])[si]
            p = self.pos_t[j][ai]
            bits = ((col & p) ^ p) | (col & self.neg_t[j][ai])
            wrong = bits if wrong is None else wrong | bits
        ok = wrong == 0
        pairs = np.sort(si[ok] * len(self.pos_mask) + ai[ok])  # one int sort instead of a lexsort
        return pairs // len(self.pos_mask), pairs % len(self.pos_mask)

    def applicable_dense(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The same pairs by testing every state against every action (the reference)."""
        ok = np.ones((W.shape[0], self.pos_mask.shape[0]), bool)
        for j in range(W.shape[1]):
            col = W[:, j: j + 1]
            ok &= (col & self.pos_mask[:, j]) == self.pos_mask[:, j]
            ok &= (col & self.neg_mask[:, j]) == 0
        return np.nonzero(ok)
