"""Why a puzzle has no plan, and what would give it one.

tamp owns the whole reachable state graph and names its constraints, so it
can answer in the author's terms: which goal facts are out of reach and why,
which named safety constraints (taken away together, fewest first) would let
a plan through and where that plan would break them, which goal facts to drop
otherwise, and where the search got stuck (dead ends). For a solvable puzzle:
what pruned the graph and which actions never apply. With a scene, the
geometric failures of refinement grouped by cause.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field, replace
from itertools import combinations
from typing import Any

import numpy as np

from tamp.errors import LimitExceeded
from tamp.lang import expr as E
from tamp.lang.model import Domain, Problem
from tamp.refine.records import json_number
from tamp.task.ground import fmt_atom
from tamp.task.graph import DEFAULT_MAX_STATES, GraphLimit
from tamp.task.ground import DEFAULT_MAX_BINDINGS
from tamp.task.solve import TaskPlanner, TaskSolution
from tamp.task.validate import validate, witness
from tamp.words import plural

DEFAULT_MAX_LIFT = 2  # constraints (or goal facts) taken away together, at most
EXAMPLES = 3  # dead-end states shown


@dataclass
class GoalFact:
    """One goal fact, and whether any reachable state makes it true (else why not)."""

    text: str
    reachable: bool
    why: str = ""


@dataclass
class Relaxation:
    """Taking these away lets a plan through: its cost and length, and the first state it reaches that they forbid."""

    removed: tuple[str, ...]
    cost: int
    steps: int
    plan: list[str]
    violation: str = ""


@dataclass
class Explanation:
    """Why a problem has no plan: what the graph holds, and which constraints stand in the way."""

    domain: str
    problem: str
    solvable: bool
    states: int
    edges: int
    cost: int | None = None
    goal_facts: list[GoalFact] = field(default_factory=list)
    constraint_sets: list[Relaxation] = field(default_factory=list)
    goal_sets: list[Relaxation] = field(default_factory=list)
    bound: int = DEFAULT_MAX_LIFT
    bound_hit: bool = False  # some larger sets were not tried
    dead_ends: int = 0
    dead_end_examples: list[str] = field(default_factory=list)
    pruned: dict[str, int] = field(default_factory=dict)
    never_applicable: list[str] = field(default_factory=list)  # the precondition holds in no reachable safe state
    always_forbidden: dict[str, list[str]] = field(default_factory=dict)  # applies, but every result is forbidden
    constraints: int = 0  # how many the domain has
    not_tried: list[str] = field(default_factory=list)  # relaxations a limit stopped (--max-states, ...)
    not_tried_why: dict[str, "NotTried"] = field(default_factory=dict)  # which limit stopped each
    refined_cost: int | None = None  # with a scene: the cost of the plan that refined
    init_violations: list[str] = field(default_factory=list)
    geometry: list[str] = field(default_factory=list)  # refinement failures by cause, with the scene entry to change

    def to_json(self) -> dict[str, Any]:
        def rel(r: Relaxation) -> dict:
            return {"removed": list(r.removed), "cost": json_number(r.cost), "steps": r.steps, "plan": r.plan,
                    "violation": r.violation}

        return {"domain": self.domain, "problem": self.problem, "solvable": self.solvable,
                "refined_cost": None if self.refined_cost is None else json_number(self.refined_cost),
                "constraints": self.constraints, "always_forbidden": self.always_forbidden,
                "not_tried": self.not_tried,
                "not_tried_why": {k: {"why": v.phrase(1), "option": v.option} for k, v in self.not_tried_why.items()},
                "cost": None if self.cost is None else json_number(self.cost), "states": self.states, "edges": self.edges,
                "init_violations": self.init_violations,
                "goal_facts": [{"fact": g.text, "reachable": g.reachable, "why": g.why} for g in self.goal_facts],
                "constraint_sets": [rel(r) for r in self.constraint_sets],
                "goal_sets": [rel(r) for r in self.goal_sets], "bound": self.bound, "bound_hit": self.bound_hit,
                "dead_ends": self.dead_ends, "dead_end_examples": self.dead_end_examples,
                "pruned": self.pruned, "never_applicable": self.never_applicable, "geometry": self.geometry}


def _conjuncts(goal: E.Expr) -> list[E.Expr]:
    return list(goal.operands) if isinstance(goal, E.And) else [goal]


@dataclass(frozen=True)
class NotTried:
    """A relaxed problem a limit stopped, and which: ``kind`` "graph" (``option`` --max-states or
    --max-transitions), "grounding" (--max-bindings), "memory", or "other" (``message`` says what)."""

    kind: str
    option: str | None = None
    message: str = ""

    def phrase(self, n: int) -> str:
        """What stopped ``n`` relaxed problems: 'its graph exceeds --max-transitions', 'their graphs ...'."""
        one = n == 1
        if self.kind == "graph":
            return f"{'its graph exceeds' if one else 'their graphs exceed'} {self.option}"
        if self.kind == "grounding":
            return f"{'its grounding exceeds' if one else 'their groundings exceed'} {self.option}"
        if self.kind == "memory":
            return "memory ran out"
        return self.message


def _not_tried(e: LimitExceeded) -> NotTried:
    """Which limit ``e`` is: the graph's say so (GraphLimit.option); the grounding's name --max-bindings in
    their hint ('... or raise --max-bindings'); the rest (a value or a plan's cost beyond 64 bits) are told."""
    if isinstance(e, GraphLimit):
        return NotTried("graph", e.option) if e.option else NotTried("memory")
    m = re.search(r"raise (--max-bindings)\b", e.hint)
    return NotTried("grounding", m.group(1)) if m else NotTried("other", message=e.message)


Limits = dict[str, Any]  # the TaskPlanner's limits: max_states, max_transitions, max_bindings


def _solve(domain: Domain, problem: Problem, limits: Limits) -> TaskSolution | NotTried:
    """The relaxed problem's plan; what stopped it when a limit did (that set is not tried)."""
    try:
        return TaskPlanner(domain, problem, **limits).plan()
    except LimitExceeded as e:
        return _not_tried(e)


def _relaxation(removed: tuple[str, ...], sol: TaskSolution) -> Relaxation:
    return Relaxation(removed, sol.cost, len(sol.steps), [s.label for s in sol.steps])


# --- does an action apply, and where does it lead ------------------------------------------


@dataclass
class Applicability:
    """For one grounded action: in how many reachable safe states (of those tried) its precondition holds,
    and which constraints forbid where it leads."""

    label: str
    applies: int = 0
    forbidden_by: set[str] = field(default_factory=set)
    example: str = ""  # a state it applies in


MAX_STATES_TRIED = 64  # per grounded action


def _decode(tp: TaskPlanner, node: int) -> tuple[frozenset, dict]:
    """A graph state as the validator reads it: fluent and static facts, every value."""
    sg, task, problem = tp.graph, tp.task, tp.problem
    fluent = {f[0] for f in task.facts}
    facts = frozenset(sg.true_facts(node)) | {f for f in problem.init_facts if f[0] not in fluent}
    values = dict(problem.init_values)
    values.update({v: int(x) for v, x in zip(task.variables, sg.values(node))})
    return facts, values


def _applicability(tp: TaskPlanner, actions) -> list[Applicability]:
    """Run each grounded action from reachable states with the independent validator: does it apply, is it safe?"""
    sg, task = tp.graph, tp.task
    words = sg.rows[:, :task.words] if sg.num_states else np.zeros((0, task.words), np.uint64)
    out = []
    for ga in actions:
        ok = np.ones(len(words), dtype=bool)
        for j in ga.pos:
            ok &= (words[:, j // 64] >> np.uint64(j % 64)) & np.uint64(1) == 1
        for j in ga.neg:
            ok &= (words[:, j // 64] >> np.uint64(j % 64)) & np.uint64(1) == 0
        a = Applicability(ga.label)
        for node in np.flatnonzero(ok)[:MAX_STATES_TRIED]:
            facts, values = _decode(tp, int(node))
            start = replace(tp.problem, init_facts=facts, init_values=values)
            v = validate(tp.domain, start, [(ga.name, ga.args)])
            err = v.errors[0] if v.errors else ""
            if "does not hold" in err and "precondition" in err:
                continue
            a.applies += 1
            a.example = a.example or sg.describe(int(node))
            m = re.search(r"leads to a state that violates (.+)$", err)
            if m:
                a.forbidden_by.update(n.strip() for n in m.group(1).split(","))
        out.append(a)
    return out


# --- goal facts ---------------------------------------------------------------------


def _goal_facts(domain: Domain, problem: Problem, tp: TaskPlanner, limits: Limits) -> list[GoalFact]:
    """Each goal conjunct on its own: reachable or not, and for an atom that is not, why."""
    sg = tp.graph
    task = tp.task
    ever = np.bitwise_or.reduce(sg.rows[:, :task.words], axis=0) if sg.num_states else np.zeros(task.words, np.uint64)

    def true_somewhere(i: int) -> bool:
        return bool(int(ever[i // 64]) >> (i % 64) & 1)

    out = []
    for c in _conjuncts(problem.goal):
        text = E.unparse(c)
        sub = _solve(domain, replace(problem, goal=c), limits)
        if isinstance(sub, NotTried):
            raise_it = f" (raise {sub.option} to know)" if sub.option else ""
            out.append(GoalFact(text, False, f"not known: {sub.phrase(1)}{raise_it}"))
            continue
        if sub:
            out.append(GoalFact(text, True))
            continue
        out.append(GoalFact(text, False, _why_unreachable(c, tp, true_somewhere)))
    return out


def _why_unreachable(c: E.Expr, tp: TaskPlanner, true_somewhere) -> str:
    task = tp.task
    if not isinstance(c, E.Atom) or not all(isinstance(a, (E.Obj, E.Int)) for a in c.args):
        return "it never holds in a reachable safe state"
    key = (c.pred, *(a.name if isinstance(a, E.Obj) else a.value for a in c.args))
    i = task.fact_index.get(key)
    if i is None:
        return "no action adds it (it is not true initially and nothing changes it)"
    adders = [a for a in task.actions if i in a.add]
    if not adders:
        return "no action adds it"
    missing: dict[str, set[str]] = {}
    for a in adders:
        never = [fmt_atom(task.facts[j]) for j in a.pos if not true_somewhere(j)]
        if never:
            missing[a.label] = set(never)
    if len(missing) == len(adders):
        shown = "; ".join(f"{label} needs {', '.join(sorted(m))}" for label, m in list(missing.items())[:4])
        more = f"; and {len(missing) - 4} more" if len(missing) > 4 else ""
        return f"every action that adds it needs something never true in a reachable safe state: {shown}{more}"
    found = [a for a in _applicability(tp, adders[:12]) if a.applies]
    if not found:
        labels = ", ".join(a.label for a in adders[:4]) + (", ..." if len(adders) > 4 else "")
        return f"the actions that add it ({labels}) never apply in a reachable safe state"
    shown = "; ".join(f"{a.label} applies in {{{a.example}}} but leads to a state that violates "
                      f"{' and '.join(sorted(a.forbidden_by))}" for a in found[:3])
    return f"every action that adds it is blocked by a safety constraint: {shown}"


# --- what to take away -----------------------------------------------------------------


def _state_text(state: tuple[frozenset, dict], fluent: set[str]) -> str:
    facts = sorted(fmt_atom(f) for f in state[0] if f[0] in fluent)
    values = sorted(f"{fmt_atom(k)}={v}" for k, v in state[1].items())
    return ", ".join(facts + values)


def _violation(domain: Domain, problem: Problem, rel: Relaxation, sol: TaskSolution) -> str:
    """The first step of the relaxed plan that the full domain refuses, with who is involved."""
    v = validate(domain, problem, sol.plan)
    if v.ok or not v.errors:
        return ""
    msg = v.errors[0]
    m = re.match(r"step (\d+) (.+?): leads to a state that violates (.+)$", msg)
    if m is None:
        return msg
    names = [n.strip() for n in m.group(3).split(",")]
    state = v.states[-1]
    parts = []
    for n in names:
        w = witness(domain, problem, domain.constraints[n].formula, state)
        who = f" ({', '.join(f'?{k} = {val}' for k, val in w.items())})" if w else ""
        parts.append(f"{n}{who}")
    joined = " and ".join(parts)
    fluent = {f[0] for f in sol.graph.task.facts}
    return (f"at step {m.group(1)}, after {m.group(2)}, the state {{{_state_text(state, fluent)}}} violates "
            f"{joined}")


def _constraint_sets(domain: Domain, problem: Problem, bound: int, limits: Limits,
                     not_tried: dict[str, NotTried]) -> tuple[list[Relaxation], bool]:
    names = list(domain.constraints)
    found: list[Relaxation] = []
    for k in range(1, min(bound, len(names)) + 1):
        for combo in combinations(names, k):
            if any(set(r.removed) <= set(combo) for r in found):
                continue  # not minimal
            relaxed = replace(domain, constraints={n: c for n, c in domain.constraints.items() if n not in combo})
            sol = _solve(relaxed, problem, limits)
            if isinstance(sol, NotTried):
                not_tried["without " + " and ".join(combo)] = sol
            elif sol:
                rel = _relaxation(combo, sol)
                rel.violation = _violation(domain, problem, rel, sol)
                found.append(rel)
        if found:
            return found, False  # the smallest size that works: larger ones are not minimal
    return found, len(names) > bound


def _goal_sets(domain: Domain, problem: Problem, bound: int, limits: Limits, unreachable: set[str],
               not_tried: dict[str, NotTried]) -> tuple[list[Relaxation], bool]:
    """The smallest sets of goal facts to drop; each holds every fact that is unreachable on its own."""
    parts = _conjuncts(problem.goal)
    must = {i for i, p in enumerate(parts) if E.unparse(p) in unreachable}
    others = [i for i in range(len(parts)) if i not in must]
    found: list[Relaxation] = []
    for k in range(0, min(bound, len(others)) + 1):
        for extra in combinations(others, k):
            combo = tuple(sorted(must | set(extra)))
            if not combo or len(combo) == len(parts):
                continue  # dropping nothing is the problem itself; dropping everything says nothing
            rest = [p for i, p in enumerate(parts) if i not in combo]
            goal = rest[0] if len(rest) == 1 else E.And(tuple(rest)) if rest else E.BoolConst(True)
            sol = _solve(domain, replace(problem, goal=goal), limits)
            if isinstance(sol, NotTried):
                not_tried["without the goal " + " and ".join(E.unparse(parts[i]) for i in combo)] = sol
            elif sol:
                found.append(_relaxation(tuple(E.unparse(parts[i]) for i in combo), sol))
        if found:
            return found, False
    return found, len(others) > bound


# --- the graph itself ----------------------------------------------------------------


def _dead_ends(tp: TaskPlanner) -> tuple[int, list[str]]:
    sg = tp.graph
    _, count = sg.edge_ranges()
    goal = sg.goal_mask
    dead = np.flatnonzero((count[: sg.num_states] == 0) & ~goal[: sg.num_states])
    return len(dead), [sg.describe(int(n)) for n in dead[:EXAMPLES]]


def _never_applicable(domain: Domain, tp: TaskPlanner) -> tuple[list[str], dict[str, set[str]]]:
    """Lifted actions on no edge of the reachable graph: those whose precondition never holds, and those
    that apply but always lead to a forbidden state (with the constraints that forbid it)."""
    used = {tp.graph.action(int(k)).name for k in np.unique(tp.graph.edge_arrays()[2])}
    never, blocked = [], {}
    for name in domain.actions:
        if name in used:
            continue
        grounded = [a for a in tp.task.actions if a.name == name][:50]
        found = [a for a in _applicability(tp, grounded) if a.applies]
        if found:
            blocked[name] = set().union(*(a.forbidden_by for a in found))
        else:
            never.append(name)
    return never, blocked


def explain(domain: Domain, problem: Problem, scene=None, bound: int = DEFAULT_MAX_LIFT,
            max_states: int = DEFAULT_MAX_STATES, max_transitions: int | None = None,
            max_bindings: int = DEFAULT_MAX_BINDINGS) -> Explanation:
    """Why ``problem`` has no plan (see the module docstring); every graph, the relaxed problems' too, within
    the limits given (``max_transitions`` None: ``graph.transition_limit``'s, by default 10,000,000)."""
    limits = dict(max_states=max_states, max_transitions=max_transitions, max_bindings=max_bindings)
    tp = TaskPlanner(domain, problem, **limits)
    sol = tp.plan()
    tp.graph.expand_all()
    sg = tp.graph
    ex = Explanation(domain.name, problem.name, bool(sol), sg.num_states, sg.num_edges, sol.cost if sol else None, bound=bound,
                     pruned=dict(sorted(sg.pruned.items())), init_violations=list(sg.init_violations))
    ex.dead_ends, ex.dead_end_examples = _dead_ends(tp)
    never, blocked = _never_applicable(domain, tp)
    ex.never_applicable = never
    ex.always_forbidden = {k: sorted(v) for k, v in blocked.items()}
    ex.constraints = len(domain.constraints)
    if sol:
        if scene is not None:
            ex.geometry, ex.refined_cost = geometry_causes(domain, problem, scene, tp)
        return ex
    ex.goal_facts = _goal_facts(domain, problem, tp, limits)
    ex.constraint_sets, hit = _constraint_sets(domain, problem, bound, limits, ex.not_tried_why)
    if not ex.constraint_sets:
        unreachable = {g.text for g in ex.goal_facts if not g.reachable}
        ex.goal_sets, hit2 = _goal_sets(domain, problem, bound, limits, unreachable, ex.not_tried_why)
        hit = hit or hit2
    ex.bound_hit = hit
    ex.not_tried = list(ex.not_tried_why)
    return ex


# --- geometry ---------------------------------------------------------------------------


_HIT = re.compile(r"(link \d+|held '[^']+') hits (obstacle|object) '([^']+)'")


_BUDGET = re.compile(r"(iteration|time) budget exhausted")


def geometry_causes(domain: Domain, problem: Problem, scene, tp: TaskPlanner) -> tuple[list[str], float | None]:
    """Refine; the failures grouped by cause, each naming the scene entry to change; and the refined plan's cost."""
    from tamp.refine.loop import Refiner

    ref = Refiner(tp, scene).run()
    failures = [a.failure for a in ref.attempts if a.failure is not None]
    tried = f"{len(ref.attempts)} task plan{'' if len(ref.attempts) == 1 else 's'} tried"
    if ref:
        out = [f"a plan of cost {ref.solution.cost} refines into {len(ref.motions)} motions ({tried})"]
        out += [f"plan {a.index} (cost {a.cost}), step {a.failure.step} {a.failure.action} failed first: "
                f"{a.failure.reason}" for a in ref.attempts if a.failure is not None]
        return out, ref.solution.cost
    budget = [f for f in failures if not f.static and _BUDGET.search(f.reason) and not _HIT.search(f.reason)]
    if failures and len(budget) == len(failures):
        return [f"no task plan refined ({tried}): every failed step ran out of its motion budget — raise "
                "scene.planner.budget (iterations, seconds), or try another planner or seed"], None
    out = [f"no task plan could be refined into motions ({tried})" if ref.status.value == "infeasible"
           else f"refinement stopped: {ref.reason} ({tried})"]
    static = sorted({f.reason for f in failures if f.static})
    for reason in static:
        m = re.search(r"does not fit on any slot of '([^']+)'", reason)
        entry = f"scene.locations.{m.group(1)} (its slots) or the obstacles around it" if m else "the scene"
        out.append(f"{reason} — change {entry}")
    by_skill: dict[str, Counter] = {}
    steps_per_skill: Counter = Counter()
    for f in failures:
        if f.static:
            continue
        steps_per_skill[f.skill] += 1
        hits = {(kind, name) for _part, kind, name in _HIT.findall(f.reason)}
        by_skill.setdefault(f.skill, Counter()).update(hits)
    for skill, hits in by_skill.items():
        always = [f"{kind} '{name}'" for (kind, name), n in hits.items() if n == steps_per_skill[skill]]
        if always:
            entries = ", ".join(f"scene.obstacles.{n.split(chr(39))[1]}" if n.startswith("obstacle") else
                                f"where {n.split(' ', 1)[1]} rests (its slot)" for n in sorted(always))
            out.append(f"every failed step of '{skill}' hits {', '.join(sorted(always))} — change {entries}")
        else:
            reasons = sorted({f.reason for f in failures if f.skill == skill and not f.static})
            out.append(f"'{skill}' failed in {steps_per_skill[skill]} step(s): " + "; ".join(reasons[:3]))
    return out, None


# --- in words -----------------------------------------------------------------------------


def explanation_lines(ex: Explanation, dname: str, pname: str) -> list[str]:
    lines = [f"{dname} / {pname}: the reachable safe state graph has {plural(ex.states, 'state')} and "
             f"{plural(ex.edges, 'transition')}; {plural(ex.dead_ends, 'dead end')} (states with no way forward)"]
    for d in ex.dead_end_examples:
        lines.append(f"  dead end: {{{d}}}")
    if ex.pruned:
        lines.append("Safety constraints pruned (each transition counted once, for the first constraint in the "
                     "domain that forbids it): " + ", ".join(f"{k} {plural(v, 'transition')}" for k, v in ex.pruned.items()))
    never = []
    if ex.never_applicable:
        never.append("Never applicable (the precondition holds in no reachable safe state; a modelling mistake?): "
                     + ", ".join(ex.never_applicable))
    for name, by in ex.always_forbidden.items():
        never.append(f"'{name}' applies, but every state it leads to is forbidden (by {' or '.join(by)})")
    if ex.solvable:
        refined = ex.refined_cost is not None
        if ex.geometry and not refined:
            lines.insert(0, f"Solvable at the task level (a plan of cost {ex.cost}), but not in the scene.")
        elif refined and ex.refined_cost != ex.cost:
            lines.insert(0, f"Solvable: the cheapest task plan costs {ex.cost}; the cheapest that refines into "
                            f"motions costs {ex.refined_cost}.")
        else:
            lines.insert(0, f"Solvable: a plan of cost {ex.cost} exists.")
        return lines + never + [f"Geometry: {g}" for g in ex.geometry]
    lines.insert(0, "No plan exists.")
    if ex.init_violations:
        lines.append(f"The initial state itself violates {' and '.join(ex.init_violations)}: every constraint must "
                     "hold from the start.")
    for g in ex.goal_facts:
        lines.append(f"Goal {g.text}: " + ("reachable on its own" if g.reachable else f"unreachable — {g.why}"))
    if ex.constraint_sets:
        size = len(ex.constraint_sets[0].removed)
        lines.append(f"Taking away {'this constraint' if size == 1 else 'these constraints together'} would let a "
                     f"plan through (the smallest sets; larger ones that contain them are not listed):")
        for r in ex.constraint_sets:
            lines.append(f"  without {' and '.join(r.removed)}: a plan of cost {r.cost} in {plural(r.steps, 'step')}; "
                         f"{r.violation or 'it breaks none of them'}")
    else:
        # relaxations a limit stopped are not said not to help (they are listed under 'Not tried' below)
        untried = [t for t in ex.not_tried if not t.startswith("without the goal ")]
        untried_goals = len(untried) < len(ex.not_tried)
        if ex.constraints == 0:
            lines.append("The domain has no safety constraints: none is to blame.")
        elif not ex.init_violations and ex.constraints == 1 and untried:
            lines.append("Taking away the one constraint could not be tried (see 'Not tried' below).")
        elif not ex.init_violations:
            lines.append(("Taking away the one constraint does not help." if ex.constraints == 1 else
                          f"Taking away up to {min(ex.bound, ex.constraints)} of the {ex.constraints} constraints "
                          "does not help") + (", where it could be tried (see 'Not tried' below)." if untried else
                                              "." if ex.constraints > 1 else ""))
        if ex.goal_sets:
            lines.append("Dropping these goal facts would give a plan (the smallest sets):")
            for r in ex.goal_sets:
                lines.append(f"  without the goal {' and '.join(r.removed)}: a plan of cost {r.cost} in "
                             f"{plural(r.steps, 'step')}")
        elif len(ex.goal_facts) > 1 and all(not g.reachable for g in ex.goal_facts):
            lines.append("No goal fact is reachable on its own: only dropping every goal gives a plan.")
        else:
            lines.append("Dropping goal facts does not help either (within the bound"
                         + (", where it could be tried)." if untried_goals else ")."))
    if ex.bound_hit:
        lines.append(f"(Only sets of up to {ex.bound} were tried: --max-lift N tries larger ones.)")
    groups: dict[NotTried, list[str]] = {}
    for label in ex.not_tried:  # by what stopped them, in the order they were tried
        groups.setdefault(ex.not_tried_why.get(label, NotTried("graph", "--max-states")), []).append(label)
    for why, labels in groups.items():
        raise_it = f" (raise {why.option} to try {'it' if len(labels) == 1 else 'them'})" if why.option else ""
        lines.append(f"Not tried, {why.phrase(len(labels))}{raise_it}: " + "; ".join(labels[:6])
                     + (f"; and {len(labels) - 6} more" if len(labels) > 6 else ""))
    return lines + never
