"""The expression grammar: formulas, terms, effects, init entries, skills.

Puzzle files are data, so expressions are parsed by a lark LALR grammar into
a small immutable AST, never evaluated as Python. Name resolution (is
``at(...)`` a predicate or a function?) happens later, in ``check.py``,
because the grammar cannot know the domain's signature.
"""

from __future__ import annotations

import dataclasses
import re
import zlib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import lark
from lark import Lark, Token, Transformer_NonRecursive, Tree, v_args
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedInput, UnexpectedToken, VisitError

GRAMMAR = r"""
start_formula: formula
start_effect: effect
start_init: init_entry
start_skill: call
start_range: sum ".." sum
start_constraint: cmode formula
start_term: formula

!cmode: "forbid" | "always"

?formula: implication
?implication: disjunction
            | disjunction "implies" formula       -> implies
?disjunction: conjunction
            | disjunction "or" conjunction        -> or_
?conjunction: negation
            | conjunction "and" negation          -> and_
?negation: "not" negation                         -> not_
         | comparison
         | quantified
quantified: quant vardecls ":" formula
!quant: "exists" | "forall"
vardecls: vargroup ("," vargroup)*
vargroup: VAR+ "-" typespec
?typespec: NAME                                   -> type_name
         | sum ".." sum                           -> type_range
?comparison: sum
           | sum cmp sum                          -> compare

!cmp: "==" | "!=" | "<=" | ">=" | "<" | ">" | "="

?sum: product
    | sum addop product                           -> arith
?product: unary
        | product mulop unary                     -> arith
?unary: "-" unary                                 -> negate
      | atom
?atom: INT                                        -> int_
     | VAR                                        -> var
     | "true"                                     -> true_
     | "false"                                    -> false_
     | call
     | NAME                                       -> bare_name
     | "(" formula ")"
!addop: "+" | "-"
!mulop: "*"

call: NAME "(" [arg ("," arg)*] ")"
?arg: formula

effect: "not" target                             -> del_effect
      | target                                   -> add_effect
      | target assignop formula                  -> num_effect
!assignop: "+=" | "-=" | ":=" | "="
?target: call
       | NAME                                    -> bare_call

init_entry: target                               -> init_fact
          | target "=" formula                   -> init_value

VAR: /\?[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*/
NAME: /[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*/
INT: /[0-9][0-9_]*/

%import common.WS
%ignore WS
"""

KEYWORDS = frozenset({"and", "or", "not", "implies", "exists", "forall", "true", "false", "forbid", "always"})
# the grammar's NAME terminal, from the grammar itself: a text it matches whole is one NAME token, unless a keyword
_NAME = re.compile(re.search(r"^NAME: /(.*)/$", GRAMMAR, re.M).group(1))


def is_plain_name(text: str) -> bool:
    """Whether ``parse(text, "term")`` is ``Name(text)`` for certain, known without running the parser.

    Checking every declared name with the parser was over half of the parses
    of a small domain; a text this says False about still goes to the parser
    (which also accepts ``(name)``), so what is accepted does not change.
    """
    return text not in KEYWORDS and _NAME.fullmatch(text) is not None


# --------------------------------------------------------------------- AST
# ``pos`` is the 0-based character offset in the source string; it is left
# out of equality so that equal expressions compare equal wherever written.


@dataclass(frozen=True)
class Expr:
    """The base of every expression node: where in its source string it starts."""

    pos: int = field(default=0, compare=False, repr=False, kw_only=True)


@dataclass(frozen=True)
class Int(Expr):
    """An integer literal."""

    value: int


@dataclass(frozen=True)
class Var(Expr):
    """A variable, ``?name``: an action's parameter or a quantified variable."""

    name: str  # without the leading '?'


@dataclass(frozen=True)
class Name(Expr):
    """A bare name: an object, a domain constant, a problem number, or a 0-ary predicate."""

    name: str


@dataclass(frozen=True)
class Call(Expr):
    """``name(args)``: a predicate atom, a numeric function term or a builtin."""

    name: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Arith(Expr):
    """``left op right`` on integer terms."""

    op: str  # + - *
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Negate(Expr):
    """``-operand``: unary minus."""

    operand: Expr


@dataclass(frozen=True)
class Compare(Expr):
    """``left op right``: a comparison of terms, or ``=`` between objects."""

    op: str  # = != < <= > >=
    left: Expr
    right: Expr


@dataclass(frozen=True)
class BoolConst(Expr):
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True)
class Not(Expr):
    """``not operand``."""

    operand: Expr


@dataclass(frozen=True)
class And(Expr):
    """A conjunction; chains are flat (``a and b and c`` is one node)."""

    operands: tuple[Expr, ...]


@dataclass(frozen=True)
class Or(Expr):
    """A disjunction; chains are flat."""

    operands: tuple[Expr, ...]


@dataclass(frozen=True)
class Implies(Expr):
    """``left implies right``."""

    left: Expr
    right: Expr


@dataclass(frozen=True)
class TypeRange(Expr):
    """An integer range ``low..high`` used as a parameter or quantifier type."""

    low: Expr
    high: Expr


@dataclass(frozen=True)
class VarDecl(Expr):
    """One declared variable of a quantifier: its name and its type (a type name or a range)."""

    name: str
    type: str | TypeRange  # a type name, or an integer range


@dataclass(frozen=True)
class Quantified(Expr):
    """``exists`` or ``forall`` over declared variables."""

    kind: str  # exists | forall
    variables: tuple[VarDecl, ...]
    body: Expr


@dataclass(frozen=True)
class Effect(Expr):
    """``kind`` is add, del, assign, increase or decrease.

    ``condition`` makes it conditional (PDDL's ``when``), ``variables`` applies it
    once per binding (an effect-level ``forall``); both, like the value, are
    evaluated in the state before the action.
    """

    kind: str
    target: Call
    value: Expr | None = None
    condition: Expr | None = None
    variables: tuple[VarDecl, ...] = ()


@dataclass(frozen=True)
class InitEntry(Expr):
    """One entry of a problem's ``init:``: a fact, or a function's value."""

    target: Call
    value: Expr | None = None  # None: a fact; else a function value


@dataclass(frozen=True)
class ConstraintExpr(Expr):
    """``forbid <formula>`` or ``always <formula>``, as a domain constraint is written."""

    mode: str  # forbid | always
    formula: Expr


# ------------------------------------------------------- resolved nodes
# The checker (check.py) replaces Call and Name by these, so later stages
# never look a name up again.


@dataclass(frozen=True)
class Atom(Expr):
    """A predicate applied to terms."""

    pred: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class FTerm(Expr):
    """A numeric function (state variable or static) applied to terms."""

    func: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Builtin(Expr):
    """max, min or abs of integer terms."""

    func: str
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Obj(Expr):
    """An object or domain constant."""

    name: str


@dataclass(frozen=True)
class Num(Expr):
    """A problem-level number such as a boat's capacity."""

    name: str


BUILTINS: dict[str, tuple[int, int | None]] = {"max": (1, None), "min": (1, None), "abs": (1, 1)}


_ASSIGN_KINDS = {"+=": "increase", "-=": "decrease", ":=": "assign", "=": "assign"}


def _pos(tok) -> int:
    return getattr(tok, "start_pos", 0) or 0


@v_args(inline=True)
class _ToAst(Transformer_NonRecursive):  # a chain of 10,000 'and's is long, not deep: no recursion here
    def start_formula(self, f):
        return f

    start_effect = start_init = start_skill = start_term = start_formula

    def start_range(self, low, high):
        return TypeRange(low, high, pos=low.pos)

    def start_constraint(self, mode, f):
        return ConstraintExpr(str(mode.children[0]), f, pos=_pos(mode.children[0]))

    def implies(self, a, b):
        return Implies(a, b, pos=a.pos)

    def or_(self, a, b):  # chains arrive balanced (see _balance): flatten both sides
        ops = (a.operands if isinstance(a, Or) else (a,)) + (b.operands if isinstance(b, Or) else (b,))
        return Or(ops, pos=a.pos)

    def and_(self, a, b):
        ops = (a.operands if isinstance(a, And) else (a,)) + (b.operands if isinstance(b, And) else (b,))
        return And(ops, pos=a.pos)

    def not_(self, a):
        return Not(a, pos=max(a.pos - 4, 0))

    def quantified(self, kind, decls, body):
        tok = kind.children[0]
        return Quantified(str(tok), decls, body, pos=_pos(tok))

    def vardecls(self, *groups):
        return tuple(d for g in groups for d in g)

    def vargroup(self, *items):
        *names, typ = items
        return tuple(VarDecl(str(n)[1:], typ, pos=_pos(n)) for n in names)

    def type_name(self, tok):
        return str(tok)

    def type_range(self, low, high):
        return TypeRange(low, high, pos=low.pos)

    def compare(self, a, op, b):
        o = str(op.children[0])
        o = "=" if o == "==" else o
        return Compare(o, a, b, pos=a.pos)

    def true_(self):
        return BoolConst(True)

    def false_(self):
        return BoolConst(False)

    def bare_name(self, tok):
        return Name(str(tok), pos=_pos(tok))

    def arith(self, a, op, b):
        return Arith(str(op.children[0]), a, b, pos=a.pos)

    def negate(self, a):
        if isinstance(a, Int):
            return Int(-a.value, pos=max(a.pos - 1, 0))
        return Negate(a, pos=max(a.pos - 1, 0))

    def int_(self, tok):
        digits = tok.replace("_", "")  # '1_000' is 1000, as YAML 1.1 reads it
        if len(digits) > MAX_DIGITS:  # Python refuses to read one of more than 4,300 digits (a ValueError)
            raise ExprSyntaxError(f"the number {digits[:8]}... has {len(digits):,} digits, more than {MAX_DIGITS:,}",
                                  _pos(tok), "tamp computes with 64-bit integers: give a smaller number")
        if digits[0] == "0" and len(digits) > 1 and set(digits) <= _OCTAL and int(digits, 8) != int(digits):
            message, hint = _leading_zero(str(tok))
            raise ExprSyntaxError(message, _pos(tok), hint)
        return Int(int(digits), pos=_pos(tok))

    def var(self, tok):
        return Var(str(tok)[1:], pos=_pos(tok))

    def call(self, name, *args):
        args = tuple(a for a in args if a is not None)
        return Call(str(name), args, pos=_pos(name))

    def bare_call(self, tok):
        return Call(str(tok), (), pos=_pos(tok))

    def del_effect(self, c):
        return Effect("del", c, pos=max(c.pos - 4, 0))

    def add_effect(self, c):
        return Effect("add", c, pos=c.pos)

    def num_effect(self, c, op, value):
        return Effect(_ASSIGN_KINDS[str(op.children[0])], c, value, pos=c.pos)

    def init_fact(self, c):
        return InitEntry(c, pos=c.pos)

    def init_value(self, c, value):
        return InitEntry(c, value, pos=c.pos)


class ExprSyntaxError(Exception):
    """A malformed expression; ``offset`` is 0-based within the source text."""

    def __init__(self, message: str, offset: int, hint: str = ""):
        super().__init__(message)
        self.message = message
        self.offset = offset
        self.hint = hint


_STARTS = ("formula", "effect", "init", "skill", "range", "constraint", "term")


PARSER_FILE = Path(__file__).with_name("expr_parser.lark")  # the built LALR tables, shipped with the package


def parser_key() -> bytes:
    """What the saved parser was built from: the grammar, the start rules and lark's version."""
    grammar = f"{zlib.crc32((GRAMMAR + repr(_STARTS)).encode()):08x}"  # change detection, not security
    return f"tamp-expr {grammar} lark-{lark.__version__}".encode()


def _build() -> Lark:
    return Lark(GRAMMAR, start=[f"start_{s}" for s in _STARTS], parser="lalr", propagate_positions=False)


@lru_cache(maxsize=1)
def _parser() -> Lark:
    """The parser, loaded from PARSER_FILE when it was built from this grammar and this lark.

    Building the LALR tables takes longer than anything else a small command
    does; loading them takes a few milliseconds. The file is part of the
    package (as trusted as this module: it is a pickle) and never written at
    run time; ``python -m tamp.lang.expr`` rebuilds it after a grammar change.
    """
    try:
        with open(PARSER_FILE, "rb") as f:
            if f.readline().rstrip(b"\n") == parser_key():
                return Lark.load(f)
    except (OSError, EOFError, ValueError, LarkError):  # missing, stale or damaged table: build the parser
        pass
    return _build()


def save_parser(path: Path = PARSER_FILE) -> None:
    """Write the built parser, headed by its key (see ``_parser``)."""
    tmp = path.with_suffix(".tmp")
    with open(tmp, "wb") as f:
        f.write(parser_key() + b"\n")
        _build().save(f)
    tmp.replace(path)


_HINTS = {
    "formula": "a formula such as 'at(?x, ?b) and not farmer-at(?b)'",
    "effect": "an effect such as 'at(?x, ?to)', 'not at(?x, ?from)' or 'count(?b) += 1'",
    "init": "a fact such as 'at(wolf, left)' or a value such as 'missionaries(left) = 3'",
    "skill": "a skill call such as 'transfer(?x, ?from, ?to)'",
    "range": "an integer range such as '0..capacity'",
    "constraint": "'forbid <formula>' or 'always <formula>'",
    "term": "a number or an arithmetic expression such as 'max(time(?a), time(?b))'",
}


def _describe(tok: Token) -> str:
    if tok.type == "$END":
        return "end of expression"
    return repr(str(tok))


def _exponent(text: str, at: int) -> tuple[str, int, str] | None:
    """'1e3' read as the integer 1 and the name 'e3' (YAML 1.1 too reads 1e3 as a word, not a number): the
    error (message, offset, hint) saying that numbers are written out, or None."""
    m = re.match(r"[eE][+-]?[0-9]+\b", text[at:])
    digits = re.search(r"[0-9][0-9_]*$", text[:at])
    if m is None or digits is None or (digits.start() and (text[digits.start() - 1].isalnum()
                                                           or text[digits.start() - 1] in "_-")):
        return None
    literal = digits.group() + m.group()
    exponent = int(m.group()[1:]) if len(m.group()) <= 6 else -1  # '1e99999999' is not computed (a hang)
    mantissa = digits.group().replace("_", "")
    value = int(mantissa) * 10 ** exponent if 0 <= exponent <= 20 and len(mantissa) <= 20 else None
    hint = f"write {value}" if value is not None and len(str(value)) <= 20 else "write the integer out"
    return f"'{literal}' is not a number here: numbers are integers written out, no exponent", digits.start(), hint


_RADIX = {"x": ("hexadecimal", 16), "b": ("binary", 2), "o": ("octal", 8)}


def _radix(text: str, at: int) -> tuple[str, int, str] | None:
    """'0x10' read as the integer 0 and the name 'x10' (as '0b11', '0o10'): the error (message, offset, hint) saying
    that numbers are decimal, in the YAML reader's words for a YAML value written so, or None."""
    m = re.match(r"([xX][0-9a-fA-F_]+|[bB][01_]+|[oO][0-7_]+)(?![\w-])", text[at:])
    if m is None or at == 0 or text[at - 1] != "0" or (at >= 2 and (text[at - 2].isalnum() or text[at - 2] in "_.")):
        return None
    literal = "0" + m.group()
    form, base = _RADIX[m.group()[0].lower()]
    digits = m.group()[1:].replace("_", "")
    value = int(digits, base) if digits and len(digits) <= 16 else None
    return (f"'{literal}' is {form} notation for {value if value is not None else 'a number'}: tamp reads numbers "
            "as written, in decimal", at - 1, f"write {value}" if value is not None else "write it in decimal")


_OCTAL = frozenset("01234567_")


def _leading_zero(literal: str) -> tuple[str, str]:
    """(message, hint) for an integer that YAML 1.1 reads as octal, of another value than its decimal one ('010':
    8, not 10): refused, with the YAML reader's words for a number written so, so that '010' is no number in an
    expression either. One of the same value either way ('004', '00') or no octal ('09') is read as decimal."""
    digits = literal.replace("_", "")
    octal, decimal = int(digits, 8), digits.lstrip("0")
    return (f"'{literal}' is YAML 1.1's octal notation for {octal}: tamp reads numbers as written, in decimal",
            f"write {octal}, or {decimal} if that was meant: no leading zero")


def _char(ch: str) -> str:
    """A character as the user can find it: beyond ASCII its code point and name ('а' U+0430 CYRILLIC SMALL
    LETTER A), since a look-alike of a Latin letter is invisible in the message otherwise."""
    if ch.isascii():
        return repr(ch)
    import unicodedata  # an error's detail only

    return f"{ch!r} (U+{ord(ch):04X} {unicodedata.name(ch, 'unnamed')})"


# Letters of other alphabets that look like ASCII ones (Cyrillic, Greek): what a name typed or pasted with one
# was surely meant to be. Accented letters and other compatibility forms are found by NFKD.
_LOOK_ALIKES = str.maketrans(
    "\u0430\u0435\u0456\u0458\u043a\u043e\u0440\u0441\u0443\u0445\u0455\u0501\u04bb"  # Cyrillic а е і ј к о р с у х ѕ
    "\u0410\u0412\u0415\u0406\u0408\u041a\u041c\u041d\u041e\u0420\u0421\u0422\u0423\u0425\u0405"  # and capitals
    "\u03b1\u03b9\u03ba\u03bd\u03bf\u03c1\u03c5\u03c7"  # Greek α ι κ ν ο ρ υ χ
    "\u0391\u0392\u0395\u0396\u0397\u0399\u039a\u039c\u039d\u039f\u03a1\u03a4\u03a5\u03a7",  # and capitals
    "aeijkopcyxsdh"
    "ABEIJKMHOPCTYXS"
    "aikvopux"
    "ABEZHIKMNOPTYX")


def _plain_letter(ch: str) -> str:
    """The ASCII letter ``ch`` looks like ('a' for a Cyrillic '\u0430'), '' if none, ``ch`` itself if ASCII."""
    if ch.isascii():
        return ch
    import unicodedata  # an error's detail only

    plain = ch.translate(_LOOK_ALIKES)
    if plain == ch:
        plain = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode()
    return plain if len(plain) == 1 else ""


def ascii_look(text: str) -> str | None:
    """The ASCII text ``text`` looks like (':typing' for ':typ\u0456ng'), None if a character has no ASCII
    look-alike or ``text`` is ASCII already."""
    out = [_plain_letter(ch) for ch in text]
    twin = "".join(out)
    return twin if all(out) and twin != text else None


def ascii_twin(text: str) -> str | None:
    """The plain ASCII name ``text`` looks like ('bank' for 'b\u0430nk' with a Cyrillic '\u0430'), or None: a name
    with a look-alike letter is refused where it is declared, and its uses are surely written with the twin."""
    twin = ascii_look(text)
    return twin if twin is not None and is_plain_name(twin) else None


def look_alike_note(text: str) -> str:
    """"'\u0430' (U+0430 CYRILLIC SMALL LETTER A) looks like 'a'" for each letter of ``text`` beyond ASCII that has
    an ASCII look-alike: what a hint says, so that two names alike on screen are told apart."""
    odd = dict.fromkeys(ch for ch in text if not ch.isascii() and _plain_letter(ch))
    return ", ".join(f"{_char(ch)} looks like '{_plain_letter(ch)}'" for ch in odd)


def look_alike_hint(text: str, candidates) -> str | None:
    """A hint for ``text`` written with a look-alike letter whose ASCII twin is among ``candidates`` (':typ\u0456ng'
    for ':typing'): the letter named and the word to write; None otherwise."""
    twin = ascii_look(text) if not text.isascii() else None
    if twin is None or twin not in candidates:
        return None
    return f"{look_alike_note(text)}: write '{twin}'"


def _char_hint(ch: str) -> str | None:
    """What a character beyond ASCII usually is: a look-alike of an ASCII one."""
    if ch.isascii():
        return None
    if ch.translate(_LOOK_ALIKES) != ch:  # a Cyrillic or Greek letter that shows as the Latin one
        return f"names and operators are ASCII: it looks like '{_plain_letter(ch)}'; retype it"
    plain = _plain_letter(ch)
    return f"names and operators are ASCII: did you mean '{plain}'?" if plain else \
        "names and operators are ASCII; a look-alike from another alphabet? retype it"


def parse(text: str, kind: str = "formula") -> Expr:
    """Parse ``text`` as one of ``_STARTS``; raise ExprSyntaxError with an offset."""
    if kind not in _STARTS:
        raise ValueError(f"unknown expression kind {kind!r}")
    try:
        tree = _parser().parse(text, start=f"start_{kind}")
    except UnexpectedToken as e:
        tok = e.token
        offset = len(text) if tok.type == "$END" else (tok.start_pos or 0)
        exponent = _exponent(text, offset) if tok.type != "$END" else None
        if exponent is not None:
            raise ExprSyntaxError(*exponent) from None
        radix = _radix(text, offset) if tok.type != "$END" else None
        if radix is not None:
            raise ExprSyntaxError(*radix) from None
        # 'p and or q', 'and p': the stray 'or' or 'and' read as an atom, so the parser stops at the next name
        stray = re.search(r"(?<![\w?-])(and|or|implies)\s*$", text[:offset]) if tok.type != "$END" else None
        stray = _stray_operator(text, stray.start(1), stray.group(1), kind) if stray is not None else None
        if stray is not None:
            raise stray from None
        # 'farmer-аt' with a Cyrillic 'а': the lexer took 'farmer' and '-', so the token is not the cause
        near = re.search(r"[^\x00-\x7f]", text[offset:offset + len(str(tok)) + 1]) if tok.type != "$END" else None
        if near is not None:
            at = offset + near.start()
            raise ExprSyntaxError(f"unexpected character {_char(text[at])} in {kind}", at,
                                  _char_hint(text[at]) or f"expected {_HINTS[kind]}") from None
        msg = f"unexpected {_describe(tok)} in {kind}"
        raise ExprSyntaxError(msg, offset, f"expected {_HINTS[kind]}") from None
    except UnexpectedCharacters as e:
        at = e.pos_in_stream
        if text[at:at + 1] == "?" and not text[at + 1:at + 2].isascii():  # '?\u0430': the letter, not the '?'
            at += 1
        ch = text[at] if at < len(text) else "?"
        fraction = re.match(r"[0-9]*\.[0-9]+", text[at:]) if ch == "." and at and text[at - 1].isdigit() else None
        if fraction:  # '1.5': the integer part is a token already
            start = at - len(re.search(r"[0-9][0-9_]*$", text[:at]).group())
            raise ExprSyntaxError(f"'{text[start:at]}{fraction.group()}' is a fraction: numbers are integers here",
                                  start, "scale the quantity to whole units, e.g. tenths or cents") from None
        raise ExprSyntaxError(f"unexpected character {_char(ch)} in {kind}", at,
                              _char_hint(ch) or f"expected {_HINTS[kind]}") from None
    except UnexpectedInput as e:  # pragma: no cover - other lark input errors
        raise ExprSyntaxError(f"malformed {kind}", getattr(e, "pos_in_stream", 0) or 0,
                              f"expected {_HINTS[kind]}") from None
    except LarkError as e:  # pragma: no cover
        raise ExprSyntaxError(f"malformed {kind}: {e}", 0, f"expected {_HINTS[kind]}") from None
    except RecursionError:
        raise ExprSyntaxError(f"the {kind} is nested too deeply", 0, "simplify the expression") from None
    if _OPERATOR_WORD.search(text):  # 'and implies p' parses, 'and' read as a name: the operator is the mistake
        for name, at in _keyword_names(tree):  # one last ('p and or') is left to the checker: 'a keyword here'
            stray = _stray_operator(text, at, name, kind) if text[at + len(name):].strip() else None
            if stray is not None:
                raise stray
    if _depth(tree) > MAX_DEPTH:
        raise ExprSyntaxError(f"the {kind} is nested more than {MAX_DEPTH} levels deep", 0,
                              "simplify the expression")
    try:
        return _ToAst().transform(_balance(tree))
    except VisitError as e:
        if isinstance(e.orig_exc, ExprSyntaxError):
            raise e.orig_exc from None
        raise
    except RecursionError:  # pragma: no cover - guarded by the depth check
        raise ExprSyntaxError(f"the {kind} is nested too deeply", 0, "simplify the expression") from None


_OPERATOR_WORD = re.compile(r"(?<![\w?-])(?:and|or|implies)(?![\w-])")


def _keyword_names(tree: Tree):
    """(word, offset) of each 'and', 'or' or 'implies' the parser took as a name (the lexer reads a keyword
    where no operator fits as a NAME): never meant, since no name is a keyword."""
    stack = [tree]
    while stack:
        node = stack.pop()
        for c in node.children:
            if isinstance(c, Tree):
                stack.append(c)
            elif isinstance(c, Token) and c.type == "NAME" and c in ("and", "or", "implies"):
                yield str(c), c.start_pos or 0


def _stray_operator(text: str, at: int, word: str, kind: str) -> ExprSyntaxError | None:
    """The error for the operator ``word`` at ``at`` with no formula before it: right after another operator
    ('p and implies q'), or first ('and p', '(or q)'); None when a formula comes before it."""
    before = text[:at].rstrip()
    prev = re.search(r"(?<![\w?-])(and|or|not|implies)$", before)
    if prev is not None:
        return ExprSyntaxError(f"'{word}' right after '{prev.group(1)}' in {kind}", at,
                               "two operators in a row: remove one, or put a formula between them")
    if not before or before[-1] in "(,:" or re.search(r"(?<![\w?-])(forbid|always)$", before):
        example = "p implies q" if word == "implies" else f"p {word} q"
        return ExprSyntaxError(f"'{word}' with no formula before it in {kind}", at,
                               f"'{word}' joins two formulas ('{example}'): give the one before it, or remove "
                               f"'{word}'")
    return None


MAX_DIGITS = 1000  # of a number: far beyond the 64-bit integers tamp computes with, below Python's 4,300
MAX_DEPTH = 100  # later stages walk expressions recursively: keep far below Python's recursion limit


def _chain(node) -> str | None:
    """The chain a parse-tree node belongs to: 'and', 'or', '+' or '*' (associative), else None."""
    data = getattr(node, "data", None)
    if data in ("and_", "or_"):
        return data
    if data == "arith":
        op = str(node.children[1].children[0])
        return op if op in "+*" else None
    return None


def _depth(tree) -> int:
    """Real nesting depth of a parse tree, without recursion.

    A chain of one associative operator (``a and b and c``, ``x + y + z``)
    is one level however long it is: only parentheses, other operators,
    quantifiers and calls nest.
    """
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        key = _chain(node)
        for i, c in enumerate(getattr(node, "children", ())):
            if hasattr(c, "children"):
                stack.append((c, d if key is not None and i == 0 and _chain(c) == key else d + 1))
    return deepest


def _balance(tree: Tree) -> Tree:
    """Rebuild every chain of one associative operator as a balanced tree (in place).

    The grammar makes ``a + b + c + ...`` a left spine as deep as it is long;
    balanced, 10,000 terms are 14 levels, so nothing downstream recurses deeply.
    ``and``/``or`` are flattened by the transformer; ``+``/``*`` are exact on integers.
    """
    stack = [tree]
    while stack:
        node = stack.pop()
        key = _chain(node)
        if key is not None and _chain(node.children[0]) == key:
            items, op = [], node.children[1] if node.data == "arith" else None
            spine = node
            while _chain(spine) == key:
                items.append(spine.children[-1])
                spine = spine.children[0]
            items.append(spine)
            node.children = _balanced(node.data, op, items[::-1]).children
            stack.extend(c for c in items if isinstance(c, Tree))  # not the new inner nodes: they are balanced
        else:
            stack.extend(c for c in node.children if isinstance(c, Tree))
    return tree


def _balanced(data: str, op: Tree | None, items: list) -> Tree:
    mid = len(items) // 2
    left = items[0] if mid == 1 else _balanced(data, op, items[:mid])
    right = items[mid] if len(items) - mid == 1 else _balanced(data, op, items[mid:])
    middle = [Tree(op.data, list(op.children))] if op is not None else []
    return Tree(data, [left, *middle, right])


def free_vars(e: Expr) -> set[str]:
    """Variables used in ``e`` and not bound by a quantifier inside it."""
    if isinstance(e, Var):
        return {e.name}
    if isinstance(e, Quantified):
        inner = free_vars(e.body)
        for d in e.variables:
            if isinstance(d.type, TypeRange):
                inner |= free_vars(d.type.low) | free_vars(d.type.high)
        return inner - {d.name for d in e.variables}
    if isinstance(e, Effect) and e.variables:
        inner = set().union(*(free_vars(c) for c in children(e)))
        return inner - {d.name for d in e.variables}
    out: set[str] = set()
    for child in children(e):
        out |= free_vars(child)
    return out


def children(e: Expr) -> tuple[Expr, ...]:
    """Direct sub-expressions, for generic walks."""
    if isinstance(e, (Call, Atom, FTerm, Builtin)):
        return e.args
    if isinstance(e, (Arith, Compare, Implies)):
        return (e.left, e.right)
    if isinstance(e, (Negate, Not)):
        return (e.operand,)
    if isinstance(e, (And, Or)):
        return e.operands
    if isinstance(e, Quantified):
        return (e.body,)
    if isinstance(e, TypeRange):
        return (e.low, e.high)
    if isinstance(e, Effect):
        return (e.target,) + ((e.value,) if e.value is not None else ()) + \
            ((e.condition,) if e.condition is not None else ())
    if isinstance(e, InitEntry):
        return (e.target,) + ((e.value,) if e.value is not None else ())
    if isinstance(e, ConstraintExpr):
        return (e.formula,)
    return ()


def walk(e: Expr):
    """Every sub-expression of ``e``, ``e`` included (depth first, no recursion: nesting may be deep)."""
    stack = [e]
    while stack:
        x = stack.pop()
        yield x
        stack.extend(children(x))


def unparse(e: Expr) -> str:
    """Readable text for an expression (used in messages and displays)."""
    if isinstance(e, Int):
        return str(e.value)
    if isinstance(e, Var):
        return f"?{e.name}"
    if isinstance(e, (Name, Obj, Num)):
        return e.name
    if isinstance(e, Atom) and not e.args:
        return e.pred
    if isinstance(e, (Call, Atom, FTerm, Builtin)):
        name = e.name if isinstance(e, Call) else e.pred if isinstance(e, Atom) else e.func
        return f"{name}({', '.join(unparse(a) for a in e.args)})"
    if isinstance(e, Arith):
        return f"({unparse(e.left)} {e.op} {unparse(e.right)})"
    if isinstance(e, Negate):
        return f"-{unparse(e.operand)}"
    if isinstance(e, Compare):
        return f"{unparse(e.left)} {e.op} {unparse(e.right)}"
    if isinstance(e, BoolConst):
        return "true" if e.value else "false"
    if isinstance(e, Not):
        return f"not {_paren(e.operand)}"
    if isinstance(e, And):
        return " and ".join(_paren(o) for o in e.operands)
    if isinstance(e, Or):
        return " or ".join(_paren(o) for o in e.operands)
    if isinstance(e, Implies):
        return f"{_paren(e.left)} implies {_paren(e.right)}"
    if isinstance(e, Quantified):
        decls = ", ".join(f"?{d.name} - {d.type if isinstance(d.type, str) else unparse(d.type)}"
                          for d in e.variables)
        return f"{e.kind} {decls}: {unparse(e.body)}"
    if isinstance(e, TypeRange):
        return f"{unparse(e.low)}..{unparse(e.high)}"
    if isinstance(e, Effect) and (e.condition is not None or e.variables):
        plain = unparse(dataclasses.replace(e, condition=None, variables=()))
        decls = ", ".join(f"?{d.name} - {d.type}" for d in e.variables)
        where = f"forall {decls}: " if e.variables else ""
        return f"{where}{plain} when {unparse(e.condition)}" if e.condition is not None else f"{where}{plain}"
    if isinstance(e, Effect):
        if e.kind == "add":
            return unparse(e.target)
        if e.kind == "del":
            return f"not {unparse(e.target)}"
        op = {"increase": "+=", "decrease": "-=", "assign": ":="}[e.kind]
        return f"{unparse(e.target)} {op} {unparse(e.value)}"
    if isinstance(e, ConstraintExpr):
        return f"{e.mode} {unparse(e.formula)}"
    return repr(e)


def _paren(e: Expr) -> str:
    s = unparse(e)
    return f"({s})" if isinstance(e, (And, Or, Implies, Quantified)) else s



if __name__ == "__main__":  # python -m tamp.lang.expr: rebuild the shipped parser
    save_parser()
    print(f"wrote {PARSER_FILE} ({parser_key().decode()})")
