"""Packed state rows with exact deduplication in numpy arrays.

A Python dict from row bytes to id costs over 100 bytes a state; here a
state costs its row plus 12 bytes: sorted arrays of 64-bit row hashes and
the id owning each hash. Lookups are vectorised per batch (sort, then
``searchsorted``) and every hash hit is confirmed by comparing the rows, so a
hash collision can never merge two states: colliding rows go to a small
exact side table instead. New hashes go to a small dict that is merged into
the sorted arrays when it reaches about ``16 sqrt(n)`` hashes, so a batch
never pays for copying the whole index (the frontier of a breadth-first
search can be a few hundred states wide for a million states).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def _mix(z: np.ndarray) -> np.ndarray:
    """splitmix64's finaliser: every input bit affects every output bit."""
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def row_hash(rows: np.ndarray) -> np.ndarray:
    """A 64-bit hash of each uint64 row (wrap-around arithmetic is intended)."""
    with np.errstate(over="ignore"):
        h = rows[:, 0] * _GOLDEN
        for j in range(1, rows.shape[1]):
            h = (h ^ (h >> np.uint64(29))) * _M1 + rows[:, j]
        return _mix(h)


class StateStore:
    """Rows in discovery order (id = row number) and a hash index over them."""

    def __init__(self, width: int, hash_rows: Callable[[np.ndarray], np.ndarray] = row_hash):
        self.width = width
        self.hash_rows = hash_rows
        self._rows = np.zeros((256, width), np.uint64)
        self.n = 0
        self._big = _Level()  # sorted hashes and owning ids
        self._recent: dict[int, int] = {}  # hashes added since the last merge into _big
        self._side: dict[bytes, int] = {}  # rows whose hash collides with another row's

    @property
    def rows(self) -> np.ndarray:
        return self._rows[: self.n]

    @property
    def nbytes(self) -> int:
        return self.n * self.width * 8 + self._big.keys.nbytes + self._big.owner.nbytes + 100 * len(self._recent)

    def insert(self, new: np.ndarray) -> np.ndarray:
        """Ids of ``new``'s rows; unseen rows get the next ids, in order of first appearance."""
        m = new.shape[0]
        if not m:
            return np.zeros(0, np.int64)
        h = self.hash_rows(new)
        order = np.argsort(h, kind="stable")  # sorted needles make the binary search cache-friendly
        hs = h[order]
        found = np.full(m, -1, np.int64)
        self._big.find(hs, found)
        miss = np.flatnonzero(found < 0)
        if len(miss) and self._recent:
            recent = self._recent
            found[miss] = [recent.get(k, -1) for k in hs[miss].tolist()]
            miss = miss[found[miss] < 0]
        if len(miss):
            hm = hs[miss]
            first = np.ones(len(miss), bool)
            first[1:] = hm[1:] != hm[:-1]
            group = np.cumsum(first) - 1
            rep = order[miss[first]]  # stable sort: the first appearance of each new hash
            by_appearance = np.argsort(rep, kind="stable")
            fresh_ids = np.empty(len(rep), np.int64)
            fresh_ids[by_appearance] = self.n + np.arange(len(rep))
            self._append(new[rep[by_appearance]])
            found[miss] = fresh_ids[group]
            self._recent.update(zip(hm[first].tolist(), fresh_ids.tolist()))
            if len(self._recent) > max(4096, 16 * int(np.sqrt(len(self._big)))):  # balances the two costs
                keys = np.fromiter(self._recent.keys(), np.uint64, len(self._recent))
                ids = np.fromiter(self._recent.values(), np.int64, len(self._recent))
                srt = np.argsort(keys)
                self._big.add(keys[srt], ids[srt])
                self._recent = {}
        ids = np.empty(m, np.int64)
        ids[order] = found
        # every row must equal the row owning its hash; those that do not collide, and go to the side table
        differs = self._rows[ids] != new
        if not differs.any():  # one check for the whole batch: collisions are (practically) never
            return ids
        for i in np.flatnonzero(differs.any(axis=1)).tolist():  # exact, slow
            key = new[i].tobytes()
            sid = self._side.get(key)
            if sid is None:
                sid = self._side[key] = self.n
                self._append(new[i: i + 1])
            ids[i] = sid
        return ids

    def _append(self, rows: np.ndarray) -> None:
        m = self.n + rows.shape[0]
        if m > self._rows.shape[0]:
            grown = np.zeros((max(m, self._rows.shape[0] * 3 // 2), self.width), np.uint64)
            grown[: self.n] = self._rows[: self.n]
            self._rows = grown
        self._rows[self.n: m] = rows
        self.n = m


class _Level:
    """Sorted hashes and the ids owning them, ending in a sentinel (the largest hash, owner -1)."""

    def __init__(self):
        self.keys = np.array([np.iinfo(np.uint64).max], np.uint64)
        self.owner = np.array([-1], np.int32)

    def __len__(self) -> int:
        return len(self.keys) - 1

    def find(self, keys: np.ndarray, owner: np.ndarray) -> None:
        """Fill ``owner`` where ``keys`` are here (the sentinel makes every position valid)."""
        if len(self.keys) == 1:
            return
        pos = np.searchsorted(self.keys, keys)
        hit = self.keys[pos] == keys
        owner[hit] = np.maximum(owner[hit], self.owner[pos[hit]])

    def add(self, keys: np.ndarray, ids: np.ndarray) -> None:
        """Insert hashes not present yet (sorted, distinct)."""
        pos = np.searchsorted(self.keys, keys)
        self.keys = np.insert(self.keys, pos, keys)
        self.owner = np.insert(self.owner, pos, ids.astype(np.int32))
