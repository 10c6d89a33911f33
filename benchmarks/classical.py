"""Benchmark: tamp side by side with Fast Downward and pyperplan, on the same puzzles.

    python benchmarks/classical.py [--repeat N] [--timeout S] [--json FILE] [--runs FILE] [--quick]
                                   [--large] [--only NAME ...] [--planners NAME ...] [--from-runs FILE]

Every run is a whole process (start-up, parsing and grounding included), the
way a user would call each planner; runs are interleaved per repetition (all
planners on an instance, then the next instance, then the next repetition),
and the table shows medians of wall time and of maximum resident memory
(GNU ``time``'s ``%M``, the largest resident set of the planner's process
tree; a child forked from this Python process directly would inherit its
high-water mark, so the runs start from ``/usr/bin/time``).
Plan costs are cross-checked: the cost-optimal planners must agree (and the
length-optimal ones too, where every action costs 1). tamp gets its shipped
YAML puzzles; the peers get the same puzzles exported by ``tamp.pddl.writer``
into ``benchmarks/pddl/<instance>/`` before any run (untimed), so every
shipped puzzle is compared. pyperplan reads only STRIPS with typing and no
costs: it runs where the export is in that fragment (Hanoi), and is skipped
with the reason elsewhere. Needs the ``[bench]`` extra
(``pip install -e ".[bench]"``): ``up-fast-downward`` bundles a compiled
Fast Downward, ``pyperplan`` is pure Python.
"""

from __future__ import annotations

from benchcli import check_output, nonempty, positive, refuse_twice, run_main, write_json  # first: signal handlers (sibling)

import argparse
import dataclasses
import json
import math
import os
import platform
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path


ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from task_graph import hanoi_problem  # noqa: E402

from tamp.lang.load import load  # noqa: E402
from tamp.pddl.writer import export  # noqa: E402

PDDL = ROOT / "benchmarks" / "pddl"
TIME = "/usr/bin/time"


@dataclass(frozen=True)
class Instance:
    name: str
    domain: str  # tamp's YAML domain, under domains/
    problem: str  # tamp's YAML problem under problems/, or "hanoi:N" (generated)
    size: int = 0  # within a family, for skipping planners that timed out on a smaller one
    family: str = ""


@dataclass
class Exported:
    """The peers' files for one instance, written by the exporter, and what they can run."""

    domain: Path | None = None
    problem: Path | None = None
    strips: bool = False  # pyperplan's fragment: positive STRIPS, typing, unit costs
    note: str = ""  # why the peers cannot run it, if they cannot


def instances(quick: bool, large: bool) -> list[Instance]:
    """Every shipped puzzle (paired by the problem's domain name), then generated Hanoi towers."""
    import yaml

    names = {yaml.safe_load(f.read_text())["domain"]: f.name for f in sorted((ROOT / "domains").glob("*.yaml"))}
    out = []
    for p in sorted((ROOT / "problems").glob("*.yaml")):
        dom = names.get(yaml.safe_load(p.read_text())["domain"])
        if dom and not (quick and p.stem in ("missionaries-5-5", "jealous-husbands-4-boat-3")):
            out.append(Instance(p.stem, dom, p.name))
    hanoi = [6, 8] if quick else [6, 8, 10, 12]
    for n in hanoi + ([13, 14] if large else []):
        out.append(Instance(f"hanoi-{n}", "hanoi.yaml", f"hanoi:{n}", n, "hanoi"))
    return out


def _problem_file(inst: Instance, tmp: Path) -> Path:
    if inst.problem.startswith("hanoi:"):
        problem = tmp / "problem.yaml"
        problem.write_text(hanoi_problem(int(inst.problem.split(":")[1])))
        return problem
    return ROOT / "problems" / inst.problem


def export_all(insts: list[Instance]) -> dict[str, Exported]:
    """Write each instance's PDDL under benchmarks/pddl/<instance>/ (not timed: the peers' input)."""
    out = {}
    for inst in insts:
        with tempfile.TemporaryDirectory(prefix="tamp-bench-") as tmp:
            d, p = load(ROOT / "domains" / inst.domain, _problem_file(inst, Path(tmp)))
        try:
            ex = export(d, p)
        except Exception as e:  # noqa: BLE001 - an ExportError names the feature; the table says why
            out[inst.name] = Exported(note=f"no PDDL export: {e}")
            continue
        where = PDDL / inst.name
        where.mkdir(parents=True, exist_ok=True)
        dom, prob = where / ex.domain_file, where / ex.problem_file
        for path, text in ((dom, ex.domain_text), (prob, ex.problem_text)):
            if not path.exists() or path.read_text() != text:
                path.write_text(text)
        out[inst.name] = Exported(dom, prob, ex.fragment == "strips" and ex.unit_cost)
    return out


@dataclass(frozen=True)
class Planner:
    name: str
    family: str  # tamp, fd, pyperplan
    minimises: str | None  # "cost" or "length": its plans must agree with the others' that minimise it
    args: tuple[str, ...]


PLANNERS = [
    Planner("tamp dijkstra", "tamp", "cost", ("--search", "dijkstra")),
    Planner("tamp bfs", "tamp", "length", ("--search", "bfs")),
    Planner("tamp astar+hmax", "tamp", "cost", ("--search", "astar", "--heuristic", "hmax")),
    Planner("tamp greedy+hff", "tamp", None, ("--search", "greedy", "--heuristic", "hff")),
    Planner("FD astar(blind)", "fd", "cost", ("--search", "astar(blind())")),
    Planner("FD astar(hmax)", "fd", "cost", ("--search", "astar(hmax())")),
    Planner("FD lama-first", "fd", None, ("--alias", "lama-first")),
    Planner("pyperplan bfs", "pyperplan", "length", ("-s", "bfs")),
    Planner("pyperplan astar+hmax", "pyperplan", "cost", ("-s", "astar", "-H", "hmax")),
]

# (numerator, denominator): the ratios printed, measured in the same run
RATIOS = [("tamp dijkstra", "FD astar(blind)"), ("tamp astar+hmax", "FD astar(hmax)"),
          ("tamp astar+hmax", "tamp dijkstra"), ("tamp bfs", "pyperplan bfs"),
          ("tamp astar+hmax", "pyperplan astar+hmax")]


@dataclass
class Run:
    planner: str
    instance: str
    status: str  # solved, unsolved, timeout, error, skipped
    seconds: float | None = None
    max_rss_mb: float | None = None
    length: int | None = None
    cost: float | None = None
    states: int | None = None
    note: str = ""


def _fast_downward() -> Path | None:
    try:
        import importlib.util

        spec = importlib.util.find_spec("up_fast_downward")
    except (ImportError, ValueError):
        return None
    if spec is None or not spec.submodule_search_locations:
        return None
    path = Path(list(spec.submodule_search_locations)[0]) / "downward" / "fast-downward.py"
    return path if path.exists() else None


def _pyperplan() -> Path | None:
    exe = Path(sys.executable).parent / "pyperplan"
    return exe if exe.exists() else None


def _timed(argv: list[str], cwd: Path, timeout: float) -> tuple[int | None, float, float, str]:
    """(exit code or None on timeout, wall seconds, max RSS in MB, stdout) of one whole process."""
    rss_file = cwd / ".max-rss"
    if Path(TIME).exists():
        argv = [TIME, "-f", "%M", "-o", str(rss_file), *argv]
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True, text=True)
    timed_out = threading.Event()

    def kill():
        timed_out.set()
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:  # it ended on its own just before the timer fired: nothing to kill
            pass

    timer = threading.Timer(timeout, kill)
    timer.start()
    out_chunks: list[str] = []
    reader = threading.Thread(target=lambda: out_chunks.append(proc.stdout.read()))
    reader.start()
    try:
        _pid, status, usage = os.wait4(proc.pid, 0)
    except BaseException:  # interrupted: take the planner's whole process group down too
        timer.cancel()  # a live timer thread would hold the interpreter's exit for up to --timeout seconds
        kill()
        reader.join()
        raise
    seconds = time.perf_counter() - t0
    timer.cancel()
    reader.join()
    proc.returncode = os.waitstatus_to_exitcode(status)
    rss = usage.ru_maxrss / 1024  # KiB on Linux; an upper bound (see the module's docstring)
    try:
        rss = int(rss_file.read_text().split()[-1]) / 1024
    except (OSError, ValueError, IndexError):  # GNU time wrote nothing readable: keep the rusage bound above
        pass
    return (None if timed_out.is_set() else proc.returncode), seconds, rss, "".join(out_chunks)


def run_one(planner: Planner, inst: Instance, timeout: float, pddl: Exported) -> Run:
    with tempfile.TemporaryDirectory(prefix="tamp-bench-") as tmp:
        tmp = Path(tmp)
        if planner.family == "tamp":
            problem = _problem_file(inst, tmp)
            tamp = Path(sys.executable).parent / "tamp"
            argv = [str(tamp), "run", str(ROOT / "domains" / inst.domain), str(problem), *planner.args, "--json",
                    "--task-only", "--max-states", "100000000", "--max-transitions", "1000000000"]  # hanoi-14: 14.3M
        else:
            if pddl.domain is None:
                return Run(planner.name, inst.name, "skipped", note=pddl.note)
            domain, problem = pddl.domain, pddl.problem
            if planner.family == "fd":
                fd = _fast_downward()
                if fd is None:
                    return Run(planner.name, inst.name, "skipped", note="up-fast-downward is not installed")
                argv = [sys.executable, str(fd)]
                argv += [planner.args[0], planner.args[1], str(domain), str(problem)] if planner.args[0] == "--alias" \
                    else [str(domain), str(problem), *planner.args]
            else:
                exe = _pyperplan()
                if exe is None:
                    return Run(planner.name, inst.name, "skipped", note="pyperplan is not installed")
                if not pddl.strips:
                    return Run(planner.name, inst.name, "skipped",
                               note="pyperplan reads positive STRIPS without costs; this export needs more")
                local = tmp / problem.name  # pyperplan writes PROBLEM.soln beside the problem
                local.write_text(problem.read_text())
                argv = [str(exe), *planner.args, str(domain), str(local)]
        code, seconds, rss, out = _timed(argv, tmp, timeout)
        run = Run(planner.name, inst.name, "timeout" if code is None else "unsolved", round(seconds, 4),
                  round(rss, 1))
        if code is None:
            return run
        _parse(planner, run, code, out, tmp)
        return run


def _parse(planner: Planner, run: Run, code: int, out: str, tmp: Path) -> None:
    if planner.family == "tamp":
        try:
            data = json.loads(out[out.index("{"):])
        except ValueError:
            run.status, run.note = "error", out.strip().splitlines()[-1][:200] if out.strip() else f"exit {code}"
            return
        run.states = data.get("states")
        if data.get("status") == "solved":
            run.status, run.length, run.cost = "solved", len(data["plan"]), data["cost"]
        return
    if planner.family == "fd":
        plan = tmp / "sas_plan"
        if not plan.exists():
            plan = next(iter(sorted(tmp.glob("sas_plan*"))), plan)
    else:
        plan = next(iter(tmp.glob("*.soln")), tmp / "none")
    if not plan.exists():
        run.status = "unsolved" if code in (0, 11, 12) else "error"
        run.note = "" if run.status == "unsolved" else out.strip().splitlines()[-1][:200] if out.strip() else ""
        return
    text = plan.read_text()
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith(";")]
    cost = re.search(r"; cost = (\d+)", text)  # Fast Downward's; pyperplan's plans are unit-cost
    run.status, run.length, run.cost = "solved", len(lines), float(cost.group(1)) if cost else float(len(lines))


# instances renamed since runs were recorded: the shipped results/classical-runs.jsonl has the old names, and
# a file of runs stays as it was recorded (results/classical.json was made from it), so the reader maps them
RENAMED = {"river": "default", "jealous-husbands-3": "jealous-husbands"}


STATUSES = ("solved", "unsolved", "timeout", "error", "skipped")  # what run_one and _parse write


def _number(value: object, whole: bool = False) -> bool:
    """A JSON number (not true/false, which Python counts as ints), finite and not below zero."""
    if isinstance(value, bool) or not isinstance(value, int if whole else (int, float)):
        return False
    return math.isfinite(value) and value >= 0


def _wrong_field(data: dict) -> str | None:
    """What is wrong with a recorded run's fields, as run_one writes them, else None: the summary formats
    them as numbers. Null where the script writes it: no time nor memory for a skipped run, no length, cost
    nor states for one that did not solve (tamp's runs give no states count either)."""
    for name in ("planner", "instance", "note"):
        if not isinstance(data.get(name, ""), str):
            return f"field {name!r} must be text, got {data[name]!r}"
    if data["status"] not in STATUSES:
        return f"field 'status' must be one of {', '.join(STATUSES)}, got {data['status']!r}"
    nullable = {"seconds": data["status"] == "skipped", "max_rss_mb": data["status"] == "skipped",
                "length": data["status"] != "solved", "cost": data["status"] != "solved", "states": True}
    for name, may_be_null in nullable.items():
        value = data.get(name)
        if value is None and may_be_null:
            continue
        whole = name in ("length", "states")
        if not _number(value, whole):
            return (f"field {name!r} must be a non-negative {'whole number' if whole else 'number'}"
                    f"{'' if value is not None else ' for a ' + data['status'] + ' run'}, got "
                    f"{'null' if value is None else repr(value)}")
    return None


def read_runs(ap: argparse.ArgumentParser, path: str, instance_names: set[str], planner_names: set[str]) -> list[Run]:
    """The runs a ``--runs FILE`` recorded, old instance names mapped (``RENAMED``). A file that is no such
    record (unreadable, empty, a line that is not a run) is argparse's usage error, naming the line; runs of an
    instance or planner this script does not know are left out with a warning on stderr, not silently."""
    fields = [f.name for f in dataclasses.fields(Run)]
    required = [f.name for f in dataclasses.fields(Run) if f.default is dataclasses.MISSING]
    hint = "each line one run as --runs FILE writes it"
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        ap.error(f"--from-runs {path}: cannot read it ({getattr(e, 'strerror', None) or e})")
    runs, unknown = [], {}
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            data = json.loads(line)
        except ValueError as e:
            ap.error(f"--from-runs {path}: line {n}: not JSON ({e}; {hint})")
        if not isinstance(data, dict):
            ap.error(f"--from-runs {path}: line {n}: not a run, a JSON {type(data).__name__} ({hint})")
        missing = [f for f in required if f not in data]
        extra = [f for f in data if f not in fields]
        if missing or extra:
            what = "; ".join(filter(None, (missing and f"missing {', '.join(missing)}",
                                           extra and f"unknown field(s) {', '.join(extra)}")))
            ap.error(f"--from-runs {path}: line {n}: not a run: {what} ({hint})")
        wrong = _wrong_field(data)
        if wrong:  # was a ValueError / TypeError traceback in the table's formatting, or a figure taken as given
            ap.error(f"--from-runs {path}: line {n}: {wrong} ({hint})")
        run = Run(**data)
        run.instance = RENAMED.get(run.instance, run.instance)
        if run.instance not in instance_names or run.planner not in planner_names:
            key = run.instance if run.instance not in instance_names else f"planner {run.planner}"
            unknown[key] = unknown.get(key, 0) + 1
            continue
        runs.append(run)
    if not runs and not unknown:
        ap.error(f"--from-runs {path}: no runs in it ({hint})")
    if unknown:
        print(f"classical.py: warning: {path}: left out {sum(unknown.values())} run(s) of instances or planners "
              f"this script does not know: {', '.join(f'{k} ({v})' for k, v in sorted(unknown.items()))}",
              file=sys.stderr)
    if not runs:
        ap.error(f"--from-runs {path}: none of its runs is of an instance and planner this script knows")
    return runs


def _median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def summarise(runs: list[Run], insts: list[Instance], planners: list[Planner]) -> dict:
    """Medians per (instance, planner), the optimal-length check and the ratios."""
    table: dict = {}
    for inst in insts:
        row = {}
        for p in planners:
            rs = [r for r in runs if r.instance == inst.name and r.planner == p.name]
            solved = [r for r in rs if r.status == "solved"]
            if not rs:
                continue
            if len(solved) == len(rs):
                row[p.name] = {"status": "solved", "seconds": _median([r.seconds for r in rs]),
                               "max_rss_mb": _median([r.max_rss_mb for r in rs]),
                               "length": solved[0].length, "cost": solved[0].cost, "states": solved[0].states,
                               "lengths": sorted({r.length for r in solved}), "runs": len(rs)}
            else:
                bad = next(r for r in rs if r.status != "solved")
                row[p.name] = {"status": bad.status, "note": bad.note, "seconds": bad.seconds, "runs": len(rs)}
        solved = {name: v for name, v in row.items() if v["status"] == "solved"}
        kind = {p.name: p.minimises for p in planners}
        costs = sorted({v["cost"] for name, v in solved.items() if kind[name] == "cost"})
        unit = all(v["cost"] == v["length"] for name, v in solved.items() if kind[name] == "cost")
        lengths = sorted({v["length"] for name, v in solved.items()
                          if kind[name] == "length" or (unit and kind[name] == "cost")})
        ratios = {}
        for a, b in RATIOS:
            if row.get(a, {}).get("status") == "solved" and row.get(b, {}).get("status") == "solved":
                ratios[f"{a} / {b}"] = round(row[a]["seconds"] / row[b]["seconds"], 3)
        table[inst.name] = {"planners": row, "optimal_costs": costs, "optimal_lengths": lengths,
                            "agree": len(costs) <= 1 and len(lengths) <= 1,
                            "ratios": ratios}
    # tamp's memory per state above its start-up footprint (the smallest RSS of any tamp run), where
    # the graph is large enough for the difference to mean something
    base = [v["max_rss_mb"] for t in table.values() for k, v in t["planners"].items()
            if k.startswith("tamp") and v["status"] == "solved"]
    if base:
        floor = min(base)
        for t in table.values():
            v = t["planners"].get("tamp dijkstra")
            if v and v["status"] == "solved" and (v.get("states") or 0) >= 50_000:
                v["bytes_per_state_above_startup"] = round((v["max_rss_mb"] - floor) * 2**20 / v["states"], 1)
    return table


def print_tables(table: dict, planners: list[Planner], repeat: int) -> None:
    from rich.console import Console
    from rich.table import Table

    console = Console(width=max(Console().width, 160))
    t = Table(title=f"wall seconds per whole process (median of {repeat}); [plan length, cost if not the length]")
    t.add_column("instance")
    for p in planners:
        t.add_column(p.name, justify="right")
    t.add_column("tamp MB", justify="right")
    t.add_column("FD MB", justify="right")
    t.add_column("tamp B/state", justify="right")
    for name, row in table.items():
        cells = []
        for p in planners:
            v = row["planners"].get(p.name)
            if v is None:
                cells.append("")
            elif v["status"] == "solved":
                cost = f"{v['cost']:g}"
                cells.append(f"{v['seconds']:.2f} [{v['length']}" + ("" if cost == str(v["length"]) else f", {cost}") + "]")
            else:
                took = v.get("seconds")
                cells.append(v["status"] + (f" {took:.0f}s" if v["status"] == "timeout" and took else ""))
        td = row["planners"].get("tamp dijkstra", {})
        fd = row["planners"].get("FD astar(blind)", {})
        cells.append(f"{td['max_rss_mb']:.0f}" if td.get("status") == "solved" else "")
        cells.append(f"{fd['max_rss_mb']:.0f}" if fd.get("status") == "solved" else "")
        cells.append(f"{td['bytes_per_state_above_startup']:.0f}" if "bytes_per_state_above_startup" in td else "")
        name_cell = name if row["agree"] else \
            f"{name} [red](disagree: costs {row['optimal_costs']}, lengths {row['optimal_lengths']})[/red]"
        t.add_row(name_cell, *cells)
    console.print(t)
    r = Table(title="ratios of medians (same run; < 1 means tamp is faster)")
    r.add_column("instance")
    for a, b in RATIOS:
        r.add_column(f"{a} / {b}", justify="right")
    for name, row in table.items():
        r.add_row(name, *[f"{row['ratios'][f'{a} / {b}']:.2f}" if f"{a} / {b}" in row["ratios"] else ""
                          for a, b in RATIOS])
    console.print(r)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=positive(int), default=3, help="runs per planner and instance (default 3)")
    ap.add_argument("--timeout", type=positive(float, "seconds", threading.TIMEOUT_MAX), default=120.0,
                    help="seconds before a run is killed (default 120)")
    ap.add_argument("--json", metavar="FILE", help="write every run, the medians and the ratios as JSON")
    size = ap.add_mutually_exclusive_group()  # --quick --large ran hanoi-13 in a 'smoke test'
    size.add_argument("--quick", action="store_true", help="small instances only (a smoke test)")
    size.add_argument("--large", action="store_true", help="add hanoi-13 and hanoi-14")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="instances to run (names as in the table)")
    ap.add_argument("--planners", nargs="+", metavar="NAME",
                    help="planners to run, by name or family (tamp, fd, pyperplan)")
    ap.add_argument("--runs", metavar="FILE", type=nonempty("a file name"),
                    help="append every run to FILE as it finishes (JSON lines)")
    ap.add_argument("--from-runs", metavar="FILE", type=nonempty("a file name"),
                    help="do not run: summarise the runs recorded in FILE")
    args = ap.parse_args(argv)
    check_output(ap, "--json", args.json)
    check_output(ap, "--runs", args.runs)
    os.environ["TAMP_RERUN"] = "off"  # tamp records a rerun file by default: not part of planning
    refuse_twice(ap, "--only", args.only or [])
    refuse_twice(ap, "--planners", args.planners or [])
    insts = instances(args.quick, args.large or bool(args.from_runs))  # recorded runs: whatever sizes they have
    if args.only:
        unknown = set(args.only) - {i.name for i in insts}
        if unknown:
            ap.error(f"unknown instance(s) {', '.join(sorted(unknown))}; choose from "
                     f"{', '.join(i.name for i in insts)} (hanoi-13/14 need --large)")
        insts = [i for i in insts if i.name in args.only]
    planners = PLANNERS
    if args.planners:
        planners = [p for p in PLANNERS if p.name in args.planners or p.family in args.planners]
        if not planners:
            ap.error(f"no planner matches {args.planners}; choose from {', '.join(p.name for p in PLANNERS)} "
                     "or a family: tamp, fd, pyperplan")
    pddl = export_all(insts) if not args.from_runs else {}
    runs: list[Run] = []
    if args.from_runs:
        runs = read_runs(ap, args.from_runs, {i.name for i in instances(False, True)}, {p.name for p in PLANNERS})
        insts = [i for i in insts if any(r.instance == i.name for r in runs)]
        if not any(r.instance == i.name and r.planner == p.name for r in runs for i in insts for p in planners):
            ap.error(f"--from-runs {args.from_runs}: no run of the instances and planners chosen "
                     "(--only, --planners, --quick)")
        args.repeat = max((sum(1 for r in runs if r.planner == p.name and r.instance == i.name)
                           for p in planners for i in insts), default=1)
    gave_up: dict[tuple[str, str], int] = {}  # (planner, family) -> smallest size that timed out
    for rep in range(0 if args.from_runs else args.repeat):
        for inst in insts:
            for p in planners:
                limit = gave_up.get((p.name, inst.family))
                if inst.family and limit is not None and inst.size >= limit:
                    runs.append(Run(p.name, inst.name, "timeout", note=f"timed out on a smaller {inst.family}"))
                    continue
                if rep and any(r.planner == p.name and r.instance == inst.name and r.status in
                               ("timeout", "skipped", "error") for r in runs):
                    continue  # once is enough to know
                run = run_one(p, inst, args.timeout, pddl[inst.name])
                runs.append(run)
                if args.runs:
                    with open(args.runs, "a") as f:
                        f.write(json.dumps(asdict(run)) + "\n")
                if run.status == "timeout" and inst.family:
                    gave_up[(p.name, inst.family)] = min(inst.size, gave_up.get((p.name, inst.family), 1 << 30))
                print(f"[{rep + 1}/{args.repeat}] {inst.name:20} {p.name:22} {run.status:8} "
                      f"{run.seconds if run.seconds is not None else '':>8} s  "
                      f"{run.max_rss_mb if run.max_rss_mb is not None else '':>7} MB  "
                      f"len {run.length if run.length is not None else '-'} {run.note}", file=sys.stderr, flush=True)
    table = summarise(runs, insts, planners)
    print_tables(table, planners, args.repeat)
    disagree = [n for n, row in table.items() if not row["agree"]]
    if disagree:
        print(f"optimal plan costs or lengths disagree on: {', '.join(disagree)}", file=sys.stderr)
    if args.json:
        write_json(args.json, {
            "benchmark": "classical", "repeat": args.repeat, "timeout": args.timeout,
            "python": platform.python_version(), "machine": platform.machine(), "cpus": os.cpu_count(),
            "runs": [asdict(r) for r in runs], "summary": table})
        print(f"wrote {args.json}", file=sys.stderr)
    return 1 if disagree else 0


if __name__ == "__main__":
    run_main(main, "; the planner running was killed, no table (the runs finished are in --runs FILE if given)")
