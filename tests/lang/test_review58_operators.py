"""Review 58, item 5: an 'and', 'or' or 'implies' with no formula before it (right after another operator, or
first) is said at the operator, not as "unexpected" at the name after it."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import text_errors

DOMAIN = """domain: d
types: [item]
predicates:
  p: [item]
  q: []
actions:
  go:
    parameters: {x: item}
    precondition: PRE
    effect: q
"""
TWO = "two operators in a row: remove one, or put a formula between them"


def _lead(word: str) -> str:
    example = "p implies q" if word == "implies" else f"p {word} q"
    return f"'{word}' joins two formulas ('{example}'): give the one before it, or remove '{word}'"


@pytest.mark.parametrize("pre, col, message", [
    # they said "unexpected 'p' in formula" (or 'q') at the name after the operator
    ("p(?x) and implies p(?x)", 29, f"'implies' right after 'and' in formula ({TWO})"),
    ("p(?x) or implies q", 28, f"'implies' right after 'or' in formula ({TWO})"),
    ("p(?x) implies and q", 33, f"'and' right after 'implies' in formula ({TWO})"),
    ("p(?x) implies implies q", 33, f"'implies' right after 'implies' in formula ({TWO})"),
    ("not implies q", 23, f"'implies' right after 'not' in formula ({TWO})"),
    ("and p(?x)", 19, f"'and' with no formula before it in formula ({_lead('and')})"),
    ("or p(?x)", 19, f"'or' with no formula before it in formula ({_lead('or')})"),
    ("implies p(?x)", 19, f"'implies' with no formula before it in formula ({_lead('implies')})"),
    ("q and (or p(?x))", 26, f"'or' with no formula before it in formula ({_lead('or')})"),
    # these parsed ('and' read as a name) and said "'and' is a keyword and cannot stand here"
    ("and implies p(?x)", 19, f"'and' with no formula before it in formula ({_lead('and')})"),
    # kept: the earlier wording of two operators in a row
    ("q and or p(?x)", 25, f"'or' right after 'and' in formula ({TWO})"),
])
def test_a_stray_operator_is_said_at_the_operator(pre, col, message):
    assert text_errors(DOMAIN.replace("PRE", pre)) == [f"domain.yaml:9:{col}: {message}"]


def test_a_constraint_that_starts_with_and_is_said_at_the_and():
    domain = DOMAIN.replace("PRE", "q") + "constraints:\n  c: forbid and q\n"
    assert text_errors(domain) == [f"domain.yaml:12:13: 'and' with no formula before it in constraint ({_lead('and')})"]


def test_the_cli_says_it_in_one_line_with_exit_code_2(capsys, tmp_path):
    f = tmp_path / "d.yaml"
    f.write_text(DOMAIN.replace("PRE", "p(?x) and implies p(?x)"))
    code = main(["validate", str(f)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert err.splitlines() == [f"tamp: error: {f}:9:29: 'implies' right after 'and' in formula ({TWO})"]


@pytest.mark.parametrize("pre", ["p(?x) and q", "p(?x) implies q", "not q or p(?x)", "(p(?x)) and (q)"])
def test_formulas_with_operators_in_their_places_are_read(pre):
    from tamp.lang.load import domain_from_text

    domain_from_text(DOMAIN.replace("PRE", pre), "domain.yaml")
