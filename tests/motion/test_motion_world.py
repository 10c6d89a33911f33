import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from tamp.errors import InputError
from tamp.motion import ArmSpec, Box, World

from tamp.motion.scenes import report_world


def test_report_start_and_goal_free_straight_swings_blocked(world):
    assert world.is_valid(np.array([0.0, 0.0]))
    assert world.is_valid(np.array([math.pi, 0.0]))
    assert not world.is_valid(np.array([math.pi / 2, 0.0]))
    assert not world.is_valid(np.array([-math.pi / 2, 0.0]))


def test_first_contact_names_part_and_obstacle(world):
    hit = world.first_contact(np.array([math.pi / 2, 0.0]))
    assert hit is not None and hit.other == "obstacle 'top'" and hit.part in ("link 1", "held 'block'")
    assert "held 'block' hits obstacle 'top'" in world.why(np.array([math.pi / 2, 0.0]))
    assert world.first_contact(np.zeros(2)) is None and world.why(np.zeros(2)) == ""


def test_rotated_obstacle_is_exact():
    arm = ArmSpec((1.0,), (0.1,))
    # a diamond beside the link's tip: its axis-aligned bounds overlap the link, the diamond does not
    diamond = Box((1.15, 0.2), (0.3, 0.3), math.pi / 4)
    world = World(arm, {"d": diamond})
    lo = np.array(diamond.center) - 0.3 / math.sqrt(2)
    assert lo[0] < 1.0 and lo[1] < 0.05  # the bounds reach into the link's box [0, 1] x [-0.05, 0.05]
    assert world.is_valid(np.array([0.0]))
    assert world.first_invalid(np.array([[0.0]])) == -1
    assert world.contacts(np.array([0.0])) == []
    assert not world.is_valid(np.array([0.172]))  # tilted up into it
    assert world.first_invalid(np.array([[0.0], [0.172]])) == 1


def test_held_object_moves_with_the_end_effector():
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = World(arm, {"post": Box((2.4, 0.0), (0.2, 0.2))})
    assert world.is_valid(np.zeros(2))
    world.attach("long", (1.0, 0.2), grasp=(0.3, 0.0, 0.0))  # sticks out 0.8 past the tip
    assert not world.is_valid(np.zeros(2))
    assert world.first_contact(np.zeros(2)).part == "held 'long'"
    assert world.is_valid(np.array([0.5, 0.0]))
    world.detach()
    assert world.is_valid(np.zeros(2))


def test_pick_and_release_keep_the_object_where_it_is():
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = World(arm)
    world.place("goat", Box.square(0.5, (2.0, 0.0)))
    world.pick("goat", np.zeros(2))
    assert world.held[0] == "goat" and "goat" not in world.resting
    world.release(np.array([math.pi, 0.0]))
    box = world.resting["goat"]
    np.testing.assert_allclose(box.center, (-2.0, 0.0), atol=1e-9)
    assert world.held is None
    # just released: the last link, still inside it, may touch it; link 0 and anything else may not
    assert world.allowed == {"goat"}
    assert world.is_valid(np.array([math.pi, 0.0]))
    world.forbid_contact("goat")
    assert not world.is_valid(np.array([math.pi, 0.0]))  # now it blocks the arm going there
    assert "link 1 hits object 'goat'" in world.why(np.array([math.pi, 0.0]))
    with pytest.raises(InputError):
        world.place("goat", Box.square(0.5, (0, 0)))


def test_allowed_contact_is_for_the_last_link_only():
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = World(arm)
    world.place("crate", Box.square(0.5, (1.0, 0.0)))  # around the elbow and the middle of the arm
    q = np.zeros(2)
    assert not world.is_valid(q)
    world.allow_contact("crate")
    assert not world.is_valid(q) and "link 0 hits object 'crate'" in world.why(q)
    world.remove("crate")
    world.place("crate", Box.square(0.5, (2.0, 0.0)))  # at the tip: only link 1 touches it
    assert not world.is_valid(q)
    world.allow_contact("crate")
    assert world.is_valid(q)
    # the batched checks and the free-neighbourhood proof honour the allowance too
    qs = np.array([[0.0, 0.0], [0.3, 0.0], [0.0, 2.0]])
    assert [world.is_valid(r) for r in qs] == [True, True, True]
    assert world.first_invalid(qs) == -1
    assert not world.uncertified(qs[:1], 0.01)[0]
    world.forbid_contact("crate")
    assert world.first_invalid(qs) == 0
    assert world.uncertified(qs[:1], 0.01)[0]


def test_pick_while_holding_is_refused_and_keeps_both():
    world = World(ArmSpec((1.0, 1.0)))
    world.place("a", Box.square(0.2, (2.0, 0.0)))
    world.place("b", Box.square(0.2, (-2.0, 0.0)))
    world.pick("a", np.zeros(2))
    with pytest.raises(InputError, match="already holds 'a'"):
        world.pick("b", np.array([math.pi, 0.0]))
    assert world.held[0] == "a" and "b" in world.resting


def test_self_collision_folded_back_three_links():
    arm = ArmSpec((1.0, 1.0, 1.0), (0.1, 0.1, 0.1))
    world = World(arm)
    assert world.is_valid(np.array([0.0, 0.5, 0.5]))
    folded = np.array([0.0, math.pi, math.pi])
    assert not world.is_valid(folded)
    assert world.first_contact(folded).part == "link 0" and world.first_contact(folded).other == "link 2"
    assert World(arm, self_collision=False).is_valid(folded)


def test_held_object_against_non_adjacent_link():
    arm = ArmSpec((1.0, 1.0), (0.1, 0.1))
    world = World(arm)
    world.attach("block", (0.5, 0.5))
    folded = np.array([0.0, math.pi])  # the block sits on link 0
    assert not world.is_valid(folded)
    assert str(world.first_contact(folded)) == "link 0 hits held 'block'"


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000))
def test_batched_check_agrees_with_single_checks(seed):
    world = report_world()
    world.add_obstacle("tilted", Box((-1.2, 1.0), (0.6, 0.3), 0.7))
    qs = np.random.default_rng(seed).uniform(-math.pi, math.pi, (40, 2))
    single = [world.is_valid(q) for q in qs]
    exact = [not world.contacts(q) for q in qs]
    assert single == exact
    first = world.first_invalid(qs)
    assert first == (single.index(False) if False in single else -1)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_certified_neighbourhoods_are_free(seed):
    """The claim behind fast fine checks: an unmasked row's whole box of radius spacing/2 is free."""
    world = report_world()
    world.add_obstacle("tilted", Box((-1.2, 1.0), (0.6, 0.3), 0.7))
    rng = np.random.default_rng(seed)
    spacing = 0.1
    rows = rng.uniform(-math.pi, math.pi, (30, 2))
    mask = world.uncertified(rows, spacing)
    for q in rows[~mask]:
        for dq in rng.uniform(-spacing / 2, spacing / 2, (20, 2)):
            assert not world.contacts(q + dq)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 10_000))
def test_per_row_spacing_certificates_are_free(seed):
    world = report_world()
    rng = np.random.default_rng(seed)
    rows = rng.uniform(-math.pi, math.pi, (30, 2))
    spacing = rng.uniform(0.0, 0.2, 30)
    mask = world.uncertified(rows, spacing)
    for q, sp in zip(rows[~mask], spacing[~mask]):
        for dq in rng.uniform(-sp / 2, sp / 2, (20, 2)):
            assert not world.contacts(q + dq)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000))
def test_batched_check_agrees_for_rotated_base_offset_grasp_and_three_links(seed):
    rng = np.random.default_rng(seed)
    arm = ArmSpec((0.8, 0.7, 0.5), (0.1, 0.08, 0.06), base=(0.3, -0.2, 0.9))
    world = World(arm, {"a": Box((0.9, 0.9), (0.5, 0.3), 0.4), "b": Box((-1.0, 0.2), (0.3, 0.9), -1.1)})
    world.attach("tool", (0.4, 0.2), grasp=(0.15, 0.1, 0.7))
    qs = rng.uniform(-math.pi, math.pi, (40, 3))
    single = [world.is_valid(q) for q in qs]
    assert single == [not world.contacts(q) for q in qs]
    assert world.first_invalid(qs) == (single.index(False) if False in single else -1)
    for i in range(0, 40, 5):  # rows one at a time too, so every row is compared
        assert (world.first_invalid(qs[i:i + 1]) == -1) == single[i]
    spacing = 0.08
    mask = world.uncertified(qs, spacing)
    for q in qs[~mask]:
        for dq in rng.uniform(-spacing / 2, spacing / 2, (10, 3)):
            assert not world.contacts(q + dq)
