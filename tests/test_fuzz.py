"""Mutated puzzle files give a result or a clean error, never an uncaught exception.

Hypothesis mutates the shipped domains and problems at two levels: the YAML
structure (deleted keys, values swapped between fields, values replaced by
garbage) and the raw text (truncation, inserted garbage tokens). Each
mutant goes through the real command, in process; the only acceptable
outcomes are exit 0 or 1 with output, or exit 2 with one
``tamp: error: ...`` line per error and no traceback.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import tempfile
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS

PAIRS = [("river.yaml", "default.yaml"), ("missionaries.yaml", "missionaries-3-3.yaml"),
         ("hanoi.yaml", "hanoi-3.yaml"), ("bridge.yaml", "bridge-4.yaml")]
ERROR_LINE = re.compile(r"^tamp: error: .+$")
WARNING_LINE = re.compile(r"^tamp: warning: .+$")  # a refused file may be warned about too (always-true '!=')
GARBAGE = ["(", ")", "?", "?x", "and", "or not", "::", ",", "[", "]", "{", "}", "- ", ": ", "!!python/object:os.system",
           "\t", "&a", "*a", "'", '"', "#", "0..", "..9", "forbid", "exists ?q - item:", "+=", "9999999999", "-1",
           "\u00e9", "\x00", "\n", "\n  ", "f(", "==", "max(", "%", "|", ">"]
MUTANT_LIMITS = ["--max-states", "3000", "--max-bindings", "20000"]


def run_cli(domain_text: str, problem_text: str, *extra: str) -> tuple[int, str, str]:
    with tempfile.TemporaryDirectory() as tmp:
        d, p = Path(tmp, "d.yaml"), Path(tmp, "p.yaml")
        d.write_text(domain_text, encoding="utf-8", errors="surrogatepass")
        p.write_text(problem_text, encoding="utf-8", errors="surrogatepass")
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(["run", str(d), str(p), *MUTANT_LIMITS, *extra])
        return code, out.getvalue(), err.getvalue()


def check_outcome(code: int, out: str, err: str) -> None:
    assert code in (0, 1, 2)
    assert "Traceback" not in err
    if code == 2:
        lines = err.strip().splitlines()
        assert any(ERROR_LINE.match(line) for line in lines), "exit 2 without an error line"
        for line in lines:
            assert ERROR_LINE.match(line) or WARNING_LINE.match(line), line
    else:
        assert out.strip()


# ------------------------------------------------------- structure level


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _get(node, path):
    for k in path:
        node = node[k]
    return node


def _set(node, path, value):
    _get(node, path[:-1])[path[-1]] = value


def _delete(node, path):
    parent = _get(node, path[:-1])
    del parent[path[-1]]


@st.composite
def structural_mutant(draw, text: str) -> str:
    data = yaml.safe_load(text)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(data) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        op = draw(st.sampled_from(["delete", "swap", "garbage", "retype"]))
        if op == "delete":
            _delete(data, path)
        elif op == "swap":
            other = draw(st.sampled_from(paths))
            if other[: len(path)] == path or path[: len(other)] == other:
                continue
            a, b = _get(data, path), _get(data, other)
            _set(data, path, b)
            _set(data, other, a)
        elif op == "garbage":
            _set(data, path, draw(st.sampled_from(GARBAGE + [None, 0, -5, 3.5, True, [], {}, ["x"], {"k": "v"}])))
        else:
            v = _get(data, path)
            _set(data, path, [v] if not isinstance(v, list) else {"k": v})
    return yaml.safe_dump(data, sort_keys=False)


@st.composite
def text_mutant(draw, text: str) -> str:
    op = draw(st.sampled_from(["truncate", "insert", "replace"]))
    i = draw(st.integers(0, len(text)))
    if op == "truncate":
        return text[:i]
    token = draw(st.sampled_from(GARBAGE) | st.text(max_size=6))
    if op == "insert":
        return text[:i] + token + text[i:]
    j = min(len(text), i + draw(st.integers(1, 12)))
    return text[:i] + token + text[j:]


def _texts(pair):
    return (DOMAINS / pair[0]).read_text(), (PROBLEMS / pair[1]).read_text()


# TAMP_FUZZ_EXAMPLES=3000 pytest tests/test_fuzz.py  for a longer hunt
FUZZ = settings(max_examples=int(os.environ.get("TAMP_FUZZ_EXAMPLES", "150")), deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(data=st.data(), pair=st.sampled_from(PAIRS), which=st.sampled_from(["domain", "problem"]),
       level=st.sampled_from(["structure", "text"]))
def test_mutants_give_a_result_or_a_clean_error(data, pair, which, level):
    domain, problem = _texts(pair)
    target = domain if which == "domain" else problem
    strategy = structural_mutant(target) if level == "structure" else text_mutant(target)
    mutant = data.draw(strategy)
    if which == "domain":
        domain = mutant
    else:
        problem = mutant
    check_outcome(*run_cli(domain, problem))


def test_unmutated_files_solve():
    for pair in PAIRS:
        code, out, err = run_cli(*_texts(pair))
        assert code == 0, err
        assert "Total cost" in out
