"""tamp.outfiles: an output path whose folder is a file says so (it said 'no such directory', though there is
one: a file), for every command that checks its outputs (``tamp bench --csv``, the benchmark scripts)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tamp.errors import TampError
from tamp.outfiles import check_writable_file

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("below", ["x.json", "sub/x.json"])
def test_a_file_where_the_folder_should_be(tmp_path, below):
    afile = tmp_path / "afile"
    afile.write_text("")
    with pytest.raises(TampError) as e:
        check_writable_file(afile / below, "--json")
    assert f"'{afile}' is a file, not a directory" in e.value.message


def test_a_missing_folder_is_still_no_such_directory(tmp_path):
    with pytest.raises(TampError) as e:
        check_writable_file(tmp_path / "none" / "x.json", "--json")
    assert "no such directory" in e.value.message


def test_tamp_bench_csv_under_a_file(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("")
    proc = subprocess.run([sys.executable, "-m", "tamp.cli", "bench", "domains/river.yaml", "problems/default.yaml",
                           "--runs", "1", "--csv", str(afile / "x.csv")], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 2, proc.stderr
    assert f"'{afile}' is a file, not a directory" in proc.stderr and "Traceback" not in proc.stderr
