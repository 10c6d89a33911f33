"""Hostile and large input files (issue 9): limits refused in words, honest files loaded fast and the same.

The hostile files run in a subprocess with a memory limit and a timeout: a
regression then fails the test instead of taking the machine down.
"""

from __future__ import annotations

import errno
import logging
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tamp.errors import ErrorList, InputError
from tamp.lang import expr as E
from tamp.lang import load as L
from tamp.lang import yamlio
from tamp.lang.yamlio import Limits, parse_yaml, read_yaml
from tests.conftest import DOMAINS, PROBLEMS, ROOT

MEMORY = 1_500_000_000  # bytes of address space for the subprocess: python + numpy + fcl fit, a billion laughs not


def _limited() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def tamp_limited(*argv: str, stdin: bytes | None = None, env: dict | None = None,
                 timeout: float = 60) -> subprocess.CompletedProcess:
    """``tamp ARGV`` in a subprocess with MEMORY of address space."""
    return subprocess.run([sys.executable, "-m", "tamp.cli", *argv], cwd=ROOT, input=stdin, capture_output=True,
                          timeout=timeout, preexec_fn=_limited, env={**os.environ, **(env or {})})


def laughs(levels: int = 9, width: int = 10, where: str = "description") -> str:
    """A 'billion laughs': each anchor aliases the previous one ``width`` times."""
    lines = ["domain: lol", f"{where}:", f"  a0: &a0 [{', '.join(['lol'] * width)}]"]
    lines += [f"  a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def one_error(proc: subprocess.CompletedProcess) -> str:
    err = proc.stderr.decode()
    assert proc.returncode == 2, err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tamp: error: "), lines
    return lines[0]


# ------------------------------------------------------------- the limits themselves


def test_the_memory_limit_leaves_room_for_an_honest_run():
    """Otherwise every refusal below would pass for the wrong reason."""
    proc = tamp_limited("validate", "domains/river.yaml", "problems/default.yaml")
    assert proc.returncode == 0, proc.stderr


def test_billion_laughs_in_an_ignored_key_is_refused_within_a_second(tmp_path):
    f = tmp_path / "lol.yaml"
    f.write_text(laughs())
    assert f.stat().st_size < 700
    t = time.perf_counter()
    with pytest.raises(InputError) as e:
        read_yaml(f)
    assert time.perf_counter() - t < 1.0
    assert "aliases expand the file by" in e.value.message and "TAMP_MAX_ALIAS_NODES" in e.value.hint
    line = one_error(tamp_limited("validate", str(f)))
    assert "more than the limit of 100,000" in line


def test_the_alias_limit_can_be_raised_and_honest_anchors_pass(tmp_path):
    f = tmp_path / "lol.yaml"
    f.write_text(laughs(levels=3))  # 1,110 values through aliases
    with pytest.raises(InputError):
        read_yaml(f, Limits(max_alias_nodes=1000))
    y, errors = read_yaml(f, Limits(max_alias_nodes=2000))
    assert y.get("description").get("a2").is_list and not errors
    proc = tamp_limited("validate", str(f), env={"TAMP_MAX_ALIAS_NODES": "500"})
    assert "more than the limit of 500" in one_error(proc)


def test_an_alias_inside_its_own_anchor_is_refused():
    with pytest.raises(InputError) as e:
        parse_yaml("domain: d\ndescription: &a [x, *a]\n", "d.yaml")
    assert "refers to the collection that contains it" in e.value.message
    assert str(e.value.location) == "d.yaml:2:14"


def test_a_file_above_the_size_limit_is_refused_without_being_read(tmp_path):
    f = tmp_path / "huge.yaml"
    with open(f, "wb") as out:
        out.truncate(10_000_000_000)  # sparse: 10 GB that a reader would have to read
    line = one_error(tamp_limited("validate", str(f), timeout=30))
    assert "the file is 10000.0 MB, larger than the limit of 20 MB" in line and "TAMP_MAX_FILE_MB" in line


def test_the_size_limit_can_be_lowered_and_applies_to_stdin(tmp_path):
    text = (DOMAINS / "river.yaml").read_bytes()
    assert len(text) > 1000
    proc = tamp_limited("validate", "-", stdin=text, env={"TAMP_MAX_FILE_MB": "0.001"})
    assert "<stdin>: the file is larger than the limit of 1,000 bytes (0.001 MB)" in one_error(proc)
    proc = tamp_limited("validate", "domains/river.yaml", env={"TAMP_MAX_FILE_MB": "0.001"})
    assert "larger than the limit" in one_error(proc)
    assert "is not a number" in one_error(tamp_limited("validate", "-", env={"TAMP_MAX_FILE_MB": "lots"}))


@pytest.mark.parametrize("stdin", [False, True])
def test_a_raised_size_limit_reads_the_file_as_it_is(stdin):
    # read(limit + 1) reserved the limit first: 1e9 MB was a MemoryError traceback on any file
    text = (DOMAINS / "river.yaml").read_bytes()
    argv = ("validate", "-", "problems/default.yaml") if stdin else ("validate", "domains/river.yaml")
    proc = tamp_limited(*argv, stdin=text if stdin else None, env={"TAMP_MAX_FILE_MB": "1e9"})
    assert proc.returncode == 0 and proc.stdout.startswith(b"ok"), proc.stderr


@pytest.mark.parametrize("path", ["/dev/zero", "/dev/urandom", "fifo"])
def test_devices_and_pipes_are_refused_in_a_sentence(tmp_path, path):
    if path == "fifo":
        path = str(tmp_path / "fifo")
        os.mkfifo(path)  # opening it would block for ever: the timeout catches that
    line = one_error(tamp_limited("validate", path, timeout=30))
    assert "is not a regular file (a device, a pipe or a socket)" in line


def test_os_errors_in_words(tmp_path):
    loop = tmp_path / "loop.yaml"
    os.symlink(tmp_path / "other.yaml", loop)
    os.symlink(loop, tmp_path / "other.yaml")
    with pytest.raises(InputError) as e:
        read_yaml(loop)
    assert e.value.message == "too many levels of symbolic links (a symlink loop?)"
    # Root reads any file, so a denied read is simulated; the words are what the user sees.
    assert yamlio._os_words(PermissionError(errno.EACCES, "Permission denied")) == \
        ("permission denied: the file cannot be read", "check its permissions (ls -l)")
    with pytest.raises(InputError, match="a part of the path is not a directory"):
        read_yaml(DOMAINS / "river.yaml" / "x.yaml")


def test_a_binary_file_is_located_at_its_first_bad_byte(tmp_path):
    f = tmp_path / "bin.yaml"
    f.write_bytes(b"domain: d\ntypes: [a, \xff]\n")
    with pytest.raises(InputError) as e:
        read_yaml(f)
    assert str(e.value.location) == f"{f}:2:12" and "not UTF-8 text (byte 0xff)" in e.value.message


# ------------------------------------------------------------- large honest files


def _facts_problem(n: int, values: int = 0) -> str:
    disks = max(2, int(n ** 0.5) + 1)
    names = [f"d{i}" for i in range(disks)]
    rows = [f"  - on({names[i // disks]}, {names[i % disks]})" for i in range(n)]
    rows += [f"  - size({names[i]}) = {i}" for i in range(values)]
    return ("problem: big\ndomain: hanoi\nobjects:\n  disk: [" + ", ".join(names) + "]\n  peg: [left]\ninit:\n"
            + "\n".join(rows) + "\ngoal: on(d0, left)\n")


def _load(problem: str):
    domain = L.load_domain(DOMAINS / "hanoi.yaml")
    y, errors = parse_yaml(problem, "p.yaml")
    return L.read_problem(y, "p.yaml", domain, errors)


MIXED_INIT = """problem: mixed
domain: hanoi
objects: {disk: [d1, d2], peg: [left, right]}
init:
  - on(d1, d2)
  - on( d2 ,left )
  - on(d1, d2)
  - clear(d1)
  - clear(right)
  - size(d1) = 1
  - size(d2)=2
  - size(left) = -4
  - size(right) = 004
  - "on(d1,  right)"
  - 'clear(left)'
goal: on(d1, right)
"""


def test_the_fast_path_for_init_gives_the_same_problem_as_the_parser(monkeypatch):
    fast = _load(MIXED_INIT)
    monkeypatch.setattr(L._FastInit, "take", lambda self, items, facts, values, progress: list(items))
    slow = _load(MIXED_INIT)
    assert fast.init_facts == slow.init_facts and fast.init_values == slow.init_values
    assert ("on", "d2", "left") in fast.init_facts and fast.init_values[("size", "right")] == 4


@pytest.mark.parametrize("entry,message", [
    ("on(d1, d9)", "unknown name 'd9'"),
    ("on(d1)", "wrong arity"),
    ("on(left, d1)", "type mismatch: argument 1 of 'on'"),
    ("size(d1) = 3", "'size(d1)' is given two values"),
    ("onn(d1, d2)", "unknown predicate or function 'onn'"),
    ("on(d1, d2) = 3", "expected a number, got the formula 'on(d1, d2)'"),
])
def test_what_the_fast_path_does_not_take_is_worded_by_the_parser(entry, message):
    text = MIXED_INIT.replace("  - clear(d1)\n", f"  - clear(d1)\n  - {entry}\n")
    with pytest.raises(ErrorList) as e:
        _load(text)
    assert any(message in err.message for err in e.value.errors), [err.render() for err in e.value.errors]


def test_a_large_file_through_libyaml_loads_as_through_pyyaml(monkeypatch):
    text = _facts_problem(6_000, values=50)
    assert len(text) > yamlio.FAST_YAML_CHARS
    fast = _load(text)
    monkeypatch.setattr(yamlio, "FAST_YAML_CHARS", 10**12)
    slow = _load(text)
    assert len(fast.init_facts) == 6_000 and fast.init_facts == slow.init_facts
    assert fast.init_values == slow.init_values


def test_a_large_file_with_a_mistake_is_located_like_a_small_one():
    text = _facts_problem(6_000).replace("  - on(d3, d4)\n", "  - on(d3, d4\n")
    with pytest.raises(ErrorList) as e:
        _load(text)
    line = text[: text.index("  - on(d3, d4\n")].count("\n") + 1
    assert [err.location.line for err in e.value.errors] == [line]


def test_loading_reports_progress_in_the_verbose_log(monkeypatch, caplog):
    monkeypatch.setattr(L._Progress, "EVERY", 0.0)
    with caplog.at_level(logging.DEBUG, logger="tamp.lang"):
        _load(_facts_problem(20_000))
    progress = [r.getMessage() for r in caplog.records if r.getMessage().startswith("reading init:")]
    assert progress and "of 20,000 entries" in progress[0]
    assert any("read init: 20,000 facts" in r.getMessage() for r in caplog.records)


# ------------------------------------------------------------- nesting, not length


@pytest.mark.parametrize("op,kind", [("and", "formula"), ("or", "formula"), ("+", "term"), ("*", "term")])
@pytest.mark.parametrize("n", [99, 150, 5000])
def test_a_long_chain_is_not_deep(op, kind, n):
    text = f" {op} ".join(f"f(?x{i})" if kind == "term" else f"p(?x{i})" for i in range(n))
    e = E.parse(text, kind)
    depth, stack = 0, [(e, 1)]
    while stack:
        x, d = stack.pop()
        depth = max(depth, d)
        stack.extend((c, d + 1) for c in E.children(x))
    assert depth <= 16  # balanced: log2(5000) + the calls
    if kind == "formula":
        assert len(e.operands) == n


def test_real_nesting_is_still_limited_and_the_limit_is_documented():
    with pytest.raises(E.ExprSyntaxError, match="nested more than 100 levels deep"):
        E.parse("not " * 101 + "p")
    with pytest.raises(E.ExprSyntaxError, match="nested more than 100 levels deep"):
        E.parse("f(" * 101 + "1" + ")" * 101, "term")
    E.parse("not " * 90 + "p")
    with pytest.raises(E.ExprSyntaxError, match="nested more than 100 levels deep"):
        E.parse(" - ".join(["x"] * 101), "term")  # '-' does not associate: each term nests (documented)
    E.parse("(" * 500 + "p" + ")" * 500)  # parentheses alone do not nest anything
    assert "nested more than 100 levels" in (ROOT / "docs" / "language.md").read_text()


def test_a_chain_keeps_its_meaning():
    e = E.parse("1 + 2 + 3 * 4 * 5 - 6 - 7 + 8", "term")
    assert L.static_int(e, {}) == 1 + 2 + 3 * 4 * 5 - 6 - 7 + 8
    goal = " and ".join(f"on(d{i}, d{i + 1})" for i in range(30)) + " or clear(left)"
    assert isinstance(E.parse(goal), E.Or)


def test_a_goal_of_5000_conjuncts_loads_and_grounds():
    from tamp.task.ground import ground

    text = (PROBLEMS / "default.yaml").read_text()
    text = text[: text.index("goal:")] + "goal: " + " and ".join(["at(wolf, right)"] * 5000) + "\n"
    domain = L.load_domain(DOMAINS / "river.yaml")
    y, errors = parse_yaml(text, "p.yaml")
    task = ground(domain, L.read_problem(y, "p.yaml", domain, errors))
    assert task.actions


# ------------------------------------------------------------- the parser cache


def test_the_shipped_parser_was_built_from_this_grammar():
    """After a grammar change: python -m tamp.lang.expr (start-up time depends on it)."""
    with open(E.PARSER_FILE, "rb") as f:
        key = f.readline().rstrip(b"\n").decode()
    assert key.split()[1] == E.parser_key().decode().split()[1]


def test_a_saved_parser_parses_as_a_fresh_one(tmp_path, monkeypatch):
    path = tmp_path / "p.lark"
    E.save_parser(path)
    monkeypatch.setattr(E, "PARSER_FILE", path)
    E._parser.cache_clear()
    try:
        loaded = E._parser()
        fresh = E._build()
        for text, start in [("exists ?a - item: p(?a) and not q(?a, b)", "start_formula"),
                            ("count(?b) += max(1, ?n - 2)", "start_effect"), ("forbid a implies b", "start_constraint")]:
            assert loaded.parse(text, start=start) == fresh.parse(text, start=start)
        path.write_bytes(b"tamp-expr 0000 lark-0\n" + path.read_bytes().split(b"\n", 1)[1])
        E._parser.cache_clear()
        assert E._parser().parse("p", start="start_formula") is not None  # stale key: built again
    finally:
        E._parser.cache_clear()


@pytest.mark.parametrize("limit, expected", [
    # 'the file is 0.0 MB, larger than the limit of 0 MB': the sizes now in bytes when MB cannot tell them apart
    ("0.001", "the file is SIZE bytes, larger than the limit of 1,000 bytes (0.001 MB)"),
    ("0.000001", "the file is SIZE bytes, larger than the limit of 1 byte (1e-06 MB)"),
])
def test_a_small_size_limit_states_both_sizes_in_bytes(limit, expected):
    expected = expected.replace("SIZE", f"{(DOMAINS / 'river.yaml').stat().st_size:,}")
    line = one_error(tamp_limited("validate", "domains/river.yaml", env={"TAMP_MAX_FILE_MB": limit}))
    assert expected in line, line


@pytest.mark.parametrize("limit", ["0", "0.0", "-1", "1e-9", "nan", "inf", "lots"])
def test_a_size_limit_that_would_refuse_every_file_is_refused_itself(limit):
    # a limit of 0 MB refused every file as 'larger than the limit of 0 MB'
    line = one_error(tamp_limited("validate", "domains/river.yaml", env={"TAMP_MAX_FILE_MB": limit}))
    assert f"TAMP_MAX_FILE_MB={limit!r} is not a number of at least 1e-06 (one byte)" in line, line
    assert "unset it to use the default, 20" in line


def test_the_size_of_a_large_file_near_the_limit_is_told_in_bytes(tmp_path):
    from tamp.lang.yamlio import Limits, _too_big

    err = _too_big("f.yaml", Limits(max_bytes=20_000_000), 20_000_001)
    assert "the file is 20,000,001 bytes, larger than the limit of 20,000,000 bytes (20 MB)" in err.message
    assert "21.0 MB, larger than the limit of 20 MB" in _too_big("f.yaml", Limits(), 21_000_000).message
