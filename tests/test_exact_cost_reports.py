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


def test_a_scene_plan_with_costs_beyond_2_53_refines_and_checks_exactly(tmp_path, capsys):
    """The solution's costs are ints through the refinement's independent check and ``tamp check``."""
    import json
    from tests.conftest import DOMAINS, PROBLEMS
    river = (DOMAINS / "river.yaml").read_text().replace(
        "    skill: transfer(?x, ?from, ?to)", "    cost: 2000000000000001\n    skill: transfer(?x, ?from, ?to)")
    domain, out = tmp_path / "big.yaml", tmp_path / "sol.json"
    domain.write_text(river)
    problem = str(PROBLEMS / "default.yaml")
    assert main(["run", str(domain), problem, "--rerun", "off", "--out", str(out)]) == 0  # exit 3 before
    sol = json.loads(out.read_text())
    assert sol["cost"] == 5 * 2000000000000001 + 2 and isinstance(sol["cost"], int)
    assert main(["check", str(domain), problem, str(out)]) == 0
    sol["cost"] += 1  # off by one, which a float cannot tell at this size
    out.write_text(json.dumps(sol))
    capsys.readouterr()
    assert main(["check", str(domain), problem, str(out)]) == 1
    assert "not the claimed 10000000000000008" in capsys.readouterr().out
