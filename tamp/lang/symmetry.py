"""Whether an action means the same when some of its parameters trade places.

An ``unordered`` parameter group is grounded once per combination instead of
once per order, which is only right if swapping two of them changes nothing.
This compares canonical forms: conjunctions, disjunctions, effect lists and
the operands of ``=``, ``!=``, ``+`` and ``*`` are order-free, everything
else is compared as written. It can reject an action that is symmetric in
a way only algebra shows; it never accepts one that is not.
"""

from __future__ import annotations

import dataclasses

from tamp.lang import expr as E
from tamp.lang.model import Action

_COMMUTATIVE = {"=", "!=", "+", "*"}


def canonical(e):
    """A hashable form of ``e`` that ignores the order of order-free operands."""
    if isinstance(e, (E.And, E.Or)):
        flat = []
        for o in e.operands:
            flat.extend(canonical(o)[1] if type(o) is type(e) else (canonical(o),))
        return (type(e).__name__, frozenset(flat))
    if isinstance(e, (E.Compare, E.Arith)) and e.op in _COMMUTATIVE:
        return (type(e).__name__, e.op, frozenset({canonical(e.left), canonical(e.right)}) |
                ({("twice",)} if canonical(e.left) == canonical(e.right) else set()))
    if isinstance(e, E.Expr):
        return (type(e).__name__,) + tuple(canonical(getattr(e, f.name)) for f in dataclasses.fields(e)
                                           if f.compare)
    if isinstance(e, tuple):
        return tuple(canonical(x) for x in e)
    return e


class _Opaque:
    """Equal to nothing, not even itself: an expression the check does not see into."""

    def __eq__(self, other) -> bool:
        return False

    def __hash__(self) -> int:
        return id(self)


def swapped(e, a: str, b: str):
    """``e`` with the variables ``?a`` and ``?b`` exchanged (bound ones of the same name left alone)."""
    if isinstance(e, E.Var):
        return E.Var(b) if e.name == a else E.Var(a) if e.name == b else e
    if isinstance(e, (E.Quantified, E.Effect)) and {a, b} & {d.name for d in getattr(e, "variables", ())}:
        return _Opaque()  # a quantifier rebinds one of them: do not claim symmetry
    if isinstance(e, E.Expr):
        return dataclasses.replace(e, **{f.name: swapped(getattr(e, f.name), a, b)
                                         for f in dataclasses.fields(e) if f.compare})
    if isinstance(e, tuple):
        return tuple(swapped(x, a, b) for x in e)
    return e


def symmetric_in(action: Action, a: str, b: str) -> str | None:
    """None if exchanging ``?a`` and ``?b`` leaves the action's meaning unchanged, else what changes."""
    if canonical(swapped(action.precondition, a, b)) != canonical(action.precondition):
        return "precondition"
    if frozenset(canonical(swapped(x, a, b)) for x in action.effects) != \
            frozenset(canonical(x) for x in action.effects):
        return "effect"
    if canonical(swapped(action.cost, a, b)) != canonical(action.cost):
        return "cost"
    if action.skill is not None and swapped(action.skill.args, a, b) != action.skill.args:
        return "skill arguments"
    return None
