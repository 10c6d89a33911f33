"""tamp's model -> YAML domain and problem text, for 'tamp convert --to yaml'.

The output is meant to be read and edited: one line per precondition,
effect and init fact, expressions in tamp's infix syntax, a header saying
where the files came from. Whatever cannot be written in tamp's syntax (a
name it would parse differently) is refused by name.

Every part of the model is written: types, constants, predicates,
functions, numbers, actions (with their costs, skills, ``distinct`` and
``unordered`` groups), constraints, and the problem's objects, numbers,
init, goal and scene; the ``description`` texts, which the model does not
hold, are read from the YAML input (``tamp.pddl.convert.yaml_notes``). Before anything is
written the texts are loaded again and compared with the model
(``check_reads_back``): a part that would read back differently is refused
by name, never dropped.
"""

from __future__ import annotations

import json
import re
from dataclasses import replace
from pathlib import Path

import yaml

from tamp.errors import Location, TampError
from tamp.lang import expr as E
from tamp.lang.model import ROOT_TYPE, Domain, Problem
from tamp.pddl.sexp import Source, find_word

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*\Z")

# what each PDDL requirement becomes in tamp's YAML
REQUIREMENT_NOTES = {
    ":strips": "plain preconditions and add/delete effects",
    ":typing": "'types:' and typed parameters",
    ":negative-preconditions": "'not' in preconditions",
    ":disjunctive-preconditions": "'or' and 'implies'",
    ":equality": "'=' between objects",
    ":existential-preconditions": "'exists ?x - t: ...'",
    ":universal-preconditions": "'forall ?x - t: ...'",
    ":quantified-preconditions": "'exists' and 'forall'",
    ":conditional-effects": "'when:' / 'then:' blocks in 'effect:'",
    ":adl": "'not', 'or', 'implies', '=', 'exists', 'forall' and 'when:' blocks",
    ":action-costs": "'cost:' of each action",
    ":numeric-fluents": "'functions:' and +=, -=, := effects",
    ":fluents": "'functions:' and +=, -=, := effects",
    ":constants": "'constants:'",
}


class NotExpressible(TampError):
    """A PDDL name or construct that tamp's YAML syntax cannot write; ``name`` is looked up to locate it."""

    def __init__(self, message: str, hint: str, name: str):
        super().__init__(message, hint)
        self.name = name


NAME_RULE = ("tamp's names start with a letter or '_', then letters, digits and '_', with single '-' "
             "between them, and are not a keyword")


def _why_not(n: str) -> str:
    """Which part of the name rule ``n`` breaks."""
    if n in E.KEYWORDS:
        return f"'{n}' is a keyword of tamp's formulas ({', '.join(sorted(E.KEYWORDS))})"
    if not (n[:1].isascii() and (n[:1].isalpha() or n[:1] == "_")):
        return f"it starts with {E._char(n[:1])}"  # beyond ASCII its code point: 'а' shows as 'a' otherwise
    if "--" in n:
        return "it has '--'"
    if n.endswith("-"):
        return "it ends with '-'"
    bad = next((c for c in n if not (c.isascii() and (c.isalnum() or c in "_-"))), "?")
    return f"it holds {E._char(bad)}"


def _check_name(n: str, what: str) -> str:
    """``n``, checked: tamp's parser must read it as this one name."""
    if not _NAME.match(n) or n in E.KEYWORDS:
        twin = E.ascii_twin(n) if not n.isascii() else None  # 'l\u0435ft': the letter named, the name it looks like
        raise NotExpressible(f"the {what} '{n}' cannot be written in tamp's YAML syntax: {_why_not(n)}",
                             f"names are ASCII: rename it '{twin}' in the PDDL file" if twin else
                             f"{NAME_RULE}: rename it in the PDDL file", n)
    return n


def locate_name(name: str, sources: list[tuple[str, str]]) -> Location | None:
    """Where ``name`` is first written in the (file, text) sources, outside ';' comments: for a refusal."""
    for file, text in sources:
        pos = find_word(text, name)
        if pos is not None:
            return Source(text, file).loc(pos)
    return None


def _key(n: str, what: str) -> str:
    """A checked name as YAML text that reads back as this string (``yes``, ``off``, ``null`` are quoted)."""
    return _word(_check_name(n, what))


def _word(n: str) -> str:
    """A name as a YAML key or flow-list item: plain when YAML reads it back as the same string."""
    try:
        if yaml.safe_load(f"{n}: [{n}]") == {n: [n]}:
            return n
    except yaml.YAMLError:  # not plain YAML at all: quoted below, as a name YAML would misread is
        pass
    return json.dumps(n)


def _scalar(s: str) -> str:
    """``s`` as a YAML scalar: plain when YAML reads it back unchanged, else double-quoted."""
    try:
        if yaml.safe_load(f"k: {s}") == {"k": s}:
            return s
    except yaml.YAMLError:  # not plain YAML at all: quoted below, as a scalar YAML would misread is
        pass
    return json.dumps(s)


def _text(e: E.Expr) -> str:
    s = E.unparse(e)
    return s[1:-1] if isinstance(e, E.Arith) else s


def _conjuncts(e: E.Expr) -> list[E.Expr]:
    if isinstance(e, E.And):
        return list(e.operands)
    if isinstance(e, E.BoolConst) and e.value:
        return []
    return [e]


def _names(e: E.Expr):
    for x in E.walk(e):
        if isinstance(x, (E.Atom, E.FTerm)):
            yield (x.pred if isinstance(x, E.Atom) else x.func), "predicate or function"
        elif isinstance(x, E.Obj):
            yield x.name, "object"
        elif isinstance(x, E.Var):
            yield x.name, "variable"
        elif isinstance(x, E.Quantified):
            for d in x.variables:
                yield d.name, "variable"


def _expr(e: E.Expr) -> str:
    for n, what in _names(e):
        _check_name(n, what)
    return _scalar(_text(e))


def _type(t) -> str:
    return _word(t) if isinstance(t, str) else _text(t)


def _header(sources: list[str], requirements: list[str], what: str, unit_costs: bool = False,
            from_pddl: bool = True) -> list[str]:
    if from_pddl:
        lines = [f"# {what} converted from PDDL by 'tamp convert' from {', '.join(sources)}.",
                 "# PDDL is case-insensitive: every name is lower case here.",
                 "# The PDDL files' ';' comments are not carried over (the reader keeps no comments)."]
    else:  # YAML -> YAML: the normal form, which names no input file, so that rewriting it changes nothing
        lines = [f"# {what} in the normal form of 'tamp convert --to yaml'.",
                 "# The YAML files' '#' comments are not carried over."]
    if unit_costs:
        lines += ["# The PDDL problem has no '(:metric minimize (total-cost))', so PDDL asks for the fewest steps:",
                  "# every action costs 1 here, and the domain's '(increase (total-cost) ...)' effects are left out,",
                  "# so that this pair asks what the PDDL pair asks. With a metric, 'cost:' lines keep them."]
    if requirements:
        lines.append("# PDDL requirements and where they are in this file:")
        lines += [f"#   {r}: {REQUIREMENT_NOTES.get(r, 'not used here')}" for r in requirements]
    return lines


def domain_yaml(d: Domain, sources: list[str], requirements: list[str], unit_costs: bool = False,
                from_pddl: bool = True, notes: dict | None = None) -> str:
    notes = notes or {}
    out = _header(sources, requirements, f"The domain '{d.name}'", unit_costs, from_pddl)
    out.append(f"domain: {_key(d.name, 'domain name')}")
    if "domain" in notes:
        out += _data("description", notes["domain"], "")
    types = {t: p for t, p in d.types.items() if t != ROOT_TYPE}
    if types:
        out.append("types:")
        out += [f"  {_key(t, 'type')}: {_word(p)}" for t, p in types.items()]
    if d.constants:
        out.append("constants:")
        out += _by_type(d.constants)
    for key, sigs in (("predicates", d.predicates), ("functions", d.functions)):
        if sigs:
            out.append(f"{key}:")
            out += [f"  {_key(n, key[:-1])}: [{', '.join(map(_word, s.arg_types))}]" for n, s in sigs.items()]
    if d.numbers:
        if all(v is None for v in d.numbers.values()):  # no defaults: every problem sets them
            out.append(f"numbers: [{', '.join(_key(n, 'number') for n in d.numbers)}]")
        else:
            out.append("numbers:")
            out += [f"  {_key(n, 'number')}:" + ("" if v is None else f" {v}") for n, v in d.numbers.items()]
    if d.actions:
        out.append("actions:")
    for a in d.actions.values():
        out.append(f"  {_key(a.name, 'action')}:")
        if a.name in notes.get("actions", {}):
            out += _data("description", notes["actions"][a.name], "    ")
        if a.parameters:
            params = ", ".join(f"{_key(p.name, 'parameter')}: {_type(p.type)}" for p in a.parameters)
            out.append(f"    parameters: {{{params}}}")
        for key, groups in (("distinct", a.distinct), ("unordered", a.unordered)):
            if groups:
                lists = [f"[{', '.join(_key(n, 'parameter') for n in g)}]" for g in groups]
                out.append(f"    {key}: {lists[0] if len(lists) == 1 else '[' + ', '.join(lists) + ']'}")
        pre = _conjuncts(a.precondition)
        if pre:
            out.append("    precondition:")
            out += [f"      - {_expr(c)}" for c in pre]
        out += _effects(a.effects)
        if a.cost != E.Int(1):
            out.append(f"    cost: {_expr(a.cost)}")
        if a.skill is not None:
            for arg in a.skill.args:
                for n, what in _names(arg):
                    _check_name(n, what)
            call = f"{a.skill.name}({', '.join(E.unparse(x) for x in a.skill.args)})"
            out.append(f"    skill: {_scalar(call)}")
    if d.constraints:
        out.append("constraints:")
        out += [f"  {_word(c.name)}: {_expr(c.expr)}" for c in d.constraints.values()]
    return "\n".join(out) + "\n"


def _effects(effects: tuple[E.Effect, ...]) -> list[str]:
    if not effects:
        return ["    effect: []"]
    out = ["    effect:"]
    i = 0
    while i < len(effects):
        eff = effects[i]
        if eff.condition is None and not eff.variables:
            out.append(f"      - {_expr(eff)}")
            i += 1
            continue
        j = i  # one block for the run of effects under the same condition and variables
        while j < len(effects) and effects[j].condition == eff.condition and effects[j].variables == eff.variables:
            j += 1
        first = "-"
        if eff.variables:
            decls = ", ".join(f"?{_check_name(v.name, 'variable')} - "
                              f"{_check_name(v.type, 'type') if isinstance(v.type, str) else _text(v.type)}"
                              for v in eff.variables)
            out.append(f"      {first} forall: {_scalar(decls)}")
            first = " "
        if eff.condition is not None:
            out.append(f"      {first} when: {_expr(eff.condition)}")
            first = " "
        out.append(f"      {first} then:")
        out += [f"          - {_expr(replace(x, condition=None, variables=()))}" for x in effects[i:j]]
        i = j
    return out


def _by_type(objects: dict[str, str]) -> list[str]:
    groups: dict[str, list[str]] = {}
    for o, t in objects.items():
        groups.setdefault(t, []).append(_key(o, "object"))
    return [f"  {_word(t)}: [{', '.join(names)}]" for t, names in groups.items()]


def _atom(key: tuple) -> str:
    for a in key:
        if isinstance(a, str):
            _check_name(a, "name")
    return f"{key[0]}({', '.join(map(str, key[1:]))})" if len(key) > 1 else str(key[0])


def problem_yaml(d: Domain, p: Problem, sources: list[str], requirements: list[str], unit_costs: bool = False,
                 from_pddl: bool = True, notes: dict | None = None) -> str:
    notes = notes or {}
    out = _header(sources, requirements, f"The problem '{p.name}'", unit_costs, from_pddl)
    out.append(f"problem: {_key(p.name, 'problem name')}")
    out.append(f"domain: {_word(d.name)}")
    if "problem" in notes:
        out += _data("description", notes["problem"], "")
    own = {o: t for o, t in p.objects.items() if o not in d.constants}
    if own:
        out.append("objects:")
        out += _by_type(own)
    if p.numbers:  # every value, the domain's defaults too: the problem says what it solves
        out.append("numbers:")
        out += [f"  {_key(n, 'number')}: {v}" for n, v in p.numbers.items()]
    out.append("init:")
    out += [f"  - {_atom(f)}" for f in sorted(p.init_facts, key=lambda f: tuple(map(str, f)))]
    out += [f"  - {_atom(k)}{'()' if len(k) == 1 else ''} = {v}" for k, v in sorted(p.init_values.items(),
                                                                                 key=lambda kv: tuple(map(str, kv[0])))]
    if not p.init_facts and not p.init_values:
        out[-1] = "init: []"
    goal = _conjuncts(p.goal)
    out.append("goal:" if goal else "goal: []  # empty: the initial state is a goal state already")
    out += [f"  - {_expr(g)}" for g in goal]
    if p.scene is not None:
        out += _data("scene", _plain(p.scene), "")
    return "\n".join(out) + "\n"


def _plain(v):
    """A scene or a description as plain data: the loader keeps YAML values with their lines (``Y``)."""
    return v.plain() if hasattr(v, "plain") else v


class _Dumper(yaml.SafeDumper):
    """Block lists indented under their key, as tamp's own files are written."""

    def increase_indent(self, flow: bool = False, indentless: bool = False):
        return super().increase_indent(flow, False)


_BREAKS = ("\x85", "\u2028", "\u2029")  # line breaks to YAML 1.1 besides '\n' and '\r': written raw, they fold


def _str(dumper: yaml.SafeDumper, s: str):
    """A text of several lines as a '|' block, as it is written by hand (PyYAML quotes it if it must); a text
    with a line break other than '\n' double-quoted, where PyYAML escapes it ('\\L'), so that it reads back."""
    if any(b in s for b in _BREAKS) or "\r" in s:
        return dumper.represent_scalar("tag:yaml.org,2002:str", s, style='"')
    block = "\n" in s.rstrip("\n") and not s.endswith("\n\n")
    return dumper.represent_scalar("tag:yaml.org,2002:str", s, style="|" if block else None)


_Dumper.add_representer(str, _str)


def _data(key: str, value, indent: str) -> list[str]:
    """``key: value`` for free-form YAML data (a scene, a description): leaf lists and mappings on one line."""
    options = {"Dumper": _Dumper, "sort_keys": False, "allow_unicode": True, "width": 1_000_000}
    if not isinstance(value, (dict, list)) or not value:
        lines = yaml.dump({key: value}, default_flow_style=False, **options).rstrip("\n").split("\n")
    else:
        lines = yaml.dump(value, default_flow_style=None, **options).rstrip("\n").split("\n")  # not at U+2028
        lines = [f"{key}: {lines[0]}"] if len(lines) == 1 else [f"{key}:"] + ["  " + line for line in lines]
    return [indent + line for line in lines]


def _model_parts(d: Domain, p: Problem) -> list[tuple[str, object]]:
    """The parts of a loaded pair that a rewrite must keep, by name (for a refusal that says which)."""
    parts: list[tuple[str, object]] = [
        ("the domain's name", d.name), ("the types", d.types), ("the constants", d.constants),
        ("the predicates", d.predicates), ("the functions", d.functions), ("the domain's numbers", d.numbers),
        ("the actions", list(d.actions))]
    parts += [(f"the action '{n}'", a) for n, a in d.actions.items()]
    parts += [("the constraints", list(d.constraints))]
    parts += [(f"the constraint '{n}'", c) for n, c in d.constraints.items()]
    parts += [("the problem's name", p.name), ("the objects", p.objects), ("the problem's numbers", p.numbers),
              ("the init facts", p.init_facts), ("the init values", p.init_values), ("the goal", p.goal),
              ("the scene", _plain(p.scene))]
    return parts


def check_reads_back(d: Domain, p: Problem, texts: list[str], files: list[str], notes: dict | None = None) -> None:
    """Refuse, naming the part, when the written texts would not load into the very model they were made from
    (or would not give back the descriptions ``notes``)."""
    from tamp.errors import ErrorList
    from tamp.lang.load import domain_from_text, problem_from_text
    from tamp.pddl.convert import yaml_notes

    hint = "this is a bug of 'tamp convert': please report it with the input files; nothing was written"
    try:
        d2, _ = domain_from_text(texts[0], files[0])
        p2, _ = problem_from_text(texts[1], files[1], d2)
    except (ErrorList, TampError) as e:
        first = e.errors[0].render() if isinstance(e, ErrorList) and e.errors else str(e)
        raise TampError(f"the YAML written for '{d.name}' / '{p.name}' would not load: {first}", hint) from None
    for (what, before), (_, after) in zip(_model_parts(d, p), _model_parts(d2, p2)):
        if before != after:
            raise TampError(f"{what} cannot be written in tamp's YAML so that it reads back the same", hint)
    if yaml_notes((files[0], texts[0]), (files[1], texts[1])) != (notes or {}):
        raise TampError("the descriptions cannot be written in tamp's YAML so that they read back the same", hint)


def write_yaml(d: Domain, p: Problem, out_dir: Path, sources: list[str], requirements: list[str],
               stems: tuple[str, str], texts_in: list[tuple[str, str]] = (), unit_costs: bool = False,
               from_pddl: bool = True, notes: dict | None = None) -> list[Path]:
    """Write DIR/STEM.yaml for the domain and the problem; every name is checked before a file is written.

    ``texts_in`` are the input files' (name, text), to locate a name that YAML cannot hold; ``unit_costs``
    says that the PDDL problem had no metric (the header says why the costs are gone); ``notes`` are the
    YAML input's descriptions (``tamp.pddl.convert.yaml_notes``). The texts are loaded again before they are written: a
    part of the model they would not give back is refused (``check_reads_back``)."""
    try:
        texts = [domain_yaml(d, sources, requirements, unit_costs, from_pddl, notes),
                 problem_yaml(d, p, sources, requirements, unit_costs, from_pddl, notes)]
    except NotExpressible as e:
        e.location = locate_name(e.name, list(texts_in))
        raise
    paths = [out_dir / f"{stems[0]}.yaml", out_dir / f"{stems[1]}.yaml"]
    check_reads_back(d, p, texts, [str(path) for path in paths], notes)
    from tamp.outfiles import write_atomic

    for path, text in zip(paths, texts):
        write_atomic(path, text)
    return paths
