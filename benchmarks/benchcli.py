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
import os
import sys
from pathlib import Path

__all__ = ["positive", "check_output", "write_json"]


def positive(kind: type):
    """An argparse type: a number of ``kind`` above zero (and finite, for floats)."""
    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'an integer' if kind is int else 'a number'}") from None
        if not value > 0 or (kind is float and not math.isfinite(value)):
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        return value
    return parse


def check_output(ap: argparse.ArgumentParser, flag: str, path: str | None) -> None:
    """Refuse (argparse's usage error, exit 2) an output file that cannot be written, leaving no file behind."""
    if path is None:
        return
    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        ap.error(f"{flag} {path}: is a directory (give a file name)")
    if not parent.is_dir():
        ap.error(f"{flag} {path}: no such directory {str(parent)!r} (create it or choose another path)")
    existed = p.exists()
    try:
        with p.open("a", encoding="utf-8"):
            pass  # opening for appending is the test (permissions, read-only mounts); nothing is written
    except OSError as e:
        ap.error(f"{flag} {path}: cannot write here ({e.strerror or e})")
    if not existed:
        os.unlink(p)


def write_json(path: str, data: object) -> None:
    """Write the figures as JSON; a write that fails after the work (a disk full) is one line on stderr and
    exit 1, not a traceback: the figures are printed above it already."""
    text = json.dumps(data, indent=1) + "\n"  # serialised first: an error here leaves the file as it was
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as e:
        print(f"{Path(sys.argv[0]).name}: the figures (printed above) were not written to {path}: "
              f"{e.strerror or e}", file=sys.stderr)
        sys.exit(1)
