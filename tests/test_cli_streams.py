"""The command with a standard stream closed at start (``>&-``, ``2>&-``, ``<&-``): no traceback, the usual exit
status, an error never on stdout in place of a closed stderr (review 47, items 2 and 3)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import DOMAINS, PROBLEMS, ROOT

SCRIPT = Path(sys.executable).parent / "tamp"  # the console script pip installed, as users run it
TAMPS = {"script": [str(SCRIPT)], "module": [sys.executable, "-m", "tamp.cli"]}
RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
HANOI = [str(DOMAINS / "hanoi.yaml"), str(PROBLEMS / "hanoi-4.yaml")]


def closed(tamp: str, fds: tuple[int, ...], *argv: str) -> subprocess.CompletedProcess:
    """The command with the descriptors ``fds`` closed when it starts, the others captured."""
    def close() -> None:
        for fd in fds:
            os.close(fd)

    return subprocess.run([*TAMPS[tamp], *argv], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          preexec_fn=close, env={**os.environ, "TAMP_RERUN": "off"})


@pytest.mark.parametrize("tamp", list(TAMPS))
@pytest.mark.parametrize("argv,code", [
    (["run", *HANOI], 0),
    (["run", *HANOI, "--json"], 0),
    (["run", *RIVER, "--json"], 0),  # motions, the writer of the recording off
    (["validate", "nope.yaml"], 2),
    (["run", *RIVER[:1], str(PROBLEMS / "river-fenced.yaml")], 1),
])
def test_closed_stdout_keeps_the_exit_status_and_stderr(tamp, argv, code):
    proc = closed(tamp, (1,), *argv)
    assert proc.returncode == code, proc.stderr
    assert "Traceback" not in proc.stderr
    assert ("tamp: error: nope.yaml: no such file" in proc.stderr) == (code == 2)


@pytest.mark.parametrize("tamp", list(TAMPS))
@pytest.mark.parametrize("argv,code,says", [
    (["validate", "nope.yaml"], 2, ""),  # the error is dropped, never written on stdout
    (["validate", str(DOMAINS / "river.yaml")], 0, "ok: domain 'river-crossing'"),
    (["run", *HANOI], 0, "Plan (dijkstra): 15 steps"),
    (["run", "--bogus", *HANOI], 2, ""),
])
def test_closed_stderr_keeps_the_exit_status_and_stdout_its_own(tamp, argv, code, says):
    proc = closed(tamp, (2,), *argv)
    assert proc.returncode == code
    assert "tamp: error" not in proc.stdout and "Traceback" not in proc.stdout
    assert says in proc.stdout and (says or proc.stdout == "")


@pytest.mark.parametrize("tamp", list(TAMPS))
def test_everything_closed_still_plans_and_records(tamp, tmp_path):
    """The recording's writer is a child process: it gets /dev/null, not a file tamp opened, as 0-2."""
    rrd = tmp_path / "r.rrd"
    proc = closed(tamp, (0, 1, 2), "run", *RIVER, "--rerun", f"save={rrd}", "--out", str(tmp_path / "s.json"))
    assert proc.returncode == 0
    assert rrd.stat().st_size > 1000 and (tmp_path / "s.json").stat().st_size > 1000


@pytest.mark.parametrize("tamp", list(TAMPS))
@pytest.mark.parametrize("argv", [["validate", "-"], ["validate", str(DOMAINS / "river.yaml"), "-"]])
def test_dash_with_standard_input_closed_is_bad_input(tamp, argv):
    proc = closed(tamp, (0,), *argv)
    assert (proc.returncode, proc.stdout) == (2, "")
    assert proc.stderr.startswith("tamp: error: <stdin>: standard input is closed") and proc.stderr.count("\n") == 1


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="/dev/full is Linux's")
@pytest.mark.parametrize("argv", [["run", *HANOI, "--rerun", "off"], ["run", *HANOI, "--rerun", "off", "--json"],
                                  ["validate", *RIVER], ["--version"], ["--help"], ["run", "--help"]])
def test_output_that_cannot_be_written_is_one_line_and_exit_2(argv):
    """stdout on a full disk (/dev/full): it was a traceback ending in 'No space left on device', exit 1
    (--version and --help: exit 0, argparse dropped the failed write)."""
    with open("/dev/full", "w") as full:
        proc = subprocess.run([str(SCRIPT), *argv], cwd=ROOT, stdout=full, stderr=subprocess.PIPE, text=True,
                              timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert "tamp: error: cannot write the output: No space left on device" in proc.stderr


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="/dev/full is Linux's")
def test_an_error_that_cannot_be_said_keeps_exit_2():
    with open("/dev/full", "w") as full:
        proc = subprocess.run([str(SCRIPT), "validate", "nope.yaml"], cwd=ROOT, stdout=subprocess.PIPE, stderr=full,
                              text=True, timeout=120)
    assert proc.returncode == 2 and proc.stdout == ""
