"""Start-up time of the ``tamp`` command: medians of N runs, beside ``python -c pass``.

The machine is shared and noisy, so the commands are interleaved (one run of
each per round) and ``python -c pass`` is measured in the same rounds: the
ratio to it says more than the absolute figure. ``tamp run river --rerun
off`` in the same rounds shows what the default recording adds, and the
"stack" row (``import numpy, networkx, yaml, lark, fcl`` as tamp makes
those imports: no cyclic GC, one OpenBLAS thread) is the floor under every
``tamp`` command that plans.

Bytecode: tamp's modules are compiled into their ``__pycache__`` first
(``compileall``), as ``pip install .`` does. Without that, an editable
install under ``PYTHONDONTWRITEBYTECODE=1`` (set in some sandboxes and CI)
compiles every tamp module again on every run, about 0.13 s that a user's
install never pays; Python reads the compiled files even with that
variable set.

    python benchmarks/startup.py [--repeat 10] [--json FILE]
    python benchmarks/startup.py --python X/bin/python           # the tamp installed in venv X, as a user has it
    python benchmarks/startup.py --breakdown [--repeat 10]   # where 'tamp run' on the river spends its time

``--breakdown`` runs the stages of ``tamp run`` one by one in a fresh
process each round (as the command does, the recording's writer started
first, no cyclic GC, one OpenBLAS thread) with ``-X importtime``, and gives
medians per stage: imports by
package (self time, as importtime reports it), load, ground and the first
graph, search, the motions, the check, and the wait for the recording's
writer at the end; "python start" is ``python -c pass`` and "exit" the
rest of the whole command's wall time, both from the same rounds.

``--python X/bin/python`` times the commands with another interpreter and
the tamp installed there (``python3.11 -m venv X && X/bin/pip install .``,
as the README says: tamp's own dependencies only, no editable-install
finder, bytecode written by pip), not this checkout's; every row, ``python
-c pass`` and the stack's included, uses that interpreter.
"""

from __future__ import annotations

from benchcli import check_output, nonempty, positive, run_main, write_json  # first: signal handlers (sibling)

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parent.parent
RIVER = [str(ROOT / "domains/river.yaml"), str(ROOT / "problems/default.yaml")]
TAMP = [sys.executable, "-m", "tamp.cli"]

# the stack's imports as tamp makes them (no cyclic GC, one OpenBLAS thread: see tamp.cli.main): its floor
STACK = "import gc; gc.disable(); import numpy, networkx, yaml, lark, fcl"


def commands(python: str = sys.executable) -> list[tuple[str, list[str], float | None]]:
    """(label, argv, target in seconds from issue 9, or None), each run with ``python``."""
    tamp = [python, "-m", "tamp.cli"]
    return [
        ("python -c pass", [python, "-c", "pass"], None),
        ("stack imports (the floor)", [python, "-c", STACK], None),
        ("tamp --version", tamp + ["--version"], 0.15),
        ("tamp --help", tamp + ["--help"], 0.15),
        ("tamp validate river", tamp + ["validate", *RIVER], 0.35),
        ("tamp run river", tamp + ["run", *RIVER], 0.45),
        ("tamp run river --rerun off", tamp + ["run", *RIVER, "--rerun", "off"], None),
        ("tamp run river --task-only", tamp + ["run", *RIVER, "--task-only"], None),
    ]


def compile_bytecode() -> str:
    """tamp's bytecode in its ``__pycache__``, as an installed package has it (see the module's docstring)."""
    import compileall

    if not compileall.compile_dir(str(ROOT / "tamp"), quiet=1):
        sys.exit("compiling tamp's bytecode failed")
    return "bytecode: tamp/ compiled into __pycache__ first (compileall), as 'pip install .' does"


def as_tamp_env() -> dict[str, str]:
    """The environment as ``tamp`` makes it for itself before numpy loads (one OpenBLAS thread unless chosen):
    for the stack's row and the breakdown's stages, which do not run tamp's ``main``."""
    from tamp.cli import BLAS_THREADS

    env = dict(os.environ)
    if not any(env.get(name) for name in BLAS_THREADS):
        env["OPENBLAS_NUM_THREADS"] = "1"
    return env


def time_once(argv: list[str], cwd: str | Path = ROOT, checkout: bool = True) -> float:
    """Wall time of one run, from fork to exit; a failure stops the benchmark.

    The stack's row gets the environment tamp makes for itself; every other
    command runs in this one. ``cwd``: where the default recording's
    ``logs/`` goes (``measure`` gives a scratch folder); this checkout's tamp
    is imported from any folder (``checkout``; else the interpreter's own tamp).
    """
    env = as_tamp_env() if argv[-1] == STACK else dict(os.environ)
    if checkout:
        env["PYTHONPATH"] = os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))
    t = time.perf_counter()
    proc = subprocess.run(argv, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t
    if proc.returncode != 0:
        sys.exit(f"{' '.join(argv)} failed ({proc.returncode}): {proc.stderr.decode()[-500:]}")
    return dt


def measure(repeat: int, python: str | None = None) -> dict[str, list[float]]:
    """Each command once per round; run in a scratch folder, so the default recordings leave no files behind.

    ``python``: another interpreter, with its own installed tamp (see the module's docstring)."""
    import tempfile

    rows = commands(python or sys.executable)
    times: dict[str, list[float]] = {label: [] for label, _, _ in rows}
    with tempfile.TemporaryDirectory() as scratch:
        for label, argv, _ in rows:  # warm the file cache once, untimed
            time_once(argv, scratch, python is None)
        for _ in range(repeat):
            for label, argv, _ in rows:
                times[label].append(time_once(argv, scratch, python is None))
    return times


def installed_tamp(ap: argparse.ArgumentParser, python: str) -> str:
    """Where ``python`` imports tamp from, run from a folder outside this checkout: what ``--python`` measures.

    Checked before any timing: a path that is not there, a folder, a file that cannot be run, an interpreter
    without tamp (or the stack tamp imports) installed is argparse's usage error (exit 2), one line with a hint.
    """
    import shutil
    import tempfile

    exe = python if os.sep in python else (shutil.which(python) or python)  # a bare name: found on PATH, as run
    venv = f"a venv's bin/python with tamp installed: python3.11 -m venv X && X/bin/pip install {ROOT}"
    if not os.path.lexists(exe):
        ap.error(f"--python {python}: no such file (give {venv})")
    if os.path.isdir(exe):
        ap.error(f"--python {python}: is a directory, not an interpreter (give {venv})")
    if not os.access(exe, os.X_OK):
        ap.error(f"--python {python}: not an executable file (give {venv})")
    with tempfile.TemporaryDirectory() as scratch:
        try:
            proc = subprocess.run([exe, "-c", "import tamp.cli, numpy, networkx, yaml, lark, fcl; print(tamp.__file__)"],
                                  cwd=scratch, capture_output=True, text=True, timeout=120)
        except (OSError, subprocess.TimeoutExpired) as e:
            ap.error(f"--python {python}: cannot run it ({getattr(e, 'strerror', None) or e}; give {venv})")
    where = proc.stdout.strip().splitlines()[-1:] or [""]
    if proc.returncode != 0:
        why = (proc.stderr.strip().splitlines() or [f"exit {proc.returncode}"])[-1]
        ap.error(f"--python {python}: cannot import tamp and its stack ({why}); "
                 f"install tamp there: {exe} -m pip install {ROOT}")
    if not where[0].endswith(".py"):
        ap.error(f"--python {python}: printed no tamp module path: not a Python interpreter? (give {venv})")
    return where[0]


STAGES = r"""
import gc, json, sys, time
t0 = time.perf_counter()
gc.disable()  # as tamp's main
from tamp.record import start_writer
writer = start_writer(None)  # as tamp run: first thing
from tamp.lang.load import load
from tamp.record import open_recorder
from tamp.refine.check import check_solution
from tamp.refine.loop import Refiner
from tamp.refine.scene import load_with_scene
from tamp.refine.solution import solution_json
from tamp.task.solve import TaskPlanner
t1 = time.perf_counter()
domain, problem = load(sys.argv[1], sys.argv[2])
scene = load_with_scene(domain, problem)
t2 = time.perf_counter()
recorder = open_recorder(f"save={sys.argv[3]}", domain=domain, problem=problem, scene=scene, writer=writer)
tp = TaskPlanner(domain, problem)
t3 = time.perf_counter()
ref = Refiner(tp, scene, scene.planner, recorder).run()
t4 = time.perf_counter()
search = ref.solution.seconds["search"] + ref.solution.seconds["validate"] + ref.solution.seconds["graph"]
data = solution_json(domain, problem, scene, ref)
assert check_solution(domain, problem, scene, data)
t5 = time.perf_counter()
recorder.close()
t6 = time.perf_counter()
writer.close()
t7 = time.perf_counter()
print(json.dumps({"imports (all)": t1 - t0, "load": t2 - t1, "ground": t3 - t2, "search": search,
                  "motion": t4 - t3 - search, "check": t5 - t4, "recording: wait for the file": t6 - t5,
                  "recording: writer exit": t7 - t6, "in-process total": t7 - t0}))
"""


def breakdown(repeat: int) -> dict:
    """Medians per stage of ``tamp run`` on the river, imports by package; see the module's docstring."""
    import re
    import tempfile

    stages: dict[str, list[float]] = {}
    packages: dict[str, list[float]] = {}
    wall, base = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeat + 1):
            base.append(time_once([sys.executable, "-c", "pass"]))
            wall.append(time_once(TAMP + ["run", *RIVER, "--rerun", f"save={tmp}/w{r}.rrd"]))
            proc = subprocess.run([sys.executable, "-X", "importtime", "-c", STAGES, *RIVER, f"{tmp}/b{r}.rrd"],
                                  cwd=ROOT, capture_output=True, text=True, env=as_tamp_env())
            if proc.returncode != 0:
                sys.exit(f"the stages failed: {proc.stderr[-800:]}")
            if r == 0:  # warm-up
                base.pop(), wall.pop()
                continue
            for k, v in json.loads(proc.stdout.splitlines()[-1]).items():
                stages.setdefault(k, []).append(v)
            per: dict[str, float] = {}
            for m in re.finditer(r"import time:\s+(\d+) \|\s+\d+ \|\s+(\S+)", proc.stderr):
                name = m.group(2).split(".")
                top = ".".join(name[:2]) if name[0] == "tamp" else name[0]
                per[top] = per.get(top, 0.0) + int(m.group(1)) / 1e6
            for k, v in per.items():
                packages.setdefault(k, []).append(v)
    med = {k: statistics.median(v) for k, v in stages.items()}
    pkg = {k: statistics.median(v + [0.0] * (repeat - len(v))) for k, v in packages.items()}
    out = {"python start": statistics.median(base), "tamp run (whole command)": statistics.median(wall),
           "stages": med, "imports by package": dict(sorted(pkg.items(), key=lambda kv: -kv[1]))}
    print(f"{'tamp run river, medians of ' + str(repeat):<44} {'s':>7}")
    print(f"{'python start (python -c pass)':<44} {out['python start']:>7.3f}")
    for k, v in med.items():
        print(f"{k:<44} {v:>7.3f}")
    print(f"{'tamp run, the whole command':<44} {out['tamp run (whole command)']:>7.3f}")
    print("imports by package (self time, medians; the writer's own imports run in the child):")
    for k, v in list(out["imports by package"].items())[:12]:
        print(f"  {k:<42} {v:>7.3f}")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=positive(int), default=10, help="rounds, each command once per round (default %(default)s)")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    ap.add_argument("--breakdown", action="store_true", help="where 'tamp run' on the river spends its time")
    ap.add_argument("--python", metavar="PYTHON", type=nonempty("an interpreter, e.g. X/bin/python"),
                    help="time the tamp installed for this interpreter (a venv's "
                    "bin/python, 'pip install .' as the README says) instead of this checkout's")
    args = ap.parse_args()
    check_output(ap, "--json", args.json)
    if args.python and args.breakdown:
        ap.error("--breakdown runs this checkout's stages: no --python with it")
    if args.python:
        tamp_from = installed_tamp(ap, args.python)
        print(f"interpreter: {args.python}; tamp from {tamp_from} (bytecode as installed)")
    else:
        print(compile_bytecode())
    if args.breakdown:
        out = breakdown(args.repeat)
        if args.json:
            write_json(args.json, {"repeat": args.repeat, "bytecode": "compiled first", "breakdown": out})
        return
    times = measure(args.repeat, args.python)
    base = statistics.median(times["python -c pass"])
    rows = []
    print(f"{'command':<30} {'median s':>9} {'min s':>7} {'x pass':>7} {'target s':>9}")
    for label, _, target in commands():
        med = statistics.median(times[label])
        rows.append({"command": label, "median": med, "min": min(times[label]), "ratio": med / base,
                     "target": target, "runs": times[label]})
        t = f"{target:.2f}" if target else "-"
        print(f"{label:<30} {med:>9.3f} {min(times[label]):>7.3f} {med / base:>7.1f} {t:>9}")
    if args.json:
        where = {"python": args.python, "tamp": tamp_from, "bytecode": "as installed"} \
            if args.python else {"python": sys.executable, "tamp": str(ROOT / "tamp"), "bytecode": "compiled first"}
        write_json(args.json, {"repeat": args.repeat, **where, "load": os.getloadavg(), "rows": rows})


if __name__ == "__main__":
    # the rounds are interleaved: a partial set of them would mislead
    run_main(main, "; no figures (every command needs the same rounds)")
