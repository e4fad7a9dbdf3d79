"""The chronicle language: a lark parser and typed chronicles.

Syntax and meaning are in ``docs/chronicles.md``; the grammar is ``chronicle.lark``. Every
mistake raises :class:`~ddp.errors.InputError` at ``FILE:LINE:COL`` naming what was
expected. Parameterized chronicles use ``holds P(?x, c) [at p]`` and ``fact F(?x) at p``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

from ddp.errors import InputError
from ddp.recognizer.qualitative import TickParams
from ddp.tomlfile import read_text

KINDS = ("hi", "lo", "rise", "fall")
PARAM_KEYS = ("hi", "lo", "tol", "min", "min_hi", "min_lo")
_DURATION = re.compile(r"^(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?[ \t]*(s|ms)$")
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
# The longest duration (min=, within): with ticks of at least 1 ms (``ddp compile --dt``)
# a duration in ticks, plus the tick it is counted from, stays inside clingo's 32-bit
# integers (2^31 - 1); a longer one would silently change what is recognized.
MAX_DURATION_S = 1e6
# The most conjunctive variants a chronicle with alternatives (``or``) may have: the product
# of the numbers of alternatives of its choices (each variant is compiled and solved).
MAX_VARIANTS = 16
# ``occurs NAME at P`` is a ``holds`` on this reserved predicate (a space: no chronicle can
# write it), fed with one-tick fact intervals at the recognition ticks of NAME.
OCCURS_PREFIX = "occurs "


def occurs_predicate(name: str) -> str:
    """The reserved fact predicate standing for the occurrences of chronicle ``name``.

    >>> occurs_predicate("Enter")
    'occurs Enter'
    """
    return OCCURS_PREFIX + name


@dataclass(frozen=True)
class SignalParams:
    """A signal's parameters as written: thresholds, tolerance, minimum durations (s).

    ``None`` minimum durations mean one tick (the spec's default).
    """

    hi: float = 0.8
    lo: float = 0.2
    min_hi_s: float | None = None
    min_lo_s: float | None = None
    tol: float = 0.05

    def ticks(self, dt_s: float) -> TickParams:
        """The parameters with durations converted to ticks: ``round(d / dt)``, at least 1."""

        def conv(d: float | None) -> int:
            return 1 if d is None else max(1, round(d / dt_s))

        return TickParams(self.hi, self.lo, conv(self.min_hi_s), conv(self.min_lo_s), self.tol)


@dataclass(frozen=True)
class Item:
    """A qualitative activation of a gestalt: ``hi(S)``, ``lo(S)``, ``rise(S)``, ``fall(S)``,
    or its absence (``negated``): ``no hi(S)`` … ``no fall(S)`` (docs/chronicles.md).

    >>> str(Item("rise", "X", negated=True))
    'no rise(X)'
    """

    kind: str
    signal: str
    negated: bool = False
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)

    def __str__(self) -> str:
        return f"{'no ' if self.negated else ''}{self.kind}({self.signal})"


@dataclass(frozen=True)
class Gestalt:
    """``AG(items)[start, end]`` over two of the chronicle's points."""

    start: str
    end: str
    items: tuple[Item, ...]


@dataclass(frozen=True)
class Choice:
    """Alternatives over ``[start, end]`` (extension): at least one of ``options`` holds.

    >>> str(Choice("a", "b", (Item("hi", "X"), Item("rise", "Y", negated=True))))
    'hi(X) or no rise(Y)'
    """

    start: str
    end: str
    options: tuple[Item, ...]
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)

    def __str__(self) -> str:
        return " or ".join(str(it) for it in self.options)


@dataclass(frozen=True)
class Bound:
    """``within end - start <= seconds`` (``lower``: ``within seconds <= end - start``)."""

    start: str
    end: str
    seconds: float
    lower: bool = False
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)

    def __str__(self) -> str:
        if self.lower:
            return f"within {self.seconds:g}s <= {self.end} - {self.start}"
        return f"within {self.end} - {self.start} <= {self.seconds:g}s"

    def ticks(self, dt_s: float) -> int:
        return round(self.seconds / dt_s)


@dataclass(frozen=True)
class Holds:
    """``holds P(args) at point``: a belief-base fact holding at the point's tick."""

    predicate: str
    args: tuple[str, ...]
    point: str
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)

    def __str__(self) -> str:
        if self.occurs is not None:
            return f"occurs {self.occurs} at {self.point}"
        return f"holds {self.predicate}({', '.join(self.args)}) at {self.point}"

    @property
    def occurs(self) -> str | None:
        """The chronicle of ``occurs NAME at P`` (extension), None for a belief-base fact."""
        if self.predicate.startswith(OCCURS_PREFIX):
            return self.predicate[len(OCCURS_PREFIX) :]
        return None

    @property
    def variables(self) -> tuple[str, ...]:
        return tuple(a for a in self.args if a.startswith("?"))


@dataclass(frozen=True)
class Ends:
    """``ends F(args) at point`` (extension): an occurrence ends the durative fact ``F``
    (``args`` empty: any arguments) at the point's tick (:mod:`ddp.recognizer.spans`)."""

    fact: str
    args: tuple[str, ...]
    point: str
    line: int = field(default=0, compare=False)
    column: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Chronicle:
    """A defining chronicle: strictly increasing points, gestalts, bounds and its fact."""

    name: str
    points: tuple[str, ...]
    gestalts: tuple[Gestalt, ...]
    bounds: tuple[Bound, ...] = ()  # upper bounds
    fact: str = ""
    fact_args: tuple[str, ...] = ()
    fact_point: str | None = None
    trigger: Item | None = None
    holds: tuple[Holds, ...] = ()
    lower_bounds: tuple[Bound, ...] = ()  # ``within D <= Pk+1 - Pk``: consecutive points
    choices: tuple[Choice, ...] = ()  # ``[Pi, Pj] Q or Q …``: alternatives (extension)
    ends: tuple[Ends, ...] = ()  # ``ends F(args) at P``: durative facts it ends (extension)
    params: dict[str, SignalParams] = field(default_factory=dict, compare=False)
    path: Path | None = field(default=None, compare=False)
    line: int = field(default=1, compare=False)

    @property
    def signals(self) -> list[str]:
        """Signals the gestalts and choices use, in order of first use."""
        seen: dict[str, None] = {}
        for it in self.all_items:
            seen.setdefault(it.signal, None)
        return list(seen)

    @property
    def all_items(self) -> list[Item]:
        """Every item of its gestalts, then every alternative of its choices."""
        return [it for g in self.gestalts for it in g.items] + [
            it for ch in self.choices for it in ch.options
        ]

    def variants(self) -> tuple[Chronicle, ...]:
        """The conjunctive chronicles it stands for: one per way of picking an alternative
        of each choice (the first alternatives first), the pick a gestalt of its own;
        ``(self,)`` without choices. An assignment satisfies the chronicle iff it
        satisfies one of them.

        >>> text = "chronicle A\\n points a < t\\n [a, t] hi(X) or lo(Y), rise(Z)\\nend\\n"
        >>> c = parse_text(text)[0]
        >>> [", ".join(str(g.items[0]) for g in v.gestalts) for v in c.variants()]
        ['rise(Z), hi(X)', 'rise(Z), lo(Y)']
        """
        if not self.choices:
            return (self,)
        import itertools

        out = []
        for pick in itertools.product(*(ch.options for ch in self.choices)):
            extra = tuple(
                Gestalt(ch.start, ch.end, (it,)) for ch, it in zip(self.choices, pick, strict=True)
            )
            out.append(replace(self, gestalts=self.gestalts + extra, choices=()))
        return tuple(out)

    @property
    def recognition_point(self) -> str:
        return self.points[-1]

    @property
    def dated_at(self) -> str:
        """The point that dates the fact (the recognition point unless ``fact … at``)."""
        return self.fact_point or self.points[-1]

    @property
    def parameterized(self) -> bool:
        return bool(self.holds)

    @property
    def occurs(self) -> tuple[Holds, ...]:
        """Its ``occurs NAME at P`` conditions (extension)."""
        return tuple(h for h in self.holds if h.occurs is not None)

    def tick_params(self, signal: str, dt_s: float) -> TickParams:
        return self.params.get(signal, SignalParams()).ticks(dt_s)

    def gaps(self, dt_s: float) -> tuple[int, ...]:
        """Per step ``k -> k+1`` the least ``p_k+1 - p_k`` in ticks: 1 (the strict order)
        unless a lower bound asks for more."""
        order = {p: i for i, p in enumerate(self.points)}
        out = [1] * (len(self.points) - 1)
        for b in self.lower_bounds:
            k = order[b.start]
            out[k] = max(out[k], b.ticks(dt_s))
        return tuple(out)

    def max_min_duration(self, dt_s: float) -> int:
        """The largest minimum run length (ticks) of the signals used: the online delay bound."""
        return max((self.tick_params(s, dt_s).max_min for s in self.signals), default=1)


@dataclass(frozen=True)
class ChronicleSet:
    """Chronicles loaded from one or more files; names are unique."""

    chronicles: tuple[Chronicle, ...]

    def __iter__(self) -> Iterator[Chronicle]:
        return iter(self.chronicles)

    def __len__(self) -> int:
        return len(self.chronicles)

    def __getitem__(self, name: str) -> Chronicle:
        for c in self.chronicles:
            if c.name == name:
                return c
        raise KeyError(name)

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.chronicles]

    @property
    def signals(self) -> list[str]:
        seen: dict[str, None] = {}
        for c in self.chronicles:
            for s in c.signals:
                seen.setdefault(s, None)
        return list(seen)

    def max_min_duration(self, dt_s: float) -> int:
        return max((c.max_min_duration(dt_s) for c in self.chronicles), default=1)


@lru_cache(maxsize=1)
def _parser():
    from lark import Lark

    grammar = (Path(__file__).with_name("chronicle.lark")).read_text()
    return Lark(
        grammar,
        parser="lalr",
        propagate_positions=True,
        maybe_placeholders=False,
        cache=_parser_cache(),
    )


def _parser_cache() -> str | bool:
    """Where lark keeps the grammar's LALR tables between runs (most of ``ddp replay``'s
    parsing start-up): a file in a directory of the system's temporary directory that only
    this user can write, since lark unpickles it (its own default is a predictable name in
    the shared temporary directory). False (no cache) when there is no such directory.
    lark checks the file against the grammar, its options and versions."""
    import os
    import tempfile

    getuid = getattr(os, "getuid", None)
    if getuid is None:
        return False
    folder = Path(tempfile.gettempdir()) / f"ddp-cache-{getuid()}"
    try:
        folder.mkdir(mode=0o700, exist_ok=True)
        info = folder.lstat()
    except OSError:
        return False
    if not folder.is_dir() or folder.is_symlink() or info.st_uid != getuid():
        return False
    if info.st_mode & 0o022:  # others could write into it
        return False
    return str(folder / "chronicle-grammar.lark-cache")


_EXPECTED_NAMES = {
    "NAME": "a name",
    "VAR": "a variable (?x)",
    "VALUE": "a number or duration",
    "_NL": "end of line",
    "LSQB": "'['",
    "RSQB": "']'",
    "LPAR": "'('",
    "RPAR": "')'",
    "COMMA": "','",
    "LESSTHAN": "'<'",
    "MINUS": "'-'",
    "EQUAL": "'='",
    "$END": "end of file",
}


def _describe(expected: Iterable[str]) -> str:
    words = []
    for name in sorted(set(expected)):
        if name in _EXPECTED_NAMES:
            words.append(_EXPECTED_NAMES[name])
        elif name.isupper() and not name.startswith("_"):
            words.append(f"'{name.lower()}'")
        else:
            words.append(name.lower())
    return ", ".join(dict.fromkeys(words)) or "something else"


def parse_text(text: str, path: str | Path | None = None) -> list[Chronicle]:
    """Parse one file's text into chronicles (signal settings resolved); InputError on errors."""
    from lark.exceptions import (
        UnexpectedCharacters,
        UnexpectedEOF,
        UnexpectedInput,
        UnexpectedToken,
    )

    if not text.endswith("\n"):
        text += "\n"
    try:
        tree = _parser().parse(text)
    except UnexpectedToken as exc:
        tok = exc.token
        shown = (
            "end of line"
            if tok.type == "_NL"
            else ("end of file" if tok.type == "$END" else repr(str(tok)))
        )
        raise InputError(
            path,
            f"unexpected {shown}; expected {_describe(exc.accepts or exc.expected)}",
            exc.line,
            exc.column,
        ) from None
    except UnexpectedCharacters as exc:
        raise InputError(
            path,
            f"unexpected character {text[exc.pos_in_stream]!r}; expected {_describe(exc.allowed or [])}",
            exc.line,
            exc.column,
        ) from None
    except UnexpectedEOF as exc:
        lines = text.splitlines()
        raise InputError(
            path,
            f"unexpected end of file; expected {_describe(exc.expected)}",
            len(lines),
            len(lines[-1]) + 1,
        ) from None
    except UnexpectedInput as exc:  # pragma: no cover - other lark errors
        raise InputError(
            path, str(exc), getattr(exc, "line", 1), getattr(exc, "column", 1)
        ) from None
    return _Builder(path).build(tree)


def load_chronicles(paths: Iterable[str | Path]) -> ChronicleSet:
    """Load ``.chr`` files; chronicle names must be unique across all of them."""
    out: list[Chronicle] = []
    seen: dict[str, Chronicle] = {}
    for p in paths:
        p = Path(p)
        if not p.exists():
            raise InputError(p, "no such file")
        text = read_text(p)  # a byte-order mark is skipped, non-UTF-8 bytes located
        parsed = parse_text(text, p)
        if not parsed:
            raise InputError(p, "no chronicle in this file (expected 'chronicle NAME' … 'end')")
        for c in parsed:
            if c.name in seen:
                first = seen[c.name]
                raise InputError(
                    p,
                    f"chronicle '{c.name}' already defined at {first.path}:{first.line}",
                    c.line,
                    1,
                )
            seen[c.name] = c
            out.append(c)
    chronicles = ChronicleSet(tuple(out))
    occurs_layers(chronicles)  # an unknown NAME or a cycle of ``occurs``: located errors
    from ddp.recognizer.spans import check_ends

    check_ends(chronicles)  # ``ends F`` for a fact no chronicle starts: located
    return chronicles


def occurs_layers(chronicles: ChronicleSet, strict: bool = True) -> list[ChronicleSet]:
    """The chronicles in layers for ``occurs NAME at P`` (extension): the first layer uses
    no other chronicle, each later one only chronicles of earlier layers, each chronicle as
    early as possible. One layer when no chronicle uses ``occurs``. InputError, located at
    the ``occurs`` statement, for a NAME not in the set or a cycle (a chronicle occurring in
    itself, directly or through others). With ``strict=False`` a NAME not in the set is no
    error: its ``occurs NAME`` facts are the caller's (``recognize(..., facts)``).

    >>> text = "chronicle A\\n points a < t\\n [a, t] hi(X)\\nend\\n"
    >>> text += "chronicle B\\n points a < t\\n [a, t] hi(Y)\\n occurs A at a\\nend\\n"
    >>> [s.names for s in occurs_layers(ChronicleSet(tuple(parse_text(text))))]
    [['A'], ['B']]
    """
    by_name = {c.name: c for c in chronicles}
    for c in chronicles:
        for h in c.occurs:
            if h.occurs not in by_name and strict:
                raise InputError(
                    c.path,
                    f"occurs {h.occurs}: no chronicle '{h.occurs}' among those loaded "
                    f"({', '.join(by_name)})",
                    h.line or c.line,
                    h.column or 1,
                )
    level: dict[str, int] = {}
    state: dict[str, int] = {}  # 1: being visited, 2: done

    def visit(c: Chronicle, path: list[str]) -> int:
        if state.get(c.name) == 2:
            return level[c.name]
        state[c.name] = 1
        depth = 0
        for h in c.occurs:
            inner = by_name.get(h.occurs)
            if inner is None:
                continue
            if state.get(inner.name) == 1:
                cycle = [*path[path.index(inner.name) :], inner.name]
                raise InputError(
                    c.path,
                    f"occurs {inner.name}: a cycle of chronicles, "
                    f"{' occurs in '.join(reversed(cycle))}; a chronicle cannot occur in "
                    "itself, directly or through others",
                    h.line or c.line,
                    h.column or 1,
                )
            depth = max(depth, visit(inner, [*path, inner.name]) + 1)
        state[c.name] = 2
        level[c.name] = depth
        return depth

    for c in chronicles:
        visit(c, [c.name])
    n = max(level.values(), default=0) + 1
    return [ChronicleSet(tuple(c for c in chronicles if level[c.name] == k)) for k in range(n)]


def occurs_closure(chronicles: ChronicleSet, name: str) -> ChronicleSet:
    """The chronicles that ``name`` names in ``occurs``, directly or through others."""
    by_name = {c.name: c for c in chronicles}
    todo = [h.occurs for h in by_name[name].occurs]
    seen: dict[str, None] = {}
    while todo:
        n = todo.pop()
        if n in by_name and n not in seen:
            seen[n] = None
            todo += [h.occurs for h in by_name[n].occurs]
    return ChronicleSet(tuple(c for c in chronicles if c.name in seen))


def occurs_delays(chronicles: ChronicleSet, dt_s: float) -> dict[str, int]:
    """Per chronicle its online delay bound ``D`` in ticks: its largest minimum run length,
    plus, with ``occurs NAME``, the largest delay of the chronicles it names (an occurrence
    of NAME at ``t`` is known by ``t + D_NAME - 1``)."""
    out: dict[str, int] = {}
    for layer in occurs_layers(chronicles, strict=False):
        for c in layer:
            out[c.name] = c.max_min_duration(dt_s) + max(
                (out.get(h.occurs, 0) for h in c.occurs), default=0
            )
    return out


def parse_duration(text: str, path, line: int, col: int) -> float:
    """``0.3s`` or ``250ms`` -> seconds; InputError otherwise."""
    m = _DURATION.match(text)
    if not m:
        raise InputError(
            path,
            f"bad duration '{text}': expected a number with unit s or ms (0.3s, 250ms)",
            line,
            col,
        )
    value = float(m.group(1) + (m.group(2) or ""))
    seconds = value / 1000.0 if m.group(3) == "ms" else value
    if not math.isfinite(seconds) or seconds > MAX_DURATION_S:
        raise InputError(
            path,
            f"duration '{text}' too long: at most {MAX_DURATION_S:g} s (clingo counts ticks "
            "in 32-bit integers)",
            line,
            col,
        )
    return seconds


class _Builder:
    """Tree -> chronicles, with the semantic checks (points, keys, variables)."""

    def __init__(self, path) -> None:
        self.path = path

    def err(self, message: str, node) -> InputError:
        meta = getattr(node, "meta", None)
        line = getattr(node, "line", None) or (
            meta.line if meta is not None and not meta.empty else 1
        )
        col = getattr(node, "column", None) or (
            meta.column if meta is not None and not meta.empty else 1
        )
        return InputError(self.path, message, line, col)

    def where(self, node) -> tuple[int, int]:
        """The line and column a tree node starts at."""
        meta = node.meta
        return (meta.line, meta.column) if not meta.empty else (0, 0)

    def build(self, tree) -> list[Chronicle]:
        defaults: dict[str, float | None] = {}
        per_signal: dict[str, dict[str, float | None]] = {}
        where: dict[str, int] = {}  # signal -> line of its last setting
        chronicles = []
        names: dict[str, int] = {}
        for stmt in tree.children:
            if stmt.data == "signal":
                name_tok, *settings = stmt.children
                target = (
                    defaults
                    if str(name_tok) == "default"
                    else per_signal.setdefault(str(name_tok), {})
                )
                target.update(self.settings(settings))
                where[str(name_tok)] = name_tok.line
            else:
                c = self.chronicle(stmt)
                if c.name in names:
                    raise self.err(
                        f"chronicle '{c.name}' already defined at line {names[c.name]}",
                        stmt.children[0],
                    )
                names[c.name] = c.line
                chronicles.append(c)
        for sig, values in [("default", {}), *per_signal.items()]:
            try:
                _make_params({**defaults, **values})
            except _BadParams as exc:
                line = (
                    max(where.get(sig, 1), where.get("default", 1))
                    if sig != "default"
                    else where.get(sig, 1)
                )
                raise InputError(self.path, f"signal {sig}: {exc}", line, 1) from None
        out = []
        for c in chronicles:
            params = {}
            for s in {*c.signals, *per_signal}:
                try:
                    params[s] = _make_params({**defaults, **per_signal.get(s, {})})
                except _BadParams as exc:
                    raise InputError(self.path, f"signal {s}: {exc}", c.line, 1) from None
            out.append(replace(c, params=params))
        return out

    def settings(self, nodes) -> dict[str, float | None]:
        got: dict[str, float | None] = {}
        for node in nodes:
            key_tok, val_tok = node.children
            key, val = str(key_tok), str(val_tok)
            if key not in PARAM_KEYS:
                raise self.err(
                    f"unknown key '{key}'; expected one of {', '.join(PARAM_KEYS)}", key_tok
                )
            if key in ("hi", "lo", "tol"):
                if not _NUMBER.match(val):
                    raise self.err(f"bad number '{val}' for {key}", val_tok)
                number = float(val)
                if not math.isfinite(number) or number < 0 and key == "tol":
                    raise self.err(f"bad value '{val}' for {key}", val_tok)
                got[key] = number
            else:
                seconds = parse_duration(val, self.path, val_tok.line, val_tok.column)
                if seconds <= 0:
                    raise self.err(f"bad duration '{val}' for {key}: must be positive", val_tok)
                keys = ("min_hi", "min_lo") if key == "min" else (key,)
                for k in keys:
                    got[k] = seconds
        return got

    def chronicle(self, node) -> Chronicle:
        name_tok, *body = node.children
        name = str(name_tok)
        points: tuple[str, ...] | None = None
        gestalts, bounds, holds, lower_bounds = [], [], [], []
        choices: list[Choice] = []
        n_variants = 1
        fact, fact_args, fact_point, trigger = name, (), None, None
        fact_node = None
        ends: list[tuple[Ends, object]] = []
        for stmt in body:
            if stmt.data == "points":
                if points is not None:
                    raise self.err("second 'points' statement; a chronicle has exactly one", stmt)
                toks = stmt.children
                points = tuple(str(t) for t in toks)
                for i, t in enumerate(toks):
                    if str(t) in points[:i]:
                        raise self.err(f"point '{t}' declared twice", t)
        if points is None:
            raise self.err(
                f"chronicle '{name}' has no 'points' statement (expected 'points P0 < P1 < …')",
                name_tok,
            )
        order = {p: i for i, p in enumerate(points)}

        def point(tok) -> str:
            if str(tok) not in order:
                raise self.err(f"undeclared point '{tok}'; declared: {', '.join(points)}", tok)
            return str(tok)

        def ordered(a_tok, b_tok, what: str) -> tuple[str, str]:
            a, b = point(a_tok), point(b_tok)
            if order[a] >= order[b]:
                raise self.err(
                    f"{what} [{a}, {b}] goes backwards: '{a}' must come before '{b}'", a_tok
                )
            return a, b

        items_seen: set[Item] = set()
        trigger_node = None
        for stmt in body:
            kind = stmt.data
            if kind == "gestalt":
                a_tok, b_tok, *items = stmt.children
                a, b = ordered(a_tok, b_tok, "interval")
                its = tuple(self.item(i) for i in items if i.data != "choice")
                items_seen.update(its)
                if its:
                    gestalts.append(Gestalt(a, b, its))
                for node in items:
                    if node.data != "choice":
                        continue
                    options = tuple(dict.fromkeys(self.item(i) for i in node.children))
                    items_seen.update(options)
                    n_variants *= len(options)
                    if n_variants > MAX_VARIANTS:
                        raise self.err(
                            f"too many alternatives: chronicle '{name}' would stand for "
                            f"{n_variants} conjunctive variants (the product of the numbers "
                            f"of alternatives of its choices), at most {MAX_VARIANTS}",
                            node,
                        )
                    choices.append(Choice(a, b, options, *self.where(node)))
            elif kind == "within":
                sides = {c.data: c.children[0] for c in stmt.children if hasattr(c, "data")}
                b_tok, a_tok = [c for c in stmt.children if not hasattr(c, "data")]
                if not sides:
                    raise self.err(
                        f"within {b_tok} - {a_tok} needs a bound: 'within {b_tok} - {a_tok} "
                        f"<= D', 'within D <= {b_tok} - {a_tok}' or both",
                        stmt,
                    )
                a, b = point(a_tok), point(b_tok)
                if order[a] >= order[b]:
                    raise self.err(
                        f"within {b} - {a} goes backwards: '{a}' must come before '{b}'", b_tok
                    )
                upper = None
                if "upper" in sides:
                    d_tok = sides["upper"]
                    seconds = parse_duration(str(d_tok), self.path, d_tok.line, d_tok.column)
                    if seconds <= 0:
                        raise self.err(
                            f"within {b} - {a} <= {d_tok} can never hold: '{a}' comes before "
                            f"'{b}', at least one tick earlier",
                            d_tok,
                        )
                    upper = seconds
                    bounds.append(Bound(a, b, seconds, False, *self.where(stmt)))
                if "lower" in sides:
                    d_tok = sides["lower"]
                    seconds = parse_duration(str(d_tok), self.path, d_tok.line, d_tok.column)
                    if upper is not None and seconds > upper:
                        raise self.err(
                            f"within {d_tok} <= {b} - {a} <= {sides['upper']} can never hold: "
                            f"the lower bound is above the upper one",
                            d_tok,
                        )
                    if order[b] != order[a] + 1:
                        raise self.err(
                            f"a lower bound relates consecutive points only: {a} and {b} are "
                            f"not neighbours in 'points' (bound the steps between them instead)",
                            d_tok,
                        )
                    lower_bounds.append(Bound(a, b, seconds, True, *self.where(stmt)))
            elif kind == "trigger":
                trigger = self.item(stmt.children[0])
                trigger_node = stmt
            elif kind == "fact":
                if fact_node is not None:
                    raise self.err("second 'fact' statement; a chronicle yields one fact", stmt)
                fact_node = stmt
                fact = str(stmt.children[0])
                for child in stmt.children[1:]:
                    if hasattr(child, "data"):
                        fact_args = self.args(child)
                    else:
                        fact_point = point(child)
            elif kind == "occurs":
                inner = str(stmt.children[0])
                at = point(stmt.children[1]) if len(stmt.children) > 1 else points[-1]
                holds.append(Holds(occurs_predicate(inner), (), at, *self.where(stmt)))
            elif kind == "ends":
                ended, e_args, at = str(stmt.children[0]), (), points[-1]
                for child in stmt.children[1:]:
                    if hasattr(child, "data"):
                        e_args = self.args(child)
                    else:
                        at = point(child)
                ends.append((Ends(ended, e_args, at, *self.where(stmt)), stmt))
            elif kind == "holds":
                pred = str(stmt.children[0])
                args = self.args(stmt.children[1])
                at = point(stmt.children[2]) if len(stmt.children) > 2 else points[-1]
                holds.append(Holds(pred, args, at, *self.where(stmt)))
        if len(points) < 2:
            raise self.err(f"chronicle '{name}' needs at least two points", name_tok)
        if not gestalts and not choices:
            raise self.err(
                f"chronicle '{name}' has no gestalt (expected '[P, Q] hi(S), …')", name_tok
            )
        if trigger is not None and trigger not in items_seen:
            raise self.err(
                f"trigger {trigger} is not one of the chronicle's qualitative activations",
                trigger_node,
            )
        bound_vars = {v for h in holds for v in h.variables}
        for a in fact_args:
            if a.startswith("?") and a not in bound_vars:
                raise self.err(
                    f"fact variable '{a}' is not bound by any 'holds' statement", fact_node
                )
        for e, e_node in ends:
            for a in e.args:
                if a.startswith("?") and a not in bound_vars:
                    raise self.err(
                        f"ends {e.fact}: variable '{a}' is not bound by any 'holds' statement "
                        f"of chronicle '{name}' (bind it, or write 'ends {e.fact}' for any "
                        "arguments)",
                        e_node,
                    )
        return Chronicle(
            name=name,
            points=points,
            gestalts=tuple(gestalts),
            bounds=tuple(bounds),
            fact=fact,
            fact_args=fact_args,
            fact_point=fact_point,
            trigger=trigger,
            holds=tuple(holds),
            lower_bounds=tuple(lower_bounds),
            choices=tuple(choices),
            ends=tuple(e for e, _ in ends),
            path=Path(self.path) if self.path is not None else None,
            line=name_tok.line,
        )

    def item(self, node) -> Item:
        kind_tok, sig_tok = node.children
        if str(kind_tok) not in KINDS:
            raise self.err(
                f"unknown qualitative activation '{kind_tok}'; expected hi, lo, rise or fall",
                kind_tok,
            )
        if str(sig_tok) == "time":
            raise self.err(
                "'time' is the log's clock, not a signal: a gestalt names an activation "
                "column (a behavior or sensor filter)",
                sig_tok,
            )
        return Item(
            str(kind_tok), str(sig_tok), node.data == "noitem", sig_tok.line, sig_tok.column
        )

    def args(self, node) -> tuple[str, ...]:
        return tuple(str(t.children[0]) for t in node.children)


class _BadParams(ValueError):
    """Signal settings that make no parameter set (reported as located input errors)."""


def _make_params(values: dict[str, float | None]) -> SignalParams:
    p = SignalParams(**{k: v for k, v in values.items() if k in ("hi", "lo", "tol")})
    p = replace(p, min_hi_s=values.get("min_hi"), min_lo_s=values.get("min_lo"))
    if not 0 <= p.lo < p.hi:
        raise _BadParams(f"thresholds need 0 <= lo < hi (lo={p.lo}, hi={p.hi})")
    return p
