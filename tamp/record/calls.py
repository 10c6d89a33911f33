"""rerun calls as data: what the recorder asks of rerun, without importing it.

The recorder builds ``Call`` values (``R.TextLog("x", level="INFO")`` is
``Call("TextLog", ("x",), {"level": "INFO"})``) and hands them to a sink as
operations. The sink either makes the calls at once in this process
(``tamp.record.rerun_sink``, for a viewer: errors are seen at once) or
pickles them down a pipe to a child process that writes the file with
rerun's native module (``tamp.record.writer.ChildSink``, for ``--rerun
save``; see ``tamp.record.rerun_sink.FileSink``). This module is what both
sides share; the child, which only reads calls, imports nothing of the
process machinery (``tamp.record.writer``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Call", "R", "T"]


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
