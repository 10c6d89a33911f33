"""Ctrl-C and kill while the installed ``tamp`` console script starts (review 47, item 4).

pip's script (``from tamp.entry import main``) is what users run; the other
start-up tests run ``python -m tamp.cli``. A signal from the moment tamp's
own code runs is one line and 130 (143), never a traceback; before that
(Python's start-up, pip's script importing ``re``) it is Python's.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.conftest import DOMAINS, PROBLEMS, ROOT

SCRIPT = Path(sys.executable).parent / "tamp"
RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
TAMP_FRAME = re.compile(r'File "[^"]*/tamp/[^"]*\.py"')  # a traceback through tamp's own code

# the real console script, run as Python runs it, with a real signal raised when a module is first looked up
SIGNAL_AT_IMPORT = """
import runpy, signal, sys
SIG, TARGET, SCRIPT = getattr(signal, sys.argv[1]), sys.argv[2], sys.argv[3]
class Signal:
    def find_spec(self, name, path=None, target=None):
        if name == TARGET:
            sys.meta_path.remove(self)
            signal.raise_signal(SIG)
sys.meta_path.insert(0, Signal())
sys.argv = [SCRIPT, *sys.argv[4:]]
if SCRIPT == "-m":  # python -m tamp.cli
    runpy.run_module("tamp.cli", run_name="__main__", alter_sys=True)
else:
    runpy.run_path(SCRIPT, run_name="__main__")
"""


def test_the_console_script_is_the_entry_module():
    text = SCRIPT.read_text()
    assert "from tamp.entry import main" in text, "reinstall: pip install -e ."
    body = (ROOT / "tamp/entry.py").read_text()
    first = [ln for ln in body.split('"""', 2)[2].splitlines() if ln.strip() and not ln.startswith("#")][0]
    assert first.startswith("import _signal"), first  # nothing to import before the handlers
    assert (ROOT / "tamp/__init__.py").read_text().count("import") == 0  # the package stays light


START_UP = ["tamp.interrupt", "tamp.cli", "argparse", "logging", "tamp.errors", "json", "tamp.words", "gc"]


# python -m tamp.cli: runpy looks tamp.cli up before any of tamp's code runs, so not that one
@pytest.mark.parametrize("how,module", [("script", m) for m in START_UP] + [("-m", m) for m in START_UP
                                                                             if m != "tamp.cli"])
@pytest.mark.parametrize("sig,code,line", [("SIGINT", 130, "tamp: interrupted"),
                                           ("SIGTERM", 143, "tamp: terminated (SIGTERM)")])
def test_a_signal_at_each_import_of_start_up_is_one_line(how, module, sig, code, line):
    proc = subprocess.run([sys.executable, "-c", SIGNAL_AT_IMPORT, sig, module, str(SCRIPT) if how == "script"
                           else "-m", "validate", *RIVER], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert (proc.returncode, proc.stderr, proc.stdout) == (code, line + "\n", "")


def test_with_json_an_early_signal_is_the_interrupted_object():
    proc = subprocess.run([sys.executable, "-c", SIGNAL_AT_IMPORT, "SIGINT", "tamp.interrupt", str(SCRIPT), "run",
                           *RIVER, "--json"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 130 and proc.stderr == "tamp: interrupted\n"
    assert proc.stdout == json.dumps({"status": "interrupted", "reason": "interrupted (Ctrl-C)"}, indent=1) + "\n"


def test_sigint_to_the_console_script_at_any_moment_of_start_up_is_one_line_and_130():
    """Real SIGINTs at several delays after the start. Whatever lands once tamp's code runs is one line and
    130 (or, after the work, the command's own status); a traceback through tamp's files fails. What lands
    before (a death by SIGINT, Python's 'Fatal Python error: init_import_site', a traceback in frozen importlib
    before the script's first line, as 'Failed checking if argv[0] is an import path entry', a traceback in
    pip's script at its 'import re' or while Python finds and compiles tamp.entry) is Python's
    start-up, counted but allowed; the old script's traceback at 'from tamp.cli import main' is not."""
    outcomes: dict[float, str] = {}
    for delay in (0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.05, 0.07, 0.1, 0.15, 0.25):
        proc = subprocess.Popen([str(SCRIPT), "run", *RIVER, "--rerun", "off"], cwd=ROOT, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
        assert not TAMP_FRAME.search(err), f"{delay} s: a traceback through tamp:\n{err}"
        if "Traceback" in err and "Fatal Python error" not in err:  # only in pip's lines before tamp.entry runs
            lines = err.splitlines()
            frames = [(ln, lines[i + 1].strip()) for i, ln in enumerate(lines[:-1])
                      if ln.strip().startswith(f'File "{SCRIPT}"')]
            # no frame of the script at all: Python's own start-up (site, a path hook checking argv[0]) was hit;
            # 'line 0': the script's code object had not run its first statement yet
            assert not frames or ", line 0," in frames[-1][0] or \
                re.fullmatch(r"import \w+|from tamp\.entry import main", frames[-1][1]), (delay, err)
        if proc.returncode == -signal.SIGINT or "Fatal Python error" in err or "Traceback" in err:
            outcomes[delay] = "python"  # the interpreter was still starting: none of tamp had run
            continue
        if proc.returncode in (0, 1):
            outcomes[delay] = "finished"
            continue
        assert (proc.returncode, err) == (130, "tamp: interrupted\n"), (delay, proc.returncode, err)
        outcomes[delay] = "interrupted"
    assert "interrupted" in outcomes.values(), outcomes
    python = [d for d, o in outcomes.items() if o == "python"]
    interrupted = [d for d, o in outcomes.items() if o == "interrupted"]
    assert not python or max(python) < max(interrupted), outcomes  # Python's window comes first


@pytest.mark.parametrize("with_sigint_ignored", [False, True])
def test_a_process_started_with_sigint_ignored_keeps_it_ignored(with_sigint_ignored):
    """tamp.entry takes SIGINT only from Python's default handler ('tamp run ... &' in a script, nohup: a kill
    stops it, SIGTERM is taken), and the command runs as before either way."""
    code = ("import signal, sys, tamp.entry\n"
            "print(sorted(int(s) for s in tamp.entry._taken))\n")
    preexec = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if with_sigint_ignored else None
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, preexec_fn=preexec,
                          timeout=60)
    want = [int(signal.SIGTERM)] if with_sigint_ignored else sorted([int(signal.SIGINT), int(signal.SIGTERM)])
    assert json.loads(proc.stdout) == want
    env = {**os.environ, "TAMP_RERUN": "off"}
    proc = subprocess.run([str(SCRIPT), "validate", *RIVER], capture_output=True, text=True, cwd=ROOT, env=env,
                          preexec_fn=preexec, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("ok: domain")
