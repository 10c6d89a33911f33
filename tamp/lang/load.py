"""YAML domain and problem files -> checked model.

All checks on user input live here. Each reader collects every error it can
find in a file and raises them together as an ``ErrorList``; later stages
can then trust the model.
"""

from __future__ import annotations

import dataclasses
import logging
import re
import time

from pathlib import Path

from tamp.errors import ErrorList, InputError, Location
from tamp.lang import expr as E
from tamp.words import plural
from tamp.lang.check import Resolver, closest, for_command, located_reporter, located_warner, order_hint, suggest
from tamp.lang.symmetry import symmetric_in
from tamp.lang.model import (
    INT_TYPE,
    ROOT_TYPE,
    LOCATED_VALUE,
    LazyLocations,
    SKILL_NAMES,
    Action,
    Constraint,
    Domain,
    Parameter,
    Problem,
    Signature,
    SkillCall,
    show_int,
)
from tamp.lang.yamlio import DuplicateKey, TagError, Y, parse_yaml, paused_gc, read_text
from tamp.pddl.sexp import is_pddl

DOMAIN_KEYS = {"domain", "description", "types", "constants", "predicates", "functions", "numbers",
               "actions", "constraints"}
ACTION_KEYS = {"parameters", "precondition", "effect", "cost", "skill", "description", "distinct", "unordered"}
_log = logging.getLogger("tamp.lang")
_NAME = r"[A-Za-z_][A-Za-z0-9_]*(?:-[A-Za-z0-9_]+)*"
NUMBER_LIMIT = 2**62  # tamp.task.vec.SAFE_LIMIT (a test keeps them equal): a number beyond it overflows any use
VALUE_LIMIT = 2**31 - 1  # tamp.task.vec.VALUE_LIMIT (a test keeps them equal): the range of a numeric state variable
PROBLEM_KEYS = {"problem", "domain", "description", "objects", "numbers", "init", "goal", "scene"}


class _Reader:
    """Shared helpers: typed access to Y values with error collection."""

    def __init__(self, file: str):
        self.file = file
        self.errors: list[InputError] = []
        self.types_broken = False  # after a malformed 'types', unknown types are not reported again
        self.refused: set[str] = set()  # object names refused where declared: their uses are not reported again
        # a declared name refused for a look-alike letter ('b\u0430nk') -> the ASCII twin declared in its place:
        # its uses written with the same letter are read as the twin, the one error said at the declaration
        self.look_alikes: dict[str, str] = {}

    def err(self, msg: str, hint: str, loc: Location) -> None:
        self.errors.append(InputError(msg, hint, loc))

    def keys(self, y: Y, allowed: set[str], required: tuple[str, ...], what: str) -> None:
        """Report unknown and missing keys; read a misspelt key as the one it is closest to.

        The file is refused either way; reading ``predicate:`` as ``predicates:``
        (when there is none) spares the user a follow-on error for every use of
        what it declares.
        """
        misspelt: set[str] = set()  # a required field written under a near name: one error, not two
        for k, kloc in list(y.keys.items()):
            if k not in allowed and _comma_fragment(k, y.value[k]):
                continue  # 'l)' of '{effect: at(w, l)}': the first half's error says why
            if k not in allowed:
                close = closest(k, allowed)
                if close is not None and close not in y.value:
                    misspelt.add(close)
                    y.value[close] = y.value[k]  # error recovery: the rest is checked against what was meant
                hint = suggest(k, allowed, limit=len(allowed), look_alike=False)  # the letter is named below
                odd = next((ch for ch in k if not ch.isascii()), None)
                if odd is not None:  # 'prеcondition' with a Cyrillic 'е' shows as the key it is not
                    hint += (("" if hint.endswith("?") else ";")
                             + f" its {E._char(odd)} is a look-alike from another alphabet: retype it")
                self.err(f"unknown key '{k}' in {what}", hint, kloc)
        for k in required:
            if k not in y.value and k not in misspelt:
                self.err(f"missing field '{k}' in {what}", f"add '{k}: ...'", y.loc)

    def mapping(self, y: Y | None, what: str, allow_none: bool = True) -> dict[str, Y]:
        if y is None or (allow_none and y.value is None):
            return {}
        if not y.is_map:
            self.err(f"{what} must be a mapping", f"got {_describe(y)}; write 'name: value' lines", y.loc)
            return {}
        return y.value

    def seq(self, y: Y | None, what: str, allow_scalar: bool = False) -> list[Y]:
        if y is None or y.value is None:
            return []
        if y.is_list:
            return y.value
        if allow_scalar and y.is_scalar:
            return [y]
        hint = _colon_hint(y) or f"got {_describe(y)}; write one '- item' line per entry"
        self.err(f"{what} must be a list", hint, y.loc)
        return []

    def name(self, y: Y, what: str, twin: bool = False) -> str | None:
        """The name ``y`` holds, or None (an error said). With ``twin``, a name refused for a look-alike letter
        ('b\u0430nk', a Cyrillic '\u0430') leaves the ASCII name it looks like in ``last_twin``: the caller declares
        that name instead, so that its uses, written in ASCII, are not reported one by one (the hint says so)."""
        self.last_twin = None
        if not isinstance(y.value, str) or not y.value.strip():
            self.err(f"{what} must be a name", f"got {_describe(y)}{_bool_hint(y)}", y.loc)
            return None
        n = y.value.strip()
        if n in E.KEYWORDS:
            self.err(f"'{n}' is a keyword and cannot be used as {what}", "choose another name", y.loc)
            return None
        if not E.is_plain_name(n):  # exactly the grammar's NAME token: '(wolf)' parses as a name but is not one
            odd = next((c for c in n if not c.isascii()), None)
            if odd is not None:  # 'wоlf' with a Cyrillic 'о': say which letter, as expressions do
                if not twin and n in self.look_alikes:  # a use spelt as a declaration refused for it: said there
                    return self.look_alikes[n]
                plain = E.ascii_twin(n)
                self.last_twin = plain if twin else None
                if self.last_twin is not None:
                    self.look_alikes.setdefault(n, self.last_twin)
                self.err(f"'{n}' is not a valid {what}: it has the character {E._char(odd)}",
                         _twin_hint(self.last_twin) if self.last_twin else f"names are ASCII: write '{plain}'"
                         if plain else E._char_hint(odd) or "names are ASCII", y.loc)
                return None
            self.err(f"'{n}' is not a valid {what}", "use letters, digits, '_' and inner '-'", y.loc)
            return None
        return n

    def key_name(self, n: str, loc: Location, what: str, twin: bool = False) -> bool:
        """Check a name given as a mapping key (types, predicates, actions, ...); ``twin`` as in ``name``."""
        return self.name(Y(n, loc), what, twin) is not None

    def name_list(self, y: Y | None, what: str, refused: set[str] | None = None,
                  twins: list[tuple[str, Y]] | None = None) -> list[tuple[str, Y]]:
        """The valid names of a list; the text of each refused one goes into ``refused`` where given, and the
        ASCII twin of each refused for a look-alike letter into ``twins`` (see ``name``) where given."""
        out = []
        for item in self.seq(y, f"the {what} list", allow_scalar=True):
            n = self.name(item, what, twins is not None)
            if n is not None:
                out.append((n, item))
                continue
            if refused is not None and isinstance(item.value, str) and item.value.strip():
                refused.add(item.value.strip())
            if twins is not None and self.last_twin is not None:
                twins.append((self.last_twin, item))
        return out

    last_twin: str | None = None

    def mentions_refused(self, item: Y) -> bool:
        """Whether an entry uses an object refused where it was declared as an argument: that one error is its
        cause, and the entry's own errors (a keyword where a name belongs, '-wolf' read as a negation) would only
        repeat it.

        Only an object's place counts: an object named like a predicate leaves the entries that call that
        predicate (``at(q)``) to be checked, or their own mistakes would be hidden behind the name's error.
        """
        if not self.refused or not isinstance(item.value, str):
            return False
        if self._refused_pattern is None or self._refused_pattern[0] != self.refused:
            names = "|".join(re.escape(n) for n in sorted(self.refused, key=len, reverse=True))
            self._refused_pattern = (set(self.refused), re.compile(rf"(?<![\w?-])(?:{names})(?![\w-])"))
        text = item.value
        for m in self._refused_pattern[1].finditer(text):
            after, before = text[m.end():].lstrip(), text[:m.start()].rstrip()
            if after.startswith("("):  # a call: the predicate or function of that name, not the object
                continue
            in_args = before.endswith(("(", ",", "=")) or after.startswith((",", ")", "=", "!"))
            if m.group() in self.bare and not in_args:
                continue  # a nullary predicate or function written bare ('lit', 'battery = 2') is not the object
            return True
        return False

    _refused_pattern: tuple[set[str], re.Pattern] | None = None
    bare: frozenset[str] = frozenset()  # nullary predicates and functions: usable without '()'

    def expression(self, y: Y, kind: str) -> E.Expr | None:
        """Parse a scalar as an expression of ``kind``; ints are accepted as terms.

        A piece of an expression that YAML cut at a comma (see yamlio._mark_flow) is refused without a second
        error: the first piece's error says why."""
        if y.in_flow == "[+" and isinstance(y.value, str):
            return None
        if isinstance(y.value, bool) or y.value is None or not isinstance(y.value, (str, int)):
            self.err(f"expected {kind} text", _colon_hint(y) or f"got {_describe(y)}{_bool_hint(y)}", y.loc)
            return None
        if isinstance(y.value, int):
            if kind == "term":
                return E.Int(y.value)
            self.err(f"expected {kind} text, got the number {show_int(y.value)}", "", y.loc)
            return None
        try:
            return E.parse(self.ascii_uses(y.value), kind)
        except E.ExprSyntaxError as e:
            hint = e.hint
            cut = y.style not in ("'", '"') and y.value.count("(") != y.value.count(")")  # quoted: YAML cut nothing
            if cut and y.in_flow.startswith("["):
                hint = "YAML splits a '[a, b]' list at every comma: write one '- item' line per expression"
            elif cut and y.in_flow.startswith("{"):
                hint = "YAML splits a '{a: b, c: d}' mapping at every comma: write one 'key: value' line per " \
                       "entry, or quote the value"
            elif _looks_like_pddl(y.value):
                hint = "tamp expressions are infix: 'a and not b', 'f(?x) < 3', 'p(?x, ?y)', not PDDL's prefix form"
            elif _continued_item(y, e.offset):
                hint = "this '- ' line is indented deeper than the item above, so YAML read it as that item's " \
                       "next line: indent the '- ' lines of a list alike"
            self.err(e.message, hint, y.offset_loc(e.offset))
            return None

    def ascii_uses(self, text: str) -> str:
        """``text`` with each name refused for a look-alike letter where declared, and written so here too, read as
        the ASCII twin declared in its place (the same length: every offset stays): said once, at the declaration."""
        if not self.look_alikes or text.isascii():
            return text
        names = "|".join(re.escape(n) for n in sorted(self.look_alikes, key=len, reverse=True))
        return re.sub(rf"(?<![\w-])(?:{names})(?![\w-])", lambda m: self.look_alikes[m.group()], text)

    def resolver(self, y: Y, domain_like: dict, objects: dict[str, str], where: str = "") -> Resolver:
        """A resolver reporting at ``y``; ``where`` ('a constraint', 'the goal') names a place without parameters,
        where a variable can only be bound with exists/forall."""
        binds = f"{where} has no parameters: bind it with exists or forall" if where else \
            "declare it as an action parameter or with exists/forall"
        return Resolver(domain_like["types"], domain_like["predicates"], domain_like["functions"],
                        domain_like["numbers"], objects, located_reporter(self.errors, y.offset_loc),
                        self.types_broken, located_warner(y.offset_loc), binds)

    def objects(self, y: Y | None, types: dict, what: str, into: dict[str, str],
                locs: dict[str, Location]) -> None:
        """Read ``type: [names]`` into ``into`` (object -> type)."""
        if y is not None and y.is_list:  # '[a, b]' without the types: the mapping error, then its names declared
            self.mapping(y, what)  # with no type, so that their uses raise nothing more ('unknown name' twice each)
            for item in y.value:
                if item.is_scalar and isinstance(item.value, str) and item.value.strip() not in into:
                    into[item.value.strip()], locs[item.value.strip()] = None, item.loc
            return
        entries = [(tname, items, y.keys[tname], False) for tname, items in self.mapping(y, what).items()]
        entries += [(d.key, d.value, d.location, True) for d in self.errors  # 'bank:' twice: declare both lists
                    if isinstance(d, DuplicateKey) and d.mapping is y]
        for tname, items, tloc, again in entries:
            tname = self.look_alikes.get(tname, tname)  # a type refused for a look-alike, spelt so: said there
            if tname not in types and tname != ROOT_TYPE:
                swapped = items is not None and items.is_scalar and isinstance(items.value, str) \
                    and (items.value in types or items.value == ROOT_TYPE)
                if swapped:  # 'a: block' written object-first: declare it as meant, so its uses raise nothing
                    self.err(f"'{tname}: {items.value}' in {what} declares objects of a type '{tname}'",
                             f"write the type first, its objects in a list: '{items.value}: [{tname}]'", tloc)
                    if tname not in into:
                        into[tname], locs[tname] = items.value, tloc
                    continue
                if not self.types_broken:
                    self.err(f"unknown type '{tname}' in {what}", suggest(tname, types), tloc)
                tname = None  # still declare the objects, so that their uses raise no further errors
            twins: list[tuple[str, Y]] = []
            for n, item in self.name_list(items, "object name", self.refused, twins):
                if again and n in into:  # under a key given twice (reported): declared quietly, no new error
                    continue
                if n in into:
                    prev = locs[n]
                    self.err(f"duplicate object '{n}'", f"first declared at {prev}", item.loc)
                    if into[n] != tname:  # under two types: which one is meant is unknown, so its uses are not
                        into[n] = None  # checked against either (reported once, here, not at every fact)
                    continue
                into[n] = tname
                locs[n] = item.loc
            for n, item in twins:  # 'lеft' refused: 'left' declared in its place, its uses checked as usual
                if n not in into:
                    into[n], locs[n] = tname, item.loc

    def finish(self) -> None:
        tags = [e for e in self.errors if isinstance(e, TagError)]
        if tags:  # what a refused tag's value would have meant is no second error
            self.errors = [e for e in self.errors if e in tags or not any(t.covers(e.location) for t in tags)]
        if self.errors:
            self.errors.sort(key=lambda e: (e.location.line, e.location.col) if e.location else (0, 0))
            raise ErrorList(self.errors)


def _twin_hint(twin: str, prefix: str = "") -> str:
    """The hint for a declared name refused for a look-alike letter, declared as its ASCII twin instead."""
    return f"names are ASCII: write '{twin}'; its uses, written '{prefix}{twin}', are not reported one by one"


def _untyped_object(e: E.Expr, objects: dict[str, str]) -> bool:
    """Whether ``e`` names an object declared under an unknown type (reported once, where declared)."""
    return any(isinstance(x, E.Name) and x.name in objects and objects[x.name] is None for x in E.walk(e))


def _bare(e: E.Expr) -> str:
    """An expression's text without the outer parentheses that unparse puts around arithmetic."""
    text = E.unparse(e)
    return text[1:-1] if isinstance(e, E.Arith) else text


_UNSUPPORTED_EFFECTS = {
    "when": "a conditional effect is written as a block, not as 'when ...' text",
    "forall": "an effect-level 'forall' is written as a block, not as 'forall ...' text",
}


def _unsupported_effect(y: Y) -> tuple[str, str] | None:
    """A block effect written as text ('when p(?x): q(?x)', 'forall ?y - item: ...'), recognised by its first
    word: the message names it and the hint shows the block, built from the user's own text where it splits
    at ': ' (the docs' block list under 'then:', never a 'then: [...]' flow list, which '?' and commas break)."""
    if y.is_map and len(y.value) == 1:  # 'when p: q' unquoted is a mapping
        head, body = next(iter(y.value.items()))
        body = body.value if isinstance(body.value, str) else "EFFECT"
    elif isinstance(y.value, str):
        head, _, body = y.value.partition(": ")
    else:
        return None
    if not isinstance(head, str):
        return None
    word = head.strip().split("(")[0].split(" ")[0]
    if word not in _UNSUPPORTED_EFFECTS:
        return None
    nested = _nested_effect(head, body)
    if nested is not None:
        return nested
    rest = head.strip()[len(word):].strip() or ("COND" if word == "when" else "?x - TYPE")
    body = body.strip() or "EFFECT"
    cond = ", with 'when: COND' beside 'forall:' if it is conditional" if word == "forall" else ""
    return (_UNSUPPORTED_EFFECTS[word],
            f"write the block '- {word}: {rest}', then 'then:' on the next line and below it one '- {body}' line "
            f"per effect{cond}; 'then:' takes a block list, not 'then: [...]', which '?' and commas break; "
            "see docs/language.md, 'Conditional effects'")


def _nested_effect(head: str, body: str) -> tuple[str, str] | None:
    """'forall ?y - item: when at(?y, ?p): at(?y, ?q)' and the like, block words inside block words: the one block
    with both keys (or the variables, or the conditions, together), which the docs show; None for one word alone."""
    words: list[str] = []
    variables: list[str] = []
    conditions: list[str] = []
    text = f"{head}: {body}" if body.strip() else head
    while True:
        first, sep, rest = text.partition(": ")
        word = first.strip().split("(")[0].split(" ")[0]
        if word not in _UNSUPPORTED_EFFECTS:
            break  # 'text' is the effect
        words.append(word)
        (variables if word == "forall" else conditions).append(first.strip()[len(word):].strip())
        text = rest if sep else ""
    if len(words) < 2:
        return None
    keys = []
    if variables:
        keys.append(f"'- forall: {', '.join(v or '?x - TYPE' for v in variables)}'")
    if conditions:
        def group(c: str) -> str:
            return f"({c})" if len(conditions) > 1 and any(op in c for op in (" or ", " implies ", ": ")) else c
        keys.append(f"'{'' if variables else '- '}when: {' and '.join(group(c) or 'COND' for c in conditions)}'")
    what = "a conditional effect-level 'forall'" if variables and conditions else \
        "an effect-level 'forall' over several variables" if variables else "a conditional effect of several conditions"
    return (f"{what} is written as one block, not as nested '{' ... '.join(words)} ...' text",
            f"write the block {' with '.join(keys)}{' below it' if len(keys) > 1 else ''}, then 'then:' on the next "
            f"line and below it one '- {text.strip() or 'EFFECT'}' line per effect; 'then:' takes a block list, not "
            "'then: [...]', which '?' and commas break; see docs/language.md, 'Conditional effects'")


def _not_a_puzzle(y: Y, kind: str, keys: set[str]) -> tuple[str, str]:
    """The one error for a file that is YAML but not a puzzle (a scalar, a list, a mapping of other keys):
    the keys it lacks, not one 'unknown key' line per key it has."""
    if y.is_map:
        shown = ", ".join(sorted(map(str, y.value))[:5]) + (", ..." if len(y.value) > 5 else "")
        what = f"a mapping of other keys ({shown})"
    else:
        what = _describe(y)
    return (f"this does not look like a tamp {kind} file: its top level is {what}, not a mapping with "
            f"'{kind}:'", f"a {kind} file starts with '{kind}: NAME', its keys among {', '.join(sorted(keys))}; "
            "is this the right file?")


def _refuse_solution(reader: "_Reader", y: Y, kind: str) -> None:
    """A saved solution (``tamp run --out``'s JSON, which has 'domain' and 'problem' keys too) given as a puzzle
    file: one error that says what it is, not one line per key it has."""
    fmt = y.value.get("format") if y.is_map else None
    if fmt is not None and isinstance(fmt.value, str) and fmt.value.startswith("tamp-solution"):
        reader.err(f"this is a tamp solution file ({fmt.value}), given where the {kind} belongs",
                   "a solution (what 'tamp run --out FILE' writes) comes after the two puzzle files: "
                   "tamp check DOMAIN PROBLEM SOLUTION", y.keys["format"])
        reader.finish()


_PUZZLE_LINE = re.compile(r"^(?:domain|problem)\s*:", re.M)


def _parse_puzzle(text: str, file: str, kind: str) -> tuple[Y, list[InputError]]:
    """``parse_yaml``, but a file YAML cannot read that has no top-level 'domain:' or 'problem:' line before the
    error (a README given as the problem) is said not to look like a puzzle file, the YAML error kept as the
    detail."""
    try:
        return parse_yaml(text, file)
    except InputError as e:
        prefix = "YAML syntax error: "
        line = e.location.line if e.location is not None else 0
        if not e.message.startswith(prefix) or line <= 0 or _PUZZLE_LINE.search("\n".join(text.split("\n", line)[:line])):
            raise  # a puzzle file with a mistake: 'domain:' or 'problem:' before the error line
        raise InputError(f"this does not look like a tamp {kind} file: YAML cannot read it "
                         f"({e.message[len(prefix):]}) and no '{kind}:' line comes before",
                         f"a {kind} file is YAML starting with '{kind}: NAME', or PDDL; is this the right file?",
                         e.location) from None


def _comma_fragment(key: str, value: Y) -> bool:
    """Whether a key of a '{...}' mapping is the tail of a value YAML cut at a comma ('l)' of 'at(w, l)')."""
    return value.in_flow == "{+" and value.value is None


def _colon_hint(y: Y) -> str | None:
    """A mapping where an expression was expected is usually a ': ' inside the expression."""
    if y.is_map and len(y.value) == 1:
        key = next(iter(y.value))
        if "?" in key or key.split(" ")[0] in ("exists", "forall", "forbid", "always"):
            return (f"YAML read '{key}: ...' as a mapping because of the ': ': quote the whole expression, "
                    "or write it as a '>' block")
    return None


def _looks_like_pddl(text: str) -> bool:
    t = text.strip()
    return (t.startswith("(") and t[1:].lstrip().split(" ")[0] in ("and", "or", "not", "<", ">", "=", "<=", ">=",
                                                                  "exists", "forall", "increase", "decrease")) \
        or any(op in t for op in ("&&", "||", "!(", "! "))


def _bool_hint(y: Y) -> str:
    """YAML 1.1 reads a bare true, false, yes, no, on or off as a boolean: the word written is gone, so say
    how to keep it (a formula 'true', an object named 'on')."""
    if isinstance(y.value, bool):
        return "; YAML reads a bare true, false, yes, no, on or off as a boolean: quote the word, e.g. 'true'"
    return ""


def _zero_hint(y: Y) -> str:
    """YAML 1.1 reads a number with a leading zero as octal, and one with an 8 or 9 in it ('09', '008') as text:
    say so, and the number meant, where a number was expected (the expressions read '09' as 9)."""
    v = y.value
    if y.style is None and isinstance(v, str) and re.fullmatch(r"[+-]?0[0-9_]+", v) and re.search(r"[89]", v):
        return (f"; YAML 1.1 reads a leading zero as octal, and '{v}', which has an 8 or a 9, as text: write "
                f"{int(v.replace('_', ''))}, no leading zero")
    return ""


def _describe(y: Y) -> str:
    v = y.value
    if y.is_map:
        return "a mapping"
    if y.is_list:
        return "a list"
    if v is None:
        return "nothing"
    if isinstance(v, bool):
        return f"the boolean {str(v).lower()}"
    if isinstance(v, int):
        return f"the number {show_int(v)}"  # a 2,000-digit one is not echoed whole
    if isinstance(v, float):
        return f"the number {v}"
    return f"'{v}'"


# ------------------------------------------------------------------ domain


class _DomainReader(_Reader):
    def unknown_type(self, msg: str, hint: str, loc: Location) -> None:
        if not self.types_broken:
            self.err(msg, hint, loc)

    def read(self, y: Y) -> Domain:
        _refuse_solution(self, y, "domain")
        if not y.is_map or not set(y.value) & DOMAIN_KEYS:
            self.err(*_not_a_puzzle(y, "domain", DOMAIN_KEYS), y.loc)
            self.finish()
        if "problem" in y.value and not set(y.value) & (DOMAIN_KEYS - {"domain", "description", "numbers"}):
            self.err("this is a problem file (it has 'problem:'), given where the domain belongs",
                     order_hint("give the domain first"), y.keys["problem"])
            self.finish()
        self.keys(y, DOMAIN_KEYS, ("domain",), "the domain")
        name = self.name(y.get("domain"), "domain name") if y.get("domain") else "unnamed"
        types = self.types(y.get("types"))
        constants: dict[str, str] = {}
        self.objects(y.get("constants"), types, "constants", constants, {})
        predicates = self.signatures(y.get("predicates"), types, "predicate")
        functions = self.signatures(y.get("functions"), types, "function")
        for n in set(predicates) & set(functions):
            self.err(f"'{n}' is declared both as a predicate and as a function", "rename one",
                     functions[n].loc)
        numbers = self.numbers(y.get("numbers"))
        ny = y.get("numbers")
        for n in sorted(set(numbers) & set(constants)):
            loc = ny.keys.get(n, ny.loc) if ny is not None else y.loc
            self.err(f"'{n}' is both a number and a constant", "rename one", loc)
        for n in sorted((set(predicates) | set(functions)) & set(constants)):
            self.err(f"the constant '{n}' has the name of a predicate or function", "rename one",
                     (predicates.get(n) or functions[n]).loc)
        sig = {"types": types, "predicates": predicates, "functions": functions, "numbers": numbers}
        actions = {}
        ymap = self.mapping(y.get("actions"), "actions")
        for aname, ay in ymap.items():
            if not self.key_name(aname, y.get("actions").keys[aname], "action name"):
                continue
            a = self.action(aname, ay, y.get("actions").keys[aname], sig, constants)
            if a is not None:
                actions[aname] = a
        constraints = {}
        cy = y.get("constraints")
        for cname, c in self.mapping(cy, "constraints").items():
            odd = next((ch for ch in cname if not ch.isascii()), None)
            if odd is not None:  # 'unаttended-meal' with a Cyrillic 'а': names are ASCII, as every other name
                self.err(f"'{cname}' is not a valid constraint name: it has the character {E._char(odd)}",
                         E._char_hint(odd) or "names are ASCII", cy.keys[cname])
                continue
            parsed = self.expression(c, "constraint")
            if parsed is None:
                continue
            res = self.resolver(c, sig, constants, "a constraint")
            formula = res.formula(parsed.formula, {})
            if res.ok:
                constraints[cname] = Constraint(cname, E.ConstraintExpr(parsed.mode, formula, pos=parsed.pos),
                                                cy.keys[cname])
        self.finish()
        return Domain(name or "unnamed", types, constants, predicates, functions, numbers, actions,
                      constraints, self.file)

    def types(self, y: Y | None) -> dict[str, str | None]:
        types: dict[str, str | None] = {ROOT_TYPE: None}
        if y is None or y.value is None:
            return types
        if y.is_scalar and not isinstance(y.value, str):
            self.err("types must be a list of names or a mapping from type to parent type",
                     f"got {_describe(y)}; write 'types: [item, bank]'", y.loc)
            self.types_broken = True
            return types
        if not y.is_map:
            twins: list[tuple[str, Y]] = []
            for n, item in self.name_list(y, "type name", twins=twins):
                if n in types and n != ROOT_TYPE:
                    self.err(f"duplicate type '{n}'", "", item.loc)
                if n == INT_TYPE:
                    self.err("'int' is built in and cannot be declared", "use a range such as 0..capacity", item.loc)
                    continue
                if n != ROOT_TYPE:
                    types[n] = ROOT_TYPE
            for n, _ in twins:  # 'bаnk' refused: 'bank' declared in its place, so that its uses raise nothing more
                if n not in types and n != INT_TYPE:
                    types[n] = ROOT_TYPE
            return types
        declared = self.mapping(y, "types")
        origin: dict[str, str] = {}  # the ASCII twin declared for a type refused for a look-alike -> its key
        for n, parent in declared.items():
            if n == INT_TYPE:
                self.err("'int' is built in and cannot be declared", "use a range such as 0..capacity", y.keys[n])
                continue
            if not self.key_name(n, y.keys[n], "type name", twin=True):
                if self.last_twin is None or self.last_twin in declared or self.last_twin == INT_TYPE:
                    continue
                origin[self.last_twin] = n
                n = self.last_twin
            p = ROOT_TYPE if parent.value is None else self.name(parent, "parent type")
            if n != ROOT_TYPE:
                types[n] = p or ROOT_TYPE
        for n, p in list(types.items()):
            if p is not None and p not in types:
                self.err(f"unknown parent type '{p}' of '{n}'", suggest(p, [t for t in types if t != n]),
                         declared[origin.get(n, n)].loc)
                types[n] = ROOT_TYPE
        for n in list(types):  # cycles: report each once, naming the types on it
            path, t = [], n
            while t is not None and t not in path:
                path.append(t)
                t = types.get(t)
            if t is not None:
                cycle = path[path.index(t):]
                self.err(f"the types {' -> '.join(cycle + [t])} form a cycle", "types must form a tree",
                         declared[origin.get(t, t)].loc)
                types[t] = ROOT_TYPE
        return types

    def signatures(self, y: Y | None, types, what: str) -> dict[str, Signature]:
        out = {}
        for n, args in self.mapping(y, f"{what}s").items():
            loc = y.keys[n]
            if n in E.KEYWORDS or n in E.BUILTINS:
                self.err(f"'{n}' is reserved and cannot name a {what}", "choose another name", loc)
                continue
            if not self.key_name(n, loc, f"{what} name", twin=True):
                if self.last_twin is None or self.last_twin in y.value or self.last_twin in E.KEYWORDS:
                    continue
                n = self.last_twin  # declared in its place: its uses raise nothing more
            arg_types = []
            for item in self.seq(args, "the argument type list", allow_scalar=True):
                tname = self.name(item, "argument type")
                if tname is None:  # reported: the argument is kept, so that its uses raise no 'wrong arity'
                    arg_types.append(ROOT_TYPE)
                    continue
                if tname not in types and tname != INT_TYPE:
                    self.unknown_type(f"unknown type '{tname}' in {what} '{n}'",
                                      suggest(tname, list(types) + [INT_TYPE]), item.loc)
                    tname = ROOT_TYPE
                arg_types.append(tname)
            out[n] = Signature(n, tuple(arg_types), loc)
        return out

    def numbers(self, y: Y | None) -> dict[str, int | None]:
        if y is None or y.value is None:
            return {}
        if y.is_list:
            return {n: None for n, _ in self.name_list(y, "number name")}
        out: dict[str, int | None] = {}
        for n, v in self.mapping(y, "numbers").items():
            if not self.key_name(n, y.keys[n], "number name", twin=True):
                if self.last_twin is None or self.last_twin in y.value:
                    continue
                n = self.last_twin  # declared in its place: its uses raise nothing more
            if v.value is not None and (not isinstance(v.value, int) or isinstance(v.value, bool)):
                self.err(f"the default of number '{n}' must be an integer", f"got {_describe(v)}{_zero_hint(v)}",
                         v.loc)
                out[n] = None  # still declared (the file is refused): its uses raise nothing more
                continue
            if v.value is not None and abs(v.value) > NUMBER_LIMIT:
                self.err(f"the default of number '{n}' is {show_int(v.value)}, beyond +-2**62 ({NUMBER_LIMIT:,})",
                         "the graph builder computes in 64-bit integers: give a smaller value", v.loc)
            out[n] = v.value  # still declared and set (the file is refused): its uses raise nothing more
        return out

    def action(self, name: str, y: Y, loc: Location, sig: dict, constants: dict) -> Action | None:
        if not y.is_map:
            self.err(f"action '{name}' must be a mapping", "give parameters, precondition, effect", y.loc)
            return None
        n_errors = len(self.errors)
        self.keys(y, ACTION_KEYS, ("effect",), f"action '{name}'")
        scope: dict[str, str | E.TypeRange] = {}
        params = []
        py = y.get("parameters")
        for pname, ptype in self.mapping(py, f"the parameters of '{name}'").items():
            pn = pname[1:] if pname.startswith("?") else pname
            if not E.is_plain_name(pn):  # 'frоm' with a Cyrillic 'о', 'fr!m': the declaration is the cause
                odd = next((c for c in pn if not c.isascii()), None)
                twin = E.ascii_twin(pn) if odd else None
                twin = twin if twin is not None and twin not in {k.lstrip("?") for k in py.value} else None
                self.err(f"parameter '{pname}' of '{name}' is not a valid name"
                         + (f": it has the character {E._char(odd)}" if odd else ""),
                         _twin_hint(twin, "?") if twin else
                         (E._char_hint(odd) if odd else None) or "use letters, digits, '_' and inner '-'",
                         py.keys[pname])
                if twin:
                    self.look_alikes.setdefault(pn, twin)
                pn = twin or pn  # bound under the name its uses are written with: no 'unbound variable' for each
            if not isinstance(ptype.value, str):
                self.err(f"parameter '{pname}' of '{name}' needs a type", "write 'x: item' or 'm: 0..capacity'",
                         ptype.loc)
                scope[pn] = None  # bound, of unknown type: no cascade of 'unbound variable'
                continue
            if ".." in ptype.value:
                r = self.expression(ptype, "range")
                if r is None:
                    scope[pn] = None
                    continue
                if not self.static_range(r, ptype, pname, {k.lstrip("?") for k in py.value}, sig):
                    scope[pn] = None
                    continue
                t: str | E.TypeRange = self.resolver(ptype, sig, constants).type_range(r, {})
            else:
                t = ptype.value.strip()
                t = self.look_alikes.get(t, t)  # a type refused for a look-alike, spelt so: said where declared
                if t == INT_TYPE:
                    self.err(f"parameter '{pname}' of '{name}' needs a range, not 'int'",
                             "integer parameters range over a finite interval such as 0..capacity", ptype.loc)
                    t = None
                elif t not in sig["types"]:
                    self.unknown_type(f"unknown type '{t}' for parameter '{pname}'", suggest(t, sig["types"]),
                                      ptype.loc)
                    t = None  # keep the parameter bound: no cascade of 'unbound variable'
            if pn in scope:
                self.err(f"duplicate parameter '{pname}' of '{name}'", "give each parameter its own name", ptype.loc)
            scope[pn] = t
            params.append(Parameter(pn, t or ROOT_TYPE))
        pre_parts = []
        for item in self.seq(y.get("precondition"), "a precondition", allow_scalar=True):
            parsed = self.expression(item, "formula")
            if parsed is not None:
                pre_parts.append(self.resolver(item, sig, constants).formula(parsed, scope))
        precondition = pre_parts[0] if len(pre_parts) == 1 else E.And(tuple(pre_parts)) if pre_parts \
            else E.BoolConst(True)
        effects = []
        for item in self.seq(y.get("effect"), "an effect", allow_scalar=True):
            effects.extend(self.effects(item, sig, constants, scope))
        cost: E.Expr = E.Int(1)
        cy = y.get("cost")
        if cy is not None:
            if isinstance(cy.value, float) and not isinstance(cy.value, bool):
                self.err("an action cost must be an integer or an expression", f"got {cy.value}", cy.loc)
            else:
                parsed = self.expression(cy, "term")
                if parsed is not None:
                    cost = self.resolver(cy, sig, constants).term(parsed, scope)
                    if isinstance(cost, E.Int) and cost.value < 0:
                        self.err(f"action '{name}' has a negative cost", "costs must be >= 0", cy.loc)
        skill = None
        sy = y.get("skill")
        if sy is not None and sy.value is not None:
            parsed = self.expression(sy, "skill")
            if parsed is not None:
                res = self.resolver(sy, sig, constants)
                args = []
                for a in parsed.args:
                    if not isinstance(a, (E.Var, E.Name, E.Int)):
                        self.err(f"skill arguments must be parameters or constants, not '{E.unparse(a)}'", "",
                                 sy.offset_loc(a.pos))
                        continue
                    args.append(res.term(a, scope, want="any"))
                skill = SkillCall(parsed.name, tuple(args), sy.loc)
                if parsed.name not in SKILL_NAMES:  # with the file's other errors, not only once they are fixed
                    self.err(f"action '{name}' binds the unknown skill '{parsed.name}'",
                             suggest(parsed.name, SKILL_NAMES), sy.loc)
        # read with the action's other errors: a bad group is a mistake of its own, reported beside them
        groups = {key: self.param_groups(y.get(key), key, name, params, scope) for key in ("distinct", "unordered")}
        if len(self.errors) > n_errors:
            return None
        action = Action(name, tuple(params), precondition, tuple(effects), cost, skill, loc)
        for group, gy in groups["unordered"]:
            for a, b in zip(group, group[1:]):
                change = symmetric_in(action, a, b)
                if change is not None:
                    self.err(f"'unordered' parameters ?{a} and ?{b} of '{name}' do not commute: exchanging them "
                             f"changes the {change}", "list only parameters whose order does not matter", gy.loc)
        if len(self.errors) > n_errors:
            return None
        return dataclasses.replace(action, distinct=tuple(g for g, _ in groups["distinct"]),
                                   unordered=tuple(g for g, _ in groups["unordered"]))

    def param_groups(self, y: Y | None, key: str, action: str, params: list[Parameter],
                     scope: dict | None = None) -> list[tuple]:
        """``[a, b, c]`` (one group) or ``[[a, b], [c, d]]``: names of parameters of one type each; a parameter
        whose type was refused (None in ``scope``) is compared with none."""
        if y is None or y.value is None:
            return []
        items = self.seq(y, f"'{key}' of '{action}'")
        groups = [items] if items and not any(i.is_list for i in items) else \
            [self.seq(i, f"a group in '{key}' of '{action}'") for i in items]
        types = {p.name: p.type for p in params}
        out = []
        for group in groups:
            names = []
            for item in group:
                if item.is_map:  # [?a, ?b]: YAML reads '?a' as a mapping key
                    self.err(f"a parameter in '{key}' of '{action}' must be a name",
                             "inside [...] YAML reads '?a' as a key: write the names without '?' ([a, b])", item.loc)
                    continue
                n = self.name(item, f"a parameter in '{key}' of '{action}'")
                n = n[1:] if n and n.startswith("?") else n
                if n is None:
                    continue
                if n not in types and scope is not None and n in scope:
                    continue  # a parameter refused where it is declared (a bad range, no type): reported there
                if n not in types:
                    self.err(f"'{key}' of '{action}' names '{n}', which is not one of its parameters",
                             suggest(n, types) or f"its parameters: {', '.join(types) or 'none'}", item.loc)
                elif n in names:
                    self.err(f"'{key}' of '{action}' lists '{n}' twice", "name each parameter once", item.loc)
                else:
                    names.append(n)
            if len(names) < 2 and len(group) >= 1 and len(names) == len(group):
                self.err(f"a group in '{key}' of '{action}' needs at least two parameters",
                         f"write '{key}: [a, b]'", y.loc)
            elif len({str(types[n]) for n in names if scope is None or scope.get(n, True) is not None}) > 1:
                self.err(f"the parameters in '{key}' of '{action}' have different types",
                         ", ".join(f"?{n}: {E.unparse(types[n]) if isinstance(types[n], E.TypeRange) else types[n]}"
                                   for n in names), y.loc)
            elif len(names) >= 2:
                out.append((tuple(sorted(names, key=[p.name for p in params].index)), y))
        return out

    def static_range(self, r: E.TypeRange, y: Y, pname: str, params: set[str], sig: dict) -> bool:
        """A parameter range is fixed before grounding: integers and problem numbers only."""
        for e in E.walk(r):
            if isinstance(e, E.Var):
                what = f"the {'parameter' if e.name in params else 'variable'} '?{e.name}'"
                if e.name == pname.lstrip("?"):  # '0..?k': the example '?k <= ?k' would say nothing
                    self.err(f"the range of '{pname}' uses '?{e.name}' itself: a range may use only integers and "
                             "problem numbers", "give a fixed range of integers and problem numbers, such as "
                             "'0..capacity'", y.offset_loc(e.pos))
                    return False
                self.err(f"the range of '{pname}' uses {what}: a range may use only integers and problem numbers",
                         f"give a fixed range and bound it in the precondition, e.g. "
                         f"'?{pname.lstrip('?')} <= {_bare(r.high)}'", y.offset_loc(e.pos))
                return False
            if isinstance(e, (E.Call, E.Name)) and e.name in sig["functions"]:  # 'load(?b)', or bare 'load'
                self.err(f"the range of '{pname}' uses the function '{e.name}': a range may use only integers and "
                         "problem numbers", f"give a fixed range and bound it in the precondition, e.g. "
                         f"'?{pname.lstrip('?')} <= {_bare(r.high)}'", y.offset_loc(e.pos))
                return False
        return True

    def effects(self, item: Y, sig, constants, scope) -> list[E.Effect]:
        """One effect line, or a conditional block ``{forall: DECLS, when: COND, then: [effects]}``."""
        block = {"forall", "when", "then"}
        if not (item.is_map and set(item.value) & block):
            eff = self.effect(item, sig, constants, scope)
            return [] if eff is None else [eff]
        unknown = sorted(set(item.value) - block, key=str)
        for k in unknown:
            self.err(f"unknown key '{k}' in a conditional effect", suggest(str(k), block), item.keys[k])
        if "then" not in item.value and not unknown:
            self.err("a conditional effect needs 'then:' with its effects below", "see docs/language.md, "
                     "'Conditional effects'", item.loc)
        inner = dict(scope)
        variables: tuple[E.VarDecl, ...] = ()
        fy = item.get("forall")
        if fy is not None:  # an unknown type is reported and its variable gets the type None: the rest is checked
            variables = self.forall_vars(fy, sig, constants, scope) or ()
            inner.update({d.name: d.type for d in variables})
        condition = None
        wy = item.get("when")
        if wy is not None:
            parsed = self.expression(wy, "formula")
            if parsed is not None:
                condition = self.resolver(wy, sig, constants).formula(parsed, inner)
        out = []
        ty = item.get("then")
        if ty is not None and ty.is_list and not ty.value:
            located_warner(lambda _offset: ty.loc)("an empty 'then:' does nothing",
                                                    "give the effects the condition has, or drop the block", 0)
        for sub in self.seq(ty, "'then'", allow_scalar=True):
            if sub.is_map and "then" in sub.value:
                self.err("a conditional effect inside 'then' is not supported", "join the conditions with 'and' "
                         "in one 'when'", sub.loc)
                continue
            eff = self.effect(sub, sig, constants, inner)
            if eff is not None:
                out.append(dataclasses.replace(eff, condition=condition, variables=variables))
        return out

    def forall_vars(self, y: Y, sig, constants, scope) -> tuple[E.VarDecl, ...] | None:
        """'?x - item, ?b - bank' in 'forall:' of an effect."""
        if not isinstance(y.value, str):
            self.err("'forall' takes variables such as '?x - item'", f"got {_describe(y)}", y.loc)
            return None
        prefix = "forall "
        try:
            q = E.parse(prefix + self.ascii_uses(y.value) + ": true", "formula")
        except E.ExprSyntaxError as e:
            self.err(e.message, "write variables such as '?x - item, ?b - bank'",
                     y.offset_loc(max(e.offset - len(prefix), 0)))
            return None
        if not isinstance(q, E.Quantified):
            self.err("'forall' takes variables such as '?x - item'", "", y.loc)
            return None
        res = self.resolver(y, sig, constants)
        out = []
        for d in q.variables:
            if isinstance(d.type, E.TypeRange):
                t = res.type_range(d.type, scope)
            else:
                t = d.type if res.check_type_name(d.type, d) else None
            out.append(E.VarDecl(d.name, t, pos=max(d.pos - len(prefix), 0)))
        return tuple(out)

    def effect(self, item: Y, sig, constants, scope) -> E.Effect | None:
        unsupported = _unsupported_effect(item)
        if unsupported:
            self.err(*unsupported, item.loc)
            return None
        parsed = self.expression(item, "effect")
        if parsed is None:
            return None
        res = self.resolver(item, sig, constants)
        target = parsed.target
        if parsed.kind in ("add", "del"):
            if target.name not in sig["predicates"]:
                hint = "numeric effects use +=, -= or :=" if target.name in sig["functions"] else \
                    suggest(target.name, sig["predicates"])
                self.err(f"unknown predicate '{target.name}' in effect", hint, item.offset_loc(target.pos))
                return None
            return E.Effect(parsed.kind, res.formula(target, scope), pos=parsed.pos)
        if target.name not in sig["functions"]:
            hint = f"'{target.name}' is a predicate: '+=', '-=' and ':=' change numeric functions" \
                if target.name in sig["predicates"] else suggest(target.name, sig["functions"])
            self.err(f"unknown function '{target.name}' in numeric effect", hint, item.offset_loc(target.pos))
            return None
        return E.Effect(parsed.kind, res.term(target, scope), res.term(parsed.value, scope), pos=parsed.pos)


# ----------------------------------------------------------------- problem


def ground_name(key: tuple) -> str:
    """'at(wolf, left)' for ('at', 'wolf', 'left'); a 0-ary atom is its bare name (as tamp.task.ground.fmt_atom)."""
    return f"{key[0]}({', '.join(str(a) for a in key[1:])})" if len(key) > 1 else str(key[0])


def static_int(e: E.Expr, numbers: dict[str, int]) -> int | None:
    """Value of an expression made of integers and problem numbers, else None."""
    if isinstance(e, E.Int):
        return e.value
    if isinstance(e, E.Num):
        return numbers.get(e.name)
    if isinstance(e, E.Negate):
        v = static_int(e.operand, numbers)
        return None if v is None else -v
    if isinstance(e, E.Arith):
        a, b = static_int(e.left, numbers), static_int(e.right, numbers)
        if a is None or b is None:
            return None
        return a + b if e.op == "+" else a - b if e.op == "-" else a * b
    if isinstance(e, E.Builtin):
        vals = [static_int(a, numbers) for a in e.args]
        if any(v is None for v in vals):
            return None
        return max(vals) if e.func == "max" else min(vals) if e.func == "min" else abs(vals[0])
    return None


# a plain fact or value; a value longer than 19 digits, or with a leading zero ('010'), is the parser's to word
_FACT = re.compile(r"\s*(" + _NAME + r")\s*\(([^()]*)\)\s*(?:=\s*(-?(?:0|[1-9][0-9]{0,18}))\s*)?$")


class _FastInit:
    """Plain ground facts and values (``at(wolf, left)``, ``f(a) = 3``) without the general parser.

    A million-fact problem spends its time here; anything that is not plainly
    right (an unknown name, a type mismatch, a clash of values) returns False
    and goes through the general path, which words the error.
    """

    def __init__(self, sig: dict, objects: dict[str, str], domain: Domain, where: dict | None = None):
        self.sig, self.objects, self.domain = sig, objects, domain
        self.where = {} if where is None else where  # key -> (entry, offset of its value): where a value is written
        self.fit: dict[str, frozenset[str]] = {}  # type -> the objects of it or of a subtype (int: none)
        # name -> for each argument the objects that fit it (one set lookup per argument), filled on first use
        self.preds: dict[str, tuple[frozenset[str], ...]] = {}
        self.funcs: dict[str, tuple[frozenset[str], ...]] = {}

    def fitting(self, name: str, predicate: bool) -> tuple[frozenset[str], ...] | None:
        """The sets of objects that fit each argument of a predicate (or function), None if it is unknown."""
        g = self.sig["predicates" if predicate else "functions"].get(name)
        if g is None:
            return None
        for want in g.arg_types:
            if want not in self.fit:
                ok = {t for t in set(self.objects.values()) if t is not None and self.domain.is_subtype(t, want)}
                self.fit[want] = frozenset(o for o, t in self.objects.items() if t in ok)
        out = (self.preds if predicate else self.funcs)[name] = tuple(self.fit[w] for w in g.arg_types)
        return out

    def take(self, items: list[Y], facts: set, values: dict, progress: "_Progress") -> list[Y]:
        """Add every plain entry of ``items`` to facts or values; the others, in order, are returned.

        One tight loop (no call per entry beyond the regex): this is the part
        of a million-fact file that is tamp's own; ``self.where`` gets (entry, offset) per value.
        """
        rest: list[Y] = []
        match, preds, funcs, strip, where = _FACT.match, self.preds, self.funcs, str.strip, self.where
        add = facts.add
        for i, item in enumerate(items):
            if not i & 0x3FFF:
                progress.tick(i)
            text = item.value
            m = match(text) if type(text) is str else None
            if m is None:
                rest.append(item)
                continue
            name, argtext, value = m.groups()
            sets = (preds if value is None else funcs).get(name)  # per argument, the objects that fit
            if sets is None:
                sets = self.fitting(name, value is None)
                if sets is None:
                    rest.append(item)
                    continue
            args = tuple(map(strip, argtext.split(","))) if argtext and not argtext.isspace() else ()
            ok = len(args) == len(sets)
            if ok:
                for a, fit in zip(args, sets):
                    if a not in fit:
                        ok = False
                        break
            if ok and value is None:
                add((name, *args))
                continue
            key = (name, *args)
            if ok and len(value) <= 11 and values.get(key, int(value)) == int(value) \
                    and -VALUE_LIMIT <= int(value) <= VALUE_LIMIT:  # longer: the general path says what is wrong
                values[key] = int(value)
                if len(value) >= 5 and abs(values[key]) >= LOCATED_VALUE:  # the length first: cheap
                    where[key] = (item, m.start(3))
            else:
                rest.append(item)
        return rest


class _Progress:
    """Progress of a long read in the -v log: at most one line a second, and a summary."""

    EVERY = 1.0  # seconds between progress lines

    def __init__(self, what: str, total: int):
        self.what, self.total = what, total
        self.start = self.last = time.perf_counter()

    def tick(self, i: int) -> None:
        if not i:
            return
        now = time.perf_counter()
        if now - self.last >= self.EVERY:
            self.last = now
            _log.info("reading %s: %s of %s entries (%.0f%%)", self.what, f"{i:,}", f"{self.total:,}",
                      100 * i / self.total)

    def done(self, facts: int, values: int) -> None:
        dt = time.perf_counter() - self.start
        rate = f", {self.total / dt:,.0f} entries/s for this stage alone" if dt > 0.05 else ""
        _log.debug("read %s: %s and %s checked in %.3f s%s", self.what, plural(facts, "fact"),
                   plural(values, "value"), dt, rate)


class _ProblemReader(_Reader):
    def __init__(self, file: str, domain: Domain):
        super().__init__(file)
        self.domain = domain
        self.init_failed: list[Y] = []  # init entries refused (or the init itself): their facts are missing

    def read(self, y: Y) -> Problem:
        d = self.domain
        _refuse_solution(self, y, "problem")
        if not y.is_map or not set(y.value) & (PROBLEM_KEYS | DOMAIN_KEYS):
            self.err(*_not_a_puzzle(y, "problem", PROBLEM_KEYS), y.loc)
            self.finish()
        domain_only = sorted(set(y.value) & (DOMAIN_KEYS - PROBLEM_KEYS))
        if "problem" not in y.value and domain_only:
            self.err(f"this is a domain file (it has '{domain_only[0]}:'), given where the problem belongs",
                     order_hint("give the problem second"), y.keys[domain_only[0]])
            self.finish()
        self.keys(y, PROBLEM_KEYS, ("problem", "goal"), "the problem")
        name = self.name(y.get("problem"), "problem name") if y.get("problem") else "unnamed"
        dy = y.get("domain")
        if dy is not None and dy.value != d.name:
            self.err(f"this problem is for domain '{dy.value}', not '{d.name}'", "check the two file names", dy.loc)
            self.finish()  # nothing else would make sense against the wrong domain
        objects = dict(d.constants)
        locs = {n: Location(d.file) for n in objects}
        self.objects(y.get("objects"), d.types, "objects", objects, locs)
        numbers = self.numbers(y.get("numbers"))
        for n in sorted(set(numbers) & set(objects)):
            self.err(f"'{n}' is both a number and an object", "rename one", locs[n])
        for n in sorted((set(d.predicates) | set(d.functions)) & set(objects)):
            if n not in d.constants:
                self.err(f"the object '{n}' has the name of a predicate or function", "rename the object", locs[n])
                objects[n] = None  # its uses as an argument resolve silently (as a PDDL object refused where declared)
        self.bare = frozenset(n for n, s in (*d.predicates.items(), *d.functions.items()) if s.arity == 0)
        sig = {"types": d.types, "predicates": d.predicates, "functions": d.functions, "numbers": d.numbers}
        facts, values = self.init(y.get("init"), sig, objects, numbers)
        goal_parts = []
        gy = y.get("goal")
        for item in self.seq(gy, "the goal", allow_scalar=True):
            if self.mentions_refused(item):
                continue
            parsed = self.expression(item, "formula")
            if parsed is not None:
                goal_parts.append(self.resolver(item, sig, objects, "the goal").formula(parsed, {}))
        goal = goal_parts[0] if len(goal_parts) == 1 else E.And(tuple(goal_parts)) if goal_parts \
            else E.BoolConst(True)
        scene = y.get("scene")
        if scene is not None and scene.value is not None and not scene.is_map:
            self.err("the scene must be a mapping", "see docs/language.md, 'The scene'", scene.loc)
        elif scene is not None and scene.value is None:
            self.err("the scene is empty", "describe the arm, locations and objects under it, or remove 'scene:' "
                     "to plan at the task level only", y.keys["scene"])
        iy = y.get("init")
        init_loc = y.keys.get("init", iy.loc) if iy is not None else Location(self.file, 1, 1)
        oy = y.get("objects")
        try:
            self.finish()
        except ErrorList as e:
            if scene is not None and scene.is_map and (oy is None or not oy.is_scalar or oy.value is None):
                # the scene is read against what the file declares, so its errors come with these ones
                declared = {**{n: None for n in self.refused}, **objects}  # refused names: not 'no such object'
                e.partial = PartialProblem(d, Problem(name or "unnamed", d.name, declared, numbers, frozenset(facts),
                                                      values, goal, scene, self.file, init_loc), self.init_failed)
            raise
        ny = y.get("numbers")
        number_locs = {n: v.loc for n, v in ny.value.items() if n in numbers} if ny is not None and ny.is_map else {}
        return Problem(name or "unnamed", d.name, objects, numbers, frozenset(facts), values, goal,
                       scene if scene is not None and scene.value is not None else None, self.file, init_loc,
                       number_locs, LazyLocations(self.value_at, _value_loc))

    def numbers(self, y: Y | None) -> dict[str, int]:
        d = self.domain
        out: dict[str, int] = {}
        given = self.mapping(y, "numbers")
        for n, v in given.items():
            if n not in d.numbers:
                self.err(f"unknown number '{n}'", "declare it under 'numbers' in the domain; " + suggest(n, d.numbers),
                         y.keys[n])
                continue
            if not isinstance(v.value, int) or isinstance(v.value, bool):
                self.err(f"number '{n}' must be an integer", f"got {_describe(v)}{_zero_hint(v)}", v.loc)
                continue
            if abs(v.value) > NUMBER_LIMIT:
                self.err(f"number '{n}' is {show_int(v.value)}, beyond +-2**62 ({NUMBER_LIMIT:,})",
                         "the graph builder computes in 64-bit integers: give a smaller value", v.loc)
            out[n] = v.value  # still declared and set (the file is refused): its uses raise nothing more
        for n, default in d.numbers.items():
            if n not in out and n not in given:
                if default is None:
                    loc = y.loc if y is not None else Location(self.file, 1, 1)
                    self.err(f"number '{n}' is not set", f"add 'numbers: {{{n}: ...}}' to the problem", loc)
                else:
                    out[n] = default
        return out

    def init(self, y: Y | None, sig, objects, numbers):
        facts: set[tuple] = set()
        values: dict[tuple, int] = {}
        self.value_at: dict[tuple, tuple[Y, int]] = {}  # where each value is written: (entry, offset)
        before = len(self.errors)
        items = self.seq(y, "init", allow_scalar=True)  # one fact may be written bare, as a goal may
        if len(self.errors) > before:
            self.init_failed.append(y)  # no fact read: the whole init failed
        fluent = {eff.target.func for a in self.domain.actions.values() for eff in a.effects
                  if eff.kind not in ("add", "del")}  # numeric state variables: limited to +-VALUE_LIMIT
        progress = _Progress("init", len(items))
        for item in _FastInit(sig, objects, self.domain, self.value_at).take(items, facts, values, progress):
            before = len(self.errors)
            if self.mentions_refused(item) or not self.init_entry(item, sig, objects, numbers, facts, values,
                                                                  fluent) or len(self.errors) > before:
                self.init_failed.append(item)
        progress.done(len(facts), len(values))
        return facts, values

    def init_entry(self, item: Y, sig, objects, numbers, facts: set, values: dict, fluent: set[str]) -> bool:
        """Read one init entry the fast path left (see ``init``); False when it is refused."""
        if isinstance(item.value, str) and item.value.split("(")[0].split()[:1] == ["not"]:
            self.err("init lists only the facts that are true: leave out 'not ...'",
                     "a fact that init does not list is false", item.loc)
            return False
        parsed = self.expression(item, "init")
        if parsed is None:
            return False
        res = self.resolver(item, sig, objects)
        free = E.free_vars(parsed)
        if free:
            self.err(f"init entries are ground: '?{sorted(free)[0]}' is a variable", "use object names",
                     item.offset_loc(parsed.pos))
            return False
        if parsed.value is None and parsed.target.name in sig["functions"]:
            self.err(f"'{E.unparse(parsed.target)}' is a numeric function: give it a value",
                     f"e.g. '{E.unparse(parsed.target)} = 0'", item.loc)
            return False
        if parsed.value is None:
            atom = res.formula(parsed.target, {})
            if not isinstance(atom, E.Atom):
                if res.ok and not _untyped_object(parsed.target, objects):  # else the type was reported
                    self.err("an init fact must be a predicate atom", "such as 'at(wolf, left)'", item.loc)
                return False
            key = self.ground(atom, numbers, item)
            if key is not None:
                facts.add(key)
        else:
            term = res.term(parsed.target, {})
            value = res.term(parsed.value, {})
            if not res.ok:
                return False
            if not isinstance(term, E.FTerm):
                self.err("only a function can be given a value in init", "such as 'missionaries(left) = 3'",
                         item.loc)
                return False
            key = self.ground(term, numbers, item)
            v = static_int(value, numbers)
            if v is None:
                self.err(f"the value of '{E.unparse(term)}' must be a constant integer",
                         "use numbers and integers only", item.offset_loc(value.pos))
                return False
            if key is not None:
                if key in values and values[key] != v:
                    self.err(f"'{E.unparse(term)}' is given two values", "keep one", item.loc)
                values[key] = v
                if abs(v) >= LOCATED_VALUE:
                    self.value_at[key] = (item, value.pos)
                if abs(v) > VALUE_LIMIT and key[0] in fluent:  # here, at its entry: grounding knows only 'init:'
                    self.err(f"the initial value of '{ground_name(key)}' is {show_int(v)}, beyond +-{VALUE_LIMIT:,}",
                             "numeric state variables are limited to 32-bit integers: give a smaller value",
                             item.offset_loc(value.pos))
        return True

    def ground(self, e: E.Atom | E.FTerm, numbers, item: Y) -> tuple | None:
        args = []
        for a in e.args:
            if isinstance(a, E.Obj):
                args.append(a.name)
                continue
            v = static_int(a, numbers)
            if v is None:
                self.err(f"'{E.unparse(a)}' in init must be an object or a constant number", "",
                         item.offset_loc(a.pos))
                return None
            args.append(v)
        name = e.pred if isinstance(e, E.Atom) else e.func
        return (name, *args)


def _value_loc(at: tuple[Y, int]) -> Location:
    """Where an init value is written, from (its entry, the value's offset in it)."""
    return at[0].offset_loc(at[1])


_INIT_CAUSED = re.compile(r"no init fact places '(.+)': where")  # tamp.refine.scene's words (a test pins them)
_PLACED = ("no init fact places a scene object", "where it starts", "where they start", "the arm's start configuration")


@dataclasses.dataclass
class PartialProblem:
    """What a problem file with errors declares (its refused init entries left out), for its scene's checks."""

    domain: Domain
    problem: Problem
    init_failed: list[Y]

    def caused(self, e: InputError) -> bool:
        """Whether a scene error may follow from a refused init entry: an object it places without a place,
        or one it placed elsewhere (a slot taken by another, a collision where it starts)."""
        if not self.init_failed:
            return False
        m = _INIT_CAUSED.match(e.message)
        if m is not None:
            word = re.compile(rf"(?<![\w-]){re.escape(m.group(1))}(?![\w-])")
            return any(not isinstance(y.value, str) or word.search(y.value) for y in self.init_failed)
        return any(p in e.message for p in _PLACED)


def _continued_item(y: Y, offset: int) -> bool:
    """Whether ``offset`` is a '-' that begins a later line of a plain scalar YAML folded (a list item
    indented deeper than the one above it becomes that item's next line)."""
    if y.style is not None or not y.segments or len(y.segments) < 2:
        return False
    start = 0
    for _, _, length in y.segments[:-1]:
        start += length + 1
        if offset == start and str(y.value)[offset:offset + 1] == "-":
            return True
    return False


def with_scene_errors(e: ErrorList) -> ErrorList:
    """A problem file's errors and, when it has a scene, those of the scene and of the domain's skill calls
    against it (read against what the file declares), but for those its refused init entries cause: every
    independent error of the files at once, not only the first file's."""
    partial = getattr(e, "partial", None)
    if partial is None:
        return e
    from tamp.refine.scene import load_with_scene  # numpy and the motion code: only for a scene

    try:
        load_with_scene(partial.domain, partial.problem)
    except ErrorList as scene:
        more = scene.errors
    except InputError as one:
        more = [one]
    except Exception:  # noqa: BLE001 - the scene of a refused file is read as well as it can be: never a crash
        _log.debug("the scene of %s could not be checked beside its errors", partial.problem.file, exc_info=True)
        more = []
    else:
        more = []
    tags = [t for t in e.errors if isinstance(t, TagError)]  # a refused value's uses are no second error here either
    return ErrorList(e.errors + [x for x in more if not partial.caused(x) and not any(t.covers(x.location) for t in tags)])


def read_domain(y: Y, file: str, yaml_errors: list[InputError] = ()) -> Domain:
    """Check a parsed domain document."""
    r = _DomainReader(file)
    r.errors.extend(yaml_errors)
    return r.read(y)


def read_problem(y: Y, file: str, domain: Domain, yaml_errors: list[InputError] = ()) -> Problem:
    """Check a parsed problem document against its domain."""
    r = _ProblemReader(file, domain)
    r.errors.extend(yaml_errors)
    with paused_gc():
        return r.read(y)


def load_domain(path: str | Path) -> Domain:
    """Read and check a domain file: YAML, or PDDL (recognised by its content, '(define ...')."""
    file, text = read_text(path)
    return domain_from_text(text, file)[0]


def domain_from_text(text: str, file: str) -> tuple[Domain, bool]:
    """The domain in ``text`` (YAML or PDDL), and whether it was PDDL."""
    pddl = is_pddl(text, file)
    if pddl:
        from tamp.pddl.reader import read_domain as read_pddl_domain

        d = read_pddl_domain(text, file)
    else:
        y, errors = _parse_puzzle(text, file, "domain")
        d = read_domain(y, file, errors)
    _log.debug("domain '%s': %s", d.name, _counts(type=len(d.types) - 1, constant=len(d.constants),
               predicate=len(d.predicates), function=len(d.functions), number=len(d.numbers),
               action=len(d.actions), constraint=len(d.constraints)))
    return d, pddl


def load_problem(path: str | Path, domain: Domain) -> Problem:
    """Read and check a problem file (YAML or PDDL) against its domain (YAML or PDDL)."""
    file, text = read_text(path)
    return problem_from_text(text, file, domain)[0]


def problem_from_text(text: str, file: str, domain: Domain) -> tuple[Problem, bool]:
    """The problem in ``text``, and whether it is PDDL without '(:metric minimize (total-cost))'."""
    unit = False
    if is_pddl(text, file):
        from tamp.pddl.reader import read_problem as read_pddl_problem

        with paused_gc():
            pp = read_pddl_problem(text, file, domain)
        p, unit = pp.problem, not pp.minimize_cost
    else:
        start = time.perf_counter()
        y, errors = _parse_puzzle(text, file, "problem")
        parsed = time.perf_counter()
        p = read_problem(y, file, domain, errors)
        _log_read_time(p, start, parsed)
    _log.debug("problem '%s': %s, %s", p.name, _counts(object=len(p.objects), number=len(p.numbers),
               **{"init fact": len(p.init_facts), "init value": len(p.init_values)}),
               "a scene" if p.scene is not None else "no scene")
    return p, unit


def _log_read_time(p: Problem, start: float, parsed: float) -> None:
    """The whole read of a problem, every stage counted: the honest rate (the init check's own line counts
    its stage only). In the -v log when it took a while, else in -vv."""
    now = time.perf_counter()
    entries = len(p.init_facts) + len(p.init_values)
    what = plural(len(p.init_facts), "init fact") + (f" and {plural(len(p.init_values), 'value')}"
                                                    if p.init_values else "")
    rate = f", {entries / (now - start):,.0f} init entries/s over the whole read" if now - start > 0.05 else ""
    level = logging.INFO if now - start >= 1.0 else logging.DEBUG
    _log.log(level, "read %s: %s in %.3f s (YAML %.3f s, checks %.3f s)%s", p.file, what,
             now - start, parsed - start, now - parsed, rate)


def _counts(**counts: int) -> str:
    """'2 types, 1 constraint': the -vv summary of what was read."""
    return ", ".join(plural(n, noun) for noun, n in counts.items())


def load(domain_path: str | Path, problem_path: str | Path, command: str | None = None) -> tuple[Domain, Problem]:
    """Domain and problem, each YAML or PDDL; ``command`` is the 'tamp COMMAND' they are for, which a file
    given in the wrong place names in its hint."""
    dfile, dtext = read_text(domain_path)
    pfile, ptext = read_text(problem_path)
    with for_command(command):
        return load_texts(dtext, dfile, ptext, pfile)


def load_texts(domain_text: str, domain_file: str, problem_text: str, problem_file: str) -> tuple[Domain, Problem]:
    """Domain and problem from their texts; a PDDL problem without a cost metric asks for the fewest steps."""
    domain, problem, _ = _load_texts_costs(domain_text, domain_file, problem_text, problem_file)
    return domain, problem


def load_texts_costs(domain_text: str, domain_file: str, problem_text: str,
                     problem_file: str, scene: bool = True, command: str = "convert") -> tuple[Domain, Problem, bool]:
    """``load_texts``, and whether the PDDL domain's costs were replaced by 1 (no metric): convert says so.

    With ``scene`` (convert's use) the problem's scene and the skill calls are checked as ``tamp validate``
    checks them (``load_with_scene``), so that convert never writes a scene that every other command refuses.
    """
    with for_command(command):
        try:
            domain, problem, dropped = _load_texts_costs(domain_text, domain_file, problem_text, problem_file)
        except ErrorList as e:
            raise (with_scene_errors(e) if scene else e) from None
    if scene:
        from tamp.refine.scene import load_with_scene  # numpy and the motion code: only when a scene is wanted

        load_with_scene(domain, problem)
    return domain, problem, dropped


def _load_texts_costs(domain_text: str, domain_file: str, problem_text: str,
                      problem_file: str) -> tuple[Domain, Problem, bool]:
    """Domain, problem and whether the PDDL costs were replaced by 1, the scene left unread."""
    domain, pddl = domain_from_text(domain_text, domain_file)
    problem, unit = problem_from_text(problem_text, problem_file, domain)
    dropped = pddl and unit and any(a.cost != E.Int(1) for a in domain.actions.values())
    if dropped:
        from tamp.pddl.reader import unit_costs

        _log.info("%s has no '(:metric minimize (total-cost))': every action costs 1, as in PDDL", problem.file)
        domain = unit_costs(domain)
    return domain, problem, dropped
