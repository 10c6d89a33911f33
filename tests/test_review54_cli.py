"""CLI messages from review 54 (items 14 and 16): a file in the wrong place names the command it was given
to, and a number far too long for an option or a limit is said in a line, not echoed whole."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS

HUGE = "9" * 5000


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("command", ["validate", "explain", "graph", "run"])
def test_a_problem_given_as_the_domain_names_the_command_it_was_given_to(capsys, command):
    code, out, err = run(capsys, command, str(PROBLEMS / "default.yaml"), str(DOMAINS / "river.yaml"))
    assert code == 2
    assert f"(give the domain first: tamp {command} DOMAIN PROBLEM)" in err, err


@pytest.mark.parametrize("option", ["--max-states", "--max-bindings", "--seed"])
def test_a_number_of_5000_digits_for_an_option_is_one_short_line(capsys, option):
    with pytest.raises(SystemExit) as stop:  # argparse's usage error (the console script makes it exit 2)
        main(["run", str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"), option, HUGE])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err) < 800, err
    assert f"argument {option}: expected a whole number of at most 40 characters, got a number of 5,000 digits " \
           "(999999999999...)" in err


def test_a_limit_of_5000_digits_in_the_environment_is_one_short_line(capsys, monkeypatch):
    monkeypatch.setenv("TAMP_MAX_ALIAS_NODES", HUGE)
    code, out, err = run(capsys, "validate", str(DOMAINS / "river.yaml"))
    assert code == 2 and len(err) < 300, err
    assert "TAMP_MAX_ALIAS_NODES='999999999999'... (5,000 characters) is not a whole number" in err


@pytest.mark.parametrize("which, old, new, line, kind", [
    ("problem", "- farmer-at(left)", "- farmer-\u0430t(left)", 8, "init"),
    ("domain", "      - not farmer-at(?from)", "      - not farmer-\u0430t(?from)", 18, "effect"),
])
def test_a_look_alike_right_after_a_hyphen_is_named(capsys, tmp_path, which, old, new, line, kind):
    """review 54, item 8: 'farmer-\u0430t' (a Cyrillic a) said "unexpected '-'"; the letter is the cause."""
    domain, problem = DOMAINS / "river.yaml", PROBLEMS / "default.yaml"
    src = problem if which == "problem" else domain
    text = src.read_text()
    assert old in text
    f = tmp_path / src.name
    f.write_text(text.replace(old, new, 1))
    files = (str(domain), str(f)) if which == "problem" else (str(f), str(problem))
    code, out, err = run(capsys, "validate", *files)
    assert code == 2
    first = err.splitlines()[0]
    assert first.startswith(f"tamp: error: {f}:{line}:") and \
        f"unexpected character '\u0430' (U+0430 CYRILLIC SMALL LETTER A) in {kind}" in first, err


@pytest.mark.parametrize("ops, col", [("and or", 40), ("or and", 39), ("and and", 40)])
def test_two_operators_in_a_row_point_at_the_second(capsys, tmp_path, ops, col):
    """review 54, item 13: 'p and or q' said "unexpected 'q'" (the 'or' read as an atom)."""
    text = (DOMAINS / "river.yaml").read_text()
    old = "precondition: farmer-at(?from) and opposite(?from, ?to)"
    assert old in text
    f = tmp_path / "d.yaml"
    f.write_text(text.replace(old, f"precondition: farmer-at(?from) {ops} opposite(?from, ?to)"))
    code, out, err = run(capsys, "validate", str(f))
    first, second = ops.split()
    assert (code, err) == (2, f"tamp: error: {f}:25:{col}: '{second}' right after '{first}' in formula (two "
                              "operators in a row: remove one, or put a formula between them)\n")


def test_a_list_item_indented_deeper_than_the_one_above_says_so(capsys, tmp_path):
    """review 54, item 10: YAML folds the deeper '- ' line into the item above; the '-' it then finds was
    blamed with the generic hint."""
    text = (PROBLEMS / "default.yaml").read_text()
    assert "\n  - at(wolf, left)\n" in text
    f = tmp_path / "p.yaml"
    f.write_text(text.replace("\n  - at(wolf, left)\n", "\n    - at(wolf, left)\n", 1))
    code, out, err = run(capsys, "validate", str(DOMAINS / "river.yaml"), str(f))
    assert (code, err) == (2, f"tamp: error: {f}:9:5: unexpected '-' in init (this '- ' line is indented deeper "
                              "than the item above, so YAML read it as that item's next line: indent the '- ' "
                              "lines of a list alike)\n")


RANGE_DOMAIN = ("domain: x\nnumbers: {cap: 3}\nfunctions: {f: []}\npredicates: {p: [int]}\nactions:\n  a:\n"
                "    parameters: {n: RANGE}\n    effect: p(?n)\n")


@pytest.mark.parametrize("rng, says", [
    ('"1..(2"', "7:27: unexpected end of expression in range (expected an integer range such as '0..capacity')"),
    ('"a..b"', "7:22: unknown name 'a' (a range's ends are integers or problem numbers; known: cap)"),
])
def test_range_hints_point_the_right_way(capsys, tmp_path, rng, says):
    """review 54, item 12: a quoted range got the hint about YAML cutting a mapping at commas, and an
    unknown name in a range offered functions, which ranges refuse."""
    f = tmp_path / "d.yaml"
    f.write_text(RANGE_DOMAIN.replace("RANGE", rng))
    code, out, err = run(capsys, "validate", str(f))
    assert code == 2 and err.splitlines()[0] == f"tamp: error: {f}:{says}", err


def test_a_list_where_an_init_value_names_its_function_is_an_error_not_a_traceback(capsys, tmp_path):
    """Found by the PDDL fuzz test: '(= ((f)) 3)' in ':init' was 'unhashable type: SList'."""
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text("(define (domain d) (:requirements :numeric-fluents) (:functions (f)) (:action a :parameters () "
                 ":precondition (> (f) 0) :effect (increase (f) 1)))")
    p.write_text("(define (problem p) (:domain d) (:init (= ((f)) 3)) (:goal (and)))")
    code, out, err = run(capsys, "validate", str(d), str(p))
    assert (code, err) == (2, f"tamp: error: {p}:1:40: expected '(= (FUNCTION ARGS) NUMBER)' in ':init'\n")
