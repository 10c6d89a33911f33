"""An empty parameter range is warned about where the action is (review 47, item 15)."""

from tamp.cli import main

DOMAIN = """domain: er
numbers: {n: 0}
predicates:
  done: []
actions:
  e:
    parameters: {k: 1..n}
    effect: done
"""


def test_an_empty_parameter_range_names_the_file_and_line(tmp_path, capsys):
    (tmp_path / "er.yaml").write_text(DOMAIN)
    (tmp_path / "erp.yaml").write_text("problem: p\ndomain: er\nnumbers: {n: 0}\ngoal: done\n")
    assert main(["validate", str(tmp_path / "er.yaml"), str(tmp_path / "erp.yaml")]) == 0
    err = capsys.readouterr().err
    assert "er.yaml:6:3: the range 1..0 in parameter 'k' of 'e' is empty" in err, err
