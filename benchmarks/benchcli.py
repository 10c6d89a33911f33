"""What every benchmark script's command line shares: argument types and the output file checked before the work.

A benchmark runs for minutes; a ``--json`` path that cannot be written must be
refused before the first run, not in a traceback after the last one.
Imported as a sibling module (``python benchmarks/NAME.py`` puts this folder
first on ``sys.path``).
"""

from __future__ import annotations

import signal
import sys


from tamp.interrupt import Interruption, flush_std  # noqa: E402 (signal and sys only: before the heavy imports)


class Stop(Interruption):
    """The interruption the script has had, if any, said once: ``NAME: interrupted (Ctrl-C)``, 130, or
    ``NAME: terminated (SIGTERM)``, 143 (a kill takes the Ctrl-C path: the finished runs reported)."""

    @classmethod
    def line(cls, note: str = "") -> str:
        """The one stderr line of a stopped script (``NAME: interrupted (Ctrl-C)`` and ``note``)."""
        return f"{_name()}: {cls.what()}{note}"


def _name() -> str:
    return sys.argv[0].replace("\\", "/").rsplit("/", 1)[-1] if sys.argv and sys.argv[0] else "benchmark"


def _excepthook(kind, value, tb) -> None:
    """An interruption before ``run_main`` (the script's own imports, ~250 ms): the one line and 130 (143),
    not a KeyboardInterrupt traceback, nor an ImportError that a library made of it."""
    if not (issubclass(kind, KeyboardInterrupt) or Stop.seen):
        sys.__excepthook__(kind, value, tb)
        return
    import os

    print(Stop.line(), file=sys.stderr)
    flush_std()
    os._exit(Stop.code())  # not sys.exit: an uncaught KeyboardInterrupt ends the interpreter by the signal


_previous: dict[int, object] = {}  # the handlers found at install(): run_main puts them back


def install() -> None:
    """Take SIGINT (when at Python's default) and SIGTERM (when at SIG_DFL) and the hooks above, before the
    script's heavy imports (numpy, rich, tamp.motion): done on import of this module when a benchmark script
    runs as the program, so each script imports it first. Not when imported by other code (the tests load
    same_results.py in pytest): its signals are not ours to take."""
    try:
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            _previous[signal.SIGINT] = signal.signal(signal.SIGINT, Stop())
        if signal.getsignal(signal.SIGTERM) == signal.SIG_DFL:  # a kill: also when SIGINT came ignored (nohup, &)
            _previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, Stop())
    except ValueError:  # not the main thread
        return
    if sys.excepthook is sys.__excepthook__:
        sys.excepthook = _excepthook
    if sys.unraisablehook is sys.__unraisablehook__:
        sys.unraisablehook = Stop.unraisable


def _is_script() -> bool:
    main = getattr(sys.modules.get("__main__"), "__file__", None)
    if not main:
        return False
    from os.path import abspath, dirname

    return dirname(abspath(main)) == dirname(abspath(__file__))


if _is_script():  # first, before even this module's own imports below
    install()

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Callable, NoReturn  # noqa: E402

from tamp.errors import TampError  # noqa: E402
from tamp.outfiles import check_writable_file, write_atomic  # noqa: E402

__all__ = ["positive", "nonempty", "refuse_twice", "check_output", "write_json", "run_main", "INTERRUPTED", "Stop",
           "install"]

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


def refuse_twice(ap: argparse.ArgumentParser, flag: str, names: list) -> None:
    """Refuse (exit 2) a list option that names something more than once: it ran and printed the row twice,
    as if two, or dropped the second silently; either way not what was asked (``tamp bench`` refuses too)."""
    twice = sorted({str(n) for n in names if names.count(n) > 1})
    if twice:
        ap.error(f"{flag} names {', '.join(twice)} more than once (each name once)")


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
    and ``note``) and exit 130, a kill (SIGTERM) ``NAME: terminated (SIGTERM)`` and 143, not a traceback nor a
    silent death: a benchmark runs for minutes, and stopping one is ordinary use. Both reach ``main`` as a
    KeyboardInterrupt, so a script that reports its finished runs on Ctrl-C does so on a kill too (and says
    the line itself: ``Stop.line``). Children started through ``subprocess.run`` are killed by it as the
    interrupt passes. The handlers found at the start are put back at the end.
    """
    try:
        try:
            code = main()
            Stop.done = True  # first: a signal from here on cannot make a finished script "interrupted"
            if Stop.seen and code != Stop.code():  # one that a library swallowed
                print(Stop.line(note), file=sys.stderr)
                code = Stop.code()
        except KeyboardInterrupt:
            Stop.done = True
            print(Stop.line(note), file=sys.stderr)
            code = Stop.code()
        except Exception:
            Stop.done = True
            if not Stop.seen:  # a bug: its traceback
                raise
            print(Stop.line(note), file=sys.stderr)  # a library made the interruption another error
            code = Stop.code()
    finally:
        for signum, handler in _previous.items():
            signal.signal(signum, handler)
        _previous.clear()
    sys.exit(code or 0)
