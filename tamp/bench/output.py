"""A benchmark's outputs: the rich table, the JSON and CSV files, the box plots."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rich.table import Table

from tamp.bench.model import MOTION, OMPL, RunRecord, machine
from tamp.bench.stats import Summary

FORMAT = "tamp-bench/1"
LENGTH_METRIC = "rad, Euclidean over joint differences, continuous joints the short way round"


@dataclass
class BenchResult:
    """Everything a benchmark produced, finished or interrupted."""

    mode: str
    domain: str
    problem: str
    seeds: range
    planners: tuple[str, ...]
    ompl: tuple[str, ...]
    workers: str  # "1 process", "2 processes", "dask tcp://..."
    records: list[RunRecord]
    summary: list[Summary]
    interrupted: bool = False
    query: str = ""  # the motion query, in words (MOTION)
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        where = machine()
        return {"format": FORMAT, "mode": self.mode, "domain": self.domain, "problem": self.problem,
                "query": self.query or None, "seeds": [self.seeds.start, self.seeds.stop - 1],
                "runs_per_planner": len(self.seeds), "planners": list(self.planners), "ompl": list(self.ompl),
                "workers": self.workers, "complete": not self.interrupted, "records_done": len(self.records),
                "tamp_version": where["tamp"], "machine": where, "length_metric": LENGTH_METRIC,
                "seconds": _seconds_note(self.mode), **self.extra,
                "summary": [s.to_json() for s in self.summary], "records": [r.to_json() for r in self.records]}


def _seconds_note(mode: str) -> str:
    if mode == MOTION:
        return "to the first solution (tamp's including the certification of the returned path)"
    return "task graph + refinement + independent check, in-process (interpreter start-up and file loading excluded)"


def json_text(result: BenchResult) -> str:
    return json.dumps(result.to_json(), indent=1) + "\n"


def csv_text(records: Sequence[RunRecord]) -> str:
    """One row per run, a header of the record's fields; empty cells for what does not apply."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=RunRecord.field_names(), lineterminator="\n")
    w.writeheader()
    for r in records:
        w.writerow({k: "" if v is None else v for k, v in r.to_json().items()})
    return buf.getvalue()


def write_text(path: str | Path, text: str) -> None:
    """Write, raising ``OSError`` as the caller's business (the command turns it into one error line)."""
    from tamp.outfiles import write_atomic

    write_atomic(path, text)


def table(result: BenchResult) -> Table:
    motion = result.mode == MOTION
    what = "one motion query" if motion else "the whole solve (task graph + every motion + independent check)"
    done = " (interrupted: the finished runs only)" if result.interrupted else ""
    t = Table(title=f"tamp bench {result.problem}: {what}, seeds {result.seeds.start}.."
                    f"{result.seeds.stop - 1}{done}", caption_justify="left")
    cols = (["library"] if result.ompl else []) + ["planner", "runs", "solved", "median s", "mean s", "p90 s", "mean nodes", "median nodes",
            "checks", "length"] + ([] if motion else ["task plans"]) + (["vs OMPL"] if result.ompl else [])
    for c in cols:
        t.add_column(c, justify="left" if c in ("library", "planner") else "right")
    for s in result.summary:
        t.add_row(*_cells(s, motion, bool(result.ompl)))
    t.caption = _caption(result)
    return t


def _cells(s: Summary, motion: bool, ompl: bool) -> list[str]:
    cells = ([s.library] if ompl else []) + [s.planner, str(s.runs), f"{s.solved}/{s.runs}", _sec(s.median_s), _sec(s.mean_s),
             _sec(s.p90_s), f"{s.mean_nodes:,.1f}", f"{s.median_nodes:,.0f}", f"{s.median_checks:,.0f}",
             "-" if s.median_length is None else f"{s.median_length:.2f}"]
    if not motion:
        cells.append("-" if s.mean_task_plans is None else f"{s.mean_task_plans:.2f}")
    if ompl:
        cells.append("-" if s.vs_ompl is None else f"{s.vs_ompl:.2f}")
    return cells


def _sec(v: float) -> str:
    return f"{v:.4f}" if v < 1 else f"{v:.2f}"


def _caption(result: BenchResult) -> str:
    lines = []
    if result.query:
        lines.append(f"query: {result.query}")
    lines.append(f"seconds: {_seconds_note(result.mode)}; checks: configurations checked (median); "
                 f"length: median of the solved runs, {LENGTH_METRIC}; runs on {result.workers}")
    if result.mode == MOTION and "rrt-star" in result.planners:
        lines.append("rrt-star: seconds to its first solution; nodes, checks and length at the end of its iterations")
    if result.mode != MOTION:
        lines.append("nodes, checks and length are summed over the trajectory's motions (0 for a run without one; "
                     "the JSON's planned_nodes count every motion planned); task plans: mean tried")
    if result.ompl:
        lines.append("vs OMPL: tamp's median seconds / OMPL's (goal-bias-rrt/RRT, rrt-connect/RRTConnect, "
                     "rrt-star/RRTstar), same query, same Python checker")
    return "\n".join(lines)


NO_MATPLOTLIB = "--plot needs matplotlib, which is not installed"
MATPLOTLIB_HINT = "pip install 'tamp[plot]', or pip install matplotlib"


def plot(result: BenchResult, path: str | Path) -> None:
    """Box plots of seconds and nodes per planner, one box per planner as in OMPL's Planner Arena."""
    try:
        import matplotlib
    except ImportError:
        from tamp.errors import TampError

        raise TampError(NO_MATPLOTLIB, MATPLOTLIB_HINT) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [(s.library, s.planner) for s in result.summary]
    labels = [p if lib != OMPL else f"OMPL {p}" for lib, p in names]
    fig, axes = plt.subplots(2, 1, figsize=(max(6.0, 1.3 * len(names)), 8.0))
    for ax, attr, title in ((axes[0], "seconds", "time (s)"), (axes[1], "nodes", "nodes")):
        data = [[getattr(r, attr) for r in result.records if (r.library, r.planner) == key] for key in names]
        ax.boxplot(data, showmeans=True)
        ax.set_xticks(range(1, len(labels) + 1), labels, rotation=15)
        values = [v for d in data for v in d if v > 0]
        if values and max(values) > 30 * min(values):  # spans decades: a log axis, as Planner Arena offers
            ax.set_yscale("log")
        ax.set_ylabel(title)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle(f"tamp bench {result.problem}: {'one motion query' if result.mode == MOTION else 'whole solve'}, "
                 f"{len(result.seeds)} seeds")
    fig.tight_layout()
    from tamp.outfiles import staged

    with staged(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
