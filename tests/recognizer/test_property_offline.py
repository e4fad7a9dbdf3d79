"""Offline ``recognize`` against the reference on random histories and chronicles."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ddp.recognizer import recognize

from . import reference as ref
from .strategies import Case, cases, frame_of, load_text


def check_against_reference(case: Case, occs) -> None:
    """Same occurrences (tick, fact tick) per chronicle; every witness valid; times right."""
    for chron in case.chrons:
        expect = ref.recognize(case.data, case.params, chron)
        got = sorted((o for o in occs if o.chronicle == chron.name), key=lambda o: o.tick)
        assert [(o.tick, o.fact_tick) for o in got] == [(e.tick, e.fact_tick) for e in expect]
        for o in got:
            assert o.fact == (chron.fact or chron.name)
            assert o.fact_args == ()
            assert o.time == pytest.approx(o.tick * case.dt_s)
            assert o.fact_time == pytest.approx(o.fact_tick * case.dt_s)
            assert set(o.points) == set(chron.points)
            assignment = [o.points[p] for p in chron.points]
            assert assignment[-1] == o.tick
            assert ref.witness_problems(case.data, case.params, chron, assignment) == []
    names = {c.name for c in case.chrons}
    assert all(o.chronicle in names for o in occs)


@given(cases())
def test_offline_equals_reference(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    check_against_reference(case, recognize(frame_of(case), chronicles))


@given(cases(min_ticks=20, max_ticks=40, max_chronicles=1))
def test_offline_equals_reference_with_unit_minimums(case):
    params = {s: ref.Params(p.hi, p.lo, 1, 1, p.tol) for s, p in case.params.items()}
    case = Case(case.data, params, case.chrons, case.dt_s)
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    check_against_reference(case, recognize(frame_of(case), chronicles))


@given(st.data(), cases(max_chronicles=1))
def test_files_keep_their_own_signal_parameters(data, case):
    """Two files, the same signals with different parameters: each chronicle is recognized
    with its own file's parameters, in one call, offline and online."""
    import tempfile
    from pathlib import Path

    from ddp.recognizer import load_chronicles

    from .strategies import chronicle, params, run_online

    c2 = data.draw(chronicle(case.signals, "D0", case.n_ticks))
    params2 = {s: data.draw(params()) for s in case.signals}
    with tempfile.TemporaryDirectory() as tmp:
        f1, f2 = Path(tmp) / "one.chr", Path(tmp) / "two.chr"
        f1.write_text(ref.render(case.chrons, case.params, case.dt_s))
        f2.write_text(ref.render((c2,), params2, case.dt_s))
        chronicles = load_chronicles([f1, f2])
    case2 = Case(case.data, params2, (c2,), case.dt_s)
    online = [o for _, o in run_online(chronicles, case)]
    for got in (recognize(frame_of(case), chronicles), online):
        check_against_reference(case, [o for o in got if o.chronicle != "D0"])
        check_against_reference(case2, [o for o in got if o.chronicle == "D0"])
