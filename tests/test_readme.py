"""The README's examples work as shown."""

import re

from tests.conftest import ROOT


def test_readme_python_example_runs(capsys):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks
    for code in blocks:
        exec(compile(code, "README.md", "exec"), {})  # our own documentation, not user data
    out = capsys.readouterr().out
    assert out.startswith("Status.SOLVED")


def test_readme_shows_the_real_river_output(capsys):
    from tamp.cli import main
    main(["run", str(ROOT / "domains/river.yaml"), str(ROOT / "problems/default.yaml")])
    out = capsys.readouterr().out.splitlines()
    text = (ROOT / "README.md").read_text()
    for line in out[:2] + out[-1:]:
        assert line.strip() in text
    assert "Plan (dijkstra): 7 steps, cost 7" in text
