"""The ``tamp`` console script: a Ctrl-C or a kill is tamp's from this module's first statement on.

pip's generated script runs ``from tamp.entry import main``. tamp.cli's own
imports (argparse, logging, dataclasses, ...) take 20-40 ms, and a Ctrl-C
while pip's script imported it was Python's: a traceback. So this module's
first statements install a handler that only records the signal (nothing
half done can be interrupted by it); ``main`` then installs tamp's own
(``tamp.interrupt.TampInterruption``, which raises) and, if a signal came
already, says ``tamp: interrupted`` (130) or ``tamp: terminated (SIGTERM)``
(143) at once. Importing this module installs those handlers: it is the
program, not a library (``python -m tamp.cli`` imports it first too).
What comes before its first statement (Python's start-up, pip's script
importing ``re``, finding this module) is Python's: see docs/recording.md.
"""

import _signal  # built in, and loaded by Python's start-up already: nothing to import before the handlers

_early: list = []  # the signal that came before main switched to tamp's handler
_taken: list = []  # the signals whose handling is tamp's (not SIGINT when the process started with it ignored)


def _record(signum: int, frame: object) -> None:
    """A signal before tamp's handler is in place: kept, for ``guarded`` to act on."""
    if not _early:
        _early.append(signum)


try:
    if _signal.getsignal(_signal.SIGINT) is _signal.default_int_handler:  # not SIG_IGN ('&' in a script, nohup)
        _signal.signal(_signal.SIGINT, _record)
        _taken.append(_signal.SIGINT)
    if _signal.getsignal(_signal.SIGTERM) == _signal.SIG_DFL:
        _signal.signal(_signal.SIGTERM, _record)
        _taken.append(_signal.SIGTERM)
except ValueError:  # imported outside the main thread: signals are not ours to handle
    pass


def main() -> int:
    """The console script: ``tamp.cli.main`` as the process, interruptions included."""
    return guarded(_command)


def _command() -> int:
    from tamp.cli import main as command

    return command()


def guarded(command) -> int:
    """Run ``command`` with tamp's handler, a signal that came before it said as any other.

    Everything from the switch of handlers on is inside the ``try``: a signal
    just before the switch was recorded and is acted on, one just after it
    raises KeyboardInterrupt here. ``command`` (tamp.cli.main) handles the
    signals of the command itself; this catches those before it takes over
    and while tamp.cli is imported.
    """
    import sys

    from tamp.interrupt import TampInterruption as stopped  # signal and sys only; a signal meanwhile is recorded

    try:
        handler = stopped()
        for signum in _taken:
            _signal.signal(signum, handler)
        if sys.unraisablehook is sys.__unraisablehook__:  # a signal lost in a callback is delivered again
            sys.unraisablehook = stopped.unraisable
        if _early:
            stopped.seen, stopped.terminated = True, _early[0] == _signal.SIGTERM
            raise KeyboardInterrupt(stopped.what())
        return command()
    except KeyboardInterrupt:
        return _say(stopped)
    except Exception:
        if stopped.seen:  # a library turned the KeyboardInterrupt into another error (numpy: an ImportError)
            return _say(stopped)
        raise


def _say(stopped) -> int:
    """The one line (and with --json the object), on streams that exist even if closed at start."""
    import sys

    from tamp.interrupt import std_streams

    std_streams()
    return stopped.say("--json" in sys.argv[1:])
