"""YAML with line numbers, and no object tags.

PyYAML's composer gives every node a position; we turn the node tree into
``Y`` values that remember where they came from, so that every later error can
name the file, line and column. Only the plain YAML types are accepted: a tag
such as ``!!python/object`` is an error, not an instruction.

Files are hostile until read: a file above ``limits.max_bytes`` is refused
before it is read whole, a device or a pipe is refused outright, and aliases
that would expand the document by more than ``limits.max_alias_nodes`` values
(a "billion laughs") are refused before anything is expanded. Both limits can
be raised with an environment variable (``TAMP_MAX_FILE_MB``,
``TAMP_MAX_ALIAS_NODES``). A large file is composed by libyaml when it is
installed (see ``_compose``).
"""

from __future__ import annotations

import errno
import gc
import logging
import os
import re
import stat
import sys
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from tamp.errors import InputError, Location

log = logging.getLogger("tamp.lang")
STDIN = "-"  # the path that means standard input
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
LOG_STAGES_CHARS = 1_000_000  # from this size on, the -v log says when composing starts and -vv how long it took
FAST_YAML_CHARS = 64_000  # from this size on (far above a hand-written file), libyaml composes


@contextmanager
def paused_gc() -> Iterator[None]:
    """No cyclic garbage collection while a file becomes millions of small objects.

    The objects made here form no cycles, yet each collection walks them all:
    with collection on, reading grows faster than linearly with the file. After a
    large file they are frozen (moved out of the collected generations): the
    first collection after the pause, walking millions of them, took seconds.
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            if gc.get_count()[0] > FREEZE_AFTER:  # millions of young objects: the next collection would walk
                gc.freeze()  # them all (seconds), and the ones after it again; they live as long as the model
            gc.enable()


FREEZE_AFTER = 200_000  # objects allocated with collection paused above which they are frozen (gc.freeze)


MAX_ALIAS_NODES_CAP = 10_000_000  # the most TAMP_MAX_ALIAS_NODES may allow: ~10^7 values already take gigabytes


@dataclass(frozen=True)
class Limits:
    """Bounds on what one input file may cost (see the module docstring)."""

    max_bytes: int = 20_000_000
    max_alias_nodes: int = 100_000

    @classmethod
    def from_env(cls) -> "Limits":
        """The defaults, raised or lowered by TAMP_MAX_FILE_MB and TAMP_MAX_ALIAS_NODES.

        The alias limit is capped at ``MAX_ALIAS_NODES_CAP``: every value an alias copies becomes an object
        in memory, so a larger limit only turns the clear refusal into a MemoryError (or hours of copying)."""
        return cls(int(_env_number("TAMP_MAX_FILE_MB", cls.max_bytes / 1e6, smallest=1e-6) * 1_000_000),
                   int(_env_number("TAMP_MAX_ALIAS_NODES", cls.max_alias_nodes, largest=MAX_ALIAS_NODES_CAP,
                                   whole=True)))


def _env_number(name: str, default: float, smallest: float = 0.0, largest: float = float("inf"),
                whole: bool = False) -> float:
    """A limit from the environment; refused, naming the variable, unless a finite number in
    ``[smallest, largest]`` (``whole``: a whole number, a count, so 5.5 is not silently 5).

    A file limit below one byte (0, say) would refuse every file, the user's mistake and not a limit."""
    text = os.environ.get(name, "").strip()
    if not text:
        return default
    try:
        v = float(text)
    except ValueError:
        v = -1.0
    if not smallest <= v <= largest or v == float("inf") or (whole and not v.is_integer()):
        if largest != float("inf"):
            want = f"a {'whole ' if whole else ''}number from {smallest:,.0f} to {largest:,.0f} (the maximum)"
        elif smallest == 0:
            want = "a number >= 0"
        else:
            want = f"a number of at least {smallest:g} (one byte)"
        shown = repr(text) if len(text) <= 40 else f"{text[:12]!r}... ({len(text):,} characters)"
        raise InputError(f"the environment variable {name}={shown} is not {want}",
                         f"unset it to use the default, {default:g}", Location(name))
    return v

_STR_TAG = "tag:yaml.org,2002:str"
_INT_TAG = "tag:yaml.org,2002:int"
_TIME_TAG = "tag:yaml.org,2002:timestamp"
_SCALAR = yaml.ScalarNode
_SAFE_TAGS = {
    "tag:yaml.org,2002:str": str,
    "tag:yaml.org,2002:int": int,
    "tag:yaml.org,2002:float": float,
    "tag:yaml.org,2002:bool": bool,
    "tag:yaml.org,2002:null": type(None),
}


_WRITTEN_TAG = re.compile(r"(?:&\S+[ \t]+)?!")  # at a node's start: a tag, perhaps after the node's anchor


_NO_KEYS: Mapping[str, Location] = MappingProxyType({})


@dataclass(slots=True)
class Y:
    """A YAML value with its location; mappings and lists hold ``Y`` values."""

    value: Any
    loc: Location
    style: str | None = None  # scalar style: None (plain), "'", '"', "|", ">"
    keys: Mapping[str, Location] = field(default_factory=lambda: _NO_KEYS)  # key positions (a mapping's only)
    segments: list[tuple[int, int, int]] | None = None  # multi-line scalars: (line, column, length) per line
    in_flow: str = ""  # "[": an item of a '[...]' list, "{": a value in a '{...}' mapping; "[+", "{+": see _mark_flow

    @property
    def is_map(self) -> bool:
        return isinstance(self.value, dict)

    @property
    def is_list(self) -> bool:
        return isinstance(self.value, list)

    @property
    def is_scalar(self) -> bool:
        return not (self.is_map or self.is_list)

    def get(self, key: str) -> "Y | None":
        return self.value.get(key) if self.is_map else None

    def plain(self) -> Any:
        """The value without locations (for scenes and other free-form data)."""
        if self.is_map:
            return {k: v.plain() for k, v in self.value.items()}
        if self.is_list:
            return [v.plain() for v in self.value]
        return self.value

    def offset_loc(self, offset: int) -> Location:
        """Location of character ``offset`` inside this scalar's text."""
        if self.segments:
            start = 0
            for line, col, length in self.segments:
                if offset <= start + length:
                    return Location(self.loc.file, line, col + max(offset - start, 0))
                start += length + 1  # the newline or the space that folding put there
            line, col, length = self.segments[-1]
            return Location(self.loc.file, line, col + length)
        if self.style in ("|", ">") or self.style is None and "\n" in str(self.value):
            return self.loc
        shift = 1 if self.style in ("'", '"') else 0
        return Location(self.loc.file, self.loc.line, self.loc.col + shift + offset)


def _mark_flow(entries: list[tuple[str, "Y"]], bracket: str) -> None:
    """Mark the values of a '[...]' or '{...}': ``bracket``, or ``bracket + '+'`` for the pieces of a value that
    YAML cut at a comma inside parentheses ('b' and 'c)' of '[at(a, b, c)]'): the first piece's error is the one
    to report."""
    depth = 0
    for key, v in entries:
        v.in_flow = bracket + "+" if depth > 0 else bracket
        text = key + (v.value if isinstance(v.value, str) else "")
        depth = max(depth + text.count("(") - text.count(")"), 0)


class TagError(InputError):
    """A refused YAML tag, with the end of the tagged value: an error inside that value (the text of
    ``!!python/object/apply:os.system ["echo PWNED"]`` read as an effect) only repeats this one."""

    def __init__(self, message: str, hint: str, location: Location, end: tuple[int, int]):
        super().__init__(message, hint, location)
        self.end = end

    def covers(self, where: Location | None) -> bool:
        """Whether ``where`` is inside the tagged value."""
        loc = self.location
        return where is not None and where.file == loc.file and \
            (loc.line, loc.col) <= (where.line, where.col) < self.end


class UnreadableNumber(TagError):
    """An integer of more digits than Python reads (4,300): like a refused tag it covers its value, read as
    text, so that what is said about that text ('must be an integer') does not repeat it."""


class DuplicateKey(InputError):
    """A key given twice in one mapping: the error, and the value given the second time.

    The value is not in the mapping (which keeps the first), but a reader may still take what it declares
    (objects under a type written twice) so that their uses raise nothing more: the cause is reported once.
    """

    def __init__(self, message: str, hint: str, location: Location, key: str, value: "Y"):
        super().__init__(message, hint, location)
        self.key, self.value = key, value
        self.mapping: Y | None = None  # the mapping it was given in


def _loc(file: str, mark) -> Location:
    return Location(file, mark.line + 1, mark.column + 1)


class _Converter:
    def __init__(self, file: str, text: str = "", alias_keys: dict | None = None):
        self.file = file
        self.alias_keys = alias_keys or {}  # see _compose
        self._dups_said: set[int] = set()  # keys given twice in a mapping an alias repeats: said once
        self.lines = text.splitlines()
        self.errors: list[InputError] = []
        self._depth = 0  # lists and mappings around the node being converted
        self._constructor = yaml.SafeLoader("")
        self._tags_said: set[Location] = set()

    def convert(self, node: yaml.Node) -> Y:
        start = node.start_mark
        if node.tag == _STR_TAG and node.__class__ is _SCALAR and start.line == node.end_mark.line:
            return Y(node.value, Location(self.file, start.line + 1, start.column + 1), node.style)  # the common case
        loc = _loc(self.file, start)
        if not isinstance(node, _SCALAR):  # a level more: libyaml composed it without the limit (large files)
            self._depth += 1
            try:
                if self._depth > MAX_YAML_DEPTH:
                    raise _TooDeep(start)
                return self._collection(node, loc)
            finally:
                self._depth -= 1
        return self._scalar(node, loc)

    def _collection(self, node: yaml.Node, loc: Location) -> Y:
        if isinstance(node, yaml.MappingNode):
            if node.tag != "tag:yaml.org,2002:map":
                self._tag_error(node, loc)
            out: dict[str, Y] = {}
            keys: dict[str, Location] = {}
            dups: list[DuplicateKey] = []
            entries: list[tuple[str, Y]] = []  # in the file's order, the keys given twice included
            for index, (knode, vnode) in enumerate(node.value):
                kloc = _loc(self.file, knode.start_mark)
                alias = self.alias_keys.get((id(node), index)) if self.alias_keys else None
                if alias is not None:  # '*k : x': the key is where the alias is, its text where the anchor is
                    anchor, kloc = kloc, _loc(self.file, alias[0])
                if knode.tag == "tag:yaml.org,2002:merge":
                    self.errors.append(InputError("YAML merge keys ('<<') are not supported", "write the keys out", kloc))
                    continue
                if not isinstance(knode, yaml.ScalarNode):
                    self.errors.append(InputError("a mapping key must be a plain name", "", kloc))
                    continue
                if knode.tag not in _SAFE_TAGS:  # '!!python/object:os.system x: 1': as refused as on a value
                    self._tag_error(knode, kloc)
                key = str(knode.value)
                if key in out:
                    hint = f"first given at line {keys[key].line}"
                    if alias is not None:
                        hint += f"; the alias *{alias[1]} repeats the key anchored at line {anchor.line}"
                    value = self.convert(vnode)
                    if id(knode) in self._dups_said and alias is None:  # a mapping an alias repeats: said once
                        entries.append((key, value))
                        continue
                    self._dups_said.add(id(knode))
                    dups.append(DuplicateKey(f"duplicate key '{key}'", hint, kloc, key, value))
                    entries.append((key, dups[-1].value))
                    continue
                keys[key] = kloc
                out[key] = self.convert(vnode)
                entries.append((key, out[key]))
            y = Y(out, loc, keys=keys)
            if node.flow_style:
                _mark_flow(entries, "{")
                # 'l)' of '{effect: at(w, l), precondition: at(w, l)}' twice: the tail of a value YAML cut at a
                # comma, whose error says why; that it comes twice is no second mistake
                dups = [d for d in dups if not (d.value.in_flow == "{+" and d.value.value is None)]
            for d in dups:
                d.mapping = y
            self.errors.extend(dups)
            return y
        if isinstance(node, yaml.SequenceNode):
            if node.tag != "tag:yaml.org,2002:seq":
                self._tag_error(node, loc)
            items = [self.convert(n) for n in node.value]
            if node.flow_style:
                _mark_flow([("", item) for item in items], "[")
            return Y(items, loc)
        return self._scalar(node, loc)  # pragma: no cover - a node is a mapping, a list or a scalar

    def _scalar(self, node: yaml.Node, loc: Location) -> Y:
        if node.tag not in _SAFE_TAGS:
            if node.tag == _TIME_TAG and not self._tagged(node):  # a date-like word: text, as written
                return Y(node.value, loc, node.style)
            self._tag_error(node, loc)
            return Y(str(node.value), loc, node.style)
        if node.tag == _INT_TAG:
            refused = self._int_form(node)
            if refused is not None:
                end = (node.end_mark.line + 1, node.end_mark.column + 1)
                self.errors.append(TagError(*refused, loc, end))  # covers the value: its uses say nothing more
                return Y(str(node.value), loc, node.style)
        try:
            value = self._constructor.construct_object(node)
        except yaml.YAMLError:  # e.g. a malformed timestamp-like scalar
            value = str(node.value)
        except ValueError:  # an integer of more than 4,300 digits, which Python refuses to read
            digits = sum(c.isdigit() for c in str(node.value))
            end = (node.end_mark.line + 1, node.end_mark.column + 1)
            self.errors.append(UnreadableNumber(f"the number {str(node.value)[:8]}... has {digits:,} digits, more "
                                                f"than Python reads ({sys.get_int_max_str_digits():,})",
                                                "tamp computes with 64-bit integers: give a smaller number", loc, end))
            return Y(str(node.value)[:8] + "...", loc, node.style)
        if node.style in ("|", ">"):
            segments = self._block_segments(node)
        elif node.start_mark.line != node.end_mark.line:
            segments = self._flow_segments(node)
        else:
            segments = None
        return Y(value, loc, node.style, segments=segments)

    def _block_segments(self, node: yaml.ScalarNode) -> list[tuple[int, int, int]] | None:
        """Where each content line of a '|' or '>' scalar stands in the file (1-based)."""
        first, last = node.start_mark.line + 1, min(node.end_mark.line, len(self.lines) - 1)
        rows = [(i, self.lines[i]) for i in range(first, last + 1)]
        content = [t for _, t in rows if t.strip()]
        if not content:
            return None
        indent = min(len(t) - len(t.lstrip(" ")) for t in content)
        out, started = [], False
        for i, t in rows:
            if t.strip():
                started = True
                out.append((i + 1, indent + 1, len(t.rstrip()) - indent))
            elif node.style == "|" or not started:  # a kept (or a leading folded) blank line is one newline
                out.append((i + 1, indent + 1, 0))
        while out and out[-1][2] == 0:
            out.pop()
        return out

    def _flow_segments(self, node: yaml.ScalarNode) -> list[tuple[int, int, int]] | None:
        """A plain or quoted scalar over several lines: YAML joins the lines with one space."""
        quote = 1 if node.style in ("'", '"') else 0
        sl, sc, el, ec = node.start_mark.line, node.start_mark.column, node.end_mark.line, node.end_mark.column
        if el >= len(self.lines):
            return None
        out = []
        for i in range(sl, el + 1):
            text = self.lines[i]
            start = sc + quote if i == sl else len(text) - len(text.lstrip())
            end = ec - quote if i == el else len(text.rstrip())
            if end > start:
                out.append((i + 1, start + 1, end - start))
        return out or None

    def _tagged(self, node: yaml.Node) -> bool:
        """Whether the scalar was given a tag in the text (``!!timestamp ...``, ``&a !!timestamp ...``), not
        resolved from its look: a node starts at its tag, or at its anchor before the tag."""
        mark = node.start_mark
        line = self.lines[mark.line] if mark.line < len(self.lines) else ""
        return _WRITTEN_TAG.match(line, mark.column) is not None

    def _int_form(self, node: yaml.ScalarNode) -> tuple[str, str] | None:
        """(message, hint) for an integer that is not plain decimal, or None.

        YAML 1.1 reads 010 as octal 8, 1:30 as 90 (base 60) and 0b11 as 3: a puzzle
        number means what it shows, so these are refused, as '1e3' and '0o10' are.
        """
        text = node.value
        digits = text.replace("_", "").lstrip("+-")
        if digits.isdigit() and (digits == "0" or digits[0] != "0"):
            return None  # decimal (one too long for int() is said where it is constructed)
        form = ("binary" if digits[:2] in ("0b", "0B") else "hexadecimal" if digits[:2] in ("0x", "0X")
                else "base-60" if ":" in digits else "octal")
        try:
            value = self._constructor.construct_object(node)
        except (ValueError, yaml.YAMLError):  # too long to read: no value to show
            return f"'{text[:20]}...' is a YAML 1.1 {form} number: tamp reads numbers in decimal", "write it in decimal"
        shown = f"{value}" if len(str(value)) <= 30 else "it in decimal"
        return (f"'{text}' is YAML 1.1's {form} notation for {value if len(str(value)) <= 30 else 'a number'}: "
                "tamp reads numbers as written, in decimal",
                f"write {shown}, or quote '{text}' if it is a name or text")

    def _tag_error(self, node: yaml.Node, loc: Location) -> None:
        if loc in self._tags_said:
            return  # a value an alias repeats (*a of '&a !custom [...]'): said once, where it is written
        self._tags_said.add(loc)
        end = (node.end_mark.line + 1, node.end_mark.column + 1)
        self.errors.append(TagError(f"YAML tag '{node.tag}' is not allowed",
                                    "puzzle files are plain data: remove the tag", loc, end))


def read_yaml(path: str | Path, limits: Limits | None = None) -> tuple[Y, list[InputError]]:
    """Read one YAML document: the value and the errors found (tags, duplicate keys).

    ``path`` may be ``-`` for standard input. A syntax error, a file too large,
    a device or an unreadable file raises InputError: nothing after it can be trusted.
    """
    limits = limits or Limits.from_env()
    file, text = read_text(path, limits)
    return parse_yaml(text, file, limits)


def read_text(path: str | Path, limits: Limits | None = None) -> tuple[str, str]:
    """The name to show and the text of an input file (``-``: standard input), every limit checked.

    For any file a user hands tamp (YAML or JSON): a size limit, regular files
    only, OS errors and bad UTF-8 in words, each an InputError.
    """
    limits = limits or Limits.from_env()
    file = "<stdin>" if str(path) == STDIN else str(path)
    if not file:
        raise InputError("the path is empty", "give the path of a .yaml or .pddl file, or '-' for standard input", Location("''"))
    start = time.perf_counter()
    data = _read_stdin(limits) if str(path) == STDIN else _read_file(Path(path), limits)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        before = data[: e.start]
        line = before.count(b"\n") + 1
        col = e.start - (before.rfind(b"\n") + 1) + 1
        raise InputError(f"the file is not UTF-8 text (byte 0x{data[e.start]:02x})",
                         "puzzle files are UTF-8 text; is this the right file?", Location(file, line, col)) from None
    log.debug("read %s: %s bytes in %.3f s", file, f"{len(data):,}", time.perf_counter() - start)
    return file, text[1:] if text.startswith("\ufeff") else text


def _too_big(file: str, limits: Limits, size: int | None = None) -> InputError:
    """The refusal of a file over the limit, the sizes in a unit that shows the difference: MB for large
    files, bytes when the limit is under a megabyte or the two would round to one number."""
    limit = limits.max_bytes
    if limit >= 1_000_000 and (size is None or f"{size / 1e6:.1f}" != f"{limit / 1e6:.1f}"):
        what, bound = (f"{size / 1e6:.1f} MB, " if size is not None else ""), f"{limit / 1e6:g} MB"
    else:
        what = f"{size:,} byte{'s' * (size != 1)}, " if size is not None else ""
        bound = f"{limit:,} byte{'s' * (limit != 1)} ({limit / 1e6:g} MB)"
    return InputError(f"the file is {what}larger than the limit of {bound}",
                      "puzzle files are small; to raise the limit set TAMP_MAX_FILE_MB", Location(file))


def _read_file(path: Path, limits: Limits) -> bytes:
    """The bytes of a regular file, refused before reading when it is too large."""
    file = str(path)
    try:
        st = os.stat(path)
        if stat.S_ISDIR(st.st_mode):
            raise InputError("is a directory, not a file", "give the path of a .yaml or .pddl file", Location(file))
        if not stat.S_ISREG(st.st_mode):
            raise InputError("is not a regular file (a device, a pipe or a socket)",
                             "give the path of a .yaml or .pddl file; use '-' to read standard input", Location(file))
        if st.st_size > limits.max_bytes:
            raise _too_big(file, limits, st.st_size)
        with open(path, "rb") as f:
            data = _read_at_most(f, limits.max_bytes)
    except OSError as e:
        raise InputError(*_os_words(e), Location(file)) from None
    if len(data) > limits.max_bytes:  # it grew after the stat
        raise _too_big(file, limits)
    return data


READ_CHUNK = 1 << 20  # bytes read at a time


def _read_at_most(stream, limit: int) -> bytes:
    """Up to ``limit + 1`` bytes (one more says the stream is too large), a chunk at a time: ``read(n)``
    reserves n bytes first, so a limit raised to 1e9 MB was a MemoryError on any file."""
    chunks, total = [], 0
    while total <= limit:
        chunk = stream.read(min(READ_CHUNK, limit + 1 - total))
        if not chunk:
            break
        chunks.append(chunk)
        total += len(chunk)
    return b"".join(chunks)


def _read_stdin(limits: Limits) -> bytes:
    """Standard input, bounded; closed at start (``<&-``: ``sys.stdin`` is None) or unreadable, an InputError."""
    stream = getattr(sys.stdin, "buffer", None)
    if stream is None:
        raise InputError("standard input is closed, so '-' has nothing to read",
                         "pipe the file in, or give its path", Location("<stdin>"))
    try:
        data = _read_at_most(stream, limits.max_bytes)
    except OSError as e:
        raise InputError(*_os_words(e), Location("<stdin>")) from None
    if len(data) > limits.max_bytes:
        raise _too_big("<stdin>", limits)
    return data


def _os_words(e: OSError) -> tuple[str, str]:
    """What went wrong opening a file, in words, and what to do about it."""
    if e.errno == errno.ENOENT:
        return "no such file", "check the path"
    if e.errno == errno.EACCES or isinstance(e, PermissionError):
        return "permission denied: the file cannot be read", "check its permissions (ls -l)"
    if e.errno == errno.ELOOP:
        return "too many levels of symbolic links (a symlink loop?)", "check where the link points (ls -l)"
    if e.errno == errno.EISDIR:
        return "is a directory, not a file", "give the path of a .yaml or .pddl file"
    if e.errno == errno.ENOTDIR:
        return "a part of the path is not a directory", "check the path"
    if e.errno == errno.ENAMETOOLONG:
        return "the file name is too long", "check the path"
    return f"cannot read the file: {e.strerror or e.__class__.__name__}", "check the path and the file"


MAX_YAML_DEPTH = 200  # levels of nested lists and mappings: puzzle files need a few; far below the recursion limit


class _TooDeep(Exception):
    """Composing went deeper than ``MAX_YAML_DEPTH``, at ``mark``."""

    def __init__(self, mark):
        super().__init__(mark)
        self.mark = mark


class _DepthLoader(yaml.SafeLoader):
    """PyYAML's safe loader with the nesting limit checked as it composes: located, no RecursionError."""

    _depth = 0

    def compose_node(self, parent, index):
        if index is None and isinstance(parent, yaml.MappingNode) and self.check_event(yaml.AliasEvent):
            # a key written as an alias ('*k : x'): its node is the anchored one, with the anchor's place; where
            # the alias is is kept, by the mapping and the key's index in it, for a duplicate key it makes
            event = self.peek_event()
            self.alias_keys[(id(parent), len(parent.value))] = (event.start_mark, event.anchor)
        if self.check_event(yaml.ScalarEvent, yaml.AliasEvent):  # a leaf: lists and mappings are the levels
            return super().compose_node(parent, index)
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                raise _TooDeep(self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _too_deep(file: str, mark=None) -> InputError:
    """The nesting error, at ``mark`` (where composing or converting went past the limit). Without one, a
    RecursionError came first, which the two depth checks leave no room for: the file is named."""
    return InputError(f"the YAML is nested more than {MAX_YAML_DEPTH} levels deep",
                      "puzzle files need only a few levels: a bracket opened again and again?",
                      _loc(file, mark) if mark is not None else Location(file))


def _compose(text: str, alias_keys: dict | None = None) -> yaml.Node | None:
    """The node tree; libyaml's composer for a large file, PyYAML's for the rest.

    The two differ at the edges (libyaml accepts ``[p(?x)]``, PyYAML calls it
    a syntax error, and its messages are clearer), so PyYAML reads every
    hand-written file and runs again for the message when libyaml refuses one.
    PyYAML's composer fills ``alias_keys`` with the keys written as aliases: (mapping id, index) -> (mark of
    the alias, its name); libyaml's leaves it empty (a duplicate key such an alias makes is said at the anchor).
    """
    with paused_gc():
        if len(text) >= FAST_YAML_CHARS and _FAST_LOADER is not yaml.SafeLoader:
            try:
                return yaml.compose(text, Loader=_FAST_LOADER)
            except yaml.YAMLError:  # the pure-Python loader below says where, with the same message as always
                pass
        loader = _DepthLoader(text)
        loader.alias_keys = alias_keys if alias_keys is not None else {}
        try:
            return loader.get_single_node()
        finally:
            loader.dispose()


def parse_yaml(text: str, file: str, limits: Limits | None = None) -> tuple[Y, list[InputError]]:
    """Parse YAML text (see ``read_yaml``)."""
    limits = limits or Limits.from_env()
    big = len(text) >= LOG_STAGES_CHARS
    if big:  # the next seconds are libyaml's: say so in the -v log, as the init check later shows its progress
        log.info("%s: composing the YAML (%.1f MB)", file, len(text) / 1e6)
    start = time.perf_counter()
    try:
        alias_keys: dict = {}
        node = _compose(text, alias_keys)
    except _TooDeep as e:
        raise _too_deep(file, e.mark) from None
    except yaml.MarkedYAMLError as e:
        raise _syntax_error(e, file, text) from None
    except yaml.reader.ReaderError as e:
        before = text[: e.position]
        loc = Location(file, before.count("\n") + 1, e.position - (before.rfind("\n") + 1) + 1)
        raise InputError(f"the character {chr(e.character)!r} is not allowed in YAML",
                         "remove it; puzzle files are plain UTF-8 text", loc) from None
    except yaml.YAMLError as e:
        raise InputError(f"YAML error: {e}", "", Location(file)) from None
    except RecursionError:
        raise _too_deep(file) from None
    if node is None:
        raise InputError("the file is empty", "expected a YAML mapping", Location(file, 1, 1))
    if "*" in text and "&" in text:  # no anchor or no alias: nothing shared, skip the walk
        check_aliases(node, file, limits.max_alias_nodes)
    composed = time.perf_counter()
    conv = _Converter(file, text, alias_keys)
    try:
        with paused_gc():
            y = conv.convert(node)
        if big:
            log.debug("%s: YAML composed in %.3f s, its nodes turned into located values in %.3f s", file,
                      composed - start, time.perf_counter() - composed)
        return y, conv.errors
    except _TooDeep as e:
        raise _too_deep(file, e.mark) from None
    except RecursionError:
        raise _too_deep(file) from None
    except MemoryError:  # aliases within the limit that still do not fit (a limit raised near its cap, a small ulimit)
        conv = node = None
        raise InputError("the file does not fit in memory once its YAML aliases are expanded",
                         f"the alias limit is {limits.max_alias_nodes:,} values (TAMP_MAX_ALIAS_NODES, at most "
                         f"{MAX_ALIAS_NODES_CAP:,}): lower it, or write the values out", Location(file)) from None


def _syntax_error(e: yaml.MarkedYAMLError, file: str, text: str = "") -> InputError:
    mark = e.problem_mark or e.context_mark
    loc = _loc(file, mark) if mark else Location(file)
    problem = (e.problem or "syntax error").strip()
    context = f"{e.context}" if e.context else "check the indentation and quoting"
    if "'\\t'" in problem or "\t" in problem:
        if _tab_indents(text, mark):
            problem = "a tab character where YAML expects indentation or a value"
            context = "indent with spaces: YAML does not allow tabs for indentation"
        else:  # 'goal:<TAB>at(b)', 'at(a)<TAB># note': the tab separates two tokens, which PyYAML refuses
            problem = "a tab character between two parts of the line"
            context = "replace the tab with a space: YAML does not accept a tab here"
    elif (early := _early_closed_quote(e, text)) is not None:
        return early(file)
    elif "mapping values are not allowed" in problem:
        context = ("a ': ' inside a value starts a mapping: quote the expression, or write it as a '>' block; "
                   "or a key is indented more than the keys beside it")
    elif "another document" in problem:
        problem = "a second YAML document ('---') in the file"
        context = "a puzzle file is one document: put the domain and the problem in files of their own"
    elif "expected <block end>" in problem:
        context = "check the indentation: the keys of one mapping must line up"
    elif "expected '<document start>'" in problem and mark is not None:
        return _after_document(file, text, mark)
    runaway = _runaway_quote(e, text)
    if runaway is not None:
        start, end = runaway
        quote = text.split("\n")[start.line][start.column]
        return InputError(f"YAML syntax error: the text opened with {quote} here runs on to line {end.line + 1}, "
                          f"where YAML fails ({problem} at {e.problem_mark.line + 1}:{e.problem_mark.column + 1})",
                          f"is its closing {quote} missing? end it with {quote} on this line (a {quote} inside it "
                          "is written " + ("''" if quote == "'" else '\\"') + "): a quoted text runs over lines "
                          f"to the next {quote}", _loc(file, start))
    unclosed = _unclosed_flow(e, text)
    if unclosed is not None:
        return unclosed(file)
    if "quoted scalar" in context and "end of stream" in problem and e.context_mark is not None:
        quote = text.split("\n")[e.context_mark.line][e.context_mark.column:][:1] if text else '"'
        return InputError(f"YAML syntax error: the text opened with {quote} here is never closed",
                          f"end it with {quote} (a {quote} inside it is written "
                          + ("''" if quote == "'" else '\\"') + ")", _loc(file, e.context_mark))
    if "<stream end>" in problem and "flow" in context:
        opener = _last_unclosed(text)
        if opener is not None:
            line, col, ch = opener
            what, closer = ("list", "]") if ch == "[" else ("mapping", "}")
            return InputError(f"YAML syntax error: the '{ch}' of this {what} is never closed: the '{closer}' is "
                              "missing", f"end the {what} with '{closer}'", Location(file, line + 1, col + 1))
    wrong = re.match(r"expected ',' or '([\]}])', but got '([\]}])'", problem)
    if wrong is not None and wrong.group(1) != wrong.group(2):
        opener = "[" if wrong.group(1) == "]" else "{"
        return InputError(f"YAML syntax error: a '{opener}' closed by '{wrong.group(2)}'",
                          f"close a '{opener}' with '{wrong.group(1)}'", loc)
    if "flow sequence" in context:
        context += "; inside [...] YAML splits at every comma and '?' starts a key: " \
                   "write one '- item' line per expression, or quote each item"
    elif "flow mapping" in context:
        context += "; inside {...} YAML splits at every comma and '?' starts a key: " \
                   "write one 'key: value' line per entry, or quote each value"
    return InputError(f"YAML syntax error: {problem}", context, loc)


def _early_closed_quote(e: yaml.MarkedYAMLError, text: str):
    """A quoted text closed too early by a quote meant to be inside it ('the farmer's boat' ends after
    'farmer'), if that is what the error is: more text follows the closing quote with no blank between, where
    YAML wants the line to end. Returns a function of the file name making the error, located at that quote."""
    pm = e.problem_mark
    if pm is None or not text or not 0 < pm.index < len(text) or text[pm.index - 1] not in "'\"" \
            or text[pm.index] in " \t\r\n,]}#":
        return None
    scanner = yaml.SafeLoader(text[: pm.index])  # the tokens up to the error: the last one ends at the quote
    last = None
    try:
        while scanner.check_token():
            token = scanner.get_token()
            if not isinstance(token, (yaml.BlockEndToken, yaml.StreamEndToken)):  # the text's end closes blocks
                last = token
    except yaml.YAMLError:
        return None
    if not (isinstance(last, yaml.ScalarToken) and last.style == text[pm.index - 1]
            and last.end_mark.index == pm.index and last.start_mark.line == last.end_mark.line == pm.line):
        return None
    quote = last.style
    inside = "''" if quote == "'" else '\\"'
    other = '"' if quote == "'" else "'"
    at = pm.index - 1 - (text.rfind("\n", 0, pm.index - 1) + 1)
    return lambda file: InputError(
        f"YAML syntax error: the text opened with {quote} at column {last.start_mark.column + 1} ends at this "
        f"{quote}, and more text follows it", f"a {quote} inside a {quote}-quoted text is written {inside}"
        + (" (doubled)" if quote == "'" else "") + f", or quote the text with {other} instead",
        Location(file, pm.line + 1, at + 1))


def _runaway_quote(e: yaml.MarkedYAMLError, text: str):
    """(start, end) marks of a quoted text over several lines that the error follows or is inside, or None.

    A quote left open in mid-file ('name: 'river') goes on to the next apostrophe, perhaps a comment's
    ("the report's scene") many lines down, and the error is there: the quote to close is where it opened.
    Inside a quoted text (a bad escape, a '---' line) the error's context is the opening quote; after one,
    the file is scanned again up to the error for the token just before it."""
    pm, cm, context = e.problem_mark, e.context_mark, e.context or ""
    if pm is None or not text or "end of stream" in (e.problem or ""):
        return None  # the file ends inside the quote: said as never closed
    if "quoted scalar" in context:
        return (cm, pm) if cm is not None and cm.line < pm.line else None
    if len(text) >= FAST_YAML_CHARS and text[max(pm.index - 4096, 0):pm.index].rstrip()[-1:] not in ("'", '"'):
        return None  # a large file is scanned again only when a quote ends right before the error (or a comment)
    scanner = yaml.SafeLoader(text)
    last = None
    try:
        while scanner.check_token():
            token = scanner.get_token()
            if token.start_mark.index >= pm.index:
                break
            last = token
    except yaml.YAMLError:  # the error itself (a scanner's), or a later one: the tokens before it are kept
        pass
    before = [t for t in (last, *scanner.tokens) if t is not None and t.end_mark.index <= pm.index]
    token = before[-1] if before else None
    if isinstance(token, yaml.ScalarToken) and token.style in ("'", '"') and \
            token.start_mark.line < token.end_mark.line:
        return token.start_mark, token.end_mark
    return None


_DOCUMENT_END = re.compile(r"\.\.\.(?=[ \t]|$)")  # '...' at the start of a line, then a blank, a comment or nothing


def _after_document(file: str, text: str, mark) -> InputError:
    """Text where the document is over: after a document-end marker '...' (YAML: the document ends there;
    only comments, or a new document, may follow), or after a top level written as {...}, [...] or a
    quoted text, which ends at its closing bracket or quote."""
    loc = _loc(file, mark)
    here = text.split("\n")[mark.line] if text.count("\n") >= mark.line else ""
    if mark.column >= 3 and _DOCUMENT_END.match(here) and not here[3:mark.column].strip():  # '...   more'
        return InputError("YAML syntax error: text after the document-end marker '...' on its line",
                          "'...' ends the YAML document, and only a comment ('# ...') may follow it on its line: "
                          "remove the text, or the '...'", loc)
    lines = text.split("\n")[: mark.line]
    end = next((n for n in range(len(lines) - 1, -1, -1) if _DOCUMENT_END.match(lines[n])), None)
    if end is not None:
        return InputError(f"YAML syntax error: text after the document-end marker '...' of line {end + 1}",
                          "'...' ends the YAML document, and a puzzle file is one document: remove the '...' "
                          "line, or what follows it", loc)
    return InputError("YAML syntax error: more text after the end of the file's top-level value",
                      "a top level written as {...}, [...] or a quoted text ends at its closing bracket or quote: "
                      "write the file as 'key: value' lines", loc)


_CLOSERS = {"flow mapping": ("{", "}", "mapping"), "flow sequence": ("[", "]", "list")}


def _last_unclosed(text: str) -> tuple[int, int, str] | None:
    """(line, column, bracket) of the innermost '[' or '{' still open at the end of the text, skipping quoted
    text and comments (a sketch of YAML's rules, used only to place a message about the file's end)."""
    stack: list[tuple[int, int, str]] = []
    for n, line in enumerate(text.split("\n")):
        quote = ""
        for c, ch in enumerate(line):
            if quote:
                if ch == quote:
                    quote = ""
            elif ch in "'\"" and (c == 0 or line[c - 1] in " [{,:"):
                quote = ch
            elif ch == "#" and (c == 0 or line[c - 1] == " "):
                break
            elif ch in "[{":
                stack.append((n, c, ch))
            elif ch in "]}" and stack:
                stack.pop()
    return stack[-1] if stack else None


def _unclosed_flow(e: yaml.MarkedYAMLError, text: str):
    """A '{' or '[' that is never closed, if that is what the error is: the file ends inside it, or the lines
    after it are read as more of it (the line the error is on follows one that neither closes it nor ends
    with a comma). Returns a function of the file name making the error, located at the opener."""
    context, problem, cm, pm = e.context or "", e.problem or "", e.context_mark, e.problem_mark
    kind = next((k for k in _CLOSERS if k in context), None)
    if kind is None or cm is None or pm is None or not problem.startswith("expected ','"):
        return None
    opener, closer, what = _CLOSERS[kind]
    lines = text.split("\n")
    if "<stream end>" not in problem:
        if pm.line <= cm.line or pm.line - 1 >= len(lines):
            return None
        before = lines[pm.line - 1].split(" #")[0].rstrip()
        if before.endswith((",", "{", "[")):
            return None
    return lambda file: InputError(
        f"YAML syntax error: the '{opener}' of this {what} is never closed: the '{closer}' is missing",
        f"end the {what} with '{closer}'"
        + (f"; YAML read line {pm.line + 1} as more of it" if "<stream end>" not in problem else ""),
        _loc(file, cm))


def _tab_indents(text: str, mark) -> bool:
    """Whether the tab a syntax error points at is in the line's indentation (only blanks before it), or the
    place is unknown: the indentation message is the one that was always given."""
    if not text or mark is None:
        return True
    lines = text.split("\n")
    if not 0 <= mark.line < len(lines):
        return True
    line = lines[mark.line]
    tab = line.find("\t", max(mark.column - 1, 0))
    tab = tab if tab >= 0 else line.find("\t")
    return tab < 0 or not line[:tab].strip()


def check_aliases(root: yaml.Node, file: str, limit: int) -> None:
    """Refuse aliases that expand the document by more than ``limit`` values, or that loop.

    The composer shares an aliased node instead of copying it, so the walk
    counts each distinct node once, with its expanded size memoised: a billion
    laughs costs a few hundred steps here instead of a billion later. A refusal
    names the line of the anchor whose copies cost the most (an aliased node
    keeps its anchor's position: the aliases themselves leave no trace).
    """
    size: dict[int, int] = {}
    refs: dict[int, int] = {}  # node -> how many times a distinct parent holds it (2 or more: aliased)
    nodes: dict[int, yaml.Node] = {}
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    open_: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            open_.discard(key)
            kids = _kids(node)
            size[key] = 1 + sum(size[id(c)] for c in kids)
            for c in kids:
                refs[id(c)] = refs.get(id(c), 0) + 1
            continue
        if key in size:
            continue
        if key in open_:
            raise InputError("a YAML alias refers to the collection that contains it",
                             "remove the alias (*name) or copy the values", _loc(file, node.start_mark))
        open_.add(key)
        nodes[key] = node
        stack.append((node, True))
        stack.extend((c, False) for c in _kids(node) if id(c) not in size)
    extra = size[id(root)] - len(nodes)
    if extra > limit:
        worst = max(refs, key=lambda k: (refs[k] - 1) * size[k])
        anchor = nodes[worst]
        raise InputError(f"YAML aliases expand the file by {extra:,} values, more than the limit of {limit:,}",
                         f"the value anchored here is copied by {refs[worst] - 1:,} aliases; a 'billion laughs'? "
                         "write the values out, or raise the limit with TAMP_MAX_ALIAS_NODES (at most "
                         f"{MAX_ALIAS_NODES_CAP:,})", _loc(file, anchor.start_mark))


def _kids(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for kv in node.value for n in kv]
    if isinstance(node, yaml.SequenceNode):
        return node.value
    return []
