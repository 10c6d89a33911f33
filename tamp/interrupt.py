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

__all__ = ["Interruption", "TampInterruption", "flush_std", "std_streams"]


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


class TampInterruption(Interruption):
    """The ``tamp`` command's interruption: ``tamp: interrupted`` (130) or ``tamp: terminated (SIGTERM)`` (143),
    said once. Here, not in tamp.cli, so that the console script (tamp.entry) installs it before tamp.cli's
    imports. A library may turn the KeyboardInterrupt into another error, and that is still an interruption."""

    @classmethod
    def line(cls) -> str:
        return "tamp: terminated (SIGTERM)" if cls.terminated else "tamp: interrupted"

    @classmethod
    def say(cls, json_too: bool) -> int:
        """Say so (with ``json_too``, also ``{"status": "interrupted", ...}`` on stdout, for a script that asked
        for JSON) and give the exit status. A reader gone or a stream closed loses the words, not the status."""
        if json_too:
            text = '{\n "status": "interrupted",\n "reason": "%s"\n}\n' % cls.what()  # json.dumps(..., indent=1)
            _write(sys.stdout, text)
        _write(sys.stderr, cls.line() + "\n")
        return cls.code()


def _write(stream, text: str) -> None:
    if stream is None:
        return
    try:
        stream.write(text)
        stream.flush()
    except (OSError, ValueError):  # a stream that cannot take the line (full, closed): the exit status still says it
        pass


def flush_std() -> None:
    """Flush stdout and stderr before ``os._exit``; a reader gone (piped into head) or a stream closed has
    nothing left to keep."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError, AttributeError):  # AttributeError: None, a stream closed at start
            pass


def std_streams() -> None:
    """A standard stream closed when the process started (``>&-``, ``2>&-``, ``<&-``) becomes /dev/null.

    Python sets ``sys.stdout`` (or ``sys.stderr``) to None then: ``print`` to a None stderr writes on
    stdout, ``.write`` and ``.flush`` raise. And the first file tamp opens would take the free descriptor,
    so that a child process (the recording's writer) or a C library writing to 1 or 2 would write into
    it. So each closed descriptor 0-2 is opened on /dev/null, in order (the lowest free one is the one
    wanted), and a None stdout or stderr writes to /dev/null: output nobody can read is dropped, the exit
    status stays the command's. A None ``sys.stdin`` stays None, so that reading '-' can say standard input is closed.
    """
    import os

    for fd, mode in ((0, os.O_RDONLY), (1, os.O_WRONLY), (2, os.O_WRONLY)):
        try:
            os.fstat(fd)
        except OSError:
            try:
                opened = os.open(os.devnull, mode)
            except OSError:
                continue
            if opened != fd:  # another descriptor below was free after all: not ours to move
                os.close(opened)
    for name in ("stdout", "stderr"):
        if getattr(sys, name) is None:  # a /dev/null of its own: descriptor 1 or 2 may not be the one above
            try:
                setattr(sys, name, open(os.devnull, "w", encoding="utf-8"))
            except OSError:  # no /dev/null to be had: the stream stays None, as Python left it
                pass
