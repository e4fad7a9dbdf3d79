"""Qualitative activations and gestalts of the recognizer against the reference.

Valid runs, rising and falling edges, and every item over every interval ``[a, c]`` must be
what the literal definitions say; the rendered chronicle text must parse back to the
chronicle it was rendered from.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import ddp.recognizer.qualitative as qual

from . import reference as ref
from .strategies import DT_S, cases, history, params

NAMES = {qual.H: "H", qual.L: "L", qual.M: "M"}


def rec_q(x: np.ndarray, p: ref.Params):
    return qual.qualitative("S", x, qual.TickParams(p.hi, p.lo, p.min_hi, p.min_lo, p.tol))


@given(st.integers(1, 60).flatmap(history), params())
def test_valid_runs_and_edges(x, p):
    q = rec_q(x, p)
    runs = [
        (int(a), int(b), NAMES[int(lv)])
        for a, b, lv in zip(q.start, q.end, q.level, strict=True)
        if int(lv) != qual.M
    ]
    assert runs == ref.valid_runs(list(x), p)
    assert list(zip(q.rise.t1.tolist(), q.rise.t2.tolist(), strict=True)) == ref.edges(x, p, True)
    assert list(zip(q.fall.t1.tolist(), q.fall.t2.tolist(), strict=True)) == ref.edges(x, p, False)
    assert "".join(NAMES[int(v)] for v in qual.levels(x, q.params)) == "".join(ref.levels(x, p))


@given(st.integers(2, 25).flatmap(history), params(), st.sampled_from(ref.KINDS))
def test_items_over_every_interval(x, p, kind):
    q = rec_q(x, p)
    table = ref.item_matrix(x, p, kind)
    n = len(x)
    for a in range(n):
        for c in range(a + 1, n):
            assert qual.item_holds(q, kind, a, c) == bool(table[a, c]), (kind, a, c)


@given(cases(max_chronicles=2))
def test_rendered_text_parses_back(case):
    from ddp.recognizer import parse_text

    parsed = {c.name: c for c in parse_text(ref.render(case.chrons, case.params, DT_S))}
    for chron in case.chrons:
        c = parsed[chron.name]
        assert c.points == chron.points
        got = sorted(
            (
                g.start,
                g.end,
                tuple((f"no_{it.kind}" if it.negated else it.kind, it.signal) for it in g.items),
            )
            for g in c.gestalts
        )
        want = sorted((chron.points[i], chron.points[j], items) for i, j, items in chron.gestalts)
        assert got == want
        bounds = sorted((b.start, b.end, b.ticks(DT_S)) for b in c.bounds)
        assert bounds == sorted((chron.points[i], chron.points[j], d) for i, j, d in chron.bounds)
        lower = sorted((b.start, b.end, b.ticks(DT_S)) for b in c.lower_bounds)
        assert lower == sorted((chron.points[i], chron.points[j], d) for i, j, d in chron.lower)
        fp = chron.n if chron.fact_point is None else chron.fact_point
        assert c.dated_at == chron.points[fp]
        assert c.fact == chron.name
        for s in chron.signals:
            tp, want_p = c.tick_params(s, DT_S), case.params[s]
            assert (tp.hi, tp.lo, tp.min_hi, tp.min_lo, tp.tol) == (
                want_p.hi,
                want_p.lo,
                want_p.min_hi,
                want_p.min_lo,
                want_p.tol,
            )
