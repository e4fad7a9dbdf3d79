"""The static ASP of ``asp/*.lp`` as clingo program parts, instantiated on clingo's AST.

Each ``.lp`` file is read as clingo reads it: the statements before its first ``#program``
directive belong to ``base``, the others to the part the last directive names, and the
sections of one name in several files make one part. A program is a list of part
instances ``(name, arguments)``, the list ``Control.ground`` takes (as in clingo's
examples/clingo/multishot/inc.py)::

    [("base", ()), ("h", ()), ("step", (number(0), number(1))), ("step", (number(1), number(2)))]

:func:`statements` gives an instance's statements, the arguments substituted for the
part's parameters: what ``Control.ground`` does with a part, done here on the AST so that
the instances can all be added to ``base``. Two reasons not to leave it to
``Control.ground``: clingo's dependency analysis does not see the values of a part's
parameters, so ``step(k, j)`` grounded with numbers would not be stratified any more (the
solver, not the grounder, would settle it: on a one-hour log some 20,000 atoms, and
slower); and an argument may also be a variable (:func:`variable`), one instance standing
for every step.
:func:`text` prints instances as a program that plain ``clingo`` grounds in ``base``.
"""

from __future__ import annotations

import atexit
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from clingo import Number, ast

ASP_DIR = Path(__file__).with_name("asp")
FILES = ("qualitative.lp", "chronicles.lp", "step.lp", "merge.lp")

_NOWHERE = ast.Location(ast.Position("<ddp>", 1, 1), ast.Position("<ddp>", 1, 1))

Instance = tuple[str, tuple[ast.AST, ...]]


@dataclass(frozen=True)
class Part:
    """A program part: its parameters, its statements (no comments) and its source text."""

    name: str
    parameters: tuple[str, ...]
    statements: tuple[ast.AST, ...]
    sections: tuple[tuple[str, str], ...]  # (file, source lines after the directive)


def number(n: int) -> ast.AST:
    """A number as a part argument."""
    return ast.SymbolicTerm(_NOWHERE, Number(n))


def variable(name: str) -> ast.AST:
    """A variable as a part argument: one instance for every value the rules give it."""
    return ast.Variable(_NOWHERE, name)


@cache
def parts() -> dict[str, Part]:
    """Every part of the ``.lp`` files, by name."""
    found: dict[str, dict] = {}
    for file in FILES:
        source = (ASP_DIR / file).read_text()
        lines = source.splitlines()
        parsed: list[ast.AST] = []
        ast.parse_string(source, parsed.append)
        # (part, parameters, first line of the section, statements), in file order; the
        # parser's first statement is the implicit ``#program base.``
        sections: list[tuple[str, tuple[str, ...], int, list[ast.AST]]] = []
        for statement in parsed:
            if statement.ast_type == ast.ASTType.Program:
                begin, end = statement.location.begin, statement.location.end
                line = lines[begin.line - 1] if sections else ""
                rest = line[end.column - 1 :].strip() if begin.line == end.line else "?"
                if sections and (line[: begin.column - 1].strip() or rest[:1] not in ("", "%")):
                    raise ValueError(f"{file}:{begin.line}: a #program directive takes a line")
                params = tuple(p.name for p in statement.parameters)
                first = end.line if sections else 0
                sections.append((statement.name, params, first, []))
            elif statement.ast_type != ast.ASTType.Comment:
                sections[-1][3].append(statement)
        for n, (name, params, first, stmts) in enumerate(sections):
            last = sections[n + 1][2] - 1 if n + 1 < len(sections) else len(lines)
            entry = found.setdefault(name, {"parameters": params, "statements": [], "text": []})
            if entry["parameters"] != params:
                raise ValueError(
                    f"{file}: part {name}{params} has parameters {entry['parameters']} elsewhere"
                )
            entry["statements"] += stmts
            text = "\n".join(lines[first:last]).strip("\n")
            if text:
                entry["text"].append((file, text))
    return {
        name: Part(name, e["parameters"], tuple(e["statements"]), tuple(e["text"]))
        for name, e in found.items()
    }


def _substituted(part: Part, arguments: Sequence[ast.AST]) -> tuple[ast.AST, ...]:
    """The part's statements with its parameters (constants in its rules) replaced by the
    arguments: on the printed rules, parsed again by clingo (some 25 times faster than a
    Python ``ast.Transformer`` over them, which mattered for the start-up of ``ddp
    replay``). A parameter is a bare constant: not part of a longer name, not a
    function's name (``k(``), not in a string (the ``.lp`` files have none)."""
    values = {p: str(a) for p, a in zip(part.parameters, arguments, strict=True)}
    names = "|".join(re.escape(p) for p in part.parameters)
    constant = re.compile(rf'(?<![\w"])({names})(?![\w("])')
    text = "\n".join(constant.sub(lambda m: values[m.group(1)], str(s)) for s in part.statements)
    parsed: list[ast.AST] = []
    ast.parse_string(text, parsed.append)
    return tuple(s for s in parsed if s.ast_type != ast.ASTType.Program)


_INSTANCES: dict[tuple[str, tuple[str, ...]], tuple[ast.AST, ...]] = {}


@atexit.register
def _free() -> None:
    """Free the ASTs while clingo is still loaded (their finalizers need it)."""
    _INSTANCES.clear()
    parts.cache_clear()


def statements(name: str, arguments: Sequence[ast.AST] = ()) -> tuple[ast.AST, ...]:
    """The statements of part ``name`` with ``arguments`` for its parameters."""
    part = _part(name)
    if len(arguments) != len(part.parameters):
        raise ValueError(
            f"part {name}({', '.join(part.parameters)}) takes {len(part.parameters)} "
            f"arguments, got {len(arguments)}"
        )
    if not arguments:
        return part.statements
    key = (name, tuple(str(a) for a in arguments))
    hit = _INSTANCES.get(key)
    if hit is None:
        hit = _INSTANCES[key] = _substituted(part, arguments)
    return hit


def text(instances: Iterable[Instance]) -> str:
    """The instances as one program in ``base``: a part without parameters as written, an
    instance with arguments as its substituted rules (one a line, as clingo prints them)."""
    out = []
    for name, arguments in instances:
        part = _part(name)
        if not part.parameters:
            for file, source in part.sections:
                out.append(
                    source if name == "base" else f"% --- asp/{file}: #program {name}.\n{source}"
                )
            continue
        files = ", ".join(f"asp/{file}" for file, _ in part.sections)
        values = ", ".join(f"{p} = {a}" for p, a in zip(part.parameters, arguments, strict=True))
        rules = "\n".join(str(s) for s in statements(name, arguments))
        out.append(
            f"% --- {files}: #program {name}({', '.join(part.parameters)}) with {values}\n{rules}"
        )
    return "\n\n".join(out) + "\n"


def _part(name: str) -> Part:
    try:
        return parts()[name]
    except KeyError:
        raise KeyError(f"no program part {name!r} in {', '.join(FILES)}") from None
