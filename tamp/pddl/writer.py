"""tamp's model -> PDDL that Fast Downward (and, for STRIPS-shaped domains, pyperplan) reads.

The export is lifted and readable: tamp's actions stay action schemas. Three
things have no PDDL counterpart and are compiled, each with a comment in the
written file:

* **safety constraints** are regressed through each action's effects
  (``regress.py``) and conjoined to its precondition, so an action cannot
  lead to an unsafe state;
* **integers** (range parameters, function values) become objects of type
  ``num`` (``n0``, ``n1``, ...) over one contiguous range (the values written
  as objects: init values, parameter and quantifier ranges, reachable values
  of numeric state variables; not numbers only compared with), a numeric function
  ``f(x)`` becomes a predicate ``(f ?x ?value)``, and every comparison or
  update becomes a static relation over numbers tabulated in the problem
  (``(less n1 n2)``, ``(plus n3 n2 n1)``: 3 = 2 + 1, ...);
* **costs** become ``(increase (total-cost) ...)`` (``:action-costs``); a
  cost that reads only parameters and static functions is a static function
  tabulated per binding; a cost that reads the state is refused.

Conditional effects are PDDL's ``when`` (``:conditional-effects``) and an
effect-level ``forall`` PDDL's; a conditional numeric update is compiled
into the precondition (its new value is the old one where the condition
fails), and a ``forall`` over updates is expanded over the problem's objects.

Names are lower-cased, and renamed apart where PDDL's case-insensitivity
would merge them (``_PddlNames``); ``Export.plan_step`` maps tamp's steps.
The domain file is named after the problem (``<problem>-domain.pddl``): it
declares the problem's number objects.

An action whose regressed constraints relate more than ``GROUND_WIDTH``
variables is written ground instead (one action per binding tamp keeps):
Fast Downward's translator cannot ground such schemas in reasonable time.
"""

from __future__ import annotations

import dataclasses
import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tamp.errors import Location, TampError
from tamp.lang import expr as E
from tamp.lang.load import static_int
from tamp.lang.model import INT_TYPE, ROOT_TYPE, Action, Domain, Problem
from tamp.pddl.regress import (TRUE, EffectLiteral, NumericUpdate, child_changes, map_numeric, regress, rename_bound,
                               substitute)
from tamp.task.validate import Interpreter

MAX_NUMBERS = 256  # number objects: the integers the export can speak about
MAX_RELATION_ROWS = 2_000_000  # number tuples tried to tabulate one relation
MAX_STATES = 1_000_000  # states explored to bound numeric state variables
# An action whose regressed constraints relate more variables (its parameters and the constraints'
# quantified ones) is written ground, one PDDL action per binding tamp grounds: Fast Downward's
# translator grounds such lifted axioms far too slowly (jealous husbands with a boat for three: 9).
GROUND_WIDTH = 7


# the common shapes of a comparison get a readable name; the others are rel1, rel2, ...
_RELATION_NAMES = {"x0 < x1": "less", "x0 <= x1": "leq", "x0 > x1": "greater", "x0 >= x1": "geq",
                   "x0 = x1 + x2": "plus", "x0 = x1 - x2": "minus", "x0 = x1 + 1": "succ", "x0 = x1 - 1": "pred"}


class ExportError(TampError):
    """A domain or problem outside the PDDL fragment the exporter writes."""


def _raise_all(refusals: list[ExportError]) -> None:
    """Raise the export's refusals, all at once: the one ExportError, or an ErrorList of several."""
    if len(refusals) == 1:
        raise refusals[0]
    if refusals:
        from tamp.errors import ErrorList

        raise ErrorList(list(refusals))


# ------------------------------------------------------------------ a small PDDL formula IR
# ('atom', name, args) ('not', f) ('and', [..]) ('or', [..]) ('exists'|'forall', [(var, type)], f)
# ('eq', a, b); True / False. Built through the simplifying helpers below.

def _and(parts):
    out = []
    for p in parts:
        if p is True:
            continue
        if p is False:
            return False
        for q in (p[1] if p[0] == "and" else [p]):
            if q not in out:
                out.append(q)
    if any(("not", q) in out for q in out):
        return False  # a literal and its negation
    return True if not out else out[0] if len(out) == 1 else ("and", out)


def _or(parts):
    out = []
    for p in parts:
        if p is False:
            continue
        if p is True:
            return True
        for q in (p[1] if p[0] == "or" else [p]):
            if q not in out:
                out.append(q)
    if any(("not", q) in out for q in out):
        return True
    return False if not out else out[0] if len(out) == 1 else ("or", out)


def _not(p):
    if isinstance(p, bool):
        return not p
    return p[1] if p[0] == "not" else ("not", p)


def _eq(a: str, b: str):
    """``(= a b)``, decided on sight: the same term, or two different constants (PDDL's names are unique)."""
    if a == b:
        return True
    if not a.startswith("?") and not b.startswith("?"):
        return False
    return ("eq", a, b)


def _show(f, indent: int = 0, wrap: bool = False) -> str:
    if f is True:
        return "(and)"
    if f is False:
        return "(or)"
    kind = f[0]
    if kind == "atom":
        return f"({' '.join([f[1], *f[2]])})"
    if kind == "raw":
        return f[1]
    if kind == "eq":
        return f"(= {f[1]} {f[2]})"
    if kind == "not":
        return f"(not {_show(f[1], indent)})"
    if kind == "when":
        return f"(when {_show(f[1], indent + 2)} {_show(f[2], indent + 2)})"
    if kind in ("and", "or"):
        inner = [_show(p, indent + 2) for p in f[1]]
        if wrap or sum(map(len, inner)) > 90:
            pad = "\n" + " " * (indent + 2)
            return f"({kind}{pad}{pad.join(inner)})"
        return f"({kind} {' '.join(inner)})"
    if kind in ("exists", "forall"):
        decl = " ".join(f"{v} - {t}" for v, t in f[1])
        return f"({kind} ({decl}) {_show(f[2], indent + 2)})"
    raise TypeError(f)


def _features(f, out: set[str]) -> None:
    """The PDDL requirements a formula needs."""
    if isinstance(f, bool):
        if f is False:
            out.add(":disjunctive-preconditions")  # written (or)
        return
    kind = f[0]
    req = {"not": ":negative-preconditions", "or": ":disjunctive-preconditions", "eq": ":equality",
           "exists": ":existential-preconditions", "forall": ":universal-preconditions"}.get(kind)
    if req:
        out.add(req)
    if kind == "not":
        _features(f[1], out)
    elif kind in ("and", "or"):
        for p in f[1]:
            _features(p, out)
    elif kind in ("exists", "forall"):
        _features(f[2], out)


# ------------------------------------------------------------------ the result

@dataclass
class ExportedAction:
    """How a tamp step maps onto the exported schema: tamp's parameters, then these extra ones."""

    name: str
    params: list[str]  # tamp's parameter names, in order
    extras: list[tuple[str, E.Expr]]  # (PDDL variable, its value: an integer expression of the pre-state)
    # a conditional update's new value: (condition, old value) -- the value is the old one where it fails
    fallbacks: dict[str, tuple[E.Expr, E.Expr]] = field(default_factory=dict)


@dataclass
class Export:
    domain_name: str
    problem_name: str
    domain_text: str
    problem_text: str
    actions: dict[str, ExportedAction]
    numbers: range  # the integers that have a 'num' object
    number_names: dict[int, str]
    fragment: str  # "strips" (pyperplan reads it too) or "adl" (Fast Downward)
    unit_cost: bool
    notes: list[str] = field(default_factory=list)
    ground_steps: dict[tuple, str] = field(default_factory=dict)  # (tamp action, args) -> ground PDDL action

    @property
    def domain_file(self) -> str:
        """The domain file's name: after the problem, whose numbers (and objects) it declares."""
        return f"{self.problem_name}-domain.pddl"

    @property
    def problem_file(self) -> str:
        return f"{self.problem_name}.pddl"

    names: "_PddlNames | None" = None  # tamp's names -> the PDDL ones
    model: tuple | None = None  # the domain and problem in the PDDL names, as exported

    def plan_step(self, domain: Domain, problem: Problem, name: str, args: tuple, state) -> str:
        """A tamp step ``name(args)`` in pre-state ``state`` = (facts, values) as a PDDL plan line.

        ``domain`` and ``problem`` are tamp's (the ones exported); the step is mapped onto the PDDL names.
        """
        if self.names is not None and self.model is not None:
            name, args, state = self.names.step(name, tuple(args), state)
            domain, problem = self.model
        it = Interpreter(domain, problem)
        ground = self.ground_steps.get((name, tuple(args)))
        if ground is not None:
            name, args = ground, ()
        act = self.actions[name]
        env = dict(zip(act.params, args))
        out = [self.number_names[a] if isinstance(a, int) else a for a in args]
        for var, e in act.extras:
            if var in act.fallbacks and not it.holds(act.fallbacks[var][0], state, env):
                e = act.fallbacks[var][1]
            out.append(self.number_names[it.num(e, state, env)])
        return f"({' '.join([name, *out])})"


def write_pddl(domain: Domain, problem: Problem, out_dir: Path) -> list[Path]:
    """Write ``<problem>-domain.pddl`` and ``<problem>.pddl`` into ``out_dir``; return both paths.

    The domain file is named after the problem: it is specific to it (its number objects, and for a
    ground action the problem's objects, are constants of the domain), so exporting another problem of
    the same domain into the same directory must not replace it.
    """
    ex = export(domain, problem)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    dpath, ppath = out_dir / ex.domain_file, out_dir / ex.problem_file
    dpath.write_text(ex.domain_text)
    ppath.write_text(ex.problem_text)
    return [dpath, ppath]


def export(domain: Domain, problem: Problem) -> Export:
    """The PDDL texts and the mapping of tamp steps onto them."""
    names = _PddlNames(domain, problem)
    d, p = names.domain(), names.problem()
    ex = _Writer(d, p, names.comment()).run()
    ex.names, ex.model = names, (d, p)
    return ex


class _PddlNames:
    """PDDL names are case-insensitive: every name lower-cased, and clashes renamed (``At`` -> ``at-1``).

    Types, objects, predicates with functions, actions and variables are separate name spaces; a name
    already lower-case keeps its name, the others are renamed in declaration order.
    """

    def __init__(self, domain: Domain, problem: Problem, renames: list[str] | None = None):
        self.d, self.p = domain, problem
        self.renames = renames or []
        self.renamed: list[tuple[str, str, str]] = []  # (kind, old, new)
        self.types = self._space("type", list(domain.types), {ROOT_TYPE, "number", INT_TYPE})
        self.objects = self._space("object", list(problem.objects) + list(domain.constants), set())
        self.symbols = self._space("predicate", list(domain.predicates) + list(domain.functions), set())
        self.actions = self._space("action", list(domain.actions), set())
        self.vars = self._space("variable", sorted(self._var_names()), set())
        self.dname = domain.name.lower()
        self.pname = problem.name.lower()
        for kind, old, new in (("domain", domain.name, self.dname), ("problem", problem.name, self.pname)):
            if old != new:
                self.renamed.append((kind, old, new))

    def _space(self, kind: str, names: list[str], reserved: set[str]) -> dict[str, str]:
        out: dict[str, str] = {}
        taken = set(reserved)
        for n in sorted(dict.fromkeys(names), key=lambda n: n != n.lower()):  # stable: lower-case first
            if n in reserved:
                out[n] = n
                continue
            new, k = n.lower(), 1
            while new in taken:
                new, k = f"{n.lower()}-{k}", k + 1
            taken.add(new)
            out[n] = new
            if new != n:
                self.renamed.append((kind, n, new))
        return out

    def _var_names(self) -> set[str]:
        out: set[str] = set()
        exprs = [self.p.goal, *(c.expr for c in self.d.constraints.values())]
        for a in self.d.actions.values():
            out.update(prm.name for prm in a.parameters)
            exprs += [a.precondition, a.cost, *a.effects, *(prm.type for prm in a.parameters
                                                            if isinstance(prm.type, E.TypeRange))]
        for e in exprs:
            out.update(x.name for x in _walk(e) if isinstance(x, (E.Var, E.VarDecl)))
        return out

    def comment(self) -> list[str]:
        if not self.renamed:
            return []
        return ["; Renamed (PDDL names are case-insensitive, and these would clash or differ in case): "
                + ", ".join(f"{kind} {old} -> {new}" for kind, old, new in self.renamed) + "."]

    def type(self, t):
        return t if not isinstance(t, str) else self.types.get(t, t)

    def obj(self, x):
        return self.objects.get(x, x) if isinstance(x, str) else x

    def ground(self, atom: tuple, space: dict[str, str]) -> tuple:
        return (space.get(atom[0], atom[0]), *map(self.obj, atom[1:]))

    def expr(self, e):
        """``e`` in the PDDL names (a generic walk: every field that is an expression is renamed too)."""
        if not isinstance(e, E.Expr):
            return e
        changes = child_changes(e, self.expr)
        if isinstance(e, E.Atom):
            changes["pred"] = self.symbols.get(e.pred, e.pred)
        elif isinstance(e, E.FTerm):
            changes["func"] = self.symbols.get(e.func, e.func)
        elif isinstance(e, E.Obj):
            changes["name"] = self.obj(e.name)
        elif isinstance(e, E.Var):
            changes["name"] = self.vars.get(e.name, e.name)
        elif isinstance(e, E.VarDecl):
            changes["name"] = self.vars.get(e.name, e.name)
            if isinstance(e.type, str):
                changes["type"] = self.type(e.type)
        return dataclasses.replace(e, **changes)

    def domain(self) -> Domain:
        d = self.d

        def sig(s):
            return dataclasses.replace(s, name=self.symbols[s.name], arg_types=tuple(map(self.type, s.arg_types)))

        def action(a: Action) -> Action:
            v = self.vars
            return dataclasses.replace(
                a, name=self.actions[a.name],
                parameters=tuple(dataclasses.replace(prm, name=v[prm.name], type=self.type(prm.type)
                                                     if isinstance(prm.type, str) else self.expr(prm.type))
                                 for prm in a.parameters),
                precondition=self.expr(a.precondition), effects=tuple(map(self.expr, a.effects)),
                cost=self.expr(a.cost), distinct=tuple(tuple(v[x] for x in g) for g in a.distinct),
                unordered=tuple(tuple(v[x] for x in g) for g in a.unordered))

        return dataclasses.replace(
            d, name=self.dname,
            types={self.type(t): (self.type(pt) if pt else pt) for t, pt in d.types.items()},
            constants={self.obj(o): self.type(t) for o, t in d.constants.items()},
            predicates={self.symbols[k]: sig(s) for k, s in d.predicates.items()},
            functions={self.symbols[k]: sig(s) for k, s in d.functions.items()},
            actions={self.actions[k]: action(a) for k, a in d.actions.items()},
            constraints={k: dataclasses.replace(c, expr=self.expr(c.expr)) for k, c in d.constraints.items()})

    def problem(self) -> Problem:
        p = self.p
        return dataclasses.replace(
            p, name=self.pname, domain_name=self.dname,
            objects={self.obj(o): self.type(t) for o, t in p.objects.items()},
            init_facts=frozenset(self.ground(f, self.symbols) for f in p.init_facts),
            init_values={self.ground(k, self.symbols): v for k, v in p.init_values.items()},
            goal=self.expr(p.goal))

    def step(self, name: str, args: tuple, state) -> tuple[str, tuple, tuple]:
        """A tamp step and its pre-state in the PDDL names."""
        facts, values = state
        return (self.actions.get(name, name), tuple(map(self.obj, args)),
                (frozenset(self.ground(f, self.symbols) for f in facts),
                 {self.ground(k, self.symbols): v for k, v in values.items()}))


# ------------------------------------------------------------------ the writer

def _effect_targets(domain: Domain) -> tuple[set[str], set[str]]:
    preds, funcs = set(), set()
    for a in domain.actions.values():
        for eff in a.effects:
            (preds if eff.kind in ("add", "del") else funcs).add(
                eff.target.pred if isinstance(eff.target, E.Atom) else eff.target.func)
    return preds, funcs


def _walk(e):
    yield e
    for name in ("operands", "args", "variables"):
        for c in getattr(e, name, ()) or ():
            if isinstance(c, E.Expr):
                yield from _walk(c)
    for name in ("operand", "left", "right", "body", "low", "high", "type", "formula"):
        c = getattr(e, name, None)
        if isinstance(c, E.Expr):
            yield from _walk(c)


def _mentions(e: E.Expr, preds: set[str], funcs: set[str]) -> bool:
    return any((isinstance(x, E.Atom) and x.pred in preds) or (isinstance(x, E.FTerm) and x.func in funcs)
               for x in _walk(e))


@dataclass(frozen=True)
class _Eff:
    """One effect of an action; a numeric update's ``forall`` is expanded (its variables are empty)."""

    kind: str
    target: E.Expr  # Atom or FTerm
    value: E.Expr | None
    condition: E.Expr | None  # None: unconditional
    variables: tuple[E.VarDecl, ...] = ()  # an add/delete's effect-level forall, written (forall ...)


def _expand(a: Action, it: Interpreter) -> list[_Eff]:
    """``a``'s effects, each numeric update under a ``forall`` once per binding over the problem's objects.

    An add or delete keeps its ``forall`` (written as PDDL's, regressed with an ``exists``); an update
    cannot, each bound update needs its own new-value parameter, and the problem is known, so one
    update per binding, condition and target substituted, is exact.
    """
    out: list[_Eff] = []
    for eff in a.effects:
        cond = eff.condition
        if isinstance(cond, E.BoolConst) and cond.value:
            cond = None
        if isinstance(cond, E.BoolConst):  # when false: never fires
            continue
        if not eff.variables or eff.kind in ("add", "del"):
            out.append(_Eff(eff.kind, eff.target, eff.value, cond, eff.variables))
            continue
        names = [d.name for d in eff.variables]
        try:
            doms = [it.domain_of(d.type, {}) for d in eff.variables]
        except (KeyError, TypeError) as e:
            raise ExportError(f"the 'forall' of an effect of action {a.name} ranges over a type that is not "
                              f"constant ({e})", hint="effect variables range over a type or a constant range",
                              location=a.loc) from None
        for combo in itertools.product(*doms):
            m = {n: (E.Int(v) if isinstance(v, int) else E.Obj(v)) for n, v in zip(names, combo)}
            out.append(_Eff(eff.kind, substitute(eff.target, m), substitute(eff.value, m),
                            None if cond is None else substitute(cond, m)))
    return out


class _Hoist:
    """Function values an action reads, bound once as extra parameters: ``(f ?x ?val-f)``."""

    def __init__(self, writer: "_Writer", params: set[str]):
        self.w, self.params = writer, params
        self.vars: dict[E.FTerm, str] = {}
        self.bindings: list = []
        self.extras: list[tuple[str, E.Expr]] = []

    def can(self, t: E.FTerm) -> bool:
        return all(not isinstance(x, E.Var) or x.name in self.params for x in _walk(t))

    def get(self, t: E.FTerm, scope) -> str:
        if t not in self.vars:
            v = self.w.fresh_var(f"val-{t.func}")
            self.vars[t] = v
            self.bindings.append(("atom", self.w.fname[t.func], [*self.w.args(t.args, scope), v]))
            self.extras.append((v, t))
        return self.vars[t]


class _Writer:
    def __init__(self, domain: Domain, problem: Problem, renames: list[str] | None = None):
        self.d, self.p = domain, problem
        self.renames = renames or []
        self.it = Interpreter(domain, problem)
        self.fluent_preds, self.fluent_funcs = _effect_targets(domain)
        self.taken: set[str] = set(domain.types) | set(problem.objects) | set(domain.predicates) | \
            set(domain.functions) | set(domain.actions) | {ROOT_TYPE, "number", "total-cost"}
        self.notes: list[str] = []
        self.decided: list[str] = []  # comparisons decided on export, for a comment
        self.relations: dict[str, tuple[str, int, list[tuple[int, ...]], str]] = {}
        self.trivial: dict[str, bool] = {}
        self.used_obj_leq = False
        self.conditional = False  # some effect is written (when C ...): :conditional-effects
        self.universal_effects = False  # some effect is written (forall ...) (ADL's :conditional-effects too)
        # an expanded effect-level forall, or a ground action, names the problem's objects: they become
        # constants of the domain
        self.objects_in_domain = any(eff.variables and eff.kind not in ("add", "del")
                                     for a in domain.actions.values() for eff in a.effects)
        self.var_counter = 0
        # a function named like a predicate, or like the cost function, is renamed
        self.fname = {f: (f if f not in domain.predicates and f != "total-cost" else self._fresh(f"{f}-value"))
                      for f in domain.functions}
        self.num_type = self._fresh("num")

    def _fresh(self, base: str) -> str:
        name, k = base, 1
        while name in self.taken:
            name, k = f"{base}-{k}", k + 1
        self.taken.add(name)
        return name

    def fresh_var(self, base: str) -> str:
        self.var_counter += 1
        return f"?{base}-{self.var_counter}"

    # ---------------------------------------------------------------- numbers
    def _number_sources(self) -> list[tuple[int, int, str, object]]:
        """What needs number objects, as (lo, hi, why, location): only values written as objects.

        Init values and integer arguments, parameters' and quantifiers' ranges, integer constants
        written as arguments. A problem number used only in a comparison needs none: the relation is
        tabulated over the number objects, and an equality with a value outside them is decided (false).
        """
        out: list[tuple[int, int, str, object]] = []
        p, init = self.p, self.p.init_loc
        for key, v in p.init_values.items():
            out.append((v, v, f"the initial value {_ground_text(key)} = {v}", init))
        for atom in list(p.init_facts) + list(p.init_values):
            for x in atom[1:]:
                if isinstance(x, int):
                    out.append((x, x, f"the argument {x} of {atom[0]} in the initial state", init))

        def formulas(e, what: str, loc) -> None:
            for x in _walk(e):
                if isinstance(x, E.VarDecl) and isinstance(x.type, E.TypeRange):
                    lo, hi = (static_int(b, p.numbers) for b in (x.type.low, x.type.high))
                    if lo is not None and hi is not None and lo <= hi:
                        out.append((lo, hi, f"?{x.name} in {what} ranges over {_range_text(x.type, lo, hi)}",
                                    loc))
                if isinstance(x, (E.Atom, E.FTerm)):
                    for arg in x.args:
                        v = None if isinstance(arg, (E.Var, E.Obj)) else static_int(arg, p.numbers)
                        if v is not None:
                            out.append((v, v, f"the argument {v} of {E.unparse(x)} in {what}", loc))

        for a in self.d.actions.values():
            for prm in a.parameters:
                if isinstance(prm.type, E.TypeRange):
                    lo, hi = (static_int(b, p.numbers) for b in (prm.type.low, prm.type.high))
                    if lo is not None and hi is not None and lo <= hi:
                        out.append((lo, hi, f"the parameter ?{prm.name} of action {a.name} ranges over "
                                    f"{_range_text(prm.type, lo, hi)}", a.loc))
            for e in (a.precondition, *a.effects):
                formulas(e, f"action {a.name}", a.loc)
        for c in self.d.constraints.values():
            formulas(c.formula, f"constraint {c.name}", c.loc)
        formulas(p.goal, "the goal", Location(p.file) if p.file else None)
        return out

    def _needs_numbers(self) -> bool:
        """Whether anything is an integer: else no number type, objects or comment at all."""
        sigs = list(self.d.predicates.values()) + list(self.d.functions.values())
        return bool(self.d.functions) or any(INT_TYPE in s.arg_types for s in sigs) or any(
            isinstance(x, E.TypeRange) for x in self._all_exprs() for x in _walk(x)) or any(
            isinstance(prm.type, E.TypeRange) for a in self.d.actions.values() for prm in a.parameters)

    def _all_exprs(self) -> list:
        out = [self.p.goal, *(c.formula for c in self.d.constraints.values())]
        for a in self.d.actions.values():
            out += [a.precondition, *a.effects]
        return out

    def _number_range(self, task) -> range:
        sources = self._number_sources()
        if not sources and not self._needs_numbers():
            return range(0)
        if sources:  # what the domain and problem give is already too wide: no need to explore the states
            self._refuse_wide(sources)
        if self.fluent_funcs and task.variables:
            sources += self._reachable_values(task, sources)
        if not sources:
            sources = [(0, 0, "", None)]
        self._refuse_wide(sources)
        return range(min(s[0] for s in sources), max(s[1] for s in sources) + 1)

    def _refuse_wide(self, sources, more: bool = False) -> None:
        """Refuse a range wider than MAX_NUMBERS, naming what forced its ends (and where)."""
        # the widest source that reaches each end names it (a variable's reachable range, not its initial value)
        low = min(sources, key=lambda s: (s[0], s[0] - s[1]))
        high = max(sources, key=lambda s: (s[1], s[1] - s[0]))
        lo, hi = low[0], high[1]
        if hi - lo + 1 <= MAX_NUMBERS:
            return
        why = low[2] if low is high or low[:3] == high[:3] else f"{low[2]}, and {high[2]}"
        span = f"{lo}..{hi} or more" if more else f"{lo}..{hi}"
        raise ExportError(f"the export needs number objects for {span} ({hi - lo + 1}{'+' if more else ''}, more "
                          f"than its limit of {MAX_NUMBERS}): {why}",
                          hint=("bound the variable (a precondition, or a constraint 'always x <= N')"
                                if "numeric variable" in high[2] + low[2] else "narrow that range")
                          + ": PDDL without numeric fluents has no integers, each is an object and the relations "
                            "between them are tabulated",
                          location=high[3] or low[3])

    def _reachable_values(self, task, known) -> list[tuple[int, int, str, object]]:
        """The values numeric state variables take in the reachable safe states (explored by tamp).

        The exploration stops as soon as the values need more than MAX_NUMBERS objects: then the export is refused.
        """
        from tamp.task.graph import start_graph

        sg = start_graph(task, MAX_STATES)
        names = [_ground_text(v) for v in task.variables]
        lo = hi = None

        def found():
            return [(int(lo[j]), int(hi[j]), f"the numeric variable {names[j]} takes {int(lo[j])}..{int(hi[j])} "
                     "in the reachable states", self.d.functions[v[0]].loc) for j, v in enumerate(task.variables)]

        try:
            while True:
                vals = sg.rows[:, task.words:].view(np.int64)
                if len(vals):
                    vlo, vhi = vals.min(axis=0), vals.max(axis=0)
                    lo = vlo if lo is None else np.minimum(lo, vlo)
                    hi = vhi if hi is None else np.maximum(hi, vhi)
                    self._refuse_wide(list(known) + found(), more=not sg.complete)
                if sg.complete:
                    break
                sg.expand_next(4096)
        except TampError as e:
            if isinstance(e, ExportError):
                raise
            raise ExportError(f"cannot bound the numeric state of {self.d.name} / {self.p.name}: {e.message}",
                              hint="the export explores the reachable states to find the range of each numeric "
                                   "variable; bound the variables with preconditions or 'always' constraints") from e
        if lo is None:
            return []
        self.notes.append(f"the numeric state variables take values {int(lo.min())}..{int(hi.max())} in the "
                          f"{sg.num_states} reachable safe states (explored by tamp to bound them)")
        return found()

    def num(self, v: int) -> str:
        if v not in self.number_names:
            raise ExportError(f"the integer {v} is written as an object but is outside {self._range_text()}",
                              hint="the number objects cover the values the task needs; this is a bug of the "
                                   "export's range: please report it with the puzzle")
        return self.number_names[v]

    # ---------------------------------------------------------------- terms
    def args(self, args, scope) -> list[str]:
        return [self.term(a, scope) for a in args]

    def term(self, e: E.Expr, scope) -> str:
        if isinstance(e, E.Var):
            return f"?{e.name}"
        if isinstance(e, E.Obj):
            return e.name
        v = static_int(e, self.p.numbers)
        if v is None:
            raise ExportError(f"an argument that is computed ({_user(e)}) cannot be exported",
                              hint="arguments of predicates and functions must be objects, parameters or constants: "
                                   "bind the value to a parameter (parameters {m: 0..N}, precondition "
                                   f"?m = {_user(e)}) and use ?m")
        return self.num(v)

    def _type_of(self, e: E.Expr, scope) -> str | None:
        if isinstance(e, E.Obj):
            return self.p.objects.get(e.name)
        t = scope.get(e.name) if isinstance(e, E.Var) else None
        return t if isinstance(t, str) and t != "num" else None

    def _is_object(self, e: E.Expr, scope) -> bool:
        if isinstance(e, E.Obj):
            return True
        return isinstance(e, E.Var) and scope.get(e.name) != "num"

    # ---------------------------------------------------------------- formulas
    def formula(self, f: E.Expr, scope: dict, hoist: _Hoist | None):
        if isinstance(f, E.BoolConst):
            return f.value
        if isinstance(f, E.Atom):
            return ("atom", f.pred, self.args(f.args, scope))
        if isinstance(f, E.Not):
            return _not(self.formula(f.operand, scope, hoist))
        if isinstance(f, E.And):
            return _and(self.formula(o, scope, hoist) for o in f.operands)
        if isinstance(f, E.Or):
            return _or(self.formula(o, scope, hoist) for o in f.operands)
        if isinstance(f, E.Implies):
            return _or([_not(self.formula(f.left, scope, hoist)), self.formula(f.right, scope, hoist)])
        if isinstance(f, E.Quantified) and f.kind == "exists":
            g = self._one_point(f, scope)
            if g is not f:
                return self.formula(g, scope, hoist)
        if isinstance(f, E.Quantified):
            inner = dict(scope)
            decls, bounds = [], []
            for d in f.variables:
                if isinstance(d.type, E.TypeRange):
                    inner[d.name] = "num"
                    decls.append((f"?{d.name}", self.num_type))
                    bounds += [E.Compare("<=", d.type.low, E.Var(d.name)), E.Compare("<=", E.Var(d.name), d.type.high)]
                else:
                    inner[d.name] = d.type
                    decls.append((f"?{d.name}", d.type))
            guard = _and(self.formula(b, inner, hoist) for b in bounds)
            body = self.formula(f.body, inner, hoist)
            if f.kind == "exists":
                return ("exists", decls, _and([guard, body]))
            return ("forall", decls, _or([_not(guard), body]))
        if isinstance(f, E.Compare):
            return self.compare(f, scope, hoist)
        raise ExportError(f"cannot export the formula {_user(f)}", hint="not a formula the PDDL export knows")

    def _one_point(self, q: E.Quantified, scope) -> E.Expr:
        """``exists ?m - T: ... and ?m = t and ...`` is its body with ``t`` for ``?m`` when ``t`` is surely a T.

        The regression through an effect-level forall makes such formulas (the forall's variable equals
        the argument of the atom it changes); without them Fast Downward's normalization (to DNF)
        of the regressed constraints grows exponentially.
        """
        body = list(q.body.operands) if isinstance(q.body, E.And) else [q.body]
        names = {d.name for d in q.variables}
        for d in q.variables:
            if not isinstance(d.type, str):
                continue
            for i, c in enumerate(body):
                if not (isinstance(c, E.Compare) and c.op == "="):
                    continue
                for v, t in ((c.left, c.right), (c.right, c.left)):
                    if not (isinstance(v, E.Var) and v.name == d.name) or \
                            any(isinstance(x, E.Var) and x.name in names for x in _walk(t)):
                        continue
                    tt = self.p.objects.get(t.name) if isinstance(t, E.Obj) else \
                        scope.get(t.name) if isinstance(t, E.Var) else None
                    if not isinstance(tt, str) or tt == "num" or not self.d.is_subtype(tt, d.type):
                        continue
                    rest = substitute(E.And(tuple(body[:i] + body[i + 1:])) if len(body) > 1 else TRUE,
                                      {d.name: t})
                    left = tuple(x for x in q.variables if x.name != d.name)
                    return E.Quantified("exists", left, rest) if left else rest
        return q

    def compare(self, c: E.Compare, scope, hoist: _Hoist | None):
        if self._is_object(c.left, scope) or self._is_object(c.right, scope):
            ta, tb = self._type_of(c.left, scope), self._type_of(c.right, scope)
            if ta and tb and not (self.d.is_subtype(ta, tb) or self.d.is_subtype(tb, ta)):
                eq = False  # types of a tree that share no object: never equal
            else:
                eq = _eq(self.term(c.left, scope), self.term(c.right, scope))
            return eq if c.op == "=" else _not(eq)
        value = self._value_atom(c, scope)
        if value is not None:
            return value
        # numeric: function values become variables bound by (f args ?v), the rest a static relation
        bound: dict[E.FTerm, str] = {}
        local = []  # (var, binding atom) quantified here
        inner_scope = dict(scope)

        def replace(e):
            if isinstance(e, E.FTerm):
                if e.func in self.d.functions and any(isinstance(x, E.FTerm) for x in _walk(e) if x is not e):
                    raise ExportError(f"a function applied to a function value cannot be exported ({_user(e)})",
                                      hint="bind the inner value to a parameter first")
                if e not in bound:
                    if hoist is not None and hoist.can(e):
                        bound[e] = hoist.get(e, scope)
                    else:
                        v = self.fresh_var(f"v-{e.func}")
                        bound[e] = v
                        local.append((v, ("atom", self.fname[e.func], [*self.args(e.args, scope), v])))
                name = bound[e][1:]
                inner_scope[name] = "num"
                return E.Var(name)
            if isinstance(e, E.Arith):
                return E.Arith(e.op, replace(e.left), replace(e.right))
            if isinstance(e, E.Negate):
                return E.Negate(replace(e.operand))
            if isinstance(e, E.Builtin):
                return E.Builtin(e.func, tuple(replace(a) for a in e.args))
            return e

        expr = E.Compare(c.op, replace(c.left), replace(c.right))
        rel = self.relation(expr, shown=_user(c))
        if rel is False:  # no number object satisfies it: no need to bind the values
            self.decided.append(f"{_user(c)} is decided false: no value in {self._range_text()} satisfies it")
            return False
        if local:
            return ("exists", [(v, self.num_type) for v, _ in local], _and([*(b for _, b in local), rel]))
        return rel

    def _value_atom(self, c: E.Compare, scope):
        """``f(t) = 3`` as the atom ``(f t n3)`` (STRIPS, no quantifier); false for a value no number object has.

        None when ``c`` is not a function term compared by = or != with a constant.
        """
        if c.op not in ("=", "!="):
            return None
        for term, other in ((c.left, c.right), (c.right, c.left)):
            if not (isinstance(term, E.FTerm) and term.func in self.d.functions):
                continue
            if not all(isinstance(x, (E.Var, E.Obj)) or static_int(x, self.p.numbers) is not None for x in term.args):
                continue
            v = static_int(other, self.p.numbers)
            if v is None:
                continue
            if v in self.number_names:
                atom = ("atom", self.fname[term.func], [*self.args(term.args, scope), self.number_names[v]])
            else:
                atom = False
                self.decided.append(f"{_user(c)} is decided {'false' if c.op == '=' else 'true'}: "
                                    f"{v} is outside {self._range_text()}, the values {term.func} can take")
            return atom if c.op == "=" else _not(atom)
        return None

    def _range_text(self) -> str:
        return f"the number range {self.numbers.start}..{self.numbers.stop - 1}" if self.numbers else "no number"

    def relation(self, c: E.Compare, shown: str = ""):
        """A comparison over number variables and constants as a tabulated static relation."""
        names: list[str] = []
        for x in _walk(c):
            if isinstance(x, E.Var) and x.name not in names:
                names.append(x.name)
        if not names:
            return bool(self.it.holds(c, (frozenset(), {}), {}))
        if c.op in ("=", "!=") and isinstance(c.left, E.Var) and isinstance(c.right, E.Var):
            eq = _eq(f"?{c.left.name}", f"?{c.right.name}")
            return eq if c.op == "=" else _not(eq)
        if c.op in ("=", "!=") and len(names) == 1:
            var, other = (c.left, c.right) if isinstance(c.left, E.Var) else (c.right, c.left)
            v = static_int(other, self.p.numbers) if isinstance(var, E.Var) else None
            if v is not None:  # ?x = 3: the number object itself
                eq = ("eq", f"?{var.name}", self.number_names[v]) if v in self.number_names else False
                return eq if c.op == "=" else _not(eq)
        canon = {n: f"x{i}" for i, n in enumerate(names)}
        shape = _infix(c, canon)
        if shape in self.trivial:
            return self.trivial[shape]
        if shape not in self.relations:
            k = len(names)
            if len(self.numbers) ** k > MAX_RELATION_ROWS:
                raise ExportError(f"the comparison {shown or _user(c)} relates {k} numbers over the "
                                  f"{len(self.numbers)} values {self.numbers.start}..{self.numbers.stop - 1}: "
                                  f"{len(self.numbers) ** k:,} tuples to tabulate, more than the limit of "
                                  f"{MAX_RELATION_ROWS:,}",
                                  hint="split it into comparisons of fewer values (each is tabulated over "
                                       "every combination of number objects), or narrow the number range")
            canon_expr = _rename_vars(c, canon)
            rows = [combo for combo in itertools.product(self.numbers, repeat=k)
                    if self.it.holds(canon_expr, (frozenset(), {}), dict(zip(canon.values(), combo)))]
            if len(rows) in (0, len(self.numbers) ** k):
                self.trivial[shape] = bool(rows)
                return bool(rows)  # holds for every number (a range bound that is always met), or none
            base = _RELATION_NAMES.get(shape, f"rel{sum(1 for r in self.relations.values() if r[0].startswith('rel')) + 1}")
            self.relations[shape] = (self._fresh(base), k, rows, shape)
        name = self.relations[shape][0]
        return ("atom", name, [f"?{n}" for n in names])

    # ---------------------------------------------------------------- actions
    def action(self, a: Action, costs: dict | None, quiet: bool = False) -> tuple[str, ExportedAction]:
        scope: dict = {}
        params: list[tuple[str, str]] = []
        pre_parts, comments = [], []
        for prm in a.parameters:
            if isinstance(prm.type, E.TypeRange):
                scope[prm.name] = "num"
                params.append((f"?{prm.name}", self.num_type))
            else:
                scope[prm.name] = prm.type
                params.append((f"?{prm.name}", prm.type))
        hoist = _Hoist(self, set(scope))
        for prm in a.parameters:
            if isinstance(prm.type, E.TypeRange):
                for b in (E.Compare("<=", prm.type.low, E.Var(prm.name)), E.Compare("<=", E.Var(prm.name), prm.type.high)):
                    pre_parts.append(self.formula(b, scope, hoist))
        for group in a.distinct:
            for x, y in itertools.combinations(group, 2):
                pre_parts.append(_not(("eq", f"?{x}", f"?{y}")))
        for group in a.unordered:
            for x, y in zip(group, group[1:]):
                if scope[x] == "num":
                    pre_parts.append(self.relation(E.Compare("<=", E.Var(x), E.Var(y))))
                else:
                    self.used_obj_leq = True
                    pre_parts.append(("atom", self.obj_leq, [f"?{x}", f"?{y}"]))
        if a.unordered:
            comments.append("'unordered' groups take their values in declaration order (obj-leq), as tamp grounds them")
        pre_parts.append(self.formula(a.precondition, scope, hoist))

        # effects, as literals with a condition. A conditional add/delete is written (when C lit) and
        # regressed with condition=C, read in the pre-state like the precondition; under an effect-level
        # forall it is written (forall (?x - t) (when C lit)) and regressed with an exists over ?x. A
        # conditional update (a forall over updates is expanded: _expand) binds its new value to the old
        # one where C fails (below), so it is written and regressed unconditionally.
        taken = set(scope)
        literals: list[EffectLiteral] = []
        updates: list[NumericUpdate] = []
        eff_text = []
        new_values = []
        fallbacks: dict[str, tuple[E.Expr, E.Expr]] = {}
        # (forall declarations, PDDL condition) as text -> (them, their literals), in order: one
        # (forall (...) (when C (and ...))) per block
        when: dict = {}
        renamed: dict = {}  # (forall variables, condition) or condition -> the same, renamed apart
        for eff in _expand(a, self.it):
            cond, target, variables = eff.condition, eff.target, eff.variables
            decls, inner, guard = [], scope, []
            if variables:  # forall: its variables renamed apart from everything the precondition names
                key = (variables, cond)  # the effects of one block share one renaming (and one forall)
                if key not in renamed:
                    q = rename_bound(E.Quantified("forall", variables, cond or TRUE), taken)
                    renamed[key] = (q.variables, None if cond is None else q.body)
                new_vars, cond = renamed[key]
                target = substitute(target, {o.name: E.Var(n.name) for o, n in zip(variables, new_vars)})
                variables = new_vars
                inner = dict(scope)
                for dv in variables:
                    if isinstance(dv.type, E.TypeRange):
                        inner[dv.name] = "num"
                        decls.append((f"?{dv.name}", self.num_type))
                        guard += [E.Compare("<=", dv.type.low, E.Var(dv.name)),
                                  E.Compare("<=", E.Var(dv.name), dv.type.high)]
                    else:
                        inner[dv.name] = dv.type
                        decls.append((f"?{dv.name}", dv.type))
            elif cond is not None:  # its quantified variables renamed apart (once per block, as above)
                if cond not in renamed:
                    renamed[cond] = rename_bound(cond, taken)
                cond = renamed[cond]
            cond_f = True if cond is None else self.formula(cond, inner, hoist)
            cond_f = _and([*(self.formula(g, inner, hoist) for g in guard), cond_f])
            if cond_f is False:
                continue  # a condition that never holds (a tabulated relation no number meets)
            if eff.kind in ("add", "del"):
                literals.append(EffectLiteral(eff.kind, target, TRUE if cond is None else cond, variables))
                atom = ("atom", target.pred, self.args(target.args, inner))
                lit = atom if eff.kind == "add" else ("not", atom)
                if cond_f is True and not decls:
                    eff_text.append(lit)
                else:
                    key = (repr(decls), _show(cond_f))
                    when.setdefault(key, (decls, cond_f, []))[2].append(lit)
                continue
            t = eff.target
            cur = hoist.get(t, scope)
            new = self.fresh_var(f"new-{t.func}")
            scope[new[1:]] = "num"
            params.append((new, self.num_type))
            value = {"increase": lambda v: E.Arith("+", t, v), "decrease": lambda v: E.Arith("-", t, v),
                     "assign": lambda v: v}[eff.kind](eff.value)
            new_values.append((new, value))
            bind = self.compare(E.Compare("=", E.Var(new[1:]), value), scope, hoist)
            if cond_f is not True:
                # 'when C: f := v' is 'f := (v if C else f)': the new value is bound only where C holds, so the
                # action stays applicable when v has no number object but C is false
                bind = _or([_and([cond_f, bind]), _and([_not(cond_f), ("eq", new, cur)])])
                fallbacks[new] = (cond, t)
                comments.append(f"the update of {E.unparse(t)} is conditional: {new} is its new value where the "
                                "condition holds and its old value elsewhere")
            pre_parts.append(bind)
            updates.append(NumericUpdate(t, E.Var(new[1:])))
            fargs = self.args(t.args, scope)
            eff_text += [("not", ("atom", self.fname[t.func], [*fargs, cur])), ("atom", self.fname[t.func], [*fargs, new])]
        for decls, cond_f, lits in when.values():
            body = _and(lits)
            if cond_f is not True:
                body = ("when", cond_f, body)
                self._pre_features.append(cond_f)
                self.conditional = True
            eff_text.append(("forall", decls, body) if decls else body)
            self.universal_effects |= bool(decls)
        for u, w in itertools.combinations(updates, 2):
            if u.target.func == w.target.func:
                pre_parts.append(_not(_and(self.formula(E.Compare("=", x, y), scope, hoist)
                                           for x, y in zip(u.target.args, w.target.args))))
                comments.append(f"two updates of {u.target.func}: the precondition keeps their targets apart "
                                "(checked: no grounding of tamp's makes them equal)")

        # safety: each constraint that the effects can change, regressed into the precondition
        touched_p = {lit.atom.pred for lit in literals}
        touched_f = {u.target.func for u in updates}
        for c in self.d.constraints.values():
            if not _mentions(c.formula, touched_p, touched_f):
                comments.append(f"constraint {c.name}: not affected by the effects (holds before, so after)")
                continue
            safe = E.Not(c.formula) if c.mode == "forbid" else c.formula
            safe = rename_bound(safe, taken | set(scope) | {n[1:] for n, _ in hoist.extras})
            reg = regress(safe, literals, updates)
            part = self.formula(reg, scope, hoist)
            pre_parts.append(part)
            comments.append(f"constraint {c.name} ({c.mode} ...): regressed through the effects, "
                            "so the state after the action is safe" if part is not True else
                            f"constraint {c.name}: holds after the action whatever the state before "
                            "(its regression simplifies to true): nothing added")
        pre = _and([*hoist.bindings, *pre_parts])
        cost_text = []
        if costs is not None:
            if isinstance(a.cost, E.Int):
                cost_text.append(f"(increase (total-cost) {a.cost.value})")
            else:
                fname, mentioned, _table = costs[a.name]
                cost_text.append(f"(increase (total-cost) ({' '.join([fname, *(f'?{m}' for m in mentioned)])}))")
        params += [(v, self.num_type) for v, _ in hoist.extras]
        # parameters: tamp's, then the new values, then the values read (Export.plan_step follows this order)
        extras = [(v, e) for v, e in new_values] + list(hoist.extras)
        lines = [] if quiet else [f"  ; {line}" for line in comments]
        eff_s = _show(_and([*eff_text, *(("raw", c) for c in cost_text)]), 4, wrap=True)
        text = "\n".join([*lines,
                          f"  (:action {a.name}",
                          f"    :parameters ({' '.join(f'{v} - {t}' for v, t in params)})",
                          f"    :precondition {_show(pre, 4, wrap=True)}",
                          f"    :effect {eff_s})"])
        self._pre_features.append(pre)
        return text, ExportedAction(a.name, [p.name for p in a.parameters], extras, fallbacks)

    # ---------------------------------------------------------------- costs
    def _costs(self, task) -> dict | None:
        if all(isinstance(a.cost, E.Int) and a.cost.value == 1 for a in self.d.actions.values()):
            return None
        out = {}
        for a in self.d.actions.values():
            if isinstance(a.cost, E.Int):
                if a.cost.value < 0:
                    raise ExportError(f"action {a.name} has a negative cost", location=a.loc)
                continue
            if _mentions(a.cost, self.fluent_preds, self.fluent_funcs):
                raise ExportError(f"the cost of action {a.name} depends on the state",
                                  hint="Fast Downward takes action costs that are constants or static functions "
                                       "of the parameters only", location=a.loc)
            mentioned = [p.name for p in a.parameters
                         if any(isinstance(x, E.Var) and x.name == p.name for x in _walk(a.cost))]
            table: dict[tuple, int] = {}
            ptype = {p.name: p.type for p in a.parameters}
            doms = [self.it.domain_of(ptype[m], {}) for m in mentioned]
            grounded = {tuple(dict(zip([p.name for p in a.parameters], ga.args))[m] for m in mentioned)
                        for ga in task.actions if ga.name == a.name}
            for combo in itertools.product(*doms):
                try:
                    v = self.it.num(a.cost, None, dict(zip(mentioned, combo)))
                except KeyError:  # a static value missing: tamp never grounds this binding
                    if combo in grounded:
                        raise
                    v = 0
                if v < 0 and combo in grounded:
                    raise ExportError(f"{a.name}{combo} costs {v}: a negative cost", location=a.loc)
                table[combo] = max(v, 0)
            out[a.name] = (self._fresh(f"{a.name}-cost"), mentioned, table)
        return out

    def _cost_refusals(self) -> list[ExportError]:
        """The costs the export refuses whatever the numbers: negative constants, costs that read the state.

        Checked with the updates, before the numeric range is explored, so that all are reported at once."""
        out = []
        for a in self.d.actions.values():
            if isinstance(a.cost, E.Int):
                if a.cost.value < 0:
                    out.append(ExportError(f"action {a.name} has a negative cost", location=a.loc))
            elif _mentions(a.cost, self.fluent_preds, self.fluent_funcs):
                out.append(ExportError(f"the cost of action {a.name} depends on the state",
                                       hint="Fast Downward takes action costs that are constants or static functions "
                                            "of the parameters only", location=a.loc))
        return out

    def _check_updates(self, task) -> list[ExportError]:
        """The updates the export cannot write: two on one variable, or one on a variable without a value.

        Two updates of one grounded action on one variable add up in tamp; the export keeps them apart.
        An update whose variable has no value is one tamp skips (its condition is false at grounding, or
        tamp would have refused the task); the export reads every updated variable's value in the
        precondition, which would make the action inapplicable.

        One refusal per action (its first), every action's: all reported at once.
        """
        refusals: list[ExportError] = []
        for a in self.d.actions.values():
            try:
                self._check_action_updates(a, task)
            except ExportError as e:
                refusals.append(e)
        return refusals

    def _check_action_updates(self, a: Action, task) -> None:
        """``_check_updates`` for one action: raise its first refusal."""
        effs = [e for e in _expand(a, self.it) if e.kind not in ("add", "del")]
        ups = [e.target for e in effs]
        if not ups:
            return
        names = [p.name for p in a.parameters]
        for ga in task.actions:
            if ga.name != a.name:
                continue
            env = dict(zip(names, ga.args))
            keys = [(t.func, *(self.it.term(x, None, env) for x in t.args)) for t in ups]
            if len(set(keys)) < len(keys):
                i, j = next((i, j) for i, j in itertools.combinations(range(len(keys)), 2) if keys[i] == keys[j])
                pair = sorted({x.name for t in (ups[i], ups[j]) for x in t.args if isinstance(x, E.Var)})
                one, two = _user(ups[i]), _user(ups[j])
                why = f" ({one} and {two} are one variable)" if one != two else ""
                if effs[i].condition is not None or effs[j].condition is not None:
                    # a conditional update is written unconditionally (its new value is the old one where
                    # the condition fails), so two writes of one variable would both happen
                    hint = ("the export writes a conditional update as 'new value = old value where the "
                            "condition fails', so both would be written, even where a condition can never "
                            "hold: give each case its own action, with the condition in its precondition, "
                            "and one update per variable")
                else:
                    fix = f"; if the parameters must differ, say so: distinct: [{', '.join(pair)}]" \
                        if len(pair) > 1 else "; write them as one update" if one == two else ""
                    hint = f"tamp adds the updates up; the PDDL export cannot{fix}"
                raise ExportError(f"{ga.label} may update {_ground_text(keys[i])} twice{why}", hint=hint,
                                  location=a.loc)
            for k in keys:
                if k not in self.p.init_values:
                    args = ", ".join(map(str, k[1:]))
                    raise ExportError(f"{ga.label} may update {k[0]}({args}), which has no value",
                                      hint="tamp skips the update where its condition is false when "
                                           "grounding; the PDDL export reads every updated value: give "
                                           "it an initial value", location=a.loc)

    # ---------------------------------------------------------------- the files
    def run(self) -> Export:
        from tamp.task.ground import ground

        task = ground(self.d, self.p)
        _raise_all(self._check_updates(task) + self._cost_refusals())  # before the range: it explores the states
        self.numbers = self._number_range(task)
        self.number_names = {v: self._fresh(f"n{v}" if v >= 0 else f"n-minus{-v}") for v in self.numbers}
        self.obj_leq = self._fresh("obj-leq")
        costs = self._costs(task)
        self._pre_features: list = []
        actions_text, mapping = [], {}
        ground_steps: dict[tuple, str] = {}
        refusals: list[ExportError] = []
        for a in self.d.actions.values():
            try:
                self._write_action(a, task, costs, actions_text, mapping, ground_steps)
            except ExportError as e:  # every action's refusal at once, as tamp reports a file's mistakes
                refusals.append(e)
        self.decided = []  # the goal's are commented (the actions' are parts of regressions, too many to list)
        try:
            goal = self._located("the goal", Location(self.p.file) if self.p.file else None,
                                 self.formula, self.p.goal, {}, None)
        except ExportError as e:
            refusals.append(e)
        _raise_all(refusals)
        unsafe = [c.name for c in self.d.constraints.values() if not self._init_safe(c)]
        unsafe_pred = None
        if unsafe:
            unsafe_pred = self._fresh("initial-state-is-safe")
            goal = _and([("atom", unsafe_pred, []), goal])
        feats: set[str] = set()
        for f in self._pre_features + [goal]:
            _features(f, feats)
        if self.conditional or self.universal_effects:
            feats.add(":conditional-effects")  # PDDL 1.2 puts effect-level forall under this one too
        reqs = [":strips", ":typing", *sorted(feats)]
        if costs is not None:
            reqs.append(":action-costs")
        fragment = "strips" if set(reqs) <= {":strips", ":typing"} else "adl"
        return Export(self.d.name, self.p.name, self._domain_text(reqs, actions_text, costs, unsafe_pred),
                      self._problem_text(goal, costs, unsafe, unsafe_pred), mapping, self.numbers,
                      self.number_names, fragment, costs is None, self.notes, ground_steps)

    def _write_action(self, a: Action, task, costs, actions_text: list, mapping: dict, ground_steps: dict) -> None:
        """The PDDL of action ``a`` appended to ``actions_text``: lifted, or one ground action per binding."""
        width = self._regression_width(a)
        if width <= GROUND_WIDTH:
            text, ea = self._located(f"action {a.name}", a.loc, self.action, a, costs)
            actions_text.append(text)
            mapping[a.name] = ea
            return
        # a binding with conditional effects is several variants in tamp's task, one action here
        bindings = list({tuple(ga.args): ga for ga in task.actions if ga.name == a.name}.values())
        self.objects_in_domain = True
        actions_text.append(f"  ; action {a.name}: written ground, one action per binding tamp grounds "
                            f"({len(bindings)}): its regressed constraints relate {width} variables, which Fast "
                            f"Downward's translator grounds too slowly in a lifted schema. Each binding's "
                            f"regression is simplified by the equalities it decides.")
        for ga in bindings:
            name = self._fresh("_".join([a.name, *(str(x) for x in ga.args)]))
            ground_steps[(a.name, tuple(ga.args))] = name
            text, ea = self._located(f"action {ga.label}", a.loc, self.action, self._bind(a, ga, name), costs, True)
            actions_text.append(text)
            mapping[name] = ea

    @staticmethod
    def _located(where: str, loc, fn, *args):
        """``fn(*args)``, an ExportError from it told where it is (the action's or the goal's place)."""
        try:
            return fn(*args)
        except ExportError as e:
            if e.location is None:
                e.location = loc
            if not e.message.startswith(where):
                e.message = f"{where}: {e.message}"
            raise

    def _regression_width(self, a: Action) -> int:
        """How many variables the widest regressed constraint of ``a`` relates (parameters and quantified)."""
        effects = _expand(a, self.it)
        literals = [EffectLiteral(e.kind, e.target, TRUE if e.condition is None else e.condition, e.variables)
                    for e in effects if e.kind in ("add", "del")]
        updates = [NumericUpdate(e.target, E.Var(f"new {k}")) for k, e in enumerate(effects)
                   if e.kind not in ("add", "del")]
        touched_p = {lit.atom.pred for lit in literals}
        touched_f = {u.target.func for u in updates}
        params = {p.name for p in a.parameters}
        width = 0
        for c in self.d.constraints.values():
            if not _mentions(c.formula, touched_p, touched_f):
                continue
            safe = E.Not(c.formula) if c.mode == "forbid" else c.formula
            reg = regress(rename_bound(safe, params | {d.name for lit in literals for d in lit.variables}),
                          literals, updates)
            names = {x.name for x in _walk(reg) if isinstance(x, (E.Var, E.VarDecl))}
            width = max(width, len(names))
        return width

    def _bind(self, a: Action, ga, name: str) -> Action:
        """The action with one binding's values for its parameters: no parameters left."""
        m = {p.name: (E.Int(v) if isinstance(v, int) else E.Obj(v)) for p, v in zip(a.parameters, ga.args)}
        effects = []
        for e in a.effects:  # the condition and forall stay; the effect's own variables shadow parameters
            inner = {k: v for k, v in m.items() if k not in {d.name for d in e.variables}}
            effects.append(E.Effect(e.kind, substitute(e.target, inner),
                                    None if e.value is None else substitute(e.value, inner),
                                    None if e.condition is None else substitute(e.condition, inner),
                                    tuple(E.VarDecl(d.name, substitute(d.type, m)) for d in e.variables)))
        cost = a.cost if isinstance(a.cost, E.Int) else E.Int(int(self.it.num(a.cost, None, {
            p.name: v for p, v in zip(a.parameters, ga.args)})))
        return Action(name, (), substitute(a.precondition, m), tuple(effects), cost, loc=a.loc)

    def _init_safe(self, c) -> bool:
        state = (self.p.init_facts, dict(self.p.init_values))
        violated = self.it.holds(c.formula, state, {})
        return not violated if c.mode == "forbid" else bool(violated)

    def _specific_comment(self) -> str:
        """Why the domain file is named after the problem: what of the problem it declares."""
        parts = (["its number objects"] if self.number_names else []) + \
            (["its objects (constants here: ground actions or expanded foralls name them)"] if self.objects_in_domain else [])
        if not parts:
            return f"; Exported with problem {self.p.name} (the domain file is named after it)."
        return (f"; Specific to problem {self.p.name}: {' and '.join(parts)} are declared here; "
                "export the domain again for another problem.")

    def _domain_text(self, reqs, actions_text, costs, unsafe_pred) -> str:
        d = self.d
        src = f" from {d.file}" if d.file else ""
        head = [f"; Generated by tamp{src} (domain {d.name}) for problem {self.p.name}.",
                self._specific_comment(),
                *(["; Compiled: integers are objects of type "
                   f"{self.num_type} ({self.number_names[self.numbers.start]}..{self.number_names[self.numbers.stop - 1]}"
                   f" for {self.numbers.start}..{self.numbers.stop - 1}); a numeric function f(x) is the predicate"
                   " (f ?x ?value); comparisons and updates are static relations over numbers, listed in the problem."]
                  if self.number_names else []),
                *(["; Each safety constraint the effects can change is regressed into the action's precondition."]
                  if d.constraints else []),
                "; Costs: " + ("every action costs 1 (the plan length is the cost; no :action-costs needed)."
                               if costs is None else "(increase (total-cost) ...), :action-costs.")]
        head += self.renames
        head += [f"; Note: {n}." for n in self.notes]
        children: dict[str, list[str]] = {}
        for t, parent in d.types.items():
            if t == ROOT_TYPE:
                continue
            children.setdefault(parent or ROOT_TYPE, []).append(t)
        if self.number_names:
            children.setdefault(ROOT_TYPE, []).append(self.num_type)
        types = " ".join(f"{' '.join(ts)} - {parent}" for parent, ts in children.items())
        consts_by_type: dict[str, list[str]] = {}
        # a ground action or an expanded forall names the problem's objects: then they are all constants
        for o, t in (self.p.objects if self.objects_in_domain else d.constants).items():
            consts_by_type.setdefault(t, []).append(o)
        consts = [f"{' '.join(os)} - {t}" for t, os in consts_by_type.items()]
        if self.number_names:
            consts.append(f"{' '.join(self.number_names.values())} - {self.num_type}")

        def typ(t):
            return self.num_type if t == INT_TYPE else t

        preds = []
        for s in d.predicates.values():
            preds.append(f"({' '.join([s.name, *(f'?a{i} - {typ(t)}' for i, t in enumerate(s.arg_types))])})")
        for s in d.functions.values():
            kind = "numeric state variable" if s.name in self.fluent_funcs else "static function"
            preds.append(f"({' '.join([self.fname[s.name], *(f'?a{i} - {typ(t)}' for i, t in enumerate(s.arg_types)), f'?value - {self.num_type}'])})"
                         f"  ; {kind} {s.name}: its value")
        for name, k, _rows, shape in self.relations.values():
            preds.append(f"({' '.join([name, *(f'?x{i} - {self.num_type}' for i in range(k))])})  ; static: {shape}")
        if self.used_obj_leq:
            preds.append(f"({self.obj_leq} ?x ?y - object)  ; static: ?x is declared no later than ?y")
        if unsafe_pred:
            preds.append(f"({unsafe_pred})  ; never true: the initial state violates a constraint")
        funcs = []
        if costs is not None:
            funcs.append("(total-cost) - number")
            for a_name, (fname, mentioned, _t) in costs.items():
                ptypes = {p.name: (self.num_type if isinstance(p.type, E.TypeRange) else p.type)
                          for p in d.actions[a_name].parameters}
                funcs.append(f"({' '.join([fname, *(f'?{m} - {ptypes[m]}' for m in mentioned)])}) - number"
                             f"  ; static: the cost of {a_name}")
        lines = [*head, f"(define (domain {d.name})",
                 f"  (:requirements {' '.join(reqs)})",
                 f"  (:types {types})",
                 *(["  (:constants", *(f"    {c}" for c in consts), "  )"] if consts else []),
                 "  (:predicates", *(f"    {p}" for p in preds), "  )"]
        if funcs:
            lines += ["  (:functions", *(f"    {f}" for f in funcs), "  )"]
        lines += actions_text
        lines.append(")")
        return "\n".join(lines) + "\n"

    def _problem_text(self, goal, costs, unsafe, unsafe_pred) -> str:
        p, d = self.p, self.d
        src = f" from {p.file}" if p.file else ""
        head = [f"; Generated by tamp{src} (problem {p.name} of domain {d.name})."]
        head += [f"; The goal's {n}." for n in dict.fromkeys(self.decided)]
        if unsafe:
            head.append(f"; The initial state violates {', '.join(unsafe)}: tamp has no safe state and no plan, "
                        f"so the goal asks for ({unsafe_pred}), which never holds.")
        by_type: dict[str, list[str]] = {}
        for o, t in p.objects.items():
            if o not in d.constants and not self.objects_in_domain:
                by_type.setdefault(t, []).append(o)
        objs = [f"    {' '.join(os)} - {t}" for t, os in by_type.items()]

        def val(a):
            return self.num(a) if isinstance(a, int) else a

        init = [f"({' '.join(map(str, [f[0], *map(val, f[1:])]))})" for f in sorted(p.init_facts, key=repr)]
        init += [f"({' '.join([self.fname[k[0]], *map(val, k[1:]), self.num(v)])})"
                 for k, v in sorted(p.init_values.items(), key=repr)]
        rel_lines = []
        for name, _k, rows, shape in self.relations.values():
            rel_lines.append(f"    ; {name}: {shape}")
            facts = [f"({' '.join([name, *(self.number_names[v] for v in r)])})" for r in rows]
            rel_lines += [f"    {' '.join(facts[i:i + 8])}" for i in range(0, len(facts), 8)]
        if self.used_obj_leq:
            names = list(p.objects)
            rel_lines.append(f"    ; {self.obj_leq}: declaration order")
            facts = [f"({self.obj_leq} {x} {y})" for i, x in enumerate(names) for y in names[i:]]
            rel_lines += [f"    {' '.join(facts[i:i + 6])}" for i in range(0, len(facts), 6)]
        cost_lines = []
        if costs is not None:
            cost_lines.append("    (= (total-cost) 0)")
            for fname, _m, table in costs.values():
                cost_lines += [f"    (= ({' '.join([fname, *map(val, k)])}) {v})" for k, v in sorted(table.items(), key=repr)]
        lines = [*head, f"(define (problem {p.name}) (:domain {d.name})",
                 "  (:objects", *objs, "  )",
                 "  (:init", *(f"    {f}" for f in init), *rel_lines, *cost_lines, "  )",
                 f"  (:goal {_show(goal, 2, wrap=True)})"]
        if costs is not None:
            lines.append("  (:metric minimize (total-cost))")
        lines.append(")")
        return "\n".join(lines) + "\n"


_PREC = {"+": 1, "-": 1, "*": 2}


def _user(e: E.Expr) -> str:
    """An expression as the user writes it (``x + y + z``, ``?n + 1``), for messages and comments."""
    if isinstance(e, E.Arith):
        p = _PREC[e.op]

        def side(x, right: bool) -> str:
            q = _PREC.get(x.op, 9) if isinstance(x, E.Arith) else 9
            return f"({_user(x)})" if q < p or (right and q == p and e.op == "-") else _user(x)
        return f"{side(e.left, False)} {e.op} {side(e.right, True)}"
    if isinstance(e, E.Compare):
        return f"{_user(e.left)} {e.op} {_user(e.right)}"
    if isinstance(e, E.FTerm):
        return f"{e.func}({', '.join(map(_user, e.args))})" if e.args else e.func
    if isinstance(e, E.Negate):
        return f"-{_user(e.operand)}" if isinstance(e.operand, (E.Var, E.Int, E.FTerm, E.Num)) else \
            f"-({_user(e.operand)})"
    if isinstance(e, E.Builtin):
        return f"{e.func}({', '.join(map(_user, e.args))})"
    return re.sub(r"([\w-]+)\(\)", r"\1", E.unparse(e))


def _ground_text(key: tuple) -> str:
    """A ground atom or function term as the user writes it: ``v(a)``, ``x``."""
    return f"{key[0]}({', '.join(map(str, key[1:]))})" if len(key) > 1 else str(key[0])


def _range_text(t: E.TypeRange, lo: int, hi: int) -> str:
    shown = E.unparse(t)
    return shown if shown == f"{lo}..{hi}" else f"{shown} = {lo}..{hi}"


def _rename_vars(e: E.Expr, m: dict[str, str]) -> E.Expr:
    return map_numeric(e, lambda x: E.Var(m.get(x.name, x.name)) if isinstance(x, E.Var) else None)


def _infix(e: E.Expr, m: dict[str, str]) -> str:
    if isinstance(e, E.Var):
        return m.get(e.name, f"?{e.name}")
    if isinstance(e, E.Int):
        return str(e.value)
    if isinstance(e, E.Num):
        return e.name
    if isinstance(e, E.Compare):
        return f"{_infix(e.left, m)} {e.op} {_infix(e.right, m)}"
    if isinstance(e, E.Arith):
        def side(x):
            s = _infix(x, m)
            return f"({s})" if isinstance(x, E.Arith) and (e.op == "*" or x is e.right) else s
        return f"{side(e.left)} {e.op} {side(e.right)}"
    if isinstance(e, E.Negate):
        return f"-({_infix(e.operand, m)})"
    if isinstance(e, E.Builtin):
        return f"{e.func}({', '.join(_infix(a, m) for a in e.args)})"
    return repr(e)
