"""PDDL's s-expressions with positions: the first stage of DD&P's own PDDL reader.

Tokens are split the way Fast Downward's translator splits them (``(``, ``)`` and a ``?``
that starts a variable break words, so ``(aircraft?a)`` is two tokens), lower-cased, with
``;`` comments dropped. Every node keeps the 1-based line and column where it starts, so
later stages can say ``FILE:LINE:COL: unknown predicate 'carying'``.

>>> form = parse_forms("(define (domain d)\\n  (:predicates (at?x)))", "d.pddl")[0]
>>> form.items[2].items[1].items[1]
Word(text='?x', line=2, col=19)
"""

from __future__ import annotations

import re
from bisect import bisect_right
from dataclasses import dataclass
from pathlib import Path

from ddp.errors import InputError

_TOKEN = re.compile(r";[^\n]*|\s+|\(|\)|\?[^\s();?]*|[^\s();?]+")


@dataclass(frozen=True, slots=True)
class Word:
    """A word: a name, a ``?variable``, a number, ``-`` or a ``:keyword`` (lower-cased)."""

    text: str
    line: int
    col: int


@dataclass(frozen=True, slots=True)
class Group:
    """A parenthesized list; ``line`` and ``col`` are those of its ``(``."""

    items: tuple[Word | Group, ...]
    line: int
    col: int

    def head(self) -> str:
        """The first item's text if it is a word, else ``""``."""
        return self.items[0].text if self.items and isinstance(self.items[0], Word) else ""


Node = Word | Group


def parse_forms(text: str, path: str | Path) -> list[Node]:
    """The top-level forms of ``text``; ``InputError`` at the offending position for an
    unbalanced parenthesis, a character outside ASCII (Fast Downward refuses those) or a
    file with no PDDL in it."""
    starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def where(offset: int) -> tuple[int, int]:
        line = bisect_right(starts, offset)
        return line, offset - starts[line - 1] + 1

    stack: list[tuple[list[Node], int]] = [([], 0)]
    for match in _TOKEN.finditer(text):
        token = match.group()
        first = token[0]
        if first == ";" or first.isspace():
            continue
        offset = match.start()
        if first == "(":
            stack.append(([], offset))
        elif first == ")":
            if len(stack) == 1:
                raise InputError(path, "unexpected ')': nothing is open here", *where(offset))
            items, opened = stack.pop()
            stack[-1][0].append(Group(tuple(items), *where(opened)))
        else:
            if not token.isascii():
                bad = next(i for i, c in enumerate(token) if not c.isascii())
                raise InputError(
                    path,
                    f"non-ASCII character {token[bad]!r} outside a comment",
                    *where(offset + bad),
                )
            stack[-1][0].append(Word(token.lower(), *where(offset)))
    if len(stack) > 1:
        _, opened = stack[-1]
        line, col = where(opened)
        raise InputError(
            path,
            f"missing ')' at the end of the file: the '(' at {line}:{col} is not closed",
            *where(len(text.rstrip())),
        )
    forms = stack[0][0]
    if not forms:
        raise InputError(path, "empty file: no PDDL (expected '(define ...)')")
    return forms


def read_forms(path: str | Path) -> list[Node]:
    """``parse_forms`` of a file; ``InputError`` if it cannot be read or is not UTF-8."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise InputError(path, f"cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise InputError(path, f"not UTF-8 text: {exc.reason} at byte {exc.start}") from None
    return parse_forms(text, path)
