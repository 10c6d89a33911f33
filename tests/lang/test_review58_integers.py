"""Review 58, item 6: an integer inside an expression is read as the YAML loader reads a number: '010' (YAML 1.1's
octal 8) is refused with the YAML reader's words, and '1_000' is 1000 in both."""

from __future__ import annotations

import pytest

from tamp.lang import expr as E
from tamp.lang.load import load_texts
from tests.conftest import DOMAINS, PROBLEMS, text_errors

MC, MC_PROBLEM = (DOMAINS / "missionaries.yaml").read_text(), (PROBLEMS / "missionaries-3-3.yaml").read_text()
OCTAL = ("'010' is YAML 1.1's octal notation for 8: tamp reads numbers as written, in decimal (write 8, or 10 if that "
         "was meant: no leading zero)")


def test_a_leading_zero_in_a_precondition_is_refused_as_yaml_refuses_it():
    # it was read as 10, where 'capacity: 010' in the problem says "'010' is YAML 1.1's octal notation for 8"
    old = "      - ?m + ?c >= 1 and ?m + ?c <= capacity\n"
    assert old in MC
    assert text_errors(MC.replace(old, "      - ?m + ?c >= 1 and ?m + ?c <= 010\n")) == [f"domain.yaml:24:37: {OCTAL}"]


def test_the_yaml_loader_says_the_same_of_a_number_written_so():
    errors = text_errors(MC, MC_PROBLEM.replace("capacity: 2", "capacity: 010"))
    assert errors == ["problem.yaml:7:13: '010' is YAML 1.1's octal notation for 8: tamp reads numbers as written, in "
                      "decimal (write 8, or quote '010' if it is a name or text)"]


def test_a_leading_zero_in_an_init_value_is_refused():
    # the fast init path took 'missionaries(left) = 010' as 10, and so did the parser
    problem = MC_PROBLEM.replace("missionaries(left) = 3", "missionaries(left) = 010")
    assert text_errors(MC, problem) == [f"problem.yaml:12:26: {OCTAL}"]


@pytest.mark.parametrize("text, value", [("004", 4), ("00", 0), ("09", 9), ("0_7", 7)])
def test_a_leading_zero_that_means_the_same_either_way_is_read(text, value):
    # no octal reading of another value: read as decimal, as before (tests/lang/test_limits.py pins '004' as 4)
    assert E.parse(text, "term") == E.Int(value)


def test_a_cost_with_a_leading_zero_is_refused_as_a_bare_one_is():
    domain = MC.replace("      - cannibals(?to) += ?c\n", "      - cannibals(?to) += ?c\n    cost: 010 + 1\n")
    assert text_errors(domain) == [f"domain.yaml:36:11: {OCTAL}"]


def test_underscores_separate_digits_in_an_expression_as_in_a_yaml_number():
    # '1_000' in an expression was "unexpected '_000'"; as a YAML number it is 1000
    assert E.parse("?m <= 1_000", "formula") == E.parse("?m <= 1000", "formula")
    assert E.parse("2_147_483_647", "term") == E.Int(2147483647)
    domain = MC.replace("?m + ?c <= capacity", "?m + ?c <= capacity + 1_000 - 1_000")
    d, p = load_texts(domain, "domain.yaml", MC_PROBLEM.replace("missionaries(left) = 3", "missionaries(left) = 3_0")
                      .replace("capacity: 2", "capacity: 1_0"), "problem.yaml")
    assert p.numbers["capacity"] == 10 and p.init_values[("missionaries", "left")] == 30


@pytest.mark.parametrize("text, message", [
    ("1_000e3", "'1_000e3' is not a number here: numbers are integers written out, no exponent"),
    ("1_0.5", "'1_0.5' is a fraction: numbers are integers here"),
])
def test_other_number_mistakes_name_the_whole_literal_with_underscores(text, message):
    with pytest.raises(E.ExprSyntaxError) as e:
        E.parse(text, "term")
    assert e.value.message == message and e.value.offset == 0


@pytest.mark.parametrize("text", ["0", "10", "-7", "0 + 100"])
def test_plain_decimal_integers_are_read(text):
    E.parse(text, "term")
