"""Recording both levels of a run: one recorder interface, passed into the stages.

The stages call a ``Recorder`` at the points that matter (the graph built, a
task plan found, a motion planned or answered from the cache, a step failed
and its edges hidden, the run finished). The base class records nothing and
costs nothing; ``open_recorder`` gives the rerun recorder. Only
``tamp.record.rerun_sink`` imports rerun: its native module in a child
process that writes a file (started by ``start_writer`` before the work, so
that the import runs on the other core), rerun's Python API in this process
for a viewer. ``tamp validate`` and
``--rerun off`` never pay for it.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tamp.errors import TampError

if TYPE_CHECKING:  # annotations only: the recorder must not import the stages it records
    from tamp.refine.loop import Refinement
    from tamp.refine.records import Attempt, MotionRecord, StepFailure
    from tamp.task.graph import StateGraph
    from tamp.task.solve import PlanStep, TaskSolution

__all__ = ["Recorder", "Tee", "TreeKeeper", "open_recorder", "start_writer", "parse_mode", "default_path", "motion_key"]

DEFAULT_ADDR = "127.0.0.1:9876"


class Recorder:
    """What the stages tell a recording. This base records nothing: every method is a no-op."""

    path: Path | None = None  # the file written, when there is one

    def graph(self, sg: "StateGraph") -> None:
        """The safe state graph has been built."""

    def plan_found(self, attempt: "Attempt", steps: list["PlanStep"]) -> None:
        """A task plan (attempt ``attempt.index``) is about to be refined."""

    def motion(self, rec: "MotionRecord", world: Any = None, query: Any = None, result: Any = None) -> None:
        """A motion was planned (``result`` is the planner's ``MotionResult``) or answered from the cache (None)."""

    def step_failed(self, failure: "StepFailure", edges: set) -> None:
        """A step could not be refined; ``edges`` are hidden from the next search (backtracking)."""

    def finished(self, ref: "Refinement") -> None:
        """Refinement stopped: solved, unsolvable, infeasible, out of time or interrupted."""

    def task_solved(self, sol: "TaskSolution") -> None:
        """The task-only path: one search, no motions."""

    def replay(self, sg: "StateGraph", steps: list["PlanStep"], cost: float, motions: list[dict], source: str) -> None:
        """A saved, checked solution: its plan and trajectory, without planning."""

    def outcome(self, status: str, text: str) -> None:
        """The status the command ends with (an error, a Ctrl-C) when ``finished`` did not log it last."""

    def close(self) -> None:
        """Flush and finish the recording (called in a ``finally``: also after a failure or Ctrl-C)."""


def _to_all(name: str):
    """A Tee method that hands the call to every recorder, in order."""

    def method(self, *a, **k) -> None:
        for r in self.recorders:
            getattr(r, name)(*a, **k)

    method.__name__ = name
    return method


class Tee(Recorder):
    """Hands every call to several recorders, in order."""

    def __init__(self, *recorders: Recorder) -> None:
        self.recorders = list(recorders)
        self.path = next((r.path for r in recorders if r.path is not None), None)


# every method of the interface, so that a hook added to Recorder reaches the recorders behind a Tee too
for _name in [n for n, v in vars(Recorder).items() if callable(v) and not n.startswith("_")]:
    setattr(Tee, _name, _to_all(_name))
del _name


def motion_key(role: str, path: np.ndarray) -> tuple:
    """Identifies a motion of the trajectory by what it is (a cached answer is a copy of the planned one)."""
    import numpy as np  # here: start_writer, imported first thing by the CLI, must not wait for numpy

    return role, np.asarray(path, dtype=float).tobytes()


class TreeKeeper(Recorder):
    """Keeps each planned motion's trees and raw path (for ``tamp plot``), by ``motion_key``."""

    def __init__(self) -> None:
        self.trees: dict[tuple, tuple] = {}

    def motion(self, rec, world=None, query=None, result=None) -> None:
        if result is not None and rec:
            self.trees[motion_key(rec.role, rec.path)] = (result.trees, result.raw_path)


# --- --rerun MODE ------------------------------------------------------------------


def parse_mode(text: str) -> tuple[str, str | None]:
    """``spawn`` | ``connect[=ADDR]`` | ``save=PATH`` | ``off`` -> (kind, argument); ValueError with the reason."""
    kind, eq, arg = text.partition("=")
    kind = kind.strip()
    if kind in ("spawn", "off") and not eq:
        return kind, None
    if kind == "connect":
        if eq and not arg:
            raise ValueError("connect= needs an address, e.g. connect=127.0.0.1:9876")
        return kind, arg or None
    if kind == "save":
        if not arg.strip():  # 'save= ' too: its error named a blank path
            raise ValueError("save needs a file, e.g. save=run.rrd")
        if arg.endswith(("/", os.sep)):  # Path() would drop the slash and take it for a file
            raise ValueError(f"save={arg}: a trailing '/' names a directory, not a recording file; "
                             "write save=DIR/FILE.rrd")
        return kind, arg
    raise ValueError(f"expected spawn, connect[=ADDR], save=PATH or off, got {text!r}")


# at most this many characters of the problem's name in a default file name: with the timestamp, a
# counter and ".rrd" it stays well within the 255 bytes a file name may have
MAX_STEM = 200


def default_path(problem_name: str, folder: str | Path = "logs", reserve: bool = False) -> Path:
    """``logs/<problem>-<timestamp>.rrd``, never an existing file (a dot in the name is kept: no ``with_suffix``).

    With ``reserve``, the name is taken atomically: created empty (``O_CREAT | O_EXCL``) as a placeholder
    that the finished recording is renamed onto, so that runs starting in the same second never pick the
    same name (the file itself appears only at the end). OSError if the folder cannot be written.
    """
    stem = (re.sub(r"[^A-Za-z0-9_.-]+", "-", problem_name).strip("-") or "run")[:MAX_STEM]
    base = f"{Path(folder) / stem}-{time.strftime('%Y%m%d-%H%M%S')}"
    path, n = Path(f"{base}.rrd"), 2
    while True:
        if reserve:
            try:
                os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
                return path
            except FileExistsError:  # taken, by an earlier run or one starting this second: the next suffix
                pass
        elif not os.path.lexists(path):
            return path
        path, n = Path(f"{base}-{n}.rrd"), n + 1


def release(path: Path) -> None:
    """Remove a name reserved by ``default_path`` if it is still the empty placeholder (no recording came)."""
    try:
        if path.is_file() and not path.is_symlink() and path.stat().st_size == 0:
            path.unlink()
    except OSError:  # best effort: an empty placeholder left behind is harmless
        pass


def start_writer(mode: str | None):
    """A ``RecordingWriter`` (its child importing rerun's native module at once, on the other core) if ``mode``
    writes a file.

    Called first thing by the commands that record, so that the writer's
    imports overlap with loading and planning; None for a viewer, ``off`` or a bad
    ``$TAMP_RERUN`` (``open_recorder`` says what is wrong with it).
    """
    if mode is None:
        mode = os.environ.get("TAMP_RERUN") or None
    try:
        kind = parse_mode(mode)[0] if mode is not None else "save"
    except ValueError:
        return None
    if kind != "save":
        return None
    from tamp.record.writer import RecordingWriter

    try:
        return RecordingWriter()
    except OSError:  # no process to be had (fork refused): open_recorder writes the file from this one
        return None


def open_recorder(mode: str | None, *, domain, problem, scene, what: str = "run", writer=None) -> Recorder:
    """The recorder a ``--rerun`` mode asks for (None: ``$TAMP_RERUN``, else the default file under logs/).

    A file is written by ``writer`` (from ``start_writer``) if given, else by a child started here.
    Raises TampError (one line, exit 2) when an asked-for file cannot be written, a viewer is not there or
    ``$TAMP_RERUN`` is not a mode. The default recording, which nobody asked for, is only a warning when
    ``logs/`` cannot be written: the run goes on without it.
    """
    if mode is None:
        mode = os.environ.get("TAMP_RERUN") or None
        if mode is not None:
            try:
                parse_mode(mode)
            except ValueError as e:
                raise TampError(f"TAMP_RERUN={mode!r}: {e}", "unset it, or set it to a --rerun mode") from None
    kind, arg = parse_mode(mode) if mode is not None else ("save", None)
    if kind == "off":
        return Recorder()
    path = None
    if kind == "save":
        path = Path(arg) if arg else default_path(problem.name)
        try:
            check_writable(path, created=arg is None)
            if arg is None:
                try:
                    path = default_path(problem.name, reserve=True)
                except OSError as e:
                    raise TampError(f"{path}: cannot write the recording: {e.strerror or e}",
                                    "use --rerun save=FILE.rrd, or --rerun off") from None
        except TampError as e:
            if arg is not None:
                raise
            import logging

            logging.getLogger("tamp").warning("no recording: %s (%s)", e.message, e.hint)
            return Recorder()
    elif kind == "spawn":
        check_viewer_binary()
    else:
        check_viewer_listening(arg or DEFAULT_ADDR)
    from tamp.record.recorder import RerunRecorder  # rerun itself: in tamp.record.rerun_sink only

    try:
        rec = RerunRecorder(kind, path if kind == "save" else arg, domain=domain, problem=problem, scene=scene,
                            what=what, writer=writer)
    except BaseException:
        if kind == "save" and arg is None:
            release(path)
        raise
    rec.reserved = path if kind == "save" and arg is None else None
    return rec


def check_writable(path: Path, created: bool) -> None:
    """Before any planning: ``path`` can become a recording (a TampError naming what is wrong if not).

    Nothing is created at ``path`` itself: the file is written beside it and renamed into place when
    complete (``rerun_sink.staging``), so that a run never truncates a file another run is writing.
    """
    hint = "choose another --rerun save=FILE.rrd, or --rerun off"
    from tamp.outfiles import path_problem, real as followed

    folder = path.parent
    if created and folder.is_symlink() and not folder.exists():  # mkdir would say only "File exists"
        what = ("a symbolic link loop" if path_problem(folder) else
                f"a symbolic link to {os.readlink(folder)}, which does not exist")
        raise TampError(f"{folder}: is {what}, so the recording {path} cannot be written there",
                        f"remove or fix the link {folder}, or use --rerun save=FILE.rrd, or --rerun off")
    why = path_problem(path)
    if why is not None:
        raise TampError(f"{path}: cannot write the recording: {why}", hint)
    if path.is_dir():
        raise TampError(f"{path}: is a directory, not a recording file", "write --rerun save=DIR/FILE.rrd")
    if path.suffix.lower() != ".rrd":
        if path.name.lower() == ".rrd":
            raise TampError(f"{path}: the recording needs a name before .rrd", "write --rerun save=NAME.rrd")
        raise TampError(f"{path}: a rerun recording must end in .rrd", "write --rerun save=FILE.rrd")
    folder = path.parent
    try:
        if created:
            if folder.exists() and not folder.is_dir():
                raise TampError(f"{folder}: is not a directory, so the recording {path} cannot be written there",
                                f"remove or rename the file {folder}, or use --rerun save=FILE.rrd, or --rerun off "
                                "(no recording, no warning)")
            folder.mkdir(parents=True, exist_ok=True)
        real = followed(path)
        if real.exists() and not real.is_file():  # a device or a pipe: written in place
            with open(real, "ab"):
                pass  # opening is the test
            return
        if real.exists() and not os.access(real, os.W_OK):
            raise OSError(13, "Permission denied")
        import tempfile

        fd, probe = tempfile.mkstemp(dir=real.parent, prefix=f".{real.name}.", suffix=".check")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        why = e.strerror or str(e)
        if isinstance(e, NotADirectoryError) or (e.errno == 20):
            why = "a part of the path is a file, not a directory"
        raise TampError(f"{path}: cannot write the recording: {why}", hint) from None


def check_viewer_binary() -> None:
    """``--rerun spawn`` needs the ``rerun`` viewer on PATH and a display: refused before any planning."""
    import shutil
    import sys

    hint = "use --rerun save=FILE.rrd and open the file later with 'rerun FILE.rrd'"
    if shutil.which("rerun") is None:
        raise TampError("--rerun spawn: no 'rerun' viewer executable on PATH", f"install rerun-sdk there, or {hint}")
    if sys.platform.startswith("linux"):
        x, wayland = os.environ.get("DISPLAY"), os.environ.get("WAYLAND_DISPLAY")
        if not (x or wayland):
            raise TampError("--rerun spawn: no display to open a viewer on (DISPLAY and WAYLAND_DISPLAY are unset)",
                            hint)
        if not ((x and x_display_up(x)) or (wayland and wayland_display_up(wayland))):
            names = " and ".join(f"{k}={v}" for k, v in (("DISPLAY", x), ("WAYLAND_DISPLAY", wayland)) if v)
            raise TampError(f"--rerun spawn: no display server answers at {names}", hint)


def _connects(family: int, address) -> bool:
    """Whether a stream socket connects to ``address`` (a display server listening), within half a second."""
    import socket

    try:
        with socket.socket(family, socket.SOCK_STREAM) as s:
            s.settimeout(0.5)
            s.connect(address)
        return True
    except OSError:
        return False


def x_display_up(display: str) -> bool:
    """An X server listens for ``display`` (``:N[.S]`` on its socket, ``HOST:N`` on TCP port 6000+N).

    Probed before spawning: a viewer started without one fails only after ~18 s, with winit's raw error.
    A display that cannot be parsed counts as up (the viewer says what is wrong with it).
    """
    import socket

    host, _, rest = display.rpartition(":")
    number = rest.split(".")[0]
    if not number.isdigit():
        return True
    if host in ("", "unix") or host.startswith("/"):
        path = display if host.startswith("/") else f"/tmp/.X11-unix/X{number}"  # XQuartz: the socket itself
        return _connects(socket.AF_UNIX, path) or _connects(socket.AF_UNIX, "\0" + f"/tmp/.X11-unix/X{number}")
    return _connects(socket.AF_INET, (host, 6000 + int(number)))


def wayland_display_up(name: str) -> bool:
    """A Wayland compositor's socket exists: ``name`` itself if absolute, else under ``$XDG_RUNTIME_DIR``."""
    import stat

    folder = os.environ.get("XDG_RUNTIME_DIR")
    path = Path(name) if os.path.isabs(name) else Path(folder, name) if folder else None
    try:
        return path is not None and stat.S_ISSOCK(path.stat().st_mode)
    except OSError:
        return False


def viewer_address(addr: str) -> tuple[str, int]:
    """``host:port`` of a ``--rerun connect`` address (``rerun+http://host:port/proxy`` too); ValueError if none."""
    from urllib.parse import urlsplit

    u = urlsplit(addr if "://" in addr else f"tcp://{addr}")
    port = u.netloc.rpartition(":")[2] if ":" in u.netloc else ""
    if not u.hostname or not port:
        raise ValueError(f"expected HOST:PORT, got {addr!r}")
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise ValueError(f"the port must be a whole number from 1 to 65535, got {port!r}")
    return u.hostname, int(port)


def check_viewer_listening(addr: str, timeout: float = 1.0) -> None:
    """``--rerun connect``: something listens at ``addr`` (a plain TCP connect), else an error before planning."""
    import socket

    try:
        host, port = viewer_address(addr)
    except ValueError as e:
        raise TampError(f"--rerun connect={addr}: {e}", "e.g. --rerun connect=127.0.0.1:9876") from None
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as e:
        why = "timed out" if isinstance(e, TimeoutError) else (e.strerror or str(e)).lower()
        start = ("start one first with 'rerun' (it listens on 127.0.0.1:9876)" if (host, port) == ("127.0.0.1", 9876)
                 else f"start one first with 'rerun --port {port}'" if host in ("127.0.0.1", "localhost")
                 else f"start one on {host} listening on port {port}")
        raise TampError(f"--rerun connect={addr}: no viewer is listening there ({why})",
                        f"{start}, or use --rerun save=FILE.rrd") from None
