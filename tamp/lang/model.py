"""The typed model a domain and a problem load into.

Everything here is immutable and fully checked by ``load.py``: later stages
(grounding, validation, refinement) trust names, arities and types.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from tamp.errors import Location
from tamp.lang.expr import ConstraintExpr, Effect, Expr, TypeRange

ROOT_TYPE = "object"

# A ground atom or function term: (name, arg, ...), args are objects or ints.
GroundAtom = tuple
INT_TYPE = "int"
# The skills an action may bind (tamp/refine/skills.py's SKILLS, which a test keeps equal): named here so that
# the domain reader reports an unknown one with the file's other errors, without importing the motion code.
SKILL_NAMES = frozenset({"transfer", "move-empty", "pick", "place"})


class LazyLocations(Mapping):
    """Locations computed when asked for: ``raw`` maps a key to what ``locate`` turns into its Location.

    A problem of a million init values keeps where each is written (an overflow it causes is located there)
    without computing a million line numbers that are almost never read."""

    def __init__(self, raw: dict, locate: Callable[[Any], Location]):
        self.raw, self.locate = raw, locate

    def __getitem__(self, key) -> Location:
        return self.locate(self.raw[key])

    def __iter__(self):
        return iter(self.raw)

    def __len__(self) -> int:
        return len(self.raw)


# Where an init value is written is kept only for one of at least this magnitude (a million small values would
# keep a million entries alive): a smaller one overflows nothing in a sum, nor in a product of fewer than four.
LOCATED_VALUE = 2**16


def show_int(v: int, sep: bool = True) -> str:
    """An integer for a message: with thousands separators (``sep``) or without, or, past 30 digits, its first
    digits and its length (a 2,000-digit number is not echoed whole)."""
    try:
        text = str(abs(v))
    except ValueError:  # beyond the digits Python writes out
        return "a number of more than 4,300 digits"
    if len(text) <= 30:
        return f"{v:,}" if sep else str(v)
    return f"{'-' if v < 0 else ''}{text[:8]}... (a number of {len(text):,} digits)"


def is_subtype(types: dict[str, str | None], sub: str, sup: str) -> bool:
    """Whether ``sub`` is ``sup`` or below it; ``int`` is no object type."""
    if sup == ROOT_TYPE and sub != INT_TYPE:
        return True
    t: str | None = sub
    while t is not None:
        if t == sup:
            return True
        t = types.get(t)
    return False


@dataclass(frozen=True)
class Signature:
    """A predicate or numeric function: name and argument types."""

    name: str
    arg_types: tuple[str, ...]
    loc: Location | None = field(default=None, compare=False)

    @property
    def arity(self) -> int:
        return len(self.arg_types)


@dataclass(frozen=True)
class Parameter:
    """An action parameter: over objects of a type, or over an integer range."""

    name: str
    type: str | TypeRange


@dataclass(frozen=True)
class SkillCall:
    """The motion skill an action binds to and the parameters it passes."""

    name: str
    args: tuple[Expr, ...]
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Action:
    """A checked action schema: parameters, precondition, effects, cost and the skill it binds."""

    name: str
    parameters: tuple[Parameter, ...]
    precondition: Expr
    effects: tuple[Effect, ...]
    cost: Expr
    skill: SkillCall | None = None
    loc: Location | None = field(default=None, compare=False)
    # parameter groups: pairwise different values / one grounding per combination, not per order
    distinct: tuple[tuple[str, ...], ...] = ()
    unordered: tuple[tuple[str, ...], ...] = ()


@dataclass(frozen=True)
class Constraint:
    """A named safety constraint: states where it is violated are forbidden."""

    name: str
    expr: ConstraintExpr
    loc: Location | None = field(default=None, compare=False)

    @property
    def mode(self) -> str:
        return self.expr.mode

    @property
    def formula(self) -> Expr:
        return self.expr.formula


@dataclass(frozen=True)
class Domain:
    """A checked domain: its signature (types, predicates, functions, numbers), actions and constraints."""

    name: str
    types: dict[str, str | None]  # type -> parent (None for the root)
    constants: dict[str, str]  # object -> type
    predicates: dict[str, Signature]
    functions: dict[str, Signature]
    numbers: dict[str, int | None]  # problem-level numbers, with optional defaults
    actions: dict[str, Action]
    constraints: dict[str, Constraint]
    file: str = ""

    def is_subtype(self, sub: str, sup: str) -> bool:
        return is_subtype(self.types, sub, sup)


@dataclass(frozen=True)
class Problem:
    """A checked problem: objects, numbers, the initial state, the goal and the raw scene."""

    name: str
    domain_name: str
    objects: dict[str, str]  # object -> type, domain constants included
    numbers: dict[str, int]
    init_facts: frozenset[GroundAtom]
    init_values: dict[GroundAtom, int]
    goal: Expr
    scene: Any = None  # raw mapping; interpreted by the scene loader
    file: str = ""
    init_loc: Location | None = field(default=None, compare=False)  # where 'init' is, for grounding errors
    number_locs: dict[str, Location] = field(default_factory=dict, compare=False)  # where each number is given
    # where each init value of at least LOCATED_VALUE is given (key as in init_values), for grounding errors it causes
    value_locs: Mapping[GroundAtom, Location] = field(default_factory=dict, compare=False)

    def objects_of(self, domain: Domain, type_name: str) -> list[str]:
        """Objects of a type (subtypes included), in declaration order."""
        return [o for o, t in self.objects.items() if domain.is_subtype(t, type_name)]
