"""The reference checks itself: the memoised solver equals exhaustive enumeration, and the
precomputed gestalt tables equal the literal definitions, on small random cases."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from . import reference as ref
from .strategies import cases


@given(cases(min_ticks=6, max_ticks=11, max_chronicles=1))
def test_solver_equals_exhaustive_enumeration(case):
    chron = case.chrons[0]
    assert ref.recognize(case.data, case.params, chron) == ref.recognize_exhaustive(
        case.data, case.params, chron
    )


@given(cases(min_ticks=5, max_ticks=16, max_chronicles=1), st.sampled_from(ref.KINDS))
def test_item_tables_equal_literal_definition(case, kind):
    for s, x in case.data.items():
        m = ref.item_matrix(x, case.params[s], kind)
        n = len(x)
        for a in range(n):
            for c in range(n):
                expect = a < c and ref.item_holds(x, case.params[s], kind, a, c)
                assert bool(m[a, c]) == expect, (s, kind, a, c)


def test_levels_filter_one_pass():
    # H run of 2 < min_hi=3 becomes M and merges with neighbouring M; L runs of 1 < 2 too.
    p = ref.Params(hi=0.8, lo=0.2, min_hi=3, min_lo=2, tol=0.05)
    x = [0.0, 0.0, 0.5, 0.9, 0.9, 0.5, 0.1, 0.5, 0.9, 0.9, 0.9]
    assert ref.levels(x, p) == list("LLMMMMMMHHH")
    assert ref.valid_runs(x, p) == [(0, 1, "L"), (8, 10, "H")]


def test_generally_increasing_checks_all_pairs():
    p = ref.Params(hi=0.8, lo=0.2, min_hi=1, min_lo=1, tol=0.05)
    # Each step dips less than tol, but 0.6 -> 0.52 over two steps exceeds it.
    x = [0.1, 0.6, 0.56, 0.52, 0.9]
    assert not ref.rise_edge(x, p, 0, 4)
    assert ref.rise_edge([0.1, 0.6, 0.56, 0.58, 0.9], p, 0, 4)
