"""YAML with line numbers, and no object tags.

PyYAML's composer gives every node a position; we turn the node tree into
``Y`` values that remember where they came from, so that every later error can
name the file, line and column. Only the plain YAML types are accepted: a tag
such as ``!!python/object`` is an error, not an instruction.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from tamp.errors import InputError, Location

_SAFE_TAGS = {
    "tag:yaml.org,2002:str": str,
    "tag:yaml.org,2002:int": int,
    "tag:yaml.org,2002:float": float,
    "tag:yaml.org,2002:bool": bool,
    "tag:yaml.org,2002:null": type(None),
}


@dataclass
class Y:
    """A YAML value with its location; mappings and lists hold ``Y`` values."""

    value: Any
    loc: Location
    style: str | None = None  # scalar style: None (plain), "'", '"', "|", ">"
    keys: dict[str, Location] = field(default_factory=dict)  # mapping key positions
    segments: list[tuple[int, int, int]] | None = None  # multi-line scalars: (line, column, length) per line
    in_flow: bool = False  # an item of a '[...]' list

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


def _loc(file: str, mark) -> Location:
    return Location(file, mark.line + 1, mark.column + 1)


class _Converter:
    def __init__(self, file: str, text: str = ""):
        self.file = file
        self.lines = text.splitlines()
        self.errors: list[InputError] = []
        self._constructor = yaml.SafeLoader("")

    def convert(self, node: yaml.Node) -> Y:
        loc = _loc(self.file, node.start_mark)
        if isinstance(node, yaml.MappingNode):
            if node.tag != "tag:yaml.org,2002:map":
                self._tag_error(node, loc)
            out: dict[str, Y] = {}
            keys: dict[str, Location] = {}
            for knode, vnode in node.value:
                kloc = _loc(self.file, knode.start_mark)
                if knode.tag == "tag:yaml.org,2002:merge":
                    self.errors.append(InputError("YAML merge keys ('<<') are not supported", "write the keys out", kloc))
                    continue
                if not isinstance(knode, yaml.ScalarNode):
                    self.errors.append(InputError("a mapping key must be a plain name", "", kloc))
                    continue
                key = str(knode.value)
                if key in out:
                    self.errors.append(InputError(f"duplicate key '{key}'",
                                                  f"first given at line {keys[key].line}", kloc))
                    continue
                keys[key] = kloc
                out[key] = self.convert(vnode)
            return Y(out, loc, keys=keys)
        if isinstance(node, yaml.SequenceNode):
            if node.tag != "tag:yaml.org,2002:seq":
                self._tag_error(node, loc)
            items = [self.convert(n) for n in node.value]
            for item in items:
                item.in_flow = bool(node.flow_style)
            return Y(items, loc)
        if node.tag not in _SAFE_TAGS:
            self._tag_error(node, loc)
            return Y(str(node.value), loc, node.style)
        try:
            value = self._constructor.construct_object(node)
        except yaml.YAMLError:  # e.g. a malformed timestamp-like scalar
            value = str(node.value)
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

    def _tag_error(self, node: yaml.Node, loc: Location) -> None:
        self.errors.append(InputError(f"YAML tag '{node.tag}' is not allowed",
                                      "puzzle files are plain data: remove the tag", loc))


def read_yaml(path: str | Path) -> tuple[Y, list[InputError]]:
    """Read one YAML document: the value and the errors found (tags, duplicate keys).

    A syntax error raises InputError: nothing after it can be trusted.
    """
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("no such file", "check the path", Location(file)) from None
    except IsADirectoryError:
        raise InputError("is a directory, not a file", "give the path of a .yaml file", Location(file)) from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"cannot read file: {e.__class__.__name__}", "is it a UTF-8 text file?",
                         Location(file)) from None
    return parse_yaml(text, file)


def parse_yaml(text: str, file: str) -> tuple[Y, list[InputError]]:
    """Parse YAML text (see ``read_yaml``)."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        loc = _loc(file, mark) if mark else Location(file)
        problem = (e.problem or "syntax error").strip()
        context = f"{e.context}" if e.context else "check the indentation and quoting"
        if "mapping values are not allowed" in problem:
            context = ("a ': ' inside a value starts a mapping: quote the expression, or write it as a '>' block; "
                       "or a key is indented more than the keys beside it")
        elif "expected <block end>" in problem:
            context = "check the indentation: the keys of one mapping must line up"
        if "flow" in context:
            context += "; inside [...] YAML splits at every comma and '?' starts a key: " \
                       "write one '- item' line per expression, or quote each item"
        raise InputError(f"YAML syntax error: {problem}", context, loc) from None
    except yaml.reader.ReaderError as e:
        before = text[: e.position]
        loc = Location(file, before.count("\n") + 1, e.position - (before.rfind("\n") + 1) + 1)
        raise InputError(f"the character {chr(e.character)!r} is not allowed in YAML",
                         "remove it; puzzle files are plain UTF-8 text", loc) from None
    except yaml.YAMLError as e:
        raise InputError(f"YAML error: {e}", "", Location(file)) from None
    except RecursionError:
        raise InputError("the YAML is nested too deeply", "puzzle files need only a few levels",
                         Location(file)) from None
    if node is None:
        raise InputError("the file is empty", "expected a YAML mapping", Location(file, 1, 1))
    conv = _Converter(file, text)
    try:
        return conv.convert(node), conv.errors
    except RecursionError:
        raise InputError("the YAML is nested too deeply", "puzzle files need only a few levels",
                         Location(file)) from None
