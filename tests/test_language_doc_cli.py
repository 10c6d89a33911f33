"""docs/language.md agrees with what tamp does: §9's synopsis and exit codes, §5.6's error places, §2.4's
one-item shorthand."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tamp.cli import build_parser
from tests.conftest import load_text

DOC = (Path(__file__).resolve().parent.parent / "docs" / "language.md").read_text()
SECTION9 = DOC[DOC.index("## 9. The command line"):DOC.index("### `tamp explain`")]
SYNOPSIS = SECTION9.split("\n\n")[1]


def _commands() -> dict:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return dict(sub.choices)


def _synopsis_of(command: str) -> str:
    """The synopsis lines of one command: its line and the continuation lines under it."""
    lines = SYNOPSIS.split("\n")
    start = next(i for i, line in enumerate(lines) if re.match(rf"\s*tamp {command}\b", line))
    out = [lines[start]]
    for line in lines[start + 1:]:
        if re.match(r"\s*tamp ", line):
            break
        out.append(line)
    return "\n".join(out)


@pytest.mark.parametrize("command", sorted(_commands()))
def test_the_synopsis_lists_every_command_with_every_option(command: str) -> None:
    text = _synopsis_of(command)
    for action in _commands()[command]._actions:
        if not action.option_strings or action.dest in ("help", "verbose"):
            continue
        assert any(opt in text for opt in action.option_strings), (command, action.option_strings, text)


def test_the_exit_codes_listed_are_the_cli_s() -> None:
    epilog = build_parser().epilog
    for code in re.findall(r"\b(\d{1,3}) [a-z]", epilog.split("exit codes:")[1]):
        assert f"`{code}`" in SECTION9, code


DOMAIN = """\
domain: d
types: [item]
predicates: {at: item}
actions:
  move:
    parameters: {x: item}
    precondition: at(?x)
    effect: not at(?x)
"""


@pytest.mark.parametrize("goal, where", [
    ("goal: at(b) and\n  at(zz)\n", (7, 6)),
    ("goal: at(b) and\n  at(b) and\n    at(zz)\n", (8, 8)),
])
def test_an_error_in_a_multi_line_plain_scalar_points_at_the_token(goal: str, where: tuple[int, int]) -> None:
    from tamp.errors import ErrorList

    problem = "problem: p\ndomain: d\nobjects: {item: [a, b]}\ninit:\n  - at(a)\n" + goal
    with pytest.raises(ErrorList) as e:
        load_text(DOMAIN, problem)
    [err] = e.value.errors
    assert "unknown name 'zz'" in err.message and (err.location.line, err.location.col) == where
    assert "7:6" in DOC[DOC.index("### 5.6"):DOC.index("## 6. Semantics")]


@pytest.mark.parametrize("objects, init, goal", [
    ("{item: a}", "at(a)", "not at(a)"),
    ("{item: [a]}", "at(a)", "[not at(a)]"),
    ("{item: a}", "[at(a)]", "not at(a)"),
])
def test_one_item_may_be_written_without_a_list(objects: str, init: str, goal: str) -> None:
    # 'init: at(a)' was refused as 'init must be a list' while 'objects: {item: a}', 'at: item' and 'goal: at(a)'
    # were accepted: every one-item list of the problem now takes the shorthand, as docs/language.md §2.4 says
    d, p = load_text(DOMAIN, f"problem: p\ndomain: d\nobjects: {objects}\ninit: {init}\ngoal: {goal}\n")
    assert d.predicates["at"].arg_types == ("item",)
    assert p.objects == {"a": "item"} and p.init_facts == frozenset({("at", "a")})
    assert "`init: at(a)`" in DOC
