"""Review 58: an overflow that a problem's init value causes is located at that value (items 1), a problem number
too big for grounding at the number (item 2), and long numbers are not echoed whole (item 7)."""

from __future__ import annotations

import pytest

from tamp.cli import main
from tamp.errors import ErrorList, InputError, TampError
from tamp.lang.load import load_texts
from tests.conftest import DOMAINS, PROBLEMS, text_errors

ROOT = DOMAINS.parent
BIG = 10**19


def run(capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    return code, capsys.readouterr().err


def _grounding_error(domain: str, problem: str, dfile: str = "domain.yaml", pfile: str = "problem.yaml") -> str:
    from tamp.task.ground import ground

    d, p = load_texts(domain, dfile, problem, pfile)
    with pytest.raises(InputError) as e:
        ground(d, p)
    return e.value.render()


# ------------------------------------------------------------------ 1. an init value that overflows a cost


def test_a_cost_that_only_an_init_value_overflows_is_located_at_the_value(capsys, tmp_path):
    # it was 'domains/bridge.yaml:12:3: the cost of cross-alone(ann, near, far) may exceed 64-bit integers'
    text = (PROBLEMS / "bridge-4.yaml").read_text()
    assert "  - time(ann) = 1\n" in text
    f = tmp_path / "bridge.yaml"
    f.write_text(text.replace("  - time(ann) = 1\n", f"  - time(ann) = {BIG}\n"))
    code, err = run(capsys, "validate", str(DOMAINS / "bridge.yaml"), str(f))
    assert code == 2 and "Traceback" not in err, err
    assert err.splitlines() == [
        f"tamp: error: {f}:8:17: the problem's init value 'time(ann)' = 10,000,000,000,000,000,000 may make the cost "
        "of cross-alone(ann, near, far) exceed 64-bit integers (give a smaller value: state values are limited to "
        "+-2,147,483,647 and constants must keep products below 2**62)"]


def test_an_init_value_read_by_the_fast_path_is_located_too():
    # 2,000,000 cubed overflows; 'time(ann) = 2000000' is a plain entry the fast init reader takes
    domain = (DOMAINS / "bridge.yaml").read_text().replace("cost: time(?a)\n", "cost: time(?a) * time(?a) * time(?a)\n")
    problem = (PROBLEMS / "bridge-4.yaml").read_text().replace("time(ann) = 1\n", "time(ann) = 2000000\n")
    assert _grounding_error(domain, problem).startswith(
        "problem.yaml:8:17: the problem's init value 'time(ann)' = 2,000,000 may make the cost of "
        "cross-alone(ann, near, far) exceed 64-bit integers")


def test_an_effect_value_that_only_an_init_value_makes_too_large_is_located_at_the_value():
    domain = """domain: d
types: [truck]
functions:
  load: [truck]
  size: [truck]
actions:
  fill:
    parameters: {t: truck}
    precondition: load(?t) < 3
    effect: load(?t) := size(?t)
"""
    problem = "problem: p\nobjects: {truck: [t1]}\ninit:\n  - load(t1) = 0\n  - size(t1) = 3000000000\ngoal: \"true\"\n"
    assert _grounding_error(domain, problem).startswith(
        "problem.yaml:5:16: the problem's init value 'size(t1)' = 3,000,000,000 makes an effect of fill(t1) use "
        "3,000,000,000, beyond +-2,147,483,647 (give a smaller value")


def test_a_pddl_init_value_that_overflows_a_cost_is_located_at_the_value():
    domain = (ROOT / "tests/pddl/roads-domain.pddl").read_text()
    problem = (ROOT / "tests/pddl/roads-1.pddl").read_text()
    assert "(= (length a e) 20)" in problem
    problem = problem.replace("(= (length a e) 20)", f"(= (length a e) {BIG})")
    assert _grounding_error(domain, problem, "domain.pddl", "problem.pddl").startswith(
        "problem.pddl:5:37: the problem's init value 'length(a, e)' = 10,000,000,000,000,000,000 may make the cost "
        "of drive(a, e) exceed 64-bit integers")


def test_an_overflow_of_the_domains_own_is_not_blamed_on_an_init_value():
    domain = (DOMAINS / "bridge.yaml").read_text().replace("cost: time(?a)\n", f"cost: time(?a) * {BIG}\n")
    assert _grounding_error(domain, (PROBLEMS / "bridge-4.yaml").read_text()).startswith(
        "domain.yaml:12:3: the cost of cross-alone(ann, near, far) may exceed 64-bit integers")


# ------------------------------------------------------------------ 7. long numbers are not echoed whole


def test_a_problem_number_of_2000_digits_is_not_echoed_whole(capsys, tmp_path):
    f = tmp_path / "mc.yaml"
    f.write_text((PROBLEMS / "missionaries-3-3.yaml").read_text().replace("capacity: 2", "capacity: " + "9" * 2000))
    code, err = run(capsys, "validate", str(DOMAINS / "missionaries.yaml"), str(f))
    assert code == 2 and len(err) < 400, err[:500]
    assert f"{f}:7:13: number 'capacity' is 99999999... (a number of 2,000 digits), beyond +-2**62" in err


def test_a_domain_default_of_2000_digits_is_not_echoed_whole():
    domain = (DOMAINS / "missionaries.yaml").read_text().replace("capacity: 2", "capacity: -" + "9" * 2000)
    errors = text_errors(domain)
    assert len(errors) == 1 and len(errors[0]) < 300, errors
    assert "the default of number 'capacity' is -99999999... (a number of 2,000 digits), beyond" in errors[0]


@pytest.mark.parametrize("value, digits", [("9" * 5000, "5,000"), ("9" * 2000 + ".5", "2,001")])
def test_a_pddl_value_of_thousands_of_digits_is_not_echoed_whole(value, digits):
    domain = (ROOT / "tests/pddl/roads-domain.pddl").read_text()
    problem = (ROOT / "tests/pddl/roads-1.pddl").read_text().replace("(= (length a e) 20)", f"(= (length a e) {value})")
    with pytest.raises((ErrorList, InputError)) as info:
        load_texts(domain, "domain.pddl", problem, "problem.pddl")
    e = info.value
    errors = [x.render() for x in (e.errors if isinstance(e, ErrorList) else [e])]
    assert errors == [f"problem.pddl:5:37: the number 99999999... has {digits} digits, more than 1,000 (tamp computes "
                      "with 64-bit integers: give a smaller number)"]


def test_a_pddl_domain_number_of_5000_digits_is_not_echoed_whole():
    domain = (ROOT / "tests/pddl/roads-domain.pddl").read_text()
    assert "(length ?from ?to)))))" in domain
    errors = text_errors(domain.replace("(length ?from ?to)))))", "9" * 5000 + "))))"))
    assert errors == ["domain.yaml:11:41: the number 99999999... has 5,000 digits, more than 1,000 (tamp computes "
                      "with 64-bit integers: give a smaller number)"]


# ------------------------------------------------------------------ 2. a problem number too big for grounding


@pytest.mark.parametrize("capacity, message", [
    ("1_000", "the problem's number 'capacity' = 1,000 makes grounding 'cross' try more than 1,000,000 parameter "
              "bindings (1,003,002) (give a smaller value, or raise --max-bindings; the parameters of 'cross' at "
              "{domain}:15:3 range over ?m - 0..capacity, ?c - 0..capacity)"),
    ("10000000", "the problem's number 'capacity' = 10,000,000 gives the range 0..capacity in parameter 'm' of "
                 "'cross' more than 1,000,000 values (0..10,000,000) (give a smaller value, or raise --max-bindings; "
                 "the range is the domain's, at {domain}:15:3)"),
])
def test_a_problem_number_too_big_for_grounding_is_located_at_the_number(capsys, tmp_path, capacity, message):
    # it was 'domains/missionaries.yaml:15:3: grounding 'cross' would try more than ...', at the domain's action
    f = tmp_path / "mc.yaml"
    f.write_text((PROBLEMS / "missionaries-3-3.yaml").read_text().replace("capacity: 2", f"capacity: {capacity}"))
    domain = DOMAINS / "missionaries.yaml"
    code, err = run(capsys, "validate", str(domain), str(f))
    assert code == 2 and "Traceback" not in err, err
    assert err.splitlines() == [f"tamp: error: {f}:7:13: " + message.format(domain=domain)]


def test_a_range_too_big_by_the_domains_own_numbers_is_still_the_domains():
    domain = (DOMAINS / "missionaries.yaml").read_text().replace("m: 0..capacity", "m: 0..capacity * 10000000")
    with pytest.raises(TampError) as e:  # LimitExceeded
        from tamp.task.ground import ground

        ground(*load_texts(domain, "domain.yaml", (PROBLEMS / "missionaries-3-3.yaml").read_text(), "problem.yaml"))
    assert e.value.render().startswith("domain.yaml:15:3: the range 0..20000000 in parameter 'm' of 'cross' has more")


def test_a_2000_digit_number_where_a_list_or_an_expression_belongs_is_not_echoed_whole():
    huge = "9" * 2000
    errors = text_errors(f"domain: d\ntypes: {huge}\npredicates:\n  p: []\nactions:\n  a:\n    effect: {huge}\n")
    assert errors == [
        "domain.yaml:2:8: types must be a list of names or a mapping from type to parent type (got the number "
        "99999999... (a number of 2,000 digits); write 'types: [item, bank]')",
        "domain.yaml:7:13: expected effect text, got the number 99999999... (a number of 2,000 digits)"]


def test_a_range_of_a_55_digit_size_is_not_echoed_whole():
    big = " * ".join(["1000000000000000000"] * 3)
    domain = (DOMAINS / "missionaries.yaml").read_text().replace("m: 0..capacity", f"m: 0..capacity * {big}")
    from tamp.task.ground import ground

    with pytest.raises(TampError) as e:
        ground(*load_texts(domain, "domain.yaml", (PROBLEMS / "missionaries-3-3.yaml").read_text(), "problem.yaml"))
    assert e.value.render() == ("domain.yaml:15:3: the range 0..20000000... (a number of 55 digits) in parameter 'm' of "
                                "'cross' has more than 1,000,000 values (narrow the range, or raise --max-bindings)")


def test_an_init_value_of_2_16_is_located_and_a_small_one_is_not_kept():
    # where a value is written is kept from 2**16 on (a million small values keep no million entries)
    domain = (DOMAINS / "bridge.yaml").read_text().replace(
        "cost: time(?a)\n", "cost: time(?a) * time(?a) * time(?a) * time(?a)\n")
    problem = (PROBLEMS / "bridge-4.yaml").read_text().replace("time(ann) = 1\n", "time(ann) = 65536\n")
    assert _grounding_error(domain, problem).startswith(
        "problem.yaml:8:17: the problem's init value 'time(ann)' = 65,536 may make the cost of cross-alone(ann, near, "
        "far) exceed 64-bit integers")
    d, p = load_texts(domain, "domain.yaml", problem, "problem.yaml")
    assert list(p.value_locs) == [("time", "ann")]


QUANTIFIED = """domain: d
numbers: [capacity]
predicates:
  done: []
actions:
  finish:
    effect: done
constraints:
  pairs: "forbid exists ?a ?b - 0..capacity: ?a + ?b > 2 * capacity + 1"
"""


def test_a_quantifier_too_big_by_a_problem_number_is_located_at_the_number():
    # it was 'domain.yaml:9:3: 'exists' over 1,002,001 combinations is too large to expand', at the constraint
    from tamp.task.ground import ground

    problem = "problem: p\ndomain: d\nnumbers:\n  capacity: 1_000\ngoal: done\n"
    with pytest.raises(TampError) as e:
        ground(*load_texts(QUANTIFIED, "domain.yaml", problem, "problem.yaml"))
    assert e.value.render() == (
        "problem.yaml:4:13: the problem's number 'capacity' = 1,000 makes 'exists' over 1,002,001 combinations too "
        "large to expand (give a smaller value, or raise --max-bindings; the quantifier 'exists ?a - 0..capacity, "
        "?b - 0..capacity' is the domain's)")
    domain = QUANTIFIED.replace("?a ?b - 0..capacity:", "?a ?b ?c - 0..capacity * 0 + 200:")  # the domain's own
    with pytest.raises(TampError) as e:
        ground(*load_texts(domain, "domain.yaml", problem, "problem.yaml"))
    assert e.value.render().startswith("domain.yaml:9:3: 'exists' over 8,120,601 combinations is too large")
