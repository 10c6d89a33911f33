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

from tamp.lang import expr as E
from tamp.lang.model import Domain, Problem
from tamp.refine.records import json_number
from tamp.task.ground import fmt_atom
from tamp.task.graph import DEFAULT_MAX_STATES
from tamp.task.solve import TaskPlanner, TaskSolution
from tamp.task.validate import validate, witness

DEFAULT_MAX_LIFT = 2  # constraints (or goal facts) taken away together, at most
EXAMPLES = 3  # dead-end states shown


@dataclass
class GoalFact:
    text: str
    reachable: bool
    why: str = ""


@dataclass
class Relaxation:
    """Taking these away lets a plan through: its cost and length, and the first state it reaches that they forbid."""

    removed: tuple[str, ...]
    cost: float
    steps: int
    plan: list[str]
    violation: str = ""


@dataclass
class Explanation:
    solvable: bool
    states: int
    edges: int
    cost: float | None = None
    goal_facts: list[GoalFact] = field(default_factory=list)
    constraint_sets: list[Relaxation] = field(default_factory=list)
    goal_sets: list[Relaxation] = field(default_factory=list)
    bound: int = DEFAULT_MAX_LIFT
    bound_hit: bool = False  # some larger sets were not tried
    dead_ends: int = 0
    dead_end_examples: list[str] = field(default_factory=list)
    pruned: dict[str, int] = field(default_factory=dict)
    never_applicable: list[str] = field(default_factory=list)
    init_violations: list[str] = field(default_factory=list)
    geometry: list[str] = field(default_factory=list)  # refinement failures by cause, with the scene entry to change

    def to_json(self) -> dict[str, Any]:
        def rel(r: Relaxation) -> dict:
            return {"removed": list(r.removed), "cost": json_number(r.cost), "steps": r.steps, "plan": r.plan,
                    "violation": r.violation}

        return {"solvable": self.solvable, "cost": None if self.cost is None else json_number(self.cost), "states": self.states, "edges": self.edges,
                "init_violations": self.init_violations,
                "goal_facts": [{"fact": g.text, "reachable": g.reachable, "why": g.why} for g in self.goal_facts],
                "constraint_sets": [rel(r) for r in self.constraint_sets],
                "goal_sets": [rel(r) for r in self.goal_sets], "bound": self.bound, "bound_hit": self.bound_hit,
                "dead_ends": self.dead_ends, "dead_end_examples": self.dead_end_examples,
                "pruned": self.pruned, "never_applicable": self.never_applicable, "geometry": self.geometry}


def _conjuncts(goal: E.Expr) -> list[E.Expr]:
    return list(goal.operands) if isinstance(goal, E.And) else [goal]


def _solve(domain: Domain, problem: Problem, max_states: int) -> TaskSolution:
    return TaskPlanner(domain, problem, max_states=max_states).plan()


def _relaxation(removed: tuple[str, ...], sol: TaskSolution) -> Relaxation:
    return Relaxation(removed, sol.cost, len(sol.steps), [s.label for s in sol.steps])


# --- goal facts ---------------------------------------------------------------------


def _goal_facts(domain: Domain, problem: Problem, tp: TaskPlanner, max_states: int) -> list[GoalFact]:
    """Each goal conjunct on its own: reachable or not, and for an atom that is not, why."""
    sg = tp.graph
    task = tp.task
    ever = np.bitwise_or.reduce(sg.rows[:, :task.words], axis=0) if sg.num_states else np.zeros(task.words, np.uint64)

    def true_somewhere(i: int) -> bool:
        return bool(int(ever[i // 64]) >> (i % 64) & 1)

    out = []
    for c in _conjuncts(problem.goal):
        text = E.unparse(c)
        sub = _solve(domain, replace(problem, goal=c), max_states)
        if sub:
            out.append(GoalFact(text, True))
            continue
        out.append(GoalFact(text, False, _why_unreachable(c, task, true_somewhere)))
    return out


def _why_unreachable(c: E.Expr, task, true_somewhere) -> str:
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
    labels = ", ".join(a.label for a in adders[:4]) + (", ..." if len(adders) > 4 else "")
    return (f"the actions that add it ({labels}) never apply in a reachable safe state, or only lead to states "
            "that a safety constraint forbids")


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
    fluent = {f[0] for f in sol.graph.task.facts}
    return (f"at step {m.group(1)}, after {m.group(2)}, the state {{{_state_text(state, fluent)}}} violates "
            f"{'; '.join(parts)}")


def _constraint_sets(domain: Domain, problem: Problem, bound: int, max_states: int) -> tuple[list[Relaxation], bool]:
    names = sorted(domain.constraints)
    found: list[Relaxation] = []
    for k in range(1, min(bound, len(names)) + 1):
        for combo in combinations(names, k):
            if any(set(r.removed) <= set(combo) for r in found):
                continue  # not minimal
            relaxed = replace(domain, constraints={n: c for n, c in domain.constraints.items() if n not in combo})
            sol = _solve(relaxed, problem, max_states)
            if sol:
                rel = _relaxation(combo, sol)
                rel.violation = _violation(domain, problem, rel, sol)
                found.append(rel)
        if found:
            return found, False  # the smallest size that works: larger ones are not minimal
    return found, len(names) > bound


def _goal_sets(domain: Domain, problem: Problem, bound: int, max_states: int) -> tuple[list[Relaxation], bool]:
    parts = _conjuncts(problem.goal)
    found: list[Relaxation] = []
    for k in range(1, min(bound, len(parts)) + 1):
        for combo in combinations(range(len(parts)), k):
            rest = [p for i, p in enumerate(parts) if i not in combo]
            goal = rest[0] if len(rest) == 1 else E.And(tuple(rest)) if rest else E.BoolConst(True)
            sol = _solve(domain, replace(problem, goal=goal), max_states)
            if sol:
                found.append(_relaxation(tuple(E.unparse(parts[i]) for i in combo), sol))
        if found:
            return found, False
    return found, len(parts) > bound


# --- the graph itself ----------------------------------------------------------------


def _dead_ends(tp: TaskPlanner) -> tuple[int, list[str]]:
    sg = tp.graph
    _, count = sg.edge_ranges()
    goal = sg.goal_mask
    dead = np.flatnonzero((count[: sg.num_states] == 0) & ~goal[: sg.num_states])
    return len(dead), [sg.describe(int(n)) for n in dead[:EXAMPLES]]


def _never_applicable(domain: Domain, tp: TaskPlanner) -> list[str]:
    """Lifted actions none of whose groundings labels an edge of the reachable graph."""
    used = {tp.graph.action(int(k)).name for k in np.unique(tp.graph.edge_arrays()[2])}
    return [name for name in domain.actions if name not in used]


def explain(domain: Domain, problem: Problem, scene=None, bound: int = DEFAULT_MAX_LIFT,
            max_states: int = DEFAULT_MAX_STATES) -> Explanation:
    tp = TaskPlanner(domain, problem, max_states=max_states)
    sol = tp.plan()
    tp.graph.expand_all()
    sg = tp.graph
    ex = Explanation(bool(sol), sg.num_states, sg.num_edges, sol.cost if sol else None, bound=bound,
                     pruned=dict(sorted(sg.pruned.items())), init_violations=list(sg.init_violations))
    ex.dead_ends, ex.dead_end_examples = _dead_ends(tp)
    ex.never_applicable = _never_applicable(domain, tp)
    if sol:
        if scene is not None:
            ex.geometry = geometry_causes(domain, problem, scene, tp)
        return ex
    ex.goal_facts = _goal_facts(domain, problem, tp, max_states)
    ex.constraint_sets, hit = _constraint_sets(domain, problem, bound, max_states)
    if not ex.constraint_sets:
        ex.goal_sets, hit2 = _goal_sets(domain, problem, bound, max_states)
        hit = hit or hit2
    ex.bound_hit = hit
    return ex


# --- geometry ---------------------------------------------------------------------------


_HIT = re.compile(r"(link \d+|held '[^']+') hits (obstacle|object) '([^']+)'")


def geometry_causes(domain: Domain, problem: Problem, scene, tp: TaskPlanner) -> list[str]:
    """Refine; when no task plan refines, the failures grouped by cause, each naming the scene entry to change."""
    from tamp.refine.loop import Refiner

    ref = Refiner(tp, scene).run()
    failures = [a.failure for a in ref.attempts if a.failure is not None]
    tried = f"{len(ref.attempts)} task plan{'' if len(ref.attempts) == 1 else 's'} tried"
    if ref:
        out = [f"the plan refines into {len(ref.motions)} motions ({tried})"]
        out += [f"plan {a.index}, step {a.failure.step} {a.failure.action} failed first: {a.failure.reason}"
                for a in ref.attempts if a.failure is not None]
        return out
    out = [f"geometrically infeasible: {ref.reason}" if ref.status.value == "infeasible"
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
            out.append(f"'{skill}' failed in {steps_per_skill[skill]} step(s) for different reasons (see "
                       "'tamp run' for each motion); raising the motion budget may help")
    return out


# --- in words -----------------------------------------------------------------------------


def explanation_lines(ex: Explanation, dname: str, pname: str) -> list[str]:
    lines = [f"{dname} / {pname}: the reachable safe state graph has {ex.states:,} state"
             f"{'' if ex.states == 1 else 's'} and {ex.edges:,} transition{'' if ex.edges == 1 else 's'}; "
             f"{ex.dead_ends:,} dead end{'' if ex.dead_ends == 1 else 's'} (states with no way forward)"]
    for d in ex.dead_end_examples:
        lines.append(f"  dead end: {{{d}}}")
    if ex.pruned:
        lines.append("Safety constraints pruned: " + ", ".join(
            f"{k} {v:,} transition{'' if v == 1 else 's'}" for k, v in ex.pruned.items()))
    if ex.solvable:
        lines.insert(0, f"Solvable{' at the task level' if ex.geometry else ''}: a plan of cost {ex.cost:g} exists.")
        if ex.never_applicable:
            lines.append("Never applicable in any reachable state (a modelling mistake?): "
                         + ", ".join(ex.never_applicable))
        for g in ex.geometry:
            lines.append(f"Geometry: {g}")
        return lines
    lines.insert(0, "No plan exists.")
    if ex.init_violations:
        lines.append(f"The initial state itself violates {', '.join(ex.init_violations)}: every constraint must hold "
                     "from the start.")
    for g in ex.goal_facts:
        lines.append(f"Goal {g.text}: " + ("reachable on its own" if g.reachable else f"unreachable — {g.why}"))
    if ex.constraint_sets:
        lines.append("Taking away these safety constraints would let a plan through (smallest sets first):")
        for r in ex.constraint_sets:
            lines.append(f"  without {' and '.join(r.removed)}: a plan of cost {r.cost:g} in {r.steps} step"
                         f"{'' if r.steps == 1 else 's'}; {r.violation or 'it breaks none of them'}")
    elif ex.goal_sets:
        lines.append("No set of at most "
                     f"{ex.bound} constraints helps; dropping these goal facts would (smallest sets first):")
        for r in ex.goal_sets:
            lines.append(f"  without the goal {' and '.join(r.removed)}: a plan of cost {r.cost:g} in {r.steps} step"
                         f"{'' if r.steps == 1 else 's'}")
    else:
        lines.append(f"Neither taking away up to {ex.bound} constraints nor dropping up to {ex.bound} goal facts "
                     "gives a plan.")
    if ex.bound_hit:
        lines.append(f"(Only sets of up to {ex.bound} were tried: --max-lift N tries larger ones.)")
    if ex.never_applicable:
        lines.append("Never applicable in any reachable state: " + ", ".join(ex.never_applicable))
    return lines
