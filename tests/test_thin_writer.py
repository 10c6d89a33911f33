"""The thin file writer (rerun's native module, no ``import rerun``) writes the recording rerun's own API writes.

The same operations go through ``FileSink`` (what the recording's child
uses) and through ``DirectSink("save")`` (rerun's Python API); both files
are read back with rerun's reader and compared per store, entity,
component (descriptor and Arrow type), timeline point and value, the
blueprint included (its random view and container ids replaced by their
place in the layout). Only what differs between any two recordings is left
out: ``log_time``, the row ids and the recording's start time. This is the
test that fails when a rerun-sdk upgrade changes an encoding.
"""

from __future__ import annotations

import json
import pickle
import re
import subprocess
import sys
import uuid
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from tamp.cli import main
from tamp.record.archetypes import ARCHETYPES, Unsupported
from tamp.record.calls import R, T
from tamp.record.writer import RecordingWriter
from tamp.record.layout import blueprint_calls
from tamp.record.rerun_sink import DirectSink, FileSink
from tests.conftest import DOMAINS, PROBLEMS, ROOT

RIVER = [str(DOMAINS / "river.yaml"), str(PROBLEMS / "default.yaml")]
VARYING = {"RecordingInfo:start_time"}  # differs between any two recordings, as log_time does
UUID = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}")


def _rows(chunks) -> list[tuple]:
    """(entity, component, archetype, component type, Arrow type, static, timeline points, value) per cell."""
    out = []
    for c in chunks:
        rb = c.to_record_batch()
        meta = [{k.decode(): v.decode() for k, v in (f.metadata or {}).items()} for f in rb.schema]
        index = [i for i, m in enumerate(meta) if m.get("rerun:kind") == "index" and rb.schema[i].name != "log_time"]
        times = [(rb.schema[i].name, rb.column(i).cast("int64").to_pylist()) for i in index]
        for i, m in enumerate(meta):
            if m.get("rerun:kind") != "data" or m.get("rerun:component") in VARYING:
                continue
            for r, value in enumerate(rb.column(i).to_pylist()):
                if value is None:  # this row is another log call's, without the component
                    continue
                out.append((c.entity_path, m["rerun:component"], m.get("rerun:archetype"),
                            m.get("rerun:component_type"), str(rb.schema[i].type), c.is_static,
                            tuple((name, t[r]) for name, t in times), value))
    return out


def _canonical_ids(rows: list[tuple]) -> dict[str, str]:
    """The blueprint's random ids by their place in the layout: "root", "root.0", "root.1.2", ..."""
    contents = {e: v for e, comp, *_, v in rows if comp == "ContainerBlueprint:contents"}
    roots = [v for _, comp, *_, v in rows if comp == "ViewportBlueprint:root_container"]
    assert len(roots) == 1, roots
    names, todo = {}, [(f"container/{uuid.UUID(bytes=bytes(roots[0][0]))}", "root")]
    while todo:
        path, name = todo.pop()
        names[path.split("/", 1)[1]] = name
        todo += [(p, f"{name}.{i}") for i, p in enumerate(contents.get(f"/{path}", []))]
    return names


def content(path: Path) -> dict[str, Counter]:
    """The recording's and the blueprint's cells, comparable between two files."""
    from rerun.chunk import RrdReader

    reader = RrdReader(path)
    (rec,), (bp,) = reader.recordings(), reader.blueprints()
    out = {}
    for kind, store in (("recording", rec), ("blueprint", bp)):
        rows = _rows(reader.stream(store=store))
        ids = _canonical_ids(rows) if kind == "blueprint" else {}
        cells = Counter()
        for *key, value in rows:
            if key[1] == "ViewportBlueprint:root_container":
                value = str(uuid.UUID(bytes=bytes(value[0])))
            text = json.dumps([key, value], default=repr)
            cells[UUID.sub(lambda m: ids.get(m.group(0), "unknown id"), text)] += 1
        out[kind] = cells
    return out


def assert_same(thin: Path, theirs: Path) -> dict[str, Counter]:
    a, b = content(thin), content(theirs)
    for kind in ("recording", "blueprint"):
        only_thin, only_theirs = a[kind] - b[kind], b[kind] - a[kind]
        assert not only_thin and not only_theirs, (
            f"{kind}: {sum(only_thin.values())} cells only in the thin writer's file, {sum(only_theirs.values())} "
            f"only in rerun's, e.g. {list(only_thin)[:2]} vs {list(only_theirs)[:2]}")
    return a


@pytest.fixture
def sent(monkeypatch) -> list[bytes]:
    """Every batch the recorder hands to its child, pickled as it goes down the pipe."""
    batches: list[bytes] = []
    real = RecordingWriter.send

    def send(self, ops):
        batches.append(pickle.dumps(ops))
        return real(self, ops)

    monkeypatch.setattr(RecordingWriter, "send", send)
    return batches


def write_both(ops: list[tuple], timeline: str, tmp_path: Path) -> tuple[Path, Path]:
    """The operations written by the thin writer and by rerun's API."""
    thin, theirs = tmp_path / "thin.rrd", tmp_path / "theirs.rrd"
    for sink in (FileSink(thin, timeline), DirectSink("save", theirs, timeline)):
        for op in ops:
            sink.op(*op)
        assert sink.close() is None
    return thin, theirs


@pytest.mark.parametrize("command", ["run", "replay"])
def test_a_real_run_written_by_the_child_is_what_rerun_writes(command, tmp_path, sent):
    """The river with its motions (and its replay), written by the child (the thin writer), and the same
    batches by rerun's API."""
    solution = tmp_path / "river.json"
    assert main(["run", *RIVER, "--rerun", "off", "--out", str(solution)]) == 0
    thin = tmp_path / "run.rrd"
    args = [*RIVER, str(solution)] if command == "replay" else RIVER
    assert main([command, *args, "--rerun", f"save={thin}"]) == 0
    ops = [op for data in sent for op in pickle.loads(data)]
    assert ops[0][0] == "open" and ops[-1] == ("end",)
    theirs = tmp_path / "theirs.rrd"
    sink = DirectSink("save", theirs, ops[0][2])
    for op in ops[1:-1]:
        sink.op(*op)
    assert sink.close() is None
    cells = assert_same(thin, theirs)
    entities = {json.loads(c)[0][0] for c in cells["recording"]}
    assert {"/task/graph", "/workspace/arm", "/cspace/occupancy", "/cspace/paths", "/task/state", "/log"} <= entities
    assert sum(cells["recording"].values()) > 300 and sum(cells["blueprint"].values()) > 30


def every_call() -> list[tuple]:
    """One batch with every archetype, field and operation kind the thin writer knows (the blueprint's aside)."""
    pts = np.array([[0.5, 1.0], [2.0, -3.25], [4.0, 5.0]])
    strips = np.arange(24, dtype=float).reshape(3, 4, 2) / 7
    fmt = R.components.ImageFormat(width=4, height=2, color_model="L", channel_datatype="U8")
    return [
        ("name", "every call"),
        ("time", "frame", 0), ("time", "step", 3),
        ("log", "/log", (R.TextLog("hello", level="INFO", color=(10, 20, 30)),), False),
        ("log", "/doc", (R.TextDocument("# title", media_type="text/markdown"),), False),
        ("log", "/strips", (R.LineStrips2D(strips, radii=[0.1, 0.2, 0.3], colors=[(1, 2, 3), (4, 5, 6), (7, 8, 9)],
                                           labels=["a", "b", "c"], show_labels=True, draw_order=2.5,
                                           class_ids=[1, 2, 3]),), True),
        ("log", "/strips", (R.LineStrips2D(np.zeros((0, 5, 2))),), False),
        ("log", "/points", (R.Points2D(pts, radii=0.5, colors=(200, 100, 50, 128), labels=["p", "q", "r"],
                                       show_labels=False, draw_order=1.0, class_ids=[4, 5, 6],
                                       keypoint_ids=[0, 1, 2]),), False),
        ("log", "/points", (R.Points2D.from_fields(radii=0.8),), True),
        ("time", "frame", 1),
        ("log", "/image", (R.Image.from_fields(format=fmt, opacity=0.5, draw_order=3.0),), True),
        ("log", "/image", (R.Image.from_fields(buffer=np.arange(8, dtype=np.uint8)),), False),
        ("log", "/graph", (R.GraphNodes(["s0", "s1"], positions=pts[:2], colors=[(1, 1, 1), (2, 2, 2)],
                                        labels=["zero", "one"], show_labels=True, radii=[9.0, 4.0]),
                           R.GraphEdges([("s0", "s1")], graph_type="directed")), False),
        ("log", "/graph", (R.GraphNodes.from_fields(node_ids=["s0", "s1"], colors=[(3, 3, 3), (4, 4, 4)]),), False),
        ("log", "/context", (R.AnnotationContext([(1, "one", (10, 20, 30)), (2, "two", (40, 50, 60))]),), True),
        ("log", "/scalar", (R.Scalars(2.5),), False),
        ("columns", "/columns/strips",
         [R.TimeColumn("frame", sequence=range(2)), R.TimeColumn("step", sequence=[4, 4])],
         R.LineStrips2D.columns(strips=strips, radii=np.array([0.1, 0.2, 0.3]), class_ids=[1, 1, 2],
                                labels=["x", "y", "z"]), np.array([1, 2])),
        ("columns", "/columns/points", [R.TimeColumn("frame", sequence=np.arange(3))],
         R.Points2D.columns(positions=pts, class_ids=np.array([3, 4, 4], dtype=np.uint16)), None),
        ("keep", "images", T.stack([np.zeros(8, dtype=np.uint8), np.full(8, 240, dtype=np.uint8)])),
        ("columns", "/columns/image", [R.TimeColumn("motion", sequence=[1, 2])],
         R.Image.columns(buffer=T.kept("images")), None),
        ("columns", "/columns/text", [R.TimeColumn("step", sequence=[0, 1])],
         R.TextDocument.columns(text=["one", "two"], media_type=["text/markdown"] * 2), None),
        ("columns", "/columns/log", [R.TimeColumn("motion", sequence=(5, 6))],
         R.TextLog.columns(text=["a", "b"], level=["DEBUG", "WARN"]), None),
        ("columns", "/columns/scalars", [R.TimeColumn("motion", sequence=[1, 2, 3])],
         R.Scalars.columns(scalars=np.array([1.0, 2.5, -3.0])), None),
        ("columns", "/columns/held", [R.TimeColumn("frame", sequence=[0, 1])],
         R.LineStrips2D.columns(strips=np.zeros((0, 5, 2))), np.array([0, 0])),
    ]


def test_every_call_kind_is_written_as_rerun_writes_it(tmp_path):
    thin, theirs = write_both(every_call(), "frame", tmp_path)
    cells = assert_same(thin, theirs)
    entities = {json.loads(c)[0][0] for c in cells["recording"]}
    assert {"/log", "/doc", "/strips", "/points", "/image", "/graph", "/context", "/scalar", "/columns/strips",
            "/columns/image", "/columns/scalars"} <= entities


def test_the_hand_made_batch_uses_every_field_the_thin_writer_knows():
    """A field added to the table without a case here (or in the blueprint) is one the equivalence tests never saw."""
    used: set[str] = set()

    def walk(v):
        if hasattr(v, "path") and hasattr(v, "kwargs"):
            name = v.path.split(".")[0]
            if name in ARCHETYPES:
                positional = ARCHETYPES[name][1] or ()
                used.update(f"{name}:{f}" for f in (*v.kwargs, *positional[:len(v.args)]))
            for a in (*v.args, *v.kwargs.values()):
                walk(a)
        elif isinstance(v, (list, tuple)):
            for x in v:
                walk(x)

    walk(every_call())
    walk([call for _, call in blueprint_calls("frame")])  # the blueprint's, compared in the run's test
    known = {f"{name}:{f}" for name, (_, _, table) in ARCHETYPES.items() for f in table}
    assert known - used == set()


@pytest.mark.parametrize("call, message", [
    (R.NoSuchArchetype(1), "rerun.NoSuchArchetype"),
    (R.Points2D.with_something(), "rerun.Points2D.with_something"),
    (R.Points2D(np.zeros((1, 2)), no_such_field=1), "no_such_field"),
    (R.Points2D(np.zeros((1, 2)), colors=(0.5, 0.5, 0.5)), "0-255 integers"),
    (R.LineStrips2D([np.zeros((3, 2)), np.zeros((4, 2))]), "(N, K, 2)"),
    (R.GraphEdges([("a", "b")], graph_type="sideways"), "sideways"),
])
def test_a_call_the_thin_writer_does_not_know_is_an_error_not_dropped(tmp_path, call, message):
    sink = FileSink(tmp_path / "x.rrd", "frame")
    try:
        with pytest.raises(Unsupported, match=re.escape(message)):
            sink.op("log", "/x", (call,), False)
    finally:
        sink.close()


def test_the_recording_child_imports_neither_rerun_nor_the_motion_geometry():
    """rerun's Python package (~0.3 s) and tamp.motion (the C-space grids) are imported only when needed."""
    code = ("import sys, tamp.record.rerun_sink\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'rerun' or m.startswith('tamp.motion')))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]"


def test_the_recording_child_imports_no_process_machinery():
    """The child only reads calls (tamp.record.calls); starting and feeding it (tamp.record.writer: subprocess,
    tempfile) is the parent's, and costs the child ~8 ms of CPU it would spend beside the command."""
    code = ("import sys, tamp.record.rerun_sink\n"
            "print(sorted(m for m in ('subprocess', 'tempfile', 'tamp.record.writer') if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[]"


def test_writing_a_real_run_the_child_never_imports_the_motion_level(tmp_path, sent):
    """The C-space images use the checker's geometry: the arm and the boxes reach the child as plain data,
    since unpickling tamp.motion's ArmSpec or Box would import every planner and python-fcl there."""
    assert main(["run", *RIVER, "--rerun", f"save={tmp_path / 'run.rrd'}"]) == 0
    assert any(b"occupancy" in data for data in sent)
    code = ("import sys, tamp.record.rerun_sink as sink\n"
            "sink.child()\n"
            "print(sorted(m for m in sys.modules if m.startswith('tamp.motion') or m == 'fcl'), file=sys.stderr)")
    batches = [pickle.loads(d) for d in sent]
    assert batches[0][0][0] == "open"
    batches[0][0] = ("open", str(tmp_path / "again.rrd"), batches[0][0][2])  # the same run, written again
    data = b"".join(pickle.dumps(b) for b in batches)
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, input=data, capture_output=True, check=True)
    assert r.stdout.decode().split() == ["ok"]
    assert r.stderr.decode().strip() == "[]"
    assert (tmp_path / "again.rrd").stat().st_size > 10_000


def test_only_rerun_sink_imports_rerun_or_its_native_module():
    """The project's rule: one module makes rerun's calls, so that everything else stays free of its import."""
    pattern = re.compile(r"^\s*(import|from)\s+(rerun|rerun_bindings)\b", re.M)
    offenders = [str(p.relative_to(ROOT)) for p in (ROOT / "tamp").rglob("*.py") if pattern.search(p.read_text())]
    assert offenders == ["tamp/record/rerun_sink.py"]
