"""Review 47 of issue 9: the loader's messages and limits (defects 5, 8-12, 14-16, 7's loading part).

Each test names the defect it pins down; the reviewer's inputs are rebuilt here from their text.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys

import pytest

from tamp.errors import InputError
from tamp.lang import yamlio
from tamp.lang.load import load_texts
from tamp.lang.yamlio import MAX_ALIAS_NODES_CAP, Limits, parse_yaml
from tests.conftest import DOMAINS, PROBLEMS, ROOT, text_errors
from tests.lang.test_limits import laughs


def _tamp(*argv: str, env: dict | None = None, memory: int | None = None,
          timeout: float = 60) -> subprocess.CompletedProcess:
    """``tamp ARGV`` in a subprocess, with ``memory`` bytes of address space if given."""
    def limit() -> None:
        if memory:
            resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    return subprocess.run([sys.executable, "-m", "tamp.cli", *argv], cwd=ROOT, capture_output=True, text=True,
                          timeout=timeout, preexec_fn=limit, env={**os.environ, **(env or {})})


def _one_error(proc: subprocess.CompletedProcess) -> str:
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tamp: error: "), lines
    return lines[0]


_errors = text_errors


# ------------------------------------------------------------------ 5. the alias limit and memory


@pytest.mark.parametrize("value", ["99999999999999999999", "1e30", str(MAX_ALIAS_NODES_CAP + 1), "inf", "-1", "5.5"])
def test_an_alias_limit_beyond_the_cap_is_refused_naming_the_maximum(tmp_path, value):
    f = tmp_path / "lol.yaml"
    f.write_text(laughs())
    line = _one_error(_tamp("validate", str(f), env={"TAMP_MAX_ALIAS_NODES": value}, timeout=20))
    assert f"TAMP_MAX_ALIAS_NODES={value!r} is not a whole number from 0 to {MAX_ALIAS_NODES_CAP:,}" in line


def test_the_cap_itself_is_accepted(monkeypatch):
    monkeypatch.setenv("TAMP_MAX_ALIAS_NODES", str(MAX_ALIAS_NODES_CAP))
    assert Limits.from_env().max_alias_nodes == MAX_ALIAS_NODES_CAP


def test_aliases_within_the_limit_that_do_not_fit_in_memory_are_one_error():
    """A MemoryError while the aliases are copied is an error naming the limit, not a traceback."""
    import tempfile

    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(laughs(levels=7, width=8))  # 2.4 million values through aliases, some 400 MB as objects
    try:
        proc = _tamp("validate", f.name, env={"TAMP_MAX_ALIAS_NODES": str(MAX_ALIAS_NODES_CAP)},
                     memory=300_000_000)
    finally:
        os.unlink(f.name)
    line = _one_error(proc)
    assert "does not fit in memory once its YAML aliases are expanded" in line, line
    assert f"the alias limit is {MAX_ALIAS_NODES_CAP:,} values (TAMP_MAX_ALIAS_NODES" in line


def test_a_memory_error_while_converting_is_an_input_error(monkeypatch):
    def boom(self, node):
        raise MemoryError

    monkeypatch.setattr(yamlio._Converter, "convert", boom)
    with pytest.raises(InputError) as e:
        parse_yaml("domain: d\n", "d.yaml", Limits(max_alias_nodes=500))
    assert "does not fit in memory" in e.value.message and "500 values" in e.value.hint


def test_the_alias_limit_error_names_the_line_of_the_costliest_anchor():
    with pytest.raises(InputError) as e:
        parse_yaml(laughs(), "lol.yaml")
    # a8 (line 11) is copied by no alias; a7, line 10, by the nine of a8: the biggest share
    assert str(e.value.location) == "lol.yaml:10:7", e.value.render()
    assert "copied by 10 aliases" in e.value.hint


# ------------------------------------------------------------------ 11. a type written twice in objects


RIVER = (DOMAINS / "river.yaml").read_text()
DEFAULT = (PROBLEMS / "default.yaml").read_text()


def test_a_type_given_twice_in_objects_is_reported_once():
    """dup2.yaml: 'bank: [wolf]' before 'bank: [left, right]'; the second list's objects are still declared."""
    problem = DEFAULT.replace("  item: [wolf, goat, cabbage]\n", "  item: [wolf, goat, cabbage]\n  bank: [wolf]\n")
    assert problem != DEFAULT
    errors = _errors(RIVER, problem)
    assert [e.split(": ", 1)[1] for e in errors] == [
        "duplicate object 'wolf' (first declared at problem.yaml:5:10)",
        "duplicate key 'bank' (first given at line 6)"], errors


def test_a_constants_type_given_twice_declares_both_lists():
    domain = "domain: d\ntypes: [t]\nconstants:\n  t: [a]\n  t: [b]\npredicates: {p: [t]}\n" \
             "actions:\n  go: {effect: p(b)}\n"
    assert _errors(domain) == ["domain.yaml:5:3: duplicate key 't' (first given at line 4)"]


# ------------------------------------------------------------------ 12. domain errors with the others


MULTI = """domain: multi
types: [item]
predicates:
  at: [itme]
  held: [item]
actions:
  a:
    parameters: {x: item}
    effect: held(?x, ?x)
  b:
    parameters: {x: item}
    effect: held(?x)
    skill: teleport(?x)
"""


def test_an_unknown_skill_is_reported_with_the_files_other_errors():
    errors = _errors(MULTI)
    assert "domain.yaml:13:12: action 'b' binds the unknown skill 'teleport' (known: move-empty, pick, place, " \
           "transfer)" in errors, errors
    assert len(errors) == 3, errors


def test_an_unknown_skill_alone_is_reported_once_by_tamp_validate(tmp_path):
    f = tmp_path / "sk1.yaml"
    f.write_text("domain: s\ntypes: [item]\npredicates:\n  held: [item]\nactions:\n  b:\n"
                 "    parameters: {x: item}\n    effect: held(?x)\n    skill: teleport(?x)\n")
    assert _one_error(_tamp("validate", str(f))).endswith(
        "sk1.yaml:9:12: action 'b' binds the unknown skill 'teleport' (known: move-empty, pick, place, transfer)")


def test_the_loaders_skill_names_are_the_skills():
    from tamp.lang.model import SKILL_NAMES
    from tamp.refine.skills import SKILLS

    assert SKILL_NAMES == set(SKILLS)


RANGE_B = "domain: r\nnumbers: {capacity: 3}\nfunctions:\n  load: []\nactions:\n  b:\n    parameters:\n" \
          "      k: 0..load\n    effect: load += ?k\n"


def test_a_range_over_a_bare_nullary_function_is_refused_by_the_domain_alone_at_the_range():
    assert _errors(RANGE_B) == [
        "domain.yaml:8:13: the range of 'k' uses the function 'load': a range may use only integers and problem "
        "numbers (give a fixed range and bound it in the precondition, e.g. '?k <= load')"]


# ------------------------------------------------------------------ 8. a problem number too large


KITCHENISH = """domain: k
types: [tray]
numbers: [capacity]
functions:
  load: [tray]
actions:
  put:
    parameters: {t: tray}
    effect: load(?t) += 1
constraints:
  tray-limit: "forbid exists ?t - tray: load(?t) > capacity"
"""


@pytest.mark.parametrize("value", [5_000_000_000_000_000_000, -(2**62) - 1])
def test_a_problem_number_beyond_2_62_is_blamed_on_the_problems_numbers_entry(value):
    problem = f"problem: p\ndomain: k\nobjects: {{tray: [t1]}}\nnumbers: {{capacity: {value}}}\n" \
              "init: [load(t1) = 0]\ngoal: load(t1) = 1\n"
    errors = _errors(KITCHENISH, problem)
    assert errors == [f"problem.yaml:4:21: number 'capacity' is {value:,}, beyond +-2**62 ({2**62:,}) "
                      "(the graph builder computes in 64-bit integers: give a smaller value)"], errors


def test_a_domain_numbers_default_beyond_2_62_is_refused_where_given():
    errors = _errors(KITCHENISH.replace("numbers: [capacity]", f"numbers: {{capacity: {2**62 + 1}}}"))
    assert errors == [f"domain.yaml:3:21: the default of number 'capacity' is {2**62 + 1:,}, beyond +-2**62 "
                      f"({2**62:,}) (the graph builder computes in 64-bit integers: give a smaller value)"], errors


def test_the_number_limit_is_the_graph_builders():
    from tamp.lang.load import NUMBER_LIMIT
    from tamp.task.vec import SAFE_LIMIT

    assert NUMBER_LIMIT == SAFE_LIMIT


def test_a_number_at_the_limit_is_accepted():
    problem = f"problem: p\ndomain: k\nobjects: {{tray: [t1]}}\nnumbers: {{capacity: 3000000000}}\n" \
              "init: [load(t1) = 0]\ngoal: load(t1) = 1\n"
    assert load_texts(KITCHENISH, "domain.yaml", problem, "problem.yaml")[1].numbers == {"capacity": 3_000_000_000}


# ------------------------------------------------------------------ 9. commas in a flow mapping, an unclosed '{'


FM = """domain: f
types: [item, bank]
predicates:
  at: [item, bank]
constants: {item: [w], bank: [l]}
actions:
  a: {effect: at(w, l), cost: 1}
"""


def test_a_comma_inside_a_flow_mapping_gets_the_mapping_hint_once():
    assert _errors(FM) == [
        "domain.yaml:7:19: unexpected end of expression in effect (YAML splits a '{a: b, c: d}' mapping at every "
        "comma: write one 'key: value' line per entry, or quote the value)"]


def test_a_comma_inside_a_flow_list_keeps_the_list_hint():
    errors = _errors(FM.replace("  a: {effect: at(w, l), cost: 1}", "  a:\n    effect: [at(w, l)]"))
    assert len(errors) == 1 and "YAML splits a '[a, b]' list at every comma" in errors[0], errors


@pytest.mark.parametrize("text,where,closer,rest", [
    ("domain: f\nactions:\n  a:\n    parameters: {x: object, y: object\n    effect: p(?x)\n", "4:17", "}",
     "; YAML read line 5 as more of it"),
    ("domain: f\ntypes: {a: object, b\n", "2:8", "}", ""),
    ("domain: f\ntypes: [a, b\npredicates: {}\n", "2:8", "]", "; YAML read line 3 as more of it"),
])
def test_an_unclosed_flow_collection_says_the_closer_is_missing(text, where, closer, rest):
    what = "mapping" if closer == "}" else "list"
    opener = "{" if closer == "}" else "["
    assert _errors(text) == [f"domain.yaml:{where}: YAML syntax error: the '{opener}' of this {what} is never "
                             f"closed: the '{closer}' is missing (end the {what} with '{closer}'{rest})"]


def test_a_flow_mapping_over_several_lines_is_not_called_unclosed():
    text = "domain: f\nactions:\n  a:\n    parameters: {x: object,\n                 y: p(?x)}\n"
    errors = _errors(text)
    assert len(errors) == 1 and "never closed" not in errors[0] and "YAML splits at every comma" in errors[0], errors


# ------------------------------------------------------------------ 10. the hint of 'forall'/'when' effect text


COND = """domain: c
types: [item]
predicates:
  p: [item]
actions:
  b:
    parameters: {x: item}
    effect:
      - EFFECT
"""


@pytest.mark.parametrize("effect,block,body", [
    ("forall ?y - item: not p(?y)", "- forall: ?y - item", "- not p(?y)"),
    ("when p(?x): not p(?x)", "- when: p(?x)", "- not p(?x)"),
    ("'when p(?x): not p(?x)'", "- when: p(?x)", "- not p(?x)"),
])
def test_block_effect_text_gets_the_block_list_form_never_a_flow_list(effect, block, body):
    [error] = _errors(COND.replace("EFFECT", effect))
    assert f"write the block '{block}', then 'then:' on the next line and below it one '{body}' line" in error
    assert "then: [EFFECTS]" not in error and "not 'then: [...]'" in error


def test_the_hint_followed_literally_is_a_valid_domain():
    """The block the hint describes, written out, loads (the old hint's 'then: [not p(?y)]' was a syntax error)."""
    from tamp.lang.load import domain_from_text

    d, _ = domain_from_text(COND.replace("      - EFFECT", "      - forall: ?y - item\n        then:\n"
                                         "          - not p(?y)"), "domain.yaml")
    assert d.actions["b"].effects[0].variables


# ------------------------------------------------------------------ 16. a file that is not a puzzle


def test_a_readme_given_as_the_problem_does_not_look_like_a_puzzle_file():
    line = _one_error(_tamp("run", "domains/river.yaml", "README.md", "--rerun", "off"))
    assert line.startswith("tamp: error: README.md:"), line
    assert "this does not look like a tamp problem file: YAML cannot read it (mapping values are not allowed " \
           "here) and no 'problem:' line comes before (a problem file is YAML starting with 'problem: NAME', " \
           "or PDDL; is this the right file?)" in line


@pytest.mark.parametrize("text,what", [
    ("hello world\n", "'hello world'"),
    ("- a\n- b\n", "a list"),
    ("a: 1\nb: 2\n", "a mapping of other keys (a, b)"),
])
def test_yaml_that_is_not_a_puzzle_is_one_error(text, what):
    assert _errors(text) == [
        f"domain.yaml:1:1: this does not look like a tamp domain file: its top level is {what}, not a mapping "
        "with 'domain:' (a domain file starts with 'domain: NAME', its keys among actions, constants, "
        "constraints, description, domain, functions, numbers, predicates, types; is this the right file?)"]
    [error] = _errors(RIVER, text)
    assert error.startswith(f"problem.yaml:1:1: this does not look like a tamp problem file: its top level is {what}")


def test_a_puzzle_with_a_syntax_error_keeps_the_syntax_error():
    [error] = _errors("domain: d\npredicates:\n  p: [object]\n   q: [object]\n")
    assert "YAML syntax error" in error and "does not look like" not in error


# ------------------------------------------------------------------ 15. messages


LAMP = """domain: lamp
predicates:
  lit: []
numbers: {capacity: 3}
functions:
  f: []
actions:
  on:
    effect: lit
    cost: COST
"""


@pytest.mark.parametrize("cost,expected", [
    ("abc", "domain.yaml:10:11: unknown name 'abc' (a number is wanted here: an integer, a problem number or a "
            "function; known: capacity, f)"),
    ("1e3", "domain.yaml:10:11: '1e3' is not a number here: numbers are integers written out, no exponent "
            "(write 1000)"),
    ("2 * 5E2 + 1", "domain.yaml:10:15: '5E2' is not a number here: numbers are integers written out, no exponent "
                    "(write 500)"),
    ("capacitx", "domain.yaml:10:11: unknown name 'capacitx' (did you mean 'capacity'?)"),
])
def test_cost_messages(cost, expected):
    assert _errors(LAMP.replace("COST", cost)) == [expected]


def test_a_fraction_in_an_effect_says_numbers_are_integers():
    errors = _errors(LAMP.replace("    effect: lit\n", "    effect: f += 1.5\n").replace("    cost: COST\n", ""))
    assert errors == ["domain.yaml:9:18: '1.5' is a fraction: numbers are integers here (scale the quantity to "
                      "whole units, e.g. tenths or cents)"]


def test_a_look_alike_character_is_named_with_its_code_point():
    errors = _errors(LAMP.replace("    effect: lit\n", "    precondition: not \u0430\n    effect: lit\n")
                     .replace("    cost: COST\n", ""))
    assert errors == ["domain.yaml:9:23: unexpected character '\u0430' (U+0430 CYRILLIC SMALL LETTER A) in formula "
                      "(names and operators are ASCII: it looks like 'a'; retype it)"]


def test_an_unbound_variable_in_a_constraint_or_goal_is_not_told_to_be_a_parameter():
    domain = LAMP.replace("    cost: COST\n", "") + "constraints:\n  d: \"forbid f > ?x\"\n"
    assert _errors(domain) == ["domain.yaml:11:18: unbound variable '?x' (a constraint has no parameters: bind it "
                               "with exists or forall)"]
    [error] = _errors(LAMP.replace("    cost: COST\n", ""), "problem: p\ndomain: lamp\ninit: [f = 0]\ngoal: f > ?y\n")
    assert error == "problem.yaml:4:11: unbound variable '?y' (the goal has no parameters: bind it with exists or " \
                    "forall)"


def test_an_unknown_domain_key_lists_every_key():
    [error] = _errors("domain: d\nfoo: 1\n")
    assert error == "domain.yaml:2:1: unknown key 'foo' in the domain (known: actions, constants, constraints, " \
                    "description, domain, functions, numbers, predicates, types)"


def test_a_range_bounded_by_its_own_parameter_gets_no_self_referencing_hint():
    [error] = _errors(LAMP.replace("    cost: COST\n", "    parameters:\n      k: 0..?k\n"))
    assert "'?k <= ?k'" not in error and error.startswith("domain.yaml:11:13: the range of 'k' uses '?k' itself")


def test_a_refused_tag_is_one_error_its_value_unread():
    text = "domain: lamp\npredicates:\n  lit: []\nactions:\n  on:\n    effect: !!str lit\n  off:\n" \
           "    effect: !!python/object/apply:os.system [\"echo PWNED\"]\n"
    assert _errors(text) == ["domain.yaml:8:13: YAML tag 'tag:yaml.org,2002:python/object/apply:os.system' is not "
                             "allowed (puzzle files are plain data: remove the tag)"]


def test_errors_outside_a_refused_tag_are_still_reported():
    text = "domain: lamp\npredicates:\n  lit: []\nactions:\n  off:\n    effect: !custom lit\n" \
           "    precondition: lot\n"
    errors = _errors(text)
    assert len(errors) == 2 and "unknown name 'lot'" in errors[1], errors


# ------------------------------------------------------------------ 14, 15: the docs agree with the behaviour


DOC = (ROOT / "docs" / "language.md").read_text()


def test_a_one_item_init_loads_and_the_docs_say_so():
    _, p = load_texts(LAMP.replace("    cost: COST\n", ""), "domain.yaml",
                      "problem: p\ndomain: lamp\ninit: lit\ngoal: lit\n", "problem.yaml")
    assert ("lit",) in p.init_facts
    assert "always a list, even of one item" not in DOC and "the fact alone: `init: at(a)`" in DOC


def test_the_docs_say_what_1e3_is():
    import yaml

    assert yaml.safe_load("x: 1e3")["x"] == "1e3" and yaml.safe_load("x: 0x10")["x"] == 16
    assert "`1e3` and `0x10` are numbers" not in DOC and "`1e3` is not a number" in DOC
    assert f"to at most {MAX_ALIAS_NODES_CAP:,}" in DOC


# ------------------------------------------------------------------ 7. loading a large problem: honest stages


def _facts_problem(n: int) -> str:
    """A hanoi problem of ``n`` plain init facts (on(dI, dJ)), some 20 bytes each."""
    disks = max(2, int(n ** 0.5) + 1)
    names = [f"d{i}" for i in range(disks)]
    rows = [f"  - on({names[i // disks]}, {names[i % disks]})" for i in range(n)]
    return ("problem: big\ndomain: hanoi\nobjects:\n  disk: [" + ", ".join(names) + "]\n  peg: [left]\ninit:\n"
            + "\n".join(rows) + "\ngoal: on(d0, left)\n")


def test_every_stage_of_a_large_read_is_in_the_log_composing_included(caplog):
    import logging

    from tamp.lang.load import problem_from_text, load_domain

    text = _facts_problem(60_000)
    assert len(text) >= yamlio.LOG_STAGES_CHARS
    domain = load_domain(DOMAINS / "hanoi.yaml")
    with caplog.at_level(logging.DEBUG, logger="tamp.lang"):
        problem_from_text(text, "p.yaml", domain)
    records = [(r.levelname, r.getMessage()) for r in caplog.records]
    messages = [m for _, m in records]
    assert ("INFO", f"p.yaml: composing the YAML ({len(text) / 1e6:.1f} MB)") in records  # -v: before the wait
    assert any(m.startswith("p.yaml: YAML composed in ") and "turned into located values in" in m for m in messages)
    assert any(m.startswith("read init: 60,000 facts and 0 values checked in ") and "for this stage alone" in m
               for m in messages), messages
    [whole] = [m for m in messages if m.startswith("read p.yaml: 60,000 init facts in ")]
    assert "(YAML " in whole and ", checks " in whole and "init entries/s over the whole read" in whole


def test_the_log_order_is_the_order_of_the_stages(caplog):
    import logging

    from tamp.lang.load import problem_from_text, load_domain

    domain = load_domain(DOMAINS / "hanoi.yaml")
    with caplog.at_level(logging.DEBUG, logger="tamp.lang"):
        problem_from_text(_facts_problem(60_000), "p.yaml", domain)
    messages = [r.getMessage() for r in caplog.records]
    order = [next(i for i, m in enumerate(messages) if m.startswith(p)) for p in
             ("p.yaml: composing the YAML", "p.yaml: YAML composed in", "read init:", "read p.yaml:")]
    assert order == sorted(order)


def test_a_small_file_logs_no_composing_line(caplog):
    import logging

    from tamp.lang.load import load

    with caplog.at_level(logging.DEBUG, logger="tamp.lang"):
        load(DOMAINS / "river.yaml", PROBLEMS / "default.yaml")
    assert not any("composing" in r.getMessage() for r in caplog.records)


def test_the_objects_of_a_large_read_are_frozen_out_of_later_collections():
    """The first collection after the pause walked every object of the file (seconds for a million facts)."""
    import gc

    before = gc.get_freeze_count()
    try:
        with yamlio.paused_gc():
            kept = [(i, str(i)) for i in range(yamlio.FREEZE_AFTER + 10_000)]
        assert gc.isenabled() and gc.get_freeze_count() >= before + len(kept)
        assert gc.get_count()[0] < 1000
    finally:
        gc.unfreeze()


def test_the_docs_say_what_the_size_of_a_million_facts_depends_on():
    assert "A million init facts\n  take about 19 MB" not in DOC and "take about 19 MB" not in DOC
    assert "depends on the length of the names" in DOC
