"""Mangled PDDL never gives a traceback: every outcome is a model or located input errors."""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tamp.errors import ErrorList, TampError
from tamp.lang.load import load_texts
from tamp.task.solve import solve_task

PDDL = Path(__file__).resolve().parent.parent / "pddl"
PAIRS = [("briefcase-domain", "briefcase-1"), ("fuel-domain", "fuel-1"), ("roads-domain", "roads-1"),
         ("hanoi-domain", "hanoi-4")]
TEXTS = [((PDDL / f"{d}.pddl").read_text(), (PDDL / f"{p}.pddl").read_text()) for d, p in PAIRS]
WORDS = ["(", ")", "-", "?x", "and", "or", "not", "when", "forall", "exists", "1.5", "=", "(either a b)", "object",
         "total-cost", "increase", ":action", ":parameters", "3", "- number", "(:types a - a)", "imply", "(and)"]
_TOK = re.compile(r";[^\n]*|[()]|[^\s();]+|\s+")


@settings(max_examples=150, deadline=None)
@given(st.integers(0, len(TEXTS) - 1), st.booleans(),
       st.lists(st.tuples(st.integers(0, 3), st.integers(0, 10**6), st.integers(0, 10**6),
                          st.sampled_from(WORDS)), min_size=1, max_size=4))
def test_mangled_pddl_gives_errors_not_tracebacks(pair, in_problem, edits):
    texts = list(TEXTS[pair])
    toks = _TOK.findall(texts[in_problem])
    for op, i, j, word in edits:
        i, j = i % len(toks), j % len(toks)
        if op == 0 and len(toks) > 1:
            del toks[i]
        elif op == 1:
            toks.insert(i, toks[j])
        elif op == 2:
            toks[i] = word
        else:
            toks[i], toks[j] = toks[j], toks[i]
    texts[in_problem] = "".join(toks)
    try:
        d, p = load_texts(texts[0], "d.pddl", texts[1], "p.pddl")
        solve_task(d, p, max_states=20_000)
    except ErrorList as e:
        assert e.errors and all(x.location is not None and x.location.line >= 0 for x in e.errors)
    except TampError:
        pass
