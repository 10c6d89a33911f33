"""Refinement's log lines and retries, and the search's clock, where the review found them unclear or wrong."""

from __future__ import annotations

import json
import logging
import subprocess
import sys

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS, ROOT

FENCED = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "river-fenced.yaml")]


def _info_lines(capsys, *argv) -> tuple[int, list[str]]:
    code = main(["-v", "run", *map(str, argv), "--rerun", "off"])
    err = capsys.readouterr().err
    logging.getLogger("tamp").handlers[:] = []
    return code, [ln for ln in err.splitlines() if ln.startswith("tamp: info: step")]


def test_each_motion_line_says_which_ik_branch_and_slot_it_is(capsys):
    code, lines = _info_lines(capsys, *FENCED)
    assert code == 1
    motions = [ln for ln in lines if " motion to " in ln]
    assert len(set(motions)) == len(motions)  # no two rounds look alike
    assert any("[any of its 2 IK branches]" in ln for ln in motions)
    assert any("[IK branch 2 of 2 on its own]" in ln for ln in motions)
    assert any("[grasped in IK branch 2 of 2, 3rd of 3 free slots]" in ln for ln in motions)
    assert all("ms planning and shortcutting" in ln for ln in motions)


def test_a_failure_no_seed_can_change_is_not_retried(capsys):
    code, lines = _info_lines(capsys, *FENCED)
    assert code == 1
    assert sum("no retry with a new seed" in ln for ln in lines) == 1
    assert not any("retry 1 of 1" in ln for ln in lines)
    assert sum(" motion to " in ln for ln in lines) == 8  # two grasps, three carries each: once


def test_a_budget_failure_is_still_retried_with_a_new_seed(tmp_path, capsys):
    problem = (PROBLEMS / "default.yaml").read_text()
    assert "iterations: 5000" in problem
    tight = tmp_path / "tight.yaml"
    tight.write_text(problem.replace("iterations: 5000", "iterations: 1"))
    code, lines = _info_lines(capsys, str(DOMAINS / "river.yaml"), tight)
    assert any("retry 1 of 1 (new seed)" in ln for ln in lines)
    assert not any("no retry with a new seed" in ln for ln in lines)


def test_the_search_time_leaves_out_importing_networkx():
    """A 0.5 s networkx import (a finder that sleeps) is not in "seconds.search" of a small graph's run."""
    code = r"""
import importlib.abc, json, sys, time
class Slow(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "networkx":
            time.sleep(0.5)
        return None
sys.meta_path.insert(0, Slow())
import io, contextlib
from tamp.cli import main
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    main(["run", sys.argv[1], sys.argv[2], "--rerun", "off", "--json"])
print(json.loads(buf.getvalue())["seconds"]["search"])
"""
    r = subprocess.run([sys.executable, "-c", code, str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-3.yaml")],
                       capture_output=True, text=True, cwd=ROOT, env={"PYTHONPATH": str(ROOT), "PATH": ""})
    assert r.returncode == 0, r.stderr
    assert float(r.stdout.strip().splitlines()[-1]) < 0.4
