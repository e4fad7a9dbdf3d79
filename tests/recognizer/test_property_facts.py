"""Parameterized chronicles (``holds P(?x) at p``, ``fact F(?x)``) against the reference.

Offline with fact intervals, and online with the same facts asserted and retracted as the
ticks go by: one occurrence per binding, dated, argued and witnessed as the reference says.
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ddp.recognizer import FactInterval, recognize
from ddp.recognizer.matching import merge_facts

from . import reference as ref
from .strategies import fact_cases, frame_of, load_text, merged, run_online_with_facts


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
    intervals = [FactInterval(p, a, s, e) for p, a, s, e in facts]
    check(case, facts, recognize(frame_of(case), chronicles, facts=intervals))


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


@st.composite
def fact_intervals(draw: st.DrawFn) -> list:
    """Up to 8 intervals of two atoms on ticks -2..16, often touching or overlapping."""
    out: list = []
    for _ in range(draw(st.integers(0, 8))):
        pred, args = draw(st.sampled_from((("At", ("da",)), ("At", ("ra",)))))
        ends = [e for p, a, _, e in out if (p, a) == (pred, args) and e is not None]
        if ends and draw(st.booleans()):  # right after an earlier one, or a tick later
            start = draw(st.sampled_from(ends)) + draw(st.sampled_from((1, 2)))
        else:
            start = draw(st.integers(-2, 12))
        length = draw(st.one_of(st.none(), st.integers(0, 4)))
        out.append((pred, args, start, None if length is None else start + length))
    return out


@given(fact_intervals(), st.integers(1, 14))
def test_merge_facts_is_the_union_of_the_ticks(facts, n_ticks):
    """``merge_facts`` (what offline recognition hands clingo) against the tick-set oracle
    ``merged``, both clipped to the log's ticks ``0..n_ticks-1``."""
    got = merge_facts([FactInterval(*f) for f in facts], n_ticks)
    expect = []
    for pred, args, start, end in merged(facts):
        first, last = max(start, 0), n_ticks - 1 if end is None else min(end, n_ticks - 1)
        if first <= last:
            expect.append((pred, args, first, last))
    assert sorted((f.predicate, f.args, f.start_tick, f.end_tick) for f in got) == sorted(expect)


def test_merged_joins_overlapping_and_adjacent_intervals_only():
    facts = [
        ("At", ("da",), 5, 7),
        ("At", ("da",), 0, 2),
        ("At", ("da",), 3, 3),
        ("At", ("ra",), 4, None),
    ]
    facts += [("At", ("ra",), 1, 2), ("At", ("ra",), 6, 9), ("At", ("da",), 9, None)]
    assert merged(facts) == [
        ("At", ("da",), 0, 3),
        ("At", ("da",), 5, 7),
        ("At", ("da",), 9, None),
        ("At", ("ra",), 1, 2),
        ("At", ("ra",), 4, None),
    ]
