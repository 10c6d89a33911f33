"""The KD-tree index answers exactly what the linear scan answers, on the torus and with bounded joints."""

import math

import numpy as np
import pytest

from tamp.motion import JointSpace
from tamp.motion.planners.tree import Tree

SPACES = {
    "torus-2": lambda m: JointSpace.torus(2, m),
    "torus-6": lambda m: JointSpace.torus(6, m),
    "mixed-3": lambda m: JointSpace(np.array([-math.pi, -1.0, -2.5]), np.array([math.pi, 2.0, 0.5]),
                                    np.array([True, False, False]), m),
}


@pytest.mark.parametrize("metric", ["euclidean", "l1"])
@pytest.mark.parametrize("space_name", sorted(SPACES))
def test_kd_index_agrees_with_the_linear_scan(space_name, metric):
    space = SPACES[space_name](metric)
    rng = np.random.default_rng(3)
    linear, kd = Tree(space, kd_from=10**9), Tree(space, kd_from=50)
    for i in range(700):
        q = space.sample(rng)
        linear.add(q, max(0, i - 1))
        kd.add(q, max(0, i - 1))
        if i == 400:  # a bad edge found lazily: the index must forget the subtree
            linear.kill_subtree(350)
            kd.kill_subtree(350)
        if i % 7 == 0:
            target = space.sample(rng)
            a, b = linear.nearest(target), kd.nearest(target)
            assert not kd.is_dead(b)
            assert space.distance(target, kd.q[b]) == pytest.approx(space.distance(target, linear.q[a]), abs=1e-12)
            radius = 0.3 * space.max_extent
            assert linear.near(target, radius).tolist() == kd.near(target, radius).tolist()


def test_nearest_wraps_around():
    tree = Tree(JointSpace.torus(2), kd_from=1)
    tree.add(np.array([0.0, 0.0]))
    tree.add(np.array([3.1, 0.0]))
    assert tree.nearest(np.array([-3.1, 0.0])) == 1  # 0.08 away the short way round
