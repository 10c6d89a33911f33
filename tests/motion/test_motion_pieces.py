"""Certificates for straight pieces of motion (``Pieces``), audited by the independent geometry.

Along a piece the links' absolute angles change together, so joints that turn
opposite ways move the outer links less than a box of joint changes allows;
certification uses that. These tests check that it is still a proof: what is
accepted is free everywhere, and a tiny clip between sample points is refused.
"""

import math

import numpy as np
import pytest

from tamp.motion import ArmSpec, Box, World, space_info
from tamp.motion.audit import path_touches, touching_rows
from tamp.motion.scenes import SCENES
from tamp.motion.spaceinfo import Pieces, SpaceInfo

ARM = ArmSpec((1.0, 1.0), (0.1, 0.1))
# Joints turning opposite ways: the arm straightens, then bends the other way. The far corner of the
# forearm reaches farthest along +x once, about 57% of the way, between two of the samples that
# check_path takes at resolution / 4.
A, B = np.array([-0.3088, 0.6376]), np.array([0.29, -0.56])


def _farthest_corner(a, b):
    """(t, x, y) where the forearm's far corner on its +y side is farthest along +x on a -> b."""
    t = np.linspace(0.0, 1.0, 200_001)
    x, y, c, s = World(ARM, {})._collider.part_poses(a + t[:, None] * (b - a))
    cx = x[:, 1] + 0.5 * c[:, 1] - 0.05 * s[:, 1]
    cy = y[:, 1] + 0.5 * s[:, 1] + 0.05 * c[:, 1]
    i = int(np.argmax(cx))
    return t[i], cx[i], cy[i]


def _post(beyond: float) -> World:
    """A 2e-4 post whose near side is ``beyond`` past the farthest the corner gets (negative: inside)."""
    _, x, y = _farthest_corner(A, B)
    return World(ARM, {"post": Box((x + 1e-4 + beyond, y), (2e-4, 2e-4))})


def test_a_clip_of_about_1e4_rad_between_fine_samples_is_refused():
    world = _post(-1e-9)  # the corner pokes 1e-9 into it, for about 1e-4 rad of the motion
    t_star, _, _ = _farthest_corner(A, B)
    t = np.linspace(t_star - 0.001, t_star + 0.001, 400_001)
    hit = touching_rows(world, A + t[:, None] * (B - A))
    window = (t[hit].max() - t[hit].min()) * np.abs(B - A).max()
    assert 5e-5 < window < 3e-4  # it really touches, but only for about 1e-4 rad
    si = space_info(world)
    assert si.check_motion(A, B)  # sampled at the resolution ...
    assert si.check_path(np.array([A, B]), si.resolution / 4) == -1  # ... and at resolution / 4, it slips through
    assert not si.certify_motion(A, B)  # certified, it is refused
    assert si.certify_path(np.array([A, B])) == 0


def test_the_same_motion_1e3_clear_of_the_post_is_proven_and_free():
    world = _post(1e-3)
    si = space_info(world)
    assert si.certify_motion(A, B)
    assert not path_touches(world, np.array([A, B]), 0.001)


def test_a_checker_that_ignores_the_changes_proves_boxes_with_the_same_answers():
    """Pieces are box widths to a checker that does not read ``changes``: sound, only more work."""

    class Boxes:
        def __init__(self, world):
            self.world = world

        def is_valid(self, q):
            return self.world.is_valid(q)

        def first_invalid(self, qs):
            return self.world.first_invalid(qs)

        def uncertified(self, qs, spacing):
            return self.world.uncertified(qs, np.array(spacing))  # a plain array: the boxes

    for beyond, free in ((-1e-9, False), (1e-3, True)):
        world = _post(beyond)
        boxes = SpaceInfo(space_info(world).space, Boxes(world))
        pieces = space_info(world)
        assert boxes.certify_motion(A, B) is free and pieces.certify_motion(A, B) is free
        if free:
            assert pieces.checks < boxes.checks  # the boxes are bigger: more intervals to prove


@pytest.mark.parametrize("scene", ["report", "clutter-6"])
def test_straight_sweep_bounds_how_far_every_corner_moves_along_a_piece(scene):
    """report holds a block (a part on the end effector's frame); clutter-6 has six links."""
    col = SCENES[scene]().world._collider
    rng = np.random.default_rng(3)
    hx = np.array([p.hx for p in col.parts])
    hy = np.array([p.hy for p in col.parts])
    for _ in range(40):
        q = rng.uniform(-math.pi, math.pi, col.arm.dof)
        dq = rng.uniform(-0.3, 0.3, col.arm.dof)
        bound = col.sweep_straight(dq[None])[0]
        assert np.all(bound <= col.sweep(dq[None])[0] + 1e-12)
        t = np.linspace(-1.0, 1.0, 41)
        x, y, c, s = col.part_poses(q + t[:, None] * dq)
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            cx = x + sx * hx * c - sy * hy * s
            cy = y + sx * hx * s + sy * hy * c
            moved = np.hypot(cx - cx[20], cy - cy[20])  # from the center of the piece (t = 0)
            assert np.all(moved <= bound + 1e-12)


@pytest.mark.parametrize("scene", ["clutter-3", "report"])
def test_pieces_certificates_are_free_along_the_piece(scene):
    """uncertified(qs, Pieces.of(changes)): an unmasked row's piece row +- changes / 2 is free (audit)."""
    sc = SCENES[scene]()
    rng = np.random.default_rng(8)
    rows = rng.uniform(-math.pi, math.pi, (400, sc.links))
    changes = rng.uniform(-0.3, 0.3, (400, sc.links))
    mask = sc.world.uncertified(rows, Pieces.of(changes))
    assert (~mask).sum() > 20
    assert (~mask).sum() >= (~sc.world.uncertified(rows, np.abs(changes))).sum()  # never less than the boxes prove
    u = np.linspace(-0.5, 0.5, 101)
    for q, ch in zip(rows[~mask], changes[~mask]):
        assert not touching_rows(sc.world, q + u[:, None] * ch).any()


def test_pieces_of_length_zero_are_the_exact_check():
    """Certification checks the centers it could not prove as pieces of length 0, in the same call."""
    sc = SCENES["clutter-6-dense"]()
    qs = np.random.default_rng(4).uniform(-math.pi, math.pi, (300, sc.links))
    col = sc.world._collider
    assert col.uncertified(qs, Pieces.of(np.zeros_like(qs))).tolist() == col.invalid_rows(qs).tolist()
    assert 0 < col.invalid_rows(qs).sum() < len(qs)


def test_nan_changes_are_refused_by_the_world():
    world = World(ARM, {})
    with pytest.raises(Exception, match="spacing"):
        world.uncertified(np.zeros((1, 2)), Pieces.of(np.array([[math.nan, 0.0]])))
