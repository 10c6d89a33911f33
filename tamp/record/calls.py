"""rerun calls as data: what the recorder asks of rerun, without importing it.

The recorder builds ``Call`` values (``R.TextLog("x", level="INFO")`` is
``Call("TextLog", ("x",), {"level": "INFO"})``) and hands them to a sink as
operations. The sink either makes the calls at once in this process
(``tamp.record.rerun_sink``, for a viewer: errors are seen at once) or
pickles them down a pipe to a child process that writes the file with
rerun's native module (``ChildSink``, for ``--rerun save``; see
``tamp.record.rerun_sink.FileSink``): its imports (~0.1 s) and the encoding
then run on the other core while this one plans, and a crash or Ctrl-C here
leaves the child to finish the file from what it was sent.
"""

from __future__ import annotations

import logging
import pickle
import select
import queue
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tamp.words import plural

log = logging.getLogger(__name__)

__all__ = ["Call", "R", "T", "ChildSink", "RecordingWriter"]

CHILD_TIMEOUT = 60.0  # seconds to wait for the child to finish the file once everything is sent


@dataclass(frozen=True)
class Call:
    """``rerun.<path>(*args, **kwargs)``: made by rerun's API (a viewer) or converted to Arrow (a file)."""

    path: str
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)


class _Name:
    """``R.LineStrips2D.columns`` -> a name that, called, gives a ``Call``."""

    def __init__(self, path: str) -> None:
        self._path = path

    def __getattr__(self, name: str) -> "_Name":
        if name.startswith("__"):
            raise AttributeError(name)
        return _Name(f"{self._path}.{name}" if self._path else name)

    def __call__(self, *args: Any, **kwargs: Any) -> Call:
        return Call(self._path, args, kwargs)


R = _Name("")
T = _Name("tamp")  # tamp's own computations, made where the calls are made (rerun_sink: the C-space images)


class RecordingWriter:
    """A child process, ``python -m tamp.record.rerun_sink``, that writes recordings from pickled operations.

    Started before it is needed (the CLI starts it before loading the
    files), so that its imports overlap with the work here; one writer
    can write several files in turn (the benchmark's runs). Batches go
    through a writer thread, so that planning never waits for the pipe.
    """

    def __init__(self) -> None:
        self._errors = tempfile.TemporaryFile()
        # in a process group of its own, ignoring SIGINT: the child finishes the file from what it was
        # sent, whatever happens here (a Ctrl-C, a crash)
        self._proc = subprocess.Popen([sys.executable, "-m", "tamp.record.rerun_sink"],
                                      stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._errors,
                                      process_group=0)
        self._queue: queue.SimpleQueue = queue.SimpleQueue()
        self.failed: str | None = None
        self._used = False  # nothing sent yet: closing may stop the child at once
        self._thread = threading.Thread(target=self._write, name="tamp-recording", daemon=True)
        self._thread.start()

    @property
    def pid(self) -> int:
        return self._proc.pid

    @property
    def used(self) -> bool:
        """Whether anything was sent: from then on the child writes the file, whatever happens here."""
        return self._used

    def send(self, ops: list[tuple]) -> int:
        """Queue a batch for the child; its size in bytes."""
        self._used = True
        data = pickle.dumps(ops, protocol=pickle.HIGHEST_PROTOCOL)
        self._queue.put(data)
        return len(data)

    def _write(self) -> None:
        pipe = self._proc.stdin
        try:
            while (data := self._queue.get()) is not None:
                if self.failed is None:
                    pipe.write(data)
                    pipe.flush()
        except OSError as e:  # the child has gone: said at the end; planning goes on
            self.failed = f"the recording's writer stopped: {e.strerror or e}"
        finally:
            try:
                pipe.close()
            except OSError:
                pass

    def finished(self) -> str | None:
        """Wait for the child to finish the file of the last ``end``: None, or why it could not."""
        if self.failed:  # the pipe broke: the child's own words say why, when it left any
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                pass
            self._errors.seek(0)
            said = [ln.removeprefix("tamp recording: ") for ln in
                    self._errors.read().decode("utf-8", "replace").splitlines() if ln.startswith("tamp recording: ")]
            return said[-1] if said else self.failed
        out = self._proc.stdout
        ready, _, _ = select.select([out], [], [], CHILD_TIMEOUT)
        line = out.readline().decode("utf-8", "replace").strip() if ready else ""
        if line == "ok":
            return None
        return line or self._why("no answer" if ready else f"no answer in {CHILD_TIMEOUT:g} s")

    def _why(self, what: str) -> str:
        code = self._proc.poll()
        self._errors.seek(0)
        err = " ".join(self._errors.read().decode("utf-8", "replace").split())
        return f"the recording's writer failed ({what}, exit {code}): {err[-300:] or 'no message'}"

    def close(self) -> None:
        """End the pipe and wait for the child (it finishes a file still open first)."""
        if not self._used:  # started early for a command that then wrote nothing (bad input, --help)
            self._proc.kill()
        self._queue.put(None)
        self._thread.join()
        try:
            self._proc.wait(timeout=CHILD_TIMEOUT)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        self._proc.stdout.close()
        self._errors.close()

    def __enter__(self) -> "RecordingWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class ChildSink:
    """One recording file written by a ``RecordingWriter`` (its own, unless one is given).

    ``op`` only appends; ``commit`` (after each call of the stages) sends the
    batch; ``close`` ends the file and waits until it is complete.
    """

    def __init__(self, path: Path, timeline: str, writer: RecordingWriter | None = None) -> None:
        self.path = path
        self._own = writer is None
        self.writer = writer or RecordingWriter()
        self._batch: list[tuple] = [("open", str(path), timeline)]
        self.sent = [0, 0, 0]  # operations, batches, bytes: for the -vv log
        log.debug("recording %s: written by a child process (pid %d)%s", path, self.writer.pid,
                  " started for this file" if self._own else "")

    def op(self, *op: Any) -> None:
        self._batch.append(op)

    def commit(self) -> None:
        if self._batch:
            size = self.writer.send(self._batch)
            self.sent = [self.sent[0] + len(self._batch), self.sent[1] + 1, self.sent[2] + size]
            self._batch = []

    def close(self) -> str | None:
        """The file finished; None, or the reason it could not be written."""
        self._batch.append(("end",))
        self.commit()
        t = time.perf_counter()
        try:
            why = self.writer.finished()
            log.debug("recording %s: %s in %s (%s KiB) sent; the writer finished %.0f ms after the last", self.path,
                      plural(self.sent[0], "operation"), plural(self.sent[1], "batch", "batches"),
                      f"{self.sent[2] / 1024:,.0f}", (time.perf_counter() - t) * 1e3)
            return why
        finally:
            if self._own:
                self.writer.close()
