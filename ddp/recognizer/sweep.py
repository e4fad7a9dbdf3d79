"""The ASP program's sweep, evaluated in Python: the same answer as clingo on the same facts.

:func:`matches` computes, from the facts :func:`~ddp.recognizer.matching.qualitative_facts`
would write (runs, edges, gaps, fact intervals), exactly the :class:`Match` list that
:func:`~ddp.recognizer.matching.solve` reads from clingo's model: rule by rule the
program of ``asp/qualitative.lp`` (the interval families), the generated ``bind`` and
``adm`` rules (``compiler.py``), ``asp/step.lp`` (pieces and their forms, one step per
pair of consecutive points) and ``asp/chronicles.lp`` (occurrences, witnesses, the pieces
of variants, merged by :func:`~ddp.recognizer.matching.merge_variants`).

The online recognizer uses it on its small windows: a clingo call costs 3-6 ms, whatever
the window (grounding the rules), which is most of a tick's mean cost; this costs tens of
microseconds there. Offline recognition stays with clingo (``recognize``). That both give
the same answer is tested on every property case (``tests/recognizer``) and on the
benchmark's logs (``benchmarks/replay.py``); ``OnlineRecognizer(solver="clingo")`` runs
the ASP program online instead.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from itertools import product

from ddp.recognizer.compiler import (
    FAMILY_ORDER,
    KEY_OF,
    CompiledChronicle,
    Program,
    reduce_gestalts,
)
from ddp.recognizer.matching import ChannelFacts, Match, merge_facts, merge_variants
from ddp.recognizer.occurrence import FactInterval
from ddp.recognizer.symbols import VFormAtom, VPieceAtom

INF = 1_000_000_000  # asp/chronicles.lp: #const inf
NEG = -1_000_000_000  # #const neg

Interval = tuple[int, int, int]  # (id, start, end)
Forms = dict[int, tuple[int, int]]  # earlier point -> (D, V): its tick is min(z - D, V)
Piece = tuple[int, int, tuple, Forms]  # (A, Z, class shared with the next point, forms)


def matches(
    program: Program,
    chans: Mapping[str, ChannelFacts],
    n_ticks: int,
    facts: Iterable[FactInterval] = (),
) -> list[Match]:
    """What ``solve(program, qualitative_facts(chans, n_ticks, facts, program.absences))``
    returns, without clingo."""
    fints: dict[tuple[str, tuple[str, ...]], list[Interval]] = {}
    for i, f in enumerate(merge_facts(facts, n_ticks)):
        fints.setdefault((f.predicate, tuple(f.args)), []).append((i, f.start_tick, f.end_tick))
    families = _Families(chans, n_ticks, fints)
    found: list[Match] = []
    pieces: list[VPieceAtom] = []
    forms: list[VFormAtom] = []
    for cc in program.chronicles:
        for number, v in enumerate(cc.conjunctive, 1):
            for binding in _bindings(v, fints):
                rpieces = _sweep(v, binding, families)
                if cc.variants:
                    for a, z, _, fs in rpieces:
                        pieces.append(VPieceAtom(cc.name, number, binding, a, z))
                        forms += [
                            VFormAtom(cc.name, number, binding, a, p, d, w)
                            for p, (d, w) in fs.items()
                        ]
                    continue
                ends = {z + 1 for _, z, _, _ in rpieces}
                last = len(v.points) - 1
                for a, _, _, fs in rpieces:
                    if a in ends:
                        continue
                    points = {p: min(a - d, w) for p, (d, w) in fs.items()}
                    points[last] = a
                    found.append(Match(cc.name, binding, a, points))
    out = [*found, *merge_variants(program, pieces, forms)]
    return sorted(out, key=lambda m: (m.tick, m.chronicle, m.binding))


class _Families:
    """The intervals ``ivl(Family, Id, S, E)`` of ``asp/qualitative.lp``, made on demand,
    each family's sorted by start (the intervals of one family are disjoint)."""

    def __init__(
        self,
        chans: Mapping[str, ChannelFacts],
        n_ticks: int,
        fints: Mapping[tuple[str, tuple[str, ...]], list[Interval]],
    ) -> None:
        self.chans, self.n_ticks, self.fints = chans, n_ticks, fints
        self._made: dict[tuple[str, str], list[Interval]] = {}

    def of(self, channel: str, kind: str) -> list[Interval]:
        key = (channel, kind)
        hit = self._made.get(key)
        if hit is None:
            hit = self._made[key] = sorted(self._make(channel, kind), key=lambda r: r[1])
        return hit

    def _make(self, channel: str, kind: str) -> list[Interval]:
        cf = self.chans.get(channel)
        if cf is None:
            return []
        if kind == "h":
            return list(cf.hi)
        if kind == "l":
            return list(cf.lo)
        if kind[0] == "n":
            return cf.gaps(kind, self.n_ticks)
        edges = cf.rise if kind[0] == "r" else cf.fall
        if kind[1] == "s":
            return [(r, s, e) for r, s, _, _, e in edges]
        if kind in ("rl", "fh"):  # the run the edge leaves
            return [(r, s, t1) for r, s, t1, _, _ in edges]
        return [(r, t2, e) for r, _, _, t2, e in edges]  # rh, fl: the run it reaches

    def fact(self, predicate: str, args: tuple[str, ...]) -> list[Interval]:
        return sorted(self.fints.get((predicate, args), ()), key=lambda r: r[1])

    def everything(self) -> list[Interval]:
        return [(0, 0, self.n_ticks - 1)]


def _bindings(
    cc: CompiledChronicle, fints: Mapping[tuple[str, tuple[str, ...]], list[Interval]]
) -> list[tuple[str, ...]]:
    """``bind(C, B)``: the values of the chronicle's variables for which every ``holds``
    names some fact interval (``()``, the constant ``u``, without holds)."""
    holds = cc.chronicle.holds
    if not holds:
        return [()]
    atoms = [
        [args for p, args in fints if p == h.predicate and len(args) == len(h.args)] for h in holds
    ]
    out: dict[tuple[str, ...], None] = {}
    for combo in product(*atoms):
        env: dict[str, str] = {}
        ok = True
        for h, args in zip(holds, combo, strict=True):
            for term, value in zip(h.args, args, strict=True):
                if term.startswith("?"):
                    if env.setdefault(term, value) != value:
                        ok = False
                elif term != value:
                    ok = False
        if ok:
            out[tuple(env[v] for v in cc.variables)] = None
    return list(out)


def _adm(
    cc: CompiledChronicle, binding: tuple[str, ...], families: _Families
) -> list[list[tuple[int, int, tuple, tuple]]]:
    """Per point ``adm(C, B, K, S, E, X, Y)``: the intersections of one interval per
    condition, with the ids shared with the point before (X) and after (Y)."""
    c = cc.chronicle
    unary, pair = reduce_gestalts(c)
    env = dict(zip(cc.variables, binding, strict=True))
    order = {p: i for i, p in enumerate(c.points)}
    out = []
    for k in range(len(c.points)):
        conds = sorted(unary[k], key=lambda sk: FAMILY_ORDER[sk[1]])
        lists: list[list[Interval]] = []
        ids: dict[tuple[str, str], int] = {}  # pair key -> position of the condition
        for n, (s, kind) in enumerate(conds):
            ids.setdefault((s, KEY_OF[kind]), n)
            lists.append(families.of(cc.channels[s].name, kind))
        for h in c.holds:
            if order[h.point] == k:
                lists.append(families.fact(h.predicate, tuple(env.get(a, a) for a in h.args)))
        if not lists:
            lists.append(families.everything())
        # intersect: each item (start, end, ids of the intervals taken, one per list)
        cur = [(s, e, (r,)) for r, s, e in lists[0]]
        for ivs in lists[1:]:
            cur = _intersect(cur, ivs)
            if not cur:
                break
        xin = [ids[key] for key in pair[k - 1]] if k > 0 else []
        xout = [ids[key] for key in pair[k]] if k < len(c.points) - 1 else []
        out.append([(s, e, tuple(t[i] for i in xin), tuple(t[i] for i in xout)) for s, e, t in cur])
    return out


def _intersect(
    cur: list[tuple[int, int, tuple]], ivs: list[Interval]
) -> list[tuple[int, int, tuple]]:
    """Two lists of disjoint intervals, sorted by start: their pairwise intersections."""
    out = []
    i = j = 0
    while i < len(cur) and j < len(ivs):
        s1, e1, t = cur[i]
        r, s2, e2 = ivs[j]
        lo, hi = max(s1, s2), min(e1, e2)
        if lo <= hi:
            out.append((lo, hi, (*t, r)))
        if e1 < e2:
            i += 1
        else:
            j += 1
    return out


def _sweep(cc: CompiledChronicle, binding: tuple[str, ...], families: _Families) -> list[Piece]:
    """The pieces of the recognition point (``rpiece``/``rform``), by ``asp/step.lp``."""
    adm = _adm(cc, binding, families)
    n = len(adm)
    gaps = cc.gaps or (1,) * (n - 1)
    within: dict[int, list[tuple[int, int]]] = {}
    for i, j, d in cc.bounds:
        within.setdefault(j, []).append((i, d))
    pieces: list[Piece] = [(s, e, y, {}) for s, e, _, y in adm[0]]
    for k in range(n - 1):
        j, g = k + 1, gaps[k]
        targets: dict[tuple, list[tuple[int, int, tuple]]] = {}
        for s, e, x, y2 in adm[j]:
            targets.setdefault(x, []).append((s, e, y2))
        classes: dict[tuple, list[Piece]] = {}
        for p in pieces:
            if p[2] in targets:
                classes.setdefault(p[2], []).append(p)
        bounds = within.get(j, ())
        new: list[Piece] = []

        for y, ps in classes.items():
            ps.sort(key=lambda p: p[0])
            for m, (a, z, _, forms) in enumerate(ps):
                h = ps[m + 1][0] if m + 1 < len(ps) else INF  # range [A+G, A'+G-1]
                for s, e, y2 in targets[y]:
                    lo, hi = max(a + g, s), min(h + g - 1, e)
                    if lo > hi:
                        continue
                    if lo <= z + g:  # tracking: p_k = z - G
                        tracked = {p: (d + g, v) for p, (d, v) in forms.items()}
                        tracked[k] = (g, INF)
                        _cand(new, bounds, lo, min(hi, z + g), y2, tracked)
                    if z + g + 1 <= hi:  # constant: p_k = Z
                        held = {p: (NEG, min(z - d, v)) for p, (d, v) in forms.items()}
                        held[k] = (NEG, z)
                        _cand(new, bounds, max(lo, z + g + 1), hi, y2, held)
        pieces = new
        if not pieces:
            break
    return pieces


def _cand(
    out: list[Piece],
    bounds: Iterable[tuple[int, int]],
    lo: int,
    hi: int,
    y2: tuple,
    cforms: Forms,
) -> None:
    """Candidate ``[lo, hi]`` of point j with its forms: the bounds ``p_j - p_P <= D``
    drop it when ``D_P > D`` (``broken``) and cut it at ``V_P + D`` (``cut``)."""
    cut = INF
    for point, d in bounds:
        dp, v = cforms[point]
        if dp > d:
            return
        cut = min(cut, v + d)
    if lo <= cut:
        out.append((lo, min(hi, cut), y2, cforms))
