"""Review 63: the look-alike cascades that remained ('b\u0430nk' with a Cyrillic '\u0430'), each now one error at its
root, and the look-alike letter named where a name is used, not only where it is declared."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS, text_errors
from tests.lang.test_review58_look_alikes import A, CYR_A, DEFAULT, E_, O, RIVER, _hint

MISSIONARIES = (DOMAINS / "missionaries.yaml").read_text()
I = "\u0456"  # Cyrillic i
CYR_I = f"'{I}' (U+0456 CYRILLIC SMALL LETTER BYELORUSSIAN-UKRAINIAN I)"


# ------------------------------------------------------------------ item 1: one error at the root (YAML)

def test_a_look_alike_in_a_predicate_argument_type_is_one_error(capsys, tmp_path):
    # it was 6 lines: this one, then "wrong arity: predicate 'at' takes 1 argument, got 2" at each of 5 uses
    f = tmp_path / "river.yaml"
    f.write_text(RIVER.replace("  at: [item, bank]", f"  at: [item, b{A}nk]"))
    code = main(["validate", str(f)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert err.splitlines() == [f"tamp: error: {f}:6:14: 'b{A}nk' is not a valid argument type: it has the character "
                                f"{CYR_A} (names are ASCII: write 'bank')"]


def test_a_look_alike_in_a_domain_number_is_one_error():
    # it was 3 lines: the declaration, then "unknown name 'capacity'" at its uses
    errors = text_errors(MISSIONARIES.replace("  capacity: 2", f"  c{A}pacity: 2"))
    assert errors == [f"domain.yaml:13:3: 'c{A}pacity' is not a valid number name: it has the character {CYR_A} "
                      f"{_hint('capacity')}"]


@pytest.mark.parametrize("name, what, at", [
    # it was 26 lines: the declaration, 'not a valid argument type' at each signature, 'unknown type' at each
    # parameter, then 'wrong arity' at every atom and an 'unexpected character' in the constraint
    ("bank", "type name", "4:15"),
    # it was 8 lines: the declaration, then 'unexpected character' in each expression that uses it
    ("farmer-at", "predicate name", "7:3"),
])
def test_a_look_alike_spelt_so_at_every_use_is_one_error(name, what, at):
    odd = name.replace("a", A, 1)
    errors = text_errors(RIVER.replace(name, odd))
    assert errors == [f"domain.yaml:{at}: '{odd}' is not a valid {what}: it has the character {CYR_A} {_hint(name)}"]


def test_a_look_alike_parameter_and_object_spelt_so_at_every_use_are_one_error_each():
    domain = RIVER.replace("from: bank", f"fr{O}m: bank").replace("?from", f"?fr{O}m")
    errors = text_errors(domain)
    assert len(errors) == 2 and all(f"'fr{O}m' of '" in e for e in errors), errors
    problem = DEFAULT.replace("left", f"l{E_}ft")
    errors = text_errors(RIVER, problem)
    assert len(errors) == 1 and errors[0].startswith(f"problem.yaml:6:10: 'l{E_}ft' is not a valid object name"), \
        errors


def test_look_alike_uses_still_leave_other_mistakes_reported():
    domain = RIVER.replace("bank", f"b{A}nk").replace("      - farmer-at(?to)\n", "      - farmer-at(?too)\n", 1)
    errors = text_errors(domain)
    assert len(errors) == 2 and "unbound variable '?too'" in errors[1], errors


# ------------------------------------------------------------------ item 2: the letter named at YAML use sites

def test_a_look_alike_type_of_problem_objects_names_the_letter():
    # it was "unknown type 'b\u0430nk' in objects (did you mean 'bank'?)", the two alike on screen
    problem = DEFAULT.replace("  bank: [left, right]", f"  b{A}nk: [left, right]")
    errors = text_errors(RIVER, problem)
    assert errors == [f"problem.yaml:6:3: unknown type 'b{A}nk' in objects ({CYR_A} looks like 'a': write 'bank')"]


def test_a_look_alike_quantified_variable_names_the_letter():
    # it was "unexpected character '?' in constraint (expected 'forbid <formula>' or 'always <formula>')"
    errors = text_errors(RIVER.replace("forbid exists ?a ?b", f"forbid exists ?{A} ?b"))
    assert errors == [f"domain.yaml:32:20: unexpected character {CYR_A} in constraint (names and operators are "
                      "ASCII: it looks like 'a'; retype it)"]


def test_a_look_alike_problem_number_names_the_letter():
    # it was "unknown number 'c\u0430pacity' (declare it under 'numbers' in the domain; did you mean 'capacity'?)"
    problem = (PROBLEMS / "missionaries-3-3.yaml").read_text().replace("capacity: 2", f"c{A}pacity: 2")
    errors = text_errors(MISSIONARIES, problem)
    assert errors == [f"problem.yaml:7:3: unknown number 'c{A}pacity' (declare it under 'numbers' in the domain; "
                      f"{CYR_A} looks like 'a': write 'capacity')"]
