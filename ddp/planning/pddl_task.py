"""A PDDL task as plain data: what DD&P's own reader builds and its validator simulates.

The language is the one Fast Downward accepts: STRIPS and ADL (typing with ``either``,
``and or not imply forall exists``, equality, conditional and universal effects),
derived predicates, and action costs (``(increase (total-cost) ...)`` by a number or a
static function, ``(:metric minimize (total-cost))``). Terms are strings: a variable
(``?x``) or an object name. Expressions are small frozen dataclasses.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class Param:
    """A typed variable: ``?x - (either a b)`` has ``types == ("a", "b")``."""

    name: str
    types: tuple[str, ...]


# conditions


@dataclass(frozen=True, slots=True)
class Atom:
    """``(pred t1 ... tn)``; also a type used as a one-place predicate (``is_type``)."""

    pred: str
    args: tuple[str, ...]
    is_type: bool = False


@dataclass(frozen=True, slots=True)
class Equal:
    left: str
    right: str


@dataclass(frozen=True, slots=True)
class Not:
    arg: Condition


@dataclass(frozen=True, slots=True)
class And:
    args: tuple[Condition, ...]


@dataclass(frozen=True, slots=True)
class Or:
    args: tuple[Condition, ...]


@dataclass(frozen=True, slots=True)
class Imply:
    premise: Condition
    conclusion: Condition


@dataclass(frozen=True, slots=True)
class Quantified:
    """``forall`` (``universal``) or ``exists`` over typed parameters."""

    universal: bool
    params: tuple[Param, ...]
    body: Condition


Condition = Atom | Equal | Not | And | Or | Imply | Quantified

# effects


@dataclass(frozen=True, slots=True)
class Literal:
    atom: Atom
    positive: bool


@dataclass(frozen=True, slots=True)
class AndEffect:
    args: tuple[Effect, ...]


@dataclass(frozen=True, slots=True)
class ForallEffect:
    params: tuple[Param, ...]
    body: Effect


@dataclass(frozen=True, slots=True)
class When:
    condition: Condition
    body: Effect


@dataclass(frozen=True, slots=True)
class Increase:
    """``(increase (total-cost) amount)``: a number or a function term ``(f ?a b)``."""

    amount: int | tuple[str, ...]


Effect = Literal | AndEffect | ForallEffect | When | Increase


@dataclass(frozen=True)
class Action:
    name: str
    params: tuple[Param, ...]
    precondition: Condition
    effect: Effect


@dataclass(frozen=True)
class Axiom:
    """A derived predicate's rule: ``head(params)`` holds when ``body`` does."""

    pred: str
    params: tuple[Param, ...]
    body: Condition


@dataclass
class Task:
    """A domain and a problem, read and checked."""

    domain_name: str
    problem_name: str
    supertypes: dict[str, frozenset[str]]
    """Each type's own name, its ancestors and ``object``."""
    object_types: dict[str, frozenset[str]]
    """Each object's (and constant's) types, with their supertypes."""
    predicates: dict[str, int]
    """Arity of each predicate (derived ones included)."""
    derived: frozenset[str]
    actions: dict[str, Action]
    axioms: list[Axiom]
    init: frozenset[tuple[str, ...]]
    """The true ground atoms, as ``(pred, arg, ...)``."""
    numbers: dict[tuple[str, ...], int]
    """Initial values of the functions, ``(f, arg, ...) -> n``."""
    goal: Condition
    uses_costs: bool
    """``(:metric minimize (total-cost))``: plans cost their actions' costs, else 1 each."""
    objects_of: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """The objects of each type (filled in by the reader)."""

    def objects(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """The objects of any of ``types``."""
        if len(types) == 1:
            return self.objects_of.get(types[0], ())
        return tuple(o for o, ts in self.object_types.items() if not ts.isdisjoint(types))
