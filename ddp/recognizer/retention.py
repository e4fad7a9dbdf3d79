"""What online recognition may forget: the earliest tick each chronicle point can still take.

Online recognition must report exactly the offline occurrences, so it may only forget a
run, edge or fact interval that no assignment with a recognition point still to decide
can use. Let ``F`` be the earliest recognition tick not yet decided. For each chronicle
this module computes, for every point ``p_i``, a lower bound ``L_i`` on ``p_i`` over all
assignments with ``p_n >= F - 1`` (the tick before ``F`` too: whether it is in ``R``
decides whether ``F`` starts an occurrence). The bounds are propagated to a fixpoint:

- ``L_n = F - 1``, and ``L_i >= L_(i-1) + 1`` (the strict order);
- ``within p_j - p_i <= D``: ``L_i >= L_j - D``;
- ``hi(b)`` / ``lo(b)`` over ``[p_i, p_j]``: ``p_i`` lies in the valid H (L) run holding
  ``p_j``, which ends at ``L_j`` or later, so ``L_i`` is at least the start of the earliest
  such run (a run still open ends at infinity; if there is none yet, the run is still to
  come and starts at the channel's ``future`` tick or later);
- ``rise(b)`` over ``[p_i, p_j]``: ``p_j`` lies in an H run ending at ``L_j`` or later and
  ``p_i`` in the L run just before it (only M between), so ``L_i`` is at least the start of
  the run just before the earliest such H run if that one is L, else the H run's own
  start; with no such H run yet, the edge's L run is the channel's last run if that is L,
  else one to come. ``fall(b)`` is the mirror image.

Each bound is sound, so every iterate is; the iteration stops at the fixpoint (or after a
few rounds for an infeasible chronicle, whose bounds do not matter). A run or edge of a
channel is kept while it ends at or after the smallest ``L_i`` of the points whose items
use the channel (over all chronicles); a fact interval of ``P`` while it ends at or after
the smallest ``L_i`` of the points with ``holds P(...) at p_i``. A point that no item or
bound links to a later point, nor any point before it, has no lower bound (``-inf``): the
evidence its items and facts use is kept whole (exact; memory then grows with the log, see
:func:`unanchored_points`).

Pure functions of plain data (the chronicles' structure, runs as ``(start, end, level)``
arrays); ``OnlineRecognizer`` calls :func:`thresholds` at qualitative events only.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

from ddp.recognizer.compiler import CompiledChronicle
from ddp.recognizer.language import Chronicle
from ddp.recognizer.qualitative import H, L

INF = math.inf


@dataclass(frozen=True)
class Link:
    """An activation ``kind`` (hi, lo, rise, fall, or an absence no_hi … no_fall) of
    channel ``channel`` over ``[i, j]``."""

    kind: str
    channel: int
    i: int
    j: int


@dataclass(frozen=True)
class Structure:
    """What retention needs of one chronicle: its points, items, bounds and facts."""

    name: str
    n_points: int
    links: tuple[Link, ...]
    bounds: tuple[tuple[int, int, int], ...]  # (i, j, D): p_j - p_i <= D ticks
    holds: tuple[tuple[str, int], ...]  # (predicate, point index)
    delay: int  # the largest minimum run length (ticks): occurrences are certain after it
    gaps: tuple[int, ...] = ()  # per step k -> k+1 the least p_k+1 - p_k (default 1)

    @cached_property
    def rules(self) -> tuple[tuple[int, int, int, int, int], ...]:
        """Per link: (mode, level, channel, i, j); mode ``SAME`` (``p_i`` in the ``level``
        run holding ``p_j``), ``EDGE`` (in the run an edge to it leaves), ``RUN_GAP`` (in a
        gap between ``level`` runs), ``EDGE_GAP`` (between the T2 of edges to ``level``)."""
        return tuple((*_BOUND[ln.kind], ln.channel, ln.i, ln.j) for ln in self.links)

    @cached_property
    def steps(self) -> tuple[int, ...]:
        """Per step k -> k+1 the least ``p_k+1 - p_k``."""
        return self.gaps or (1,) * (self.n_points - 1)

    @classmethod
    def of(cls, cc: CompiledChronicle, channel_of: Mapping[str, int]) -> Structure:
        """The structure of a compiled conjunctive chronicle (one variant of a chronicle with
        choices, :attr:`CompiledChronicle.conjunctive`); ``channel_of`` maps a signal to a
        channel."""
        c = cc.chronicle
        order = {p: k for k, p in enumerate(c.points)}
        links = tuple(
            Link(
                f"no_{it.kind}" if it.negated else it.kind,
                channel_of[it.signal],
                order[g.start],
                order[g.end],
            )
            for g in c.gestalts
            for it in g.items
        )
        links = tuple(sorted(links, key=lambda ln: -ln.j))  # later points first: fewer rounds
        holds = tuple((h.predicate, order[h.point]) for h in c.holds)
        return cls(c.name, len(c.points), links, cc.bounds, holds, cc.max_min_duration, cc.gaps)


def unanchored_points(c: Chronicle) -> list[str]:
    """The points whose lower bound does not move on with time: none of them is linked, by
    a gestalt or a ``within`` bound, to a later point that has one (the recognition point
    has one; a point after one that has one has one, by the strict order).

    They form a prefix of the points, the last of which no gestalt or bound ties to any
    later point. Online recognition keeps all the evidence they use (exact, but memory
    grows with the log).
    """
    order = {p: k for k, p in enumerate(c.points)}
    links = [(order[g.start], order[g.end]) for g in (*c.gestalts, *c.choices)]
    links += [(order[b.start], order[b.end]) for b in c.bounds]
    # moves[i]: linked to a point j that moves, i.e. one with some k in (i, j] that does
    # (links go forward, so one backward sweep settles it)
    moves = [False] * (len(c.points) - 1) + [True]
    for i in range(len(c.points) - 2, -1, -1):
        moves[i] = any(any(moves[i + 1 : j + 1]) for k, j in links if k == i)
    return list(c.points[: moves.index(True)])


def unanchored_notes(chronicles: Iterable[Chronicle]) -> list[str]:
    """One line per chronicle with unanchored points (:func:`unanchored_points`)."""
    out = []
    for c in chronicles:
        *before, last = unanchored_points(c) or [None]
        if last is not None:
            also = f" (and that of {', '.join(before)})" if before else ""
            out.append(
                f"chronicle {c.name}: point {last} is not linked to a later point: "
                f"online recognition keeps all its evidence{also}"
            )
    return out


class Track:
    """One channel's retained valid runs, in order: ``end`` is ``inf`` for an open run.

    ``future``: the earliest tick a valid run not yet listed can start (the start of a raw
    run that may still become valid, or the next tick).
    """

    __slots__ = ("start", "level", "future", "_ends", "_index", "_starts", "_t2")

    def __init__(
        self,
        start: Sequence[int],
        end: Sequence[float],
        level: Sequence[int],
        future: int,
        t2: Mapping[str, Sequence[int]] | None = None,
    ) -> None:
        """``t2``: per edge kind (rise, fall) the ticks its retained edges reach their new
        level, in order (for absences of edges)."""
        self.start = start
        self.level = level
        self.future = future
        self._t2 = {H: list((t2 or {}).get("rise", ())), L: list((t2 or {}).get("fall", ()))}
        self._ends: dict[int, list[float]] = {H: [], L: []}
        self._index: dict[int, list[int]] = {H: [], L: []}
        self._starts: dict[int, list[int]] = {H: [], L: []}
        for k, lv in enumerate(level):
            self._ends[lv].append(end[k])
            self._index[lv].append(k)
            self._starts[lv].append(start[k])

    def run_gap_bound(self, level: int, tick: float) -> float:
        """Lower bound of a point sharing a gap between ``level`` runs with a point at
        ``tick`` or later: the end of the last closed ``level`` run starting at or before
        ``tick`` (the gap starts after it; that run is kept); ``-inf`` if there is none."""
        k = bisect_right(self._starts[level], tick) - 1
        ends = self._ends[level]
        while k >= 0 and ends[k] == INF:
            k -= 1
        return ends[k] if k >= 0 else -INF

    def edge_gap_bound(self, to: int, tick: float) -> float:
        """Lower bound of a point sharing a gap between edges to ``to`` (their T2) with a
        point at ``tick`` or later: the last such T2 at or before ``tick``, else ``-inf``."""
        t2 = self._t2[to]
        k = bisect_right(t2, tick) - 1
        return t2[k] if k >= 0 else -INF

    def first_ending_at_or_after(self, level: int, tick: float) -> int | None:
        """Index (among all runs) of the earliest ``level`` run ending at ``tick`` or later."""
        ends = self._ends[level]
        k = bisect_left(ends, tick)
        return self._index[level][k] if k < len(ends) else None

    def same_run_bound(self, level: int, tick: float) -> float:
        """Lower bound of a point sharing a ``level`` run with a point at ``tick`` or later:
        the start of the earliest such run (one to come if there is none)."""
        k = self.first_ending_at_or_after(level, tick)
        return self.future if k is None else self.start[k]

    def edge_bound(self, to: int, tick: float) -> float:
        """Lower bound of the first point of an edge to a ``to`` run whose second point
        lies at ``tick`` or later: the start of the run the edge leaves."""
        frm = L if to == H else H  # the level the edge leaves
        k = self.first_ending_at_or_after(to, tick)
        if k is not None:
            return self.start[k - 1] if k > 0 and self.level[k - 1] == frm else self.start[k]
        if self.level and self.level[-1] == frm:
            return self.start[-1]
        return self.future


SAME, EDGE, RUN_GAP, EDGE_GAP = 0, 1, 2, 3
_BOUND = {
    "hi": (SAME, H),
    "lo": (SAME, L),
    "rise": (EDGE, H),
    "fall": (EDGE, L),
    "no_hi": (RUN_GAP, H),
    "no_lo": (RUN_GAP, L),
    "no_rise": (EDGE_GAP, H),
    "no_fall": (EDGE_GAP, L),
}


def lower_bounds(s: Structure, tracks: Mapping[int, Track], first: int) -> list[float]:
    """Per point the earliest tick it can take in an assignment with ``p_n >= first``."""
    n = s.n_points
    low = [-INF] * n
    low[-1] = float(first)
    for _ in range(4 * (n + len(s.links) + len(s.bounds)) + 4):
        changed = False
        for mode, level, c, i, j in s.rules:
            tr = tracks[c]
            if mode == SAME:
                b = tr.same_run_bound(level, low[j])
            elif mode == EDGE:
                b = tr.edge_bound(level, low[j])
            elif mode == RUN_GAP:
                b = tr.run_gap_bound(level, low[j])
            else:
                b = tr.edge_gap_bound(level, low[j])
            if b > low[i]:
                low[i], changed = b, True
        for i, j, d in s.bounds:
            if low[j] - d > low[i]:
                low[i], changed = low[j] - d, True
        steps = s.steps
        for k in range(1, n):
            if low[k - 1] + steps[k - 1] > low[k]:
                low[k], changed = low[k - 1] + steps[k - 1], True
        if not changed:
            break
    return low


@dataclass(frozen=True)
class Thresholds:
    """Keep a channel's runs and edges, a predicate's fact intervals, ending at or after
    these ticks (``-inf``: keep all; a channel or predicate not listed: none is needed)."""

    channels: dict[int, float]
    facts: dict[str, float]


def thresholds(
    structures: Iterable[Structure], tracks: Mapping[int, Track], now: int
) -> Thresholds:
    """Retention thresholds at tick ``now``: every occurrence before ``now - delay + 1`` is
    decided (reported or ruled out), so ``F = now - delay + 1`` per chronicle."""
    chans: dict[int, float] = {}
    facts: dict[str, float] = {}
    for s in structures:
        low = lower_bounds(s, tracks, now - s.delay)
        for ln in s.links:
            chans[ln.channel] = min(chans.get(ln.channel, INF), low[ln.i])
        for pred, k in s.holds:
            facts[pred] = min(facts.get(pred, INF), low[k])
    return Thresholds(chans, facts)
