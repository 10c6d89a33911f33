"""The trusted checker entry (World.trusted_is_valid) SpaceInfo's float path uses: same answers, no input check."""

import math

import numpy as np
import pytest

from tamp.errors import InputError
from tamp.motion import JointSpace, SpaceInfo
from tamp.motion.scenes import SCENES


@pytest.mark.parametrize("name", sorted(SCENES))
def test_trusted_entry_agrees_with_is_valid(name):
    world = SCENES[name]().world
    rng = np.random.default_rng(7)
    qs = rng.uniform(-math.pi, math.pi, (600, world.arm.dof))
    public = [world.is_valid(q) for q in qs]
    assert 0 < sum(public) < len(public)  # both answers occur: the comparison means something
    assert [world.trusted_is_valid(q) for q in qs.tolist()] == public


def test_trusted_entry_follows_scene_edits():
    world = SCENES["narrow"]().world
    q = [math.pi / 2, 0.0]  # straight up, through the report scene's top box
    assert world.trusted_is_valid(q)
    world.place("crate", SCENES["report"]().world.obstacles["top"])  # over the arm at q
    assert world.is_valid(np.array(q)) is world.trusted_is_valid(q) is False


def test_public_entry_still_refuses_nan():
    world = SCENES["narrow"]().world
    with pytest.raises(InputError):
        world.is_valid(np.array([math.nan, 0.0]))


def test_spaceinfo_float_path_uses_the_trusted_entry():
    world = SCENES["narrow"]().world
    calls = []
    world.trusted_is_valid = lambda q: calls.append(q) or True  # an instance attribute shadows the method
    si = SpaceInfo(JointSpace.for_arm(world.arm, "l1"), world)
    _, _, ok = si.extend_list([0.0, 0.0], [0.1, 0.0], 1.0)  # 5 segments: all checked one at a time
    assert ok and si.checks == len(calls) == 5
