"""Levels, runs and edges (spec: recognition.md), and the paper's gestalt statement."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ddp.logio import read_log
from ddp.recognizer.qualitative import H, L, M, TickParams, gestalt_holds, levels, qualitative

DATA = Path(__file__).resolve().parents[1] / "data" / "fig3"


def test_levels_and_absorption():
    x = np.array([0.0, 0.0, 0.9, 0.0, 0.0, 0.5, 0.9, 0.9, 0.9, 0.5])
    # the one-tick H spike is absorbed (min_hi=2); the three-tick H run is valid
    assert levels(x, TickParams(min_hi=2, min_lo=1)).tolist() == [L, L, M, L, L, M, H, H, H, M]
    assert levels(x, TickParams()).tolist() == [L, L, H, L, L, M, H, H, H, M]


def test_short_lo_between_m_merges_into_one_m_run():
    x = np.array([0.9, 0.9, 0.5, 0.1, 0.5, 0.9, 0.9])
    q = qualitative("A", x, TickParams(min_lo=2))
    assert list(zip(q.start.tolist(), q.end.tolist(), q.level.tolist(), strict=True)) == [
        (0, 1, H),
        (2, 4, M),
        (5, 6, H),
    ]
    assert len(q.rise) == 0 and len(q.fall) == 0


def test_rise_edge_runs_from_last_lo_to_first_hi():
    x = np.array([0.1, 0.1, 0.3, 0.5, 0.7, 0.9, 0.9])
    q = qualitative("A", x, TickParams())
    assert (q.rise.t1.tolist(), q.rise.t2.tolist()) == ([1], [5])
    assert len(q.fall) == 0


@pytest.mark.parametrize(
    ("dip", "tol", "edge"),
    [(0.46, 0.05, True), (0.44, 0.05, False), (0.44, 0.07, True), (0.5, 0.0, True)],
)
def test_generally_increasing_with_tolerance(dip, tol, edge):
    # a dip after the 0.5 sample: kept within tol of the running max, or not
    x = np.array([0.1, 0.3, 0.5, dip, 0.7, 0.9])
    q = qualitative("A", x, TickParams(tol=tol))
    assert (len(q.rise) == 1) is edge


def test_tolerance_is_against_the_running_max_not_the_previous_value():
    # each step down is small, but the total fall from the max is larger than tol
    x = np.array([0.1, 0.6, 0.57, 0.54, 0.51, 0.9])
    assert len(qualitative("A", x, TickParams(tol=0.05)).rise) == 0
    assert len(qualitative("A", x, TickParams(tol=0.1)).rise) == 1


def test_falling_edge_is_the_mirror_image():
    x = np.array([0.9, 0.9, 0.6, 0.66, 0.3, 0.1])
    assert len(qualitative("A", x, TickParams(tol=0.05)).fall) == 0
    q = qualitative("A", x, TickParams(tol=0.07))
    assert (q.fall.t1.tolist(), q.fall.t2.tolist()) == ([1], [5])


def test_no_edge_across_a_valid_run_of_the_same_level():
    x = np.array([0.1, 0.5, 0.1, 0.1, 0.5, 0.9])
    q = qualitative("A", x, TickParams())
    assert q.rise.t1.tolist() == [3]


def test_direct_lo_to_hi_is_an_edge():
    q = qualitative("A", np.array([0.1, 0.1, 0.9, 0.9]), TickParams())
    assert (q.rise.t1.tolist(), q.rise.t2.tolist()) == ([1], [2])


def test_many_edges_vectorized_match_a_loop():
    rng = np.random.default_rng(3)
    x = np.clip(np.cumsum(rng.normal(0, 0.15, 3000)) % 1.4 - 0.2, 0, 1)
    p = TickParams(min_hi=3, min_lo=3, tol=0.03)
    q = qualitative("A", x, p)
    for t1, t2 in zip(q.rise.t1.tolist(), q.rise.t2.tolist(), strict=True):
        seg = x[t1 : t2 + 1]
        assert all(seg[j] >= seg[:j].max() - p.tol for j in range(1, seg.size))
    assert len(q.rise) > 5


def test_paper_gestalt_statement_on_fig3():
    """AG({rise(GoThruDoor), fall(TurnToDoor), hi(CloseToDoor)}) over [20,24], [16,23],
    [16,24] but not [16,25] (paper Sec. 6; 10 samples per time unit)."""
    log = read_log(DATA / "activations.csv")
    p = TickParams(0.8, 0.2, 3, 3, 0.05)
    quals = {s: qualitative(s, log.values(s), p) for s in log.signals}
    items = [("rise", "GoThruDoor"), ("fall", "TurnToDoor"), ("hi", "CloseToDoor")]
    got = {
        (a, c): gestalt_holds(quals, items, a * 10, c * 10)
        for a, c in [(20, 24), (16, 23), (16, 24), (16, 25)]
    }
    assert got == {(20, 24): True, (16, 23): True, (16, 24): True, (16, 25): False}
