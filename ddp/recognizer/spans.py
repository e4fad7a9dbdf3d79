"""Durative facts (an extension of the language): a chronicle starts a fact, another ends it.

A chronicle's ``fact F(args) at P`` starts ``F(args)``; ``ends F(args) at Q`` in another
(or the same) chronicle ends it. :func:`fact_spans` turns the occurrences of an offline
recognition into the spans the facts held over (docs/chronicles.md, "durative facts").
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ddp.errors import InputError
from ddp.recognizer.language import Chronicle, ChronicleSet
from ddp.recognizer.occurrence import Occurrence


@dataclass(frozen=True)
class FactSpan:
    """``fact(args)`` from ``start_tick`` (the fact tick of the occurrence of
    ``started_by``) until ``end_tick`` (the ending point's tick of the occurrence of
    ``ended_by``): it holds at ``start_tick <= k < end_tick``; ``end_tick`` None: still
    holds at the end of the log."""

    fact: str
    args: tuple[str, ...]
    start_tick: int
    end_tick: int | None
    started_by: str
    ended_by: str | None

    def to_json(self, dt_s: float, time0: float = 0.0) -> dict:
        """The ``{"span": …}`` object ``ddp replay --json`` prints."""

        def time(tick: int | None) -> float | None:
            return None if tick is None else round(time0 + tick * dt_s, 9)

        return {
            "span": {
                "fact": self.fact,
                "args": list(self.args),
                "start_tick": self.start_tick,
                "end_tick": self.end_tick,
                "start_time": time(self.start_tick),
                "end_time": time(self.end_tick),
                "started_by": self.started_by,
                "ended_by": self.ended_by,
            }
        }


@dataclass(frozen=True)
class FactEnd:
    """What one occurrence ends: ``fact(args)`` (``args`` None: any arguments) at ``tick``
    (the ending point's tick in the occurrence's witness)."""

    fact: str
    args: tuple[str, ...] | None
    tick: int

    def to_json(self, dt_s: float) -> dict:
        """``{"fact", "args", "tick", "time"}`` (``args`` null: any), for a facts.jsonl line."""
        args = None if self.args is None else list(self.args)
        return {
            "fact": self.fact,
            "args": args,
            "tick": self.tick,
            "time": round(self.tick * dt_s, 9),
        }


def occurrence_ends(occurrence: Occurrence, chronicle: Chronicle) -> list[FactEnd]:
    """The durative facts ``occurrence`` (of ``chronicle``) ends, its variables bound."""
    out = []
    for e in chronicle.ends:
        args = tuple(occurrence.binding.get(a, a) for a in e.args) if e.args else None
        out.append(FactEnd(e.fact, args, occurrence.points[e.point]))
    return out


def has_ends(chronicles: Iterable[Chronicle]) -> bool:
    """Whether some chronicle ends a durative fact."""
    return any(c.ends for c in chronicles)


def check_ends(chronicles: ChronicleSet) -> None:
    """InputError, located at the ``ends`` statement, for a fact no chronicle of the set
    starts, or arguments that are not as many as the fact has."""
    starters: dict[str, Chronicle] = {}
    for c in chronicles:
        starters.setdefault(c.fact, c)
    for c in chronicles:
        for e in c.ends:
            first = starters.get(e.fact)
            if first is None:
                facts = ", ".join(sorted(starters))
                raise InputError(
                    c.path,
                    f"ends {e.fact}: no chronicle among those loaded starts fact "
                    f"'{e.fact}' (their facts: {facts})",
                    e.line or c.line,
                    e.column or 1,
                )
            if e.args and len(e.args) != len(first.fact_args):
                raise InputError(
                    c.path,
                    f"ends {e.fact}: {len(e.args)} arguments, but chronicle '{first.name}' "
                    f"starts {e.fact} with {len(first.fact_args)}",
                    e.line or c.line,
                    e.column or 1,
                )


def fact_spans(
    occurrences: Iterable[Occurrence], chronicles: Iterable[Chronicle]
) -> list[FactSpan]:
    """The spans of the durative facts, from offline occurrences (after ``recognize``).

    Only facts some chronicle ends are durative. Per fact and arguments, a span starts at
    the fact tick of a starting occurrence (one whose chronicle yields the fact) and ends
    at the tick of point ``Q`` of the first ending occurrence (``ends F(args) at Q``, its
    arguments instantiated by its binding; ``ends F`` matches any arguments) with that
    tick after the start; a start while the span is open opens no other one, a start at
    or after its end opens the next. Ordered by fact, start tick, arguments.
    """
    by_name = {c.name: c for c in chronicles}
    durative = {e.fact for c in by_name.values() for e in c.ends}
    if not durative:
        return []
    occs = list(occurrences)
    # starts per (fact, args): (tick, occurrence tick, chronicle)
    starts: dict[tuple[str, tuple[str, ...]], list[tuple[int, int, str]]] = {}
    # ends per fact: (tick, occurrence tick, chronicle, args or None for any)
    ends: dict[str, list[tuple[int, int, str, tuple[str, ...] | None]]] = {}
    for o in occs:
        c = by_name.get(o.chronicle)
        if c is None:
            continue
        if o.fact in durative:
            starts.setdefault((o.fact, o.fact_args), []).append((o.fact_tick, o.tick, c.name))
        for e in occurrence_ends(o, c):
            ends.setdefault(e.fact, []).append((e.tick, o.tick, c.name, e.args))
    out = []
    for (fact, args), found in starts.items():
        enders = sorted(
            (t, r, name) for t, r, name, a in ends.get(fact, ()) if a is None or a == args
        )
        open_end = -1  # the end of the last span (starts before it are inside it)
        for tick, _, name in sorted(found):
            if open_end is None or tick < open_end:
                continue
            end = next(((t, n) for t, _, n in enders if t > tick), None)
            if end is None:
                out.append(FactSpan(fact, args, tick, None, name, None))
                open_end = None
            else:
                out.append(FactSpan(fact, args, tick, end[0], name, end[1]))
                open_end = end[0]
    return sorted(out, key=lambda s: (s.fact, s.start_tick, s.args))
