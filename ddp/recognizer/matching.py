"""Offline recognition: qualitative facts in, clingo grounds and solves once, occurrences out."""

from __future__ import annotations

import atexit
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ddp.errors import InputError
from ddp.logio import ActivationLog, as_log
from ddp.recognizer import asp_parts
from ddp.recognizer.compiler import Channel, Program, compile_chronicles, q
from ddp.recognizer.language import ChronicleSet, occurs_layers, occurs_predicate
from ddp.recognizer.occurrence import FactInterval, Occurrence
from ddp.recognizer.qualitative import H, L, Qualitative, qualitative
from ddp.recognizer.symbols import (
    OccurrenceAtom,
    SymbolError,
    VFormAtom,
    VPieceAtom,
    WitnessAtom,
    shown_atom,
)

if TYPE_CHECKING:
    import polars as pl


@dataclass(frozen=True)
class Match:
    """A raw answer of the ASP program: chronicle, binding arguments, tick, witness ticks."""

    chronicle: str
    binding: tuple[str, ...]
    tick: int
    points: dict[int, int]


def check_signals(chronicles: ChronicleSet, columns: list[str], path=None) -> None:
    """InputError if a chronicle uses a signal that is not a column of the log."""
    for c in chronicles:
        for s in c.signals:
            if s not in columns:
                item = next(it for it in c.all_items if it.signal == s)
                raise InputError(
                    c.path,
                    f"chronicle '{c.name}' uses signal '{s}', which the log "
                    f"{'' if path is None else str(path) + ' '}lacks; it has: {', '.join(columns) or 'no signals'}",
                    item.line or c.line,
                    item.column or 1,
                )


def extract(log: ActivationLog, program: Program) -> dict[str, Qualitative]:
    """Qualitative activations of every channel the program uses (channel name -> runs)."""
    return {
        ch.name: qualitative(ch.signal, log.values(ch.signal), ch.params) for ch in program.channels
    }


@dataclass(frozen=True)
class ChannelFacts:
    """One channel's valid runs ``(id, start, end)`` and edges ``(id, SL, T1, T2, EH)``."""

    hi: list[tuple[int, int, int]]
    lo: list[tuple[int, int, int]]
    rise: list[tuple[int, int, int, int, int]]
    fall: list[tuple[int, int, int, int, int]]

    @classmethod
    def of(cls, qu: Qualitative) -> ChannelFacts:
        def runs(level: int) -> list:
            idx, s, e = qu.runs(level)
            return list(zip(idx.tolist(), s.tolist(), e.tolist(), strict=False))

        def edges(ed) -> list:
            return list(
                zip(
                    ed.run.tolist(),
                    qu.start[ed.run].tolist(),
                    ed.t1.tolist(),
                    ed.t2.tolist(),
                    qu.end[ed.target].tolist(),
                    strict=False,
                )
            )

        return cls(runs(H), runs(L), edges(qu.rise), edges(qu.fall))

    @property
    def n_runs(self) -> int:
        return len(self.hi) + len(self.lo)

    def gaps(self, family: str, n_ticks: int) -> list[tuple[int, int, int]]:
        """``(id, start, end)`` of the gaps of an absence family over ticks ``0..n_ticks-1``:
        ``nh``/``nl`` the ticks outside every valid H/L run, ``nr``/``nf`` the ticks
        between the ticks where rising/falling edges reach their new level (``T2``).

        >>> ChannelFacts([(1, 3, 5)], [], [(0, 0, 1, 3, 5)], []).gaps("nh", 9)
        [(0, 0, 2), (1, 6, 8)]
        >>> ChannelFacts([(1, 3, 5)], [], [(0, 0, 1, 3, 5)], []).gaps("nr", 9)
        [(0, 0, 2), (1, 4, 8)]
        """
        if family in ("nh", "nl"):
            taken = sorted((a, b) for _, a, b in (self.hi if family == "nh" else self.lo))
        else:
            taken = sorted(
                (t2, t2) for _, _, _, t2, _ in (self.rise if family == "nr" else self.fall)
            )
        out = []
        start = 0
        for a, b in taken:
            if a > start:
                out.append((len(out), start, a - 1))
            start = max(start, b + 1)
        if start <= n_ticks - 1:
            out.append((len(out), start, n_ticks - 1))
        return out


def bucket_width(n_runs: int, n_ticks: int) -> int:
    """Width of the index buckets: about two mean run lengths (a few intervals per bucket)."""
    return int(min(max(2 * n_ticks // max(n_runs, 1), 16), 1 << 16))


_GAP_FACT = {"nh": "nohi", "nl": "nolo", "nr": "norise", "nf": "nofall"}


def qualitative_facts(
    quals: Mapping[str, Qualitative | ChannelFacts],
    n_ticks: int,
    facts: Iterable[FactInterval] = (),
    absences: Mapping[str, Iterable[str]] | None = None,
) -> str:
    """The ASP facts: valid runs, edges, the gaps ``absences`` asks for (channel name ->
    families, :meth:`Program.absences`) and fact intervals (never one per tick)."""
    chans = {k: v if isinstance(v, ChannelFacts) else ChannelFacts.of(v) for k, v in quals.items()}
    width = bucket_width(sum(c.n_runs for c in chans.values()), n_ticks)
    out: list[str] = [f"ticks({n_ticks}).", f"#const w = {width}."]
    for name, cf in chans.items():
        ch = q(name)
        out += [f"hi({ch},{r},{a},{b})." for r, a, b in cf.hi]
        out += [f"lo({ch},{r},{a},{b})." for r, a, b in cf.lo]
        out += [f"rise({ch},{r},{a},{t1},{t2},{b})." for r, a, t1, t2, b in cf.rise]
        out += [f"fall({ch},{r},{a},{t1},{t2},{b})." for r, a, t1, t2, b in cf.fall]
        for family in sorted((absences or {}).get(name, ())):
            pred = _GAP_FACT[family]
            out += [f"{pred}({ch},{g},{a},{b})." for g, a, b in cf.gaps(family, n_ticks)]
    for i, f in enumerate(merge_facts(facts, n_ticks)):
        args = "(" + ",".join(q(a) for a in f.args) + ("," if len(f.args) == 1 else "") + ")"
        out.append(f"fint({i},{q(f.predicate)},{args},{f.start_tick},{f.end_tick}).")
    return "\n".join(out) + "\n"


def merge_facts(facts: Iterable[FactInterval], n_ticks: int) -> list[FactInterval]:
    """Fact intervals clipped to the log, overlapping or touching ones of an atom merged."""
    by_atom: dict[tuple[str, tuple[str, ...]], list[tuple[int, int]]] = {}
    for f in facts:
        end = n_ticks - 1 if f.end_tick is None else min(f.end_tick, n_ticks - 1)
        start = max(f.start_tick, 0)
        if start <= end:
            by_atom.setdefault((f.predicate, tuple(f.args)), []).append((start, end))
    out = []
    for (pred, args), spans in by_atom.items():
        spans.sort()
        cur_s, cur_e = spans[0]
        for s_, e_ in spans[1:]:
            if s_ <= cur_e + 1:
                cur_e = max(cur_e, e_)
            else:
                out.append(FactInterval(pred, args, cur_s, cur_e))
                cur_s, cur_e = s_, e_
        out.append(FactInterval(pred, args, cur_s, cur_e))
    return out


def solve(program: Program, facts_text: str, unrolled: bool = True) -> list[Match]:
    """Ground the program with the facts once and read its single model.

    ``unrolled=False`` uses the compact form of the program (see :meth:`Program.parts`).
    """
    import clingo
    from clingo import ast

    ctl = clingo.Control(["--warn=none"])
    with ast.ProgramBuilder(ctl) as builder:
        for statement in _statements(program, unrolled):
            builder.add(statement)
    ctl.add("base", [], facts_text)
    ctl.ground([("base", [])])
    occurrences: list[OccurrenceAtom] = []
    witnesses: list[WitnessAtom] = []
    pieces: list[VPieceAtom] = []
    forms: list[VFormAtom] = []
    lists: dict[type, list] = {
        OccurrenceAtom: occurrences,
        WitnessAtom: witnesses,
        VPieceAtom: pieces,
        VFormAtom: forms,
    }

    def on_model(model: clingo.Model) -> None:
        for sym in model.symbols(shown=True):
            atom = shown_atom(sym)
            lists[type(atom)].append(atom)

    ctl.solve(on_model=on_model)
    found = {o.key: Match(o.chronicle, o.binding, o.tick, {}) for o in occurrences}
    for w in witnesses:
        m = found.get(w.key)
        if m is None:
            raise SymbolError(f"{w} is the witness of no occurrence in the model")
        m.points[w.point] = w.point_tick
    out = [*found.values(), *merge_variants(program, pieces, forms)]
    return sorted(out, key=lambda m: (m.tick, m.chronicle, m.binding))


def merge_variants(
    program: Program, pieces: Iterable[VPieceAtom], forms: Iterable[VFormAtom]
) -> list[Match]:
    """The occurrences of chronicles with alternatives from their variants' pieces.

    ``R`` of the chronicle is the union of its variants' ``R``; an occurrence is a maximal
    run of it, dated by its first tick ``A``. Every variant with ``A`` in its ``R`` has a
    piece starting at ``A`` (else ``A - 1`` would be in ``R``). The fact tick is the largest
    fact-point tick over those variants' latest assignments at ``A``; the witness is the
    latest assignment of the first variant reaching it.
    """
    spans: dict[tuple[str, tuple[str, ...]], list[tuple[int, int, int]]] = {}
    for p in pieces:
        spans.setdefault((p.chronicle, p.binding), []).append((p.start, p.end, p.variant))
    form_of: dict[tuple, dict[int, VFormAtom]] = {}
    for f in forms:
        form_of.setdefault((f.chronicle, f.variant, f.binding, f.start), {})[f.point] = f
    out = []
    for (name, binding), found in spans.items():
        c = program.by_name(name).chronicle
        last, dated = len(c.points) - 1, c.points.index(c.dated_at)
        found.sort()
        reach = None  # the last tick of the run so far
        starts: dict[int, list[int]] = {}
        for a, z, i in found:
            if reach is None or a > reach + 1:
                starts[a] = []
            if a in starts:
                starts[a].append(i)
            reach = z if reach is None else max(reach, z)
        for a, variants in starts.items():
            best: dict[int, int] | None = None
            for i in sorted(variants):
                fs = form_of.get((name, i, binding, a), {})
                points = {k: fs[k].at(a) for k in fs}
                points[last] = a
                if len(points) != last + 1:
                    raise SymbolError(
                        f"variant {i} of {name} at {a}: forms of points {sorted(points)}"
                    )
                if best is None or points[dated] > best[dated]:
                    best = points
            assert best is not None
            out.append(Match(name, binding, a, best))
    return out


_PARSED: dict[tuple[int, bool], tuple[Program, list]] = {}
# Parsed clingo ASTs must be freed while clingo is still loaded: at interpreter shutdown
# their finalizers would otherwise run after the library is gone and print noise.
atexit.register(_PARSED.clear)


def _statements(program: Program, unrolled: bool) -> list:
    """The program's statements: its parts' (:meth:`Program.parts`) and the generated
    rules, parsed once per program (online calls reuse them), comments left out."""
    from clingo import ast

    key = (id(program), unrolled)
    hit = _PARSED.get(key)
    if hit is None or hit[0] is not program:
        statements: list = []
        for name, arguments in program.parts(unrolled):
            statements += asp_parts.statements(name, arguments)

        def keep(statement) -> None:
            if statement.ast_type != ast.ASTType.Comment:
                statements.append(statement)

        ast.parse_string(program.generated(indexed=unrolled), keep)
        if len(_PARSED) > 64:
            _PARSED.clear()
        _PARSED[key] = hit = (program, statements)
    return hit[1]


def to_occurrences(
    program: Program, matches: Iterable[Match], dt_s: float, time0: float = 0.0
) -> list[Occurrence]:
    """Typed occurrences from raw matches (points named, fact dated and instantiated)."""
    out = []
    for m in matches:
        cc = program.by_name(m.chronicle)
        c = cc.chronicle
        if sorted(m.points) != list(range(len(c.points))) or len(m.binding) != len(cc.variables):
            raise SymbolError(
                f"occurrence of {c.name} at {m.tick}: witness points {sorted(m.points)} and "
                f"binding {m.binding}, expected points 0..{len(c.points) - 1} and "
                f"{len(cc.variables)} values"
            )
        points = {p: m.points[i] for i, p in enumerate(c.points)}
        env = dict(zip(cc.variables, m.binding, strict=True))
        args = tuple(env.get(a, a) for a in c.fact_args)
        fact_tick = points[c.dated_at]
        out.append(
            Occurrence(
                chronicle=c.name,
                tick=m.tick,
                time=round(time0 + m.tick * dt_s, 9),
                points=points,
                fact=c.fact,
                fact_args=args,
                fact_tick=fact_tick,
                fact_time=round(time0 + fact_tick * dt_s, 9),
                binding=env,
            )
        )
    return out


def recognize(
    log: ActivationLog | pl.DataFrame, chronicles: ChronicleSet, facts: Iterable[FactInterval] = ()
) -> list[Occurrence]:
    """Every occurrence of every chronicle in the log (offline), ordered by tick.

    With ``occurs NAME at P`` (extension) the chronicles are recognized in layers
    (:func:`~ddp.recognizer.language.occurs_layers`), each layer with the occurrences of
    the earlier ones as one-tick facts at their recognition ticks (:func:`occurs_facts`).
    """
    log = as_log(log)
    check_signals(chronicles, log.signals, log.path)
    layers = occurs_layers(chronicles, strict=False)
    if len(layers) > 1:
        facts = list(facts)
        found: list[Occurrence] = []
        for layer in layers:
            found += _recognize_layer(log, layer, [*facts, *occurs_facts(found, layer)])
        return sorted(found, key=lambda o: (o.tick, o.chronicle))
    return _recognize_layer(log, chronicles, facts)


def occurs_facts(occurrences: Iterable[Occurrence], users: ChronicleSet) -> list[FactInterval]:
    """The one-tick facts ``occurs NAME`` at the recognition ticks of the occurrences of
    the chronicles that ``users`` name in ``occurs`` statements (any binding of NAME)."""
    wanted = {h.occurs for c in users for h in c.occurs}
    return [
        FactInterval(occurs_predicate(o.chronicle), (), o.tick, o.tick)
        for o in occurrences
        if o.chronicle in wanted
    ]


def _recognize_layer(
    log: ActivationLog, chronicles: ChronicleSet, facts: Iterable[FactInterval]
) -> list[Occurrence]:
    program = compile_chronicles(chronicles, log.dt_s)
    quals = extract(log, program)
    matches = solve(program, qualitative_facts(quals, log.n_ticks, facts, program.absences))
    time0 = float(log.frame.get_column("time")[0])
    return to_occurrences(program, matches, log.dt_s, time0)


def channel_of(program: Program, name: str) -> Channel:
    for ch in program.channels:
        if ch.name == name:
            return ch
    raise KeyError(name)
