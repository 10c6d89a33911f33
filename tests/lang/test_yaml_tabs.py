"""A tab that YAML refuses: the message says where it is, in the indentation or between two tokens."""

from __future__ import annotations

import pytest

from tamp.errors import InputError
from tamp.lang.yamlio import parse_yaml

HEAD = "problem: p\ndomain: d\nobjects: {item: [a, b]}\n"


@pytest.mark.parametrize("body, line, col, indentation", [
    ("init: [at(a)]\ngoal:\tat(b)\n", 5, 6, False),
    ("init:\n  - at(a)\t# comment\ngoal: at(b)\n", 5, 10, False),
    ("init:\n  -\tat(a)\ngoal: at(b)\n", 5, 4, False),
    ("init:\n\t- at(a)\ngoal: at(b)\n", 5, 1, True),
    ("init:\n \t- at(a)\ngoal: at(b)\n", 5, 2, True),
])
def test_the_tab_message_says_what_is_true_where_the_tab_is(body, line, col, indentation):
    # a tab between tokens was called 'a tab where YAML expects indentation': misleading, the line is indented
    with pytest.raises(InputError) as e:
        parse_yaml(HEAD + body, "p.yaml")
    err = e.value
    assert (err.location.line, err.location.col) == (line, col)
    if indentation:
        assert "indentation" in err.message and "indent with spaces" in err.hint
    else:
        assert "between two parts of the line" in err.message and "replace the tab with a space" in err.hint
        assert "indentation" not in err.message + err.hint
