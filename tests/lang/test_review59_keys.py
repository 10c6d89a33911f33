"""A look-alike letter in a mapping key is named (review 59, defect 6): 'prеcondition' showed as 'precondition'."""

from __future__ import annotations

from tamp.cli import main
from tests.conftest import DOMAINS, PROBLEMS


def validate_river_with(capsys, tmp_path, old: str, new: str) -> str:
    """stderr of 'tamp validate' on the river domain with ``old`` replaced by ``new`` once (exit 2 asserted)."""
    text = (DOMAINS / "river.yaml").read_text()
    assert old in text
    bad = tmp_path / "d.yaml"
    bad.write_text(text.replace(old, new, 1))
    assert main(["validate", str(bad), str(PROBLEMS / "default.yaml")]) == 2
    return capsys.readouterr().err


def test_a_look_alike_letter_in_a_key_is_named(capsys, tmp_path):
    err = validate_river_with(capsys, tmp_path, "    precondition:", "    pr\u0435condition:")
    assert "unknown key 'pr\u0435condition'" in err and "(did you mean 'precondition'? its '\u0435' (U+0435 " \
        "CYRILLIC SMALL LETTER IE) is a look-alike from another alphabet: retype it)" in err, err
    assert err.count("\n") == 1, err


def test_an_ascii_misspelt_key_has_no_look_alike_words(capsys, tmp_path):
    err = validate_river_with(capsys, tmp_path, "    precondition:", "    precondtion:")
    assert "did you mean 'precondition'?" in err and "look-alike" not in err, err


def test_a_look_alike_letter_in_a_constraint_name_is_refused(capsys, tmp_path):
    """Review 61, finding 13: 'unаttended-meal' (a Cyrillic 'а') was accepted, while such an action name is not."""
    err = validate_river_with(capsys, tmp_path, "  unattended-meal:", "  un\u0430ttended-meal:")
    assert "is not a valid constraint name: it has the character '\u0430' (U+0430 CYRILLIC SMALL LETTER A)" in err
    assert err.count("\n") == 1, err
