"""docs/language.md is executable: its examples are the test data.

The reference is checked in three ways:

* Every fenced block preceded by ``<!-- file: NAME -->`` is a real file. The
  doc is walked top to bottom like a reader following it: a block creates
  (or, with ``<!-- file: NAME patch -->``, patches) a file in a scratch
  directory. ``patch`` replaces the file from the line equal to the block's
  first line to the end, or appends the block when no line matches.
* Every fenced block preceded by ``<!-- run: exit=N -->`` starts with a
  ``$ tamp ...`` command. It is run (in-process, in the scratch directory,
  with the files as they are at that point of the doc) and must exit with
  ``N``; every summary line the doc shows (errors, ``ok:``, the graph
  header, ``Plan (...)``, ``No plan:``, ``Total cost:``, ``wrote ...``) must
  appear in the real output, in order. Plan steps and states are not
  compared: the tests below check plans by their meaning. (``trim`` in the
  marker only tells the doc's maintainer that the output shown is cut.)
* Tables preceded by ``<!-- parse-table -->`` / ``<!-- reject-table -->`` /
  ``<!-- json-fields -->`` / ``<!-- heuristics-table -->`` are read back and
  compared with the parser, the --json output and the heuristic registry.

Then named tests check what each example is meant to show (grounded
actions, optimal costs, semantics), and that the worked example's final
files are the shipped ``domains/jealous-husbands.yaml`` and
``problems/jealous-husbands.yaml`` with the optimum 11.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

from tamp.cli import main
from tamp.errors import ErrorList, TampError
from tamp.lang import expr as E
from tamp.lang.load import load, load_domain
from tamp.task.ground import ground
from tamp.task.heuristics import HEURISTICS
from tamp.task.search import SEARCHES
from tamp.task.solve import solve_task
from tamp.task.validate import validate

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "language.md"

MARKER = re.compile(r"^<!--\s*([a-z-]+)\s*:?\s*(.*?)\s*-->\s*$")
SUMMARY = re.compile(r"^(tamp: error: |tamp: WARNING: |ok: |No plan: |No solution: |Plan \(|Total cost: |wrote |"
                     r"Task plan \d|  step \d+ .* failed|Checked independently: |valid: |invalid: |No plan exists|Solvable|"
                     r"Goal |  without |Taking away |Never applicable|.* applies, but |"
                     r"\S.* / \S.*: [\d,]+ safe states)")


@dataclass
class Block:
    kind: str  # file | run | parse-table | reject-table | json-fields | heuristics-table
    arg: str
    text: str
    line: int  # 1-based line of the marker in the doc


def doc_blocks() -> list[Block]:
    """Marked fenced blocks and tables, in document order."""
    lines = DOC.read_text(encoding="utf-8").splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if not m:
            i += 1
            continue
        kind, arg, start = m.group(1), m.group(2), i
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        if kind.endswith("table") or kind == "json-fields":
            body = []
            while j < len(lines) and lines[j].startswith("|"):
                body.append(lines[j])
                j += 1
            out.append(Block(kind, arg, "\n".join(body), start + 1))
        else:
            assert j < len(lines) and lines[j].startswith("```"), f"docs/language.md:{start + 1}: no fence after marker"
            k = j + 1
            while not lines[k].startswith("```"):
                k += 1
            out.append(Block(kind, arg, "\n".join(lines[j + 1:k]) + "\n", start + 1))
            j = k + 1
        i = j
    return out


def _patch(old: str, block: str) -> str:
    first = block.splitlines()[0]
    key = first[: first.index(":") + 1]
    old_lines = old.splitlines(keepends=True)
    for n, line in enumerate(old_lines):
        if line.startswith(key):
            return "".join(old_lines[:n]) + block
    return old + block


def walk() -> list[tuple[Block, dict[str, str]]]:
    """Each run block with the files as a reader has written them by then."""
    files: dict[str, str] = {}
    runs = []
    for b in doc_blocks():
        if b.kind == "file":
            name, *mode = b.arg.split()
            files[name] = _patch(files[name], b.text) if mode == ["patch"] else b.text
        elif b.kind == "run":
            runs.append((b, dict(files)))
    return runs


def files_at_end() -> dict[str, str]:
    files: dict[str, str] = {}
    for b in doc_blocks():
        if b.kind == "file":
            name, *mode = b.arg.split()
            files[name] = _patch(files[name], b.text) if mode == ["patch"] else b.text
    return files


def write_files(tmp: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        p = tmp / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")


def run_cli(argv: list[str], cwd: Path) -> tuple[int, str]:
    """Run ``tamp`` in-process in ``cwd``: (exit code, stdout + stderr)."""
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level
    root.handlers[:] = []  # so that main()'s logging.basicConfig writes to the captured stderr, as in a shell
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(argv)
            except SystemExit as e:  # argparse
                code = e.code
    finally:
        os.chdir(old)
        root.handlers[:] = handlers  # main()'s logging.basicConfig must not outlive the call
        root.setLevel(level)
    return code, out.getvalue() + err.getvalue()


def load_files(tmp: Path, files: dict[str, str], domain: str, problem: str | None = None):
    write_files(tmp, files)
    if problem is None:
        return load_domain(tmp / domain)
    return load(tmp / domain, tmp / problem)


RUNS = walk()


def test_the_doc_has_examples_of_every_kind():
    kinds = {b.kind for b in doc_blocks()}
    assert {"file", "run", "parse-table", "reject-table", "json-fields", "heuristics-table"} <= kinds
    assert len(RUNS) >= 15


@pytest.mark.parametrize("block,files", RUNS, ids=[f"doc-line-{b.line}" for b, _ in RUNS])
def test_every_command_in_the_doc_prints_what_the_doc_shows(block, files, tmp_path):
    """A block may hold several commands, run in order in one directory; the last one's exit code is N."""
    m = re.fullmatch(r"exit=(\d+)( trim)?", block.arg)
    assert m, f"docs/language.md:{block.line}: run marker needs exit=N"
    lines = block.text.splitlines()
    assert lines[0].startswith("$ tamp "), f"docs/language.md:{block.line}: first line must be '$ tamp ...'"
    write_files(tmp_path, files)
    commands = [i for i, ln in enumerate(lines) if ln.startswith("$ tamp ")]
    output = ""
    for n, i in enumerate(commands):
        code, out = run_cli(shlex.split(lines[i][2:])[1:], tmp_path)
        output += out
        want = int(m.group(1)) if n == len(commands) - 1 else 0
        assert code == want, out
    real = [ln.rstrip() for ln in output.splitlines()]
    shown = [ln.rstrip() for ln in lines[1:] if SUMMARY.match(ln)]
    pos = 0
    for ln in shown:
        assert ln in real[pos:], f"docs/language.md:{block.line}: {ln!r} not in the real output:\n{output}"
        pos = real.index(ln, pos) + 1


# ------------------------------------------------------------- expressions


def _table_rows(kind: str) -> list[list[str]]:
    rows = []
    for b in doc_blocks():
        if b.kind == kind:
            for line in b.text.splitlines()[2:]:  # header and separator
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                rows.append([c[1:-1] if c.startswith("`") and c.endswith("`") else c for c in cells])
    return rows


def sexpr(e: E.Expr) -> str:
    """A parsed expression in PDDL's prefix notation: shows the grouping the parser chose."""
    if isinstance(e, E.Int):
        return str(e.value)
    if isinstance(e, E.Var):
        return "?" + e.name
    if isinstance(e, E.Name):
        return e.name
    if isinstance(e, E.BoolConst):
        return "true" if e.value else "false"
    if isinstance(e, E.Call):
        return "(" + " ".join([e.name] + [sexpr(a) for a in e.args]) + ")"
    if isinstance(e, E.Not):
        return f"(not {sexpr(e.operand)})"
    if isinstance(e, (E.And, E.Or)):
        op = "and" if isinstance(e, E.And) else "or"
        return f"({op} " + " ".join(sexpr(o) for o in e.operands) + ")"
    if isinstance(e, E.Implies):
        return f"(imply {sexpr(e.left)} {sexpr(e.right)})"
    if isinstance(e, (E.Compare, E.Arith)):
        return f"({e.op} {sexpr(e.left)} {sexpr(e.right)})"
    if isinstance(e, E.Negate):
        return f"(- {sexpr(e.operand)})"
    if isinstance(e, E.Quantified):
        decls = " ".join(f"?{d.name} - " + (d.type if isinstance(d.type, str)
                                             else f"{sexpr(d.type.low)}..{sexpr(d.type.high)}") for d in e.variables)
        return f"({e.kind} ({decls}) {sexpr(e.body)})"
    raise TypeError(f"no prefix form for {e!r}")


PARSE_ROWS = _table_rows("parse-table")
REJECT_ROWS = _table_rows("reject-table")


@pytest.mark.parametrize("row", PARSE_ROWS, ids=[r[0] for r in PARSE_ROWS])
def test_precedence_table_reads_as_documented(row):
    text, reading = row[0], row[1]
    assert sexpr(E.parse(text, "formula")) == reading


def test_precedence_table_covers_every_level():
    texts = " ".join(r[0] for r in PARSE_ROWS)
    for word in ("implies", " or ", " and ", "not ", "exists", "forall", "<", "=", "+", "*", "-", "max(", "min(",
                 "abs("):
        assert word in texts, word


@pytest.mark.parametrize("row", REJECT_ROWS, ids=[r[0] for r in REJECT_ROWS])
def test_unsupported_constructs_are_rejected(row):
    text, kind = row[0], row[1]
    with pytest.raises(E.ExprSyntaxError):
        E.parse(text, kind)


def test_keywords_listed_in_the_doc_are_the_grammars():
    text = DOC.read_text(encoding="utf-8")
    m = re.search(r"Keywords \(reserved\): (.*)\.", text)
    assert m
    assert set(re.findall(r"`([a-z]+)`", m.group(1))) == set(E.KEYWORDS)


# ------------------------------------------------------------- the reference's examples


def test_lamp_quick_start(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "lamp.yaml", "lamp-problem.yaml")
    assert d.predicates["lit"].arity == 0
    assert p.init_facts == frozenset()  # closed world: lit is false because it is not listed
    sol = solve_task(d, p)
    assert sol.plan == [("switch-on", ())] and sol.cost == 1


def test_rover_covers_the_domain_keys(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "rover.yaml", "rover-problem.yaml")
    assert d.types == {"object": None, "place": "object", "room": "place", "station": "place"}
    assert d.constants == {"dock": "station"}
    assert p.objects == {"dock": "station", "lab": "room", "depot": "station"}
    assert d.numbers == {"capacity": 3} and p.numbers == {"capacity": 3}  # the default is used
    assert d.actions["drive"].skill.name == "move-empty"
    assert d.constraints["no-flat-battery"].mode == "always"
    task = ground(d, p)
    # road() is static: only drives along roads are grounded; charge only at the two stations
    labels = sorted(a.label for a in task.actions)
    assert labels == sorted(["drive(dock, lab)", "drive(lab, dock)", "drive(lab, depot)", "drive(depot, lab)"]
                            + [f"charge({s}, {n})" for s in ("dock", "depot") for n in (1, 2, 3)])
    assert all(f[0] != "road" for f in task.facts)  # static facts are not part of the state
    assert task.variables == [("battery",)]
    drive = next(a for a in task.actions if a.label == "drive(lab, depot)")
    assert drive.cost == 2 and drive.skill == ("move-empty", ("lab", "depot"))


@pytest.mark.parametrize("search,heuristic", [("dijkstra", "hmax"), ("astar", "hmax"), ("astar", "blind")])
def test_rover_optimum_is_8(tmp_path, search, heuristic):
    d, p = load_files(tmp_path, files_at_end(), "rover.yaml", "rover-problem.yaml")
    sol = solve_task(d, p, search, heuristic)
    assert sol.cost == 8
    assert [a for a, _ in sol.plan].count("charge") == 2
    assert sol.graph.pruned["no-flat-battery"] > 0
    assert validate(d, p, sol.plan, sol.cost).ok


def test_rover_capacity_can_be_overridden(tmp_path):
    files = files_at_end()
    files["rover-problem.yaml"] = files["rover-problem.yaml"].replace("objects:", "numbers: {capacity: 6}\nobjects:")
    d, p = load_files(tmp_path, files, "rover.yaml", "rover-problem.yaml")
    assert p.numbers == {"capacity": 6}
    sol = solve_task(d, p)
    assert sol.cost == 7  # one charge to 6 at the dock pays the whole 1 + 2 + 2 + 1 round trip
    assert [a for a, _ in sol.plan].count("charge") == 1


def test_a_scene_must_be_a_mapping(tmp_path):
    files = files_at_end()
    files["river-scene.yaml"] = files["river-scene.yaml"].split("scene:")[0] + "scene: [1, 2]\n"
    with pytest.raises(ErrorList, match="the scene must be a mapping"):
        load_files(tmp_path, files, "river.yaml", "river-scene.yaml")


def test_the_docs_scene_is_the_shipped_default(tmp_path):
    files = files_at_end()
    shipped = (ROOT / "problems/default.yaml").read_text()
    assert files["river-scene.yaml"].split("\nscene:\n")[1] == shipped.split("\nscene:\n")[1]


def test_add_wins_over_delete(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "add-wins.yaml", "add-wins-problem.yaml")
    task = ground(d, p)
    (a,) = task.actions
    p_a, q_a = task.fact_index[("p", "a")], task.fact_index[("q", "a")]
    # 'not p(?y)' and 'p(?x)' with ?x = ?y = a: the add wins; 'not q(?x)' still deletes
    assert p_a in a.add and p_a not in a.delete and q_a in a.delete
    assert solve_task(d, p).cost == 1


def test_numeric_effects_read_the_pre_state(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "swap.yaml", "swap-problem.yaml")
    sol = solve_task(d, p)
    assert sol.plan == [("swap", ())]
    assert validate(d, p, sol.plan).states[-1][1] == {("x",): 2, ("y",): 1}


def test_assign_and_increase_of_one_variable_is_an_error(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "conflict.yaml", "swap-problem.yaml")
    with pytest.raises(TampError, match="both assigns and changes 'x'"):
        ground(d, p)


def test_a_constraint_violated_initially_leaves_no_state(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "rover.yaml", "rover-flat.yaml")
    sol = solve_task(d, p)
    assert sol.status == "unsolvable" and sol.graph.num_states == 0
    assert "no-flat-battery" in sol.result.reason


def test_goal_count_is_not_admissible_and_the_doc_shows_it(tmp_path):
    d, p = load_files(tmp_path, files_at_end(), "shortcut.yaml", "shortcut-problem.yaml")
    assert solve_task(d, p, "dijkstra").cost == 2
    assert solve_task(d, p, "astar", "hmax").cost == 2
    assert solve_task(d, p, "astar", "blind").cost == 2
    assert solve_task(d, p, "astar", "goal-count").cost == 3  # overestimates, so A* is misled
    assert len(solve_task(d, p, "bfs").steps) == 2


def test_heuristics_table_matches_the_registry():
    rows = _table_rows("heuristics-table")
    assert {r[0]: r[1] for r in rows} == {h.name: ("yes" if h.admissible else "no") for h in HEURISTICS.values()}


def test_searches_table_matches_the_registry():
    text = DOC.read_text(encoding="utf-8")
    rows = dict(re.findall(r"^\| `--search ([a-z]+)`[^|]*\| (cost|steps|none) \|", text, re.M))
    assert rows == {s.name: s.optimal for s in SEARCHES.values()}


def test_json_fields_table_matches_the_output(tmp_path):
    doc_fields = {r[0] for r in _table_rows("json-fields")}
    write_files(tmp_path, files_at_end())
    code, out = run_cli(["run", "lamp.yaml", "lamp-problem.yaml", "--json"], tmp_path)
    solved = json.loads(out)
    code1, out1 = run_cli(["run", "rover.yaml", "rover-flat.yaml", "--json"], tmp_path)
    unsolved = json.loads(out1)
    assert (code, code1) == (0, 1)
    assert set(solved) | set(unsolved) == doc_fields
    assert "reason" in unsolved and "reason" not in solved
    assert unsolved["cost"] is None and solved["cost"] == 1
    assert solved["plan"] == [{"action": "switch-on", "args": [], "cost": 1}]
    assert len(solved["trace"]) == 2


# ------------------------------------------------------------- the worked example


def test_worked_example_ends_with_the_shipped_files():
    files = files_at_end()
    for name in ("domains/jealous-husbands.yaml", "problems/jealous-husbands.yaml"):
        assert yaml.safe_load(files[name]) == yaml.safe_load((ROOT / name).read_text(encoding="utf-8")), name


@pytest.mark.parametrize("search,heuristic", [("dijkstra", "hmax"), ("astar", "hmax"), ("astar", "blind"),
                                              ("bfs", "hmax")])
def test_jealous_husbands_optimum_is_11(search, heuristic):
    d, p = load(ROOT / "domains/jealous-husbands.yaml", ROOT / "problems/jealous-husbands.yaml")
    sol = solve_task(d, p, search, heuristic)
    assert sol.status == "solved"
    assert sol.cost == 11 and len(sol.steps) == 11
    assert validate(d, p, sol.plan, sol.cost).ok
    # no state on the way leaves a wife with another man and without her husband
    husband = {"alice": "adam", "beth": "bert", "cleo": "carl"}
    for facts, _ in validate(d, p, sol.plan).states:
        for bank in ("left", "right"):
            here = {f[1] for f in facts if f[0] == "at" and f[2] == bank}
            for wife, man in husband.items():
                if wife in here and man not in here:
                    assert not here & set(husband.values()), (bank, here)


def test_jealous_husbands_without_the_constraint_needs_9(tmp_path):
    files = files_at_end()
    files["domains/jealous-husbands.yaml"] = files["domains/jealous-husbands.yaml"].split("constraints:")[0]
    d, p = load_files(tmp_path, files, "domains/jealous-husbands.yaml", "problems/jealous-husbands.yaml")
    assert solve_task(d, p).cost == 9


def test_four_jealous_couples_have_no_solution(tmp_path):
    files = files_at_end()
    prob = files["problems/jealous-husbands.yaml"]
    prob = prob.replace("[adam, bert, carl]", "[adam, bert, carl, dave]").replace("[alice, beth, cleo]",
                                                                                   "[alice, beth, cleo, dora]")
    prob = prob.replace("  - at(cleo, left)\n", "  - at(cleo, left)\n  - married(dave, dora)\n"
                                               "  - at(dave, left)\n  - at(dora, left)\n")
    files["problems/jealous-husbands.yaml"] = prob
    write_files(tmp_path, files)
    code, out = run_cli(["run", "domains/jealous-husbands.yaml", "problems/jealous-husbands.yaml"], tmp_path)
    assert code == 1
    assert "No plan: no goal state is reachable (the graph has 44 safe states)." in out


# ------------------------------------------------------------- small claims of the reference, inline

LAMP = "domain: lamp\npredicates:\n  lit: []\nactions:\n  switch-on:\n    precondition: not lit\n    effect: lit\n"


def _errors(tmp_path, domain: str, problem: str | None = None) -> str:
    files = {"d.yaml": domain}
    if problem is not None:
        files["p.yaml"] = problem
    write_files(tmp_path, files)
    code, out = run_cli(["validate", "d.yaml"] + (["p.yaml"] if problem is not None else []), tmp_path)
    assert code == 2, out
    return out


def _solve(tmp_path, domain: str, problem: str, *args):
    d, p = load_files(tmp_path, {"d.yaml": domain, "p.yaml": problem}, "d.yaml", "p.yaml")
    return solve_task(d, p, *args)


def test_zero_ary_atoms_are_written_bare_or_with_parentheses(tmp_path):
    dom = LAMP.replace("effect: lit", "effect: [lit()]").replace("not lit", "not lit()")
    sol = _solve(tmp_path, dom, "problem: p\ninit: []\ngoal: lit()\n")
    assert sol.cost == 1
    sol = _solve(tmp_path, LAMP, "problem: p\ninit: [lit]\ngoal: lit\n")
    assert sol.cost == 0 and sol.steps == []  # the goal holds initially


def test_empty_goal_and_empty_effect(tmp_path):
    dom = "domain: d\nactions:\n  wait:\n    effect: []\n"
    sol = _solve(tmp_path, dom, "problem: p\ngoal: []\n")
    assert sol.status == "solved" and sol.cost == 0


def test_missing_required_keys(tmp_path):
    out = _errors(tmp_path, "domain: d\nactions:\n  a:\n    precondition: true\n", "description: x\n")
    assert "missing field 'effect' in action 'a'" in out
    out = _errors(tmp_path, LAMP, "description: x\n")
    assert "missing field 'problem' in the problem" in out and "missing field 'goal' in the problem" in out


def test_numbers_list_has_no_defaults_and_unknown_numbers_are_refused(tmp_path):
    dom = "domain: d\nnumbers: [capacity]\npredicates:\n  p: [int]\nactions:\n  a:\n" \
          "    parameters: {n: 0..capacity}\n    effect: p(?n)\n"
    assert "number 'capacity' is not set" in _errors(tmp_path, dom, "problem: p\ngoal: []\n")
    out = _errors(tmp_path, dom, "problem: p\nnumbers: {capacity: 2, size: 3}\ngoal: []\n")
    assert "unknown number 'size'" in out
    sol = _solve(tmp_path, dom, "problem: p\nnumbers: {capacity: 2}\ngoal: p(2) and p(capacity - 2)\n")
    assert sol.cost == 2


def test_int_is_built_in_but_parameters_over_integers_are_ranges(tmp_path):
    assert "'int' is built in and cannot be declared" in _errors(tmp_path, "domain: d\ntypes: [int]\n")
    dom = "domain: d\npredicates:\n  p: [int]\nactions:\n  a:\n    parameters: {n: int}\n    effect: p(?n)\n"
    assert "parameter 'n' of 'a' needs a range, not 'int'" in _errors(tmp_path, dom)


def test_range_bounds_cannot_use_parameters_but_quantifier_ranges_can(tmp_path):
    dom = "domain: d\npredicates:\n  p: [int, int]\nactions:\n  a:\n" \
          "    parameters: {n: 0..3, m: \"0..?n\"}\n    effect: p(?n, ?m)\n"
    assert "the range of 'm' uses the parameter '?n': a range may use only integers and problem numbers" \
        in _errors(tmp_path, dom)
    dom = "domain: d\npredicates:\n  p: [int]\nactions:\n  a:\n    parameters: {n: 1..3}\n" \
          "    precondition: \"forall ?k - 1..?n - 1: p(?k)\"\n    effect: p(?n)\n"
    sol = _solve(tmp_path, dom, "problem: p\ngoal: p(3)\n")
    assert sol.plan == [("a", (1,)), ("a", (2,)), ("a", (3,))]


def test_parameter_question_mark_is_optional(tmp_path):
    dom = "domain: d\ntypes: [t]\npredicates:\n  p: [t]\nactions:\n  a:\n    parameters:\n      ?x: t\n" \
          "    effect: p(?x)\n"
    sol = _solve(tmp_path, dom, "problem: p\nobjects: {t: [k]}\ngoal: p(k)\n")
    assert sol.plan == [("a", ("k",))]


def test_costs_integer_non_negative(tmp_path):
    base = "domain: d\nfunctions:\n  x: []\nactions:\n  a:\n    precondition: x < 2\n    effect: x += 1\n"
    assert "an action cost must be an integer or an expression" in _errors(tmp_path, base + "    cost: 1.5\n")
    assert "action 'a' has a negative cost" in _errors(tmp_path, base + "    cost: -1\n")
    sol = _solve(tmp_path, base + "    cost: 2 * x + 1\n", "problem: p\ninit: [x = 0]\ngoal: x = 2\n")
    assert sol.cost == 4  # 1 + 3: the cost is evaluated in the state before each step
    with pytest.raises(TampError, match="negative cost"):
        _solve(tmp_path, base + "    cost: x - 1\n", "problem: p\ninit: [x = 0]\ngoal: x = 2\n")


def test_skill_arguments_are_parameters_constants_or_integers(tmp_path):
    dom = "domain: d\ntypes: [t]\npredicates:\n  p: [t]\nactions:\n  a:\n    parameters: {x: t}\n" \
          "    effect: p(?x)\n    skill: grab(?x, 1 + 1)\n"
    assert "skill arguments must be parameters or constants, not '(1 + 1)'" in _errors(tmp_path, dom)


def test_constraints_need_a_mode_and_no_free_variables(tmp_path):
    dom = "domain: d\ntypes: [t]\npredicates:\n  p: [t]\nconstraints:\n  c1: p(?x)\n  c2: forbid p(?x)\n"
    out = _errors(tmp_path, dom)
    assert "in constraint (expected 'forbid <formula>' or 'always <formula>')" in out
    assert "unbound variable '?x'" in out


def test_forbid_and_always_are_complements(tmp_path):
    base = "domain: d\nfunctions:\n  x: []\nactions:\n  up:\n    precondition: x < 5\n    effect: x += 1\n" \
           "  jump:\n    precondition: x = 0\n    effect: x := 5\n    cost: 10\n"
    prob = "problem: p\ninit: [x = 0]\ngoal: x = 5\n"
    free = _solve(tmp_path, base, prob)
    forbid = _solve(tmp_path, base + "constraints:\n  c: forbid x = 3\n", prob)
    always = _solve(tmp_path, base + "constraints:\n  c: always x != 3\n", prob)
    assert free.cost == 5 and free.graph.num_states == 6
    # x = 3 is removed, and with it x = 4, which only x = 3 leads to: the plan must jump
    for sol in (forbid, always):
        assert sol.cost == 10 and sol.plan == [("jump", ())]
        assert sol.graph.num_states == 4 and sol.graph.pruned["c"] == 1


def test_type_and_comparison_errors_of_the_reference(tmp_path):
    dom = "domain: d\ntypes: [side]\npredicates:\n  at: [side]\nfunctions:\n  f: [side]\nactions:\n  a:\n" \
          "    parameters: {x: side, y: side}\n    precondition:\n      - ?x < ?y\n      - at(?x) = at(?y)\n" \
          "      - f(?x)\n      - abs(1, 2) > 0\n    effect: at(?x)\n"
    out = _errors(tmp_path, dom)
    assert "objects can only be compared with = and !=, not '<'" in out
    assert "cannot compare a formula with '='" in out
    assert "expected a formula, got the numeric expression 'f(?x)'" in out
    assert "abs() takes 1 argument, got 2" in out


def test_subtypes_are_accepted_where_the_parent_is_expected(tmp_path):
    dom = "domain: d\ntypes:\n  place:\n  room: place\npredicates:\n  at: [place]\n  big: [room]\n" \
          "actions:\n  go:\n    parameters: {r: place}\n    effect: at(?r)\n"
    d, p = load_files(tmp_path, {"d.yaml": dom, "p.yaml": "problem: p\nobjects: {room: [hall], place: [yard]}\n"
                                 "goal: at(hall) and at(yard)\n"}, "d.yaml", "p.yaml")
    assert sorted(a.label for a in ground(d, p).actions) == ["go(hall)", "go(yard)"]
    bad = dom.replace("effect: at(?r)", "effect: big(?r)")
    assert "type mismatch: argument 1 of 'big' is '?r'" in _errors(tmp_path, bad)


def test_problem_for_another_domain(tmp_path):
    out = _errors(tmp_path, LAMP, "problem: p\ndomain: river\ngoal: lit\n")
    assert "this problem is for domain 'river', not 'lamp'" in out


def test_a_state_graph_that_grows_forever_hits_max_states(tmp_path):
    dom = "domain: d\nfunctions:\n  x: []\nactions:\n  up:\n    effect: x += 1\n"
    write_files(tmp_path, {"d.yaml": dom, "p.yaml": "problem: p\ninit: [x = 0]\ngoal: x = 1\n"})
    code, out = run_cli(["run", "d.yaml", "p.yaml", "--max-states", "100"], tmp_path)
    assert code == 2 and "the state graph has more than 100 states" in out


# ------------------------------------------------------------- refreshing the doc


def refresh_doc() -> None:
    """Rewrite every run block of the doc with tamp's real output and exit code.

    ``python -m tests.test_language_doc`` (from the repository root) after a
    deliberate change of tamp's messages or output; review the diff. A block
    marked ``trim`` keeps the first two lines, ``...`` and the last line.
    """
    import tempfile

    doc = DOC.read_text(encoding="utf-8").splitlines()
    for b, files in reversed(walk()):  # from the end, so earlier line numbers stay valid
        trim = b.arg.endswith("trim")
        shown: list[str] = []
        with tempfile.TemporaryDirectory() as tmp:
            write_files(Path(tmp), files)
            for cmd in [ln for ln in b.text.splitlines() if ln.startswith("$ tamp ")]:
                code, output = run_cli(shlex.split(cmd[2:])[1:], Path(tmp))
                lines = output.rstrip("\n").splitlines()
                if trim and len(lines) > 3:
                    lines = lines[:2] + ["   ..."] + lines[-1:]
                shown += [cmd] + lines
        i = b.line - 1
        doc[i] = f"<!-- run: exit={code}{' trim' if trim else ''} -->"
        j = i + 1
        while not doc[j].startswith("```"):
            j += 1
        k = j + 1
        while not doc[k].startswith("```"):
            k += 1
        doc[j + 1:k] = shown
    DOC.write_text("\n".join(doc) + "\n", encoding="utf-8")


if __name__ == "__main__":
    refresh_doc()
