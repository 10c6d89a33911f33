"""The ``tamp`` command: run, check, validate, graph.

Exit codes: 0 solved / valid, 1 unsolvable or not refinable (or, for
``check``, a violation), 2 bad input or a limit hit (one
``tamp: error: FILE:LINE:COL: message (hint)`` line per error on stderr,
never a traceback), 3 an internal error, 130 interrupted (143: by a SIGTERM).
"""

from __future__ import annotations

import sys

if __name__ == "__main__":  # python -m tamp.cli: the console script's early signal handlers first (tamp.entry)
    import tamp.entry

from tamp.interrupt import TampInterruption, flush_std, std_streams  # signal and sys only: before the try below

_SigintSeen = TampInterruption  # the command's interruption (shared with tamp.entry, the console script)

if sys.unraisablehook is sys.__unraisablehook__:  # not when a caller installed its own
    sys.unraisablehook = _SigintSeen.unraisable

try:  # Ctrl-C while starting: the one line it gives later, not a traceback
    import argparse
    import contextlib
    import json
    import logging
    import os
    from pathlib import Path
    from typing import TYPE_CHECKING

    from tamp import __version__
    from tamp.errors import ErrorList, TampError
    from tamp.words import plural
except KeyboardInterrupt:  # imported by a caller of its own (tamp.entry says it for the console script)
    raise SystemExit(_SigintSeen.say("--json" in sys.argv[1:])) from None

DEFAULT_MAX_STATES = 1_000_000  # as tamp.task.graph's (a test checks): not imported, for start-up time
DEFAULT_MAX_BINDINGS = 1_000_000  # as tamp.task.ground's
DEFAULT_MAX_TRANSITIONS = 10_000_000  # as tamp.task.graph's

if TYPE_CHECKING:  # the heavy modules are imported by the commands that need them (start-up time)
    from tamp.task.solve import TaskSolution


class CheckFailed(RuntimeError):
    """A refined solution failed the independent checker: a bug in tamp."""

EPILOG = """\
examples:
  tamp run domains/river.yaml problems/default.yaml
  tamp run domains/river.yaml problems/default.yaml --planner rrt-star --seed 3 --out river.json
  tamp check domains/river.yaml problems/default.yaml river.json
  tamp run domains/hanoi.yaml problems/hanoi-4.yaml --search astar --heuristic hmax --json
  tamp validate domains/missionaries.yaml problems/missionaries-3-3.yaml
  tamp graph domains/river.yaml problems/default.yaml --format dot -o river.dot
  tamp run domains/river.yaml problems/default.yaml --rerun save=river.rrd --out river.json
  tamp replay domains/river.yaml problems/default.yaml river.json --rerun spawn
  tamp plot domains/river.yaml problems/default.yaml -o river.png

exit codes: 0 solved or valid, 1 no plan exists or none could be refined into motions,
2 bad input or a limit was hit, 3 an internal error (a plan failed the independent
validator or checker: please report it), 130 interrupted (Ctrl-C), 143 terminated (SIGTERM).
The language is documented in docs/language.md."""


def _whole(text: str, plain: str | None = None) -> int:
    """An option's whole number (``plain``: the text with separators taken out); one too long to be a count or
    a seed is said in a line, not echoed whole."""
    if len(text) > 40:
        digits = (plain or text).lstrip("+-")
        what = f"a number of {len(digits):,} digits" if digits.isdigit() else f"{len(text):,} characters"
        raise argparse.ArgumentTypeError(f"expected a whole number of at most 40 characters, got {what} "
                                         f"({text[:12]}...)")
    try:
        return int(text if plain is None else plain)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def _positive(text: str) -> int:
    v = _whole(text, text.replace("_", "").replace(",", ""))
    if v < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return v


def build_parser(command: str | None = "*") -> argparse.ArgumentParser:
    """The parser; the registries are imported only for ``command`` ("*": every command), not for --version."""
    SEARCHES, HEURISTICS, PLANNER_NAMES, FORMATS = _registries(command)
    p = _Parser(
        prog="tamp", formatter_class=argparse.RawDescriptionHelpFormatter, epilog=EPILOG,
        description="Task-and-motion planning from declarative YAML puzzles: ground a PDDL-style domain, "
                    "build the reachable safe state graph, search it, and print the plan.")
    p.add_argument("--version", action="version", version=f"tamp {__version__}")
    p.add_argument("-v", "--verbose", action="count", default=0, help="log each stage to stderr (-vv: debug)")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action=_VerboseAfter, default=argparse.SUPPRESS,
                        help="log each stage to stderr (-vv: debug)")

    run = sub.add_parser("run", help="solve a problem and print the plan", parents=[common],
                         description="Solve PROBLEM in DOMAIN: print the numbered plan, the state after each "
                                     "step and the total cost. With a scene in the problem, refine every step "
                                     "into arm motions (backtracking to other task plans when geometry says "
                                     "no), check the trajectory independently and print one line per motion.",
                         epilog="exit codes: 0 solved, 1 no plan exists or none could be refined into motions, "
                                "2 bad input or a limit was hit (--max-states, --max-transitions, the scene's "
                                "time-limit), 3 internal error, 130 interrupted.",
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    _files(run)
    run.add_argument("--search", default="dijkstra", choices=list(SEARCHES),
                     help="; ".join(f"{s.name}: {s.description}" for s in SEARCHES.values())
                     + " (default: %(default)s)")
    run.add_argument("--heuristic", default=None, choices=list(HEURISTICS),
                     help="for the searches that use one (" + ", ".join(
                         name for name, spec in SEARCHES.items() if spec.uses_heuristic) + "); " + "; ".join(
                         f"{h.name}: {h.description}{'' if h.admissible else ' (not admissible)'}"
                         for h in HEURISTICS.values()) + " (default: hmax)")
    run.add_argument("--json", action="store_true", help="print one JSON object on stdout instead of text")
    run.add_argument("--planner", choices=list(PLANNER_NAMES), default=None,
                     help="motion planner, overriding the scene's (default: the scene's, else rrt-connect)")
    run.add_argument("--seed", type=_seed, default=None, metavar="N",
                     help="seed of every motion's generator, overriding the scene's (default: the scene's, else 0)")
    run.add_argument("--task-only", action="store_true", help="plan at the task level only, even with a scene")
    run.add_argument("--out", metavar="FILE", type=_not_empty,
                     help="write the whole solution (task plan, motions, scene edits) as JSON, for 'tamp check' "
                          "('-': on stdout, and the report on stderr)")
    _max_states(run)
    _recording_flags(run, plot=True)

    chk = sub.add_parser("check", help="check a saved solution independently", parents=[common],
                         description="Check SOLUTION (written by 'tamp run --out') against DOMAIN and PROBLEM: "
                                     "the task plan with the task validator; the trajectory continuous from the "
                                     "start, inside the joint limits and, re-sampled at a quarter of the planner's "
                                     "resolution, collision-free with every object where the plan put it (with "
                                     "geometry of its own, not the planner's).",
                         epilog="exit codes: 0 valid, 1 a violation (the first one is named), 2 bad input.")
    _files(chk)
    chk.add_argument("solution", metavar="SOLUTION", help="solution file (JSON from 'tamp run --out')")

    val = sub.add_parser("validate", help="check a domain (and a problem) without solving", parents=[common],
                         description="Load and check DOMAIN and, if given, PROBLEM (and ground it); report every "
                                     "error found.", epilog="exit codes: 0 valid, 2 errors (one line each on stderr).")
    val.add_argument("domain", metavar="DOMAIN", help="domain file (YAML or PDDL)")
    val.add_argument("problem", metavar="PROBLEM", nargs="?", help="problem file (YAML or PDDL)")
    _max_bindings(val)

    ex = sub.add_parser("explain", help="say why a problem has no plan, and what would give it one", parents=[common],
                        description="Explain PROBLEM: for each goal fact whether it is reachable and why not; the "
                                    "smallest sets of safety constraints whose removal gives a plan (with where "
                                    "that plan breaks them), else the goal facts to drop; dead ends. For a "
                                    "solvable problem: what pruned the graph, actions that never apply, and with a "
                                    "scene the geometric failures of refinement by cause.",
                        epilog="exit codes: 0 explained, 2 bad input or a limit was hit.")
    _files(ex)
    ex.add_argument("--json", action="store_true", help="print the explanation as one JSON object")
    ex.add_argument("--max-lift", type=_positive, default=None, metavar="N",
                    help="try sets of up to N constraints or goal facts taken away together (default 2)")
    _max_states(ex)

    gr = sub.add_parser("graph", help="export the reachable safe state graph", parents=[common],
                        description="Write the state graph: nodes are safe reachable states (label, init, goal), "
                                    "edges are grounded actions (action, cost).",
                        epilog="exit codes: 0 written, 2 bad input or a limit was hit.")
    _files(gr)
    gr.add_argument("--format", default="dot", choices=list(FORMATS), help="output format (default: %(default)s)")
    gr.add_argument("-o", "--output", metavar="FILE", type=_not_empty, help="write to FILE instead of stdout ('-': stdout)")
    _max_states(gr)
    _bench_parser(sub, common)
    _replay_and_plot_parsers(sub, common, PLANNER_NAMES)
    _convert_parser(sub, common)
    return p


class _VerboseAfter(argparse.Action):
    """-v after the sub-command, counted apart (``verbose_after``) and added to the top's -v once parsed: argparse
    copies the sub-command's namespace over the top's, so a count into ``verbose`` replaced it ('tamp -v run
    ... -v' was -v, not -vv)."""

    def __init__(self, option_strings, dest, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        namespace.verbose_after = getattr(namespace, "verbose_after", 0) + 1


class _Parser(argparse.ArgumentParser):
    """argparse's parser; with --json on the command line, a usage error is a JSON error object on stdout too."""

    json_errors = False
    command: str | None = None  # the sub-command named on the command line, once known

    def error(self, message: str):
        """``tamp: error: MESSAGE (see 'tamp run --help')`` below the sub-command's usage, as every other error
        says ``tamp: error:`` (argparse's own was ``tamp run: error: ...``); exit 2."""
        sub = self._sub_command_parser()
        if sub is not None and message.startswith("unrecognized arguments"):
            sub.error(message)  # argparse finds extras at the top: its usage and help are the sub-command's
        error = TampError(message, f"see '{self.prog} --help'")
        if _Parser.json_errors:
            print(json.dumps(error_json([error]), indent=1))
        self.print_usage(sys.stderr)
        self.exit(2, f"tamp: error: {error.render()}\n")

    def _print_message(self, message: str, file=None) -> None:
        """argparse's, without dropping a write that fails: --help or --version into a full disk exited 0.
        The error goes to main, which says it as any unwritable output; a reader that has gone is let go."""
        if message:
            try:
                (file or sys.stderr).write(message)
            except BrokenPipeError:  # piped into head: the reader has what it wanted
                pass

    def _sub_command_parser(self) -> "argparse.ArgumentParser | None":
        if self._subparsers is None or _Parser.command not in COMMANDS:
            return None
        for action in self._subparsers._group_actions:
            if isinstance(action, argparse._SubParsersAction):
                return action.choices.get(_Parser.command)
        return None


def _registries(command: str | None) -> tuple[dict, dict, dict, dict]:
    """Searches, heuristics, planners, graph formats: empty unless ``command`` lists them (they import numpy)."""
    if command not in ("*", "run", "graph", "plot"):
        return {}, {}, {}, {}
    from tamp.motion.planners import PLANNERS
    from tamp.task.export import FORMATS
    from tamp.task.heuristics import HEURISTICS
    from tamp.task.search import SEARCHES

    return SEARCHES, HEURISTICS, PLANNERS, FORMATS


def _command_of(argv: list[str]) -> str | None:
    """The sub-command named in ``argv`` (the first word that is no option), before parsing."""
    for a in argv:
        if a == "--":
            return None
        if not a.startswith("-"):
            return a if a in COMMANDS else "*"
    return None


TOP_OPTIONS = frozenset({"-h", "--help", "--version", "-v", "-vv", "-vvv", "--verbose"})  # tamp's own, before a command


def _misplaced_option(argv: list[str]) -> tuple[str, str] | None:
    """(option, command) when a sub-command's option comes before the sub-command ('tamp --json run ...').

    argparse says 'unrecognized arguments: --json' for it (and, for an option with a value, takes the value
    for the command: 'invalid choice: 3'), which points away from the fix."""
    for i, a in enumerate(argv):
        if a == "--":
            return None
        if a in COMMANDS:
            for b in argv[:i]:
                if b.startswith("-") and b.split("=", 1)[0] not in TOP_OPTIONS:
                    return b.split("=", 1)[0], a
            return None
    return None


def _not_empty(text: str) -> str:
    """A path or an address given as '' (an unset shell variable, "$OUT") meant the default silently: the
    current folder for convert's -o, a local run for --cluster."""
    if not text.strip():
        raise argparse.ArgumentTypeError("got an empty string (an unset shell variable?): give a value or leave the option out")
    return text


def _seed(text: str) -> int:
    v = _whole(text)
    if v < 0:
        raise argparse.ArgumentTypeError("must be 0 or more")
    return v


def _files(p: argparse.ArgumentParser) -> None:
    p.add_argument("domain", metavar="DOMAIN", help="domain file (YAML or PDDL)")
    p.add_argument("problem", metavar="PROBLEM", help="problem file (YAML or PDDL)")


def _max_states(p: argparse.ArgumentParser) -> None:
    p.add_argument("--max-states", type=_positive, default=DEFAULT_MAX_STATES, metavar="N",
                   help="stop with an error if the graph would exceed N states (default: %(default)s)")
    p.add_argument("--max-transitions", type=_positive, default=DEFAULT_MAX_TRANSITIONS, metavar="N",
                   help="stop with an error if the graph would exceed N transitions (default: %(default)s)")
    _max_bindings(p)


def _max_bindings(p: argparse.ArgumentParser) -> None:
    p.add_argument("--max-bindings", type=_positive, default=DEFAULT_MAX_BINDINGS, metavar="N",
                   help="stop with an error if grounding would try more than N parameter bindings "
                        "(default: %(default)s)")


# ------------------------------------------------------------------ commands


def _load(args):
    """Domain, problem and scene, with the skills checked: every error of the files at once."""
    from tamp.errors import ErrorList
    from tamp.lang.load import load, with_scene_errors
    from tamp.refine.scene import load_with_scene

    try:
        domain, problem = load(args.domain, args.problem, command=args.command)
    except ErrorList as e:
        raise with_scene_errors(e) from None
    return domain, problem, load_with_scene(domain, problem)


def _cmd_run(args) -> int:
    if args.out == "-" and args.json:
        raise TampError("--out - and --json would both write to stdout", "drop one, or give --out a FILE")
    domain, problem, scene = _load(args)
    if args.plot:
        _plot_ready(args.plot, args)
    with _recording(_open_recorder(args, domain, problem, scene)) as recorder:
        return _cmd_run_recorded(args, domain, problem, scene, recorder)


def _cmd_run_recorded(args, domain, problem, scene, recorder) -> int:
    from tamp.task.search import SEARCHES
    from tamp.task.solve import solve_task

    log = logging.getLogger("tamp")
    if args.heuristic and not SEARCHES[args.search].uses_heuristic:
        users = " or ".join(name for name, spec in SEARCHES.items() if spec.uses_heuristic)
        log.warning("--heuristic %s is ignored: %s uses no heuristic (use --search %s)", args.heuristic, args.search,
                    users)
    if scene is None or args.task_only:
        for flag in ("planner", "seed", "out", "plot"):
            if getattr(args, flag) is not None:
                log.warning("--%s is ignored: %s%s", flag, "--task-only plans no motion" if scene is not None
                            else "the problem has no scene, so no motion is planned",
                            " (the task-level solution: --json)" if flag == "out" else "")
        sol = solve_task(domain, problem, args.search, args.heuristic or "hmax", args.max_states, args.max_bindings,
                         args.max_transitions)
        recorder.task_solved(sol)
        if args.json:
            print(json.dumps(_solution_json(domain.name, problem.name, sol, args), indent=1))
        else:
            _print_solution(domain.name, problem.name, sol)
        return 0 if sol else 1
    return _run_scene(args, domain, problem, scene, recorder)


def _run_scene(args, domain, problem, scene, recorder=None) -> int:
    import contextlib
    from dataclasses import replace

    from tamp.outcome import Status
    from tamp.refine.check import check_solution
    from tamp.refine.loop import Refiner
    from tamp.refine.solution import solution_json
    from tamp.task.solve import TaskPlanner

    settings = scene.planner
    if args.planner is not None and args.planner != settings.name:
        settings = replace(settings, name=args.planner, params=())  # the scene's params belong to its planner
    if args.seed is not None:
        settings = replace(settings, seed=args.seed)
    tp = _timed_planner(TaskPlanner)(domain, problem, args.search, args.heuristic or "hmax", args.max_states,
                                     args.max_bindings, args.max_transitions)
    keeper = _tree_keeper(args)
    ref = Refiner(tp, scene, settings, _tee(recorder, keeper)).run()
    data = solution_json(domain, problem, scene, ref)
    if ref:
        verdict = check_solution(domain, problem, scene, data)
        if not verdict:
            raise CheckFailed(f"the refined solution failed the independent check: {verdict.violation.message}")
        ref.trajectory_checked = verdict
        logging.getLogger("tamp").debug("independent check: %s", verdict.message)
    if args.out:
        _write_json(args.out, solution_json(domain, problem, scene, ref, with_time=False), args)
    # with --out -, stdout is the solution alone (for 'tamp check ... -'): the report goes to stderr
    with contextlib.redirect_stdout(sys.stderr) if args.out == "-" else contextlib.nullcontext():
        _report_run(args, domain, problem, tp, ref, data, settings)
    if getattr(args, "plot", None):
        _plot_run(args, scene, ref, keeper)
    if ref.status is Status.INTERRUPTED:
        print(_SigintSeen.line(), file=sys.stderr)  # as everywhere else Ctrl-C lands
        return _SigintSeen.code()
    if ref.status is Status.TIME_BUDGET:
        return 2  # a limit was hit, as with --max-states
    return 0 if ref else 1


def _timed_planner(base):
    """``base`` (TaskPlanner) that adds up the search and validation time of every task plan it gives, for the
    JSON's ``seconds`` of a run with a scene (the refinement searches once per task plan tried)."""

    class Timed(base):
        def __init__(self, *args, **kwargs) -> None:
            super().__init__(*args, **kwargs)
            self.searched = {"search": 0.0, "validate": 0.0}

        def plan(self, excluded=frozenset()):
            sol = super().plan(excluded)
            for k in self.searched:
                self.searched[k] += sol.seconds[k]
            return sol

        def seconds_spent(self) -> dict[str, float]:
            return {"ground": self.seconds["ground"], "graph": self.graph.seconds, **self.searched}

    return Timed


def _task_json(dname: str, pname: str, tp, status: str) -> dict:
    """The task-level fields of ``run --json`` (docs/language.md §9) for a run with a scene, also when no plan
    refined: the graph the searches built, the search and its heuristic, the time of every search."""
    from tamp.task.search import SEARCHES

    sg = tp.graph
    return {"status": status, "domain": dname, "problem": pname, "search": tp.search_name,
            "heuristic": tp.heuristic if SEARCHES[tp.search_name].uses_heuristic else None,
            "plan": [], "cost": None, "states": sg.num_states, "edges": sg.num_edges, "goal_states": len(sg.goals),
            "pruned_transitions": dict(sg.pruned), "trace": [],
            "seconds": {k: round(v, 6) for k, v in tp.seconds_spent().items()}}


def _report_run(args, domain, problem, tp, ref, data, settings) -> None:
    from tamp.outcome import Status
    from tamp.refine import report
    from tamp.task.search import SEARCHES

    search = tp.search_name + (f" + {tp.heuristic}" if SEARCHES[tp.search_name].uses_heuristic else "")
    if args.json:
        out = _task_json(domain.name, problem.name, tp, data["status"])
        if ref.solution:  # its plan and trace; the seconds stay those of every task plan's search
            out.update({k: v for k, v in _solution_json(domain.name, problem.name, ref.solution, args).items()
                        if k != "seconds"})
        out.update(data)
        print(json.dumps(out, indent=1))
    else:
        sg = tp.graph
        _print_graph_line(domain.name, problem.name, sg)
        for a in ref.attempts:
            print("\n".join(report.attempt_lines(a, search)))
        if ref.solution:
            print()
            _print_plan(ref.solution)
            if ref.motions:
                print(f"\nMotions ({settings.name}, seed {settings.seed}):")
                print("\n".join(report.motion_lines(ref.motions)))
            else:
                print("\nMotions: none (no step of the plan binds a skill)")
            print(report.totals_line(ref))
            v = ref.trajectory_checked
            print(f"Checked independently: {v.message}")
        else:
            print("\n".join(report.failure_lines(ref)))
            if ref.status in (Status.UNSOLVABLE, Status.INFEASIBLE):
                print(_explain_hint(domain, problem))


def _inputs(args) -> list[str]:
    """The files the command reads (standard input aside): no output may name one of them."""
    return [p for p in (getattr(args, k, None) for k in ("domain", "problem", "solution")) if p and p != "-"]


def _refuse_inputs(path: str, args, flag: str = "--out FILE") -> None:
    """One output named only as the command runs (``convert``'s files), checked as ``_refuse_clashing_outputs``
    checks those known from the arguments."""
    from tamp.outfiles import refuse_clashes

    refuse_clashes([(flag, path)], _inputs(args))


# the output files each command writes: (flag, the attribute of args holding the path)
OUTPUT_FLAGS = {"run": [("--out", "out"), ("--plot", "plot"), ("--rerun save=", "rerun")],
                "replay": [("--rerun save=", "rerun")],
                "plot": [("-o", "output")],
                "graph": [("-o", "output")],
                "bench": [("--json", "json_file"), ("--csv", "csv"), ("--plot", "plot")]}


def _outputs(args) -> list[tuple[str, str]]:
    """The files the command will write, as (flag, path): ``--rerun save=`` (or ``$TAMP_RERUN``'s) included."""
    out = []
    for flag, attr in OUTPUT_FLAGS.get(args.command, []):
        path = getattr(args, attr, None)
        if attr == "rerun":
            mode = path if path is not None else os.environ.get("TAMP_RERUN") or ""
            path = mode[5:] if mode.startswith("save=") else None
        if path and path != "-":
            out.append((flag, path))
    return out


def _refuse_clashing_outputs(args) -> None:
    """Before any work: every output can name a file, none is an input, no two name one file (also through a
    symlink or a hard link), checked every one against every other."""
    from tamp.outfiles import check_path, refuse_clashes

    refuse_clashes(_outputs(args), _inputs(args))
    if args.command == "convert":
        check_path(args.output, "-o DIR", "directory")


def _write_json(path: str, data: dict, args) -> None:
    from tamp.outfiles import write_atomic

    if path == "-":
        sys.stdout.write(json.dumps(data, indent=1) + "\n")
        sys.stdout.flush()
        return
    try:  # the path was checked against the inputs and the other outputs before any work (main)
        write_atomic(path, json.dumps(data, indent=1) + "\n")
    except OSError as e:
        raise TampError(f"{path}: cannot write: {e.strerror or e}", "choose another --out FILE") from None
    logging.getLogger("tamp").info("wrote the solution to %s", path)


def _cmd_check(args) -> int:
    from tamp.refine.check import check_solution, load_solution

    domain, problem, scene = _load(args)
    if scene is None:
        raise TampError(f"{args.problem}: the problem has no scene, so there is no trajectory to check",
                        "check a solution of a problem with a 'scene:' section")
    data = load_solution(args.solution)
    verdict = check_solution(domain, problem, scene, data, args.solution)
    if verdict:
        print(verdict.message)
        return 0
    if verdict.violation.kind == "header":  # a solution of another puzzle, or no solution: the inputs, not a plan
        raise TampError(f"{args.solution}: {verdict.violation.message}",
                        "check a solved run's --out against the domain and problem it was made with")
    print(f"invalid: {verdict.violation.message}")
    return 1


def _solution_json(dname: str, pname: str, sol: TaskSolution, args) -> dict:
    from tamp.refine.records import json_number

    sg = sol.graph
    out = {
        "status": sol.status.value,
        "domain": dname,
        "problem": pname,
        "search": sol.result.search,
        "heuristic": sol.result.heuristic,
        "plan": [{"action": s.action, "args": list(s.args), "cost": json_number(s.cost)} for s in sol.steps],
        "cost": json_number(sol.cost) if sol else None,
        "states": sg.num_states,
        "edges": sg.num_edges,
        "goal_states": len(sg.goals),
        "pruned_transitions": dict(sg.pruned),
        "trace": [_state_json(sg, n) for n in sol.result.states],
        "seconds": {k: round(v, 6) for k, v in sol.seconds.items()},
    }
    if not sol:
        out["reason"] = sol.result.reason
    return out


def _state_json(sg, node: int) -> dict:
    """A state as data: true facts ``{predicate, args}`` and values ``{function, args, value}`` (text: describe)."""
    from tamp.task.ground import fmt_atom

    facts = sorted(sg.true_facts(node), key=fmt_atom)
    values = sg.values(node)
    return {"facts": [{"predicate": f[0], "args": list(f[1:])} for f in facts],
            "values": [{"function": v[0], "args": list(v[1:]), "value": int(values[j])}
                       for j, v in enumerate(sg.task.variables)]}


def _print_graph_line(dname: str, pname: str, sg) -> None:
    pruned = ""
    if sg.pruned:
        pruned = "; unsafe transitions pruned: " + ", ".join(f"{k} {v}" for k, v in sorted(sg.pruned.items()))
    partial = "" if getattr(sg, "complete", True) else " (the part of the graph the search built)"
    print(f"{dname} / {pname}: {plural(sg.num_states, 'safe state')}, {plural(sg.num_edges, 'transition')}, "
          f"{plural(len(sg.goals), 'goal state')}{pruned}{partial}")


def _print_solution(dname: str, pname: str, sol: TaskSolution) -> None:
    _print_graph_line(dname, pname, sol.graph)
    if not sol:
        print(f"No plan: {sol.result.reason}.")
        print(_explain_hint(sol.graph.task.domain, sol.graph.task.problem))
        return
    _print_plan(sol)


def _explain_hint(domain, problem) -> str:
    import shlex

    return f"To see why, and what would give a plan: tamp explain {shlex.quote(domain.file)} {shlex.quote(problem.file)}"


def _print_plan(sol: TaskSolution) -> None:
    sg = sol.graph
    what = sol.result.search + (f" + {sol.result.heuristic}" if sol.result.heuristic else "")
    print(f"Plan ({what}): {plural(len(sol.steps), 'step')}, cost {sol.cost}")
    print(f"   0. initial state\n        {sg.describe(0)}")
    width = len(str(len(sol.steps)))
    for i, s in enumerate(sol.steps, 1):
        print(f"  {i:>{max(width, 2)}}. {s.label}   [cost {s.cost}]")
        print(f"        {sg.describe(s.target)}")
    print(f"Total cost: {sol.cost}")


def _cmd_validate(args) -> int:
    if args.problem:
        domain, problem, scene = _load(args)
        from tamp.task.ground import ground

        task = ground(domain, problem, args.max_bindings)
        where = ""
        if scene is not None:
            where = (f", scene ({scene.arm.dof}-link arm, {plural(len(scene.locations), 'location')}, "
                     f"{plural(len(scene.objects), 'object')}, {plural(len(scene.obstacles), 'obstacle')})")
        print(f"ok: domain '{domain.name}' ({plural(len(domain.actions), 'action')}, "
              f"{plural(len(domain.constraints), 'constraint')}), problem '{problem.name}' "
              f"({plural(len(problem.objects), 'object')}, {plural(len(task.actions), 'grounded action')}){where}")
    else:
        from tamp.lang.load import load_domain
        from tamp.refine.skills import check_skill_names

        domain = load_domain(args.domain)
        errors = check_skill_names(domain)
        if errors:
            raise ErrorList(errors)
        print(f"ok: domain '{domain.name}' ({plural(len(domain.actions), 'action')}, "
              f"{plural(len(domain.constraints), 'constraint')})")
    return 0


def _cmd_explain(args) -> int:
    from tamp.explain import DEFAULT_MAX_LIFT, explain, explanation_lines

    domain, problem, scene = _load(args)
    ex = explain(domain, problem, scene, args.max_lift or DEFAULT_MAX_LIFT, args.max_states, args.max_transitions,
                 args.max_bindings)
    if args.json:
        print(json.dumps(ex.to_json(), indent=1))
    else:
        print("\n".join(explanation_lines(ex, domain.name, problem.name)))
    return 0


def _cmd_graph(args) -> int:
    from tamp.task.export import export_text
    from tamp.task.graph import build_graph, out_of_memory
    from tamp.task.ground import ground

    if args.output == "-":
        args.output = None  # '-' is stdout, as without -o
    domain, problem, _scene = _load(args)
    sg = build_graph(ground(domain, problem, args.max_bindings), args.max_states, args.max_transitions)
    text = export_text(sg, args.format)
    try:
        if args.output:
            from tamp.outfiles import write_atomic

            try:
                write_atomic(args.output, text)
            except OSError as e:
                print(f"tamp: error: {args.output}: cannot write: {e.strerror}", file=sys.stderr)
                return 2
            print(f"wrote {plural(sg.num_states, 'state')} and {plural(sg.num_edges, 'transition')} to "
                  f"{args.output}", file=sys.stderr)
        else:
            sys.stdout.write(text)
        return 0
    except MemoryError:  # encoding the text as it is written (a copy as large as it)
        text = None
    raise out_of_memory(sg, f"writing the state graph as {args.format}")


# ------------------------------------------------------------------ bench (tamp.bench)


def _bench_parser(sub, common: argparse.ArgumentParser) -> None:
    import textwrap

    from tamp.bench import DEFAULT_RUNS  # the package's __init__ only: no numpy at parse time

    b = sub.add_parser("bench", help="benchmark the planners: repeated solves, a table per planner", parents=[common],
                       description=textwrap.fill(
                           "Solve PROBLEM (the whole task-and-motion solve: task graph, every motion, the independent "
                           "check) RUNS times per planner with seeds S, S+1, ..., and print a table per planner: "
                           "runs, solved, median / mean / p90 seconds, mean and median nodes, collision checks, path "
                           "length, task plans tried. Same seeds, same table, timings aside. Ctrl-C prints the "
                           "finished runs and still writes the files.", 88),
                       epilog="examples:\n"
                              "  tamp bench domains/river.yaml problems/default.yaml --runs 50 --json bench.json\n"
                              "  tamp bench domains/river.yaml problems/default.yaml --motion-only --compare-ompl\n"
                              "  tamp bench domains/river.yaml problems/default.yaml --cluster tcp://host:8786\n"
                              "exit codes: 0 done, 2 bad input, 3 internal error, 130 interrupted (the finished "
                              "runs are in the table and files).",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    _files(b)
    b.add_argument("--runs", default=None, metavar="N", help=f"runs per planner (default: {DEFAULT_RUNS})")
    b.add_argument("--planners", default=None, metavar="A,B",
                   help="comma-separated planner names, e.g. rrt,rrt-connect (default: every planner)")
    b.add_argument("--seed", default="0", metavar="S", help="first seed; run i uses S+i (default: %(default)s)")
    b.add_argument("--jobs", default=None, metavar="N",
                   help="worker processes (default: the number of cores); per-seed results do not depend on it")
    b.add_argument("--cluster", metavar="ADDRESS", type=_not_empty,
                   help="send the runs to the Dask scheduler at ADDRESS (e.g. tcp://host:8786; the [cluster] extra)")
    b.add_argument("--motion-only", action="store_true",
                   help="benchmark one motion query of the problem (its plan's first carry) instead of the solve")
    b.add_argument("--compare-ompl", action="store_true",
                   help="with --motion-only: add OMPL's RRT, RRTConnect and RRTstar on the same query and checker, "
                        "and tamp/OMPL ratios of median times (the [bench] extra)")
    b.add_argument("--json", dest="json_file", metavar="FILE", type=_not_empty,
                   help="write every run's record, the table and the machine as JSON")
    b.add_argument("--csv", metavar="FILE", type=_not_empty, help="write one CSV row per run")
    b.add_argument("--plot", metavar="FILE.png", type=_not_empty, help="box plots of time and nodes per planner (the [plot] extra)")


def _cmd_bench(args) -> int:
    from tamp.bench.command import bench
    from tamp.bench.runs import CheckRefused

    from tamp.lang.check import for_command

    try:
        with for_command("bench"):  # files given in the wrong place: the hint names 'tamp bench'
            return bench(args, stopped=lambda: (_SigintSeen.line(), _SigintSeen.code()))
    except CheckRefused as e:
        raise CheckFailed(str(e)) from None


def _report_errors(errors: list[TampError], args) -> int:
    """One line per error on stderr; with --json, the same as one JSON object on stdout. Exit code 2.

    Each file's errors in line and column order (the checks find them section by section), the files in
    the order their first error came."""
    files: dict = {}
    for err in errors:
        files.setdefault(err.location.file if err.location else None, len(files))

    def order(err: TampError) -> tuple:
        loc = err.location
        return (files[loc.file if loc else None], loc.line if loc and loc.line > 0 else float("inf"),
                loc.col if loc else 0)

    errors = sorted(errors, key=order)
    for err in errors:
        print(f"tamp: error: {err.render()}", file=sys.stderr)
    if getattr(args, "json", False):
        print(json.dumps(error_json(errors), indent=1))
    return 2


def error_json(errors: list[TampError]) -> dict:
    """``{"status": "error", "errors": [{file, line, column, message, hint}]}``; line and column null if unknown."""
    out = []
    for e in errors:
        loc = e.location
        out.append({"file": loc.file if loc else None, "line": loc.line if loc and loc.line > 0 else None,
                    "column": max(loc.col, 1) if loc and loc.line > 0 else None,
                    "message": e.message, "hint": e.hint})
    return {"status": "error", "errors": out}


def _refuse_two_stdins(args) -> None:
    files = [getattr(args, k, None) for k in ("domain", "problem", "solution")]
    if files.count("-") > 1:
        raise TampError("only one of the files can be '-' (standard input)", "give the others as paths")


def _unwritable(e: OSError) -> int:
    """One line for output that could not be written (stdout or a file being written), exit 2."""
    with contextlib.suppress(OSError, ValueError):
        print(f"tamp: error: cannot write the output: {e.strerror or e} (check the disk or where the output goes)",
              file=sys.stderr)
    with contextlib.suppress(OSError, ValueError):  # what is left in the buffer would fail again at exit
        sys.stdout = open(os.devnull, "w")
    return 2


def _is_internal(e: Exception) -> bool:
    """A plan that failed the validator or the checker: a bug in tamp, not in the user's files."""
    solve = sys.modules.get("tamp.task.solve")  # imported by then if it raised
    return isinstance(e, CheckFailed) or (solve is not None and isinstance(e, solve.ValidationFailed))


# ------------------------------------------------------------------ recording, replay, pictures


def _rerun_mode(text: str) -> str:
    from tamp.record import parse_mode

    try:
        parse_mode(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def _recording_flags(p: argparse.ArgumentParser, plot: bool = False) -> None:
    p.add_argument("--rerun", type=_rerun_mode, default=None, metavar="MODE",
                   help="the rerun recording of both levels: spawn (open a viewer), connect[=ADDR] (stream to a "
                        "running viewer, default 127.0.0.1:9876), save=PATH (an .rrd file) or off (default: "
                        "$TAMP_RERUN if set, else save to logs/<problem>-<timestamp>.rrd)")
    if plot:
        p.add_argument("--plot", metavar="FILE.png", type=_not_empty,
                       help="also draw the solution as a picture (needs the [plot] extra)")


def _replay_and_plot_parsers(sub, common, PLANNER_NAMES: dict) -> None:
    rp = sub.add_parser("replay", help="record a saved solution in rerun without planning again", parents=[common],
                        description="Check SOLUTION (written by 'tamp run --out') independently and record it like "
                                    "'tamp run' does: the state graph with the plan, the workspace along the whole "
                                    "trajectory, the C-space of each motion (without the planners' trees, which a "
                                    "solution file does not keep). A solution that fails 'tamp check' is refused.",
                        epilog="exit codes: 0 recorded, 2 bad input or a solution that fails the check.")
    _files(rp)
    rp.add_argument("solution", metavar="SOLUTION", help="solution file (JSON from 'tamp run --out')")
    _max_states(rp)
    _recording_flags(rp)
    pl = sub.add_parser("plot", help="draw a solution as a PNG (the [plot] extra)", parents=[common],
                        description="Draw the workspace with the arm at the key frames of every step, and the "
                                    "C-space of one motion with its tree and path. Without SOLUTION the problem is "
                                    "solved first (the picture then has the planner's tree); with one, it is checked "
                                    "and drawn as saved.",
                        epilog="exit codes: 0 written, 1 no solution to draw, 2 bad input (or matplotlib missing: "
                               "pip install 'tamp[plot]').")
    _files(pl)
    pl.add_argument("solution", metavar="SOLUTION", nargs="?", type=_not_empty, help="solution file (JSON from 'tamp run --out')")
    pl.add_argument("-o", "--output", metavar="FILE.png", required=True, type=_not_empty, help="the picture to write")
    pl.add_argument("--planner", choices=list(PLANNER_NAMES), default=None, help="motion planner (without SOLUTION)")
    pl.add_argument("--seed", type=_seed, default=None, metavar="N", help="seed (without SOLUTION)")
    _max_states(pl)


def _open_recorder(args, domain, problem, scene, what: str = "run"):
    from tamp.record import open_recorder

    return open_recorder(args.rerun, domain=domain, problem=problem, scene=scene, what=what,
                         writer=getattr(args, "writer", None))


def _early_writer(argv: list[str], command: str | None):
    """For a command that records to a file, its writer started before anything else (see start_writer).

    ``--rerun`` is read from ``argv`` before parsing, as the parser would
    read it; a wrong guess costs only speed (a writer unused, or one started
    later by open_recorder).
    """
    if command not in ("run", "replay"):
        return None
    mode = None
    for i, a in enumerate(argv):
        if a == "--":
            break
        if a.startswith("--rerun="):
            mode = a[8:]
        elif a == "--rerun" and i + 1 < len(argv):
            mode = argv[i + 1]
    from tamp.record import start_writer

    return start_writer(mode)


@contextlib.contextmanager
def _recording(recorder):
    """Close the recording whatever happens and name its file (it holds what was tried: after an error or a
    Ctrl-C too, also one landing while waiting for it); the log's last event is the status the command ends
    with (an error or a Ctrl-C after ``finished`` logged another is logged again, as the command reports it)."""
    try:
        yield recorder
        # the work and its output are complete and recorded: a Ctrl-C while the file is being finished (the
        # child finishes it anyway) must not turn the result into "interrupted"
        _SigintSeen.done = True
    except KeyboardInterrupt:
        recorder.outcome("interrupted", _SigintSeen.what())
        raise
    except ErrorList as e:
        recorder.outcome("error", "; ".join(err.render() for err in e.errors))
        raise
    except TampError as e:
        recorder.outcome("error", e.render())
        raise
    except Exception as e:
        recorder.outcome("error", f"internal error: {e}")
        raise
    finally:
        try:
            recorder.close()
        finally:
            _say_where(recorder)


def _say_where(recorder) -> None:
    """The recording's path, shell-quoted in the command that opens it; nothing if no file was written."""
    import shlex

    if recorder.path is not None:
        shown = str(recorder.path)
        shown = f"./{shown}" if shown.startswith("-") else shown  # else rerun reads it as an option
        print(f"Recording: {recorder.path} (open it with: rerun {shlex.quote(shown)})", file=sys.stderr)


def _tree_keeper(args):
    if not getattr(args, "plot", None):
        return None
    from tamp.record import TreeKeeper

    return TreeKeeper()


def _tee(recorder, keeper):
    from tamp.record import Recorder, Tee

    recorder = recorder or Recorder()
    return recorder if keeper is None else Tee(recorder, keeper)


def _plot_ready(path: str, args) -> None:
    """Before any planning: matplotlib is there and the picture is a new .png file."""
    from tamp.plot import require_matplotlib

    require_matplotlib()
    _png_target(path, args, "--plot FILE.png")


def _png_target(path: str, args, flag: str) -> None:
    """A new .png in a folder that exists and can be written: checked before any planning."""
    import os

    if not path.lower().endswith(".png"):
        raise TampError(f"{path}: the picture must be a .png file", f"write {flag}")
    folder = Path(path).resolve().parent
    if not folder.is_dir() or not os.access(folder, os.W_OK):
        why = "no such folder" if not folder.is_dir() else "the folder is not writable"
        raise TampError(f"{path}: cannot write the picture: {why}", f"choose another {flag}")


def _plot_run(args, scene, ref, keeper) -> None:
    from tamp.plot import plot_solution

    if not ref:
        logging.getLogger("tamp").warning("--plot %s: no solution to draw", args.plot)
        return
    from tamp.outfiles import staged

    with staged(args.plot) as tmp:
        w, h = plot_solution(scene, [m.to_json(with_time=False) for m in ref.motions], str(tmp),
                             trees=keeper.trees if keeper else None, title=f"{args.domain} {args.problem}")
    print(f"Picture: {args.plot} ({w}x{h} px)", file=sys.stderr)


def _checked_solution(args, domain, problem, scene, verb: str) -> dict:
    from tamp.refine.check import check_solution, load_solution

    if scene is None:
        raise TampError(f"{args.problem}: the problem has no scene, so there is no trajectory to {verb}",
                        "use a problem with a 'scene:' section")
    data = load_solution(args.solution)
    verdict = check_solution(domain, problem, scene, data, args.solution)
    if not verdict:
        raise TampError(f"{args.solution}: refusing to {verb} a solution that fails the check: "
                        f"{verdict.violation.message}", f"'tamp check {args.domain} {args.problem} {args.solution}' "
                        "says the same; solve again with 'tamp run ... --out FILE'")
    return data


def _plan_steps(sg, plan: list[dict]):
    """The saved plan as steps of the state graph, from the initial state."""
    from tamp.task.solve import PlanStep

    steps, u = [], 0
    for i, st in enumerate(plan, 1):
        want = (st["action"], tuple(map(str, st["args"])))
        for _, v, k, data in sg.graph.out_edges(u, keys=True, data=True):
            a = sg.action(k)
            if v >= 0 and (a.name, tuple(map(str, a.args))) == want:
                steps.append(PlanStep(k, a.name, a.args, data["cost"], u, v))
                u = v
                break
        else:  # the checker has validated the plan, so this is a bug
            raise CheckFailed(f"plan step {i} {want[0]}{want[1]} is not an edge of the state graph")
    return steps


def _cmd_replay(args) -> int:
    from tamp.task.solve import TaskPlanner

    mode = args.rerun or os.environ.get("TAMP_RERUN") or None
    if mode == "off":  # a replay's only job is to record
        flag = "--rerun off" if args.rerun else "TAMP_RERUN=off"
        raise TampError(f"{flag}: a replay only records the solution, so there would be nothing to do",
                        "give --rerun save=FILE.rrd, spawn or connect (or check the solution with 'tamp check')")
    domain, problem, scene = _load(args)
    data = _checked_solution(args, domain, problem, scene, "replay")
    tp = TaskPlanner(domain, problem, max_states=args.max_states, max_bindings=args.max_bindings,
                     max_transitions=args.max_transitions)
    steps = _plan_steps(tp.graph, data["plan"])
    with _recording(_open_recorder(args, domain, problem, scene, what="replay")) as recorder:
        recorder.replay(tp.graph, steps, data["cost"], data["motions"], args.solution)
    frames = sum(len(m["path"]) for m in data["motions"])
    print(f"replayed {args.solution}: {plural(len(steps), 'step')}, {plural(len(data['motions']), 'motion')}, "
          f"{plural(frames, 'configuration')}")
    return 0


def _cmd_plot(args) -> int:
    from tamp.plot import plot_solution, require_matplotlib

    require_matplotlib()
    _png_target(args.output, args, "-o FILE.png")
    domain, problem, scene = _load(args)
    trees = None
    if args.solution:
        motions = _checked_solution(args, domain, problem, scene, "plot")["motions"]
    else:
        if scene is None:
            raise TampError(f"{args.problem}: the problem has no scene, so there is no motion to draw",
                            "use a problem with a 'scene:' section")
        from dataclasses import replace

        from tamp.record import TreeKeeper
        from tamp.refine.loop import Refiner
        from tamp.task.solve import TaskPlanner

        settings = scene.planner
        if args.planner is not None and args.planner != settings.name:
            settings = replace(settings, name=args.planner, params=())
        if args.seed is not None:
            settings = replace(settings, seed=args.seed)
        keeper = TreeKeeper()
        ref = Refiner(TaskPlanner(domain, problem, max_states=args.max_states, max_bindings=args.max_bindings,
                                  max_transitions=args.max_transitions),
                      scene, settings, keeper).run()
        if not ref:
            print(f"No solution to draw: {ref.reason}.")
            return 1
        motions, trees = [m.to_json(with_time=False) for m in ref.motions], keeper.trees
    from tamp.outfiles import staged

    with staged(args.output) as tmp:
        w, h = plot_solution(scene, motions, str(tmp), trees=trees, title=f"{domain.name} / {problem.name}")
    print(f"wrote {args.output} ({w}x{h} px)")
    return 0


class _Formatter(logging.Formatter):
    """``tamp: warning: message``; with -vv the logger's name too."""

    def __init__(self, debug: bool):
        super().__init__()
        self.debug = debug

    def format(self, record: logging.LogRecord) -> str:
        where = f"{record.name}: " if self.debug else ""
        return f"tamp: {record.levelname.lower()}: {where}{record.getMessage()}"


def _convert_parser(sub, common) -> None:
    cv = sub.add_parser("convert", help="write a domain and problem in the other syntax (PDDL <-> YAML)",
                        parents=[common],
                        description="Write DOMAIN and PROBLEM in the other syntax: PDDL (recognised by its content, "
                                    "'(define ...') as commented YAML, or YAML as PDDL. See docs/pddl.md.",
                        epilog="exit codes: 0 written, 2 bad input or a construct the target cannot express.")
    _files(cv)
    cv.add_argument("--to", choices=["yaml", "pddl"], default=None,
                    help="the syntax to write (default: the other one of the input's; the same one normalises: "
                         "YAML -> YAML rewrites it commented, PDDL -> PDDL compiles numeric fluents away)")
    cv.add_argument("-o", "--output", metavar="DIR", required=True, type=_not_empty, help="directory to write into (created)")
    cv.add_argument("--force", action="store_true",
                    help="overwrite files already in DIR (never an input file); without it they are refused")


def _cmd_convert(args) -> int:
    from tamp.lang.load import load_texts_costs
    from tamp.lang.yamlio import read_text
    from tamp.pddl.sexp import is_pddl

    dfile, dtext = read_text(args.domain)
    pfile, ptext = read_text(args.problem)
    source = "pddl" if is_pddl(dtext, dfile) else "yaml"
    target = args.to or ("yaml" if source == "pddl" else "pddl")
    write = None
    if target == "pddl":
        from tamp.pddl.writer import write_pddl as write
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise TampError(f"{out}: not a directory", "give -o a directory to write the files into")
    stems = [Path(args.domain).stem if args.domain != "-" else "domain",
             Path(args.problem).stem if args.problem != "-" else "problem"]
    if stems[0] == stems[1]:
        stems = [stems[0] + "-domain", stems[1] + "-problem"]
    if target == "yaml":
        for stem in stems:
            _refuse_inputs(str(out / f"{stem}.yaml"), args, "-o DIR")
        _refuse_existing([out / f"{stem}.yaml" for stem in stems], args)
    domain, problem, dropped = load_texts_costs(dtext, dfile, ptext, pfile)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise TampError(f"{out}: cannot create the directory: {e.strerror}", "choose another -o DIR") from None
    from tamp.pddl.convert import left_out, yaml_notes

    problem_pddl = is_pddl(ptext, pfile)
    notes = yaml_notes(None if source == "pddl" else (dfile, dtext), None if problem_pddl else (pfile, ptext))
    if target == "yaml":
        from tamp.pddl.reader import requirements_of
        from tamp.pddl.yamlout import write_yaml

        reqs = requirements_of(dtext, dfile) if source == "pddl" else []
        reqs += [r for r in (requirements_of(ptext, pfile) if problem_pddl else []) if r not in reqs]
        try:
            paths = write_yaml(domain, problem, out, [dfile, pfile], reqs, (stems[0], stems[1]),
                               [(dfile, dtext), (pfile, ptext)], dropped, from_pddl=source == "pddl", notes=notes)
        except OSError as e:
            raise TampError(f"{out}: cannot write: {e.strerror}", "choose another -o DIR") from None
    else:
        paths = _write_through_scratch(write, domain, problem, out, args)
        missing = left_out(domain, problem, notes)
        if missing:
            logging.getLogger("tamp.pddl").warning("%s", missing)
    for path in paths:
        print(path)
    return 0


def _refuse_existing(paths: list[Path], args) -> None:
    """``convert`` never replaces a file already in DIR (an earlier, hand-edited conversion) without --force."""
    there = [str(p) for p in paths if os.path.lexists(p)]
    if there and not args.force:
        raise TampError(f"{', '.join(there)}: {'exists' if len(there) == 1 else 'exist'} already, refusing to "
                        "overwrite", "add --force to overwrite, or choose another -o DIR")


def _write_through_scratch(write, domain, problem, out: Path, args) -> list[Path]:
    """Let the writer name its files in a scratch directory; move them into DIR unless one would replace an input."""
    import shutil
    import tempfile

    with tempfile.TemporaryDirectory(dir=out, prefix=".tamp-convert-") as tmp:
        written = write(domain, problem, Path(tmp))
        final = [out / Path(p).name for p in written]
        for path in final:
            _refuse_inputs(str(path), args, "-o DIR")
        _refuse_existing(final, args)
        for src, dst in zip(written, final):
            shutil.move(str(src), str(dst))
    return final


COMMANDS = {"convert": _cmd_convert, "run": _cmd_run, "check": _cmd_check, "explain": _cmd_explain, "validate": _cmd_validate,
            "graph": _cmd_graph, "replay": _cmd_replay, "plot": _cmd_plot, "bench": _cmd_bench}


def _ours(handler) -> bool:
    """The command's own handler, installed by tamp.entry before tamp.cli was imported."""
    return isinstance(handler, _SigintSeen)


class _LateInterrupt:
    """A Ctrl-C once the command has finished (the interpreter exiting): the output and the recording are
    complete and say how it ended, so end quietly with the command's own exit status (not 130)."""

    def __init__(self, code: int) -> None:
        self.code = code

    def __call__(self, signum, frame) -> None:
        try:
            flush_std()
        finally:
            os._exit(self.code)


# commands that run many solves in one process: their cyclic garbage is collected as usual
GC_KEPT_ON = frozenset({"bench"})


def main(argv: list[str] | None = None) -> int:
    """The command; with ``argv`` None (the ``tamp`` script, ``python -m tamp.cli``) it ends the process.

    A Ctrl-C after the command has finished ends it with the command's exit
    status (``_LateInterrupt``), as its output and recording say.
    """
    import signal

    if argv is None:
        std_streams()  # a stream closed at start (>&-, 2>&-) is /dev/null: no traceback, the exit status kept
        _one_blas_thread()
    try:
        code = _main(argv)
    except SystemExit as e:  # argparse's --version, --help and usage errors: flushed and ended as the rest
        if argv is not None:
            raise
        code = e.code if isinstance(e.code, int) else 0 if e.code is None else 2
    except OSError as e:  # stderr itself unwritable while an error was being said
        code = _unwritable(e)
    try:  # the output still buffered: a write that fails now fails the command, not silently at exit
        sys.stdout.flush()
    except BrokenPipeError:  # the reader has gone (piped into head): nothing left to keep
        pass
    except OSError as e:
        code = _unwritable(e)
    late = signal.getsignal(signal.SIGINT)
    if isinstance(late, _LateInterrupt):
        late.code = code
    if argv is None:
        _exit_now(code)
    return code


BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")  # what OpenBLAS reads, in order


def _one_blas_thread() -> None:
    """numpy's OpenBLAS without its thread pool, unless the user chose a number of threads.

    Before numpy is imported (here and in the recording's child, which
    inherits the environment): starting the pool costs 35-60 ms of every
    numpy import on this project's machine, and tamp's arrays (a few
    thousand rows, elementwise work) never reach BLAS's threaded paths;
    every plan, path and recording is the same with one thread.
    """
    if not any(os.environ.get(name) for name in BLAS_THREADS):
        os.environ["OPENBLAS_NUM_THREADS"] = "1"


def _exit_now(code: int) -> None:
    """End the process without the interpreter's teardown: every module freed and collected one by one,
    ~60 ms after a river run for nothing (the recording's child does the same).

    What the teardown would do that matters is done first: the ``atexit``
    handlers (logging's flush among them) and the flush of the standard
    streams. With a thread of someone else's still running (``--cluster``'s
    client), the interpreter ends as usual, joining it.
    """
    import atexit
    import threading

    if any(not t.daemon for t in threading.enumerate() if t is not threading.main_thread()):
        sys.exit(code)
    atexit._run_exitfuncs()
    flush_std()
    os._exit(code)


def _main(argv: list[str] | None) -> int:
    import gc
    import signal

    gc_was_on = gc.isenabled()
    # one command, then exit: collecting cycles costs ~40 ms of a 0.6 s river run (the heap of
    # imported modules walked again and again) and frees ~1 MB, even after a 16 s rrt-star run; as the
    # process it stays off to the end (turned on, it would walk that heap once more, and again at exit)
    if gc_was_on and _command_of(sys.argv[1:] if argv is None else argv) not in GC_KEPT_ON:
        gc.disable()
    args = writer = None
    as_command = argv is None  # the process ends with main: a Ctrl-C after it is still 'interrupted', not a signal death
    if not as_command:  # the tests run several commands in one process; the process keeps what tamp.entry saw
        _SigintSeen.seen = _SigintSeen.done = _SigintSeen.terminated = False
    previous = previous_term = None
    try:
        # not when a caller installed its own; tamp.entry's (the console script's, the same class) is ours
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler or _ours(signal.getsignal(signal.SIGINT)):
            previous = signal.signal(signal.SIGINT, _SigintSeen())
            previous = signal.default_int_handler if _ours(previous) else previous
        # a kill: the recording ends with a status too; also when SIGINT came ignored ('tamp run ... &' in a
        # script, nohup), where a kill is the only way to stop the run
        if signal.getsignal(signal.SIGTERM) == signal.SIG_DFL or _ours(signal.getsignal(signal.SIGTERM)):
            previous_term = signal.signal(signal.SIGTERM, _SigintSeen())
            previous_term = signal.SIG_DFL if _ours(previous_term) else previous_term
    except ValueError:  # not the main thread: signals are not ours to handle
        pass
    try:  # from the first line: Ctrl-C while parsing or importing is an interruption too
        if _SigintSeen.seen:  # a signal before this try that something swallowed: the handler ignores any other
            raise KeyboardInterrupt
        argv = sys.argv[1:] if argv is None else argv
        _Parser.json_errors = "--json" in argv
        misplaced = _misplaced_option(argv)
        if misplaced is not None:
            _Parser.command = misplaced[1]
            top = build_parser(misplaced[1])
            (top._sub_command_parser() or top).error(f"{misplaced[0]} goes after the sub-command: "
                                                     f"tamp {misplaced[1]} {misplaced[0]} ...")
        command = _Parser.command = _command_of(argv)
        writer = _early_writer(argv, command)  # the recording writer's imports begin now, on the other core
        parser = build_parser(command)
        args = parser.parse_args(argv)
        args.writer = writer
        args.verbose += getattr(args, "verbose_after", 0)  # -v before and after the sub-command, counted together
        if args.command is None:  # bare 'tamp': show what it can do, on stderr (stdout is for results)
            parser.print_help(sys.stderr)
            return 2
        level = logging.WARNING if args.verbose == 0 else logging.INFO if args.verbose == 1 else logging.DEBUG
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(_Formatter(debug=args.verbose > 1))
        root = logging.getLogger("tamp")
        root.handlers[:] = [handler]
        root.setLevel(level)
        root.propagate = False
        _refuse_two_stdins(args)
        _refuse_clashing_outputs(args)
        from tamp.lang.check import for_command  # the language's: every command below reads puzzle files

        with for_command(args.command):  # a file given in the wrong place: the hint names this command
            code = COMMANDS[args.command](args)
        _SigintSeen.done = True  # first: a Ctrl-C from here on cannot make a finished command "interrupted"
        if _SigintSeen.seen and code != _SigintSeen.code():  # a Ctrl-C that a library swallowed (in an import's callback)
            print(_SigintSeen.line(), file=sys.stderr)
            return _SigintSeen.code()
        return code
    except ErrorList as e:
        return _report_errors(e.errors, args)
    except TampError as e:
        return _report_errors([e], args)
    except BrokenPipeError:  # e.g. piped into head: the reader has gone
        sys.stderr.close()
        return 0
    except OSError as e:  # not a file read (those are TampErrors): writing the output failed (a full disk, /dev/full)
        if _SigintSeen.seen:
            return _SigintSeen.say(_Parser.json_errors)
        return _unwritable(e)
    except Exception as e:
        if _SigintSeen.seen:
            return _SigintSeen.say(_Parser.json_errors)
        if not _is_internal(e):
            raise
        message = f"internal error: {e}"
        print(f"tamp: {message} (please report this with the two files)", file=sys.stderr)
        if getattr(args, "json", False):  # a script that asked for JSON gets an object, as for any error
            with contextlib.suppress(OSError, ValueError):
                print(json.dumps(error_json([TampError(message, "please report this with the two files")]), indent=1))
        return 3
    except KeyboardInterrupt:
        return _SigintSeen.say(_Parser.json_errors)
    finally:
        if writer is not None:
            try:
                writer.close()  # the file is complete once the child has exited
            except KeyboardInterrupt:  # a second Ctrl-C: the child, in a process group of its own, finishes it
                pass
        if previous is not None:
            signal.signal(signal.SIGINT, _LateInterrupt(130) if as_command else previous)
        if previous_term is not None:
            signal.signal(signal.SIGTERM, previous_term)
        _SigintSeen.done = False  # the handler is gone: the next command (the tests run several) starts afresh
        if gc_was_on and not as_command:  # a caller's collection as it was (the tests call main in-process)
            gc.enable()


if __name__ == "__main__":
    sys.exit(tamp.entry.guarded(main))
