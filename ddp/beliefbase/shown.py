"""The atoms the belief rules show, decoded by name: one frozen dataclass each.

``rules/beliefs.lp`` shows ``accepted(F)``, ``rejected(F, G, R)`` (candidate F rejected
because of G, for reason R), ``displaced(G)`` (a believed atom the candidate replaces)
, ``infer(H, P)`` (H derived from the premises P) and ``clash(F, G)`` (believed F cannot
hold together with G: a believed atom, or ``group(K)``). :func:`decode` checks the name and
the arity; anything else is a :class:`ShownAtomError` (the rules and this module
disagree: a bug in a rules file, reported as such, never silently dropped).

>>> import clingo
>>> decode(clingo.parse_term('rejected(f, g, "exclusive")'))
Rejected(candidate=Function('f', [], True), obstacle=Function('g', [], True), reason='exclusive')
"""

from __future__ import annotations

from dataclasses import dataclass

import clingo

from ddp.errors import DDPError


class ShownAtomError(DDPError, ValueError):
    """A shown atom of the belief rules that is not one this module knows."""

    exit_code = 2


@dataclass(frozen=True)
class Accepted:
    candidate: clingo.Symbol


@dataclass(frozen=True)
class Rejected:
    candidate: clingo.Symbol
    obstacle: clingo.Symbol
    reason: str


@dataclass(frozen=True)
class Displaced:
    atom: clingo.Symbol


@dataclass(frozen=True)
class Infer:
    atom: clingo.Symbol
    premises: clingo.Symbol


@dataclass(frozen=True)
class Clash:
    atom: clingo.Symbol
    other: clingo.Symbol  # a believed atom, or group(K)


Shown = Accepted | Rejected | Displaced | Infer | Clash
_ARITY = {"accepted": 1, "rejected": 3, "displaced": 1, "infer": 2, "clash": 2}


def decode(symbol: clingo.Symbol) -> Shown:
    """The dataclass of a shown atom."""
    if symbol.type != clingo.SymbolType.Function or _ARITY.get(symbol.name) != len(
        symbol.arguments
    ):
        known = ", ".join(f"{n}/{k}" for n, k in _ARITY.items())
        raise ShownAtomError(f"the belief rules show {symbol}, which is none of {known}")
    args = symbol.arguments
    if symbol.name == "accepted":
        return Accepted(args[0])
    if symbol.name == "rejected":
        reason = args[2]
        text = reason.string if reason.type == clingo.SymbolType.String else str(reason)
        return Rejected(args[0], args[1], text)
    if symbol.name == "displaced":
        return Displaced(args[0])
    if symbol.name == "clash":
        return Clash(args[0], args[1])
    return Infer(args[0], args[1])
