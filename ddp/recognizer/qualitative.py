"""Qualitative activations (paper eqs. 13-14): levels, valid runs and edges, vectorized.

A signal's ticks get a raw level H (``x >= hi``), L (``x <= lo``) or M. H runs shorter than
``min_hi`` and L runs shorter than ``min_lo`` count as M; runs are then taken again, and
every H and L run left is *valid*. A rising edge goes from the last tick of a valid L run
to the first tick of the next valid H run with only M between and values generally
increasing (``x[j] >= x[i] - tol`` for ``i < j``); a falling edge is the mirror image.
Everything here works on whole columns with numpy; the loops are over nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

H, M, L = 1, 0, -1
LEVEL_NAMES = {H: "H", M: "M", L: "L"}


@dataclass(frozen=True)
class TickParams:
    """A signal's thresholds with minimum run lengths in ticks."""

    hi: float = 0.8
    lo: float = 0.2
    min_hi: int = 1
    min_lo: int = 1
    tol: float = 0.05

    @property
    def max_min(self) -> int:
        return max(self.min_hi, self.min_lo)


@dataclass(frozen=True)
class Edges:
    """Edges of one direction: ``run`` is the index of the run the edge leaves (L for a
    rise, H for a fall), ``t1`` its last tick, ``t2`` the first tick of the run reached."""

    run: np.ndarray
    target: np.ndarray
    t1: np.ndarray
    t2: np.ndarray

    def __len__(self) -> int:
        return int(self.t1.size)


@dataclass(frozen=True)
class Qualitative:
    """One signal's qualitative activations: the runs after absorption, and its edges.

    ``start``/``end``/``level`` describe every run (valid H, valid L and merged M) in
    order; ticks are inclusive row indices.
    """

    signal: str
    params: TickParams
    n_ticks: int
    start: np.ndarray
    end: np.ndarray
    level: np.ndarray
    rise: Edges
    fall: Edges

    def runs(self, level: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(index, start, end)`` of the valid runs at ``level`` (H or L)."""
        idx = np.flatnonzero(self.level == level)
        return idx, self.start[idx], self.end[idx]

    def run_at(self, tick: int) -> int:
        """Index of the run containing ``tick``."""
        return int(np.searchsorted(self.start, tick, side="right") - 1)


def raw_levels(x: np.ndarray, p: TickParams) -> np.ndarray:
    """H/L/M per tick before minimum durations (int8: 1, -1, 0)."""
    return np.where(x >= p.hi, H, np.where(x <= p.lo, L, M)).astype(np.int8)


def _runs(levels: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = levels.size
    change = np.flatnonzero(levels[1:] != levels[:-1]) + 1
    start = np.concatenate(([0], change))
    end = np.concatenate((change - 1, [n - 1]))
    return start, end, levels[start]


def levels(x: np.ndarray, p: TickParams) -> np.ndarray:
    """Levels per tick after absorbing short runs into M."""
    q = qualitative("", np.asarray(x, dtype=np.float64), p)
    return np.repeat(q.level, q.end - q.start + 1)


def qualitative(signal: str, x: np.ndarray, p: TickParams) -> Qualitative:
    """Runs and edges of one signal's values ``x`` (one per tick)."""
    x = np.asarray(x, dtype=np.float64)
    n = x.size
    empty = np.zeros(0, dtype=np.int64)
    if n == 0:
        no = Edges(empty, empty, empty, empty)
        return Qualitative(signal, p, 0, empty, empty, empty.astype(np.int8), no, no)
    start, end, lev = _runs(raw_levels(x, p))
    length = end - start + 1
    lev = lev.copy()
    lev[(lev == H) & (length < p.min_hi)] = M
    lev[(lev == L) & (length < p.min_lo)] = M
    keep = np.concatenate(([True], lev[1:] != lev[:-1]))
    start = start[keep]
    lev = lev[keep]
    end = np.concatenate((start[1:] - 1, [n - 1]))
    return Qualitative(
        signal,
        p,
        n,
        start,
        end,
        lev,
        _edges(x, start, end, lev, L, H, p.tol),
        _edges(x, start, end, lev, H, L, p.tol),
    )


def _edges(
    x: np.ndarray,
    start: np.ndarray,
    end: np.ndarray,
    lev: np.ndarray,
    src: int,
    dst: int,
    tol: float,
) -> Edges:
    """Edges from ``src`` runs to the next ``dst`` run with at most one M run between."""
    r = np.arange(lev.size)
    direct = r[:-1][(lev[:-1] == src) & (lev[1:] == dst)]
    via_m = r[:-2][(lev[:-2] == src) & (lev[1:-1] == M) & (lev[2:] == dst)]
    run = np.concatenate((direct, via_m))
    target = np.concatenate((direct + 1, via_m + 2))
    order = np.argsort(run, kind="stable")
    run, target = run[order], target[order]
    t1, t2 = end[run], start[target]
    ok = generally_monotone(x if dst == H else -x, t1, t2, tol)
    return Edges(run[ok], target[ok], t1[ok], t2[ok])


def generally_monotone(x: np.ndarray, t1: np.ndarray, t2: np.ndarray, tol: float) -> np.ndarray:
    """For each segment ``[t1[k], t2[k]]``: is ``x[j] >= x[i] - tol`` for all ``i < j`` in it?

    Equivalent to ``x[j] >= max(x[t1..j-1]) - tol``. The running maximum restarts at every
    segment: it is taken over complex numbers ``segment + 1j * value``, whose order is
    lexicographic in numpy, so the comparison stays exact (no offsets added to values).
    """
    k = t1.size
    if k == 0:
        return np.zeros(0, dtype=bool)
    lengths = t2 - t1 + 1
    seg = np.repeat(np.arange(k), lengths)
    first = np.concatenate(([0], np.cumsum(lengths)[:-1]))
    idx = np.arange(seg.size) - np.repeat(first, lengths) + np.repeat(t1, lengths)
    vals = x[idx]
    runmax = np.maximum.accumulate(seg + 1j * vals).imag
    bad = np.zeros(seg.size, dtype=bool)
    same = seg[1:] == seg[:-1]
    bad[1:] = same & (vals[1:] < runmax[:-1] - tol)
    return np.bincount(seg[bad], minlength=k) == 0


def item_holds(q: Qualitative, kind: str, a: int, c: int) -> bool:
    """Does ``kind(signal)`` (hi, lo, rise, fall) hold over ``[a, c]`` (paper's AG cases)?"""
    if not 0 <= a <= c < q.n_ticks:
        return False
    ra, rc = q.run_at(a), q.run_at(c)
    if kind in ("hi", "lo"):
        return ra == rc and q.level[ra] == (H if kind == "hi" else L)
    edges = q.rise if kind == "rise" else q.fall
    hit = (edges.run == ra) & (edges.target == rc)
    return bool(hit.any())


def gestalt_holds(
    quals: dict[str, Qualitative], items: list[tuple[str, str]], a: int, c: int
) -> bool:
    """``AG(Q)[a, c]`` for items ``(kind, signal)``: every item holds over ``[a, c]``, ``a < c``."""
    return a < c and all(item_holds(quals[s], kind, a, c) for kind, s in items)
