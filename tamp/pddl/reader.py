"""PDDL domain and problem files -> tamp's checked model.

Formulas are translated into the same unresolved expression nodes the YAML
reader parses (``Call``, ``Name``, ``Var``, ...) with the file offset as
``pos``, then resolved and type-checked by ``check.Resolver``: one checker
for both syntaxes, and every message located in the PDDL file. What tamp's
model cannot hold is refused where it is written, naming the requirement.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from fractions import Fraction

from tamp.errors import ErrorList, InputError
from tamp.lang import expr as E
from tamp.lang.check import Resolver, located_reporter, located_warner, order_hint, suggest
from tamp.lang.load import VALUE_LIMIT, ground_name
from tamp.lang.model import (INT_TYPE, LOCATED_VALUE, ROOT_TYPE, Action, Domain, LazyLocations, Parameter, Problem,
                             Signature, show_int)
from tamp.pddl.sexp import Source, SList, Sym, parse
from tamp.words import plural


SUPPORTED = (":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions", ":equality",
             ":existential-preconditions", ":universal-preconditions", ":quantified-preconditions",
             ":conditional-effects", ":adl", ":action-costs", ":numeric-fluents", ":fluents", ":constants")
SUPPORTED_TEXT = ", ".join(SUPPORTED)
# what each refused requirement is, for the message
REFUSED = {
    ":durative-actions": "durative actions (temporal planning)",
    ":duration-inequalities": "duration inequalities (temporal planning)",
    ":continuous-effects": "continuous effects (temporal planning)",
    ":derived-predicates": "derived predicates (axioms)",
    ":timed-initial-literals": "timed initial literals",
    ":preferences": "preferences (soft goals)",
    ":constraints": "state-trajectory constraints",
    ":object-fluents": "object-valued functions",
    ":timed-initial-fluents": "timed initial fluents",
}
_SECTIONS_REFUSED = {":durative-action": ":durative-actions", ":derived": ":derived-predicates",
                     ":constraints": ":constraints", ":process": "processes (PDDL+)", ":event": "events (PDDL+)"}
TOTAL_COST = "total-cost"
# sections that only declare: a repeat is read as a continuation (with a warning); any other repeat is refused
MERGED = frozenset({":requirements", ":types", ":constants", ":predicates", ":functions", ":objects", ":init"})
_CMP = {"=": "=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}
_ARITH = {"+", "-", "*"}


@dataclass(frozen=True)
class PddlProblem:
    """A problem and whether it asks to minimise total-cost (else every action costs 1, as in PDDL)."""

    problem: Problem
    minimize_cost: bool


PDDL_NAME = re.compile(r"[a-z][a-z0-9_-]*\Z")  # the BNF's <name> (lower-cased)


class _Reader:
    def __init__(self, text: str, file: str):
        self.src = Source(text, file)
        self.file = file
        self.errors: list[InputError] = []
        self.as_var: set[str] = set()  # parameters written without '?' in the action being read
        self.redeclared: set[str] = set()  # constants listed again among the objects
        self.look_alikes: dict[str, tuple[Sym, str]] = {}  # ASCII twin -> (a look-alike name, 'the type ...')
        self.var_twins: dict[str, tuple[Sym, str]] = {}  # the same for the quantified variables of a formula
        # "not a standard PDDL name" for a name with a look-alike letter: said at the end unless its uses make
        # it an error (``finish``), which says more, so that one name gets one message
        self.deferred: list[tuple[Sym, str, str]] = []

    # -- errors
    def err(self, msg: str, hint: str, at) -> None:
        self.errors.append(self.src.error(msg, hint, getattr(at, "pos", 0)))

    def refuse(self, what: str, at, hint: str = "") -> None:
        self.err(f"{what} is not supported", hint or f"tamp reads the PDDL fragment {SUPPORTED_TEXT}", at)

    def warn(self, msg: str, hint: str, at) -> None:
        """Legal for tamp but not standard PDDL: said once, on stderr, located."""
        located_warner(self.src.loc)(msg, hint, getattr(at, "pos", 0))

    def warn_twice(self, key: str, s: SList, first: SList) -> None:
        self.warn(f"a second '({key} ...)' section: read as part of the first",
                  f"the first is at {self._at(first)}; standard PDDL has each section once: join them", s)

    def finish(self) -> None:
        used = {m.group(1) for e in self.errors for m in [_UNKNOWN.match(e.message)] if m} & set(self.look_alikes)
        folded = {id(self.look_alikes[t][0]) for t in used}
        for n, msg, hint in self.deferred:
            if id(n) not in folded:
                self.warn(msg, hint, n)
        self.deferred = []
        if self.errors:
            self.errors = fold_look_alikes(self.errors, self.look_alikes, _UNKNOWN, self.src)
            self.errors.sort(key=lambda e: (e.location.line, e.location.col))
            raise ErrorList(self.errors)

    def fatal(self, msg: str, hint: str, at):
        self.err(msg, hint, at)
        self.finish()

    def _at(self, x) -> str:
        """'LINE:COL' of ``x`` in this file, for a hint that points at an earlier place."""
        loc = self.src.loc(x.pos)
        return f"{loc.line}:{loc.col}"

    def reporter(self):
        return located_reporter(self.errors, self.src.loc)

    # -- the frame: (define (KIND NAME) (:section ...) ...)
    def top(self, kind: str) -> tuple[Sym, list[SList]]:
        exprs = parse(self.src)
        if not exprs:
            self.fatal(f"the file is empty: expected '(define ({kind} NAME) ...)'", "", None)
        d = exprs[0]
        if not isinstance(d, SList) or not d or d[0] != "define":
            self.fatal(f"expected '(define ({kind} NAME) ...)'", "a PDDL file is one 'define' form", d)
        for extra in exprs[1:]:
            self.err("text after the closing ')' of 'define'", "a PDDL file holds one domain or one problem", extra)
        head = d[1] if len(d) > 1 else None
        if not isinstance(head, SList) or len(head) != 2 or not isinstance(head[1], Sym):
            self.fatal(f"expected '({kind} NAME)' after 'define'", "", head if head is not None else d)
        if head[0] != kind:
            other = "problem" if kind == "domain" else "domain"
            if head[0] == other:
                order = order_hint("give the domain first" if kind == "domain" else "give the problem second")
                self.fatal(f"this is a {other} file, given where the {kind} belongs", order, head)
            self.fatal(f"expected '({kind} NAME)', got '({head[0]} ...)'", "", head)
        if self.name(head[1], kind) and not head[1].isascii() and E.ascii_twin(str(head[1])) is not None:
            self.refuse_look_alike(head[1], f"{kind} name")  # it names the puzzle in every output: as in YAML
        sections = []
        for s in d[2:]:
            if not isinstance(s, SList) or not s or not isinstance(s[0], Sym) or not s[0].startswith(":"):
                self.err("expected a section such as '(:requirements ...)'", "", s)
                continue
            sections.append(s)
        return head[1], sections

    def section_key(self, s: SList, known: tuple[str, ...]) -> str:
        """The section's keyword; a misspelt one (':predicate', ':goals') is reported and read as meant,
        so that what it declares raises no further errors."""
        key = str(s[0])
        if key in known:
            return key
        close = difflib.get_close_matches(key, known, n=1)
        if close and close[0] in DOMAIN_SECTIONS + PROBLEM_SECTIONS:
            self.err(f"unknown section '{key}'", E.look_alike_hint(key, close) or f"did you mean '{close[0]}'?", s)
            return close[0]
        return key

    def name(self, n: Sym, what: str) -> bool:
        """A '"' cannot be part of a name (PDDL has no strings): refused; other non-BNF names are warned of."""
        if '"' in n:
            self.err(f"the {what} name {n} holds '\"'", "PDDL names are words, not quoted strings: drop the quotes", n)
            return False
        if not PDDL_NAME.match(n) and not n.startswith("?"):
            msg, hint = (f"'{n}' is not a standard PDDL name", "PDDL names are a letter, then letters, digits, '-' "
                         "and '_'; other planners may refuse it")
            if not n.isascii() and E.ascii_twin(str(n)) is not None:
                self.deferred.append((n, msg, hint))
            else:
                self.warn(msg, hint, n)
        return True

    def refuse_look_alike(self, n: Sym, what: str) -> None:
        """A name with a look-alike letter that no use in the files checks ('dr\u0456ve', a Cyrillic '\u0456'): it
        is shown in plans and messages as the ASCII name it is not, so it is refused, the letter named (as the
        YAML reader refuses every declared name with one)."""
        odd = next(c for c in n if not c.isascii())
        self.deferred = [d for d in self.deferred if d[0] is not n]
        self.err(f"'{n}' is not a valid {what}: it has the character {E._char(odd)}",
                 f"names are ASCII: write '{E.ascii_twin(str(n))}'", n)

    def declare_objects(self, s: SList, types: dict, into: dict, what: str, clash: dict,
                        constants: Mapping[str, str] = {}) -> None:
        """Typed names into ``into``; an unknown type is said once per section, its objects get the type None
        (which the checks after take as 'already reported'). A domain constant listed again among the objects
        with its type is one object, as planners read it (no warning)."""
        said: set[str] = set()
        for n, t in self.typed_list(list(s[1:]), f"{what} name"):
            if not self.name(n, what):
                continue
            if n in E.KEYWORDS:
                self.err(f"'{n}' is reserved in tamp and cannot name an {what}", "rename the " + what + ": tamp's "
                         "formulas reserve " + ", ".join(sorted(E.KEYWORDS)), n)
                into[str(n)] = None  # its uses raise nothing more
                continue
            self.note_look_alike(n, what, into)
            if t not in types:
                if t not in said:
                    self.err(f"unknown type '{t}' of {what} '{n}'", suggest(t, types), n)
                    said.add(t)
                t = None
            if n in into:
                if into[n] != t:
                    self.err(f"'{n}' is declared twice, as {into[n]} and as {t}", "declare it once", n)
                elif n not in constants or n in self.redeclared:
                    self.warn(f"the {what} '{n}' is declared twice", "declare it once", n)
                self.redeclared.add(str(n))
                continue
            if n in clash:
                self.err(f"the {what} '{n}' has the name of a predicate or function",
                         f"tamp's model keeps one namespace: rename the {what}", n)
                into[str(n)] = None  # as a reserved name: its uses as an argument raise nothing more
                continue
            into[str(n)] = t

    def note_look_alike(self, n: Sym, what: str, declared: Mapping) -> None:
        """A name declared with a letter of another alphabet that looks like an ASCII one ('c\u0456ty' with a
        Cyrillic '\u0456'): legal, but when its uses write the ASCII twin ('city'), those errors are one, said here
        (``finish``)."""
        if not n.isascii():
            twin = E.ascii_twin(str(n))
            if twin is not None and twin not in declared:
                self.look_alikes.setdefault(twin, (n, f"the {what} '{n}'"))

    def requirements(self, s: SList) -> None:
        for r in s[1:]:
            if not isinstance(r, Sym):
                self.err("expected a requirement such as ':strips'", "", r)
            elif r in REFUSED:
                self.refuse(f"the requirement '{r}' ({REFUSED[r]})", r)
            elif r not in SUPPORTED:
                close = difflib.get_close_matches(str(r), SUPPORTED + tuple(REFUSED), n=1)
                self.err(f"unknown requirement '{r}'", E.look_alike_hint(str(r), SUPPORTED + tuple(REFUSED)) or
                         (f"did you mean '{close[0]}'?" if close else f"tamp reads {SUPPORTED_TEXT}"), r)

    # -- typed lists: a b - t c ?x - u
    def typed_list(self, items: list, what: str, variables: bool = False) -> list[tuple[Sym, str]]:
        out: list[tuple[Sym, str]] = []
        pending: list[Sym] = []
        i = 0
        while i < len(items):
            x = items[i]
            if isinstance(x, SList):
                self.err(f"expected a {what}, got a list", "", x)
                i += 1
                continue
            if x == "-":
                t = items[i + 1] if i + 1 < len(items) else None
                if t is None:
                    self.err("'-' must be followed by a type", "", x)
                    break
                if isinstance(t, SList):
                    if t and t[0] == "either":
                        self.refuse("'either' types", t, "declare a common supertype and use it instead")
                    else:
                        self.err("expected a type name after '-'", "", t)
                    tname = ROOT_TYPE
                else:
                    tname = str(t)
                if not pending:
                    self.err(f"'- {tname}' types nothing", f"write 'NAME - {tname}'", x)
                out.extend((p, tname) for p in pending)
                pending = []
                i += 2
                continue
            if variables and not x.startswith("?"):
                self.err(f"expected a variable such as '?x', got '{_echo(x)}'", "variables start with '?'", x)
            elif not variables and x.startswith("?"):
                self.err(f"expected a name, got the variable '{x}'", "", x)
            pending.append(x)
            i += 1
        out.extend((p, ROOT_TYPE) for p in pending)
        return out

    # -- formulas -> unresolved tamp expressions
    def term(self, x) -> E.Expr | None:
        if isinstance(x, Sym):
            if x.startswith("?"):
                return E.Var(x[1:], pos=x.pos)
            if _too_long(x):
                self.err(*_long_number(x), x)
                return None
            num = _number(x)
            if num is not None:
                if num.denominator != 1:
                    self.refuse(f"the real number {_echo(x)} (real-valued fluents)", x,
                                "tamp's numeric state is integer: scale the quantities to integers")
                    return None
                return E.Int(int(num), pos=x.pos)
            if x in self.as_var:
                return E.Var(str(x), pos=x.pos)
            return E.Name(str(x), pos=x.pos)
        if not x:
            self.err("expected a term, got '()'", "", x)
            return None
        head = x[0]
        if isinstance(head, SList):
            self.err("expected a function or an operator after '('", "", head)
            return None
        if head in _ARITH:
            args = [self.term(a) for a in x[1:]]
            if any(a is None for a in args):
                return None
            if head == "-" and len(args) == 1:
                return E.Negate(args[0], pos=x.pos)
            if len(args) < 2 or (head == "-" and len(args) != 2):
                self.err(f"'{head}' takes {'two' if head == '-' else 'two or more'} arguments, got {len(args)}",
                         "", x)
                return None
            out = args[0]
            for a in args[1:]:
                out = E.Arith(str(head), out, a, pos=x.pos)
            return out
        if head == "/":
            self.refuse("division '/'", head, "tamp's numbers are integers: division is left out")
            return None
        args = [self.term(a) for a in x[1:]]
        if any(a is None for a in args):
            return None
        return E.Call(str(head), tuple(args), pos=x.pos)

    def formula(self, x, where: str) -> E.Expr | None:
        if isinstance(x, Sym):
            self.err(f"expected a formula in {where}, got '{_echo(x)}'", "write an atom in parentheses: '(p ?x)'", x)
            return None
        if not x:
            return E.BoolConst(True, pos=x.pos)
        head = x[0]
        if isinstance(head, SList):
            self.err(f"expected a predicate or a connective after '(' in {where}", "", head)
            return None
        rest = x[1:]
        if head in ("and", "or"):
            parts = [self.formula(a, where) for a in rest]
            if any(p is None for p in parts):
                return None
            if not parts:
                return E.BoolConst(head == "and", pos=x.pos)
            if len(parts) == 1:
                return parts[0]
            return (E.And if head == "and" else E.Or)(tuple(parts), pos=x.pos)
        if head == "not":
            if len(rest) != 1:
                self.err(f"'not' takes one formula, got {len(rest)}", "", x)
                return None
            inner = self.formula(rest[0], where)
            return None if inner is None else E.Not(inner, pos=x.pos)
        if head == "imply":
            if len(rest) != 2:
                self.err(f"'imply' takes two formulas, got {len(rest)}", "", x)
                return None
            a, b = self.formula(rest[0], where), self.formula(rest[1], where)
            return None if a is None or b is None else E.Implies(a, b, pos=x.pos)
        if head in ("exists", "forall"):
            decls = self.quantifier_vars(x, str(head))
            if decls is None:
                return None
            body = self.formula(rest[1], where)
            return None if body is None else E.Quantified(str(head), decls, body, pos=x.pos)
        if head in _CMP:
            if len(rest) != 2:
                self.err(f"'{head}' takes two arguments, got {len(rest)}", "", x)
                return None
            a, b = self.term(rest[0]), self.term(rest[1])
            return None if a is None or b is None else E.Compare(_CMP[head], a, b, pos=x.pos)
        if head == "preference":
            self.refuse("'preference' (the requirement ':preferences')", head)
            return None
        if head in ("at", "over") and len(rest) == 2 and isinstance(rest[1], SList) and \
                rest[0] in ("start", "end", "all"):
            self.refuse(f"the temporal qualifier '({head} ...)' (the requirement ':durative-actions')", head)
            return None
        if head in ("when", "increase", "decrease", "assign"):
            self.err(f"'{head}' is an effect, not a formula", f"it belongs in ':effect', not in {where}", head)
            return None
        args = [self.term(a) for a in rest]
        if any(a is None for a in args):
            return None
        return E.Call(str(head), tuple(args), pos=x.pos)

    def quantifier_vars(self, x: SList, kind: str) -> tuple[E.VarDecl, ...] | None:
        if len(x) != 3 or not isinstance(x[1], SList):
            self.err(f"expected '({kind} (?x - type ...) BODY)'", "", x)
            return None
        decls = self.typed_list(list(x[1]), "variable", variables=True)
        if not decls:
            self.err(f"'{kind}' declares no variable", "", x)
            return None
        for v, _ in decls:  # '?\u043ek' with a Cyrillic '\u043e': its uses written '?ok' are one error (``fold_vars``)
            twin = E.ascii_twin(str(v)[1:]) if not v.isascii() and v.startswith("?") else None
            if twin is not None:
                self.var_twins.setdefault(twin, (v, f"the variable '{v}'"))
        return tuple(E.VarDecl(v[1:], t, pos=v.pos) for v, t in decls)


DOMAIN_SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions", ":action")
PROBLEM_SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric")


def _section_hint(key: str, sections: tuple[str, ...]) -> str:
    close = difflib.get_close_matches(key, sections, n=1)
    return f"did you mean '{close[0]}'?" if close else "sections: " + ", ".join(sections)


def _pddl_term(e: E.Expr) -> str:
    """'(fuel ?t)': a resolved function term as PDDL writes it, for a message."""
    if isinstance(e, E.FTerm):
        return "(" + " ".join([e.func, *map(_pddl_term, e.args)]) + ")"
    if isinstance(e, E.Var):
        return f"?{e.name}"
    return e.name if isinstance(e, E.Obj) else E.unparse(e)


def _constant(e: E.Expr) -> int | None:
    """The value of an integer literal or a negated one, else None."""
    if isinstance(e, E.Int):
        return e.value
    if isinstance(e, E.Negate) and isinstance(e.operand, E.Int):
        return -e.operand.value
    return None


def _echo(x) -> str:
    """A symbol as a message shows it: whole, or past 40 characters its start and its length (a number of
    2,000 digits is not echoed whole, as the YAML reader's messages do not)."""
    text = str(x)
    if len(text) <= 40:
        return text
    what = f"a number of {sum(c.isdigit() for c in text):,} digits" if _numeral(text) else f"{len(text):,} characters"
    return f"{text[:12]}... ({what})"


def _numeral(text: str) -> bool:
    """Whether ``text`` is written as a number: digits, with a sign and one '.' at most."""
    digits = text[1:] if text[:1] in "+-" else text
    return digits.replace(".", "", 1).isdigit()


def _long_number(x) -> tuple[str, str]:
    """The error (message, hint) for a number too long to read, worded as the expression parser's."""
    return (f"the number {str(x)[:8]}... has {sum(c.isdigit() for c in str(x)):,} digits, more than "
            f"{E.MAX_DIGITS:,}", "tamp computes with 64-bit integers: give a smaller number")


def _too_long(x) -> bool:
    """A number of more digits than expressions take (Python cannot even read one past 4,300)."""
    return len(x) > E.MAX_DIGITS and _numeral(str(x))


_UNKNOWN = re.compile(r"unknown (?:type|object|name|predicate or function|predicate|function) '([^']+)'")
_UNBOUND = re.compile(r"unbound variable '\?([^']+)'")


def fold_look_alikes(errors: list[InputError], twins: dict[str, tuple[Sym, str]], pattern: re.Pattern,
                     src: Source, prefix: str = "") -> list[InputError]:
    """``errors`` with those about a name in ``twins`` (``pattern`` matching the message, its group the name)
    replaced by one error per name, at the declaration whose look-alike letter explains them."""
    if not twins:
        return errors
    kept, uses = [], {}
    for e in errors:
        m = pattern.match(e.message)
        if m is not None and m.group(1) in twins:
            uses[m.group(1)] = uses.get(m.group(1), 0) + 1
        else:
            kept.append(e)
    for twin, k in uses.items():
        n, what = twins[twin]
        odd = next(c for c in n if not c.isascii())
        kept.append(src.error(f"{what} is declared with the character {E._char(odd)}, but "
                              f"{'its use writes' if k == 1 else f'its {k:,} uses write'} '{prefix}{twin}'",
                              f"names are ASCII: write '{prefix}{twin}' where it is declared", n.pos))
    return kept


def _sym(text: str, pos: int) -> Sym:
    s = Sym(text)
    s.pos = pos
    return s


def _a(noun: str) -> str:
    """'an object', 'a block'."""
    return f"{'an' if noun[:1] in 'aeiou' else 'a'} {noun}"


def _number(s: str) -> Fraction | None:
    if not s or not (s[0].isdigit() or (s[0] in "+-." and len(s) > 1)):
        return None
    try:
        return Fraction(s)
    except (ValueError, ZeroDivisionError):
        return None


# ------------------------------------------------------------------ domain


class _DomainReader(_Reader):
    def read(self) -> Domain:
        self.has_cost: list[bool] = []
        self.type_decls: dict[str, tuple[Sym, str]] = {}
        name, sections = self.top("domain")
        types: dict[str, str | None] = {ROOT_TYPE: None}
        constants: dict[str, str] = {}
        predicates: dict[str, Signature] = {}
        functions: dict[str, Signature] = {}
        action_forms: list[SList] = []
        seen: dict[str, SList] = {}
        for s in sections:
            key = self.section_key(s, DOMAIN_SECTIONS + tuple(_SECTIONS_REFUSED))
            if key in seen and key in MERGED:
                self.warn_twice(key, s, seen[key])
            seen.setdefault(key, s)
            if key == ":requirements":
                self.requirements(s)
            elif key == ":types":
                self.types(s, types)
            elif key == ":constants":
                self.objects(s, types, constants, "constant")
            elif key == ":predicates":
                self.signatures(s, types, predicates)
            elif key == ":functions":
                self.functions(s, types, functions)
            elif key == ":action":
                action_forms.append(s)
            elif key in _SECTIONS_REFUSED:
                req = _SECTIONS_REFUSED[key]
                what = REFUSED.get(req, req)
                self.refuse(f"'({key} ...)': {what}" + (f" (the requirement '{req}')" if req in REFUSED else ""), s)
            else:
                self.err(f"unknown domain section '{key}'", _section_hint(key, DOMAIN_SECTIONS), s)
        for n in sorted(set(predicates) & set(functions)):
            self.err(f"'{n}' is declared both as a predicate and as a function", "rename one", functions[n].loc)
        for n in constants:
            if n in predicates or n in functions:
                at = next((x for x in seen[":constants"][1:] if x == n), seen[":constants"])
                self.err(f"the constant '{n}' has the name of a predicate or function",
                         "tamp's model keeps one namespace: rename one", at)
        sig = {"types": types, "predicates": predicates, "functions": functions}
        actions: dict[str, Action] = {}
        for form in action_forms:
            a = self.action(form, sig, constants)
            self.has_cost.append(bool(a is not None and a.cost != E.Int(0)))
            if a is not None:
                if a.name in actions:
                    self.err(f"a second action '{a.name}'", "give each action its own name", form)
                actions[a.name] = a
        self.finish()
        domain = Domain(str(name), types, constants, predicates, functions, {}, actions, {}, self.file)
        return domain if any(self.has_cost) else unit_costs(domain)

    def types(self, s: SList, types: dict) -> None:
        declared = self.typed_list(list(s[1:]), "type name")
        for n, parent in declared:
            if n == INT_TYPE:
                self.err("'int' is a type built into tamp and cannot be declared", "rename the type", n)
                continue
            if n == ROOT_TYPE:
                continue
            first = self.type_decls.get(str(n))
            if first is not None:
                if first[1] != parent:
                    self.err(f"the type '{n}' is declared twice, below {first[1]} and below {parent}",
                             f"the first is at {self._at(first[0])}: declare it once", n)
                else:
                    self.warn(f"the type '{n}' is declared twice", f"the first is at {self._at(first[0])}", n)
                continue
            self.type_decls[str(n)] = (n, parent)
            types[str(n)] = parent
            self.note_look_alike(n, "type", types)
        for n, parent in declared:  # a parent used but not declared is a type below 'object', as planners read it
            if parent not in types:
                types[parent] = ROOT_TYPE
        for n in list(types):
            path, t = [], n
            while t is not None and t not in path:
                path.append(t)
                t = types.get(t)
            if t is not None:
                at = next((x for x, _ in declared if x == t), s)
                self.err(f"the types {' - '.join(path[path.index(t):] + [t])} form a cycle", "types form a tree", at)
                types[t] = ROOT_TYPE

    def objects(self, s: SList, types: dict, into: dict, what: str) -> None:
        self.declare_objects(s, types, into, what, {})

    def signatures(self, s: SList, types: dict, into: dict) -> None:
        for p in s[1:]:
            if not isinstance(p, SList) or not p or not isinstance(p[0], Sym):
                self.err("expected a predicate such as '(at ?x - item ?b - bank)'", "", p)
                continue
            self.signature(p, types, into, "predicate")

    def signature(self, p: SList, types: dict, into: dict, what: str) -> None:
        n = str(p[0])
        if n in into:
            self.err(f"{what} '{n}' is declared twice", "declare it once", p)
            return
        if n in E.KEYWORDS or n in E.BUILTINS:
            self.err(f"'{n}' is reserved in tamp and cannot name a {what}", "rename it", p)
            return
        arg_types = []
        for v, t in self.typed_list(list(p[1:]), "variable", variables=True):
            if t not in types:
                self.err(f"unknown type '{t}' in {what} '{n}'", suggest(t, types), v)
                t = ROOT_TYPE
            arg_types.append(t)
        into[n] = Signature(n, tuple(arg_types), self.src.loc(p.pos))
        self.note_look_alike(p[0], what, into)

    def functions(self, s: SList, types: dict, into: dict) -> None:
        items = list(s[1:])
        i = 0
        while i < len(items):
            f = items[i]
            if not isinstance(f, SList) or not f or not isinstance(f[0], Sym):
                self.err("expected a function such as '(fuel ?t - truck) - number'", "", f)
                i += 1
                continue
            ftype = None
            if i + 1 < len(items) and items[i + 1] == "-":
                if i + 2 >= len(items):
                    self.err("'-' must be followed by a type", "write '- number'", items[i + 1])
                    break
                ftype = items[i + 2]
                i += 3
            else:
                i += 1
            if ftype in ("int", "integer"):
                self.warn(f"'- {ftype}' is not standard PDDL", "write '- number'; tamp's numbers are integers "
                          "either way", ftype)
            if ftype is not None and ftype not in ("number", "int", "integer"):
                self.refuse(f"the object-valued function '{f[0]}' (the requirement ':object-fluents')",
                            ftype if isinstance(ftype, Sym) else f, "functions must be '- number'")
                continue
            if f[0] == TOTAL_COST:
                if len(f) != 1:
                    self.err("'total-cost' takes no arguments", "declare '(total-cost) - number'", f)
                continue  # the action costs: not a state variable
            self.signature(f, types, into, "function")

    # -- actions
    def action(self, s: SList, sig: dict, constants: dict) -> Action | None:
        n_errors = len(self.errors)
        self.as_var = set()
        self.var_twins = {}
        if len(s) < 2 or not isinstance(s[1], Sym):
            self.err("expected '(:action NAME :parameters (...) :precondition ... :effect ...)'", "", s)
            return None
        if s[1].startswith(":"):
            self.err("the action has no name", f"write '(:action NAME {s[1]} ...)'", s[1])
            return None
        name = str(s[1])
        if not name.isascii() and E.ascii_twin(name) is not None:
            self.refuse_look_alike(s[1], "action name")  # 'dr\u0456ve' in a plan reads as 'drive'
        fields: dict[str, object] = {}
        keys: dict[str, Sym] = {}
        i = 2
        while i < len(s):
            k = s[i]
            if not isinstance(k, Sym) or not k.startswith(":"):
                self.err(f"expected ':parameters', ':precondition' or ':effect' in action '{name}'", "", k)
                i += 1
                continue
            if k not in (":parameters", ":precondition", ":effect"):
                hint = "durative actions are not supported" if k in (":duration", ":condition") else \
                    E.look_alike_hint(str(k), (":parameters", ":precondition", ":effect")) or \
                    "an action has :parameters, :precondition and :effect"
                self.err(f"unknown key '{k}' in action '{name}'", hint, k)
                i += 2
                continue
            if i + 1 >= len(s):
                self.err(f"'{k}' needs a value", "", k)
                break
            if str(k) in keys:
                fix = "give one parameter list" if k == ":parameters" else "join the two with '(and ...)'"
                self.err(f"a second '{k}' in action '{name}'", f"the first is at {self._at(keys[str(k)])}; {fix}", k)
                i += 2
                continue
            keys[str(k)] = k
            fields[str(k)] = s[i + 1]
            i += 2
        scope: dict[str, str] = {}
        params = []
        ps = fields.get(":parameters")
        if ps is not None:
            if not isinstance(ps, SList):
                self.err("':parameters' must be a list such as '(?x - item ?b)'", "", ps)
            else:
                for v, t in self.typed_list(list(ps), "parameter", variables=True):
                    known = t in sig["types"]
                    if not known:
                        self.err(f"unknown type '{t}' of parameter '{v}'", suggest(t, sig["types"]), v)
                    if not v.startswith("?"):  # reported: its uses are read as the variable, and raise nothing more
                        self.as_var.add(str(v))
                        v = _sym("?" + v, v.pos)
                    if v[1:] in scope:
                        self.err(f"duplicate parameter '{v}' of '{name}'", "give each its own name", v)
                    scope[v[1:]] = t if known else None  # None: reported here, not again at each use
                    params.append(Parameter(v[1:], t if known else ROOT_TYPE))
        res = Resolver(sig["types"], sig["predicates"], sig["functions"], (), constants, self.reporter(),
                       False, located_warner(self.src.loc))
        n_errors = len(self.errors)  # the uses of a parameter declared with a look-alike: folded below
        precondition: E.Expr = E.BoolConst(True)
        pre = fields.get(":precondition")
        if pre is not None:
            f = self.formula(pre, f"the precondition of '{name}'")
            if f is not None:
                precondition = res.formula(f, scope)
        effects: list[E.Effect] = []
        costs: list[E.Expr] = []
        eff = fields.get(":effect")
        if eff is not None:
            self.effect(eff, res, sig, scope, effects, costs, None, ())
            self.numeric_clashes(name, effects, costs)
        twins: dict[str, tuple[Sym, str]] = {}
        for p in (ps if isinstance(ps, SList) else ()):
            twin = E.ascii_twin(p[1:]) if isinstance(p, Sym) and p.startswith("?") and not p.isascii() else None
            if twin is not None and twin not in scope:
                twins.setdefault(twin, (p, f"the parameter '{p}' of '{name}'"))
        for twin, decl in self.var_twins.items():  # an 'exists' or 'forall' variable declared with one
            if twin not in scope:
                twins.setdefault(twin, decl)
        if twins:
            self.errors[n_errors:] = fold_look_alikes(self.errors[n_errors:], twins, _UNBOUND, self.src, "?")
        if len(self.errors) > n_errors:
            return None
        if costs:
            cost = costs[0]
            for c in costs[1:]:
                cost = E.Arith("+", cost, c, pos=c.pos)
        else:
            cost = E.Int(0)  # free under the metric, as in PDDL; ``read`` makes it 1 in a domain without costs
        return Action(name, tuple(params), precondition, tuple(effects), cost, None, self.src.loc(s.pos))

    def numeric_clashes(self, name: str, effects: list[E.Effect], costs: list[E.Expr]) -> None:
        """What grounding would refuse in every problem, said by 'validate DOMAIN' already: a negative constant
        cost, and one term assigned twice or both assigned and increased/decreased (the same term as written;
        terms that become equal only for equal parameters are left to grounding)."""
        for c in costs:
            v = _constant(c)
            if v is not None and v < 0:
                self.err(f"action '{name}' has a negative cost ({show_int(v)})", "costs must be >= 0", c)
        seen: dict[E.Expr, E.Effect] = {}
        for e in effects:
            if e.kind not in ("assign", "increase", "decrease") or e.variables:
                continue
            first = seen.get(e.target)
            if first is None:
                seen[e.target] = e
                continue
            if "assign" in (e.kind, first.kind):
                twice = e.kind == first.kind == "assign"
                what = "assigns '{}' twice" if twice else "both assigns and changes '{}'"
                when = " when its 'when' conditions hold" if e.condition is not None or first.condition is not None \
                    else ""
                self.err(f"action '{name}' " + what.format(_pddl_term(e.target)) + when,
                         f"the first is at {self._at(first)}; an action may assign a variable once, or "
                         "increase/decrease it, not both", e)

    def effect(self, x, res: Resolver, sig: dict, scope: dict, out: list, costs: list,
               condition: E.Expr | None, variables: tuple) -> None:
        """Append the primitive effects of ``x``; a 'when' or 'forall' passes its condition and variables down."""
        if isinstance(x, Sym) or not x:
            if isinstance(x, SList):
                return  # '()' is no effect
            self.err(f"expected an effect, got '{_echo(x)}'", "write an atom in parentheses: '(p ?x)'", x)
            return
        head, rest = x[0], x[1:]
        if head == "and":
            for e in rest:
                self.effect(e, res, sig, scope, out, costs, condition, variables)
            return
        if head == "forall":
            decls = self.quantifier_vars(x, "forall")
            if decls is None:
                return
            inner = dict(scope)
            checked = []
            for d in decls:
                if d.type not in sig["types"]:
                    self.err(f"unknown type '{d.type}'", suggest(d.type, sig["types"]), d)
                    return
                inner[d.name] = d.type
                checked.append(d)
            self.effect(rest[1], res, sig, inner, out, costs, condition, variables + tuple(checked))
            return
        if head == "when":
            if condition is not None:
                self.refuse("a 'when' inside a 'when'", head, "join the two conditions with 'and'")
                return
            if len(rest) != 2:
                self.err(f"'when' takes a condition and an effect, got {len(rest)} parts", "", x)
                return
            f = self.formula(rest[0], "a 'when' condition")
            if f is None:
                return
            cond = res.formula(f, scope)
            self.effect(rest[1], res, sig, scope, out, costs, cond, variables)
            return
        if head == "not":
            if len(rest) != 1 or not isinstance(rest[0], SList) or not rest[0]:
                self.err("'not' in an effect takes one atom", "", x)
                return
            self._literal(rest[0], "del", res, sig, scope, out, condition, variables)
            return
        if head in ("increase", "decrease", "assign"):
            if len(rest) != 2:
                self.err(f"'{head}' takes a function term and a value", "", x)
                return
            target, value = rest
            v = self.term(value)
            if v is None:
                return
            if isinstance(target, SList) and target and target[0] == TOTAL_COST:
                if head != "increase":
                    self.refuse(f"'{head}' of total-cost", head, "action costs are '(increase (total-cost) N)'")
                    return
                if condition is not None or variables:
                    self.refuse("a cost inside 'when' or 'forall'", x, "state-dependent action costs are "
                                "written as one numeric expression: use a function term")
                    return
                costs.append(res.term(v, scope))
                return
            t = self.term(target)
            if t is None:
                return
            if not isinstance(t, E.Call) or t.name not in sig["functions"]:
                nm = t.name if isinstance(t, (E.Call, E.Name)) else E.unparse(t)
                self.err(f"unknown function '{nm}' in '{head}'", suggest(nm, sig["functions"]), target)
                return
            kind = str(head)
            eff = E.Effect(kind, res.term(t, scope), res.term(v, scope), condition, variables, pos=x.pos)
            out.append(eff)
            return
        if head in ("scale-up", "scale-down"):
            self.refuse(f"'{head}'", head, "numeric effects are increase, decrease and assign")
            return
        if head in ("at", "over") and len(rest) == 2 and isinstance(rest[1], SList) and \
                rest[0] in ("start", "end", "all"):
            self.refuse(f"the temporal qualifier '({head} ...)' (the requirement ':durative-actions')", head)
            return
        if isinstance(head, Sym) and (head in ("or", "exists", "imply", "preference") or head in _CMP):
            self.err(f"'{head}' is not allowed in an effect", "effects are and, not, forall, when, "
                     "increase/decrease/assign and atoms", head)
            return
        self._literal(x, "add", res, sig, scope, out, condition, variables)

    def _literal(self, x: SList, kind: str, res, sig, scope, out, condition, variables) -> None:
        head = x[0]
        if not isinstance(head, Sym):
            self.err("expected an atom such as '(at ?x ?b)'", "", x)
            return
        if head not in sig["predicates"]:
            hint = "numeric functions change with increase, decrease or assign" if head in sig["functions"] \
                else suggest(str(head), sig["predicates"])
            self.err(f"unknown predicate '{head}' in effect", hint, head)
            return
        t = self.term(x)
        if t is None:
            return
        out.append(E.Effect(kind, res.formula(t, scope), None, condition, variables, pos=x.pos))


# ----------------------------------------------------------------- problem


class _ProblemReader(_Reader):
    def __init__(self, text: str, file: str, domain: Domain):
        super().__init__(text, file)
        self.d = domain
        self.value_pos: dict[tuple, int] = {}  # init value -> the offset of its number in the file

    def read(self) -> PddlProblem:
        d = self.d
        name, sections = self.top("problem")
        objects: dict[str, str] = dict(d.constants)
        facts: set[tuple] = set()
        values: dict[tuple, int] = {}
        goal: E.Expr = E.BoolConst(True)
        minimize = False
        seen: dict[str, SList] = {}
        init_forms: list[SList] = []
        goal_form = None
        for s in sections:
            key = self.section_key(s, PROBLEM_SECTIONS + (":constraints",))
            if key in seen:
                if key not in MERGED:
                    self.err(f"a second '({key} ...)' section", f"the first is at {self._at(seen[key])}; "
                             + ("join the two formulas with '(and ...)'" if key == ":goal" else "keep one"), s)
                    continue
                self.warn_twice(key, s, seen[key])
            seen.setdefault(key, s)
            if key == ":domain":
                if len(s) != 2 or s[1] != d.name:
                    got = s[1] if len(s) > 1 else "nothing"
                    self.fatal(f"this problem is for domain '{got}', not '{d.name}'", "check the two file names",
                               s[1] if len(s) > 1 else s)
            elif key == ":requirements":
                self.requirements(s)
            elif key == ":objects":
                self.declare_objects(s, d.types, objects, "object", {**d.predicates, **d.functions}, d.constants)
            elif key == ":init":
                init_forms.append(s)
            elif key == ":goal":
                goal_form = s
            elif key == ":metric":
                minimize = self.metric(s)
            elif key == ":constraints":
                self.refuse("'(:constraints ...)': state-trajectory constraints (the requirement ':constraints')", s)
            else:
                self.err(f"unknown problem section '{key}'", _section_hint(key, PROBLEM_SECTIONS), s)
        for init_form in init_forms:
            self.init(init_form, objects, facts, values)
        if ":domain" not in seen:
            self.warn("the problem has no '(:domain NAME)'", f"it is read against the domain given, '{d.name}'; "
                      "standard PDDL requires the section", name)
        if goal_form is None:
            self.err("the problem has no '(:goal ...)'", "add one", None)
        else:
            if len(goal_form) != 2:
                self.err("'(:goal ...)' holds one formula", "join several with '(and ...)'", goal_form)
            else:
                n_errors = len(self.errors)
                f = self.formula(goal_form[1], "the goal")
                if f is not None:
                    res = Resolver(d.types, d.predicates, d.functions, (), objects, self.reporter(), False,
                                   located_warner(self.src.loc))
                    goal = res.formula(f, {})
                if self.var_twins:  # the uses of a quantified variable declared with a look-alike: one error
                    self.errors[n_errors:] = fold_look_alikes(self.errors[n_errors:], self.var_twins, _UNBOUND,
                                                              self.src, "?")
        self.finish()
        init_loc = self.src.loc(init_forms[0].pos) if init_forms else self.src.loc(0)
        p = Problem(str(name), d.name, objects, {}, frozenset(facts), values, goal, None, self.file, init_loc,
                    value_locs=LazyLocations(self.value_pos, self.src.loc))
        return PddlProblem(p, minimize)

    def metric(self, s: SList) -> bool:
        if len(s) != 3:
            self.err("expected '(:metric minimize (total-cost))'", "", s)
            return False
        direction, expr = s[1], s[2]
        if direction == "maximize":
            self.refuse("'maximize' in ':metric'", direction, "tamp minimises a cost: '(:metric minimize (total-cost))'")
            return False
        if direction != "minimize":
            self.err(f"expected 'minimize', got '{direction}'", "", direction)
            return False
        if not (isinstance(expr, SList) and len(expr) == 1 and expr[0] == TOTAL_COST):
            self.refuse("a metric other than '(total-cost)'", expr,
                        "tamp minimises the sum of action costs: '(:metric minimize (total-cost))'")
            return False
        return True

    def init(self, s: SList, objects: dict, facts: set, values: dict) -> None:
        """Ground atoms and '(= (f a) 3)'; one tight loop, since big problems are mostly init."""
        d = self.d
        preds = {n: g.arg_types for n, g in d.predicates.items()}
        funcs = {n: g.arg_types for n, g in d.functions.items()}
        fits: dict[tuple[str, str], bool] = {}
        for x in s[1:]:
            if not isinstance(x, SList) or not x or not isinstance(x[0], Sym):
                self.err("expected a ground atom such as '(at wolf left)' in ':init'", "", x)
                continue
            head = x[0]
            if head == "=":
                self.init_value(x, objects, funcs, fits, values)
                continue
            if head == "at" and len(x) == 3 and _number(x[1]) is not None and isinstance(x[2], SList):
                self.refuse("'(at TIME ...)': timed initial literals (the requirement ':timed-initial-literals')",
                            x)
                continue
            types = preds.get(head)
            if types is None:
                if head == "not":
                    self.err("':init' lists only the facts that are true: leave out '(not ...)'",
                             "a fact that init does not list is false", x)
                else:
                    self.err(f"unknown predicate '{head}' in ':init'", suggest(str(head), preds), head)
                continue
            args = x[1:]
            if self.args_fit(x, args, types, objects, fits, "predicate"):
                facts.add((str(head), *map(str, args)))

    def args_fit(self, x, args, types, objects, fits, what) -> bool:
        if len(args) != len(types):
            self.err(f"wrong arity: {what} '{x[0]}' takes {plural(len(types), 'argument')}, got {len(args)}", "", x)
            return False
        for a, want in zip(args, types):
            if not isinstance(a, Sym):
                self.err("expected an object in ':init', got a list", "", a)
                return False
            ok = fits.get((a, want))
            if ok is None:
                t = objects.get(a)
                ok = t is not None and self.d.is_subtype(t, want)
                fits[(a, want)] = ok
                if not ok:
                    if a in objects and t is None:  # declared with an unknown type (or a reserved name): reported
                        return False
                    if t is None:
                        self.err(f"unknown object '{a}'", suggest(a, objects), a)
                    else:
                        self.err(f"type mismatch: '{a}' is {_a(t)}, '{x[0]}' wants {_a(want)}", "", a)
                    fits.pop((a, want), None)  # report each use
                    return False
            elif not ok:
                return False
        return True

    def init_value(self, x, objects, funcs, fits, values) -> None:
        if len(x) != 3 or not isinstance(x[1], SList) or not x[1] or not isinstance(x[1][0], Sym) \
                or not isinstance(x[2], Sym):  # '(= ((f)) 3)': a list where the function's name belongs
            self.err("expected '(= (FUNCTION ARGS) NUMBER)' in ':init'", "", x)
            return
        f, v = x[1], x[2]
        if f[0] == TOTAL_COST:
            if _number(v) != 0:
                self.err("total-cost must start at 0", "write '(= (total-cost) 0)'", v)
            return
        types = funcs.get(f[0])
        if types is None:
            self.err(f"unknown function '{f[0]}' in ':init'", suggest(str(f[0]), funcs), f)
            return
        if _too_long(v):
            self.err(*_long_number(v), v)
            return
        num = _number(v)
        if num is None:
            self.refuse(f"the value '{_echo(v)}' (object-valued functions, the requirement ':object-fluents')", v,
                        "function values must be integers")
            return
        if num.denominator != 1:
            self.refuse(f"the real value {_echo(v)} (real-valued fluents)", v,
                        "tamp's numeric state is integer: scale the quantities to integers")
            return
        if not self.args_fit(f, f[1:], types, objects, fits, "function"):
            return
        key = (str(f[0]), *map(str, f[1:]))
        if key in values and values[key] != int(num):
            self.err(f"'{f[0]}' is given two values", "keep one", x)
        values[key] = int(num)
        if abs(int(num)) >= LOCATED_VALUE:  # where it is written: an overflow it causes is located there
            self.value_pos[key] = getattr(v, "pos", 0)
        if abs(int(num)) > VALUE_LIMIT and key[0] in self.fluent:  # here, at its entry: grounding knows only ':init'
            self.err(f"the initial value of '{ground_name(key)}' is {show_int(int(num))}, beyond "
                     f"+-{VALUE_LIMIT:,}", "numeric state variables are limited to 32-bit integers: give a smaller "
                     "value", v)

    @property
    def fluent(self) -> set[str]:
        """The functions an action changes: numeric state variables."""
        if self._fluent is None:
            self._fluent = {eff.target.func for a in self.d.actions.values() for eff in a.effects
                            if eff.kind not in ("add", "del")}
        return self._fluent

    _fluent: set[str] | None = None


def read_domain(text: str, file: str) -> Domain:
    """Read and check a PDDL domain."""
    return _DomainReader(text, file).read()


def read_problem(text: str, file: str, domain: Domain) -> PddlProblem:
    """Read and check a PDDL problem against its domain (which may come from YAML)."""
    return _ProblemReader(text, file, domain).read()


def unit_costs(domain: Domain) -> Domain:
    """Without '(:metric minimize (total-cost))' PDDL asks for the shortest plan: every action costs 1."""
    return replace(domain, actions={n: replace(a, cost=E.Int(1)) for n, a in domain.actions.items()})


def requirements_of(text: str, file: str) -> list[str]:
    """The requirements a PDDL file declares, in its order (for the header of a converted file)."""
    out: list[str] = []
    for form in parse(Source(text, file))[:1]:
        for s in form[2:] if isinstance(form, SList) else ():
            if isinstance(s, SList) and s and s[0] == ":requirements":
                out += [str(r) for r in s[1:] if isinstance(r, Sym) and str(r) not in out]
    return out
