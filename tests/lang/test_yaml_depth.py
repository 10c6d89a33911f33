"""The YAML nesting limit is a stated number, located (review 54, item 5): it was Python's recursion
depth (400 levels passed, 900 failed) and the error named no line and no limit."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tamp.lang.yamlio import FAST_YAML_CHARS, MAX_YAML_DEPTH


def validate(capsys, tmp_path, text: str) -> tuple[int, str]:
    f = tmp_path / "deep.yaml"
    f.write_text(text)
    code = main(["validate", str(f)])
    return code, capsys.readouterr().err


@pytest.mark.parametrize("flow", [True, False])
def test_the_limit_itself_passes(capsys, tmp_path, flow):
    n = MAX_YAML_DEPTH - 1  # the document's mapping is the first level
    body = "[" * n + "]" * n if flow else "".join(f"{'  ' * i}- \n" for i in range(n))
    code, err = validate(capsys, tmp_path, f"domain: x\ndescription: {body}\n" if flow
                         else f"domain: x\ndescription:\n{body}")
    assert code == 0, err


@pytest.mark.parametrize("levels", [MAX_YAML_DEPTH + 1, 900, 5000])
@pytest.mark.parametrize("pad", [0, FAST_YAML_CHARS])  # a large file is composed by libyaml
def test_deeper_is_one_located_error_naming_the_limit(capsys, tmp_path, levels, pad):
    head = f"domain: x\npad: '{'x' * pad}'\n"
    code, err = validate(capsys, tmp_path, head + "description: " + "[" * levels + "]" * levels + "\n")
    assert code == 2
    col = len("description: ") + MAX_YAML_DEPTH  # the bracket that opens level MAX_YAML_DEPTH + 1
    assert err == (f"tamp: error: {tmp_path / 'deep.yaml'}:3:{col}: the YAML is nested more than {MAX_YAML_DEPTH} "
                   "levels deep (puzzle files need only a few levels: a bracket opened again and again?)\n")
