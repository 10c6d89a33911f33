"""Nearest neighbours of targets known ahead (planners/ahead.py) are the one-target scan's, index for index."""

import math

import numpy as np
import pytest

from tamp.motion import JointSpace
from tamp.motion.planners.ahead import Ahead
from tamp.motion.planners.tree import Tree


def _grid_block(rng, size, dim=2):
    """Targets and nodes on a coarse grid: many exactly equal distances, so ties are common."""
    return rng.integers(-6, 6, (size, dim)) * (math.pi / 6)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("stride", [1, 2, 3])
@pytest.mark.parametrize("window", [1, 4, 16])
@pytest.mark.parametrize("grid", [False, True])
def test_ahead_is_the_scan_through_growth_and_ties(stride, window, grid, dim):
    space = JointSpace.torus(dim, "l1")
    rng = np.random.default_rng(11 + stride + window)
    tree = Tree(space, compiled=False)
    tree.add(np.zeros(dim))
    ahead = Ahead(window)
    ties = 0
    for _ in range(6):
        block = _grid_block(rng, 60, dim) if grid else space.samples(rng, 60)
        for k in range(int(rng.integers(stride)), len(block), stride):
            expected = tree._index.scan_index(tree.cols[:, :tree.n], block[k])
            row = block[k].tolist() if k % 2 else None  # the caller's list of the target, or none
            assert ahead.nearest(tree.cols, tree.rows, tree.n, block, k, stride, row) == expected
            d = space.distances(block[k], tree.q[:tree.n])
            ties += int(np.sum(d == d[expected]) > 1)
            for _ in range(int(rng.integers(3))):  # nodes added between targets: the tail
                tree.add(_grid_block(rng, 1, dim)[0] if grid else space.sample(rng), 0)
    assert not grid or ties > (20 if dim == 2 else 10)  # the tie-breaking was exercised (rarer with 3 joints)


def test_tree_falls_back_to_the_scan_after_a_kill():
    space = JointSpace.torus(2, "l1")
    rng = np.random.default_rng(5)
    tree, plain = Tree(space, compiled=False), Tree(space, compiled=False, kd_from=10**9)
    for i in range(300):
        q = space.sample(rng)
        tree.add(q, i - 1)
        plain.add(q, i - 1)
    block = space.samples(rng, 40)
    assert tree.nearest_ahead(block, 0, 2) == plain.nearest(block[0])
    tree.kill_subtree(150)  # nodes 150.. are dead: the window's answers must not be used
    plain.kill_subtree(150)
    for k in range(2, 40, 2):
        near = tree.nearest_ahead(block, k, 2)
        assert near == plain.nearest(block[k]) and not tree.is_dead(near)


@pytest.mark.parametrize("dim", [2, 3])
def test_block_queries_skip_dead_nodes_through_kills_and_ties(dim):
    """``nearest_of`` below the KD crossover with dead nodes (the window masks them): the masked scan's node,
    never a dead one, through kills in mid-window, growth, and duplicate nodes."""
    space = JointSpace.torus(dim, "l1")
    rng = np.random.default_rng(21 + dim)
    tree = Tree(space, compiled=False, blocks=True)
    tree.add(np.zeros(dim))
    kills = asked = 0
    for block_no in range(12):
        block = _grid_block(rng, 40, dim) if block_no % 2 else space.samples(rng, 40)
        for k in range(len(block)):
            got = tree.nearest_of(block, k)
            keys = tree._index.keys(tree.cols[:, :tree.n], block[k])
            if tree._dead is not None:
                keys[tree._dead[:tree.n]] = np.inf
            assert not tree.is_dead(got) and keys[got] == keys.min()
            asked += 1
            q = tree.q[got].copy() if k % 7 == 0 else space.sample(rng)  # some duplicates: exact ties
            tree.add(q, got)
            if k in (5, 23) and tree.n > 20:  # a bad edge found lazily, mid-window
                tree.kill_subtree(int(rng.integers(1, tree.n)))
                kills += 1
    assert kills >= 20 and tree._dead is not None and tree._dead[:tree.n].any() and asked == 480


def test_ahead_only_where_it_is_exact():
    assert Tree(JointSpace.torus(2, "l1"))._ahead is not None
    assert Tree(JointSpace.torus(2, "euclidean"))._ahead is None
    assert Tree(JointSpace.torus(3, "l1"))._ahead is not None
    assert Tree(JointSpace.torus(4, "l1"))._ahead is None
    assert Tree(JointSpace.torus(6, "l1"))._ahead is None


def test_three_joint_scores_are_the_keys_sum():
    """The 3-joint scan adds its rows left to right; its nearest is the keys' (BLAS's product) nearest."""
    space = JointSpace.torus(3, "l1")
    rng = np.random.default_rng(9)
    tree = Tree(space, compiled=False, kd_from=10**9)
    for _ in range(2000):
        tree.add(space.sample(rng))
    index = tree._index
    for q in space.samples(rng, 200):
        scores = index._torus_l1_scores(tree.cols[:, :tree.n], q)
        assert np.array_equal(3 * math.pi - scores, index.keys(tree.cols[:, :tree.n], q))


def test_ahead_off_its_stride_still_answers_exactly():
    """A caller that skips off the stride (a turn missed) gets targets the window never scanned: rescanned."""
    space = JointSpace.torus(2, "l1")
    rng = np.random.default_rng(2)
    tree = Tree(space, compiled=False)
    for _ in range(50):
        tree.add(space.sample(rng))
    ahead, block, k = Ahead(8), space.samples(rng, 200), 0
    while k < len(block):
        assert ahead.nearest(tree.cols, tree.rows, tree.n, block, k, 2) == tree._index.scan_index(
            tree.cols[:, :tree.n], block[k])
        tree.add(space.sample(rng))
        k += int(rng.integers(1, 4))
