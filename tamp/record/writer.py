"""The process side of a recording file: the child that writes it, and the sink that feeds it.

``RecordingWriter`` starts ``python -m tamp.record.rerun_sink`` and pickles
batches of operations (``tamp.record.calls``) down its stdin; its imports
(~0.1 s) and the encoding then run on the other core while this one plans,
and a crash or Ctrl-C here leaves the child to finish the file from what it
was sent. Kept apart from ``tamp.record.calls`` so that the child, which
imports that module, does not import subprocess and tempfile for nothing.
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
from pathlib import Path
from typing import Any

from tamp.words import plural

log = logging.getLogger(__name__)

__all__ = ["ChildSink", "RecordingWriter"]

CHILD_TIMEOUT = 60.0  # seconds to wait for the child to finish the file once everything is sent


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
            except OSError:  # the pipe is broken already: self.failed says why
                pass

    def finished(self) -> str | None:
        """Wait for the child to finish the file of the last ``end``: None, or why it could not."""
        if self.failed:  # the pipe broke: the child's own words say why, when it left any
            try:
                self._proc.wait(timeout=5.0)
            except subprocess.TimeoutExpired:  # a child that does not end: its words so far are read below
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
