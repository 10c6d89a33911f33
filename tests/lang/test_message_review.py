"""A review of the loader's messages: errors that hid another, blamed the wrong place or cascaded.

Each test names the defect it pins down (items 1-8 of the review).
"""

from __future__ import annotations

import pytest

from tamp.errors import ErrorList, InputError
from tamp.lang.load import load_texts
from tests.conftest import DOMAINS, PROBLEMS

RIVER = (DOMAINS / "river.yaml").read_text()
DEFAULT = (PROBLEMS / "default.yaml").read_text()


def _errors(domain: str, problem: str | None = None) -> list[str]:
    """The rendered errors of a domain (and problem) text, files named domain.yaml and problem.yaml."""
    with pytest.raises((ErrorList, InputError)) as info:
        if problem is None:
            from tamp.lang.load import domain_from_text

            domain_from_text(domain, "domain.yaml")
        else:
            load_texts(domain, "domain.yaml", problem, "problem.yaml")
    e = info.value
    return [x.render() for x in (e.errors if isinstance(e, ErrorList) else [e])]


# ------------------------------------------------------------------ 1. an object declared under two types


TWO_TYPES = """problem: p
domain: river-crossing
objects: {item: [wolf, goat], bank: [left, right, goat]}
init:
  - farmer-at(goat)
  - at(wolf, goat)
  - at(goat, left)
  - opposite(left, goat)
goal:
  - at(wolf, goat)
  - farmer-at(goat)
"""


def test_an_object_under_two_types_is_one_error_not_one_per_use():
    # each use of 'goat' as a bank was a type mismatch against its first type, item
    assert _errors(RIVER, TWO_TYPES) == [
        "problem.yaml:3:51: duplicate object 'goat' (first declared at problem.yaml:3:24)"]


def test_an_object_twice_under_one_type_keeps_its_type():
    problem = TWO_TYPES.replace("bank: [left, right, goat]", "bank: [left, right, left]")
    errors = _errors(RIVER, problem)
    assert errors[0] == "problem.yaml:3:51: duplicate object 'left' (first declared at problem.yaml:3:38)"
    # 'goat' is an item still: its uses as a bank are mistakes of their own
    assert len(errors) == 6 and all("type mismatch" in e and "'goat'" in e for e in errors[1:]), errors
