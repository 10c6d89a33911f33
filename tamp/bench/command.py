"""``tamp bench``: the command's front end (options, progress bar, table, files, Ctrl-C).

``tamp.cli`` parses the arguments and calls ``bench(args)``; everything a
user types is checked here first, so a mistake is one ``tamp: error:`` line
and exit 2 before any run starts.
"""

from __future__ import annotations

import difflib
import importlib.util
import logging
import os
from collections.abc import Callable, Iterator
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, \
    TimeRemainingColumn

from tamp.errors import InputError, TampError
from tamp.outfiles import check_writable_file, refuse_clashes
from tamp.motion import PLANNERS

from tamp.bench import DEFAULT_RUNS, engine, output
from tamp.bench.model import MOTION, OMPL_PLANNERS, SOLVE, BenchSpec, Job, ProblemFiles, RunRecord
from tamp.bench.output import BenchResult
from tamp.bench.runs import prepare
from tamp.bench.stats import summarize

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Options:
    """``tamp bench``'s options, checked."""

    domain: str
    problem: str
    runs: int = DEFAULT_RUNS
    planners: tuple[str, ...] = tuple(PLANNERS)
    seed: int = 0
    workers: int = 1
    cluster: str | None = None
    motion_only: bool = False
    compare_ompl: bool = False
    json: str | None = None
    csv: str | None = None
    plot: str | None = None
    jobs_given: bool = False

    @property
    def seeds(self) -> range:
        return range(self.seed, self.seed + self.runs)

    @property
    def outputs(self) -> list[tuple[str, str]]:
        return [(flag, path) for flag, path in (("--json", self.json), ("--csv", self.csv), ("--plot", self.plot))
                if path]


MAX_RUNS = 100_000  # per planner: each a whole solve; a billion built a billion jobs first (a MemoryError)
MAX_JOBS = 4096
MAX_SEED = 2**63 - 1  # numpy's default_rng takes larger ones, but no seed needs them


def whole_number(text: str | int, flag: str, least: int, most: int) -> int:
    shown = str(text) if len(str(text)) <= 40 else f"{str(text)[:20]}... ({len(str(text)):,} characters)"
    try:
        v = int(str(text).replace("_", ""))
    except ValueError:  # int() refuses past 4,300 digits too
        if str(text).replace("_", "").isdigit():
            raise InputError(f"{flag} must be at most {most:,}, got {shown}") from None
        raise InputError(f"{flag} expects a whole number, got {shown!r}") from None
    if v < least:
        raise InputError(f"{flag} must be at least {least}, got {shown}")
    if v > most:
        raise InputError(f"{flag} must be at most {most:,}, got {shown}")
    return v


def planner_list(text: str) -> tuple[str, ...]:
    names = [p.strip() for p in text.split(",") if p.strip()]
    if not names:
        raise InputError("--planners is empty", f"give a comma-separated list from {', '.join(PLANNERS)}")
    for n in names:
        if n not in PLANNERS:
            close = difflib.get_close_matches(n, PLANNERS, n=1)
            raise InputError(f"--planners: unknown planner {n!r}", (f"did you mean '{close[0]}'? " if close else "")
                             + f"choose from {', '.join(PLANNERS)}")
    if len(set(names)) != len(names):
        raise InputError(f"--planners names a planner twice: {text}")
    return tuple(names)


def options(args) -> Options:
    """The parsed arguments, checked: bad values raise ``InputError`` (one line each)."""
    workers = (os.cpu_count() or 1) if args.jobs is None else whole_number(args.jobs, "--jobs", 1, MAX_JOBS)
    runs = DEFAULT_RUNS if args.runs is None else whole_number(args.runs, "--runs", 1, MAX_RUNS)
    planners = tuple(PLANNERS) if args.planners is None else planner_list(args.planners)
    opts = Options(args.domain, args.problem, runs, planners,
                   whole_number(args.seed, "--seed", 0, MAX_SEED), workers, args.cluster or None, args.motion_only,
                   args.compare_ompl, args.json_file, args.csv, args.plot, args.jobs is not None)
    if opts.compare_ompl and not opts.motion_only:
        raise InputError("--compare-ompl compares planners on one motion query", "add --motion-only")
    if opts.plot and Path(opts.plot).suffix.lower() != ".png":
        raise InputError(f"--plot {opts.plot}: the plot is written as PNG", "give a file name ending in .png")
    if opts.plot and importlib.util.find_spec("matplotlib") is None:  # known before the runs, not after them
        raise InputError(output.NO_MATPLOTLIB, output.MATPLOTLIB_HINT)
    _check_outputs(opts)
    return opts


def _check_outputs(opts: Options) -> None:
    """Every output file writable and none an input or another output, before the first run (not after fifty)."""
    refuse_clashes(opts.outputs, [opts.domain, opts.problem])
    for flag, path in opts.outputs:
        check_writable_file(path, flag)


def bench(args, console: Console | None = None, errors: Console | None = None,
          stopped: Callable[[], tuple[str, int]] | None = None) -> int:
    """Run the benchmark the arguments ask for; 0 when done, 130 when interrupted (files still written).

    ``stopped``: the line and exit code of the interruption that stopped it (the command's signal handler
    knows whether it was a Ctrl-C or a SIGTERM, 143); by default a Ctrl-C's.
    """
    opts = options(args)
    spec = BenchSpec(ProblemFiles.read(opts.domain, opts.problem), MOTION if opts.motion_only else SOLVE)
    if opts.compare_ompl:
        from tamp.bench.ompl import require

        require()
    prep = prepare(spec)  # every error of the files, and the motion query, before any run
    ompl = OMPL_PLANNERS if opts.compare_ompl else ()
    jobs = spec.jobs(opts.planners, opts.seeds, ompl)
    ompl_seconds = prep.case.seconds if prep.case is not None and prep.case.seconds else 10.0
    where = _where(opts, len(jobs))
    errors = errors or Console(stderr=True)
    records, interrupted = _collect(engine.executor(spec, jobs, ompl_seconds, workers=opts.workers,
                                                    address=opts.cluster), jobs, errors)
    order = [(j.library, j.planner) for j in jobs[: len(opts.planners) + len(ompl)]]
    result = BenchResult(spec.mode, prep.domain.name, prep.problem.name, opts.seeds, opts.planners, ompl, where,
                         records, summarize(records, order), interrupted,
                         prep.case.label if prep.case is not None else "")
    console = console or Console(width=max(Console().width, 150))
    console.print(output.table(result))
    _write(opts, result, errors)
    if interrupted:
        line, code = stopped() if stopped is not None else ("tamp: interrupted", 130)
        errors.print(f"{line}: {len(records)} of {len(jobs)} runs finished; the table and files "
                     "hold those", highlight=False, soft_wrap=True)
        return code
    return 0


def _where(opts: Options, njobs: int) -> str:
    """Where the runs go, in words, for the table."""
    if opts.cluster:
        if opts.jobs_given:
            log.warning("--jobs is ignored with --cluster: the scheduler's workers run the runs")
        return f"Dask scheduler {opts.cluster}"
    n = min(opts.workers, njobs)
    return f"{n} worker processes" if n > 1 else "1 process"


def _collect(runs: Iterator[RunRecord], jobs: list[Job], errors: Console) -> tuple[list[RunRecord], bool]:
    """Records in job order, with a progress bar; a Ctrl-C keeps what finished."""
    index = {j: i for i, j in enumerate(jobs)}
    done: list[RunRecord] = []
    interrupted = False
    progress = Progress(TextColumn("[progress.description]{task.description}"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("runs in"), TimeElapsedColumn(), TextColumn("·"), TimeRemainingColumn(),
                        TextColumn("left"), console=errors, transient=True)
    with progress, closing(runs):
        task = progress.add_task("tamp bench", total=len(jobs))
        try:
            for rec in runs:
                done.append(rec)
                progress.advance(task)
                log.info("run %d of %d done: %s %s seed %d: %s, %.3f s", len(done), len(jobs), rec.library,
                         rec.planner, rec.seed, rec.status, rec.seconds)
        except KeyboardInterrupt:
            interrupted = True
    done.sort(key=lambda r: index[Job(r.library, r.planner, r.seed)])
    return done, interrupted


def _write(opts: Options, result: BenchResult, errors: Console) -> None:
    writers = {"--json": lambda p: output.write_text(p, output.json_text(result)),
               "--csv": lambda p: output.write_text(p, output.csv_text(result.records)),
               "--plot": lambda p: output.plot(result, p)}
    for flag, path in opts.outputs:
        try:
            writers[flag](path)
        except OSError as e:  # the error may name the temporary file beside it: name the output asked for
            raise TampError(f"{flag} {path}: cannot write: {e.strerror or e}", "choose another path") from None
    for flag, path in opts.outputs:
        errors.print(f"wrote {path}", highlight=False, soft_wrap=True)  # a long path stays one line
