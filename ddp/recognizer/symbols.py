"""The atoms the chronicle program shows, decoded by name: one frozen dataclass each.

``asp/chronicles.lp`` shows ``occurrence(Chronicle, Binding, Tick)`` and
``witness(Chronicle, Binding, Tick, Point, PointTick)``, and for the variants of a chronicle
with alternatives ``vpiece``/``vform``; ``Binding`` is ``u`` for a
chronicle without variables, ``b(V1, ..., Vn)`` (strings) otherwise. :func:`shown_atom`
turns a symbol of the model into the dataclass of its predicate, checking the name, the
arity and the type of every argument: anything else is a :class:`SymbolError` (the program
and this module disagree: a bug, never bad input).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar, Self

from clingo import Symbol


class SymbolError(ValueError):
    """A symbol of the model that is not what the program shows."""


# clingo raises RuntimeError when a symbol's accessor does not fit its type (``.string`` of a
# number, ``.name`` of a string): each is caught right around one accessor and reported.
# The terms' values are memoised: chronicle names, bindings, ticks and point indices recur
# in every witness, and hashing a symbol (an immutable value) costs far less than reading
# it through clingo's API.


def _function(symbol: Symbol) -> tuple[str, list[Symbol]]:
    try:
        return symbol.name, symbol.arguments
    except RuntimeError:
        raise SymbolError(f"expected an atom, got {symbol}") from None


def _string(term: Symbol, field: str, atom: Symbol) -> str:
    try:
        return _string_value(term)
    except SymbolError as exc:
        raise SymbolError(f"{field} of {atom}: {exc}") from None


@lru_cache(maxsize=1024)
def _string_value(term: Symbol) -> str:
    try:
        return term.string
    except RuntimeError:
        raise SymbolError(f"expected a string, got {term}") from None


def _number(term: Symbol, field: str, atom: Symbol) -> int:
    try:
        return _number_value(term)
    except SymbolError as exc:
        raise SymbolError(f"{field} of {atom}: {exc}") from None


@lru_cache(maxsize=4096)
def _number_value(term: Symbol) -> int:
    try:
        return term.number
    except RuntimeError:
        raise SymbolError(f"expected a number, got {term}") from None


def _binding(term: Symbol, atom: Symbol) -> tuple[str, ...]:
    try:
        return _binding_value(term)
    except SymbolError as exc:
        raise SymbolError(f"binding of {atom}: {exc}") from None


@lru_cache(maxsize=1024)
def _binding_value(term: Symbol) -> tuple[str, ...]:
    """``u`` -> ``()``; ``b("x", "y")`` -> ``("x", "y")``."""
    try:
        name, arguments = term.name, term.arguments
    except RuntimeError:
        name, arguments = None, []
    if name == "u" and not arguments:
        return ()
    if name == "b" and arguments:
        return tuple(_string(a, "binding value", term) for a in arguments)
    raise SymbolError(f"expected u or b(...), got {term}")


class _Shown:
    """A shown predicate: ``name``/``arity`` and a field per argument."""

    name: ClassVar[str]
    arity: ClassVar[int]

    @classmethod
    def from_symbol(cls, symbol: Symbol) -> Self:
        """The atom ``symbol`` decoded; :class:`SymbolError` unless it is ``name/arity``."""
        name, arguments = _function(symbol)
        if (name, len(arguments)) != (cls.name, cls.arity):
            raise SymbolError(f"expected a {cls.name}/{cls.arity} atom, got {symbol}")
        return cls._decode(arguments, symbol)

    @classmethod
    def _decode(cls, arguments: list[Symbol], symbol: Symbol) -> Self:
        raise NotImplementedError


@dataclass(frozen=True)
class OccurrenceAtom(_Shown):
    """``occurrence(Chronicle, Binding, Tick)``: a recognition, dated by its first tick."""

    chronicle: str
    binding: tuple[str, ...]
    tick: int

    name: ClassVar[str] = "occurrence"
    arity: ClassVar[int] = 3

    @classmethod
    def _decode(cls, arguments: list[Symbol], symbol: Symbol) -> OccurrenceAtom:
        c, b, t = arguments
        return cls(_string(c, "chronicle", symbol), _binding(b, symbol), _number(t, "tick", symbol))

    @property
    def key(self) -> tuple[str, tuple[str, ...], int]:
        return (self.chronicle, self.binding, self.tick)


@dataclass(frozen=True)
class WitnessAtom(_Shown):
    """``witness(Chronicle, Binding, Tick, Point, PointTick)``: where the point with index
    ``point`` lies in the witness of the occurrence ``(chronicle, binding, tick)``."""

    chronicle: str
    binding: tuple[str, ...]
    tick: int
    point: int
    point_tick: int

    name: ClassVar[str] = "witness"
    arity: ClassVar[int] = 5

    @classmethod
    def _decode(cls, arguments: list[Symbol], symbol: Symbol) -> WitnessAtom:
        c, b, t, p, v = arguments
        return cls(
            _string(c, "chronicle", symbol),
            _binding(b, symbol),
            _number(t, "tick", symbol),
            _number(p, "point", symbol),
            _number(v, "point tick", symbol),
        )

    @property
    def key(self) -> tuple[str, tuple[str, ...], int]:
        """The occurrence it is the witness of."""
        return (self.chronicle, self.binding, self.tick)


@dataclass(frozen=True)
class VPieceAtom(_Shown):
    """``vpiece(Chronicle, Variant, Binding, Start, End)``: recognition ticks ``Start..End``
    of conjunctive variant ``Variant`` (from 1) of a chronicle with alternatives."""

    chronicle: str
    variant: int
    binding: tuple[str, ...]
    start: int
    end: int

    name: ClassVar[str] = "vpiece"
    arity: ClassVar[int] = 5

    @classmethod
    def _decode(cls, arguments: list[Symbol], symbol: Symbol) -> VPieceAtom:
        c, i, b, a, z = arguments
        return cls(
            _string(c, "chronicle", symbol),
            _number(i, "variant", symbol),
            _binding(b, symbol),
            _number(a, "start", symbol),
            _number(z, "end", symbol),
        )


@dataclass(frozen=True)
class VFormAtom(_Shown):
    """``vform(Chronicle, Variant, Binding, Start, Point, D, V)``: on the piece starting at
    ``Start``, the latest tick of point ``Point`` with the recognition point at ``z`` is
    ``min(z - D, V)`` (``docs/asp-encoding.md``)."""

    chronicle: str
    variant: int
    binding: tuple[str, ...]
    start: int
    point: int
    d: int
    v: int

    name: ClassVar[str] = "vform"
    arity: ClassVar[int] = 7

    @classmethod
    def _decode(cls, arguments: list[Symbol], symbol: Symbol) -> VFormAtom:
        c, i, b, a, p, d, v = arguments
        return cls(
            _string(c, "chronicle", symbol),
            _number(i, "variant", symbol),
            _binding(b, symbol),
            _number(a, "start", symbol),
            _number(p, "point", symbol),
            _number(d, "D", symbol),
            _number(v, "V", symbol),
        )

    def at(self, z: int) -> int:
        """The point's tick with the recognition point at ``z``."""
        return min(z - self.d, self.v)


Atom = OccurrenceAtom | WitnessAtom | VPieceAtom | VFormAtom
SHOWN: dict[tuple[str, int], type[Atom]] = {
    (cls.name, cls.arity): cls for cls in (OccurrenceAtom, WitnessAtom, VPieceAtom, VFormAtom)
}


def shown_atom(symbol: Symbol) -> Atom:
    """The dataclass of a shown symbol; :class:`SymbolError` for any other symbol."""
    name, arguments = _function(symbol)
    cls = SHOWN.get((name, len(arguments)))
    if cls is None:
        shown = ", ".join(f"{n}/{a}" for n, a in SHOWN)
        raise SymbolError(f"unexpected symbol {symbol} in the model; the program shows {shown}")
    return cls._decode(arguments, symbol)
