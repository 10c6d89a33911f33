"""The task-level pipeline: ground, build the graph, search, validate.

``TaskPlanner`` grounds once and searches as often as a caller needs, each
time with other edges hidden: that is what refinement does when a step
cannot be turned into motion. The graph is built on the fly: small puzzles
completely at the start, larger ones only as far as each search needs; a
later search with more edges hidden extends it where it must, so every
answer is the one the whole graph would give. ``solve_task`` is the one-shot
form the task-only commands use.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Collection
from dataclasses import dataclass, field

from tamp.lang.model import Domain, Problem
from tamp.outcome import Status
from tamp.task.graph import DEFAULT_MAX_STATES, StateGraph, start_graph
from tamp.task.ground import DEFAULT_MAX_BINDINGS, ground
from tamp.task.search import Edge, Outcome, SearchResult, prepare, search
from tamp.task.validate import Validation, validate
from tamp.words import plural

log = logging.getLogger(__name__)


class ValidationFailed(RuntimeError):
    """A plan found by the search failed the independent validator: a bug in tamp."""


@dataclass(frozen=True)
class PlanStep:
    """One step of a task plan: the grounded action (by index and by name) and its edge."""

    index: int  # the grounded action: ``StateGraph.action(index)``
    action: str
    args: tuple
    cost: int  # exact
    source: int
    target: int

    @property
    def label(self) -> str:
        return f"{self.action}({', '.join(map(str, self.args))})"

    @property
    def edge(self) -> Edge:
        return (self.source, self.target, self.index)


@dataclass
class TaskSolution(Outcome):
    """A task-level answer: the plan's steps, the graph it was found in, and its validation."""

    status: Status  # SOLVED or UNSOLVABLE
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
        a = sg.action(s.index)
        out.append(PlanStep(s.index, a.name, a.args, s.cost, s.source, s.target))
    return out


def check(domain: Domain, problem: Problem, steps: list[PlanStep]) -> Validation:
    """Validate independently; a failure is a bug, never a user's outcome."""
    v = validate(domain, problem, [(s.action, s.args) for s in steps], sum(s.cost for s in steps),
                 [s.cost for s in steps])
    if not v:
        raise ValidationFailed("the plan failed independent validation: " + "; ".join(v.errors))
    return v


class TaskPlanner:
    """A grounded task and its state graph, searched again with edges hidden."""

    def __init__(self, domain: Domain, problem: Problem, search_name: str = "dijkstra", heuristic: str = "hmax",
                 max_states: int = DEFAULT_MAX_STATES, max_bindings: int = DEFAULT_MAX_BINDINGS,
                 max_transitions: int | None = None) -> None:
        self.domain, self.problem = domain, problem
        self.search_name, self.heuristic = search_name, heuristic
        t0 = time.perf_counter()
        self.task = ground(domain, problem, max_bindings)
        t1 = time.perf_counter()
        self.graph = start_graph(self.task, max_states, max_transitions)
        self.seconds = {"ground": t1 - t0}
        self._heuristics: dict = {}  # built once, reused by every search

    def prepare(self) -> None:
        """Import what the search will need, so that a caller's clock started after this measures planning."""
        prepare(self.graph, self.search_name)

    def plan(self, excluded: Collection[Edge] = frozenset()) -> TaskSolution:
        """A plan that uses none of the ``excluded`` edges, validated independently."""
        prepare(self.graph, self.search_name)  # imports before the clock: "search" is searching
        t0 = time.perf_counter()
        built = self.graph.seconds
        result = search(self.graph, self.search_name, self.heuristic, excluded, self._heuristics)
        t1 = time.perf_counter()
        steps = plan_steps(self.graph, result) if result else []
        validation = check(self.domain, self.problem, steps) if result else None
        t2 = time.perf_counter()
        grown = self.graph.seconds - built  # graph building done by this search
        seconds = {**self.seconds, "graph": self.graph.seconds, "search": t1 - t0 - grown, "validate": t2 - t1}
        log.debug("search: %s; %.4f s searching, %.4f s validating",
                  plural(len(steps), "step") if result else "no plan", seconds["search"],
                  t2 - t1)
        log.info("%s: %s%s, %s, %s hidden", self.search_name, result.status.value,
                 f", cost {result.cost}" if result else "", plural(self.graph.num_states, "state"),
                 plural(len(excluded), "edge"))
        return TaskSolution(result.status, steps, self.graph, result, validation, seconds)


def solve_task(domain: Domain, problem: Problem, search_name: str = "dijkstra", heuristic: str = "hmax",
               max_states: int = DEFAULT_MAX_STATES, max_bindings: int = DEFAULT_MAX_BINDINGS,
               max_transitions: int | None = None) -> TaskSolution:
    return TaskPlanner(domain, problem, search_name, heuristic, max_states, max_bindings, max_transitions).plan()
