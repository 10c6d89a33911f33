"""The task-level pipeline: ground, build the graph, search, validate."""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

from tamp.lang.model import Domain, Problem
from tamp.task.graph import DEFAULT_MAX_STATES, StateGraph, build_graph
from tamp.task.ground import DEFAULT_MAX_BINDINGS, ground
from tamp.task.search import Outcome, SearchResult, search
from tamp.task.validate import Validation, validate

log = logging.getLogger(__name__)


class ValidationFailed(RuntimeError):
    """A plan found by the search failed the independent validator: a bug in tamp."""


@dataclass(frozen=True)
class PlanStep:
    action: str
    args: tuple
    cost: float
    source: int
    target: int

    @property
    def label(self) -> str:
        return f"{self.action}({', '.join(map(str, self.args))})"


@dataclass
class TaskSolution(Outcome):
    status: str  # "solved" | "unsolvable"
    steps: list[PlanStep]
    graph: StateGraph
    result: SearchResult
    validation: Validation | None
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def plan(self) -> list[tuple[str, tuple]]:
        return [(s.action, s.args) for s in self.steps]


def plan_steps(sg: StateGraph, result: SearchResult) -> list[PlanStep]:
    out = []
    for s in result.steps:
        a = sg.action(s.action)
        out.append(PlanStep(a.name, a.args, s.cost, s.source, s.target))
    return out


def check(domain: Domain, problem: Problem, steps: list[PlanStep]) -> Validation:
    """Validate independently; a failure is a bug, never a user's outcome."""
    v = validate(domain, problem, [(s.action, s.args) for s in steps], sum(s.cost for s in steps))
    if not v:
        raise ValidationFailed("the plan failed independent validation: " + "; ".join(v.errors))
    return v


def solve_task(domain: Domain, problem: Problem, search_name: str = "dijkstra", heuristic: str = "hmax",
               max_states: int = DEFAULT_MAX_STATES, max_bindings: int = DEFAULT_MAX_BINDINGS) -> TaskSolution:
    t0 = time.perf_counter()
    task = ground(domain, problem, max_bindings)
    t1 = time.perf_counter()
    sg = build_graph(task, max_states)
    t2 = time.perf_counter()
    result = search(sg, search_name, heuristic)
    t3 = time.perf_counter()
    steps = plan_steps(sg, result) if result else []
    validation = check(domain, problem, steps) if result else None
    t4 = time.perf_counter()
    seconds = {"ground": t1 - t0, "graph": t2 - t1, "search": t3 - t2, "validate": t4 - t3}
    log.info("%s: %s, cost %g, %d states", search_name, result.status, result.cost, sg.num_states)
    return TaskSolution(result.status, steps, sg, result, validation, seconds)
