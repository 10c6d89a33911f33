"""An independent plan validator.

It re-executes a plan on the *lifted* model with its own small tree-walking
interpreter: states are sets of ground atoms and a dict of values, formulas
are evaluated with variable bindings and quantifiers enumerated over the
problem's objects. It shares nothing with grounding, the packed states or
the compiled closures of the graph builder, so a bug there cannot hide
itself here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

from tamp.lang import expr as E
from tamp.lang.model import Domain, Problem

PlanStep = tuple[str, tuple]  # (action name, args)


@dataclass
class Validation:
    """The result of replaying a plan from the initial state: ok, or the errors found."""

    ok: bool
    errors: list[str] = field(default_factory=list)
    cost: int = 0  # exact: Python integers, never floats
    states: list[tuple[frozenset, dict]] = field(default_factory=list)

    def __bool__(self) -> bool:
        return self.ok


class Interpreter:
    """The lifted expressions evaluated directly, never through grounding: what keeps the validator independent.

    The PDDL exporter uses it too, to tabulate static relations and ranges the same way the validator reads them.
    """

    def __init__(self, domain: Domain, problem: Problem):
        self.d, self.p = domain, problem

    def domain_of(self, t, env) -> list:
        if isinstance(t, E.TypeRange):
            return list(range(self.num(t.low, None, env), self.num(t.high, None, env) + 1))
        return [o for o, ot in self.p.objects.items() if self.d.is_subtype(ot, t)]

    def term(self, e: E.Expr, state, env):
        if isinstance(e, E.Obj):
            return e.name
        if isinstance(e, E.Var):
            return env[e.name]
        return self.num(e, state, env)

    def num(self, e: E.Expr, state, env) -> int:
        if isinstance(e, E.Int):
            return e.value
        if isinstance(e, E.Num):
            return self.p.numbers[e.name]
        if isinstance(e, E.Var):
            return env[e.name]
        if isinstance(e, E.FTerm):
            key = (e.func, *(self.term(a, state, env) for a in e.args))
            values = state[1] if state is not None else {}
            if key in values:
                return values[key]
            if key in self.p.init_values:  # a static function
                return self.p.init_values[key]
            raise KeyError(f"{key} is undefined")
        if isinstance(e, E.Arith):
            a, b = self.num(e.left, state, env), self.num(e.right, state, env)
            return {"+": a + b, "-": a - b, "*": a * b}[e.op]
        if isinstance(e, E.Negate):
            return -self.num(e.operand, state, env)
        if isinstance(e, E.Builtin):
            vals = [self.num(a, state, env) for a in e.args]
            return {"max": max, "min": min}.get(e.func, lambda v: abs(v[0]))(vals)
        raise TypeError(f"not a number: {e!r}")

    def holds(self, e: E.Expr, state, env) -> bool:
        facts = state[0]
        if isinstance(e, E.BoolConst):
            return e.value
        if isinstance(e, E.Atom):
            return (e.pred, *(self.term(a, state, env) for a in e.args)) in facts
        if isinstance(e, E.Not):
            return not self.holds(e.operand, state, env)
        if isinstance(e, E.And):
            return all(self.holds(o, state, env) for o in e.operands)
        if isinstance(e, E.Or):
            return any(self.holds(o, state, env) for o in e.operands)
        if isinstance(e, E.Implies):
            return not self.holds(e.left, state, env) or self.holds(e.right, state, env)
        if isinstance(e, E.Compare):
            a, b = self.term(e.left, state, env), self.term(e.right, state, env)
            return {"=": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[e.op]
        if isinstance(e, E.Quantified):
            names = [v.name for v in e.variables]
            doms = [self.domain_of(v.type, env) for v in e.variables]
            test = all if e.kind == "forall" else any
            return test(self.holds(e.body, state, {**env, **dict(zip(names, c))}) for c in product(*doms))
        raise TypeError(f"not a formula: {e!r}")


def validate(domain: Domain, problem: Problem, plan: list[PlanStep], claimed_cost: int | None = None,
             claimed_steps: list | None = None) -> Validation:
    """Check a plan step by step; the first failing step ends the check.

    The cost is recomputed here in Python's unbounded integers; ``claimed_cost`` (the total) and
    ``claimed_steps`` (each step's cost) are compared with it exactly: a claim that differs by 1 in
    2**60 is a mismatch (an int compared with a float is compared exactly too).
    """
    it = Interpreter(domain, problem)
    fluent_funcs = {eff.target.func for a in domain.actions.values() for eff in a.effects
                    if eff.kind not in ("add", "del")}
    state = (frozenset(problem.init_facts), {k: v for k, v in problem.init_values.items() if k[0] in fluent_funcs})
    result = Validation(True, [], 0, [state])

    def fail(msg: str) -> Validation:
        result.ok = False
        result.errors.append(msg)
        return result

    def unsafe(st) -> list[str]:
        out = []
        for c in domain.constraints.values():
            h = it.holds(c.formula, st, {})
            if h if c.mode == "forbid" else not h:
                out.append(c.name)
        return out

    if bad := unsafe(state):
        return fail(f"the initial state violates {', '.join(bad)}")
    for n, (name, args) in enumerate(plan, 1):
        where = f"step {n} {name}({', '.join(map(str, args))})"
        action = domain.actions.get(name)
        if action is None:
            return fail(f"{where}: no such action")
        if len(args) != len(action.parameters):
            return fail(f"{where}: takes {len(action.parameters)} arguments")
        env = {}
        for p, a in zip(action.parameters, args):
            if a not in it.domain_of(p.type, env):
                return fail(f"{where}: {a!r} is not a valid value for ?{p.name}")
            env[p.name] = a
        try:
            if not it.holds(action.precondition, state, env):
                return fail(f"{where}: precondition {E.unparse(action.precondition)} does not hold")
            cost = it.num(action.cost, state, env)
            if cost < 0:
                return fail(f"{where}: costs {cost}, a negative cost")
            facts, values = set(state[0]), dict(state[1])
            adds, dels = set(), set()
            for eff, eenv in _instances(it, action.effects, state, env):
                key = (eff.target.pred if eff.kind in ("add", "del") else eff.target.func,
                       *(it.term(a, state, eenv) for a in eff.target.args))
                if eff.kind == "add":
                    adds.add(key)
                elif eff.kind == "del":
                    dels.add(key)
                elif eff.kind == "assign":
                    values[key] = it.num(eff.value, state, eenv)
                else:
                    delta = it.num(eff.value, state, eenv)
                    values[key] = values[key] + (delta if eff.kind == "increase" else -delta)
        except KeyError as e:
            return fail(f"{where}: {e.args[0]}")
        state = (frozenset((facts - dels) | adds), values)
        result.states.append(state)
        result.cost += cost
        if claimed_steps is not None and n <= len(claimed_steps) and claimed_steps[n - 1] != cost:
            return fail(f"{where}: costs {cost}, not the claimed {claimed_steps[n - 1]}")
        if bad := unsafe(state):
            return fail(f"{where}: leads to a state that violates {', '.join(bad)}")
    if not it.holds(problem.goal, state, {}):
        return fail("the goal does not hold at the end of the plan")
    if claimed_cost is not None and claimed_cost != result.cost:
        return fail(f"the plan costs {result.cost}, not the claimed {claimed_cost}")
    return result


def _instances(it: "Interpreter", effects, state, env: dict):
    """Each effect once per binding of its 'forall' variables whose condition holds in the state before."""
    for eff in effects:
        envs = [env]
        if eff.variables:
            names = [v.name for v in eff.variables]
            doms = [it.domain_of(v.type, env) for v in eff.variables]
            envs = [{**env, **dict(zip(names, c))} for c in product(*doms)]
        for e2 in envs:
            if eff.condition is None or it.holds(eff.condition, state, e2):
                yield eff, e2


def witness(domain: Domain, problem: Problem, formula: E.Expr, state: tuple[frozenset, dict]) -> dict | None:
    """For ``exists ?a ?b ...: body`` true in a state, the first binding that makes it true (for messages)."""
    it = Interpreter(domain, problem)
    env: dict = {}
    while isinstance(formula, E.Quantified) and formula.kind == "exists":
        names = [v.name for v in formula.variables]
        doms = [it.domain_of(v.type, env) for v in formula.variables]
        for combo in product(*doms):
            trial = {**env, **dict(zip(names, combo))}
            if it.holds(formula.body, state, trial):
                env = trial
                break
        else:
            return None
        formula = formula.body
    return env or None
