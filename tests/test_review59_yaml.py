"""YAML input (review 59): text after a document-end marker '...' (defect 3), an unclosed quote in mid-file
that runs on to the next apostrophe (defect 4), and explicit '!!' tags such as '!!str' (defect 5)."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tamp.errors import InputError
from tamp.lang.yamlio import parse_yaml
from tests.conftest import DOMAINS, PROBLEMS

RIVER = (DOMAINS / "river.yaml").read_text()
DEFAULT = (PROBLEMS / "default.yaml").read_text()


def syntax_error(text: str) -> str:
    with pytest.raises(InputError) as info:
        parse_yaml(text, "f.yaml")
    return info.value.render()


def validate(capsys, tmp_path, domain: str, problem: str = DEFAULT) -> tuple[int, list[str]]:
    (tmp_path / "d.yaml").write_text(domain)
    (tmp_path / "p.yaml").write_text(problem)
    code = main(["validate", str(tmp_path / "d.yaml"), str(tmp_path / "p.yaml")])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err.strip().splitlines()


# --- defect 3: '...' ends the document ------------------------------------------------------------------


@pytest.mark.parametrize("after", ["types: [x]", "garbage here", "- x", "  indented: 1"])
def test_text_after_the_document_end_marker_is_said_so(after):
    text = "domain: x\npredicates:\n  p: []\n...\n" + after + "\n"
    assert syntax_error(text) == (f"f.yaml:5:{1 + len(after) - len(after.lstrip())}: YAML syntax error: text after "
                                  "the document-end marker '...' of line 4 ('...' ends the YAML document, and a "
                                  "puzzle file is one document: remove the '...' line, or what follows it)")


def test_the_marker_named_is_the_last_one_before_the_text():
    assert "marker '...' of line 3 (" in syntax_error("a: 1\n... # end\n...\n\n# more\nb: 2\n")


def test_comments_after_the_marker_are_still_fine():
    y, errors = parse_yaml("a: 1\n...\n# the end\n", "f.yaml")
    assert y.plain() == {"a": 1} and errors == []


def test_a_top_level_flow_value_followed_by_more_is_said_in_words():
    msg = syntax_error("{a: 1}\nb: 2\n")
    assert msg.startswith("f.yaml:2:1: YAML syntax error: more text after the end of the file's top-level value")
    assert "document start" not in msg


def test_a_domain_with_text_after_its_end_marker_is_one_line_exit_2(capsys, tmp_path):
    lines = RIVER.split("\n")
    cut = lines.index("actions:")
    domain = "\n".join(lines[:cut] + ["..."] + lines[cut:])
    code, err = validate(capsys, tmp_path, domain)
    assert code == 2
    (line,) = err
    assert f"d.yaml:{cut + 2}:1: YAML syntax error: text after the document-end marker '...' of line {cut + 1}" in line


# --- defect 4: a quote left open in mid-file -------------------------------------------------------------


def test_an_open_quote_in_mid_file_is_said_at_the_quote_not_at_the_next_apostrophe(capsys, tmp_path):
    # the problem's name opened with ' on line 2; the next apostrophe is the comment's "report's" on line 20
    problem = DEFAULT.replace("problem: default\n", "problem: 'default\n", 1)
    assert problem.split("\n")[19].startswith("# The report's scene")
    code, err = validate(capsys, tmp_path, RIVER, problem)
    assert code == 2
    (line,) = err
    assert line.startswith(f"tamp: error: {tmp_path / 'p.yaml'}:2:10: YAML syntax error: the text opened with ' "
                           "here runs on to line 20, where YAML fails (")
    assert "at 20:14)" in line and "is its closing ' missing? end it with ' on this line" in line


@pytest.mark.parametrize("text, where, runs_to, fails_at", [
    # the rest of a flow list read as quoted text: the quote, not the '[', is the cause
    ("domain: x\ntypes: ['item, bank]\npredicates:\n  at: [item, bank]\n# it's\n", "2:9", 5, "5:6"),
    # a quoted key over lines: the scanner's 'while scanning a simple key'
    ("domain: x\npredicates:\n  at: [a]\n  'p: [a]\n  q: [a]\n  r: [it's]\n", "4:3", 6, "6:10"),
    # double quotes, closed by a later value's opening quote
    ('domain: x\ndescription: "river\n  a\n  path: "a b"\n', "2:14", 4, "4:10"),
    # inside the quoted text: a '---' line
    ("domain: x\ndescription: 'river\n---\n  b'\n", "2:14", 3, "3:1"),
])
def test_runaway_quotes_are_said_where_they_open(text, where, runs_to, fails_at):
    msg = syntax_error(text)
    quote = text.split("\n")[int(where.split(":")[0]) - 1][int(where.split(":")[1]) - 1]
    assert msg.startswith(f"f.yaml:{where}: YAML syntax error: the text opened with {quote} here runs on to line "
                          f"{runs_to}, where YAML fails (")
    assert f" at {fails_at})" in msg and f"is its closing {quote} missing?" in msg


def test_a_quote_never_closed_at_the_end_of_the_file_is_said_as_before():
    assert syntax_error("domain: x\ndescription: 'abc\ntypes: [a]\n") == (
        "f.yaml:2:14: YAML syntax error: the text opened with ' here is never closed (end it with ' (a ' inside it "
        "is written ''))")


def test_a_quoted_text_over_lines_that_is_closed_is_fine():
    y, errors = parse_yaml("domain: x\ndescription: 'a long\n  text'\ntypes: [a]\n", "f.yaml")
    assert y.plain()["description"] == "a long text" and errors == []


# --- defect 5 (in part): refused tags found and said consistently --------------------------------------
# (refusing '!!str' and YAML's other standard tags too, as docs/language.md 5.4 says, is left undone: two
# earlier review tests assert that '!!str' is accepted; see the review's report)


def test_a_refused_tag_after_an_anchor_is_refused_as_without_one():
    # '!!timestamp 2001-01-01' was refused, '&t !!timestamp 2001-01-01' read silently as text
    y, errors = parse_yaml("domain: x\ndescription: &t !!timestamp 2001-01-01\n", "f.yaml")
    assert [e.render() for e in errors] == [
        "f.yaml:2:14: YAML tag 'tag:yaml.org,2002:timestamp' is not allowed (puzzle files are plain data: remove "
        "the tag)"]


def test_an_untagged_date_like_word_with_an_anchor_is_still_text():
    y, errors = parse_yaml("domain: x\ndescription: &t 2001-01-01\n", "f.yaml")
    assert errors == [] and y.plain()["description"] == "2001-01-01"


def test_a_tagged_value_repeated_by_an_alias_is_said_once():
    y, errors = parse_yaml("domain: x\npredicates:\n  r: &z !custom [a]\n  s: *z\n  t: *z\n", "f.yaml")
    assert [e.render() for e in errors] == [
        "f.yaml:3:6: YAML tag '!custom' is not allowed (puzzle files are plain data: remove the tag)"]
