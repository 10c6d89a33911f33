"""``is_plain_name``: the loader's test of declared names, held to the parser.

The loader accepts a declared name (an object, a type, an action) when
``is_plain_name`` says so, without running the parser. These tests hold it
to the parser: every text it takes parses as exactly ``Name(text)``, and
the loader accepts exactly the texts the parser reads as a name spelt as
written (``(wolf)`` parses as the name ``wolf``, so it is refused: an object
called ``(wolf)`` could never be referred to).
"""

from __future__ import annotations

import re

from hypothesis import given, settings
from hypothesis import strategies as st

from tamp.lang import expr as E
from tamp.lang.load import _Reader
from tamp.lang.yamlio import Y
from tamp.errors import Location

# letters, digits and the characters around names that the grammar gives a meaning to
TEXTS = st.text(alphabet="ab_Z09-?() \t\n.,:=+*é", max_size=12) | st.sampled_from(sorted(E.KEYWORDS))


def _parser_says_name(text: str) -> bool:
    try:
        parsed = E.parse(text, "term")
    except E.ExprSyntaxError:
        return False
    return isinstance(parsed, E.Name) and parsed.name == text


@settings(max_examples=600, deadline=None)
@given(TEXTS)
def test_a_plain_name_parses_as_that_name(text: str) -> None:
    if E.is_plain_name(text):
        assert E.parse(text, "term") == E.Name(text)
        assert E.parse(text, "term").name == text


def _reader_name(text: str) -> str | None:
    r = _Reader("<test>")
    return r.name(Y(text, Location("<test>", 1, 1)), "an object")


@settings(max_examples=300, deadline=None)
@given(TEXTS)
def test_the_loader_accepts_exactly_what_the_parser_calls_a_name(text: str) -> None:
    n = text.strip() if isinstance(text, str) else text
    expected = bool(n) and n not in E.KEYWORDS and _parser_says_name(n)
    assert (_reader_name(text) is not None) == expected


def test_examples() -> None:
    assert E.is_plain_name("wolf") and E.is_plain_name("not-x") and E.is_plain_name("slot-2_b")
    for text in ("true", "and", "1a", "a b", "a-", "-a", "(a)", "a\n", "é", ""):
        assert not E.is_plain_name(text), text
    for text in ("(wolf)", "((wolf))", "( wolf )"):  # the parser reads the name wolf: refused, not kept as written
        assert _reader_name(text) is None, text


def test_every_word_of_the_grammar_is_a_keyword() -> None:
    """A word literal of the grammar that is not in KEYWORDS could lex as itself, not as a NAME."""
    words = {w for w in re.findall(r'"([A-Za-z_][A-Za-z0-9_-]*)"', E.GRAMMAR)}
    assert words <= E.KEYWORDS
