"""Which grounded actions' literal preconditions hold in a batch of states.

Testing every state against every action costs ``states x actions``. Here
each action is filed under two of its positive precondition facts, its
*key*: first the one the fewest other actions need, so the lists stay
short, then the one most actions of that list share, so the lists stay few
(one fact if it has one; the few actions with none are tried everywhere). A state only looks
at the lists whose two facts are both true in it and checks those actions'
full literal precondition; the cost follows the candidates, not the grounded
task. This is a two-level version of Fast Downward's successor generator (a
decision tree over precondition facts), done with array operations over a
whole batch. On Tower of Hanoi, keying ``move(d, from, to)`` by
``on(d, from)`` and then ``clear(d)`` leaves a few candidates per state
where the whole task has hundreds of actions.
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
    """An index of the grounded actions by (up to) two positive precondition facts each."""

    def __init__(self, pos: list[tuple[int, ...]], pos_mask: np.ndarray, neg_mask: np.ndarray, num_facts: int):
        self.pos_mask, self.neg_mask = pos_mask, neg_mask
        self.pos_t, self.neg_t = np.ascontiguousarray(pos_mask.T), np.ascontiguousarray(neg_mask.T)
        self.num_facts = F = num_facts
        need = np.zeros(max(F, 1), np.int64)
        for p in pos:
            for f in p:
                need[f] += 1
        # level 1: the fact the fewest actions need; level 2, within a level-1 list: the fact most of
        # that list shares (so the lists stay whole and few), F (always true) if there is no other
        by_first: dict[int, list[int]] = {}
        always = []
        for a, p in enumerate(pos):
            if p:
                by_first.setdefault(min(p, key=lambda f: (need[f], f)), []).append(a)
            else:
                always.append(a)
        buckets: dict[tuple[int, int], list[int]] = {}
        for f1, members in by_first.items():
            shared: dict[int, int] = {}
            for a in members:
                for f in set(pos[a]) - {f1}:
                    shared[f] = shared.get(f, 0) + 1
            for a in members:
                rest = set(pos[a]) - {f1}
                f2 = max(rest, key=lambda f: (shared[f], -f)) if rest else F
                buckets.setdefault((f1, f2), []).append(a)
        self.always = np.array(always, np.int64)
        keys = sorted(buckets)
        self.first = np.array([k[0] for k in keys], np.int64)
        self.second = np.array([k[1] for k in keys], np.int64)
        width = max((len(v) for v in buckets.values()), default=0)
        # the actions filed under each key, padded with -1 to the longest list
        self.table = np.full((len(keys), width), -1, np.int64)
        for i, k in enumerate(keys):
            self.table[i, : len(buckets[k])] = buckets[k]
        self.count = (self.table >= 0).sum(axis=1)
        self.dense_table = bool(len(keys)) and bool((self.count == width).all())

    def candidates(self, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(state row, action) pairs filed under two facts true in the state, or under none."""
        b = W.shape[0]
        bits = np.ones((b, self.num_facts + 1), np.uint8)  # the last column: "no second fact"
        bits[:, : self.num_facts] = bits_of(W, self.num_facts)
        si, col = np.nonzero(bits[:, self.first] & bits[:, self.second])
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
