"""Queries and shell lines: a lark grammar, a parse tree to plain data, conjunctive matching.

Prolog conventions: ``?- InRoom(X), DoorOf(D, X).`` asks for every binding of the
variables (names starting with a capital or ``_``); objects start with a lowercase letter.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import lru_cache

from lark import Lark, Token, Transformer, UnexpectedInput

from ddp.beliefbase.atoms import Atom
from ddp.errors import DDPError

GRAMMAR = r"""
line: [at] command "."?
at: "at"i NUMBER
?command: "?-" conj                  -> query
        | "why"i literal             -> why
        | "assert"i literal          -> assert_
        | "retract"i literal         -> retract
        | "spans"i [literal]         -> spans
        | WORD                       -> word
conj: literal ("," literal)*
literal: PREDICATE ["(" [term ("," term)*] ")"]
term: NAME | PREDICATE | ANON
WORD.-1: "goals"i | "plan"i | "help"i | "quit"i | "exit"i | "facts"i | "events"i | "now"i
PREDICATE: /[A-Z][A-Za-z0-9]*/
NAME: /[a-z][A-Za-z0-9_-]*/
ANON: /_[A-Za-z0-9_]*/
NUMBER: /[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?/
%ignore /\s+/
%ignore /%[^\n]*/
"""


class QueryError(DDPError, ValueError):
    """A malformed query or shell line; ``col`` is 1-based."""

    exit_code = 2

    def __init__(self, message: str, col: int = 1) -> None:
        self.col = col
        super().__init__(f"col {col}: {message}")


@dataclass(frozen=True)
class Var:
    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Literal:
    """``InRoom(X)``: a predicate over variables and objects."""

    predicate: str
    terms: tuple[Var | str, ...] = ()
    col: int = field(default=1, compare=False)  # where it starts in its line (1-based)

    def __str__(self) -> str:
        return (
            f"{self.predicate}({', '.join(map(str, self.terms))})" if self.terms else self.predicate
        )

    def ground(self) -> Atom:
        if any(isinstance(t, Var) for t in self.terms):
            raise QueryError(f"{self} has variables; a ground fact is needed here")
        return Atom(self.predicate, tuple(str(t) for t in self.terms))


@dataclass(frozen=True)
class Command:
    """A parsed shell line: ``kind`` is query/why/assert/retract/spans or a word like ``goals``."""

    kind: str
    at: float | None = None
    literals: tuple[Literal, ...] = ()
    at_col: int = 1  # where the time after 'at' starts


class _ToData(Transformer):
    def term(self, items):
        text = str(items[0])
        return Var(text) if text[0].isupper() or text[0] == "_" else text

    def literal(self, items):
        terms = tuple(t for t in items[1:] if t is not None)
        return Literal(str(items[0]), terms, getattr(items[0], "column", 1) or 1)

    def conj(self, items):
        return tuple(items)

    def at(self, items):
        return (float(items[0]), getattr(items[0], "column", 1) or 1)

    def query(self, items):
        return Command("query", None, items[0])

    def why(self, items):
        return Command("why", None, (items[0],))

    def assert_(self, items):
        return Command("assert", None, (items[0],))

    def retract(self, items):
        return Command("retract", None, (items[0],))

    def spans(self, items):
        return Command("spans", None, (items[0],) if items[0] is not None else ())

    def word(self, items):
        return Command(str(items[0]).lower())

    def line(self, items):
        at, command = items
        if at is None:
            return Command(command.kind, None, command.literals)
        return Command(command.kind, at[0], command.literals, at[1])


@lru_cache(maxsize=1)
def _parser() -> Lark:
    return Lark(GRAMMAR, start=["line", "conj"], parser="lalr")


def _parse(text: str, start: str):
    try:
        return _parser().parse(text, start=start)
    except UnexpectedInput as exc:
        col = getattr(exc, "column", 1) or 1
        token = getattr(exc, "token", None)
        if isinstance(token, Token) and token.type == "$END":
            message = "the line ends too early"
            col = len(text.rstrip()) + 1
        elif token is not None:
            message = f"unexpected {str(token)!r}"
        else:
            message = f"unexpected {text[col - 1 : col] or 'end'!r}"
        raise QueryError(message, col) from None


def parse_line(text: str) -> Command:
    """One shell line, e.g. ``at 24.0 ?- InRoom(X).`` or ``why InRoom(rooma)``."""
    return _ToData().transform(_parse(text, "line"))


def parse_query(text: str) -> tuple[Literal, ...]:
    """A conjunction such as ``InRoom(X), DoorOf(D, X)`` (a final ``.`` and ``?-`` allowed)."""
    body = text.strip().removeprefix("?-").strip().removesuffix(".")
    return _ToData().transform(_parse(body, "conj"))


MAX_STEPS = 1_000_000  # unifications one query may try
MAX_BINDINGS = 100_000  # partial answers one query may hold


def match_query(
    literals: Iterable[Literal],
    atoms: Iterable[Atom],
    max_steps: int = MAX_STEPS,
    max_bindings: int = MAX_BINDINGS,
) -> list[dict[str, str]]:
    """Every binding of the query's variables that makes all literals believed atoms.

    The work is bounded: more than ``max_steps`` unifications or ``max_bindings`` partial
    answers is a :class:`QueryError` ("too large"), never a machine out of memory.
    """
    by_predicate: dict[tuple[str, int], list[Atom]] = {}
    for atom in atoms:
        by_predicate.setdefault((atom.predicate, len(atom.args)), []).append(atom)
    answers: list[dict[str, str]] = [{}]
    steps = 0
    for literal in literals:
        candidates = by_predicate.get((literal.predicate, len(literal.terms)), [])
        steps += len(answers) * len(candidates)
        if steps > max_steps:
            raise QueryError(
                f"the query is too large: more than {max_steps:,} matching steps "
                "(narrow it: fewer literals, shared variables, objects instead of variables)"
            )
        extended: dict[tuple[tuple[str, str], ...], dict[str, str]] = {}
        for binding in answers:
            for atom in candidates:
                new = _unify(literal, atom, binding)
                if new is not None:
                    extended.setdefault(tuple(sorted(new.items())), new)
            if len(extended) > max_bindings:
                raise QueryError(
                    f"the query is too large: more than {max_bindings:,} partial answers "
                    "(narrow it: fewer literals, shared variables, objects instead of "
                    "variables)"
                )
        answers = list(extended.values())
    shown = [{k: v for k, v in b.items() if not k.startswith("_")} for b in answers]
    unique = {tuple(sorted(b.items())): b for b in shown}
    return [unique[k] for k in sorted(unique)]


def _unify(literal: Literal, atom: Atom, binding: dict[str, str]) -> dict[str, str] | None:
    new = dict(binding)
    for term, value in zip(literal.terms, atom.args, strict=True):
        if isinstance(term, Var):
            if term.name == "_":
                continue
            if new.setdefault(term.name, value) != value:
                return None
        elif term != value:
            return None
    return new
