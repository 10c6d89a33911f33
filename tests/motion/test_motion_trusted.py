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


@pytest.mark.parametrize("name", ["narrow", "clutter-3"])  # the two-joint path and the general one
def test_single_checks_are_the_motions_configurations_in_plan_order(name):
    world = SCENES[name]().world
    seen = []
    world.trusted_is_valid = lambda q: seen.append(q) or True
    si = SpaceInfo(JointSpace.for_arm(world.arm, "l1"), world)
    rng = np.random.default_rng(4)
    for _ in range(50):
        a = rng.uniform(-math.pi, math.pi, world.arm.dof).tolist()
        target = [x + v for x, v in zip(a, rng.uniform(-0.1, 0.1, world.arm.dof))]  # short: all single checks
        seen.clear()
        si.checks = 0
        b, reached, ok = si.extend_list(a, target, 10.0, target_valid=True)
        d = [(y - x + math.pi) % (2 * math.pi) - math.pi for x, y in zip(a, target)]
        n = math.ceil(max(map(abs, d)) / si.resolution - 1e-9)
        probes, rest = si._plan(n)
        assert ok and reached and si.checks == len(seen) == n - 1
        assert seen == [[x + v * f for x, v in zip(a, d)] for f in probes + rest]
