"""What every benchmark script's command line shares: argument types and the output file checked before the work.

A benchmark runs for minutes; a ``--json`` path that cannot be written must be
refused before the first run, not in a traceback after the last one.
Imported as a sibling module (``python benchmarks/NAME.py`` puts this folder
first on ``sys.path``).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Callable, NoReturn

from tamp.errors import TampError
from tamp.outfiles import check_writable_file, write_atomic

__all__ = ["positive", "nonempty", "check_output", "write_json", "run_main", "INTERRUPTED"]

INTERRUPTED = 130  # the shell's exit status for a process that SIGINT ended: what Ctrl-C should give


def positive(kind: type, unit: str | None = None, at_most: int | float | None = None,
             at_least: int | float | None = None):
    """An argparse type: a number of ``kind`` above zero (and finite, for floats), within ``at_least`` and
    ``at_most`` where given (a limit where a smaller or larger value would break the work, not a taste).

    ``unit`` names what the number counts ("seconds") in the message, which says what is wanted, not only
    what was given: ``must be a finite positive number of seconds, got inf``.
    """
    wanted = ("a positive whole number" if kind is int else "a finite positive number") + (f" of {unit}" if unit else "")

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {wanted}, got {text!r}") from None
        if not value > 0 or (kind is float and not math.isfinite(value)):
            raise argparse.ArgumentTypeError(f"must be {wanted}, got {text}")
        if at_most is not None and value > at_most:
            raise argparse.ArgumentTypeError(f"must be {wanted} at most {at_most:{'g' if kind is float else ''}}, "
                                             f"got {text}")
        if at_least is not None and value < at_least:
            raise argparse.ArgumentTypeError(f"must be at least {at_least:{'g' if kind is float else ''}}"
                                             f"{' ' + unit if unit else ''}, got {text}")
        return value
    return parse


def nonempty(wanted: str):
    """An argparse type: text that is not empty (nor only blanks). An empty argument (``--python ""``, an unset
    shell variable) silently meant the option's default; ``wanted`` says what to give instead."""
    def parse(text: str) -> str:
        if not text.strip():
            raise argparse.ArgumentTypeError(f"must not be empty: give {wanted}")
        return text
    return parse


def check_output(ap: argparse.ArgumentParser, flag: str, path: str | None) -> None:
    """Refuse (argparse's usage error, exit 2) an output file that cannot be written, as ``tamp bench`` does."""
    if path is None:
        return
    if not path.strip():  # an empty --json "" silently wrote nothing
        ap.error(f"argument {flag}: must not be empty: give a file name")
    try:
        check_writable_file(path, flag)
    except TampError as e:
        ap.error(f"{e.message} ({e.hint})")
    why = _not_json(Path(path), lines=flag == "--runs")
    if why:  # '--json /etc/passwd' overwrote it (the machine runs as root)
        ap.error(f"{flag} {path}: refusing to overwrite a file that is {why}, not figures these scripts wrote "
                 "(remove it or choose another path)")


def _not_json(path: Path, lines: bool) -> str | None:
    """Why the existing regular file ``path`` is not one these scripts write (JSON, or JSON lines for
    ``--runs``), else None: empty, missing and non-regular files (``/dev/stdout``) are fine to write."""
    try:
        if not path.is_file() or path.stat().st_size == 0:
            return None
        text = path.read_bytes().decode("utf-8")
    except OSError:
        return None  # check_writable_file has opened it: what cannot be read here is no one's text to keep
    except UnicodeDecodeError:
        return "not text"
    try:
        for part in ([ln for ln in text.splitlines() if ln.strip()] if lines else [text]):
            json.loads(part)
    except ValueError:
        return "not JSON lines" if lines else "not JSON"
    return None


def write_json(path: str, data: object) -> None:
    """Write the figures as JSON, whole or not at all; a write that fails after the work (a disk full) is one
    line on stderr and exit 1, not a traceback: the figures are printed above it already."""
    try:
        write_atomic(path, json.dumps(data, indent=1) + "\n")
    except OSError as e:
        print(f"{Path(sys.argv[0]).name}: the figures (printed above) were not written to {path}: "
              f"{e.strerror or e}", file=sys.stderr)
        sys.exit(1)


def run_main(main: Callable[[], int | None], note: str = "") -> NoReturn:
    """Run a script's ``main`` and exit with its status; Ctrl-C is one line on stderr (``NAME: interrupted``
    and ``note``) and exit 130, not a KeyboardInterrupt traceback: a benchmark runs for minutes, and stopping
    one is ordinary use. Children started through ``subprocess.run`` are killed by it as the interrupt passes.
    """
    try:
        code = main()
    except KeyboardInterrupt:
        print(f"{Path(sys.argv[0]).name}: interrupted (Ctrl-C){note}", file=sys.stderr)
        sys.exit(INTERRUPTED)
    sys.exit(code or 0)
