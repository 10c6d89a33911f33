"""The one module of tamp that imports rerun: it makes the recorder's calls (``tamp.record.calls``).

In the ``tamp`` process for a viewer (``--rerun spawn`` / ``connect``), as
``python -m tamp.record.rerun_sink`` for files: the child reads pickled
batches of operations on stdin until the pipe ends (or breaks) and always
finishes an open file, so a run that fails, crashes or is interrupted still
leaves a complete recording of what it sent.
"""

from __future__ import annotations

import os
import signal
import sys

if __name__ == "__main__":  # before the slow imports: Ctrl-C is the parent's to handle
    signal.signal(signal.SIGINT, signal.SIG_IGN)

import pickle  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
import rerun as rr  # noqa: E402
import rerun.blueprint as rrb  # noqa: E402

from tamp.errors import TampError  # noqa: E402
from tamp.record.calls import Call  # noqa: E402

from tamp.record import DEFAULT_ADDR  # noqa: E402


def blueprint(timeline: str) -> rrb.Blueprint:
    """The graph, the workspace and the C-space side by side; events, states and statistics below them."""
    return rrb.Blueprint(
        rrb.Vertical(
            rrb.Horizontal(
                rrb.GraphView(origin="/task/graph", name="State graph (task level)"),
                rrb.Spatial2DView(origin="/workspace", name="Workspace"),
                rrb.Spatial2DView(origin="/cspace", name="C-space of the motion"),
            ),
            rrb.Horizontal(
                rrb.TextLogView(origin="/log", name="Events"),
                rrb.Tabs(rrb.TextDocumentView(origin="/task/state", name="Symbolic state"),
                         rrb.TextDocumentView(origin="/task/plan", name="Task plan tried")),
                rrb.TimeSeriesView(origin="/stats", name="Planner statistics per motion"),
                column_shares=[2, 1, 1],
            ),
            row_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=timeline),
        collapse_panels=False,
    )


class Resolver:
    """Makes ``Call`` values: rerun's own, and tamp's (``T.occupancy``, ``T.stack``), with the C-space grids kept."""

    def __init__(self) -> None:
        self._grids: dict = {}

    def __call__(self, value: Any) -> Any:
        """A ``Call`` made (its arguments first); a list or tuple of them, each; anything else as it is."""
        if isinstance(value, Call):
            args = [self(a) for a in value.args]
            kwargs = {k: self(v) for k, v in value.kwargs.items()}
            head, _, rest = value.path.partition(".")
            if head == "tamp":
                return getattr(self, f"_{rest}")(*args, **kwargs)
            fn: Any = rr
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


class DirectSink:
    """The recorder's operations made at once, on a recording stream of this process."""

    def __init__(self, kind: str, target, timeline: str) -> None:
        self.rec = rr.RecordingStream("tamp")
        self.resolve = Resolver()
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
        elif kind == "log":
            entity, calls, static = a
            self.rec.log(entity, *[self.resolve(c) for c in calls], static=static)
        elif kind == "columns":
            entity, indexes, columns, lengths = a
            cols = self.resolve(columns)
            if lengths is not None:
                cols = cols.partition(np.asarray(lengths, dtype=int))
            rr.send_columns(entity, indexes=self.resolve(list(indexes)), columns=cols,
                            recording=self.rec)
        elif kind == "name":
            self.rec.send_recording_name(a[0])
        else:
            raise ValueError(f"unknown recording operation {kind!r}")

    def commit(self) -> None:
        """Made already."""

    def close(self) -> str | None:
        """Flush; the reason if the recording could not be sent (a viewer that was never there, or went away)."""
        try:
            self.rec.flush(timeout_sec=10.0)
        except RuntimeError as e:
            return " ".join(str(e).split())[:200]
        finally:
            self.rec.disconnect()
        return None


def child() -> int:
    """Write the files the batches on stdin open and end; whatever ends the pipe, an open file is finished.

    After each ``end``, one line on stdout: ``ok``, or why the file could not be written.
    """
    stdin, stdout = sys.stdin.buffer, sys.stdout
    sink, code = None, 0
    try:
        while True:
            try:
                batch = pickle.load(stdin)
            except EOFError:
                break
            for op in batch:
                if op[0] == "open":
                    try:
                        sink = DirectSink("save", op[1], op[2])
                    except TampError as e:
                        print(f"tamp recording: {e.message}", file=sys.stderr)
                        return 1
                elif op[0] == "end":
                    why, sink = sink.close(), None
                    stdout.write(f"{why or 'ok'}\n")
                    stdout.flush()
                else:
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
    status = child()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)  # every file is closed: skip the interpreter's teardown (~0.1 s with rerun loaded)
