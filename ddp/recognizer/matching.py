"""Offline recognition: qualitative facts in, clingo grounds and solves once, occurrences out."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ddp.errors import InputError
from ddp.logio import ActivationLog, as_log
from ddp.recognizer.compiler import Channel, Program, compile_chronicles, q
from ddp.recognizer.language import ChronicleSet
from ddp.recognizer.occurrence import FactInterval, Occurrence
from ddp.recognizer.qualitative import H, L, Qualitative, qualitative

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
                raise InputError(
                    c.path,
                    f"chronicle '{c.name}' uses signal '{s}', which the log "
                    f"{'' if path is None else str(path) + ' '}lacks; it has: {', '.join(columns) or 'no signals'}",
                    c.line,
                    1,
                )


def extract(log: ActivationLog, program: Program) -> dict[str, Qualitative]:
    """Qualitative activations of every channel the program uses (channel name -> runs)."""
    return {ch.name: qualitative(ch.signal, log.values(ch.signal), ch.params) for ch in program.channels}


def segment_starts(quals: Iterable[Qualitative], n_ticks: int, facts: Iterable[FactInterval] = ()) -> np.ndarray:
    """Starts of the segments: every run start of every channel and every fact interval bound."""
    parts = [np.zeros(1, dtype=np.int64)]
    parts += [q_.start for q_ in quals]
    for f in facts:
        end = n_ticks - 1 if f.end_tick is None else f.end_tick
        parts.append(np.array([f.start_tick, end + 1], dtype=np.int64))
    starts = np.unique(np.concatenate(parts))
    return starts[(starts >= 0) & (starts < n_ticks)]


def qualitative_facts(
    quals: Mapping[str, Qualitative], n_ticks: int, facts: Iterable[FactInterval] = (), first_tick: int = 0
) -> str:
    """The ASP facts: segments, valid runs, edges and fact intervals (never one per tick)."""
    facts = [f for f in facts]
    out: list[str] = []
    starts = segment_starts(quals.values(), n_ticks, _clip(facts, n_ticks))
    ends = np.concatenate((starts[1:] - 1, [n_ticks - 1]))
    out += [f"seg({i},{a},{b})." for i, (a, b) in enumerate(zip(starts.tolist(), ends.tolist()))]
    for name, qu in quals.items():
        ch = q(name)
        for level, pred in ((H, "hi"), (L, "lo")):
            idx, s, e = qu.runs(level)
            out += [f"{pred}({ch},{r},{a},{b})." for r, a, b in zip(idx.tolist(), s.tolist(), e.tolist())]
        for edges, pred in ((qu.rise, "rise"), (qu.fall, "fall")):
            rows = zip(
                edges.run.tolist(),
                qu.start[edges.run].tolist(),
                edges.t1.tolist(),
                edges.t2.tolist(),
                qu.end[edges.target].tolist(),
            )
            out += [f"{pred}({ch},{r},{a},{t1},{t2},{b})." for r, a, t1, t2, b in rows]
    for i, f in enumerate(_clip(facts, n_ticks)):
        end = n_ticks - 1 if f.end_tick is None else f.end_tick
        args = "(" + ",".join(q(a) for a in f.args) + ("," if len(f.args) == 1 else "") + ")"
        out.append(f"fint({i},{q(f.predicate)},{args},{f.start_tick},{end}).")
    return "\n".join(out) + "\n"


def _clip(facts: list[FactInterval], n_ticks: int) -> list[FactInterval]:
    out = []
    for f in facts:
        end = n_ticks - 1 if f.end_tick is None else min(f.end_tick, n_ticks - 1)
        start = max(f.start_tick, 0)
        if start <= end:
            out.append(FactInterval(f.predicate, tuple(f.args), start, end))
    return out


def solve(program: Program, facts_text: str) -> list[Match]:
    """Ground the program with the facts once and read its single model."""
    import clingo

    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program.text())
    ctl.add("base", [], facts_text)
    ctl.ground([("base", [])])
    found: dict[tuple, Match] = {}
    witness: list[clingo.Symbol] = []

    def on_model(model: clingo.Model) -> None:
        for sym in model.symbols(shown=True):
            if sym.name == "occurrence":
                c, b, t = sym.arguments
                key = (c.string, _binding(b), t.number)
                found[key] = Match(c.string, key[1], t.number, {})
            else:
                witness.append(sym)

    ctl.solve(on_model=on_model)
    for sym in witness:
        c, b, t, j, v = sym.arguments
        m = found.get((c.string, _binding(b), t.number))
        if m is not None:
            m.points[j.number] = v.number
    return sorted(found.values(), key=lambda m: (m.tick, m.chronicle, m.binding))


def _binding(sym) -> tuple[str, ...]:
    return tuple(a.string if a.type.name == "String" else str(a) for a in sym.arguments)


def to_occurrences(program: Program, matches: Iterable[Match], dt_s: float, time0: float = 0.0) -> list[Occurrence]:
    """Typed occurrences from raw matches (points named, fact dated and instantiated)."""
    out = []
    for m in matches:
        cc = program.by_name(m.chronicle)
        c = cc.chronicle
        points = {p: m.points[i] for i, p in enumerate(c.points)}
        env = dict(zip(cc.variables, m.binding))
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
            )
        )
    return out


def recognize(
    log: ActivationLog | pl.DataFrame, chronicles: ChronicleSet, facts: Iterable[FactInterval] = ()
) -> list[Occurrence]:
    """Every occurrence of every chronicle in the log (offline), ordered by tick."""
    log = as_log(log)
    check_signals(chronicles, log.signals, log.path)
    program = compile_chronicles(chronicles, log.dt_s)
    quals = extract(log, program)
    matches = solve(program, qualitative_facts(quals, log.n_ticks, facts))
    time0 = float(log.frame.get_column("time")[0])
    return to_occurrences(program, matches, log.dt_s, time0)


def channel_of(program: Program, name: str) -> Channel:
    for ch in program.channels:
        if ch.name == name:
            return ch
    raise KeyError(name)
