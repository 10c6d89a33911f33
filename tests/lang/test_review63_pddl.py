"""Review 63 in PDDL, where a name with a look-alike letter ('c\u0456ty', a Cyrillic '\u0456') is legal when its uses
write it so: the declarations whose uses write the ASCII twin are one error each, the hints for a word alike on
screen name the letter, and the names no use checks (the domain's, an action's) are refused."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, text_errors

ROADS = (DOMAINS.parent / "tests/pddl/roads-domain.pddl").read_text()
ROADS_1 = (DOMAINS.parent / "tests/pddl/roads-1.pddl").read_text()
A, O, E_, I = "\u0430", "\u043e", "\u0435", "\u0456"  # Cyrillic a, o, ie, i
CYR_A = f"'{A}' (U+0430 CYRILLIC SMALL LETTER A)"
CYR_O = f"'{O}' (U+043E CYRILLIC SMALL LETTER O)"
CYR_E = f"'{E_}' (U+0435 CYRILLIC SMALL LETTER IE)"
CYR_I = f"'{I}' (U+0456 CYRILLIC SMALL LETTER BYELORUSSIAN-UKRAINIAN I)"


def _errors(domain: str, problem: str | None = None) -> list[str]:
    return text_errors(domain, problem, syntax="pddl")


def _cli(capsys, tmp_path, domain: str, problem: str) -> tuple[int, list[str]]:
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(domain)
    p.write_text(problem)
    code = main(["validate", str(d), str(p)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, [line.replace(f"{tmp_path}/", "") for line in err.splitlines()]


# ------------------------------------------------------------------ item 1d, 1e: one error at the declaration

def test_a_predicate_declared_with_a_look_alike_is_one_error():
    # it was 3 lines "unknown predicate 'at' ... (did you mean '\u0430t'?)", the two names alike on screen
    assert _errors(ROADS.replace("(:predicates (at ?c", f"(:predicates ({A}t ?c")) == [
        f"domain.pddl:5:17: the predicate '{A}t' is declared with the character {CYR_A}, but its 3 uses write 'at' "
        "(names are ASCII: write 'at' where it is declared)"]


def test_quantified_variables_declared_with_a_look_alike_are_one_error():
    # it was one "unbound variable '?ok'" line per use
    domain = ROADS.replace(":precondition (and (at ?from) (road ?from ?to))",
                           f":precondition (and (at ?from) (forall (?{O}k - city) (or (road ?to ?ok) (at ?ok))))")
    assert _errors(domain) == [
        f"domain.pddl:9:44: the variable '?{O}k' is declared with the character {CYR_O}, but its 2 uses write '?ok' "
        "(names are ASCII: write '?ok' where it is declared)"]
    problem = ROADS_1.replace("(:goal (and (at e)))", f"(:goal (exists (?{O}k - city) (and (at ?ok) (road ?ok e))))")
    assert _errors(ROADS, problem) == [
        f"problem.pddl:9:19: the variable '?{O}k' is declared with the character {CYR_O}, but its 2 uses write '?ok' "
        "(names are ASCII: write '?ok' where it is declared)"]


# ------------------------------------------------------------------ item 2: the letter named in the hints

@pytest.mark.parametrize("old, new, expected", [
    ("(at ?c - city)", f"(at ?c - c{I}ty)",
     f"domain.pddl:5:20: unknown type 'c{I}ty' in predicate 'at' ({CYR_I} looks like 'i': write 'city')"),
    (":precondition", f":pr{E_}condition",
     f"domain.pddl:9:5: unknown key ':pr{E_}condition' in action 'drive' ({CYR_E} looks like 'e': write "
     "':precondition')"),
    (":precondition (and", f":precondition ({A}nd",
     f"domain.pddl:9:19: unknown predicate or function '{A}nd' ({CYR_A} looks like 'a': write 'and')"),
    (":typing", f":typ{I}ng", f"domain.pddl:3:18: unknown requirement ':typ{I}ng' ({CYR_I} looks like 'i': write "
                              "':typing')"),
])
def test_a_pddl_domain_word_with_a_look_alike_names_the_letter(old, new, expected):
    # they were "did you mean 'city'?", the two alike on screen, or a hint that named no letter at all
    assert _errors(ROADS.replace(old, new)) == [expected]


@pytest.mark.parametrize("old, new, expected", [
    ("(road a e)", f"(road {A} e)", f"problem.pddl:5:16: unknown object '{A}' ({CYR_A} looks like 'a': write 'a')"),
    ("(:objects", f"(:{O}bjects",
     f"problem.pddl:3:3: unknown section ':{O}bjects' ({CYR_O} looks like 'o': write ':objects')"),
])
def test_a_pddl_problem_word_with_a_look_alike_names_the_letter(old, new, expected):
    assert _errors(ROADS, ROADS_1.replace(old, new)) == [expected]


# ------------------------------------------------------------------ item 3: names no use checks are refused

def test_an_action_or_domain_name_with_a_look_alike_is_refused(capsys, tmp_path):
    # both were accepted silently: 'dr\u0456ve' in a plan reads as 'drive'
    code, err = _cli(capsys, tmp_path, ROADS.replace("(:action drive", f"(:action dr{I}ve"), ROADS_1)
    assert code == 2 and err == [f"tamp: error: d.pddl:7:12: 'dr{I}ve' is not a valid action name: it has the "
                                 f"character {CYR_I} (names are ASCII: write 'drive')"]
    code, err = _cli(capsys, tmp_path, ROADS.replace("(domain roads)", f"(domain r{O}ads)"),
                     ROADS_1.replace("(:domain roads)", f"(:domain r{O}ads)"))
    assert code == 2 and err == [f"tamp: error: d.pddl:2:17: 'r{O}ads' is not a valid domain name: it has the "
                                 f"character {CYR_O} (names are ASCII: write 'roads')"]


# ------------------------------------------------------------------ item 4: one message, not a warning and an error

def test_an_object_declared_with_a_look_alike_is_one_error_and_no_warning(capsys, tmp_path):
    code, err = _cli(capsys, tmp_path, ROADS, ROADS_1.replace("(:objects a b c d e - city)",
                                                              f"(:objects a b c d {E_} - city)"))
    assert code == 2 and err == [f"tamp: error: p.pddl:3:21: the object '{E_}' is declared with the character {CYR_E}, "
                                 "but its 5 uses write 'e' (names are ASCII: write 'e' where it is declared)"]


def test_an_object_with_a_look_alike_used_as_written_is_still_legal_and_warned_of(capsys, tmp_path):
    problem = ROADS_1.replace("(:objects a b c d e - city)", f"(:objects a b c d {E_} - city)").replace(
        "(at e)", f"(at {E_})").replace("(road a e)", f"(road a {E_})").replace("(road d e)", f"(road d {E_})") \
        .replace("(length a e)", f"(length a {E_})").replace("(length d e)", f"(length d {E_})")
    code, err = _cli(capsys, tmp_path, ROADS, problem)
    assert code == 0 and err == [f"tamp: warning: p.pddl:3:21: '{E_}' is not a standard PDDL name (PDDL names are a "
                                 "letter, then letters, digits, '-' and '_'; other planners may refuse it)"], err


def test_a_problem_name_with_a_look_alike_is_refused_too():
    assert _errors(ROADS, ROADS_1.replace("(problem roads-1)", f"(problem r{O}ads-1)")) == [
        f"problem.pddl:1:18: 'r{O}ads-1' is not a valid problem name: it has the character {CYR_O} (names are ASCII: "
        "write 'roads-1')"]


def test_converting_an_object_with_a_look_alike_names_the_letter(capsys, tmp_path):
    # it was "... cannot be written in tamp's YAML syntax: it holds '\u0435'" (NAME_RULE as the hint), the letter
    # indistinguishable from the ASCII 'e'
    problem = ROADS_1.replace("(:objects a b c d e", f"(:objects a b c d l{E_}ft").replace(" e)", f" l{E_}ft)") \
        .replace("(road a e)", f"(road a l{E_}ft)").replace("(road d e)", f"(road d l{E_}ft)")
    d, p = tmp_path / "d.pddl", tmp_path / "p.pddl"
    d.write_text(ROADS)
    p.write_text(problem)
    code = main(["convert", "-o", str(tmp_path / "out"), str(d), str(p)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert f"tamp: error: {p}:3:21: the object 'l{E_}ft' cannot be written in tamp's YAML syntax: it holds {CYR_E} " \
           "(names are ASCII: rename it 'left' in the PDDL file)" in err.splitlines(), err
