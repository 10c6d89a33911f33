"""The scene's mistakes, each reported once: a section that is no mapping, a misspelt key."""

from __future__ import annotations

import pytest

from tamp.errors import ErrorList
from tamp.lang.load import load_texts
from tamp.refine.scene import load_with_scene
from tests.conftest import DOMAINS, ONE_GOAT, PROBLEMS

RIVER = (DOMAINS / "river.yaml").read_text()
GOOD = (PROBLEMS / "river-3link.yaml").read_text()

SMALL = ONE_GOAT + """scene:
  arm: {links: [{length: 1.0}, {length: 1.0}]}
  objects: {goat: {size: [0.5, 0.5]}}
  locations: LOCATIONS
"""


def scene_errors(problem: str) -> list[str]:
    d, p = load_texts(RIVER, "d.yaml", problem, "p.yaml")
    with pytest.raises(ErrorList) as e:
        load_with_scene(d, p)
    return [f"{x.location.line}:{x.location.col}: {x.message} ({x.hint})" for x in e.value.errors]


@pytest.mark.parametrize("locations, got", [("7", "got 7"), ("[left, right]", "a list of 2"), ("nowhere", "'nowhere'")])
def test_locations_that_are_no_mapping_are_one_error(locations: str, got: str) -> None:
    # read for themselves, for the placement and for each scene object: it was said three times
    errors = scene_errors(SMALL.replace("LOCATIONS", locations))
    assert len(errors) == 1 and errors[0].startswith("13:14: the scene's locations must be a mapping"), errors


@pytest.mark.parametrize("good, typo, key", [
    ("{length: 0.7,", "{lenght: 0.7,", "lenght"),
    ("{size: [0.5, 0.5]}", "{szie: [0.5, 0.5]}", "szie"),
    ("{slots: [[1.9, 0.0],", "{slot: [[1.9, 0.0],", "slot"),
    ("  objects:\n", "  objets:\n", "objets"),
    ("  locations:\n", "  location:\n", "location"),
    ("{center: [0, 1.7],", "{centre: [0, 1.7],", "centre"),
])
def test_a_misspelt_scene_key_is_one_error_and_its_value_is_still_checked(good: str, typo: str, key: str) -> None:
    assert good in GOOD
    errors = scene_errors(GOOD.replace(good, typo, 1))
    assert len(errors) == 1 and f"unknown key '{key}'" in errors[0] and "did you mean" in errors[0], errors
    # what was written under the misspelt key is read: a bad value there is reported too
    bad = GOOD.replace(good, typo, 1).replace("0.7, width", "-0.7, width").replace("[0.5, 0.5]}", "[0.5, -1]}", 1)
    assert len(scene_errors(bad)) == 3
