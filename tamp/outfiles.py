"""Output files: their paths checked before any work, and written whole or not at all.

Every command that writes a file (``--out``, ``--plot``, ``--rerun save=``,
``graph -o``, ``convert -o``, ``bench --json/--csv/--plot``) goes through
here, so that a path the OS cannot use (too long a name, a symlink loop) is
one error line, not a traceback; two outputs (or an output and an input)
naming one file, also through a symlink or a hard link, are refused before
any work; and a write that fails half way (a full disk) leaves the previous
file as it was and no partial one.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
from pathlib import Path
from typing import Iterator, Sequence

from tamp.errors import TampError

__all__ = ["path_problem", "check_path", "check_writable_file", "real", "same_file", "refuse_clashes", "staged",
           "write_atomic"]

_REASONS = {errno.ENAMETOOLONG: "file name too long", errno.ELOOP: "too many levels of symbolic links"}


def path_problem(path: str | Path) -> str | None:
    """Why ``path`` cannot name a file at all (a name too long, a symlink loop), else None.

    Only these two: a missing file or folder is the business of the caller's own checks.
    """
    try:
        os.stat(path)
    except OSError as e:
        return _REASONS.get(e.errno)
    except ValueError:  # an embedded NUL byte
        return "the name holds a NUL character"
    return None


def check_path(path: str | Path, flag: str, what: str = "file") -> None:
    """A TampError (one line, exit 2) when ``path`` cannot name a file (see ``path_problem``)."""
    why = path_problem(path)
    if why is not None:
        raise TampError(f"{path}: cannot write the {what}: {why}", f"give {flag} another path")


def check_writable_file(path: str | Path, flag: str) -> None:
    """A TampError unless ``path`` can be written as a file: not a directory, in an existing folder, openable
    for appending (what permissions, read-only mounts and /proc really allow), leaving no trace."""
    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise TampError(f"{flag} {path}: is a directory", f"give {flag} a file name")
    if not parent.is_dir():
        blocker = next((a for a in (parent, *parent.parents) if a.exists()), None)
        if blocker is not None and not blocker.is_dir():  # '/tmp/afile/x.json': there is no folder to create
            raise TampError(f"{flag} {path}: {str(blocker)!r} is a file, not a directory", "choose another path")
        raise TampError(f"{flag} {path}: no such directory {str(parent)!r}", "create it or choose another path")
    existed = p.exists()
    try:
        with p.open("a", encoding="utf-8"):
            pass  # opening is the test; nothing is written
    except OSError as e:
        raise TampError(f"{flag} {path}: cannot write here ({e.strerror or e})", "choose another path") from None
    if not existed:
        p.unlink()


def real(path: str | Path) -> Path:
    """``path`` with its symlinks followed as far as they go; never raises for a loop or a missing file."""
    return Path(os.path.realpath(path))


def same_file(a: str | Path, b: str | Path) -> bool:
    """``a`` and ``b`` name one file: the same path through symlinks, or one file through a hard link."""
    if real(a) == real(b):
        return True
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):  # one of them does not exist (yet): different files
        return False


def refuse_clashes(outputs: Sequence[tuple[str, str]], inputs: Sequence[str], noun: str = "file") -> None:
    """Refuse (TampError) an output that cannot name a file, one that is an input, or two outputs naming one
    file: ``outputs`` are (flag, path) pairs, checked every one against every other and against ``inputs``."""
    for flag, path in outputs:
        check_path(path, flag, noun)
    for i, (flag, path) in enumerate(outputs):
        for p in inputs:
            if same_file(path, p):
                raise TampError(f"{path}: refusing to overwrite an input file", f"choose another {flag}")
        for flag2, path2 in outputs[i + 1:]:
            if same_file(path, path2):
                how = "" if real(path) == real(path2) and str(path) == str(path2) else f" ({path} and {path2})"
                raise TampError(f"{path}: {flag.strip()} and {flag2.strip()} name the same file{how}",
                                "give each output its own file")


def _mode_for(target: Path) -> int:
    """The permissions the written file gets: the old file's, else what the umask gives a new file."""
    try:
        return os.stat(target).st_mode & 0o7777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


@contextlib.contextmanager
def staged(path: str | Path) -> Iterator[Path]:
    """A temporary file beside ``path`` to write, renamed onto ``path`` when the block ends normally and
    removed if it raises: the old file survives a failed write, and no partial one is left.

    A symlink is written through (its target replaced); a device or a pipe (``/dev/stdout``) is written in
    place, since it cannot be renamed over. The temporary name keeps the suffix (matplotlib reads it).
    """
    target = real(path)
    if target.exists() and not target.is_file():
        yield target
        return
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.stem}.", suffix=f".tmp{target.suffix}")
    try:
        os.fchmod(fd, _mode_for(target))
        os.close(fd)
        yield Path(tmp)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_atomic(path: str | Path, text: str | bytes) -> None:
    """Write ``text`` to ``path`` whole or not at all (see ``staged``); OSError is the caller's to report."""
    data = text.encode("utf-8") if isinstance(text, str) else text
    with staged(path) as tmp, open(tmp, "wb") as f:
        f.write(data)
