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
