"""Review 63, item 5: numbers that are not written in decimal say so in expressions ('0x10', as YAML's own values
already did), and a YAML value '09' or '008', which YAML 1.1 reads as text, says why it is no number."""

from __future__ import annotations

import pytest

from tests.conftest import DOMAINS, PROBLEMS, text_errors

MISSIONARIES = (DOMAINS / "missionaries.yaml").read_text()
RIVER = (DOMAINS / "river.yaml").read_text()


@pytest.mark.parametrize("literal, form, value", [("0x10", "hexadecimal", 16), ("0XfF", "hexadecimal", 255),
                                                  ("0b11", "binary", 3), ("0o10", "octal", 8)])
def test_a_number_in_another_base_in_an_expression_says_numbers_are_decimal(literal, form, value):
    # it was "unexpected 'x10' in formula (expected a formula such as ...)"
    domain = RIVER.replace("precondition: farmer-at(?from) and opposite(?from, ?to)",
                           f"precondition: farmer-at(?from) and opposite(?from, ?to) and {literal} > 1")
    assert text_errors(domain) == [f"domain.yaml:25:65: '{literal}' is {form} notation for {value}: tamp reads numbers "
                                   f"as written, in decimal (write {value})"]


def test_a_name_with_a_zero_and_an_x_is_no_number():
    from tamp.lang import expr as E

    assert E.parse("a0x10 < 2", "formula") is not None


@pytest.mark.parametrize("written, meant", [("09", 9), ("008", 8)])
def test_a_yaml_number_with_a_leading_zero_and_an_8_or_9_says_why_it_is_text(written, meant):
    # it was "the default of number 'capacity' must be an integer (got '09')", with nothing on why
    errors = text_errors(MISSIONARIES.replace("  capacity: 2", f"  capacity: {written}"))
    assert errors == [f"domain.yaml:13:13: the default of number 'capacity' must be an integer (got '{written}'; "
                      f"YAML 1.1 reads a leading zero as octal, and '{written}', which has an 8 or a 9, as text: "
                      f"write {meant}, no leading zero)"]
    problem = (PROBLEMS / "missionaries-3-3.yaml").read_text().replace("capacity: 2", f"capacity: {written}")
    assert text_errors(MISSIONARIES, problem)[0].endswith(f"number 'capacity' must be an integer (got '{written}'; "
                                                          f"YAML 1.1 reads a leading zero as octal, and '{written}', "
                                                          f"which has an 8 or a 9, as text: write {meant}, no leading "
                                                          "zero)")


def test_a_quoted_leading_zero_gets_no_octal_hint():
    errors = text_errors(MISSIONARIES.replace("  capacity: 2", "  capacity: '09'"))
    assert errors == ["domain.yaml:13:13: the default of number 'capacity' must be an integer (got '09')"]
