"""docs/pddl.md shows what 'tamp convert' really writes for its worked example, and that it solves."""

from __future__ import annotations

import re
from pathlib import Path

from tamp.cli import main

DOC = Path(__file__).resolve().parent.parent.parent / "docs" / "pddl.md"


def _blocks(lang: str) -> list[str]:
    text = DOC.read_text(encoding="utf-8")
    text = text[:text.index("\n## Export")]  # the worked example is the import half's
    return re.findall(rf"```{lang}\n(.*?)```", text, re.S)


def test_the_worked_example_is_what_convert_writes(tmp_path, monkeypatch, capsys):
    domain, problem = _blocks("pddl")
    monkeypatch.chdir(tmp_path)
    Path("gripper.pddl").write_text(domain)
    Path("gripper-2.pddl").write_text(problem)
    assert main(["convert", "gripper.pddl", "gripper-2.pddl", "-o", "yaml"]) == 0
    assert capsys.readouterr().out.split() == ["yaml/gripper.yaml", "yaml/gripper-2.yaml"]
    assert [Path("yaml/gripper.yaml").read_text(), Path("yaml/gripper-2.yaml").read_text()] == _blocks("yaml")
    for files in (["gripper.pddl", "gripper-2.pddl"], ["yaml/gripper.yaml", "yaml/gripper-2.yaml"]):
        assert main(["run", *files, "--task-only"]) == 0
        out = capsys.readouterr().out
        assert "gripper-strips / gripper-2: 28 safe states, 104 transitions, 2 goal states" in out
        assert "Plan (dijkstra): 5 steps, cost 5" in out
