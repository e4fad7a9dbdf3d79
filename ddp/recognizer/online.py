"""Online recognition: one tick at a time, the offline result, each occurrence reported once.

Per tick the recognizer only compares each channel's value with its thresholds (a few
numpy operations on the whole row); the running max/min that decide edges is folded in a
block of rows at a time. It runs the chronicles' program only when something qualitative
happens (a valid run closes, a raw run becomes long enough to be valid, which may complete
an edge, or a belief-base fact is asserted or retracted) and a relaxation of the chronicle
checked in Python (each point in its own runs and edges, before the next point, in the
ones they share) says an occurrence may start where the event can change things. Each
call decides the program on the retained intervals, with the open runs assumed to go on
for a look-ahead: by clingo (the default), or with ``solver="sweep"`` by
:mod:`ddp.recognizer.sweep` (the program's sweep evaluated in Python, tested to give
clingo's answer on the same facts; about five times cheaper per tick). An
occurrence at tick ``t`` becomes certain at ``t + D - 1`` (``D``: the chronicle's largest
minimum duration) unless another event comes first, in which case it is recomputed. Runs, edges and fact intervals that no
assignment with a recognition point still to decide can use are forgotten
(:mod:`ddp.recognizer.retention`, ``docs/asp-encoding.md``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ddp.recognizer import sweep
from ddp.recognizer.compiler import Program, compile_chronicles, reduce_gestalts
from ddp.recognizer.language import ChronicleSet, occurs_delays, occurs_layers, occurs_predicate
from ddp.recognizer.matching import (
    ChannelFacts,
    check_signals,
    qualitative_facts,
    solve,
    to_occurrences,
)
from ddp.recognizer.occurrence import FactInterval, Occurrence
from ddp.recognizer.qualitative import H, L, M
from ddp.recognizer.retention import INF, Structure, Track, thresholds

_NEVER = np.iinfo(np.int64).max
# What decides a window: ``sweep`` (the ASP program's sweep in Python, ddp.recognizer.sweep:
# the same answer, some 100 times faster on a window) or ``clingo`` (the ASP program).
SOLVERS = ("sweep", "clingo")
FORGET_EVERY = 100  # ticks between retention passes (keeping more a little longer is exact)
BLOCK = 256  # ticks whose rows are kept before the running max is brought up to date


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


@dataclass(frozen=True)
class _Shape:
    """What the relaxation of one conjunctive chronicle (or variant) checks."""

    conditions: tuple[tuple[tuple[int, str], ...], ...]  # per point: (channel, kind) it needs
    shared: tuple[tuple[tuple[int, str], ...], ...]  # per pair (k, k+1): (channel, key) shared
    separator: tuple[int, str] | None  # (channel, "rise"/"fall") of an edge over the last pair


@dataclass(frozen=True)
class _Part:
    """One chronicle's own program and what decides whether an event concerns it. A
    chronicle with alternatives has one shape per conjunctive variant: an occurrence may
    start where one of them can recognize."""

    name: str
    program: Program
    channels: frozenset[int]  # indices of the recognizer's channels it uses
    channel_names: dict[int, str]  # channel index -> name in its program
    last_channels: frozenset[int]  # channels of the recognition point's conditions
    shapes: tuple[_Shape, ...]
    back: tuple[float, ...]  # per point i: the largest p_n - p_i the bounds allow (or inf)
    gaps: tuple[int, ...]  # per pair (k, k+1): the least p_k+1 - p_k
    delay: int
    uses_facts: bool

    @classmethod
    def of(cls, cc, index: dict, dt_s: float) -> _Part:
        c = cc.chronicle
        program = compile_chronicles(ChronicleSet((c,)), dt_s)
        names = {index[(ch.signal, ch.params)]: ch.name for ch in program.channels}
        by_signal = {ch.signal: index[(ch.signal, ch.params)] for ch in program.channels}
        last: set[int] = set()
        shapes = []
        for v in c.variants():
            unary, pair = reduce_gestalts(v)
            last.update(by_signal[s] for s, _ in unary[-1])
            separator = None
            for g in v.gestalts:
                if g.start == v.points[-2] and g.end == v.points[-1]:
                    for it in g.items:
                        if it.kind in ("rise", "fall") and not it.negated and separator is None:
                            separator = (by_signal[it.signal], it.kind)
            shapes.append(
                _Shape(
                    tuple(tuple((by_signal[s], kind) for s, kind in u) for u in unary),
                    tuple(tuple((by_signal[s], key) for s, key in p) for p in pair),
                    separator,
                )
            )
        return cls(
            c.name,
            program,
            frozenset(names),
            names,
            frozenset(last),
            tuple(shapes),
            tuple(float(b) for b in _back_bounds(cc)),
            cc.gaps or (1,) * (len(c.points) - 1),
            cc.max_min_duration,
            bool(c.holds),
        )


def _back_bounds(cc) -> np.ndarray:
    """Per point ``i`` the largest ``p_n - p_i`` the bounds and the strict order allow
    (shortest paths in the chronicle's distance graph; ``inf`` when unbounded)."""
    n = len(cc.points)
    dist = np.full((n, n), np.inf)
    np.fill_diagonal(dist, 0.0)
    gaps = cc.gaps or (1,) * (n - 1)
    for i in range(n - 1):
        dist[i + 1, i] = -float(gaps[i])  # p_i - p_{i+1} <= -gap (the order, lower bounds)
    for i, j, d in cc.bounds:
        dist[i, j] = min(dist[i, j], d)  # p_j - p_i <= d
    for k in range(n):
        dist = np.minimum(dist, dist[:, k : k + 1] + dist[k : k + 1, :])
    return dist[:, n - 1].copy()


def _meet(a: list[tuple[int, int]], b: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """The intersection of two lists of disjoint intervals, both latest first."""
    out = []
    i = j = 0
    while i < len(a) and j < len(b):
        (sa, ea), (sb, eb) = a[i], b[j]
        lo, hi = max(sa, sb), min(ea, eb)
        if lo <= hi:
            out.append((lo, hi))
        if sa >= sb:
            i += 1
        else:
            j += 1
    return out


def _before(
    a: list[tuple[int, int]],
    b: list[tuple[int, int]],
    cells: list[tuple[int, int]],
    gap: int = 1,
) -> list[tuple[int, int]]:
    """The ticks of ``a`` at least ``gap`` before some tick of ``b`` in the same cell (all
    three lists of disjoint intervals, latest first)."""
    out: list[tuple[int, int]] = []
    j = 0
    for cs, ce in cells:
        while j < len(b) and b[j][0] > ce:
            j += 1
        if j == len(b):
            break
        if b[j][1] < cs:
            continue  # no tick of b in this cell
        last = min(b[j][1], ce) - gap
        if cs <= last:
            out += _meet(a, [(cs, last)])
    return out


class OnlineRecognizer:
    """Feed one row per tick with :meth:`push`; get the occurrences that became certain.

    ``solver`` decides the windows: ``"clingo"`` (default) or ``"sweep"``
    (:mod:`ddp.recognizer.sweep`); both give the same occurrences. ``horizon_s`` caps what is kept by age.
    """

    def __init__(
        self,
        chronicles: ChronicleSet,
        signals: Sequence[str],
        dt_s: float,
        horizon_s: float | None = None,
        solver: str = "clingo",
        _delays: dict[str, int] | None = None,
    ) -> None:
        if solver not in SOLVERS:
            raise ValueError(f"solver must be one of {', '.join(SOLVERS)}, not {solver!r}")
        self.solver = solver
        signals = list(signals)
        check_signals(chronicles, signals)
        layers = [chronicles] if _delays is not None else occurs_layers(chronicles, False)
        if len(layers) > 1:  # ``occurs NAME at P``: one recognizer per layer, chained
            self._layered(chronicles, layers, signals, dt_s, horizon_s, solver)
            return
        self.signals = signals
        self._n_signals = len(signals)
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
        if _delays:  # a layer of chronicles with ``occurs``: the inner delays added
            self._delay = {n: _delays.get(n, d) for n, d in self._delay.items()}
        index = self._index = {(ch.signal, ch.params): i for i, ch in enumerate(chans)}
        self._parts = [
            replace(_Part.of(cc, index, dt_s), delay=self._delay[cc.name])
            for cc in self.program.chronicles
        ]
        self._joint: dict[tuple[str, ...], tuple[Program, dict[int, str]]] = {}
        n_points = max((len(cc.points) for cc in self.program.chronicles), default=2)
        bound_sum = max(
            (sum(d for _, _, d in cc.bounds) + sum(cc.gaps) for cc in self.program.chronicles),
            default=0,
        )
        self._lookahead = bound_sum + 2 * n_points + max(self._delay.values(), default=1) + 4
        # What to forget (retention.py): exact by default; ``horizon_s`` is an opt-in cap
        # that also forgets whatever ended longer ago (may miss occurrences).
        # (a chronicle with alternatives: one structure per variant, each with the
        # chronicle's delay, since its occurrences are decided no earlier)
        self._structures = [
            replace(
                Structure.of(v, {s: index[(s, ch.params)] for s, ch in v.channels.items()}),
                delay=self._delay[cc.name],
            )
            for cc in self.program.chronicles
            for v in cc.conjunctive
        ]
        self._cap = None if horizon_s is None else round(horizon_s / dt_s)
        self._next_forget = 0
        k = len(chans)
        self.tick = -1
        # Per channel c, slot c holds x and slot k + c holds -x: one comparison gives both
        # "x >= hi" and "x <= lo", and one running max gives both edges' monotonicity.
        self._k = k
        self._thr = np.concatenate((self._hi, -self._lo))
        self._tol2 = np.concatenate((self._tol, self._tol))
        self._cols2 = np.concatenate((self._cols, self._cols))
        self._sign = np.concatenate((np.ones(k), -np.ones(k)))
        # This tick's (x, -x) is written into a block of rows; the running max that decides
        # monotonicity is brought up to date a block at a time (and at every level change,
        # the only moment it is read), so a quiet tick costs a few small numpy calls.
        self._block = np.zeros((BLOCK, 2 * k))
        self._block_rows = list(self._block)
        self._i = 0  # next row of the block
        self._n0 = 0  # first row not yet folded into the running max
        self._prev = np.zeros(2 * k)  # the last row folded in: the previous tick at a change
        self._level_flags = np.zeros(2 * k, dtype=bool)  # this tick's, written in place
        self._flag_bytes = b""
        self._flags = np.zeros(2 * k, dtype=bool)  # the current raw run's level flags
        self._raw = np.zeros(k, dtype=np.int8)
        self._raw_start = np.zeros(k, dtype=np.int64)
        self._valid_at = np.full(k, -1, dtype=np.int64)
        self._next_valid = _NEVER
        self._floor = np.zeros(2 * k)  # running max of (x, -x) since the last valid run, less tol
        self._ok = np.zeros(2 * k, dtype=bool)  # generally increasing / decreasing so far
        self._snap = np.zeros(2 * k, dtype=bool)  # the same at the current raw run's start
        self._open: list[_Run | None] = [None] * k
        self._last_valid: list[_Run | None] = [None] * k
        self._runs: list[list[_Run]] = [[] for _ in range(k)]
        self._edges: list[list[_Edge]] = [[] for _ in range(k)]
        self._next_id = [0] * k
        self._facts: dict[tuple[str, tuple[str, ...]], list[list]] = {}
        self._dirty = False
        self._affected: dict[int, int] = {}  # channel -> earliest tick its events changed
        self._pending: dict[tuple, tuple[int, Occurrence]] = {}
        self._next_confirm = np.iinfo(np.int64).max
        self._reported: dict[tuple, int] = {}
        self.calls = 0

    def _layered(
        self,
        chronicles: ChronicleSet,
        layers: list[ChronicleSet],
        signals: list[str],
        dt_s: float,
        horizon_s: float | None,
        solver: str,
    ) -> None:
        """Chronicles with ``occurs NAME at P`` (extension): a recognizer per layer
        (:func:`~ddp.recognizer.language.occurs_layers`); each row goes through them in
        order, and the occurrences a layer reports become one-tick facts ``occurs NAME``
        at their recognition ticks for the later layers, asserted before those push the
        row. A chronicle's delay adds the largest delay of the chronicles it names, so its
        occurrences are decided only once theirs are known."""
        self.signals = signals
        self._n_signals = len(signals)
        self.chronicles = chronicles
        self.dt_s = dt_s
        self.program = compile_chronicles(chronicles, dt_s)
        self.tick = -1
        self.calls = 0
        delays = occurs_delays(chronicles, dt_s)
        self._layers = [
            OnlineRecognizer(layer, signals, dt_s, horizon_s, solver, _delays=delays)
            for layer in layers
        ]
        # per layer: the chronicles of earlier layers it names, and its later layers' users
        self._wanted = [{h.occurs for c in layer for h in c.occurs} for layer in layers]
        self.push = self._push_layers  # type: ignore[method-assign]
        self.finish = self._finish_layers  # type: ignore[method-assign]
        self.assert_fact = self._assert_layers  # type: ignore[method-assign]
        self.retract_fact = self._retract_layers  # type: ignore[method-assign]

    def _feed(self, k: int, found: list[Occurrence]) -> None:
        """Give layer ``k`` the occurrences found so far that it names."""
        rec, wanted = self._layers[k], self._wanted[k]
        for o in found:
            if o.chronicle in wanted:
                pred = occurs_predicate(o.chronicle)
                rec.assert_fact(pred, (), o.tick)
                rec.retract_fact(pred, (), o.tick)

    def _push_layers(self, values: Sequence[float] | np.ndarray) -> list[Occurrence]:
        found: list[Occurrence] = []
        for k, rec in enumerate(self._layers):
            if k:
                self._feed(k, found)
            found += rec.push(values)
        self.tick = self._layers[0].tick
        self.calls = sum(rec.calls for rec in self._layers)
        return found

    def _finish_layers(self) -> list[Occurrence]:
        found: list[Occurrence] = []
        for k, rec in enumerate(self._layers):
            if k:
                self._feed(k, found)
            found += rec.finish()
        self.calls = sum(rec.calls for rec in self._layers)
        return found

    def _assert_layers(self, predicate: str, args: tuple[str, ...], start_tick: int) -> None:
        for rec in self._layers:
            rec.assert_fact(predicate, args, start_tick)

    def _retract_layers(self, predicate: str, args: tuple[str, ...], end_tick: int) -> None:
        for rec in self._layers:
            rec.retract_fact(predicate, args, end_tick)

    # ------------------------------------------------------------------ belief-base facts
    def assert_fact(self, predicate: str, args: tuple[str, ...], start_tick: int) -> None:
        """``predicate(args)`` holds from ``start_tick`` on (until retracted).

        Assertions of an atom that already holds are counted: it holds until each of
        them is retracted (the union of the intervals, as offline).
        """
        spans = self._facts.setdefault((predicate, tuple(args)), [])
        if spans and spans[-1][1] is None:
            spans[-1][2] += 1
            spans[-1][0] = min(spans[-1][0], start_tick)
        else:
            spans.append([start_tick, None, 1])
            self._dirty = True

    def retract_fact(self, predicate: str, args: tuple[str, ...], end_tick: int) -> None:
        """``predicate(args)`` held up to and including ``end_tick`` (one assertion less)."""
        spans = self._facts.get((predicate, tuple(args)))
        if spans and spans[-1][1] is None:
            spans[-1][2] -= 1
            if spans[-1][2] == 0:
                spans[-1][1] = end_tick
                self._dirty = True

    def read_from(self, columns: Sequence[int], width: int) -> None:
        """Rows pushed from now on have ``width`` values, signal ``i`` at ``columns[i]``
        (e.g. a behavior engine's whole activation row: no copy of the signals per tick)."""
        cols = np.asarray(columns, dtype=np.intp)
        if cols.shape != (len(self.signals),) or (
            cols.size and not 0 <= cols.min() <= cols.max() < width
        ):
            raise ValueError(f"read_from needs one column in [0, {width}) per signal")
        self._n_signals = width
        for rec in getattr(self, "_layers", None) or [self]:
            own = np.concatenate((rec._cols, rec._cols))  # per slot, its signal's index
            rec._cols2 = cols[own]
            rec._n_signals = width

    # ------------------------------------------------------------------------- per tick
    def push(self, values: Sequence[float] | np.ndarray) -> list[Occurrence]:
        """One tick's row (aligned with ``signals``); the occurrences now certain."""
        t = self.tick = self.tick + 1
        row = np.asarray(values, dtype=np.float64)
        if row.shape != (self._n_signals,):
            self.tick -= 1
            raise ValueError(
                f"push expects {self._n_signals} values (one per signal, or as read_from "
                f"says), got shape {row.shape}"
            )
        i = self._i
        buf = self._block_rows[i]
        row.take(self._cols2, out=buf, mode="wrap")  # valid indices; "raise" buffers `out`
        np.multiply(buf, self._sign, out=buf)
        flags = self._level_flags
        np.greater_equal(buf, self._thr, out=flags)
        if flags.tobytes() != self._flag_bytes:  # some raw level changed (always at tick 0)
            k = self._k
            self._fold(i)  # the running max up to t - 1
            diff = flags != self._flags
            changed = np.arange(k) if t == 0 else np.flatnonzero(diff[:k] | diff[k:])
            self._changes(changed, flags, t)
            if t == 0:  # the start of the stream opens every gap (absences)
                self._affected.update(dict.fromkeys(range(k), 0))
            self._ok &= buf >= self._floor  # tick t itself
            np.maximum(self._floor, buf - self._tol2, out=self._floor)
            self._prev[:] = buf
            self._n0 = i + 1
            self._snap[changed] = self._ok[changed]
            self._snap[changed + k] = self._ok[changed + k]
            self._flag_bytes = flags.tobytes()
        if i + 1 == BLOCK:
            self._fold(BLOCK)
            self._i = self._n0 = 0
        else:
            self._i = i + 1
        if t >= self._next_valid:
            now_valid = self._valid_at == t
            if np.count_nonzero(now_valid):
                self._validate(np.flatnonzero(now_valid), t)
            pending = self._valid_at[self._valid_at > t]
            self._next_valid = int(pending.min()) if pending.size else _NEVER
        out: list[Occurrence] = []
        if self._affected or self._dirty:
            out = self._on_events(t)
        if self._next_confirm <= t:
            out += self._confirm(t)
        return out

    def finish(self) -> list[Occurrence]:
        """End of the stream: report what the data seen so far makes certain."""
        if self.tick < 0:
            return []
        self._forget(self.tick)
        due = [
            part
            for part in self._parts
            if self._separator_start(part, self.tick) is not None
            and self._possible(part, self.tick, self.tick - part.delay + 1)
        ]
        out = self._recognize(due, self.tick, final=True)
        self._pending.clear()
        self._next_confirm = np.iinfo(np.int64).max
        return out

    # --------------------------------------------------------------- qualitative state
    def _fold(self, upto: int) -> None:
        """Fold block rows up to ``upto`` (exclusive) into the running max and the
        monotonicity flags: as if each tick had done ``ok &= x >= floor`` and
        ``floor = max(floor, x - tol)`` in turn."""
        n0 = self._n0
        if upto <= n0:
            return
        rows = self._block[n0:upto]
        top = np.maximum.accumulate(rows - self._tol2, axis=0)
        floor = self._floor
        self._ok &= (rows[0] >= floor) & (rows[1:] >= np.maximum(top[:-1], floor)).all(axis=0)
        np.maximum(floor, top[-1], out=floor)
        self._prev[:] = rows[-1]
        self._n0 = upto

    def _changes(self, chans: np.ndarray, flags: np.ndarray, t: int) -> None:
        k = self._k
        for c in chans.tolist():
            run = self._open[c]
            if run is not None:  # the valid run ends at t - 1: edges may start there
                run.end = t - 1
                self._open[c] = None
                self._last_valid[c] = run
                self._floor[c] = self._prev[c] - self._tol[c]
                self._floor[c + k] = self._prev[c + k] - self._tol[c]
                self._ok[c] = self._ok[c + k] = True
                self._affected[c] = min(self._affected.get(c, t), t)
            level = H if flags[c] else (L if flags[c + k] else M)
            self._flags[c], self._flags[c + k] = flags[c], flags[c + k]
            self._raw[c] = level
            self._raw_start[c] = t
            self._valid_at[c] = t + self._min[level][c] - 1 if level != M else -1
            if level != M:
                self._next_valid = min(self._next_valid, int(self._valid_at[c]))

    def _validate(self, chans: np.ndarray, t: int) -> None:
        for c in chans.tolist():
            level, start = int(self._raw[c]), int(self._raw_start[c])
            self._valid_at[c] = -1
            run = _Run(self._next_id[c], level, start, None)
            self._next_id[c] += 1
            prev = self._last_valid[c]
            if prev is not None and prev.level != level:
                ok = self._snap[c] if level == H else self._snap[c + self._k]
                if ok:
                    self._edges[c].append(_Edge("rise" if level == H else "fall", prev, start, run))
            self._open[c] = run
            self._runs[c].append(run)
            self._affected[c] = min(self._affected.get(c, start), start)

    # ------------------------------------------------------------------- recognition
    def _forget(self, t: int) -> None:
        """Drop the runs, edges and fact intervals no assignment whose recognition point is
        still to decide can use (``retention.thresholds``; with ``horizon_s``, also those
        that ended longer ago). At most every ``FORGET_EVERY`` ticks."""
        if t < self._next_forget:
            return
        self._next_forget = t + FORGET_EVERY
        tracks = {}
        for c, runs in enumerate(self._runs):
            future = t + 1 if self._open[c] is not None else int(self._raw_start[c])
            ends = [INF if r.end is None else r.end for r in runs]
            edges = self._edges[c]
            t2 = {kind: [e.t2 for e in edges if e.kind == kind] for kind in ("rise", "fall")}
            tracks[c] = Track([r.start for r in runs], ends, [r.level for r in runs], future, t2=t2)
        keep = thresholds(self._structures, tracks, t)
        cap = -INF if self._cap is None else t - self._cap
        for c, runs in enumerate(self._runs):
            limit = max(keep.channels.get(c, INF), cap)
            k = 0
            while k < len(runs) and runs[k].end is not None and runs[k].end < limit:
                k += 1
            del runs[:k]
            edges = self._edges[c]
            k = 0
            while k < len(edges) and (end := edges[k].target.end) is not None and end < limit:
                k += 1
            del edges[:k]
        for key, spans in list(self._facts.items()):
            limit = max(keep.facts.get(key[0], INF), cap)
            k = 0
            while k < len(spans) and spans[k][1] is not None and spans[k][1] < limit:
                k += 1
            del spans[:k]
            if not spans:
                del self._facts[key]
        decided = t - max(self._delay.values(), default=1)  # occurrences before are final
        for key in [k for k, tick in self._reported.items() if tick < decided]:
            del self._reported[key]

    def _channel_facts(self, horizon: int, names: dict[int, str]) -> dict[str, ChannelFacts]:
        out = {}
        for c, name in names.items():
            hi, lo, rise, fall = [], [], [], []
            for r in self._runs[c]:
                (hi if r.level == H else lo).append(
                    (r.id, r.start, horizon if r.end is None else r.end)
                )
            for e in self._edges[c]:
                end = horizon if e.target.end is None else e.target.end
                row = (e.src.id, e.src.start, e.src.end, e.t2, end)
                (rise if e.kind == "rise" else fall).append(row)
            out[name] = ChannelFacts(hi, lo, rise, fall)
        return out

    def _fact_intervals(self, horizon: int) -> Iterable[FactInterval]:
        for (pred, args), spans in self._facts.items():
            for start, end, _ in spans:
                yield FactInterval(pred, args, start, horizon if end is None else end)

    def _on_events(self, t: int) -> list[Occurrence]:
        """Recognize again the chronicles the events since the last tick may change.

        An event changes facts from some tick ``a`` on (a run's start, or the tick a run
        closed), so only occurrences at ``a`` or later can change; when the recognition
        point cannot lie there (its own conditions), nothing is called.
        """
        affected, facts_changed = self._affected, self._dirty
        self._affected, self._dirty = {}, False
        self._forget(t)
        due: list[_Part] = []
        for part in self._parts:
            latest = self._separator_start(part, t)
            if latest is None:  # the recognition point cannot lie at t - D + 1 or later
                self._drop_pending(part.name, t - part.delay + 1)
                continue
            if facts_changed and part.uses_facts:
                since = t - part.delay + 1
            else:
                hits = [
                    a
                    for c, a in affected.items()
                    if c in part.channels and (a < latest or c in part.last_channels)
                ]
                if not hits:
                    continue
                since = max(min(hits), t - part.delay + 1)
            if self._possible(part, t, since):
                due.append(part)
            else:
                self._drop_pending(part.name, since)
        return self._recognize(due, t, final=False)

    def _separator_start(self, part: _Part, t: int) -> int | None:
        """Start of the latest separator interval the recognition point may still lie in.

        The separator is an edge item of a gestalt over the last two points: the previous
        point lies before the edge's second run, so every point but the last lies before
        the start of that run. ``inf`` when the chronicle has no separator. With
        alternatives: the latest over the variants (``inf`` if one has no separator).
        """
        out = None
        for shape in part.shapes:
            if shape.separator is None:
                return np.iinfo(np.int64).max
            c, kind = shape.separator
            since = t - part.delay + 1
            latest = None
            for e in reversed(self._edges[c]):
                if e.kind != kind:
                    continue
                if e.target.end is not None and e.target.end < since:
                    break
                latest = e.t2 if latest is None else max(latest, e.t2)
            if latest is not None:
                out = latest if out is None else max(out, latest)
        return out

    def _possible(self, part: _Part, t: int, since: int) -> bool:
        """Can the recognition point lie at ``since`` or later, as far as each point's own
        conditions, the runs and edges consecutive points share, the strict order and each
        point's bound to the recognition point say? (For one of its variants, if it has
        alternatives.)

        A relaxation of the chronicle (bounds between other points are left out), so when
        it fails no assignment exists and the program need not run. Sweeps back from the
        recognition point: the ticks point ``k`` may take are those of its conditions
        before some tick point ``k + 1`` may take in the same shared runs and edges.
        """
        return any(self._possible_shape(part, shape, t, since) for shape in part.shapes)

    def _possible_shape(self, part: _Part, shape: _Shape, t: int, since: int) -> bool:
        end = t + self._lookahead
        later = None
        for k in range(len(shape.conditions) - 1, -1, -1):
            lo = since if later is None else max(since - part.back[k], 0)
            spans = [(lo, end)]
            for c, kind in shape.conditions[k]:
                spans = _meet(spans, self._intervals(c, kind, lo, end))
                if not spans:
                    return False
            if later is not None:
                cells = [(lo, end)]
                for c, key in shape.shared[k]:
                    cells = _meet(cells, self._intervals(c, key, lo, end))
                spans = _before(spans, later, cells, part.gaps[k])
                if not spans:
                    return False
            later = spans
        return True

    def _intervals(self, c: int, kind: str, lo: int, end: int) -> list[tuple[int, int]]:
        """The ticks where a point with condition ``kind`` on channel ``c`` may lie, as
        disjoint intervals latest first, those ending before ``lo`` left out."""
        out = []
        if kind[0] == "n":  # the gaps of an absence: between runs, or between edges' T2
            if kind in ("nh", "nl"):
                level = H if kind == "nh" else L
                taken = [
                    (r.start, end if r.end is None else r.end)
                    for r in self._runs[c]
                    if r.level == level
                ]
            else:
                edge_kind = "rise" if kind == "nr" else "fall"
                taken = [(e.t2, e.t2) for e in self._edges[c] if e.kind == edge_kind]
            start = 0
            for a, b in taken:
                if a > start and a - 1 >= lo:
                    out.append((start, a - 1))
                start = max(start, b + 1)
            if start <= end:
                out.append((start, end))
            out.reverse()
            return out
        if kind in ("h", "l"):
            level = H if kind == "h" else L
            for r in reversed(self._runs[c]):
                r_end = end if r.end is None else r.end
                if r_end < lo:
                    break
                if r.level == level:
                    out.append((r.start, r_end))
            return out
        edge_kind = "rise" if kind[0] == "r" else "fall"
        leaves = kind in ("rl", "fh")
        for e in reversed(self._edges[c]):
            e_end = end if e.target.end is None else e.target.end
            if e_end < lo:
                break
            if e.kind != edge_kind:
                continue
            if kind[1] == "s":
                out.append((e.src.start, e_end))
            elif leaves:
                out.append((e.src.start, e.src.end))
            else:
                out.append((e.t2, e_end))
        return out

    def _drop_pending(self, name: str, since: int) -> None:
        for key in [k for k in self._pending if k[0] == name and k[1] >= since]:
            del self._pending[key]
        self._next_confirm = min(
            (c for c, _ in self._pending.values()), default=np.iinfo(np.int64).max
        )

    def _recognize(self, parts: list[_Part], t: int, final: bool) -> list[Occurrence]:
        """One call for the chronicles ``parts`` (one program for them all)."""
        if not parts:
            return []
        program, names = self._joint_program(parts)
        horizon = t if final else t + self._lookahead
        uses_facts = any(p.uses_facts for p in parts)
        chans = self._channel_facts(horizon, names)
        facts = list(self._fact_intervals(horizon)) if uses_facts else []
        self.calls += 1
        if self.solver == "sweep":
            found = sweep.matches(program, chans, horizon + 1, facts)
        else:
            text = qualitative_facts(chans, horizon + 1, facts, program.absences)
            found = solve(program, text, unrolled=False)
        occs = to_occurrences(program, found, self.dt_s)
        called = {p.name: p for p in parts}
        for key in [k for k in self._pending if k[0] in called]:
            del self._pending[key]
        out = []
        for o in occs:
            delay = called[o.chronicle].delay
            key = (o.chronicle, o.tick, o.fact_args)
            if key in self._reported or o.tick < t - delay + 1:
                continue
            if final or o.tick + delay - 1 <= t:
                out.append(self._report(key, o, t))
            else:
                self._pending[key] = (o.tick + delay - 1, o)
        self._next_confirm = min((c for c, _ in self._pending.values()), default=_NEVER)
        return out

    def _joint_program(self, parts: list[_Part]) -> tuple[Program, dict[int, str]]:
        """The program of several chronicles (cached) and its channel names by index."""
        key = tuple(p.name for p in parts)
        hit = self._joint.get(key)
        if hit is None:
            if len(parts) == 1:
                hit = (parts[0].program, parts[0].channel_names)
            else:
                chronicles = ChronicleSet(tuple(self.chronicles[n] for n in key))
                program = compile_chronicles(chronicles, self.dt_s)
                hit = (
                    program,
                    {self._index[(ch.signal, ch.params)]: ch.name for ch in program.channels},
                )
            self._joint[key] = hit
        return hit

    def _confirm(self, t: int) -> list[Occurrence]:
        out = []
        for key, (when, o) in list(self._pending.items()):
            if when <= t:
                del self._pending[key]
                out.append(self._report(key, o, t))
        self._next_confirm = min(
            (c for c, _ in self._pending.values()), default=np.iinfo(np.int64).max
        )
        return out

    def _report(self, key: tuple, o: Occurrence, t: int) -> Occurrence:
        self._reported[key] = o.tick
        return replace(o, reported_tick=t)
