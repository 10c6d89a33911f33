"""Name resolution and type checking of parsed expressions.

Turns ``Call``/``Name`` nodes into ``Atom``/``FTerm``/``Builtin``/``Obj``/
``Num`` and checks arity, argument types, bound variables and whether a
formula or a number is expected where each piece stands. Errors are collected
(not raised) so that one run reports every mistake in a file.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar

from tamp.errors import InputError, Location
from tamp.lang import expr as E
from tamp.lang.model import INT_TYPE, ROOT_TYPE, Signature, is_subtype
from tamp.words import plural

BOOL = "bool"
# PDDL's connectives and effect words, which a PDDL head written with a look-alike letter was surely meant to be
_PDDL_WORDS = ("and", "or", "not", "imply", "exists", "forall", "when", "increase", "decrease", "assign")


def closest(name: str, candidates: Iterable[str]) -> str | None:
    """The candidate ``name`` is most likely a misspelling of, if any (one differing only in case first)."""
    cands = sorted(set(candidates))
    same = [c for c in cands if c.lower() == name.lower()]  # 'RoomB' for 'roomb'
    if same:
        return same[0]
    import difflib  # only a misspelling gets here: a correct file never imports it

    close = difflib.get_close_matches(name, cands, n=1)
    return close[0] if close else None


def suggest(name: str, candidates: Iterable[str], limit: int = 8, look_alike: bool = True) -> str:
    """A 'did you mean' hint, or a list of what is known (the first ``limit``); with ``look_alike``, a name and a
    candidate alike on screen but for a look-alike letter ('b\u0430nk', 'bank') get the letter named instead."""
    cands = sorted(set(candidates))
    alike = E.look_alike_hint(name, cands) if look_alike else None
    if alike is not None:  # 'b\u0430nk' for 'bank': "did you mean 'bank'?" would show the same word twice
        return alike
    twin = next((c for c in cands if not c.isascii() and E.ascii_look(c) == name), None) \
        if look_alike and name.isascii() else None
    if twin is not None:  # 'bank' for a declared 'b\u0430nk'
        return f"did you mean the declared '{twin}'? in it {E.look_alike_note(twin)}: write '{name}' where it is declared"
    close = closest(name, cands)
    if close:
        return f"did you mean '{close}'?"
    if not cands:
        return "none is declared"
    shown = ", ".join(cands[:limit]) + (", ..." if len(cands) > limit else "")
    return f"known: {shown}"


class Resolver:
    """Resolves expressions against a signature; records errors through ``report``."""

    def __init__(
        self,
        types: Mapping[str, str | None],
        predicates: Mapping[str, Signature],
        functions: Mapping[str, Signature],
        numbers: Iterable[str],
        objects: Mapping[str, str],
        report: Callable[[str, str, int], None],
        permissive_types: bool = False,
        warn: Callable[[str, str, int], None] | None = None,
        binds: str = "declare it as an action parameter or with exists/forall",
    ):
        self.types = types
        self.predicates = predicates
        self.functions = functions
        self.numbers = set(numbers)
        self.objects = objects
        self.report = report  # (message, hint, offset)
        self.permissive_types = permissive_types  # the types were malformed: already reported
        self.warn = warn or (lambda msg, hint, offset: None)  # (message, hint, offset): legal but surely not meant
        self.ok = True
        self.in_args = 0  # > 0 while resolving the arguments of an atom or function: only objects fit there
        self.in_term = 0  # > 0 while resolving a term: a number is wanted, never a predicate
        self.in_range = 0  # > 0 while resolving a range's ends: integers and problem numbers only
        self.binds = binds  # how a variable gets bound where this resolver reads (a constraint has no parameters)

    # -- helpers
    def _err(self, msg: str, hint: str, e: E.Expr) -> None:
        self.ok = False
        self.report(msg, hint, e.pos)

    def is_subtype(self, sub: str, sup: str) -> bool:
        return is_subtype(self.types, sub, sup)

    # -- entry points
    def formula(self, e: E.Expr, scope: Mapping[str, str | E.TypeRange]) -> E.Expr:
        out, kind = self._resolve(e, scope)
        if kind != BOOL and kind is not None:
            what = "numeric expression" if kind == INT_TYPE and not isinstance(e, E.Int) else _kind_name(kind)
            self._err(f"expected a formula, got the {what} '{E.unparse(e)}'",
                      "compare it, e.g. 'f(?x) > 0'", e)
        return out

    def term(self, e: E.Expr, scope: Mapping[str, str | E.TypeRange], want: str = INT_TYPE) -> E.Expr:
        self.in_term += want == INT_TYPE
        try:
            out, kind = self._resolve(e, scope)
        finally:
            self.in_term -= want == INT_TYPE
        if kind is None:
            return out
        if want == INT_TYPE and kind != INT_TYPE:
            self._err(f"expected a number, got the {_kind_name(kind)} '{E.unparse(e)}'", "", e)
        return out

    def type_range(self, r: E.TypeRange, scope) -> E.TypeRange:
        self.in_range += 1
        try:
            return E.TypeRange(self.term(r.low, scope), self.term(r.high, scope), pos=r.pos)
        finally:
            self.in_range -= 1

    def check_type_name(self, name: str, e: E.Expr) -> bool:
        if name in self.types or name == ROOT_TYPE:
            return True
        if self.permissive_types:
            return False
        self._err(f"unknown type '{name}'", suggest(name, self.types), e)
        return False

    # -- the walk; returns (resolved, kind) with kind None after an error
    def _resolve(self, e: E.Expr, scope) -> tuple[E.Expr, str | None]:
        m = getattr(self, f"_r_{type(e).__name__}", None)
        if m is None:  # pragma: no cover - parser produced a node we do not know
            self._err(f"unexpected {type(e).__name__}", "", e)
            return e, None
        return m(e, scope)

    def _r_Int(self, e, scope):
        return e, INT_TYPE

    def _r_BoolConst(self, e, scope):
        return e, BOOL

    def _r_Var(self, e, scope):
        if e.name not in scope:
            hint = self.binds
            if "-" in e.name:
                hint = f"write '?{e.name.split('-')[0]} - ...' with spaces for a subtraction"
            self._err(f"unbound variable '?{e.name}'", hint, e)
            return e, None
        t = scope[e.name]
        if t is None:  # declared with an unknown type, reported where declared
            return e, None
        return e, INT_TYPE if isinstance(t, E.TypeRange) else t

    def _r_Name(self, e, scope):
        n = e.name
        if n in E.KEYWORDS:
            if n in self.objects and self.objects[n] is None:  # a PDDL object named 'and': refused where declared
                return e, None
            self._err(f"'{n}' is a keyword and cannot stand here", "check the expression's syntax", e)
            return e, None
        if self.in_args and n in self.objects and self.objects[n] is None and n in self.predicates:
            return e, None  # an object named like a nullary predicate, refused where declared: not a formula here
        if n in self.predicates:
            return self._atom(e, n, (), scope)
        if n in self.objects:
            t = self.objects[n]
            return E.Obj(n, pos=e.pos), t  # None: declared with an unknown type, reported there
        if n in self.numbers:
            return E.Num(n, pos=e.pos), INT_TYPE
        if n in self.functions:
            return self._fterm(e, n, (), scope)
        if n in scope:
            self._err(f"unknown name '{n}'", f"variables start with '?': write '?{n}'", e)
            return e, None
        if n in self.types:
            self._err(f"unknown name '{n}': '{n}' is a type, not an object", "name an object, or use a variable "
                      f"bound with 'exists ?x - {n}: ...'", e)
            return e, None
        known = list(self.objects) + list(self.numbers)
        if self.in_args:  # an argument: suggest objects, numbers and the variables in scope, never a predicate
            known += [f"?{v}" for v in scope]
        elif self.in_term:  # a number ('cost: abc'): problem numbers, functions and integer variables
            known = list(self.numbers) if self.in_range else list(self.numbers) + list(self.functions) + \
                [f"?{v}" for v, t in scope.items() if isinstance(t, E.TypeRange)]
            close = closest(n, known)
            wanted = "a range's ends are integers or problem numbers" if self.in_range else \
                "a number is wanted here: an integer, a problem number or a function"
            self._err(f"unknown name '{n}'", _minus_hint(n, set(known)) or (
                f"did you mean '{close}'?" if close else wanted
                + (f"; known: {', '.join(sorted(set(known)))}" if known else "")), e)
            return e, None
        else:
            known += list(self.predicates)
        self._err(f"unknown name '{n}'", _minus_hint(n, set(known) | set(self.functions)) or suggest(n, known), e)
        return e, None

    def _r_Call(self, e, scope):
        if e.name in self.predicates:
            return self._atom(e, e.name, e.args, scope)
        if e.name in self.functions:
            return self._fterm(e, e.name, e.args, scope)
        if e.name in E.BUILTINS:
            lo, hi = E.BUILTINS[e.name]
            args = tuple(self.term(a, scope) for a in e.args)
            if len(args) < lo or (hi is not None and len(args) > hi):
                want = plural(lo, "argument") if lo == hi else f"at least {plural(lo, 'argument')}"
                self._err(f"{e.name}() takes {want}, got {len(args)}", "", e)
                return e, None
            return E.Builtin(e.name, args, pos=e.pos), INT_TYPE
        known = list(self.predicates) + list(self.functions)
        import difflib  # an error's hint, never on a correct file's path

        close = difflib.get_close_matches(e.name, known + list(E.BUILTINS), n=1)
        hint = f"did you mean '{close[0]}'?" if close else suggest(e.name, known)  # built-ins suggested, never listed
        # '(\u0430nd ...)' with a Cyrillic '\u0430' in PDDL: the connective, named with the letter
        hint = E.look_alike_hint(e.name, [*known, *E.BUILTINS, *_PDDL_WORDS]) or hint
        self._err(f"unknown predicate or function '{e.name}'", hint, e)
        for a in e.args:  # still report errors inside the arguments
            self._resolve(a, scope)
        return e, None

    def _args(self, e, sig: Signature, args, scope, what: str):
        if len(args) != sig.arity:
            self._err(f"wrong arity: {what} '{sig.name}' takes {plural(sig.arity, 'argument')}, got {len(args)}",
                      f"declared as {sig.name}({', '.join(sig.arg_types)})", e)
            return None
        out = []
        good = True
        for i, (a, want) in enumerate(zip(args, sig.arg_types), 1):
            self.in_args += 1
            try:
                ra, kind = self._resolve(a, scope)
            finally:
                self.in_args -= 1
            out.append(ra)
            if kind is None:
                good = False
                continue
            if kind == BOOL or not self.is_subtype(kind, want):
                self._err(f"type mismatch: argument {i} of '{sig.name}' is '{E.unparse(a)}', {_a_kind(kind)}",
                          f"expected {'a number' if want == INT_TYPE else 'an object of type ' + want}", a)
                good = False
        return tuple(out) if good else None

    def _atom(self, e, name, args, scope):
        sig = self.predicates[name]
        ra = self._args(e, sig, args, scope, "predicate")
        return (E.Atom(name, ra, pos=e.pos), BOOL) if ra is not None else (e, None)

    def _fterm(self, e, name, args, scope):
        sig = self.functions[name]
        ra = self._args(e, sig, args, scope, "function")
        return (E.FTerm(name, ra, pos=e.pos), INT_TYPE) if ra is not None else (e, None)

    def _r_Arith(self, e, scope):
        left = self.term(e.left, scope)
        right = self.term(e.right, scope)
        return E.Arith(e.op, left, right, pos=e.pos), INT_TYPE

    def _r_Negate(self, e, scope):
        return E.Negate(self.term(e.operand, scope), pos=e.pos), INT_TYPE

    def _r_Compare(self, e, scope):
        left, lk = self._resolve(e.left, scope)
        right, rk = self._resolve(e.right, scope)
        out = E.Compare(e.op, left, right, pos=e.pos)
        if lk is None or rk is None:
            return out, BOOL
        if BOOL in (lk, rk):
            self._err(f"cannot compare a formula with '{e.op}'", "use 'and', 'or', 'implies' to combine formulas", e)
        elif (lk == INT_TYPE) != (rk == INT_TYPE):
            self._err(f"cannot compare the {_kind_name(lk)} '{E.unparse(e.left)}' with the "
                      f"{_kind_name(rk)} '{E.unparse(e.right)}'", "both sides must be numbers or both objects", e)
        elif lk != INT_TYPE and e.op not in ("=", "!="):
            self._err(f"objects can only be compared with = and !=, not '{e.op}'", "", e)
        elif lk != INT_TYPE and not (self.is_subtype(lk, rk) or self.is_subtype(rk, lk)):
            verdict = "always false" if e.op == "=" else "always true"
            self.warn(f"'{E.unparse(e)}' compares an object of type {lk} with one of type {rk}: {verdict}",
                      "no object has both types; compare objects of the same type", e.pos)
        return out, BOOL

    def _bool(self, e, scope):
        return self.formula(e, scope)

    def _r_Not(self, e, scope):
        return E.Not(self._bool(e.operand, scope), pos=e.pos), BOOL

    def _r_And(self, e, scope):
        return E.And(tuple(self._bool(o, scope) for o in e.operands), pos=e.pos), BOOL

    def _r_Or(self, e, scope):
        return E.Or(tuple(self._bool(o, scope) for o in e.operands), pos=e.pos), BOOL

    def _r_Implies(self, e, scope):
        return E.Implies(self._bool(e.left, scope), self._bool(e.right, scope), pos=e.pos), BOOL

    def _r_Quantified(self, e, scope):
        inner = dict(scope)
        decls = []
        seen = set()
        for d in e.variables:
            if d.name in seen:
                self._err(f"duplicate variable '?{d.name}' in {e.kind}", "give each variable its own name", d)
            seen.add(d.name)
            if isinstance(d.type, E.TypeRange):
                t = self.type_range(d.type, scope)
            else:
                t = d.type if self.check_type_name(d.type, d) else None
            decls.append(E.VarDecl(d.name, t, pos=d.pos))
            inner[d.name] = t
        body = self.formula(e.body, inner)
        return E.Quantified(e.kind, tuple(decls), body, pos=e.pos), BOOL


def _minus_hint(name: str, known: set[str]) -> str | None:
    """'capacity-1' is one name (names may hold inner '-'): say how to write the subtraction."""
    parts = name.split("-")
    for i in range(1, len(parts)):
        left, right = "-".join(parts[:i]), "-".join(parts[i:])
        if left in known or right in known or right.isdigit():
            return f"a '-' inside a name is part of it: write '{left} - {right}' with spaces for a subtraction"
    return None


def _kind_name(kind: str) -> str:
    if kind == BOOL:
        return "formula"
    if kind == INT_TYPE:
        return "number"
    return f"object of type {kind}"


def _a_kind(kind: str) -> str:
    return "a formula" if kind == BOOL else "a number" if kind == INT_TYPE else f"an object of type {kind}"


def located_warner(locate: Callable[[int], Location]):
    """A ``warn`` callback for Resolver that logs one located warning line."""

    def warn(msg: str, hint: str, offset: int) -> None:
        logging.getLogger("tamp.lang").warning("%s", InputError(msg, hint, locate(offset)).render())

    return warn


def located_reporter(errors: list[InputError], locate: Callable[[int], Location]):
    """A ``report`` callback for Resolver that appends located InputErrors."""

    def report(msg: str, hint: str, offset: int) -> None:
        errors.append(InputError(msg, hint, locate(offset)))

    return report


_COMMAND: ContextVar[str | None] = ContextVar("tamp_command", default=None)


@contextmanager
def for_command(command: str | None) -> Iterator[None]:
    """Files loaded inside are for ``tamp COMMAND``: a file given in the wrong place names that command."""
    token = _COMMAND.set(command)
    try:
        yield
    finally:
        _COMMAND.reset(token)


def order_hint(give: str) -> str:
    """'give the domain first: tamp convert DOMAIN PROBLEM', naming the command the files were given to
    ('run', the usual one, when the loader was not told it)."""
    command = _COMMAND.get() or "run"
    return f"{give}: tamp {command} DOMAIN PROBLEM{AFTER_THE_FILES.get(command, '')}"


AFTER_THE_FILES = {"check": " SOLUTION", "replay": " SOLUTION", "plot": " [SOLUTION]"}  # their usage's rest
