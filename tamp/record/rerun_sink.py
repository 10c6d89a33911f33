"""The one module of tamp that imports rerun: it makes the recorder's calls (``tamp.record.calls``).

A file is written by ``FileSink`` through rerun's native module
(``rerun_bindings``, with the Arrow arrays of ``tamp.record.archetypes``):
the Python package ``rerun`` costs ~0.3 s to import, three times the native
module and pyarrow, and the recording's child process is the critical path
of a short ``tamp run``. A viewer (``--rerun spawn`` / ``connect``) is fed
by ``DirectSink``, rerun's own API, imported only then. As
``python -m tamp.record.rerun_sink`` for files: the child reads pickled
batches of operations on stdin until the pipe ends (or breaks) and always
finishes an open file, so a run that fails, crashes or is interrupted still
leaves a complete recording of what it sent.
"""

from __future__ import annotations

import gc
import os
import signal
import sys

if __name__ == "__main__":  # before the slow imports: Ctrl-C is the parent's to handle
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    gc.disable()  # nothing the imports make is garbage: collecting while they run costs ~15 ms (see the end)

os.environ.setdefault("RUST_LOG", "off")  # before rerun_bindings: rerun's own log lines (colours and all) stay off
# tamp's stderr; what goes wrong reaches tamp as errors, said in one tamp line

import pickle  # noqa: E402
import uuid  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
import rerun_bindings as bindings  # noqa: E402

from tamp.errors import TampError  # noqa: E402
from tamp.record.archetypes import Batches, archetype_batches, archetype_columns, time_column  # noqa: E402
from tamp.record.calls import Call  # noqa: E402
from tamp.record.layout import LAYOUT, Container, blueprint_calls  # noqa: E402

from tamp.record import DEFAULT_ADDR  # noqa: E402

APPLICATION_ID = "tamp"
VIEW_CLASSES = {"Graph": "GraphView", "2D": "Spatial2DView", "TextLog": "TextLogView",
                "TextDocument": "TextDocumentView", "TimeSeries": "TimeSeriesView"}  # rerun.blueprint's names


def blueprint(timeline: str):
    """``tamp.record.layout.LAYOUT`` as rerun's ``rrb.Blueprint``, with the time panel on ``timeline``."""
    import rerun.blueprint as rrb

    def part(p):
        if isinstance(p, Container):
            kind = {"horizontal": rrb.Horizontal, "vertical": rrb.Vertical, "tabs": rrb.Tabs}[p.kind]
            shares = {k: list(v) for k, v in (("column_shares", p.column_shares), ("row_shares", p.row_shares))
                      if v is not None}
            return kind(*[part(q) for q in p.parts], **shares)
        return getattr(rrb, VIEW_CLASSES[p.cls])(origin=p.origin, name=p.name)

    return rrb.Blueprint(part(LAYOUT), rrb.TimePanel(timeline=timeline), collapse_panels=False)


class Resolver:
    """Makes ``Call`` values: tamp's (``T.occupancy``, ``T.stack``), with the C-space grids kept, and rerun's.

    With ``rr`` (the rerun package) rerun's calls are made; without, they stay
    calls (their arguments made), for ``tamp.record.archetypes`` to convert.
    """

    def __init__(self, rr: Any = None) -> None:
        self._grids: dict = {}
        self._rr = rr
        self._values: dict = {}  # the recorder's ``keep`` operations: made early, used by ``T.kept(key)``

    def keep(self, key: Any, value: Any) -> None:
        self._values[key] = self(value)

    def _kept(self, key: Any) -> Any:
        return self._values[key]

    def __call__(self, value: Any) -> Any:
        """A ``Call`` made (its arguments first); a list or tuple of them, each; anything else as it is."""
        if isinstance(value, Call):
            args = [self(a) for a in value.args]
            kwargs = {k: self(v) for k, v in value.kwargs.items()}
            head, _, rest = value.path.partition(".")
            if head == "tamp":
                return getattr(self, f"_{rest}")(*args, **kwargs)
            if self._rr is None:
                return Call(value.path, tuple(args), kwargs)
            fn: Any = self._rr
            for part in value.path.split("."):
                fn = getattr(fn, part)
            return fn(*args, **kwargs)
        if isinstance(value, (list, tuple)) and value and isinstance(value[0], Call):
            return [self(v) for v in value]
        return value

    def _occupancy(self, arm, size: int, q_start, fixed, held, allowed, self_collision) -> np.ndarray:
        """The C-space image as rerun's L8 buffer: dark where the configuration collides."""
        grid = self._grids.get((arm, size))
        if grid is None:
            from tamp.record.cspace import CSpaceGrid  # the geometry: only once there is a motion to draw

            grid = self._grids[(arm, size)] = CSpaceGrid(arm, size)
        occ = grid.occupancy(q_start, fixed, held, allowed, self_collision)
        return np.where(occ, 70, 240).astype(np.uint8).ravel()

    @staticmethod
    def _stack(images: list) -> np.ndarray:
        return np.stack(images)


def _described(batches: Batches) -> dict:
    """rerun's ``ComponentDescriptor`` for each array; a component given twice is an error (rerun warns)."""
    out: dict = {}
    for comp, array in batches:
        d = bindings.ComponentDescriptor(comp.component, archetype=comp.archetype, component_type=comp.component_type)
        if d in out:
            raise ValueError(f"component {comp.component} given twice in one log call")
        out[d] = array
    return out


def _close(rec) -> str | None:
    """Flush and close a stream's sinks; the reason if the data could not be written or sent."""
    try:
        bindings.flush(timeout_sec=10.0, recording=rec)
    except RuntimeError as e:
        return os_reason(str(e))
    finally:
        bindings.disconnect(recording=rec)
    return None


def os_reason(text: str) -> str:
    """rerun's error text in a person's words: ``... (os error 28)`` becomes "no space left on the device"."""
    import re

    m = re.search(r"\(os error (\d+)\)", text)
    if m:
        errno = int(m.group(1))
        return {28: NO_SPACE}.get(errno, os.strerror(errno).lower())
    return " ".join(text.split())[:200]


NO_SPACE = "no space left on the device"


def disk_full_reason(path: Path) -> str | None:
    """``NO_SPACE`` if the file system holding ``path`` (before its partial file is removed) has no room
    left, blocks or inodes; None if it has room or cannot be asked."""
    try:
        st = os.statvfs(Path(path).parent)
    except OSError:
        return None
    if st.f_bavail * st.f_frsize < 64 * 1024 or (st.f_files and st.f_favail == 0):
        return NO_SPACE
    return None


def staging(path: Path) -> Path | None:
    """Where ``path`` is written until complete, beside it (then renamed into place, atomically: two runs
    saving to the same file never mix, the last one to finish wins); None to write ``path`` itself (a
    device or a pipe, which cannot be renamed over)."""
    real = Path(path).resolve()
    if real.exists() and not real.is_file():
        return None
    return real.with_name(f".{real.name}.{uuid.uuid4().hex[:12]}.part")


class FileSink:
    """The recorder's operations written to an .rrd file with rerun's native module: what rerun's API writes,
    without importing it (see the module's docstring; ``tests/test_thin_writer.py`` compares the two)."""

    def __init__(self, path: Path, timeline: str) -> None:
        self.resolve = Resolver()
        self.path, self.part = Path(path).resolve(), staging(path)
        self.rec = bindings.new_recording(application_id=APPLICATION_ID, recording_id=uuid.uuid4().hex,
                                          make_default=False, make_thread_default=False, default_enabled=True,
                                          send_properties=True, batcher_config=None)
        try:
            bindings.save(path=str(self.part or self.path), default_blueprint=self._blueprint(timeline),
                          recording=self.rec, write_footer=True)
        except Exception as e:  # rerun's own errors (an unwritable file, a full disk)
            self._discard()
            raise TampError(f"cannot write {path}: {os_reason(str(e))}",
                            "free some space or choose another --rerun save=FILE.rrd, or --rerun off") from None

    @staticmethod
    def _blueprint(timeline: str):
        """The default blueprint as rerun stores it: a blueprint stream of its own, in memory, at blueprint 0."""
        bp = bindings.new_blueprint(application_id=APPLICATION_ID, make_default=False, make_thread_default=False,
                                    default_enabled=True)
        bindings.set_time_sequence("blueprint", 0, recording=bp)
        for entity, call in blueprint_calls(timeline):
            bindings.log_arrow_msg(entity, components=_described(archetype_batches(call)), static_=False,
                                   recording=bp)
        return bindings.memory_recording(bp)

    def op(self, kind: str, *a: Any) -> None:
        if kind == "time":
            bindings.set_time_sequence(a[0], int(a[1]), recording=self.rec)
        elif kind == "keep":
            self.resolve.keep(*a)
        elif kind == "log":
            entity, calls, static = a
            batches = [b for c in calls for b in archetype_batches(self.resolve(c))]
            bindings.log_arrow_msg(entity, components=_described(batches), static_=static, recording=self.rec)
        elif kind == "columns":
            entity, indexes, columns, lengths = a
            timelines = dict(time_column(self.resolve(i)) for i in indexes)
            cols = archetype_columns(self.resolve(columns), lengths)
            rows = {len(v) for v in timelines.values()} | {len(v) for _, v in cols}
            if len(rows) > 1:
                raise ValueError(f"send_columns {entity}: columns of different lengths {sorted(rows)}")
            bindings.send_arrow_chunk(entity, timelines=timelines, components=_described(cols), recording=self.rec)
        elif kind == "name":
            bindings.send_recording_name(a[0], recording=self.rec)
        else:
            raise ValueError(f"unknown recording operation {kind!r}")

    def commit(self) -> None:
        """Made already."""

    def close(self) -> str | None:
        """Flush and finish the file, and rename it into place; the reason if it could not be written."""
        why = _close(self.rec)
        if why is not None and why != NO_SPACE:  # rerun's words may hide the errno ("thread shut down")
            why = disk_full_reason(self.part or self.path) or why
        if self.part is None:
            return why
        if why is None:
            try:
                os.replace(self.part, self.path)
            except OSError as e:
                why = f"cannot rename the finished file into place: {e.strerror or e}"
        self._discard()
        return why

    def _discard(self) -> None:
        """Remove the staging file (left after a failure, or by a failed rename)."""
        if self.part is not None:
            try:
                self.part.unlink(missing_ok=True)
            except OSError:  # best effort: the partial file is not the recording, and the failure is said elsewhere
                pass


class DirectSink:
    """The recorder's operations made at once with rerun's own API (imported here): for a viewer, and the
    reference ``FileSink`` is tested against (``save``)."""

    def __init__(self, kind: str, target, timeline: str) -> None:
        import rerun as rr

        self.rr = rr
        self.rec = rr.RecordingStream(APPLICATION_ID)
        self.resolve = Resolver(rr)
        bp = blueprint(timeline)
        try:
            if kind == "save":
                self.rec.save(Path(target), default_blueprint=bp)
            elif kind == "spawn":
                self.rec.spawn(default_blueprint=bp)
            else:
                addr = target or DEFAULT_ADDR
                url = addr if "://" in addr else f"rerun+http://{addr}/proxy"
                self.rec.connect_grpc(url, default_blueprint=bp)
        except Exception as e:  # rerun's own errors (no viewer binary, a bad address)
            raise TampError(f"cannot open the rerun {kind} sink: {e}", "use --rerun save=FILE.rrd or --rerun off")

    def op(self, kind: str, *a: Any) -> None:
        if kind == "time":
            self.rec.set_time(a[0], sequence=a[1])
        elif kind == "keep":
            self.resolve.keep(*a)
        elif kind == "log":
            entity, calls, static = a
            self.rec.log(entity, *[self.resolve(c) for c in calls], static=static)
        elif kind == "columns":
            entity, indexes, columns, lengths = a
            cols = self.resolve(columns)
            if lengths is not None:
                cols = cols.partition(np.asarray(lengths, dtype=int))
            self.rr.send_columns(entity, indexes=self.resolve(list(indexes)), columns=cols, recording=self.rec)
        elif kind == "name":
            self.rec.send_recording_name(a[0])
        else:
            raise ValueError(f"unknown recording operation {kind!r}")

    def commit(self) -> None:
        """Made already."""

    def close(self) -> str | None:
        """Flush; the reason if the recording could not be sent (a viewer that was never there, or went away)."""
        return _close(self.rec.to_native())


def child() -> int:
    """Write the files the batches on stdin open and end; whatever ends the pipe, an open file is finished.

    After each ``end``, one line on stdout: ``ok``, or why the file could not be written.
    """
    stdin, stdout = sys.stdin.buffer, sys.stdout
    sink, code = None, 0
    refused: str | None = None  # why the file being sent could not be opened: its operations are skipped
    try:
        while True:
            try:
                batch = pickle.load(stdin)
            except EOFError:
                break
            for op in batch:
                if op[0] == "open":
                    try:
                        sink, refused = FileSink(op[1], op[2]), None
                    except TampError as e:  # answered at its "end", so that the parent reports the real reason
                        print(f"tamp recording: {e.message}", file=sys.stderr)
                        sink, refused, code = None, e.message, 1
                elif op[0] == "end":
                    why = refused if sink is None else sink.close()
                    sink, refused = None, None
                    stdout.write(f"{why or 'ok'}\n")
                    stdout.flush()
                elif sink is not None:
                    sink.op(*op)
    except Exception as e:  # a batch cut short (the parent died mid-write) or a bad call: keep what came
        print(f"tamp recording: {type(e).__name__}: {e}", file=sys.stderr)
        code = 1
    finally:
        if sink is not None:
            why = sink.close()
            if why:
                print(f"tamp recording: {why}", file=sys.stderr)
                code = 1
    return code


if __name__ == "__main__":
    gc.freeze()  # the imported modules, alive till exit, out of every later collection
    gc.enable()  # one writer can write many files (the benchmarks'): their cycles are collected
    status = child()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)  # every file is closed: skip the interpreter's teardown
