"""Online recognition: one tick at a time, the offline result, each occurrence reported once.

Per tick the recognizer only updates the qualitative state of every channel with a few
numpy operations (levels, run lengths, the running max/min that decide edges). It calls
clingo only when something qualitative happens: a valid run closes, a raw run becomes
long enough to be valid (which may complete an edge), or a belief-base fact is asserted
or retracted. Each call grounds the program on the retained intervals, with the open runs
assumed to go on for a look-ahead; an occurrence at tick ``t`` becomes certain at
``t + D - 1`` (``D``: the chronicle's largest minimum duration) unless another event
comes first, in which case it is recomputed. Intervals that ended longer ago than the
chronicles' horizon (their ``within`` bounds, see ``docs/asp-encoding.md``) are forgotten.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ddp.recognizer.compiler import Program, compile_chronicles
from ddp.recognizer.language import ChronicleSet
from ddp.recognizer.matching import ChannelFacts, check_signals, qualitative_facts, solve, to_occurrences
from ddp.recognizer.occurrence import FactInterval, Occurrence
from ddp.recognizer.qualitative import H, L, M

DEFAULT_HORIZON_S = 600.0


@dataclass
class _Run:
    id: int
    level: int
    start: int
    end: int | None  # None: still open


@dataclass
class _Edge:
    kind: str  # "rise" or "fall"
    src: _Run
    t2: int
    target: _Run


def horizon_ticks(program: Program, default_ticks: int) -> int:
    """How far back an occurrence's points can lie from its recognition point.

    The longest ``p_n - p_0`` the bounds and the strict order allow (shortest paths in the
    chronicle's distance graph); a chronicle without such a bound gets ``default_ticks``.
    """
    worst = 0
    for cc in program.chronicles:
        n = len(cc.points)
        dist = np.full((n, n), np.inf)
        np.fill_diagonal(dist, 0.0)
        for i in range(n - 1):
            dist[i + 1, i] = -1.0  # p_i - p_{i+1} <= -1
        for i, j, d in cc.bounds:
            dist[i, j] = min(dist[i, j], d)  # p_j - p_i <= d
        for k in range(n):
            dist = np.minimum(dist, dist[:, k : k + 1] + dist[k : k + 1, :])
        span = dist[0, n - 1]
        worst = max(worst, int(span) if np.isfinite(span) else default_ticks)
    return worst


class OnlineRecognizer:
    """Feed one row per tick with :meth:`push`; get the occurrences that became certain."""

    def __init__(
        self,
        chronicles: ChronicleSet,
        signals: Sequence[str],
        dt_s: float,
        horizon_s: float = DEFAULT_HORIZON_S,
    ) -> None:
        signals = list(signals)
        check_signals(chronicles, signals)
        self.chronicles = chronicles
        self.dt_s = dt_s
        self.program = compile_chronicles(chronicles, dt_s)
        chans = self.program.channels
        self._names = [ch.name for ch in chans]
        self._cols = np.array([signals.index(ch.signal) for ch in chans], dtype=np.intp)
        self._hi = np.array([ch.params.hi for ch in chans])
        self._lo = np.array([ch.params.lo for ch in chans])
        self._tol = np.array([ch.params.tol for ch in chans])
        self._min = {H: [ch.params.min_hi for ch in chans], L: [ch.params.min_lo for ch in chans]}
        self._delay = {cc.name: cc.max_min_duration for cc in self.program.chronicles}
        n_points = max((len(cc.points) for cc in self.program.chronicles), default=2)
        bound_sum = max((sum(d for _, _, d in cc.bounds) for cc in self.program.chronicles), default=0)
        self._lookahead = bound_sum + 2 * n_points + max(self._delay.values(), default=1) + 4
        self._keep = horizon_ticks(self.program, round(horizon_s / dt_s)) + max(self._delay.values(), default=1) + 2
        k = len(chans)
        self.tick = -1
        self._raw = np.full(k, 2, dtype=np.int8)  # no level yet: the first tick changes
        self._raw_start = np.zeros(k, dtype=np.int64)
        self._valid_at = np.full(k, -1, dtype=np.int64)
        self._prev = np.zeros(k)
        self._runmax = np.zeros(k)
        self._runmin = np.zeros(k)
        self._ok_up = np.zeros(k, dtype=bool)
        self._ok_dn = np.zeros(k, dtype=bool)
        self._snap_up = np.zeros(k, dtype=bool)
        self._snap_dn = np.zeros(k, dtype=bool)
        self._open: list[_Run | None] = [None] * k
        self._last_valid: list[_Run | None] = [None] * k
        self._runs: list[list[_Run]] = [[] for _ in range(k)]
        self._edges: list[list[_Edge]] = [[] for _ in range(k)]
        self._next_id = [0] * k
        self._facts: dict[tuple[str, tuple[str, ...]], list[list]] = {}
        self._dirty = False
        self._pending: dict[tuple, tuple[int, Occurrence]] = {}
        self._next_confirm = np.iinfo(np.int64).max
        self._reported: dict[tuple, int] = {}
        self.calls = 0

    # ------------------------------------------------------------------ belief-base facts
    def assert_fact(self, predicate: str, args: tuple[str, ...], start_tick: int) -> None:
        """``predicate(args)`` holds from ``start_tick`` on (until retracted)."""
        spans = self._facts.setdefault((predicate, tuple(args)), [])
        if not spans or spans[-1][1] is not None:
            spans.append([start_tick, None])
            self._dirty = True

    def retract_fact(self, predicate: str, args: tuple[str, ...], end_tick: int) -> None:
        """``predicate(args)`` held up to and including ``end_tick``."""
        spans = self._facts.get((predicate, tuple(args)))
        if spans and spans[-1][1] is None:
            spans[-1][1] = end_tick
            self._dirty = True

    # ------------------------------------------------------------------------- per tick
    def push(self, values: Sequence[float] | np.ndarray) -> list[Occurrence]:
        """One tick's row (aligned with ``signals``); the occurrences now certain."""
        t = self.tick = self.tick + 1
        x = np.asarray(values, dtype=np.float64)[self._cols]
        lev = np.where(x >= self._hi, H, np.where(x <= self._lo, L, M)).astype(np.int8)
        changed = lev != self._raw
        event = self._dirty
        if changed.any():
            event |= self._changes(np.flatnonzero(changed), lev, t)
        # running max/min since the last valid run ended: the edges' monotonicity
        self._ok_up &= x >= self._runmax - self._tol
        self._ok_dn &= x <= self._runmin + self._tol
        np.maximum(self._runmax, x, out=self._runmax)
        np.minimum(self._runmin, x, out=self._runmin)
        if changed.any():
            self._snap_up[changed] = self._ok_up[changed]
            self._snap_dn[changed] = self._ok_dn[changed]
        self._prev = x
        now_valid = self._valid_at == t
        if now_valid.any():
            self._validate(np.flatnonzero(now_valid), t)
            event = True
        out: list[Occurrence] = []
        if event:
            self._dirty = False
            out = self._recognize(t, final=False)
        if self._next_confirm <= t:
            out += self._confirm(t)
        return out

    def finish(self) -> list[Occurrence]:
        """End of the stream: report what the data seen so far makes certain."""
        if self.tick < 0:
            return []
        out = self._recognize(self.tick, final=True)
        self._pending.clear()
        self._next_confirm = np.iinfo(np.int64).max
        return out

    # --------------------------------------------------------------- qualitative state
    def _changes(self, chans: np.ndarray, lev: np.ndarray, t: int) -> bool:
        closed = False
        for c in chans.tolist():
            run = self._open[c]
            if run is not None:  # the valid run ends at t - 1
                run.end = t - 1
                self._open[c] = None
                self._last_valid[c] = run
                self._runmax[c] = self._runmin[c] = self._prev[c]
                self._ok_up[c] = self._ok_dn[c] = True
                closed = True
            level = int(lev[c])
            self._raw[c] = level
            self._raw_start[c] = t
            self._valid_at[c] = t + self._min[level][c] - 1 if level != M else -1
        return closed

    def _validate(self, chans: np.ndarray, t: int) -> None:
        for c in chans.tolist():
            level, start = int(self._raw[c]), int(self._raw_start[c])
            self._valid_at[c] = -1
            run = _Run(self._next_id[c], level, start, None)
            self._next_id[c] += 1
            prev = self._last_valid[c]
            if prev is not None and prev.level != level:
                ok = self._snap_up[c] if level == H else self._snap_dn[c]
                if ok:
                    self._edges[c].append(_Edge("rise" if level == H else "fall", prev, start, run))
            self._open[c] = run
            self._runs[c].append(run)

    # ------------------------------------------------------------------- recognition
    def _forget(self, t: int) -> None:
        old = t - self._keep
        for c in range(len(self._runs)):
            runs = self._runs[c]
            if runs and runs[0].end is not None and runs[0].end < old:
                self._runs[c] = [r for r in runs if r.end is None or r.end >= old]
                self._edges[c] = [e for e in self._edges[c] if e.target.end is None or e.target.end >= old]
        for spans in self._facts.values():
            spans[:] = [s for s in spans if s[1] is None or s[1] >= old]
        for key in [k for k, tick in self._reported.items() if tick < old]:
            del self._reported[key]

    def _channel_facts(self, horizon: int) -> dict[str, ChannelFacts]:
        out = {}
        for c, name in enumerate(self._names):
            hi, lo, rise, fall = [], [], [], []
            for r in self._runs[c]:
                (hi if r.level == H else lo).append((r.id, r.start, horizon if r.end is None else r.end))
            for e in self._edges[c]:
                end = horizon if e.target.end is None else e.target.end
                row = (e.src.id, e.src.start, e.src.end, e.t2, end)
                (rise if e.kind == "rise" else fall).append(row)
            out[name] = ChannelFacts(hi, lo, rise, fall)
        return out

    def _fact_intervals(self, horizon: int) -> Iterable[FactInterval]:
        for (pred, args), spans in self._facts.items():
            for start, end in spans:
                yield FactInterval(pred, args, start, horizon if end is None else end)

    def _recognize(self, t: int, final: bool) -> list[Occurrence]:
        self._forget(t)
        horizon = t if final else t + self._lookahead
        text = qualitative_facts(self._channel_facts(horizon), horizon + 1, self._fact_intervals(horizon))
        self.calls += 1
        occs = to_occurrences(self.program, solve(self.program, text), self.dt_s)
        self._pending.clear()
        out = []
        for o in occs:
            key = (o.chronicle, o.tick, o.fact_args)
            delay = self._delay[o.chronicle]
            if key in self._reported or o.tick < t - delay + 1:
                continue
            if final or o.tick + delay - 1 <= t:
                out.append(self._report(key, o, t))
            else:
                self._pending[key] = (o.tick + delay - 1, o)
        self._next_confirm = min((c for c, _ in self._pending.values()), default=np.iinfo(np.int64).max)
        return out

    def _confirm(self, t: int) -> list[Occurrence]:
        out = []
        for key, (when, o) in list(self._pending.items()):
            if when <= t:
                del self._pending[key]
                out.append(self._report(key, o, t))
        self._next_confirm = min((c for c, _ in self._pending.values()), default=np.iinfo(np.int64).max)
        return out

    def _report(self, key: tuple, o: Occurrence, t: int) -> Occurrence:
        self._reported[key] = o.tick
        return replace(o, reported_tick=t)
