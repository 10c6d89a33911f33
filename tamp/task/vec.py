"""Ground expressions and their compilation to vectorised numpy functions.

Grounding leaves only the parts of a formula that depend on the state:
fluent facts, numeric state variables and the arithmetic and logic around
them. These are compiled into closures over a batch of packed states
``(W, N)`` — ``W`` the fact bits as uint64 words, ``N`` the numeric values —
so that the graph builder tests a condition on thousands of states with a
few numpy operations instead of a Python loop per state.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from dataclasses import dataclass
from functools import reduce

import numpy as np

Vec = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Fact:
    """A fluent ground atom, by index."""

    index: int


@dataclass(frozen=True)
class Value:
    """A numeric state variable, by index."""

    index: int


@dataclass(frozen=True)
class GNot:
    """A ground negation."""

    operand: object


@dataclass(frozen=True)
class GAnd:
    """A ground conjunction."""

    operands: tuple


@dataclass(frozen=True)
class GOr:
    """A ground disjunction."""

    operands: tuple


@dataclass(frozen=True)
class GCmp:
    """A ground comparison of integer terms."""

    op: str
    left: object
    right: object


@dataclass(frozen=True)
class GArith:
    """A ground arithmetic term (or max, min, abs)."""

    op: str  # + - * neg max min abs
    args: tuple


# A ground expression is a Python bool or int (a constant) or one of the above.
GExpr = object

CMP_OPS = {"=": operator.eq, "!=": operator.ne, "<": operator.lt, "<=": operator.le,
           ">": operator.gt, ">=": operator.ge}


def g_not(a: GExpr) -> GExpr:
    if isinstance(a, bool):
        return not a
    if isinstance(a, GNot):
        return a.operand
    return GNot(a)


def g_and(parts) -> GExpr:
    out = []
    for p in parts:
        if p is False:
            return False
        if p is True:
            continue
        out.extend(p.operands if isinstance(p, GAnd) else (p,))
    if not out:
        return True
    return out[0] if len(out) == 1 else GAnd(tuple(dict.fromkeys(out)))


def g_or(parts) -> GExpr:
    out = []
    for p in parts:
        if p is True:
            return True
        if p is False:
            continue
        out.extend(p.operands if isinstance(p, GOr) else (p,))
    if not out:
        return False
    return out[0] if len(out) == 1 else GOr(tuple(dict.fromkeys(out)))


def g_cmp(op: str, a: GExpr, b: GExpr) -> GExpr:
    if is_const(a) and is_const(b):
        return bool(CMP_OPS[op](a, b))
    return GCmp(op, a, b)


def g_arith(op: str, args: tuple) -> GExpr:
    if all(is_const(a) for a in args):
        return _ARITH[op](*args)
    return GArith(op, tuple(args))


def is_const(a) -> bool:
    return isinstance(a, (int, str)) and not isinstance(a, bool)


_ARITH: dict[str, Callable] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "neg": operator.neg,
    "max": max, "min": min, "abs": abs,
}


# Numeric state lives in int64 arrays. Keeping every state value within
# +-VALUE_LIMIT and refusing, at grounding, any expression whose magnitude
# could exceed SAFE_LIMIT under that bound makes silent wrap-around impossible.
VALUE_LIMIT = 2**31 - 1
SAFE_LIMIT = 2**62


def magnitude(g: GExpr) -> int:
    """An upper bound of ``|g|`` when every state variable is within +-VALUE_LIMIT."""
    if isinstance(g, bool) or isinstance(g, (Fact, GNot, GAnd, GOr, GCmp)):
        return 1
    if is_const(g):
        return abs(int(g))
    if isinstance(g, Value):
        return VALUE_LIMIT
    args = [magnitude(a) for a in g.args]
    if g.op in ("+", "-"):
        return sum(args)
    if g.op == "*":
        out = 1
        for a in args:
            out *= a
        return out
    return max(args)


def too_large(g: GExpr) -> GExpr | None:
    """The first sub-expression of ``g`` that might overflow 64-bit integers, if any."""
    stack = [g]
    while stack:
        x = stack.pop()
        if isinstance(x, (GArith, Value)) or is_const(x) and not isinstance(x, bool):
            if magnitude(x) > SAFE_LIMIT:
                return x
        if isinstance(x, GNot):
            stack.append(x.operand)
        elif isinstance(x, (GAnd, GOr)):
            stack.extend(x.operands)
        elif isinstance(x, GCmp):
            stack.extend((x.left, x.right))
        elif isinstance(x, GArith):
            stack.extend(x.args)
    return None


def compile_vec(g: GExpr) -> Vec:
    """A numpy closure computing ``g`` on every row of a state batch (one expression's template)."""
    key, leaves = template(g)
    fn = compile_template(key)
    getters = [_leaf_getter(kind, v) for kind, v in leaves]
    return lambda W, N: np.broadcast_to(fn([get(W, N) for get in getters]), (W.shape[0],))


def _leaf_getter(kind: str, v: int) -> Vec:
    if kind == "f":
        word, mask = v // 64, np.uint64(1 << (v % 64))
        return lambda W, N: (W[:, word] & mask) != 0
    if kind == "v":
        return lambda W, N: N[:, v]
    return lambda W, N: v


def literals(g: GExpr) -> tuple[list[int], list[int], GExpr]:
    """Split a conjunction into positive facts, negative facts and the rest."""
    parts = g.operands if isinstance(g, GAnd) else (g,)
    pos, neg, rest = [], [], []
    for p in parts:
        if isinstance(p, Fact):
            pos.append(p.index)
        elif isinstance(p, GNot) and isinstance(p.operand, Fact):
            neg.append(p.operand.index)
        else:
            rest.append(p)
    return pos, neg, g_and(rest)


def fact_mask(indices, words: int) -> np.ndarray:
    """Pack fact indices into a row of uint64 words."""
    row = np.zeros(words, dtype=np.uint64)
    for i in indices:
        row[i // 64] |= np.uint64(1 << (i % 64))
    return row


# ------------------------------------------------------------- templates
# Grounded actions of one lifted action usually leave conditions of the same
# shape that differ only in their leaves (which fact, which variable, which
# constant). Grouping them by shape lets one vectorised evaluation cover
# every (state, action) pair of a batch, instead of one call per action.


def template(g: GExpr) -> tuple[tuple, list[tuple[str, int]]]:
    """The shape of ``g`` with its leaves taken out, and the leaves in order."""
    leaves: list[tuple[str, int]] = []

    def walk(x) -> tuple:
        if isinstance(x, bool):
            return ("bool", x)
        if is_const(x):
            leaves.append(("c", int(x)))
            return ("c",)
        if isinstance(x, Fact):
            leaves.append(("f", x.index))
            return ("f",)
        if isinstance(x, Value):
            leaves.append(("v", x.index))
            return ("v",)
        if isinstance(x, GNot):
            return ("not", walk(x.operand))
        if isinstance(x, (GAnd, GOr)):
            return ("and" if isinstance(x, GAnd) else "or", tuple(walk(o) for o in x.operands))
        if isinstance(x, GCmp):
            return ("cmp", x.op, walk(x.left), walk(x.right))
        if isinstance(x, GArith):
            return ("arith", x.op, tuple(walk(a) for a in x.args))
        raise TypeError(f"cannot template {x!r}")  # pragma: no cover

    return walk(g), leaves


def compile_template(key: tuple) -> Callable[[list], np.ndarray]:
    """A function of the leaf arrays (in template order) computing the shape."""
    counter = iter(range(1 << 30))

    def build(k: tuple):
        tag = k[0]
        if tag == "bool":
            v = k[1]
            return lambda L: v
        if tag in ("c", "f", "v"):
            i = next(counter)
            return lambda L: L[i]
        if tag == "not":
            f = build(k[1])
            return lambda L: np.logical_not(f(L))
        if tag in ("and", "or"):
            fs = [build(x) for x in k[1]]
            op = np.logical_and if tag == "and" else np.logical_or
            return lambda L: reduce(op, (f(L) for f in fs))
        if tag == "cmp":
            a = build(k[2])
            b = build(k[3])
            cmp = CMP_OPS[k[1]]
            return lambda L: cmp(a(L), b(L))
        fs = [build(x) for x in k[2]]
        op = k[1]
        if op == "neg":
            return lambda L: -fs[0](L)
        if op == "abs":
            return lambda L: np.abs(fs[0](L))
        if op in ("max", "min"):
            red = np.maximum if op == "max" else np.minimum
            return lambda L: reduce(red, (f(L) for f in fs))
        binop = _ARITH[op]
        return lambda L: reduce(binop, (f(L) for f in fs))

    return build(key)
