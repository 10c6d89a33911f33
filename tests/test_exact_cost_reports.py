"""Costs beyond 2**53 read exactly in every report: explain, the recording's events and the plan check."""

from __future__ import annotations

import pytest

from tamp.cli import main

DOMAIN = """domain: fl
predicates:
  done: []
actions:
  a-pricier:
    effect: done
    cost: 9007199254740993
  b-cheaper:
    effect: done
    cost: 9007199254740992
"""
PROBLEM = "problem: p\ndomain: fl\ngoal: done\n"
EXACT = "9007199254740992"  # 2**53, which ':g' printed as 9.0072e+15


@pytest.fixture
def files(tmp_path):
    (tmp_path / "d.yaml").write_text(DOMAIN)
    (tmp_path / "p.yaml").write_text(PROBLEM)
    return str(tmp_path / "d.yaml"), str(tmp_path / "p.yaml")


def test_explain_prints_the_exact_cost(files, capsys):
    assert main(["explain", *files]) == 0
    out = capsys.readouterr().out
    assert f"a plan of cost {EXACT} exists" in out and "e+15" not in out


def test_run_and_its_recording_events_keep_the_exact_cost(files, tmp_path, capsys, monkeypatch):
    from tamp.record.recorder import RerunRecorder
    events: list[str] = []
    original = RerunRecorder._event
    monkeypatch.setattr(RerunRecorder, "_event", lambda self, text, level="INFO": (events.append(text),
                                                                                   original(self, text, level))[1])
    assert main(["run", *files, "--rerun", f"save={tmp_path / 'x.rrd'}"]) == 0
    out = capsys.readouterr().out
    assert f"b-cheaper()   [cost {EXACT}]" in out and f"Total cost: {EXACT}" in out
    costly = [e for e in events if "cost" in e]
    assert costly and all(EXACT in e and "e+15" not in e for e in costly), costly
