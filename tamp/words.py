"""Counts in words, for messages and logs that a person reads ("1 state", "2 states")."""

from __future__ import annotations


def plural(n: int, noun: str, nouns: str | None = None) -> str:
    """``n`` with ``noun``, in the plural unless n is 1 (``nouns`` for irregular plurals)."""
    return f"{n:,} {noun if n == 1 else nouns or noun + 's'}"
