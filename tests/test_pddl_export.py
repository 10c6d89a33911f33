"""The PDDL export against the planners that read it: same optimum, same plans, same state graph.

Needs the ``[bench]`` extra: Fast Downward (``up-fast-downward``, whose
translator also gives the exported task's ground actions and axioms here)
and unified-planning's plan validator.
"""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tamp.lang.load import load
from tamp.pddl.writer import Export, ExportError, export, write_pddl
from tamp.task.ground import ground
from tamp.task.graph import build_graph
from tamp.task.solve import solve_task

from tests.conftest import DOMAINS, PROBLEMS, load_text

pytest.importorskip("unified_planning", reason="the [bench] extra (unified-planning's plan validator) is not installed")
_FD_SPEC = importlib.util.find_spec("up_fast_downward")
if _FD_SPEC is None or not _FD_SPEC.submodule_search_locations:
    pytest.skip("the [bench] extra (up-fast-downward) is not installed", allow_module_level=True)
FD = Path(list(_FD_SPEC.submodule_search_locations)[0]) / "downward" / "fast-downward.py"


def _pairs() -> list[tuple[str, str]]:
    names = {yaml.safe_load(f.read_text())["domain"]: f.name for f in sorted(DOMAINS.glob("*.yaml"))}
    return [(names[yaml.safe_load(p.read_text())["domain"]], p.name) for p in sorted(PROBLEMS.glob("*.yaml"))]


PAIRS = _pairs()
REVIEW = Path(__file__).parent / "pddl" / "export-review"  # inputs a new user's review of the export found wrong



def _tamp(domain: str, problem: str):
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    return d, p, solve_task(d, p, "dijkstra")


def _fd_cost(tmp: Path, files: list[Path]) -> float | None:
    proc = subprocess.run([sys.executable, str(FD), *map(str, files), "--search", "astar(blind())"],
                          cwd=tmp, capture_output=True, text=True, timeout=120)
    plan = tmp / "sas_plan"
    if not plan.exists():
        assert proc.returncode in (11, 12), proc.stdout[-2000:] + proc.stderr[-2000:]
        return None
    m = re.search(r"; cost = (\d+)", plan.read_text())
    return float(m.group(1))


@pytest.mark.parametrize("domain,problem", PAIRS)
def test_fast_downward_finds_tamps_optimum(domain, problem, tmp_path):
    d, p, sol = _tamp(domain, problem)
    files = write_pddl(d, p, tmp_path)
    assert [f.name for f in files] == [f"{p.name}-domain.pddl", f"{p.name}.pddl"]
    cost = _fd_cost(tmp_path, files)
    assert cost == (sol.cost if sol else None)


# ------------------------------------------------------------------ plans through the validator

def _state(sg, node: int, problem) -> tuple[frozenset, dict]:
    """A graph node as (facts, values), static facts included, for evaluating plan parameters."""
    fluent = set(sg.task.facts)
    static = frozenset(f for f in problem.init_facts if f not in fluent)
    values = dict(zip(sg.task.variables, map(int, sg.values(node))))
    return frozenset(sg.true_facts(node)) | static, values


def _pddl_plan(ex: Export, d, p, sol) -> list[str]:
    return [ex.plan_step(d, p, s.action, s.args, _state(sol.graph, s.source, p)) for s in sol.steps]


def _validate(ex: Export, plan: list[str], tmp: Path):
    from unified_planning.engines import SequentialPlanValidator
    from unified_planning.io import PDDLReader

    (tmp / "d.pddl").write_text(ex.domain_text)
    (tmp / "p.pddl").write_text(ex.problem_text)
    (tmp / "plan").write_text("\n".join(plan) + "\n")
    reader = PDDLReader()
    problem = reader.parse_problem(str(tmp / "d.pddl"), str(tmp / "p.pddl"))
    return SequentialPlanValidator().validate(problem, reader.parse_plan(problem, str(tmp / "plan")))


@pytest.mark.parametrize("domain,problem", PAIRS)
def test_tamps_plan_is_valid_on_the_export(domain, problem, tmp_path):
    from unified_planning.engines import ValidationResultStatus

    d, p, sol = _tamp(domain, problem)
    assert sol
    ex = export(d, p)
    res = _validate(ex, _pddl_plan(ex, d, p, sol), tmp_path)
    assert res.status == ValidationResultStatus.VALID, res.reason
    if not ex.unit_cost:
        (metric_value,) = res.metric_evaluations.values()
        assert float(metric_value) == sol.cost


def _unconstrained(domain_file: Path) -> str:
    text = domain_file.read_text()
    return text[:text.index("constraints:")]


@pytest.mark.parametrize("domain,problem,bad", [
    # the farmer takes the wolf: the goat eats the cabbage on the left bank
    ("river.yaml", "default.yaml", [("carry", ("wolf", "left", "right"))]),
    # two missionaries cross: three cannibals outnumber the one left behind
    ("missionaries.yaml", "missionaries-3-3.yaml", [("cross", (2, 0, "left", "right"))]),
])
def test_a_plan_through_an_unsafe_state_is_rejected(domain, problem, bad, tmp_path):
    """The compiled precondition forbids the unsafe step, which the same domain without constraints allows."""
    from unified_planning.engines import FailedValidationReason, ValidationResultStatus

    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    free_d, free_p = load_text(_unconstrained(DOMAINS / domain), (PROBLEMS / problem).read_text())
    free = export(free_d, free_p)
    sol = solve_task(free_d, free_p)  # only for its graph: the states the plan steps start from
    sg = sol.graph
    node, lines = 0, []
    for name, args in bad:
        step = next((key, dst) for dst, key, _c in sg.successors(node)
                    if sg.action(key).name == name and tuple(sg.action(key).args) == args)
        lines.append(free.plan_step(free_d, free_p, name, args, _state(sg, node, free_p)))
        node = step[1]
    # without the constraint every step is applicable: the plan fails only for not reaching the goal
    res = _validate(free, lines, tmp_path)
    assert (res.status, res.reason) == (ValidationResultStatus.INVALID, FailedValidationReason.UNSATISFIED_GOALS)
    ex = export(d, p)
    res = _validate(ex, lines, tmp_path)
    assert (res.status, res.reason) == (ValidationResultStatus.INVALID, FailedValidationReason.INAPPLICABLE_ACTION)
    assert "1-th action instance" in res.log_messages[0].message  # the unsafe step itself


# ------------------------------------------------------------------ the state graphs are equal

def _pddl_graph(ex: Export, d, tmp: Path):
    """States (facts, values), edges (src, dst, cost) and goal states of the exported task.

    Ground actions and axioms from Fast Downward's translator (its own grounding of the files);
    the successor function and the stratified axiom evaluation are this test's, a few lines each.
    """
    from fast_downward.translate import axiom_rules, instantiate, normalize, options, pddl_parser

    (tmp / "d.pddl").write_text(ex.domain_text)
    (tmp / "p.pddl").write_text(ex.problem_text)
    options.set_options([str(tmp / "d.pddl"), str(tmp / "p.pddl")])
    task = pddl_parser.open(domain_filename=str(tmp / "d.pddl"), problem_filename=str(tmp / "p.pddl"))
    normalize.normalize(task)
    _reach, fluents, actions, goals, axioms, _ = instantiate.explore(task)
    axioms, layers = axiom_rules.handle_axioms(actions, axioms, goals, "max")
    axioms = [a for a in axioms if not a.effect.negated]
    derived = {a.effect for a in axioms}
    by_layer: dict[int, list] = {}
    for a in axioms:
        by_layer.setdefault(layers.get(a.effect, 0), []).append(a)
    init = frozenset(a for a in task.init if hasattr(a, "predicate") and a in fluents and a not in derived)

    def holds(lit, facts):
        return (lit.negate() not in facts) if lit.negated else (lit in facts)

    def closure(state):
        facts = set(state)
        for layer in sorted(by_layer):
            changed = True
            while changed:
                changed = False
                for ax in by_layer[layer]:
                    if ax.effect not in facts and all(holds(c, facts) for c in ax.condition):
                        facts.add(ax.effect)
                        changed = True
        return facts

    def successors(state):
        facts = closure(state)
        for op in actions:
            if all(holds(c, facts) for c in op.precondition):
                dels = {e for cond, e in op.del_effects if all(holds(c, facts) for c in cond)}
                adds = {e for cond, e in op.add_effects if all(holds(c, facts) for c in cond)}
                yield (state - dels) | adds, op.cost

    seen, todo, edges, goal_states = {init}, [init], set(), set()
    while todo:
        s = todo.pop()
        if goals is not None and all(holds(g, closure(s)) for g in goals):
            goal_states.add(s)
        for t, cost in successors(s):
            edges.add((s, t, cost))
            if t not in seen:
                seen.add(t)
                todo.append(t)
    fname = {v: k for k, v in _fnames(ex, d).items()}
    value_of = {name: v for v, name in ex.number_names.items()}

    def as_tamp(state):
        facts, values = set(), set()
        for a in state:
            args = tuple(value_of.get(x, x) for x in a.args)
            if a.predicate in fname:
                values.add(((fname[a.predicate], *args[:-1]), args[-1]))
            else:
                facts.add((a.predicate, *args))
        return frozenset(facts), frozenset(values)

    return ({as_tamp(s) for s in seen}, {(as_tamp(s), as_tamp(t), float(c)) for s, t, c in edges},
            {as_tamp(s) for s in goal_states})


def _fnames(ex: Export, d) -> dict[str, str]:
    """tamp function -> the exported predicate holding its value (read back from the domain text)."""
    out = {}
    for f in d.functions:
        m = re.search(rf"\((\S+) [^)]*\)  ; (?:numeric state variable|static function) {re.escape(f)}:", ex.domain_text)
        out[f] = m.group(1)
    return out


def _tamp_graph(d, p):
    sg = build_graph(ground(d, p)).expand_all()
    statics = {f for f in p.init_facts if f not in set(sg.task.facts)}

    def state(i):
        facts = frozenset(sg.true_facts(i))
        return facts, frozenset(zip(sg.task.variables, map(int, sg.values(i))))

    states = [state(i) for i in range(sg.num_states)]
    src, dst, _act, cost = sg.edge_arrays()
    edges = {(states[s], states[t], float(c)) for s, t, c in zip(src.tolist(), dst.tolist(), cost.tolist())}
    return set(states), edges, {states[i] for i in sg.goals}, statics


@pytest.mark.parametrize("domain,problem", [
    ("river.yaml", "default.yaml"),
    ("missionaries.yaml", "missionaries-3-3.yaml"),
    ("bridge.yaml", "bridge-4.yaml"),
    ("hanoi.yaml", "hanoi-3.yaml"),
    ("sorting.yaml", "sorting.yaml"),
    ("jealous-husbands.yaml", "jealous-husbands.yaml"),  # three of its actions are written ground
])
def test_the_exported_state_graph_is_tamps_safe_state_graph(domain, problem, tmp_path):
    """The strongest check of the constraint compilation: states, edges with costs, goal states."""
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    states, edges, goals, statics = _tamp_graph(d, p)
    pstates, pedges, pgoals = _pddl_graph(export(d, p), d, tmp_path)
    # FD's grounding drops static atoms from states; tamp's states never held them
    pstates = {(f - statics, v) for f, v in pstates}
    assert pstates == states
    assert {(s[0] - statics, s[1]) for s in pgoals} == goals
    strip = {((a[0] - statics, a[1]), (b[0] - statics, b[1]), c) for a, b, c in pedges}
    assert strip == edges
    assert len(states) > 1 and edges


# ------------------------------------------------------------------ semantics and refusals

def test_an_unsafe_initial_state_exports_an_unsolvable_task(tmp_path):
    """tamp: an unsafe initial state has no safe state and no plan, even when the goal holds there."""
    d, p = load_text(_river_text(), """
problem: unsafe-start
domain: river-crossing
objects: {item: [wolf, goat], bank: [left, right]}
init:
  - farmer-at(right)
  - at(wolf, left)
  - at(goat, left)
  - opposite(left, right)
  - opposite(right, left)
  - eats(wolf, goat)
goal: at(wolf, left)
""")
    assert not solve_task(d, p)
    files = write_pddl(d, p, tmp_path)
    assert "initial state violates unattended-meal" in files[1].read_text()
    assert _fd_cost(tmp_path, files) is None


def _river_text() -> str:
    return (DOMAINS / "river.yaml").read_text()


def test_numbers_beyond_the_bound_are_refused():
    d, p = load_text("""
domain: counter
functions: {x: []}
actions:
  inc:
    effect: x += 1
""", """
problem: far
domain: counter
init: [x = 0]
goal: x = 400
""")
    with pytest.raises(ExportError, match=r"number objects for 0\.\.256 or more .*more than its limit of 256\): "
                                          r"the numeric variable x takes 0\.\.256"):
        export(d, p)


def test_a_state_dependent_cost_is_refused():
    d, p = load_text("""
domain: meter
functions: {x: []}
actions:
  step:
    precondition: x < 3
    effect: x += 1
    cost: x + 1
""", """
problem: three
domain: meter
init: [x = 0]
goal: x = 3
""")
    with pytest.raises(ExportError, match="cost of action step depends on the state"):
        export(d, p)


def test_hanoi_is_plain_strips_that_pyperplan_solves(tmp_path):
    """No constraint, unit costs, static sizes: the export is positive STRIPS with typing."""
    exe = Path(sys.executable).parent / "pyperplan"
    if not exe.exists():
        pytest.skip("pyperplan (the [bench] extra) is not installed")
    d, p, sol = _tamp("hanoi.yaml", "hanoi-3.yaml")
    ex = export(d, p)
    assert ex.fragment == "strips"
    dom, prob = write_pddl(d, p, tmp_path)
    subprocess.run([str(exe), "-s", "bfs", str(dom), str(prob)], cwd=tmp_path, check=True, capture_output=True,
                   timeout=120)
    plan = [ln for ln in Path(str(prob) + ".soln").read_text().splitlines() if ln.strip()]
    assert len(plan) == sol.cost == 7


def test_a_problem_named_like_the_domain_file_gets_its_own_file(tmp_path):
    d, p = load_text("""
domain: lamp
predicates: {lit: []}
actions:
  switch-on:
    precondition: not lit
    effect: lit
""", """
problem: lamp-domain
domain: lamp
goal: lit
""")
    dom, prob = write_pddl(d, p, tmp_path)
    assert dom != prob and dom.read_text().startswith("; Generated by tamp") and "(:goal (lit))" in prob.read_text()


def test_two_problems_of_one_domain_export_into_one_directory(tmp_path):
    """The domain file declares the problem's numbers: a second export must not replace the first's."""
    dom = (REVIEW / "c-d.yaml").read_text()
    first = write_pddl(*load_text(dom, (REVIEW / "c3-p.yaml").read_text()), tmp_path)
    text = first[0].read_text()
    second = write_pddl(*load_text(dom, (REVIEW / "c-p.yaml").read_text()), tmp_path)
    assert first[0] != second[0] and first[0].read_text() == text
    assert "Specific to problem" in text
    assert _fd_cost(tmp_path, first) is not None and _fd_cost(tmp_path, second) is not None


def _solves_like_tamp(d, p, tmp_path) -> Export:
    """Fast Downward finds tamp's optimum on the export, and the validator accepts tamp's plan mapped onto it."""
    from unified_planning.engines import ValidationResultStatus

    sol = solve_task(d, p, "dijkstra")
    assert sol
    ex = export(d, p)
    files = write_pddl(d, p, tmp_path)
    assert _fd_cost(tmp_path, files) == sol.cost
    res = _validate(ex, _pddl_plan(ex, d, p, sol), tmp_path)
    assert res.status == ValidationResultStatus.VALID, res.reason
    return ex


def test_names_that_differ_only_in_case_are_renamed_apart(tmp_path):
    """PDDL is case-insensitive: types Box/box, predicates at/At, objects A/a were duplicates for FD."""
    d, p = load(REVIEW / "case-d.yaml", REVIEW / "case-p.yaml")
    ex = _solves_like_tamp(d, p, tmp_path)
    text = ex.domain_text + ex.problem_text
    assert "type Box -> box-1" in text and "predicate At -> at-1" in text and "object A -> a-1" in text
    names = re.findall(r"[A-Za-z][\w-]*", re.sub(r";[^\n]*", "", text))
    assert names == [n.lower() for n in names]


def test_parameters_functions_and_actions_differing_in_case_are_renamed_apart(tmp_path):
    d, p = load_text("""
domain: Vars
types: [T]
predicates: {P: [T], p: [T]}
functions: {F: [T]}
actions:
  Go:
    parameters: {X: T, x: T}
    precondition: P(?X) and p(?x) and F(?X) < 1
    effect:
      - F(?X) += 1
      - not P(?X)
""", """
problem: V
domain: Vars
objects: {T: [O, o]}
init: [P(O), p(o), F(O) = 0, F(o) = 0]
goal: F(O) = 1
""")
    ex = _solves_like_tamp(d, p, tmp_path)
    assert ":parameters (?x-1 - t ?x - t" in ex.domain_text and "(:goal (f o-1 n1))" in ex.problem_text


def test_a_user_function_named_total_cost_is_renamed(tmp_path):
    """The cost function is ``(total-cost)``: the user's function of that name must not be declared beside it."""
    d, p = load_text("""
domain: tolls
functions: {total-cost: []}
actions:
  pay:
    precondition: total-cost < 2
    effect: total-cost += 1
    cost: 3
""", """
problem: two
domain: tolls
init: [total-cost = 0]
goal: total-cost = 2
""")
    ex = _solves_like_tamp(d, p, tmp_path)
    assert "(total-cost-value ?value - num)" in ex.domain_text and "(total-cost) - number" in ex.domain_text


@pytest.mark.parametrize("domain,problem", [
    ("nb5-d.yaml", "nb5-p.yaml"),  # numbers: {unused: 5000}, never written as an object
    ("nb-d.yaml", "nb-p.yaml"),  # always x <= big (1000): a comparison, decided per number object
])
def test_numbers_only_compared_against_do_not_widen_the_range(domain, problem, tmp_path):
    d, p = load(REVIEW / domain, REVIEW / problem)
    ex = _solves_like_tamp(d, p, tmp_path)
    assert ex.numbers == range(0, 6)


def test_a_constraint_that_always_holds_after_adds_nothing_and_says_so():
    d, p = load(REVIEW / "nb-d.yaml", REVIEW / "nb-p.yaml")
    text = export(d, p).domain_text
    assert "constraint cap: holds after the action whatever the state before" in text
    assert "regressed through" not in text


def test_equalities_decided_on_sight_are_simplified_away(tmp_path):
    """Two counters kept apart: regressing the update of v(?c) once wrote (= ?new-v-2 ?new-v-2)."""
    d, p = load(REVIEW / "q-d.yaml", REVIEW / "q-p.yaml")
    ex = _solves_like_tamp(d, p, tmp_path)
    assert not re.search(r"\(= (\S+) \1\)", ex.domain_text)


def test_a_goal_on_a_function_value_is_an_atom_and_stays_strips(tmp_path):
    """goal x = 10 is (x n10), not (exists (?v - num) ...): pyperplan reads it."""
    d, p = load(REVIEW / "c-d.yaml", REVIEW / "c-p.yaml")
    ex = _solves_like_tamp(d, p, tmp_path)
    assert "(:goal (x n10))" in ex.problem_text and ex.fragment == "strips"


def test_a_goal_value_outside_the_number_range_is_decided_false_with_a_comment(tmp_path):
    d, p = load(REVIEW / "c-d.yaml", REVIEW / "c6-p.yaml")  # x = 300 with x <= 10
    assert not solve_task(d, p)
    ex = export(d, p)
    assert "(:goal (or))" in ex.problem_text and "x = 300 is decided false: 300 is outside" in ex.problem_text
    assert _fd_cost(tmp_path, write_pddl(d, p, tmp_path)) is None


def test_a_puzzle_without_integers_has_no_number_machinery():
    d, p = load(DOMAINS / "river.yaml", PROBLEMS / "default.yaml")
    ex = export(d, p)
    assert ex.number_names == {}
    assert not re.search(r"\bnum\b|\bn0\b|integers are objects", ex.domain_text + ex.problem_text)


@pytest.mark.parametrize("domain,problem,message", [
    ("big-d.yaml", "big-p.yaml",  # a parameter's range forces the numbers: named, with its place
     r"big-d\.yaml:5:3: the export needs number objects for 0\.\.300 \(301, more than its limit of 256\): "
     r"the parameter \?k of action look ranges over 0\.\.300 \(narrow that range"),
    ("c-d.yaml", "c5-p.yaml",  # a numeric variable forces them: named, at its declaration, with a bound to add
     r"c-d\.yaml:3:3: the export needs number objects for 0\.\.256 \(257, .*\): the numeric variable x takes "
     r"0\.\.256 in the reachable states \(bound the variable"),
    ("cp-d.yaml", "cp-p.yaml",  # user syntax, not Arith(op='+', ...)
     r"cp-d\.yaml:7:3: action go: an argument that is computed \(\?n \+ 1\) cannot be exported "
     r"\(.*bind the value to a parameter"),
    ("du-d.yaml", "du-p.yaml",
     r"du-d\.yaml:6:3: move\(a, a\) may update v\(a\) twice .*distinct: \[a, b\]"),
    ("rows-d.yaml", "rows-p.yaml",  # the user's variables, not x0 + (x1 + x2)
     r"rows-d\.yaml:7:3: action sx: the comparison x \+ y \+ z < 1000 relates 3 numbers .*\(split it"),
])
def test_refusals_speak_the_users_syntax_with_a_place_and_a_hint(domain, problem, message):
    from tamp.errors import ErrorList

    d, p = load(REVIEW / domain, REVIEW / problem)
    with pytest.raises((ExportError, ErrorList)) as info:  # several refusals are reported together
        export(d, p)
    assert re.search(message, str(info.value)), str(info.value)
    assert "Arith(" not in str(info.value) and "x0" not in str(info.value)


# ------------------------------------------------------------------ regression, by brute force

@pytest.mark.parametrize("domain,problem,values", [
    ("river.yaml", "default.yaml", ()),
    ("missionaries.yaml", "missionaries-3-3.yaml", range(0, 4)),
])
def test_regression_holds_before_exactly_when_the_constraint_holds_after(domain, problem, values):
    """Every state over the fluent facts (and small values), every binding: regress(F) now == F after."""
    import itertools

    from tamp.lang import expr as E
    from tamp.pddl.regress import EffectLiteral, NumericUpdate, regress, rename_bound
    from tamp.task.validate import Interpreter

    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    task = ground(d, p)
    it = Interpreter(d, p)
    statics = frozenset(f for f in p.init_facts if f not in set(task.facts))
    checked = 0
    for c in d.constraints.values():
        safe = E.Not(c.formula) if c.mode == "forbid" else c.formula
        for a in d.actions.values():
            params = {prm.name for prm in a.parameters}
            lits = [EffectLiteral(e.kind, e.target) for e in a.effects if e.kind in ("add", "del")]
            ups = [NumericUpdate(e.target, {"increase": E.Arith("+", e.target, e.value),
                                            "decrease": E.Arith("-", e.target, e.value),
                                            "assign": e.value}[e.kind]) for e in a.effects if e.kind not in ("add", "del")]
            reg = regress(rename_bound(safe, set(params)), lits, ups)
            names = [prm.name for prm in a.parameters]
            bindings = [dict(zip(names, ga.args)) for ga in task.actions if ga.name == a.name]
            for bits in itertools.product([False, True], repeat=len(task.facts)):
                facts = frozenset(f for f, b in zip(task.facts, bits) if b) | statics
                for vals in itertools.product(values, repeat=len(task.variables)):
                    vmap = dict(zip(task.variables, vals))
                    for env in bindings:
                        dels = {(e.target.pred, *(it.term(x, None, env) for x in e.target.args))
                                for e in a.effects if e.kind == "del"}
                        adds = {(e.target.pred, *(it.term(x, None, env) for x in e.target.args))
                                for e in a.effects if e.kind == "add"}
                        after_v = dict(vmap)
                        for u in ups:
                            key = (u.target.func, *(it.term(x, None, env) for x in u.target.args))
                            after_v[key] = it.num(u.value, (facts, vmap), env)
                        after = ((facts - dels) | adds, after_v)
                        assert it.holds(reg, (facts, vmap), env) == it.holds(safe, after, {}), (a.name, env, facts)
                        checked += 1
    assert checked > 1000


# ------------------------------------------------------------------ conditional effects

DOCS = Path(__file__).resolve().parent.parent / "docs"
PDDL_DIR = Path(__file__).resolve().parent / "pddl"


def _doc_file(name: str) -> str:
    """A file shown in docs/language.md (``<!-- file: NAME -->`` above its fenced block)."""
    text = (DOCS / "language.md").read_text()
    block = text[text.index(f"<!-- file: {name} -->"):]
    return block.split("```yaml\n", 1)[1].split("```", 1)[0]


# press a light: it and its neighbours toggle. The conditions read the very atoms the effects change
# (in the state before the action, as in PDDL: what regression assumes).
LIGHTS = """
domain: lights-out
types: [light]
predicates:
  lit: [light]
  near: [light, light]
actions:
  press:
    parameters: {l: light}
    effect:
      - when: lit(?l)
        then: not lit(?l)
      - when: not lit(?l)
        then: lit(?l)
      - forall: ?m - light
        when: near(?l, ?m) and lit(?m)
        then: not lit(?m)
      - forall: ?m - light
        when: near(?l, ?m) and not lit(?m)
        then: lit(?m)
"""
# a safety constraint every conditional effect of press touches
LIGHTS_SAFE = LIGHTS + """
constraints:
  crowded: >
    forbid exists ?x ?y - light, ?z - light: near(?x, ?y) and near(?y, ?z) and ?x != ?z and lit(?x) and lit(?y) and lit(?z)
"""
LIGHTS_PROBLEM = """
problem: four
domain: lights-out
objects: {light: [a, b, c, d]}
init:
  - lit(a)
  - lit(d)
  - near(a, b)
  - near(b, a)
  - near(b, c)
  - near(c, b)
  - near(c, d)
  - near(d, c)
goal: "forall ?x - light: not lit(?x)"
"""
# a conditional update whose value has no number object where its condition fails (x + 1 = 3 at x = 2)
METER = """
domain: meter
predicates: {done: []}
functions: {x: []}
actions:
  tick:
    effect:
      - when: x < 2
        then: x += 1
      - when: x >= 2
        then: done
"""
METER_PROBLEM = """
problem: to-two
domain: meter
init: [x = 0]
goal: done
"""

# a numeric update under forall + when: expanded per box; at n(p) = 2 the update of p does not fire
TALLY = """
domain: tally
types: [box]
predicates:
  opened: [box]
functions:
  n: [box]
actions:
  open:
    parameters: {b: box}
    precondition: not opened(?b)
    effect: opened(?b)
  drop:
    effect:
      - forall: ?b - box
        when: opened(?b) and n(?b) < 2
        then: n(?b) += 1
"""
TALLY_PROBLEM = """
problem: two-one
domain: tally
objects: {box: [p, q]}
init: [n(p) = 0, n(q) = 0]
goal: n(p) = 2 and n(q) = 1
"""

# conditions under forall that read function values (bound by an exists in the condition), and a forall
# over an integer range (its bounds join the condition)
MARKS = """
domain: marks
types: [box]
predicates:
  full: [box]
  lit: [box]
functions:
  n: [box]
actions:
  fill:
    parameters: {b: box}
    precondition: n(?b) < 2
    effect: n(?b) += 1
  mark:
    effect:
      - forall: ?b - box
        when: n(?b) >= 2
        then: full(?b)
  glow:
    parameters: {k: 0..1}
    effect:
      - forall: ?b - box, ?j - 1..2
        when: n(?b) = ?j + ?k
        then: lit(?b)
"""
MARKS_PROBLEM = """
problem: two
domain: marks
objects: {box: [p, q]}
init: [n(p) = 0, n(q) = 1]
goal: full(p) and full(q) and lit(p) and not lit(q)
"""


def _conditional_cases():
    return {
        "briefcase-yaml": lambda: load_text(_doc_file("briefcase.yaml"), _doc_file("briefcase-problem.yaml")),
        "briefcase-pddl": lambda: load(PDDL_DIR / "briefcase-domain.pddl", PDDL_DIR / "briefcase-1.pddl"),
        "lights-out": lambda: load_text(LIGHTS, LIGHTS_PROBLEM),
        "lights-out-safe": lambda: load_text(LIGHTS_SAFE, LIGHTS_PROBLEM),
        "meter": lambda: load_text(METER, METER_PROBLEM),
        "tally": lambda: load_text(TALLY, TALLY_PROBLEM),
        "marks": lambda: load_text(MARKS, MARKS_PROBLEM),
    }


CONDITIONAL = _conditional_cases()


@pytest.mark.parametrize("case", sorted(CONDITIONAL))
def test_conditional_effects_export_tamps_task(case, tmp_path):
    """Fast Downward's optimum, the reachable state graph and plan validation all agree with tamp."""
    from unified_planning.engines import ValidationResultStatus

    from tamp.task.validate import validate

    d, p = CONDITIONAL[case]()
    assert any(e.condition is not None for a in d.actions.values() for e in a.effects)
    sol = solve_task(d, p, "dijkstra")
    assert sol and sol.cost >= 2
    ex = export(d, p)
    # a conditional add or delete is a (when ...); a conditional update is compiled into the precondition
    when = any(e.condition is not None and e.kind in ("add", "del") for a in d.actions.values() for e in a.effects)
    assert ex.fragment == "adl"
    assert (":conditional-effects" in ex.domain_text.split("(:requirements", 1)[1].split(")")[0]) == when
    assert ("(when " in ex.domain_text) == when
    files = write_pddl(d, p, tmp_path)
    assert _fd_cost(tmp_path, files) == sol.cost

    states, edges, goals, statics = _tamp_graph(d, p)
    pstates, pedges, pgoals = _pddl_graph(ex, d, tmp_path)
    assert {(f - statics, v) for f, v in pstates} == states
    assert {(s[0] - statics, s[1]) for s in pgoals} == goals
    assert {((a[0] - statics, a[1]), (b[0] - statics, b[1]), c) for a, b, c in pedges} == edges

    # tamp's plan is valid; a plan with one step left out (first, middle, last) is valid exactly when
    # tamp's validator says so
    n = len(sol.plan)
    plans = [sol.plan] + [sol.plan[:i] + sol.plan[i + 1:] for i in sorted({0, n // 2, n - 1})]
    verdicts = []
    for k, plan in enumerate(plans):
        v = validate(d, p, plan)
        pre = v.states + [v.states[-1]] * len(plan)  # past a failing step any state will do: it fails there
        lines = [ex.plan_step(d, p, name, args, _with_statics(pre[i], p)) for i, (name, args) in enumerate(plan)]
        (tmp_path / f"plan{k}").mkdir()
        res = _validate(ex, lines, tmp_path / f"plan{k}")
        assert (res.status == ValidationResultStatus.VALID) == v.ok, (case, plan, v.errors, res.reason)
        verdicts.append(v.ok)
    assert verdicts[0] and not all(verdicts)


def _with_statics(state, problem):
    facts, values = state
    return frozenset(facts) | frozenset(problem.init_facts), {**problem.init_values, **values}


@pytest.mark.parametrize("case", ["briefcase-pddl", "lights-out-safe", "tally"])
def test_conditional_effects_written_ground_keep_their_conditions(case, tmp_path, monkeypatch):
    """The ground fallback (every action ground here) keeps conditions and foralls: same optimum, same graph."""
    import tamp.pddl.writer as W

    monkeypatch.setattr(W, "GROUND_WIDTH", -1)
    d, p = CONDITIONAL[case]()
    sol = solve_task(d, p, "dijkstra")
    ex = export(d, p)
    assert ex.ground_steps and ("(when " in ex.domain_text or case == "tally")
    assert _fd_cost(tmp_path, write_pddl(d, p, tmp_path)) == sol.cost
    states, edges, goals, statics = _tamp_graph(d, p)
    pstates, pedges, pgoals = _pddl_graph(ex, d, tmp_path)
    assert {(f - statics, v) for f, v in pstates} == states
    assert {((a[0] - statics, a[1]), (b[0] - statics, b[1]), c) for a, b, c in pedges} == edges


@pytest.mark.parametrize("case", ["lights-out-safe", "briefcase-yaml"])
def test_regression_through_conditional_effects_by_brute_force(case):
    """Every state over the fluent facts, every binding: regress(F) before == F after, conditions read before.

    In lights-out the conditions read the very atoms their effects change.
    """
    import itertools

    from tamp.lang import expr as E
    from tamp.pddl.regress import TRUE, EffectLiteral, regress, rename_bound
    from tamp.task.validate import _instances, Interpreter

    d, p = CONDITIONAL[case]()
    if case == "briefcase-yaml":  # give it a constraint the forall + when touches
        d, p = load_text(_doc_file("briefcase.yaml") + """
constraints:
  apart: >
    forbid exists ?x ?y - portable, ?p - place: ?x != ?y and at(?x, ?p) and at(?y, ?p) and not case-at(?p)
""", _doc_file("briefcase-problem.yaml"))
    task = ground(d, p)
    it = Interpreter(d, p)
    statics = frozenset(f for f in p.init_facts if f not in set(task.facts))
    checked = 0
    for c in d.constraints.values():
        safe = E.Not(c.formula) if c.mode == "forbid" else c.formula
        for a in d.actions.values():
            lits = [EffectLiteral(e.kind, e.target, TRUE if e.condition is None else e.condition, e.variables)
                    for e in a.effects]
            taken = {prm.name for prm in a.parameters} | {v.name for e in a.effects for v in e.variables}
            reg = regress(rename_bound(safe, taken), lits, [])
            names = [prm.name for prm in a.parameters]
            bindings = [dict(zip(names, ga.args)) for ga in task.actions if ga.name == a.name]
            for bits in itertools.product([False, True], repeat=len(task.facts)):
                facts = frozenset(f for f, b in zip(task.facts, bits) if b) | statics
                for env in bindings:
                    fired = list(_instances(it, a.effects, (facts, {}), env))
                    key = {id(e): None for e, _ in fired}
                    assert key is not None
                    adds = {(e.target.pred, *(it.term(x, None, e2) for x in e.target.args)) for e, e2 in fired
                            if e.kind == "add"}
                    dels = {(e.target.pred, *(it.term(x, None, e2) for x in e.target.args)) for e, e2 in fired
                            if e.kind == "del"}
                    after = ((facts - dels) | adds, {})
                    assert it.holds(reg, (facts, {}), env) == it.holds(safe, after, {}), (a.name, env, facts)
                    checked += 1
    assert checked > 100


def test_two_conditional_updates_of_one_variable_are_refused():
    """tamp applies whichever fires (or adds them up); the export binds one new value per update."""
    d, p = load_text("""
domain: swing
predicates: {up: []}
functions: {x: []}
actions:
  flip:
    effect:
      - when: up
        then: [x += 1, not up]
      - when: not up
        then: [x -= 1, up]
""", """
problem: one
domain: swing
init: [x = 0, up]
goal: x = 1
""")
    assert solve_task(d, p)
    with pytest.raises(ExportError, match=r"flip\(\) may update x twice ") as e:
        export(d, p)
    assert e.value.hint


def test_an_update_tamp_skips_for_a_variable_without_value_is_refused():
    """tamp drops the update of n(q) (its condition is false when grounding); the export would read n(q)."""
    d, p = load_text("""
domain: part
types: [box]
predicates:
  counted: [box]
functions:
  n: [box]
actions:
  drop:
    effect:
      - forall: ?b - box
        when: counted(?b)
        then: n(?b) += 1
""", """
problem: p1
domain: part
objects: {box: [p, q]}
init: [counted(p), n(p) = 0]
goal: n(p) = 2
""")
    assert solve_task(d, p).cost == 2
    with pytest.raises(ExportError, match=r"drop\(\) may update n\(q\), which has no value"):
        export(d, p)


def _shape(d, p):
    """tamp's safe state graph as a networkx multigraph: which node starts, which are goals, what edges cost."""
    import networkx as nx

    sg = build_graph(ground(d, p)).expand_all()
    g = nx.MultiDiGraph()
    goals = set(sg.goals)
    g.add_nodes_from((i, {"mark": (i == 0, i in goals)}) for i in range(sg.num_states))
    src, dst, _act, cost = sg.edge_arrays()
    g.add_edges_from((s, t, {"cost": float(c)}) for s, t, c in zip(src.tolist(), dst.tolist(), cost.tolist()))
    return g, sg


@pytest.mark.parametrize("domain,problem", [
    ("river.yaml", "default.yaml"),
    ("missionaries.yaml", "missionaries-3-3.yaml"),  # numbers: functions become predicates over number objects
    ("bridge.yaml", "bridge-4.yaml"),  # costs from a static function
    ("hanoi.yaml", "hanoi-3.yaml"),
    ("sorting.yaml", "sorting.yaml"),
])
def test_yaml_to_pddl_to_yaml_gives_the_same_state_graph(domain, problem, tmp_path, capsys):
    """The round trip through both halves of 'tamp convert': the same states, transitions, costs and goals."""
    import networkx as nx
    from networkx.algorithms.isomorphism import categorical_multiedge_match, categorical_node_match

    from tamp.cli import main

    assert main(["convert", str(DOMAINS / domain), str(PROBLEMS / problem), "-o", str(tmp_path / "pddl")]) == 0
    dp, pp = capsys.readouterr().out.split()
    assert main(["convert", dp, pp, "-o", str(tmp_path / "yaml")]) == 0
    dy, py = capsys.readouterr().out.split()
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    g1, sg1 = _shape(d, p)
    g2, sg2 = _shape(*load(dy, py))
    assert g1.number_of_nodes() > 1 and g1.number_of_edges() > 0
    assert (g2.number_of_nodes(), g2.number_of_edges()) == (g1.number_of_nodes(), g1.number_of_edges())
    assert nx.is_isomorphic(g1, g2, node_match=categorical_node_match("mark", None),
                            edge_match=categorical_multiedge_match("cost", None))
    numbers = d.functions or any(not isinstance(x.type, str) for a in d.actions.values() for x in a.parameters)
    if not numbers:  # no number machinery: the states are the very same facts
        assert {sg1.describe(i) for i in range(sg1.num_states)} == {sg2.describe(i) for i in range(sg2.num_states)}



def test_a_conditional_second_update_is_refused_with_the_workaround():
    """Its condition can never hold here (?r != ?s), but the export writes conditional updates unconditionally."""
    d, p = load_text("""
domain: heat
types: [room]
functions: {temp: [room]}
actions:
  heat:
    parameters: {r: room}
    precondition: temp(?r) < 2
    effect:
      - temp(?r) += 1
      - forall: ?s - room
        when: ?r != ?s
        then:
          - temp(?s) += 1
""", """
problem: two
domain: heat
objects: {room: [a, b]}
init: [temp(a) = 0, temp(b) = 0]
goal: temp(a) = 2
""")
    assert solve_task(d, p).cost == 2  # tamp runs it
    with pytest.raises(ExportError, match=r"heat\(a\) may update temp\(a\) twice") as e:
        export(d, p)
    assert "its own action" in e.value.hint


ALL_REFUSALS_DOMAIN = """
domain: c
functions: {x: []}
predicates: {up: [], lit: []}
actions:
  inc:
    precondition: x() < 500
    effect: x() += 1
    cost: COST
  flip:
    effect:
      - when: up
        then: [x() += 1]
      - when: not up
        then: [x() -= 1]
  bump:
    effect: [x() += 1, x() += 2]
"""


@pytest.mark.parametrize("cost, expected", [
    ("x() + 1", ["the cost of action inc depends on the state", r"flip\(\) may update x twice",
                 r"bump\(\) may update x twice"]),
    ("2", [r"flip\(\) may update x twice", r"bump\(\) may update x twice"]),
])
def test_every_refusal_of_the_export_is_reported_at_once(cost, expected):
    """The export stopped at its first refusal: the user fixed one to meet the next."""
    from tamp.errors import ErrorList

    d, p = load_text(ALL_REFUSALS_DOMAIN.replace("COST", cost), "problem: cp\ndomain: c\ninit: [x() = 0]\n"
                     "goal: x() = 3\n")
    with pytest.raises(ErrorList) as e:
        export(d, p)
    messages = sorted(x.message for x in e.value.errors)
    assert len(messages) == len(expected), messages
    assert all(any(re.match(want, m) for m in messages) for want in expected), messages
    assert all(x.location is not None and x.location.line > 0 for x in e.value.errors)


def test_a_state_dependent_cost_alone_is_still_one_export_error():
    d, p = load_text(ALL_REFUSALS_DOMAIN.replace("COST", "x() + 1").split("  flip:")[0],
                     "problem: cp\ndomain: c\ninit: [x() = 0]\ngoal: x() = 3\n")
    with pytest.raises(ExportError, match="the cost of action inc depends on the state"):
        export(d, p)


def test_a_range_too_wide_by_itself_is_refused_before_the_states_are_explored(monkeypatch):
    """review 54, item 3: 'parameters: {n: 0..100000}' made convert explore a graph of ~10^10 transitions
    (1.27 GB in 25 s) before saying the range was too wide; what the domain says is enough."""
    from tamp.pddl import writer

    d, p = load_text("""
domain: n
functions: {x: []}
actions:
  b:
    parameters: {n: 0..100000}
    effect: x() := ?n
""", """
problem: p
domain: n
init: [x() = 0]
goal: x() = 99999
""")
    monkeypatch.setattr(writer._Writer, "_reachable_values",
                        lambda *a, **k: pytest.fail("the states were explored"), raising=True)
    with pytest.raises(ExportError, match=r"number objects for 0\.\.100000 \(100001, more than its limit of 256\): "
                                          r"the parameter \?n of action b ranges over 0\.\.100000"):
        export(d, p)
