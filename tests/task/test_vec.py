"""Shape-grouped condition evaluation agrees with per-action compilation."""

import numpy as np
import pytest

from tamp.lang.load import load
from tamp.task import vec as V
from tamp.task.graph import _Compiled, build_graph
from tamp.task.ground import ground
from tests.conftest import DOMAINS, PROBLEMS


@pytest.mark.parametrize("domain,problem", [("missionaries.yaml", "missionaries-5-5.yaml"),
                                            ("bridge.yaml", "bridge-4.yaml")])
def test_grouped_conditions_match_per_action_closures(domain, problem):
    d, p = load(DOMAINS / domain, PROBLEMS / problem)
    task = ground(d, p)
    sg = build_graph(task)
    c = _Compiled(task)
    W = sg.rows[:, : task.words]
    N = sg.rows[:, task.words:].view(np.int64)
    n = sg.num_states
    checked = 0
    for a in task.actions:
        if a.condition is True:
            continue
        expected = V.compile_vec(a.condition)(W, N)
        g = c.groups[c.group_of[a.index]]
        got = g.evaluate(W, N, np.arange(n), np.full(n, c.group_row[a.index]))
        assert np.array_equal(np.asarray(expected, bool), np.asarray(got, bool)), a.label
        checked += 1
    assert checked > 0 or domain == "bridge.yaml"


def test_template_separates_shape_from_leaves():
    g1 = V.GCmp(">=", V.Value(0), 2)
    g2 = V.GCmp(">=", V.Value(3), 5)
    k1, l1 = V.template(g1)
    k2, l2 = V.template(g2)
    assert k1 == k2 and l1 == [("v", 0), ("c", 2)] and l2 == [("v", 3), ("c", 5)]
    assert V.template(V.GCmp("<", V.Value(0), 2))[0] != k1
