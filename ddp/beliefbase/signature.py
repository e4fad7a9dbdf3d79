"""Which predicates the belief base talks about, with how many arguments each.

The rules files fix the arities of the predicates they mention (``atom(in_room(R))`` and
``atom(in_room)``: ``InRoom`` takes 0 or 1 arguments); a predicate they do not mention
takes the arities its first atoms in the vocabulary have. Any other arity is refused,
so that ``InRoom(rooma, roomb)`` never sits next to ``InRoom(roomb)``.

>>> s = Signature({"InRoom": frozenset({0, 1})})
>>> s.problem(Atom("InRoom", ("rooma", "roomb")))
'InRoom(rooma, roomb): InRoom takes 0 or 1 arguments, not 2'
>>> s.unknown("Inroom")
"unknown predicate 'Inroom' (did you mean 'InRoom'?)"
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping
from pathlib import Path

from ddp.beliefbase.atoms import Atom, pddl_to_camel

# the predicates of the policy whose arguments are belief atoms (index: which arguments;
# None: all of them, and a tuple argument's elements)
_ATOM_ARGS: dict[str, tuple[int, ...] | None] = {
    "atom": (0,),
    "believed": (0,),
    "candidate": (0,),
    "prior": (0,),
    "holds": (0,),
    "accepted": (0,),
    "displaced": (0,),
    "group": (0,),
    "exclusive": (0, 1),
    "conflict": (0,),
    "rejected": (0,),
    "infer": None,
}


def rules_arities(paths: Iterable[str | Path]) -> dict[str, frozenset[int]]:
    """The belief atoms the rules files mention, ``{"InRoom": {0, 1}, ...}`` (CamelCase)."""
    from clingo import ast

    found: dict[str, set[int]] = {}

    def term(node: ast.AST) -> None:
        if node.ast_type == ast.ASTType.SymbolicTerm:
            symbol = node.symbol
            if symbol.type.name == "Function" and symbol.name:
                found.setdefault(pddl_to_camel(symbol.name), set()).add(len(symbol.arguments))
        elif node.ast_type == ast.ASTType.Function:
            if node.name:
                found.setdefault(pddl_to_camel(node.name), set()).add(len(node.arguments))
            else:  # a tuple of premises
                for item in node.arguments:
                    term(item)

    class Visitor(ast.Transformer):
        def visit_SymbolicAtom(self, node: ast.AST) -> ast.AST:
            symbol = node.symbol
            if symbol.ast_type == ast.ASTType.Function and symbol.name in _ATOM_ARGS:
                which = _ATOM_ARGS[symbol.name]
                for index, argument in enumerate(symbol.arguments):
                    if which is None or index in which:
                        term(argument)
            return node

    visitor = Visitor()
    ast.parse_files([str(p) for p in paths], lambda statement: visitor(statement))
    return {name: frozenset(arities) for name, arities in found.items()}


class Signature:
    """Predicates and their arities: fixed by the rules, or by the first atoms seen."""

    def __init__(self, fixed: Mapping[str, frozenset[int]] | None = None) -> None:
        self.fixed = dict(fixed or {})
        self.seen: dict[str, set[int]] = {}

    def arities(self, predicate: str) -> frozenset[int] | None:
        """The arities ``predicate`` may have, None if it is unknown."""
        if predicate in self.fixed:
            return self.fixed[predicate]
        if predicate in self.seen:
            return frozenset(self.seen[predicate])
        return None

    def problem(self, atom: Atom) -> str | None:
        """Why ``atom`` has the wrong number of arguments, None if it is fine (or new)."""
        arities = self.arities(atom.predicate)
        if arities is None or len(atom.args) in arities:
            return None
        return f"{atom}: {arity_text(atom.predicate, arities)}, not {len(atom.args)}"

    def add(self, atom: Atom) -> None:
        """Learn a vocabulary atom's arity (a predicate the rules do not fix)."""
        if atom.predicate not in self.fixed:
            self.seen.setdefault(atom.predicate, set()).add(len(atom.args))

    @property
    def predicates(self) -> list[str]:
        return sorted({*self.fixed, *self.seen})

    def unknown(self, predicate: str) -> str | None:
        """``unknown predicate 'Inroom' (did you mean 'InRoom'?)``, None if it is known."""
        if self.arities(predicate) is not None:
            return None
        known = self.predicates
        by_lower = {p.lower(): p for p in known}
        close = difflib.get_close_matches(predicate.lower(), list(by_lower), n=1, cutoff=0.6)
        if close:
            return f"unknown predicate '{predicate}' (did you mean '{by_lower[close[0]]}'?)"
        if not known:
            return f"unknown predicate '{predicate}' (the belief base knows no predicates)"
        shown = ", ".join(known[:12]) + (", ..." if len(known) > 12 else "")
        return f"unknown predicate '{predicate}' (known: {shown})"


def arity_text(predicate: str, arities: Iterable[int]) -> str:
    """``InRoom takes 0 or 1 arguments``, ``DoorOf takes 2 arguments``."""
    ordered = sorted(arities)
    numbers = " or ".join(map(str, ordered))
    noun = "argument" if ordered == [1] else "arguments"
    return f"{predicate} takes {numbers} {noun}"
