"""A refinement in words: the task plans tried, one line per motion, the totals, or why nothing refined."""

from __future__ import annotations

from tamp.outcome import Status
from tamp.refine.loop import Refinement
from tamp.refine.records import Attempt, MotionRecord
from tamp.words import plural


def attempt_lines(a: Attempt, search: str) -> list[str]:
    """A tried task plan, and what became of it."""
    steps = ", ".join(a.plan) if a.plan else "(no steps: the goal holds already)"
    lines = [f"Task plan {a.index} ({search}, cost {a.cost:g}): {steps}"]
    f = a.failure
    reused = f" ({plural(a.reused_steps, 'step')} reused from earlier plans)" if a.reused_steps else ""
    if f is None:
        lines.append(f"  refined: {plural(a.motions, 'motion')}, {a.nodes:,} nodes, {a.seconds * 1e3:.0f} ms{reused}")
        return lines
    verb = "failed" if f.hidden else "stopped"  # a real failure always hides at least its own edge
    lines.append(f"  step {f.step} {f.action}: {f.skill} {verb}{reused} — {f.reason}")
    if f.state:
        lines.append(f"    from state {{{f.state}}}")
    if not f.hidden:
        return lines
    what = "every edge of" if f.static else "the edge"
    lines.append(f"  -> hiding {what} {', '.join(f.hidden)}{' (the failure does not depend on where things are)' if f.static else ''}; searching again")
    return lines


COLUMNS = ("step", "action", "skill", "motion", "planner", "status", "nodes", "ms", "length (rad)")


def motion_lines(motions: list[MotionRecord]) -> list[str]:
    """One aligned line per motion: step, skill, planner, status, nodes, milliseconds, path length."""
    rows = [(str(m.step), m.label, m.skill, m.role, m.planner,
             m.status.value + ("*" if m.timed else "") + (" (cached)" if m.cached else ""),
             f"{m.nodes:,}", f"{m.seconds * 1e3:.1f}", "-" if m.length is None else f"{m.length:.2f}")
            for m in motions]
    widths = [max(len(c), *(len(r[i]) for r in rows)) if rows else len(c) for i, c in enumerate(COLUMNS)]
    right = {0, 6, 7, 8}

    def fmt(row) -> str:
        return "  " + "  ".join(v.rjust(w) if i in right else v.ljust(w) for i, (v, w) in enumerate(zip(row, widths)))

    lines = [fmt(COLUMNS).rstrip(), *(fmt(r).rstrip() for r in rows)]
    timed = sum(m.timed for m in motions)
    if timed:
        lines.append(f"  * {plural(timed, 'motion')} stopped by the motion time budget, not by iterations: another "
                     "run may differ (raise the budget's seconds, or give iterations only, for reproducible runs)")
    return lines


def totals_line(ref: Refinement) -> str:
    nodes = sum(m.nodes for m in ref.motions)
    length = sum(m.length or 0.0 for m in ref.motions)
    return (f"Totals: {plural(len(ref.attempts), 'task plan')} tried, {plural(ref.planned, 'motion')} planned, "
            f"{ref.cached:,} answered from the cache, {len(ref.motions)} in the trajectory ({nodes:,} nodes, "
            f"{length:.2f} rad), {ref.seconds:.3f} s")


def failure_lines(ref: Refinement) -> list[str]:
    """What a user can act on when nothing refined."""
    lines = [f"No solution: {ref.reason}."]
    if ref.status is Status.TIME_BUDGET:
        lines.append("Hint: raise 'time-limit' in the scene's 'planner:' settings (seconds for the whole refinement).")
    failed = [a for a in ref.attempts if a.failure is not None]
    if failed and ref.status is Status.INFEASIBLE:
        lines.append("Each task plan tried and the step that failed:")
        for a in failed:
            f = a.failure
            lines.append(f"  plan {a.index} (cost {a.cost:g}), step {f.step} {f.action} [{f.skill}]: {f.reason}")
        lines.append("Hint: the failing motions name the part and what it hits; move a slot or an obstacle, add a "
                     "slot, raise the motion budget in the scene's 'planner:', or try --planner / --seed.")
    return lines
