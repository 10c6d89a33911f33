"""Numbers as written (review 54, items 1, 2 and 9).

YAML 1.1 reads 010 as octal 8, 1:30 as 90 and 0b11 as 3: a puzzle number means what it shows, so
those forms are refused at their line. Integers past Python's 4,300-digit int() limit were a
ValueError traceback and exit 1 in every reader; they are one error at their line, exit 2. A
date-like word was refused as a YAML tag nobody wrote: it is text.
"""

from __future__ import annotations

import json
import re

import pytest

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS

HUGE = "9" * 5000

DOMAIN = "domain: x\npredicates: {{p: []}}\nactions:\n  a:\n    effect: p\n    cost: {cost}\n"
PROBLEM = "problem: q\ndomain: x\ngoal: p\n"
FLUENT_DOMAIN = "domain: x\nfunctions: {{f: []}}\nactions:\n  a:\n    effect: f() += {step}\n"
FLUENT_PROBLEM = "problem: q\ndomain: x\n{extra}init: [f() = {start}]\ngoal: f() = 3\n"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def files(tmp_path, domain: str, problem: str) -> tuple[str, str]:
    d, p = tmp_path / "d.yaml", tmp_path / "p.yaml"
    d.write_text(domain)
    p.write_text(problem)
    return str(d), str(p)


@pytest.mark.parametrize("cost, form, value", [("010", "octal", 8), ("1:30", "base-60", 90), ("0b11", "binary", 3),
                                               ("0x1F", "hexadecimal", 31), ("-0b1", "binary", -1)])
def test_a_yaml_1_1_integer_form_is_refused_at_its_line(capsys, tmp_path, cost, form, value):
    code, out, err = run(capsys, "run", *files(tmp_path, DOMAIN.format(cost=cost), PROBLEM), "--rerun", "off")
    assert (code, out) == (2, "")
    assert err == (f"tamp: error: {tmp_path / 'd.yaml'}:6:11: '{cost}' is YAML 1.1's {form} notation for {value}: "
                   f"tamp reads numbers as written, in decimal (write {value}, or quote '{cost}' if it is a name "
                   "or text)\n")


@pytest.mark.parametrize("cost, want", [("10", 10), ("1_000", 1000), ("+5", 5), ("0", 0)])
def test_decimal_integers_are_read_as_written(capsys, tmp_path, cost, want):
    code, out, err = run(capsys, "run", *files(tmp_path, DOMAIN.format(cost=cost), PROBLEM), "--rerun", "off")
    assert code == 0, err
    assert f"1 step, cost {want}" in out


def one_error(err: str, file, line: int) -> None:
    lines = err.splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert re.match(rf"tamp: error: {re.escape(str(file))}:{line}:\d+: the number 9{{8}}\.\.\. has 5,000 digits, "
                    r"more than (1,000|Python reads \(4,300\)) \(tamp computes with 64-bit integers: give a smaller "
                    r"number\)$", lines[0]), lines[0]


def test_a_number_of_5000_digits_in_a_domain_is_one_error(capsys, tmp_path):
    d = tmp_path / "d.yaml"
    d.write_text(f"domain: big\nnumbers: {{cap: {HUGE}}}\n")
    code, out, err = run(capsys, "validate", str(d))
    assert (code, out) == (2, "")
    one_error(err, d, 2)


def test_a_number_of_5000_digits_in_an_effect_or_an_init_value_is_one_error(capsys, tmp_path):
    d, p = files(tmp_path, FLUENT_DOMAIN.format(step=HUGE), FLUENT_PROBLEM.format(extra="", start=1))
    code, out, err = run(capsys, "validate", d, p)
    assert (code, out) == (2, "")
    one_error(err, d, 5)
    d, p = files(tmp_path, FLUENT_DOMAIN.format(step=1), FLUENT_PROBLEM.format(extra="", start=HUGE))
    code, out, err = run(capsys, "validate", d, p)
    assert (code, out) == (2, "")
    one_error(err, p, 3)


def test_a_number_of_5000_digits_in_a_scene_is_one_error_with_json_too(capsys, tmp_path):
    text = (PROBLEMS / "default.yaml").read_text()
    assert "seed: 0}" in text
    p = tmp_path / "p.yaml"
    p.write_text(text.replace("seed: 0}", f"seed: {HUGE}}}"))
    code, out, err = run(capsys, "validate", str(DOMAINS / "river.yaml"), str(p))
    assert (code, out) == (2, "")
    one_error(err, p, 40)
    code, out, err = run(capsys, "run", str(DOMAINS / "river.yaml"), str(p), "--json", "--rerun", "off")
    assert code == 2 and json.loads(out)["status"] == "error"


def test_a_number_of_5000_digits_in_a_solution_is_one_error(capsys, tmp_path):
    river = (str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml"))
    sol = tmp_path / "sol.json"
    assert run(capsys, "run", *river, "--rerun", "off", "--out", str(sol))[0] == 0
    text = sol.read_text()
    assert '"cost": 7' in text
    sol.write_text(text.replace('"cost": 7', '"cost": 1' + "0" * 5000, 1))
    code, out, err = run(capsys, "check", *river, str(sol))
    assert (code, out) == (2, "")
    assert err == (f"tamp: error: {sol}: the solution holds a number of 5,001 digits: no solution has one "
                   "(a tamp-solution/1 file is what `tamp run --out FILE` writes)\n")


def test_a_date_like_word_is_text_and_a_written_timestamp_tag_is_still_refused(capsys, tmp_path):
    extra = "description: 2026-12-24 10:00:00\n"
    d, p = files(tmp_path, FLUENT_DOMAIN.format(step=1), FLUENT_PROBLEM.format(extra=extra, start=1))
    code, out, err = run(capsys, "validate", d, p)
    assert code == 0 and err == "", err
    extra = "description: !!timestamp 2026-12-24\n"
    d, p = files(tmp_path, FLUENT_DOMAIN.format(step=1), FLUENT_PROBLEM.format(extra=extra, start=1))
    code, out, err = run(capsys, "validate", d, p)
    assert code == 2 and "YAML tag 'tag:yaml.org,2002:timestamp' is not allowed" in err


@pytest.mark.parametrize("value, says", [
    ("010", "'010' is YAML 1.1's octal notation for 8"),
    ("two", "the default of number 'capacity' must be an integer (got 'two')"),
])
def test_a_refused_number_default_is_the_one_error(capsys, tmp_path, value, says):
    """review 57, B3: a refused default left the number undeclared, so each of its uses was 'unknown name'."""
    text = (DOMAINS / "missionaries.yaml").read_text()
    assert "  capacity: 2" in text and text.count("capacity") > 2
    f = tmp_path / "m.yaml"
    f.write_text(text.replace("  capacity: 2", f"  capacity: {value}", 1))
    code, out, err = run(capsys, "validate", str(f))
    assert code == 2 and err.count("\n") == 1 and f"{f}:13:13: {says}" in err, err
