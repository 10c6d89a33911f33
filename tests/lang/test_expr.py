"""The expression grammar: precedence, constructs, positions, and syntax errors."""

import pytest

from tamp.lang import expr as E
from tamp.lang.expr import ExprSyntaxError, parse, unparse


def test_precedence_implies_or_and_not():
    e = parse("a or b and not c implies d")
    assert isinstance(e, E.Implies)
    assert isinstance(e.left, E.Or)
    assert isinstance(e.left.operands[1], E.And)
    assert isinstance(e.left.operands[1].operands[1], E.Not)


def test_arithmetic_precedence_and_unary_minus():
    e = parse("1 + 2 * -x > y - 3", "formula")
    assert isinstance(e, E.Compare) and e.op == ">"
    assert isinstance(e.left, E.Arith) and e.left.op == "+"
    assert isinstance(e.left.right, E.Arith) and e.left.right.op == "*"
    assert isinstance(e.left.right.right, E.Negate)


@pytest.mark.parametrize("op", ["=", "==", "!=", "<", "<=", ">", ">="])
def test_comparisons(op):
    e = parse(f"f(?x) {op} 3")
    assert isinstance(e, E.Compare)
    assert e.op == ("=" if op == "==" else op)


def test_quantifier_groups_and_ranges():
    e = parse("exists ?a ?b - item, ?k - 0..cap - 1: p(?a, ?b, ?k)")
    assert isinstance(e, E.Quantified) and e.kind == "exists"
    assert [v.name for v in e.variables] == ["a", "b", "k"]
    assert e.variables[0].type == "item"
    assert isinstance(e.variables[2].type, E.TypeRange)
    assert E.free_vars(e) == set()


def test_quantifier_body_extends_right():
    e = parse("a and forall ?x - t: p(?x) and q")
    assert isinstance(e, E.And)
    assert isinstance(e.operands[1], E.Quantified)
    assert isinstance(e.operands[1].body, E.And)


def test_hyphenated_names_and_variables():
    e = parse("farmer-at(?from-bank)")
    assert e.name == "farmer-at" and e.args[0].name == "from-bank"


def test_effects():
    assert parse("at(?x, ?to)", "effect").kind == "add"
    assert parse("not at(?x, ?to)", "effect").kind == "del"
    assert parse("f(?b) += ?m", "effect").kind == "increase"
    assert parse("f(?b) -= 1", "effect").kind == "decrease"
    assert parse("f(?b) := 0", "effect").kind == "assign"


def test_init_entries_constraints_skills_ranges():
    assert parse("at(wolf, left)", "init").value is None
    assert isinstance(parse("m(left) = 3", "init").value, E.Int)
    c = parse("forbid p and q", "constraint")
    assert c.mode == "forbid"
    assert parse("always p", "constraint").mode == "always"
    s = parse("transfer(?x, ?from, ?to)", "skill")
    assert s.name == "transfer" and len(s.args) == 3
    r = parse("1..capacity", "range")
    assert isinstance(r, E.TypeRange)


def test_builtins_and_booleans_parse():
    e = parse("max(time(?a), time(?b)) + abs(-2)", "term")
    assert isinstance(e, E.Arith)
    assert parse("true").value is True and parse("false").value is False


def test_unparse_round_trips():
    for text in ["at(?x, ?b) and not farmer-at(?b)", "exists ?a - item: p(?a) or q",
                 "f(?x) + 2 * g(?y) <= 7", "a implies b"]:
        assert parse(unparse(parse(text))) == parse(text)


@pytest.mark.parametrize("text,offset", [("at(?x,", 6), ("at(?x ?y)", 6), ("a $ b", 2), ("", 0),
                                         ("exists ?x: p(?x)", 9)])
def test_syntax_errors_have_offsets(text, offset):
    with pytest.raises(ExprSyntaxError) as info:
        parse(text)
    assert info.value.offset == offset
    assert info.value.hint


def test_python_is_not_evaluated():
    with pytest.raises(ExprSyntaxError):
        parse("__import__('os').system('true')")
