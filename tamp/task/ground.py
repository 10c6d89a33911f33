"""Lifted model -> grounded task.

Grounding enumerates every action's parameter bindings, taking a parameter's
values from the static facts of a precondition atom it completes (a join, as
Fast Downward's grounding does), pruning with static facts as soon as the
variables of a static precondition are bound, and
partially evaluates every formula: what is left depends only on the state
and is compiled (``vec.py``) for the graph builder.
"""

from __future__ import annotations

import itertools
import logging
import math
import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from tamp.errors import InputError, LimitExceeded, Location, TampError
from tamp.lang import expr as E
from tamp.lang.load import static_int
from tamp.lang.model import Action, Domain, Problem, show_int
from tamp.task import vec as V
from tamp.words import plural

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class GroundAction:
    """One action with its parameters bound; hashable, usable as an edge key."""

    index: int
    name: str
    args: tuple  # objects (str) and integers
    pos: tuple[int, ...]
    neg: tuple[int, ...]
    condition: V.GExpr  # the non-literal rest of the precondition (True if none)
    add: tuple[int, ...]
    delete: tuple[int, ...]
    assign: tuple[tuple[int, V.GExpr], ...]  # (variable, value) set from the pre-state
    change: tuple[tuple[int, V.GExpr], ...]  # (variable, delta) added, from the pre-state
    cost: V.GExpr  # a number, or an expression of the pre-state
    skill: tuple | None = None  # (skill name, bound args)

    @property
    def label(self) -> str:
        return f"{self.name}({', '.join(str(a) for a in self.args)})"

    @property
    def static_cost(self) -> int | None:
        """The cost when it does not depend on the state: an exact integer (within 2**62), else None."""
        return int(self.cost) if V.is_const(self.cost) else None


@dataclass
class Task:
    """A grounded problem: fluent facts, numeric variables, actions, goal, constraints."""

    domain: Domain
    problem: Problem
    facts: list[tuple]
    variables: list[tuple]
    init_facts: tuple[int, ...]
    init_values: tuple[int, ...]
    actions: list[GroundAction]
    goal: V.GExpr
    constraints: list[tuple[str, V.GExpr]]  # (name, formula true in violating states)
    fact_index: dict[tuple, int] = field(default_factory=dict)
    var_index: dict[tuple, int] = field(default_factory=dict)

    @property
    def words(self) -> int:
        return max(1, (len(self.facts) + 63) // 64)

    def _fact_text(self) -> tuple[list[str], list[int]]:
        """Each fact's text and its place in the readable order, computed once per task."""
        cached = self.__dict__.get("_text_cache")
        if cached is None or len(cached[0]) != len(self.facts):
            where = {f: i for i, f in enumerate(self.facts)}
            rank = [0] * len(self.facts)
            for r, f in enumerate(sorted_atoms(self.facts)):
                rank[where[f]] = r
            cached = self.__dict__["_text_cache"] = ([fmt_atom(f) for f in self.facts], rank)
        return cached

    def true_indices(self, words: np.ndarray) -> list[int]:
        """Indices of the facts set in one state's packed words."""
        w = np.ascontiguousarray(words, dtype="<u8")
        return np.flatnonzero(np.unpackbits(w.view(np.uint8), bitorder="little")[: len(self.facts)]).tolist()

    def describe(self, words: np.ndarray, values: np.ndarray) -> str:
        """A state in readable form: the true fluent facts, then the numeric values."""
        text, rank = self._fact_text()
        parts = [text[i] for i in sorted(self.true_indices(words), key=rank.__getitem__)]
        parts += [f"{fmt_atom(v)}={int(values[j])}" for j, v in enumerate(self.variables)]
        return ", ".join(parts) if parts else "(empty)"


def fmt_atom(atom: tuple) -> str:
    """at(wolf, left) for ('at', 'wolf', 'left'); a 0-ary atom is its bare name."""
    return f"{atom[0]}({', '.join(str(a) for a in atom[1:])})" if len(atom) > 1 else str(atom[0])


def _sort_key(atom: tuple):
    return tuple((0, a) if isinstance(a, int) else (1, str(a)) for a in atom)


def sorted_atoms(atoms) -> list[tuple]:
    """Ground atoms in the readable order (integers before names at each argument), deterministically.

    Tuples of names compare as ``_sort_key`` orders them, so they are sorted as they are (a million
    facts: ~1 s instead of ~8 s building keys); only where an integer meets a name at the same
    argument (a TypeError) is the key built. A sort that completes compared only pairs the two
    orders agree on, and atoms are distinct, so both give the same list.
    """
    atoms = list(atoms)
    try:
        return sorted(atoms)
    except TypeError:
        return sorted(atoms, key=_sort_key)


DEFAULT_MAX_BINDINGS = 1_000_000
MAX_CONDITIONS = 12  # conditional effects of one ground action: 2**12 variants at most


class _Grounder:
    def __init__(self, domain: Domain, problem: Problem, max_bindings: int = DEFAULT_MAX_BINDINGS,
                 join: bool = True):
        self.d, self.p = domain, problem
        self.numbers = problem.numbers  # what a problem number is in simp (``fits`` tries smaller ones)
        self.values = problem.init_values  # what a static function's value is in simp (likewise)
        self.max_bindings = max_bindings
        self.join = join  # bind parameters through static facts first (False: enumerate whole domains, for tests)
        self._static_by_pred: dict[str, list[tuple]] | None = None
        self.tried = 0  # candidate bindings enumerated, pruned ones included
        self.warned: set = set()
        self.fluent_preds = {eff.target.pred for a in domain.actions.values() for eff in a.effects
                             if eff.kind in ("add", "del")}
        self.fluent_funcs = {eff.target.func for a in domain.actions.values() for eff in a.effects
                             if eff.kind not in ("add", "del")}
        # one pass over init (a million facts: ~0.1 s), none when no predicate is fluent; the rest by set difference
        fp, init = self.fluent_preds, problem.init_facts
        init = init if isinstance(init, frozenset) else frozenset(init)
        self.fluent_init = frozenset(f for f in init if f[0] in fp) if fp else frozenset()
        self.static_facts = init - self.fluent_init if self.fluent_init else init
        self.facts: dict[tuple, int] | None = None  # None until the universe is known
        self.variables: dict[tuple, int] = {}
        for key in sorted_atoms(k for k in problem.init_values if k[0] in self.fluent_funcs):
            if key[0] in self.fluent_funcs:
                self.variables[key] = len(self.variables)
                if abs(problem.init_values[key]) > V.VALUE_LIMIT:
                    raise InputError(f"the initial value of '{fmt_atom(key)}' is beyond +-{V.VALUE_LIMIT:,}",
                                     "numeric state variables are limited to 32-bit integers",
                                     problem.init_loc or Location(problem.file))

    # ----------------------------------------------------------- domains
    def values_of(self, t: str | E.TypeRange, where: str, loc: Location | None = None) -> list:
        """The values a parameter or quantified variable ranges over; ``loc``: where to say an empty range is."""
        if isinstance(t, E.TypeRange):
            lo, hi = static_int(t.low, self.p.numbers), static_int(t.high, self.p.numbers)
            if lo is None or hi is None:
                raise InputError(f"the range {E.unparse(t)} in {where} is not constant",
                                 "bounds may use integers and problem numbers only")
            if hi - lo + 1 > self.max_bindings:
                blamed = self.range_numbers([t], lambda sizes: sizes[0] <= self.max_bindings)
                if blamed:  # the problem's line: the domain's range is fine with a smaller number
                    at = f"; the range is the domain's, at {loc}" if loc is not None and loc.line > 0 else ""
                    raise LimitExceeded(f"the problem's {self.given(blamed)} give{'s' * (len(blamed) == 1)} the range "
                                        f"{E.unparse(t)} in {where} more than {plural(self.max_bindings, 'value')} "
                                        f"({show_int(lo)}..{show_int(hi)})",
                                        f"give a smaller value, or raise --max-bindings{at}",
                                        self.blamed_loc(blamed[0]))
                raise LimitExceeded(f"the range {show_int(lo, False)}..{show_int(hi, False)} in {where} has more than "
                                    f"{plural(self.max_bindings, 'value')}",
                                    "narrow the range, or raise --max-bindings")
            if hi < lo and (where, lo, hi) not in self.warned:
                self.warned.add((where, lo, hi))
                text = f"the range {show_int(lo, False)}..{show_int(hi, False)} in {where} is empty"
                log.warning("%s", InputError(text, "it takes no value, so nothing is grounded over it: check its "
                                             "bounds and the problem numbers they use", loc).render()
                            if loc is not None else text)
            return list(range(lo, hi + 1))
        return self.p.objects_of(self.d, t)

    # ----------------------------------------------------------- simplify
    def simp(self, e: E.Expr, env: dict) -> V.GExpr:
        """Partially evaluate ``e`` under ``env``; fluent parts stay symbolic."""
        if isinstance(e, E.Int):
            return e.value
        if isinstance(e, E.BoolConst):
            return e.value
        if isinstance(e, E.Var):
            return env[e.name]
        if isinstance(e, E.Obj):
            return e.name
        if isinstance(e, E.Num):
            return self.numbers[e.name]
        if isinstance(e, E.Atom):
            key = (e.pred, *self.ground_args(e, env))
            if e.pred not in self.fluent_preds:
                return key in self.static_facts
            if self.facts is None:
                return _UNKNOWN
            idx = self.facts.get(key)
            return False if idx is None else V.Fact(idx)
        if isinstance(e, E.FTerm):
            key = (e.func, *self.ground_args(e, env))
            if e.func not in self.fluent_funcs:
                if key not in self.values:
                    raise InputError(f"'{fmt_atom(key)}' has no value", f"add '{fmt_atom(key)} = ...' to the problem's init",
                                     self.p.init_loc)
                return self.values[key]
            if key not in self.variables:
                raise InputError(f"'{fmt_atom(key)}' has no initial value",
                                 f"add '{fmt_atom(key)} = ...' to the problem's init", self.p.init_loc)
            return V.Value(self.variables[key])
        if isinstance(e, E.Compare):
            return V.g_cmp(e.op, self.simp(e.left, env), self.simp(e.right, env))
        if isinstance(e, E.Arith):
            return V.g_arith(e.op, (self.simp(e.left, env), self.simp(e.right, env)))
        if isinstance(e, E.Negate):
            return V.g_arith("neg", (self.simp(e.operand, env),))
        if isinstance(e, E.Builtin):
            return V.g_arith(e.func, tuple(self.simp(a, env) for a in e.args))
        if isinstance(e, E.Not):
            return V.g_not(self.simp(e.operand, env))
        if isinstance(e, E.And):
            return V.g_and(self.simp(o, env) for o in e.operands)
        if isinstance(e, E.Or):
            return V.g_or(self.simp(o, env) for o in e.operands)
        if isinstance(e, E.Implies):
            return V.g_or((V.g_not(self.simp(e.left, env)), self.simp(e.right, env)))
        if isinstance(e, E.Quantified):
            names = [d.name for d in e.variables]
            domains = [self.values_of(d.type if isinstance(d.type, str) else
                                      E.TypeRange(_const_expr(self.simp(d.type.low, env)),
                                                  _const_expr(self.simp(d.type.high, env))),
                                      f"'{e.kind}'") for d in e.variables]
            size = math.prod(len(dom) for dom in domains)
            if size > self.max_bindings:
                blamed = self.range_numbers([d.type for d in e.variables], lambda sizes: math.prod(
                    len(dom) if s is None else s for s, dom in zip(sizes, domains)) <= self.max_bindings)
                if blamed:  # the problem's line: the quantifier's ranges are fine with a smaller number
                    decls = ", ".join(f"?{d.name} - {d.type if isinstance(d.type, str) else E.unparse(d.type)}"
                                      for d in e.variables)
                    raise LimitExceeded(f"the problem's {self.given(blamed)} make{'s' * (len(blamed) == 1)} "
                                        f"'{e.kind}' over {show_int(size)} combinations too large to expand",
                                        f"give a smaller value, or raise --max-bindings; the quantifier "
                                        f"'{e.kind} {decls}' is the domain's", self.blamed_loc(blamed[0]))
                raise LimitExceeded(f"'{e.kind}' over {show_int(size)} combinations is too large to expand",
                                    "narrow the quantified types or ranges, or raise --max-bindings")
            parts = (self.simp(e.body, {**env, **dict(zip(names, combo))}) for combo in itertools.product(*domains))
            return V.g_or(parts) if e.kind == "exists" else V.g_and(parts)
        raise TypeError(f"cannot ground {e!r}")  # pragma: no cover

    def ground_args(self, e, env) -> tuple:
        out = []
        for a in e.args:
            v = self.simp(a, env)
            if not V.is_const(v):
                raise InputError(f"the argument '{E.unparse(a)}' of '{E.unparse(e)}' depends on the state",
                                 "arguments must be objects, parameters or constant numbers")
            out.append(v)
        return tuple(out)

    # ----------------------------------------------------------- bindings
    def bindings(self, action: Action):
        """(binding, decided) pairs whose static preconditions hold, in declaration order.

        ``decided`` maps the index of each precondition conjunct that was decided here (it does not
        depend on the state) to its value, so grounding the action does not evaluate it again:
        a static ``forall`` over 64 cases is expanded once per binding, not twice. ``distinct``
        groups skip equal values; ``unordered`` groups take values in domain order only, so each
        combination is grounded once, not once per order.
        """
        params = action.parameters
        conj = action.precondition.operands if isinstance(action.precondition, E.And) else (action.precondition,)
        # check each conjunct as soon as its last free variable is bound
        order = [p.name for p in params]
        checks: dict[int, list[tuple[int, E.Expr]]] = {}
        for ci, c in enumerate(conj):
            fv = E.free_vars(c)
            depth = max((order.index(v) for v in fv), default=-1)
            checks.setdefault(depth, []).append((ci, c))
        domains = [self.values_of(p.type, f"parameter '{p.name}' of '{action.name}'", action.loc) for p in params]
        rank = [{v: r for r, v in enumerate(dom)} for dom in domains]
        joins = self.static_joins(params, conj, order, rank) if self.join else {}
        after, differ = _group_rules(action, order)
        decided: dict[int, bool] = {}

        def ok(depth: int, env: dict) -> bool:
            for ci, c in checks.get(depth, ()):
                g = self.simp(c, env)
                if g is False:
                    return False
                if isinstance(g, bool):
                    decided[ci] = g
                else:
                    decided.pop(ci, None)
            return True

        if not ok(-1, {}):
            return
        self.tried = 0  # the limit is per action
        sure = _sure_tries(domains, checks, joins, after, differ)
        if sure > self.max_bindings:  # refused before any is made (it took seconds and GBs to count them)
            types = [p.type for p in params]
            blamed = self.range_numbers(types, lambda sizes: _sure_tries(
                [dom if s is None else range(s) for dom, s in zip(domains, sizes)], checks, joins, after, differ)
                <= self.max_bindings)
            if blamed:  # the problem's line: the domain's ranges are fine with a smaller number
                raise self._bindings_blamed(action, blamed, f" ({show_int(sure)})")
            raise LimitExceeded(f"grounding '{action.name}' would try more than "
                                f"{plural(self.max_bindings, 'parameter binding')} ({show_int(sure)})",
                                "narrow the parameter types or ranges, or raise --max-bindings")
        values: list = [None] * len(params)

        def rec(i: int, env: dict):
            if i == len(params):
                yield dict(env), dict(decided)
                return
            prev = after.get(i)
            dom = domains[i]
            if i in joins:  # only the values a static atom allows, in domain order: the same bindings survive
                dom = min((index.get(tuple(env[n] for n in bound), ()) for bound, index in joins[i]), key=len)
            for v in dom:
                if prev is not None and (rank[i][v] < rank[prev[0]][values[prev[0]]] or
                                         prev[1] and rank[i][v] == rank[prev[0]][values[prev[0]]]):
                    continue
                if any(values[j] == v for j in differ.get(i, ())):
                    continue
                self.tried += 1
                if self.tried > self.max_bindings:
                    # past the estimate above: the problem's number is to blame if, set to 1, even every
                    # binding of the parameters' whole domains (no pruning) is within the limit
                    blamed = self.range_numbers([p.type for p in params], lambda sizes: _all_tries(
                        [len(dom) if s is None else s for dom, s in zip(domains, sizes)]) <= self.max_bindings)
                    if blamed:
                        raise self._bindings_blamed(action, blamed, "")
                    raise LimitExceeded(f"grounding '{action.name}' tried more than "
                                        f"{plural(self.max_bindings, 'parameter binding')}", "narrow the parameter types or ranges, "
                                        "or raise --max-bindings")
                env[params[i].name] = v
                values[i] = v
                if ok(i, env):
                    yield from rec(i + 1, env)
            env.pop(params[i].name, None)

        yield from rec(0, {})

    def _bindings_blamed(self, action: Action, blamed: list[tuple], tries: str) -> LimitExceeded:
        """The bindings limit, blamed on the problem's numbers ``blamed`` (see ``range_numbers``)."""
        ranges = ", ".join(f"?{p.name} - {E.unparse(p.type)}" for p in action.parameters
                           if isinstance(p.type, E.TypeRange))
        at = f" at {action.loc}" if action.loc is not None and action.loc.line > 0 else ""
        return LimitExceeded(f"the problem's {self.given(blamed)} make{'s' * (len(blamed) == 1)} grounding "
                             f"'{action.name}' try more than {plural(self.max_bindings, 'parameter binding')}{tries}",
                             f"give a smaller value, or raise --max-bindings; the parameters "
                             f"of '{action.name}'{at} range over {ranges}", self.blamed_loc(blamed[0]))

    def static_joins(self, params, conj, order: list[str], rank: list[dict]) -> dict[int, list[tuple[list, dict]]]:
        """Per parameter position i, for each positive static atom of the precondition bound last by parameter
        i: (the atom's other variables, an index from their values to parameter i's values that make the atom
        a static fact, in domain order).

        Enumerating those values instead of parameter i's whole domain prunes exactly the bindings the atom
        would prune (it is False for every other value) without trying them, as Fast Downward's and
        pyperplan's groundings join over static facts: visitall's move(?cur ?next) with connected(?cur ?next)
        tries 4 neighbours per place, not every place.
        """
        if self._static_by_pred is None:
            self._static_by_pred = {}
            for f in self.static_facts:
                self._static_by_pred.setdefault(f[0], []).append(f)
        out: dict[int, list[tuple[list, dict]]] = {}
        for c in conj:
            if not isinstance(c, E.Atom) or c.pred in self.fluent_preds or \
                    not all(isinstance(a, (E.Var, E.Obj)) for a in c.args):
                continue
            names = [a.name for a in c.args if isinstance(a, E.Var)]
            if not names or any(n not in order for n in names):
                continue
            i = max(order.index(n) for n in names)
            if not isinstance(params[i].type, str):
                continue  # an integer range: its values are not objects of facts
            out.setdefault(i, []).append(self._atom_index(c, params[i].name, rank[i]))
        return out

    def _atom_index(self, c: E.Atom, target: str, rank: dict) -> tuple[list, dict]:
        """(the atom's variables other than ``target``, in argument order; {their values: target's values})."""
        bound = [a.name for a in c.args if isinstance(a, E.Var) and a.name != target]
        index: dict[tuple, set] = {}
        for f in self._static_by_pred.get(c.pred, ()):
            if len(f) - 1 != len(c.args):
                continue
            val, key, good = None, [], True
            for a, x in zip(c.args, f[1:]):
                if isinstance(a, E.Obj):
                    good = x == a.name
                elif a.name == target:
                    good = val is None or val == x
                    val = x
                else:
                    key.append(x)
                if not good:
                    break
            if good and val in rank:
                index.setdefault(tuple(key), set()).add(val)
        return bound, {k: sorted(vs, key=rank.__getitem__) for k, vs in index.items()}

    # ----------------------------------------------------------- ground
    def run(self) -> Task:
        clock = _Stages()
        raw = []  # (action, env, adds) for the first pass
        universe: dict[tuple, None] = dict.fromkeys(sorted_atoms(self.fluent_init))
        clock.done("grounding: init split into %s and %s", plural(len(self.static_facts), "static fact"),
                   plural(len(universe), "fluent fact"))
        enumerated = 0
        for action in self.d.actions.values():
            with _located(action.loc):
                before, self.tried = len(raw), 0
                for env, decided in self.bindings(action):
                    adds = [(eff.target.pred, *self.ground_args(eff.target, e2))
                            for eff, e2, cond in self.effect_instances(action, env) if eff.kind == "add"]
                    raw.append((action, env, decided))
                    for a in adds:
                        universe.setdefault(a)
            enumerated += self.tried
            clock.done("grounding: '%s': %s enumerated, %s kept", action.name, plural(self.tried, "candidate binding"),
                       f"{len(raw) - before:,}")
        self.facts = {f: i for i, f in enumerate(universe)}
        actions: list[GroundAction] = []
        for action, env, decided in raw:
            with _located(action.loc):
                actions.extend(self.ground_variants(action, env, len(actions), decided))
        clock.done("grounding: %s enumerated, %s tried, %s kept%s; %s in the universe",
                   plural(enumerated, "candidate binding"), plural(len(raw), "binding"),
                   plural(len(actions), "grounded action"),
                   " (conditional effects make one per case)" if len(actions) > len(raw) else "",
                   plural(len(self.facts), "fluent fact"))
        with _located(Location(self.p.file)):
            goal = self.fits(self.simp(self.p.goal, {}), "the goal", (self.p.goal, {}))
        constraints = []
        for name, c in self.d.constraints.items():
            with _located(c.loc):
                f = self.fits(self.simp(c.formula, {}), f"the constraint '{name}'", (c.formula, {}))
            constraints.append((name, f if c.mode == "forbid" else V.g_not(f)))
        init_facts = tuple(self.facts[f] for f in self.fluent_init)
        init_values = tuple(self.p.init_values[k] for k in self.variables)
        clock.done("grounding: the goal, %s and the initial state (%s true)", plural(len(constraints), "constraint"),
                   plural(len(init_facts), "fluent fact"))
        log.info("grounded %s over %s and %s in %.3f s", plural(len(actions), "action"),
                 plural(len(self.facts), "fluent fact"), plural(len(self.variables), "numeric variable"),
                 clock.total())
        return Task(self.d, self.p, list(self.facts), list(self.variables), tuple(sorted(init_facts)),
                    init_values, actions, goal, constraints, dict(self.facts), dict(self.variables))

    def fits(self, g: V.GExpr, what: str, source: tuple[E.Expr, dict] | None = None) -> V.GExpr:
        """Refuse expressions that could overflow the graph builder's int64 arithmetic.

        ``source``, the expression and the binding ``g`` was grounded from, lets the refusal blame a number
        the problem gives when the expression fits with that number at 1: the problem's line, not the domain's."""
        bad = V.too_large(g)
        if bad is not None:
            limits = f"state values are limited to +-{V.VALUE_LIMIT:,} and constants must keep products below 2**62"
            blamed = self.blamed_numbers(*source) if source is not None else []
            if blamed:
                raise InputError(f"the problem's {self.given(blamed)} may make {what} exceed 64-bit integers",
                                 f"give a smaller value: {limits}", self.blamed_loc(blamed[0]))
            raise InputError(f"{what} may exceed 64-bit integers", limits)
        return g

    def blamed_numbers(self, e: E.Expr, env: dict, ok=None) -> list[tuple]:
        """What the problem gives without which ``e`` fits (``ok`` of its grounding: within 64 bits by default):
        one of them set to 1, else all of them. Each is ('number', name) for a number of the problem's
        'numbers:', or ('value', key) for an init value of a static function (``time(ann) = 10^19``)."""
        given = sorted(self._given_in(e, env), key=lambda b: (-abs(self.given_value(b)), b[0], str(b[1])))
        ok = ok or (lambda g: V.too_large(g) is None)
        if not given or self._fits_with(e, env, [], ok):  # 'e' alone does not overflow (a condition added to it did)
            return []
        for names in [[n] for n in given] + ([given] if len(given) > 1 else []):
            if self._fits_with(e, env, names, ok):
                return names
        return []

    def _given_in(self, e: E.Expr, env: dict) -> set[tuple]:
        """The problem's numbers and located init values of static functions that ``e`` uses (bound by ``env``)."""
        used = set()
        for x in E.walk(e):
            if isinstance(x, E.Num) and x.name in self.p.number_locs:
                used.add(("number", x.name))
            elif isinstance(x, E.FTerm) and x.func not in self.fluent_funcs:
                try:
                    key = (x.func, *self.ground_args(x, env))
                except Exception:  # noqa: BLE001 - a quantified variable's argument: not one value to blame
                    key = None
                if key in self.p.value_locs and key in self.p.init_values:
                    used.add(("value", key))
        return used

    def blamed_total(self, costs: list[tuple[E.Expr, dict]], ok) -> list[tuple]:
        """What the problem gives without which the sum of the static ``costs`` (expression, binding; a plan's
        steps) is what ``ok`` accepts: one of them set to 1, else all of them (see ``blamed_numbers``). Nothing
        when a cost depends on the state: the problem's values then are not all it is made of."""
        given = sorted(set().union(*(self._given_in(e, env) for e, env in costs)),
                       key=lambda b: (-abs(self.given_value(b)), b[0], str(b[1])))

        def fits(ones: list[tuple]) -> bool:
            saved, saved_values = self.numbers, self.values
            self.numbers = {**saved, **dict.fromkeys((b[1] for b in ones if b[0] == "number"), 1)}
            self.values = {**saved_values, **dict.fromkeys((b[1] for b in ones if b[0] == "value"), 1)}
            try:
                parts = [self.simp(e, env) for e, env in costs]
                return all(V.is_const(g) for g in parts) and bool(ok(sum(int(g) for g in parts)))
            except Exception:  # noqa: BLE001 - only a question asked for a message: no answer, no blame
                return False
            finally:
                self.numbers, self.values = saved, saved_values

        if not given or fits([]):
            return []
        for names in [[n] for n in given] + ([given] if len(given) > 1 else []):
            if fits(names):
                return names
        return []

    def range_numbers(self, types: list, ok) -> list[tuple]:
        """The numbers given in the problem that the integer ranges among ``types`` use, without which ``ok``
        (of the ranges' sizes, None for a type name) holds: one of them set to 1, else all of them."""
        used = sorted({("number", x.name) for t in types if isinstance(t, E.TypeRange) for x in E.walk(t)
                       if isinstance(x, E.Num) and x.name in self.p.number_locs},
                      key=lambda b: (-abs(self.p.numbers[b[1]]), b[1]))

        def sizes(ones: list[tuple]) -> list[int | None]:
            numbers = {**self.p.numbers, **dict.fromkeys((b[1] for b in ones), 1)}
            out: list[int | None] = []
            for t in types:
                lo = static_int(t.low, numbers) if isinstance(t, E.TypeRange) else None
                hi = static_int(t.high, numbers) if isinstance(t, E.TypeRange) else None
                out.append(None if lo is None or hi is None else max(hi - lo + 1, 0))
            return out

        if not used or ok(sizes([])):
            return []
        for names in [[n] for n in used] + ([used] if len(used) > 1 else []):
            if ok(sizes(names)):
                return names
        return []

    def given_value(self, blamed: tuple) -> int:
        """The value the problem gives to a number or a static function term (see ``blamed_numbers``)."""
        return self.p.numbers[blamed[1]] if blamed[0] == "number" else self.p.init_values[blamed[1]]

    def blamed_loc(self, blamed: tuple) -> Location:
        """Where the problem gives it."""
        return self.p.number_locs[blamed[1]] if blamed[0] == "number" else self.p.value_locs[blamed[1]]

    def given(self, blamed: list[tuple]) -> str:
        """"number 'capacity' = 4,000,000,000", "numbers 'a' = 5 and 'b' = 7", "init value 'time(ann)' = ..."."""
        def one(b: tuple) -> str:
            return f"'{b[1] if b[0] == 'number' else fmt_atom(b[1])}' = {show_int(self.given_value(b))}"

        kinds = {b[0] for b in blamed}
        if len(kinds) == 1:
            noun = "number" if kinds == {"number"} else "init value"
            return f"{noun}{'s' * (len(blamed) > 1)} {' and '.join(one(b) for b in blamed)}"
        return " and ".join(f"{'number' if b[0] == 'number' else 'init value'} {one(b)}" for b in blamed)

    def _fits_with(self, e: E.Expr, env: dict, ones: list[tuple], ok) -> bool:
        """Whether ``e`` grounds to what ``ok`` accepts with the numbers and init values ``ones`` set to 1."""
        saved, saved_values = self.numbers, self.values
        self.numbers = {**saved, **dict.fromkeys((b[1] for b in ones if b[0] == "number"), 1)}
        values = [b[1] for b in ones if b[0] == "value"]
        if values:
            self.values = {**saved_values, **dict.fromkeys(values, 1)}
        try:
            return bool(ok(self.simp(e, env)))
        except Exception:  # noqa: BLE001 - only a question asked for a message: no answer, no blame
            return False
        finally:
            self.numbers, self.values = saved, saved_values

    def effect_instances(self, action: Action, env: dict) -> list[tuple[E.Effect, dict, V.GExpr]]:
        """Each effect once per binding of its ``forall`` variables, with its condition grounded (True if none).

        Conditions false at grounding (static) drop their effect; before the fact universe is known a
        fluent condition is unknown, and its effect is kept.
        """
        out = []
        for eff in action.effects:
            envs = [env]
            if eff.variables:
                names = [d.name for d in eff.variables]
                doms = [self.values_of(d.type, f"'forall' in an effect of '{action.name}'", action.loc)
                        for d in eff.variables]
                envs = [{**env, **dict(zip(names, combo))} for combo in itertools.product(*doms)]
            for e2 in envs:
                cond = True if eff.condition is None else self.simp(eff.condition, e2)
                if cond is not False:
                    out.append((eff, e2, cond))
        return out

    def ground_variants(self, action: Action, env: dict, index: int,
                        decided: dict[int, bool] | None = None) -> list[GroundAction]:
        """One ground action, or one per combination of its conditional effects' conditions.

        A conditional effect is compiled away here: the variant for a combination has the
        conditions (or their negations) in its precondition and exactly the effects they enable,
        so the graph builder, the heuristics and the stores see plain actions. In every state at
        most one variant applies, all conditions are read in the state before the action, as in
        PDDL, and the variants share the action's name and arguments.
        """
        instances = self.effect_instances(action, env)
        touched = {(eff.kind, self.facts.get((eff.target.pred, *self.ground_args(eff.target, e2))))
                   for eff, e2, _ in instances if eff.kind in ("add", "del")}
        instances = [(eff, e2, self.needless(eff, e2, c, touched)) for eff, e2, c in instances]
        conds: list = []  # a condition and its negation are one: 'when p' and 'when not p' make two variants, not four
        for _, _, c in instances:
            key = _positive(c)
            if c is not True and key not in conds:
                conds.append(key)
        if len(conds) > MAX_CONDITIONS:
            raise InputError(f"{action.name}({', '.join(map(str, (env[p.name] for p in action.parameters)))}) has "
                             f"{len(conds)} different effect conditions (at most {MAX_CONDITIONS})",
                             "tamp compiles conditional effects into one action per combination of conditions: "
                             "split the action, or make conditions static")
        out: list[GroundAction] = []
        for combo in itertools.product((True, False), repeat=len(conds)):
            truth = dict(zip(conds, combo))
            extra = [c if v else V.g_not(c) for c, v in truth.items()]
            chosen = [(eff, e2) for eff, e2, c in instances
                      if c is True or truth[_positive(c)] != isinstance(c, V.GNot)]
            ga = self.ground_action(action, env, index + len(out), decided, chosen, extra)
            if ga is not None:
                out.append(ga)
        return out

    def needless(self, eff: E.Effect, env: dict, cond: V.GExpr, touched: set) -> V.GExpr:
        """True for a condition that cannot change what the effect does: 'when p: not p', 'when not p: p',
        unless the action also has the opposite effect on p (then the add would win where it did not).

        ADL domains write "forget whatever was true" that way (a forall over every object); taking such
        conditions as true keeps them from multiplying the action's variants.
        """
        if cond is True or eff.kind not in ("add", "del"):
            return cond
        idx = self.facts.get((eff.target.pred, *self.ground_args(eff.target, env)))
        if idx is None or ("add" if eff.kind == "del" else "del", idx) in touched:
            return cond
        if cond == (V.Fact(idx) if eff.kind == "del" else V.GNot(V.Fact(idx))):
            return True
        return cond

    def ground_action(self, action: Action, env: dict, index: int,
                      decided: dict[int, bool] | None = None, chosen: list | None = None,
                      extra: list | None = None) -> GroundAction | None:
        decided = decided or {}
        conj = action.precondition.operands if isinstance(action.precondition, E.And) else (action.precondition,)
        pre = V.g_and([*(decided[i] if i in decided else self.simp(c, env) for i, c in enumerate(conj)),
                       *(extra or ())])
        if pre is False:
            return None
        if chosen is None:
            chosen = [(eff, e2) for eff, e2, c in self.effect_instances(action, env) if c is True]
        args = tuple(env[p.name] for p in action.parameters)
        label = f"{action.name}({', '.join(map(str, args))})"
        self.fits(pre, f"the precondition of {label}", (action.precondition, env))
        pos, neg, rest = V.literals(pre)
        if set(pos) & set(neg):
            return None
        add, delete, assign, change = [], [], {}, {}
        for eff, eenv in chosen:
            if eff.kind in ("add", "del"):
                key = (eff.target.pred, *self.ground_args(eff.target, eenv))
                idx = self.facts.get(key)
                if idx is not None:
                    (add if eff.kind == "add" else delete).append(idx)
                continue
            target = self.simp(eff.target, eenv)
            value = self.simp(eff.value, eenv)
            self.fits(value, f"an effect of {label}", (eff.value, eenv))
            if V.is_const(value) and abs(value) > V.VALUE_LIMIT:
                limit = "numeric state variables are limited to 32-bit integers"
                blamed = self.blamed_numbers(eff.value, eenv, lambda g: not V.is_const(g) or abs(g) <= V.VALUE_LIMIT)
                if blamed:  # the problem's line: the domain's effect is fine with a smaller number
                    which = f"{self.given(blamed)} make{'s' * (len(blamed) == 1)}"
                    raise InputError(f"the problem's {which} an effect of {label} use {value:,}, beyond "
                                     f"+-{V.VALUE_LIMIT:,}",
                                     f"give a smaller value: {limit}", self.blamed_loc(blamed[0]))
                raise InputError(f"an effect of {label} uses {show_int(value)}, beyond +-{V.VALUE_LIMIT:,}", limit)
            j = target.index
            term = fmt_atom(next(k for k, i in self.variables.items() if i == j))
            if eff.kind == "assign":
                if j in assign:
                    raise InputError(f"{label} assigns '{term}' twice",
                                     "an action may assign a variable once; check parameters that can be equal")
                if j in change:
                    raise InputError(f"{label} both assigns and changes '{term}'",
                                     "an action may assign a variable, or increase/decrease it, not both")
                assign[j] = value
            else:
                if j in assign:
                    raise InputError(f"{label} both assigns and changes '{term}'",
                                     "an action may assign a variable, or increase/decrease it, not both")
                delta = value if eff.kind == "increase" else V.g_arith("neg", (value,))
                change[j] = delta if j not in change else V.g_arith("+", (change[j], delta))
        cost = self.fits(self.simp(action.cost, env), f"the cost of {label}", (action.cost, env))
        if V.is_const(cost) and cost < 0:
            raise InputError(f"{label} has a negative cost ({show_int(cost)})", "costs must be >= 0")
        skill = None
        if action.skill is not None:
            skill = (action.skill.name, tuple(self.simp(a, env) for a in action.skill.args))
        delete = [i for i in delete if i not in add]  # add wins, as in PDDL
        return GroundAction(index, action.name, args, tuple(sorted(set(pos))), tuple(sorted(set(neg))), rest,
                            tuple(sorted(set(add))), tuple(sorted(set(delete))), tuple(sorted(assign.items())),
                            tuple(sorted(change.items())), cost, skill)


class _Stages:
    """Times the stages of grounding for the -vv log: each line says what the stage did and how long it took."""

    def __init__(self):
        self.start = self.last = time.perf_counter()

    def done(self, msg: str, *args) -> None:
        now = time.perf_counter()
        if log.isEnabledFor(logging.DEBUG):
            log.debug(msg + " in %.3f s", *args, now - self.last)
        self.last = now

    def total(self) -> float:
        return time.perf_counter() - self.start


@contextmanager
def _located(loc: Location | None):
    """Give grounding errors the location of what was being grounded."""
    try:
        yield
    except TampError as e:
        if e.location is None:
            e.location = loc
        raise


def _sure_tries(domains: list, checks: dict, joins: dict, after: dict, differ: dict) -> int:
    """How many bindings grounding will certainly try (a lower bound, exact when nothing prunes): the
    parameters' domains multiplied out up to the first position where a static join, a ``distinct`` or
    ``unordered`` group or a precondition conjunct can leave values out."""
    total, width = 0, 1
    for i, dom in enumerate(domains):
        if i in joins or i in after or i in differ:
            break
        width *= len(dom)
        total += width
        if checks.get(i):
            break
    return total


def _all_tries(sizes: list[int]) -> int:
    """How many bindings grounding tries at most, nothing pruned: the domains' sizes multiplied out."""
    total, width = 0, 1
    for n in sizes:
        width *= n
        total += width
    return total


def _group_rules(action: Action, order: list[str]) -> tuple[dict, dict]:
    """Per parameter position: the earlier ``unordered`` member it must not precede (and whether
    it must differ from it), and the earlier ``distinct`` members it must differ from."""
    after: dict[int, tuple[int, bool]] = {}
    differ: dict[int, list[int]] = {}
    distinct_pairs = set()
    for group in action.distinct:
        idx = sorted(order.index(n) for n in group)
        for k, i in enumerate(idx):
            differ.setdefault(i, []).extend(idx[:k])
            distinct_pairs.update((j, i) for j in idx[:k])
    for group in action.unordered:
        idx = sorted(order.index(n) for n in group)
        for j, i in zip(idx, idx[1:]):
            after[i] = (j, (j, i) in distinct_pairs)
    return after, differ


def _positive(c: V.GExpr) -> V.GExpr:
    """The condition without its outer negation."""
    return c.operand if isinstance(c, V.GNot) else c


class _Unknown:
    """Stands for a fluent atom while the fact universe is not yet known."""

    def __repr__(self) -> str:
        return "<unknown>"


_UNKNOWN = _Unknown()


def _const_expr(v) -> E.Expr:
    if V.is_const(v) and isinstance(v, int):
        return E.Int(v)
    raise InputError("a quantifier range depends on the state", "range bounds must be constant")


def ground(domain: Domain, problem: Problem, max_bindings: int = DEFAULT_MAX_BINDINGS, join: bool = True) -> Task:
    """Ground ``problem``; errors in values only known now raise InputError."""
    return _Grounder(domain, problem, max_bindings, join).run()
