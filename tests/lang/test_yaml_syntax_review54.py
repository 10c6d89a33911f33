"""YAML syntax errors at the end of a file (review 54, item 11): an unclosed '[' or quote is said where it
opens, and a '[' closed by '}' is said so, instead of PyYAML's 'end of stream' words."""

from __future__ import annotations

import pytest

from tamp.cli import main


@pytest.mark.parametrize("text, where, says", [
    ("domain: x\ntypes: [\n", "2:8", "the '[' of this list is never closed: the ']' is missing (end the list with ']')"),
    ("domain: x\ntypes: {a: b,\n", "2:8",
     "the '{' of this mapping is never closed: the '}' is missing (end the mapping with '}')"),
    ('domain: x\ndescription: "abc\n', "2:14",
     'the text opened with " here is never closed (end it with " (a " inside it is written \\"))'),
    ("domain: x\ndescription: 'abc\ntypes: [a]\n", "2:14",
     "the text opened with ' here is never closed (end it with ' (a ' inside it is written ''))"),
    ("domain: x\ntypes: [wolf, goat}\n", "2:19", "a '[' closed by '}' (close a '[' with ']')"),
])
def test_the_file_ends_inside_something_said_where_it_opens(capsys, tmp_path, text, where, says):
    f = tmp_path / "d.yaml"
    f.write_text(text)
    assert main(["validate", str(f)]) == 2
    assert capsys.readouterr().err == f"tamp: error: {f}:{where}: YAML syntax error: {says}\n"


def test_a_second_document_is_said_in_words(capsys, tmp_path):
    f = tmp_path / "d.yaml"
    f.write_text("domain: x\n---\ndomain: y\n")
    assert main(["validate", str(f)]) == 2
    assert capsys.readouterr().err == (f"tamp: error: {f}:2:1: YAML syntax error: a second YAML document ('---') in "
                                       "the file (a puzzle file is one document: put the domain and the problem in "
                                       "files of their own)\n")


@pytest.mark.parametrize("text, where, name, what, char", [
    ("domain: x\ntypes: [\u04301]\n", "2:9", "\u04301", "type name", "'\u0430' (U+0430 CYRILLIC SMALL LETTER A)"),
    ("domain: x\npredicates: {p\u043e: []}\n", "2:14", "p\u043e", "predicate name",
     "'\u043e' (U+043E CYRILLIC SMALL LETTER O)"),
])
def test_a_look_alike_in_a_declared_name_is_named(capsys, tmp_path, text, where, name, what, char):
    """review 54: a Cyrillic letter in a declared name got the generic 'not a valid name' hint."""
    f = tmp_path / "d.yaml"
    f.write_text(text)
    assert main(["validate", str(f)]) == 2
    err = capsys.readouterr().err
    assert f"{f}:{where}: '{name}' is not a valid {what}: it has the character {char}" in err, err


@pytest.mark.parametrize("name, says", [
    ("fr\u043em", "parameter 'fr\u043em' of 'carry' is not a valid name: it has the character '\u043e' (U+043E "
                  "CYRILLIC SMALL LETTER O)"),
    ("fr!m", "parameter 'fr!m' of 'carry' is not a valid name (use letters, digits, '_' and inner '-')"),
])
def test_a_parameter_name_that_is_no_name_is_said_at_its_declaration(capsys, tmp_path, name, says):
    """review 57, B5: the declaration was never checked; only its uses said 'unbound variable'."""
    from tests.conftest import DOMAINS

    text = (DOMAINS / "river.yaml").read_text()
    old = "parameters: {x: item, from: bank, to: bank}"
    assert old in text
    f = tmp_path / "d.yaml"
    f.write_text(text.replace(old, f"parameters: {{x: item, {name}: bank, to: bank}}", 1))
    assert main(["validate", str(f)]) == 2
    first = capsys.readouterr().err.splitlines()[0]
    assert first.startswith(f"tamp: error: {f}:12:27: {says}"), first
