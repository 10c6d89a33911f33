"""The table's rows: statistics of the records per library and planner."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from tamp.bench.model import OMPL, OMPL_PARTNER, TAMP, RunRecord


@dataclass(frozen=True)
class Summary:
    """One planner's row. Times, nodes and checks over every run; length over the solved ones."""

    library: str
    planner: str
    runs: int
    solved: int
    median_s: float
    mean_s: float
    p90_s: float
    mean_nodes: float
    median_nodes: float
    median_checks: float
    median_length: float | None  # rad, of the solved runs
    mean_task_plans: float | None  # the whole solve only
    vs_ompl: float | None = None  # tamp's median seconds / its OMPL partner's (--compare-ompl)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def p90(values: Sequence[float]) -> float:
    """The 90th percentile, linearly interpolated between order statistics (numpy's default)."""
    return float(np.percentile(np.asarray(values, dtype=float), 90))


def summarize(records: Sequence[RunRecord], order: Sequence[tuple[str, str]] = ()) -> list[Summary]:
    """One row per (library, planner), in ``order`` first, then as they first appear."""
    groups: dict[tuple[str, str], list[RunRecord]] = {key: [] for key in order}
    for r in records:
        groups.setdefault((r.library, r.planner), []).append(r)
    rows = [_row(lib, name, rs) for (lib, name), rs in groups.items() if rs]
    return _with_ratios(rows)


def _row(library: str, planner: str, rs: list[RunRecord]) -> Summary:
    secs = [r.seconds for r in rs]
    lengths = [r.length for r in rs if r.solved and r.length is not None]
    plans = [r.task_plans for r in rs if r.task_plans is not None]
    return Summary(library, planner, len(rs), sum(r.solved for r in rs), statistics.median(secs),
                   statistics.fmean(secs), p90(secs), statistics.fmean(r.nodes for r in rs),
                   statistics.median(r.nodes for r in rs), statistics.median(r.checks for r in rs),
                   statistics.median(lengths) if lengths else None, statistics.fmean(plans) if plans else None)


def _with_ratios(rows: list[Summary]) -> list[Summary]:
    ompl = {r.planner: r for r in rows if r.library == OMPL}
    out = []
    for r in rows:
        partner = ompl.get(OMPL_PARTNER.get(r.planner, "")) if r.library == TAMP else None
        if partner is not None and partner.median_s > 0:
            r = Summary(**{**asdict(r), "vs_ompl": r.median_s / partner.median_s})
        out.append(r)
    return out
