"""PDDL's surface syntax: s-expressions with a file offset on every atom and list.

A hand-written tokenizer (one regular expression) rather than a grammar
library: PDDL's syntax is only parentheses and words, every later message
needs the line and column of the construct it is about, and a 10,000-fact
problem must read in milliseconds. PDDL is case-insensitive, so words are
lower-cased here, once.
"""

from __future__ import annotations

import bisect
import re

from tamp.errors import InputError, Location

ACTION_KEYS = frozenset({":parameters", ":precondition", ":effect", ":duration", ":condition"})
MAX_DEPTH = 100  # the reader and later stages recurse on formulas: keep far below Python's limit
SECTIONS = frozenset({":requirements", ":types", ":constants", ":predicates", ":functions", ":action",
                      ":durative-action", ":derived", ":domain", ":objects", ":init", ":goal", ":metric"})
_TOKEN = re.compile(r";[^\n]*|[()]|[^\s();]+")


class Sym(str):
    """A word of the file (lower-cased), with its offset."""

    __slots__ = ("pos",)
    pos: int


class SList(list):
    """A parenthesised list, with the offsets of its '(' and of its ')' (-1 while open)."""

    __slots__ = ("pos", "end")
    pos: int
    end: int


class Source:
    """One file's text and the line starts that turn offsets into locations."""

    def __init__(self, text: str, file: str):
        self.text, self.file = text, file
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def loc(self, pos: int) -> Location:
        line = bisect.bisect_right(self.starts, pos)
        return Location(self.file, line, pos - self.starts[line - 1] + 1)

    def error(self, msg: str, hint: str, pos: int) -> InputError:
        return InputError(msg, hint, self.loc(pos))


def parse(src: Source) -> list:
    """Every top-level expression of the file; unbalanced parentheses are located errors."""
    top: list = []
    stack: list[SList] = []
    cur: list = top
    for m in _TOKEN.finditer(src.text):
        tok = m.group()
        c = tok[0]
        if c == ";":
            continue
        if c == "(":
            lst = SList()
            lst.pos, lst.end = m.start(), -1
            cur.append(lst)
            stack.append(lst)
            cur = lst
            if len(stack) > MAX_DEPTH:
                raise src.error(f"lists nested more than {MAX_DEPTH} deep", "simplify the formula", m.start())
        elif c == ")":
            if not stack:
                raise src.error("')' without a matching '('", "remove it, or add the '(' it closes", m.start())
            stack.pop().end = m.start()
            cur = stack[-1] if stack else top
        else:
            s = Sym(tok.lower())
            s.pos = m.start()
            if s in ACTION_KEYS and len(stack) == 1 and len(cur) > 1 and isinstance(cur[-1], SList) \
                    and cur[-1][:1] in ([":action"], [":durative-action"]):
                name = f"the action '{cur[-1][1]}'" if len(cur[-1]) > 1 else "the action"
                _closed_early(src, cur[-1], name, f"'{s}'", m.start())
            if not cur and len(stack) == 1 and s in SECTIONS and len(top) > 1 and top[-2][:1] == ["define"]:
                _closed_early(src, top[-2], "'define'", f"'({s}'", cur.pos)  # '(:action' after define closed
            if s in ACTION_KEYS and len(stack) > 2 and stack[1] and stack[1][0] in (":action", ":durative-action"):
                raise src.error("this '(' is never closed", f"add ')' before '{s}' at "
                                f"{':'.join(map(str, src.loc(m.start())[1:]))}", cur.pos)  # ':effect' in a formula
            if not cur and len(stack) > 2 and s in SECTIONS:  # '(:action' inside another section
                raise src.error("this '(' is never closed",
                                f"add ')' before it: the next section '({s}' starts at "
                                f"{':'.join(map(str, src.loc(stack[-1].pos)[1:]))}", stack[1].pos)
            cur.append(s)
    if stack:
        opened = stack[-1]
        raise src.error("this '(' is never closed", f"add ')' (the file ends with {len(stack)} open)", opened.pos)
    return top


def _closed_early(src: Source, lst: SList, what: str, later: str, at: int) -> None:
    """A ')' too many: the list closed before text that belongs to it; name the ')' that did it."""
    where = ":".join(map(str, src.loc(at)[1:]))
    raise src.error(f"this ')' closes {what} early", f"{later} at {where} still belongs to it: remove one ')' "
                    "here or before", lst.end)


def find_word(text: str, word: str) -> int | None:
    """The offset of the first token equal to ``word`` (case-insensitive), outside ';' comments; for YAML text,
    where a name sits inside '[a, b]' or 'p(a)', the first whole-word match."""
    w = word.lower()
    for m in _TOKEN.finditer(text):
        if m.group().lower() == w:
            return m.start()
    m = re.search(rf"(?<![\w.#-]){re.escape(word)}(?![\w.#-])", text, re.IGNORECASE)
    return m.start() if m else None


def first_word(text: str) -> str | None:
    """The first word after comments, if a '(' comes before it: 'define' for '(define', else None."""
    seen_paren = False
    for m in _TOKEN.finditer(text):
        tok = m.group()
        if tok[0] == ";":
            continue
        if tok == "(" and not seen_paren:
            seen_paren = True
            continue
        return tok.lower() if seen_paren else None
    return None


def is_pddl(text: str, file: str = "") -> bool:
    """PDDL is recognised by content: its first word, after ';' comments, is '(define'.

    A file that cannot be YAML and looks like PDDL gone wrong (it starts with '(' or a ':keyword', or holds
    only ';' comments, or is an empty '.pddl') goes to the PDDL reader too, whose message then fits it.
    """
    if first_word(text) == "define":
        return True
    m = next((m for m in _TOKEN.finditer(text) if m.group()[0] != ";"), None)
    if m is None:
        return ";" in text or (not text.strip() and file.lower().endswith(".pddl"))
    return m.group() == "(" or m.group().startswith(":")
