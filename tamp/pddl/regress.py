"""Regression of a state formula through an action's effects.

A planner that only checks preconditions cannot prune unsafe successors, so
the exporter moves each safety constraint one step back: ``regress(F, eff)``
is a formula over the *pre-state* (and the action's variables) that holds
exactly when ``F`` holds in the state the action leads to. Conjoined to the
precondition, it forbids every transition into an unsafe state.

Effects are given as literals with a condition (``EffectLiteral``,
``NumericUpdate``): a conditional effect ``(when C e)`` is a literal with
``condition=C``, an effect-level ``forall`` one with ``variables`` (it fires
on ``p(t)`` iff ``exists vars: C and args = t``). Conditions are formulas
over the pre-state, as in PDDL and tamp: they are conjoined as they are,
never regressed, even when they read the atoms the effects change.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass

from tamp.lang import expr as E

TRUE = E.BoolConst(True)
FALSE = E.BoolConst(False)


@dataclass(frozen=True)
class EffectLiteral:
    """``add``/``del`` of ``atom`` when ``condition`` holds in the pre-state."""

    kind: str  # add | del
    atom: E.Atom
    condition: E.Expr = TRUE
    # an effect-level forall: the literal fires for every binding of these whose condition holds
    variables: tuple[E.VarDecl, ...] = ()


@dataclass(frozen=True)
class NumericUpdate:
    """``target`` takes ``value`` (an expression of the pre-state) when ``condition`` holds.

    The caller guarantees that no two updates of one action ever hit the same
    ground variable (tamp would add them up; the writer refuses such actions).
    """

    target: E.FTerm
    value: E.Expr
    condition: E.Expr = TRUE


# ------------------------------------------------------------ simplifying constructors

def conj(parts) -> E.Expr:
    out: list[E.Expr] = []
    for p in parts:
        if isinstance(p, E.BoolConst):
            if not p.value:
                return FALSE
            continue
        out.extend(p.operands if isinstance(p, E.And) else (p,))
    return TRUE if not out else out[0] if len(out) == 1 else E.And(tuple(out))


def disj(parts) -> E.Expr:
    out: list[E.Expr] = []
    for p in parts:
        if isinstance(p, E.BoolConst):
            if p.value:
                return TRUE
            continue
        out.extend(p.operands if isinstance(p, E.Or) else (p,))
    return FALSE if not out else out[0] if len(out) == 1 else E.Or(tuple(out))


def neg(p: E.Expr) -> E.Expr:
    if isinstance(p, E.BoolConst):
        return E.BoolConst(not p.value)
    if isinstance(p, E.Not):
        return p.operand
    return E.Not(p)


def same(a: E.Expr, b: E.Expr) -> E.Expr:
    """``a = b`` for two argument terms, decided where it can be (same variable, two constants)."""
    if a == b:
        return TRUE
    if isinstance(a, (E.Obj, E.Int)) and isinstance(b, (E.Obj, E.Int)):
        return FALSE  # distinct constants (a == b handled above)
    return E.Compare("=", a, b)


def args_equal(xs: tuple[E.Expr, ...], ys: tuple[E.Expr, ...]) -> E.Expr:
    return conj(same(x, y) for x, y in zip(xs, ys))


# ------------------------------------------------------------ regression

def regress(formula: E.Expr, literals: list[EffectLiteral], updates: list[NumericUpdate]) -> E.Expr:
    """The weakest pre-state condition under which ``formula`` holds after the effects.

    Atoms: ``p(t)`` holds afterwards iff some add of ``p`` fires on ``t``, or
    ``p(t)`` holds now and no delete of ``p`` fires on ``t`` (the add wins, as
    in tamp and PDDL). Numeric terms: a comparison that reads ``f(t)`` is
    split into the case of each update of ``f`` firing on ``t`` (the term is
    its new value) and the case of none firing (the term keeps its value).
    Bound variables of ``formula`` must not clash with the action's
    variables (the caller renames them).
    """
    adds: dict[str, list[EffectLiteral]] = {}
    dels: dict[str, list[EffectLiteral]] = {}
    for lit in literals:
        (adds if lit.kind == "add" else dels).setdefault(lit.atom.pred, []).append(lit)
    upd: dict[str, list[NumericUpdate]] = {}
    for u in updates:
        upd.setdefault(u.target.func, []).append(u)
    return _Regressor(adds, dels, upd).formula(formula)


class _Regressor:
    def __init__(self, adds, dels, upd):
        self.adds, self.dels, self.upd = adds, dels, upd

    def formula(self, f: E.Expr) -> E.Expr:
        if isinstance(f, E.BoolConst):
            return f
        if isinstance(f, E.Atom):
            return self.atom(f)
        if isinstance(f, E.Not):
            return neg(self.formula(f.operand))
        if isinstance(f, E.And):
            return conj(self.formula(o) for o in f.operands)
        if isinstance(f, E.Or):
            return disj(self.formula(o) for o in f.operands)
        if isinstance(f, E.Implies):
            return disj([neg(self.formula(f.left)), self.formula(f.right)])
        if isinstance(f, E.Quantified):
            return E.Quantified(f.kind, f.variables, self.formula(f.body))
        if isinstance(f, E.Compare):
            return self.compare(f)
        raise TypeError(f"not a formula: {f!r}")

    def atom(self, a: E.Atom) -> E.Expr:
        added = disj(_fires(lit, a) for lit in self.adds.get(a.pred, ()))
        kept = conj([a] + [neg(_fires(lit, a)) for lit in self.dels.get(a.pred, ())])
        return disj([added, kept])

    def compare(self, c: E.Compare) -> E.Expr:
        terms = sorted({t for t in _fterms(c) if t.func in self.upd}, key=repr)
        if not terms:
            return c
        # each updated term: a list of (condition, replacement) cases that partition the pre-states
        cases = []
        for t in terms:
            alts = []
            fires = []
            for u in self.upd[t.func]:
                hit = conj([u.condition, args_equal(t.args, u.target.args)])
                if hit != FALSE:
                    alts.append((hit, u.value))
                    fires.append(hit)
            alts.append((conj(neg(h) for h in fires), t))
            cases.append([(cond, t, val) for cond, val in alts if cond != FALSE])
        out = []
        for combo in itertools.product(*cases):
            mapping = {t: val for _cond, t, val in combo}
            out.append(conj([*(cond for cond, _t, _v in combo), _substitute(c, mapping)]))
        return disj(out)


def _fires(lit: EffectLiteral, a: E.Atom) -> E.Expr:
    """``lit`` fires on ``a``: its condition holds (in the pre-state) for a binding that makes its atom ``a``."""
    hit = conj([lit.condition, args_equal(a.args, lit.atom.args)])
    if not lit.variables or hit == FALSE:
        return hit  # (true under a forall still needs a binding: an empty type has none)
    return E.Quantified("exists", lit.variables, hit)


def _fterms(e: E.Expr):
    if isinstance(e, E.FTerm):
        yield e
        return
    for child in _children(e):
        yield from _fterms(child)


def _children(e: E.Expr):
    if isinstance(e, (E.Arith, E.Compare)):
        return (e.left, e.right)
    if isinstance(e, E.Negate):
        return (e.operand,)
    if isinstance(e, (E.Builtin, E.FTerm)):
        return e.args
    return ()


def map_numeric(e: E.Expr, leaf) -> E.Expr:
    """``e`` rebuilt through comparisons and arithmetic, with ``leaf(x)`` for every part it does not return None for.

    Function terms' arguments are left alone: they are objects or parameters, never numbers to rewrite.
    """
    r = leaf(e)
    if r is not None:
        return r
    if isinstance(e, E.Arith):
        return E.Arith(e.op, map_numeric(e.left, leaf), map_numeric(e.right, leaf))
    if isinstance(e, E.Compare):
        return E.Compare(e.op, map_numeric(e.left, leaf), map_numeric(e.right, leaf))
    if isinstance(e, E.Negate):
        return E.Negate(map_numeric(e.operand, leaf))
    if isinstance(e, E.Builtin):
        return E.Builtin(e.func, tuple(map_numeric(a, leaf) for a in e.args))
    return e


def _substitute(e: E.Expr, mapping: dict) -> E.Expr:
    return map_numeric(e, lambda x: mapping[x] if isinstance(x, E.FTerm) and x in mapping else None)


def rename_bound(f: E.Expr, taken: set[str]) -> E.Expr:
    """``f`` with every quantified variable renamed apart from ``taken`` (no capture on regression)."""
    return _rename(f, {}, taken)


def _rename(f: E.Expr, env: dict[str, str], taken: set[str]) -> E.Expr:
    if isinstance(f, E.Var):
        return E.Var(env.get(f.name, f.name))
    if isinstance(f, E.Quantified):
        env = dict(env)
        decls = []
        for d in f.variables:
            new = d.name
            k = 1
            while new in taken:
                new, k = f"{d.name}_{k}", k + 1
            taken.add(new)
            env[d.name] = new
            typ = d.type if isinstance(d.type, str) else E.TypeRange(_rename(d.type.low, env, taken),
                                                                     _rename(d.type.high, env, taken))
            decls.append(E.VarDecl(new, typ))
        return E.Quantified(f.kind, tuple(decls), _rename(f.body, env, taken))
    if isinstance(f, E.Atom):
        return E.Atom(f.pred, tuple(_rename(a, env, taken) for a in f.args))
    if isinstance(f, E.FTerm):
        return E.FTerm(f.func, tuple(_rename(a, env, taken) for a in f.args))
    if isinstance(f, E.Builtin):
        return E.Builtin(f.func, tuple(_rename(a, env, taken) for a in f.args))
    if isinstance(f, E.Not):
        return E.Not(_rename(f.operand, env, taken))
    if isinstance(f, E.Negate):
        return E.Negate(_rename(f.operand, env, taken))
    if isinstance(f, (E.And, E.Or)):
        return type(f)(tuple(_rename(o, env, taken) for o in f.operands))
    if isinstance(f, E.Implies):
        return E.Implies(_rename(f.left, env, taken), _rename(f.right, env, taken))
    if isinstance(f, E.Compare):
        return E.Compare(f.op, _rename(f.left, env, taken), _rename(f.right, env, taken))
    if isinstance(f, E.Arith):
        return E.Arith(f.op, _rename(f.left, env, taken), _rename(f.right, env, taken))
    return f


def substitute(e, mapping: dict[str, E.Expr]):
    """``e`` with free variables replaced (a binding: variable name -> Obj or Int); bound ones are shadowed."""
    if isinstance(e, E.Var):
        return mapping.get(e.name, e)
    if isinstance(e, E.Quantified):
        inner = {k: v for k, v in mapping.items() if k not in {d.name for d in e.variables}}
        decls = tuple(E.VarDecl(d.name, d.type if isinstance(d.type, str) else
                                E.TypeRange(substitute(d.type.low, mapping), substitute(d.type.high, mapping)))
                      for d in e.variables)
        return E.Quantified(e.kind, decls, substitute(e.body, inner))
    if not isinstance(e, E.Expr):
        return e
    return dataclasses.replace(e, **child_changes(e, lambda x: substitute(x, mapping)))


def child_changes(e: E.Expr, fn) -> dict:
    """``fn`` applied to every expression field of ``e`` (and to each element of its tuple fields), by field name.

    A generic walk: new expression kinds need no new case here; ``pos`` (where it was written) is kept.
    """
    changes = {}
    for f in dataclasses.fields(e):
        if f.name == "pos":
            continue
        v = getattr(e, f.name)
        if isinstance(v, E.Expr):
            changes[f.name] = fn(v)
        elif isinstance(v, tuple):
            changes[f.name] = tuple(fn(x) for x in v)
    return changes
