"""Ground atoms and the mechanical name mapping between the belief base, ASP and PDDL.

A belief-base atom is written ``InRoom(roomb)``: a CamelCase predicate and lowercase-ish
object names. The same atom is ``in_room("roomb")`` in ASP and ``(in-room roomb)`` in
PDDL. The mapping is mechanical (a capital starts a new word), so ``CloseTo`` ↔
``close_to`` ↔ ``close-to`` and ``GO-IN-RM`` ↔ ``go-in-rm``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ddp.errors import DDPError

_PREDICATE = re.compile(r"[A-Z][A-Za-z0-9]*\Z")
_OBJECT = re.compile(r"[A-Za-z][A-Za-z0-9_-]*\Z")
_ATOM = re.compile(r"\s*([A-Za-z][A-Za-z0-9]*)\s*(?:\((.*)\))?\s*\Z")
_WORD = re.compile(r"[A-Z][a-z0-9]*|[a-z0-9]+")


def camel_to_pddl(name: str) -> str:
    """``InRoom`` → ``in-room``; already-lowercase PDDL names pass through lowercased."""
    if "-" in name or name.islower():
        return name.lower()
    return "-".join(w.lower() for w in _WORD.findall(name))


def pddl_to_camel(name: str) -> str:
    """``in-room`` → ``InRoom``; ``in_room`` (ASP) → ``InRoom``."""
    return "".join(w[:1].upper() + w[1:] for w in re.split(r"[-_]", name.lower()) if w)


def camel_to_asp(name: str) -> str:
    """``InRoom`` → ``in_room`` (an ASP function name)."""
    return camel_to_pddl(name).replace("-", "_")


class AtomError(DDPError, ValueError):
    """Text that is no ground atom (``InRoom(room b)``, ``inroom``): bad input."""

    exit_code = 2


@dataclass(frozen=True, order=True)
class Atom:
    """A ground atom such as ``InRoom(roomb)``; ``args`` is empty for ``InCorridor``."""

    predicate: str
    args: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not _PREDICATE.match(self.predicate):
            raise AtomError(
                f"predicate {self.predicate!r} must be CamelCase (a capital, then letters/digits)"
            )
        for arg in self.args:
            if not _OBJECT.match(arg):
                raise AtomError(f"object name {arg!r} in {self.predicate} is not an identifier")

    @classmethod
    def parse(cls, text: str | Atom) -> Atom:
        """Read ``InRoom(roomb)``, ``DoorOf(doorb, roomb)`` or ``InCorridor``."""
        if isinstance(text, Atom):
            return text
        match = _ATOM.match(text)
        if not match:
            raise AtomError(f"not a ground atom: {text!r}")
        name, inner = match.group(1), match.group(2)
        args = tuple(a.strip() for a in inner.split(",")) if inner and inner.strip() else ()
        return cls(name if name[0].isupper() else pddl_to_camel(name), args)

    @classmethod
    def from_pddl(cls, text: str) -> Atom:
        """Read ``(in-room roomb)``."""
        words = text.strip().strip("()").split()
        if not words:
            raise AtomError(f"not a PDDL atom: {text!r}")
        return cls(pddl_to_camel(words[0]), tuple(words[1:]))

    def __str__(self) -> str:
        return f"{self.predicate}({', '.join(self.args)})" if self.args else self.predicate

    def to_pddl(self) -> str:
        """``(in-room roomb)``."""
        return "(" + " ".join([camel_to_pddl(self.predicate), *self.args]) + ")"

    @property
    def asp_name(self) -> str:
        return camel_to_asp(self.predicate)
