"""Review 65: message-quality leftovers. Bad input is said at the right file and place, with a hint."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS


def _err(capsys, *files) -> str:
    assert main(["validate", *map(str, files)]) == 2
    return capsys.readouterr().err


@pytest.mark.parametrize("line, where, quote, opened, hint", [
    ("problem: 'the farmer's boat'", "2:21", "'", 10,
     "a ' inside a '-quoted text is written '' (doubled), or quote the text with \" instead"),
    ('problem: "say "hi" now"', "2:15", '"', 10, "a \" inside a \"-quoted text is written \\\", or quote the text "
                                                "with ' instead"),
])
def test_a_quote_closed_early_is_said_at_the_quote(capsys, tmp_path, line, where, quote, opened, hint):
    """review 65, 1: 'the farmer's boat' (closed after 'farmer') was said as an indentation problem."""
    text = (PROBLEMS / "default.yaml").read_text().replace("problem: default", line)
    f = tmp_path / "p.yaml"
    f.write_text(text)
    err = _err(capsys, DOMAINS / "river.yaml", f)
    assert err == (f"tamp: error: {f}:{where}: YAML syntax error: the text opened with {quote} at column {opened} "
                   f"ends at this {quote}, and more text follows it ({hint})\n")


def test_a_quote_closed_early_in_a_list(capsys, tmp_path):
    f = tmp_path / "d.yaml"
    f.write_text("domain: x\ntypes: ['farmer's', bank]\n")
    assert "d.yaml:2:16: YAML syntax error: the text opened with ' at column 9 ends at this '" in _err(capsys, f)


@pytest.mark.parametrize("end", ["...   more", "... more # note"])
def test_text_after_the_document_end_on_its_line_is_said_so(capsys, tmp_path, end):
    """review 65, 2: '...   more' got the wording for text after a top level written as {...} or [...]."""
    f = tmp_path / "p.yaml"
    f.write_text((PROBLEMS / "default.yaml").read_text() + end + "\n")
    lines = f.read_text().count("\n")
    err = _err(capsys, DOMAINS / "river.yaml", f)
    assert err == (f"tamp: error: {f}:{lines}:{end.index('more') + 1}: YAML syntax error: text after the "
                   "document-end marker '...' on its line ('...' ends the YAML document, and only a comment "
                   "('# ...') may follow it on its line: remove the text, or the '...')\n")


def test_text_on_a_line_after_the_document_end_keeps_its_message(capsys, tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("domain: x\n...\nmore\n")
    assert "p.yaml:3:1: YAML syntax error: text after the document-end marker '...' of line 2" in _err(capsys, f)


@pytest.mark.parametrize("text, where, says", [
    ("&k domain: river-crossing\ntypes: [item]\n*k : other\n", "3:1",
     "duplicate key 'domain' (first given at line 1; the alias *k repeats the key anchored at line 1)"),
    ("domain: x\npredicates:\n  &p at: [item]\n  holds: []\n  *p : [item, item]\n", "5:3",
     "duplicate key 'at' (first given at line 3; the alias *p repeats the key anchored at line 3)"),
])
def test_a_duplicate_key_an_alias_makes_is_said_at_the_alias(capsys, tmp_path, text, where, says):
    """review 65, 3: the duplicate was located at the anchor, where nothing is written twice."""
    f = tmp_path / "d.yaml"
    f.write_text(text)
    assert f"{f}:{where}: {says}\n" in _err(capsys, f)


def test_a_duplicate_key_in_a_mapping_an_alias_repeats_is_said_once(capsys, tmp_path):
    f = tmp_path / "d.yaml"
    f.write_text("domain: x\ntypes: [item]\npredicates: &p\n  at: [item]\n  at: [item, item]\nx-copy: *p\n")
    assert _err(capsys, f).count("duplicate key") == 1


def test_a_merge_key_is_refused_at_its_line(capsys, tmp_path):
    """review 65, 3: '<<: *base' is not read, so it makes no duplicate: it is refused where it is written."""
    f = tmp_path / "p.yaml"
    f.write_text("x-base: &b {wolf: item}\nproblem: p\ndomain: river-crossing\nobjects:\n  <<: *b\n  wolf: item\n")
    assert f"{f}:5:3: YAML merge keys ('<<') are not supported (write the keys out)\n" in _err(capsys, f)


def _run(capsys, *files) -> str:
    assert main(["run", "--task-only", *map(str, files)]) == 2
    return capsys.readouterr().err


def test_a_plan_total_past_2_62_that_an_init_value_causes_blames_the_problem(capsys, tmp_path, monkeypatch):
    """review 65, 4: the total was blamed on the domain's action, whose cost is fine with a smaller time."""
    monkeypatch.chdir(tmp_path)
    text = (PROBLEMS / "bridge-4.yaml").read_text()
    f = tmp_path / "p.yaml"
    f.write_text(text.replace("time(dan) = 10", "time(dan) = 4611686018427387900"))
    line = next(n for n, s in enumerate(f.read_text().split("\n"), 1) if "time(dan)" in s)
    err = _run(capsys, DOMAINS / "bridge.yaml", f)
    assert err.startswith(f"tamp: error: {f}:{line}:"), err
    assert ("the problem's init value 'time(dan)' = 4,611,686,018,427,387,900 makes the plan found cost "
            "4,611,686,018,427,387,907 in total (5 steps; cross-together(cat, dan, near, far) costs "
            "4,611,686,018,427,387,900), beyond the limit of 2**62 = 4,611,686,018,427,387,904 (give a smaller "
            "value: costs and plan totals are integers kept exact in 64 bits)\n") in err, err


def test_a_plan_total_past_2_62_of_the_domain_s_costs_still_blames_the_domain(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    d = tmp_path / "d.yaml"
    d.write_text((DOMAINS / "bridge.yaml").read_text().replace("cost: time(?a)\n", "cost: 3000000000000000000\n"))
    f = tmp_path / "p.yaml"
    f.write_text((PROBLEMS / "bridge-4.yaml").read_text().replace("time(dan) = 10", "time(dan) = 3000000000000000000"))
    err = _run(capsys, d, f)
    assert f"{d}:" in err and "the plan found costs" in err, err


def test_a_bindings_limit_past_the_estimate_that_a_problem_number_causes_blames_the_problem(capsys, tmp_path):
    """review 65, 5: 'capacity: 90' in the problem passes the estimate before grounding (the precondition may
    prune), then grounding tries more than the limit: that was blamed on the domain's action."""
    f = tmp_path / "p.yaml"
    f.write_text((PROBLEMS / "missionaries-3-3.yaml").read_text().replace("capacity: 2", "capacity: 90"))
    line = next(n for n, s in enumerate(f.read_text().split("\n"), 1) if "capacity: 90" in s)
    assert main(["validate", "--max-bindings", "10000", str(DOMAINS / "missionaries.yaml"), str(f)]) == 2
    err = capsys.readouterr().err
    assert err == (f"tamp: error: {f}:{line}:13: the problem's number 'capacity' = 90 makes grounding 'cross' try "
                   "more than 10,000 parameter bindings (give a smaller value, or raise --max-bindings; the "
                   f"parameters of 'cross' at {DOMAINS / 'missionaries.yaml'}:15:3 range over ?m - 0..capacity, "
                   "?c - 0..capacity)\n"), err


def test_a_bindings_limit_past_the_estimate_of_the_domain_s_ranges_still_blames_the_domain(capsys, tmp_path):
    d = tmp_path / "d.yaml"
    d.write_text((DOMAINS / "missionaries.yaml").read_text().replace("0..capacity", "0..90"))
    f = tmp_path / "p.yaml"
    f.write_text((PROBLEMS / "missionaries-3-3.yaml").read_text().replace("capacity: 2", "capacity: 90"))
    assert main(["validate", "--max-bindings", "10000", str(d), str(f)]) == 2
    err = capsys.readouterr().err
    assert f"{d}:" in err and "grounding 'cross' tried more than 10,000 parameter bindings" in err, err
