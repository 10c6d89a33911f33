"""What a benchmark is made of, as values: the problem, the runs to do, one record per run.

Everything here is plain data that pickles, so a run can go to a worker
process or to a Dask worker on another machine: the problem travels as the
text of its two files, not as paths the worker may not have.
"""

from __future__ import annotations

import os
import platform
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from tamp import __version__

SOLVE, MOTION = "solve", "motion"
TAMP, OMPL = "tamp", "ompl"
TIMING_FIELDS = ("seconds", "task_s", "refine_s", "check_s")  # what differs between two runs of one seed
OMPL_PLANNERS = ("RRT", "RRTConnect", "RRTstar")
OMPL_PARTNER = {"goal-bias-rrt": "RRT", "rrt-connect": "RRTConnect", "rrt-star": "RRTstar"}  # tamp -> OMPL


@dataclass(frozen=True)
class ProblemFiles:
    """A domain and a problem as their file names and texts (the texts are what is run)."""

    domain_file: str
    domain_text: str
    problem_file: str
    problem_text: str

    @classmethod
    def read(cls, domain: str | Path, problem: str | Path) -> "ProblemFiles":
        from tamp.lang.yamlio import read_text  # the loader's own errors for a missing or unreadable file

        texts = [read_text(path)[1] for path in (domain, problem)]  # YAML or PDDL
        return cls(str(domain), texts[0], str(problem), texts[1])


@dataclass(frozen=True)
class Job:
    """One run: a planner of a library with one seed."""

    library: str  # TAMP or OMPL
    planner: str
    seed: int


@dataclass(frozen=True)
class BenchSpec:
    """What every run of one benchmark shares."""

    files: ProblemFiles
    mode: str = SOLVE  # SOLVE: the whole task-and-motion solve; MOTION: one motion query of the problem

    def jobs(self, planners: tuple[str, ...], seeds: range, ompl: tuple[str, ...] = ()) -> list[Job]:
        """Seed-major, libraries and planners interleaved per seed, so machine load drifts over all alike."""
        return [Job(lib, p, s) for s in seeds for lib, names in ((TAMP, planners), (OMPL, ompl)) for p in names]


@dataclass(frozen=True)
class RunRecord:
    """One run's outcome. Timings aside, the same job gives the same record anywhere."""

    library: str
    planner: str
    seed: int
    status: str
    solved: bool
    seconds: float  # solve: task + refine + check; motion: to the first solution
    nodes: int  # solve: summed over the trajectory's motions (0 without one); motion: the tree(s)
    checks: int  # configurations handed to the collision checker
    length: float | None  # rad, Euclidean over wrapped joint differences; None when unsolved
    task_plans: int | None = None  # solve only: task plans tried
    motions: int | None = None  # solve only: motions in the trajectory
    planned: int | None = None  # solve only: motions planned (the rest answered from the cache)
    planned_nodes: int | None = None  # solve only: nodes of every motion planned, failed ones included
    planned_checks: int | None = None  # solve only: and their checks (nodes / checks: the trajectory's)
    task_s: float | None = None
    refine_s: float | None = None
    check_s: float | None = None

    @classmethod
    def field_names(cls) -> list[str]:
        return [f.name for f in fields(cls)]

    def to_json(self) -> dict[str, Any]:
        return {f: getattr(self, f) for f in self.field_names()}

    def key(self) -> tuple:
        """Every field but the timings: what must agree between --jobs 1, --jobs N and a cluster."""
        return tuple(getattr(self, f) for f in self.field_names() if f not in TIMING_FIELDS)


def machine() -> dict[str, Any]:
    """Where the numbers were measured."""
    return {"tamp": __version__, "python": platform.python_version(),
            "implementation": platform.python_implementation(), "platform": platform.platform(),
            "machine": platform.machine(), "cpu": _cpu_model(), "cores": os.cpu_count(), "node": platform.node()}


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:  # no /proc (not Linux): the platform's own name below
        pass
    return platform.processor() or "unknown"
