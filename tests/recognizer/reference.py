"""Brute-force reference of the recognition semantics, written from the normative spec only.

Everything here follows ``recognition.md`` literally and is meant to be slow but obviously
right: levels with one pass of minimum-duration filtering, ``Hi``/``Lo`` as "same valid
run", edges with the all-pairs "generally increasing/decreasing" test, gestalts as
conjunctions (a choice: at least one of its alternatives), and chronicles as existentially quantified, strictly increasing point
assignments.  Two solvers are offered: :func:`enumerate_assignments` (exhaustive over
``itertools.combinations``, tiny inputs only) and :func:`solve` (a memoised search over the
points in order, exact as well, fast enough for the Fig. 3 fixture).  Tests cross-check the
two, then compare the recognizer against them.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

KINDS = ("hi", "lo", "rise", "fall")
# Absences (extension, docs/chronicles.md): ``no_hi`` over [a, c]: no tick of [a, c] is in
# a valid H run; ``no_rise``: no rising edge (t1, t2) has its t2 in [a, c]; likewise lo/fall.
NO_KINDS = ("no_hi", "no_lo", "no_rise", "no_fall")


@dataclass(frozen=True)
class Params:
    """Per-signal parameters, durations already in ticks."""

    hi: float = 0.8
    lo: float = 0.2
    min_hi: int = 1
    min_lo: int = 1
    tol: float = 0.05


@dataclass(frozen=True)
class Chron:
    """A chronicle in plain data: point names in order, gestalts, bounds, fact point.

    ``holds``: ``(predicate, args, point index or None)`` — a belief-base fact that must hold
    at that point's tick (None: the recognition point); args starting with ``?`` are
    variables.  ``fact_args``: the fact's arguments (variables or constants).

    ``gestalts``: ``(i, j, ((kind, signal), ...))`` over ``[points[i], points[j]]``, ``i < j``.
    ``bounds``: ``(i, j, D)`` meaning ``t_j - t_i <= D`` ticks.  ``fact_point``: an index, or
    ``None`` for "dated at the recognition point".
    """

    name: str
    points: tuple[str, ...]
    gestalts: tuple[tuple[int, int, tuple[tuple[str, str], ...]], ...]
    bounds: tuple[tuple[int, int, int], ...] = ()
    fact_point: int | None = None
    fact: str | None = None
    holds: tuple[tuple[str, tuple[str, ...], int | None], ...] = ()
    fact_args: tuple[str, ...] = ()
    lower: tuple[tuple[int, int, int], ...] = ()  # (i, j, D): t_j - t_i >= D ticks
    # alternatives (extension): (i, j, ((kind, signal), ...)): at least one item holds
    choices: tuple[tuple[int, int, tuple[tuple[str, str], ...]], ...] = ()
    # durative facts (extension): (fact, point index or None: the recognition point) for
    # ``ends FACT at P``, any arguments
    ends: tuple[tuple[str, int | None], ...] = ()

    @property
    def signals(self) -> list[str]:
        seen: dict[str, None] = {}
        for _, _, items in (*self.gestalts, *self.choices):
            for _, s in items:
                seen.setdefault(s, None)
        return list(seen)

    @property
    def n(self) -> int:
        return len(self.points) - 1


@dataclass(frozen=True)
class RefOccurrence:
    tick: int
    fact_tick: int


# ---------------------------------------------------------------------------------------
# Levels and qualitative activations
# ---------------------------------------------------------------------------------------


def raw_levels(x: Sequence[float], p: Params) -> list[str]:
    """H if x >= hi, L if x <= lo, else M, tick by tick."""
    return ["H" if v >= p.hi else "L" if v <= p.lo else "M" for v in x]


def runs_of(levels: Sequence[str]) -> list[tuple[int, int, str]]:
    """Maximal blocks of equal level as (first, last, level), last inclusive."""
    out: list[tuple[int, int, str]] = []
    start = 0
    for t in range(1, len(levels) + 1):
        if t == len(levels) or levels[t] != levels[start]:
            out.append((start, t - 1, levels[start]))
            start = t
    return out


def levels(x: Sequence[float], p: Params) -> list[str]:
    """Filtered levels: H runs shorter than min_hi and L runs shorter than min_lo become M.

    One pass only, decided on the raw runs; the caller re-takes runs on the result.
    """
    lv = raw_levels(x, p)
    out = list(lv)
    for a, c, level in runs_of(lv):
        length = c - a + 1
        if (level == "H" and length < p.min_hi) or (level == "L" and length < p.min_lo):
            for t in range(a, c + 1):
                out[t] = "M"
    return out


def valid_runs(x: Sequence[float], p: Params) -> list[tuple[int, int, str]]:
    """The valid H and L runs (after filtering), as (first, last, level)."""
    return [r for r in runs_of(levels(x, p)) if r[2] != "M"]


def same_run(lv: Sequence[str], level: str, a: int, c: int) -> bool:
    """a and c in the same valid run of ``level``: every tick of [a, c] has that level."""
    return 0 <= a <= c < len(lv) and all(lv[t] == level for t in range(a, c + 1))


def hi(x: Sequence[float], p: Params, a: int, c: int) -> bool:
    return same_run(levels(x, p), "H", a, c)


def lo(x: Sequence[float], p: Params, a: int, c: int) -> bool:
    return same_run(levels(x, p), "L", a, c)


def _edge(x: Sequence[float], p: Params, t1: int, t2: int, rising: bool) -> bool:
    lv = levels(x, p)
    if not (0 <= t1 < t2 < len(lv)):
        return False
    first, last = ("L", "H") if rising else ("H", "L")
    if lv[t1] != first or lv[t2] != last:
        return False
    if any(lv[t] != "M" for t in range(t1 + 1, t2)):
        return False
    for i in range(t1, t2 + 1):
        for j in range(i + 1, t2 + 1):
            if rising and not (x[j] >= x[i] - p.tol):
                return False
            if not rising and not (x[j] <= x[i] + p.tol):
                return False
    return True


def rise_edge(x: Sequence[float], p: Params, t1: int, t2: int) -> bool:
    """Rise(b)[t1,t2] per the spec (L at t1, H at t2, M between, generally increasing)."""
    return _edge(x, p, t1, t2, rising=True)


def fall_edge(x: Sequence[float], p: Params, t1: int, t2: int) -> bool:
    return _edge(x, p, t1, t2, rising=False)


def edges(x: Sequence[float], p: Params, rising: bool) -> list[tuple[int, int]]:
    """All (t1, t2) with Rise (or Fall), found by testing every pair."""
    n = len(x)
    f = rise_edge if rising else fall_edge
    # Only pairs whose filtered levels fit can qualify; test those literally.
    lv = levels(x, p)
    first, last = ("L", "H") if rising else ("H", "L")
    cands = [
        (t1, t2) for t1 in range(n) if lv[t1] == first for t2 in range(t1 + 1, n) if lv[t2] == last
    ]
    return [(t1, t2) for t1, t2 in cands if f(x, p, t1, t2)]


def item_holds(x: Sequence[float], p: Params, kind: str, a: int, c: int) -> bool:
    """One qualitative activation of a gestalt over [a, c], literally."""
    if kind == "hi":
        return hi(x, p, a, c)
    if kind == "lo":
        return lo(x, p, a, c)
    if kind in ("no_hi", "no_lo"):
        level = "H" if kind == "no_hi" else "L"
        lv = levels(x, p)
        return all(lv[t] != level for t in range(a, c + 1))
    if kind in ("no_rise", "no_fall"):
        return not any(a <= t2 <= c for _, t2 in edges(x, p, kind == "no_rise"))
    rising = kind == "rise"
    for t1 in range(a, c + 1):
        for t2 in range(t1 + 1, c + 1):
            if rising and rise_edge(x, p, t1, t2) and lo(x, p, a, t1) and hi(x, p, t2, c):
                return True
            if not rising and fall_edge(x, p, t1, t2) and hi(x, p, a, t1) and lo(x, p, t2, c):
                return True
    return False


def gestalt_holds(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    items: Iterable[tuple[str, str]],
    a: int,
    c: int,
) -> bool:
    """AG(Q)[a, c] for a < c: the conjunction of every item."""
    if not a < c:
        return False
    return all(item_holds(data[s], params[s], kind, a, c) for kind, s in items)


# ---------------------------------------------------------------------------------------
# Witness checking and exhaustive enumeration (tiny inputs)
# ---------------------------------------------------------------------------------------


def witness_problems(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    chron: Chron,
    assignment: Sequence[int],
) -> list[str]:
    """Every way ``assignment`` (ticks in point order) violates the chronicle; [] if valid."""
    errs: list[str] = []
    n_ticks = len(next(iter(data.values())))
    if len(assignment) != len(chron.points):
        return [f"assignment has {len(assignment)} points, chronicle {len(chron.points)}"]
    for k, t in enumerate(assignment):
        if not 0 <= t < n_ticks:
            errs.append(f"{chron.points[k]}={t} outside the log")
    for k in range(1, len(assignment)):
        if not assignment[k - 1] < assignment[k]:
            errs.append(f"{chron.points[k - 1]} < {chron.points[k]} violated")
    if errs:
        return errs
    for i, j, items in chron.gestalts:
        a, c = assignment[i], assignment[j]
        for kind, s in items:
            if not (a < c and item_holds(data[s], params[s], kind, a, c)):
                errs.append(f"[{chron.points[i]}={a}, {chron.points[j]}={c}] {kind}({s}) fails")
    for i, j, items in chron.choices:
        a, c = assignment[i], assignment[j]
        if not (a < c and any(item_holds(data[s], params[s], kind, a, c) for kind, s in items)):
            errs.append(f"[{chron.points[i]}={a}, {chron.points[j]}={c}] no alternative holds")
    for i, j, d in chron.bounds:
        if not assignment[j] - assignment[i] <= d:
            errs.append(f"{chron.points[j]} - {chron.points[i]} <= {d} fails")
    for i, j, d in chron.lower:
        if not assignment[j] - assignment[i] >= d:
            errs.append(f"{d} <= {chron.points[j]} - {chron.points[i]} fails")
    return errs


def enumerate_assignments(
    data: Mapping[str, Sequence[float]], params: Mapping[str, Params], chron: Chron
) -> list[tuple[int, ...]]:
    """Every valid assignment, by trying all strictly increasing tuples (tiny inputs only)."""
    n_ticks = len(next(iter(data.values())))
    return [
        combo
        for combo in itertools.combinations(range(n_ticks), len(chron.points))
        if not witness_problems(data, params, chron, combo)
    ]


def occurrences_from(
    results: Mapping[int, int],
) -> list[RefOccurrence]:
    """Occurrences from {recognition tick: largest fact tick}: maximal runs, first tick."""
    out: list[RefOccurrence] = []
    ticks = sorted(results)
    for k, t in enumerate(ticks):
        if k == 0 or ticks[k - 1] != t - 1:
            out.append(RefOccurrence(t, results[t]))
    return out


def recognize_exhaustive(
    data: Mapping[str, Sequence[float]], params: Mapping[str, Params], chron: Chron
) -> list[RefOccurrence]:
    """Occurrences by full enumeration (the definition, word for word)."""
    best: dict[int, int] = {}
    fp = chron.n if chron.fact_point is None else chron.fact_point
    for combo in enumerate_assignments(data, params, chron):
        t = combo[-1]
        best[t] = max(best.get(t, -1), combo[fp])
    return occurrences_from(best)


# ---------------------------------------------------------------------------------------
# Exact memoised search (moderate inputs, e.g. the 320-tick Fig. 3 fixture)
# ---------------------------------------------------------------------------------------


@dataclass
class Tables:
    """Boolean matrices M[a, c] (a < c) per point pair, from the literal definitions."""

    n_ticks: int
    pair: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)


def item_matrix(x: Sequence[float], p: Params, kind: str) -> np.ndarray:
    """M[a, c] = item holds over [a, c] (a < c); built from runs and literally tested edges."""
    n = len(x)
    lv = levels(x, p)
    run_id = np.full(n, -1)
    for k, (a, c, _level) in enumerate(runs_of(lv)):
        run_id[a : c + 1] = k
    is_h = np.array([v == "H" for v in lv])
    is_l = np.array([v == "L" for v in lv])
    same = run_id[:, None] == run_id[None, :]
    upper = np.triu(np.ones((n, n), dtype=bool), k=1)
    hi_m = same & is_h[:, None] & is_h[None, :]
    lo_m = same & is_l[:, None] & is_l[None, :]
    if kind == "hi":
        return hi_m & upper
    if kind == "lo":
        return lo_m & upper
    if kind in NO_KINDS:
        if kind in ("no_hi", "no_lo"):
            bad = is_h if kind == "no_hi" else is_l
        else:
            bad = np.zeros(n, dtype=bool)
            for _, t2 in edges(x, p, kind == "no_rise"):
                bad[t2] = True
        # [a, c] free of bad ticks: the count of bad ticks up to c equals that before a
        count = np.concatenate(([0], np.cumsum(bad)))
        return (count[None, 1:] == count[:-1, None]) & upper
    rising = kind == "rise"
    before, after = (lo_m, hi_m) if rising else (hi_m, lo_m)
    out = np.zeros((n, n), dtype=bool)
    for t1, t2 in edges(x, p, rising):
        # a <= t1 with before[a, t1] (same run, includes a == t1); c >= t2 with after[t2, c].
        out |= np.outer(before[:, t1] & (np.arange(n) <= t1), after[t2, :] & (np.arange(n) >= t2))
    return out & upper


def build_tables(
    data: Mapping[str, Sequence[float]], params: Mapping[str, Params], chron: Chron
) -> Tables:
    n = len(next(iter(data.values())))
    tables = Tables(n)
    idx = np.arange(n)
    cache: dict[tuple[str, str], np.ndarray] = {}
    for i, j, items in chron.gestalts:
        m = tables.pair.get((i, j), np.triu(np.ones((n, n), dtype=bool), k=1))
        for kind, s in items:
            if (kind, s) not in cache:
                cache[kind, s] = item_matrix(data[s], params[s], kind)
            m = m & cache[kind, s]
        tables.pair[i, j] = m
    for i, j, items in chron.choices:  # the union of the alternatives' matrices
        m = tables.pair.get((i, j), np.triu(np.ones((n, n), dtype=bool), k=1))
        either = np.zeros((n, n), dtype=bool)
        for kind, s in items:
            if (kind, s) not in cache:
                cache[kind, s] = item_matrix(data[s], params[s], kind)
            either = either | cache[kind, s]
        tables.pair[i, j] = m & either
    for i, j, d in chron.bounds:
        m = tables.pair.get((i, j), np.triu(np.ones((n, n), dtype=bool), k=1))
        tables.pair[i, j] = m & ((idx[None, :] - idx[:, None]) <= d)
    for i, j, d in chron.lower:
        m = tables.pair.get((i, j), np.triu(np.ones((n, n), dtype=bool), k=1))
        tables.pair[i, j] = m & ((idx[None, :] - idx[:, None]) >= d)
    return tables


def solve(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    chron: Chron,
    allowed: Mapping[int, np.ndarray] | None = None,
    tables: Tables | None = None,
) -> dict[int, int]:
    """{recognition tick: largest fact-point tick} over all valid assignments.

    ``allowed`` optionally restricts point k to the ticks where ``allowed[k]`` is true (used
    to probe feasible ranges).  Exact: a depth-first search over the points in order whose
    sub-results are memoised on the ticks of the points that later constraints still read.
    """
    tables = tables or build_tables(data, params, chron)
    n = tables.n_ticks
    k_max = chron.n
    fp = k_max if chron.fact_point is None else chron.fact_point
    idx = np.arange(n)
    allowed = dict(allowed or {})
    incoming = {
        k: [(i, m) for (i, j), m in tables.pair.items() if j == k] for k in range(k_max + 1)
    }
    # Points whose tick must be remembered when assigning point k (and later).
    keep = {
        k: sorted(
            {i for (i, j) in tables.pair if i < k <= j} | {k - 1} | ({fp} if fp < k else set())
        )
        for k in range(1, k_max + 1)
    }
    memo: dict[tuple[int, tuple[int, ...]], dict[int, int]] = {}

    def candidates(k: int, assigned: Sequence[int]) -> np.ndarray:
        mask = np.ones(n, dtype=bool) if k not in allowed else allowed[k].copy()
        if k > 0:
            mask &= idx > assigned[k - 1]
        for i, m in incoming[k]:
            mask &= m[assigned[i]]
        return np.flatnonzero(mask)

    def rec(k: int, assigned: list[int]) -> dict[int, int]:
        if k > k_max:
            return {assigned[k_max]: assigned[fp]}
        key = (k, tuple(assigned[i] for i in keep[k])) if k > 0 else None
        if key is not None and key in memo:
            return memo[key]
        out: dict[int, int] = {}
        for t in candidates(k, assigned):
            assigned.append(int(t))
            for r, f in rec(k + 1, assigned).items():
                if f > out.get(r, -1):
                    out[r] = f
            assigned.pop()
        if key is not None:
            memo[key] = out
        return out

    return rec(0, [])


def recognize(
    data: Mapping[str, Sequence[float]], params: Mapping[str, Params], chron: Chron
) -> list[RefOccurrence]:
    """Occurrences (first tick of each maximal run of R, largest fact tick there)."""
    return occurrences_from(solve(data, params, chron))


def feasible_range(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    chron: Chron,
    tick: int,
    point: int,
    value: int,
    tables: Tables | None = None,
) -> bool:
    """Whether some valid assignment has the recognition point at ``tick`` and ``point`` at ``value``."""
    tables = tables or build_tables(data, params, chron)
    n = tables.n_ticks
    allowed = {chron.n: np.arange(n) == tick}
    if point != chron.n:
        allowed[point] = np.arange(n) == value
    elif value != tick:
        return False
    return bool(solve(data, params, chron, allowed=allowed, tables=tables))


def recognition_set(
    data: Mapping[str, Sequence[float]], params: Mapping[str, Params], chron: Chron
) -> set[int]:
    """R: every tick some assignment puts the recognition point on."""
    return set(solve(data, params, chron))


def max_min_duration(params: Mapping[str, Params], chron: Chron) -> int:
    """D of the online delay bound: the largest min_hi/min_lo of the chronicle's signals."""
    return max((max(params[s].min_hi, params[s].min_lo) for s in chron.signals), default=1)


# ---------------------------------------------------------------------------------------
# Belief-base facts: ``holds P(args) [at p]`` and parameterized facts
# ---------------------------------------------------------------------------------------

# A fact interval: (predicate, args, start tick, end tick inclusive or None = still holds).
Fact = tuple[str, tuple[str, ...], int, "int | None"]


def variables(chron: Chron) -> list[str]:
    seen: dict[str, None] = {}
    for _, args, _ in chron.holds:
        for a in args:
            if a.startswith("?"):
                seen.setdefault(a, None)
    return list(seen)


def holds_mask(facts: Iterable[Fact], pred: str, args: tuple[str, ...], n_ticks: int) -> np.ndarray:
    """Ticks at which the ground atom ``pred(args)`` holds according to ``facts``."""
    mask = np.zeros(n_ticks, dtype=bool)
    for fp, fargs, start, end in facts:
        if fp == pred and tuple(fargs) == tuple(args):
            last = n_ticks - 1 if end is None else min(end, n_ticks - 1)
            if start <= last:
                mask[max(start, 0) : last + 1] = True
    return mask


def recognize_with_facts(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    chron: Chron,
    facts: Sequence[Fact],
) -> list[tuple[tuple[str, ...], RefOccurrence]]:
    """Occurrences per binding of the variables: ``(fact args, occurrence)``, by tick.

    Every binding of the variables to constants named in the facts is tried; for each, a
    ``holds`` restricts its point to the ticks where its ground atom holds, and the
    occurrences are the maximal runs of that binding's recognition ticks.
    """
    n_ticks = len(next(iter(data.values())))
    consts = sorted({a for _, args, _, _ in facts for a in args})
    tables = build_tables(data, params, chron)
    out: list[tuple[tuple[str, ...], RefOccurrence]] = []
    var = variables(chron)
    for values in itertools.product(consts, repeat=len(var)):
        env = dict(zip(var, values, strict=True))
        allowed: dict[int, np.ndarray] = {}
        for pred, args, point in chron.holds:
            k = chron.n if point is None else point
            ground = tuple(env.get(a, a) for a in args)
            m = holds_mask(facts, pred, ground, n_ticks)
            allowed[k] = allowed.get(k, np.ones(n_ticks, dtype=bool)) & m
        if any(not m.any() for m in allowed.values()):
            continue  # some holds statement never holds under this binding
        fact_args = tuple(env.get(a, a) for a in chron.fact_args)
        for o in occurrences_from(solve(data, params, chron, allowed=allowed, tables=tables)):
            out.append((fact_args, o))
    return sorted(out, key=lambda r: (r[1].tick, r[0]))


def witness_problems_with_facts(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    chron: Chron,
    assignment: Sequence[int],
    facts: Sequence[Fact],
    fact_args: tuple[str, ...],
) -> list[str]:
    """Like :func:`witness_problems`, plus: some binding giving ``fact_args`` satisfies every
    ``holds`` at the assignment's ticks."""
    errs = witness_problems(data, params, chron, assignment)
    n_ticks = len(next(iter(data.values())))
    consts = sorted({a for _, args, _, _ in facts for a in args})
    var = variables(chron)
    for values in itertools.product(consts, repeat=len(var)):
        env = dict(zip(var, values, strict=True))
        if tuple(env.get(a, a) for a in chron.fact_args) != tuple(fact_args):
            continue
        if all(
            holds_mask(facts, pred, tuple(env.get(a, a) for a in args), n_ticks)[
                assignment[chron.n if point is None else point]
            ]
            for pred, args, point in chron.holds
        ):
            return errs
    return [*errs, f"no binding with fact args {fact_args} satisfies the holds statements"]


# ---------------------------------------------------------------------------------------
# Rendering to the chronicle language
# ---------------------------------------------------------------------------------------


def ms(ticks: int, dt_s: float) -> str:
    """A duration of ``ticks`` ticks written in milliseconds (round-trips through round())."""
    return f"{ticks * dt_s * 1000:g}ms"


def render(
    chrons: Sequence[Chron],
    params: Mapping[str, Params],
    dt_s: float,
    trigger: Mapping[str, tuple[str, str]] | None = None,
) -> str:
    """Chronicle text in the spec's syntax for ``chrons`` with per-signal ``params``."""
    lines = ["# generated", "signal default hi=0.8 lo=0.2 min=25ms tol=0.05"]
    for s, p in params.items():
        lines.append(
            f"signal {s} hi={p.hi!r} lo={p.lo!r} min_hi={ms(p.min_hi, dt_s)} "
            f"min_lo={ms(p.min_lo, dt_s)} tol={p.tol!r}"
        )
    for c in chrons:
        lines.append(f"chronicle {c.name}")
        lines.append("  points " + " < ".join(c.points))
        for i, j, items in c.gestalts:
            body = ", ".join(f"{k.replace('_', ' ')}({s})" for k, s in items)
            lines.append(f"  [{c.points[i]}, {c.points[j]}] {body}")
        for i, j, items in c.choices:
            body = " or ".join(f"{k.replace('_', ' ')}({s})" for k, s in items)
            lines.append(f"  [{c.points[i]}, {c.points[j]}] {body}")
        for i, j, d in c.bounds:
            lines.append(f"  within {c.points[j]} - {c.points[i]} <= {ms(d, dt_s)}")
        for i, j, d in c.lower:
            lines.append(f"  within {ms(d, dt_s)} <= {c.points[j]} - {c.points[i]}")
        if trigger and trigger.get(c.name) is not None:
            k, s = trigger[c.name]
            lines.append(f"  trigger {k}({s})")
        for pred, args, point in c.holds:
            at = "" if point is None else f" at {c.points[point]}"
            lines.append(f"  holds {pred}({', '.join(args)}){at}")
        for fact, point in c.ends:
            at = "" if point is None else f" at {c.points[point]}"
            lines.append(f"  ends {fact}{at}")
        if c.fact_point is not None or c.fact is not None or c.fact_args:
            fact = c.fact or c.name
            if c.fact_args:
                fact += f"({', '.join(c.fact_args)})"
            at = c.points[c.n if c.fact_point is None else c.fact_point]
            lines.append(f"  fact {fact} at {at}")
        lines.append("end")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------
# Chronicles over chronicles (extension): ``occurs NAME at P``
# ---------------------------------------------------------------------------------------


def occurs_pred(name: str) -> str:
    """The reserved predicate of ``occurs NAME`` (docs/chronicles.md): a name with a space."""
    return "occurs " + name


def recognize_occurs(
    data: Mapping[str, Sequence[float]],
    params: Mapping[str, Params],
    inner: Chron,
    outer: Chron,
) -> list[RefOccurrence]:
    """The brute force applied twice: the occurrences of ``inner``, then those of ``outer``
    whose ``holds`` on :func:`occurs_pred` ``(inner.name)`` asks for a one-tick fact at each
    recognition tick of ``inner`` (``outer`` has no other holds, so no binding)."""
    facts = [(occurs_pred(inner.name), (), o.tick, o.tick) for o in recognize(data, params, inner)]
    if not facts:
        return []
    return [o for _, o in recognize_with_facts(data, params, outer, facts)]


def render_occurs(
    inner: Chron, outer: Chron, params: Mapping[str, Params], dt_s: float, point: int | None
) -> str:
    """Chronicle text for ``inner`` and ``outer``, the latter with ``occurs inner.name``
    (at ``outer.points[point]``, or the recognition point without ``at`` when None)."""
    from dataclasses import replace

    text = render((inner, replace(outer, holds=())), params, dt_s)
    assert text.endswith("end\n")
    at = "" if point is None else f" at {outer.points[point]}"
    return text[: -len("end\n")] + f"  occurs {inner.name}{at}\nend\n"


# ---------------------------------------------------------------------------------------
# Durative facts (extension): ``ends FACT at P``
# ---------------------------------------------------------------------------------------


def spans(
    data: Mapping[str, Sequence[float]], params: Mapping[str, Params], chrons: Sequence[Chron]
) -> list[tuple[str, int, int | None]]:
    """``(fact, start tick, end tick or None)`` of every durative fact, sorted.

    Starts: the fact ticks of the occurrences of the chronicles whose fact it is. Ends: for
    an occurrence at ``r`` of a chronicle with ``ends FACT at Q``, the largest tick ``Q``
    takes over the assignments with the recognition point at ``r`` (the latest one's, as
    the brute force dates a fact point; only for chronicles without alternatives, where
    that is the witness's). Then the ticks in order, each tick's ends before its starts: an
    end while a span is open and after its start closes it there, a start while none is
    open opens one.
    """
    from dataclasses import replace

    durative = {fact for c in chrons for fact, _ in c.ends}
    out = []
    for fact in sorted(durative):
        starts = {
            o.fact_tick
            for c in chrons
            if (c.fact or c.name) == fact
            for o in recognize(data, params, c)
        }
        ends = set()
        for c in chrons:
            for name, point in c.ends:
                if name == fact:
                    dated = replace(c, fact_point=c.n if point is None else point)
                    ends |= {o.fact_tick for o in recognize(data, params, dated)}
        opened = None
        last = max([*starts, *ends], default=-1)
        for tick in range(last + 1):
            if opened is not None and tick in ends and tick > opened:
                out.append((fact, opened, tick))
                opened = None
            if opened is None and tick in starts:
                opened = tick
        if opened is not None:
            out.append((fact, opened, None))
    return sorted(out, key=lambda s: (s[0], s[1]))
