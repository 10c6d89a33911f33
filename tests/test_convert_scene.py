"""'tamp convert' checks the problem's scene as 'tamp validate' does: a scene every other command refuses is never
written (to YAML verbatim, or silently dropped from PDDL)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, ONE_GOAT, PROBLEMS

RIVER = str(DOMAINS / "river.yaml")
GOOD = (PROBLEMS / "river-3link.yaml").read_text()

BAD_SCENES = {
    "nonsense": ONE_GOAT + """scene:
  arm: nonsense
  bogus-key: [1, 2]
  locations: 7
""",
    "five-angle-start": GOOD.replace("start: [-1.1, 1.83, 0.0]", "start: [-1.1, 1.83, 0.0, 0.0, 0.0]"),
    "unreachable-slot": GOOD.replace("[1.9, 0.0], [1.6, 0.9]", "[9.9, 0.0], [1.6, 0.9]"),
}


@pytest.mark.parametrize("to", ["yaml", "pddl"])
@pytest.mark.parametrize("name", sorted(BAD_SCENES))
def test_convert_refuses_the_scene_validate_refuses(tmp_path: Path, capsys, name: str, to: str) -> None:
    problem = tmp_path / "p.yaml"
    problem.write_text(BAD_SCENES[name])
    capsys.readouterr()
    assert main(["validate", RIVER, str(problem)]) == 2
    expected = capsys.readouterr().err
    assert "error:" in expected
    out = tmp_path / "out"
    assert main(["convert", RIVER, str(problem), "--to", to, "-o", str(out)]) == 2
    got = capsys.readouterr()
    assert got.err == expected  # the same errors, each once, and no 'PDDL cannot hold the scene' warning
    assert got.out == ""
    assert not out.exists()  # nothing written, not even the directory


@pytest.mark.parametrize("to", ["yaml", "pddl"])
def test_convert_still_writes_a_good_scene(tmp_path: Path, capsys, to: str) -> None:
    out = tmp_path / "out"
    assert main(["convert", RIVER, str(PROBLEMS / "river-3link.yaml"), "--to", to, "-o", str(out)]) == 0
    assert len(list(out.iterdir())) == 2
