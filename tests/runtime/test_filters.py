"""Sensor filters: markovian smoothing and non-markovian memory."""

import pytest

from ddp.runtime.filters import Counter, HeldFor, Latch, SeenWithin, Smooth


def test_smooth_reaches_63_percent_after_tau():
    f = Smooth(tau_s=0.5, dt_s=0.025)
    for _ in range(20):
        f.update(1.0)
    assert f.value == pytest.approx(1 - (1 - 0.05) ** 20)
    assert 0.6 < f.value < 0.66


def test_seen_within_remembers_for_hold_time():
    f = SeenWithin(hold_s=0.5, dt_s=0.025)
    assert f.update(True)
    results = [f.update(False) for _ in range(25)]
    assert all(results[:19]) and not any(results[20:])


def test_held_for_needs_an_unbroken_stretch():
    f = HeldFor(min_s=0.1, dt_s=0.025)
    assert [f.update(True) for _ in range(4)] == [False, False, False, True]
    assert not f.update(False)
    assert not f.update(True)


def test_counter_counts_rising_edges_and_latch_holds():
    c = Counter()
    for x in [0, 1, 1, 0, 1, 0, 0, 1]:
        c.update(bool(x))
    assert c.count == 3
    latch = Latch()
    assert latch.update(True, False) and latch.update(False, False)
    assert not latch.update(True, True)  # reset wins
