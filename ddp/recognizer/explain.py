"""Why a chronicle occurred (its witness, construct by construct) or did not (the first
construct that fails, with the signal's runs where it fails).

A chronicle's *constructs* are its gestalt items (one ``kind(S)`` over ``[Pi, Pj]`` each),
its bounds and its ``holds``, ordered by the latest point they constrain, then as written.
The chronicle made of the first ``m`` constructs (and the points up to the latest they
name) is a *prefix*; adding a construct only removes assignments, so whether a prefix
has an assignment is monotone in ``m``. When the chronicle does not occur, a binary search
over ``m``, each step a real recognition of the prefix (``compile`` + clingo), finds the
first construct that leaves no assignment: the constructs before it can all be satisfied
together, with it they cannot. ``near``: only assignments whose recognition point lies
within ``window`` ticks of ``near`` count (so no point lies after the window's end): a
window fact held at every point, and one held at the recognition point, select them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace

import numpy as np

from ddp.logio import ActivationLog, as_log
from ddp.recognizer.compiler import ABSENCE
from ddp.recognizer.language import (
    Bound,
    Chronicle,
    ChronicleSet,
    Gestalt,
    Holds,
    Item,
    occurs_closure,
)
from ddp.recognizer.matching import check_signals, merge_facts, occurs_facts, recognize
from ddp.recognizer.occurrence import FactInterval, Occurrence
from ddp.recognizer.qualitative import LEVEL_NAMES, H, L, Qualitative, qualitative

# Fact predicates of the window: ASP strings with a space, so no chronicle can name them.
WINDOW = "explain window"
WINDOW_END = "explain window end"


@dataclass(frozen=True)
class Construct:
    """One condition of a chronicle, located in its file.

    ``what`` is a one-item :class:`Gestalt`, a :class:`Bound` or a :class:`Holds`;
    ``start``/``end`` the indices of the earliest and latest point it constrains.
    """

    what: Gestalt | Bound | Holds
    start: int
    end: int
    line: int = 0
    column: int = 0

    @property
    def item(self) -> Item | None:
        return self.what.items[0] if isinstance(self.what, Gestalt) else None

    def __str__(self) -> str:
        w = self.what
        return f"[{w.start}, {w.end}] {w.items[0]}" if isinstance(w, Gestalt) else str(w)


def constructs(c: Chronicle) -> list[Construct]:
    """The chronicle's constructs, by the latest point they constrain, then as written.

    >>> from ddp.recognizer.language import parse_text
    >>> c, = parse_text("chronicle C\\n points a < b < t\\n [b, t] lo(Y)\\n"
    ...                 " [a, b] hi(X), rise(Y)\\n within t - a <= 5s\\nend\\n")
    >>> [str(k) for k in constructs(c)]
    ['[a, b] hi(X)', '[a, b] rise(Y)', '[b, t] lo(Y)', 'within t - a <= 5s']
    """
    order = {p: i for i, p in enumerate(c.points)}
    out = []
    for g in c.gestalts:
        for it in g.items:
            one = Gestalt(g.start, g.end, (it,))
            out.append(Construct(one, order[g.start], order[g.end], it.line, it.column))
    for b in (*c.bounds, *c.lower_bounds):
        out.append(Construct(b, order[b.start], order[b.end], b.line, b.column))
    for h in c.holds:
        out.append(Construct(h, order[h.point], order[h.point], h.line, h.column))
    return sorted(out, key=lambda k: (k.end, k.line, k.column))


@dataclass(frozen=True)
class Evidence:
    """What the log shows for one construct: the ticks it concerns and a sentence."""

    construct: Construct
    signal: str | None
    ticks: tuple[int, int]
    text: str


@dataclass(frozen=True)
class Explanation:
    """The answer of :func:`explain`.

    ``occurrence`` is set when the chronicle occurred (near ``near_tick``): ``witness`` is
    its witness and ``evidence`` says, construct by construct, why it holds. Otherwise
    ``failing`` is the first construct that fails, ``witness`` the latest placement of the
    points before it that satisfies every construct before it (empty if none is needed),
    and ``evidence`` is about ``failing``.
    """

    chronicle: Chronicle
    dt_s: float
    time0: float
    near_tick: int | None
    window: tuple[int, int] | None  # the ticks the recognition point may take
    occurrences: int  # occurrences found (in the window, with ``near``)
    occurrence: Occurrence | None
    witness: dict[str, int] = field(default_factory=dict)
    failing: Construct | None = None
    placements: int = 0  # how many placements of the prefix before ``failing`` exist
    before: tuple[Construct, ...] = ()  # the constructs that hold together, ``failing`` not
    evidence: tuple[Evidence, ...] = ()
    # a chronicle with alternatives: one explanation per conjunctive variant (the fields
    # above are those of the first variant that occurred, else of the first variant)
    variants: tuple[Explanation, ...] = ()

    @property
    def occurred(self) -> bool:
        return self.occurrence is not None

    def seconds(self, tick: int) -> str:
        return f"{self.time0 + tick * self.dt_s:g} s"

    def format(self) -> str:
        """The explanation as text (what ``ddp explain`` prints)."""
        c = self.chronicle
        if self.variants:
            lines = [
                f"{c.name} has alternatives: {len(self.variants)} conjunctive variants (one "
                "per pick of an alternative of each choice), explained in turn"
            ]
            for i, v in enumerate(self.variants, 1):
                picks = "; ".join(
                    f"[{g.start}, {g.end}] {g.items[0]}"
                    for g in v.chronicle.gestalts[len(c.gestalts) :]
                )
                lines.append(f"--- variant {i}: {picks}")
                lines.append(v.format())
            return "\n".join(lines)
        where = ""
        if self.near_tick is not None and self.window is not None:
            lo, hi = self.window
            where = f" near {self.seconds(self.near_tick)} (recognition point in ticks {lo}..{hi})"
        wit = " ".join(f"{p}={t}" for p, t in self.witness.items())
        lines = []
        if self.occurrence is not None:
            o = self.occurrence
            lines.append(
                f"{c.name} occurred{where}: at tick {o.tick} ({self.seconds(o.tick)}), "
                f"fact {o.fact_atom()} at tick {o.fact_tick} ({self.seconds(o.fact_tick)})"
                + (f"; {self.occurrences} occurrences in all" if self.occurrences > 1 else "")
            )
            lines.append(f"witness: {wit}")
        else:
            k = self.failing
            assert k is not None
            lines.append(f"{c.name} did not occur{where}.")
            loc = f"{c.path}:{k.line}:{k.column}" if c.path is not None else f"line {k.line}"
            if self.witness:
                lines.append(
                    f"the constructs before it hold together ({self.placements} placement"
                    f"{'s' if self.placements != 1 else ''}; shown: {wit})"
                )
            lines.append(
                f"first construct that fails: {k}  ({loc}): with the constructs before it, "
                "no assignment satisfies it"
            )
        for e in self.evidence:
            lines.append(f"  {e.construct}: {e.text}")
        return "\n".join(lines)


def explain(
    log: ActivationLog,
    chronicles: ChronicleSet,
    name: str,
    facts: Iterable[FactInterval] = (),
    near_tick: int | None = None,
    window_ticks: int = 100,
) -> Explanation:
    """Explain chronicle ``name`` on the log: its occurrence (the one whose recognition
    ticks come nearest ``near_tick``, else the first) or the first construct that fails.

    KeyError if no chronicle has that name.
    """
    log = as_log(log)
    c = chronicles[name]
    facts = list(facts)
    inner = occurs_closure(chronicles, name)
    if len(inner):  # ``occurs NAME``: NAME's occurrences as the facts they stand for
        facts += occurs_facts(recognize(log, inner, facts), ChronicleSet((c,)))
    if c.choices:  # each conjunctive variant in turn
        check_signals(ChronicleSet((c,)), log.signals, log.path)
        each = tuple(
            explain(log, ChronicleSet((v,)), name, facts, near_tick, window_ticks)
            for v in c.variants()
        )
        main = next((e for e in each if e.occurred), each[0])
        return replace(main, chronicle=c, variants=each)
    one = ChronicleSet((c,))
    check_signals(one, log.signals, log.path)
    time0 = float(log.frame.get_column("time")[0]) if log.n_ticks else 0.0
    ctx = _Context.of(log, c, facts)
    base = Explanation(c, log.dt_s, time0, near_tick, None, 0, None)
    window_facts: list[FactInterval] = []
    span: tuple[int, int] | None = None  # the ticks every point may take
    if near_tick is not None:
        lo, hi = max(near_tick - window_ticks, 0), near_tick + window_ticks
        window_facts = [FactInterval(WINDOW, (), 0, hi), FactInterval(WINDOW_END, (), lo, hi)]
        span = (0, hi)
        base = replace(base, window=(lo, hi))
    everything = recognize(log, one, facts)
    if near_tick is None:
        found = everything
    else:
        found = recognize(log, ChronicleSet((_windowed(c, c),)), [*facts, *window_facts])
    if found:
        if near_tick is None:
            occ = everything[0]
        else:  # the run of recognition ticks that meets the window nearest near_tick
            nearest = min(found, key=lambda o: abs(o.tick - near_tick))
            occ = max((o for o in everything if o.tick <= nearest.tick), key=lambda o: o.tick)
        ev = tuple(ctx.holding(k, occ.points) for k in constructs(c))
        return replace(
            base, occurrences=len(found), occurrence=occ, witness=dict(occ.points), evidence=ev
        )

    cons = constructs(c)

    def placements(m: int, upto: int = 1) -> list[Occurrence]:
        prefix = _prefix(c, cons[:m], upto, near_tick is not None)
        return recognize(log, ChronicleSet((prefix,)), [*facts, *window_facts])

    lo_m, hi_m = 0, len(cons)  # placements(lo_m) non-empty (m = 0: nothing asked), hi_m empty
    while hi_m - lo_m > 1:
        mid = (lo_m + hi_m) // 2
        if placements(mid):
            lo_m = mid
        else:
            hi_m = mid
    failing = cons[hi_m - 1]
    witness: dict[str, int] = {}
    got: list[Occurrence] = []
    if lo_m > 0:  # the latest placement the constructs before the failing one allow
        got = placements(lo_m, max(failing.end - 1, 1))
        pick = got[-1] if near_tick is None else min(got, key=lambda o: abs(o.tick - near_tick))
        order = {p: i for i, p in enumerate(c.points)}
        witness = {p: t for p, t in pick.points.items() if order[p] <= failing.end}
    ev = ctx.failing(failing, witness, span)
    return replace(
        base,
        failing=failing,
        witness=witness,
        placements=len(got),
        before=tuple(cons[:lo_m]),
        evidence=(ev,),
    )


def _windowed(c: Chronicle, original: Chronicle, near: bool = True) -> Chronicle:
    """``c`` with every point in the window, the recognition point of ``original`` in its end
    (``near=False``: ``c`` as it is)."""
    if not near:
        return c
    extra = [Holds(WINDOW, (), p) for p in c.points]
    if c.points[-1] == original.points[-1]:
        extra.append(Holds(WINDOW_END, (), c.points[-1]))
    return replace(c, holds=(*c.holds, *extra))


def _prefix(c: Chronicle, cons: list[Construct], upto: int = 1, near: bool = True) -> Chronicle:
    """The chronicle of constructs ``cons``, on the points up to the latest they name (at
    least up to index ``upto``), with every point in the window."""
    last = max([upto, 1, *(k.end for k in cons)])
    pick = [k.what for k in cons]
    prefix = replace(
        c,
        points=c.points[: last + 1],
        gestalts=tuple(w for w in pick if isinstance(w, Gestalt)),
        bounds=tuple(w for w in pick if isinstance(w, Bound) and not w.lower),
        lower_bounds=tuple(w for w in pick if isinstance(w, Bound) and w.lower),
        holds=tuple(w for w in pick if isinstance(w, Holds)),
        fact=c.name,
        fact_args=(),
        fact_point=None,
        trigger=None,
    )
    return _windowed(prefix, c, near)


# --- evidence ------------------------------------------------------------------------


@dataclass(frozen=True)
class _Context:
    """What the evidence is read from: the chronicle's signals as runs and values."""

    chronicle: Chronicle
    quals: dict[str, Qualitative]
    values: dict[str, np.ndarray]
    facts: list[FactInterval]
    dt_s: float
    n_ticks: int

    @classmethod
    def of(cls, log: ActivationLog, c: Chronicle, facts: list[FactInterval]) -> _Context:
        values = {s: log.values(s) for s in c.signals}
        quals = {s: qualitative(s, values[s], c.tick_params(s, log.dt_s)) for s in c.signals}
        return cls(c, quals, values, merge_facts(facts, log.n_ticks), log.dt_s, log.n_ticks)

    def runs(self, signal: str, a: int, b: int, most: int = 5) -> str:
        """``H 180..240 (0.81-0.95), M 241..250 (…)``: the runs meeting ticks ``a..b``."""
        q, x = self.quals[signal], self.values[signal]
        a, b = max(a, 0), min(max(a, b), self.n_ticks - 1)
        r0, r1 = q.run_at(a), q.run_at(b)
        parts = []
        for r in range(r0, min(r1, r0 + most - 1) + 1):
            s, e = int(q.start[r]), int(q.end[r])
            seg = x[s : e + 1]
            level = LEVEL_NAMES[int(q.level[r])]
            parts.append(f"{level} {s}..{e} ({seg.min():.2f}-{seg.max():.2f})")
        if r1 > r0 + most - 1:
            parts.append("…")
        return ", ".join(parts)

    def head(self, signal: str) -> str:
        p = self.quals[signal].params
        return f"{signal} (hi={p.hi:g} lo={p.lo:g}, min {p.min_hi}/{p.min_lo} ticks, tol={p.tol:g})"

    def edge_from(self, signal: str, run: int, rising: bool) -> tuple[int, int, int] | None:
        """``(t1, t2, target run)`` of the edge leaving ``run``, if any."""
        q = self.quals[signal]
        edges = q.rise if rising else q.fall
        hit = np.flatnonzero(edges.run == run)
        if hit.size == 0:
            return None
        k = int(hit[0])
        return int(edges.t1[k]), int(edges.t2[k]), int(edges.target[k])

    def fact_spans(self, predicate: str, t: int | None = None) -> list[FactInterval]:
        return [
            f
            for f in self.facts
            if f.predicate == predicate
            and (t is None or f.start_tick <= t <= (f.end_tick if f.end_tick is not None else t))
        ]

    def holding(self, k: Construct, points: dict[str, int]) -> Evidence:
        """Why construct ``k`` holds at the witness ``points``."""
        w = k.what
        if isinstance(w, Bound):
            a, b = points[w.start], points[w.end]
            rel = ">=" if w.lower else "<="
            return Evidence(
                k, None, (a, b), f"{w.end} - {w.start} = {b - a} ticks {rel} {w.ticks(self.dt_s)}"
            )
        if isinstance(w, Holds):
            t = points[w.point]
            spans = "; ".join(_span(f) for f in self.fact_spans(w.predicate, t))
            return Evidence(k, None, (t, t), f"at {w.point}={t}: {spans}")
        it = w.items[0]
        q, x = self.quals[it.signal], self.values[it.signal]
        a, b = points[w.start], points[w.end]
        ticks = f"{w.start}={a}, {w.end}={b}"
        if it.negated:
            text = f"{ticks}: no {it.kind} among {self.runs(it.signal, a, b)}"
        elif it.kind in ("hi", "lo"):
            r = q.run_at(a)
            seg = x[a : b + 1]
            text = (
                f"{ticks} in the {it.kind[0].upper()} run {int(q.start[r])}..{int(q.end[r])} "
                f"(values {seg.min():.2f}-{seg.max():.2f} from {w.start} to {w.end})"
            )
        else:
            edge = self.edge_from(it.signal, q.run_at(a), it.kind == "rise")
            assert edge is not None, "a witness's edge exists"
            t1, t2, _ = edge
            text = f"{ticks}: {it.kind}s from {t1} ({x[t1]:.2f}) to {t2} ({x[t2]:.2f})"
        return Evidence(k, it.signal, (a, b), text)

    def failing(
        self, k: Construct, witness: dict[str, int], window: tuple[int, int] | None
    ) -> Evidence:
        """What the log shows where construct ``k`` fails, after the placement ``witness``
        of the points before it (empty when nothing before it constrains them); ``window``:
        the ticks the points may take (None: the whole log)."""
        c, w = self.chronicle, k.what
        last = self.n_ticks - 1 if window is None else min(window[1], self.n_ticks - 1)
        end_point = c.points[k.end]
        c_tick = witness.get(end_point)
        if isinstance(w, Bound):
            a = witness.get(w.start)
            lim = w.ticks(self.dt_s)
            if a is None or c_tick is None:
                return Evidence(k, None, (0, last), f"{lim} ticks cannot be met")
            rel = "<" if w.lower else ">"
            return Evidence(
                k,
                None,
                (a, c_tick),
                f"the constructs before it place {w.start}={a} at the latest and {w.end} "
                f"at {c_tick} at the earliest: {c_tick - a} ticks "
                f"({(c_tick - a) * self.dt_s:g} s) {rel} {lim} ({w.seconds:g} s)",
            )
        if isinstance(w, Holds):
            after = witness.get(c.points[k.end - 1]) if k.end > 0 else None
            first = 0 if after is None else after + 1
            spans = "; ".join(_span(f) for f in self.fact_spans(w.predicate)[:6])
            return Evidence(
                k,
                None,
                (first, last),
                f"{w.point} must lie after {first - 1 if after is not None else 'the start'} "
                f"(up to {last}); {w.predicate} holds over: {spans or 'no tick of the log'}",
            )
        it = w.items[0]
        s = it.signal
        q, x = self.quals[s], self.values[s]
        a = witness.get(w.start)
        if a is None:  # nothing before it: the item holds over no interval at all
            lo = 0 if window is None else window[0]
            what = {
                "hi": "valid H run",
                "lo": "valid L run",
                "rise": "rising edge",
                "fall": "falling edge",
            }[it.kind]
            return Evidence(
                k,
                s,
                (lo, last),
                f"{self.head(s)} has no {what} where it could hold"
                + f" (ticks {lo}..{last}: {self.runs(s, lo, last)}; max {x[lo : last + 1].max():.2f},"
                f" min {x[lo : last + 1].min():.2f})",
            )
        b = c_tick if c_tick is not None else last
        r = q.run_at(a)
        level = LEVEL_NAMES[int(q.level[r])]
        runs = self.runs(s, a, b)
        at = f"at {w.start}={a} ({x[a]:.2f})"
        if it.negated:
            reason = f"{ABSENCE_WORD[it.kind]} of {s} from {w.start}={a} on: {runs}"
        elif it.kind in ("hi", "lo"):
            want = H if it.kind == "hi" else L
            if q.level[r] != want:
                reason = f"{at} {s} is {level}, not in a valid {it.kind[0].upper()} run: {runs}"
            else:
                e = int(q.end[r])
                reason = (
                    f"{at} {s}'s {level} run lasts to tick {e} (next: {x[e + 1]:.2f} at {e + 1})"
                    if e + 1 < self.n_ticks
                    else f"{at} {s}'s {level} run lasts to the end of the log"
                )
                if c_tick is not None and c_tick > e:
                    reason += f"; the constructs before it put {end_point} at {c_tick} or later"
                else:
                    reason += f"; {end_point} cannot be placed in it: {runs}"
        else:
            rising = it.kind == "rise"
            src = L if rising else H
            if q.level[r] != src:
                reason = (
                    f"{at} {s} is {level}; a {it.kind} over [{w.start}, {w.end}] leaves "
                    f"a valid {'L' if rising else 'H'} run at {w.start}: {runs}"
                )
            else:
                edge = self.edge_from(s, r, rising)
                if edge is None:
                    reason = f"no {it.kind} of {s} leaves the run {at}: {runs}"
                    nxt = r + 1 if r + 1 < q.level.size else None
                    while nxt is not None and q.level[nxt] == 0 and nxt + 1 < q.level.size:
                        nxt += 1
                    if nxt is not None and q.level[nxt] == (H if rising else L):
                        t1, t2 = int(q.end[r]), int(q.start[nxt])
                        seg = x[t1 : t2 + 1] if rising else -x[t1 : t2 + 1]
                        dip = float(np.max(np.maximum.accumulate(seg) - seg))
                        if dip > q.params.tol:
                            reason += (
                                f"; from {t1} to {t2} it is not generally "
                                f"{'increasing' if rising else 'decreasing'} (a "
                                f"{'dip' if rising else 'bump'} of {dip:.3f} > tol {q.params.tol:g})"
                            )
                else:
                    t1, t2, target = edge
                    e = int(q.end[target])
                    reason = (
                        f"{s} {it.kind}s from {t1} to {t2} and stays "
                        f"{'H' if rising else 'L'} to {e}"
                    )
                    if c_tick is not None and not t2 <= c_tick <= e:
                        reason += f"; the constructs before it put {end_point} at {c_tick}"
                    else:
                        reason += f"; {end_point} cannot be placed there: {runs}"
        return Evidence(k, s, (a, b), f"{self.head(s)}: {reason}")


ABSENCE_WORD = {"hi": "an H run", "lo": "an L run", "rise": "a rise", "fall": "a fall"}
assert set(ABSENCE_WORD) == set(ABSENCE)


def _span(f: FactInterval) -> str:
    end = "" if f.end_tick is None else f.end_tick
    return f"{f.predicate}({', '.join(f.args)}) {f.start_tick}..{end}"
