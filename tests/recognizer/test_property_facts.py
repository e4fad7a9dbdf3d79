"""Parameterized chronicles (``holds P(?x) at p``, ``fact F(?x)``) against the reference.

Offline with fact intervals, and online with the same facts asserted and retracted as the
ticks go by: one occurrence per binding, dated, argued and witnessed as the reference says.
"""

from __future__ import annotations

import pytest
from hypothesis import given

from . import reference as ref
from .strategies import fact_cases, frame_of, load_text, run_online_with_facts

_rec = pytest.importorskip("ddp.recognizer")
if not all(hasattr(_rec, n) for n in ("recognize", "FactInterval", "OnlineRecognizer")):
    pytest.skip("ddp.recognizer does not export its API yet", allow_module_level=True)


def check(case, facts, occs) -> None:
    chron = case.chrons[0]
    expect = ref.recognize_with_facts(case.data, case.params, chron, facts)
    got = sorted(occs, key=lambda o: (o.tick, o.fact_args))
    assert [(o.fact_args, o.tick, o.fact_tick) for o in got] == [
        (args, e.tick, e.fact_tick) for args, e in expect
    ]
    for o in got:
        assert o.fact == "Seen"
        assert o.fact_atom() == ("Seen(" + ", ".join(o.fact_args) + ")" if o.fact_args else "Seen")
        assignment = [o.points[p] for p in chron.points]
        assert assignment[-1] == o.tick
        assert (
            ref.witness_problems_with_facts(
                case.data, case.params, chron, assignment, facts, o.fact_args
            )
            == []
        )


@given(fact_cases())
def test_offline_with_facts_equals_reference(fc):
    case, facts = fc
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    intervals = [_rec.FactInterval(p, a, s, e) for p, a, s, e in facts]
    check(case, facts, _rec.recognize(frame_of(case), chronicles, facts=intervals))


@given(fact_cases())
def test_online_with_facts_equals_reference(fc):
    case, facts = fc
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    reported = run_online_with_facts(chronicles, case, facts)
    check(case, facts, [o for _, o in reported])
    d = ref.max_min_duration(case.params, case.chrons[0])
    for pushed_at, o in reported:
        if pushed_at is not None:
            assert o.reported_tick == pushed_at
        assert o.tick <= o.reported_tick <= o.tick + d
