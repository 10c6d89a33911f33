"""rerun's archetypes as Arrow arrays, for exactly the calls the recorder makes: no rerun import.

``import rerun`` costs about 0.3 s (hundreds of modules, attrs classes),
which the recording's child paid before it could write a file; its native
module and pyarrow cost a third of that. So the child builds the Arrow
arrays itself, from this table of the archetypes, fields and input forms
the recorder uses, and hands them to the native module
(``tamp.record.rerun_sink.FileSink``). What is not in the table is an
error (``Unsupported``), never dropped: a new recorder call must be added
here, and ``tests/test_thin_writer.py`` checks that the result is the same
recording that rerun's own API writes (it fails when rerun-sdk changes an
encoding).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
import pyarrow as pa

from tamp.record.calls import Call

__all__ = ["Component", "Unsupported", "archetype_batches", "archetype_columns", "time_column", "Batches"]


class Unsupported(ValueError):
    """A call, field or input form the thin writer does not know: add it to the table (and the test)."""


class Component(NamedTuple):
    """What rerun's ``ComponentDescriptor`` holds: ``Points2D:radii``, its archetype and component type."""

    component: str
    archetype: str
    component_type: str


Batches = list[tuple[Component, pa.Array]]

# --- datatypes: input forms -> Arrow arrays, as rerun converts them ----------------------------------------------

_VEC2 = pa.list_(pa.field("item", pa.float32(), nullable=False), 2)
_STRIP2 = pa.list_(pa.field("item", _VEC2, nullable=False))
_BLOB = pa.list_(pa.field("item", pa.uint8(), nullable=False))
_EDGE = pa.struct([pa.field("first", pa.utf8(), nullable=False), pa.field("second", pa.utf8(), nullable=False)])
_INFO = pa.struct([pa.field("id", pa.uint16(), nullable=False), pa.field("label", pa.utf8()),
                   pa.field("color", pa.uint32())])
_KEYPAIR = pa.struct([pa.field("keypoint0", pa.uint16(), nullable=False),
                      pa.field("keypoint1", pa.uint16(), nullable=False)])
_CLASS = pa.struct([
    pa.field("class_id", pa.uint16(), nullable=False),
    pa.field("class_description", pa.struct([
        pa.field("info", _INFO, nullable=False),
        pa.field("keypoint_annotations", pa.list_(pa.field("item", _INFO, nullable=False)), nullable=False),
        pa.field("keypoint_connections", pa.list_(pa.field("item", _KEYPAIR, nullable=False)), nullable=False),
    ]), nullable=False)])
_CONTEXT = pa.list_(pa.field("item", _CLASS, nullable=False))
_IMAGE_FORMAT = pa.struct([pa.field("width", pa.uint32(), nullable=False),
                           pa.field("height", pa.uint32(), nullable=False), pa.field("pixel_format", pa.uint8()),
                           pa.field("color_model", pa.uint8()), pa.field("channel_datatype", pa.uint8())])
_UUID = pa.list_(pa.field("item", pa.uint8(), nullable=False), 16)
COLOR_MODELS = {"L": 1, "RGB": 2, "RGBA": 3, "BGR": 4, "BGRA": 5}
CHANNEL_DATATYPES = {"U8": 6, "I8": 7, "U16": 8, "I16": 9, "U32": 10, "I32": 11, "U64": 12, "I64": 13, "F16": 33,
                     "F32": 34, "F64": 35}
GRAPH_TYPES = {"undirected": 1, "directed": 2}
CONTAINER_KINDS = {"tabs": 1, "horizontal": 2, "vertical": 3, "grid": 4}


def _scalars(arrow: pa.DataType, numpy: Any) -> Callable[[Any], pa.Array]:
    """One value or a sequence of them (numbers, bools)."""
    def convert(data: Any) -> pa.Array:
        a = np.asarray(data, dtype=numpy).ravel()
        return pa.array(a, type=arrow)
    return convert


def _strings(data: Any) -> pa.Array:
    if isinstance(data, str):
        data = [data]
    if not all(isinstance(s, str) for s in data):
        raise Unsupported(f"expected strings, got {type(data).__name__}")
    return pa.array(list(data), type=pa.utf8())


def _colors(data: Any) -> pa.Array:
    """0-255 integer RGB(A), one colour or rows of them, packed as 0xRRGGBBAA."""
    a = np.asarray(data)
    if a.dtype.kind not in "iu":
        raise Unsupported(f"colours as 0-255 integers only, got {a.dtype}")
    a = a.reshape(-1, a.shape[-1]) if a.size else a.reshape(0, 3)
    if a.shape[1] not in (3, 4) or (a.size and (a.min() < 0 or a.max() > 255)):
        raise Unsupported(f"colours as rows of 3 or 4 values in 0-255, got shape {np.shape(data)}")
    u = a.astype(np.uint32)
    alpha = u[:, 3] if u.shape[1] == 4 else np.uint32(255)
    return pa.array((u[:, 0] << 24) | (u[:, 1] << 16) | (u[:, 2] << 8) | alpha, type=pa.uint32())


def _vec2(data: Any) -> pa.Array:
    """Points: (N, 2), or one (2,)."""
    a = np.asarray(data, dtype=np.float32)
    if a.shape[-1:] != (2,) or a.ndim > 2:
        raise Unsupported(f"2-D positions as (N, 2), got shape {a.shape}")
    return pa.FixedSizeListArray.from_arrays(pa.array(a.ravel(), type=pa.float32()), type=_VEC2)


def _strips2(data: Any) -> pa.Array:
    """Line strips as one (N, K, 2) array: N strips of K points (the recorder never sends ragged lists)."""
    try:
        a = np.asarray(data, dtype=np.float32)
    except ValueError:
        raise Unsupported("line strips as one (N, K, 2) array, got strips of different lengths") from None
    if a.ndim != 3 or a.shape[2] != 2:
        raise Unsupported(f"line strips as one (N, K, 2) array, got shape {a.shape}")
    n, k = a.shape[:2]
    points = pa.FixedSizeListArray.from_arrays(pa.array(a.ravel(), type=pa.float32()), type=_VEC2)
    return pa.ListArray.from_arrays(pa.array(np.arange(n + 1, dtype=np.int32) * k, type=pa.int32()), points,
                                    type=_STRIP2)


def _blobs(data: Any) -> pa.Array:
    """One buffer (1-D) or rows of equal buffers (2-D), as bytes."""
    a = np.asarray(data, dtype=np.uint8)
    if a.ndim == 1:
        a = a[None]
    if a.ndim != 2:
        raise Unsupported(f"image buffers as 1-D or 2-D uint8 arrays, got shape {a.shape}")
    offsets = np.arange(len(a) + 1, dtype=np.int32) * a.shape[1]
    return pa.ListArray.from_arrays(pa.array(offsets, type=pa.int32()), pa.array(a.ravel(), type=pa.uint8()),
                                    type=_BLOB)


def _edges(data: Any) -> pa.Array:
    pairs = list(data)
    if not all(len(p) == 2 and all(isinstance(x, str) for x in p) for p in pairs):
        raise Unsupported("graph edges as (first, second) pairs of node ids")
    return pa.array([{"first": a, "second": b} for a, b in pairs], type=_EDGE)


def _enum(table: dict[str, int]) -> Callable[[Any], pa.Array]:
    """rerun's enum components: a name (any case) or a list of names, as uint8."""
    def convert(data: Any) -> pa.Array:
        names = [data] if isinstance(data, str) else list(data)
        try:
            return pa.array([table[str(n).lower()] for n in names], type=pa.uint8())
        except KeyError as e:
            raise Unsupported(f"unknown value {e.args[0]!r}, expected one of {sorted(table)}") from None
    return convert


def _image_format(data: Any) -> pa.Array:
    """``R.components.ImageFormat(width=, height=, color_model=, channel_datatype=)``."""
    if not (isinstance(data, Call) and data.path == "components.ImageFormat" and not data.args
            and set(data.kwargs) == {"width", "height", "color_model", "channel_datatype"}):
        raise Unsupported(f"an image format as components.ImageFormat(width, height, color_model, "
                          f"channel_datatype), got {data!r}"[:300])
    k = data.kwargs
    try:
        row = {"width": int(k["width"]), "height": int(k["height"]), "pixel_format": None,
               "color_model": COLOR_MODELS[str(k["color_model"]).upper()],
               "channel_datatype": CHANNEL_DATATYPES[str(k["channel_datatype"]).upper()]}
    except KeyError as e:
        raise Unsupported(f"image format: unknown {e.args[0]!r}") from None
    return pa.array([row], type=_IMAGE_FORMAT)


def _annotation_context(data: Any) -> pa.Array:
    """A list of (class id, label, 0-255 RGB colour): one annotation context."""
    rows = []
    for item in data:
        if not (isinstance(item, tuple) and len(item) == 3 and isinstance(item[1], str)):
            raise Unsupported(f"annotation classes as (id, label, colour), got {item!r}")
        cid, label, color = item
        packed = _colors(color)
        if len(packed) != 1:
            raise Unsupported(f"one colour per annotation class, got {color!r}")
        info = {"id": int(cid), "label": label, "color": packed[0].as_py()}
        rows.append({"class_id": int(cid), "class_description": {"info": info, "keypoint_annotations": [],
                                                                 "keypoint_connections": []}})
    return pa.array([rows], type=_CONTEXT)


def _uuid(data: Any) -> pa.Array:
    """A 16-byte id (the blueprint's root container)."""
    if not (isinstance(data, bytes) and len(data) == 16):
        raise Unsupported("an id as 16 bytes")
    return pa.FixedSizeListArray.from_arrays(pa.array(np.frombuffer(data, dtype=np.uint8), type=pa.uint8()),
                                             type=_UUID)


_F32, _F64 = _scalars(pa.float32(), np.float32), _scalars(pa.float64(), np.float64)
_U16, _BOOL = _scalars(pa.uint16(), np.uint16), _scalars(pa.bool_(), bool)

# --- the archetypes: name -> (module, positional fields, {field: (component type, converter)}) --------------------

C, B = "rerun.components.", "rerun.blueprint.components."
Fields = dict[str, tuple[str, Callable[[Any], pa.Array]]]
ARCHETYPES: dict[str, tuple[str, tuple[str, ...] | None, Fields]] = {
    "TextLog": ("rerun.archetypes", ("text",), {
        "text": (C + "Text", _strings), "level": (C + "TextLogLevel", _strings), "color": (C + "Color", _colors)}),
    "TextDocument": ("rerun.archetypes", ("text",), {
        "text": (C + "Text", _strings), "media_type": (C + "MediaType", _strings)}),
    "LineStrips2D": ("rerun.archetypes", ("strips",), {
        "strips": (C + "LineStrip2D", _strips2), "radii": (C + "Radius", _F32), "colors": (C + "Color", _colors),
        "labels": (C + "Text", _strings), "show_labels": (C + "ShowLabels", _BOOL),
        "draw_order": (C + "DrawOrder", _F32), "class_ids": (C + "ClassId", _U16)}),
    "Points2D": ("rerun.archetypes", ("positions",), {
        "positions": (C + "Position2D", _vec2), "radii": (C + "Radius", _F32), "colors": (C + "Color", _colors),
        "labels": (C + "Text", _strings), "show_labels": (C + "ShowLabels", _BOOL),
        "draw_order": (C + "DrawOrder", _F32), "class_ids": (C + "ClassId", _U16),
        "keypoint_ids": (C + "KeypointId", _U16)}),
    "Image": ("rerun.archetypes", None, {  # rerun's Image(...) takes an image, not fields: from_fields only
        "buffer": (C + "ImageBuffer", _blobs), "format": (C + "ImageFormat", _image_format),
        "opacity": (C + "Opacity", _F32), "draw_order": (C + "DrawOrder", _F32)}),
    "GraphNodes": ("rerun.archetypes", ("node_ids",), {
        "node_ids": (C + "GraphNode", _strings), "positions": (C + "Position2D", _vec2),
        "colors": (C + "Color", _colors), "labels": (C + "Text", _strings),
        "show_labels": (C + "ShowLabels", _BOOL), "radii": (C + "Radius", _F32)}),
    "GraphEdges": ("rerun.archetypes", ("edges",), {
        "edges": (C + "GraphEdge", _edges), "graph_type": (C + "GraphType", _enum(GRAPH_TYPES))}),
    "AnnotationContext": ("rerun.archetypes", ("context",), {
        "context": (C + "AnnotationContext", _annotation_context)}),
    "Scalars": ("rerun.archetypes", ("scalars",), {"scalars": (C + "Scalar", _F64)}),
    # the blueprint's (tamp.record.layout), for the fields it uses
    "ContainerBlueprint": ("rerun.blueprint.archetypes", None, {
        "container_kind": (B + "ContainerKind", _enum(CONTAINER_KINDS)),
        "contents": (B + "IncludedContent", _strings), "col_shares": (B + "ColumnShare", _F32),
        "row_shares": (B + "RowShare", _F32)}),
    "ViewBlueprint": ("rerun.blueprint.archetypes", None, {
        "class_identifier": (B + "ViewClass", _strings), "display_name": (C + "Name", _strings),
        "space_origin": (B + "ViewOrigin", _strings)}),
    "ViewContents": ("rerun.blueprint.archetypes", None, {"query": (B + "QueryExpression", _strings)}),
    "ViewportBlueprint": ("rerun.blueprint.archetypes", None, {"root_container": (B + "RootContainer", _uuid)}),
    "TimePanelBlueprint": ("rerun.blueprint.archetypes", None, {"timeline": (B + "TimelineName", _strings)}),
}


def _fields(call: Call) -> tuple[str, dict[str, Any]]:
    """``Points2D(...)`` or ``Points2D.from_fields(...)`` -> the archetype and its fields given, by name."""
    name, _, method = call.path.partition(".")
    spec = ARCHETYPES.get(name)
    if spec is None or method not in ("", "from_fields", "columns"):
        raise Unsupported(f"the thin recording writer does not know rerun.{call.path} "
                          f"(add it to tamp/record/archetypes.py and its test)")
    _, positional, table = spec
    given = dict(call.kwargs)
    if call.args:
        if method or positional is None or len(call.args) > len(positional):
            raise Unsupported(f"rerun.{call.path}: positional arguments are not supported here")
        given.update(zip(positional, call.args))
    unknown = sorted(set(given) - set(table))
    if unknown:
        raise Unsupported(f"rerun.{call.path}: the thin recording writer does not know the field(s) "
                          f"{', '.join(unknown)}")
    return name, {k: v for k, v in given.items() if v is not None}


def _convert(name: str, given: dict[str, Any]) -> Batches:
    """The fields given, in the archetype's field order (rerun's order), as descriptors and arrays."""
    module, _, table = ARCHETYPES[name]
    out = []
    for field, (ctype, convert) in table.items():
        if field in given:
            try:
                array = convert(given[field])
            except Unsupported as e:
                raise Unsupported(f"rerun.{name}.{field}: {e}") from None
            out.append((Component(f"{name}:{field}", f"{module}.{name}", ctype), array))
    return out


def archetype_batches(call: Call) -> Batches:
    """An archetype for ``log``: its component batches."""
    name, given = _fields(call)
    if call.path.endswith(".columns"):
        raise Unsupported(f"rerun.{call.path} is for send_columns, not log")
    return _convert(name, given)


def archetype_columns(call: Call, lengths: Any = None) -> Batches:
    """``Archetype.columns(...)``, partitioned into rows of ``lengths`` (else one instance per row)."""
    if not call.path.endswith(".columns"):
        raise Unsupported(f"send_columns expects Archetype.columns(...), got rerun.{call.path}")
    name, given = _fields(call)
    out = []
    for comp, array in _convert(name, given):
        if lengths is None:
            offsets = np.arange(len(array) + 1, dtype=np.int32)
        else:
            offsets = np.concatenate(([0], np.cumsum(np.asarray(lengths, dtype=np.int32)))).astype(np.int32)
            if offsets[-1] != len(array):
                raise ValueError(f"{comp.component}: lengths sum to {offsets[-1]}, not {len(array)}")
        out.append((comp, pa.ListArray.from_arrays(pa.array(offsets, type=pa.int32()), array)))
    return out


def time_column(call: Call) -> tuple[str, pa.Array]:
    """``TimeColumn(name, sequence=...)``: the timeline and its int64 values."""
    if call.path != "TimeColumn" or len(call.args) != 1 or set(call.kwargs) != {"sequence"}:
        raise Unsupported(f"the thin recording writer knows TimeColumn(name, sequence=...) only, got "
                          f"rerun.{call.path}")
    return str(call.args[0]), pa.array(np.asarray(list(call.kwargs["sequence"]) if isinstance(
        call.kwargs["sequence"], range) else call.kwargs["sequence"], dtype=np.int64), type=pa.int64())
