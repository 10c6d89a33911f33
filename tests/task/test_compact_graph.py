"""The array-backed graph: successor index, exact deduplication, lazy networkx view."""

import numpy as np
import pytest

from tamp.lang.load import load
from tamp.task.graph import GOAL, StateGraph, build_graph
from tamp.task.ground import ground
from tamp.task.store import StateStore
from tests.conftest import DOMAINS, PROBLEMS

SHIPPED = [("river.yaml", "default.yaml"), ("hanoi.yaml", "hanoi-4.yaml"), ("bridge.yaml", "bridge-4.yaml"),
           ("missionaries.yaml", "missionaries-5-5.yaml"), ("jealous-husbands.yaml", "jealous-husbands.yaml")]


@pytest.mark.parametrize("domain,problem", SHIPPED)
def test_indexed_successors_equal_testing_every_action(domain, problem):
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    sg = build_graph(ground(d, p))
    gen = sg._c.successors
    W = sg.rows[:, : sg.task.words]
    si, ai = gen.applicable(W)
    ds, da = gen.applicable_dense(W)
    assert np.array_equal(si, ds) and np.array_equal(ai, da)
    # the index really is smaller than the task on these puzzles
    cs, _ = gen.candidates(W)
    assert len(cs) <= W.shape[0] * len(sg.task.actions)


def test_store_finds_rows_again_and_keeps_discovery_order():
    rng = np.random.default_rng(0)
    rows = rng.integers(0, 4, size=(500, 3)).astype(np.uint64)
    store = StateStore(3)
    ids = store.insert(rows)
    distinct = {r.tobytes() for r in rows}
    assert store.n == len(distinct)
    assert all(store.rows[i].tobytes() == r.tobytes() for i, r in zip(ids.tolist(), rows))
    firsts = [ids[i] for i in range(len(rows)) if ids[i] not in ids[:i]]
    assert firsts == list(range(store.n))  # new ids in order of first appearance
    again = store.insert(rows[::-1].copy())
    assert np.array_equal(again, ids[::-1]) and store.n == len(distinct)


def test_hash_collisions_never_merge_states():
    rng = np.random.default_rng(1)
    rows = rng.integers(0, 6, size=(400, 2)).astype(np.uint64)
    exact, weak = StateStore(2), StateStore(2, hash_rows=lambda r: (r[:, 0] & np.uint64(1)))  # collides a lot
    for lo in range(0, 400, 37):
        a, b = exact.insert(rows[lo: lo + 37]), weak.insert(rows[lo: lo + 37])
        assert [exact.rows[i].tobytes() for i in a] == [weak.rows[i].tobytes() for i in b]
    assert exact.n == weak.n == len({r.tobytes() for r in rows})


@pytest.mark.parametrize("domain,problem", SHIPPED)
def test_expansion_order_does_not_change_the_graph(domain, problem):
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    task = ground(d, p)
    bfs = build_graph(task)
    sg = StateGraph(task)
    rng = np.random.default_rng(2)
    while not sg.complete:  # expand random unexpanded states, a few at a time
        rest = np.flatnonzero(~sg.expanded)
        sg.expand(rng.choice(rest, size=min(3, len(rest)), replace=False))

    def edges(g):
        return sorted((g.rows[u].tobytes(), g.rows[v].tobytes(), k, c) for u, v, k, c in g.state_edges())

    assert sg.num_states == bfs.num_states and sg.num_edges == bfs.num_edges
    assert edges(sg) == edges(bfs)
    assert sorted(sg.rows[g].tobytes() for g in sg.goals) == sorted(bfs.rows[g].tobytes() for g in bfs.goals)
    assert sg.pruned == bfs.pruned


def test_the_networkx_view_follows_the_arrays(river):
    sg = build_graph(ground(*river))
    g = sg.graph
    assert g.number_of_edges() == sg.num_edges + len(sg.goals)
    assert set(g.predecessors(GOAL)) == set(sg.goals)
    assert sg.graph is g  # cached while the graph does not grow
    assert sg.nbytes < 200 * sg.num_states + 4096
