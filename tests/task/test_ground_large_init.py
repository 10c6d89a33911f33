"""Grounding a problem with a large static init (review47 #7): no per-fact sort keys, stages logged.

The reviewer's problem had 1,000,001 static facts and no actions; grounding then spent ~8.5 s building
a sort key for every static fact (only fluent facts need an order) and logged nothing while it did.
"""

import logging
import random

import pytest

import tamp.task.ground as G
from tamp.lang.load import load_texts
from tamp.task.ground import ground

DOMAIN = """domain: big
types: [node]
predicates:
  edge: [node, node]
  at: [node]
  seen: [node]
actions:
  go:
    parameters: {a: node, b: node}
    precondition:
      - at(?a)
      - edge(?a, ?b)
      - seen(?a)
    effect:
      - not at(?a)
      - at(?b)
"""


def problem(nodes: int, facts: int) -> str:
    rng = random.Random(7)
    lines = ["problem: big", "domain: big", "objects:", "  node:", *(f"    - n{i}" for i in range(nodes)),
             "init:", "  - at(n0)", "  - seen(n0)"]
    pairs = set()
    while len(pairs) < facts:
        pairs.add((rng.randrange(nodes), rng.randrange(nodes)))
    lines += [f"  - edge(n{a}, n{b})" for a, b in sorted(pairs)]
    lines.append("goal: at(n1)")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def big():
    return load_texts(DOMAIN, "big.yaml", problem(300, 30_000), "big-prob.yaml")


def test_static_facts_are_not_given_sort_keys(big, monkeypatch):
    d, p = big
    calls = []
    key = G._sort_key
    monkeypatch.setattr(G, "_sort_key", lambda atom: calls.append(atom) or key(atom))
    task = ground(d, p)
    assert len(p.init_facts) == 30_002 and len(task.facts) > 50  # at(n0) and at(...) of n0's neighbours: fluent
    assert len(calls) < 1_000, f"{len(calls):,} sort keys built for {len(p.init_facts):,} init facts"
    # states are still described in the readable order, the key's
    _text, rank = task._fact_text()
    n = len(task.facts)
    assert sorted(range(n), key=rank.__getitem__) == sorted(range(n), key=lambda i: key(task.facts[i]))


def test_grounding_stages_are_logged_with_counts_and_time(big, caplog):
    d, p = big
    with caplog.at_level(logging.DEBUG, logger="tamp.task.ground"):
        task = ground(d, p)
    text = "\n".join(r.getMessage() for r in caplog.records)
    assert "init split into 30,001 static facts and 1 fluent fact in " in text, text  # seen() is static
    assert "'go': " in text and " candidate bindings enumerated, " in text and " kept in " in text, text
    assert f"{len(task.actions):,} grounded actions" in text, text
    info = [r.getMessage() for r in caplog.records if r.levelno == logging.INFO]
    assert len(info) == 1 and info[0].startswith(f"grounded {len(task.actions):,} actions over "
                                                 f"{len(task.facts):,} fluent facts")
    assert info[0].endswith(" s") and " in " in info[0]


def test_sorted_atoms_is_the_readable_order():
    """Names-only atoms are sorted as tuples; integers mixed with names take the key's order."""
    from tamp.task.ground import sorted_atoms

    rng = random.Random(3)
    for _ in range(200):
        atoms = {(rng.choice("pq"), *(rng.choice([rng.randrange(-3, 12), f"o{rng.randrange(12)}"])
                                      for _ in range(rng.randrange(3))))
                 for _ in range(rng.randrange(1, 30))}
        assert sorted_atoms(atoms) == sorted(atoms, key=G._sort_key)
        names = {tuple(str(x) for x in a) for a in atoms}
        assert sorted_atoms(names) == sorted(names, key=G._sort_key)
