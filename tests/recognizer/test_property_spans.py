"""Durative facts on random logs: the spans of ``fact_spans`` on the offline and on the
online occurrences equal the brute-force reference's (``reference.spans``)."""

from __future__ import annotations

from dataclasses import replace

from hypothesis import given
from hypothesis import strategies as st

from ddp.recognizer import fact_spans, recognize

from . import reference as ref
from .strategies import Case, cases, chronicle, frame_of, load_text, run_online


@st.composite
def span_cases(draw: st.DrawFn) -> Case:
    """A case whose first chronicle starts fact ``F`` and a second one (without
    alternatives: its witness is its latest assignment) ends it at one of its points."""
    case = draw(cases(min_ticks=20, max_ticks=60, max_chronicles=1))

    def simple(name: str) -> st.SearchStrategy[ref.Chron]:  # two points, one item: often
        item = st.tuples(st.sampled_from(ref.KINDS), st.sampled_from(case.signals))
        first = f"{name.lower()}_p0"
        return st.builds(lambda it: ref.Chron(name, (first, "t"), ((0, 1, (it,)),)), item)

    starter = replace(draw(st.one_of(simple("C0"), st.just(case.chrons[0]))), fact="F")
    ender = draw(st.one_of(simple("E"), chronicle(case.signals, "E", case.n_ticks, choices=False)))
    point = draw(st.one_of(st.none(), st.integers(0, ender.n)))
    ender = replace(ender, ends=(("F", point),))
    return Case(case.data, case.params, (starter, ender), case.dt_s)


def shown(spans) -> list[tuple]:
    return [(s.fact, s.start_tick, s.end_tick) for s in spans]


@given(span_cases())
def test_offline_and_online_spans_equal_the_reference(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    expected = ref.spans(case.data, case.params, case.chrons)
    offline = recognize(frame_of(case), chronicles)
    assert shown(fact_spans(offline, chronicles)) == expected
    online = [o for _, o in run_online(chronicles, case)]
    assert shown(fact_spans(online, chronicles)) == expected
    for s in fact_spans(offline, chronicles):  # who started and ended it
        assert s.started_by == "C0" and s.ended_by == (None if s.end_tick is None else "E")
