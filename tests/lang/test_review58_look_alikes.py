"""Review 58, items 3 and 4: a declared name refused for a look-alike letter ('b\u0430nk' with a Cyrillic '\u0430') is one
error, at its declaration: its uses, written in ASCII ('bank', '?from'), no longer add an "unknown ..." or
"unbound variable" line each, while names that are unknown for another reason still do."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS, text_errors

RIVER, DEFAULT = (DOMAINS / "river.yaml").read_text(), (PROBLEMS / "default.yaml").read_text()
A, O, E_ = "\u0430", "\u043e", "\u0435"  # Cyrillic a, o, ie
CYR_A = f"'{A}' (U+0430 CYRILLIC SMALL LETTER A)"


def _hint(twin: str) -> str:
    return f"(names are ASCII: write '{twin}'; its uses, written '{twin}', are not reported one by one)"


def test_a_look_alike_in_a_type_of_a_list_is_one_error(capsys, tmp_path):
    # it was 10 lines: the declaration, then 'unknown type 'bank'' at each of its 9 uses
    f = tmp_path / "river.yaml"
    f.write_text(RIVER.replace("types: [item, bank]", f"types: [item, b{A}nk]"))
    code = main(["validate", str(f)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert err.splitlines() == [f"tamp: error: {f}:4:15: 'b{A}nk' is not a valid type name: it has the character "
                                f"{CYR_A} {_hint('bank')}"]


def test_a_look_alike_in_a_type_of_a_mapping_is_one_error():
    errors = text_errors(RIVER.replace("types: [item, bank]", f"types:\n  item:\n  b{A}nk:\n"))
    assert errors == [f"domain.yaml:6:3: 'b{A}nk' is not a valid type name: it has the character {CYR_A} "
                      f"{_hint('bank')}"]


def test_a_genuinely_unknown_type_beside_a_look_alike_is_still_reported():
    domain = RIVER.replace("types: [item, bank]", f"types: [item, b{A}nk]").replace(
        "  eats: [item, item]", "  eats: [item, bnak]")
    errors = text_errors(domain)
    assert len(errors) == 2 and errors[0].startswith(f"domain.yaml:4:15: 'b{A}nk' is not a valid type name")
    assert errors[1] == "domain.yaml:9:16: unknown type 'bnak' in predicate 'eats' (did you mean 'bank'?)"


def test_a_look_alike_in_an_object_name_is_one_error():
    # it was 8 lines: the declaration, 'unknown name 'left'' at each of 6 init facts, and the scene's location
    errors = text_errors(RIVER, DEFAULT.replace("  bank: [left, right]", f"  bank: [l{E_}ft, right]"))
    assert errors == [f"problem.yaml:6:10: 'l{E_}ft' is not a valid object name: it has the character '{E_}' "
                      f"(U+0435 CYRILLIC SMALL LETTER IE) {_hint('left')}"]


def test_a_genuinely_unknown_object_beside_a_look_alike_is_still_reported():
    problem = DEFAULT.replace("  bank: [left, right]", f"  bank: [l{E_}ft, right]").replace(
        "  - opposite(right, left)", "  - opposite(rihgt, left)")
    errors = text_errors(RIVER, problem)
    assert len(errors) == 2 and errors[0].startswith(f"problem.yaml:6:10: 'l{E_}ft' is not a valid object name")
    assert errors[1].startswith("problem.yaml:13:14: unknown name 'rihgt'")


def test_a_look_alike_in_a_constant_or_a_predicate_name_is_one_error():
    domain = RIVER.replace("types: [item, bank]", "types: [item, bank]\nconstants:\n  bank: [sh" + O + "re]") \
        .replace("precondition: farmer-at(?from) and opposite(?from, ?to)",
                 "precondition: farmer-at(?from) and opposite(?from, ?to) and ?to != shore")
    errors = text_errors(domain)
    assert len(errors) == 1 and errors[0].startswith(f"domain.yaml:6:10: 'sh{O}re' is not a valid object name"), errors
    errors = text_errors(RIVER.replace("  farmer-at: [bank]", f"  f{A}rmer-at: [bank]"))
    assert errors == [f"domain.yaml:7:3: 'f{A}rmer-at' is not a valid predicate name: it has the character {CYR_A} "
                      f"{_hint('farmer-at')}"]


def test_a_look_alike_in_a_parameter_is_one_error(capsys, tmp_path):
    # it was 7 lines: the declaration, then 'unbound variable '?from'' at each of its 6 uses in 'carry'
    f = tmp_path / "river.yaml"
    f.write_text(RIVER.replace("parameters: {x: item, from: bank, to: bank}",
                               f"parameters: {{x: item, fr{O}m: bank, to: bank}}"))
    code = main(["validate", str(f)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert err.splitlines() == [f"tamp: error: {f}:12:27: parameter 'fr{O}m' of 'carry' is not a valid name: it has "
                                f"the character '{O}' (U+043E CYRILLIC SMALL LETTER O) (names are ASCII: write 'from'; "
                                "its uses, written '?from', are not reported one by one)"]


def test_a_genuinely_unbound_variable_beside_a_look_alike_parameter_is_still_reported():
    domain = RIVER.replace("parameters: {x: item, from: bank, to: bank}",
                           f"parameters: {{x: item, fr{O}m: bank, to: bank}}").replace(
        "      - at(?x, ?from)\n", "      - at(?x, ?frm)\n", 1)
    errors = text_errors(domain)
    assert len(errors) == 2 and errors[0].startswith(f"domain.yaml:12:27: parameter 'fr{O}m' of 'carry'")
    assert errors[1].startswith("domain.yaml:15:16: unbound variable '?frm'")


def test_a_look_alike_whose_twin_is_declared_too_is_still_an_error_and_nothing_is_doubled():
    errors = text_errors(RIVER.replace("types: [item, bank]", f"types: [item, bank, b{A}nk]"))
    assert len(errors) == 1 and errors[0].startswith(f"domain.yaml:4:21: 'b{A}nk' is not a valid type name"), errors


@pytest.mark.parametrize("name", ["b\u4e2dnk", "b!nk"])
def test_a_name_with_no_ascii_twin_keeps_its_uses_reported(name):
    errors = text_errors(RIVER.replace("types: [item, bank]", f"types: [item, {name}]"))
    assert len(errors) == 10 and "unknown type 'bank'" in errors[1], errors


# ------------------------------------------------------------------ the same in PDDL, where such a name is legal

ROADS = (DOMAINS.parent / "tests/pddl/roads-domain.pddl").read_text()
ROADS_1 = (DOMAINS.parent / "tests/pddl/roads-1.pddl").read_text()
I = "\u0456"  # Cyrillic i


def _pddl_errors(domain: str, problem: str | None = None) -> list[str]:
    return text_errors(domain, problem, syntax="pddl")


def test_a_pddl_type_declared_with_a_look_alike_is_one_error():
    # it was 8 lines "unknown type 'city' in predicate 'at' (did you mean 'c\u0456ty'?)", the two names alike on screen
    assert _pddl_errors(ROADS.replace("(:types city)", f"(:types c{I}ty)")) == [
        f"domain.pddl:4:11: the type 'c{I}ty' is declared with the character '{I}' (U+0456 CYRILLIC SMALL LETTER "
        "BYELORUSSIAN-UKRAINIAN I), but its 8 uses write 'city' (names are ASCII: write 'city' where it is declared)"]


def test_a_pddl_object_declared_with_a_look_alike_is_one_error():
    errors = _pddl_errors(ROADS, ROADS_1.replace("(:objects a b c d e - city)", f"(:objects {A} b c d e - city)"))
    assert errors == [f"problem.pddl:3:13: the object '{A}' is declared with the character {CYR_A}, but its 5 uses "
                      "write 'a' (names are ASCII: write 'a' where it is declared)"]


def test_a_pddl_parameter_declared_with_a_look_alike_is_one_error():
    errors = _pddl_errors(ROADS.replace("?from ?to - city", f"?fr{O}m ?to - city"))
    assert errors == [f"domain.pddl:8:18: the parameter '?fr{O}m' of 'drive' is declared with the character '{O}' "
                      "(U+043E CYRILLIC SMALL LETTER O), but its 4 uses write '?from' (names are ASCII: write '?from' "
                      "where it is declared)"]


def test_a_pddl_look_alike_leaves_other_unknown_names_reported():
    errors = _pddl_errors(ROADS, ROADS_1.replace("(:objects a b c d e - city)", f"(:objects {A} b c d e - city)")
                          .replace("(road b d)", "(road b f)"))
    assert len(errors) == 2 and "unknown object 'f'" in errors[1] and "its 5 uses write 'a'" in errors[0], errors


def test_a_pddl_look_alike_used_as_written_is_still_legal():
    from tamp.lang.load import load_texts

    d, p = load_texts(ROADS, "domain.pddl", ROADS_1.replace(" a ", f" {A} ").replace("(at a)", f"(at {A})")
                      .replace("(= (length a e) 20)", f"(= (length {A} e) 20)")
                      .replace("(road a e)", f"(road {A} e)").replace("(road a b)", f"(road {A} b)")
                      .replace("(= (length a b) 3)", f"(= (length {A} b) 3)"), "problem.pddl")
    assert A in p.objects
