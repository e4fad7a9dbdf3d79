"""Online recognition: the offline occurrences, each once, within the delay bound."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from ddp.recognizer import recognize

from . import reference as ref
from .strategies import Case, cases, frame_of, load_text, run_online, trigger_for
from .test_property_offline import check_against_reference


def key(o) -> tuple:
    return (o.chronicle, o.tick, o.fact_tick, o.fact, o.fact_args)


def check_online(case: Case, chronicles) -> list:
    reported = run_online(chronicles, case)
    occs = [o for _, o in reported]
    check_against_reference(case, occs)
    keys = [(o.chronicle, o.tick) for o in occs]
    assert len(keys) == len(set(keys)), "an occurrence was reported twice"
    by_name = {c.name: c for c in case.chrons}
    for pushed_at, o in reported:
        d = ref.max_min_duration(case.params, by_name[o.chronicle])
        assert o.reported_tick is not None
        if pushed_at is not None:
            assert o.reported_tick == pushed_at
        assert o.tick <= o.reported_tick <= o.tick + d, (o.tick, o.reported_tick, d)
    return occs


@given(cases())
def test_online_equals_reference(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    check_online(case, chronicles)


@given(cases(max_chronicles=1))
def test_online_equals_offline(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    online = sorted(map(key, check_online(case, chronicles)))
    offline = sorted(map(key, recognize(frame_of(case), chronicles)))
    assert online == offline


@given(cases(min_ticks=30, max_ticks=80, max_chronicles=1, max_min=6))
def test_online_equals_offline_long_minimums(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    online = sorted(map(key, check_online(case, chronicles)))
    offline = sorted(map(key, recognize(frame_of(case), chronicles)))
    assert online == offline


@given(cases(max_chronicles=1))
def test_unit_minimums_report_at_the_recognition_tick(case):
    params = {s: ref.Params(p.hi, p.lo, 1, 1, p.tol) for s, p in case.params.items()}
    case = Case(case.data, params, case.chrons, case.dt_s)
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    for o in check_online(case, chronicles):
        assert o.reported_tick == o.tick


@given(st.data(), cases(max_chronicles=1))
def test_trigger_never_changes_a_result(data, case):
    chron = case.chrons[0]
    trig = {chron.name: data.draw(trigger_for(chron))}
    plain = load_text(ref.render(case.chrons, case.params, case.dt_s))
    triggered = load_text(ref.render(case.chrons, case.params, case.dt_s, trigger=trig))
    frame = frame_of(case)
    assert sorted(map(key, recognize(frame, triggered))) == sorted(
        map(key, recognize(frame, plain))
    )
    online = [key(o) for _, o in run_online(triggered, case)]
    assert sorted(online) == sorted(map(key, recognize(frame, plain)))


@given(st.data(), cases(max_chronicles=1))
def test_signal_order_extra_columns_and_plain_lists_do_not_matter(data, case):
    """``signals`` in any order, with a column no chronicle uses, rows pushed as lists."""
    import numpy as np

    from ddp.recognizer import OnlineRecognizer

    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    expect = sorted(map(key, recognize(frame_of(case), chronicles)))
    extra = np.linspace(0.0, 1.0, case.n_ticks)
    columns = {**case.data, "Unused": extra}
    order = data.draw(st.permutations(sorted(columns)))
    online = OnlineRecognizer(chronicles, signals=list(order), dt_s=case.dt_s)
    got = []
    for i in range(case.n_ticks):
        got += online.push([float(columns[s][i]) for s in order])
    got += online.finish()
    assert sorted(map(key, got)) == expect


@given(cases(min_ticks=25, max_ticks=60))
def test_online_with_coarse_ticks(case):
    """At 30 s per tick, 25-60 ticks span longer than any fixed look-back of minutes:
    whatever the online recognizer forgets must not change a result."""
    case = Case(case.data, case.params, case.chrons, 30.0)
    check_online(case, load_text(ref.render(case.chrons, case.params, case.dt_s)))


@given(cases(min_ticks=40, max_ticks=120, max_chronicles=1, mixed_pace=True))
def test_online_with_coarse_ticks_and_mixed_pace(case):
    """Slow and fast signals at 30 s per tick: old evidence on a slow signal, many later runs
    on a fast one — what the online recognizer keeps must still find every occurrence."""
    case = Case(case.data, case.params, case.chrons, 30.0)
    check_online(case, load_text(ref.render(case.chrons, case.params, case.dt_s)))


@given(cases(max_chronicles=2), st.integers(0, 2**32 - 1))
def test_rows_read_from_wider_columns_give_the_same_occurrences(case, seed):
    """``read_from``: the signals taken out of a wider row (in another order, among other
    columns) are the rows the recognizer would have been given."""
    import numpy as np

    from ddp.recognizer import OnlineRecognizer

    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    want = [(i, key(o)) for i, o in run_online(chronicles, case, solver="clingo")]
    rng = np.random.default_rng(seed)
    width = len(case.signals) + 3
    columns = rng.permutation(width)[: len(case.signals)]
    rows = rng.uniform(0.0, 1.0, (case.n_ticks, width))  # other columns: noise
    for j, s in zip(columns, case.signals, strict=True):
        rows[:, j] = case.data[s]
    rec = OnlineRecognizer(chronicles, signals=case.signals, dt_s=case.dt_s, solver="clingo")
    rec.read_from(columns, width)
    rec.read_from(columns, width)  # the same again: not composed with the first
    got = [(i, key(o)) for i in range(case.n_ticks) for o in rec.push(rows[i])]
    got += [(None, key(o)) for o in rec.finish()]
    assert got == want
