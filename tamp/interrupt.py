"""Ctrl-C and kill as one interruption, said once: shared by the ``tamp`` command and the benchmark scripts.

A handler that records the signal before raising ``KeyboardInterrupt`` lets a
caller tell an interruption from a bug when a library turns the
KeyboardInterrupt into another error (numpy's import makes it an ImportError)
or swallows it (importlib's module-lock callback). Imported first, before any
heavy module: it needs only ``signal`` and ``sys``.
"""

from __future__ import annotations

import signal
import sys

__all__ = ["Interruption", "flush_std"]


class Interruption:
    """The signal handler (an instance) and what it has seen (on the class: each user subclasses it).

    Only the first signal interrupts: a second, while the first is handled (the recording finished, the
    finished runs reported), is ignored, so that the line is said once and the exit status stays the
    program's (130, 143), not a death by the signal.
    """

    seen = False
    done = False  # the work and its output are complete: a signal from now on is a late one, ignored
    terminated = False  # the signal was a SIGTERM (kill): said so, exit 143, partial results kept the same

    def __call__(self, signum, frame) -> None:
        cls = type(self)
        if cls.seen or cls.done:
            return
        cls.seen = True
        cls.terminated = signum == signal.SIGTERM
        raise KeyboardInterrupt(cls.what())

    @classmethod
    def what(cls) -> str:
        """How the program was stopped, as its messages say it."""
        return "terminated (SIGTERM)" if cls.terminated else "interrupted (Ctrl-C)"

    @classmethod
    def code(cls) -> int:
        """The exit status of a stopped program: the shell's for a process that signal ended."""
        return 143 if cls.terminated else 130

    @classmethod
    def unraisable(cls, info) -> None:
        """``sys.unraisablehook``: a signal that lands in a callback Python cannot raise from (importlib's
        module-lock weakref callback, a __del__) is printed as 'Exception ignored ... Traceback' and lost, the
        program running on. Say nothing and deliver it again, from a timer a few ms on: raised inside this
        hook, it would be handled before the hook returns and lost the same way. Anything else goes to
        Python's hook."""
        if not (isinstance(info.exc_value, KeyboardInterrupt) or info.exc_type is KeyboardInterrupt):
            sys.__unraisablehook__(info)
            return
        import threading

        again = signal.SIGTERM if cls.terminated else signal.SIGINT
        cls.seen = False  # not delivered yet: the handler raises it this time
        timer = threading.Timer(0.005, signal.raise_signal, (again,))
        timer.daemon = True
        timer.start()


def flush_std() -> None:
    """Flush stdout and stderr before ``os._exit``; a reader gone (piped into head) or a stream closed has
    nothing left to keep."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
